// The time-optimal motion along a path (rpr/planning/time_optimal.hpp): against the closed-form bang-coast-bang
// motion, an independent integration of the phase plane's extremal curves, independent checks of every sample, and
// bad input.
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "rpr/planning/time_optimal.hpp"
#include "planning_fixtures.hpp"
#include "rpr/rpr.hpp"

namespace {

using rpr_test::unconstrained_parameters;

// The middle of the example arm's joint ranges, where every scheme's arm is away from its end stops.
rpr::Vector3d middle_pose() { return rpr::Vector3d(0.2, 0.4, 0.3); }

std::vector<rpr::Vector3d> example_waypoints() {
  return {rpr::Vector3d(-0.6, 0.2, -0.9), rpr::Vector3d(0.1, 0.45, -0.2), rpr::Vector3d(0.8, 0.35, 0.7),
          rpr::Vector3d(1.2, 0.6, 1.1)};
}

// The largest use of any pointwise limit at one sample, computed here from the definitions of docs/tool.md: the
// joint limits, |M_D| (rotor and friction on the motor side, the gear's losses by the sign of the power through it),
// |tau_gear|, |n qd| and the voltage |R M_D / k_t + k_t n qd|.
template <int N>
double largest_use(const rpr::Model<double, N>& model, const rpr::Vector3d& q, const rpr::Vector3d& qd,
                   const rpr::Vector3d& qdd, std::string* which = nullptr) {
  const auto& p = model.parameters();
  const rpr::Vector3d tau = rpr::inverse_dynamics(model, q, qd, qdd);
  double use = 0;
  const auto note = [&](double value, int j, const char* name) {
    if (value > use && which) *which = "joint " + std::to_string(j + 1) + " " + name;
    use = std::max(use, value);
  };
  for (int j = 0; j < 3; ++j) {
    const auto& d = p.drives[j];
    const auto& l = p.limits[j];
    const double n = d.gear_ratio;
    const double rotor = d.rotor_inertia * n * n * qdd(j);
    const double friction = d.viscous * n * n * qd(j) + d.coulomb * std::abs(n) * ((qd(j) > 0) - (qd(j) < 0));
    const double gear = tau(j) - rotor - friction;
    const double gear_in = gear * qd(j) >= 0 ? gear / (n * d.efficiency) : d.efficiency * gear / n;
    const double motor = (rotor + friction) / n + gear_in;
    note(std::abs(qd(j)) / l.velocity, j, "velocity");
    note(std::abs(qdd(j)) / l.acceleration, j, "acceleration");
    if (d.motor.peak_torque) note(std::abs(motor) / *d.motor.peak_torque, j, "peak_torque");
    if (d.motor.max_speed) note(std::abs(n * qd(j)) / *d.motor.max_speed, j, "max_speed");
    if (d.gearbox.max_input_speed) note(std::abs(n * qd(j)) / *d.gearbox.max_input_speed, j, "gearbox_input_speed");
    if (d.gearbox.peak_torque) note(std::abs(gear) / *d.gearbox.peak_torque, j, "gearbox_peak_torque");
    if (d.motor.supply_voltage && d.motor.resistance && d.motor.torque_constant) {
      const double kt = *d.motor.torque_constant, R = *d.motor.resistance;
      note(std::abs(R * motor / kt + kt * n * qd(j)) / *d.motor.supply_voltage, j, "voltage");
    }
  }
  return use;
}

// The time of the fastest rest-to-rest motion of joint 3 alone from a to b under |M_D3| <= peak (motor torque
// tau_3 / n, no friction, efficiency 1), by integrating the phase plane's extremal curves in the squared speed
// y = qd3^2: the largest acceleration forward from a, the largest deceleration backward from b, RK4 in q3, switching
// where they cross; the time from dt = 2 h / (sqrt(y_k) + sqrt(y_{k+1})).
template <int N>
double torque_limited_swing_time(const rpr::Model<double, N>& model, const rpr::Vector3d& q0, double b, double peak) {
  const double a = q0(2);
  const double n = model.parameters().drives[2].gear_ratio;
  const auto extreme_acceleration = [&](double q3, double y, double sign) {
    rpr::Vector3d q = q0, qd = rpr::Vector3d::Zero();
    q(2) = q3;
    qd(2) = std::sqrt(std::max(y, 0.0)) * (b > a ? 1 : -1);
    const rpr::Vector3d e3(0, 0, 1);
    const double bias = rpr::inverse_dynamics(model, q, qd, rpr::Vector3d::Zero())(2);
    const double inertia = rpr::inverse_dynamics(model, q, qd, e3)(2) - bias;
    // |(inertia qdd + bias) / n| <= peak: the largest (sign > 0) or smallest qdd.
    const double limit = peak * std::abs(n);
    return sign > 0 ? (limit - bias) / inertia : (-limit - bias) / inertia;
  };
  const int steps = 20000;
  const double h = (b - a) / steps;
  const double dir = b > a ? 1 : -1;
  // d(y)/d(q3) = 2 qdd3 (dir: q3 runs towards b), forward from a, backward from b.
  std::vector<double> yf(steps + 1, 0.0), yb(steps + 1, 0.0);
  const auto rk4 = [&](std::vector<double>& y, int from, int step, double sign) {
    for (int k = from; k + step >= 0 && k + step <= steps; k += step) {
      const double q = a + h * k, hh = h * step;
      const auto f = [&](double qq, double yy) { return 2 * dir * extreme_acceleration(qq, yy, sign) * dir; };
      const double k1 = f(q, y[k]);
      const double k2 = f(q + hh / 2, y[k] + hh / 2 * k1 * dir);
      const double k3 = f(q + hh / 2, y[k] + hh / 2 * k2 * dir);
      const double k4 = f(q + hh, y[k] + hh * k3 * dir);
      y[k + step] = std::max(0.0, y[k] + hh * dir * (k1 + 2 * k2 + 2 * k3 + k4) / 6);
    }
  };
  rk4(yf, 0, 1, dir);    // accelerating towards b
  rk4(yb, steps, -1, -dir);  // decelerating into b, integrated backwards
  double t = 0;
  for (int k = 0; k < steps; ++k) {
    const double y0 = std::min(yf[k], yb[k]), y1 = std::min(yf[k + 1], yb[k + 1]);
    t += 2 * std::abs(h) / (std::sqrt(y0) + std::sqrt(y1));
  }
  return t;
}

}  // namespace

