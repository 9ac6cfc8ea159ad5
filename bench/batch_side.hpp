// The batch half of rpr_bench (bench/batch_bench.cpp): rpr/batch_<function>/schemeN next to
// rpr/scalar_loop_<function>/schemeN, the per-state loop over the same states.
#pragma once

#include <benchmark/benchmark.h>

#include <vector>

namespace rpr_bench {

/// Registers the batch benchmarks and their per-state loops, each pair next to each other; returns them in the order
/// registered.
std::vector<benchmark::internal::Benchmark*> register_batch_benchmarks();

}  // namespace rpr_bench
