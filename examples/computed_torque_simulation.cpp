// Computed-torque tracking of a point-to-point motion, simulated with CVODE (rpr/simulation.hpp).
//
// The reference is a quintic polynomial in each joint (rest to rest). The controller (rpr::ComputedTorque) runs
// inverse dynamics on its own model of the arm, which underestimates the payload (1.0 kg instead of 1.2 kg), plus PD
// feedback; the simulated plant is the true arm with friction. Printed: the tracking error, the peak motor torques and
// the solver's work.
//
// Written once for every scheme (a template on the model type); the scheme is picked by the first argument (1, 2, 3).
#include <rpr/rpr.hpp>
#include <rpr/simulation.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace {

/// q(t) = q_a + (q_b - q_a) s(t / T), s = 10 u^3 - 15 u^4 + 6 u^5: zero velocity and acceleration at both ends.
struct Quintic {
  rpr::Vector3d q_a, q_b;
  double T;

  void at(double t, rpr::Vector3d& q, rpr::Vector3d& qd, rpr::Vector3d& qdd) const {
    const double u = std::clamp(t / T, 0.0, 1.0);
    const double s = u * u * u * (10 - 15 * u + 6 * u * u);
    const double ds = 30 * u * u * (1 - u) * (1 - u) / T;
    const double dds = 60 * u * (1 - u) * (1 - 2 * u) / (T * T);
    q = q_a + (q_b - q_a) * s;
    qd = (q_b - q_a) * ds;
    qdd = (q_b - q_a) * dds;
  }
};

template <typename ModelT> int run(const ModelT& plant) {
  std::printf("scheme %d: computed-torque tracking of a quintic point-to-point motion, simulated with CVODE BDF\n",
              ModelT::scheme);
  // The controller's model: the payload it believes in is 1.0 kg (the arm holds 1.2 kg).
  rpr::Parametersd believed = plant.parameters();
  const double ratio = 1.0 / believed.payload.mass;
  believed.payload.mass *= ratio;
  believed.payload.inertia *= ratio;
  // Gains kp = w^2, kd = 2 w (w = 30 rad/s); the smooth friction sign in the controller too: an exact sgn would
  // switch at every zero crossing of the velocity.
  const rpr::ComputedTorque<ModelT> controller(ModelT(believed), rpr::Vector3d::Constant(900.0),
                                               rpr::Vector3d::Constant(60.0), rpr::FrictionSign::smooth);

  const Quintic reference{rpr::Vector3d(0.0, 0.2, 0.0), rpr::Vector3d(1.2, 0.45, -0.8), 1.5};
  const rpr::MotorTorqueFunction motor = [&](double t, const rpr::Vector3d& q, const rpr::Vector3d& qd) {
    rpr::Vector3d q_r, qd_r, qdd_r;
    reference.at(t, q_r, qd_r, qdd_r);
    return controller.motor_torques(q, qd, q_r, qd_r, qdd_r);
  };

  rpr::SimulationOptions options;  // BDF, rtol 1e-8, smooth friction in the plant
  rpr::Simulator<ModelT> simulator(plant, options);
  rpr::Vector3d q0, qd0, qdd0;
  reference.at(0.0, q0, qd0, qdd0);
  const rpr::SimulationResult result = simulator.run(0.0, 2.0, q0, qd0, 0.005, motor);

  rpr::Vector3d worst = rpr::Vector3d::Zero(), peak = rpr::Vector3d::Zero();
  for (const rpr::Sample& s : result.samples) {
    rpr::Vector3d q_r, qd_r, qdd_r;
    reference.at(s.t, q_r, qd_r, qdd_r);
    worst = worst.cwiseMax((s.q - q_r).cwiseAbs());
    peak = peak.cwiseMax(s.motor_torque.cwiseAbs());
    if (std::fmod(s.t + 1e-9, 0.25) < 2e-9)
      std::printf("t=%.2f  q = (%8.5f %8.5f %8.5f)  error = (%9.2e %9.2e %9.2e)  M_D = (%8.4f %8.4f %8.4f) N m\n", s.t,
                  s.q(0), s.q(1), s.q(2), s.q(0) - q_r(0), s.q(1) - q_r(1), s.q(2) - q_r(2), s.motor_torque(0),
                  s.motor_torque(1), s.motor_torque(2));
  }
  rpr::Vector3d q_end, qd_end, qdd_end;
  reference.at(result.t, q_end, qd_end, qdd_end);
  std::printf("largest tracking error: %.3e rad, %.3e m, %.3e rad\n", worst(0), worst(1), worst(2));
  std::printf("final error:            %.3e rad, %.3e m, %.3e rad\n", std::abs(result.q(0) - q_end(0)),
              std::abs(result.q(1) - q_end(1)), std::abs(result.q(2) - q_end(2)));
  std::printf("peak |M_D| [N m]:       %.4f %.4f %.4f\n", peak(0), peak(1), peak(2));
  std::printf("CVODE: %ld steps, %ld right-hand sides, %ld Jacobians, %ld error-test failures\n", result.stats.steps,
              result.stats.rhs_evaluations, result.stats.jacobian_evaluations, result.stats.error_test_failures);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const int scheme = argc > 1 ? std::atoi(argv[1]) : 1;
  try {
    return rpr::with_model(scheme, rpr::example_parameters(scheme), [](const auto& model) { return run(model); });
  } catch (const rpr::Error& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}