TEST_CASE("time-optimal: one joint with velocity and acceleration limits gives bang-coast-bang",
          "[planning][time_optimal]") {
  for (int scheme = 1; scheme <= rpr::kSchemeCount; ++scheme) {
    for (double distance : {1.5, 0.2}) {  // with and without a coasting phase
      CAPTURE(scheme, distance);
      rpr::Parametersd p = unconstrained_parameters(scheme);
      const double v = 1.2, a = 3.0;
      p.limits[0] = rpr::JointLimit().with_velocity(v).with_acceleration(a);
      const rpr::Vector3d start = middle_pose();
      rpr::Vector3d end = start;
      end(0) += distance;
      const rpr::CubicSplinePath path({start, end});
      rpr::with_model(scheme, p, [&](const auto& model) {
        const rpr::TimeOptimalResult r = rpr::time_optimal_parameterization(model, path);
        const double expected =
            distance >= v * v / a ? distance / v + v / a : 2 * std::sqrt(distance / a);
        CHECK(r.duration == Approx(expected).epsilon(2e-3));
        CHECK(r.duration >= expected * (1 - 1e-9));  // never faster than the limits allow
        CHECK(r.active.front() == rpr::ActiveConstraint{0, rpr::DriveCheckKind::acceleration});
        if (distance >= v * v / a) {
          CHECK(r.active[r.active.size() / 2] == rpr::ActiveConstraint{0, rpr::DriveCheckKind::velocity});
          CHECK(std::sqrt(r.max_x[r.max_x.size() / 2]) * distance == Approx(v).epsilon(1e-12));
        }
        const rpr::SampledMotion m = rpr::sample_time_optimal(r, path, 1e-3);
        CHECK(m.t.back() == Approx(r.duration));
        CHECK((m.q.back() - end).norm() < 1e-12);
        CHECK(m.qd.back().norm() < 1e-12);
        for (std::size_t k = 0; k < m.t.size(); ++k) {
          CHECK(std::abs(m.qd[k](0)) <= v * (1 + 1e-12));
          CHECK(std::abs(m.qdd[k](0)) <= a * (1 + 1e-12));
        }
      });
    }
  }
}

