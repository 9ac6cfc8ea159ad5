/// \file phase_rows.hpp
/// \brief The constraints of the time-optimal parameterisation as rows a u + b x <= r at every grid point, and the
/// dynamics along the path they are formed from (rpr/planning/time_optimal.hpp describes the method).
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include "rpr/algorithm/coriolis.hpp"
#include "rpr/algorithm/friction.hpp"
#include "rpr/algorithm/inverse_dynamics.hpp"
#include "rpr/algorithm/mass_matrix.hpp"
#include "rpr/core/errors.hpp"
#include "rpr/core/format.hpp"
#include "rpr/planning/spline_path.hpp"
#include "rpr/planning/time_optimal/types.hpp"

namespace rpr {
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

/// |w (rotor n^2 I qdd + F + h(tau_gear)) + e sdot| <= limit with the gear's input branches h
/// (rpr/planning/time_optimal.hpp's description): the driving side by both branches where h is convex there, else by
/// the driven-back one.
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

}  // namespace detail
}  // namespace rpr
