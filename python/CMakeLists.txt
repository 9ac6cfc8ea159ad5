# The Python extension module rpr._rpr (docs/python.md), built by scikit-build-core from the repository root's
# pyproject.toml (`pip install .`), or directly for development:
#   cmake -S python -B build-python -DPython_EXECUTABLE=$(which python3) && cmake --build build-python -j2
# which leaves an importable package in build-python/package (PYTHONPATH=build-python/package).
cmake_minimum_required(VERSION 3.18)
project(rpr_python LANGUAGES CXX)

# The library itself, from the repository root: the rpr::rpr target (headers, Eigen, the generated version header),
# rpr::model_file (the model file, on nlohmann_json) and, where SUNDIALS 6 is found, rpr::simulation with the CVODE simulator. Only the library: no tests, tool,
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
# Model.from_json and Model.to_dict use the library's model-file reader and writer (rpr::model_file, on nlohmann_json).
if(NOT TARGET rpr::model_file)
  message(FATAL_ERROR "rpr python: nlohmann_json not found (Debian: nlohmann-json3-dev): rpr::model_file is needed")
endif()

# The module is built more than once: _rpr for any x86-64 (SSE2), and for each level of RPR_PYTHON_CPU_LEVELS a copy
# compiled for it (-march=x86-64-v3: AVX2 and FMA, -march=x86-64-v4: AVX-512), whose batch kernels run four or eight
# lanes a packet instead of two. The
# package imports the highest level the processor supports (python/rpr/_load.py, rpr.cpu_level), so that a wheel
# built once runs everywhere and as fast as the machine allows. Each copy is a module of its own, with its own
# nanobind domain (NB_DOMAIN): types of one never meet those of another, and any of them can be imported next to the
# others. With RPR_NATIVE=ON (-march=native) only _rpr is built, for the building machine.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$" AND NOT RPR_NATIVE)
  set(default_levels "x86-64-v3;x86-64-v4")
else()
  set(default_levels "")
endif()
set(RPR_PYTHON_CPU_LEVELS "${default_levels}" CACHE STRING
    "x86-64 micro-architecture levels (x86-64-v2, x86-64-v3, x86-64-v4) to build extra copies of the module for")

set(rpr_python_sources src/module.cpp src/bind_model.cpp src/bind_dynamics.cpp src/bind_kinematics.cpp
                       src/bind_simulation.cpp src/bind_sizing.cpp src/bind_selection.cpp
                       src/bind_planning.cpp)

# NOMINSIZE: nanobind would otherwise compile the module with -Os, and the dynamics run in it.
function(rpr_python_module name domain)
  nanobind_add_module(${name} NOMINSIZE NB_STATIC NB_DOMAIN ${domain} ${rpr_python_sources})
  target_compile_definitions(${name} PRIVATE RPR_PY_MODULE=${name})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  # rpr_native_flags: -march=native with -DRPR_NATIVE=ON (pip install . -Ccmake.define.RPR_NATIVE=ON), for a module
  # used on the machine that builds it.
  target_link_libraries(${name} PRIVATE rpr::model_file rpr_project_flags rpr_native_flags)
  if(TARGET rpr::simulation)
    target_link_libraries(${name} PRIVATE rpr::simulation)
    target_compile_definitions(${name} PRIVATE RPR_PYTHON_HAS_CVODE=1)
  endif()
  set_target_properties(${name} PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/package/rpr)
  install(TARGETS ${name} LIBRARY DESTINATION rpr COMPONENT python)
endfunction()

# How many compilers run at once: one per (logical) core, and no more than the memory holds (a compiler of a binding file
# takes about 1.3 GB; 1.4 GB is counted). Ninja would otherwise start cores + 2, and pip's build of three copies on a small
# machine would swap. CMAKE_BUILD_PARALLEL_LEVEL or -Ccmake.define.RPR_PYTHON_BUILD_JOBS=N choose another number.
cmake_host_system_information(RESULT rpr_cores QUERY NUMBER_OF_LOGICAL_CORES)
cmake_host_system_information(RESULT rpr_memory_mb QUERY TOTAL_PHYSICAL_MEMORY)
math(EXPR rpr_memory_jobs "${rpr_memory_mb} / 1400")
set(rpr_jobs ${rpr_cores})
if(rpr_memory_jobs LESS rpr_jobs)
  set(rpr_jobs ${rpr_memory_jobs})
