cmake_minimum_required(VERSION 3.16)
project(rpr VERSION 0.1.0 DESCRIPTION "Closed-form kinematics and dynamics of three-link R-P-R manipulators"
        LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(RPR_BUILD_TESTS "Build the Catch2 tests" ON)
option(RPR_BUILD_EXAMPLES "Build the examples" ON)
option(RPR_WARNINGS_AS_ERRORS "Treat compiler warnings as errors in rpr's own targets" OFF)
option(RPR_SANITIZE "Build rpr's own targets with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(RPR_NATIVE "Build rpr's benchmarks and examples with -march=native (the library itself never requires it)" OFF)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)  # rpr/batch.hpp may split a batch over std::threads

# ---- the header-only library -------------------------------------------------------------------------------------
configure_file(include/rpr/version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/rpr/version.hpp @ONLY)
add_library(rpr INTERFACE)
add_library(rpr::rpr ALIAS rpr)
target_compile_features(rpr INTERFACE cxx_std_17)
target_include_directories(rpr INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/generated>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(rpr INTERFACE Eigen3::Eigen Threads::Threads)

# Flags for rpr's own executables (tests, tool, examples, benchmarks); users' flags are their own.
add_library(rpr_project_flags INTERFACE)
target_compile_options(rpr_project_flags INTERFACE -Wall -Wextra -Wpedantic)
if(RPR_WARNINGS_AS_ERRORS)
  target_compile_options(rpr_project_flags INTERFACE -Werror)
endif()
if(RPR_SANITIZE)
  target_compile_options(rpr_project_flags INTERFACE -fsanitize=address,undefined -fno-sanitize-recover=all
                                                     -fno-omit-frame-pointer)
  target_link_options(rpr_project_flags INTERFACE -fsanitize=address,undefined)
  # GCC 12's -Wmaybe-uninitialized gives false positives inside libstdc++'s <regex> (used by Catch2) once the
  # sanitizers' instrumentation is in; the warning stays on in the normal build.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    target_compile_options(rpr_project_flags INTERFACE -Wno-maybe-uninitialized)
  endif()
endif()

# -march=native for the benchmark and example programs only (RPR_NATIVE); the tests keep the default flags.
add_library(rpr_native_flags INTERFACE)
if(RPR_NATIVE)
  target_compile_options(rpr_native_flags INTERFACE -march=native)
  # With AVX-512, GCC 12 warns about the self-initialised __Y of _mm512_undefined_pd() in its own intrinsics headers,
  # inlined into Eigen's packet code (-Wuninitialized, -Wmaybe-uninitialized): false positives, off for these builds.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    target_compile_options(rpr_native_flags INTERFACE -Wno-uninitialized -Wno-maybe-uninitialized)
  endif()
endif()

# ---- install and package config ----------------------------------------------------------------------------------
install(TARGETS rpr EXPORT rprTargets)
install(DIRECTORY include/rpr DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.hpp")
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/generated/rpr/version.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/rpr)
set(RPR_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/rpr)
install(EXPORT rprTargets NAMESPACE rpr:: DESTINATION ${RPR_CMAKE_DIR})
configure_package_config_file(cmake/rprConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/rprConfig.cmake
                              INSTALL_DESTINATION ${RPR_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/rprConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion ARCH_INDEPENDENT)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/rprConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/rprConfigVersion.cmake
        DESTINATION ${RPR_CMAKE_DIR})

# ---- rpr's own programs -------------------------------------------------------------------------------------------
if(RPR_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(RPR_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
find_package(benchmark QUIET)
if(benchmark_FOUND)
  add_subdirectory(bench_batch)
endif()
