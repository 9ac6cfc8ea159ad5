// The drive selection benchmark of rpr_bench: rpr::select_drives on generated catalogs (test data, not real parts:
// motors of growing torque and mass, rotary gears of five ratio families, screws; every pair compatible) for the
// example arm of scheme 1 on one rest-to-rest motion of 2000 samples; the exact lightest design with its Pareto front.
//
// Benchmarks:
//   rpr/select_drives/100x60       100 motors, 50 rotary gears, 10 screws
//   rpr/select_drives/200x120      200 motors, 100 rotary gears, 20 screws
//   rpr/select_drives/1000x300     1000 motors, 250 rotary gears, 50 screws
//   rpr/select_drives/1000x300/lightest  the same, the five lightest designs without the Pareto front
// counters: designs (every design the catalogs allow), designs_per_second (that number over the time of one
// selection), joint_checks (one joint's checks over the motion, each), best_mass_kg
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>
#include <rpr/rpr.hpp>
#include <vector>

namespace rpr_bench {

namespace {

/// Deterministic generated parts: sizes spread log-uniformly, the heavier the stronger.
rpr::Catalog generated_catalog(int motors, int rotary, int screws) {
  rpr::Catalog c;
  for (int k = 0; k < motors; ++k) {
    const double x = static_cast<double>(k) / (motors - 1);  // 0 .. 1
    const double wobble = 1 + 0.15 * std::sin(37.0 * k);     // parts of one size differ
    rpr::MotorPart m;
    m.key = "GM_" + std::to_string(k);
    m.max_cont_torque = 0.03 * std::pow(200.0, x) * wobble;
    m.max_int_torque = 3 * *m.max_cont_torque;
    m.mass = 0.1 + 1.6 * std::pow(*m.max_cont_torque, 0.8) / wobble;
    m.inertia = 2e-6 * std::pow(200.0, 1.2 * x);
    m.max_int_speed = 1200 - 600 * x;
    m.torque_constant = 0.02 + 0.1 * x;
    m.resistance = 2.0 - 1.5 * x;
    m.voltage = 48;
    m.rth1 = 5 - 3 * x;
    m.rth2 = 4 - 2 * x;
    m.thermal_time_constant = 20 + 60 * x;
    m.max_temperature = 125;
    c.motors.push_back(m);
  }
  for (int k = 0; k < rotary; ++k) {
    const double x = static_cast<double>(k % 50) / 49.0;
    rpr::GearboxPart g;
    g.key = "GG_" + std::to_string(k);
    g.type = "planetary";
    g.ratio = 20 + 30 * (k / 50);  // five ratio families, 20 .. 140
    g.max_cont_torque = 5 * std::pow(60.0, x);
    g.max_int_torque = 2.5 * *g.max_cont_torque;
    g.mass = 0.2 + 0.05 * *g.max_cont_torque;
    g.inertia = 1e-6 * (1 + 30 * x);
    g.efficiency = 0.85;
    g.max_input_speed = 700;
    c.gearboxes.push_back(g);
  }
  for (int k = 0; k < screws; ++k) {
    const double x = static_cast<double>(k) / (screws - 1);
    rpr::GearboxPart g;
    g.key = "GS_" + std::to_string(k);
    g.type = "screw";
    g.kind = rpr::TransmissionKind::linear;
    g.ratio = 300 + 2000 * x;
    g.max_int_torque = 2000 + 20000 * x;
    g.mass = 0.8 + 2 * x;
    g.inertia = 1e-5 * (1 + 10 * x);
    g.efficiency = 0.85;
    g.max_input_speed = 600;
    c.gearboxes.push_back(g);
  }
  return c;
}

/// Rest to rest between two points of the example arm's ranges, a quintic in 2.5 s, 2000 samples.
std::vector<rpr::MotionSample> bench_motion() {
  const rpr::Vector3d a(-0.8, 0.2, -0.9), b(1.0, 0.6, 1.0);
  const double T = 2.5;
  std::vector<rpr::MotionSample> out;
  for (int i = 0; i < 2000; ++i) {
    const double s = static_cast<double>(i) / 1999.0;
    const double p = s * s * s * (10 - 15 * s + 6 * s * s), v = 30 * s * s * (1 - s) * (1 - s) / T,
                 acc = 60 * s * (1 - s) * (1 - 2 * s) / (T * T);
    rpr::MotionSample m;
    m.t = s * T;
    m.q = a + p * (b - a);
    m.qd = v * (b - a);
    m.qdd = acc * (b - a);
    out.push_back(m);
  }
  return out;
}

void select_drives(benchmark::State& state, int motors, int rotary, int screws, bool pareto = true) {
  const rpr::Catalog catalog = generated_catalog(motors, rotary, screws);
  const rpr::Model1d model(rpr::example_parameters(1));
  const std::vector<std::vector<rpr::MotionSample>> motions{bench_motion()};
  rpr::SelectionOptions options;
  options.pareto = pareto;
  rpr::SelectionResult r;
  for (auto _ : state) {
    r = rpr::select_drives(model, motions, catalog, options);
    benchmark::DoNotOptimize(r.designs.data());
  }
  const double m = motors, g = rotary, s = screws;
  const double designs = (m * g) * (m * s) * (m * g);
  state.counters["designs"] = designs;
  state.counters["designs_per_second"] = benchmark::Counter(designs, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["joint_checks"] = static_cast<double>(r.joint_checks);
  state.counters["best_mass_kg"] = r.designs.empty() ? 0.0 : r.designs.front().mass;
}

}  // namespace

BENCHMARK_CAPTURE(select_drives, 100x60, 100, 50, 10)
    ->Name("rpr/select_drives/100x60")
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);
BENCHMARK_CAPTURE(select_drives, 200x120, 200, 100, 20)
    ->Name("rpr/select_drives/200x120")
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);
BENCHMARK_CAPTURE(select_drives, 1000x300, 1000, 250, 50)
    ->Name("rpr/select_drives/1000x300")
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);
BENCHMARK_CAPTURE(select_drives, 1000x300_lightest, 1000, 250, 50, false)
    ->Name("rpr/select_drives/1000x300/lightest")
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

}  // namespace rpr_bench
