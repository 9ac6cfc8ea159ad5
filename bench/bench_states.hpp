// Inputs of the benchmarks: tables of random states and a smooth trajectory, shared by the rpr and the Pinocchio
// benchmarks so that both libraries see exactly the same numbers.
//
// Every timed loop cycles through a table (index i -> (i + 1) mod size), so the inputs change on every iteration and
// nothing can be constant-folded or hoisted out of the loop; the results go to benchmark::DoNotOptimize.
#pragma once

#include <cmath>
#include <cstddef>
#include <random>
#include <vector>

#include <rpr/core/types.hpp>

namespace rpr_bench {

/// One joint state with an acceleration (inverse dynamics) and a joint-side force (forward dynamics).
struct State {
  rpr::Vector3d q, qd, qdd, tau;
};

/// Size of the random-state tables: a power of two, small enough (96 KiB) to stay in the L2 cache. On a table this
/// short the branch predictor of a recent x86 core learns data-dependent branches (those of glibc's sincos, say)
/// along the repeated sequence; compile with -DRPR_BENCH_STATES=65536 to see branchy code on unpredictable inputs.
#ifndef RPR_BENCH_STATES
#define RPR_BENCH_STATES 1024
#endif
inline constexpr std::size_t kStates = RPR_BENCH_STATES;
static_assert((kStates & (kStates - 1)) == 0 && kStates >= 2, "RPR_BENCH_STATES must be a power of two");

/// Samples of the drive-sizing trajectory.
inline constexpr std::size_t kTrajectorySamples = 100000;

/// kStates random states of scheme \p scheme: q1, q3 in [-pi, pi], q2 in the slide's stroke [0.05, 0.6] m,
/// qd in [-2, 2], qdd in [-5, 5] (rad/s, m/s, ...); fixed seed per scheme. \p tau is left zero for the caller to fill
/// (bench/rpr_bench.cpp: the inverse dynamics of another state's acceleration, so that forward dynamics sees
/// realistic forces).
inline std::vector<State> random_states(int scheme) {
  std::mt19937_64 rng(20190229u + static_cast<unsigned>(scheme));
  const double pi = std::acos(-1.0);
  std::uniform_real_distribution<double> angle(-pi, pi), stroke(0.05, 0.6), vel(-2.0, 2.0), acc(-5.0, 5.0);
  std::vector<State> s(kStates);
  for (State& x : s) {
    x.q = {angle(rng), stroke(rng), angle(rng)};
    x.qd = {vel(rng), vel(rng), vel(rng)};
    x.qdd = {acc(rng), acc(rng), acc(rng)};
    x.tau = rpr::Vector3d::Zero();
  }
  return s;
}

/// The drive-sizing trajectory: 10 s sampled at 10 kHz, each joint a sum of two sines (q2 inside its stroke),
/// with its exact derivatives. Velocities cross zero, so Coulomb friction switches sign along the way.
struct Trajectory {
  std::vector<rpr::Vector3d> q, qd, qdd;
};

inline Trajectory drive_sizing_trajectory() {
  Trajectory t;
  t.q.resize(kTrajectorySamples);
  t.qd.resize(kTrajectorySamples);
  t.qdd.resize(kTrajectorySamples);
  const double dt = 1e-4;
  // q_j = o_j + a_j sin(w_j t) + b_j sin(v_j t + p_j)
  const double o[3] = {0.0, 0.32, 0.2}, a[3] = {2.5, 0.2, 1.2}, w[3] = {0.9, 1.3, 2.1};
  const double b[3] = {0.4, 0.05, 0.3}, v[3] = {4.7, 5.3, 7.9}, p[3] = {0.3, 1.1, 2.0};
  for (std::size_t k = 0; k < kTrajectorySamples; ++k) {
    const double time = dt * static_cast<double>(k);
    for (int j = 0; j < 3; ++j) {
      const double s1 = std::sin(w[j] * time), c1 = std::cos(w[j] * time);
      const double s2 = std::sin(v[j] * time + p[j]), c2 = std::cos(v[j] * time + p[j]);
      t.q[k](j) = o[j] + a[j] * s1 + b[j] * s2;
      t.qd[k](j) = a[j] * w[j] * c1 + b[j] * v[j] * c2;
      t.qdd[k](j) = -a[j] * w[j] * w[j] * s1 - b[j] * v[j] * v[j] * s2;
    }
  }
  return t;
}

}  // namespace rpr_bench
