# A downstream project: uses an installed rpr through its package config, as a user's controller would.
cmake_minimum_required(VERSION 3.16)
project(rpr_consumer LANGUAGES CXX)
find_package(rpr 0.1 CONFIG REQUIRED)
add_executable(rpr_consumer main.cpp)
target_link_libraries(rpr_consumer PRIVATE rpr::rpr)
