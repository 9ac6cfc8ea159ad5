/// \file end_stops.hpp
/// \brief The physics of rigid joint end stops: joints held against a stop, the force the stop exerts, and the impact
/// law of a joint hitting its stop (docs/simulation.md, "End stops").
///
/// Used by rpr::FixedStepSimulator and rpr::Simulator; plain functions of the model, nothing here needs SUNDIALS.
#pragma once

#include <array>

#include "rpr/algorithm/forward_dynamics.hpp"

namespace rpr {

/// \brief Which stop a joint rests against.
enum class StopSide : int {
  none = 0,    ///< the joint moves freely
  lower = -1,  ///< held at its lower limit: the stop can only push it up (reaction >= 0)
  upper = 1,   ///< held at its upper limit: the stop can only push it down (reaction <= 0)
};

/// Per joint: the stop it rests against, if any.
using HeldJoints = std::array<StopSide, 3>;

/// \brief Joint accelerations with some joints held at rest against their stops, and the generalized forces the
/// stops exert.
///
/// The held joints j have \f$\dot q_j = 0\f$ and \f$\ddot q_j = 0\f$; the stops supply the reactions r:
/// \f[ M(q)\,\ddot q = \tau - C(q,\dot q)\dot q - G(q) - F(\dot q) + r,\qquad
///     \ddot q_j = 0 \;(j\ \text{held}),\quad r_k = 0 \;(k\ \text{free}) \f]
/// solved on the free joints' block of M; then \f$ r = M\ddot q - (\tau - C\dot q - G - F) \f$ on the held rows.
/// With no joint held this is forward_dynamics().
/// \param model the manipulator.
/// \param q joint positions.
/// \param qd joint velocities (zero on the held joints).
/// \param tau joint-side generalized forces (tau_j = n_j M_jD).
/// \param mode the friction sign.
/// \param held the stop each joint rests against (StopSide::none: free).
/// \param reaction if not null, receives r (zero on the free joints).
/// \return the joint accelerations.
template <int N>
Vector3d held_forward_dynamics(const Model<double, N>& model, const Vector3d& q, const Vector3d& qd,
                               const Vector3d& tau, FrictionSign mode, const HeldJoints& held,
                               Vector3d* reaction = nullptr);

/// \brief The velocities just after joint \p joint hits its stop: an impulse along that joint alone reverses its
/// velocity with restitution \p e, the held joints stay at rest.
///
/// With W the inverse of M(q) on the free joints (zero rows and columns for the held ones) and \f$e_j\f$ the unit
/// vector of the joint:
/// \f[ \dot q^+ = \dot q^- + W e_j \lambda,\qquad \lambda = -\frac{(1 + e)\,\dot q_j^-}{W_{jj}}
///     \quad\Rightarrow\quad \dot q_j^+ = -e\,\dot q_j^- \f]
/// The generalized impulse \f$M(\dot q^+ - \dot q^-) = \lambda e_j\f$ (plus the held stops' impulses) acts on joint
/// j only, so the momentum of every other free joint's coordinate is unchanged; the kinetic energy drops by
/// \f$\tfrac12 (1 - e^2)\,(\dot q_j^-)^2 / W_{jj}\f$, none for e = 1.
/// \param model the manipulator.
/// \param q joint positions at the impact.
/// \param qd joint velocities just before the impact.
/// \param joint the joint that hits its stop (0, 1, 2; must not be held).
/// \param e the coefficient of restitution, in [0, 1].
/// \param held the joints resting against their stops.
/// \param impulse if not null, receives lambda (joint-side, [N m s] or [N s]).
/// \return the joint velocities just after the impact.
template <int N>
Vector3d impact_velocity(const Model<double, N>& model, const Vector3d& q, const Vector3d& qd, int joint, double e,
                         const HeldJoints& held = HeldJoints{}, double* impulse = nullptr);

// ---- implementation ---------------------------------------------------------------------------------------------

namespace detail {

/// Whether any joint rests against a stop.
inline bool any_held(const HeldJoints& held) {
  return held[0] != StopSide::none || held[1] != StopSide::none || held[2] != StopSide::none;
}

/// M with the rows and columns of the held joints replaced by those of the identity: solving M' x = b' with b'_j = 0
/// for held j gives x_j = 0 there and the free joints' block solved. Keeps the zero pattern of scheme N.
inline Matrix3d held_mass_matrix(Matrix3d M, const HeldJoints& held) {
  for (int j = 0; j < 3; ++j)
    if (held[j] != StopSide::none) {
      M.row(j).setZero();
      M.col(j).setZero();
      M(j, j) = 1.0;
    }
  return M;
}

}  // namespace detail

template <int N>
Vector3d held_forward_dynamics(const Model<double, N>& model, const Vector3d& q, const Vector3d& qd,
                               const Vector3d& tau, FrictionSign mode, const HeldJoints& held, Vector3d* reaction) {
  if (!detail::any_held(held)) {
    if (reaction != nullptr) reaction->setZero();
    return forward_dynamics(model, q, qd, tau, mode);
  }
  const Matrix3d M = mass_matrix(model, q);
  const Vector3d b = tau - inverse_dynamics(model, q, qd, Vector3d::Zero().eval(), mode);  // tau - C qd - G - F
  Vector3d b_free = b;
  for (int j = 0; j < 3; ++j)
    if (held[j] != StopSide::none) b_free(j) = 0.0;
  Vector3d qdd = solve_mass_matrix<N>(detail::held_mass_matrix(M, held), b_free);
  for (int j = 0; j < 3; ++j)
    if (held[j] != StopSide::none) qdd(j) = 0.0;
  if (reaction != nullptr) {
    *reaction = M * qdd - b;
    for (int j = 0; j < 3; ++j)
      if (held[j] == StopSide::none) (*reaction)(j) = 0.0;
  }
  return qdd;
}

template <int N>
Vector3d impact_velocity(const Model<double, N>& model, const Vector3d& q, const Vector3d& qd, int joint, double e,
                         const HeldJoints& held, double* impulse) {
  const Matrix3d Mh = detail::held_mass_matrix(mass_matrix(model, q), held);
  const Vector3d w = solve_mass_matrix<N>(Mh, Vector3d::Unit(joint).eval());  // W e_j, zero on the held joints
  const double lambda = -(1.0 + e) * qd(joint) / w(joint);
  if (impulse != nullptr) *impulse = lambda;
  Vector3d out = qd + lambda * w;
  out(joint) = -e * qd(joint);  // exact, not up to rounding
  for (int j = 0; j < 3; ++j)
    if (held[j] != StopSide::none) out(j) = 0.0;
  return out;
}

}  // namespace rpr
