# The rpr command-line tool (docs/tool.md). The executable's target is rpr_tool, because the header-only library
# already owns the target name rpr; OUTPUT_NAME makes the program ./build/rpr, installed as bin/rpr.
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 CONFIG REQUIRED)

add_executable(rpr_tool main.cpp cmd_loads.cpp cmd_select.cpp cmd_trajectory.cpp cmd_check.cpp cmd_export.cpp)
set_target_properties(rpr_tool PROPERTIES OUTPUT_NAME rpr RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_include_directories(rpr_tool PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rpr_tool PRIVATE rpr::model_file rpr_project_flags CLI11::CLI11)

# `rpr simulate` needs the simulator (rpr::simulation, on SUNDIALS CVODE); without it the tool is built without it.
if(TARGET rpr::simulation)
  target_sources(rpr_tool PRIVATE cmd_simulate.cpp)
  target_link_libraries(rpr_tool PRIVATE rpr::simulation)
  target_compile_definitions(rpr_tool PRIVATE RPR_TOOL_HAS_SIMULATE)
  set(RPR_TOOL_HAS_SIMULATE ON PARENT_SCOPE)
else()
  message(STATUS "rpr tool: built without `rpr simulate` (no rpr::simulation target: SUNDIALS not found)")
  set(RPR_TOOL_HAS_SIMULATE OFF PARENT_SCOPE)
endif()

# `rpr import` reads URDF with tinyxml2 (Debian: libtinyxml2-dev); without it the tool is built without it.
find_package(tinyxml2 CONFIG QUIET)
set(RPR_TOOL_HAS_IMPORT ${tinyxml2_FOUND} PARENT_SCOPE)
if(tinyxml2_FOUND)
  target_sources(rpr_tool PRIVATE cmd_import.cpp)
  target_link_libraries(rpr_tool PRIVATE tinyxml2::tinyxml2)
  target_compile_definitions(rpr_tool PRIVATE RPR_TOOL_HAS_IMPORT)
else()
  message(STATUS "rpr tool: built without `rpr import` (tinyxml2 not found: Debian libtinyxml2-dev)")
endif()

install(TARGETS rpr_tool RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# The plot script of the tool's CSV files (needs numpy and matplotlib when run, nothing at build time).
install(PROGRAMS ${PROJECT_SOURCE_DIR}/tools/plot_csv.py DESTINATION ${CMAKE_INSTALL_BINDIR} RENAME rpr-plot)
