/// \file time_optimal.hpp
/// \brief rpr trajectory --time-optimal: the fastest motion along the cubic spline through joint waypoints, or along
/// straight gripper segments through points in space, under the model's joint limits and drive ratings
/// (rpr/planning/), written as a trajectory CSV, with the phase plane as a CSV of its own if asked.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

#include "cli_common.hpp"
#include "csv.hpp"
#include "rpr/planning/gripper_path.hpp"
#include "rpr/planning/time_optimal.hpp"
#include "trajectory.hpp"

namespace rpr_tool {

/// \brief What rpr trajectory --time-optimal is asked.
struct TimeOptimalRequest {
  std::string waypoints;          ///< the CSV of joint waypoints, header q1,q2,q3 (or empty)
  std::string gripper_waypoints;  ///< the CSV of gripper waypoints, header x,y,z (or empty)
  std::string out;                ///< the trajectory CSV written
  std::string phase_plane;        ///< the phase-plane CSV written (or empty: none)
  int gridpoints = 1000;          ///< the grid on the path parameter
  double dt = 0.01;               ///< the sample interval [s]
  double dwell = 0;               ///< seconds at rest at the end, counted in the cycle's checks
};

/// \brief The rows of a CSV file with exactly the columns \p names (in any order), as vectors in that order.
inline std::vector<rpr::Vector3d> read_waypoints(const std::string& path, const std::array<const char*, 3>& names) {
  const std::string wanted = std::string(names[0]) + "," + names[1] + "," + names[2];
  const CsvTable table = read_csv(path, [&](const CsvTable& t) {
    for (const char* name : names)
      if (t.column(name) < 0)
        throw InputError(t.path + ":1: header: expected the columns " + wanted + " (missing " + name + ")");
    if (t.header.size() != 3) throw InputError(t.path + ":1: header: expected exactly the columns " + wanted);
  });
  std::vector<rpr::Vector3d> w;
  w.reserve(table.rows.size());
  const int c[3] = {table.column(names[0]), table.column(names[1]), table.column(names[2])};
  for (const auto& row : table.rows)
    w.emplace_back(row[static_cast<std::size_t>(c[0])], row[static_cast<std::size_t>(c[1])],
                   row[static_cast<std::size_t>(c[2])]);
  return w;
}

/// \brief The joint waypoints of a CSV file with the columns q1, q2, q3 (in any order, no others).
inline std::vector<rpr::Vector3d> read_joint_waypoints(const std::string& path) {
  return read_waypoints(path, {"q1", "q2", "q3"});
}

/// \brief The phase plane of \p r as CSV: s, the path speed sdot [1/s], the maximum-velocity curve max_sdot [1/s]
/// (empty where nothing bounds the speed) and the time t [s] at each grid point.
inline void write_phase_plane(std::FILE* f, const rpr::TimeOptimalResult& r) {
  std::fprintf(f, "s,sdot,max_sdot,t\n");
  for (std::size_t i = 0; i < r.s.size(); ++i) {
    const double sdot = std::sqrt(std::max(0.0, r.x[i])), max_sdot = std::sqrt(r.max_x[i]);
    std::fprintf(f, "%s,%s,%s,%s\n", format_g(r.s[i]).c_str(), format_g(sdot).c_str(),
                 std::isfinite(max_sdot) ? format_g(max_sdot).c_str() : "", format_g(r.t[i]).c_str());
  }
}

/// \brief The time-optimal motion along the path of \p r's waypoints (joint or gripper), sampled.
inline void solve_time_optimal(const rpr::ModelDescription& m, const TimeOptimalRequest& r,
                               const std::vector<rpr::Vector3d>& waypoints, const rpr::TimeOptimalOptions& options,
                               rpr::TimeOptimalResult& result, rpr::SampledMotion& motion) {
  const std::string& file = r.gripper_waypoints.empty() ? r.waypoints : r.gripper_waypoints;
  try {
    rpr::with_model(m.scheme, m.parameters, [&](const auto& model) {
      constexpr int N = std::decay_t<decltype(model)>::scheme;
      const auto solve = [&](const auto& path) {
        result = rpr::time_optimal_parameterization(model, path, options);
        motion = rpr::sample_time_optimal(result, path, options.dt);
      };
      if (r.gripper_waypoints.empty()) solve(rpr::CubicSplinePath(waypoints));
      else solve(rpr::GripperPolylinePath<N>(model, waypoints));
      return 0;
    });
  } catch (const rpr::ParameterError&) {
    throw;
  } catch (const rpr::Error& e) {
    throw InputError("rpr trajectory --time-optimal: " + file + ": " + e.what());
  }
}

/// \brief Computes, writes and reports the time-optimal motion; returns the exit code.
inline int run_time_optimal(const rpr::ModelDescription& m, const TimeOptimalRequest& r) {
  if (r.gridpoints < 2 || r.gridpoints > 10000000)
    throw UsageError("--gridpoints must be in [2, 10000000], got " + std::to_string(r.gridpoints));
  const bool gripper = !r.gripper_waypoints.empty();
  const std::vector<rpr::Vector3d> waypoints =
      gripper ? read_waypoints(r.gripper_waypoints, {"x", "y", "z"}) : read_joint_waypoints(r.waypoints);
  rpr::TimeOptimalOptions options;
  options.gridpoints = r.gridpoints;
  options.dt = r.dt;
  options.dwell = r.dwell;
  rpr::TimeOptimalResult result;
  rpr::SampledMotion motion;
  solve_time_optimal(m, r, waypoints, options, result, motion);
  AtomicOutput out(r.out);
  TrajectoryWriter writer(out.file());
  for (std::size_t k = 0; k < motion.t.size(); ++k) writer.write(motion.t[k], motion.q[k], motion.qd[k], motion.qdd[k]);
  // Both files written before either is committed, so that a failure leaves neither.
  std::optional<AtomicOutput> phase;
  if (!r.phase_plane.empty()) {
    phase.emplace(r.phase_plane);
    write_phase_plane(phase->file(), result);
  }
  out.commit();
  if (phase) phase->commit();

  std::printf("rpr trajectory: time-optimal along %s through %zu waypoints in %s s, %zu samples -> %s\n",
              gripper ? "straight gripper segments (at rest at each waypoint)" : "the not-a-knot spline",
              waypoints.size(), format_g(result.duration).c_str(), motion.t.size(), r.out.c_str());
  if (phase) std::printf("phase plane (s, sdot, max_sdot, t on the grid) -> %s\n", r.phase_plane.c_str());
  std::printf("active constraints along the path (grid of %d points):\n", r.gridpoints);
  for (const rpr::ActiveInterval& part : rpr::active_intervals(result))
    std::printf("  s in [%s, %s]: %s\n", format_short(part.s_begin).c_str(), format_short(part.s_end).c_str(),
                part.constraint.name().c_str());
  if (result.time_scale > 1)
    std::printf("slowed %s times uniformly so that %s over the cycle passes (the pointwise optimum breaks it)\n",
                format_short(result.time_scale).c_str(), result.cycle_limit.name().c_str());
  if (result.margin_scale > 1)
    std::printf("margin: slowed uniformly by a factor 1 + %s so that every sample meets the pointwise limits between "
                "the grid points\n",
                format_short(result.margin_scale - 1).c_str());
  for (int j = 0; j < 3; ++j)
    for (std::size_t k = 0; k < result.limit_factor[0].size(); ++k)
      if (result.limit_factor[static_cast<std::size_t>(j)][k] < 1)
        std::printf("margin: joint %d %s tightened to %s of its limit so that every sample passes\n", j + 1,
                    rpr::check_name(static_cast<rpr::DriveCheckKind>(k)),
                    format_short(result.limit_factor[static_cast<std::size_t>(j)][k]).c_str());
  return 0;
}

}  // namespace rpr_tool
