# Benchmarks of the batched dynamics (include/rpr/batch.hpp) against the per-state loop. A separate executable for
# now, to be merged into rpr_bench.
add_executable(rpr_bench_batch bench_batch.cpp)
target_link_libraries(rpr_bench_batch PRIVATE rpr::rpr rpr_project_flags rpr_native_flags benchmark::benchmark)
