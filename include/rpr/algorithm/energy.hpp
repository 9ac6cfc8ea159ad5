/// \file energy.hpp
/// \brief Kinetic and potential energy (rotors included in the kinetic energy).
#pragma once

#include "rpr/algorithm/gravity.hpp"

namespace rpr {

/// \brief Kinetic energy of the links, the payload and the rotors.
///
/// \f[ T = \tfrac12 \dot q^T M(q) \dot q \f]
/// Non-finite input is not checked (no branch on the hot path): the entries that depend on a NaN or an infinity come
/// out NaN or infinite.
/// \param model the manipulator.
/// \param q joint positions.
/// \param qd joint velocities.
template <typename Scalar, int N, typename Q, typename Qd>
Scalar kinetic_energy(const Model<Scalar, N>& model, const Eigen::MatrixBase<Q>& q_arg,
                      const Eigen::MatrixBase<Qd>& qd_arg) {
  const auto& q = detail::vector3_arg<Scalar>(q_arg);
  const auto& qd = detail::vector3_arg<Scalar>(qd_arg);
  return Scalar(0.5) * qd.dot(mass_matrix(model, q) * qd);
}

/// \brief Potential energy of the links and the payload in the gravity field, zero at the base origin.
///
/// \f[ V = -\sum_b m_b\, g_0 \cdot r_{c,b}(q) \f]
/// Non-finite input is not checked (no branch on the hot path): the entries that depend on a NaN or an infinity come
/// out NaN or infinite.
/// \param model the manipulator.
/// \param q joint positions.
template <typename Scalar, int N, typename Q>
Scalar potential_energy(const Model<Scalar, N>& model, const Eigen::MatrixBase<Q>& q_arg) {
  const auto& q = detail::vector3_arg<Scalar>(q_arg);
  const JointTrig<Scalar> t(q);
  const Vector3<Scalar> g = detail::base_to_column(t.s1, t.c1, model.gravity());
  return -g.dot(detail::first_moment(model, q(1), t.s3, t.c3));
}

/// \brief Total mechanical energy T + V.
/// Non-finite input is not checked (no branch on the hot path): the entries that depend on a NaN or an infinity come
/// out NaN or infinite.
/// \param model the manipulator.
/// \param q joint positions.
/// \param qd joint velocities.
template <typename Scalar, int N, typename Q, typename Qd>
Scalar total_energy(const Model<Scalar, N>& model, const Eigen::MatrixBase<Q>& q_arg,
                    const Eigen::MatrixBase<Qd>& qd_arg) {
  const auto& q = detail::vector3_arg<Scalar>(q_arg);
  const auto& qd = detail::vector3_arg<Scalar>(qd_arg);
  return kinetic_energy(model, q, qd) + potential_energy(model, q);
}

}  // namespace rpr
