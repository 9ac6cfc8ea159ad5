/// \file inverse_dynamics.hpp
/// \brief Inverse dynamics: the joint-side generalized forces, and the motor torques, that produce a motion.
#pragma once

#include "rpr/algorithm/coriolis.hpp"
#include "rpr/algorithm/friction.hpp"
#include "rpr/algorithm/gravity.hpp"

namespace rpr {

/// \brief Joint-side generalized forces for a given motion (torques for joints 1 and 3 [N m], force for joint 2 [N]).
///
/// \f[ \tau = M(q)\ddot q + C(q,\dot q)\dot q + G(q) + F(\dot q) \f]
/// with M(q) the mass matrix including the reflected rotor inertias \f$I_{\rho j} n_j^2\f$ (mass_matrix())
/// (the paper's Lagrange equations, corrected: docs/errata.md). One evaluation: a sin/cos pair per revolute joint and
/// a few dozen flops; no allocation.
/// Non-finite input is not checked (no branch on the hot path): the entries that depend on a NaN or an infinity come
/// out NaN or infinite.
/// \param model the manipulator.
/// \param q joint positions.
/// \param qd joint velocities.
/// \param qdd joint accelerations.
/// \param mode the friction sign (exact by default, sgn 0 = 0).
template <typename Scalar, int N, typename Q, typename Qd, typename Qdd>
Vector3<Scalar> inverse_dynamics(const Model<Scalar, N>& model, const Eigen::MatrixBase<Q>& q,
                                 const Eigen::MatrixBase<Qd>& qd, const Eigen::MatrixBase<Qdd>& qdd,
                                 FrictionSign mode = FrictionSign::exact);

/// \brief Motor torques from joint-side generalized forces.
///
/// \f[ M_{jD} = \tau_j / n_j \f]
/// Non-finite input is not checked (no branch on the hot path): the entries that depend on a NaN or an infinity come
/// out NaN or infinite.
/// \param model the manipulator.
/// \param tau joint-side generalized forces.
template <typename Scalar, int N, typename Tau>
Vector3<Scalar> motor_torques(const Model<Scalar, N>& model, const Eigen::MatrixBase<Tau>& tau);

/// \brief Joint-side generalized forces from motor torques.
///
/// \f[ \tau_j = n_j M_{jD} \f]
/// Non-finite input is not checked (no branch on the hot path): the entries that depend on a NaN or an infinity come
/// out NaN or infinite.
/// \param model the manipulator.
/// \param motor motor torques M_D [N m].
template <typename Scalar, int N, typename Motor>
Vector3<Scalar> joint_torques(const Model<Scalar, N>& model, const Eigen::MatrixBase<Motor>& motor);

namespace detail {

/// The entries of M and the bias forces h = C(q, qd) qd + G(q) + F(qd) of one state.
template <typename Scalar> struct MassAndBias {
  MassMatrixEntries<Scalar> mass;
  Vector3<Scalar> bias;
};

/// \brief M and the bias forces from q2, sin and cos of q3 and the gravity vector in the column frame,
/// g = column_gravity(): the one evaluation that inverse and forward dynamics, per state and on the batch lanes,
/// share (\p vertical: see gravity_torque). g is asked for where it is used, so that it does not hold registers
/// through the mass matrix.
template <typename ModelT, typename ColumnGravity, typename Mode, typename Vertical = std::false_type,
          typename Scalar = typename ModelT::Scalar>
EIGEN_ALWAYS_INLINE MassAndBias<Scalar> mass_and_bias(const ModelT& model, const Scalar& q2, const Scalar& s3,
                                                      const Scalar& c3, const ColumnGravity& column_gravity,
                                                      const Vector3<Scalar>& qd, Mode mode, Vertical vertical = {}) {
  MassAndBias<Scalar> r;
  r.mass = mass_matrix_entries(model, q2, s3, c3);
  r.bias = coriolis_vector<ModelT::scheme>(r.mass, qd) + gravity_torque(model, q2, s3, c3, column_gravity(), vertical) +
           friction_torque(model, qd, mode);
  return r;
}

/// M and the bias forces of one state, gravity turned into the column frame by q1; for a floating-point model with a
/// vertical gravity (gravity_is_vertical) q1 does not enter and only q3's sine and cosine are formed.
template <typename Scalar, int N>
EIGEN_ALWAYS_INLINE MassAndBias<Scalar> mass_and_bias(const Model<Scalar, N>& model, const Vector3<Scalar>& q,
                                                      const Vector3<Scalar>& qd, FrictionSign mode) {
  if constexpr (std::is_floating_point<Scalar>::value) {
    if (gravity_is_vertical(model)) {
      Scalar s3, c3;
      sin_cos1(q(2), s3, c3);
      const auto column_gravity = [&] { return vertical_column_gravity(model, q(0)); };
      return mass_and_bias(model, q(1), s3, c3, column_gravity, qd, mode, std::true_type{});
    }
  }
  const JointTrig<Scalar> t(q);
  const auto column_gravity = [&] { return base_to_column(t.s1, t.c1, model.gravity()); };
  return mass_and_bias(model, q(1), t.s3, t.c3, column_gravity, qd, mode);
}

}  // namespace detail

template <typename Scalar, int N, typename Q, typename Qd, typename Qdd>
Vector3<Scalar> inverse_dynamics(const Model<Scalar, N>& model, const Eigen::MatrixBase<Q>& q_arg,
                                 const Eigen::MatrixBase<Qd>& qd_arg, const Eigen::MatrixBase<Qdd>& qdd_arg,
                                 FrictionSign mode) {
  const auto& q = detail::vector3_arg<Scalar>(q_arg);
  const auto& qd = detail::vector3_arg<Scalar>(qd_arg);
  const auto& qdd = detail::vector3_arg<Scalar>(qdd_arg);
  const detail::MassAndBias<Scalar> r = detail::mass_and_bias(model, q, qd, mode);
  return detail::mass_matrix_times<N>(r.mass, qdd) + r.bias;
}

template <typename Scalar, int N, typename Tau>
Vector3<Scalar> motor_torques(const Model<Scalar, N>& model, const Eigen::MatrixBase<Tau>& tau_arg) {
  const auto& tau = detail::vector3_arg<Scalar>(tau_arg);
  const auto& d = model.parameters().drives;
  return {tau(0) / d[0].gear_ratio, tau(1) / d[1].gear_ratio, tau(2) / d[2].gear_ratio};
}

template <typename Scalar, int N, typename Motor>
Vector3<Scalar> joint_torques(const Model<Scalar, N>& model, const Eigen::MatrixBase<Motor>& motor_arg) {
  const auto& motor = detail::vector3_arg<Scalar>(motor_arg);
  const auto& d = model.parameters().drives;
  return {motor(0) * d[0].gear_ratio, motor(1) * d[1].gear_ratio, motor(2) * d[2].gear_ratio};
}

}  // namespace rpr