TEST_CASE("time-optimal: a torque-limited swing of joint 3 matches the integrated phase-plane curves",
          "[planning][time_optimal]") {
  for (int scheme = 1; scheme <= rpr::kSchemeCount; ++scheme) {
    CAPTURE(scheme);
    rpr::Parametersd p = unconstrained_parameters(scheme);
    for (auto& d : p.drives) d = d.with_viscous(0.0).with_coulomb(0.0).with_efficiency(1.0);
    const rpr::Vector3d start = middle_pose();
    rpr::Vector3d end = start;
    end(2) = start(2) + 2.0;
    // A peak torque twice the largest gravity torque of joint 3 along the swing (or a fixed one where gravity has
    // no moment about joint 3's axis).
    double gravity = 0;
    rpr::with_model(scheme, p, [&](const auto& model) {
      for (int k = 0; k <= 100; ++k) {
        rpr::Vector3d q = start;
        q(2) += 2.0 * k / 100;
        gravity = std::max(gravity, std::abs(rpr::inverse_dynamics(model, q, rpr::Vector3d::Zero(),
                                                                    rpr::Vector3d::Zero())(2)));
      }
    });
    const double n = std::abs(p.drives[2].gear_ratio);
    const double peak = std::max(2 * gravity, 5.0) / n;
    p.drives[2] = p.drives[2].with_motor(rpr::MotorRating().with_peak_torque(peak));
    const rpr::CubicSplinePath path({start, end});
    rpr::with_model(scheme, p, [&](const auto& model) {
      const rpr::TimeOptimalResult r = rpr::time_optimal_parameterization(model, path);
      const double reference = torque_limited_swing_time(model, start, end(2), peak);
      CHECK(r.duration == Approx(reference).epsilon(5e-3));
      CHECK(r.duration >= reference * (1 - 1e-3));
      for (const auto& a : r.active) CHECK(a.name() == "joint 3 peak_torque");
    });
  }
}

