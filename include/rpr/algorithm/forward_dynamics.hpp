/// \file forward_dynamics.hpp
/// \brief Forward dynamics: joint accelerations from joint-side generalized forces, by a closed-form 3x3 solve.
#pragma once

#include "rpr/algorithm/inverse_dynamics.hpp"

namespace rpr {

/// \brief Joint accelerations produced by joint-side generalized forces.
///
/// \f[ \ddot q = M(q)^{-1}
///               \left(\tau - C(q,\dot q)\dot q - G(q) - F(\dot q)\right) \f]
/// with M(q) the mass matrix including the reflected rotor inertias \f$I_{\rho j} n_j^2\f$ (mass_matrix()), solved
/// by cofactors with the scheme's zero pattern (rpr/math/symmetric3.hpp).
/// Non-finite input is not checked (no branch on the hot path): the entries that depend on a NaN or an infinity come
/// out NaN or infinite.
/// \param model the manipulator.
/// \param q joint positions.
/// \param qd joint velocities.
/// \param tau joint-side generalized forces (tau_j = n_j M_jD).
/// \param mode the friction sign: exact by default; FrictionSign::smooth for integration.
template <typename Scalar, int N, typename Q, typename Qd, typename Tau>
Vector3<Scalar> forward_dynamics(const Model<Scalar, N>& model, const Eigen::MatrixBase<Q>& q,
                                 const Eigen::MatrixBase<Qd>& qd, const Eigen::MatrixBase<Tau>& tau,
                                 FrictionSign mode = FrictionSign::exact);

/// \brief Solves M x = b for a matrix with the zero pattern of scheme \p N's mass matrix (symmetric).
///
/// Scheme 2: M12 = M23 = 0, so q2 decouples and (q1, q3) is a 2x2 system. Scheme 1: M12 = 0. Scheme 3: full.
/// \f[ x = \frac{\mathrm{adj}(M)\, b}{\det M} \f]
/// Non-finite input is not checked (no branch on the hot path): the entries that depend on a NaN or an infinity come
/// out NaN or infinite.
/// \param M the matrix (symmetric, non-singular; only its upper triangle is read).
/// \param b the right-hand side.
template <int N, typename Scalar> Vector3<Scalar> solve_mass_matrix(const Matrix3<Scalar>& M, const Vector3<Scalar>& b);

template <typename Scalar, int N, typename Q, typename Qd, typename Tau>
Vector3<Scalar> forward_dynamics(const Model<Scalar, N>& model, const Eigen::MatrixBase<Q>& q_arg,
                                 const Eigen::MatrixBase<Qd>& qd_arg, const Eigen::MatrixBase<Tau>& tau_arg,
                                 FrictionSign mode) {
  const auto& q = detail::vector3_arg<Scalar>(q_arg);
  const auto& qd = detail::vector3_arg<Scalar>(qd_arg);
  const auto& tau = detail::vector3_arg<Scalar>(tau_arg);
  const detail::MassAndBias<Scalar> r = detail::mass_and_bias(model, q, qd, mode);
  return detail::solve_mass_matrix<N>(r.mass, Vector3<Scalar>(tau - r.bias));
}

template <int N, typename Scalar>
EIGEN_ALWAYS_INLINE Vector3<Scalar> solve_mass_matrix(const Matrix3<Scalar>& M, const Vector3<Scalar>& b) {
  const SymmetricEntries<Scalar> m{M(0, 0), M(0, 1), M(0, 2), M(1, 1), M(1, 2), M(2, 2)};
  return solve_symmetric3<Scheme<N>::has_m12, Scheme<N>::has_m23>(m, b);
}

}  // namespace rpr
