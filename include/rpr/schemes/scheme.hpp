/// \file scheme.hpp
/// \brief The geometry of the three kinematic schemes (the paper's Fig. 1-3), as constants of a "column frame".
///
/// Every scheme is written in one intermediate frame C, the column frame: it turns with q1 about z0 and has its axes
/// (e_t, e_r, z0) of MODEL.md, so that R_0C = Rz(q1). In C all three schemes share one structure (docs/model.md):
///  - link 1 is fixed in C;
///  - link 2 keeps its orientation in C and slides by q2 along a fixed axis d2 of C;
///  - link 3 turns by q3 about a fixed axis u of C through the pivot p(q2) = p0 + q2 d2, the origin of frame 2:
///    R_C3(q3) = Rot_u(q3) R_C3(0).
/// A scheme is therefore fixed by which axes d2 and u are, by p0, and by the constant rotations R_Ci(0).
#pragma once

#include <cmath>

#include "rpr/core/types.hpp"

namespace rpr {

/// Axis indices in the column frame C: x = e_t, y = e_r, z = z0.
enum Axis : int { kX = 0, kY = 1, kZ = 2 };

/// \brief Constants of scheme \p N (1, 2 or 3): the frames of MODEL.md expressed in the column frame.
template <int N> struct SchemeTraits;

/// Scheme 1 (Fig. 1): vertical slide, pitching end link.
template <> struct SchemeTraits<1> {
  static constexpr int slide_axis = kZ;  ///< d2 = z0: q2 is the height of the arm
  static constexpr int joint3_axis = kX; ///< u = e_t: link 3 pitches
  /// Pivot (origin of frames 2 and 3's joint) at q2 = 0: the end of the horizontal arm l2.
  template <typename S> static Vector3<S> pivot0(const S& /*l1*/, const S& l2) { return {S(0), l2, S(0)}; }
  /// Origin of frame 1 in C.
  template <typename S> static Vector3<S> origin1(const S& /*l1*/) { return Vector3<S>::Zero(); }
  /// Gripper O3 relative to the pivot at q3 = 0: link 3 points straight up.
  template <typename S> static Vector3<S> gripper0(const S& l3) { return {S(0), S(0), l3}; }
  template <typename S> static Matrix3<S> R_C1() { return Matrix3<S>::Identity(); }
  template <typename S> static Matrix3<S> R_C2() {
    Matrix3<S> R;
    R << 0, 0, 1, 1, 0, 0, 0, 1, 0;
    return R;
  }
  template <typename S> static Matrix3<S> R_C3_zero() {
    Matrix3<S> R;
    R << 0, -1, 0, 1, 0, 0, 0, 0, 1;
    return R;
  }
};

/// Scheme 2 (Fig. 2): vertical slide, horizontal elbow.
template <> struct SchemeTraits<2> {
  static constexpr int slide_axis = kZ;  ///< d2 = z0
  static constexpr int joint3_axis = kZ; ///< u = z0: link 3 turns in the horizontal plane
  template <typename S> static Vector3<S> pivot0(const S& /*l1*/, const S& l2) { return {S(0), l2, S(0)}; }
  template <typename S> static Vector3<S> origin1(const S& /*l1*/) { return Vector3<S>::Zero(); }
  /// Link 3 stretched along the arm at q3 = 0.
  template <typename S> static Vector3<S> gripper0(const S& l3) { return {S(0), l3, S(0)}; }
  template <typename S> static Matrix3<S> R_C1() { return Matrix3<S>::Identity(); }
  template <typename S> static Matrix3<S> R_C2() {
    Matrix3<S> R;
    R << 0, -1, 0, 1, 0, 0, 0, 0, 1;
    return R;
  }
  template <typename S> static Matrix3<S> R_C3_zero() {
    Matrix3<S> R;
    R << 1, 0, 0, 0, 0, 1, 0, -1, 0;
    return R;
  }
};

/// Scheme 3 (Fig. 3): column of height l1, horizontal slide, pitching end link.
template <> struct SchemeTraits<3> {
  static constexpr int slide_axis = kY;  ///< d2 = e_r: q2 is the radius of joint 3
  static constexpr int joint3_axis = kX; ///< u = e_t: q3 is the elevation of link 3
  template <typename S> static Vector3<S> pivot0(const S& l1, const S& /*l2*/) { return {S(0), S(0), l1}; }
  template <typename S> static Vector3<S> origin1(const S& l1) { return {S(0), S(0), l1}; }
  /// Link 3 points radially outward at q3 = 0.
  template <typename S> static Vector3<S> gripper0(const S& l3) { return {S(0), l3, S(0)}; }
  template <typename S> static Matrix3<S> R_C1() {
    Matrix3<S> R;
    R << 1, 0, 0, 0, 0, 1, 0, -1, 0;
    return R;
  }
  template <typename S> static Matrix3<S> R_C2() {
    Matrix3<S> R;
    R << 0, 0, 1, 0, -1, 0, 1, 0, 0;
    return R;
  }
  template <typename S> static Matrix3<S> R_C3_zero() {
    Matrix3<S> R;
    R << 0, 1, 0, 0, 0, 1, 1, 0, 0;
    return R;
  }
};

namespace detail {

/// Unit vector along axis \p A of the column frame.
template <typename S, int A> Vector3<S> unit() {
  Vector3<S> v = Vector3<S>::Zero();
  v(A) = S(1);
  return v;
}

/// \brief Rot_u(q3) v for u the column-frame axis \p A (x or z), given s = sin q3, c = cos q3.
template <int A, typename S> Vector3<S> rotate_about(const S& s, const S& c, const Vector3<S>& v) {
  static_assert(A == kX || A == kZ, "joint 3 turns about x or z of the column frame");
  if constexpr (A == kX) {
    return {v.x(), c * v.y() - s * v.z(), s * v.y() + c * v.z()};
  } else {
    return {c * v.x() - s * v.y(), s * v.x() + c * v.y(), v.z()};
  }
}

/// \brief The rotation matrix Rot_u(q3) for the column-frame axis \p A.
template <int A, typename S> Matrix3<S> rotation_about(const S& s, const S& c) {
  Matrix3<S> R;
  if constexpr (A == kX) {
    R << S(1), S(0), S(0), S(0), c, -s, S(0), s, c;
  } else {
    R << c, -s, S(0), s, c, S(0), S(0), S(0), S(1);
  }
  return R;
}

/// u x v for u the column-frame axis \p A.
template <int A, typename S> Vector3<S> axis_cross(const Vector3<S>& v) {
  if constexpr (A == kX) {
    return {S(0), -v.z(), v.y()};
  } else if constexpr (A == kY) {
    return {v.z(), S(0), -v.x()};
  } else {
    return {-v.y(), v.x(), S(0)};
  }
}

/// Rz(q1) v: a column-frame vector in base-frame coordinates, given s1 = sin q1, c1 = cos q1.
template <typename S> Vector3<S> column_to_base(const S& s1, const S& c1, const Vector3<S>& v) {
  return {c1 * v.x() - s1 * v.y(), s1 * v.x() + c1 * v.y(), v.z()};
}

/// Rz(q1)^T v: a base-frame vector in column-frame coordinates.
template <typename S> Vector3<S> base_to_column(const S& s1, const S& c1, const Vector3<S>& v) {
  return {c1 * v.x() + s1 * v.y(), -s1 * v.x() + c1 * v.y(), v.z()};
}

}  // namespace detail
}  // namespace rpr
