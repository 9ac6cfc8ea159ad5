// rpr loads: joint-side generalized forces, motor torques, motor speeds and power along a motion, and the per-drive
// figures for choosing motors and gearboxes (docs/tool.md, "rpr loads").
#include <cmath>
#include <cstdio>
#include <memory>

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

void print_summary(const LoadsTable& loads, const Trajectory& traj, const std::string& model_name,
                   const std::string& traj_name) {
  std::printf("rpr loads: %s, %s: %zu samples, t = %s .. %s s (velocities and accelerations %s)\n", model_name.c_str(),
              traj_name.c_str(), traj.size(), format_g(traj.t.front()).c_str(), format_g(traj.t.back()).c_str(),
              traj.derived ? "derived by a not-a-knot cubic spline of q" : "as given");
  const DriveSummary s = summarize(loads);
  std::printf("%-6s %14s %8s %12s %14s %10s %12s %8s\n", "drive", "peak |M_D|", "at t", "RMS M_D", "peak |n qd|",
              "", "peak |P|", "at t");
  std::printf("%-6s %14s %8s %12s %14s %10s %12s %8s\n", "", "[N m]", "[s]", "[N m]", "[rad/s]", "[rpm]", "[W]", "[s]");
  for (int j = 0; j < 3; ++j)
    std::printf("%-6d %14.6g %8.4g %12.6g %14.6g %10.6g %12.6g %8.4g\n", j + 1, s.peak_torque(j), s.peak_torque_t(j),
                s.rms_torque(j), s.peak_speed(j), s.peak_speed(j) * 60.0 / (2.0 * 3.14159265358979323846),
                s.peak_power(j), s.peak_power_t(j));
  std::printf("RMS over time by the trapezoidal rule: sqrt(integral of M_D^2 dt / duration).\n");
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
  cmd->callback([&action, opt]() {
    action = [opt]() {
      if (!opt->model.given()) throw UsageError("--model FILE or --scheme N is required");
      const ModelDescription m = opt->model.load();
      const Trajectory traj = read_trajectory_csv(opt->trajectory);
      const LoadsTable loads = compute_loads(
          m, traj, opt->friction == "smooth" ? rpr::FrictionSign::smooth : rpr::FrictionSign::exact);
      if (!opt->out.empty()) {
        AtomicOutput out(opt->out);
        write_loads_csv(out.file(), loads);
        out.commit();
      }
      const std::string model_name =
          opt->model.file.empty() ? "built-in model of scheme " + std::to_string(m.scheme)
                                  : opt->model.file + " (scheme " + std::to_string(m.scheme) + ")";
      print_summary(loads, traj, model_name + (opt->friction == "smooth" ? ", smooth friction sign" : ""),
                    opt->trajectory);
      return 0;
    };
  });
}

}  // namespace rpr_tool
