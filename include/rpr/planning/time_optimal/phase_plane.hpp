/// \file phase_plane.hpp
/// \brief One backward and forward pass of the time-optimal parameterisation on the rows of every grid point: each
/// step's set of x as the exact solution of a linear programme in (u, x) (rpr/planning/time_optimal.hpp describes the
/// method).
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "rpr/core/errors.hpp"
#include "rpr/core/format.hpp"
#include "rpr/planning/time_optimal/phase_rows.hpp"
#include "rpr/planning/time_optimal/types.hpp"

namespace rpr {
namespace detail {

/// An interval of x and the constraint that sets its upper end.
struct XInterval {
  double lo = 0, hi = 0;
  ActiveConstraint hi_label;
  bool empty() const { return !(lo <= hi); }
};

/// The constraint that names an end set by a lower bound on u (\p braking) and an upper one: the braking row's, where
/// it stands for one (it is what the motion brakes for).
inline const ActiveConstraint& end_label(const ActiveConstraint& braking, const ActiveConstraint& accelerating) {
  return braking.any() || !accelerating.any() ? braking : accelerating;
}

/// The same interval from every pair of a lower and an upper bound on u (each pair one inequality in x): O(rows^2),
/// the check of an empty interval.
inline XInterval feasible_x_interval_by_pairs(const PhaseRow* rows, int count, double lo, double hi,
                                              const ActiveConstraint& hi_label) {
  XInterval out{lo, hi, hi_label};
  const auto lower_end = [&](double k, double rhs, const ActiveConstraint& label) {  // k x <= rhs
    if (k > 0) {
      const double v = rhs / k;
      if (v < out.hi) {
        out.hi = v;
        out.hi_label = label;
      }
    } else if (k < 0) {
      out.lo = std::max(out.lo, rhs / k);
    } else if (rhs < -1e-12 * (1 + std::abs(rhs))) {
      out.lo = std::numeric_limits<double>::infinity();  // empty
    }
  };
  for (int k = 0; k < count; ++k)
    if (rows[k].a == 0) lower_end(rows[k].b, rows[k].r, rows[k].label);
  for (int l = 0; l < count; ++l) {
    if (!(rows[l].a < 0)) continue;
    const double al = rows[l].r / rows[l].a, bl = rows[l].b / rows[l].a;  // u >= al - bl x
    for (int p = 0; p < count; ++p) {
      if (!(rows[p].a > 0)) continue;
      const double ap = rows[p].r / rows[p].a, bp = rows[p].b / rows[p].a;  // u <= ap - bp x
      // al - bl x <= ap - bp x  <=>  (bp - bl) x <= ap - al.
      const double rhs = ap - al;
      lower_end(bp - bl, rhs + 1e-14 * (std::abs(ap) + std::abs(al)), end_label(rows[l].label, rows[p].label));
    }
  }
  return out;
}

/// The rows of one step of the backward pass as one sequence, each with an id that names the same constraint at every
/// step: grid point i's own rows (ids from 0), grid point i+1's at (u, x + 2 Delta u) (ids from kNext: the
/// interpolation discretisation of the method, so that both ends of the segment meet the constraints with the
/// segment's u) and up to two more (ids from kExtra: the bounds of K_{i+1}). A grid point's own rows alone are those
/// of the maximum-velocity curve.
struct StepRows {
  static constexpr int kNext = PhaseRows::kMax, kExtra = 2 * PhaseRows::kMax;
  const PhaseRow* own = nullptr;
  int n_own = 0;
  const PhaseRow* next = nullptr;
  int n_next = 0;
  double two_delta = 0;
  bool r_nonnegative = true;  ///< every r >= 0
  PhaseRow extra[2];
  int n_extra = 0;

