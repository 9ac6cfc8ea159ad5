// The simulation layer (rpr/simulation.hpp): physical invariants of simulated motions, agreement between the
// integrators, FixedStepSimulator against Simulator, end-stop events and impacts, restarts without allocation, and the
// handling of bad input and failures.
#include <Eigen/Eigenvalues>
#include <catch2/catch.hpp>
#include <optional>
#include <stdexcept>

#include "rpr/rpr.hpp"
#include "rpr/simulation.hpp"
#include "simulation_fixtures.hpp"
#include "test_support.hpp"

long rpr_test_allocations();  // allocation_counter.cpp: calls of operator new so far

using namespace rpr_test;
using rpr::Vector3d;

namespace {

template <int N> using Sim = rpr::Simulator<rpr::Model<double, N>>;

rpr::SimulationOptions tight(rpr::Integrator integrator = rpr::Integrator::cvode_bdf) {
  rpr::SimulationOptions o;
  o.integrator = integrator;
  o.rtol = 1e-12;
  o.atol.setConstant(1e-12);
  return o;
}

/// Energy scale of a state: kinetic plus the magnitude of the potential energy.
template <typename ModelT> double energy_scale(const ModelT& m, const Vector3d& q, const Vector3d& qd) {
  return rpr::kinetic_energy(m, q, qd) + std::abs(rpr::potential_energy(m, q));
}

const Vector3d kQ0(0.3, 0.1, 0.5), kQd0(0.8, 0.2, -1.0);

/// The kinetic energy an impact of joint j with restitution e removes: (1 - e^2) qd_j^2 / (2 W_jj), W = M^-1.
template <typename ModelT> double impact_loss(const ModelT& m, const rpr::LimitEvent& ev, double e) {
  const rpr::Matrix3d W = rpr::mass_matrix(m, ev.q).inverse();
  return 0.5 * (1 - e * e) * ev.qd(ev.joint) * ev.qd(ev.joint) / W(ev.joint, ev.joint);
}

}  // namespace

// ---- physics ---------------------------------------------------------------------------------------------------

TEMPLATE_LIST_TEST_CASE("without torque and friction the total energy is conserved", "[simulation][energy]",
                        rpr_test::DoubleCases) {
  constexpr int N = TestType::scheme;
  const rpr::Model<double, N> model(rpr_test::frictionless(N));
  const double E0 = rpr::total_energy(model, kQ0, kQd0), scale = energy_scale(model, kQ0, kQd0);
  for (const auto integrator : {rpr::Integrator::cvode_bdf, rpr::Integrator::cvode_adams}) {
    Sim<N> sim(model, tight(integrator));
    const rpr::SimulationResult r = sim.run(0.0, 20.0, kQ0, kQd0, 0.1, rpr::zero_torque());
    REQUIRE(r.samples.size() == 201);
    double worst = 0;
    for (const rpr::Sample& s : r.samples) worst = std::max(worst, std::abs(rpr::total_energy(model, s.q, s.qd) - E0));
    INFO("scheme " << N << " integrator " << rpr::to_string(integrator) << ": |E - E0| <= " << worst
                   << ", scale " << scale << ", steps " << r.stats.steps);
    CHECK(worst / scale < 1e-8);
    CHECK(r.t == 20.0);
  }
}

TEMPLATE_LIST_TEST_CASE("with friction the total energy never increases", "[simulation][energy]",
                        rpr_test::DoubleCases) {
  constexpr int N = TestType::scheme;
  const rpr::Model<double, N> model(rpr::example_parameters(N));
  rpr::SimulationOptions o;
  o.rtol = 1e-10;
  o.atol.setConstant(1e-11);
  Sim<N> sim(model, o);
  const rpr::SimulationResult r = sim.run(0.0, 4.0, kQ0, kQd0, 0.01, rpr::zero_torque());
  const double scale = energy_scale(model, kQ0, kQd0);
  double previous = rpr::total_energy(model, kQ0, kQd0), worst_rise = 0;
  for (const rpr::Sample& s : r.samples) {
    const double E = rpr::total_energy(model, s.q, s.qd);
    worst_rise = std::max(worst_rise, E - previous);
    previous = E;
  }
  INFO("scheme " << N << ": largest rise between samples " << worst_rise << ", scale " << scale);
  CHECK(worst_rise <= 1e-9 * scale);
  CHECK(previous < rpr::total_energy(model, kQ0, kQd0) - 1e-3 * scale);  // and friction did dissipate
}

TEST_CASE("scheme 2: the slide falls with a = g m / (m + I_rho2 n2^2)", "[simulation][analytic]") {
  const rpr_test::FallingSlide slide(rpr_test::frictionless(2));
  const rpr::Parametersd& p = slide.parameters;
  const rpr::Model2d model(p);
  const double a = slide.a;
  for (const auto integrator : {rpr::Integrator::cvode_bdf, rpr::Integrator::cvode_adams, rpr::Integrator::rk4}) {
    rpr::SimulationOptions o;
    o.integrator = integrator;
    o.fixed_step = 1e-3;
    Sim<2> sim(model, o);
    const rpr::SimulationResult r = sim.run(0.0, 2.0, kQ0, kQd0, 0.05, rpr::zero_torque());
    double worst = 0;
    for (const rpr::Sample& s : r.samples) {
      const double q2 = kQ0(1) + kQd0(1) * s.t - 0.5 * a * s.t * s.t;
      worst = std::max({worst, std::abs(s.q(1) - q2), std::abs(s.qd(1) - (kQd0(1) - a * s.t))});
    }
    INFO(rpr::to_string(integrator) << ": worst deviation " << worst);
    CHECK(worst < 1e-8);
  }
}