TEST_CASE("time-optimal: every sample of a path of every scheme meets every limit of the example drives",
          "[planning][time_optimal]") {
  for (int scheme = 1; scheme <= rpr::kSchemeCount; ++scheme)
  for (const int drives : {0, 1, 2}) {  // the example drives; weak motors; weak motors on a low supply voltage
    CAPTURE(scheme, drives);
    rpr::Parametersd p = rpr::example_parameters(scheme);
    for (auto& d : p.drives) {
      d = d.with_efficiency(0.8).with_viscous(d.viscous + 2e-4).with_coulomb(d.coulomb + 0.02);
      if (drives > 0) {
        rpr::MotorRating m = d.motor;
        m.rated_torque.reset();
        if (m.peak_torque) m.peak_torque = *m.peak_torque * (drives == 1 ? 0.15 : 0.2);
        if (m.supply_voltage && drives == 2) m.supply_voltage = *m.supply_voltage * 0.2;
        d = d.with_motor(m).with_gearbox(rpr::GearboxRating());
      }
    }
    const rpr::CubicSplinePath path(example_waypoints());
    rpr::with_model(scheme, p, [&](const auto& model) {
      rpr::TimeOptimalOptions options;
      options.gridpoints = 400;
      options.cycle_checks = false;  // the pointwise optimum (the cycle's checks: the next test)
      const rpr::TimeOptimalResult r = rpr::time_optimal_parameterization(model, path, options);
      REQUIRE(r.duration > 0);
      // The weak drives' peak torque, and their voltage, shape the motion, not only the joint limits.
      const auto active_somewhere = [&](rpr::DriveCheckKind kind) {
        return std::any_of(r.active.begin(), r.active.end(),
                           [&](const rpr::ActiveConstraint& a) { return a.any() && a.kind == kind; });
      };
      if (drives == 1) CHECK(active_somewhere(rpr::DriveCheckKind::peak_torque));
      if (drives == 2) CHECK(active_somewhere(rpr::DriveCheckKind::voltage));
      const rpr::SampledMotion m = rpr::sample_time_optimal(r, path, options.dt);
      std::size_t near_a_limit = 0;
      double worst = 0;
      std::string worst_name;
      for (std::size_t k = 0; k < m.t.size(); ++k) {
        std::string which;
        const double use = largest_use(model, m.q[k], m.qd[k], m.qdd[k], &which);
        if (use > worst) worst_name = which + " at t = " + std::to_string(m.t[k]);
        worst = std::max(worst, use);
        if (use > 0.95) ++near_a_limit;
      }
      CAPTURE(worst_name);
      CHECK(worst <= 1.0);
      // Time-optimal: at almost every instant some limit is (nearly) reached.
      CHECK(static_cast<double>(near_a_limit) > 0.9 * static_cast<double>(m.t.size()));
      // The library's own drive checks agree.
      rpr::DriveCheckAccumulator<std::decay_t<decltype(model)>::scheme> acc(model);
      do {
        for (std::size_t k = 0; k < m.t.size(); ++k) acc.add(m.t[k], m.q[k], m.qd[k], m.qdd[k]);
      } while (acc.next_pass());
      const rpr::DriveCheckReport report = acc.report();
      for (const auto& drive : report.drives)
        for (const auto& c : drive.checks)
          if (c.kind != rpr::DriveCheckKind::rms_torque && c.kind != rpr::DriveCheckKind::winding_temperature &&
              c.kind != rpr::DriveCheckKind::gearbox_rated_torque)
            CHECK(c.ok);
      // The grid's time law agrees with the samples' end and the phase plane stays below the max-velocity curve.
      for (std::size_t i = 0; i < r.s.size(); ++i) CHECK(r.x[i] <= r.max_x[i] * (1 + 1e-9) + 1e-12);
      CHECK(r.x.front() == 0);
      CHECK(r.x.back() == 0);
      const auto parts = rpr::active_intervals(r);
      REQUIRE(!parts.empty());
      CHECK(parts.front().s_begin == 0);
      CHECK(parts.back().s_end == 1);
    });
  }
}

