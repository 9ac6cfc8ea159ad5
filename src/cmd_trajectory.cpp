// rpr trajectory: a smooth point-to-point motion in joint space, between joint targets or gripper positions
// (closed-form inverse kinematics), written as a full trajectory CSV (docs/tool.md, "rpr trajectory").
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "cli_common.hpp"
#include "ik.hpp"
#include "profiles.hpp"
#include "time_optimal.hpp"
#include "trajectory.hpp"

namespace rpr_tool {

namespace {

struct TrajectoryOptions {
  ModelChoice model;
  std::string from, to, from_xyz, to_xyz, vmax, amax, profile = "quintic", out, waypoints, gripper_waypoints,
      phase_plane;
  double duration = 0, dt = 0.01, dwell = 0;
  int gridpoints = 1000;
  bool fastest = false, within_limits = false, time_optimal = false;
  CLI::Option* duration_option = nullptr;
  CLI::Option* dwell_option = nullptr;
  CLI::Option* profile_option = nullptr;
  CLI::Option* gridpoints_option = nullptr;
};

/// rpr trajectory --time-optimal: the options that go with it, then the motion (src/time_optimal.hpp).
int run_time_optimal_command(const TrajectoryOptions& o) {
  if (!o.model.given())
    throw UsageError("--time-optimal needs the model's joint limits and drives: give --model FILE or --scheme N");
  if (o.waypoints.empty() == o.gripper_waypoints.empty())
    throw UsageError("--time-optimal needs one path: --waypoints FILE (columns q1,q2,q3) or --gripper-waypoints FILE "
                     "(columns x,y,z)");
  if (!o.from.empty() || !o.to.empty() || !o.from_xyz.empty() || !o.to_xyz.empty() || o.fastest || !o.vmax.empty() ||
      !o.amax.empty() || o.duration_option->count() > 0 || o.profile_option->count() > 0)
    throw UsageError("--time-optimal takes the path from --waypoints or --gripper-waypoints: it excludes --from, --to, "
                     "--from-xyz, --to-xyz, --profile, --duration, --vmax, --amax and --fastest");
  require_positive_option(o.dt, "--dt");
  require_option_in(o.dwell, 0, kMaxDuration, "--dwell");
  TimeOptimalRequest request;
  request.waypoints = o.waypoints;
  request.gripper_waypoints = o.gripper_waypoints;
  request.out = o.out;
  request.phase_plane = o.phase_plane;
  request.gridpoints = o.gridpoints;
  request.dt = o.dt;
  request.dwell = o.dwell;
  return run_time_optimal(o.model.load(), request);
}

std::string triple(const rpr::Vector3d& v) {
  return "(" + format_g(v(0)) + ", " + format_g(v(1)) + ", " + format_g(v(2)) + ")";
}

/// Where the motion breaks the model's joint limits: one line per joint and limit ("joint 2 reaches 1.875 m/s, 1.875
/// times its velocity limit 1 m/s (limits[1].velocity)"); empty if it keeps them.
std::vector<std::string> broken_limits(const rpr::JointLimits& limits, const rpr::Vector3d& from,
                                       const rpr::Vector3d& to, const PointToPoint& motion) {
  std::vector<std::string> out;
  for (int j = 0; j < 3; ++j) {
    const rpr::JointLimit& l = limits[static_cast<std::size_t>(j)];
    const JointProfile& p = motion.joints[static_cast<std::size_t>(j)];
    const std::string joint = "joint " + std::to_string(j + 1), field = "limits[" + std::to_string(j) + "]";
    auto exceeds = [&](double peak, double limit, const char* what, bool accel) {
      if (peak > limit)
        out.push_back(joint + " reaches " + format_g(peak) + " " + profile_math::unit(j, true, accel) + ", " +
                      format_g(peak / limit) + " times its " + what + " limit " + format_g(limit) + " " +
                      profile_math::unit(j, true, accel) + " (" + field + "." + what + ")");
    };
    exceeds(p.peak_velocity(), l.velocity, "velocity", false);
    exceeds(p.peak_acceleration(), l.acceleration, "acceleration", true);
    // A rest-to-rest profile stays between its ends.
    const double lo = std::min(from(j), to(j)), hi = std::max(from(j), to(j));
    if (lo < l.lower || hi > l.upper)
      out.push_back(joint + " moves over [" + format_g(lo) + ", " + format_g(hi) + "] " +
                    profile_math::unit(j, false, false) + ", outside its position range [" + format_g(l.lower) +
                    ", " + format_g(l.upper) + "] (" + field + ".position)");
  }
  return out;
}

/// The start and the target in joint space: given, or by the inverse kinematics of the gripper positions (the start
/// nearest q = 0, the target nearest the start). \return the model (loaded after the positions are read), if given.
rpr::ModelDescription resolve_endpoints(const TrajectoryOptions& o, rpr::Vector3d& from, rpr::Vector3d& to) {
  from = to = rpr::Vector3d::Zero();
  const rpr::Vector3d from_target =
      o.from_xyz.empty() ? rpr::Vector3d::Zero() : parse_triplet(o.from_xyz, "--from-xyz");
  const rpr::Vector3d to_target = o.to_xyz.empty() ? rpr::Vector3d::Zero() : parse_triplet(o.to_xyz, "--to-xyz");
  if (!o.from.empty()) from = parse_triplet(o.from, "--from");
  if (!o.to.empty()) to = parse_triplet(o.to, "--to");
  rpr::ModelDescription m;
  if (o.model.given()) m = o.model.load();
  if (!o.from_xyz.empty()) from = solve_gripper_ik(m, from_target, rpr::Vector3d::Zero(), "--from-xyz");
  if (!o.to_xyz.empty()) to = solve_gripper_ik(m, to_target, from, "--to-xyz");
  return m;
}

/// Streams the samples of \p motion every \p dt to \p path: each is checked, then written; a sample that is not
/// finite ends the command (and removes the temporary) with a message naming it, the quantity and the motion that
/// gave it. \return the number of samples written.
std::size_t write_point_to_point(const std::string& path, const rpr::Vector3d& from, const rpr::Vector3d& to,
                                 const PointToPoint& motion, double dt) {
  AtomicOutput out(path);
  TrajectoryWriter writer(out.file());
  std::size_t count = 0;
  for_each_point_to_point_sample(from, motion, dt, [&](const TrajectorySample& s) {
    const double values[9] = {s.q(0), s.q(1), s.q(2), s.qd(0), s.qd(1), s.qd(2), s.qdd(0), s.qdd(1), s.qdd(2)};
    static const char* names[9] = {"q1", "q2", "q3", "dq1", "dq2", "dq3", "ddq1", "ddq2", "ddq3"};
    for (int i = 0; i < 9; ++i)
      if (!std::isfinite(values[i])) {
        const int j = i % 3;
        throw InputError("rpr trajectory: sample " + std::to_string(count + 1) + " (t = " + format_g(s.t) +
                         " s): " + names[i] + " is not finite (" + format_g(values[i]) + "): joint " +
                         std::to_string(j + 1) + " moves " + format_g(to(j) - from(j)) + " " +
                         profile_math::unit(j, false, false) + " in " + format_g(motion.T) + " s");
      }
    writer.write(s.t, s.q, s.qd, s.qdd);
    ++count;
  });
  out.commit();
  return count;
}

int run(const TrajectoryOptions& o) {
  if (o.time_optimal) return run_time_optimal_command(o);
  if (!o.waypoints.empty() || !o.gripper_waypoints.empty() || !o.phase_plane.empty() ||
      o.gridpoints_option->count() > 0)
    throw UsageError("--waypoints, --gripper-waypoints, --phase-plane and --gridpoints go with --time-optimal");
  ProfileSpec spec;
  spec.kind = o.profile == "trapezoidal" ? ProfileKind::trapezoidal : ProfileKind::quintic;
  if (o.duration_option->count() > 0) {
    if (o.fastest) throw UsageError("--duration and --fastest exclude each other");
    require_duration_option(o.duration, "--duration");
    spec.duration = o.duration;
  }
  if (o.within_limits && !o.model.given()) throw UsageError("--within-limits needs --model FILE or --scheme N");
  if (o.fastest && !o.model.given())
    throw UsageError("--fastest needs the model's drives: give --model FILE or --scheme N");
  if (o.dwell_option->count() > 0 && !o.fastest) throw UsageError("--dwell goes with --fastest");
  require_option_in(o.dwell, 0, kMaxDuration, "--dwell");
  require_positive_option(o.dt, "--dt");
  if (!o.vmax.empty()) spec.vmax = parse_positive_triplet(o.vmax, "--vmax");
  if (!o.amax.empty()) spec.amax = parse_positive_triplet(o.amax, "--amax");
  if (o.from.empty() == o.from_xyz.empty()) throw UsageError("give one of --from (joints) or --from-xyz (gripper)");
  if (o.to.empty() == o.to_xyz.empty()) throw UsageError("give one of --to (joints) or --to-xyz (gripper)");
  const bool cartesian = !o.from_xyz.empty() || !o.to_xyz.empty();
  if (cartesian && !o.model.given())
    throw UsageError("--from-xyz/--to-xyz need the model's lengths: give --model FILE or --scheme N");
  rpr::Vector3d from, to;
  const rpr::ModelDescription m = resolve_endpoints(o, from, to);
  PointToPoint motion;
  std::string limited_by;
  if (o.fastest) {
    rpr::DriveCheckOptions checks;
    checks.dwell = o.dwell;
    const FastestMotion fastest = rpr::with_model(m.scheme, m.parameters, [&](const auto& model) {
      return fastest_point_to_point(model, from, to, spec, o.dt, checks);
    });
    motion = fastest.motion;
    limited_by = fastest.limiting ? "limited by " + describe_check(*fastest.limiting) + " at " +
                                        format_g(fastest.failing_duration) + " s"
                                  : std::string("limited by --vmax/--amax");
  } else {
    motion = plan_point_to_point(from, to, spec);
  }
  require_row_count(motion.T, o.dt, "--dt", "samples");
  // The --fastest motion keeps the limits by construction; any other is compared with the model's, if one is given.
  const std::vector<std::string> broken =
      o.model.given() && !o.fastest ? broken_limits(m.parameters.limits, from, to, motion) : std::vector<std::string>{};
  if (o.within_limits && !broken.empty())
    throw InputError("rpr trajectory: --within-limits: " + broken.front() +
                     (broken.size() > 1 ? " (and " + std::to_string(broken.size() - 1) + " more)" : ""));
  const std::size_t count = write_point_to_point(o.out, from, to, motion, o.dt);

  std::printf("rpr trajectory: %s from q = %s to q = %s in %s s, %zu samples -> %s\n", o.profile.c_str(),
              triple(from).c_str(), triple(to).c_str(), format_g(motion.T).c_str(), count, o.out.c_str());
  for (const std::string& b : broken) std::fprintf(stderr, "rpr trajectory: warning: %s\n", b.c_str());
  if (o.fastest)
    std::printf("fastest: %s s, the shortest duration (to 0.1 %%) for which every drive check passes; %s\n",
                format_g(motion.T).c_str(), limited_by.c_str());
  if (o.model.given())
    rpr::with_model(m.scheme, m.parameters, [&](const auto& model) {
      std::printf("gripper from %s to %s [m]\n", triple(rpr::gripper_position(model, from)).c_str(),
                  triple(rpr::gripper_position(model, to)).c_str());
      return 0;
    });
  return 0;
}

}  // namespace

void add_trajectory_command(CLI::App& app, Action& action) {
  auto opt = std::make_shared<TrajectoryOptions>();
  CLI::App* cmd = app.add_subcommand(
      "trajectory",
      "A rest-to-rest point-to-point motion (quintic, or trapezoidal velocity profile; all joints start and arrive "
      "together) between joint positions or gripper positions, written as a trajectory CSV with velocities and "
      "accelerations");
  opt->model.add_to(*cmd);
  cmd->add_option("--from", opt->from, "Start joint positions q1,q2,q3 [rad, m, rad]");
  cmd->add_option("--to", opt->to, "Target joint positions q1,q2,q3 [rad, m, rad]");
  cmd->add_option("--from-xyz", opt->from_xyz,
                  "Start gripper position x,y,z [m] (inverse kinematics: the solution nearest q = 0)");
  cmd->add_option("--to-xyz", opt->to_xyz,
                  "Target gripper position x,y,z [m] (inverse kinematics: the solution nearest the start)");
  opt->profile_option = cmd->add_option("--profile", opt->profile, "quintic (default) or trapezoidal")
      ->check(CLI::IsMember({"quintic", "trapezoidal"}));
  opt->duration_option = cmd->add_option("--duration", opt->duration,
                                         "Duration [s]; without it, the shortest that respects --vmax/--amax");
  cmd->add_option("--vmax", opt->vmax, "Speed limits per joint a,b,c [rad/s, m/s, rad/s]");
  cmd->add_option("--amax", opt->amax, "Acceleration limits per joint a,b,c [rad/s^2, m/s^2, rad/s^2]");
  cmd->add_option("--dt", opt->dt, "Sample interval [s] (default 0.01); the last sample is at the end time");
  cmd->add_flag("--fastest", opt->fastest,
                "The shortest duration (to 0.1 %) for which every drive check of the model passes (ratings and "
                "joint limits; docs/tool.md, \"Definitions\"); prints the check that limits it");
  opt->dwell_option =
      cmd->add_option("--dwell", opt->dwell,
                      "With --fastest or --time-optimal: the cycle checked is the motion and this many seconds at rest "
                      "at its end");
  cmd->add_flag("--within-limits", opt->within_limits,
                "Fail (exit code 1, nothing written) where the motion breaks the model's joint limits (velocity, "
                "acceleration, position range); without it such a motion is written with a warning per joint");
  cmd->add_flag("--time-optimal", opt->time_optimal,
                "The fastest motion along the not-a-knot cubic spline through --waypoints (or the straight gripper "
                "segments through --gripper-waypoints), rest to rest, under the "
                "model's joint limits and drive ratings (peak torque through the gear, gearbox peak torque and input "
                "speed, motor speed, supply voltage); every sample checked; prints the duration and the active "
                "constraints");
  cmd->add_option("--waypoints", opt->waypoints,
                  "With --time-optimal: CSV of joint waypoints, header q1,q2,q3, at s_i = i / (n - 1)");
  cmd->add_option("--gripper-waypoints", opt->gripper_waypoints,
                  "With --time-optimal, instead of --waypoints: CSV of gripper points O3, header x,y,z [m]; the path "
                  "is the straight segments between them, the arm at rest at each (inverse kinematics on one "
                  "branch: the solution nearest q = 0 inside the joint ranges at the first, then followed)");
  cmd->add_option("--phase-plane", opt->phase_plane,
                  "With --time-optimal: also write the phase plane as CSV (s, sdot, max_sdot: the maximum-velocity "
                  "curve, empty where unbounded, t); rpr-plot draws it");
  opt->gridpoints_option = cmd->add_option("--gridpoints", opt->gridpoints,
                                           "With --time-optimal: grid points on the path parameter (default 1000)");
  cmd->add_option("--out", opt->out, "Output trajectory CSV")->required();
  cmd->callback([&action, opt]() { action = [opt]() { return run(*opt); }; });
}

}  // namespace rpr_tool
