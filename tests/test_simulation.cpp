// The simulation layer: the physics of end stops (rpr/end_stops.hpp) and the fixed-step integrator steps
// (rpr/fixed_step.hpp).
#include <catch2/catch.hpp>

#include "rpr/end_stops.hpp"
#include "rpr/fixed_step.hpp"
#include "test_support.hpp"

using namespace rpr_test;
using rpr::Vector3d;

// ---- integrators -------------------------------------------------------------------------------------------------

TEST_CASE("the fixed-step methods are of orders 4 (RK4) and 1 (semi-implicit Euler)", "[simulation][fixed-step]") {
  // A harmonic oscillator in each joint, q'' = -w^2 q, from q = 1, qd = 0: q(t) = cos(w t).
  const rpr::Vector3d w2(1.0, 4.0, 9.0);
  const auto f = [&](double, const rpr::Vector6d& x, rpr::Vector6d& xd) {
    xd << x.tail<3>(), -w2.cwiseProduct(x.head<3>());
    return 0;
  };
  const auto error = [&](bool rk4, int steps) {
    rpr::Vector6d x, next;
    x << 1, 1, 1, 0, 0, 0;
    const double h = 1.0 / steps;
    for (int k = 0; k < steps; ++k) {
      REQUIRE((rk4 ? rpr::rk4_step(f, k * h, x, h, next) : rpr::semi_implicit_euler_step(f, k * h, x, h, next)) == 0);
      x = next;
    }
    return std::hypot(x(2) - std::cos(3.0), (x(5) + 3.0 * std::sin(3.0)) / 3.0);  // phase-space error of joint 3
  };
  CHECK(error(true, 100) / error(true, 200) == Approx(16).epsilon(0.05));
  CHECK(error(false, 1000) / error(false, 2000) == Approx(2).epsilon(0.05));
  // A failing right-hand side aborts the step with its value.
  rpr::Vector6d x = rpr::Vector6d::Zero(), next;
  const auto failing = [](double, const rpr::Vector6d&, rpr::Vector6d&) { return 7; };
  CHECK(rpr::rk4_step(failing, 0.0, x, 0.1, next) == 7);
  CHECK(rpr::semi_implicit_euler_step(failing, 0.0, x, 0.1, next) == 7);
}

// ---- end stops ---------------------------------------------------------------------------------------------------

TEST_CASE("the impact law reverses the joint velocity by an impulse along that joint", "[simulation][end-stop]") {
  std::mt19937 rng(5);
  for (int k = 0; k < 20; ++k) {
    const rpr::Model3d model(random_parameters(rng));
    const State x = random_state(rng);
    for (int j = 0; j < 3; ++j)
      for (const double e : {0.0, 0.4, 1.0}) {
        double lambda = 0;
        const Vector3d after = rpr::impact_velocity(model, x.q, x.qd, j, e, rpr::HeldJoints{}, &lambda);
        CHECK(after(j) == -e * x.qd(j));
        const Vector3d impulse = rpr::mass_matrix(model, x.q) * (after - x.qd);
        CHECK(rel_error(impulse, Vector3d(lambda * Vector3d::Unit(j))) < 1e-10);
        const double T0 = rpr::kinetic_energy(model, x.q, x.qd), T1 = rpr::kinetic_energy(model, x.q, after);
        const rpr::Matrix3d W = rpr::mass_matrix(model, x.q).inverse();
        CHECK(T0 - T1 == Approx(0.5 * (1 - e * e) * x.qd(j) * x.qd(j) / W(j, j)).margin(1e-10 * (1 + T0)));
      }
  }
}