TEST_CASE("time-optimal: each step's set from the last step's end is the envelope's and every pair's",
          "[planning][time_optimal]") {
  // The backward pass on the rows of a path of every scheme (weak motors: torque-limited stretches between
  // speed-capped ones), each step's set found three ways: from the hint (one pass over the rows), by the envelope's
  // Newton steps without it, and from every pair of a lower and an upper bound on u.
  for (int scheme = 1; scheme <= rpr::kSchemeCount; ++scheme) {
    CAPTURE(scheme);
    rpr::Parametersd p = rpr::example_parameters(scheme);
    for (auto& d : p.drives) {
      rpr::MotorRating m = d.motor;
      m.rated_torque.reset();
      if (m.peak_torque) m.peak_torque = *m.peak_torque * 0.15;
      d = d.with_efficiency(0.8).with_coulomb(d.coulomb + 0.02).with_motor(m).with_gearbox(rpr::GearboxRating());
    }
    const rpr::CubicSplinePath path(example_waypoints());
    rpr::with_model(scheme, p, [&](const auto& model) {
      using namespace rpr::detail;
      const int K = 300;
      std::vector<double> s(K);
      for (int i = 0; i < K; ++i) s[i] = static_cast<double>(i) / (K - 1);
      const std::vector<PathStage> stages = path_stages(model, path, s);
      std::array<std::array<double, 12>, 3> factor;
      for (auto& f : factor) f.fill(1.0);
      PhaseRows rows(K);
      for (int i = 0; i < K; ++i) build_phase_rows(rows, i, model, stages[i], 1.0, i == 0 || i == K - 1, factor);
      XInterval next = feasible_x_interval(point_rows(rows, K - 1), 0, 0, rpr::ActiveConstraint{});
      EnvelopeHint hint, curve_hint;
      int at_crossing = 0, at_cap = 0;
      for (int i = K - 2; i >= 0; --i) {
        CAPTURE(i);
        StepRows step = step_rows(rows, i, 2 * (s[i + 1] - s[i]));
        step.add_extra(step.two_delta, 1, next.hi, next.hi_label);
        step.add_extra(-step.two_delta, -1, -next.lo, rpr::ActiveConstraint{});
        const double cap = rows.x_cap[i];
        XInterval from_hint{0, cap, rows.x_cap_label[i]};
        if (hinted_upper_end(step, hint, from_hint)) ++(from_hint.hi < cap ? at_crossing : at_cap);
        const XInterval hinted = feasible_x_interval(step, 0, cap, rows.x_cap_label[i], &hint);
        const XInterval newton = feasible_x_interval(step, 0, cap, rows.x_cap_label[i]);
        PhaseRow all[2 * PhaseRows::kMax + 2];
        const XInterval pairs = feasible_x_interval_by_pairs(all, step.copy_to(all), 0, cap, rows.x_cap_label[i]);
        REQUIRE_FALSE(hinted.empty());
        CHECK(hinted.hi == Approx(newton.hi).epsilon(1e-12));
        CHECK(hinted.hi == Approx(pairs.hi).epsilon(1e-9));
        CHECK(hinted.lo == Approx(newton.lo).margin(1e-12));
        CHECK(hinted.lo == Approx(pairs.lo).margin(1e-9));
        CHECK(hinted.hi_label == newton.hi_label);
        // The maximum-velocity curve at s_i: grid point i's rows alone, its upper end only.
        const StepRows own = point_rows(rows, i);
        CHECK(feasible_x_interval(own, 0, cap, rows.x_cap_label[i], &curve_hint, true).hi ==
              Approx(feasible_x_interval(own, 0, cap, rows.x_cap_label[i]).hi).epsilon(1e-12));
        next = hinted;
      }
      // Both of the hint's ends were taken, and most steps took one.
      CHECK(at_crossing > 0);
      CHECK(at_cap > 0);
      CHECK(at_crossing + at_cap > K / 2);
    });
  }
}

