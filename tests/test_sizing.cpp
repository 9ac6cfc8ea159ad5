// The drive checks (rpr/sizing): every check and figure on cycles computed by hand, the thermal model against its
// analytic solutions, the streaming accumulator's two passes, the static holding check against a brute-force scan.
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "test_support.hpp"

namespace {

constexpr double kG = 9.81;

/// Scheme 1 with a frictionless drive 2 (the vertical slide) of the given ratio, efficiency and ratings; drives 1
/// and 3 without ratings; no joint limits.
rpr::Parametersd slide_model(double n, double eta, const rpr::MotorRating& motor,
                             const rpr::GearboxRating& gearbox = rpr::GearboxRating()) {
  rpr::Parametersd p = rpr::example_parameters(1);
  for (auto& d : p.drives) d = rpr::Drived().with_gear_ratio(d.gear_ratio).with_rotor_inertia(d.rotor_inertia);
  p.drives[1] =
      rpr::Drived().with_gear_ratio(n).with_rotor_inertia(2e-5).with_efficiency(eta).with_motor(motor).with_gearbox(
          gearbox);
  p.limits = rpr::JointLimits{};
  return p;
}

double slide_mass(const rpr::Parametersd& p) { return p.links[1].mass + p.links[2].mass + p.payload.mass; }

const rpr::DriveCheck& check_of(const rpr::DriveReport& d, rpr::DriveCheckKind kind) {
  for (const rpr::DriveCheck& c : d.checks)
    if (c.kind == kind) return c;
  FAIL("no check " << rpr::check_name(kind));
  return d.checks.front();
}

bool has_check(const rpr::DriveReport& d, rpr::DriveCheckKind kind) {
  for (const rpr::DriveCheck& c : d.checks)
    if (c.kind == kind) return true;
  return false;
}

void expect_check(const rpr::DriveCheck& c, double value, double limit) {
  INFO(c.name());
  CHECK(c.value == Approx(value).epsilon(1e-12));
  CHECK(c.limit == limit);
  CHECK(c.margin == Approx((limit - value) / limit).epsilon(1e-12).margin(1e-15));
  CHECK(c.ok == (value <= limit));
}

/// Feeds joint 2 (the slide) the samples (t, qd, tau), the other joints at rest with tau = 0, through the
/// accumulator (both passes).
rpr::DriveCheckReport feed(const rpr::Model1d& model, const std::vector<std::array<double, 3>>& samples,
                           const rpr::DriveCheckOptions& options = {}) {
  rpr::DriveCheckAccumulator<1> acc(model, options);
  do {
    for (const auto& s : samples)
      acc.add(s[0], rpr::Vector3d(0, 0.4, 0), rpr::Vector3d(0, s[1], 0), rpr::Vector3d::Zero(),
              rpr::Vector3d(0, s[2], 0));
  } while (acc.next_pass());
  return acc.report();
}

/// The rest-to-rest quintic from a to b over \p duration, sampled at intervals + 1 evenly spaced times.
std::vector<rpr::MotionSample> quintic_samples(const rpr::Vector3d& a, const rpr::Vector3d& b, double duration,
                                               int intervals) {
  std::vector<rpr::MotionSample> samples;
  for (int k = 0; k <= intervals; ++k) {
    const double t = duration * k / intervals, s = t / duration;
    const double f = s * s * s * (10 - 15 * s + 6 * s * s), fd = 30 * s * s * (1 - s) * (1 - s) / duration,
                 fdd = 60 * s * (1 - s) * (1 - 2 * s) / (duration * duration);
    samples.push_back({t, a + (b - a) * f, (b - a) * fd, (b - a) * fdd});
  }
  return samples;
}

}  // namespace

TEST_CASE("sizing: the motor torque through a lossy gear in the checks, both ways", "[sizing]") {
  // (The formulas themselves: tests/test_transmission.cpp.) A constant torque cycle, driving, then driven back.
  const rpr::MotorRating motor = rpr::MotorRating().with_peak_torque(1.0).with_rated_torque(0.5);
  const rpr::Model1d slide(slide_model(100.0, 0.8, motor));
  const rpr::DriveCheckReport driving = feed(slide, {{0.0, 0.1, 60.0}, {2.0, 0.1, 60.0}});
  expect_check(check_of(driving.drives[1], rpr::DriveCheckKind::peak_torque), 60.0 / 80.0, 1.0);
  expect_check(check_of(driving.drives[1], rpr::DriveCheckKind::rms_torque), 60.0 / 80.0, 0.5);
  CHECK_FALSE(driving.fits());
  const rpr::DriveCheckReport back = feed(slide, {{0.0, -0.1, 60.0}, {2.0, -0.1, 60.0}});
  expect_check(check_of(back.drives[1], rpr::DriveCheckKind::peak_torque), 0.8 * 60.0 / 100.0, 1.0);
  expect_check(check_of(back.drives[1], rpr::DriveCheckKind::rms_torque), 0.48, 0.5);
  CHECK(back.fits());
}

