/// \file gripper_path.hpp
/// \brief The joint path that moves the gripper along straight segments through points in space, at rest at each of
/// them: q(s) by the closed-form inverse kinematics on one continuous branch, with q'(s) and q''(s) from the
/// gripper's position Jacobian (a path for time_optimal_parameterization()).
#pragma once

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include "rpr/algorithm/inverse_kinematics.hpp"
#include "rpr/algorithm/jacobian.hpp"
#include "rpr/core/errors.hpp"
#include "rpr/core/format.hpp"
#include "rpr/planning/spline_path.hpp"

namespace rpr {

/// \brief The joint path q(s), s in [0, 1], that moves the gripper point O3 along the straight segments between the
/// waypoints p_0 ... p_m, the arm at rest at each waypoint.
///
/// Segment k covers s in [k/m, (k+1)/m]; on it, with \f$ \sigma = m s - k \f$ and \f$ d_k = p_{k+1} - p_k \f$,
/// \f[ O_3(q(s)) = p_k + \lambda(\sigma)\,d_k, \qquad \lambda(\sigma) = 3\sigma^2 - 2\sigma^3, \f]
/// so that q'(s) = 0 at every waypoint: the arm stands there whatever the path speed, and the segments join with a
/// continuous q'. With the gripper's position Jacobian J_p (3x3, invertible along the path) and
/// \f$ \dot J_p(q, \dot q)\,\dot q \f$ (gripper_jacobian_dot_times_qd()),
/// \f[ q' = J_p^{-1} d_k\,\lambda', \qquad q'' = J_p^{-1}\left(d_k\,\lambda'' - \dot J_p(q, q')\,q'\right),
///     \qquad \lambda' = 6 m \sigma (1 - \sigma),\ \lambda'' = 6 m^2 (1 - 2\sigma). \f]
/// The branch: at p_0 the inverse-kinematics solution nearest the reference (inside the model's joint ranges where
/// one is), then followed along each segment on a table of kTableSteps + 1 points, each the solution nearest the one
/// before it; q(s) between them is the solution nearest the table's closest point. Every table step is checked to
/// be a step of one branch (the trapezoid rule of q' predicts it) and every table point to keep J_p away from its
/// singularities, so that the path is continuous and its derivatives finite.
template <int N> class GripperPolylinePath {
 public:
  /// Table points per segment, less one.
  static constexpr int kTableSteps = 128;

  /// \brief The path through \p waypoints on the branch nearest \p reference at the first.
  /// \param model the manipulator (copied: its lengths and joint ranges).
  /// \param waypoints gripper points O3 in the base frame [m], at least 2, finite, no two consecutive ones equal.
  /// \param reference the joint values whose nearest solution at the first waypoint fixes the branch.
  /// \param min_sigma the least smallest singular value of the normalised position Jacobian (position_jacobian_
  ///        conditioning()) allowed along the path, > 0.
  /// \throws Error naming the waypoint (its index from 0) for fewer than two, a non-finite coordinate or a repeated
  /// point; naming the segment and s where the path leaves the reach, passes a singularity or changes branch.
  GripperPolylinePath(const Model<double, N>& model, const std::vector<Vector3d>& waypoints,
                      const Vector3d& reference = Vector3d::Zero(), double min_sigma = 1e-3);

  /// \brief q(s), q'(s), q''(s); s is taken into [0, 1].
  /// \param s the path parameter.
  /// \return the positions and their derivatives in s.
  PathPoint evaluate(double s) const;

  /// \brief The gripper waypoints.
  const std::vector<Vector3d>& waypoints() const { return waypoints_; }

  /// \brief The joint positions at the waypoints, on the path's branch.
  std::vector<Vector3d> joint_waypoints() const;

 private:
  struct Place {
    std::size_t segment;
    double sigma;
  };
  Place place(double s) const;
  Vector3d point(const Place& at) const { return waypoints_[at.segment] + blend(at.sigma) * chord(at.segment); }
  Vector3d chord(std::size_t k) const { return waypoints_[k + 1] - waypoints_[k]; }
  static double blend(double sigma) { return sigma * sigma * (3 - 2 * sigma); }
  PathPoint derivatives(const Vector3d& q, const Place& at) const;
  std::string where(const Place& at) const;
  void follow_segment(std::size_t k, double min_sigma);

  Model<double, N> model_;
  std::vector<Vector3d> waypoints_;
  std::vector<Vector3d> table_;  // kTableSteps + 1 per segment
};

// ---- implementation ------------------------------------------------------------------------------------------------

template <int N>
GripperPolylinePath<N>::GripperPolylinePath(const Model<double, N>& model, const std::vector<Vector3d>& waypoints,
                                            const Vector3d& reference, double min_sigma)
    : model_(model), waypoints_(waypoints) {
  const char* const axis[3] = {"x", "y", "z"};
  if (waypoints.size() < 2)
    throw Error("gripper path: needs at least 2 waypoints, got " + std::to_string(waypoints.size()));
  for (std::size_t i = 0; i < waypoints.size(); ++i) {
    for (int c = 0; c < 3; ++c)
      if (!std::isfinite(waypoints[i](c)))
        throw Error("gripper path: waypoint " + std::to_string(i) + ": " + axis[c] + " = " +
                    detail::format_number(waypoints[i](c)) + " is not finite");
    if (i > 0 && waypoints[i] == waypoints[i - 1])
      throw Error("gripper path: waypoint " + std::to_string(i) + " is waypoint " + std::to_string(i - 1) +
                  " again (a segment of zero length)");
  }
  if (!(std::isfinite(min_sigma) && min_sigma > 0))
    throw ParameterError("min_sigma", "must be a finite number > 0 (got " + detail::format_number(min_sigma) + ")");
  detail::require_finite_vector(reference, "reference");
  const JointLimits& limits = model.parameters().limits;
  Vector3d q0;
  try {
    q0 = inverse_kinematics_nearest(model, waypoints[0], reference, &limits);
  } catch (const IkError& e) {
    throw Error("gripper path: waypoint 0: " + std::string(e.what()));
  }
  table_.reserve((waypoints.size() - 1) * (kTableSteps + 1));
  table_.push_back(q0);
  for (std::size_t k = 0; k + 1 < waypoints.size(); ++k) follow_segment(k, min_sigma);
}

template <int N> void GripperPolylinePath<N>::follow_segment(std::size_t k, double min_sigma) {
  // The first point of segment k is the last of segment k - 1 (or q at p_0).
  const Vector3d start = table_.back();
  if (k > 0) table_.push_back(start);
  Vector3d q_prev = start, dq_prev = Vector3d::Zero();  // dq_prev: set at i = 0, used from i = 1
  for (int i = 0; i <= kTableSteps; ++i) {
    const Place at{k, static_cast<double>(i) / kTableSteps};
    Vector3d q = q_prev;
    if (i > 0) {
      try {
        q = inverse_kinematics_nearest(model_, point(at), q_prev);
      } catch (const IkError& e) {
        throw Error("gripper path: " + where(at) + " leaves the reach: " + e.what());
      }
    }
    const PositionJacobianConditioning<double> c = position_jacobian_conditioning(model_, q);
    if (!(c.sigma_min >= min_sigma))
      throw Error("gripper path: " + where(at) + " passes a singularity of the arm (the normalised position "
                  "Jacobian's smallest singular value is " + detail::format_number(c.sigma_min) + ", below " +
                  detail::format_number(min_sigma) + "): the joint speeds along it are unbounded");
    const Vector3d dq = derivatives(q, at).dq;
    if (i > 0) {
      // One branch: the step is what the trapezoid rule of q' predicts, to far better than its own size.
      const double ds = 1.0 / (static_cast<double>(waypoints_.size() - 1) * kTableSteps);
      const Vector3d step = q - q_prev;
      const double miss = (step - 0.5 * ds * (dq + dq_prev)).norm();
      if (miss > 0.05 * step.norm() + 1e-12 * (1 + q.norm()))
        throw Error("gripper path: " + where(at) + ": the inverse kinematics leaves its branch (a jump of " +
                    detail::format_number(miss) + " in q from one table point to the next)");
      table_.push_back(q);
    }
    q_prev = q;
    dq_prev = dq;
  }
}

template <int N> typename GripperPolylinePath<N>::Place GripperPolylinePath<N>::place(double s) const {
  const double m = static_cast<double>(waypoints_.size() - 1);
  const double x = std::min(std::max(s, 0.0), 1.0) * m;
  const std::size_t k = std::min(static_cast<std::size_t>(x), waypoints_.size() - 2);
  return Place{k, x - static_cast<double>(k)};
}

template <int N> PathPoint GripperPolylinePath<N>::derivatives(const Vector3d& q, const Place& at) const {
  const double m = static_cast<double>(waypoints_.size() - 1), sigma = at.sigma;
  const double l1 = 6 * m * sigma * (1 - sigma), l2 = 6 * m * m * (1 - 2 * sigma);
  const Eigen::PartialPivLU<Matrix3d> lu(gripper_jacobian(model_, q).template topRows<3>());
  const Vector3d d = chord(at.segment);
  PathPoint p;
  p.q = q;
  p.dq = lu.solve(Vector3d(d * l1));
  p.ddq = lu.solve(Vector3d(d * l2 - gripper_jacobian_dot_times_qd(model_, q, p.dq).template head<3>()));
  return p;
}

template <int N> PathPoint GripperPolylinePath<N>::evaluate(double s) const {
  const Place at = place(s);
  const long nearest = std::lround(at.sigma * kTableSteps);
  const Vector3d& reference = table_[at.segment * (kTableSteps + 1) + static_cast<std::size_t>(nearest)];
  return derivatives(inverse_kinematics_nearest(model_, point(at), reference), at);
}

template <int N> std::vector<Vector3d> GripperPolylinePath<N>::joint_waypoints() const {
  std::vector<Vector3d> q;
  for (std::size_t k = 0; k + 1 < waypoints_.size(); ++k) q.push_back(table_[k * (kTableSteps + 1)]);
  q.push_back(table_.back());
  return q;
}

template <int N> std::string GripperPolylinePath<N>::where(const Place& at) const {
  const double s = (static_cast<double>(at.segment) + at.sigma) / static_cast<double>(waypoints_.size() - 1);
  return "segment " + std::to_string(at.segment) + " (waypoints " + std::to_string(at.segment) + " to " +
         std::to_string(at.segment + 1) + ") at s = " + detail::format_number(s);
}

}  // namespace rpr
