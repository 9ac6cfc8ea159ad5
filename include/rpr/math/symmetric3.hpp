/// \file symmetric3.hpp
/// \brief The symmetric 3x3 systems of the mass matrix: solve and inverse by cofactors, skipping the entries that a
/// scheme has zero by structure.
///
/// M is symmetric with the upper triangle
/// \f[ M = \begin{bmatrix} a & b & c \\ \cdot & d & e \\ \cdot & \cdot & f \end{bmatrix} \f]
/// and c != 0 in general. A scheme may have b = 0 (no coupling of joints 1 and 2) and e = 0 (none of joints 2 and
/// 3); with both zero, q2 decouples and the (q1, q3) block is a 2x2 system. The pattern is a compile-time property
/// of the scheme (rpr/schemes/), so the zero products are not formed. Used by forward dynamics, its derivatives,
/// the end stops of the simulator and the batch lanes: one set of cofactor formulas for all of them.
#pragma once

#include <Eigen/Core>

#include "rpr/core/types.hpp"

namespace rpr {

/// \brief The upper triangle of a symmetric 3x3 matrix: entries (0,0), (0,1), (0,2), (1,1), (1,2), (2,2).
template <typename S> struct SymmetricEntries { S a, b, c, d, e, f; };

/// \brief Solves \f$M x = r\f$ for symmetric M with the zero pattern (\p HasB: b != 0, \p HasE: e != 0).
///
/// \f[ x = \frac{\mathrm{adj}(M)\, r}{\det M} \f]
/// with the 2x2 block solved alone when b = e = 0. M must be non-singular (for the mass matrix: positive definite).
/// \param m the upper triangle of M (entries outside the pattern are not read).
/// \param r the right-hand side.
template <bool HasB, bool HasE, typename S>
Vector3<S> solve_symmetric3(const SymmetricEntries<S>& m, const Vector3<S>& r);

/// \brief The inverse of symmetric M with the zero pattern, by cofactors.
///
/// \f[ M^{-1} = \frac{\mathrm{adj}(M)}{\det M} \f]
/// \param m the upper triangle of M (entries outside the pattern are not read).
template <bool HasB, bool HasE, typename S> Matrix3<S> inverse_symmetric3(const SymmetricEntries<S>& m);

namespace detail {

/// The cofactors A_ij of a symmetric M with the pattern (the adjugate's upper triangle) and det M = a A00 + b A01 +
/// c A02. For b = e = 0 only the 2x2 block's cofactors are set (A00 = f, A02 = -c, A22 = a, det = a f - c^2).
template <typename S> struct SymmetricCofactors { S A00, A01, A02, A11, A12, A22, det; };

template <bool HasB, bool HasE, typename S>
EIGEN_ALWAYS_INLINE SymmetricCofactors<S> symmetric3_cofactors(const SymmetricEntries<S>& m) {
  SymmetricCofactors<S> k;
  if constexpr (!HasB && !HasE) {
    k.A00 = m.f;
    k.A02 = -m.c;
    k.A22 = m.a;
    k.det = m.a * m.f - m.c * m.c;
  } else if constexpr (!HasB) {
    k.A00 = m.d * m.f - m.e * m.e;
    k.A01 = m.c * m.e;
    k.A02 = -(m.c * m.d);
    k.A11 = m.a * m.f - m.c * m.c;
    k.A12 = -(m.a * m.e);
    k.A22 = m.a * m.d;
    k.det = m.a * k.A00 + m.c * k.A02;
  } else {
    static_assert(HasE, "a pattern with b != 0 and e = 0 is not one of the schemes'");
    k.A00 = m.d * m.f - m.e * m.e;
    k.A01 = m.c * m.e - m.b * m.f;
    k.A02 = m.b * m.e - m.c * m.d;
    k.A11 = m.a * m.f - m.c * m.c;
    k.A12 = m.b * m.c - m.a * m.e;
    k.A22 = m.a * m.d - m.b * m.b;
    k.det = m.a * k.A00 + m.b * k.A01 + m.c * k.A02;
  }
  return k;
}

}  // namespace detail

template <bool HasB, bool HasE, typename S>
EIGEN_ALWAYS_INLINE Vector3<S> solve_symmetric3(const SymmetricEntries<S>& m, const Vector3<S>& r) {
  const detail::SymmetricCofactors<S> k = detail::symmetric3_cofactors<HasB, HasE>(m);
  if constexpr (!HasB && !HasE) {
    return {(k.A00 * r(0) + k.A02 * r(2)) / k.det, r(1) / m.d, (k.A02 * r(0) + k.A22 * r(2)) / k.det};
  } else {
    const S inv_det = S(1) / k.det;
    return {inv_det * (k.A00 * r(0) + k.A01 * r(1) + k.A02 * r(2)),
            inv_det * (k.A01 * r(0) + k.A11 * r(1) + k.A12 * r(2)),
            inv_det * (k.A02 * r(0) + k.A12 * r(1) + k.A22 * r(2))};
  }
}

template <bool HasB, bool HasE, typename S> Matrix3<S> inverse_symmetric3(const SymmetricEntries<S>& m) {
  const detail::SymmetricCofactors<S> k = detail::symmetric3_cofactors<HasB, HasE>(m);
  const S inv_det = S(1) / k.det;
  Matrix3<S> inv;
  if constexpr (!HasB && !HasE) {
    inv << k.A00 * inv_det, S(0), k.A02 * inv_det,  //
        S(0), S(1) / m.d, S(0),                     //
        k.A02 * inv_det, S(0), k.A22 * inv_det;
  } else {
    inv << k.A00 * inv_det, k.A01 * inv_det, k.A02 * inv_det,  //
        k.A01 * inv_det, k.A11 * inv_det, k.A12 * inv_det,     //
        k.A02 * inv_det, k.A12 * inv_det, k.A22 * inv_det;
  }
  return inv;
}

}  // namespace rpr
