/// \file ik.hpp
/// \brief Closed-form inverse kinematics of the gripper point O3 for the three schemes (MODEL.md, "gripper O3").
///
/// Every scheme has up to four solutions (two arm directions times two elbow branches). solve_gripper_ik() returns
/// the one nearest a reference joint vector: the revolute angles are first shifted by whole turns to lie within pi of
/// the reference, then the Euclidean distance in joint space (rad and m mixed as numbers) decides.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include "csv.hpp"
#include "errors.hpp"
#include "rpr/core/types.hpp"

namespace rpr_tool {

namespace ik_detail {

constexpr double kPi = 3.14159265358979323846;

/// \p a shifted by whole turns to lie within pi of \p ref.
inline double nearest_turn(double a, double ref) { return a - 2 * kPi * std::round((a - ref) / (2 * kPi)); }

/// asin/acos arguments a hair outside [-1, 1] from rounding are clamped; beyond the tolerance: out of reach.
inline bool clamp_unit(double& x) {
  if (std::abs(x) > 1 + 1e-12) return false;
  x = std::max(-1.0, std::min(1.0, x));
  return true;
}

inline std::string xyz(const rpr::Vector3d& p) {
  return "(" + format_g(p(0)) + ", " + format_g(p(1)) + ", " + format_g(p(2)) + ")";
}

}  // namespace ik_detail

/// \brief All joint solutions q with gripper_position(q) = \p target (up to 4); empty if out of reach.
/// \param scheme 1, 2 or 3.
/// \param lengths l1, l2, l3.
/// \param target gripper point O3 in the base frame.
/// \param q1_free the q1 to use where the target lies on joint 1's axis (q1 arbitrary there).
inline std::vector<rpr::Vector3d> gripper_ik_solutions(int scheme, const std::array<double, 3>& lengths,
                                                       const rpr::Vector3d& target, double q1_free = 0) {
  using namespace ik_detail;
  const double l1 = lengths[0], l2 = lengths[1], l3 = lengths[2];
  const double x = target(0), y = target(1), z = target(2);
  const double r = std::hypot(x, y);
  std::vector<rpr::Vector3d> out;
  // Schemes 1 and 3: O3 = rho (-s1, c1) horizontally, rho a signed radius; rho = +r or -r (arm turned by pi).
  auto q1_for = [&](double rho) {
    if (r == 0) return q1_free;
    return rho > 0 ? std::atan2(-x, y) : std::atan2(x, -y);
  };
  if (scheme == 1) {
    // rho = l2 - l3 s3, z = q2 + l3 c3.
    for (double rho : {r, -r}) {
      double s3 = (l2 - rho) / l3;
      if (!clamp_unit(s3)) continue;
      const double a = std::asin(s3);
      for (double q3 : {a, kPi - a}) out.emplace_back(q1_for(rho), z - l3 * std::cos(q3), q3);
      if (r == 0) break;
    }
  } else if (scheme == 2) {
    // Planar 2R: with X = y, Y = -x: X = l2 c1 + l3 cos(q1 + q3), Y = l2 s1 + l3 sin(q1 + q3); z = q2.
    const double X = y, Y = -x;
    double c3 = (X * X + Y * Y - l2 * l2 - l3 * l3) / (2 * l2 * l3);
    if (clamp_unit(c3)) {
      const double a = std::acos(c3);
      for (double q3 : {a, -a}) {
        const double q1 = (r == 0 && l2 == l3)
                              ? q1_free
                              : std::atan2(Y, X) - std::atan2(l3 * std::sin(q3), l2 + l3 * std::cos(q3));
        out.emplace_back(q1, z, q3);
      }
    }
  } else if (scheme == 3) {
    // z = l1 + l3 s3, rho = q2 + l3 c3.
    double s3 = (z - l1) / l3;
    if (clamp_unit(s3)) {
      const double a = std::asin(s3);
      for (double q3 : {a, kPi - a})
        for (double rho : {r, -r}) {
          out.emplace_back(q1_for(rho), rho - l3 * std::cos(q3), q3);
          if (r == 0) break;
        }
    }
  }
  return out;
}

/// \brief Why \p target is out of reach, in words with numbers (for the error message).
inline std::string unreachable_reason(int scheme, const std::array<double, 3>& lengths, const rpr::Vector3d& target) {
  using ik_detail::xyz;
  const double l1 = lengths[0], l2 = lengths[1], l3 = lengths[2];
  const double r = std::hypot(target(0), target(1));
  const std::string where = xyz(target) + " is out of reach: ";
  if (scheme == 1)
    return where + "its distance from the column axis " + format_short(r) +
           " m must lie in [max(0, l2 - l3), l2 + l3] = [" + format_short(std::max(0.0, l2 - l3)) + ", " +
           format_short(l2 + l3) + "] m";
  if (scheme == 2)
    return where + "its distance from the column axis " + format_short(r) + " m must lie in [|l2 - l3|, l2 + l3] = [" +
           format_short(std::abs(l2 - l3)) + ", " + format_short(l2 + l3) + "] m";
  return where + "its height " + format_short(target(2)) + " m must lie in [l1 - l3, l1 + l3] = [" +
         format_short(l1 - l3) + ", " + format_short(l1 + l3) + "] m";
}

/// \brief The solution nearest \p reference (revolute angles taken within pi of the reference's).
/// Throws InputError "<what>: (x, y, z) is out of reach: ..." if there is none.
inline rpr::Vector3d solve_gripper_ik(int scheme, const std::array<double, 3>& lengths, const rpr::Vector3d& target,
                                      const rpr::Vector3d& reference, const std::string& what) {
  std::vector<rpr::Vector3d> sols = gripper_ik_solutions(scheme, lengths, target, reference(0));
  if (sols.empty()) throw InputError(what + ": " + unreachable_reason(scheme, lengths, target));
  rpr::Vector3d best = sols.front();
  double best_d = INFINITY;
  for (rpr::Vector3d q : sols) {
    q(0) = ik_detail::nearest_turn(q(0), reference(0));
    q(2) = ik_detail::nearest_turn(q(2), reference(2));
    const double d = (q - reference).squaredNorm();
    if (d < best_d) {
      best_d = d;
      best = q;
    }
  }
  return best;
}

}  // namespace rpr_tool