TEST_CASE("sizing: a constant holding cycle - every check and figure by hand", "[sizing]") {
  const double n = 400.0, eta = 0.9, kt = 0.05, R = 0.8, Rth = 2.0, tau_th = 600.0;
  const rpr::MotorRating motor = rpr::MotorRating()
                                     .with_rated_torque(0.25)
                                     .with_peak_torque(0.9)
                                     .with_max_speed(500)
                                     .with_torque_constant(kt)
                                     .with_resistance(R)
                                     .with_supply_voltage(24)
                                     .with_thermal_resistance(Rth)
                                     .with_thermal_time_constant(tau_th)
                                     .with_max_temperature(100)
                                     .with_ambient_temperature(30);
  const rpr::GearboxRating gearbox =
      rpr::GearboxRating().with_rated_torque(100).with_peak_torque(150).with_max_input_speed(400);
  rpr::Parametersd p = slide_model(n, eta, motor, gearbox);
  p.limits[1] = rpr::JointLimit::position(0.1, 0.9).with_velocity(0.5).with_acceleration(2.0);
  const rpr::Model1d model(p);
  // At rest at q2 = 0.3 for 2 s: tau2 = m_slide g (no friction at rest), the motor holds it: M = tau / (n eta).
  const rpr::Vector3d rest = rpr::Vector3d::Zero();
  const std::vector<rpr::MotionSample> samples = {{0.0, rpr::Vector3d(0, 0.3, 0), rest, rest},
                                                  {2.0, rpr::Vector3d(0, 0.3, 0), rest, rest}};
  const rpr::DriveCheckReport r = rpr::check_drives(model, samples);
  const double tau = slide_mass(p) * kG, M = tau / (n * eta), I = M / kt, P = R * I * I;
  const rpr::DriveReport& d = r.drives[1];
  CHECK(r.duration == 2.0);
  CHECK(r.samples == 2);
  REQUIRE(d.checks.size() == 11);
  expect_check(check_of(d, rpr::DriveCheckKind::peak_torque), M, 0.9);
  expect_check(check_of(d, rpr::DriveCheckKind::rms_torque), M, 0.25);
  expect_check(check_of(d, rpr::DriveCheckKind::max_speed), 0.0, 500);
  expect_check(check_of(d, rpr::DriveCheckKind::voltage), R * I, 24);
  // Constant loss: the steady temperature is T_amb + R_th P whatever the time constant.
  expect_check(check_of(d, rpr::DriveCheckKind::winding_temperature), 30 + Rth * P, 100);
  expect_check(check_of(d, rpr::DriveCheckKind::gearbox_peak_torque), tau, 150);
  // The joint does not move: the time-weighted cubic mean of a constant is the constant.
  expect_check(check_of(d, rpr::DriveCheckKind::gearbox_rated_torque), tau, 100);
  expect_check(check_of(d, rpr::DriveCheckKind::gearbox_input_speed), 0.0, 400);
  expect_check(check_of(d, rpr::DriveCheckKind::position), 0.2, 0.4);  // 0.3 is 0.2 from the middle 0.5
  expect_check(check_of(d, rpr::DriveCheckKind::velocity), 0.0, 0.5);
  expect_check(check_of(d, rpr::DriveCheckKind::acceleration), 0.0, 2.0);
  const rpr::DriveFigures& f = d.figures;
  CHECK(f.peak_torque_time == 0.0);
  CHECK(*f.rms_current == Approx(I));
  CHECK(*f.peak_current == Approx(I));
  CHECK(*f.copper_loss_energy == Approx(2.0 * P));
  CHECK(f.regenerated_energy == 0.0);
  CHECK(*f.start_winding_temperature == Approx(30 + Rth * P));
  CHECK(*f.inertia_ratio == Approx(slide_mass(p) / (2e-5 * n * n)));  // (M22 - I n^2) / (I n^2), M22 constant
  CHECK(f.min_position == 0.3);
  CHECK(f.max_position == 0.3);
  // Drives 1 and 3 have no ratings and no limits: figures, no checks.
  CHECK(r.drives[0].checks.empty());
  CHECK(r.drives[2].checks.empty());
  CHECK_FALSE(r.drives[0].figures.rms_current.has_value());
  CHECK(r.fits() == (M <= 0.25));
}

