/// \file adaptive_step.hpp
/// \brief The driver of the adaptive explicit Runge-Kutta integrators (Integrator::dopri5, Integrator::dop853): step
/// sizes from the local error estimate, samples and end-stop events from the dense output (docs/simulation.md,
/// "Adaptive Runge-Kutta methods").
///
/// Part of rpr::rpr: no SUNDIALS. Used by both simulators, on the simulation core (rpr/simulation/core.hpp).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "rpr/simulation/core.hpp"
#include "rpr/simulation/embedded_rk.hpp"

namespace rpr {
namespace detail {

/// \brief Hairer's initial step size for a method of order \p order from (t, x) with derivative \p f0: an explicit
/// Euler step of size h0 = 0.01 |x|/|f0| estimates the second derivative d2, then
/// \f$ h = \min(100 h_0, (0.01 / \max(d_2, |f_0|))^{1/p}) \f$, norms weighted by the tolerances.
/// \return the step, or a negative value if the trial evaluation failed (\p rc holds its return value).
template <class F>
double initial_step_size(F&& f, double t, const Vector6d& x, const Vector6d& f0, int order, const ErrorTolerances& tol,
                         double h_max, int& rc) {
  const Vector6d zero = Vector6d::Zero();
  const double dnf = weighted_rms(f0, x, x, tol), dny = weighted_rms(x, zero, zero, tol);
  double h = (dnf <= 1e-10 || dny <= 1e-10) ? 1e-6 : 0.01 * dny / dnf;
  h = std::min(h, h_max);
  Vector6d f1;
  rc = f(t + h, Vector6d(x + h * f0), f1);
  if (rc != 0) return -1;
  const double d2 = weighted_rms(f1 - f0, x, x, tol) / h;
  const double d12 = std::max(std::abs(d2), dnf);
  const double h1 = d12 <= 1e-15 ? std::max(1e-6, h * 1e-3) : std::pow(0.01 / d12, 1.0 / order);
  return std::min({100 * h, h1, h_max});
}

/// \brief The state at t + theta h inside an accepted step (with the three evaluations DOP853's extension needs the
/// first time). \return 0, or the value the right-hand side returned.
template <class Method, class F>
int dense_state(F&& f, double t, const Vector6d& x, double h, typename Method::Step& s, double theta, Vector6d& out) {
  if constexpr (std::is_same<Method, DormandPrince853>::value) {
    if (const int r = Method::prepare_dense(f, t, x, h, s)) return r;
    out = Method::dense(x, s, theta);
  } else {
    out = Method::dense(x, s, h, theta);
  }
  return 0;
}

/// \brief Integrates from (t, x) = (times[0], x) to times.back() with the embedded pair \p Method under the
/// tolerances of the options (rtol, atol; initial_step and max_step as for CVODE, 0 for automatic), calls
/// \p at_time(t_k, x_k) at each later output time on the dense output, and locates every end-stop crossing inside a
/// step on the dense output by bisection to opt.event_time_tolerance, handled there. Failures go to \p out.
///
/// Statistics: steps are the accepted steps, error_test_failures the rejected ones, rhs_evaluations every
/// evaluation (those of the dense output included).
/// \return true if the run stopped at a limit ((t, x): the hit), false at times.back() ((t, x): the state there).
template <class Method, class ModelT, class Times, class AtTime>
bool advance_adaptive(SimulationCore<ModelT>& c, const Times& times, double& t, Vector6d& x, SimulationResult& out,
                      AtTime&& at_time) {
  using Cause = SimulationError::Cause;
  using RootValues = typename SimulationCore<ModelT>::RootValues;
  using RootMask = typename SimulationCore<ModelT>::RootMask;
  const auto f = [&c](double tt, const Vector6d& xx, Vector6d& xd) {
    return c.derivative(tt, xx.data(), xd.data(), nullptr);
  };
  const ErrorTolerances tol{c.opt.rtol, c.opt.atol};
  const double t_last = times.back();
  const double h_max = c.opt.max_step > 0 ? c.opt.max_step : t_last - t;
  // A failure of the right-hand side: a callback's, or a non-finite state that no smaller step cured.
  const auto fail_rhs = [&](int rc) {
    if (rc < 0 || c.failed) c.fail_callback(out);
    c.fail(Cause::non_finite_state, SimulationCore<ModelT>::rpr_flag(Cause::non_finite_state),
           "the state or the accelerations became non-finite at t = " + format_number(c.rhs_not_finite_t) +
               " and no smaller step helped",
           out);
  };
  const auto end_stops = [&c, &out, &fail_rhs](double tt, const Vector6d& xx, RootValues& g) {
    if (c.nroots > 0 && c.root_values(tt, xx.data(), g.data()) != 0) fail_rhs(-1);
  };

  Vector6d f0;
  RootValues g0{}, g1{}, gm{};
  int rc = 0;
  // (Re)starts at the beginning and after every event: the derivative, the end-stop values, a first step.
  double h = 0, previous_error = 1e-4;
  const auto restart = [&]() {
    if ((rc = f(t, x, f0)) != 0) fail_rhs(rc);
    end_stops(t, x, g0);
    h = c.opt.initial_step > 0 ? c.opt.initial_step : initial_step_size(f, t, x, f0, Method::order, tol, h_max, rc);
    if (rc != 0) fail_rhs(rc);
    previous_error = 1e-4;
  };
  restart();
  std::size_t k = 1;
  typename Method::Step s;
  const double h_min = 16 * std::numeric_limits<double>::epsilon() * std::max(std::abs(t), std::abs(t_last));
  while (k < times.size()) {
    const bool last = t + h >= t_last - h_min;
    const double step = last ? t_last - t : std::min(h, h_max);
    rc = Method::step(f, t, x, f0, step, tol, s);
    if (rc < 0 || c.failed) c.fail_callback(out);
    if (rc != 0 || !s.x1.allFinite() || !std::isfinite(s.error)) {  // non-finite: retry with a tenth of the step
      ++c.base.error_test_failures;
      h = step / 10;
      if (h < h_min) fail_rhs(1);
      continue;
    }
    if (s.error > 1) {  // rejected
      ++c.base.error_test_failures;
      h = next_step_size<Method>(step, s.error, previous_error);
      if (h < h_min) fail_rhs(1);
      continue;
    }
    ++c.base.steps;
    const double t1 = last ? t_last : t + step;
    h = next_step_size<Method>(step, s.error, previous_error);
    end_stops(t1, s.x1, g1);
    // The end-stop functions are looked at on the dense output, not only at the ends of the step: a free joint
    // that turns back inside the step may touch its stop between two ends where g is positive, and one that has just
    // left its stop (g = 0 at the start) may come back to it within the step. For each such joint the turning point,
    // where its velocity toward the stop is zero, is found by bisection; the crossing is then looked for before it
    // (the step ends there for the search) or after it (from where g is positive).
    RootValues g_from = g0;
    std::array<double, 6> from{};
    double theta_end = 1;
    for (int i = 0; i < c.nroots; ++i) {
      const int j = c.slot_joint[i];
      if (c.held[j] != StopSide::none) continue;
      const double sign = c.slot_upper[i] ? 1.0 : -1.0;  // sign of the velocity toward the stop
      const bool touches = g0[i] > 0 && g1[i] > 0 && sign * x(3 + j) > 0 && sign * s.x1(3 + j) < 0;
      const bool returns = g0[i] == 0 && sign * x(3 + j) < 0 && sign * s.x1(3 + j) > 0;
      if (!touches && !returns) continue;
      double lo = 0, hi = theta_end;
      Vector6d xm;
      for (int it = 0; it < 60 && (hi - lo) * step > c.opt.event_time_tolerance; ++it) {
        const double mid = 0.5 * (lo + hi);
        if ((rc = dense_state<Method>(f, t, x, step, s, mid, xm)) != 0) fail_rhs(rc);
        ((sign * xm(3 + j) > 0) == touches ? lo : hi) = mid;
      }
      if ((rc = dense_state<Method>(f, t, x, step, s, hi, xm)) != 0) fail_rhs(rc);
      end_stops(t + hi * step, xm, gm);
      if (touches && gm[i] <= 0) {
        theta_end = hi;
        g1 = gm;
      } else if (returns && gm[i] > 0) {
        from[i] = hi;
        g_from[i] = gm[i];
      }
    }
    // Whether slot i crosses at theta: from g > 0 (at the start, or at its turning point) to g <= 0.
    const auto crossed_at = [&](double theta, const RootValues& g, RootMask* hit) {
      bool found = false;
      for (int i = 0; i < c.nroots; ++i) {
        const bool crossing = g_from[i] > 0 && theta > from[i] && g[i] <= 0;
        if (hit != nullptr) (*hit)[i] = crossing;
        found |= crossing;
      }
      return found;
    };
    RootMask hit{};
    bool any = false;
    double te = t1;
    Vector6d xe = s.x1;
    if (theta_end < 1) {
      if ((rc = dense_state<Method>(f, t, x, step, s, theta_end, xe)) != 0) fail_rhs(rc);
      te = t + theta_end * step;
    }
    const bool event = crossed_at(theta_end, g1, nullptr);
    if (event) {
      // The first crossing on the dense output, to event_time_tolerance; the event at the right end (g <= 0).
      double lo = *std::min_element(from.begin(), from.begin() + c.nroots), hi = theta_end;
      while ((hi - lo) * step > c.opt.event_time_tolerance) {
        const double mid = 0.5 * (lo + hi);
        Vector6d xm;
        if ((rc = dense_state<Method>(f, t, x, step, s, mid, xm)) != 0) fail_rhs(rc);
        end_stops(t + mid * step, xm, gm);
        if (crossed_at(mid, gm, nullptr)) {
          hi = mid;
          xe = xm;
          g1 = gm;
        } else {
          lo = mid;
        }
      }
      if (hi < 1) te = t + hi * step;
      any = crossed_at(hi, g1, &hit);
    }
    // The samples up to the end of the step (or the event).
    while (k < times.size() && times[k] <= te) {
      Vector6d xk = xe;
      if (times[k] < te) {
        if ((rc = dense_state<Method>(f, t, x, step, s, (times[k] - t) / step, xk)) != 0) fail_rhs(rc);
      }
      at_time(times[k], xk);
      ++k;
    }
    t = te;
    x = xe;
    if (!event) {
      c.good_t = t;
      c.good_x = x;
      c.call_step_callback(t, x, out);
      any = c.penetrations(x, hit);
      f0 = s.k[Method::stages == 7 ? 6 : 12];  // first same as last
      g0 = g1;
    }
    if (any) {
      const int r = c.handle_hits(t, x, hit, out);
      if (r < 0) c.fail_callback(out);
      if (r > 0) return true;
      ++c.base.restarts;
      c.good_t = t;
      c.good_x = x;
      if (k < times.size()) restart();
    }
    if (k < times.size() && c.base.steps - c.steps_before >= c.opt.max_steps)
      c.fail_too_much_work("RPR_TOO_MUCH_WORK", t_last, out);
  }
  t = t_last;
  return false;
}

/// \brief The adaptive driver of a run: from (t, x) through every output time, sampling there.
template <class Method, class ModelT>
void integrate_adaptive(SimulationCore<ModelT>& c, const OutputTimes& times, double t, Vector6d x,
                        SimulationResult& out) {
  const auto sample = [&c, &out](double tk, const Vector6d& xk) { c.emit(tk, xk, out); };
  if (advance_adaptive<Method>(c, times, t, x, out, sample)) return c.stop_at(t, x, out);
  c.finish(times.back(), x, out);
}

/// \brief The adaptive driver of one period of sampled control: from (t, x) to \p target, no samples; the step size
/// starts again each period, where the held torque jumps.
/// \return true if the run stopped at a limit ((t, x): the hit).
template <class Method, class ModelT> bool step_adaptive(SimulationCore<ModelT>& c, double& t, Vector6d& x, double target) {
  const std::array<double, 2> times{t, target};
  return advance_adaptive<Method>(c, times, t, x, c.stepped, [](double, const Vector6d&) {});
}

}  // namespace detail
}  // namespace rpr
