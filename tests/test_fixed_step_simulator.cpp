// The fixed-step simulator of rpr::rpr (rpr::FixedStepSimulator through rpr/rpr.hpp alone, no SUNDIALS): energy
// conservation of a free motion, end-stop hits and elastic bounces of scheme 2's falling slide at their analytic
// times, the model's own position ranges as its end stops by default, the options it takes, and the samples handed to
// a callback as they come.
#include <catch2/catch.hpp>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "rpr/rpr.hpp"
#include "simulation_fixtures.hpp"
#include "test_support.hpp"

#if defined(SUNDIALS_VERSION_MAJOR) || defined(CV_BDF)
#error "rpr/rpr.hpp must not include SUNDIALS headers"
#endif

using rpr::Vector3d;

namespace {


}  // namespace

TEMPLATE_LIST_TEST_CASE("fixed-step simulator: without torque and friction RK4 conserves the total energy",
                   "[fixed-step-simulator][energy]", rpr_test::DoubleCases) {
  constexpr int N = TestType::scheme;
  const rpr::Model<double, N> model(rpr_test::frictionless(N));
  const Vector3d q0(0.3, 0.1, 0.5), qd0(0.8, 0.2, -1.0);
  const double E0 = rpr::total_energy(model, q0, qd0);
  const double scale = rpr::kinetic_energy(model, q0, qd0) + std::abs(rpr::potential_energy(model, q0));
  rpr::SimulationOptions o;
  o.integrator = rpr::Integrator::rk4;
  o.fixed_step = 1e-3;
  rpr::FixedStepSimulator<rpr::Model<double, N>> sim(model, o);
  const rpr::SimulationResult r = sim.run(0.0, 2.0, q0, qd0, 0.05, rpr::zero_torque());
  REQUIRE(r.samples.size() == 41);
  const double T0 = rpr::kinetic_energy(model, q0, qd0);
  double worst = 0, exchanged = 0;
  for (const rpr::Sample& s : r.samples) {
    worst = std::max(worst, std::abs(rpr::total_energy(model, s.q, s.qd) - E0));
    exchanged = std::max(exchanged, std::abs(rpr::kinetic_energy(model, s.q, s.qd) - T0));
  }
  INFO("scheme " << N << ": |E - E0| <= " << worst << ", scale " << scale << ", kinetic energy exchanged "
                 << exchanged);
  CHECK(worst / scale < 1e-9);
  CHECK(exchanged > 1e-2 * scale);  // the arm did move: kinetic and potential energy traded
  CHECK(r.t == 2.0);
  CHECK(r.stats.steps == 2000);
  CHECK(r.stats.rhs_evaluations == 4 * r.stats.steps);
}