TEST_CASE("sizing: RMS torque and regenerated energy on two-level cycles, trapezoidal rule", "[sizing]") {
  const rpr::Model1d model(slide_model(10.0, 0.8, rpr::MotorRating().with_rated_torque(1.0)));
  // qd = 1 throughout; tau = 8 for the first second (driving: M = 8 / 8 = 1), then tau = -4 (driven back:
  // M = 0.8 * -4 / 10 = -0.32), samples at 0, 1, 2, 3.
  const rpr::DriveCheckReport r = feed(model, {{0, 1, 8}, {1, 1, 8}, {2, 1, -4}, {3, 1, -4}});
  const double a = 1.0, b = -0.32;
  const double rms = std::sqrt((a * a + 0.5 * (a * a + b * b) + b * b) / 3.0);
  expect_check(check_of(r.drives[1], rpr::DriveCheckKind::rms_torque), rms, 1.0);
  // Power M n qd: 10 W, then -3.2 W; the negative part, trapezoidal: 0.5 * 3.2 + 3.2.
  CHECK(r.drives[1].figures.regenerated_energy == Approx(0.5 * 3.2 + 3.2));
  CHECK(r.drives[1].figures.peak_power == Approx(10.0));
  CHECK(r.drives[1].figures.peak_power_time == 0.0);
  CHECK(r.drives[1].figures.peak_torque == Approx(1.0));
  // Uneven sampling is weighted by time: one more sample inside the second level changes nothing.
  const rpr::DriveCheckReport r2 = feed(model, {{0, 1, 8}, {1, 1, 8}, {2, 1, -4}, {2.25, 1, -4}, {3, 1, -4}});
  CHECK(r2.drives[1].figures.rms_torque == Approx(rms).epsilon(1e-14));
}

TEST_CASE("sizing: the mean cubic torque of a gearbox on two-level cycles", "[sizing]") {
  const rpr::Model1d model(slide_model(10.0, 1.0, rpr::MotorRating(), rpr::GearboxRating().with_rated_torque(17.0)));
  const double A = 10, B = 20;
  // Constant speed: the speed weights cancel, the trapezoidal rule on |tau|^3.
  rpr::DriveCheckReport r = feed(model, {{0, 1, A}, {1, 1, A}, {2, 1, B}, {3, 1, B}});
  const double same_speed = std::cbrt((A * A * A + B * B * B) / 2.0);  // (1.5 A^3 + 1.5 B^3) / 3
  expect_check(check_of(r.drives[1], rpr::DriveCheckKind::gearbox_rated_torque), same_speed, 17.0);
  CHECK(check_of(r.drives[1], rpr::DriveCheckKind::gearbox_rated_torque).ok);  // 16.5 <= 17
  // Two speeds: the faster level weighs twice: integral |qd| |tau|^3 = A^3 + (A^3 + 2 B^3) / 2 + 2 B^3, integral
  // |qd| = 1 + 1.5 + 2.
  r = feed(model, {{0, 1, A}, {1, 1, A}, {2, 2, B}, {3, 2, B}});
  const double weighted = std::cbrt((1.5 * A * A * A + 3 * B * B * B) / 4.5);
  expect_check(check_of(r.drives[1], rpr::DriveCheckKind::gearbox_rated_torque), weighted, 17.0);
  // The joint does not move: the time-weighted mean.
  r = feed(model, {{0, 0, A}, {1, 0, A}, {2, 0, B}, {3, 0, B}});
  expect_check(check_of(r.drives[1], rpr::DriveCheckKind::gearbox_rated_torque), same_speed, 17.0);
  CHECK(r.drives[1].figures.mean_cubic_gear_torque == Approx(same_speed));
}

