/// \file jacobian.hpp
/// \brief The gripper's geometric Jacobian, its time derivative times qd, and the gripper twist.
#pragma once

#include "rpr/algorithm/kinematics.hpp"

namespace rpr {

/// \brief Geometric Jacobian of the gripper point O3 in the base frame, rows [linear velocity; angular velocity].
///
/// \f[ \begin{bmatrix} v_{O3} \\ \omega_3 \end{bmatrix} = J(q)\,\dot q,\quad
///     J = \begin{bmatrix} R_z(z_0\times x) & R_z d_2 & R_z(u\times\rho) \\ z_0 & 0 & R_z u \end{bmatrix} \f]
/// with x the gripper and \f$\rho\f$ the gripper relative to the pivot, in the column frame.
/// (Pinocchio's LOCAL_WORLD_ALIGNED convention.)
/// Non-finite input is not checked (no branch on the hot path): the entries that depend on a NaN or an infinity come
/// out NaN or infinite.
/// \param model the manipulator.
/// \param q joint positions.
template <typename Scalar, int N, typename Q>
Matrix63<Scalar> gripper_jacobian(const Model<Scalar, N>& model, const Eigen::MatrixBase<Q>& q_arg) {
  const auto& q = detail::vector3_arg<Scalar>(q_arg);
  using T = Scheme<N>;
  const JointTrig<Scalar> t(q);
  const Vector3<Scalar> rho = detail::gripper_arm(model, t.s3, t.c3);
  const Vector3<Scalar> x = detail::pivot(model, q(1)) + rho;
  const Vector3<Scalar> u = detail::unit<Scalar, T::joint3_axis>();
  Matrix63<Scalar> J = Matrix63<Scalar>::Zero();
  J.template block<3, 1>(0, 0) = detail::column_to_base(t.s1, t.c1, detail::z_cross(x));
  J.template block<3, 1>(0, 1) = detail::column_to_base(t.s1, t.c1, detail::unit<Scalar, T::slide_axis>());
  J.template block<3, 1>(0, 2) = detail::column_to_base(t.s1, t.c1, detail::axis_cross<T::joint3_axis>(rho));
  J(5, 0) = Scalar(1);
  J.template block<3, 1>(3, 2) = detail::column_to_base(t.s1, t.c1, u);
  return J;
}

/// \brief The gripper twist (linear velocity of O3; angular velocity), base frame.
///
/// \f[ \begin{bmatrix} v_{O3} \\ \omega_3 \end{bmatrix} = J(q)\,\dot q \f]
/// Non-finite input is not checked (no branch on the hot path): the entries that depend on a NaN or an infinity come
/// out NaN or infinite.
/// \param model the manipulator.
/// \param q joint positions.
/// \param qd joint velocities.
template <typename Scalar, int N, typename Q, typename Qd>
Vector6<Scalar> gripper_velocity(const Model<Scalar, N>& model, const Eigen::MatrixBase<Q>& q_arg,
                                 const Eigen::MatrixBase<Qd>& qd_arg) {
  const auto& q = detail::vector3_arg<Scalar>(q_arg);
  const auto& qd = detail::vector3_arg<Scalar>(qd_arg);
  return gripper_jacobian(model, q) * qd;
}

/// \brief The velocity-product part of the gripper acceleration, \f$\dot J(q,\dot q)\,\dot q\f$.
///
/// \f[ \dot J \dot q = \begin{bmatrix} R_z\left(\dot q_3^2\, u\times(u\times\rho)
///     + 2\dot q_1 z_0\times(\dot q_2 d_2 + \dot q_3 u\times\rho) + \dot q_1^2 z_0\times(z_0\times x)\right)
///     \\ \dot q_1 \dot q_3\, R_z (z_0 \times u) \end{bmatrix} \f]
/// so that the gripper acceleration is \f$J\ddot q + \dot J\dot q\f$.
/// Non-finite input is not checked (no branch on the hot path): the entries that depend on a NaN or an infinity come
/// out NaN or infinite.
/// \param model the manipulator.
/// \param q joint positions.
/// \param qd joint velocities.
template <typename Scalar, int N, typename Q, typename Qd>
Vector6<Scalar> gripper_jacobian_dot_times_qd(const Model<Scalar, N>& model, const Eigen::MatrixBase<Q>& q_arg,
                                              const Eigen::MatrixBase<Qd>& qd_arg) {
  const auto& q = detail::vector3_arg<Scalar>(q_arg);
  const auto& qd = detail::vector3_arg<Scalar>(qd_arg);
  using T = Scheme<N>;
  constexpr int U = T::joint3_axis;
  const JointTrig<Scalar> t(q);
  const Vector3<Scalar> rho = detail::gripper_arm(model, t.s3, t.c3);
  const Vector3<Scalar> x = detail::pivot(model, q(1)) + rho;
  const Vector3<Scalar> u_rho = detail::axis_cross<U>(rho);
  const Vector3<Scalar> xd = qd(1) * detail::unit<Scalar, T::slide_axis>() + qd(2) * u_rho;
  const Vector3<Scalar> a = qd(2) * qd(2) * detail::axis_cross<U>(u_rho) + Scalar(2) * qd(0) * detail::z_cross(xd) +
                            qd(0) * qd(0) * detail::z_cross(detail::z_cross(x));
  Vector6<Scalar> out;
  out.template head<3>() = detail::column_to_base(t.s1, t.c1, a);
  out.template tail<3>() =
      detail::column_to_base(t.s1, t.c1, Vector3<Scalar>(qd(0) * qd(2) * detail::z_cross(detail::unit<Scalar, U>())));
  return out;
}

}  // namespace rpr
