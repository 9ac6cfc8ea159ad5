# rpr_bench: Google Benchmark executable (docs/benchmarks.md). Not a test: ctest does not run it.
add_executable(rpr_bench rpr_bench.cpp)
target_link_libraries(rpr_bench PRIVATE rpr::rpr rpr_project_flags benchmark::benchmark)
string(TOUPPER "${CMAKE_BUILD_TYPE}" _rpr_build_type)
target_compile_definitions(rpr_bench PRIVATE
  RPR_BENCH_COMPILER="${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}"
  RPR_BENCH_BUILD_FLAGS="${CMAKE_BUILD_TYPE}: ${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${_rpr_build_type}}")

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
