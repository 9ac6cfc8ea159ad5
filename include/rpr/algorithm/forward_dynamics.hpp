/// \file forward_dynamics.hpp
/// \brief Forward dynamics: joint accelerations from joint-side generalized forces, by a closed-form 3x3 solve.
#pragma once

#include "rpr/algorithm/inverse_dynamics.hpp"

namespace rpr {

/// \brief Solves M x = b for the mass matrix of scheme \p N, using its zero pattern.
///
/// Scheme 2: M12 = M23 = 0, so q2 decouples and (q1, q3) is a 2x2 system. Scheme 1: M12 = 0. Scheme 3: full.
/// Closed form by cofactors (Cramer's rule on the symmetric matrix); M is positive definite for a valid model.
/// \param M the mass matrix (symmetric positive definite).
/// \param b the right-hand side.
template <int N, typename Scalar>
EIGEN_ALWAYS_INLINE Vector3<Scalar> solve_mass_matrix(const Matrix3<Scalar>& M, const Vector3<Scalar>& b) {
  const Scalar a = M(0, 0), c = M(0, 2), d = M(1, 1), f = M(2, 2);
  if constexpr (N == 2) {
    const Scalar det = a * f - c * c;
    return {(f * b(0) - c * b(2)) / det, b(1) / d, (a * b(2) - c * b(0)) / det};
  } else if constexpr (N == 1) {
    const Scalar e = M(1, 2);
    const Scalar A00 = d * f - e * e, A01 = c * e, A02 = -c * d, A11 = a * f - c * c, A12 = -a * e, A22 = a * d;
    const Scalar inv_det = Scalar(1) / (a * A00 + c * A02);
    return {inv_det * (A00 * b(0) + A01 * b(1) + A02 * b(2)), inv_det * (A01 * b(0) + A11 * b(1) + A12 * b(2)),
            inv_det * (A02 * b(0) + A12 * b(1) + A22 * b(2))};
  } else {
    const Scalar bb = M(0, 1), e = M(1, 2);
    const Scalar A00 = d * f - e * e, A01 = c * e - bb * f, A02 = bb * e - c * d;
    const Scalar A11 = a * f - c * c, A12 = bb * c - a * e, A22 = a * d - bb * bb;
    const Scalar inv_det = Scalar(1) / (a * A00 + bb * A01 + c * A02);
    return {inv_det * (A00 * b(0) + A01 * b(1) + A02 * b(2)), inv_det * (A01 * b(0) + A11 * b(1) + A12 * b(2)),
            inv_det * (A02 * b(0) + A12 * b(1) + A22 * b(2))};
  }
}

/// \brief Joint accelerations produced by joint-side generalized forces.
///
/// \f[ \ddot q = M(q)^{-1}
///               \left(\tau - C(q,\dot q)\dot q - G(q) - F(\dot q)\right) \f]
/// with M(q) the mass matrix including the reflected rotor inertias \f$I_{\rho j} n_j^2\f$ (mass_matrix()).
/// \param model the manipulator.
/// \param q joint positions.
/// \param qd joint velocities.
/// \param tau joint-side generalized forces (tau_j = n_j M_jD).
/// \param mode the friction sign: exact by default; FrictionSign::smooth for integration.
template <typename Scalar, int N>
Vector3<Scalar> forward_dynamics(const Model<Scalar, N>& model, const Vector3<Scalar>& q, const Vector3<Scalar>& qd,
                                 const Vector3<Scalar>& tau, FrictionSign mode = FrictionSign::exact) {
  const JointTrig<Scalar> t(q);
  const detail::MassMatrixEntries<Scalar> e = detail::mass_matrix_entries(model, q(1), t.s3, t.c3);
  const Vector3<Scalar> rhs = tau - detail::coriolis_vector<N>(e, qd) - detail::gravity_torque(model, q(1), t) -
                              friction_torque(model, qd, mode);
  return solve_mass_matrix<N>(detail::to_matrix(e), rhs);
}

}  // namespace rpr
