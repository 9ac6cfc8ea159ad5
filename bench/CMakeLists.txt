# rpr_bench: Google Benchmark executable (docs/benchmarks.md). Not a test: ctest does not run it.
# -DRPR_NATIVE=ON compiles it with -march=native (rpr_native_flags).
add_executable(rpr_bench rpr_bench.cpp batch_bench.cpp planning_bench.cpp selection_bench.cpp)
target_link_libraries(rpr_bench PRIVATE rpr::rpr rpr_project_flags rpr_native_flags benchmark::benchmark)
string(TOUPPER "${CMAKE_BUILD_TYPE}" _rpr_build_type)
set(_rpr_bench_flags "${CMAKE_BUILD_TYPE}: ${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${_rpr_build_type}}")
if(RPR_NATIVE)
  string(APPEND _rpr_bench_flags " -march=native")
endif()
target_compile_definitions(rpr_bench PRIVATE
  RPR_BENCH_COMPILER="${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}"
  RPR_BENCH_BUILD_FLAGS="${_rpr_bench_flags}")

if(RPR_BENCH_PINOCCHIO)
  # Header-only use of Pinocchio (e.g. the PyPI wheel `pin`: -DCMAKE_PREFIX_PATH=$(python3 -m cmeel cmake)).
  # Its include directories come from an imported target and are therefore SYSTEM includes: Pinocchio's and Boost's
  # own warnings do not reach -Werror. The Pinocchio code sits in its own translation unit (minutes to compile).
  find_package(pinocchio CONFIG REQUIRED)
  message(STATUS "rpr: rpr_bench compares with Pinocchio ${pinocchio_VERSION}")
  target_sources(rpr_bench PRIVATE pinocchio_bench.cpp)
  target_link_libraries(rpr_bench PRIVATE pinocchio::pinocchio_headers)
  target_compile_definitions(rpr_bench PRIVATE RPR_BENCH_PINOCCHIO)
endif()

if(RPR_BENCH_PINOCCHIO_CODEGEN)
  # Pinocchio's RNEA, ABA and CRBA generated with CppADCodeGen (PyPI: cmeel-cppad and cmeel-cppadcodegen next to pin;
  # header-only, in the same prefix as Pinocchio). rpr_bench generates and compiles their C code at start-up with
  # RPR_BENCH_CODEGEN_CC into bench/pinocchio_codegen/ of the build tree and loads it with dlopen.
  # pinocchio_codegen_bench.cpp alone takes minutes and several GB of memory to compile: build with -j1.
  if(NOT RPR_BENCH_PINOCCHIO)
    message(FATAL_ERROR "RPR_BENCH_PINOCCHIO_CODEGEN needs RPR_BENCH_PINOCCHIO=ON")
  endif()
  find_path(RPR_CPPADCG_INCLUDE_DIR cppad/cg.hpp DOC "Directory holding CppADCodeGen's cppad/cg.hpp")
  if(NOT RPR_CPPADCG_INCLUDE_DIR)
    message(FATAL_ERROR "RPR_BENCH_PINOCCHIO_CODEGEN: no cppad/cg.hpp (pip install cmeel-cppad cmeel-cppadcodegen, "
                        "-DCMAKE_PREFIX_PATH=$(python3 -m cmeel cmake)), or set RPR_CPPADCG_INCLUDE_DIR")
  endif()
  find_program(RPR_BENCH_CODEGEN_CC NAMES gcc DOC "C compiler for Pinocchio's generated code (Pinocchio's default: gcc)")
  if(NOT RPR_BENCH_CODEGEN_CC)
    message(FATAL_ERROR "RPR_BENCH_PINOCCHIO_CODEGEN: no gcc to compile the generated code (set RPR_BENCH_CODEGEN_CC)")
  endif()
  message(STATUS "rpr: rpr_bench compares with Pinocchio's generated code (CppADCodeGen in ${RPR_CPPADCG_INCLUDE_DIR}, "
                 "compiled by ${RPR_BENCH_CODEGEN_CC})")
  target_sources(rpr_bench PRIVATE pinocchio_codegen_bench.cpp)
  set_source_files_properties(pinocchio_codegen_bench.cpp PROPERTIES COMPILE_DEFINITIONS
    "RPR_BENCH_CODEGEN_DIR=\"${CMAKE_CURRENT_BINARY_DIR}/pinocchio_codegen\";RPR_BENCH_CODEGEN_CC=\"${RPR_BENCH_CODEGEN_CC}\"")
  target_include_directories(rpr_bench SYSTEM PRIVATE "${RPR_CPPADCG_INCLUDE_DIR}")
  target_link_libraries(rpr_bench PRIVATE ${CMAKE_DL_LIBS})
  target_compile_definitions(rpr_bench PRIVATE RPR_BENCH_PINOCCHIO_CODEGEN)
