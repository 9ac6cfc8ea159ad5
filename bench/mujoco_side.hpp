// The MuJoCo half of rpr_bench (built with -DRPR_BENCH_MUJOCO=ON): MuJoCo's RK4 on the free-motion case
// (bench/simulation_cases.hpp), against the reference final states of bench/simulation_bench.cpp. Only
// bench/mujoco_bench.cpp includes mujoco.h.
#pragma once

#include <functional>
#include <string>

#include <benchmark/benchmark.h>

#include "simulation_side.hpp"

namespace rpr_bench {

/// Registers "mujoco/rk4_free_motion/scheme<N>/err<tag>": MuJoCo's RK4 over the free-motion case of scheme N with
/// the largest step (dividing the duration evenly) whose final-state error against \p reference's is <= \p target.
/// The first call for a scheme builds its MuJoCo model (bench/mujoco_models.hpp) and checks that MuJoCo's qacc equals
/// rpr's forward dynamics on 1024 random states and torques (aborts the program if not, relative limit 1e-9).
benchmark::internal::Benchmark* register_mujoco_free_motion(int scheme, double target, const std::string& tag,
                                                            std::function<CaseRunner&()> reference);

/// mj_versionString() of the library linked.
std::string mujoco_version();

}  // namespace rpr_bench