TEST_CASE("sizing: voltage, speed and the joint limits by hand", "[sizing]") {
  const double n = 20.0, kt = 0.1, R = 2.0;
  const rpr::MotorRating motor =
      rpr::MotorRating().with_torque_constant(kt).with_resistance(R).with_supply_voltage(30).with_max_speed(50);
  rpr::Parametersd p = slide_model(n, 1.0, motor, rpr::GearboxRating().with_max_input_speed(45));
  p.limits[1] = rpr::JointLimit::position(-1.0, 3.0).with_velocity(2.0).with_acceleration(1.0);
  const rpr::Model1d model(p);
  rpr::DriveCheckAccumulator<1> acc(model);
  // (t, q2, qd2, qdd2, tau2): the voltage R M / kt + kt n qd at each: 2*0.5/0.1 + 0.1*20*1 = 12;
  // 2*(-1)/0.1 + 0.1*20*(-2.4) = -24.8 (the largest magnitude); 0.
  const double rows[3][5] = {{0.0, 0.5, 1.0, 0.5, 10.0}, {0.5, 2.8, -2.4, -1.5, -20.0}, {1.0, -0.9, 0.0, 0.2, 0.0}};
  do {
    for (const auto& s : rows)
      acc.add(s[0], rpr::Vector3d(0, s[1], 0), rpr::Vector3d(0, s[2], 0), rpr::Vector3d(0, s[3], 0),
              rpr::Vector3d(0, s[4], 0));
  } while (acc.next_pass());
  const rpr::DriveReport d = acc.report().drives[1];
  expect_check(check_of(d, rpr::DriveCheckKind::voltage), 24.8, 30);
  expect_check(check_of(d, rpr::DriveCheckKind::max_speed), 48.0, 50);  // |n qd| = 20 * 2.4
  expect_check(check_of(d, rpr::DriveCheckKind::gearbox_input_speed), 48.0, 45);
  expect_check(check_of(d, rpr::DriveCheckKind::position), 1.9, 2.0);  // -0.9 is 1.9 from the middle 1
  expect_check(check_of(d, rpr::DriveCheckKind::velocity), 2.4, 2.0);
  expect_check(check_of(d, rpr::DriveCheckKind::acceleration), 1.5, 1.0);
  CHECK(*d.figures.peak_voltage == Approx(24.8));
  CHECK(d.figures.min_position == -0.9);
  CHECK(d.figures.max_position == 2.8);
  CHECK_FALSE(has_check(d, rpr::DriveCheckKind::winding_temperature));  // no thermal ratings
  const rpr::DriveCheckReport report = acc.report();
  REQUIRE(report.worst());
  CHECK(report.worst()->drive == 1);
  CHECK(report.worst()->check.kind == rpr::DriveCheckKind::acceleration);  // 150 %, the worst
}

TEST_CASE("sizing: the thermal model - exact steps against the analytic solutions", "[sizing]") {
  const double Rth = 1.5, tau = 100.0;
  // Constant loss: theta(h) = R_th P + (theta0 - R_th P) e^{-h/tau}.
  for (double h : {1e-6, 0.3, 10.0, 100.0, 750.0})
    for (double theta0 : {0.0, 7.0, 40.0}) {
      // (written with expm1: R_th P (1 - e^{-h/tau}) loses every digit to cancellation for h << tau)
      const double exact = theta0 * std::exp(-h / tau) - Rth * 12.0 * std::expm1(-h / tau);
      CHECK(rpr::thermal_step(theta0, 12.0, 12.0, h, Rth, tau) == Approx(exact).epsilon(1e-13));
    }
  // A ramp from 0: theta(t) = R_th s (t - tau + tau e^{-t/tau}).
  for (double h : {1e-3, 5.0, 80.0, 400.0}) {
    const double s = 3.0;
    const double exact = Rth * s * tau * (h / tau + std::expm1(-h / tau));
    CHECK(rpr::thermal_step(0.0, 0.0, s * h, h, Rth, tau) == Approx(exact).epsilon(1e-9));
  }
  // No time: nothing changes.
  CHECK(rpr::thermal_step(5.0, 1.0, 100.0, 0.0, Rth, tau) == 5.0);
  // The peak inside an interval where the loss falls while the winding still warms: against a dense scan of the
  // closed form theta(u) = R_th (P0 + s u - s tau) + D e^{-u / tau}.
  const double p0 = 40.0, p1 = 0.0, h = 200.0, theta0 = 10.0;
  const double s = (p1 - p0) / h, D = theta0 - Rth * (p0 - s * tau);
  double scan = theta0;
  for (int k = 0; k <= 200000; ++k) {
    const double u = h * k / 200000.0;
    scan = std::max(scan, Rth * (p0 + s * u - s * tau) + D * std::exp(-u / tau));
  }
  const double theta1 = rpr::thermal_step(theta0, p0, p1, h, Rth, tau);
  const double peak = rpr::thermal_peak(theta0, theta1, p0, p1, h, Rth, tau);
  CHECK(peak > std::max(theta0, theta1) + 1.0);
  CHECK(peak == Approx(scan).epsilon(1e-9));
  // Monotone intervals peak at an end.
  CHECK(rpr::thermal_peak(0.0, rpr::thermal_step(0.0, 5.0, 5.0, 10.0, Rth, tau), 5.0, 5.0, 10.0, Rth, tau) ==
        rpr::thermal_step(0.0, 5.0, 5.0, 10.0, Rth, tau));
}

