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
#pragma once

#include <algorithm>
#include <cstddef>
#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "rpr/algorithm/friction.hpp"
#include "rpr/algorithm/inverse_dynamics.hpp"
#include "rpr/algorithm/mass_matrix.hpp"
#include "rpr/core/errors.hpp"
#include "rpr/core/format.hpp"
#include "rpr/planning/spline_path.hpp"
#include "rpr/sizing/drive_checks.hpp"

namespace rpr {

/// \brief Which constraint limits the motion at a grid point: a joint's (drive's) check, or none.
struct ActiveConstraint {
  int joint = -1;                                 ///< 0, 1, 2; -1: none (the path's end speeds alone)
  DriveCheckKind kind = DriveCheckKind::velocity;  ///< the check (only where joint >= 0)
  /// \brief Whether a constraint is named.
  bool any() const { return joint >= 0; }
  /// \brief "joint 2 acceleration", "joint 1 peak_torque", ... or "end speed".
  std::string name() const;
  /// \brief The same joint and check.
  bool operator==(const ActiveConstraint& o) const { return joint == o.joint && (joint < 0 || kind == o.kind); }
  /// \brief Not the same joint and check.
  bool operator!=(const ActiveConstraint& o) const { return !(*this == o); }
};

/// \brief What the time-optimal parameterisation is asked.
struct TimeOptimalOptions {
  int gridpoints = 1000;     ///< K, the grid points on s in [0, 1] (>= 2)
  double start_speed = 0;    ///< the path speed \f$ \dot s \f$ at s = 0 [1/s]; 0: from rest
  double end_speed = 0;      ///< the path speed at s = 1 [1/s]; 0: to rest
  int linearization_rounds = 6;  ///< at most this many solves with the square-root terms linearised at the last (>= 1)
  double dt = 1e-3;          ///< the step at which the motion is sampled and every sample checked [s]
  int max_margin_rounds = 40;  ///< how often limits may be tightened before giving up
  /// Also meet the checks of the whole cycle (RMS torque, winding temperature, the gearbox's mean cubic torque):
  /// where the pointwise optimum breaks one, the motion is slowed uniformly in time (x / k^2, u / k^2, t k) by the
  /// least factor k (to 0.1 %) for which every check passes. That is the time-optimal profile slowed, not the fastest
  /// motion that meets the cycle's checks.
  bool cycle_checks = true;
  double dwell = 0;  ///< seconds at rest at the end, counted in the cycle's checks (>= 0)
};

/// \brief The time-optimal motion along a path: the phase plane on the grid, the time law and where which constraint
/// is active.
struct TimeOptimalResult {
  std::vector<double> s;  ///< the grid s_i = i / (K - 1)
  std::vector<double> x;  ///< the squared path speed \f$ \dot s^2 \f$ at s_i [1/s^2]
  std::vector<double> u;  ///< the path acceleration \f$ \ddot s \f$ on [s_i, s_{i+1}] [1/s^2] (the last repeats)
  std::vector<double> t;  ///< the time at s_i [s]
  /// The maximum-velocity curve: the largest x at s_i for which some u meets the constraints there [1/s^2]
  /// (infinite where nothing bounds the speed).
  std::vector<double> max_x;
  std::vector<ActiveConstraint> active;  ///< the constraint that sets u_i (accelerating or braking for one ahead)
  double duration = 0;                   ///< t at s = 1 [s]
  /// Per drive and check (indexed by DriveCheckKind), the factor its limit was tightened by so that every sample
  /// passes (1: not tightened).
  std::array<std::array<double, 12>, 3> limit_factor{};
  int margin_rounds = 0;  ///< how many times limits were tightened
  /// The factor the pointwise optimum was slowed by so that the cycle's checks pass (1: not slowed); the grid's x, u
  /// and t are those of the slowed motion.
  double time_scale = 1;
  /// The cycle check that made the slowing necessary (joint < 0: none).
  ActiveConstraint cycle_limit;
  /// The factor the solution was slowed by uniformly in time (x / k^2, u / k^2, t k) so that every sample meets the
  /// pointwise limits where the interpolation between grid points breaks them by a little (1: not slowed); the
  /// grid's x, u and t are those of the slowed motion.
  double margin_scale = 1;
  /// The memory the grid took [bytes]: the rows of the linear bounds (the largest part), the dynamics along the path,
  /// the controllable sets, the linearisation points and the vectors here.
  std::size_t grid_bytes = 0;
};

/// \brief A sampled motion: times and joint positions, velocities and accelerations.
struct SampledMotion {
  std::vector<double> t;                ///< [s]
  std::vector<Vector3d> q, qd, qdd;     ///< joint positions, velocities, accelerations
};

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

/// \brief The motion of \p result sampled every \p dt from t = 0, the last sample at the duration.
///
/// On [t_i, t_{i+1}] the path acceleration is u_i, so with \f$ \tau = t - t_i \f$
/// \f[ s = s_i + \sqrt{x_i}\,\tau + u_i \tau^2 / 2, \quad \dot s = \sqrt{x_i} + u_i \tau, \quad
///     \dot q = q'(s)\,\dot s, \quad \ddot q = q'(s)\,u_i + q''(s)\,\dot s^2. \f]
/// \param result the time-optimal parameterisation.
/// \param path the path it was computed on.
/// \param dt the time step [s], > 0.
/// \return times, positions, velocities, accelerations.
/// \throws Error for a dt that is not finite and > 0, or that gives more than 10^8 samples.
template <typename Path>
SampledMotion sample_time_optimal(const TimeOptimalResult& result, const Path& path, double dt);

/// \brief The samples of sample_time_optimal() handed one at a time to \p f, in constant memory (computed, not held):
/// the same times and the same values.
/// \param result the time-optimal parameterisation.
/// \param path the path it was computed on.
/// \param dt the time step [s], > 0.
/// \param f called as f(double t, const Vector3d& q, const Vector3d& qd, const Vector3d& qdd) for each sample.
/// \throws Error for a dt that is not finite and > 0.
template <typename Path, typename F>
void for_each_time_optimal_sample(const TimeOptimalResult& result, const Path& path, double dt, F&& f);

/// \brief The parts of the path on which the same constraint is active: [s_begin, s_end] and the constraint.
struct ActiveInterval {
  double s_begin = 0, s_end = 0;  ///< the part of the path
  ActiveConstraint constraint;    ///< what limits the motion there
};

/// \brief The grid's active constraints merged into intervals of s (for a report).
/// \param result the time-optimal parameterisation.
/// \return the intervals in order along the path.
inline std::vector<ActiveInterval> active_intervals(const TimeOptimalResult& result);

/// \brief The most memory time_optimal_parameterization() takes per grid point [bytes], with every constraint stated at
/// every grid point (72 rows of linear bounds, the largest share), the dynamics along the path, the
/// controllable set, the linearisation point and the result's vectors; a grid of K points takes at most K times this
/// (TimeOptimalResult::grid_bytes: what a call took).
inline std::size_t time_optimal_bytes_per_gridpoint();

// ---- implementation ------------------------------------------------------------------------------------------------

namespace detail {

/// One linear bound a u + b x <= r at a grid point, and what it stands for.
struct PhaseRow {
  double a = 0, b = 0, r = 0;
  ActiveConstraint label;
};

/// The dynamics along the path at one grid point (constant data: computed once per call).
struct PathStage {
  PathPoint p;
  Vector3d gear_u, gear_x, gear_0;  ///< tau_gear = gear_u u + gear_x x + gear_0
  Vector3d rotor_u, rotor_x;        ///< the rotor's n^2 I_rho qdd = rotor_u u + rotor_x x
  Vector3d viscous_sdot;            ///< the viscous friction n^2 b q' (times sdot)
  Vector3d coulomb_moving;          ///< |n| tau_c sgn(q')
};

/// The rows of every grid point, one after the other (grid point i's from begin[i], count[i] of them): built in the
/// order of the grid after clear(), their storage kept from round to round.
struct PhaseRows {
  /// The most rows a grid point can have: per joint 2 for the acceleration, 2 for the gearbox's torque and 10 each
  /// for the motor's torque and its voltage (5 bounds, each up to 2 rows where a square-root term relieves it).
  static constexpr int kMax = 72;
  std::vector<PhaseRow> rows;
  std::vector<std::size_t> begin;
  std::vector<int> count;
  std::vector<double> x_cap;
  std::vector<ActiveConstraint> x_cap_label;
  /// Whether every row of the grid point has r >= 0 (then x = 0 with u = 0 meets them all).
  std::vector<char> r_nonnegative;
  /// Whether a row has a square-root term, and so depends on the linearisation point.
  bool linearized = false;
  /// Whether every row added since start() has r >= 0.
  bool open_r_nonnegative = true;
  explicit PhaseRows(int k)
      : begin(static_cast<std::size_t>(k), 0), count(static_cast<std::size_t>(k), 0),
        x_cap(static_cast<std::size_t>(k)), x_cap_label(static_cast<std::size_t>(k)),
        r_nonnegative(static_cast<std::size_t>(k), 1) {
    rows.reserve(static_cast<std::size_t>(k) * 16);
  }
  void clear() { rows.clear(); }
  const PhaseRow* at(int i) const { return rows.data() + begin[static_cast<std::size_t>(i)]; }
  /// Starts grid point i's rows (after those of i - 1): add() appends to them, finish() counts them.
  void start(int i) {
    begin[static_cast<std::size_t>(i)] = rows.size();
    open_r_nonnegative = true;
  }
  void add(double a, double b, double r, const ActiveConstraint& label) {
    // Rows that cannot bind (0 <= r) are dropped; a row 0 <= r < 0 is kept: it makes the point infeasible.
    if (a == 0 && b == 0 && r >= 0) return;
    rows.push_back(PhaseRow{a, b, r, label});
    open_r_nonnegative = open_r_nonnegative && r >= 0;
  }
  void finish(int i) {
    count[static_cast<std::size_t>(i)] = static_cast<int>(rows.size() - begin[static_cast<std::size_t>(i)]);
    r_nonnegative[static_cast<std::size_t>(i)] = open_r_nonnegative;
  }
  /// The memory held [bytes].
  std::size_t bytes() const {
    return rows.capacity() * sizeof(PhaseRow) +
           begin.size() * (sizeof(std::size_t) + sizeof(int) + sizeof(double) + sizeof(ActiveConstraint) +
                           sizeof(char));
  }
};

/// a u + b x + c + v sqrt(x) <= U, with sqrt(x) bounded linearly about x0 so that the rows imply the bound.
inline void add_upper_bound(PhaseRows& rows, double a, double b, double c, double v, double U, double x0,
                            const ActiveConstraint& label) {
  if (v == 0) {  // no term in sdot: the row as it stands
    rows.add(a, b, U - c, label);
    return;
  }
  rows.linearized = true;
  const double r0 = std::sqrt(x0);
  if (v > 0) {  // sqrt(x) <= sqrt(x0)/2 + x / (2 sqrt(x0)): the tangent
    rows.add(a, b + v / (2 * r0), U - c - v * r0 / 2, label);
  } else {  // sqrt(x) >= min(x / sqrt(x0), sqrt(x0))
    rows.add(a, b + v / r0, U - c, label);
    rows.add(a, b, U - c - v * r0, label);
  }
}

/// L <= a u + b x + c + v sqrt(x) <= U.
inline void add_two_sided_bound(PhaseRows& rows, double a, double b, double c, double v, double L, double U,
                                double x0, const ActiveConstraint& label) {
  add_upper_bound(rows, a, b, c, v, U, x0, label);
  add_upper_bound(rows, -a, -b, -c, -v, -L, x0, label);
}

/// |w (rotor n^2 I qdd + F + h(tau_gear)) + e sdot| <= limit with the gear's input branches h (the file's
/// description): the driving side by both branches where h is convex there, else by the driven-back one.
inline void add_motor_bound(PhaseRows& rows, const PathStage& st, int j, double eta, double extra_sdot,
                            double limit, double x0, bool at_rest, const ActiveConstraint& label) {
  const double dq = st.p.dq(j);
  const double drive = 1 / eta, back = eta;
  const double c = st.coulomb_moving(j);
  // sign (rotor_u u + rotor_x x + friction + k tau_gear) + sign v sdot <= limit, k the branch.
  struct Side {
    double sign, k, coulomb;
  };
  Side sides[5];
  int n = 0;
  // Without losses (eta = 1) both branches are one line: stated once.
  const bool lossy = drive != back;
  if (dq > 0) {
    sides[n++] = Side{1, drive, c};
    if (lossy) sides[n++] = Side{1, back, c};
    sides[n++] = Side{-1, back, c};
  } else if (dq < 0) {
    sides[n++] = Side{1, back, c};
    sides[n++] = Side{-1, drive, c};
    if (lossy) sides[n++] = Side{-1, back, c};
  } else {
    sides[n++] = Side{1, drive, c};
    sides[n++] = Side{-1, drive, c};
  }
  if (at_rest) {  // at x = 0 the joint stands: no Coulomb friction, the motor drives
    sides[n++] = Side{1, drive, 0.0};
    sides[n++] = Side{-1, drive, 0.0};
  }
  const double ru = st.rotor_u(j), rx = st.rotor_x(j), gu = st.gear_u(j), gx = st.gear_x(j), g0 = st.gear_0(j);
  const double v = st.viscous_sdot(j) + extra_sdot;
  for (int k = 0; k < n; ++k) {
    const Side& e = sides[k];
    add_upper_bound(rows, e.sign * (ru + e.k * gu), e.sign * (rx + e.k * gx), e.sign * (e.coulomb + e.k * g0),
                    e.sign * v, limit, x0, label);
  }
}

inline void cap_x(PhaseRows& rows, int i, double cap, const ActiveConstraint& label) {
  if (cap < rows.x_cap[static_cast<std::size_t>(i)]) {
    rows.x_cap[static_cast<std::size_t>(i)] = cap;
    rows.x_cap_label[static_cast<std::size_t>(i)] = label;
  }
}

/// The speed limit |k q'| sdot <= limit as a cap on x.
inline void cap_speed(PhaseRows& rows, int i, double k_dq, double limit, const ActiveConstraint& label) {
  const double a = std::abs(k_dq);
  if (a > 0 && std::isfinite(limit)) cap_x(rows, i, (limit / a) * (limit / a), label);
}

/// The rows of grid point i for the linearisation point x0 and the tightening factors.
template <int N>
void build_phase_rows(PhaseRows& rows, int i, const Model<double, N>& model, const PathStage& st, double x0,
                      bool at_rest, const std::array<std::array<double, 12>, 3>& factor) {
  rows.start(i);
  rows.x_cap[static_cast<std::size_t>(i)] = std::numeric_limits<double>::infinity();
  rows.x_cap_label[static_cast<std::size_t>(i)] = ActiveConstraint{};
  const auto& p = model.parameters();
  for (int j = 0; j < 3; ++j) {
    const auto label = [j](DriveCheckKind k) { return ActiveConstraint{j, k}; };
    const auto f = [&](DriveCheckKind k) { return factor[static_cast<std::size_t>(j)][static_cast<std::size_t>(k)]; };
    const JointLimit& lim = p.limits[static_cast<std::size_t>(j)];
    const auto& d = p.drives[static_cast<std::size_t>(j)];
    const double n = d.gear_ratio, dq = st.p.dq(j), ddq = st.p.ddq(j);
    if (std::isfinite(lim.acceleration)) {
      const double A = lim.acceleration * f(DriveCheckKind::acceleration);
      add_two_sided_bound(rows, dq, ddq, 0, 0, -A, A, x0, label(DriveCheckKind::acceleration));
    }
    cap_speed(rows, i, dq, lim.velocity * f(DriveCheckKind::velocity), label(DriveCheckKind::velocity));
    if (d.motor.max_speed)
      cap_speed(rows, i, n * dq, *d.motor.max_speed * f(DriveCheckKind::max_speed), label(DriveCheckKind::max_speed));
    if (d.gearbox.max_input_speed)
      cap_speed(rows, i, n * dq, *d.gearbox.max_input_speed * f(DriveCheckKind::gearbox_input_speed),
                label(DriveCheckKind::gearbox_input_speed));
    if (d.gearbox.peak_torque) {
      const double P = *d.gearbox.peak_torque * f(DriveCheckKind::gearbox_peak_torque);
      add_two_sided_bound(rows, st.gear_u(j), st.gear_x(j), st.gear_0(j), 0, -P, P, x0,
                          label(DriveCheckKind::gearbox_peak_torque));
    }
    // |M_D| <= peak  <=>  |n M_D| = |rotor qdd + F + h(tau_gear)| <= peak |n|.
    if (d.motor.peak_torque)
      add_motor_bound(rows, st, j, d.efficiency, 0.0, *d.motor.peak_torque * f(DriveCheckKind::peak_torque) *
                      std::abs(n), x0, at_rest, label(DriveCheckKind::peak_torque));
    // |R M_D / k_t + k_t n qd| <= U  <=>  |n M_D + (k_t^2 n^2 / R) q' sdot| <= U |n| k_t / R.
    if (d.motor.supply_voltage && d.motor.torque_constant && d.motor.resistance) {
      const double kt = *d.motor.torque_constant, R = *d.motor.resistance;
      const double U = *d.motor.supply_voltage * f(DriveCheckKind::voltage);
      if (R > 0)
        add_motor_bound(rows, st, j, d.efficiency, kt * kt * n * n * dq / R, U * std::abs(n) * kt / R, x0,
                        at_rest, label(DriveCheckKind::voltage));
      else
        cap_speed(rows, i, kt * n * dq, U, label(DriveCheckKind::voltage));
    }
  }
  rows.finish(i);
}

/// An interval of x and the constraint that sets its upper end.
struct XInterval {
  double lo = 0, hi = 0;
  ActiveConstraint hi_label;
  bool empty() const { return !(lo <= hi); }
};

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
      // al - bl x <= ap - bp x  <=>  (bp - bl) x <= ap - al; the braking row names the bound.
      const double rhs = ap - al;
      const bool braking_named = rows[l].label.any() || !rows[p].label.any();
      lower_end(bp - bl, rhs + 1e-14 * (std::abs(ap) + std::abs(al)), braking_named ? rows[l].label : rows[p].label);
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
  double lower_at_zero = 0, upper_at_zero = 0;  ///< L(0) and U(0), taken as the lines come