TEST_CASE("fixed-step simulator: scheme 2's slide falls onto its stop and bounces at the analytic times",
          "[fixed-step-simulator][end-stop]") {
  // The slide of scheme 2 is vertical: with no friction and no torque it falls with a = g m / (m + I_rho2 n2^2)
  // whatever the other joints do. From q2 = q20, qd2 = v0 it reaches the lower stop after
  // t1 = (v0 + v1) / a at the speed v1 = sqrt(v0^2 + 2 a (q20 - lower)); an elastic bounce sends it up at v1 and
  // back onto the stop 2 v1 / a later. RK4 integrates this quadratic motion exactly up to rounding.
  const rpr_test::FallingSlide slide(rpr_test::frictionless(2));
  const rpr::Parametersd& p = slide.parameters;
  const rpr::Model2d model(p);
  const double a = slide.a;
  const double lower = slide.lower, q20 = slide.q20, v0 = slide.v0;
  const double v1 = std::sqrt(v0 * v0 + 2 * a * (q20 - lower)), t1 = (v0 + v1) / a, t2 = t1 + 2 * v1 / a;
  const Vector3d q0(0.2, q20, -0.3), qd0(1.0, v0, 0.7);

  rpr::SimulationOptions o;
  o.integrator = rpr::Integrator::rk4;
  o.fixed_step = 1e-3;
  o.limits[1] = rpr::JointLimit{lower, 1.0};
  o.on_limit = rpr::LimitAction::stop;
  rpr::FixedStepSimulator<rpr::Model2d> sim(model, o);
  const rpr::SimulationResult stop = sim.run(0.0, 5.0, q0, qd0, 0.1, rpr::zero_torque());
  INFO("hit at " << stop.t << ", analytic " << t1);
  REQUIRE(stop.stopped_at_limit);
  REQUIRE(stop.limit_events.size() == 1);
  CHECK(stop.limit_events[0].joint == 1);
  CHECK(!stop.limit_events[0].upper);
  CHECK(std::abs(stop.t - t1) < 1e-8);
  CHECK(stop.limit_events[0].qd(1) == Approx(-v1).epsilon(1e-9));
  CHECK(stop.q(1) == lower);

  o.on_limit = rpr::LimitAction::bounce;
  o.restitution = 1.0;
  sim.set_options(o);
  const rpr::SimulationResult bounce = sim.run(0.0, t2 + 0.05, q0, qd0, 0.01, rpr::zero_torque());
  INFO("hits at " << bounce.limit_events[0].t << ", " << bounce.limit_events[1].t << "; analytic " << t1 << ", " << t2);
  REQUIRE(bounce.limit_events.size() == 2);
  CHECK(!bounce.stopped_at_limit);
  CHECK(bounce.stats.restarts == 2);
  CHECK(std::abs(bounce.limit_events[0].t - t1) < 1e-8);
  CHECK(std::abs(bounce.limit_events[1].t - t2) < 1e-8);
  CHECK(bounce.limit_events[1].qd(1) == Approx(-v1).epsilon(1e-9));  // the elastic bounce kept the speed
  // Between the hits the slide flies up to lower + v1^2 / (2 a) and back.
  double apex = lower;
  for (const rpr::Sample& s : bounce.samples)
    if (s.t > t1 && s.t < t2) apex = std::max(apex, s.q(1));
  CHECK(apex == Approx(lower + v1 * v1 / (2 * a)).margin(a * 0.01 * 0.01));
}

TEST_CASE("fixed-step simulator: rk4 by default, CVODE integrators rejected naming the integrator",
          "[fixed-step-simulator][validation]") {
  const rpr::Model1d model(rpr::example_parameters(1));
  rpr::FixedStepSimulator<rpr::Model1d> sim(model);
  CHECK(sim.options().integrator == rpr::Integrator::rk4);
  for (const auto integrator : {rpr::Integrator::cvode_bdf, rpr::Integrator::cvode_adams}) {
    rpr::SimulationOptions o;
    o.integrator = integrator;
    try {
      rpr::FixedStepSimulator<rpr::Model1d> bad(model, o);
      FAIL("no exception");
    } catch (const rpr::ParameterError& e) {
      CHECK(e.field() == "integrator");
      CHECK(std::string(e.what()).find(rpr::to_string(integrator)) != std::string::npos);
      CHECK(std::string(e.what()).find("rpr::Simulator") != std::string::npos);
    }
    CHECK_THROWS_AS(sim.set_options(o), rpr::ParameterError);
    CHECK(sim.options().integrator == rpr::Integrator::rk4);  // the old options stay
  }
  rpr::SimulationOptions euler;
  euler.integrator = rpr::Integrator::semi_implicit_euler;
  sim.set_options(euler);
  CHECK(sim.options().integrator == rpr::Integrator::semi_implicit_euler);
  CHECK(sim.run(0.0, 0.01, Vector3d(0, 0.3, 0), Vector3d::Zero(), 0.01, rpr::zero_torque()).samples.size() == 2);
}

