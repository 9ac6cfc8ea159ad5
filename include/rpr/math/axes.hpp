/// \file axes.hpp
/// \brief Rotations about, and cross products with, the coordinate axes: the only rotations the closed forms need.
///
/// Every scheme is written in the column frame C, which turns with q1 about z0 (docs/model.md, "The column frame");
/// there joint 3 turns about a coordinate axis and the slide runs along one. These helpers spell out
/// \f$R_{axis}(q)\,v\f$, \f$e_{axis}\times v\f$ and \f$R_z(q_1)^{\pm1} v\f$ entry by entry, so that no 3x3 product
/// with zeros is formed. Templates on the scalar: double, float, Eigen::AutoDiffScalar and the batch lanes.
#pragma once

#include "rpr/core/types.hpp"

namespace rpr {

/// Axis indices in the column frame C: x = e_t, y = e_r, z = z0.
enum Axis : int { kX = 0, kY = 1, kZ = 2 };

namespace detail {

/// \brief The unit vector along axis \p A.
template <typename S, int A> Vector3<S> unit() {
  Vector3<S> v = Vector3<S>::Zero();
  v(A) = S(1);
  return v;
}

/// \brief The matrix with rows (a, b, c), (d, e, f), (g, h, i): a constant rotation of a scheme's frames, whose
/// entries are 0 and +-1.
template <typename S>
EIGEN_ALWAYS_INLINE Matrix3<S> rotation_rows(int a, int b, int c, int d, int e, int f, int g, int h, int i) {
  Matrix3<S> R;
  R << S(a), S(b), S(c), S(d), S(e), S(f), S(g), S(h), S(i);
  return R;
}

/// \brief \f$R_A(q)\,v\f$ for the axis \p A (x or z), given s = sin q, c = cos q.
/// \param s sin q.
/// \param c cos q.
/// \param v the vector.
template <int A, typename S> EIGEN_ALWAYS_INLINE Vector3<S> rotate_about(const S& s, const S& c, const Vector3<S>& v) {
  static_assert(A == kX || A == kZ, "joint 3 turns about x or z of the column frame");
  if constexpr (A == kX) {
    return {v.x(), c * v.y() - s * v.z(), s * v.y() + c * v.z()};
  } else {
    return {c * v.x() - s * v.y(), s * v.x() + c * v.y(), v.z()};
  }
}

/// \brief The rotation matrix \f$R_A(q)\f$ for the axis \p A (x or z).
/// \param s sin q.
/// \param c cos q.
template <int A, typename S> Matrix3<S> rotation_about(const S& s, const S& c) {
  static_assert(A == kX || A == kZ, "joint 3 turns about x or z of the column frame");
  Matrix3<S> R;
  if constexpr (A == kX) {
    R << S(1), S(0), S(0), S(0), c, -s, S(0), s, c;
  } else {
    R << c, -s, S(0), s, c, S(0), S(0), S(0), S(1);
  }
  return R;
}

/// \brief \f$e_A \times v\f$ for the axis \p A.
/// \param v the vector.
template <int A, typename S> EIGEN_ALWAYS_INLINE Vector3<S> axis_cross(const Vector3<S>& v) {
  if constexpr (A == kX) {
    return {S(0), -v.z(), v.y()};
  } else if constexpr (A == kY) {
    return {v.z(), S(0), -v.x()};
  } else {
    return {-v.y(), v.x(), S(0)};
  }
}

/// \brief \f$z_0 \times v\f$.
/// \param v the vector.
template <typename S> Vector3<S> z_cross(const Vector3<S>& v) { return axis_cross<kZ>(v); }

/// \brief \f$R_z(q_1)\,v\f$: a column-frame vector in base-frame coordinates.
/// \param s1 sin q1.
/// \param c1 cos q1.
/// \param v column-frame coordinates.
template <typename S> EIGEN_ALWAYS_INLINE Vector3<S> column_to_base(const S& s1, const S& c1, const Vector3<S>& v) {
  return {c1 * v.x() - s1 * v.y(), s1 * v.x() + c1 * v.y(), v.z()};
}

/// \brief \f$R_z(q_1)\,R\f$ for a rotation \p R given in the column frame.
/// \param s1 sin q1.
/// \param c1 cos q1.
/// \param R the rotation (or any matrix) in column-frame coordinates.
template <typename S> Matrix3<S> column_to_base(const S& s1, const S& c1, const Matrix3<S>& R) {
  Matrix3<S> out;
  for (int j = 0; j < 3; ++j) out.col(j) = column_to_base(s1, c1, Vector3<S>(R.col(j)));
  return out;
}

/// \brief \f$R_z(q_1)^T v\f$: a base-frame vector in column-frame coordinates.
/// \param s1 sin q1.
/// \param c1 cos q1.
/// \param v base-frame coordinates.
template <typename S> EIGEN_ALWAYS_INLINE Vector3<S> base_to_column(const S& s1, const S& c1, const Vector3<S>& v) {
  return {c1 * v.x() + s1 * v.y(), -s1 * v.x() + c1 * v.y(), v.z()};
}

}  // namespace detail
}  // namespace rpr