  /// Each row handed to f(a, b, r, label, id).
  template <typename F> EIGEN_ALWAYS_INLINE void for_each(F&& f) const {
    for (int k = 0; k < n_own; ++k) f(own[k].a, own[k].b, own[k].r, own[k].label, k);
    for (int k = 0; k < n_next; ++k)
      f(next[k].a + two_delta * next[k].b, next[k].b, next[k].r, next[k].label, kNext + k);
    for (int k = 0; k < n_extra; ++k) f(extra[k].a, extra[k].b, extra[k].r, extra[k].label, kExtra + k);
  }
  /// The row a u + b x <= r added to the step.
  void add_extra(double a, double b, double r, const ActiveConstraint& label) {
    r_nonnegative = r_nonnegative && r >= 0;
    extra[n_extra++] = PhaseRow{a, b, r, label};
  }
  /// Row \p id into \p out; false where this step has none.
  bool row(int id, PhaseRow& out) const {
    if (id < 0) return false;
    if (id < kNext) {
      if (id >= n_own) return false;
      out = own[id];
    } else if (id < kExtra) {
      if (id - kNext >= n_next) return false;
      out = next[id - kNext];
      out.a += two_delta * out.b;
    } else {
      if (id - kExtra >= n_extra) return false;
      out = extra[id - kExtra];
    }
    return true;
  }
  /// The rows one after the other into \p out (room for 2 kMax + 2); returns their number.
  int copy_to(PhaseRow* out) const {
    int n = 0;
    for_each([&](double a, double b, double r, const ActiveConstraint& label, int) {
      out[n++] = PhaseRow{a, b, r, label};
    });
    return n;
  }
};

/// Grid point i's own rows.
inline StepRows point_rows(const PhaseRows& rows, int i) {
  StepRows out;
  out.own = rows.at(i);
  out.n_own = rows.count[static_cast<std::size_t>(i)];
  out.r_nonnegative = rows.r_nonnegative[static_cast<std::size_t>(i)];
  return out;
}

/// The rows of the step from s_i to s_{i+1} (StepRows), Delta = s_{i+1} - s_i; at the last grid point its own alone.
inline StepRows step_rows(const PhaseRows& rows, int i, double two_delta) {
  StepRows out = point_rows(rows, i);
  if (i + 1 < static_cast<int>(rows.count.size())) {
    out.next = rows.at(i + 1);
    out.n_next = rows.count[static_cast<std::size_t>(i + 1)];
    out.two_delta = two_delta;
    out.r_nonnegative = out.r_nonnegative && rows.r_nonnegative[static_cast<std::size_t>(i + 1)];
  }
  return out;
}

/// What the last interval's upper end was, for the next grid point, whose rows most often come in the same order and
/// end the same way: the pair of rows (their ids) whose crossing was the end, and a u that met every row at the cap
/// where the cap was the end.
struct EnvelopeHint {
  int lower = -1, upper = -1;
  double u_at_cap = std::numeric_limits<double>::quiet_NaN();
};

/// The rows of one grid point with a != 0 as lines u >= alpha - beta x (lower, the braking rows, a < 0) and
/// u <= alpha - beta x (upper, a > 0): the largest lower bound L(x) is convex, the least upper bound U(x) concave, and
/// g = L - U convex and piecewise linear (feasible_x_interval()).
struct PhaseEnvelope {
  struct Line {
    double alpha, beta;
    const ActiveConstraint* label;
    int id;  ///< the row's id in its StepRows
  };
  Line lower[2 * PhaseRows::kMax + 2], upper[2 * PhaseRows::kMax + 2];
  double value_lower[2 * PhaseRows::kMax + 2], value_upper[2 * PhaseRows::kMax + 2];  ///< the lines at the last x
  int n_lower = 0, n_upper = 0;
  int il = 0, ip = 0;  ///< the pieces active at the last pick()
  double lower_max = 0, upper_min = 0;  ///< L and U at the last value()
  XInterval bounds;    ///< [lo, hi] and what the rows with a = 0 leave of it