TEST_CASE("time-optimal: the samples' small excess between the grid points is taken back by a uniform slowing, a "
          "larger one by tightened limits",
          "[planning][time_optimal]") {
  // The problem the toppra comparison states: plain joint-torque bounds (efficiency 1), velocity and acceleration.
  const double tau_max[3] = {60.0, 250.0, 15.0}, velocity[3] = {2.0, 0.8, 3.0}, acceleration[3] = {8.0, 4.0, 12.0};
  const rpr::CubicSplinePath path({rpr::Vector3d(-0.6, 0.25, -0.8), rpr::Vector3d(0.2, 0.5, 0.3),
                                   rpr::Vector3d(0.9, 0.35, 1.1), rpr::Vector3d(1.3, 0.6, 0.2)});
  for (int scheme = 1; scheme <= rpr::kSchemeCount; ++scheme) {
    CAPTURE(scheme);
    rpr::Parametersd p = unconstrained_parameters(scheme);
    for (int j = 0; j < 3; ++j) {
      rpr::MotorRating motor;
      motor.peak_torque = tau_max[j] / std::abs(p.drives[j].gear_ratio);
      p.drives[j] = p.drives[j].with_efficiency(1.0).with_viscous(0.0).with_coulomb(0.01).with_motor(motor);
      p.limits[j] = rpr::JointLimit().with_velocity(velocity[j]).with_acceleration(acceleration[j]);
    }
    rpr::with_model(scheme, p, [&](const auto& model) {
      // The largest use of a pointwise limit over the samples of a motion at options.dt.
      const auto worst_use = [&](const rpr::TimeOptimalResult& r, double dt) {
        const rpr::SampledMotion m = rpr::sample_time_optimal(r, path, dt);
        double worst = 0;
        for (std::size_t k = 0; k < m.t.size(); ++k)
          worst = std::max(worst, largest_use(model, m.q[k], m.qd[k], m.qdd[k]));
        return worst;
      };
      rpr::TimeOptimalOptions options;
      options.cycle_checks = false;
      const rpr::TimeOptimalResult r = rpr::time_optimal_parameterization(model, path, options);
      CHECK(r.margin_rounds == 0);
      CHECK(r.margin_scale > 1);
      CHECK(r.margin_scale < 1 + 2e-3);
      for (const auto& drive : r.limit_factor)
        for (double f : drive) CHECK(f == 1);
      CHECK(worst_use(r, options.dt) <= 1.0);
      // The maximum-velocity curve: at every grid point the end of what its own rows allow (the limits untightened,
      // no square-root terms: the rows the solve had).
      {
        using namespace rpr::detail;
        const int K = static_cast<int>(r.s.size());
        const std::vector<PathStage> at_grid = path_stages(model, path, r.s);
        PhaseRows rows(K);
        for (int i = 0; i < K; ++i)
          build_phase_rows(rows, i, model, at_grid[i], 1.0, i == 0 || i == K - 1, r.limit_factor);
        int below_cap = 0;
        for (int i = 0; i < K; ++i) {
          const double own = feasible_x_interval(point_rows(rows, i), 0, rows.x_cap[i], rows.x_cap_label[i]).hi;
          CHECK(r.max_x[i] == Approx(own).epsilon(1e-12));
          below_cap += own < rows.x_cap[i];
        }
        CHECK(below_cap > 0);  // the torque limits, not only the speed caps, shape the curve
      }
      // The same motion without the slowing breaks a limit between the grid points: the slowing is needed.
      rpr::TimeOptimalResult fast = r;
      const double k = r.margin_scale;
      for (double& x : fast.x) x *= k * k;
      for (double& u : fast.u) u *= k * k;
      for (double& t : fast.t) t /= k;
      fast.duration /= k;
      CHECK(worst_use(fast, options.dt) > 1.0);
      // The excess the grid alone estimates for that motion (second differences along it), against what dense
      // samples of it break.
      const std::vector<rpr::detail::PathStage> stages = rpr::detail::path_stages(model, path, fast.s);
      const double estimate =
          rpr::detail::estimated_excess_between_grid_points(model, stages, fast, fast.limit_factor);
      const double sampled = worst_use(fast, 1e-5) - 1;
      CHECK(sampled > 0);
      CHECK(estimate == Approx(sampled).epsilon(0.1));
      // A coarse grid leaves more than the slowing takes back: the failing limits are tightened instead.
      options.gridpoints = 30;
      const rpr::TimeOptimalResult coarse = rpr::time_optimal_parameterization(model, path, options);
      CHECK(coarse.margin_rounds >= 1);
      bool tightened = false;
      for (const auto& drive : coarse.limit_factor)
        for (double f : drive) tightened = tightened || f < 1;
      CHECK(tightened);
      CHECK(worst_use(coarse, options.dt) <= 1.0);
    });
  }
}