  /// Starts a set of rows on x in [lo, hi], hi named by \p hi_label.
  void start(double lo, double hi, const ActiveConstraint& hi_label) {
    n_lower = n_upper = 0;
    bounds = XInterval{lo, hi, hi_label};
    lower_at_zero = -std::numeric_limits<double>::infinity();
    upper_at_zero = std::numeric_limits<double>::infinity();
  }

  /// The row a u + b x <= r of id \p id (\p label must outlive the envelope's use).
  void add(double a, double b, double r, const ActiveConstraint* label, int id) {
    if (a > 0) {
      const double inv_a = 1 / a;
      upper[n_upper++] = Line{r * inv_a, b * inv_a, label, id};
      upper_at_zero = std::min(upper_at_zero, r * inv_a);
    } else if (a < 0) {
      const double inv_a = 1 / a;
      lower[n_lower++] = Line{r * inv_a, b * inv_a, label, id};
      lower_at_zero = std::max(lower_at_zero, r * inv_a);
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
      const bool braking_named = lower[il].label->any() || !upper[ip].label->any();
      out.hi_label = braking_named ? *lower[il].label : *upper[ip].label;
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
  // The lower end: from lo rightwards; at lo = 0 the first step's g is known from the lines' values there.
  if (upper_end_only) return out;
  if (out.lo == 0 &&
      lower_at_zero - upper_at_zero <= 1e-13 * (1 + std::abs(lower_at_zero) + std::abs(upper_at_zero)))
    return out;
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
      const bool braking_named = l.label.any() || !p.label.any();
      out.hi_label = braking_named ? l.label : p.label;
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

inline std::string s_text(double s) { return "s = " + detail::format_number(s); }

/// The path's dynamics at the grid points, and the checks that do not depend on the motion: the position range and
/// holding still.
template <int N, typename Path>
std::vector<PathStage> path_stages(const Model<double, N>& model, const Path& path, const std::vector<double>& s) {
  std::vector<PathStage> stages(s.size());
  const auto& k = model.coefficients();
  const auto& prm = model.parameters();
  for (std::size_t i = 0; i < s.size(); ++i) {
    PathStage& st = stages[i];
    st.p = path.evaluate(s[i]);
    if (!(st.p.q.allFinite() && st.p.dq.allFinite() && st.p.ddq.allFinite()))
      throw Error("time-optimal motion: the path is not finite at " + s_text(s[i]));
    for (int j = 0; j < 3; ++j) {
      const JointLimit& lim = prm.limits[static_cast<std::size_t>(j)];
      if (st.p.q(j) < lim.lower || st.p.q(j) > lim.upper)
        throw Error("time-optimal motion: joint " + std::to_string(j + 1) + " leaves its position range [" +
                    detail::format_number(lim.lower) + ", " + detail::format_number(lim.upper) + "] at " +
                    s_text(s[i]) +
                    " (q = " + detail::format_number(st.p.q(j)) + ")");
    }
    // tau = M (q' u + q'' x) + C(q, q') q' x + G: M and G from one evaluation at rest (friction is 0 there), the
    // Coriolis and centrifugal terms from M's entries (the evaluation inverse_dynamics() makes).
    const MassAndBias<double> rest = mass_and_bias(model, st.p.q, Vector3d::Zero().eval(), FrictionSign::exact);
    const Vector3d& g = rest.bias;
    const Vector3d m_full = mass_matrix_times<N>(rest.mass, st.p.dq);
    const Vector3d c_full =
        mass_matrix_times<N>(rest.mass, st.p.ddq) + coriolis_vector<N>(rest.mass, st.p.dq);
    st.rotor_u = k.rotor.cwiseProduct(st.p.dq);
    st.rotor_x = k.rotor.cwiseProduct(st.p.ddq);
    st.gear_u = m_full - st.rotor_u;
    st.gear_x = c_full - st.rotor_x;
    st.gear_0 = g;
    st.viscous_sdot = k.viscous.cwiseProduct(st.p.dq);
    for (int j = 0; j < 3; ++j) st.coulomb_moving(j) = k.coulomb(j) * detail::signum(st.p.dq(j));
    for (int j = 0; j < 3; ++j) {  // holding still at s: the motor drives the gravity load through the gear
      const auto& d = prm.drives[static_cast<std::size_t>(j)];
      const double hold = std::abs(g(j)) / (std::abs(d.gear_ratio) * d.efficiency);
      if (d.motor.peak_torque && hold > *d.motor.peak_torque)
        throw Error("time-optimal motion: joint " + std::to_string(j + 1) + " at " + s_text(s[i]) +
                    ": gravity alone needs a motor torque of " + detail::format_number(hold) +
                    " N m, beyond peak_torque " +
                    detail::format_number(*d.motor.peak_torque) + " N m: the drive cannot hold the arm still there");
      if (d.gearbox.peak_torque && std::abs(g(j)) > *d.gearbox.peak_torque)
        throw Error("time-optimal motion: joint " + std::to_string(j + 1) + " at " + s_text(s[i]) +
                    ": gravity alone puts " + detail::format_number(std::abs(g(j))) +
                    " through the gear, beyond gearbox_peak_torque " + detail::format_number(*d.gearbox.peak_torque) +
                    ": the drive cannot hold the arm still there");
    }
  }
  return stages;
}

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

}  // namespace detail

inline std::string ActiveConstraint::name() const {
  if (joint < 0) return "end speed";
  return "joint " + std::to_string(joint + 1) + " " + check_name(kind);
}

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

template <typename Path>
SampledMotion sample_time_optimal(const TimeOptimalResult& result, const Path& path, double dt) {
  if (!(dt > 0 && std::isfinite(dt))) throw Error("time-optimal motion: the sampling step dt must be finite and > 0");
  if (!(result.duration / dt <= 1e8))  // the samples are held: about 80 bytes each
    throw Error("time-optimal motion: dt = " + detail::format_number(dt) + " s gives more than 10^8 samples over " +
                detail::format_number(result.duration) + " s");
  SampledMotion m;
  const std::size_t count = static_cast<std::size_t>(std::floor(result.duration / dt * (1 - 1e-12))) + 2;
  m.t.reserve(count);
  m.q.reserve(count);
  m.qd.reserve(count);
  m.qdd.reserve(count);
  for_each_time_optimal_sample(result, path, dt,
                               [&m](double t, const Vector3d& q, const Vector3d& qd, const Vector3d& qdd) {
                                 m.t.push_back(t);
                                 m.q.push_back(q);
                                 m.qd.push_back(qd);
                                 m.qdd.push_back(qdd);
                               });
  return m;
}

template <typename Path, typename F>
void for_each_time_optimal_sample(const TimeOptimalResult& result, const Path& path, double dt, F&& f) {
  if (!(dt > 0 && std::isfinite(dt))) throw Error("time-optimal motion: the sampling step dt must be finite and > 0");
  const std::size_t K = result.s.size();
  if (K < 2 || result.x.size() != K || result.t.size() != K)
    throw Error("time-optimal motion: the result to sample has " + std::to_string(K) +
                " grid points (at least 2, with x and t for each)");
  const double T = result.duration;
  // The segment the sample is on: its control u, which joins the grid's x exactly, and sdot at its start.
  std::size_t i = 0;
  const auto control = [&result](std::size_t m) {
    return (result.x[m + 1] - result.x[m]) / (2 * (result.s[m + 1] - result.s[m]));
  };
  double u = control(0), v0 = std::sqrt(result.x[0]);
  for (std::size_t k = 0;; ++k) {
    double t = static_cast<double>(k) * dt;
    const bool last = t >= T * (1 - 1e-12);
    if (last) t = T;
    if (i + 2 < K && t >= result.t[i + 1]) {
      do ++i;
      while (i + 2 < K && t >= result.t[i + 1]);
      u = control(i);
      v0 = std::sqrt(result.x[i]);
    }
    const double tau = t - result.t[i];
    const double s = last ? result.s[K - 1]
                          : std::min(std::max(result.s[i] + v0 * tau + u * tau * tau / 2, result.s[i]),
                                     result.s[i + 1]);
    const double sdot = last ? std::sqrt(result.x[K - 1]) : std::max(0.0, v0 + u * tau);
    const PathPoint p = path.evaluate(s);
    const Vector3d qd = p.dq * sdot;
    const Vector3d qdd = p.dq * u + p.ddq * (sdot * sdot);
    f(t, p.q, qd, qdd);
    if (last) break;
  }
}

inline std::vector<ActiveInterval> active_intervals(const TimeOptimalResult& result) {
  std::vector<ActiveInterval> out;
  for (std::size_t i = 0; i + 1 < result.s.size(); ++i) {
    if (out.empty() || out.back().constraint != result.active[i])
      out.push_back(ActiveInterval{result.s[i], result.s[i + 1], result.active[i]});
    else
      out.back().s_end = result.s[i + 1];
  }
  return out;
}

inline std::size_t time_optimal_bytes_per_gridpoint() {
  return detail::PhaseRows::kMax * sizeof(detail::PhaseRow) + sizeof(std::size_t) + sizeof(int) + sizeof(double) +
         sizeof(ActiveConstraint) + sizeof(char) +
         sizeof(detail::PathStage) + sizeof(detail::XInterval) + sizeof(double) + 5 * sizeof(double) +
         sizeof(ActiveConstraint);
}

}  // namespace rpr
