/// \file kinematics.hpp
/// \brief Forward kinematics: link frames, gripper pose, centre-of-mass motion, link angular velocities and
/// accelerations (the paper's first part, corrected: docs/errata.md).
#pragma once

#include <array>

#include "rpr/algorithm/mass_matrix.hpp"

namespace rpr {

/// \brief Position, velocity and acceleration of the links' centres of mass (base frame), and the links' angular
/// velocity omega_i and angular acceleration epsilon_i, each in its own frame i as the paper gives them.
template <typename Scalar> struct LinkKinematics {
  std::array<Vector3<Scalar>, 3> com_position;
  std::array<Vector3<Scalar>, 3> com_velocity;
  std::array<Vector3<Scalar>, 3> com_acceleration;
  std::array<Vector3<Scalar>, 3> angular_velocity;      ///< omega_i in frame i
  std::array<Vector3<Scalar>, 3> angular_acceleration;  ///< epsilon_i in frame i
};

/// \brief The link frames A_01, A_02, A_03 of docs/model.md (4x4 homogeneous, frame i in the base frame).
///
/// \f[ A_{0i} = A_1 \cdots A_i = \begin{bmatrix} R_z(q_1) R_{Ci}(q) & R_z(q_1)\, o_{Ci}(q) \\ 0 & 1 \end{bmatrix} \f]
/// Non-finite input is not checked (no branch on the hot path): the entries that depend on a NaN or an infinity come
/// out NaN or infinite.
/// \param model the manipulator.
/// \param q joint positions.
template <typename Scalar, int N, typename Q>
std::array<Matrix4<Scalar>, 3> link_frames(const Model<Scalar, N>& model, const Eigen::MatrixBase<Q>& q);

/// \brief Gripper pose A_03: frame 3, origin at the gripper point O3, z3 along link 3.
/// Non-finite input is not checked (no branch on the hot path): the entries that depend on a NaN or an infinity come
/// out NaN or infinite.
/// \param model the manipulator.
/// \param q joint positions.
template <typename Scalar, int N, typename Q>
Matrix4<Scalar> gripper_pose(const Model<Scalar, N>& model, const Eigen::MatrixBase<Q>& q);

/// \brief Gripper point O3 in the base frame (docs/model.md's "gripper O3" of each scheme).
///
/// \f[ O_3 = R_z(q_1)\left(p_0 + q_2 d_2 + \mathrm{Rot}_u(q_3)\, o_3^0\right) \f]
/// Non-finite input is not checked (no branch on the hot path): the entries that depend on a NaN or an infinity come
/// out NaN or infinite.
/// \param model the manipulator.
/// \param q joint positions.
template <typename Scalar, int N, typename Q>
Vector3<Scalar> gripper_position(const Model<Scalar, N>& model, const Eigen::MatrixBase<Q>& q);

/// \brief Centre-of-mass motion and link angular velocities/accelerations.
///
/// A point with column-frame coordinates x(q2, q3) moves in the base frame with
/// \f[ v = R_z(\dot x + \Omega \times x),\quad
///     a = R_z(\ddot x + 2\Omega\times\dot x + \dot\Omega \times x + \Omega\times(\Omega\times x)),\quad
///     \Omega = \dot q_1 z_0 \f]
/// and link i's angular velocity in its frame is \f$\omega_i = R_{Ci}^T(\dot q_1 z_0 + \delta_{i3} \dot q_3 u)\f$,
/// \f$\varepsilon_i = \dot\omega_i\f$ (components in frame i).
/// Non-finite input is not checked (no branch on the hot path): the entries that depend on a NaN or an infinity come
/// out NaN or infinite.
/// \param model the manipulator.
/// \param q joint positions.
/// \param qd joint velocities.
/// \param qdd joint accelerations.
template <typename Scalar, int N, typename Q, typename Qd, typename Qdd>
LinkKinematics<Scalar> link_kinematics(const Model<Scalar, N>& model, const Eigen::MatrixBase<Q>& q,
                                       const Eigen::MatrixBase<Qd>& qd, const Eigen::MatrixBase<Qdd>& qdd);

namespace detail {

template <typename Scalar> Matrix4<Scalar> homogeneous(const Matrix3<Scalar>& R, const Vector3<Scalar>& p) {
  Matrix4<Scalar> A = Matrix4<Scalar>::Identity();
  A.template topLeftCorner<3, 3>() = R;
  A.template topRightCorner<3, 1>() = p;
  return A;
}

/// Pivot p(q2) = p0 + q2 d2: the origin of frame 2, about which link 3 turns.
template <typename Scalar, int N> Vector3<Scalar> pivot(const Model<Scalar, N>& model, const Scalar& q2) {
  Vector3<Scalar> p = Scheme<N>::template pivot0<Scalar>(model.l1(), model.l2());
  p(Scheme<N>::slide_axis) += q2;
  return p;
}

/// Gripper O3 relative to the pivot, column frame.
template <typename Scalar, int N>
Vector3<Scalar> gripper_arm(const Model<Scalar, N>& model, const Scalar& s3, const Scalar& c3) {
  return rotate_about<Scheme<N>::joint3_axis>(s3, c3, Scheme<N>::template gripper0<Scalar>(model.l3()));
}

/// R_C3(q3) = Rot_u(q3) R_C3(0).
template <int N, typename Scalar> Matrix3<Scalar> rotation_C3(const Scalar& s3, const Scalar& c3) {
  return rotation_about<Scheme<N>::joint3_axis>(s3, c3) * Scheme<N>::template R_C3_zero<Scalar>();
}

}  // namespace detail

template <typename Scalar, int N, typename Q>
std::array<Matrix4<Scalar>, 3> link_frames(const Model<Scalar, N>& model, const Eigen::MatrixBase<Q>& q_arg) {
  const auto& q = detail::vector3_arg<Scalar>(q_arg);
  using T = Scheme<N>;
  const JointTrig<Scalar> t(q);
  const Vector3<Scalar> p = detail::pivot(model, q(1));
  const Matrix3<Scalar> R3 = detail::rotation_C3<N>(t.s3, t.c3);
  const Vector3<Scalar> o3 = p + detail::gripper_arm(model, t.s3, t.c3);
  return {detail::homogeneous(detail::column_to_base(t.s1, t.c1, T::template R_C1<Scalar>()),
                              detail::column_to_base(t.s1, t.c1, T::template origin1<Scalar>(model.l1()))),
          detail::homogeneous(detail::column_to_base(t.s1, t.c1, T::template R_C2<Scalar>()),
                              detail::column_to_base(t.s1, t.c1, p)),
          detail::homogeneous(detail::column_to_base(t.s1, t.c1, R3), detail::column_to_base(t.s1, t.c1, o3))};
}

template <typename Scalar, int N, typename Q>
Matrix4<Scalar> gripper_pose(const Model<Scalar, N>& model, const Eigen::MatrixBase<Q>& q_arg) {
  const auto& q = detail::vector3_arg<Scalar>(q_arg);
  const JointTrig<Scalar> t(q);
  const Vector3<Scalar> o3 = detail::pivot(model, q(1)) + detail::gripper_arm(model, t.s3, t.c3);
  return detail::homogeneous(detail::column_to_base(t.s1, t.c1, detail::rotation_C3<N>(t.s3, t.c3)),
                             detail::column_to_base(t.s1, t.c1, o3));
}

template <typename Scalar, int N, typename Q>
Vector3<Scalar> gripper_position(const Model<Scalar, N>& model, const Eigen::MatrixBase<Q>& q_arg) {
  const auto& q = detail::vector3_arg<Scalar>(q_arg);
  const JointTrig<Scalar> t(q);
  return detail::column_to_base(t.s1, t.c1,
                                Vector3<Scalar>(detail::pivot(model, q(1)) + detail::gripper_arm(model, t.s3, t.c3)));
}

template <typename Scalar, int N, typename Q, typename Qd, typename Qdd>
LinkKinematics<Scalar> link_kinematics(const Model<Scalar, N>& model, const Eigen::MatrixBase<Q>& q_arg,
                                       const Eigen::MatrixBase<Qd>& qd_arg, const Eigen::MatrixBase<Qdd>& qdd_arg) {
  const auto& q = detail::vector3_arg<Scalar>(q_arg);
  const auto& qd = detail::vector3_arg<Scalar>(qd_arg);
  const auto& qdd = detail::vector3_arg<Scalar>(qdd_arg);
  using T = Scheme<N>;
  constexpr int U = T::joint3_axis;
  // std::sin and std::cos, one angle at a time, rather than the two-lane path of JointTrig(q): with that, GCC 12's
  // SLP vectoriser made this function slower (90 -> 110 ns per call measured, where the other callers got faster).
  Scalar s1, c1, s3, c3;
  detail::sin_cos(q(0), s1, c1);
  detail::sin_cos(q(2), s3, c3);
  const JointTrig<Scalar> t(s1, c1, s3, c3);
  const auto& links = model.link_bodies();  // with the drives that ride on them
  const Vector3<Scalar> d2 = detail::unit<Scalar, T::slide_axis>();
  const Vector3<Scalar> u = detail::unit<Scalar, U>();
  const Vector3<Scalar> z = detail::unit<Scalar, kZ>();
  const Vector3<Scalar> p = detail::pivot(model, q(1));
  const Matrix3<Scalar> R[3] = {T::template R_C1<Scalar>(), T::template R_C2<Scalar>(),
                                detail::rotation_C3<N>(t.s3, t.c3)};
  const Vector3<Scalar> rho = detail::rotate_about<U>(
      t.s3, t.c3,
      Vector3<Scalar>(T::template gripper0<Scalar>(model.l3()) + T::template R_C3_zero<Scalar>() * links[2].com));
  const Vector3<Scalar> u_rho = detail::axis_cross<U>(rho);
  const Vector3<Scalar> x[3] = {T::template origin1<Scalar>(model.l1()) + R[0] * links[0].com, p + R[1] * links[1].com,
                                p + rho};
  const Vector3<Scalar> xd[3] = {Vector3<Scalar>::Zero(), qd(1) * d2, qd(1) * d2 + qd(2) * u_rho};
  const Vector3<Scalar> xdd[3] = {Vector3<Scalar>::Zero(), qdd(1) * d2,
                                  qdd(1) * d2 + qdd(2) * u_rho + qd(2) * qd(2) * detail::axis_cross<U>(u_rho)};
  LinkKinematics<Scalar> out;
  for (int i = 0; i < 3; ++i) {
    const Vector3<Scalar> zx = detail::z_cross(x[i]);
    out.com_position[i] = detail::column_to_base(t.s1, t.c1, x[i]);
    out.com_velocity[i] = detail::column_to_base(t.s1, t.c1, Vector3<Scalar>(xd[i] + qd(0) * zx));
    out.com_acceleration[i] =
        detail::column_to_base(t.s1, t.c1,
                               Vector3<Scalar>(xdd[i] + Scalar(2) * qd(0) * detail::z_cross(xd[i]) + qdd(0) * zx +
                                               qd(0) * qd(0) * detail::z_cross(zx)));
    Vector3<Scalar> w = qd(0) * z, e = qdd(0) * z;
    if (i == 2) {
      w += qd(2) * u;
      e += qdd(2) * u + qd(0) * qd(2) * detail::z_cross(u);
    }
    out.angular_velocity[i] = R[i].transpose() * w;
    out.angular_acceleration[i] = R[i].transpose() * e;
  }
  return out;
}

}  // namespace rpr
