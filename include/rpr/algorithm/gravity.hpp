/// \file gravity.hpp
/// \brief The gravity and load vector G(q) = dV/dq, payload included, for any gravity direction.
#pragma once

#include <type_traits>

#include "rpr/algorithm/mass_matrix.hpp"

namespace rpr {

/// \brief Gravity and load vector: the generalized forces of the weights of the links and the payload.
///
/// \f[ G(q) = \frac{\partial V}{\partial q},\qquad V(q) = -\sum_b m_b\, g_0 \cdot r_{c,b}(q) \f]
/// summed over the three links and the payload; \f$g_0\f$ is the gravity vector in the base frame, any direction.
/// (The paper's Q'_jB + Q''_jB with the sign of a load, i.e. G = -(Q'_B + Q''_B).)
/// Non-finite input is not checked (no branch on the hot path): the entries that depend on a NaN or an infinity come
/// out NaN or infinite.
/// \param model the manipulator.
/// \param q joint positions.
template <typename Scalar, int N, typename Q>
Vector3<Scalar> gravity_torque(const Model<Scalar, N>& model, const Eigen::MatrixBase<Q>& q);

namespace detail {

/// First moment sum(m c) of links and payload in the column frame: S(q) = S0 + q2 m_slide d2 + R_u(q3) h0.
template <typename ModelT, typename Scalar = typename ModelT::Scalar>
Vector3<Scalar> first_moment(const ModelT& model, const Scalar& q2, const Scalar& s3, const Scalar& c3) {
  using Sch = Scheme<ModelT::scheme>;
  const auto& k = model.coefficients();
  Vector3<Scalar> S = k.first_moment0 + rotate_about<Sch::joint3_axis>(s3, c3, k.h0);
  S(Sch::slide_axis) += q2 * k.slide_mass;
  return S;
}

/// \brief G from sin, cos of q3 and the gravity vector in the column frame, \f$g_C = R_z(q_1)^T g_0\f$:
/// \f$ V = -g_C(q_1) \cdot S(q) \f$, \f$dg_C/dq_1 = (g_{Cy}, -g_{Cx}, 0)\f$, so
/// \f$ G_1 = g_{Cx} S_y - g_{Cy} S_x,\ G_2 = -m_{slide}\, g_C \cdot d_2,\ G_3 = -g_C \cdot (u \times R_u h_0) \f$.
///
/// With \p vertical = std::true_type the caller promises g0 along z0, so g_C = (z, z, g_0z) where z is zero (or
/// NaN, carrying a non-finite q1 on as sin and cos would): then q1 does not enter, the terms of g_Cx and g_Cy vanish
/// and are not formed, and z stands for them (the batch functions take this path for a vertical gravity).
template <typename ModelT, typename Vertical = std::false_type, typename Scalar = typename ModelT::Scalar>
EIGEN_ALWAYS_INLINE Vector3<Scalar> gravity_torque(const ModelT& model, const Scalar& q2, const Scalar& s3,
                                                   const Scalar& c3, const Vector3<Scalar>& g, Vertical = {}) {
  using Sch = Scheme<ModelT::scheme>;
  const auto& k = model.coefficients();
  const Vector3<Scalar> h = rotate_about<Sch::joint3_axis>(s3, c3, k.h0);
  Vector3<Scalar> G;
  if constexpr (Vertical::value) {
    const Scalar& z = g(0);
    G(0) = z;
    G(1) = Sch::slide_axis == kZ ? Scalar(-(k.slide_mass * g(2))) : z;
    G(2) = Sch::joint3_axis == kX ? Scalar(z - g(2) * h(1)) : z;  // -g . (e_t x h) = -g_z h_y
    return G;
  }
  // Entry by entry: h was just assembled from scalars, and a paired load of it would wait for its stores to retire.
  Vector3<Scalar> S(k.first_moment0(0) + h(0), k.first_moment0(1) + h(1), k.first_moment0(2) + h(2));
  S(Sch::slide_axis) += q2 * k.slide_mass;
  G(0) = g.x() * S.y() - g.y() * S.x();
  G(1) = -k.slide_mass * g(Sch::slide_axis);
  const Vector3<Scalar> uh = axis_cross<Sch::joint3_axis>(h);
  G(2) = -(g(0) * uh(0) + g(1) * uh(1) + g(2) * uh(2));  // g . (u x h), entry by entry (as for S)
  return G;
}

/// Whether g0 is along z0 (g0x = g0y = 0): then q1 does not enter M, C, G or F, and the per-state functions of a
/// floating-point model skip sin q1 and cos q1. (Not for autodiff scalars, whose zero components of g0 may still
/// carry derivatives: they keep the general path.)
template <typename Scalar, int N> EIGEN_ALWAYS_INLINE bool gravity_is_vertical(const Model<Scalar, N>& model) {
  return model.gravity().x() == Scalar(0) && model.gravity().y() == Scalar(0);
}

/// g_C for a vertical gravity: (z, z, g0z) with z = 0 (q1 - q1), zero, or NaN where q1 is inf or NaN as sin q1 and
/// cos q1 would make it, so that the results stay those of the general path.
template <typename Scalar, int N>
EIGEN_ALWAYS_INLINE Vector3<Scalar> vertical_column_gravity(const Model<Scalar, N>& model, const Scalar& q1) {
  const Scalar z = Scalar(0) * (q1 - q1);
  return Vector3<Scalar>(z, z, model.gravity()(2));
}

/// G with the gravity vector turned into the column frame by q1's sine and cosine.
template <typename Scalar, int N>
EIGEN_ALWAYS_INLINE Vector3<Scalar> gravity_torque(const Model<Scalar, N>& model, const Scalar& q2,
                                                   const JointTrig<Scalar>& t) {
  return gravity_torque(model, q2, t.s3, t.c3, base_to_column(t.s1, t.c1, model.gravity()));
}

}  // namespace detail

template <typename Scalar, int N, typename Q>
Vector3<Scalar> gravity_torque(const Model<Scalar, N>& model, const Eigen::MatrixBase<Q>& q_arg) {
  const auto& q = detail::vector3_arg<Scalar>(q_arg);
  if constexpr (std::is_floating_point<Scalar>::value) {
    if (detail::gravity_is_vertical(model)) {  // q1 does not enter (see detail::vertical_column_gravity)
      Scalar s3, c3;
      detail::sin_cos1(q(2), s3, c3);
      return detail::gravity_torque(model, q(1), s3, c3, detail::vertical_column_gravity(model, q(0)),
                                    std::true_type{});
    }
  }
  return detail::gravity_torque(model, q(1), JointTrig<Scalar>(q));
}

}  // namespace rpr