endif()
if(rpr_jobs LESS 1)
  set(rpr_jobs 1)
endif()
if(DEFINED ENV{CMAKE_BUILD_PARALLEL_LEVEL})
  set(rpr_jobs $ENV{CMAKE_BUILD_PARALLEL_LEVEL})
endif()
set(RPR_PYTHON_BUILD_JOBS ${rpr_jobs} CACHE STRING "Compilers run at once (default: cores, as memory allows)")
set_property(GLOBAL APPEND PROPERTY JOB_POOLS rpr_compile=${RPR_PYTHON_BUILD_JOBS})
set(CMAKE_JOB_POOL_COMPILE rpr_compile)
list(LENGTH RPR_PYTHON_CPU_LEVELS rpr_levels)
list(LENGTH rpr_python_sources rpr_files)
math(EXPR rpr_copies "${rpr_levels} + 1")
message(STATUS "rpr python: building the module for the baseline and the levels '${RPR_PYTHON_CPU_LEVELS}' "
               "(${rpr_copies} x ${rpr_files} files), ${RPR_PYTHON_BUILD_JOBS} compilers at a time (${rpr_cores} "
               "cores, ${rpr_memory_mb} MB)")

rpr_python_module(_rpr rpr)
foreach(level IN LISTS RPR_PYTHON_CPU_LEVELS)
  if(NOT level MATCHES "^x86-64-v[234]$")
    message(FATAL_ERROR "rpr python: RPR_PYTHON_CPU_LEVELS: '${level}' is not x86-64-v2, x86-64-v3 or x86-64-v4")
  endif()
  string(REPLACE "-" "_" suffix "${level}")
  rpr_python_module(_rpr_${suffix} rpr_${suffix})
  target_compile_options(_rpr_${suffix} PRIVATE -march=${level})
  # With AVX-512, GCC 12 warns about the self-initialised __Y of _mm512_undefined_pd() in its own intrinsics
  # headers, inlined into Eigen's packet code: false positives (as for RPR_NATIVE in the root CMakeLists.txt).
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    target_compile_options(_rpr_${suffix} PRIVATE -Wno-uninitialized -Wno-maybe-uninitialized)
  endif()
endforeach()
message(STATUS "rpr python: module copies for the x86-64 levels: ${RPR_PYTHON_CPU_LEVELS}")


# _cpu: which of those levels the processor supports, asked before any copy is imported.
nanobind_add_module(_cpu NB_STATIC NB_DOMAIN rpr_cpu src/cpu.cpp)
set_target_properties(_cpu PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/package/rpr)
install(TARGETS _cpu LIBRARY DESTINATION rpr COMPONENT python)

if(TARGET rpr::simulation)
  message(STATUS "rpr python: SUNDIALS found: rpr.simulate runs CVODE BDF and Adams as well as rk4 and "
                 "semi_implicit_euler (rpr.has_cvode is True)")
else()
  message(STATUS "rpr python: SUNDIALS 6 not found: rpr.simulate runs the fixed-step integrators rk4 and "
                 "semi_implicit_euler only (rpr.has_cvode is False; Debian: libsundials-dev)")
endif()

# The package as it is installed, in the build tree: the module next to the Python sources, so that it can be
# imported from there (and the stub generator imports it from there).
set(package_dir ${CMAKE_CURRENT_BINARY_DIR}/package/rpr)
foreach(file __init__.py _errors.py _load.py py.typed)
  configure_file(rpr/${file} ${package_dir}/${file} COPYONLY)
endforeach()

# Type stubs for editors and type checkers, generated from the module's signatures and docstrings.
set(module_targets _rpr _cpu)
foreach(level IN LISTS RPR_PYTHON_CPU_LEVELS)
  string(REPLACE "-" "_" suffix "${level}")
  list(APPEND module_targets _rpr_${suffix})
endforeach()
nanobind_add_stub(_rpr_stub MODULE rpr._rpr OUTPUT ${package_dir}/_rpr.pyi
                  PYTHON_PATH ${CMAKE_CURRENT_BINARY_DIR}/package DEPENDS ${module_targets})

install(FILES ${package_dir}/_rpr.pyi DESTINATION rpr COMPONENT python)