endif()

# The simulation benchmarks (tracking and free motion) need rpr::simulation, i.e. SUNDIALS 6.
if(TARGET rpr::simulation)
  target_sources(rpr_bench PRIVATE simulation_bench.cpp)
  target_link_libraries(rpr_bench PRIVATE rpr::simulation)
  target_compile_definitions(rpr_bench PRIVATE RPR_BENCH_SIMULATION)
elseif(RPR_BENCH_MUJOCO)
  message(FATAL_ERROR "RPR_BENCH_MUJOCO needs rpr::simulation (SUNDIALS 6): its reference states come from CVODE")
endif()

if(RPR_BENCH_MUJOCO)
  # MuJoCo from PyPI's wheel `mujoco` (pip install mujoco): include/mujoco/mujoco.h and libmujoco.so.<version> in
  # the package directory. RPR_MUJOCO_DIR is that directory; by default it is asked from python3.
  if(NOT RPR_MUJOCO_DIR)
    find_package(Python3 COMPONENTS Interpreter REQUIRED)
    execute_process(COMMAND ${Python3_EXECUTABLE} -c "import mujoco, os; print(os.path.dirname(mujoco.__file__))"
                    OUTPUT_VARIABLE _rpr_mujoco_dir OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE _rpr_mujoco_rc)
    if(NOT _rpr_mujoco_rc EQUAL 0)
      message(FATAL_ERROR "RPR_BENCH_MUJOCO: python3 cannot import mujoco (pip install mujoco), "
                          "or set RPR_MUJOCO_DIR to the directory holding include/mujoco/mujoco.h and libmujoco.so*")
    endif()
    set(RPR_MUJOCO_DIR "${_rpr_mujoco_dir}" CACHE PATH "Directory with include/mujoco/mujoco.h and libmujoco.so*")
  endif()
  file(GLOB _rpr_mujoco_lib "${RPR_MUJOCO_DIR}/libmujoco.so*")
  if(NOT EXISTS "${RPR_MUJOCO_DIR}/include/mujoco/mujoco.h" OR NOT _rpr_mujoco_lib)
    message(FATAL_ERROR "RPR_BENCH_MUJOCO: no include/mujoco/mujoco.h or libmujoco.so* in RPR_MUJOCO_DIR = "
                        "${RPR_MUJOCO_DIR}")
  endif()
  list(GET _rpr_mujoco_lib 0 _rpr_mujoco_lib)
  message(STATUS "rpr: rpr_bench compares with MuJoCo (${_rpr_mujoco_lib})")
  add_library(rpr_bench_mujoco SHARED IMPORTED)
  set_target_properties(rpr_bench_mujoco PROPERTIES IMPORTED_LOCATION "${_rpr_mujoco_lib}"
                        IMPORTED_NO_SONAME FALSE)
  # SYSTEM: MuJoCo's headers do not reach -Werror.
  target_include_directories(rpr_bench_mujoco SYSTEM INTERFACE "${RPR_MUJOCO_DIR}/include")
  target_sources(rpr_bench PRIVATE mujoco_bench.cpp)
  target_link_libraries(rpr_bench PRIVATE rpr_bench_mujoco)
  target_compile_definitions(rpr_bench PRIVATE RPR_BENCH_MUJOCO)
endif()
