# Tests of the rpr command-line tool: unit tests of its parts (CSV, splines, inverse kinematics,
# profiles, loads) and end-to-end tests that run the built program (test_cli.cpp).
set(RPR_TOOL_TEST_WORK_DIR ${CMAKE_CURRENT_BINARY_DIR}/work)
file(MAKE_DIRECTORY ${RPR_TOOL_TEST_WORK_DIR})

add_executable(rpr_tool_tests
  $<TARGET_OBJECTS:rpr_test_main>
  test_csv_spline.cpp
  test_ik_profiles.cpp)
target_include_directories(rpr_tool_tests PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(rpr_tool_tests PRIVATE rpr::model_file rpr_project_flags Catch2::Catch2)
target_compile_definitions(rpr_tool_tests PRIVATE
  RPR_TOOL_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../data/tool"
  RPR_TOOL_TEST_WORK_DIR="${RPR_TOOL_TEST_WORK_DIR}")
catch_discover_tests(rpr_tool_tests TEST_PREFIX "tool: ")

# End-to-end: runs the built rpr program (its path compiled in) in scratch directories under work/.
add_executable(rpr_tool_cli_tests $<TARGET_OBJECTS:rpr_test_main> test_cli.cpp test_cli_select.cpp)
target_include_directories(rpr_tool_cli_tests PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(rpr_tool_cli_tests PRIVATE rpr::model_file rpr_project_flags Catch2::Catch2)
target_compile_definitions(rpr_tool_cli_tests PRIVATE
  RPR_TOOL_EXE="$<TARGET_FILE:rpr_tool>"
  RPR_CATALOG_DIR="${PROJECT_SOURCE_DIR}/examples/catalogs"
  RPR_TOOL_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../data/tool"
  RPR_TOOL_TEST_WORK_DIR="${RPR_TOOL_TEST_WORK_DIR}")
if(RPR_TOOL_HAS_SIMULATE)
  target_compile_definitions(rpr_tool_cli_tests PRIVATE RPR_TOOL_HAS_SIMULATE)
endif()
if(RPR_TOOL_HAS_IMPORT)
  target_compile_definitions(rpr_tool_cli_tests PRIVATE RPR_TOOL_HAS_IMPORT)
  # The URDF reader of `rpr import` (src/urdf_xml.hpp, on tinyxml2; src/ found it, its target is local to src/).
  find_package(tinyxml2 CONFIG REQUIRED)
  target_sources(rpr_tool_tests PRIVATE test_urdf_xml.cpp)
  target_link_libraries(rpr_tool_tests PRIVATE tinyxml2::tinyxml2)
endif()
add_dependencies(rpr_tool_cli_tests rpr_tool)
catch_discover_tests(rpr_tool_cli_tests TEST_PREFIX "tool: ")

# The seeded mutation test of the program (tests/tool/fuzz_cli.py): 2000 runs of every command on mutated model
# files, CSV files and command lines; each must succeed with finite numbers only, or fail with one line and no output.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME tool_fuzz_cli
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_cli.py --rpr $<TARGET_FILE:rpr_tool>
                   --cases 2000 --seed 1 --jobs 2 --work ${RPR_TOOL_TEST_WORK_DIR}/fuzz)
  set_tests_properties(tool_fuzz_cli PROPERTIES TIMEOUT 300)
else()
  message(STATUS "rpr tool: Python 3 not found, the fuzz test of the program is not run")
endif()
