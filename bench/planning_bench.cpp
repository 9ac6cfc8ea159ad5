// The planning benchmarks of rpr_bench: rpr::time_optimal_parameterization along the not-a-knot spline through four
// joint waypoints, on the example arm of each scheme with its drives (torque, speed, voltage) and joint limits.
//
// Benchmarks (N = 1, 2, 3):
//   rpr/time_optimal_1000/schemeN       K = 1000 grid points, the pointwise limits: the passes, the rounds of the
//                                        square-root terms and the check of every sample (dt = 1 ms)
//   rpr/time_optimal_1000_cycle/schemeN the same with the cycle's checks (a uniform slowing where they need it)
//   rpr/time_optimal_100000/scheme1     K = 100 000 grid points; the counter grid_bytes is the memory of the grid
//   rpr/time_optimal_toppra_problem/schemeN  the problem python/examples/time_optimal_vs_toppra.py states to both rpr
//                                        and toppra (joint velocity, acceleration and torque limits, Coulomb
//                                        friction, 1000 grid points), without the cycle's checks
// items_per_second = grid points per second.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <rpr/rpr.hpp>
#include <string>
#include <vector>

#include "planning_side.hpp"

namespace rpr_bench {

namespace {

std::vector<rpr::Vector3d> bench_waypoints() {
  return {rpr::Vector3d(-0.6, 0.2, -0.9), rpr::Vector3d(0.1, 0.45, -0.2), rpr::Vector3d(0.8, 0.35, 0.7),
          rpr::Vector3d(1.2, 0.6, 1.1)};
}

template <int N> void time_optimal(benchmark::State& state, int gridpoints, bool cycle_checks) {
  const rpr::Model<double, N> model(rpr::example_parameters(N));
  const rpr::CubicSplinePath path(bench_waypoints());
  rpr::TimeOptimalOptions options;
  options.gridpoints = gridpoints;
  options.cycle_checks = cycle_checks;
  std::size_t grid_bytes = 0;
  for (auto _ : state) {
    const rpr::TimeOptimalResult r = rpr::time_optimal_parameterization(model, path, options);
    benchmark::DoNotOptimize(r.duration);
    grid_bytes = r.grid_bytes;
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * gridpoints);
  state.counters["grid_bytes"] = static_cast<double>(grid_bytes);
}

/// The problem of python/examples/time_optimal_vs_toppra.py: the example arm's links and rotor inertias, drives
/// that state a plain joint-torque bound (efficiency 1, peak motor torque tau_max / |n|, Coulomb friction only) and
/// joint velocity and acceleration limits, along its four waypoints.
template <int N> void time_optimal_toppra_problem(benchmark::State& state) {
  rpr::Parametersd p = rpr::example_parameters(N);
  const double tau_max[3] = {60.0, 250.0, 15.0}, coulomb[3] = {0.02, 0.01, 0.01};
  const double velocity[3] = {2.0, 0.8, 3.0}, acceleration[3] = {8.0, 4.0, 12.0};
  for (int j = 0; j < 3; ++j) {
    const rpr::Drived& d = p.drives[static_cast<std::size_t>(j)];
    rpr::MotorRating motor;
    motor.peak_torque = tau_max[j] / std::abs(d.gear_ratio);
    p.drives[static_cast<std::size_t>(j)] = rpr::Drived()
                                                .with_gear_ratio(d.gear_ratio)
                                                .with_rotor_inertia(d.rotor_inertia)
                                                .with_coulomb(coulomb[j])
                                                .with_motor(motor);
    rpr::JointLimit& l = p.limits[static_cast<std::size_t>(j)];
    l = l.with_velocity(velocity[j]).with_acceleration(acceleration[j]);
  }
  const rpr::Model<double, N> model(p);
  const rpr::CubicSplinePath path({rpr::Vector3d(-0.6, 0.25, -0.8), rpr::Vector3d(0.2, 0.5, 0.3),
                                   rpr::Vector3d(0.9, 0.35, 1.1), rpr::Vector3d(1.3, 0.6, 0.2)});
  rpr::TimeOptimalOptions options;
  options.cycle_checks = false;
  for (auto _ : state) {
    const rpr::TimeOptimalResult r = rpr::time_optimal_parameterization(model, path, options);
    benchmark::DoNotOptimize(r.duration);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * options.gridpoints);
}

template <int N> void register_scheme(std::vector<benchmark::internal::Benchmark*>& out) {
  const std::string scheme = "/scheme" + std::to_string(N);
  out.push_back(benchmark::RegisterBenchmark(("rpr/time_optimal_1000" + scheme).c_str(),
                                             [](benchmark::State& s) { time_optimal<N>(s, 1000, false); }));
  out.push_back(benchmark::RegisterBenchmark(("rpr/time_optimal_1000_cycle" + scheme).c_str(),
                                             [](benchmark::State& s) { time_optimal<N>(s, 1000, true); }));
  out.push_back(benchmark::RegisterBenchmark(("rpr/time_optimal_toppra_problem" + scheme).c_str(),
                                             [](benchmark::State& s) { time_optimal_toppra_problem<N>(s); }));
}

}  // namespace

std::vector<benchmark::internal::Benchmark*> register_planning_benchmarks() {
  std::vector<benchmark::internal::Benchmark*> out;
  rpr::for_each_scheme([&](auto n) { register_scheme<decltype(n)::value>(out); });
  out.push_back(benchmark::RegisterBenchmark("rpr/time_optimal_100000/scheme1", [](benchmark::State& s) {
    time_optimal<1>(s, 100000, false);
  }));
  return out;
}

}  // namespace rpr_bench
