// The generated-code half of rpr_bench (built with -DRPR_BENCH_PINOCCHIO_CODEGEN=ON): Pinocchio's RNEA, ABA and CRBA
// recorded with CppAD, turned into C by CppADCodeGen, compiled and loaded at start-up, and timed by calling the
// generated C function directly. Only bench/pinocchio_codegen_bench.cpp includes Pinocchio's codegen headers: that
// file takes several minutes and gigabytes of memory to compile (build it alone, -j1).
#pragma once

#include <benchmark/benchmark.h>

#include <memory>
#include <string>

#include "pinocchio_side.hpp"

namespace rpr_bench {

/// The generated RNEA, ABA and CRBA of one scheme's Pinocchio model. Opaque outside
/// bench/pinocchio_codegen_bench.cpp.
struct PinocchioCodegenCase;

/// Records RNEA, ABA and CRBA on the model of \p c (ABA and CRBA in Convention::LOCAL), generates their C code,
/// compiles it as Pinocchio's code generators do by default (gcc -Ofast, CodeGenBase::compileLib) into a shared library
/// in the build tree (RPR_BENCH_CODEGEN_DIR, bench/pinocchio_codegen/: the C sources stay there, the library is removed
/// once loaded), loads it, and checks the three generated functions against plain Pinocchio (pinocchio_evaluate) on
/// every state of \p c. Aborts the program if the code
/// cannot be generated, compiled or loaded, or if a result differs by more than 1e-9 relative; records the differences
/// in the run's context ("check_pinocchio_codegen_vs_pinocchio_schemeN").
std::shared_ptr<PinocchioCodegenCase> make_pinocchio_codegen_case(const std::shared_ptr<PinocchioCase>& c);

/// Registers "pinocchio_codegen/<algorithm>/scheme<N>", algorithm "rnea", "aba" or "crba", with the friction handled
/// as in the plain Pinocchio benchmarks. Returns the registered benchmark.
benchmark::internal::Benchmark* register_pinocchio_codegen_benchmark(const std::shared_ptr<PinocchioCodegenCase>& c,
                                                                     const std::string& algorithm);

/// How the generated code is compiled: the compiler and its flags, for the run's context.
std::string pinocchio_codegen_compiler();

}  // namespace rpr_bench
