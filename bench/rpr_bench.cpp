// rpr_bench: per-call cost of rpr's dynamics on the realistic example models (rpr::example_parameters(N)), and,
// when built with -DRPR_BENCH_PINOCCHIO=ON, of Pinocchio's RNEA, ABA, CRBA and the derivatives of RNEA and ABA on
// identical models (bench/pinocchio_bench.cpp), after a start-up check that both libraries give the same results.
//
// Benchmarks (N = 1, 2, 3):
//   rpr/inverse_dynamics/schemeN             inverse_dynamics(q, qd, qdd), friction included (exact sgn)
//   rpr/forward_dynamics/schemeN             forward_dynamics(q, qd, tau), friction included (exact sgn)
//   rpr/mass_matrix/schemeN                  mass_matrix(q), rotor inertia included, full symmetric 3x3
//   rpr/coriolis_matrix/schemeN              coriolis_matrix(q, qd), Christoffel form
//   rpr/gravity/schemeN                      gravity_torque(q)
//   rpr/kinematics/schemeN                   link_kinematics(q, qd, qdd): positions, velocities, accelerations of the
//                                            three centres of mass, angular velocities and accelerations of the links
//   rpr/inverse_dynamics_trajectory/schemeN  inverse dynamics along a 100 000-sample trajectory, keeping the peak
//                                            and the sum of squares of every joint force (drive sizing); items = states
//   rpr/inverse_dynamics_derivatives/schemeN inverse_dynamics_derivatives(q, qd, qdd): d tau/d q, d tau/d qd, M
//   rpr/forward_dynamics_derivatives/schemeN forward_dynamics_derivatives(q, qd, tau): d qdd/d q, d qdd/d qd, M^-1
//   pinocchio/{rnea,aba,crba}/schemeN        see bench/pinocchio_bench.cpp
//   pinocchio/{rnea,aba}_derivatives/schemeN computeRNEADerivatives, computeABADerivatives; ditto
//   rpr/batch_{inverse,forward}_dynamics/..., rpr/scalar_loop_{inverse,forward}_dynamics/...
//                                            batches of 10 000 states against the per-state loop; items = states;
//                                            see bench/batch_bench.cpp
//   rpr/simulation/..., rpr/free_motion/..., mujoco/rk4_free_motion/...
//                                            simulations (with SUNDIALS; MuJoCo with -DRPR_BENCH_MUJOCO=ON), see
//                                            bench/simulation_bench.cpp
// Every per-call loop cycles through a table of random states (bench/bench_states.hpp: RPR_BENCH_STATES, 1024 by
// default); results go to DoNotOptimize.
// docs/benchmarks.md has the figures and how to reproduce them; tools/bench_ratios.py makes the ratio table.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include <rpr/rpr.hpp>

#include "batch_side.hpp"
#include "bench_states.hpp"
#ifdef RPR_BENCH_PINOCCHIO
#include "pinocchio_side.hpp"
#endif
#ifdef RPR_BENCH_SIMULATION
#include "simulation_side.hpp"
#endif
#ifdef RPR_BENCH_MUJOCO
#include "mujoco_side.hpp"
#endif

#ifndef RPR_BENCH_BUILD_FLAGS
#define RPR_BENCH_BUILD_FLAGS "unknown"
#endif
#ifndef RPR_BENCH_COMPILER
#define RPR_BENCH_COMPILER __VERSION__
#endif

