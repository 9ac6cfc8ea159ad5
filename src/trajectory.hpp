/// \file trajectory.hpp
/// \brief Joint trajectories of the rpr tool: the trajectory CSV (read, written), derivatives of a positions-only
/// trajectory, and the interpolated reference a controller follows between samples.
#pragma once

#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "csv.hpp"
#include "rpr/core/types.hpp"
#include "spline.hpp"

namespace rpr_tool {

/// \brief Sampled joint motion: q [rad, m, rad], qd, qdd at strictly increasing times t [s].
struct Trajectory {
  std::vector<double> t;
  std::vector<rpr::Vector3d> q, qd, qdd;
  /// True if qd and qdd were derived from q (not-a-knot cubic spline), false if they came with the samples.
  bool derived = false;

  std::size_t size() const { return t.size(); }
};

/// The columns of a trajectory CSV: all ten, or the first four.
inline const std::array<const char*, 10>& trajectory_columns() {
  static const std::array<const char*, 10> names{"t", "q1", "q2", "q3", "dq1", "dq2", "dq3", "ddq1", "ddq2", "ddq3"};
  return names;
}

/// \brief Derives qd and qdd from q at the samples: per joint, the not-a-knot cubic spline through the samples,
/// differentiated analytically (exact for a cubic polynomial; 2 samples: a straight line, 3: a parabola).
inline void derive_velocities(Trajectory& traj) {
  traj.qd.assign(traj.size(), rpr::Vector3d::Zero());
  traj.qdd.assign(traj.size(), rpr::Vector3d::Zero());
  for (int j = 0; j < 3; ++j) {
    std::vector<double> y(traj.size());
    for (std::size_t k = 0; k < traj.size(); ++k) y[k] = traj.q[k](j);
    const CubicSpline s(traj.t, y);
    for (std::size_t k = 0; k < traj.size(); ++k) {
      const Point p = s.at_knot(k);
      traj.qd[k](j) = p.yd;
      traj.qdd[k](j) = p.ydd;
    }
  }
  traj.derived = true;
}

/// \brief Reads a trajectory CSV. Header: `t,q1,q2,q3,dq1,dq2,dq3,ddq1,ddq2,ddq3` or `t,q1,q2,q3` (columns in any
/// order; any other column name is an error, so that a misspelling does not pass). At least 2 rows, t strictly
/// increasing. With positions only, velocities and accelerations come from derive_velocities().
inline Trajectory read_trajectory_csv(const std::string& path) {
  const auto& names = trajectory_columns();
  auto check = [&](const CsvTable& table) {
    const std::string where = table.path + ":1: header: ";
    for (const std::string& h : table.header) {
      bool known = false;
      for (const char* n : names) known = known || h == n;
      if (!known)
        throw InputError(where + "unknown column " + csv_detail::quoted(h) +
                         " (expected t,q1,q2,q3,dq1,dq2,dq3,ddq1,ddq2,ddq3 or t,q1,q2,q3)");
    }
    for (int i = 0; i < 4; ++i)
      if (table.column(names[i]) < 0) throw InputError(where + "missing column " + names[i]);
    if (table.header.size() != 4)
      for (int i = 4; i < 10; ++i)
        if (table.column(names[i]) < 0)
          throw InputError(where + "missing column " + names[i] +
                           " (give all of dq1..ddq3, or only t,q1,q2,q3 to have them derived)");
  };
  const CsvTable table = read_csv(path, check);
  if (table.rows.size() < 2) throw InputError(path + ": a trajectory needs at least 2 rows (got 1)");
  int col[10];
  for (int i = 0; i < 10; ++i) col[i] = table.column(names[i]);
  const bool full = table.header.size() == 10;
  Trajectory traj;
  for (std::size_t r = 0; r < table.rows.size(); ++r) {
    const std::vector<double>& row = table.rows[r];
    const double t = row[static_cast<std::size_t>(col[0])];
    if (r > 0 && !(t > traj.t.back()))
      throw InputError(table.where(r) + ": column t: not increasing (" + format_g(t) + " after " +
                       format_g(traj.t.back()) + ")");
    traj.t.push_back(t);
    auto v = [&](int first) {
      return rpr::Vector3d(row[static_cast<std::size_t>(col[first])], row[static_cast<std::size_t>(col[first + 1])],
                           row[static_cast<std::size_t>(col[first + 2])]);
    };
    traj.q.push_back(v(1));
    if (full) {
      traj.qd.push_back(v(4));
      traj.qdd.push_back(v(7));
    }
  }
  if (!full) derive_velocities(traj);
  return traj;
}

/// \brief Writes a trajectory CSV with the full header (through an AtomicOutput the caller commits).
inline void write_trajectory_csv(std::FILE* f, const Trajectory& traj) {
  const auto& names = trajectory_columns();
  CsvWriter w(f, std::vector<std::string>(names.begin(), names.end()));
  for (std::size_t k = 0; k < traj.size(); ++k)
    w.row({traj.t[k], traj.q[k](0), traj.q[k](1), traj.q[k](2), traj.qd[k](0), traj.qd[k](1), traj.qd[k](2),
           traj.qdd[k](0), traj.qdd[k](1), traj.qdd[k](2)});
}

/// \brief A trajectory as a function of time, for a controller that follows it.
///
/// Between samples: if the trajectory came with velocities and accelerations, quintic Hermite interpolation of
/// (q, qd, qdd) per joint (matches all three at every sample; exact for a quintic); if it came with positions only,
/// the same not-a-knot cubic spline that derived its velocities. Before the first sample and after the last the
/// reference holds the end position with zero velocity and acceleration.
class Reference {
 public:
  explicit Reference(const Trajectory& traj) : t0_(traj.t.front()), t1_(traj.t.back()), q0_(traj.q.front()),
                                                q1_(traj.q.back()), cubic_(traj.derived) {
    for (int j = 0; j < 3; ++j) {
      std::vector<double> y(traj.size()), yd(traj.size()), ydd(traj.size());
      for (std::size_t k = 0; k < traj.size(); ++k) {
        y[k] = traj.q[k](j);
        yd[k] = traj.qd[k](j);
        ydd[k] = traj.qdd[k](j);
      }
      if (cubic_)
        spline_[j] = CubicSpline(traj.t, y);
      else
        hermite_[j] = QuinticHermite(traj.t, y, yd, ydd);
    }
  }

  void operator()(double t, rpr::Vector3d& q, rpr::Vector3d& qd, rpr::Vector3d& qdd) const {
    if (t < t0_ || t > t1_) {
      q = t < t0_ ? q0_ : q1_;
      qd.setZero();
      qdd.setZero();
      return;
    }
    for (int j = 0; j < 3; ++j) {
      const Point p = cubic_ ? spline_[j](t) : hermite_[j](t);
      q(j) = p.y;
      qd(j) = p.yd;
      qdd(j) = p.ydd;
    }
  }

 private:
  double t0_, t1_;
  rpr::Vector3d q0_, q1_;
  bool cubic_;
  std::array<CubicSpline, 3> spline_;
  std::array<QuinticHermite, 3> hermite_;
};

}  // namespace rpr_tool
