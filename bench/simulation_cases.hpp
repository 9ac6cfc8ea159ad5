// The simulation cases of rpr_bench (docs/benchmarks.md, "Simulation benchmarks"), shared by rpr's side and
// MuJoCo's side (bench/mujoco_bench.cpp):
//
//   free motion  2 s, zero motor torque, no friction, rotor inertia on, gravity, from a state in which
//                every joint moves;
//   tracking     10 s of the example arm with its friction (smooth sign) under a PD controller with
//                inverse-dynamics feed-forward that tracks sums of sines; velocities cross zero.
//
// and what both sides measure: the final-state error, the largest component of |x - x_ref| over
// x = (q1, q2, q3, qd1, qd2, qd3) [rad, m, rad/s, m/s].
#pragma once

#include <algorithm>
#include <cmath>
#include <functional>

#include <rpr/rpr.hpp>

namespace rpr_bench {

/// Final-state error: max_k |x_k - x_ref,k| over the six state components.
inline double state_error(const rpr::Vector3d& q, const rpr::Vector3d& qd, const rpr::Vector3d& q_ref,
                          const rpr::Vector3d& qd_ref) {
  return std::max((q - q_ref).cwiseAbs().maxCoeff(), (qd - qd_ref).cwiseAbs().maxCoeff());
}

/// The free-motion case: the example arm of the scheme without friction (viscous and Coulomb coefficients 0; rotor
/// inertia, payload, offset centres of mass and full tensors kept), released from a moving state.
struct FreeMotionCase {
  int scheme = 1;
  rpr::Parametersd parameters;
  rpr::Vector3d q0, qd0;
  double duration = 2.0;
};

inline FreeMotionCase free_motion_case(int scheme) {
  FreeMotionCase c;
  c.scheme = scheme;
  c.parameters = rpr::example_parameters(scheme);
  for (rpr::Drived& d : c.parameters.drives) d.viscous = d.coulomb = 0.0;
  // Every joint moves; the slide (vertical in schemes 1 and 2, radial in scheme 3) is thrown so that it stays
  // within about half a metre of its start over the 2 s.
  c.q0 = rpr::Vector3d(0.3, 0.35, -0.8);
  c.qd0 = rpr::Vector3d(1.5, scheme == 3 ? -0.25 : 0.6, -2.5);
  return c;
}

/// The tracking case: the example arm with its friction, tracking q_ref(t) = a + b sin(w t) + c sin(2.3 w t) per joint
/// for 10 s under motor torques n^-1 (ID(q_ref, qd_ref, qdd_ref) + Kp (q_ref - q) + Kd (qd_ref - qd)), Kp and Kd
/// from the diagonal of M(q_ref(0)) for a closed-loop natural frequency of 20 rad/s, damping 0.7.
struct TrackingCase {
  int scheme = 1;
  rpr::Parametersd parameters;
  rpr::Vector3d q0, qd0;
  double duration = 10.0;
  rpr::Vector3d a, b, c, w;
  rpr::Vector3d kp, kd;

  void reference(double t, rpr::Vector3d& q, rpr::Vector3d& qd, rpr::Vector3d& qdd) const {
    for (int j = 0; j < 3; ++j) {
      const double w1 = w(j), w2 = 2.3 * w(j);
      q(j) = a(j) + b(j) * std::sin(w1 * t) + c(j) * std::sin(w2 * t);
      qd(j) = b(j) * w1 * std::cos(w1 * t) + c(j) * w2 * std::cos(w2 * t);
      qdd(j) = -b(j) * w1 * w1 * std::sin(w1 * t) - c(j) * w2 * w2 * std::sin(w2 * t);
    }
  }
};

inline TrackingCase tracking_case(int scheme) {
  TrackingCase c;
  c.scheme = scheme;
  c.parameters = rpr::example_parameters(scheme);
  c.a = rpr::Vector3d(0.2, 0.3, -0.4);
  c.b = rpr::Vector3d(0.9, 0.12, 1.1);
  c.c = rpr::Vector3d(0.25, 0.04, 0.3);
  c.w = rpr::Vector3d(1.1, 1.7, 1.4);
  rpr::Vector3d qdd;
  c.reference(0.0, c.q0, c.qd0, qdd);
  const rpr::Vector3d m = rpr::with_model(scheme, c.parameters, [&](const auto& model) -> rpr::Vector3d {
    return rpr::mass_matrix(model, c.q0).diagonal();
  });
  const double wn = 20.0, zeta = 0.7;
  c.kp = m * (wn * wn);
  c.kd = m * (2.0 * zeta * wn);
  return c;
}

}  // namespace rpr_bench
