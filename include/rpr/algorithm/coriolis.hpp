/// \file coriolis.hpp
/// \brief The Coriolis and centrifugal terms: the matrix C(q, qd) in Christoffel form and the vector C(q, qd) qd.
#pragma once

#include "rpr/algorithm/mass_matrix.hpp"

namespace rpr {

/// \brief Coriolis matrix in Christoffel form, so that \f$\dot M - 2C\f$ is skew-symmetric.
///
/// \f[ C_{kj} = \sum_i \Gamma_{kij} \dot q_i,\quad
///     \Gamma_{kij} = \tfrac12\left(\frac{\partial M_{kj}}{\partial q_i} + \frac{\partial M_{ki}}{\partial q_j}
///                    - \frac{\partial M_{ij}}{\partial q_k}\right) \f]
/// which, as only q2 and q3 enter M, is
/// \f$ C = \tfrac12 \sum_{p=2,3} \left(\dot q_p D_p + (D_p\dot q) e_p^T - e_p (D_p \dot q)^T\right) \f$,
/// evaluated on the non-zero entries of the partials D_p.
/// Non-finite input is not checked (no branch on the hot path): the entries that depend on a NaN or an infinity come
/// out NaN or infinite.
/// \param model the manipulator.
/// \param q joint positions.
/// \param qd joint velocities.
template <typename Scalar, int N, typename Q, typename Qd>
Matrix3<Scalar> coriolis_matrix(const Model<Scalar, N>& model, const Eigen::MatrixBase<Q>& q,
                                const Eigen::MatrixBase<Qd>& qd);

/// \brief The Coriolis and centrifugal generalized forces.
///
/// \f[ C(q,\dot q)\,\dot q = \dot M \dot q - \tfrac12 \frac{\partial}{\partial q}\left(\dot q^T M \dot q\right) \f]
/// Non-finite input is not checked (no branch on the hot path): the entries that depend on a NaN or an infinity come
/// out NaN or infinite.
/// \param model the manipulator.
/// \param q joint positions.
/// \param qd joint velocities.
template <typename Scalar, int N, typename Q, typename Qd>
Vector3<Scalar> coriolis_vector(const Model<Scalar, N>& model, const Eigen::MatrixBase<Q>& q,
                                const Eigen::MatrixBase<Qd>& qd);

namespace detail {

/// C qd from the non-zero entries of the partials of M. With D_p = dM/dq_p,
/// \f$ C\dot q = \sum_p \dot q_p D_p \dot q - \tfrac12 e_p\, \dot q^T D_p \dot q \f$, worked out (indices from 1):
/// \f$ (C\dot q)_1 = (d_{11}\dot q_1 + d_{13}\dot q_3)\dot q_3 + e_{11}\dot q_1\dot q_2 \f$,
/// \f$ (C\dot q)_2 = d_{23}\dot q_3^2 - \tfrac12 e_{11}\dot q_1^2 \f$,
/// \f$ (C\dot q)_3 = -\tfrac12 d_{11}\dot q_1^2 \f$ with d = dM/dq3, e = dM/dq2 (MassMatrixEntries): the d13 and d23
/// terms of the third row cancel exactly and are not computed.
template <int N, typename Scalar>
EIGEN_ALWAYS_INLINE Vector3<Scalar> coriolis_vector(const MassMatrixEntries<Scalar>& e, const Vector3<Scalar>& qd) {
  const Scalar half(0.5);
  Vector3<Scalar> out((e.d11 * qd(0) + e.d13 * qd(2)) * qd(2), Scalar(0), -half * e.d11 * qd(0) * qd(0));
  if constexpr (Scheme<N>::has_m23) out(1) = e.d23 * qd(2) * qd(2);
  if constexpr (Scheme<N>::m11_depends_on_q2) {
    out(0) += e.e11 * qd(0) * qd(1);
    out(1) -= half * e.e11 * qd(0) * qd(0);
  }
  return out;
}

}  // namespace detail

template <typename Scalar, int N, typename Q, typename Qd>
Matrix3<Scalar> coriolis_matrix(const Model<Scalar, N>& model, const Eigen::MatrixBase<Q>& q_arg,
                                const Eigen::MatrixBase<Qd>& qd_arg) {
  const auto& q = detail::vector3_arg<Scalar>(q_arg);
  const auto& qd = detail::vector3_arg<Scalar>(qd_arg);
  Scalar s, c;
  detail::sin_cos(q(2), s, c);
  const detail::MassMatrixEntries<Scalar> e = detail::mass_matrix_entries(model, q(1), s, c);
  // p = 3: D3 qd = (v0, v1, v2); the (3,3) entry qd3 * 0 + v2 - v2 and the (3,2) entry qd3 d23 - d23 qd3 vanish.
  const Scalar v0 = e.d11 * qd(0) + e.d13 * qd(2), v1 = e.d23 * qd(2);
  Matrix3<Scalar> C;
  C << qd(2) * e.d11, Scalar(0), qd(2) * e.d13 + v0,  //
      Scalar(0), Scalar(0), qd(2) * e.d23 + v1,       //
      qd(2) * e.d13 - v0, Scalar(0), Scalar(0);
  if constexpr (Scheme<N>::m11_depends_on_q2) {  // p = 2: D2 qd = (e11 qd1, 0, 0)
    C(0, 0) += qd(1) * e.e11;
    C(0, 1) += e.e11 * qd(0);
    C(1, 0) -= e.e11 * qd(0);
  }
  return Scalar(0.5) * C;
}

template <typename Scalar, int N, typename Q, typename Qd>
Vector3<Scalar> coriolis_vector(const Model<Scalar, N>& model, const Eigen::MatrixBase<Q>& q_arg,
                                const Eigen::MatrixBase<Qd>& qd_arg) {
  const auto& q = detail::vector3_arg<Scalar>(q_arg);
  const auto& qd = detail::vector3_arg<Scalar>(qd_arg);
  Scalar s, c;
  detail::sin_cos(q(2), s, c);
  return detail::coriolis_vector<N>(detail::mass_matrix_entries(model, q(1), s, c), qd);
}

}  // namespace rpr