TEST_CASE("fixed-step simulator: a sample callback takes the samples as they come, the same as those kept",
          "[fixed-step-simulator][sample-callback]") {
  // With the slide's stop under LimitAction::stop the run ends with one more sample at the hit: the callback gets it
  // too, once.
  const rpr::Model2d model(rpr_test::frictionless(2));
  rpr::SimulationOptions o;
  o.integrator = rpr::Integrator::rk4;
  o.fixed_step = 1e-3;
  o.limits[1] = rpr::JointLimit{-0.3, 1.0};
  rpr::FixedStepSimulator<rpr::Model2d> sim(model, o);
  const Vector3d q0(0.2, 0.1, -0.3), qd0(1.0, 0.2, 0.7);
  const rpr::SimulationResult kept = sim.run(0.0, 5.0, q0, qd0, 0.1, rpr::zero_torque());
  REQUIRE(kept.stopped_at_limit);
  CHECK(kept.sample_count == kept.samples.size());

  std::vector<rpr::Sample> seen;
  sim.set_sample_callback([&seen](const rpr::Sample& s) { seen.push_back(s); });
  const rpr::SimulationResult streamed = sim.run(0.0, 5.0, q0, qd0, 0.1, rpr::zero_torque());
  CHECK(streamed.samples.empty());
  CHECK(streamed.sample_count == kept.samples.size());
  REQUIRE(seen.size() == kept.samples.size());
  for (std::size_t k = 0; k < seen.size(); ++k) {
    CHECK(seen[k].t == kept.samples[k].t);
    CHECK(seen[k].q == kept.samples[k].q);
    CHECK(seen[k].qd == kept.samples[k].qd);
    CHECK(seen[k].motor_torque == kept.samples[k].motor_torque);
  }
  CHECK(streamed.t == kept.t);
  CHECK(streamed.q == kept.q);

  // A callback that throws ends the run after the samples before, with the exception.
  seen.clear();
  sim.set_sample_callback([&seen](const rpr::Sample& s) {
    if (s.t > 0.25) throw std::runtime_error("disk full");
    seen.push_back(s);
  });
  try {
    sim.run(0.0, 5.0, q0, qd0, 0.1, rpr::zero_torque());
    FAIL("no error");
  } catch (const rpr::SimulationError& e) {
    CHECK(e.cause() == rpr::SimulationError::Cause::sample_callback_threw);
    CHECK(e.flag_name() == "RPR_SAMPLE_CALLBACK_THREW");
    CHECK(std::string(e.what()).find("the sample callback threw at t = 0.3") != std::string::npos);
    CHECK(std::string(e.what()).find("disk full") != std::string::npos);
    CHECK(e.partial().sample_count == 3);
    REQUIRE(e.callback_exception() != nullptr);
  }
  CHECK(seen.size() == 3);  // t = 0, 0.1, 0.2
  // An empty function: the samples are kept again.
  sim.set_sample_callback(nullptr);
  CHECK(sim.run(0.0, 1.0, q0, qd0, 0.1, rpr::zero_torque()).samples.size() == 11);
}

TEMPLATE_LIST_TEST_CASE("fixed-step simulator: a step of sampled control is a run over the period, to the bit",
                   "[fixed-step-simulator][stepping]", rpr_test::DoubleCases) {
  constexpr int N = TestType::scheme;
  using ModelT = rpr::Model<double, N>;
  const ModelT model(rpr::example_parameters(N));
  for (const auto integrator :
       {rpr::Integrator::rk4, rpr::Integrator::semi_implicit_euler, rpr::Integrator::dopri5, rpr::Integrator::dop853}) {
    rpr::SimulationOptions o;
    o.integrator = integrator;
    o.fixed_step = 3e-4;  // not a divisor of the period (for the fixed-step integrators)
    rpr::FixedStepSimulator<ModelT> stepping(model, o), runs(model, o);
    Vector3d q(0.3, 0.1, 0.5), qd(0.8, 0.2, -1.0);
    stepping.start(0.0, q, qd);
    long steps = 0;
    for (int k = 0; k < 100; ++k) {
      // A feedback of the sampled state, held over the period.
      const Vector3d u = Vector3d(0.05, 0.02, 0.01).cwiseProduct(Vector3d(0.2, 0.3, 0.1) - q) - 0.002 * qd;
      const double t = stepping.time();
      REQUIRE(stepping.step(1e-3, u) == rpr::StepStatus::reached);
      const rpr::SimulationResult r = runs.run(t, stepping.time(), q, qd, 1e-3, rpr::constant_torque(u));
      CHECK(stepping.q() == r.q);
      CHECK(stepping.qd() == r.qd);
      steps += r.stats.steps;
      q = r.q;
      qd = r.qd;
    }
    CHECK(stepping.stats().steps == steps);
    CHECK(stepping.stats().restarts == 0);
  }
}