TEST_CASE("sizing: the winding temperature - step response and the periodic steady cycle", "[sizing]") {
  const double n = 50.0, kt = 0.1, R = 1.0, Rth = 2.0, tau_th = 300.0;
  const rpr::MotorRating motor = rpr::MotorRating()
                                     .with_torque_constant(kt)
                                     .with_resistance(R)
                                     .with_thermal_resistance(Rth)
                                     .with_thermal_time_constant(tau_th)
                                     .with_max_temperature(150)
                                     .with_ambient_temperature(20);
  const rpr::Model1d model(slide_model(n, 1.0, motor));
  // A current of 2 A (M = 0.2, tau = 10) for a time a, then none (a step down taking 1 ns): P = 4 W.
  const double P = R * 4.0, eps = 1e-9;
  auto cycle = [&](double a, double b) {
    return feed(model, {{0, 0, 10.0}, {a, 0, 10.0}, {a + eps, 0, 0.0}, {a + b, 0, 0.0}});
  };
  // A long pause (50 time constants) after the heating: the steady cycle starts cold, and its peak is the step
  // response R_th P (1 - e^{-a/tau}).
  for (double a : {0.5 * tau_th, tau_th, 3.0 * tau_th}) {
    INFO("a = " << a);
    const rpr::DriveCheckReport r = cycle(a, 50.0 * tau_th);
    const rpr::DriveFigures& f = r.drives[1].figures;
    CHECK(*f.start_winding_temperature == Approx(20.0).margin(1e-12));
    CHECK(*f.peak_winding_temperature == Approx(20.0 + Rth * P * (1 - std::exp(-a / tau_th))).epsilon(1e-9));
    expect_check(check_of(r.drives[1], rpr::DriveCheckKind::winding_temperature), *f.peak_winding_temperature, 150);
  }
  // Heating a, cooling b, repeated: theta_peak = R_th P (1 - e^{-a/tau}) / (1 - e^{-(a+b)/tau}).
  const double a = 60.0, b = 140.0;
  const rpr::DriveCheckReport r = cycle(a, b);
  const double peak = Rth * P * (1 - std::exp(-a / tau_th)) / (1 - std::exp(-(a + b) / tau_th));
  const double start = peak * std::exp(-b / tau_th);
  CHECK(*r.drives[1].figures.peak_winding_temperature == Approx(20.0 + peak).epsilon(1e-8));
  CHECK(*r.drives[1].figures.start_winding_temperature == Approx(20.0 + start).epsilon(1e-8));
  // The copper loss per cycle, trapezoidal: P a (+ the nanosecond ramp).
  CHECK(*r.drives[1].figures.copper_loss_energy == Approx(P * a).epsilon(1e-9));
}

TEST_CASE("sizing: the dwell - the holding torque at the last position counts", "[sizing]") {
  const rpr::Parametersd p = slide_model(400.0, 0.9, rpr::MotorRating().with_rated_torque(1.0));
  const rpr::Model1d model(p);
  // One second of motion whose forces are given as zero, then 3 s at rest: tau = G = m_slide g there.
  rpr::DriveCheckOptions options;
  options.dwell = 3.0;
  const rpr::DriveCheckReport r = feed(model, {{0, 0, 0}, {1, 0, 0}}, options);
  const double hold = slide_mass(p) * kG / (400.0 * 0.9);
  CHECK(r.duration == 4.0);
  CHECK(r.samples == 2);
  expect_check(check_of(r.drives[1], rpr::DriveCheckKind::rms_torque), hold * std::sqrt(3.0 / 4.0), 1.0);
  CHECK(r.drives[1].figures.peak_torque == Approx(hold));
  CHECK(r.drives[1].figures.peak_torque_time == 1.0);
  // One sample and a dwell is a cycle; one sample alone is not.
  CHECK(feed(model, {{0, 0, 0}}, options).duration == 3.0);
  CHECK_THROWS_WITH(feed(model, {{0, 0, 0}}), Catch::Contains("no duration"));
}

