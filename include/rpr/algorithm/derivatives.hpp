/// \file derivatives.hpp
/// \brief Analytic first derivatives of inverse and forward dynamics, in closed form per scheme
/// (docs/derivatives_and_ik.md).
///
/// What they are built from:
///  - M depends on q2 and q3 only, so besides mass_matrix_partials (dM/dq2, dM/dq3) only the three second partials
///    d2M/dq2^2, d2M/dq2dq3, d2M/dq3^2 are needed (mass_matrix_second_partials; all but d2M/dq3^2 vanish outside
///    scheme 3);
///  - the Coriolis vector c = C(q, qd) qd is a quadratic form in qd with Christoffel symbols symmetric in the two
///    velocity indices, hence dc/dqd = 2 C(q, qd);
///  - G = dV/dq with V = -g_C(q1) . S(q2, q3), so dG/dq is the (symmetric) Hessian of V (gravity_torque_jacobian).
/// Everything is a few dozen flops on fixed-size Eigen types: no allocation, no autodiff inside, and every function
/// is a template on the scalar (double, float, Eigen::AutoDiffScalar).
#pragma once

#include <cmath>

#include "rpr/algorithm/forward_dynamics.hpp"
#include "rpr/math/symmetric3.hpp"

namespace rpr {

/// \brief First derivatives of a dynamics map out = f(q, qd, third).
///
/// For inverse dynamics (third = qdd, out = tau) \c d_dthird is the mass matrix M (rotors included); for forward
/// dynamics (third = tau, out = qdd) it is M^-1.
template <typename Scalar> struct DynamicsDerivatives {
  Matrix3<Scalar> d_dq{Matrix3<Scalar>::Zero()};      ///< d out / d q
  Matrix3<Scalar> d_dqd{Matrix3<Scalar>::Zero()};     ///< d out / d qd
  Matrix3<Scalar> d_dthird{Matrix3<Scalar>::Zero()};  ///< inverse dynamics: d tau/d qdd = M; forward: M^-1
};

/// \brief Second partial derivatives of M(q). M does not depend on q1, so these three are all there are.
/// Outside scheme 3 only \c dq3dq3 is non-zero.
template <typename Scalar> struct MassMatrixSecondPartials {
  Matrix3<Scalar> dq2dq2{Matrix3<Scalar>::Zero()};  ///< d^2 M / d q2^2
  Matrix3<Scalar> dq2dq3{Matrix3<Scalar>::Zero()};  ///< d^2 M / d q2 d q3
  Matrix3<Scalar> dq3dq3{Matrix3<Scalar>::Zero()};  ///< d^2 M / d q3^2
};

/// \brief Second partial derivatives of the mass matrix (rotor inertia is constant and drops out).
///
/// \f[ \frac{\partial^2 M}{\partial q_2^2},\; \frac{\partial^2 M}{\partial q_2\,\partial q_3},\;
///     \frac{\partial^2 M}{\partial q_3^2}\qquad
///     \left(\frac{\partial^2 M}{\partial q_1\,\partial q_i} = 0\right) \f]
/// e.g. \f$ \partial^2 M_{11}/\partial q_3^2 = -k_c c - k_s s - 4(k_{c2} C_2 + k_{s2} S_2)
/// - q_2(k_{qc} c + k_{qs} s)\f$ in the notation of FoldedCoefficients.
/// Non-finite input is not checked (no branch on the hot path): the entries that depend on a NaN or an infinity come
/// out NaN or infinite.
/// \param model the manipulator.
/// \param q joint positions.
template <typename Scalar, int N, typename Q>
MassMatrixSecondPartials<Scalar> mass_matrix_second_partials(const Model<Scalar, N>& model,
                                                             const Eigen::MatrixBase<Q>& q);

/// \brief Jacobian of the gravity vector, the Hessian of the potential energy (symmetric).
///
/// \f[ \frac{\partial G}{\partial q} = \frac{\partial^2 V}{\partial q^2},\qquad
///     V = -g_C(q_1)\cdot S(q_2, q_3),\quad S = S_0 + q_2 m_{slide} d_2 + \mathrm{Rot}_u(q_3) h_0 \f]
/// with \f$g_C = R_z(q_1)^T g_0\f$: \f$\partial^2 V/\partial q_1^2 = g_{C,x} S_x + g_{C,y} S_y\f$,
/// \f$\partial^2 V/\partial q_1 \partial q_2 = -m_{slide}\, g_C'\cdot d_2\f$,
/// \f$\partial^2 V/\partial q_1 \partial q_3 = -g_C'\cdot(u\times h)\f$,
/// \f$\partial^2 V/\partial q_3^2 = -g_C\cdot(u\times(u\times h))\f$, \f$g_C' = (g_{C,y}, -g_{C,x}, 0)\f$; the q2 row
/// is zero but for its q1 entry.
/// Non-finite input is not checked (no branch on the hot path): the entries that depend on a NaN or an infinity come
/// out NaN or infinite.
/// \param model the manipulator.
/// \param q joint positions.
template <class S, int N, typename Q>
Matrix3<S> gravity_torque_jacobian(const Model<S, N>& model, const Eigen::MatrixBase<Q>& q);

/// \brief The inverse of the mass matrix (rotors included), in closed form using its zero pattern.
///
/// \f[ M(q)^{-1} = \frac{\mathrm{adj}\, M(q)}{\det M(q)} \f]
/// (scheme 2: q2 decouples and the (q1, q3) block is a 2x2 inverse; scheme 1: M12 = 0; scheme 3: full).
/// Non-finite input is not checked (no branch on the hot path): the entries that depend on a NaN or an infinity come
/// out NaN or infinite.
/// \param model the manipulator.
/// \param q joint positions.
template <class S, int N, typename Q>
Matrix3<S> inverse_mass_matrix(const Model<S, N>& model, const Eigen::MatrixBase<Q>& q);

/// \brief Partial derivatives of inverse dynamics in q, qd and qdd, in closed form.
///
/// With \f$\tau = M(q)\ddot q + c(q,\dot q) + G(q) + F(\dot q)\f$, \f$c = C(q,\dot q)\dot q\f$:
/// \f[ \frac{\partial\tau}{\partial q} = \frac{\partial M}{\partial q}\ddot q + \frac{\partial c}{\partial q}
///     + \frac{\partial G}{\partial q},\qquad
///     \frac{\partial c}{\partial q_r} = \sum_{p=2,3} \dot q_p\, \frac{\partial^2 M}{\partial q_p \partial q_r}\dot q
///     - \tfrac12\, e_p\, \dot q^T \frac{\partial^2 M}{\partial q_p \partial q_r} \dot q \f]
/// (the q1 column is \f$\partial G/\partial q_1\f$ alone: M does not depend on q1),
/// \f[ \frac{\partial\tau}{\partial\dot q} = 2\,C(q,\dot q) + \frac{\partial F}{\partial\dot q},\qquad
///     \frac{\partial F_j}{\partial\dot q_j} = n_j^2 b_j + |n_j|\,\tau_{c,j}\,\mathrm{sgn}'(\dot q_j),\qquad
///     \frac{\partial\tau}{\partial\ddot q} = M(q) \f]
/// where \f$\mathrm{sgn}' = 0\f$ for the exact sign (taken as 0 at \f$\dot q_j = 0\f$ too, where sgn jumps) and
/// \f$\mathrm{sgn}'(v) = v_\varepsilon^2/(v^2 + v_\varepsilon^2)^{3/2}\f$ for the smooth sign.
/// Non-finite input is not checked (no branch on the hot path): the entries that depend on a NaN or an infinity come
/// out NaN or infinite.
/// \param model the manipulator.
/// \param q joint positions.
/// \param qd joint velocities.
/// \param qdd joint accelerations.
/// \param mode the friction sign (exact by default).
/// \return d_dq = d tau/d q, d_dqd = d tau/d qd, d_dthird = d tau/d qdd = M.
template <typename Scalar, int N, typename Q, typename Qd, typename Qdd>
DynamicsDerivatives<Scalar> inverse_dynamics_derivatives(const Model<Scalar, N>& model, const Eigen::MatrixBase<Q>& q,
                                                         const Eigen::MatrixBase<Qd>& qd,
                                                         const Eigen::MatrixBase<Qdd>& qdd,
                                                         FrictionSign mode = FrictionSign::exact);

/// \brief Partial derivatives of forward dynamics in q, qd and tau, in closed form.
///
/// Differentiating \f$M(q)\ddot q + h(q,\dot q) = \tau\f$, \f$h = c + G + F\f$, at the forward-dynamics solution
/// \f$\ddot q = M^{-1}(\tau - h)\f$:
/// \f[ \frac{\partial\ddot q}{\partial q} = -M^{-1}\left(\frac{\partial M}{\partial q}\ddot q
///     + \frac{\partial h}{\partial q}\right) = -M^{-1}\frac{\partial\tau_{ID}}{\partial q}\Big|_{\ddot q},\qquad
///     \frac{\partial\ddot q}{\partial\dot q} = -M^{-1}\frac{\partial\tau_{ID}}{\partial\dot q},\qquad
///     \frac{\partial\ddot q}{\partial\tau} = M^{-1} \f]
/// with \f$\partial\tau_{ID}\f$ the inverse-dynamics derivatives of inverse_dynamics_derivatives and \f$M^{-1}\f$ the
/// closed-form symmetric inverse of inverse_mass_matrix. For an integrator: use FrictionSign::smooth, whose right-hand
/// side is differentiable.
/// Non-finite input is not checked (no branch on the hot path): the entries that depend on a NaN or an infinity come
/// out NaN or infinite.
/// \param model the manipulator.
/// \param q joint positions.
/// \param qd joint velocities.
/// \param tau joint-side generalized forces.
/// \param mode the friction sign (exact by default).
/// \return d_dq = d qdd/d q, d_dqd = d qdd/d qd, d_dthird = d qdd/d tau = M^-1.
template <typename Scalar, int N, typename Q, typename Qd, typename Tau>
DynamicsDerivatives<Scalar> forward_dynamics_derivatives(const Model<Scalar, N>& model, const Eigen::MatrixBase<Q>& q,
                                                         const Eigen::MatrixBase<Qd>& qd,
                                                         const Eigen::MatrixBase<Tau>& tau,
                                                         FrictionSign mode = FrictionSign::exact);

namespace detail {

/// The entries of the second partials of M that are not zero by structure (indices from 1, as in docs/model.md):
/// d^2 M / dq3^2 at (1,1), (1,3), (2,3); d^2 M11 / dq2 dq3 and d^2 M11 / dq2^2 (the scheme's M11 depends on q2).
template <typename Scalar> struct MassMatrixSecondEntries {
  Scalar f11, f13, f23;  ///< d^2 M / dq3^2
  Scalar g11;            ///< d^2 M11 / dq2 dq3
  Scalar h11;            ///< d^2 M11 / dq2^2
};

template <typename Scalar, int N>
EIGEN_ALWAYS_INLINE MassMatrixSecondEntries<Scalar> mass_matrix_second_entries(const Model<Scalar, N>& model,
                                                                               const Scalar& q2, const Scalar& s,
                                                                               const Scalar& c) {
  using Sch = Scheme<N>;
  const FoldedCoefficients<Scalar>& k = model.coefficients();
  MassMatrixSecondEntries<Scalar> d;
  // d^2/dq3^2 of c, s, cos 2q3, sin 2q3 are -c, -s, -4 cos 2q3, -4 sin 2q3.
  d.f11 = Scalar(0);
  if constexpr (Sch::m11_first_harmonic) d.f11 -= k.m11_c * c + k.m11_s * s;
  if constexpr (Sch::m11_second_harmonic)
    d.f11 -= Scalar(4) * (k.m11_c2 * (c * c - s * s) + k.m11_s2 * Scalar(2) * s * c);
  if constexpr (Sch::m11_depends_on_q2) d.f11 -= q2 * (k.m11_qc * c + k.m11_qs * s);
  d.f13 = -(k.m13_c * c + k.m13_s * s);
  d.f23 = Sch::has_m23 ? Scalar(-(k.m23_c * c + k.m23_s * s)) : Scalar(0);
  d.g11 = Sch::m11_depends_on_q2 ? Scalar(k.m11_qs * c - k.m11_qc * s) : Scalar(0);
  d.h11 = Sch::m11_depends_on_q2 ? Scalar(Scalar(2) * k.m11_qq) : Scalar(0);
  return d;
}

template <typename Scalar, int N>
MassMatrixSecondPartials<Scalar> mass_matrix_second_partials(const Model<Scalar, N>& model, const Scalar& q2,
                                                             const Scalar& s, const Scalar& c) {
  const MassMatrixSecondEntries<Scalar> e = mass_matrix_second_entries(model, q2, s, c);
  MassMatrixSecondPartials<Scalar> d;
  d.dq3dq3(0, 0) = e.f11;
  d.dq3dq3(0, 2) = d.dq3dq3(2, 0) = e.f13;
  d.dq3dq3(1, 2) = d.dq3dq3(2, 1) = e.f23;
  d.dq2dq3(0, 0) = e.g11;
  d.dq2dq2(0, 0) = e.h11;
  return d;
}

/// dG/dq = d^2 V / dq^2 with V = -g_C(q1) . S(q2, q3); g_C' = (g_y, -g_x, 0), g_C'' = (-g_x, -g_y, 0),
/// dS/dq2 = m_slide d2, dS/dq3 = u x h(q3), d^2 S/dq3^2 = u x (u x h(q3)).
template <typename Scalar, int N>
Matrix3<Scalar> gravity_torque_jacobian(const Model<Scalar, N>& model, const Scalar& q2, const JointTrig<Scalar>& t) {
  using Sch = Scheme<N>;
  constexpr int U = Sch::joint3_axis;
  const FoldedCoefficients<Scalar>& k = model.coefficients();
  const Vector3<Scalar> g = base_to_column(t.s1, t.c1, model.gravity());
  const Vector3<Scalar> g1(g.y(), -g.x(), Scalar(0));  // d g_C / d q1
  const Vector3<Scalar> h = rotate_about<U>(t.s3, t.c3, k.h0);
  const Vector3<Scalar> uh = axis_cross<U>(h);
  Vector3<Scalar> S = k.first_moment0 + h;
  S(Sch::slide_axis) += q2 * k.slide_mass;
  Matrix3<Scalar> H;
  H(0, 0) = g.x() * S.x() + g.y() * S.y();
  H(0, 1) = H(1, 0) = -k.slide_mass * g1(Sch::slide_axis);  // zero for a vertical slide (schemes 1, 2)
  H(0, 2) = H(2, 0) = -g1.dot(uh);
  H(1, 1) = H(1, 2) = H(2, 1) = Scalar(0);
  H(2, 2) = -g.dot(axis_cross<U>(uh));
  return H;
}

/// d sgn(v)/dv of the friction sign: 0 for the exact sign (also at v = 0, where it is not differentiable),
/// v_eps^2 / (v^2 + v_eps^2)^(3/2) for the smooth one.
template <typename Scalar> Scalar friction_sign_derivative(const Scalar& v, FrictionSign mode, const Scalar& v_eps) {
  if (mode == FrictionSign::smooth) {
    using std::sqrt;
    const Scalar e2 = v_eps * v_eps;
    const Scalar w = v * v + e2;
    return e2 / (w * sqrt(w));
  }
  return Scalar(0);
}

/// \brief The partial derivatives of tau = M qdd + c(q, qd) + G(q) + F(qd) in q and qd, entry by entry, from the
/// entries \p e of M and dM/dq at q.
///
/// With c of coriolis_vector, \f$c_1 = (d_{11}\dot q_1 + d_{13}\dot q_3)\dot q_3 + e_{11}\dot q_1\dot q_2\f$,
/// \f$c_2 = d_{23}\dot q_3^2 - \tfrac12 e_{11}\dot q_1^2\f$, \f$c_3 = -\tfrac12 d_{11}\dot q_1^2\f$, and the second
/// partials f = d^2M/dq3^2, g11 = d^2M11/dq2dq3, h11 = d^2M11/dq2^2 (d11 and e11 depend on q2 through g11, h11):
/// the q1 column is dG/dq1 alone;
/// \f[ \frac{\partial\tau}{\partial q_2} = \begin{bmatrix} e_{11}\ddot q_1 + g_{11}\dot q_1\dot q_3
///     + h_{11}\dot q_1\dot q_2 \\ -\tfrac12 h_{11}\dot q_1^2 \\ -\tfrac12 g_{11}\dot q_1^2 \end{bmatrix}
///     + \frac{\partial G}{\partial q_2},\qquad
///     \frac{\partial\tau}{\partial q_3} = \frac{\partial M}{\partial q_3}\ddot q + \begin{bmatrix}
///     (f_{11}\dot q_1 + f_{13}\dot q_3)\dot q_3 + g_{11}\dot q_1\dot q_2 \\ f_{23}\dot q_3^2
///     - \tfrac12 g_{11}\dot q_1^2 \\ -\tfrac12 f_{11}\dot q_1^2 \end{bmatrix} + \frac{\partial G}{\partial q_3} \f]
/// and \f$\partial c/\partial\dot q = 2C\f$. Terms outside the scheme's zero pattern are not formed.
template <typename Scalar, int N>
EIGEN_ALWAYS_INLINE void inverse_dynamics_derivatives(const Model<Scalar, N>& model, const Scalar& q2,
                                                      const Vector3<Scalar>& qd, const Vector3<Scalar>& qdd,
                                                      FrictionSign mode, const JointTrig<Scalar>& t,
                                                      const MassMatrixEntries<Scalar>& e, Matrix3<Scalar>& d_dq,
                                                      Matrix3<Scalar>& d_dqd) {
  using Sch = Scheme<N>;
  const MassMatrixSecondEntries<Scalar> f = mass_matrix_second_entries(model, q2, t.s3, t.c3);
  const Scalar half(0.5), two(2);
  const Scalar v1 = qd(0), v2 = qd(1), v3 = qd(2);
  const Scalar v1v1 = v1 * v1;
  d_dq = gravity_torque_jacobian(model, q2, t);
  // q3: dM/dq3 qdd + dc/dq3.
  d_dq(0, 2) += e.d11 * qdd(0) + e.d13 * qdd(2) + (f.f11 * v1 + f.f13 * v3) * v3;
  d_dq(1, 2) += e.d23 * qdd(2) + f.f23 * v3 * v3;
  d_dq(2, 2) += e.d13 * qdd(0) + e.d23 * qdd(1) - half * f.f11 * v1v1;
  if constexpr (Sch::m11_depends_on_q2) {
    d_dq(0, 2) += f.g11 * v1 * v2;
    d_dq(1, 2) -= half * f.g11 * v1v1;
    // q2: dM/dq2 qdd + dc/dq2.
    d_dq(0, 1) += e.e11 * qdd(0) + f.g11 * v1 * v3 + f.h11 * v1 * v2;
    d_dq(1, 1) -= half * f.h11 * v1v1;
    d_dq(2, 1) -= half * f.g11 * v1v1;
  }
  // dc/dqd = 2 C.
  d_dqd << e.d11 * v3, Scalar(0), e.d11 * v1 + two * e.d13 * v3,  //
      Scalar(0), Scalar(0), two * e.d23 * v3,                     //
      -(e.d11 * v1), Scalar(0), Scalar(0);
  if constexpr (Sch::m11_depends_on_q2) {
    d_dqd(0, 0) += e.e11 * v2;
    d_dqd(0, 1) += e.e11 * v1;
    d_dqd(1, 0) -= e.e11 * v1;
  }
  const FoldedCoefficients<Scalar>& k = model.coefficients();
  for (int j = 0; j < 3; ++j)
    d_dqd(j, j) += k.viscous(j) + k.coulomb(j) * friction_sign_derivative(qd(j), mode, model.friction_regularisation());
}

}  // namespace detail

template <typename Scalar, int N, typename Q>
MassMatrixSecondPartials<Scalar> mass_matrix_second_partials(const Model<Scalar, N>& model,
                                                             const Eigen::MatrixBase<Q>& q_arg) {
  const auto& q = detail::vector3_arg<Scalar>(q_arg);
  using std::cos;
  using std::sin;
  return detail::mass_matrix_second_partials(model, q(1), Scalar(sin(q(2))), Scalar(cos(q(2))));
}

template <typename Scalar, int N, typename Q>
Matrix3<Scalar> gravity_torque_jacobian(const Model<Scalar, N>& model, const Eigen::MatrixBase<Q>& q_arg) {
  const auto& q = detail::vector3_arg<Scalar>(q_arg);
  return detail::gravity_torque_jacobian(model, q(1), JointTrig<Scalar>(q));
}

template <typename Scalar, int N, typename Q>
Matrix3<Scalar> inverse_mass_matrix(const Model<Scalar, N>& model, const Eigen::MatrixBase<Q>& q_arg) {
  const auto& q = detail::vector3_arg<Scalar>(q_arg);
  Scalar s, c;
  detail::sin_cos(q(2), s, c);
  const detail::MassMatrixEntries<Scalar> e = detail::mass_matrix_entries(model, q(1), s, c);
  return inverse_symmetric3<Scheme<N>::has_m12, Scheme<N>::has_m23>(detail::upper_triangle(e));
}

template <typename Scalar, int N, typename Q, typename Qd, typename Qdd>
DynamicsDerivatives<Scalar> inverse_dynamics_derivatives(const Model<Scalar, N>& model,
                                                         const Eigen::MatrixBase<Q>& q_arg,
                                                         const Eigen::MatrixBase<Qd>& qd_arg,
                                                         const Eigen::MatrixBase<Qdd>& qdd_arg, FrictionSign mode) {
  const auto& q = detail::vector3_arg<Scalar>(q_arg);
  const auto& qd = detail::vector3_arg<Scalar>(qd_arg);
  const auto& qdd = detail::vector3_arg<Scalar>(qdd_arg);
  const JointTrig<Scalar> t(q);
  const detail::MassMatrixEntries<Scalar> e = detail::mass_matrix_entries(model, q(1), t.s3, t.c3);
  DynamicsDerivatives<Scalar> out;
  detail::inverse_dynamics_derivatives(model, q(1), qd, qdd, mode, t, e, out.d_dq, out.d_dqd);
  out.d_dthird = detail::to_matrix(e);
  return out;
}

namespace detail {

/// forward_dynamics_derivatives(), and the accelerations qdd of the state into \p qdd.
template <typename Scalar, int N>
DynamicsDerivatives<Scalar> forward_dynamics_derivatives(const Model<Scalar, N>& model, const Vector3<Scalar>& q,
                                                         const Vector3<Scalar>& qd, const Vector3<Scalar>& tau,
                                                         FrictionSign mode, Vector3<Scalar>& qdd) {
  const JointTrig<Scalar> t(q);
  const auto column_gravity = [&] { return base_to_column(t.s1, t.c1, model.gravity()); };
  const MassAndBias<Scalar> r = mass_and_bias(model, q(1), t.s3, t.c3, column_gravity, qd, mode);
  DynamicsDerivatives<Scalar> out;
  out.d_dthird = inverse_symmetric3<Scheme<N>::has_m12, Scheme<N>::has_m23>(upper_triangle(r.mass));
  qdd = out.d_dthird * (tau - r.bias);  // the forward-dynamics solution
  Matrix3<Scalar> A_q, A_qd;
  inverse_dynamics_derivatives(model, q(1), qd, qdd, mode, t, r.mass, A_q, A_qd);
  out.d_dq = -(out.d_dthird * A_q);
  out.d_dqd = -(out.d_dthird * A_qd);
  return out;
}

}  // namespace detail

template <typename Scalar, int N, typename Q, typename Qd, typename Tau>
DynamicsDerivatives<Scalar> forward_dynamics_derivatives(const Model<Scalar, N>& model,
                                                         const Eigen::MatrixBase<Q>& q_arg,
                                                         const Eigen::MatrixBase<Qd>& qd_arg,
                                                         const Eigen::MatrixBase<Tau>& tau_arg, FrictionSign mode) {
  Vector3<Scalar> qdd;
  return detail::forward_dynamics_derivatives(model, detail::vector3_arg<Scalar>(q_arg),
                                              detail::vector3_arg<Scalar>(qd_arg), detail::vector3_arg<Scalar>(tau_arg),
                                              mode, qdd);
}

}  // namespace rpr