TEST_CASE("scheme 3: the hanging end link swings on the free slide with the linearised period",
          "[simulation][analytic]") {
  // Uniform links (centres of mass on the link axes, diagonal tensors) and a point payload at the gripper: q3 = -pi/2
  // (link 3 hanging down) is an equilibrium for every q2, and joint 1 decouples (M12 = M13 = 0).
  rpr::Parametersd p = rpr::paper_uniform_parameters<double>(
      3, {0.8, 0.5, 0.4}, {12.0, 6.0, 2.5},
      {Vector3d(0.5, 0.5, 0.1), Vector3d(0.02, 0.15, 0.15), Vector3d(0.035, 0.035, 0.004)}, 0.8);
  p.drives[0] = rpr::Drived().with_rotor_inertia(1e-4).with_gear_ratio(120.0);
  p.drives[1] = rpr::Drived().with_rotor_inertia(3e-5).with_gear_ratio(1000.0);
  p.drives[2] = rpr::Drived().with_rotor_inertia(2e-5).with_gear_ratio(50.0);
  const rpr::Model3d model(p);
  const Vector3d q_eq(0.0, 0.3, -M_PI / 2);
  REQUIRE(rpr::gravity_torque(model, q_eq).norm() < 1e-12);
  const rpr::Matrix3d M = rpr::mass_matrix(model, q_eq);
  REQUIRE(std::abs(M(0, 1)) + std::abs(M(0, 2)) < 1e-12);

  // Stiffness dG/dq of the (q2, q3) block by central differences, frequency from K v = w^2 M v.
  Eigen::Matrix2d K, Mb = M.bottomRightCorner<2, 2>();
  const double h = 1e-6;
  for (int c = 0; c < 2; ++c) {
    const Vector3d dq = h * Vector3d::Unit(c + 1);
    K.col(c) =
        (rpr::gravity_torque(model, Vector3d(q_eq + dq)) - rpr::gravity_torque(model, Vector3d(q_eq - dq))).tail<2>() /
        (2 * h);
  }
  K = 0.5 * (K + K.transpose()).eval();
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::Matrix2d> eig(K, Mb);
  const double omega = std::sqrt(eig.eigenvalues()(1));
  CHECK(std::abs(eig.eigenvalues()(0)) < 1e-6 * eig.eigenvalues()(1));  // the free slide: a zero mode
  const double period = 2 * M_PI / omega;

  Sim<3> sim(model, tight());
  const double amplitude = 1e-3;
  const rpr::SimulationResult r = sim.run(0.0, 3.2 * period, Vector3d(0.0, 0.3, -M_PI / 2 + amplitude),
                                          Vector3d::Zero(), period / 400, rpr::zero_torque());
  std::vector<double> up;  // upward zero crossings of q3 + pi/2
  double q1_drift = 0;
  for (std::size_t k = 1; k < r.samples.size(); ++k) {
    const double a = r.samples[k - 1].q(2) + M_PI / 2, b = r.samples[k].q(2) + M_PI / 2;
    if (a < 0 && b >= 0) up.push_back(r.samples[k - 1].t + (r.samples[k].t - r.samples[k - 1].t) * a / (a - b));
    q1_drift = std::max(q1_drift, std::abs(r.samples[k].q(0)));
  }
  REQUIRE(up.size() == 3);
  const double measured = (up.back() - up.front()) / static_cast<double>(up.size() - 1);
  INFO("period: linearised " << period << " s, simulated " << measured << " s");
  CHECK(std::abs(measured - period) < 1e-5 * period);
  CHECK(q1_drift < 1e-9);
}

// ---- integrators -------------------------------------------------------------------------------------------------

TEMPLATE_LIST_TEST_CASE("CVODE agrees with RK4 of a small step, and its error shrinks with rtol", "[simulation][accuracy]",
                        rpr_test::DoubleCases) {
  constexpr int N = TestType::scheme;
  // A smooth problem: a wide regularisation of the Coulomb friction, so that RK4 with h = 5e-5 is a reference to
  // ~1e-11 (with the default 1e-3 m/s the stick-slip transitions last ~1e-4 s and need a smaller step).
  rpr::Model<double, N> model(rpr::example_parameters(N));
  model.set_friction_regularisation(0.05);
  const rpr::MotorTorqueFunction motor = [](double t, const Vector3d&, const Vector3d&) -> Vector3d {
    return Vector3d(0.2 * std::sin(3 * t), 0.03 * std::cos(2 * t), 0.05 * std::sin(5 * t));
  };
  const auto final_state = [&](const rpr::SimulationOptions& o) {
    Sim<N> sim(model, o);
    const rpr::SimulationResult r = sim.run(0.0, 1.0, kQ0, kQd0, 0.25, motor);
    rpr::Vector6d x;
    x << r.q, r.qd;
    return x;
  };
  rpr::SimulationOptions rk;
  rk.integrator = rpr::Integrator::rk4;
  rk.fixed_step = 5e-5;
  const rpr::Vector6d reference = final_state(rk);
  for (const auto integrator : {rpr::Integrator::cvode_bdf, rpr::Integrator::cvode_adams}) {
    double previous = 1.0;
    for (const double rtol : {1e-6, 1e-8, 1e-10}) {
      rpr::SimulationOptions o;
      o.integrator = integrator;
      o.rtol = rtol;
      o.atol.setConstant(1e-2 * rtol);
      const double err = (final_state(o) - reference).cwiseAbs().maxCoeff();
      INFO(rpr::to_string(integrator) << " rtol " << rtol << ": error " << err);
      CHECK(err < previous);
      CHECK(err < 100 * rtol);
      previous = err;
    }
  }
}

TEST_CASE("fixed-step integrators land on every sample time", "[simulation][fixed-step]") {
  const rpr::Model1d model(rpr::example_parameters(1));
  for (const auto integrator : {rpr::Integrator::rk4, rpr::Integrator::semi_implicit_euler}) {
    rpr::SimulationOptions o;
    o.integrator = integrator;
    o.fixed_step = 3e-3;  // not a divisor of the sample interval
    Sim<1> sim(model, o);
    long calls = 0;
    double last = -1;
    bool increasing = true;
    sim.set_step_callback([&](double t, const Vector3d&, const Vector3d&) {
      ++calls;
      increasing = increasing && t > last;
      last = t;
    });
    const rpr::SimulationResult r = sim.run(0.0, 0.1, kQ0, kQd0, 0.01, rpr::zero_torque());
    REQUIRE(r.samples.size() == 11);
    for (std::size_t k = 0; k < r.samples.size(); ++k) CHECK(r.samples[k].t == (k == 10 ? 0.1 : 0.01 * k));
    CHECK(calls == r.stats.steps);
    CHECK(calls == 40);  // per interval of 0.01: three steps of 3e-3 and the shortened one of 1e-3
    CHECK(increasing);
    CHECK(r.stats.rhs_evaluations >= r.stats.steps);
    const std::vector<double> times{0.0, 0.0123, 0.05, 0.0500001};
    const rpr::SimulationResult l = sim.run(times, kQ0, kQd0, rpr::zero_torque());
    REQUIRE(l.samples.size() == times.size());
    for (std::size_t k = 0; k < times.size(); ++k) CHECK(l.samples[k].t == times[k]);
  }
  // The dt_out grid ends at t_end even when t_end is not on it.
  Sim<1> sim(model);
  const rpr::SimulationResult r = sim.run(0.5, 0.535, kQ0, kQd0, 0.01, rpr::zero_torque());
  REQUIRE(r.samples.size() == 5);
  CHECK(r.samples[3].t == Approx(0.53).epsilon(1e-15));
  CHECK(r.samples[4].t == 0.535);
}

TEST_CASE("samples record the motor torque applied", "[simulation]") {
  const rpr::Model2d model(rpr::example_parameters(2));
  const Vector3d motor(0.1, -0.02, 0.03);
  Sim<2> sim(model);
  const rpr::SimulationResult r = sim.run(0.0, 0.1, kQ0, kQd0, 0.05, rpr::constant_torque(motor));
  for (const rpr::Sample& s : r.samples) CHECK(s.motor_torque == motor);
}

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

namespace {

/// Every sample, event, counter and the final state of two runs are the same to the bit.
void check_same_results(const rpr::SimulationResult& a, const rpr::SimulationResult& b) {
  REQUIRE(a.samples.size() == b.samples.size());
  for (std::size_t k = 0; k < a.samples.size(); ++k) {
    INFO("sample " << k);
    CHECK(a.samples[k].t == b.samples[k].t);
    CHECK(a.samples[k].q == b.samples[k].q);
    CHECK(a.samples[k].qd == b.samples[k].qd);
    CHECK(a.samples[k].motor_torque == b.samples[k].motor_torque);
  }
  REQUIRE(a.limit_events.size() == b.limit_events.size());
  for (std::size_t k = 0; k < a.limit_events.size(); ++k) {
    INFO("event " << k);
    CHECK(a.limit_events[k].joint == b.limit_events[k].joint);
    CHECK(a.limit_events[k].upper == b.limit_events[k].upper);
    CHECK(a.limit_events[k].t == b.limit_events[k].t);
    CHECK(a.limit_events[k].q == b.limit_events[k].q);
    CHECK(a.limit_events[k].qd == b.limit_events[k].qd);
  }
  CHECK(a.t == b.t);
  CHECK(a.q == b.q);
  CHECK(a.qd == b.qd);
  CHECK(a.stopped_at_limit == b.stopped_at_limit);
  CHECK(a.stats.steps == b.stats.steps);
  CHECK(a.stats.rhs_evaluations == b.stats.rhs_evaluations);
  CHECK(a.stats.root_evaluations == b.stats.root_evaluations);
  CHECK(a.stats.restarts == b.stats.restarts);
}

}  // namespace

