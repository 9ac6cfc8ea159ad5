// A controller author's starting point: build a model once, then in the control loop evaluate the closed-form
// dynamics. Shown: computed-torque control (rpr::ComputedTorque: inverse dynamics plus PD feedback), motor torques
// through the gear ratios, the gripper Jacobian for Cartesian velocities, and a grasp that changes the payload at run
// time.
//
// The loop body is written once for every scheme (a template on the model type) and picked at run time.
#include <rpr/rpr.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace {

template <typename ModelT> int run(const ModelT& model) {
  std::printf("scheme %d\n", ModelT::scheme);
  // Inverse dynamics on the controller's model with PD feedback: kp = w^2, kd = 2 w (w = 20 rad/s, critically
  // damped), the exact friction sign.
  rpr::ComputedTorque<ModelT> controller(model, rpr::Vector3d::Constant(400.0), rpr::Vector3d::Constant(40.0));
  // A smooth reference: every joint on a sine.
  const double dt = 1e-3;
  rpr::Vector3d peak = rpr::Vector3d::Zero();
  for (int k = 0; k <= 2000; ++k) {
    const double t = k * dt, w = 2.0;
    const rpr::Vector3d amp(0.8, 0.15, 0.6);
    const rpr::Vector3d q_ref = amp * std::sin(w * t), qd_ref = amp * w * std::cos(w * t);
    const rpr::Vector3d qdd_ref = -amp * w * w * std::sin(w * t);
    if (k == 1000)  // a grasp: the controller's model takes the new payload
      controller.model().set_payload(rpr::RigidBodyd{2.0, rpr::Vector3d(0, 0, 0.05), rpr::Matrix3d::Identity() * 4e-3});
    // On the reference the feedback terms vanish; a real loop passes the measured q, qd.
    const rpr::Vector3d motor = controller.motor_torques(q_ref, qd_ref, q_ref, qd_ref, qdd_ref);
    peak = peak.cwiseMax(motor.cwiseAbs());
    if (k % 500 == 0) {
      const rpr::Vector6d twist = rpr::gripper_jacobian(controller.model(), q_ref) * qd_ref;
      std::printf("t=%.2f  motor torques [N m] %9.4f %9.4f %9.4f   gripper speed %.3f m/s\n", t, motor(0), motor(1),
                  motor(2), twist.head<3>().norm());
    }
  }
  std::printf("peak |M_D| [N m]: %.4f %.4f %.4f\n", peak(0), peak(1), peak(2));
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
