find_package(Catch2 2 REQUIRED)
option(RPR_TEST_DOUBLE_ONLY "Typed tests of several scalars run their double cases only (CI's sanitizer build)" OFF)
find_package(nlohmann_json 3 REQUIRED)
include(Catch)

# Compile flags of the tests' own files, after the build's (CI's sanitizer build gives -O0: the header-only library
# is compiled inside them, so it runs unoptimised there too, while the rpr program keeps the build's -O1).
set(RPR_TEST_CXX_FLAGS "" CACHE STRING "Extra compile flags of the test executables")
separate_arguments(_rpr_test_cxx_flags UNIX_COMMAND "${RPR_TEST_CXX_FLAGS}")
add_compile_options(${_rpr_test_cxx_flags})

# Catch2's main, compiled once for every test executable (it is the slowest file to compile of all).
add_library(rpr_test_main OBJECT test_main.cpp)
target_link_libraries(rpr_test_main PRIVATE rpr_project_flags Catch2::Catch2)

add_executable(rpr_tests
  $<TARGET_OBJECTS:rpr_test_main>
  test_dynamics.cpp
  test_derivatives.cpp
  test_inverse_kinematics.cpp
  test_io.cpp
  test_kinematics.cpp
  test_paper_case.cpp
  test_batch.cpp
  test_control.cpp
  test_fixed_step_simulator.cpp
  test_pinocchio.cpp
  test_regressor.cpp
  test_non_finite.cpp
  test_sizing.cpp
  test_trig.cpp
  test_adaptive_rk.cpp
  test_transmission.cpp
  test_validation.cpp
  test_model_file.cpp
  test_drive_mass.cpp)
# The tests read the model objects of tests/data/*.json with the library's model-file reader (rpr::model_file).
target_link_libraries(rpr_tests PRIVATE rpr::model_file rpr_project_flags Catch2::Catch2)
# The model file's tests (test_model_file.cpp) read tests/data/tool and docs/tool.md, and write under work/.
file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/work)
target_compile_definitions(rpr_tests PRIVATE RPR_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  RPR_TOOL_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data/tool" RPR_TOOL_TEST_WORK_DIR="${CMAKE_CURRENT_BINARY_DIR}/work"
  RPR_DOCS_DIR="${PROJECT_SOURCE_DIR}/docs")
if(RPR_TEST_DOUBLE_ONLY)
  target_compile_definitions(rpr_tests PRIVATE RPR_TEST_DOUBLE_ONLY)
endif()
# test_instantiation.cpp only compiles (nothing in it runs: every public template for every scalar): not again under
# the sanitizers, which check what runs.
if(NOT RPR_SANITIZE)
  target_sources(rpr_tests PRIVATE test_instantiation.cpp)
endif()
catch_discover_tests(rpr_tests)

# The planning layer (paths and the time-optimal motion along them): its own executable, fast.
add_executable(rpr_planning_tests $<TARGET_OBJECTS:rpr_test_main> test_planning_path.cpp test_planning_time_optimal.cpp
                                  test_planning_gripper_path.cpp)
target_link_libraries(rpr_planning_tests PRIVATE rpr::rpr rpr_project_flags Catch2::Catch2)
catch_discover_tests(rpr_planning_tests)

# Part catalogs and the selection of drives from them.
add_executable(rpr_selection_tests $<TARGET_OBJECTS:rpr_test_main> test_catalog.cpp test_selection.cpp)
target_link_libraries(rpr_selection_tests PRIVATE rpr::rpr rpr_project_flags Catch2::Catch2)
target_compile_definitions(rpr_selection_tests PRIVATE RPR_CATALOG_DIR="${PROJECT_SOURCE_DIR}/examples/catalogs")
catch_discover_tests(rpr_selection_tests)

# The simulation layer on CVODE: its own executable (it counts operator new), only with SUNDIALS. (The fixed-step
# simulator of rpr::rpr is tested in rpr_tests as well, without SUNDIALS.)
if(TARGET rpr::simulation)
  add_executable(rpr_simulation_tests $<TARGET_OBJECTS:rpr_test_main> test_simulation.cpp test_nvector_kernels.cpp allocation_counter.cpp)
  target_link_libraries(rpr_simulation_tests PRIVATE rpr::simulation rpr_project_flags Catch2::Catch2)
  catch_discover_tests(rpr_simulation_tests)
else()
  message(STATUS "rpr: no SUNDIALS: the CVODE simulation tests (rpr_simulation_tests) are skipped")
endif()

# docs/api.md lists the members of every result struct as the headers declare them.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME docs.api_members COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/check_api_members.py)
endif()

# The ```cpp blocks of README.md and docs/*.md, compiled and run (tests/snippets); not again under the sanitizers.
if(NOT RPR_SANITIZE)
  add_subdirectory(snippets)
endif()

# The sampled-control example runs as a test: one hit of the stop, the joint off it again at the end.
if(TARGET sampled_control)
  add_test(NAME example.sampled_control COMMAND sampled_control)
endif()

# The command-line tool (tests/tool), and the robot descriptions it exports against Pinocchio and MuJoCo
# (tests/interop).
if(TARGET rpr_tool)
  add_subdirectory(tool)
  add_subdirectory(interop)
endif()