  /// Starts a set of rows on x in [lo, hi], hi named by \p hi_label.
  void start(double lo, double hi, const ActiveConstraint& hi_label) {
    n_lower = n_upper = 0;
    bounds = XInterval{lo, hi, hi_label};
  }

  /// The row a u + b x <= r of id \p id (\p label must outlive the envelope's use).
  void add(double a, double b, double r, const ActiveConstraint* label, int id) {
    if (a > 0) {
      const double inv_a = 1 / a;
      upper[n_upper++] = Line{r * inv_a, b * inv_a, label, id};
    } else if (a < 0) {
      const double inv_a = 1 / a;
      lower[n_lower++] = Line{r * inv_a, b * inv_a, label, id};
    } else if (b > 0) {
      if (r / b < bounds.hi) {
        bounds.hi = r / b;
        bounds.hi_label = *label;
      }
    } else if (b < 0) {
      bounds.lo = std::max(bounds.lo, r / b);
    } else if (r < 0) {
      bounds.lo = std::numeric_limits<double>::infinity();  // 0 <= r < 0: no x at all
    }
  }

  /// The x for which some u meets every row added (feasible_x_interval()); \p hint is set to the end found.
  XInterval solve(EnvelopeHint* hint, bool upper_end_only);

  /// g(x) = L(x) - U(x); tol: rounding of the bounds. The lines' values at x are kept for pick().
  double value(double x, double& tol) {
    double L = -std::numeric_limits<double>::infinity(), U = std::numeric_limits<double>::infinity();
    for (int k = 0; k < n_lower; ++k) {
      value_lower[k] = lower[k].alpha - lower[k].beta * x;
      L = std::max(L, value_lower[k]);
    }
    for (int k = 0; k < n_upper; ++k) {
      value_upper[k] = upper[k].alpha - upper[k].beta * x;
      U = std::min(U, value_upper[k]);
    }
    lower_max = L;
    upper_min = U;
    tol = 1e-13 * (1 + std::abs(L) + std::abs(U));
    return L - U;
  }

  /// The active pieces il, ip at the x of the last value(). Where pieces tie (a kink of g), the one of the steeper
  /// slope of g on the side searched is taken (leftwards: the largest slope beta_p - beta_l), whose line still
  /// supports the convex g, so that a kink is never taken for a flat g.
  void pick(bool leftwards) {
    const double tie = 1e-12 * (1 + std::abs(lower_max) + std::abs(upper_min));
    il = ip = -1;
    for (int k = 0; k < n_lower; ++k)
      if (value_lower[k] >= lower_max - tie &&
          (il < 0 || (leftwards ? lower[k].beta < lower[il].beta : lower[k].beta > lower[il].beta)))
        il = k;
    for (int k = 0; k < n_upper; ++k)
      if (value_upper[k] <= upper_min + tie &&
          (ip < 0 || (leftwards ? upper[k].beta > upper[ip].beta : upper[k].beta < upper[ip].beta)))
        ip = k;
  }

  /// The slope of g on the active pieces.
  double slope() const { return upper[ip].beta - lower[il].beta; }

  /// Where the search for the upper end starts when x is unbounded above: the root of the pieces active at +infinity
  /// (past the end, not below \p lo), or NaN when g <= 0 for every large x (no upper end).
  /// \return false when g > 0 for every large x: g is convex, so it falls nowhere and the set is empty.
  bool start_at_infinity(double lo, double& x) const {
    int kl = 0, kp = 0;  // the lower line with the least beta, the upper one with the largest (ties: alpha)
    for (int k = 1; k < n_lower; ++k)
      if (lower[k].beta < lower[kl].beta || (lower[k].beta == lower[kl].beta && lower[k].alpha > lower[kl].alpha))
        kl = k;
    for (int k = 1; k < n_upper; ++k)
      if (upper[k].beta > upper[kp].beta || (upper[k].beta == upper[kp].beta && upper[k].alpha < upper[kp].alpha))
        kp = k;
    const double s_inf = upper[kp].beta - lower[kl].beta;
    if (s_inf < 0 || (s_inf == 0 && lower[kl].alpha <= upper[kp].alpha)) {
      x = std::numeric_limits<double>::quiet_NaN();
      return true;
    }
    if (s_inf == 0) return false;
    x = std::max(lo, (upper[kp].alpha - lower[kl].alpha) / s_inf);
    return true;
  }

