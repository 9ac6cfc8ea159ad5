/// \file margins.hpp
/// \brief The time-optimal motion made feasible between the grid points and for the cycle: every sample checked with
/// the drive checks, the grid's estimate of the excess between its points, the uniform slowings and the tightened
/// limits (rpr/planning/time_optimal.hpp, "what is exact and what is conservative").
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "rpr/core/errors.hpp"
#include "rpr/core/format.hpp"
#include "rpr/planning/time_optimal/phase_rows.hpp"
#include "rpr/planning/time_optimal/sampling.hpp"
#include "rpr/planning/time_optimal/types.hpp"
#include "rpr/sizing/drive_checks.hpp"

namespace rpr {
namespace detail {

/// The checks made at every sample: those of a single instant.
inline bool is_pointwise_check(DriveCheckKind kind) {
  switch (kind) {
    case DriveCheckKind::peak_torque:
    case DriveCheckKind::max_speed:
    case DriveCheckKind::voltage:
    case DriveCheckKind::gearbox_peak_torque:
    case DriveCheckKind::gearbox_input_speed:
    case DriveCheckKind::position:
    case DriveCheckKind::velocity:
    case DriveCheckKind::acceleration:
      return true;
    default:
      return false;
  }
}

/// The drive checks of the motion sampled at options.dt (with options.dwell).
template <int N, typename Path>
DriveCheckReport check_samples(const Model<double, N>& model, const TimeOptimalResult& result, const Path& path,
                               const TimeOptimalOptions& options);

/// What the pointwise checks of a report break: whether any fails, whether a position range is left, and the
/// largest excess value / limit - 1.
struct PointwiseFailures {
  bool any = false, position = false;
  double excess = 0;
};

inline PointwiseFailures pointwise_failures(const DriveCheckReport& report) {
  PointwiseFailures f;
  for (const auto& drive : report.drives)
    for (const DriveCheck& c : drive.checks) {
      if (c.ok || !is_pointwise_check(c.kind)) continue;
      f.any = true;
      if (c.kind == DriveCheckKind::position) f.position = true;
      f.excess = std::max(f.excess, c.value / c.limit - 1);
    }
  return f;
}

/// The largest excess that slowing uniformly is asked to remove; a larger one tightens the limits that fail instead.
constexpr double kSlowingExcess = 1e-4;

/// The motion slowed uniformly in time by \p k, in place: x / k^2, u / k^2, t k (the caller records why: time_scale
/// or margin_scale).
inline void slow_down(TimeOptimalResult& r, double k) {
  for (double& x : r.x) x /= k * k;
  for (double& u : r.u) u /= k * k;
  for (double& t : r.t) t *= k;
  r.duration *= k;
}

/// A copy of \p r slowed by \p k (slow_down()).
inline TimeOptimalResult slowed(const TimeOptimalResult& r, double k) {
  TimeOptimalResult out = r;
  slow_down(out, k);
  return out;
}

/// An estimate of the largest excess, value / limit - 1, that the pointwise limits suffer between the grid points,
/// made from the grid alone (no sample). On the segment [s_i, s_{i+1}] the path acceleration u is constant and x
/// linear in s (x' = 2 u), so a quantity f(s) = A(s) u + B(s) x(s) + C(s) has f'' = A'' u + B'' x + 4 B' u + C'';
/// its middle lies (Delta^2 / 8) f'' below the chord of its ends, with A'', B'', C'' from the second differences of
/// the dynamics along the grid (at s_i and s_{i+1}, averaged). The quantities: the joint acceleration, the torque
/// through the gear, the motor torque (the rotor's share is n^2 I_rho times the acceleration; the gear's branch is
/// the one at the chord's middle; friction taken without curvature, Coulomb's sign may change inside the segment)
/// and the squared speed. The sample check decides; this only lets the first check see a motion slowed by about
/// enough.
template <int N>
double estimated_excess_between_grid_points(const Model<double, N>& model, const std::vector<PathStage>& stages,
                                            const TimeOptimalResult& r,
                                            const std::array<std::array<double, 12>, 3>& factor) {
  // Per joint, the inverse limits (0 where not rated) and the gear's factors where the motor drives and is driven.
  struct Inverse {
    double acceleration = 0, gear = 0, motor = 0, speed = 0, drive = 1, back = 1, rotor = 0;
  };
  std::array<Inverse, 3> inv;
  const auto inverse = [](double limit) { return limit > 0 && std::isfinite(limit) ? 1 / limit : 0.0; };
  for (int j = 0; j < 3; ++j) {
    const auto f = [&](DriveCheckKind k) { return factor[static_cast<std::size_t>(j)][static_cast<std::size_t>(k)]; };
    const JointLimit& lim = model.parameters().limits[static_cast<std::size_t>(j)];
    const auto& d = model.parameters().drives[static_cast<std::size_t>(j)];
    const double n = std::abs(d.gear_ratio);
    Inverse& v = inv[static_cast<std::size_t>(j)];
    v.acceleration = inverse(lim.acceleration * f(DriveCheckKind::acceleration));
    if (d.gearbox.peak_torque) v.gear = inverse(*d.gearbox.peak_torque * f(DriveCheckKind::gearbox_peak_torque));
    if (d.motor.peak_torque) v.motor = inverse(*d.motor.peak_torque * f(DriveCheckKind::peak_torque) * n);
    double speed = lim.velocity * f(DriveCheckKind::velocity);  // the least of the joint speeds the ratings allow
    if (d.motor.max_speed) speed = std::min(speed, *d.motor.max_speed * f(DriveCheckKind::max_speed) / n);
    if (d.gearbox.max_input_speed)
      speed = std::min(speed, *d.gearbox.max_input_speed * f(DriveCheckKind::gearbox_input_speed) / n);
    v.speed = inverse(speed);
    v.drive = 1 / d.efficiency;
    v.back = d.efficiency;
    v.rotor = model.coefficients().rotor(j);
  }
  const int K = static_cast<int>(stages.size());
  double worst = 0;
  for (int i = 1; i + 2 < K; ++i) {
    const std::size_t m = static_cast<std::size_t>(i);
    const PathStage &s0 = stages[m - 1], &s1 = stages[m], &s2 = stages[m + 1], &s3 = stages[m + 2];
    const double delta = r.s[m + 1] - r.s[m];
    const double x1 = r.x[m], x2 = r.x[m + 1];
    const double u = (x2 - x1) / (2 * delta);  // as sample_time_optimal() joins the grid's x
    const double x_mid = (x1 + x2) / 2;
    const double sdot_mid = std::sqrt(x_mid);
    // The middle of f = A u + B x + C from its values at the four grid points around the segment: the terms in u, in
    // x and the rest, each a chord's middle less its bulge.
    const auto d2 = [](double q0, double q1, double q2, double q3) { return q0 - q1 - q2 + q3; };
    const auto in_u = [&](double a0, double a1, double a2, double a3) {
      return (a1 + a2) / 2 * u - d2(a0, a1, a2, a3) * u / 16;
    };
    const auto in_x = [&](double b0, double b1, double b2, double b3) {
      return (b1 * x1 + b2 * x2) / 2 - d2(b0, b1, b2, b3) * x_mid / 16 - delta * (b2 - b1) * u / 2;
    };
    const auto constant = [&](double c0, double c1, double c2, double c3) {
      return (c1 + c2) / 2 - d2(c0, c1, c2, c3) / 16;
    };
    for (int j = 0; j < 3; ++j) {
      const Inverse& v = inv[static_cast<std::size_t>(j)];
      const double dq0 = s0.p.dq(j), dq1 = s1.p.dq(j), dq2 = s2.p.dq(j), dq3 = s3.p.dq(j);
      const double acceleration = in_u(dq0, dq1, dq2, dq3) + in_x(s0.p.ddq(j), s1.p.ddq(j), s2.p.ddq(j), s3.p.ddq(j));
      const double gear = in_u(s0.gear_u(j), s1.gear_u(j), s2.gear_u(j), s3.gear_u(j)) +
                          in_x(s0.gear_x(j), s1.gear_x(j), s2.gear_x(j), s3.gear_x(j)) +
                          constant(s0.gear_0(j), s1.gear_0(j), s2.gear_0(j), s3.gear_0(j));
      const double speed2 = in_x(dq0 * dq0, dq1 * dq1, dq2 * dq2, dq3 * dq3);
      const double k = gear * (s1.p.dq(j) + s2.p.dq(j)) >= 0 ? v.drive : v.back;
      const double friction = (s1.coulomb_moving(j) + s2.coulomb_moving(j)) / 2 +
                              (s1.viscous_sdot(j) + s2.viscous_sdot(j)) / 2 * sdot_mid;
      const double motor = v.rotor * acceleration + k * gear + friction;
      worst = std::max({worst, std::abs(acceleration) * v.acceleration - 1, std::abs(gear) * v.gear - 1,
                        std::abs(motor) * v.motor - 1});
      const double speed_use2 = speed2 * (v.speed * v.speed);  // the speed's use, squared: its root only past 1
      if (speed_use2 > 1) worst = std::max(worst, std::sqrt(speed_use2) - 1);
    }
  }
  return worst;
}

/// The least uniform slowing (to 0.1 %) for which every check of the cycle passes; bisection on k, slowing by
/// doubling first. The slowed motion keeps the pointwise limits where they are convex sets holding rest (the
/// checks confirm it at every step).
template <int N, typename Path>
void slow_to_fit_cycle(const Model<double, N>& model, const Path& path, const TimeOptimalOptions& options,
                       const DriveCheckReport& report, TimeOptimalResult& out) {
  if (const auto worst = report.worst()) out.cycle_limit = ActiveConstraint{worst->drive, worst->check.kind};
  double lo = 1, hi = 2;
  while (!check_samples(model, slowed(out, hi), path, options).fits()) {
    lo = hi;
    hi *= 2;
    if (hi > 1e4)
      throw Error("time-optimal motion: even " + format_number(hi) + " times slower, the motion breaks " +
                  out.cycle_limit.name() + " over the cycle");
  }
  while (hi > lo * 1.001) {
    const double mid = std::sqrt(lo * hi);
    if (check_samples(model, slowed(out, mid), path, options).fits())
      hi = mid;
    else
      lo = mid;
  }
  out = slowed(out, hi);
  out.time_scale *= hi;
}

/// Where the samples break pointwise limits by at most kSlowingExcess (the interpolation between the grid points
/// leaves parts in 10^5 at the default grid), the motion slowed uniformly in time by k = 1 + 2 e, e the largest
/// excess, and checked again; k grows by 1 + 2 e' for what is left (at most three tries). Speeds fall as 1/k,
/// accelerations and the inertial forces as 1/k^2; the limits' sets are convex and hold rest, so slowing takes the
/// samples back in.
/// \param f what the samples of \p out break (pointwise_failures() of \p report).
/// \return whether every sample passes; then \p out is the slowed motion (margin_scale) and \p report its checks.
template <int N, typename Path>
bool slow_to_pass_samples(const Model<double, N>& model, const Path& path, const TimeOptimalOptions& options,
                          PointwiseFailures f, DriveCheckReport& report, TimeOptimalResult& out) {
  double k = 1;
  for (int attempt = 0; attempt < 3; ++attempt) {
    if (f.position || !(f.excess > 0 && f.excess <= kSlowingExcess)) return false;
    k *= 1 + 2 * f.excess;
    TimeOptimalResult trial = slowed(out, k);
    DriveCheckReport trial_report = check_samples(model, trial, path, options);
    f = pointwise_failures(trial_report);
    if (!f.any) {
      trial.margin_scale *= k;
      out = std::move(trial);
      report = std::move(trial_report);
      return true;
    }
  }
  return false;
}

template <int N, typename Path>
DriveCheckReport check_samples(const Model<double, N>& model, const TimeOptimalResult& result, const Path& path,
                               const TimeOptimalOptions& options) {
  DriveCheckOptions check_options;
  check_options.dwell = options.dwell;
  check_options.cycle_figures = options.cycle_checks;  // without the cycle's checks only pointwise ones are read
  DriveCheckAccumulator<N> acc(model, check_options);
  do {
    for_each_time_optimal_sample(result, path, options.dt,
                                 [&acc](double t, const Vector3d& q, const Vector3d& qd, const Vector3d& qdd) {
                                   acc.add(t, q, qd, qdd);
                                 });
  } while (acc.next_pass());
  return acc.report();
}

/// Where a pointwise check of the samples fails, its limit is tightened (by twice the excess, for that drive and that
/// check only; a position range left between the grid points is an error). \return the last failing check, named.
inline std::string tighten_failing_limits(const DriveCheckReport& report, TimeOptimalResult& out) {
  std::string failing;
  for (int j = 0; j < 3; ++j)
    for (const DriveCheck& c : report.drives[static_cast<std::size_t>(j)].checks) {
      if (c.ok || !is_pointwise_check(c.kind)) continue;
      failing = "joint " + std::to_string(j + 1) + " " + c.name() + " (" + format_number(c.value) + " > " +
                format_number(c.limit) + (c.time ? " at t = " + format_number(*c.time) : std::string()) + ")";
      if (c.kind == DriveCheckKind::position)
        throw Error("time-optimal motion: joint " + std::to_string(j + 1) +
                    " leaves its position range between the grid points (" + failing + ")");
      const double excess = c.value / c.limit - 1;
      double& f = out.limit_factor[static_cast<std::size_t>(j)][static_cast<std::size_t>(c.kind)];
      f *= 1 - std::min(0.5, std::max(2 * excess, 1e-9));
    }
  return failing;
}

}  // namespace detail
}  // namespace rpr
