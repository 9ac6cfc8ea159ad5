// Built against an installed rpr by .ci/run: computes one inverse-dynamics call and checks its round trip.
#include <rpr/rpr.hpp>

#include <cstdio>

int main() {
  const rpr::Model2d model(rpr::example_parameters(2));
  const rpr::Vector3d q(0.3, 0.2, -0.4), qd(0.5, -0.1, 0.8), qdd(1.0, 0.5, -2.0);
  const rpr::Vector3d tau = rpr::inverse_dynamics(model, q, qd, qdd);
  const rpr::Vector3d back = rpr::forward_dynamics(model, q, qd, tau);
  const double err = (back - qdd).norm();
  std::printf("rpr %s: tau = (%.6g, %.6g, %.6g), round-trip error %.3g\n", RPR_VERSION_STRING, tau(0), tau(1), tau(2),
              err);
  return err < 1e-9 ? 0 : 1;
}