TEST_CASE("sizing: the accumulator - passes, constant state, equal to check_drives, errors name the sample",
          "[sizing]") {
  const rpr::Model1d model(rpr::example_parameters(1));
  const std::vector<rpr::MotionSample> samples =
      quintic_samples(rpr::Vector3d(0, 0.3, 0), rpr::Vector3d(1.5, 0.6, 0.8), 2.0, 400);
  // The example arm's drive 1 has thermal ratings: two passes.
  rpr::DriveCheckAccumulator<1> acc(model);
  CHECK(acc.pass() == 1);
  for (const auto& s : samples) acc.add(s.t, s.q, s.qd, s.qdd);
  CHECK_THROWS_WITH(acc.report(), Catch::Contains("before the last pass"));
  REQUIRE(acc.next_pass());
  CHECK(acc.pass() == 2);
  for (const auto& s : samples) acc.add(s.t, s.q, s.qd, s.qdd);
  CHECK_FALSE(acc.next_pass());
  const rpr::DriveCheckReport streamed = acc.report();
  const rpr::DriveCheckReport at_once = rpr::check_drives(model, samples);
  for (int j = 0; j < 3; ++j) {
    REQUIRE(streamed.drives[j].checks.size() == at_once.drives[j].checks.size());
    for (std::size_t i = 0; i < streamed.drives[j].checks.size(); ++i)
      CHECK(streamed.drives[j].checks[i].value == at_once.drives[j].checks[i].value);
  }
  // The forces given (a loads table's) give the same as those computed.
  rpr::DriveCheckAccumulator<1> given(model);
  do {
    for (const auto& s : samples) given.add(s.t, s.q, s.qd, s.qdd, rpr::inverse_dynamics(model, s.q, s.qd, s.qdd));
  } while (given.next_pass());
  CHECK(given.report().drives[0].figures.rms_torque == streamed.drives[0].figures.rms_torque);
  // The state does not grow with the samples.
  static_assert(sizeof(rpr::DriveCheckAccumulator<1>) < 4096, "constant, small state");
  // Without thermal ratings anywhere: one pass.
  rpr::Parametersd cold = rpr::example_parameters(1);
  cold.drives[0].motor.thermal_resistance.reset();
  rpr::DriveCheckAccumulator<1> one(rpr::Model1d{cold});
  for (const auto& s : samples) one.add(s.t, s.q, s.qd, s.qdd);
  CHECK_FALSE(one.next_pass());
  CHECK_FALSE(one.report().drives[0].figures.peak_winding_temperature.has_value());
  CHECK_THROWS_WITH(one.add(9.0, samples[0].q, samples[0].qd, samples[0].qdd), Catch::Contains("after the last pass"));
  // A second pass that is not the first's samples.
  rpr::DriveCheckAccumulator<1> short_second(model);
  for (const auto& s : samples) short_second.add(s.t, s.q, s.qd, s.qdd);
  REQUIRE(short_second.next_pass());
  short_second.add(samples[0].t, samples[0].q, samples[0].qd, samples[0].qdd);
  CHECK_THROWS_WITH(short_second.next_pass(), Catch::Contains("the second pass must add the samples of the first"));
  // Bad samples: the error names the sample and the quantity.
  constexpr double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  const rpr::Vector3d q(0, 0.4, 0), z = rpr::Vector3d::Zero();
  rpr::DriveCheckAccumulator<1> bad(model);
  bad.add(0.0, q, z, z);
  CHECK_THROWS_WITH(bad.add(0.1, q, rpr::Vector3d(0, nan, 0), z),
                    "drive checks: sample 2 (t = 0.1 s): qd[1] is not finite (nan)");
  CHECK_THROWS_WITH(bad.add(0.1, q, z, rpr::Vector3d(inf, 0, 0)),
                    "drive checks: sample 2 (t = 0.1 s): qdd[0] is not finite (inf)");
  CHECK_THROWS_WITH(bad.add(0.1, q, z, z, rpr::Vector3d(0, 0, -inf)),
                    "drive checks: sample 2 (t = 0.1 s): tau[2] is not finite (-inf)");
  CHECK_THROWS_WITH(bad.add(nan, q, z, z), Catch::Contains("t is not finite"));
  CHECK_THROWS_WITH(bad.add(0.0, q, z, z),
                    "drive checks: sample 2 (t = 0 s): t is not after the previous sample's (0 s)");
  CHECK_THROWS_WITH(bad.add(0.2, q, z, rpr::Vector3d(1e305, 0, 0)), Catch::Contains("overflow (tau[0] = "));
  // A position so far outside a tiny range that the margin overflows: named by the report.
  rpr::Parametersd tiny = rpr::example_parameters(1);
  tiny.limits[0] = rpr::JointLimit::position(0.0, 1e-300);
  std::vector<rpr::MotionSample> far(2);
  far[1].t = 1.0;
  far[0].q = far[1].q = rpr::Vector3d(1e8, 0.4, 0);
  CHECK_THROWS_WITH(rpr::check_drives(rpr::Model1d(tiny), far),
                    Catch::StartsWith("drive checks: drive 1 position: the value 1e+08 against the limit 5e-301") &&
                        Catch::EndsWith("overflows the margin"));
  rpr::DriveCheckOptions negative;
  negative.dwell = -1;
  CHECK_THROWS_AS(rpr::DriveCheckAccumulator<1>(model, negative), rpr::ParameterError);
  negative.dwell = nan;
  CHECK_THROWS_WITH(rpr::DriveCheckAccumulator<1>(model, negative), Catch::StartsWith("dwell: "));
}