TEST_CASE("fixed-step simulator: stepping keeps a resting joint on its stop, one hit",
          "[fixed-step-simulator][stepping]") {
  const rpr::Model2d model(rpr_test::frictionless(2));
  rpr::SimulationOptions o;
  o.integrator = rpr::Integrator::rk4;
  o.fixed_step = 1e-4;
  o.limits[1].lower = -0.1;
  o.on_limit = rpr::LimitAction::bounce;
  o.restitution = 0.0;
  rpr::FixedStepSimulator<rpr::Model2d> sim(model, o);
  sim.start(0.0, Vector3d(0.0, 0.0, 0.3), Vector3d(0.5, -0.2, 0.4));
  int hits = 0;
  for (int k = 0; k < 1000; ++k) hits += sim.step(1e-3, Vector3d(0.01, 0.0, 0.0)) == rpr::StepStatus::hit;
  CHECK(hits == 1);
  CHECK(sim.limit_events().size() == 1);
  CHECK(sim.q()(1) == -0.1);
  CHECK(sim.qd()(1) == 0.0);
  // A run() from that state starts on the stop and logs the contact again, one hit per run: what stepping avoids.
  rpr::SimulationResult r = sim.run(0.0, 1e-3, sim.q(), sim.qd(), 1e-3, rpr::constant_torque(Vector3d(0.01, 0, 0)));
  CHECK(r.limit_events.size() == 1);
}

TEST_CASE("simulation and control take Eigen expressions wherever they take a vector", "[fixed-step-simulator][api]") {
  const rpr::Model3d model(rpr::example_parameters(3));
  const Vector3d q(0.2, 0.3, 0.4), qd(0.1, -0.2, 0.3);
  // Each call with expressions gives what it gives for the vectors they evaluate to.
  CHECK(rpr::linearize(model, q + q, Vector3d::Zero(), 0.5 * qd).A ==
        rpr::linearize(model, Vector3d(2 * q), Vector3d(0, 0, 0), Vector3d(0.5 * qd)).A);
  const rpr::ComputedTorque<rpr::Model3d> controller(model, Vector3d::Constant(100.0), 2 * Vector3d::Constant(10.0));
  CHECK(controller.motor_torques(q, qd, q + qd, Vector3d::Zero(), -qd) ==
        controller.motor_torques(q, qd, Vector3d(q + qd), Vector3d(0, 0, 0), Vector3d(-qd)));
  const rpr::HeldJoints held{rpr::StopSide::none, rpr::StopSide::lower, rpr::StopSide::none};
  CHECK(
      rpr::held_forward_dynamics(model, q, qd.cwiseProduct(Vector3d(1, 0, 1)), Vector3d::Ones(),
                                 rpr::FrictionSign::exact, held) ==
      rpr::held_forward_dynamics(model, q, Vector3d(0.1, 0.0, 0.3), Vector3d(1, 1, 1), rpr::FrictionSign::exact, held));
  CHECK(rpr::impact_velocity(model, 2 * q, qd, 2, 0.5) == rpr::impact_velocity(model, Vector3d(2 * q), qd, 2, 0.5));
  const Vector3d u = 0.01 * qd;
  rpr::FixedStepSimulator<rpr::Model3d> a(model), b(model);
  a.start(0.0, q.reverse(), Vector3d::Zero());
  b.start(0.0, Vector3d(0.4, 0.3, 0.2), Vector3d(0, 0, 0));
  REQUIRE(a.step(1e-3, 0.01 * qd) == rpr::StepStatus::reached);
  REQUIRE(b.step(1e-3, u) == rpr::StepStatus::reached);
  CHECK(a.q() == b.q());
  CHECK(a.run(0.0, 0.01, q.reverse(), Vector3d::Zero(), 0.01, rpr::constant_torque(0.01 * qd)).q ==
        b.run(0.0, 0.01, Vector3d(0.4, 0.3, 0.2), Vector3d(0, 0, 0), 0.01, rpr::constant_torque(u)).q);
}

