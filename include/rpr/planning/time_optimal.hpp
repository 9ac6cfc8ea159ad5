/// \file time_optimal.hpp
/// \brief The time-optimal motion along a joint path q(s), s in [0, 1], under the model's joint limits and drive
/// ratings: time-optimal path parameterisation by reachability analysis (TOPP-RA; H. Pham and Q.-C. Pham, "A New
/// Approach to Time-Optimal Path Parameterization Based on Reachability Analysis", IEEE T-RO 2018).
///
/// On a grid of K points s_i the state is the squared path speed \f$ x = \dot s^2 \f$, the control the path
/// acceleration \f$ u = \ddot s \f$, and \f$ x_{i+1} = x_i + 2 \Delta_i u_i \f$. Every constraint at a grid point is
/// a set of linear inequalities \f$ a u + b x \le r \f$: the joint velocity and acceleration limits, the motor's peak
/// torque through the lossy gear, the gearbox's peak torque and input speed, the motor's speed and supply voltage.
/// A backward pass computes the controllable sets K_i (the path speeds from which the end is reached), a forward pass
/// takes the largest admissible u at each grid point. With one control per grid point, each step is a two-variable
/// linear programme, solved here exactly without an LP solver: for a given x the constraints are an interval in u,
/// [L(x), U(x)] with L convex and U concave, and the x for which it (with the reach of K_{i+1}) is not empty is an
/// interval whose ends Newton steps on the piecewise-linear L - U find exactly (an empty one is confirmed from every
/// pair of a lower and an upper bound on u).
///
/// What is exact and what is conservative:
/// - joint velocity and acceleration limits, the gearbox's peak torque and the speed limits: exact;
/// - Coulomb friction: exact (its sign along the path is the sign of q'(s));
/// - the motor's peak torque through the gear: the gear's input torque is tau_gear / (n eta) where the motor drives
///   (tau_gear qd >= 0) and eta tau_gear / n where the load drives back; as a function of tau_gear this is convex
///   for qd > 0 and concave for qd < 0. The side of the interval where it is convex (|M_D| <= peak on the side the
///   motor drives) is stated exactly by both branches; the other side by the driven-back branch alone, which is the
///   exact constraint wherever the load drives back (the case where that bound is reached) and a stricter one
///   elsewhere;
/// - viscous friction and the back-EMF term of the voltage bring terms in \f$ \dot s = \sqrt{x} \f$: where the term
///   adds to the bound, \f$ \sqrt{x} \f$ is replaced by its tangent at x_0, \f$ \sqrt{x} \le \sqrt{x_0}/2 +
///   x / (2\sqrt{x_0}) \f$, where it relieves the bound, by \f$ \sqrt{x} \ge \min(x / \sqrt{x_0}, \sqrt{x_0}) \f$
///   (two linear inequalities). Both hold for every x >= 0 and are exact at x = x_0, so every solution is feasible;
///   x_0 starts at the speed limit (or 1) and is set to the solution and solved again (at most TimeOptimalOptions::
///   linearization_rounds times, until a round changes the duration by less than 1e-6 of it; without such terms the
///   rows do not depend on x_0 and one solve is the answer): the previous solution stays feasible, so the result
///   only gets faster;
/// - between the grid points: each step's u meets the constraints at both ends of its segment (grid point i's at
///   (u, x_i), grid point i+1's at (u, x_i + 2 Delta u): the interpolation discretisation of the method, still
///   linear), so that what is left between them is of second order in the grid step; then the motion is sampled at
///   TimeOptimalOptions::dt and every sample checked with the drive checks (DriveCheckAccumulator) and the joint
///   limits. An excess of at most 1e-4 of a limit (parts in 10^5 at the default grid on smooth paths) is taken back
///   by slowing the whole motion uniformly in time by about twice it (TimeOptimalResult::margin_scale); a larger one
///   tightens the failing check's limit (for that drive and that check only) and the whole problem is solved again,
///   until every sample passes. The excess is first estimated from the grid alone (the curvature of each limited
///   quantity along a segment, from second differences of the dynamics along the grid) and the motion slowed by it
///   before the first check, so that the samples are most often checked once;
/// - the checks of the whole cycle (RMS torque, winding temperature, the gearbox's mean cubic torque) are not
///   pointwise: where the pointwise optimum breaks one, it is slowed uniformly in time by the least factor that meets
///   them (TimeOptimalOptions::cycle_checks). Optimal to the grid's resolution are the pointwise limits alone.
///
/// The parts: time_optimal/types.hpp (the options and the result), time_optimal/phase_rows.hpp (the dynamics along
/// the path and the rows), time_optimal/phase_plane.hpp (the backward and forward passes), time_optimal/margins.hpp
/// (the check of every sample, the estimate between the grid points, the slowings), time_optimal/sampling.hpp (the
/// motion in time); this file the parameterisation that runs them.
#pragma once