TEST_CASE("sizing: the checks of single instants alone - the same figures and checks as the whole cycle's, nothing "
          "of the cycle",
          "[sizing]") {
  // The example arm's drives have thermal ratings, rated motor and gearbox torques and peak ratings.
  const rpr::Model1d model(rpr::example_parameters(1));
  const std::vector<rpr::MotionSample> samples =
      quintic_samples(rpr::Vector3d(-0.4, 0.3, 0.2), rpr::Vector3d(1.1, 0.7, -0.9), 1.2, 300);
  rpr::DriveCheckOptions whole;
  whole.dwell = 0.5;
  rpr::DriveCheckOptions instants = whole;
  instants.cycle_figures = false;
  const rpr::DriveCheckReport full = rpr::check_drives(model, samples, whole);
  rpr::DriveCheckAccumulator<1> acc(model, instants);
  for (const auto& s : samples) acc.add(s.t, s.q, s.qd, s.qdd);
  CHECK_FALSE(acc.next_pass());  // no winding temperature: one pass
  const rpr::DriveCheckReport pointwise = acc.report();
  const auto of_cycle = [](const std::string& name) {
    return name == "rms_torque" || name == "regenerated_energy" || name == "mean_cubic_gear_torque" ||
           name == "rms_current" || name == "copper_loss_energy" || name == "peak_winding_temperature" ||
           name == "start_winding_temperature";
  };
  const auto figures = [](const rpr::DriveFigures& f) {
    std::vector<std::pair<std::string, std::optional<double>>> out;
    rpr::for_each_figure(f, [&out](const char* name, const auto& value) {
      out.emplace_back(name, std::optional<double>(value));
    });
    return out;
  };
  std::size_t cycle_checks = 0;
  for (int j = 0; j < 3; ++j) {
    CAPTURE(j);
    const auto a = figures(full.drives[j].figures), b = figures(pointwise.drives[j].figures);
    REQUIRE(a.size() == b.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
      CAPTURE(a[i].first);
      if (of_cycle(a[i].first))
        CHECK((!b[i].second || *b[i].second == 0));
      else
        CHECK(a[i].second == b[i].second);
    }
    // Every check of an instant, the same; none of the cycle's.
    std::vector<rpr::DriveCheck> expected;
    for (const rpr::DriveCheck& c : full.drives[j].checks) {
      const bool cycle = c.kind == rpr::DriveCheckKind::rms_torque ||
                         c.kind == rpr::DriveCheckKind::winding_temperature ||
                         c.kind == rpr::DriveCheckKind::gearbox_rated_torque;
      if (cycle)
        ++cycle_checks;
      else
        expected.push_back(c);
    }
    REQUIRE(pointwise.drives[j].checks.size() == expected.size());
    for (std::size_t i = 0; i < expected.size(); ++i) {
      CHECK(pointwise.drives[j].checks[i].kind == expected[i].kind);
      CHECK(pointwise.drives[j].checks[i].value == expected[i].value);
      CHECK(pointwise.drives[j].checks[i].time == expected[i].time);
    }
  }
  CHECK(cycle_checks >= 3);  // the example drives state them: the comparison left some out
  CHECK(pointwise.duration == full.duration);
}