TEST_CASE("time-optimal: the cycle's checks by the least uniform slowing of the pointwise optimum",
          "[planning][time_optimal]") {
  // Slowed by k in time: t k, qd / k, qdd / k^2 (computed here from the pointwise optimum's samples).
  const auto slowed_checks = [](const auto& model, const rpr::SampledMotion& m, double k) {
    std::vector<rpr::MotionSample> samples(m.t.size());
    for (std::size_t i = 0; i < m.t.size(); ++i)
      samples[i] = rpr::MotionSample{m.t[i] * k, m.q[i], m.qd[i] / k, m.qdd[i] / (k * k)};
    return rpr::check_drives(model, samples);
  };
  bool some_slowed = false;
  for (int scheme = 1; scheme <= rpr::kSchemeCount; ++scheme) {
    CAPTURE(scheme);
    const rpr::CubicSplinePath path(example_waypoints());
    rpr::with_model(scheme, rpr::example_parameters(scheme), [&](const auto& model) {
      rpr::TimeOptimalOptions options;
      options.gridpoints = 400;
      options.dt = 5e-4;  // fine enough that the time-scaled samples of the test see the same cycle
      options.cycle_checks = false;
      const rpr::TimeOptimalResult pointwise = rpr::time_optimal_parameterization(model, path, options);
      options.cycle_checks = true;
      const rpr::TimeOptimalResult r = rpr::time_optimal_parameterization(model, path, options);
      const rpr::SampledMotion m = rpr::sample_time_optimal(pointwise, path, options.dt);
      CHECK(r.duration == Approx(pointwise.duration * r.time_scale).epsilon(1e-12));
      if (r.time_scale == 1) {
        CHECK(slowed_checks(model, m, 1.0).fits());
        CHECK_FALSE(r.cycle_limit.any());
        return;
      }
      some_slowed = true;
      CHECK_FALSE(slowed_checks(model, m, 1.0).fits());
      CHECK(r.cycle_limit.any());
      CHECK(slowed_checks(model, m, r.time_scale * 1.0005).fits());
      CHECK_FALSE(slowed_checks(model, m, r.time_scale / 1.003).fits());  // the least slowing, to 0.1 %
    });
  }
  CHECK(some_slowed);  // the example drives' gear of scheme 3 needs it on this path
}

TEST_CASE("time-optimal: given start and end path speeds", "[planning][time_optimal]") {
  rpr::Parametersd p = unconstrained_parameters(1);
  p.limits[0] = rpr::JointLimit().with_velocity(1.0).with_acceleration(2.0);
  const rpr::Vector3d start = middle_pose();
  rpr::Vector3d end = start;
  end(0) += 2.0;
  const rpr::CubicSplinePath path({start, end});
  rpr::with_model(1, p, [&](const auto& model) {
    rpr::TimeOptimalOptions options;
    options.start_speed = 0.5;  // qd1 = 1: already at the velocity limit
    options.end_speed = 0.25;
    const rpr::TimeOptimalResult r = rpr::time_optimal_parameterization(model, path, options);
    // 0.5 at full speed ... braking from 1 to 0.5 over 0.1875: t = 0.25 s and 1.8125 at 1 m/s.
    CHECK(r.duration == Approx(1.8125 + 0.25).epsilon(2e-3));
    CHECK(std::sqrt(r.x.front()) == Approx(0.5));
    CHECK(std::sqrt(r.x.back()) == Approx(0.25));
    options.start_speed = 0.6;  // beyond the velocity limit
    CHECK_THROWS_WITH(rpr::time_optimal_parameterization(model, path, options),
                      Catch::Matchers::Contains("start speed"));
  });
}