#include <cmath>
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include "rpr/core/errors.hpp"
#include "rpr/planning/time_optimal/margins.hpp"
#include "rpr/planning/time_optimal/phase_plane.hpp"
#include "rpr/planning/time_optimal/phase_rows.hpp"
#include "rpr/planning/time_optimal/sampling.hpp"
#include "rpr/planning/time_optimal/types.hpp"

namespace rpr {

/// \brief The time-optimal motion along \p path under the joint limits and drive ratings of \p model.
///
/// Reachability analysis on the grid (see the file's description): with \f$ \dot q = q'\dot s \f$ and
/// \f$ \ddot q = q' u + q'' x \f$ the joint-side forces along the path are
/// \f[ \tau(s) = m(s)\,u + c(s)\,x + g(s) + F, \quad m = M q', \quad c = M q'' + C(q, q')\,q', \quad g = G(q), \f]
/// F the friction, and every limit a pair of linear bounds on (u, x). The backward pass
/// \f$ K_i = \{x : \exists u,\ a_i u + b_i x \le r_i,\ x + 2\Delta u \in K_{i+1}\} \f$, the forward pass
/// \f$ u_i = \max\{u : a_i u + b_i x_i \le r_i,\ x_i + 2\Delta u \in K_{i+1}\} \f$; the time between grid points is
/// \f$ 2\Delta / (\sqrt{x_i} + \sqrt{x_{i+1}}) \f$. Optimal to within the grid's resolution, feasible at every sample
/// of sample_time_optimal() at options.dt (margins taken where needed: TimeOptimalResult::limit_factor), and slowed
/// uniformly where a check of the whole cycle needs it (TimeOptimalOptions::cycle_checks).
/// \param model the manipulator with its joint limits and drive ratings.
/// \param path the joint path: any type with `PathPoint evaluate(double s) const`, e.g. CubicSplinePath.
/// \param options the grid, the end speeds, the sampling step of the check.
/// \return the phase plane on the grid and the time law.
/// \throws Error naming the joint, s and the constraint: a path outside a joint's position range, a grid point where
/// the drive cannot hold the arm still (gravity beyond the peak torque), an end speed beyond what the constraints
/// allow, a path along which no motion meets them, or bad options.
template <int N, typename Path>
TimeOptimalResult time_optimal_parameterization(const Model<double, N>& model, const Path& path,
                                                const TimeOptimalOptions& options = {});

/// \brief The most memory time_optimal_parameterization() takes per grid point [bytes], with every constraint stated at
/// every grid point (72 rows of linear bounds, the largest share), the dynamics along the path, the
/// controllable set, the linearisation point and the result's vectors; a grid of K points takes at most K times this
/// (TimeOptimalResult::grid_bytes: what a call took).
inline std::size_t time_optimal_bytes_per_gridpoint();

// ---- implementation ------------------------------------------------------------------------------------------------

namespace detail {

/// The options' checks of time_optimal_parameterization().
inline void check_time_optimal_options(const TimeOptimalOptions& options) {
  if (options.gridpoints < 2)
    throw Error("time-optimal motion: gridpoints must be at least 2, got " + std::to_string(options.gridpoints));
  if (!(options.start_speed >= 0 && std::isfinite(options.start_speed)))
    throw Error("time-optimal motion: start_speed must be finite and >= 0");
  if (!(options.end_speed >= 0 && std::isfinite(options.end_speed)))
    throw Error("time-optimal motion: end_speed must be finite and >= 0");
  if (!(options.dt > 0 && std::isfinite(options.dt))) throw Error("time-optimal motion: dt must be finite and > 0");
  if (options.linearization_rounds < 1) throw Error("time-optimal motion: linearization_rounds must be at least 1");
  if (!(options.dwell >= 0 && std::isfinite(options.dwell)))
    throw Error("time-optimal motion: dwell must be finite and >= 0");
}

}  // namespace detail

template <int N, typename Path>
TimeOptimalResult time_optimal_parameterization(const Model<double, N>& model, const Path& path,
                                                const TimeOptimalOptions& options) {
  detail::check_time_optimal_options(options);
  const int K = options.gridpoints;
  const auto sz = [](int i) { return static_cast<std::size_t>(i); };
  TimeOptimalResult out;
  out.s.resize(sz(K));
  for (int i = 0; i < K; ++i) out.s[sz(i)] = static_cast<double>(i) / static_cast<double>(K - 1);
  out.s[sz(K - 1)] = 1.0;
  out.x.assign(sz(K), 0.0);
  out.u.assign(sz(K), 0.0);
  out.t.assign(sz(K), 0.0);
  out.max_x.assign(sz(K), 0.0);
  out.active.assign(sz(K), ActiveConstraint{});
  for (auto& drive : out.limit_factor) drive.fill(1.0);

  const std::vector<detail::PathStage> stages = detail::path_stages(model, path, out.s);
  detail::PhaseRows rows(K);
  std::vector<detail::XInterval> reach(sz(K));
  std::vector<double> x0(sz(K), 1.0);
  const double x_start = options.start_speed * options.start_speed;
  const double x_end = options.end_speed * options.end_speed;
  const auto at_rest = [&](int i) { return (i == 0 && x_start == 0) || (i == K - 1 && x_end == 0); };

  for (int margin_round = 0;; ++margin_round) {
    // The first linearisation point: the speed cap where there is one, else 1.
    rows.linearized = false;
    rows.clear();
    for (int i = 0; i < K; ++i) {
      detail::build_phase_rows(rows, i, model, stages[sz(i)], 1.0, at_rest(i), out.limit_factor);
      const double cap = rows.x_cap[sz(i)];
      x0[sz(i)] = std::isfinite(cap) && cap > 0 ? cap : 1.0;
    }
    // Without square-root terms the rows do not depend on x0: one solve is the answer. With them, the rounds stop
    // once one changes the duration by less than 1e-6 of it (each round's motion is feasible and no slower).
    const bool linearized = rows.linearized;
    double previous_duration = std::numeric_limits<double>::infinity();
    for (int round = 0; round < (linearized ? options.linearization_rounds : 1); ++round) {
      if (linearized) {
        rows.clear();
        for (int i = 0; i < K; ++i)
          detail::build_phase_rows(rows, i, model, stages[sz(i)], x0[sz(i)], at_rest(i), out.limit_factor);
      }
      detail::solve_phase_plane(rows, out.s, x_start, x_end, reach, out);
      if (previous_duration - out.duration <= 1e-6 * out.duration) break;
      previous_duration = out.duration;
      double x_max = 0;
      for (double x : out.x) x_max = std::max(x_max, x);
      for (int i = 0; i < K; ++i) x0[sz(i)] = std::max(out.x[sz(i)], 1e-9 * x_max + 1e-300);
    }
    // Every sample checked, after slowing by the grid's own estimate of the excess between its points. What is left,
    // if small, is taken back by slowing uniformly; a larger excess (or one the slowing does not remove) tightens the
    // failing limits for the next round.
    out.margin_scale = 1;
    const double estimate = detail::estimated_excess_between_grid_points(model, stages, out, out.limit_factor);
    if (estimate > 0 && estimate <= detail::kSlowingExcess) {
      const double k = 1 + 2 * estimate;
      detail::slow_down(out, k);
      out.margin_scale = k;
    }
    DriveCheckReport report = detail::check_samples(model, out, path, options);
    const detail::PointwiseFailures failures = detail::pointwise_failures(report);
    const bool all_pass = !failures.any || detail::slow_to_pass_samples(model, path, options, failures, report, out);
    if (all_pass) {
      out.margin_rounds = margin_round;
      // Where K_i reaches the cap, some u meets every row of the step there, so grid point i's own rows: the curve is
      // at the cap.
      detail::EnvelopeHint hint;
      for (int i = 0; i < K; ++i)
        out.max_x[sz(i)] = reach[sz(i)].hi >= rows.x_cap[sz(i)]
                               ? rows.x_cap[sz(i)]
                               : detail::feasible_x_interval(detail::point_rows(rows, i), 0, rows.x_cap[sz(i)],
                                                             rows.x_cap_label[sz(i)], &hint, true).hi;
      out.grid_bytes = rows.bytes() + stages.size() * sizeof(detail::PathStage) +
                       reach.size() * sizeof(detail::XInterval) + x0.size() * sizeof(double) +
                       out.s.size() * (5 * sizeof(double) + sizeof(ActiveConstraint));
      if (options.cycle_checks && !report.fits()) detail::slow_to_fit_cycle(model, path, options, report, out);
      return out;
    }
    const std::string failing = detail::tighten_failing_limits(report, out);
    if (margin_round + 1 >= options.max_margin_rounds)
      throw Error("time-optimal motion: the sampled motion still breaks " + failing + " after " +
                  std::to_string(margin_round + 1) + " tightenings of the limits");
  }
}

inline std::size_t time_optimal_bytes_per_gridpoint() {
  return detail::PhaseRows::kMax * sizeof(detail::PhaseRow) + sizeof(std::size_t) + sizeof(int) + sizeof(double) +
         sizeof(ActiveConstraint) + sizeof(char) +
         sizeof(detail::PathStage) + sizeof(detail::XInterval) + sizeof(double) + 5 * sizeof(double) +
         sizeof(ActiveConstraint);
}

}  // namespace rpr
