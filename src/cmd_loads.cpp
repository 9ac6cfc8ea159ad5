// rpr loads: joint-side generalized forces, motor torques, motor speeds and power along a motion, and the per-drive
// figures for choosing motors and gearboxes (docs/tool.md, "rpr loads").
#include <cmath>
#include <cstdio>
#include <memory>
#include <stdexcept>

#include "cli_common.hpp"
#include "loads.hpp"
#include "trajectory.hpp"

namespace rpr_tool {

namespace {

struct LoadsOptions {
  ModelChoice model;
  std::string trajectory;
  std::string out;
  std::string friction = "exact";
};

/// A speed in rad/s in revolutions per minute.
double rpm(double rad_per_s) { return rad_per_s * 60.0 / (2.0 * 3.14159265358979323846); }

/// The summary's figures, checked to be finite before anything is written; "rpm" overflows first.
void check_summary(const DriveSummary& s, const std::string& traj_name) {
  for (int j = 0; j < 3; ++j) {
    if (!std::isfinite(rpm(s.peak_speed(j))))
      throw InputError(traj_name + ": drive " + std::to_string(j + 1) + ": the peak motor speed in rpm overflows (" +
                       format_g(s.peak_speed(j)) + " rad/s)");
    if (!std::isfinite(s.rms_torque(j)))
      throw InputError(traj_name + ": drive " + std::to_string(j + 1) + ": the RMS motor torque is not finite");
  }
}

void print_summary(const DriveSummary& s, const LoadsSummary& sums, bool derived, const std::string& model_name,
                   const std::string& traj_name) {
  std::printf("rpr loads: %s, %s: %zu samples, t = %s .. %s s (velocities and accelerations %s)\n", model_name.c_str(),
              traj_name.c_str(), sums.count(), format_g(sums.first_t()).c_str(), format_g(sums.last_t()).c_str(),
              derived ? "derived by a not-a-knot cubic spline of q" : "as given");
  std::printf("%-6s %14s %8s %12s %14s %10s %12s %8s\n", "drive", "peak |M_D|", "at t", "RMS M_D", "peak |n qd|", "",
              "peak |P|", "at t");
  std::printf("%-6s %14s %8s %12s %14s %10s %12s %8s\n", "", "[N m]", "[s]", "[N m]", "[rad/s]", "[rpm]", "[W]", "[s]");
  for (int j = 0; j < 3; ++j)
    std::printf("%-6d %14.6g %8.4g %12.6g %14.6g %10.6g %12.6g %8.4g\n", j + 1, s.peak_torque(j), s.peak_torque_t(j),
                s.rms_torque(j), s.peak_speed(j), rpm(s.peak_speed(j)), s.peak_power(j), s.peak_power_t(j));
  std::printf("RMS over time by the trapezoidal rule: sqrt(integral of M_D^2 dt / duration).\n");
}

/// rpr loads: stream the trajectory through the loads into the summary and, with --out, the CSV; the summary is
/// checked before the CSV is put in place.
int run(const LoadsOptions& o) {
  if (!o.model.given()) throw UsageError("--model FILE or --scheme N is required");
  const ModelDescription m = o.model.load();
  TrajectoryReader reader(o.trajectory);
  // The output is created at the first sample, so that a trajectory without samples is reported as such.
  std::unique_ptr<AtomicOutput> out;
  std::unique_ptr<LoadsWriter> writer;
  LoadsSummary sums;
  for_each_load(m, reader, o.friction == "smooth" ? rpr::FrictionSign::smooth : rpr::FrictionSign::exact,
                [&](const TrajectorySample& s, const LoadSample& l) {
                  try {
                    sums.add(l);
                  } catch (const std::overflow_error& e) {
                    throw InputError(sample_location(reader.path(), s) + ": " + e.what());
                  }
                  if (o.out.empty()) return;
                  if (!writer) {
                    out = std::make_unique<AtomicOutput>(o.out);
                    writer = std::make_unique<LoadsWriter>(out->file());
                  }
                  writer->write(l);
                });
  const DriveSummary summary = sums.finish();
  check_summary(summary, o.trajectory);
  if (out) out->commit();
  const std::string model_name = o.model.file.empty() ? "built-in model of scheme " + std::to_string(m.scheme)
                                                      : o.model.file + " (scheme " + std::to_string(m.scheme) + ")";
  print_summary(summary, sums, reader.derived(), model_name + (o.friction == "smooth" ? ", smooth friction sign" : ""),
                o.trajectory);
  return 0;
}

}  // namespace

void add_loads_command(CLI::App& app, Action& action) {
  auto opt = std::make_shared<LoadsOptions>();
  CLI::App* cmd = app.add_subcommand(
      "loads",
      "Drive loads along a motion: joint-side forces tau and motor torques M_D = tau / n by inverse dynamics (exact "
      "friction sign), motor speeds n qd and power; prints peak and RMS motor torque, peak motor speed and power "
      "per drive");
  opt->model.add_to(*cmd);
  cmd->add_option("--trajectory", opt->trajectory,
                  "Trajectory CSV: t,q1,q2,q3,dq1,dq2,dq3,ddq1,ddq2,ddq3, or t,q1,q2,q3 (derivatives derived)")
      ->required();
  cmd->add_option("--out", opt->out,
                  "Write t,tau1,tau2,tau3,motor1,motor2,motor3,speed1,speed2,speed3,power1,power2,power3 here (CSV)");
  cmd->add_option("--friction", opt->friction,
                  "Coulomb friction sign: exact (default, sgn 0 = 0) or smooth (as rpr simulate: v / sqrt(v^2 + "
                  "v_eps^2), v_eps the model's friction_regularisation)")
      ->check(CLI::IsMember({"exact", "smooth"}));
  cmd->callback([&action, opt]() { action = [opt]() { return run(*opt); }; });
}

}  // namespace rpr_tool
