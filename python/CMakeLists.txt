# The Python extension module rpr._rpr (docs/python.md), built by scikit-build-core from the repository root's
# pyproject.toml (`pip install .`), or directly for development:
#   cmake -S python -B build-python -DPython_EXECUTABLE=$(which python3) && cmake --build build-python -j2
# which leaves an importable package in build-python/package (PYTHONPATH=build-python/package).
cmake_minimum_required(VERSION 3.18)
project(rpr_python LANGUAGES CXX)

# The library itself, from the repository root: the rpr::rpr target (headers, Eigen, the generated version header)
# and, where SUNDIALS 6 is found, rpr::simulation with the CVODE simulator. Only the library: no tests, tool,
# examples or benchmarks.
set(RPR_BUILD_TESTS OFF)
set(RPR_BUILD_EXAMPLES OFF)
set(RPR_BUILD_TOOL OFF)
set(RPR_BUILD_BENCH OFF)
add_subdirectory(${CMAKE_CURRENT_SOURCE_DIR}/.. rpr EXCLUDE_FROM_ALL)

find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
execute_process(COMMAND "${Python_EXECUTABLE}" -m nanobind --cmake_dir OUTPUT_STRIP_TRAILING_WHITESPACE
                OUTPUT_VARIABLE nanobind_ROOT RESULT_VARIABLE nanobind_found)
if(NOT nanobind_found EQUAL 0)
  message(FATAL_ERROR "rpr python: nanobind not found for ${Python_EXECUTABLE} (pip install nanobind)")
endif()
find_package(nanobind CONFIG REQUIRED)
# Model.from_json and Model.to_dict use the model-file reader and writer of the rpr tool (src/model_json.hpp).
find_package(nlohmann_json 3 REQUIRED)

# NOMINSIZE: nanobind would otherwise compile the module with -Os, and the dynamics run in it.
nanobind_add_module(_rpr NOMINSIZE NB_STATIC
  src/module.cpp
  src/bind_model.cpp
  src/bind_dynamics.cpp
  src/bind_kinematics.cpp
  src/bind_simulation.cpp)
target_include_directories(_rpr PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR}/../src)
# rpr_native_flags: -march=native with -DRPR_NATIVE=ON (pip install . -Ccmake.define.RPR_NATIVE=ON), for a module
# used on the machine that builds it; the default build runs on any x86-64 (SSE2).
target_link_libraries(_rpr PRIVATE rpr::rpr rpr_project_flags rpr_native_flags nlohmann_json::nlohmann_json)
if(TARGET rpr::simulation)
  message(STATUS "rpr python: SUNDIALS found: rpr.simulate runs CVODE BDF and Adams as well as rk4 and "
                 "semi_implicit_euler (rpr.has_cvode is True)")
  target_link_libraries(_rpr PRIVATE rpr::simulation)
  target_compile_definitions(_rpr PRIVATE RPR_PYTHON_HAS_CVODE=1)
else()
  message(STATUS "rpr python: SUNDIALS 6 not found: rpr.simulate runs the fixed-step integrators rk4 and "
                 "semi_implicit_euler only (rpr.has_cvode is False; Debian: libsundials-dev)")
endif()

# The package as it is installed, in the build tree: the module next to the Python sources, so that it can be
# imported from there (and the stub generator imports it from there).
set(package_dir ${CMAKE_CURRENT_BINARY_DIR}/package/rpr)
set_target_properties(_rpr PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${package_dir})
foreach(file __init__.py _errors.py py.typed)
  configure_file(rpr/${file} ${package_dir}/${file} COPYONLY)
endforeach()

# Type stubs for editors and type checkers, generated from the module's signatures and docstrings.
nanobind_add_stub(_rpr_stub MODULE rpr._rpr OUTPUT ${package_dir}/_rpr.pyi
                  PYTHON_PATH ${CMAKE_CURRENT_BINARY_DIR}/package DEPENDS _rpr)

install(TARGETS _rpr LIBRARY DESTINATION rpr COMPONENT python)
install(FILES ${package_dir}/_rpr.pyi DESTINATION rpr COMPONENT python)