TEST_CASE("sizing: the static holding check - exact for the slide, the grid and refinement against a dense scan",
          "[sizing]") {
  // Scheme 1: the slide holds the weight above it; joint 3 the moment of link 3 and the payload.
  rpr::Parametersd p = rpr::example_parameters(1);
  const rpr::Model1d model(p);
  const std::array<rpr::HoldingLoad, 3> h = rpr::holding_loads(model);
  CHECK(h[1].joint_torque == Approx(slide_mass(p) * kG).epsilon(1e-12));
  CHECK(h[1].motor_torque == Approx(slide_mass(p) * kG / (p.drives[1].gear_ratio * p.drives[1].efficiency)));
  REQUIRE(h[1].check);
  CHECK(h[1].check->kind == rpr::DriveCheckKind::holding_torque);
  CHECK(h[1].check->limit == *p.drives[1].motor.rated_torque);
  CHECK(h[0].joint_torque == Approx(0.0).margin(1e-12));  // gravity along joint 1's axis
  // Joint 3 against a dense scan of q3 over its range (G3 does not depend on q1 or q2 here).
  auto G3 = [&](double q3) { return std::abs(rpr::gravity_torque(model, rpr::Vector3d(0, 0.4, q3))(2)); };
  double scan = 0;
  for (int k = 0; k <= 100000; ++k)
    scan = std::max(scan, G3(p.limits[2].lower + (p.limits[2].upper - p.limits[2].lower) * k / 100000.0));
  CHECK(h[2].joint_torque == Approx(scan).epsilon(1e-9));
  CHECK(h[2].joint_torque >= scan * (1 - 1e-12));
  CHECK(G3(h[2].position(2)) == Approx(h[2].joint_torque));
  // A narrow range whose maximum is at a bound.
  p.limits[2] = rpr::JointLimit::position(0.05, 0.15);
  const std::array<rpr::HoldingLoad, 3> narrow = rpr::holding_loads(rpr::Model1d(p));
  CHECK(narrow[2].joint_torque == Approx(std::max(G3(0.05), G3(0.15))).epsilon(1e-12));
  CHECK(narrow[2].joint_torque < h[2].joint_torque);
  // Scheme 3 on a tilted base: joint 1's gravity torque grows with the radius q2; without a slide range it is
  // unbounded, with one it is found.
  rpr::Parametersd tilted = rpr::example_parameters(3);
  tilted.gravity = rpr::Vector3d(1.0, 0.0, -9.76);
  tilted.limits[1] = rpr::JointLimit();
  const std::array<rpr::HoldingLoad, 3> unbounded = rpr::holding_loads(rpr::Model3d(tilted));
  CHECK_FALSE(unbounded[0].bounded);
  CHECK_FALSE(unbounded[0].check.has_value());
  CHECK(unbounded[2].bounded);
  tilted.limits[1] = rpr::JointLimit::position(0.1, 0.6);
  const rpr::Model3d ranged(tilted);
  const std::array<rpr::HoldingLoad, 3> found = rpr::holding_loads(ranged);
  REQUIRE(found[0].bounded);
  // The brute-force scan over the same box: q1 and q3 inside the example arm's ranges, q2 inside the new one.
  const rpr::JointLimit& l1 = tilted.limits[0];
  const rpr::JointLimit& l3 = tilted.limits[2];
  double brute = 0;
  for (int a = 0; a <= 360; ++a)
    for (int b = 0; b <= 10; ++b)
      for (int c = 0; c <= 260; ++c) {
        const rpr::Vector3d q(l1.lower + (l1.upper - l1.lower) * a / 360.0, 0.1 + 0.05 * b,
                              l3.lower + (l3.upper - l3.lower) * c / 260.0);
        brute = std::max(brute, std::abs(rpr::gravity_torque(ranged, q)(0)));
      }
  CHECK(found[0].joint_torque >= brute * (1 - 1e-12));
  CHECK(found[0].joint_torque == Approx(brute).epsilon(1e-3));
  CHECK_THROWS_AS(rpr::holding_loads(model, rpr::HoldingCheckOptions{1, 1e-9}), rpr::ParameterError);
}