TEMPLATE_LIST_TEST_CASE("FixedStepSimulator gives Simulator's results to the bit for rk4 and semi-implicit Euler",
                   "[simulation][fixed-step]", rpr_test::DoubleCases) {
  constexpr int N = TestType::scheme;
  using ModelT = rpr::Model<double, N>;
  const ModelT model(rpr::example_parameters(N));
  // Feedback towards a point beyond the limits: the joints hit their stops, bounce, and (restitution 0) come to rest.
  const rpr::MotorTorqueFunction motor = [](double t, const Vector3d& q, const Vector3d& qd) -> Vector3d {
    const Vector3d target(0.9, 0.8, -0.7), kp(0.05, 0.02, 0.02), kd(0.005, 0.002, 0.002);
    return Vector3d(kp.cwiseProduct(target - q) - kd.cwiseProduct(qd) + Vector3d(0.0, 0.0, 0.01 * std::sin(3 * t)));
  };
  for (const auto integrator : {rpr::Integrator::rk4, rpr::Integrator::semi_implicit_euler})
    for (const auto action : {rpr::LimitAction::stop, rpr::LimitAction::bounce})
      for (const double e : {0.0, 0.5}) {
        rpr::SimulationOptions o;
        o.integrator = integrator;
        o.fixed_step = 7e-4;  // not a divisor of the sample interval
        o.limits[0].upper = 0.6;
        o.limits[1] = rpr::JointLimit{-0.2, 0.6};
        o.limits[2] = rpr::JointLimit{-0.4, 0.9};
        o.on_limit = action;
        o.restitution = e;
        Sim<N> cvode_side(model, o);
        rpr::FixedStepSimulator<ModelT> fixed(model, o);
        std::vector<double> steps_a, steps_b;
        cvode_side.set_step_callback([&](double t, const Vector3d&, const Vector3d&) { steps_a.push_back(t); });
        fixed.set_step_callback([&](double t, const Vector3d&, const Vector3d&) { steps_b.push_back(t); });
        const rpr::SimulationResult a = cvode_side.run(0.0, 2.0, kQ0, kQd0, 0.02, motor);
        const rpr::SimulationResult b = fixed.run(0.0, 2.0, kQ0, kQd0, 0.02, motor);
        INFO("scheme " << N << " " << rpr::to_string(integrator) << " on_limit "
                       << (action == rpr::LimitAction::stop ? "stop" : "bounce") << " e " << e << ": "
                       << a.limit_events.size() << " events");
        CHECK(!a.limit_events.empty());
        check_same_results(a, b);
        CHECK(steps_a == steps_b);
        const std::vector<double> times{0.0, 0.0123, 0.05, 0.0500001, 0.3};
        check_same_results(cvode_side.run(times, kQ0, kQd0, motor), fixed.run(times, kQ0, kQd0, motor));
      }
  // A failing run: the same error, with the same partial result.
  rpr::SimulationOptions o;
  o.integrator = rpr::Integrator::rk4;
  o.max_steps = 10;
  const auto failure = [&](auto&& sim) {
    std::optional<rpr::SimulationError> error;
    try {
      sim.run(0.0, 1.0, kQ0, kQd0, 1e-3, rpr::zero_torque());
    } catch (const rpr::SimulationError& e) {
      error.emplace(e);
    }
    REQUIRE(error);
    return *error;
  };
  const rpr::SimulationError ea = failure(Sim<N>(model, o)), eb = failure(rpr::FixedStepSimulator<ModelT>(model, o));
  CHECK(std::string(ea.what()) == eb.what());
  CHECK(ea.flag_name() == "RPR_TOO_MUCH_WORK");
  check_same_results(ea.partial(), eb.partial());
}

