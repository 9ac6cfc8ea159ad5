/// \file coriolis.hpp
/// \brief The Coriolis and centrifugal terms: the matrix C(q, qd) in Christoffel form and the vector C(q, qd) qd.
#pragma once

#include "rpr/mass_matrix.hpp"

namespace rpr {
namespace detail {

/// C qd from the partials of M: only q2 and q3 enter M, so with D_p = dM/dq_p
/// \f$ C\dot q = \sum_p \dot q_p D_p \dot q - \tfrac12 e_p\, \dot q^T D_p \dot q \f$.
template <typename Scalar, int N>
Vector3<Scalar> coriolis_vector(const MassMatrixPartials<Scalar>& d, const Vector3<Scalar>& qd) {
  const Vector3<Scalar> v3 = d.dq3 * qd;
  Vector3<Scalar> out = qd(2) * v3;
  out(2) -= Scalar(0.5) * qd.dot(v3);
  if constexpr (N == 3) {
    const Vector3<Scalar> v2 = d.dq2 * qd;
    out += qd(1) * v2;
    out(1) -= Scalar(0.5) * qd.dot(v2);
  }
  return out;
}

}  // namespace detail

/// \brief Coriolis matrix in Christoffel form, so that \f$\dot M - 2C\f$ is skew-symmetric.
///
/// \f[ C_{kj} = \sum_i \Gamma_{kij} \dot q_i,\quad
///     \Gamma_{kij} = \tfrac12\left(\frac{\partial M_{kj}}{\partial q_i} + \frac{\partial M_{ki}}{\partial q_j}
///                    - \frac{\partial M_{ij}}{\partial q_k}\right) \f]
/// which, as only q2 and q3 enter M, is
/// \f$ C = \tfrac12 \sum_{p=2,3} \left(\dot q_p D_p + (D_p\dot q) e_p^T - e_p (D_p \dot q)^T\right) \f$.
/// \param model the manipulator.
/// \param q joint positions.
/// \param qd joint velocities.
template <typename Scalar, int N>
Matrix3<Scalar> coriolis_matrix(const Model<Scalar, N>& model, const Vector3<Scalar>& q, const Vector3<Scalar>& qd) {
  const MassMatrixPartials<Scalar> d = mass_matrix_partials(model, q);
  const Vector3<Scalar> v3 = d.dq3 * qd;
  Matrix3<Scalar> C = qd(2) * d.dq3;
  C.col(2) += v3;
  C.row(2) -= v3.transpose();
  if constexpr (N == 3) {
    const Vector3<Scalar> v2 = d.dq2 * qd;
    C += qd(1) * d.dq2;
    C.col(1) += v2;
    C.row(1) -= v2.transpose();
  }
  return Scalar(0.5) * C;
}

/// \brief The Coriolis and centrifugal generalized forces.
///
/// \f[ C(q,\dot q)\,\dot q = \dot M \dot q - \tfrac12 \frac{\partial}{\partial q}\left(\dot q^T M \dot q\right) \f]
/// \param model the manipulator.
/// \param q joint positions.
/// \param qd joint velocities.
template <typename Scalar, int N>
Vector3<Scalar> coriolis_vector(const Model<Scalar, N>& model, const Vector3<Scalar>& q, const Vector3<Scalar>& qd) {
  return detail::coriolis_vector<Scalar, N>(mass_matrix_partials(model, q), qd);
}

}  // namespace rpr
