/// \file types.hpp
/// \brief What the time-optimal parameterisation (rpr/planning/time_optimal.hpp) is asked and what it returns: the
/// options, the result on the grid, the constraint active at a grid point and the intervals of s on which one is.
#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "rpr/sizing/drive_checks.hpp"

namespace rpr {

/// \brief Which constraint limits the motion at a grid point: a joint's (drive's) check, or none.
struct ActiveConstraint {
  int joint = -1;                                 ///< 0, 1, 2; -1: none (the path's end speeds alone)
  DriveCheckKind kind = DriveCheckKind::velocity;  ///< the check (only where joint >= 0)
  /// \brief Whether a constraint is named.
  bool any() const { return joint >= 0; }
  /// \brief "joint 2 acceleration", "joint 1 peak_torque", ... or "end speed".
  std::string name() const;
  /// \brief The same joint and check.
  bool operator==(const ActiveConstraint& o) const { return joint == o.joint && (joint < 0 || kind == o.kind); }
  /// \brief Not the same joint and check.
  bool operator!=(const ActiveConstraint& o) const { return !(*this == o); }
};

/// \brief What the time-optimal parameterisation is asked.
struct TimeOptimalOptions {
  int gridpoints = 1000;     ///< K, the grid points on s in [0, 1] (>= 2)
  double start_speed = 0;    ///< the path speed \f$ \dot s \f$ at s = 0 [1/s]; 0: from rest
  double end_speed = 0;      ///< the path speed at s = 1 [1/s]; 0: to rest
  int linearization_rounds = 6;  ///< at most this many solves with the square-root terms linearised at the last (>= 1)
  double dt = 1e-3;          ///< the step at which the motion is sampled and every sample checked [s]
  int max_margin_rounds = 40;  ///< how often limits may be tightened before giving up
  /// Also meet the checks of the whole cycle (RMS torque, winding temperature, the gearbox's mean cubic torque):
  /// where the pointwise optimum breaks one, the motion is slowed uniformly in time (x / k^2, u / k^2, t k) by the
  /// least factor k (to 0.1 %) for which every check passes. That is the time-optimal profile slowed, not the fastest
  /// motion that meets the cycle's checks.
  bool cycle_checks = true;
  double dwell = 0;  ///< seconds at rest at the end, counted in the cycle's checks (>= 0)
};

/// \brief The time-optimal motion along a path: the phase plane on the grid, the time law and where which constraint
/// is active.
struct TimeOptimalResult {
  std::vector<double> s;  ///< the grid s_i = i / (K - 1)
  std::vector<double> x;  ///< the squared path speed \f$ \dot s^2 \f$ at s_i [1/s^2]
  std::vector<double> u;  ///< the path acceleration \f$ \ddot s \f$ on [s_i, s_{i+1}] [1/s^2] (the last repeats)
  std::vector<double> t;  ///< the time at s_i [s]
  /// The maximum-velocity curve: the largest x at s_i for which some u meets the constraints there [1/s^2]
  /// (infinite where nothing bounds the speed).
  std::vector<double> max_x;
  std::vector<ActiveConstraint> active;  ///< the constraint that sets u_i (accelerating or braking for one ahead)
  double duration = 0;                   ///< t at s = 1 [s]
  /// Per drive and check (indexed by DriveCheckKind), the factor its limit was tightened by so that every sample
  /// passes (1: not tightened).
  std::array<std::array<double, 12>, 3> limit_factor{};
  int margin_rounds = 0;  ///< how many times limits were tightened
  /// The factor the pointwise optimum was slowed by so that the cycle's checks pass (1: not slowed); the grid's x, u
  /// and t are those of the slowed motion.
  double time_scale = 1;
  /// The cycle check that made the slowing necessary (joint < 0: none).
  ActiveConstraint cycle_limit;
  /// The factor the solution was slowed by uniformly in time (x / k^2, u / k^2, t k) so that every sample meets the
  /// pointwise limits where the interpolation between grid points breaks them by a little (1: not slowed); the
  /// grid's x, u and t are those of the slowed motion.
  double margin_scale = 1;
  /// The memory the grid took [bytes]: the rows of the linear bounds (the largest part), the dynamics along the path,
  /// the controllable sets, the linearisation points and the vectors here.
  std::size_t grid_bytes = 0;
};

/// \brief The parts of the path on which the same constraint is active: [s_begin, s_end] and the constraint.
struct ActiveInterval {
  double s_begin = 0, s_end = 0;  ///< the part of the path
  ActiveConstraint constraint;    ///< what limits the motion there
};

/// \brief The grid's active constraints merged into intervals of s (for a report).
/// \param result the time-optimal parameterisation.
/// \return the intervals in order along the path.
inline std::vector<ActiveInterval> active_intervals(const TimeOptimalResult& result);

inline std::string ActiveConstraint::name() const {
  if (joint < 0) return "end speed";
  return "joint " + std::to_string(joint + 1) + " " + check_name(kind);
}

inline std::vector<ActiveInterval> active_intervals(const TimeOptimalResult& result) {
  std::vector<ActiveInterval> out;
  for (std::size_t i = 0; i + 1 < result.s.size(); ++i) {
    if (out.empty() || out.back().constraint != result.active[i])
      out.push_back(ActiveInterval{result.s[i], result.s[i + 1], result.active[i]});
    else
      out.back().s_end = result.s[i + 1];
  }
  return out;
}

}  // namespace rpr