namespace {

using rpr_bench::kStates;
using rpr_bench::State;

/// The model of scheme N and its state table. tau of state i is the inverse dynamics at state i with the
/// acceleration of state i + kStates/2, so that forward dynamics sees forces the arm would really get.
template <int N> struct Case {
  rpr::Parametersd parameters;
  rpr::Model<double, N> model;
  std::vector<State> states;

  Case() : parameters(rpr::example_parameters(N)), model(parameters), states(rpr_bench::random_states(N)) {
    for (std::size_t i = 0; i < kStates; ++i) {
      const State& other = states[(i + kStates / 2) % kStates];
      states[i].tau = rpr::inverse_dynamics(model, states[i].q, states[i].qd, other.qdd);
    }
  }
};

/// Google Benchmark's repetitions report mean, median and stddev; the minimum is added, the figure least disturbed
/// by other processes on a shared machine.
double minimum(const std::vector<double>& v) { return *std::min_element(v.begin(), v.end()); }

benchmark::internal::Benchmark* with_stats(benchmark::internal::Benchmark* b) {
  return b->ComputeStatistics("min", minimum)->Unit(benchmark::kNanosecond);
}

/// The timed loop shared by the per-call benchmarks: f(state) on a new state every iteration.
template <typename F> void cycle(benchmark::State& st, const std::vector<State>& states, F f) {
  std::size_t i = 0;
  for (auto _ : st) {
    auto result = f(states[i]);
    benchmark::DoNotOptimize(result);
    i = (i + 1) & (kStates - 1);
  }
}

template <typename F> benchmark::internal::Benchmark* add(const std::string& name, const std::vector<State>& s, F f) {
  return with_stats(
      benchmark::RegisterBenchmark(name.c_str(), [&s, f](benchmark::State& st) { cycle(st, s, f); }));
}

const rpr_bench::Trajectory& trajectory() {
  static const rpr_bench::Trajectory t = rpr_bench::drive_sizing_trajectory();
  return t;
}

template <int N> void trajectory_loop(benchmark::State& st, const rpr::Model<double, N>& model) {
  const rpr_bench::Trajectory& t = trajectory();
  for (auto _ : st) {
    rpr::Vector3d peak = rpr::Vector3d::Zero(), sum_sq = rpr::Vector3d::Zero();
    for (std::size_t k = 0; k < rpr_bench::kTrajectorySamples; ++k) {
      const rpr::Vector3d tau = rpr::inverse_dynamics(model, t.q[k], t.qd[k], t.qdd[k]);
      peak = peak.cwiseMax(tau.cwiseAbs());
      sum_sq += tau.cwiseProduct(tau);
    }
    benchmark::DoNotOptimize(peak);
    benchmark::DoNotOptimize(sum_sq);
  }
  st.SetItemsProcessed(static_cast<int64_t>(st.iterations()) * static_cast<int64_t>(rpr_bench::kTrajectorySamples));
}

/// Largest difference relative to the size of the reference, max |a - b| / max |b|.
template <typename A, typename B> double relative(const A& a, const B& b) {
  return (a - b).cwiseAbs().maxCoeff() / std::max(1e-300, b.cwiseAbs().maxCoeff());
}

#ifdef RPR_BENCH_PINOCCHIO
/// Records one line of the start-up check in the run's context under \p key, or aborts the program if a difference
/// exceeds the limit.
void record_check(const std::string& key, int scheme, double worst, const char* line) {
  if (!(worst <= 1e-9)) {
    std::fprintf(stderr, "rpr_bench: rpr and Pinocchio disagree on scheme %d (%s, limit 1e-9): %s\n", scheme,
                 key.c_str(), line);
    std::exit(EXIT_FAILURE);
  }
  benchmark::AddCustomContext(key, line);
}

/// Start-up check: both libraries on every state of the table, the dynamics and their derivatives; each difference
/// relative to the size of Pinocchio's result (max |a - b| / max |b|, one vector or matrix at a time).
template <int N>
void check_against_pinocchio(const rpr::Model<double, N>& m, const std::vector<State>& s,
                             const rpr_bench::PinocchioCase& pin) {
  const std::vector<rpr_bench::PinocchioResult> ref = rpr_bench::pinocchio_evaluate(pin);
  double tau = 0, qdd = 0, M = 0;
  double id_q = 0, id_qd = 0, id_qdd = 0, fd_q = 0, fd_qd = 0, fd_tau = 0;
  for (std::size_t i = 0; i < kStates; ++i) {
    const rpr_bench::PinocchioResult& r = ref[i];
    tau = std::max(tau, relative(rpr::inverse_dynamics(m, s[i].q, s[i].qd, s[i].qdd), r.tau));
    qdd = std::max(qdd, relative(rpr::forward_dynamics(m, s[i].q, s[i].qd, s[i].tau), r.qdd));
    M = std::max(M, relative(rpr::mass_matrix(m, s[i].q), r.M));
    const rpr::DynamicsDerivatives<double> id = rpr::inverse_dynamics_derivatives(m, s[i].q, s[i].qd, s[i].qdd);
    id_q = std::max(id_q, relative(id.d_dq, r.dtau_dq));
    id_qd = std::max(id_qd, relative(id.d_dqd, r.dtau_dqd));
    id_qdd = std::max(id_qdd, relative(id.d_dthird, r.dtau_dqdd));
    const rpr::DynamicsDerivatives<double> fd = rpr::forward_dynamics_derivatives(m, s[i].q, s[i].qd, s[i].tau);
    fd_q = std::max(fd_q, relative(fd.d_dq, r.dqdd_dq));
    fd_qd = std::max(fd_qd, relative(fd.d_dqd, r.dqdd_dqd));
    fd_tau = std::max(fd_tau, relative(fd.d_dthird, r.dqdd_dtau));
  }
  char line[300];
  std::snprintf(line, sizeof line, "max relative difference over %zu states: tau %.1e, qdd %.1e, M %.1e", kStates, tau,
                qdd, M);
  record_check("check_rpr_vs_pinocchio_scheme" + std::to_string(N), N, std::max({tau, qdd, M}), line);
  std::snprintf(line, sizeof line,
                "max relative difference over %zu states: d tau/d q %.1e, d tau/d qd %.1e, M %.1e; d qdd/d q %.1e, "
                "d qdd/d qd %.1e, M^-1 %.1e",
                kStates, id_q, id_qd, id_qdd, fd_q, fd_qd, fd_tau);
  record_check("check_rpr_vs_pinocchio_derivatives_scheme" + std::to_string(N), N,
               std::max({id_q, id_qd, id_qdd, fd_q, fd_qd, fd_tau}), line);
}
#endif

template <int N> void register_scheme() {
  static const Case<N> c;  // lives as long as the benchmarks
  const auto& m = c.model;
  const std::vector<State>& s = c.states;
  const std::string scheme = "/scheme" + std::to_string(N);
#ifdef RPR_BENCH_PINOCCHIO
  const std::shared_ptr<rpr_bench::PinocchioCase> pin = rpr_bench::make_pinocchio_case(N, c.parameters, s);
  check_against_pinocchio(m, s, *pin);
#endif
  // Pairs that are compared run next to each other, so that a change of load on the machine affects both alike.
  add("rpr/inverse_dynamics" + scheme, s, [&m](const State& x) { return rpr::inverse_dynamics(m, x.q, x.qd, x.qdd); });
#ifdef RPR_BENCH_PINOCCHIO
  with_stats(rpr_bench::register_pinocchio_benchmark(pin, "rnea"));
#endif
  add("rpr/forward_dynamics" + scheme, s, [&m](const State& x) { return rpr::forward_dynamics(m, x.q, x.qd, x.tau); });
#ifdef RPR_BENCH_PINOCCHIO
  with_stats(rpr_bench::register_pinocchio_benchmark(pin, "aba"));
#endif
  add("rpr/mass_matrix" + scheme, s, [&m](const State& x) { return rpr::mass_matrix(m, x.q); });
#ifdef RPR_BENCH_PINOCCHIO
  with_stats(rpr_bench::register_pinocchio_benchmark(pin, "crba"));
#endif
  add("rpr/inverse_dynamics_derivatives" + scheme, s,
      [&m](const State& x) { return rpr::inverse_dynamics_derivatives(m, x.q, x.qd, x.qdd); });
#ifdef RPR_BENCH_PINOCCHIO
  with_stats(rpr_bench::register_pinocchio_benchmark(pin, "rnea_derivatives"));
#endif
  add("rpr/forward_dynamics_derivatives" + scheme, s,
      [&m](const State& x) { return rpr::forward_dynamics_derivatives(m, x.q, x.qd, x.tau); });
#ifdef RPR_BENCH_PINOCCHIO
  with_stats(rpr_bench::register_pinocchio_benchmark(pin, "aba_derivatives"));
#endif
  add("rpr/coriolis_matrix" + scheme, s, [&m](const State& x) { return rpr::coriolis_matrix(m, x.q, x.qd); });
  add("rpr/gravity" + scheme, s, [&m](const State& x) { return rpr::gravity_torque(m, x.q); });
  add("rpr/kinematics" + scheme, s, [&m](const State& x) { return rpr::link_kinematics(m, x.q, x.qd, x.qdd); });
  with_stats(benchmark::RegisterBenchmark(("rpr/inverse_dynamics_trajectory" + scheme).c_str(),
                                          [&m](benchmark::State& st) { trajectory_loop<N>(st, m); }))
      ->Unit(benchmark::kMillisecond);
}

std::string load_average() {
  std::ifstream in("/proc/loadavg");
  std::string one, five, fifteen;
  if (!(in >> one >> five >> fifteen)) return "unknown";
  return one + " " + five + " " + fifteen;
}

}  // namespace

