// The simulation half of rpr_bench (built when SUNDIALS is found): rpr's Simulator on the cases of
// bench/simulation_cases.hpp, the settings that reach a given final-state error, and the reference final states.
// bench/mujoco_bench.cpp (built with -DRPR_BENCH_MUJOCO=ON) measures MuJoCo against the same references.
#pragma once

#include <functional>
#include <memory>
#include <string>

#include <rpr/rpr.hpp>
#include <rpr/simulation.hpp>

#include "simulation_cases.hpp"

namespace rpr_bench {

/// One way of running rpr's simulator: the integrator and its tolerances (CVODE) or its number of steps over the
/// case's duration (RK4, fixed_step = duration / steps).
struct Setting {
  rpr::Integrator integrator = rpr::Integrator::cvode_adams;
  double rtol = 1e-8;
  long steps = 0;
  double atol = 0;  ///< CVODE: atol of every component; 0: atol = rtol
  std::string describe(double duration) const;
};

/// A simulator of one case (scheme, parameters, initial state, motor torques), type-erased over the scheme.
class CaseRunner {
 public:
  virtual ~CaseRunner() = default;
  /// Applies \p s (validated; CVODE memory rebuilt only on a change of method).
  virtual void set(const Setting& s) = 0;
  /// One run over the whole case with the current setting, sampled at the start and the end only; allocates
  /// nothing after the first run. Throws rpr::SimulationError when the run fails.
  virtual const rpr::SimulationResult& run() = 0;
  /// Final-state error of one run with \p s against the reference (infinity when the run fails).
  double error(const Setting& s);
  double duration() const { return duration_; }
  rpr::Vector3d q_ref, qd_ref;  ///< the reference final state, set by the factories below

 protected:
  double duration_ = 0;
};

/// The free-motion case of scheme N with its reference final state: CVODE Adams at rtol 1e-15, atol
/// 1e-17 (rpr's tightest run), cross-checked at construction against RK4 with 100 000 steps (abort if they differ by
/// more than 1e-11).
std::unique_ptr<CaseRunner> make_free_motion_runner(int scheme);

/// The tracking case of scheme N, reference as for free motion (RK4 with 1 000 000 steps).
std::unique_ptr<CaseRunner> make_tracking_runner(int scheme);

/// The fewest RK4 steps n with error_of_steps(n) <= target, by doubling from 8 and bisection (the error of RK4
/// falls with the number of steps); 0 if 2^26 steps do not reach it.
long smallest_rk4_steps(const std::function<double(long)>& error_of_steps, double target);

/// Registers the simulation benchmarks of scheme N: rpr/simulation/... (tracking) and rpr/free_motion/...,
/// and, when built with -DRPR_BENCH_MUJOCO=ON, mujoco/rk4_free_motion/... next to the latter.
void register_simulation_benchmarks(int scheme);

}  // namespace rpr_bench