TEST_CASE("the computed-torque controller allocates nothing", "[control]") {
  const rpr::Model3d model(rpr::example_parameters(3));
  const rpr::ComputedTorque<rpr::Model3d> controller(model, Vector3d(400.0, 900.0, 100.0), Vector3d(40.0, 60.0, 20.0),
                                                     rpr::FrictionSign::smooth);
  Vector3d sum = Vector3d::Zero();
  const long before = rpr_test_allocations();
  for (int k = 0; k < 100; ++k) {
    const Vector3d q = kQ0 + 1e-3 * k * kQd0;
    sum += controller.motor_torques(q, kQd0, kQ0, kQd0, Vector3d(0.1, 0.2, 0.3));
  }
  CHECK(rpr_test_allocations() - before == 0);
  CHECK(sum.allFinite());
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

TEST_CASE("a limit hit is located to 1e-8 s: scheme 2's slide falling onto its lower stop", "[simulation][end-stop]") {
  const rpr_test::FallingSlide slide(rpr_test::frictionless(2));
  const rpr::Parametersd& p = slide.parameters;
  const rpr::Model2d model(p);
  const double a = slide.a;
  const double lower = slide.lower, q20 = slide.q20, v0 = slide.v0;
  // q20 + v0 t - a t^2 / 2 = lower
  const double t_hit = (v0 + std::sqrt(v0 * v0 + 2 * a * (q20 - lower))) / a;
  const Vector3d q0(0.2, q20, -0.3), qd0(1.0, v0, 0.7);
  for (const auto integrator : {rpr::Integrator::cvode_bdf, rpr::Integrator::cvode_adams, rpr::Integrator::rk4,
                                rpr::Integrator::semi_implicit_euler}) {
    rpr::SimulationOptions o;
    o.integrator = integrator;
    o.fixed_step = 1e-3;
    o.limits[1].lower = lower;
    o.limits[1].upper = 1.0;
    o.on_limit = rpr::LimitAction::stop;
    Sim<2> sim(model, o);
    const rpr::SimulationResult r = sim.run(0.0, 5.0, q0, qd0, 0.1, rpr::zero_torque());
    INFO(rpr::to_string(integrator) << ": hit at " << r.t << ", analytic " << t_hit);
    REQUIRE(r.stopped_at_limit);
    REQUIRE(r.limit_events.size() == 1);
    const rpr::LimitEvent& ev = r.limit_events.front();
    CHECK(ev.joint == 1);
    CHECK(!ev.upper);
    CHECK(ev.t == r.t);
    CHECK(ev.q(1) == lower);
    CHECK(r.q(1) == lower);
    CHECK(ev.qd(1) < 0);
    CHECK(r.samples.back().t == r.t);
    CHECK(r.samples[r.samples.size() - 2].t < r.t);
    if (integrator == rpr::Integrator::semi_implicit_euler)
      CHECK(std::abs(r.t - t_hit) < o.fixed_step);  // first order: the trajectory itself is O(h) off
    else
      CHECK(std::abs(r.t - t_hit) < 1e-8);
  }
}

TEST_CASE("elastic end stops conserve the energy, inelastic ones remove (1 - e^2) qd_j^2 / 2 W_jj",
          "[simulation][end-stop][energy]") {
  const rpr::Model1d model(rpr_test::frictionless(1));
  const Vector3d q0(0.2, 0.0, 0.1), qd0(0.5, 0.1, 2.0);
  const double E0 = rpr::total_energy(model, q0, qd0), scale = energy_scale(model, q0, qd0);
  for (const auto integrator : {rpr::Integrator::cvode_bdf, rpr::Integrator::rk4}) {
    rpr::SimulationOptions o = tight(integrator);
    o.fixed_step = 2e-4;
    o.limits[1].lower = -0.2;  // the slide bounces on its lower stop
    o.limits[2] = rpr::JointLimit{-0.5, 0.5};
    o.on_limit = rpr::LimitAction::bounce;
    o.restitution = 1.0;
    Sim<1> sim(model, o);
    const rpr::SimulationResult r = sim.run(0.0, 2.0, q0, qd0, 0.01, rpr::zero_torque());
    double worst = 0;
    for (const rpr::Sample& s : r.samples) worst = std::max(worst, std::abs(rpr::total_energy(model, s.q, s.qd) - E0));
    INFO(rpr::to_string(integrator)
         << ": " << r.limit_events.size() << " impacts, |E - E0| <= " << worst);
    CHECK(r.limit_events.size() >= 4);
    CHECK(r.stats.restarts == static_cast<long>(r.limit_events.size()));
    CHECK(worst / scale < (integrator == rpr::Integrator::rk4 ? 1e-7 : 1e-8));
    CHECK(!r.stopped_at_limit);
    CHECK(r.t == 2.0);
  }
  // e = 0.6 on joint 3 only: the energy drops by the impact losses and by nothing else.
  rpr::SimulationOptions o = tight();
  o.limits[2] = rpr::JointLimit{-0.5, 0.5};
  o.on_limit = rpr::LimitAction::bounce;
  o.restitution = 0.6;
  Sim<1> sim(model, o);
  const rpr::SimulationResult r = sim.run(0.0, 1.5, q0, qd0, 0.5, rpr::zero_torque());
  REQUIRE(r.limit_events.size() >= 2);
  double losses = 0;
  for (const rpr::LimitEvent& ev : r.limit_events) {
    CHECK(ev.joint == 2);
    const bool rests = 0.6 * std::abs(ev.qd(2)) <= o.rest_velocity;
    losses += impact_loss(model, ev, rests ? 0.0 : 0.6);
  }
  const double E1 = rpr::total_energy(model, r.q, r.qd);
  INFO(r.limit_events.size() << " impacts, energy lost " << E0 - E1 << ", predicted " << losses);
  CHECK(std::abs((E0 - E1) - losses) < 1e-8 * scale);
  CHECK(losses > 1e-3 * scale);
}

TEST_CASE("a plastic impact leaves the slide resting on its stop until the drive lifts it", "[simulation][end-stop]") {
  const rpr::Parametersd p = rpr_test::frictionless(2);
  const rpr::Model2d model(p);
  const double n2 = p.drives[1].gear_ratio;
  const double m22 = rpr::mass_matrix(model, Vector3d::Zero().eval())(1, 1);
  const double weight = 9.81 * (p.links[1].mass + p.links[2].mass + p.payload.mass);
  // The motor force on the slide ramps up from t = 1: n2 M_D2 = n2 k (t - 1); the stop pushes until it equals the
  // weight, at t_r = 1 + weight / (n2 k), then the slide rises with q2 - lower = n2 k (t - t_r)^3 / (6 m22).
  const double k = 0.05, lower = -0.1, t_r = 1.0 + weight / (n2 * k);
  const rpr::MotorTorqueFunction motor = [k](double t, const Vector3d&, const Vector3d&) -> Vector3d {
    return Vector3d(0.01, t > 1.0 ? k * (t - 1.0) : 0.0, 0.0);
  };
  for (const auto integrator : {rpr::Integrator::cvode_bdf, rpr::Integrator::rk4}) {
    rpr::SimulationOptions o;
    o.integrator = integrator;
    o.fixed_step = 1e-3;
    o.rtol = 1e-10;
    o.atol.setConstant(1e-12);
    o.limits[1].lower = lower;
    o.on_limit = rpr::LimitAction::bounce;
    o.restitution = 0.0;
    Sim<2> sim(model, o);
    const rpr::SimulationResult r = sim.run(0.0, 2.5, Vector3d(0.0, 0.0, 0.3), Vector3d(0.5, -0.2, 0.4), 0.01, motor);
    INFO(rpr::to_string(integrator) << ": lift-off predicted at " << t_r);
    REQUIRE(r.limit_events.size() == 1);
    CHECK(r.limit_events[0].t < 1.0);
    double worst_rest = 0, worst_rise = 0;
    for (const rpr::Sample& s : r.samples) {
      if (s.t > r.limit_events[0].t && s.t <= t_r)
        worst_rest = std::max(worst_rest, std::abs(s.q(1) - lower) + std::abs(s.qd(1)));
      if (s.t > t_r) {
        const double expected = lower + n2 * k * std::pow(s.t - t_r, 3) / (6 * m22);
        worst_rise = std::max(worst_rise, std::abs(s.q(1) - expected));
      }
    }
    CHECK(worst_rest == 0.0);  // exactly on the stop, at rest
    CHECK(worst_rise < 1e-7);
    CHECK(r.q(1) > lower + 1e-3);
    CHECK(r.samples.back().q(0) > 0.5);  // joint 1 kept turning meanwhile
  }
}

TEST_CASE("a run started on a limit and moving into it hits it at once", "[simulation][end-stop]") {
  const rpr::Model2d model(rpr_test::frictionless(2));
  rpr::SimulationOptions o;
  o.limits[2] = rpr::JointLimit{-1.0, 0.5};
  Sim<2> sim(model, o);
  const rpr::SimulationResult r =
      sim.run(0.0, 1.0, Vector3d(0.0, 0.0, 0.5), Vector3d(0.0, 0.0, 0.2), 0.1, rpr::zero_torque());
  CHECK(r.stopped_at_limit);
  CHECK(r.t == 0.0);
  REQUIRE(r.limit_events.size() == 1);
  CHECK(r.limit_events[0].upper);
  CHECK(r.samples.size() == 1);
  // Moving away from it: no event.
  const rpr::SimulationResult away =
      sim.run(0.0, 0.2, Vector3d(0.0, 0.0, 0.5), Vector3d(0.0, 0.0, -0.2), 0.1, rpr::zero_torque());
  CHECK(!away.stopped_at_limit);
  CHECK(away.limit_events.empty());
  CHECK(away.q(2) < 0.5);
}

// ---- restarts, reuse, copies ---------------------------------------------------------------------------------------

TEST_CASE("a run restarts from a new state without allocating, and a restart continues the motion",
          "[simulation][restart]") {
  const rpr::Model3d model(rpr::example_parameters(3));
  rpr::SimulationOptions o;
  o.rtol = 1e-10;
  o.atol.setConstant(1e-12);
  o.limits[2] = rpr::JointLimit{-0.4, 0.9};
  o.on_limit = rpr::LimitAction::bounce;
  o.restitution = 0.5;
  Sim<3> sim(model, o);
  const rpr::MotorTorqueFunction motor = rpr::constant_torque(Vector3d(0.1, 0.01, 0.02));
  rpr::SimulationResult r;
  sim.run(0.0, 1.0, kQ0, kQd0, 0.01, motor, r);
  REQUIRE(!r.limit_events.empty());
  const long before = rpr_test_allocations();
  sim.run(0.0, 1.0, kQ0, kQd0, 0.01, motor, r);
  CHECK(rpr_test_allocations() - before == 0);

  // Halfway and on: the same motion to the integration tolerance (the restart drops CVODE's history).
  const rpr::SimulationResult whole = sim.run(0.0, 1.0, kQ0, kQd0, 0.5, motor);
  const rpr::SimulationResult first = sim.run(0.0, 0.5, kQ0, kQd0, 0.5, motor);
  const rpr::SimulationResult second = sim.run(0.5, 1.0, first.q, first.qd, 0.5, motor);
  CHECK(rel_error(second.q, whole.q) < 1e-7);
  CHECK(rel_error(second.qd, whole.qd) < 1e-7);
}

TEST_CASE("simulators move and copy", "[simulation]") {
  const rpr::Model1d model(rpr::example_parameters(1));
  Sim<1> a(model);
  const rpr::SimulationResult ra = a.run(0.0, 0.2, kQ0, kQd0, 0.1, rpr::zero_torque());
  Sim<1> b(std::move(a));
  CHECK_THROWS_AS(a.run(0.0, 0.2, kQ0, kQd0, 0.1, rpr::zero_torque()), rpr::Error);  // NOLINT: moved-from
  const rpr::SimulationResult rb = b.run(0.0, 0.2, kQ0, kQd0, 0.1, rpr::zero_torque());
  CHECK(rb.q == ra.q);
  Sim<1> c(b);
  rpr::SimulationOptions o = c.options();
  o.integrator = rpr::Integrator::cvode_adams;
  c.set_options(o);
  CHECK(b.options().integrator == rpr::Integrator::cvode_bdf);
  const rpr::SimulationResult rc = c.run(0.0, 0.2, kQ0, kQd0, 0.1, rpr::zero_torque());
  CHECK(rel_error(rc.q, ra.q) < 1e-6);
  a = c;  // copy-assign into the moved-from one
  CHECK(a.options().integrator == rpr::Integrator::cvode_adams);
  CHECK(a.run(0.0, 0.2, kQ0, kQd0, 0.1, rpr::zero_torque()).q == rc.q);
  b = std::move(c);
  CHECK(b.options().integrator == rpr::Integrator::cvode_adams);
}

namespace {

/// Runs \p f and returns the field of the ParameterError it throws ("" if none).
template <typename F> std::string field_of(F&& f) {
  try {
    f();
  } catch (const rpr::ParameterError& e) {
    return e.field();
  }
  return "";
}

}  // namespace

// ---- sampled control: start() and step() --------------------------------------------------------------------------

namespace {

/// A smooth reference of joint motion and its derivatives.
void reference(double t, Vector3d& q, Vector3d& qd, Vector3d& qdd) {
  q << 0.5 * std::sin(t), 0.3 + 0.1 * std::sin(2 * t), 0.3 * std::cos(t);
  qd << 0.5 * std::cos(t), 0.2 * std::cos(2 * t), -0.3 * std::sin(t);
  qdd << -0.5 * std::sin(t), -0.4 * std::sin(2 * t), -0.3 * std::cos(t);
}

/// The motor torques of period k, the zero-order hold of a sequence: what a long run is given to replay a loop.
rpr::MotorTorqueFunction held_sequence(const std::vector<double>& t_start, const std::vector<Vector3d>& u) {
  return [&t_start, &u](double t, const Vector3d&, const Vector3d&) -> Vector3d {
    const auto k = std::upper_bound(t_start.begin(), t_start.end(), t) - t_start.begin();
    return u[static_cast<std::size_t>(std::max<std::ptrdiff_t>(k - 1, 0))];
  };
}

}  // namespace

TEST_CASE("a 1 kHz zero-order-hold loop gives the motion of one long run with the same torques",
          "[simulation][stepping]") {
  rpr::Parametersd p = rpr::example_parameters(3);
  p.friction_regularisation = 0.05;  // no stick-slip: the long run is then an accurate reference
  const rpr::Model3d model(p);
  const rpr::ComputedTorque<rpr::Model3d> controller(model, Vector3d(400.0, 900.0, 100.0), Vector3d(40.0, 60.0, 20.0),
                                                     rpr::FrictionSign::smooth);
  for (const auto integrator : {rpr::Integrator::cvode_bdf, rpr::Integrator::cvode_adams, rpr::Integrator::rk4}) {
    rpr::SimulationOptions o = tight(integrator);
    o.rtol = 1e-10;
    o.fixed_step = 1e-4;
    o.limits[2] = rpr::JointLimit{-0.4, 0.303};  // joint 3, started towards it, hits its upper stop
    o.on_limit = rpr::LimitAction::bounce;
    o.restitution = 0.0;
    Sim<3> sim(model, o);
    Vector3d q_ref, qd_ref, qdd_ref;
    reference(0.0, q_ref, qd_ref, qdd_ref);
    const Vector3d q0 = q_ref, qd0 = qd_ref + Vector3d(0.0, 0.0, 0.2);
    sim.start(0.0, q0, qd0);
    std::vector<double> t_start;
    std::vector<Vector3d> u, q_reached;
    int hits = 0;
    for (int k = 0; k < 300; ++k) {
      reference(sim.time(), q_ref, qd_ref, qdd_ref);
      t_start.push_back(sim.time());
      u.push_back(controller.motor_torques(sim.q(), sim.qd(), q_ref, qd_ref, qdd_ref));
      const rpr::StepStatus status = sim.step(1e-3, u.back());
      REQUIRE(status != rpr::StepStatus::stopped);
      hits += status == rpr::StepStatus::hit;
      q_reached.push_back(sim.q());
    }
    std::vector<double> times = t_start;
    times.push_back(sim.time());
    rpr::SimulationOptions lo = tight();
    lo.limits = o.limits;
    lo.on_limit = o.on_limit;
    lo.restitution = o.restitution;
    const rpr::SimulationResult whole = Sim<3>(model, lo).run(times, q0, qd0, held_sequence(t_start, u));
    double worst = 0;
    for (std::size_t k = 0; k < q_reached.size(); ++k)
      worst = std::max(worst, (q_reached[k] - whole.samples[k + 1].q).cwiseAbs().maxCoeff());
    INFO(rpr::to_string(integrator)
         << ": " << sim.stats().steps << " steps, " << sim.stats().restarts << " restarts; the long run "
         << whole.stats.steps << " steps; largest difference in q " << worst);
    CHECK(worst < 1e-7);
    CHECK((sim.qd() - whole.qd).cwiseAbs().maxCoeff() < 1e-6);
    REQUIRE(sim.limit_events().size() == whole.limit_events.size());
    CHECK(sim.limit_events().size() >= 1);
    CHECK(hits == static_cast<int>(sim.limit_events().size()));  // a period has at most one bounce here
    for (std::size_t k = 0; k < whole.limit_events.size(); ++k)
      CHECK(std::abs(sim.limit_events()[k].t - whole.limit_events[k].t) < 1e-7);
    CHECK(sim.time() == Approx(0.3).epsilon(1e-12));
  }
}

TEST_CASE("stepping: a joint resting on its stop is one hit, not one per period, the drive lifts it off",
          "[simulation][stepping][end-stop]") {
  const rpr::Parametersd p = rpr_test::frictionless(2);
  const rpr::Model2d model(p);
  const double n2 = p.drives[1].gear_ratio;
  const double weight = 9.81 * (p.links[1].mass + p.links[2].mass + p.payload.mass);
  const double lower = -0.1, k = 0.05, t_r = 1.0 + weight / (n2 * k);  // n2 k (t - 1) = weight at t_r
  for (const auto integrator : {rpr::Integrator::cvode_bdf, rpr::Integrator::cvode_adams, rpr::Integrator::rk4}) {
    rpr::SimulationOptions o;
    o.integrator = integrator;
    o.fixed_step = 1e-4;
    o.limits[1].lower = lower;
    o.on_limit = rpr::LimitAction::bounce;
    o.restitution = 0.0;
    Sim<2> sim(model, o);
    sim.start(0.0, Vector3d(0.0, 0.0, 0.3), Vector3d(0.5, -0.2, 0.4));
    int hits = 0;
    double lift_off = -1;
    const long before = rpr_test_allocations();
    while (sim.time() < 2.5) {
      const double t = sim.time();
      const rpr::StepStatus status = sim.step(1e-3, Vector3d(0.01, t > 1.0 ? k * (t - 1.0) : 0.0, 0.0));
      hits += status == rpr::StepStatus::hit;
      if (lift_off < 0 && t > 1.0 && sim.q()(1) > lower) lift_off = t;
    }
    const long allocations = rpr_test_allocations() - before;
    INFO(rpr::to_string(integrator)
         << ": lift-off predicted at " << t_r << ", in the period from " << lift_off);
    CHECK(hits == 1);
    REQUIRE(sim.limit_events().size() == 1);
    CHECK(sim.limit_events().front().t < 0.5);
    // The hold changes the torque at the periods' starts: the slide leaves the stop in the period after t_r.
    CHECK(lift_off >= t_r - 1e-3);
    CHECK(lift_off < t_r + 1e-3);
    CHECK(sim.q()(1) > lower + 1e-3);
    CHECK(allocations <= 1);  // the one event's entry in limit_events()
  }
}

TEST_CASE("stepping: a stop at a limit ends the stepping at the hit, and a further step throws",
          "[simulation][stepping][end-stop]") {
  const rpr_test::FallingSlide slide(rpr_test::frictionless(2));
  const rpr::Parametersd& p = slide.parameters;
  const rpr::Model2d model(p);
  const double a = slide.a;
  const double lower = slide.lower, q20 = slide.q20, v0 = slide.v0;
  const double t_hit = (v0 + std::sqrt(v0 * v0 + 2 * a * (q20 - lower))) / a;
  for (const auto integrator : {rpr::Integrator::cvode_bdf, rpr::Integrator::rk4}) {
    rpr::SimulationOptions o;
    o.integrator = integrator;
    o.fixed_step = 1e-3;
    o.limits[1].lower = lower;
    o.on_limit = rpr::LimitAction::stop;
    Sim<2> sim(model, o);
    sim.start(0.0, Vector3d(0.2, q20, -0.3), Vector3d(1.0, v0, 0.7));
    int periods = 0;
    rpr::StepStatus status = rpr::StepStatus::reached;
    while (status == rpr::StepStatus::reached && periods < 10000) {
      status = sim.step(1e-2, Vector3d::Zero());
      ++periods;
    }
    INFO(rpr::to_string(integrator) << ": stopped at " << sim.time() << ", analytic hit " << t_hit);
    REQUIRE(status == rpr::StepStatus::stopped);
    CHECK(periods == static_cast<int>(std::ceil(t_hit / 1e-2)));
    CHECK(std::abs(sim.time() - t_hit) < 1e-8);
    CHECK(sim.q()(1) == lower);
    REQUIRE(sim.limit_events().size() == 1);
    CHECK(sim.limit_events().front().t == sim.time());
    CHECK(sim.qd()(1) < 0);  // the velocity of approach
    try {
      (void)sim.step(1e-2, Vector3d::Zero());
      FAIL("no exception");
    } catch (const rpr::Error& e) {
      CHECK(std::string(e.what()).find("stopped at a limit") != std::string::npos);
      CHECK(std::string(e.what()).find("joint 2 hit its lower limit") != std::string::npos);
    }
    sim.start(0.0, Vector3d(0.2, q20, -0.3), Vector3d(1.0, v0, 0.7));  // start() goes on
    CHECK(sim.step(1e-2, Vector3d::Zero()) == rpr::StepStatus::reached);
  }
}

TEST_CASE("stepping: bad arguments, steps before start(), after run() or a failure", "[simulation][stepping]") {
  const rpr::Model1d model(rpr::example_parameters(1));
  Sim<1> sim(model);
  CHECK_THROWS_AS(sim.step(1e-3, Vector3d::Zero()), rpr::Error);
  CHECK_THROWS_AS(sim.time(), rpr::Error);
  CHECK(field_of([&] { sim.start(std::nan(""), kQ0, kQd0); }) == "t0");
  CHECK(field_of([&] { sim.start(0.0, Vector3d(0, std::nan(""), 0), kQd0); }) == "q0[1]");
  sim.start(0.0, kQ0, kQd0);
  CHECK(sim.time() == 0.0);
  CHECK(sim.q() == kQ0);
  CHECK(sim.qd() == kQd0);
  CHECK(field_of([&] { (void)sim.step(0.0, Vector3d::Zero()); }) == "dt");
  CHECK(field_of([&] { (void)sim.step(-1e-3, Vector3d::Zero()); }) == "dt");
  CHECK(field_of([&] { (void)sim.step(1e-3, Vector3d(0, std::nan(""), 0)); }) == "motor_torques[1]");
  CHECK(sim.step(1e-3, Vector3d::Zero()) == rpr::StepStatus::reached);  // a bad argument changes nothing
  CHECK(sim.time() == 1e-3);
  (void)sim.run(0.0, 0.1, kQ0, kQd0, 0.1, rpr::zero_torque());
  CHECK_THROWS_AS(sim.step(1e-3, Vector3d::Zero()), rpr::Error);  // run() ended the stepping

  rpr::SimulationOptions o;
  o.max_steps = 5;
  sim.set_options(o);
  sim.start(0.0, kQ0, kQd0);
  try {
    (void)sim.step(1.0, Vector3d::Zero());
    FAIL("no exception");
  } catch (const rpr::SimulationError& e) {
    CHECK(e.flag_name() == "CV_TOO_MUCH_WORK");
    CHECK(e.partial().stats.steps == 5);
  }
  CHECK_THROWS_WITH(sim.step(1e-3, Vector3d::Zero()), Catch::Contains("the last step failed"));
  sim.start(0.0, kQ0, kQd0);
  for (int k = 0; k < 3; ++k) CHECK(sim.step(1e-4, Vector3d::Zero()) == rpr::StepStatus::reached);  // per step()
}

// ---- the Jacobian hook -------------------------------------------------------------------------------------------

TEMPLATE_LIST_TEST_CASE(
    "the simulator's analytic Jacobian, control by difference quotients, matches the full right-hand side",
    "[simulation][jacobian]", rpr_test::DoubleCases) {
  constexpr int N = TestType::scheme;
  rpr::Parametersd p = rpr::example_parameters(N);
  p.friction_regularisation = 0.05;
  const rpr::Model<double, N> model(p);
  const rpr::Vector3d kp(40.0, 0.5, 3.0), kd(4.0, 0.05, 0.3), q_ref(0.1, 0.2, 0.3);
  const rpr::MotorTorqueFunction motor = [&](double, const Vector3d& q, const Vector3d& qd) -> Vector3d {
    return kp.cwiseProduct(q_ref - q) - kd.cwiseProduct(qd);
  };
  // The core both simulators run, with the feedback above as its motor torques.
  rpr::detail::FixedStepEngine<rpr::Model<double, N>> core(
      model, rpr::detail::FixedStepEngine<rpr::Model<double, N>>::default_options());
  core.motor = &motor;
  const auto rhs = [&](const rpr::Vector6d& x) {
    rpr::Vector6d out;
    REQUIRE(core.derivative(0.0, x.data(), out.data(), nullptr) == 0);
    return out;
  };
  std::mt19937 rng(3 + N);
  for (int k = 0; k < 5; ++k) {
    const State s = random_state(rng);
    rpr::Vector6d x;
    x << s.q, s.qd;
    rpr::Matrix6d J;
    REQUIRE(core.analytic_jacobian(0.0, x.data(), J.data()) == 0);
    // Central differences of the whole right-hand side.
    rpr::Matrix6d Jfd;
    for (int c = 0; c < 6; ++c) {
      const double h = 1e-6 * std::max(1.0, std::abs(x(c)));
      rpr::Vector6d xp = x, xm = x;
      xp(c) += h;
      xm(c) -= h;
      Jfd.col(c) = (rhs(xp) - rhs(xm)) / (2 * h);
    }
    INFO("scheme " << N << "\nJ\n" << J << "\nfinite differences\n" << Jfd);
    CHECK((J - Jfd).cwiseAbs().maxCoeff() < 1e-5 * std::max(1.0, Jfd.cwiseAbs().maxCoeff()));
  }
  core.motor = nullptr;
  CHECK(Sim<N>::analytic_jacobian_available());
}

// ---- bad input ---------------------------------------------------------------------------------------------------

TEST_CASE("bad options are rejected with the option's name", "[simulation][validation]") {
  const rpr::Model1d model(rpr::example_parameters(1));
  const auto rejected = [&](void (*change)(rpr::SimulationOptions&)) {
    rpr::SimulationOptions o;
    change(o);
    return field_of([&] { Sim<1> sim(model, o); });
  };
  CHECK(rejected([](rpr::SimulationOptions& o) { o.rtol = 0; }) == "rtol");
  CHECK(rejected([](rpr::SimulationOptions& o) { o.rtol = -1e-6; }) == "rtol");
  CHECK(rejected([](rpr::SimulationOptions& o) { o.rtol = std::nan(""); }) == "rtol");
  CHECK(rejected([](rpr::SimulationOptions& o) { o.atol(3) = 0; }) == "atol[3]");
  CHECK(rejected([](rpr::SimulationOptions& o) { o.max_steps = 0; }) == "max_steps");
  CHECK(rejected([](rpr::SimulationOptions& o) { o.initial_step = -1; }) == "initial_step");
  CHECK(rejected([](rpr::SimulationOptions& o) { o.max_step = -1; }) == "max_step");
  CHECK(rejected([](rpr::SimulationOptions& o) {
          o.initial_step = 0.1;
          o.max_step = 0.01;
        }) == "initial_step");
  CHECK(rejected([](rpr::SimulationOptions& o) { o.fixed_step = 0; }) == "fixed_step");
  CHECK(rejected([](rpr::SimulationOptions& o) { o.limits[1] = rpr::JointLimit{0.5, 0.2}; }) == "limits[1]");
  CHECK(rejected([](rpr::SimulationOptions& o) { o.limits[2] = rpr::JointLimit{0.5, 0.5}; }) == "limits[2]");
  CHECK(rejected([](rpr::SimulationOptions& o) { o.limits[0].lower = std::nan(""); }) == "limits[0]");
  CHECK(rejected([](rpr::SimulationOptions& o) { o.restitution = 1.5; }) == "restitution");
  CHECK(rejected([](rpr::SimulationOptions& o) { o.restitution = -0.1; }) == "restitution");
  CHECK(rejected([](rpr::SimulationOptions& o) { o.rest_velocity = -1; }) == "rest_velocity");
  CHECK(rejected([](rpr::SimulationOptions& o) { o.event_time_tolerance = 0; }) == "event_time_tolerance");
  CHECK(rejected([](rpr::SimulationOptions& o) { o.integrator = static_cast<rpr::Integrator>(17); }) == "integrator");
  CHECK(rejected([](rpr::SimulationOptions&) {}).empty());

  try {
    rpr::SimulationOptions o;
    o.rtol = 0;
    Sim<1> sim(model, o);
    FAIL("no exception");
  } catch (const rpr::ParameterError& e) {
    CHECK(std::string(e.what()).rfind("rtol: must be > 0", 0) == 0);
  }
  // set_options validates first and keeps the old options on failure.
  Sim<1> sim(model);
  rpr::SimulationOptions bad;
  bad.rtol = -1;
  CHECK_THROWS_AS(sim.set_options(bad), rpr::ParameterError);
  CHECK(sim.options().rtol == 1e-8);
}

TEST_CASE("bad run arguments are rejected with the argument's name", "[simulation][validation]") {
  const rpr::Model2d model(rpr::example_parameters(2));
  rpr::SimulationOptions o;
  o.limits[1] = rpr::JointLimit{-0.5, 0.5};
  Sim<2> sim(model, o);
  const auto zero = rpr::zero_torque();
  const double nan = std::nan(""), inf = std::numeric_limits<double>::infinity();
  CHECK(field_of([&] { sim.run(1.0, 1.0, kQ0, kQd0, 0.1, zero); }) == "t_end");
  CHECK(field_of([&] { sim.run(1.0, 0.5, kQ0, kQd0, 0.1, zero); }) == "t_end");
  CHECK(field_of([&] { sim.run(nan, 1.0, kQ0, kQd0, 0.1, zero); }) == "t0");
  CHECK(field_of([&] { sim.run(0.0, inf, kQ0, kQd0, 0.1, zero); }) == "t_end");
  CHECK(field_of([&] { sim.run(0.0, 1.0, kQ0, kQd0, 0.0, zero); }) == "dt_out");
  CHECK(field_of([&] { sim.run(0.0, 1.0, Vector3d(0, nan, 0), kQd0, 0.1, zero); }) == "q0[1]");
  CHECK(field_of([&] { sim.run(0.0, 1.0, kQ0, Vector3d(0, 0, inf), 0.1, zero); }) == "qd0[2]");
  CHECK(field_of([&] { sim.run(0.0, 1.0, Vector3d(0, 0.7, 0), kQd0, 0.1, zero); }) == "q0[1]");  // above the limit
  CHECK(field_of([&] { sim.run(0.0, 1.0, kQ0, kQd0, 0.1, rpr::MotorTorqueFunction{}); }) == "motor");
  CHECK(field_of([&] { sim.run(std::vector<double>{0.0}, kQ0, kQd0, zero); }) == "times");
  CHECK(field_of([&] { sim.run(std::vector<double>{0.0, 0.2, 0.2}, kQ0, kQd0, zero); }) == "times[2]");
  CHECK(field_of([&] { sim.run(std::vector<double>{0.0, 0.3, 0.2}, kQ0, kQd0, zero); }) == "times[2]");
  CHECK(field_of([&] { sim.run(std::vector<double>{0.0, nan}, kQ0, kQd0, zero); }) == "times[1]");
}

// ---- failures ----------------------------------------------------------------------------------------------------

namespace {

void check_partial(const rpr::SimulationError& e, double t_end) {
  const rpr::SimulationResult& p = e.partial();
  CHECK(!p.samples.empty());
  CHECK(p.samples.front().t == 0.0);
  for (const rpr::Sample& s : p.samples) CHECK(s.t <= e.t());
  CHECK(e.t() < t_end);
  CHECK(p.t == e.t());
  CHECK(p.q == e.q());
  CHECK(p.qd == e.qd());
  CHECK(e.q().allFinite());
}

}  // namespace

TEST_CASE("a failing run ends with a SimulationError and keeps its samples", "[simulation][failure]") {
  const rpr::Model1d model(rpr::example_parameters(1));

  SECTION("max_steps reached: CV_TOO_MUCH_WORK") {
    rpr::SimulationOptions o;
    o.max_steps = 10;
    Sim<1> sim(model, o);
    try {
      sim.run(0.0, 1.0, kQ0, kQd0, 1e-5, rpr::zero_torque());
      FAIL("no exception");
    } catch (const rpr::SimulationError& e) {
      CHECK(e.flag_name() == "CV_TOO_MUCH_WORK");
      CHECK(e.cause() == rpr::SimulationError::Cause::too_much_work);
      CHECK(std::string(e.what()).find("CV_TOO_MUCH_WORK") != std::string::npos);
      CHECK(e.partial().stats.steps == 10);
      check_partial(e, 1.0);
      CHECK(e.partial().samples.size() >= 2);
    }
    o.integrator = rpr::Integrator::rk4;
    sim.set_options(o);
    try {
      sim.run(0.0, 1.0, kQ0, kQd0, 1e-3, rpr::zero_torque());
      FAIL("no exception");
    } catch (const rpr::SimulationError& e) {
      CHECK(e.flag_name() == "RPR_TOO_MUCH_WORK");
      CHECK(e.partial().stats.steps == 10);
      CHECK(e.t() == Approx(1e-3));
      check_partial(e, 1.0);
    }
  }

  for (const auto integrator : {rpr::Integrator::cvode_bdf, rpr::Integrator::cvode_adams, rpr::Integrator::rk4}) {
    DYNAMIC_SECTION("the motor callback throws: " << rpr::to_string(integrator)) {
      rpr::SimulationOptions o;
      o.integrator = integrator;
      Sim<1> sim(model, o);
      const rpr::MotorTorqueFunction motor = [](double t, const Vector3d&, const Vector3d&) -> Vector3d {
        if (t > 0.0105) throw std::domain_error("controller exploded");
        return Vector3d::Zero();
      };
      try {
        sim.run(0.0, 1.0, kQ0, kQd0, 1e-3, motor);
        FAIL("no exception");
      } catch (const rpr::SimulationError& e) {
        INFO(e.what());
        CHECK(e.cause() == rpr::SimulationError::Cause::motor_callback_threw);
        CHECK(std::string(e.what()).find("controller exploded") != std::string::npos);
        CHECK(std::string(e.what()).find("threw") != std::string::npos);
        CHECK(!e.flag_name().empty());
        if (integrator == rpr::Integrator::rk4) CHECK(e.flag_name() == "RPR_MOTOR_CALLBACK_THREW");
        CHECK_THROWS_AS(std::rethrow_exception(e.callback_exception()), std::domain_error);
        check_partial(e, 1.0);
        CHECK(e.partial().samples.size() >= 2);  // of t = 0, ..., 0.01 those before the last good step
        CHECK(e.partial().samples.size() <= 11);
        CHECK(e.t() <= 0.0105);
      }
    }
    DYNAMIC_SECTION("the motor callback returns NaN: " << rpr::to_string(integrator)) {
      rpr::SimulationOptions o;
      o.integrator = integrator;
      Sim<1> sim(model, o);
      const rpr::MotorTorqueFunction motor = [](double t, const Vector3d&, const Vector3d&) -> Vector3d {
        return Vector3d(0.0, t > 0.0105 ? std::nan("") : 0.0, 0.0);
      };
      try {
        sim.run(0.0, 1.0, kQ0, kQd0, 1e-3, motor);
        FAIL("no exception");
      } catch (const rpr::SimulationError& e) {
        INFO(e.what());
        CHECK(e.cause() == rpr::SimulationError::Cause::motor_callback_non_finite);
        CHECK(std::string(e.what()).find("non-finite") != std::string::npos);
        CHECK(!e.callback_exception());
        check_partial(e, 1.0);
        CHECK(e.partial().samples.size() >= 2);
        CHECK(e.partial().samples.size() <= 11);
      }
    }
  }

  SECTION("the step callback throws") {
    Sim<1> sim(model);
    int calls = 0;
    sim.set_step_callback([&](double, const Vector3d&, const Vector3d&) {
      if (++calls == 5) throw std::runtime_error("enough");
    });
    try {
      sim.run(0.0, 1.0, kQ0, kQd0, 1e-3, rpr::zero_torque());
      FAIL("no exception");
    } catch (const rpr::SimulationError& e) {
      CHECK(e.cause() == rpr::SimulationError::Cause::step_callback_threw);
      CHECK(e.flag_name() == "RPR_STEP_CALLBACK_THREW");
      CHECK(std::string(e.what()).find("enough") != std::string::npos);
      check_partial(e, 1.0);
    }
    // The simulator is usable afterwards.
    sim.set_step_callback(nullptr);
    CHECK(sim.run(0.0, 0.1, kQ0, kQd0, 0.1, rpr::zero_torque()).t == 0.1);
  }

  SECTION("an unstable fixed step") {
    rpr::Parametersd p = rpr::example_parameters(1);
    p.drives[2].viscous = 10.0;  // joint side n^2 b = 64000 N m s: an eigenvalue near -1e5 / s
    rpr::SimulationOptions o;
    o.integrator = rpr::Integrator::rk4;
    o.fixed_step = 1e-3;        // far beyond RK4's stability limit for it
    o.model_end_stops = false;  // the blow-up, not an end stop, ends the run
    Sim<1> sim(rpr::Model1d(p), o);
    try {
      sim.run(0.0, 1.0, kQ0, kQd0, 0.01, rpr::zero_torque());
      FAIL("no exception");
    } catch (const rpr::SimulationError& e) {
      INFO(e.what());
      CHECK(e.cause() == rpr::SimulationError::Cause::non_finite_state);
      CHECK(e.flag_name() == "RPR_NON_FINITE_STATE");
      check_partial(e, 1.0);
    }
  }
}
