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

/// \brief One run of an embedded pair \p Method on the simulation core: the step size and the state between steps, and
/// the named parts of a step (acceptance, the end stops' turning points, the first crossing, the samples).
template <class Method, class ModelT> class AdaptiveRun {
 public:
  using Core = SimulationCore<ModelT>;
  using RootValues = typename Core::RootValues;
  using RootMask = typename Core::RootMask;

  /// \brief A run from \p t0 to \p t_last; failures go to \p out.
  AdaptiveRun(Core& c, double t0, double t_last, SimulationResult& out)
      : c_(c),
        out_(out),
        tol_{c.opt.rtol, c.opt.atol},
        t_last_(t_last),
        h_max_(c.opt.max_step > 0 ? c.opt.max_step : t_last - t0),
        h_min_(16 * std::numeric_limits<double>::epsilon() * std::max(std::abs(t0), std::abs(t_last))) {}

  /// \brief Integrates from (t, x) to times.back(), calling \p at_time(t_k, x_k) at each later output time.
  /// \return true if the run stopped at a limit ((t, x): the hit), false at times.back() ((t, x): the state there).
  template <class Times, class AtTime> bool advance(const Times& times, double& t, Vector6d& x, AtTime& at_time) {
    restart(t, x);
    std::size_t k = 1;
    while (k < times.size()) {
      const bool last = t + h_ >= t_last_ - h_min_;
      const double step = last ? t_last_ - t : std::min(h_, h_max_);
      if (!accept_step(t, x, step)) continue;
      const double t1 = last ? t_last_ : t + step;
      end_stop_values(t1, s_.x1, g1_);
      stop_at_turning_points(t, x, step);
      RootMask hit{};
      bool any = false;
      double te = t1;
      Vector6d xe = s_.x1;
      if (theta_end_ < 1) {
        xe = dense_at(t, x, step, theta_end_);
        te = t + theta_end_ * step;
      }
      const bool event = crossed_at(theta_end_, g1_, nullptr);
      if (event) any = locate_first_crossing(t, x, step, te, xe, hit);
      k = emit_samples(times, k, t, x, step, te, xe, at_time);
      t = te;
      x = xe;
      if (!event) {
        c_.good_t = t;
        c_.good_x = x;
        c_.call_step_callback(t, x, out_);
        any = c_.penetrations(x, hit);
        f0_ = s_.k[Method::stages == 7 ? 6 : 12];  // first same as last
        g0_ = g1_;
      }
      if (any) {
        const int r = c_.handle_hits(t, x, hit, out_);
        if (r < 0) c_.fail_callback(out_);
        if (r > 0) return true;
        ++c_.base.restarts;
        c_.good_t = t;
        c_.good_x = x;
        if (k < times.size()) restart(t, x);
      }
      if (k < times.size() && c_.base.steps - c_.steps_before >= c_.opt.max_steps)
        c_.fail_too_much_work("RPR_TOO_MUCH_WORK", t_last_, out_);
    }
    t = t_last_;
    return false;
  }

 private:
  auto rhs() {
    return [this](double tt, const Vector6d& xx, Vector6d& xd) {
      return c_.derivative(tt, xx.data(), xd.data(), nullptr);
    };
  }

  /// A failure of the right-hand side: a callback's, or a non-finite state that no smaller step cured.
  [[noreturn]] void fail_rhs(int rc) {
    using Cause = SimulationError::Cause;
    if (rc < 0 || c_.failed) c_.fail_callback(out_);
    c_.fail(Cause::non_finite_state, Core::rpr_flag(Cause::non_finite_state),
            "the state or the accelerations became non-finite at t = " + format_number(c_.rhs_not_finite_t) +
                " and no smaller step helped",
            out_);
  }

  void end_stop_values(double tt, const Vector6d& xx, RootValues& g) {
    if (c_.nroots > 0 && c_.root_values(tt, xx.data(), g.data()) != 0) fail_rhs(-1);
  }

  /// The state at t + theta step inside the accepted step.
  Vector6d dense_at(double t, const Vector6d& x, double step, double theta) {
    Vector6d xm;
    if (const int rc = dense_state<Method>(rhs(), t, x, step, s_, theta, xm)) fail_rhs(rc);
    return xm;
  }

  /// (Re)starts at the beginning and after every event: the derivative, the end-stop values, a first step.
  void restart(double t, const Vector6d& x) {
    int rc = rhs()(t, x, f0_);
    if (rc != 0) fail_rhs(rc);
    end_stop_values(t, x, g0_);
    h_ = c_.opt.initial_step > 0 ? c_.opt.initial_step
                                 : initial_step_size(rhs(), t, x, f0_, Method::order, tol_, h_max_, rc);
    if (rc != 0) fail_rhs(rc);
    previous_error_ = 1e-4;
  }

  /// Tries one step of size \p step from (t, x); on rejection h_ is the step to try next.
  bool accept_step(double t, const Vector6d& x, double step) {
    const int rc = Method::step(rhs(), t, x, f0_, step, tol_, s_);
    if (rc < 0 || c_.failed) c_.fail_callback(out_);
    if (rc != 0 || !s_.x1.allFinite() || !std::isfinite(s_.error)) {  // non-finite: retry with a tenth of the step
      ++c_.base.error_test_failures;
      h_ = step / 10;
      if (h_ < h_min_) fail_rhs(1);
      return false;
    }
    h_ = next_step_size<Method>(step, s_.error, previous_error_);
    if (s_.error > 1) {  // rejected
      ++c_.base.error_test_failures;
      if (h_ < h_min_) fail_rhs(1);
      return false;
    }
    ++c_.base.steps;
    return true;
  }

  /// The end-stop functions are looked at on the dense output, not only at the ends of the step: a free joint that
  /// turns back inside the step may touch its stop between two ends where g is positive, and one that has just left
  /// its stop (g = 0 at the start) may come back to it within the step. For each such joint the turning point, where
  /// its velocity toward the stop is zero, is found by bisection; the crossing is then looked for before it (the step
  /// ends there for the search: theta_end_) or after it (from where g is positive: from_, g_from_).
  void stop_at_turning_points(double t, const Vector6d& x, double step) {
    g_from_ = g0_;
    from_.fill(0);
    theta_end_ = 1;
    RootValues gm{};
    for (int i = 0; i < c_.nroots; ++i) {
      const int j = c_.slot_joint[i];
      if (c_.held[j] != StopSide::none) continue;
      const double sign = c_.slot_upper[i] ? 1.0 : -1.0;  // sign of the velocity toward the stop
      const bool touches = g0_[i] > 0 && g1_[i] > 0 && sign * x(3 + j) > 0 && sign * s_.x1(3 + j) < 0;
      const bool returns = g0_[i] == 0 && sign * x(3 + j) < 0 && sign * s_.x1(3 + j) > 0;
      if (!touches && !returns) continue;
      double lo = 0, hi = theta_end_;
      for (int it = 0; it < 60 && (hi - lo) * step > c_.opt.event_time_tolerance; ++it) {
        const double mid = 0.5 * (lo + hi);
        ((sign * dense_at(t, x, step, mid)(3 + j) > 0) == touches ? lo : hi) = mid;
      }
      end_stop_values(t + hi * step, dense_at(t, x, step, hi), gm);
      if (touches && gm[i] <= 0) {
        theta_end_ = hi;
        g1_ = gm;
      } else if (returns && gm[i] > 0) {
        from_[i] = hi;
        g_from_[i] = gm[i];
      }
    }
  }

  /// Whether slot i crosses at theta: from g > 0 (at the start, or at its turning point) to g <= 0.
  bool crossed_at(double theta, const RootValues& g, RootMask* hit) const {
    bool found = false;
    for (int i = 0; i < c_.nroots; ++i) {
      const bool crossing = g_from_[i] > 0 && theta > from_[i] && g[i] <= 0;
      if (hit != nullptr) (*hit)[i] = crossing;
      found |= crossing;
    }
    return found;
  }

  /// The first crossing on the dense output, to event_time_tolerance; the event at the right end (g <= 0): (te, xe)
  /// and the slots that cross there (\p hit). \return whether any slot crosses.
  bool locate_first_crossing(double t, const Vector6d& x, double step, double& te, Vector6d& xe, RootMask& hit) {
    double lo = *std::min_element(from_.begin(), from_.begin() + c_.nroots), hi = theta_end_;
    RootValues gm{};
    while ((hi - lo) * step > c_.opt.event_time_tolerance) {
      const double mid = 0.5 * (lo + hi);
      const Vector6d xm = dense_at(t, x, step, mid);
      end_stop_values(t + mid * step, xm, gm);
      if (crossed_at(mid, gm, nullptr)) {
        hi = mid;
        xe = xm;
        g1_ = gm;
      } else {
        lo = mid;
      }
    }
    if (hi < 1) te = t + hi * step;
    return crossed_at(hi, g1_, &hit);
  }

  /// The output samples from index \p k up to the end of the step (or the event) at (te, xe). \return the next index.
  template <class Times, class AtTime>
  std::size_t emit_samples(const Times& times, std::size_t k, double t, const Vector6d& x, double step, double te,
                           const Vector6d& xe, AtTime& at_time) {
    for (; k < times.size() && times[k] <= te; ++k)
      at_time(times[k], times[k] < te ? dense_at(t, x, step, (times[k] - t) / step) : xe);
    return k;
  }

  Core& c_;
  SimulationResult& out_;
  const ErrorTolerances tol_;
  const double t_last_, h_max_, h_min_;
  typename Method::Step s_;
  Vector6d f0_;
  RootValues g0_{}, g1_{}, g_from_{};
  std::array<double, 6> from_{};
  double theta_end_ = 1, h_ = 0, previous_error_ = 1e-4;
};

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
  AdaptiveRun<Method, ModelT> run(c, t, times.back(), out);
  return run.advance(times, t, x, at_time);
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