  /// Newton steps on g from x outside the set toward its end: leftwards from above, else rightwards from below, not
  /// past \p limit (the other end). Each lands on the root of the active pieces, which for a convex g is never past
  /// the end. \return false if the set is empty.
  bool newton_to_end(double& x, double limit, bool leftwards) {
    double tol = 0;
    for (int iter = 0;; ++iter) {
      const double v = value(x, tol);
      if (v <= tol) return true;  // the pieces are picked only to step on
      pick(leftwards);
      const double s = slope();
      if (!(leftwards ? s > 0 : s < 0) || iter > 4 * (n_lower + n_upper)) return false;
      x -= v / s;
      if (leftwards ? x < limit : x > limit) {
        if (std::abs(x - limit) > 1e-9 * (1 + std::abs(limit))) return false;
        x = limit;  // a single point, missed by rounding
        return true;
      }
    }
  }
};

inline XInterval PhaseEnvelope::solve(EnvelopeHint* hint, bool upper_end_only) {
  XInterval out = bounds;
  if (out.empty() || n_lower == 0 || n_upper == 0) return out;
  const auto empty = [&out]() {
    out.lo = std::numeric_limits<double>::infinity();
    return out;
  };
  // The upper end: from hi (or, unbounded, from where the pieces active at +infinity cross) leftwards.
  double x = out.hi;
  if (!std::isfinite(x) && !start_at_infinity(out.lo, x)) return empty();
  if (!std::isnan(x)) {
    if (!newton_to_end(x, out.lo, true)) return empty();
    if (x < out.hi) {
      pick(true);
      out.hi = x;
      out.hi_label = end_label(*lower[il].label, *upper[ip].label);
      if (hint) {
        hint->lower = lower[il].id;
        hint->upper = upper[ip].id;
      }
    } else if (hint) {  // hi itself, from the first value(): a u between L(hi) and U(hi) meets every row there
      hint->u_at_cap = !std::isfinite(lower_max) ? upper_min
                       : !std::isfinite(upper_min) ? lower_max
                                                   : (lower_max + upper_min) / 2;
    }
  }
  // The lower end: from lo rightwards.
  if (upper_end_only) return out;
  x = out.lo;
  if (!newton_to_end(x, out.hi, false)) return empty();
  out.lo = x;
  return out;
}

/// Whether (x, u) meets every row to u's rounding (half of the rounding PhaseEnvelope allows g, so that g(x) is within
/// it).
inline bool meets_every_row(const StepRows& rows, double x, double u) {
  const double tau = 0.5e-13 * (1 + 2 * std::abs(u));
  bool meets = true;
  rows.for_each([&](double a, double b, double r, const ActiveConstraint&, int) {
    meets = meets & (a * u + b * x - r <= tau * std::abs(a));  // a NaN fails
  });
  return meets;
}

/// The upper end of the step's set from the hint, without the envelope. g is convex, so the crossing of the hinted
/// pair (lower row l, upper row p) is the end where it lies in [lo, hi), g rises along the pair to the right and some
/// u there (the pair's) meets every row; and hi is the end where the hint's u meets every row there.
/// \return whether one of the two is the end (then \p out's hi and hi_label are set).
inline bool hinted_upper_end(const StepRows& rows, const EnvelopeHint& hint, XInterval& out) {
  PhaseRow l, p;
  if (rows.row(hint.lower, l) && rows.row(hint.upper, p) && l.a < 0 && p.a > 0) {
    // The lines as PhaseEnvelope forms them: the crossing is the one its Newton steps land on.
    const double inv_l = 1 / l.a, inv_p = 1 / p.a;
    const double alpha_l = l.r * inv_l, beta_l = l.b * inv_l, alpha_p = p.r * inv_p, beta_p = p.b * inv_p;
    const double rise = beta_p - beta_l;
    const double x = rise > 0 ? (alpha_p - alpha_l) / rise : std::numeric_limits<double>::quiet_NaN();
    if (x >= out.lo && x < out.hi && meets_every_row(rows, x, alpha_p - beta_p * x)) {
      out.hi = x;
      out.hi_label = end_label(l.label, p.label);
      return true;
    }
  }
  return std::isfinite(out.hi) && std::isfinite(hint.u_at_cap) && meets_every_row(rows, out.hi, hint.u_at_cap);
}

/// The x in [lo, hi] for which some u meets every row. Each row with a != 0 bounds u by r/a - (b/a) x; g = L - U
/// (PhaseEnvelope) is convex and piecewise linear, so {g <= 0} is an interval. Its ends are found exactly by Newton
/// steps on g from outside (a few steps of O(rows) each); where they find none, every pair decides (rounding in a
/// sliver of a set must not make it empty). Rows with a = 0 bound x directly. The end x_max is named by the braking
/// row (the lower bound on u) active there.
///
/// With a \p hint, the end the last grid point had is tried first, on the rows themselves (hinted_upper_end()): one
/// pass over them instead of the envelope and its Newton steps; the lower end is then 0 where x = 0 with u = 0 meets
/// every row (every r >= 0). The hint is then set to the end found. With \p upper_end_only the lower end is left at
/// \p lo (for the maximum-velocity curve).
inline XInterval feasible_x_interval(const StepRows& rows, double lo, double hi, const ActiveConstraint& hi_label,
                                     EnvelopeHint* hint = nullptr, bool upper_end_only = false) {
  if (hint) {
    XInterval fast{lo, hi, hi_label};
    if (hinted_upper_end(rows, *hint, fast) && (upper_end_only || (lo == 0 && rows.r_nonnegative))) return fast;
  }
  PhaseEnvelope e;
  e.start(lo, hi, hi_label);
  rows.for_each(
      [&e](double a, double b, double r, const ActiveConstraint& label, int id) { e.add(a, b, r, &label, id); });
  const XInterval slow = e.solve(hint, upper_end_only);
  if (!slow.empty()) return slow;
  PhaseRow all[2 * PhaseRows::kMax + 2];
  return feasible_x_interval_by_pairs(all, rows.copy_to(all), lo, hi, hi_label);
}

/// The interval [u_lo, u_hi] the rows leave at x, and the rows setting its ends.
struct UInterval {
  double lo = -std::numeric_limits<double>::infinity(), hi = std::numeric_limits<double>::infinity();
  ActiveConstraint lo_label, hi_label;
  /// The row a u + b x <= r at \p x.
  void add(double a, double b, double r, const ActiveConstraint& label, double x) {
    if (a > 0) {
      const double v = (r - b * x) / a;
      if (v < hi) {
        hi = v;
        hi_label = label;
      }
    } else if (a < 0) {
      const double v = (r - b * x) / a;
      if (v > lo) {
        lo = v;
        lo_label = label;
      }
    }
  }
};

/// One backward and forward pass on the current rows; fills x, u, active, t.
inline void solve_phase_plane(const PhaseRows& rows, const std::vector<double>& s, double x_start, double x_end,
                              std::vector<XInterval>& reach, TimeOptimalResult& out) {
  const int K = static_cast<int>(s.size());
  const auto sz = [](int i) { return static_cast<std::size_t>(i); };
  // Backward: the controllable sets.
  EnvelopeHint hint;
  {
    const int i = K - 1;
    reach[sz(i)] = feasible_x_interval(point_rows(rows, i), x_end, x_end, ActiveConstraint{});
    if (reach[sz(i)].empty() || rows.x_cap[sz(i)] < x_end)
      throw Error("time-optimal motion: the end speed cannot be met at s = 1 (the constraints there admit no motion "
                  "at that path speed)");
  }
  for (int i = K - 2; i >= 0; --i) {
    const double two_delta = 2 * (s[sz(i + 1)] - s[sz(i)]);
    // The step's rows, and x + 2 Delta u in K_{i+1}: two rows more.
    StepRows step = step_rows(rows, i, two_delta);
    step.add_extra(two_delta, 1, reach[sz(i + 1)].hi, reach[sz(i + 1)].hi_label);
    step.add_extra(-two_delta, -1, -reach[sz(i + 1)].lo, ActiveConstraint{});
    reach[sz(i)] = feasible_x_interval(step, 0, rows.x_cap[sz(i)], rows.x_cap_label[sz(i)], &hint);
    if (reach[sz(i)].empty()) {
      std::string what;
      step.for_each([&what](double a, double b, double r, const ActiveConstraint& label, int) {
        if (a == 0 && b == 0 && r < 0) what = " (" + label.name() + " cannot be met at any speed)";
      });
      throw Error("time-optimal motion: no motion along the path meets the constraints from " + s_text(s[sz(i)]) +
                  " on" + what);
    }
  }
  if (x_start < reach[0].lo || x_start > reach[0].hi * (1 + 1e-12))
    throw Error("time-optimal motion: the start speed cannot be met at s = 0 (the largest path speed from which the "
                "end can be reached is " + format_number(std::sqrt(std::max(0.0, reach[0].hi))) + " 1/s)");
  // Forward: the greedy pass.
  out.x[0] = x_start;
  out.t[0] = 0;
  double speed = std::sqrt(x_start);  // sdot at s_i
  for (int i = 0; i + 1 < K; ++i) {
    const double two_delta = 2 * (s[sz(i + 1)] - s[sz(i)]);
    const double xi = out.x[sz(i)];
    UInterval ui;  // the step's rows at x_i
    step_rows(rows, i, two_delta).for_each([&](double a, double b, double r, const ActiveConstraint& label, int) {
      ui.add(a, b, r, label, xi);
    });
    const double u_reach_hi = (reach[sz(i + 1)].hi - xi) / two_delta;
    const double u_reach_lo = (reach[sz(i + 1)].lo - xi) / two_delta;
    if (u_reach_hi <= ui.hi) {
      ui.hi = u_reach_hi;
      // Braking into the end speed: the constraint that brakes is the one setting the least u here.
      ui.hi_label = reach[sz(i + 1)].hi_label.any() ? reach[sz(i + 1)].hi_label : ui.lo_label;
    }
    ui.lo = std::max(ui.lo, u_reach_lo);
    const double u = std::max(ui.hi, ui.lo);  // ui.lo > ui.hi only by rounding
    if (!std::isfinite(u))
      throw Error("time-optimal motion: nothing bounds the path speed at " + s_text(s[sz(i)]) +
                  ": give joint limits or drive ratings");
    out.u[sz(i)] = u;
    out.active[sz(i)] = ui.hi_label;
    out.x[sz(i + 1)] = std::min(std::max(xi + two_delta * u, std::max(0.0, reach[sz(i + 1)].lo)),
                                reach[sz(i + 1)].hi);
    const double next_speed = std::sqrt(out.x[sz(i + 1)]);
    const double speed_sum = speed + next_speed;
    speed = next_speed;
    if (!(speed_sum > 0))
      throw Error("time-optimal motion: the path cannot be left at rest at " + s_text(s[sz(i)]) +
                  " (no path acceleration meets the constraints)");
    out.t[sz(i + 1)] = out.t[sz(i)] + two_delta / speed_sum;
  }
  out.u[sz(K - 1)] = out.u[sz(K - 2)];
  out.active[sz(K - 1)] = out.active[sz(K - 2)];
  out.duration = out.t[sz(K - 1)];
}

}  // namespace detail
}  // namespace rpr
