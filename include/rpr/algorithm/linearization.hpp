/// \file linearization.hpp
/// \brief The state-space linearization of the equations of motion about a state and an input, for LQR, MPC and
/// observers (docs/derivatives_and_ik.md, "Linearization").
#pragma once

#include "rpr/algorithm/derivatives.hpp"

namespace rpr {

/// \brief The side of the drives on which the input u of linearize() is given.
enum class InputSide {
  motor,  ///< u = M_D, the motor torques [N m]; the joints get tau = n o u
  joint,  ///< u = tau, the joint-side generalized forces [N m, N, N m]
};

/// \brief The linearized equations of motion about (x, u): \f$\dot x \approx \dot x_0 + A\,\delta x + B\,\delta u\f$.
template <typename Scalar> struct StateSpace {
  Matrix6<Scalar> A{Matrix6<Scalar>::Zero()};     ///< d xdot / d x, x = (q, qd)
  Matrix63<Scalar> B{Matrix63<Scalar>::Zero()};   ///< d xdot / d u
  Vector6<Scalar> xdot{Vector6<Scalar>::Zero()};  ///< xdot at the point: (qd, qdd); zero at an equilibrium
};

/// \brief The state-space matrices A (6x6) and B (6x3) of the equations of motion about the state (q, qd) and the
/// input u, from the closed-form derivatives of forward dynamics (forward_dynamics_derivatives()).
///
/// With the state \f$x = (q, \dot q)\f$ and \f$\dot x = f(x, u) = (\dot q,\ \ddot q(q, \dot q, \tau(u)))\f$:
/// \f[ A = \frac{\partial f}{\partial x} = \begin{bmatrix} 0 & I \\ \partial\ddot q/\partial q &
///     \partial\ddot q/\partial\dot q \end{bmatrix},\qquad
///     B = \frac{\partial f}{\partial u} = \begin{bmatrix} 0 \\ M(q)^{-1}\,\partial\tau/\partial u \end{bmatrix},
///     \qquad \frac{\partial\tau}{\partial u} = \begin{cases} \mathrm{diag}(n) & \text{motor-side input}
///     \\ I & \text{joint-side input} \end{cases} \f]
/// M includes the reflected rotor inertias. For a feedback law \f$u = u(x)\f$ the closed loop's Jacobian is
/// \f$A + B\,\partial u/\partial x\f$.
/// \param model the manipulator.
/// \param q joint positions [rad, m, rad].
/// \param qd joint velocities [rad/s, m/s, rad/s].
/// \param u the input: motor torques M_D [N m] (InputSide::motor) or joint-side generalized forces (InputSide::joint).
/// \param input the side of the drives u is given on (motor by default).
/// \param mode the friction sign (exact by default: no derivative of the Coulomb term; FrictionSign::smooth for
///        the differentiable model a simulator integrates).
/// \return A, B and xdot at the point.
template <typename Scalar, int N, typename Q, typename Qd, typename U>
StateSpace<Scalar> linearize(const Model<Scalar, N>& model, const Eigen::MatrixBase<Q>& q,
                             const Eigen::MatrixBase<Qd>& qd, const Eigen::MatrixBase<U>& u,
                             InputSide input = InputSide::motor, FrictionSign mode = FrictionSign::exact);

template <typename Scalar, int N, typename Q, typename Qd, typename U>
StateSpace<Scalar> linearize(const Model<Scalar, N>& model, const Eigen::MatrixBase<Q>& q_arg,
                             const Eigen::MatrixBase<Qd>& qd_arg, const Eigen::MatrixBase<U>& u_arg, InputSide input,
                             FrictionSign mode) {
  const auto& q = detail::vector3_arg<Scalar>(q_arg);
  const auto& qd = detail::vector3_arg<Scalar>(qd_arg);
  const auto& u = detail::vector3_arg<Scalar>(u_arg);
  const bool motor_side = input == InputSide::motor;
  Vector3<Scalar> qdd;
  const DynamicsDerivatives<Scalar> d = detail::forward_dynamics_derivatives(
      model, q, qd, motor_side ? joint_torques(model, u) : Vector3<Scalar>(u), mode, qdd);
  StateSpace<Scalar> s;
  s.A.template topRightCorner<3, 3>().setIdentity();
  s.A.template bottomLeftCorner<3, 3>() = d.d_dq;
  s.A.template bottomRightCorner<3, 3>() = d.d_dqd;
  s.B.template bottomRows<3>() = d.d_dthird;
  if (motor_side)
    for (int j = 0; j < 3; ++j) s.B.template bottomRows<3>().col(j) *= model.parameters().drives[j].gear_ratio;
  s.xdot << qd, qdd;
  return s;
}

}  // namespace rpr
