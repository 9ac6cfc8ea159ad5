/// \file gravity.hpp
/// \brief The gravity and load vector G(q) = dV/dq, payload included, for any gravity direction.
#pragma once

#include "rpr/algorithm/mass_matrix.hpp"

namespace rpr {
namespace detail {

/// First moment sum(m c) of links and payload in the column frame: S(q) = S0 + q2 m_slide d2 + Rot_u(q3) h0.
template <typename Scalar, int N>
Vector3<Scalar> first_moment(const Model<Scalar, N>& model, const Scalar& q2, const Scalar& s3, const Scalar& c3) {
  const FoldedCoefficients<Scalar>& k = model.coefficients();
  Vector3<Scalar> S = k.first_moment0 + rotate_about<Model<Scalar, N>::joint3_axis>(s3, c3, k.h0);
  S(Model<Scalar, N>::slide_axis) += q2 * k.slide_mass;
  return S;
}

template <typename Scalar, int N>
EIGEN_ALWAYS_INLINE Vector3<Scalar> gravity_torque(const Model<Scalar, N>& model, const Scalar& q2,
                                                   const JointTrig<Scalar>& t) {
  using ModelT = Model<Scalar, N>;
  const FoldedCoefficients<Scalar>& k = model.coefficients();
  const Vector3<Scalar> g = base_to_column(t.s1, t.c1, model.gravity());  // g in the column frame
  const Vector3<Scalar> h = rotate_about<ModelT::joint3_axis>(t.s3, t.c3, k.h0);
  // Entry by entry: h was just assembled from scalars, and a paired load of it would wait for its stores to retire.
  Vector3<Scalar> S(k.first_moment0(0) + h(0), k.first_moment0(1) + h(1), k.first_moment0(2) + h(2));
  S(ModelT::slide_axis) += q2 * k.slide_mass;
  Vector3<Scalar> G;
  // V = -g_C(q1) . S(q); d g_C / d q1 = (g_Cy, -g_Cx, 0).
  G(0) = g.x() * S.y() - g.y() * S.x();
  G(1) = -k.slide_mass * g(ModelT::slide_axis);
  const Vector3<Scalar> uh = axis_cross<ModelT::joint3_axis>(h);
  G(2) = -(g(0) * uh(0) + g(1) * uh(1) + g(2) * uh(2));  // g . (u x h), entry by entry (as for S)
  return G;
}

}  // namespace detail

/// \brief Gravity and load vector: the generalized forces of the weights of the links and the payload.
///
/// \f[ G(q) = \frac{\partial V}{\partial q},\qquad V(q) = -\sum_b m_b\, g_0 \cdot r_{c,b}(q) \f]
/// summed over the three links and the payload; \f$g_0\f$ is the gravity vector in the base frame, any direction.
/// (The paper's Q'_jB + Q''_jB with the sign of a load, i.e. G = -(Q'_B + Q''_B).)
/// \param model the manipulator.
/// \param q joint positions.
template <typename Scalar, int N>
Vector3<Scalar> gravity_torque(const Model<Scalar, N>& model, const Vector3<Scalar>& q) {
  return detail::gravity_torque(model, q(1), JointTrig<Scalar>(q));
}

}  // namespace rpr