TEST_CASE("time-optimal: bad input names the joint, s and the constraint", "[planning][time_optimal]") {
  using Catch::Matchers::Contains;
  const int scheme = 1;
  rpr::Parametersd p = rpr::example_parameters(scheme);
  rpr::with_model(scheme, p, [&](const auto& model) {
    // Out of joint 2's range [0.05, 0.8].
    const rpr::CubicSplinePath outside({rpr::Vector3d(0, 0.3, 0), rpr::Vector3d(0.5, 0.95, 0.2)});
    CHECK_THROWS_WITH(rpr::time_optimal_parameterization(model, outside),
                      Contains("joint 2 leaves its position range") && Contains("s = "));
    rpr::TimeOptimalOptions options;
    options.gridpoints = 1;
    const rpr::CubicSplinePath path(example_waypoints());
    CHECK_THROWS_WITH(rpr::time_optimal_parameterization(model, path, options), Contains("gridpoints"));
    options = {};
    options.start_speed = std::nan("");
    CHECK_THROWS_WITH(rpr::time_optimal_parameterization(model, path, options), Contains("start_speed"));
    options = {};
    options.dt = 0;
    CHECK_THROWS_WITH(rpr::time_optimal_parameterization(model, path, options), Contains("dt"));
    options = {};
    options.gridpoints = 50;
    const rpr::TimeOptimalResult r = rpr::time_optimal_parameterization(model, path, options);
    CHECK_THROWS_WITH(rpr::sample_time_optimal(r, path, 1e-12), Contains("more than 10^8 samples"));
  });
  // A drive too weak to hold the arm against gravity somewhere on the path.
  for (int j = 0; j < 3; ++j) {
    rpr::Parametersd weak = rpr::example_parameters(scheme);
    const rpr::Vector3d q = example_waypoints()[1];
    double g = 0;
    rpr::with_model(scheme, weak, [&](const auto& model) {
      g = std::abs(rpr::inverse_dynamics(model, q, rpr::Vector3d::Zero(), rpr::Vector3d::Zero())(j));
    });
    if (g < 1e-6) continue;  // no gravity load on this joint in this scheme
    const auto& d = weak.drives[j];
    const double hold = g / (std::abs(d.gear_ratio) * d.efficiency);
    weak.drives[j] = d.with_motor(rpr::MotorRating().with_peak_torque(0.5 * hold));
    rpr::with_model(scheme, weak, [&](const auto& model) {
      CHECK_THROWS_WITH(rpr::time_optimal_parameterization(model, rpr::CubicSplinePath(example_waypoints())),
                        Contains("joint " + std::to_string(j + 1)) && Contains("s = ") &&
                            Contains("gravity alone") && Contains("peak_torque"));
    });
  }
  // A joint that does not move on part of the path (q' = 0 there) is no division by zero.
  rpr::with_model(scheme, p, [&](const auto& model) {
    const rpr::Vector3d a(0.0, 0.3, 0.0), b(0.5, 0.3, 0.0), c(0.5, 0.5, 0.4);
    const rpr::CubicSplinePath path({a, b, c}, rpr::SplineEnds::clamped, rpr::Vector3d::Zero(),
                                    rpr::Vector3d::Zero());
    const rpr::TimeOptimalResult r = rpr::time_optimal_parameterization(model, path);
    CHECK(std::isfinite(r.duration));
    CHECK(r.duration > 0);
  });
}

TEST_CASE("time-optimal: the samples handed one at a time are those sample_time_optimal holds",
          "[planning][time_optimal]") {
  const rpr::CubicSplinePath path(example_waypoints());
  rpr::with_model(2, rpr::example_parameters(2), [&](const auto& model) {
    rpr::TimeOptimalOptions options;
    options.gridpoints = 200;
    options.cycle_checks = false;
    const rpr::TimeOptimalResult r = rpr::time_optimal_parameterization(model, path, options);
    const rpr::SampledMotion held = rpr::sample_time_optimal(r, path, 2e-3);
    std::size_t k = 0;
    bool same = true;
    rpr::for_each_time_optimal_sample(r, path, 2e-3,
                                      [&](double t, const rpr::Vector3d& q, const rpr::Vector3d& qd,
                                          const rpr::Vector3d& qdd) {
                                        same = same && k < held.t.size() && t == held.t[k] && q == held.q[k] &&
                                               qd == held.qd[k] && qdd == held.qdd[k];
                                        ++k;
                                      });
    CHECK(same);
    CHECK(k == held.t.size());
    CHECK(held.t.back() == r.duration);
    const auto ignore = [](double, const rpr::Vector3d&, const rpr::Vector3d&, const rpr::Vector3d&) {};
    CHECK_THROWS_WITH(rpr::for_each_time_optimal_sample(r, path, 0.0, ignore),
                      Catch::Matchers::Contains("dt must be finite"));
    // A result without its grid (default-constructed, or cut short) is refused, not read past its end.
    CHECK_THROWS_WITH(rpr::sample_time_optimal(rpr::TimeOptimalResult{}, path, 1e-3),
                      "time-optimal motion: the result to sample has 0 grid points (at least 2, with x and t for each)");
    rpr::TimeOptimalResult cut = r;
    cut.t.pop_back();
    CHECK_THROWS_WITH(rpr::for_each_time_optimal_sample(cut, path, 1e-3, ignore),
                      Catch::Matchers::Contains("the result to sample has 200 grid points"));
  });
}