TEST_CASE("fixed-step simulator: the model's own position ranges are end stops unless model_end_stops is false",
          "[fixed-step-simulator][end-stop]") {
  // Scheme 2's slide falls from q20 at v0 onto the lower end of its model range: at the analytic time
  // (v0 + sqrt(v0^2 + 2 a (q20 - lower))) / a, the options giving no limits of their own.
  rpr_test::FallingSlide slide(rpr_test::frictionless(2));
  slide.parameters.limits[1] = rpr::JointLimit::position(slide.lower, 1.0).with_velocity(2.0);
  const rpr::Model2d model(slide.parameters);
  const Vector3d q0(0.2, slide.q20, -0.3), qd0(1.0, slide.v0, 0.7);
  rpr::SimulationOptions o;
  o.integrator = rpr::Integrator::rk4;
  o.fixed_step = 1e-3;
  rpr::FixedStepSimulator<rpr::Model2d> sim(model, o);
  CHECK(sim.end_stops()[1].lower == slide.lower);
  CHECK(sim.end_stops()[1].upper == 1.0);
  CHECK(std::isinf(sim.options().limits[1].lower));  // the options as given
  const rpr::SimulationResult r = sim.run(0.0, 5.0, q0, qd0, 0.1, rpr::zero_torque());
  REQUIRE(r.stopped_at_limit);
  REQUIRE(r.limit_events.size() == 1);
  CHECK(r.limit_events[0].joint == 1);
  CHECK(std::abs(r.t - slide.time_to_stop()) < 1e-8);

  // limits narrows the model's range: the stop 0.1 m higher is hit first.
  o.limits[1] = rpr::JointLimit{slide.lower + 0.1, 5.0};
  sim.set_options(o);
  CHECK(sim.end_stops()[1].lower == slide.lower + 0.1);
  CHECK(sim.end_stops()[1].upper == 1.0);
  const double v = std::sqrt(slide.v0 * slide.v0 + 2 * slide.a * (slide.q20 - slide.lower - 0.1));
  CHECK(std::abs(sim.run(0.0, 5.0, q0, qd0, 0.1, rpr::zero_torque()).t - (slide.v0 + v) / slide.a) < 1e-8);

  // Off: only limits, here none; the slide falls through the model's range for the whole run.
  o.limits = rpr::JointLimits{};
  o.model_end_stops = false;
  sim.set_options(o);
  const rpr::SimulationResult free = sim.run(0.0, slide.time_to_stop() + 0.5, q0, qd0, 0.1, rpr::zero_torque());
  CHECK(!free.stopped_at_limit);
  CHECK(free.limit_events.empty());
  CHECK(free.q(1) < slide.lower);

  // Ranges that do not overlap: refused, naming the joint, the options in effect kept.
  o.model_end_stops = true;
  o.limits[1] = rpr::JointLimit{2.0, 3.0};
  std::string field;
  try {
    sim.set_options(o);
  } catch (const rpr::ParameterError& e) {
    field = e.field();
  }
  CHECK(field == "limits[1]");
  CHECK(!sim.options().model_end_stops);
  // set_model() keeps the end stops in effect.
  o.limits = rpr::JointLimits{};
  sim.set_options(o);
  rpr::Parametersd wider = slide.parameters;
  wider.limits[1] = rpr::JointLimit::position(-5.0, 5.0);
  sim.set_model(rpr::Model2d(wider));
  CHECK(sim.end_stops()[1].lower == slide.lower);
}
