/// \file holding.hpp
/// \brief The static holding check: the largest gravity torque each drive must hold at rest anywhere inside the
/// joint limits, against its motor's rated torque.
#pragma once

#include <array>
#include <cmath>
#include <optional>
#include <vector>

#include "rpr/algorithm/gravity.hpp"
#include "rpr/core/errors.hpp"
#include "rpr/sizing/drive_checks.hpp"

namespace rpr {

/// \brief How finely the positions are searched.
struct HoldingCheckOptions {
  /// Grid points per joint over its range (>= 2); the best point of the grid is then refined.
  int grid_points = 25;
  /// The refinement stops when its step is below this fraction of each joint's range (> 0).
  double tolerance = 1e-10;
};

/// \brief The holding load of one drive.
struct HoldingLoad {
  /// Whether the largest gravity torque is bounded over the ranges: not when it grows with the slide and the slide
  /// has no position range (scheme 3 on a tilted base); then the other members are 0 and there is no check.
  bool bounded = true;
  double joint_torque = 0;              ///< max over the positions of |G_j(q)|, joint side [N m or N]
  Vector3d position{Vector3d::Zero()};  ///< a q where it occurs
  double motor_torque = 0;              ///< |G_j| / (|n_j| eta_j): holding, the motor drives the load [N m]
  std::optional<DriveCheck> check;      ///< motor_torque vs motor.rated_torque (kind holding_torque), if rated
};

/// \brief The largest motor torque each drive needs to hold the arm at rest, over the positions inside the joint
/// limits.
///
/// \f[ \max_{q \in Q} |G_j(q)|, \qquad M_{jD} = \frac{\max |G_j|}{|n_j|\,\eta_j} \le M_{j,rated} \f]
/// At rest tau qd = 0 counts as the motor driving the load (docs/tool.md, "Definitions"). Q is the box of the
/// position ranges; a revolute joint without one ranges over a full turn [-pi, pi] (G is 2 pi periodic), the slide
/// without one over the values where G does not depend on it (where it does, HoldingLoad::bounded is false). The
/// search: a grid of options.grid_points per joint, then a compass search from every local maximum of the grid with the
/// step halved down to options.tolerance times each range, inside the box. The check (DriveCheckKind::holding_torque)
/// is made where the motor's rated torque is given: holding is continuous duty.
///
/// Non-finite input: the model's parameters are finite (Model validates them); the options are checked.
/// \param model the manipulator with its joint limits and drives.
/// \param options the grid and the refinement.
/// \throws ParameterError if options.grid_points < 2 or options.tolerance is not a finite number > 0.
template <int N>
std::array<HoldingLoad, 3> holding_loads(const Model<double, N>& model, const HoldingCheckOptions& options = {});

// ---- implementation ------------------------------------------------------------------------------------------------

namespace detail {

/// \brief The box of positions the holding search covers (holding_loads()), the grid of |G(q)| over it, and the
/// search for each joint's largest |G_j| from the grid's local maxima.
template <int N> class HoldingGrid {
 public:
  /// \brief The grid of \p points per joint over the box of \p model's ranges (the slide without a range: one value).
  HoldingGrid(const Model<double, N>& model, int points) : model_(model), points_(points) {
    const JointLimits& limits = model.parameters().limits;
    for (int j = 0; j < 3; ++j) {
      const JointLimit& l = limits[static_cast<std::size_t>(j)];
      if (l.has_position_range()) {
        lower_(j) = l.lower;
        upper_(j) = l.upper;
      } else if (j == 1) {
        lower_(j) = upper_(j) = std::isfinite(l.lower) ? l.lower : (std::isfinite(l.upper) ? l.upper : 0.0);
      } else {
        lower_(j) = -kPi;
        upper_(j) = kPi;
      }
    }
    slide_ranged_ = limits[1].has_position_range();
    slide_points_ = slide_ranged_ ? points : 1;
    fill();
  }

  /// \brief Whether G_j changes with q2 while the slide has no range (G_j is then unbounded over the positions).
  bool grows_with_slide(int j) const { return grows_with_slide_[static_cast<std::size_t>(j)]; }

  /// \brief The largest |G_j| over the box and a q where it occurs: a compass search from every local maximum of the
  /// grid (the largest grid value may sit at a corner of the box while the true maximum is a peak inside it), the step
  /// halved down to \p tolerance times each range.
  double largest(int j, double tolerance, Vector3d& q) const {
    double value = -1.0;
    q = Vector3d::Zero();
    for (int a = 0; a < points_; ++a)
      for (int b = 0; b < slide_points_; ++b)
        for (int c = 0; c < points_; ++c) {
          if (!is_local_max(j, a, b, c)) continue;
          Vector3d found;
          const double refined = refine(j, grid_q(a, b, c), grid_[index(a, b, c)](j), tolerance, found);
          if (refined > value) {
            value = refined;
            q = found;
          }
        }
    return value;
  }

 private:
  double at(int j, int i) const {
    return lower_(j) + (upper_(j) - lower_(j)) * static_cast<double>(i) / static_cast<double>(points_ - 1);
  }
  std::size_t index(int a, int b, int c) const {
    return (static_cast<std::size_t>(a) * static_cast<std::size_t>(slide_points_) + static_cast<std::size_t>(b)) *
               static_cast<std::size_t>(points_) +
           static_cast<std::size_t>(c);
  }
  Vector3d grid_q(int a, int b, int c) const {
    return Vector3d(at(0, a), slide_ranged_ ? at(1, b) : lower_(1), at(2, c));
  }

  /// The grid of |G|; without a slide range, whether G_j changes with q2 (G is affine in q2: one step of 1 m tells).
  void fill() {
    grid_.resize(index(points_ - 1, slide_points_ - 1, points_ - 1) + 1);
    for (int a = 0; a < points_; ++a)
      for (int b = 0; b < slide_points_; ++b)
        for (int c = 0; c < points_; ++c) {
          const Vector3d q = grid_q(a, b, c);
          const Vector3d G = gravity_torque(model_, q);
          if (!slide_ranged_) {
            const Vector3d moved = gravity_torque(model_, Vector3d(q(0), q(1) + 1.0, q(2)));
            for (int j = 0; j < 3; ++j)
              if (std::abs(moved(j) - G(j)) > 1e-9 * (1.0 + std::abs(G(j))))
                grows_with_slide_[static_cast<std::size_t>(j)] = true;
          }
          grid_[index(a, b, c)] = G.cwiseAbs();
        }
  }

  /// Whether grid point (a, b, c) is a local maximum of |G_j| among its neighbours; ties go to the lowest index, so
  /// that a plateau is refined once.
  bool is_local_max(int j, int a, int b, int c) const {
    const double v = grid_[index(a, b, c)](j);
    for (int da = -1; da <= 1; ++da)
      for (int db = -1; db <= 1; ++db)
        for (int dc = -1; dc <= 1; ++dc) {
          const int na = a + da, nb = b + db, nc = c + dc;
          if ((da == 0 && db == 0 && dc == 0) || na < 0 || nb < 0 || nc < 0 || na >= points_ ||
              nb >= slide_points_ || nc >= points_)
            continue;
          const double w = grid_[index(na, nb, nc)](j);
          const bool earlier = index(na, nb, nc) < index(a, b, c);
          if (!(earlier ? v > w : v >= w)) return false;
        }
    return true;
  }

  /// Compass search for the largest |G_j| from q (where it is \p value), inside the box, the step halved down to the
  /// tolerance.
  double refine(int j, Vector3d q, double value, double tolerance, Vector3d& best_q) const {
    Vector3d step = (upper_ - lower_) / static_cast<double>(points_ - 1);
    const Vector3d stop = tolerance * (upper_ - lower_);
    while ((step.array() > stop.array()).any()) {
      bool moved = false;
      for (int k = 0; k < 3; ++k) {
        if (!(step(k) > stop(k))) continue;
        for (double sign : {1.0, -1.0}) {
          Vector3d trial = q;
          trial(k) = std::min(std::max(q(k) + sign * step(k), lower_(k)), upper_(k));
          const double v = std::abs(gravity_torque(model_, trial)(j));
          if (v > value) {
            value = v;
            q = trial;
            moved = true;
          }
        }
      }
      if (!moved) step *= 0.5;
    }
    best_q = q;
    return value;
  }

  const Model<double, N>& model_;
  int points_, slide_points_ = 1;
  bool slide_ranged_ = false;
  Vector3d lower_, upper_;
  std::vector<Vector3d> grid_;
  std::array<bool, 3> grows_with_slide_{false, false, false};
};

}  // namespace detail

template <int N>
std::array<HoldingLoad, 3> holding_loads(const Model<double, N>& model, const HoldingCheckOptions& options) {
  if (options.grid_points < 2)
    throw ParameterError("grid_points", "must be >= 2 (got " + std::to_string(options.grid_points) + ")");
  if (!(std::isfinite(options.tolerance) && options.tolerance > 0))
    throw ParameterError("tolerance",
                         "must be a finite number > 0 (got " + detail::format_number(options.tolerance) + ")");
  const detail::HoldingGrid<N> grid(model, options.grid_points);
  std::array<HoldingLoad, 3> out{};
  for (int j = 0; j < 3; ++j) {
    const std::size_t jj = static_cast<std::size_t>(j);
    HoldingLoad& h = out[jj];
    if (grid.grows_with_slide(j)) {
      h.bounded = false;
      continue;
    }
    const Drive<double>& d = model.parameters().drives[jj];
    h.joint_torque = grid.largest(j, options.tolerance, h.position);
    h.motor_torque = h.joint_torque / (std::abs(d.gear_ratio) * d.efficiency);
    if (d.motor.rated_torque) {
      const double limit = *d.motor.rated_torque;
      h.check = DriveCheck{DriveCheckKind::holding_torque,   h.motor_torque,          limit,
                           (limit - h.motor_torque) / limit, h.motor_torque <= limit, std::nullopt};
    }
  }
  return out;
}

}  // namespace rpr
