// The set-ups the simulation tests share: the example arms without friction, and scheme 2's vertical slide falling
// freely, whose motion is known in closed form.
#pragma once

#include <cmath>

#include "rpr/rpr.hpp"

namespace rpr_test {

/// The example arm of \p scheme with its own drives, friction removed, and no position ranges: the simulators'
/// end stops are the tests' own (SimulationOptions::limits).
inline rpr::Parametersd without_friction(int scheme) {
  rpr::Parametersd p = rpr::example_parameters(scheme);
  for (auto& d : p.drives) d.viscous = d.coulomb = 0;
  p.limits = rpr::JointLimits{};
  return p;
}

/// The example arm of \p scheme with frictionless drives of fixed ratios and rotor inertias (harmonic gears of 120 and
/// -80, a ball screw of 2000 rad/m), on which the times and counts of the simulator tests are computed; no position
/// ranges (the tests set their end stops).
inline rpr::Parametersd frictionless(int scheme) {
  rpr::Parametersd p = rpr::example_parameters(scheme);
  p.limits = rpr::JointLimits{};
  p.drives[0] = rpr::Drived().with_rotor_inertia(1.3e-4).with_gear_ratio(120.0);
  p.drives[1] = rpr::Drived().with_rotor_inertia(4.0e-5).with_gear_ratio(2000.0);
  p.drives[2] = rpr::Drived().with_rotor_inertia(3.3e-5).with_gear_ratio(-80.0);
  return p;
}

/// Scheme 2's slide is vertical: without friction and torque it falls with a = g m / (m + I_rho2 n2^2), m the mass
/// it carries, whatever the other joints do. From q2 = q20, qd2 = v0 it reaches the stop at \c lower after
/// t = (v0 + sqrt(v0^2 + 2 a (q20 - lower))) / a.
struct FallingSlide {
  rpr::Parametersd parameters;
  double a = 0;  ///< the slide's downward acceleration [m/s^2]
  double lower = -0.3, q20 = 0.1, v0 = 0.2;

  explicit FallingSlide(const rpr::Parametersd& p) : parameters(p) {
    const double m = p.links[1].mass + p.links[2].mass + p.payload.mass;
    const double n2 = p.drives[1].gear_ratio;
    a = 9.81 * m / (m + p.drives[1].rotor_inertia * n2 * n2);
  }
  /// The speed at the stop, sqrt(v0^2 + 2 a (q20 - lower)).
  double speed_at_stop() const { return std::sqrt(v0 * v0 + 2 * a * (q20 - lower)); }
  /// The time of the first hit, solving q20 + v0 t - a t^2 / 2 = lower.
  double time_to_stop() const { return (v0 + speed_at_stop()) / a; }
};

}  // namespace rpr_test
