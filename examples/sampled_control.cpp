// A 1 kHz digital computed-torque controller on the CVODE simulator, with end stops (rpr/simulation.hpp).
//
// The controller samples the state every 1 ms and its motor torques are held over the period (zero-order hold), as a
// drive's current loop does with the set point of a digital position controller: Simulator::start() once, then one
// Simulator::step(1e-3, torques) per period. The reference moves joint 3 of the scheme-3 arm beyond its upper stop,
// so the joint hits the stop once, rests on it while the controller presses it there, and leaves it when the
// reference comes back. Printed: the tracking error, the end-stop events and the solver's work.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <rpr/rpr.hpp>
#include <rpr/simulation.hpp>

namespace {

/// A smooth reference: joint 3 swings to 0.9 rad and back (its stop is at 0.7 rad), joints 1 and 2 move with it.
void reference(double t, rpr::Vector3d& q, rpr::Vector3d& qd, rpr::Vector3d& qdd) {
  const double w = M_PI / 2;  // one swing in 2 s
  const rpr::Vector3d amplitude(0.6, 0.1, 0.45), offset(0.0, 0.3, 0.45);
  q = offset - amplitude * std::cos(w * t);
  qd = amplitude * w * std::sin(w * t);
  qdd = amplitude * w * w * std::cos(w * t);
}

}  // namespace

int main() {
  const rpr::Model3d arm(rpr::example_parameters(3));

  rpr::SimulationOptions options;  // CVODE BDF, rtol 1e-8, smooth friction in the plant
  options.limits[2] = rpr::JointLimit{-0.5, 0.7};
  options.on_limit = rpr::LimitAction::bounce;
  options.restitution = 0.0;  // a plastic stop: the joint comes to rest on it
  rpr::Simulator<rpr::Model3d> plant(arm, options);

  const rpr::ComputedTorque<rpr::Model3d> controller(arm, rpr::Vector3d::Constant(900.0), rpr::Vector3d::Constant(60.0),
                                                     rpr::FrictionSign::smooth);
  const double period = 1e-3;  // 1 kHz
  rpr::Vector3d q_ref, qd_ref, qdd_ref;
  reference(0.0, q_ref, qd_ref, qdd_ref);
  plant.start(0.0, q_ref, qd_ref);

  double worst_free = 0;  // the largest tracking error of joint 3 while it is off the stop
  for (int k = 0; k < 4000; ++k) {
    const double t = k * period;
    reference(t, q_ref, qd_ref, qdd_ref);
    const rpr::Vector3d torques = controller.motor_torques(plant.q(), plant.qd(), q_ref, qd_ref, qdd_ref);
    const rpr::StepStatus status = plant.step(period, torques);  // the torques held for 1 ms
    if (status == rpr::StepStatus::stopped) {                    // only under LimitAction::stop
      std::printf("stopped at a limit at t = %.6f s\n", plant.time());
      return 1;
    }
    if (status == rpr::StepStatus::hit) {
      const rpr::LimitEvent& e = plant.limit_events().back();
      std::printf("t = %.6f s: joint %d hit its %s stop at %.4f %s\n", e.t, e.joint + 1, e.upper ? "upper" : "lower",
                  e.qd(e.joint), e.joint == 1 ? "m/s" : "rad/s");
    }
    if (q_ref(2) < 0.65) worst_free = std::max(worst_free, std::abs(plant.q()(2) - q_ref(2)));
  }
  std::printf("t = %.3f s: q = (%.5f, %.5f, %.5f), joint 3 on its stop: %s\n", plant.time(), plant.q()(0), plant.q()(1),
              plant.q()(2), plant.q()(2) == 0.7 ? "yes" : "no");
  std::printf("largest error of joint 3 off the stop: %.3e rad\n", worst_free);
  std::printf("%zu end-stop event(s); CVODE: %ld steps, %ld restarts, %ld right-hand sides\n",
              plant.limit_events().size(), plant.stats().steps, plant.stats().restarts, plant.stats().rhs_evaluations);
  // One hit however long the joint rests on the stop, and off it again at the end.
  return plant.limit_events().size() == 1 && plant.q()(2) < 0.7 ? 0 : 1;
}