int main(int argc, char** argv) {
  // A short default (0.1 s per benchmark and repetition) keeps a full run, 5 repetitions, well under a minute;
  // a --benchmark_min_time given on the command line comes later and wins.
  static char default_min_time[] = "--benchmark_min_time=0.1";
  std::vector<char*> args{argv[0], default_min_time};
  for (int i = 1; i < argc; ++i) args.push_back(argv[i]);
  int n = static_cast<int>(args.size());
  benchmark::Initialize(&n, args.data());
  if (benchmark::ReportUnrecognizedArguments(n, args.data())) return EXIT_FAILURE;

  benchmark::AddCustomContext("load_average_at_start", load_average());
  benchmark::AddCustomContext("compiler", RPR_BENCH_COMPILER);
  benchmark::AddCustomContext("build_flags", RPR_BENCH_BUILD_FLAGS);
#ifdef RPR_BENCH_PINOCCHIO
  benchmark::AddCustomContext("pinocchio_version", rpr_bench::pinocchio_version());
#endif
  register_scheme<1>();
  register_scheme<2>();
  register_scheme<3>();
  for (benchmark::internal::Benchmark* b : rpr_bench::register_batch_benchmarks()) with_stats(b);
#ifdef RPR_BENCH_MUJOCO
  benchmark::AddCustomContext("mujoco_version", rpr_bench::mujoco_version());
#endif
#ifdef RPR_BENCH_SIMULATION
  for (int scheme = 1; scheme <= 3; ++scheme) rpr_bench::register_simulation_benchmarks(scheme);
#endif
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  std::fprintf(stderr, "load average at the end: %s\n", load_average().c_str());
  return EXIT_SUCCESS;
}
