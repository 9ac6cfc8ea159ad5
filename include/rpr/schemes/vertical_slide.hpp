/// \file vertical_slide.hpp
/// \brief What schemes 1 and 2 have in common: a column turning about z0 (q1) with a carriage sliding vertically on
/// it (q2, the height of the arm) and a horizontal arm of length l2 along e_r, at whose end joint 3 sits.
#pragma once

#include <array>

#include "rpr/schemes/common.hpp"

namespace rpr {
namespace detail {

/// \brief The vertical slide and the horizontal arm of schemes 1 and 2, in the column frame C (axes e_t, e_r, z0).
struct VerticalSlideArm {
  static constexpr int slide_axis = kZ;  ///< d2 = z0: q2 is the height of the arm
  /// Which of l1, l2, l3 enter the kinematics: l1 does not (the arm's height is q2 alone).
  static constexpr std::array<bool, 3> uses_length = {false, true, true};

  /// Pivot (origin of frame 2, on joint 3's axis) at q2 = 0: the end of the horizontal arm l2.
  template <typename S> static Vector3<S> pivot0(const S& /*l1*/, const S& l2) { return {S(0), l2, S(0)}; }
  /// Origin of frame 1: the base origin.
  template <typename S> static Vector3<S> origin1(const S& /*l1*/) { return Vector3<S>::Zero(); }
  /// R_C1: frame 1 is the column frame.
  template <typename S> static Matrix3<S> R_C1() { return Matrix3<S>::Identity(); }

  /// \brief The paper's uniform links (its r_iu): the column's middle, the arm's middle, link 3's middle.
  /// \param l the lengths l1, l2, l3.
  template <typename S> static std::array<Vector3<S>, 3> paper_centres_of_mass(const std::array<S, 3>& l) {
    const S half(0.5);
    return {Vector3<S>(S(0), S(0), half * l[0]), Vector3<S>(-half * l[1], S(0), S(0)),
            Vector3<S>(S(0), S(0), -half * l[2])};
  }

  /// \brief The example arm's centres of mass: near the middle of each link, slightly off its axis.
  /// \param l the lengths l1, l2, l3.
  static std::array<Vector3d, 3> example_centres_of_mass(const std::array<double, 3>& l) {
    return {Vector3d(0.01, -0.015, 0.5 * l[0]), Vector3d(-0.5 * l[1], 0.012, -0.02),
            Vector3d(0.008, -0.01, -0.45 * l[2])};
  }
};

}  // namespace detail
}  // namespace rpr
