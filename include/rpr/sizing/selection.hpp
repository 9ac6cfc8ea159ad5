/// \file selection.hpp
/// \brief Which drives to buy: the exact choice of a motor and a gearbox per joint from part catalogs, for a set of
/// motions that must all fit, with each drive's own mass and rotor in the dynamics (docs/selection.md).
///
/// A design is one compatible motor-gearbox pair per joint (catalog.hpp: fill_drive() makes the drive). It fits when
/// every drive check of docs/tool.md "Definitions" passes on every motion (check_drives(), as `rpr loads
/// --require-fit` runs them). The couplings are exact: joint j's loads depend on its own pair and on the masses of
/// the drives that ride on links moved by joint j (drive_mount()); by default drive 3 on the slide loads joints 1 and
/// 2, drive 2 loads joint 1, and no drive loads its own joint.
///
/// The search is a depth-first branch and bound over the joints, joint 3 first (the drives others carry are chosen
/// before the joints that carry them). Each joint's pairs are sorted by the objective; a joint is checked as soon as
/// every drive that loads it is chosen, with exactly the model of the design so far, and the result is kept per
/// pair and per masses of the drives that load it. A branch whose objective, with the lightest pairs of the joints
/// still open, cannot beat the K-th best design found is cut: the result is the same as enumerating every design.
/// Every design returned is checked once more whole (every joint, every motion) with check_drives().
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include "rpr/core/errors.hpp"
#include "rpr/model/model.hpp"
#include "rpr/algorithm/friction.hpp"
#include "rpr/sizing/catalog.hpp"
#include "rpr/sizing/drive_checks.hpp"

namespace rpr {

/// \brief What the selection minimises (or, for the margin, maximises).
enum class SelectionObjective {
  mass,    ///< the drives' total mass (motors and gearboxes) [kg]
  cost,    ///< their total cost (parts without a cost are left out)
  margin,  ///< the largest worst margin: the smallest (limit - value) / limit of every check, largest first
};

/// \brief How to select.
struct SelectionOptions {
  SelectionObjective objective = SelectionObjective::mass;
  int top = 5;                ///< how many of the best designs to return, >= 1
  double dwell = 0;           ///< seconds at rest after each motion (drive checks' dwell) [s]
  bool pareto = true;         ///< also the Pareto front of total mass against worst margin
  std::size_t max_front = 20; ///< at most this many points of the front, lightest first
};

/// \brief One joint of a design: the parts (indices into the catalog) and how the joint fares.
struct SelectedDrive {
  std::size_t motor = 0, gearbox = 0;  ///< Catalog::motors[motor], Catalog::gearboxes[gearbox]
  double mass = 0;                     ///< the pair's mass [kg]
  std::optional<double> cost;          ///< the pair's cost (empty if a part has none)
  /// The check with the smallest margin over every motion, and which motion (0-based); empty: no check.
  std::optional<DriveCheck> worst;
  std::size_t worst_motion = 0;
};

/// \brief A design: a pair per joint.
struct DriveDesign {
  std::array<SelectedDrive, 3> drives;  ///< drives[0] moves joint 1
  double mass = 0;                      ///< total [kg]
  std::optional<double> cost;           ///< total (empty if a part has none)
  double worst_margin = 0;              ///< the smallest margin of every check of every joint and motion
};

/// \brief Why the pairs of a joint fail: for each check, how many pairs it excludes (the first failing check of a
/// pair counted, in the order of DriveCheckKind).
struct JointExclusions {
  std::size_t pairs = 0;        ///< compatible pairs that serve the joint (with a mass; with a cost if needed)
  std::size_t checked = 0;      ///< pairs checked at least once
  std::size_t never_fit = 0;    ///< pairs that failed every time they were checked
  std::map<std::string, std::size_t> by_check;  ///< check name -> pairs it excluded (first failing check)
};

/// \brief The outcome of a selection.
struct SelectionResult {
  std::vector<DriveDesign> designs;     ///< the best designs, best first (empty: none fits)
  std::vector<DriveDesign> pareto;      ///< the front of mass against worst margin, lightest first
  std::array<JointExclusions, 3> joints;
  std::vector<std::string> left_out;    ///< parts left out, with the reason ("KM_TBM(S)-6013-A: no mass")
  std::size_t joint_checks = 0;         ///< per-joint checks run (each over every motion)
  std::size_t designs_visited = 0;      ///< complete designs reached by the search
  /// \brief Whether some design fits.
  bool feasible() const { return !designs.empty(); }
};

/// \brief The model \p parameters with the design's parts in its drives (fill_drive(): friction and mounts kept).
/// \param parameters the input model's parameters.
/// \param catalog the catalogs the design indexes.
/// \param design the design.
inline Parametersd with_design(const Parametersd& parameters, const Catalog& catalog, const DriveDesign& design);

/// \brief The best designs of motor and gearbox per joint from \p catalog for the motions \p motions (all must fit).
///
/// \param model the arm (links, payload, limits, friction and mounts of its drives; its drives' parts are replaced).
/// \param motions the motions, each a vector of MotionSample (at least two samples, or one with a dwell).
/// \param catalog the parts and which gearboxes fit which motor.
/// \param options objective, how many designs, dwell, Pareto front.
/// \throws ParameterError for bad options (top < 1, a negative dwell); rpr::Error if a motion is not valid (as
///         check_drives()), or no joint has a candidate pair.
template <int N, typename Motion>
SelectionResult select_drives(const Model<double, N>& model, const std::vector<Motion>& motions,
                              const Catalog& catalog, const SelectionOptions& options = {});

// ---- implementation ------------------------------------------------------------------------------------------------

inline Parametersd with_design(const Parametersd& parameters, const Catalog& catalog, const DriveDesign& design) {
  Parametersd p = parameters;
  for (std::size_t j = 0; j < 3; ++j)
    p.drives[j] = fill_drive(parameters.drives[j], catalog.motors[design.drives[j].motor],
                             catalog.gearboxes[design.drives[j].gearbox]);
  return p;
}

namespace detail {

/// One candidate pair of a joint.
struct SelectionPair {
  std::size_t motor = 0, gearbox = 0;
  double mass = 0;
  std::optional<double> cost;
  double weight = 0;  ///< what the search sums (mass or cost; 0 for the margin)
};

/// A joint's result for one pair and one set of masses of the drives that load it.
struct JointOutcome {
  double margin = std::numeric_limits<double>::infinity();  ///< the smallest margin; +inf: no check
  std::optional<DriveCheck> worst;
  std::size_t worst_motion = 0;
  std::optional<std::string> first_failure;
};

template <int N, typename Motion> class DriveSelector {
 public:
  DriveSelector(const Model<double, N>& model, const std::vector<Motion>& motions, const Catalog& catalog,
                const SelectionOptions& options)
      : base_(model.parameters()), motions_(motions), catalog_(catalog), options_(options) {
    for (int j = 0; j < 3; ++j) {
      for (int k = 0; k < 3; ++k) loads_[j][k] = drive_mount(base_, k).link >= j + 1;
    }
    DriveCheckOptions o;
    o.dwell = options_.dwell;
    for (std::size_t t = 0; t < motions_.size(); ++t) {
      try {
        check_drives(model, motions_[t], o);  // a motion the drive checks refuse is refused here, once
      } catch (const Error& e) {
        throw Error("motion " + std::to_string(t + 1) + ": " + e.what());
      }
      for (const auto& s : motions_[t])
        for (std::size_t j = 0; j < 3; ++j) peak_speed_[j] = std::max(peak_speed_[j], std::abs(s.qd(static_cast<int>(j))));
    }
    drop_loads_that_do_not_load();
    collect_pairs();
  }

  SelectionResult run() {
    // Joints in the order: 3, 2, 1; each checked when every drive that loads it is chosen.
    const std::array<int, 3> order{2, 1, 0};
    for (int level = 0; level < 3; ++level) {
      const int j = order[static_cast<std::size_t>(level)];
      for (int k = 0; k < 3; ++k) {
        int at = 0;
        for (int l = 0; l < 3; ++l)
          if (order[static_cast<std::size_t>(l)] == k) at = l;
        ready_at_[j] = std::max(ready_at_[j], loads_[j][k] ? at : 0);
      }
      ready_at_[j] = std::max(ready_at_[j], level);
    }
    order_ = order;
    const bool separable = options_.objective != SelectionObjective::margin;
    threshold_ = 0;
    strict_ = false;
    if (separable) tighten_bounds();
    search(separable, static_cast<std::size_t>(std::max(1, options_.top)));
    result_.designs = best_;
    if (options_.pareto && !best_.empty()) pareto_front();
    for (DriveDesign& d : result_.designs) verify(d);
    for (DriveDesign& d : result_.pareto) verify(d);
    // The front as the whole-design checks measure it: a point stays only if its margin is larger than that of every
    // lighter point, and of two as light the larger margin (margins apart by rounding alone are one point).
    std::vector<DriveDesign> front;
    for (const DriveDesign& d : result_.pareto) {
      while (!front.empty() && front.back().mass == d.mass && front.back().worst_margin <= d.worst_margin)
        front.pop_back();
      if (front.empty() || d.worst_margin > front.back().worst_margin) front.push_back(d);
    }
    result_.pareto = front;
    result_.joint_checks = checks_run_;
    for (int j = 0; j < 3; ++j) {
      JointExclusions& e = result_.joints[static_cast<std::size_t>(j)];
      e.pairs = pairs_[static_cast<std::size_t>(j)].size() + speed_refusals_[static_cast<std::size_t>(j)];
      for (const auto& [key, failed] : ever_failed_) {
        if (key.first != j) continue;
        ++e.checked;
        if (failed.first && !failed.second) {
          ++e.never_fit;
          ++e.by_check[failed_check_.at(key)];
        }
      }
    }
    return result_;
  }

 private:
  using Key = std::tuple<int, std::size_t, std::size_t, double, double, double>;

  /// A drive whose mount lies where it cannot load a joint (drive 2 at O1 on joint 1's axis, say) does not change
  /// that joint's torques on these motions, to the last bit: that joint's checks then need not be repeated per
  /// mass of that drive.
  void drop_loads_that_do_not_load() {
    Parametersd bare = base_;
    for (Drived& d : bare.drives) d.motor.mass = d.gearbox.mass = 0;
    const Model<double, N> without(bare);
    const Vector3d rest = Vector3d::Zero();
    for (int k = 0; k < 3; ++k) {
      Parametersd with_mass = bare;
      with_mass.drives[static_cast<std::size_t>(k)].gearbox.mass = 1;
      const Model<double, N> with(with_mass);
      for (int j = 0; j < 3; ++j) {
        if (!loads_[j][k]) continue;
        bool same = true;
        for (const auto& m : motions_) {
          for (const auto& s : m)
            same = same && inverse_dynamics(with, s.q, s.qd, s.qdd)(j) == inverse_dynamics(without, s.q, s.qd, s.qdd)(j);
          same = same && inverse_dynamics(with, m.back().q, rest, rest)(j) ==
                             inverse_dynamics(without, m.back().q, rest, rest)(j);
        }
        if (same) loads_[j][k] = false;
      }
    }
  }

  void speed_refused(const std::pair<int, std::size_t>& id, const char* check) {
    ++speed_refusals_[static_cast<std::size_t>(id.first)];
    note_failure(id, check);
  }

  void collect_pairs() {
    const bool need_cost = options_.objective == SelectionObjective::cost;
    std::vector<bool> motor_ok(catalog_.motors.size(), true), gearbox_ok(catalog_.gearboxes.size(), true);
    for (std::size_t m = 0; m < catalog_.motors.size(); ++m) {
      const MotorPart& p = catalog_.motors[m];
      if (!p.mass) result_.left_out.push_back(p.key + ": no mass"), motor_ok[m] = false;
      else if (need_cost && !p.cost) result_.left_out.push_back(p.key + ": no cost"), motor_ok[m] = false;
    }
    for (std::size_t g = 0; g < catalog_.gearboxes.size(); ++g) {
      const GearboxPart& p = catalog_.gearboxes[g];
      if (!p.mass) result_.left_out.push_back(p.key + ": no mass"), gearbox_ok[g] = false;
      else if (need_cost && !p.cost) result_.left_out.push_back(p.key + ": no cost"), gearbox_ok[g] = false;
    }
    for (int j = 0; j < 3; ++j) {
      auto& list = pairs_[static_cast<std::size_t>(j)];
      for (std::size_t m = 0; m < catalog_.motors.size(); ++m) {
        if (!motor_ok[m]) continue;
        auto consider = [&](std::size_t g) {
          if (!gearbox_ok[g] || !serves_joint(catalog_.gearboxes[g], j)) return;
          // The speeds need no dynamics: |n| max |qd_j| against the motor's and the gearbox's (as check_drives()).
          const double speed = catalog_.gearboxes[g].ratio * peak_speed_[static_cast<std::size_t>(j)];
          const auto& motor_speed = catalog_.motors[m].max_int_speed;
          const auto& input_speed = catalog_.gearboxes[g].max_input_speed;
          const std::pair<int, std::size_t> id{j, m * catalog_.gearboxes.size() + g};
          if (motor_speed && speed > *motor_speed) return speed_refused(id, "max_speed");
          if (input_speed && speed > *input_speed) return speed_refused(id, "gearbox_input_speed");
          SelectionPair s;
          s.motor = m;
          s.gearbox = g;
          s.mass = *catalog_.motors[m].mass + *catalog_.gearboxes[g].mass;
          if (catalog_.motors[m].cost && catalog_.gearboxes[g].cost)
            s.cost = *catalog_.motors[m].cost + *catalog_.gearboxes[g].cost;
          s.weight = options_.objective == SelectionObjective::cost ? s.cost.value_or(0)
                     : options_.objective == SelectionObjective::mass ? s.mass
                                                                       : 0.0;
          list.push_back(s);
        };
        if (catalog_.compatible) {
          for (std::size_t g : (*catalog_.compatible)[m]) consider(g);
        } else {
          for (std::size_t g = 0; g < catalog_.gearboxes.size(); ++g) consider(g);
        }
      }
      std::stable_sort(list.begin(), list.end(),
                       [](const SelectionPair& a, const SelectionPair& b) { return a.weight < b.weight; });
      min_weight_[static_cast<std::size_t>(j)] = list.empty() ? 0.0 : list.front().weight;
    }
  }

  /// What joint j carries on every motion with the drives chosen so far that load it: per sample the torque
  /// through its gear (the links' own load, gear_torques()), computed once per set of their masses.
  struct JointLoads {
    std::vector<std::vector<double>> gear;  ///< per motion, per sample; the dwell's two samples at the end
    double peak_gear = 0;                   ///< max |tau_gear| over every motion
    std::size_t peak_motion = 0, peak_sample = 0;
    /// Per motion, the samples where the gear carries most or the joint accelerates most: where a pair that fails
    /// usually shows it (a lower bound of its peak and of its RMS torque from these alone).
    std::vector<std::vector<std::size_t>> hot;
  };

  const JointLoads& loads_of(int j, const Key& key) {
    const auto found = loads_cache_.find(key);
    if (found != loads_cache_.end()) return found->second;
    Parametersd p = base_;
    for (int k = 0; k < 3; ++k)
      if (loads_[j][k]) {
        const SelectionPair& s = chosen_[static_cast<std::size_t>(k)];
        p.drives[static_cast<std::size_t>(k)] =
            fill_drive(base_.drives[static_cast<std::size_t>(k)], catalog_.motors[s.motor], catalog_.gearboxes[s.gearbox]);
      }
    const Model<double, N> model(p);
    JointLoads out;
    for (std::size_t t = 0; t < motions_.size(); ++t) {
      std::vector<double> g;
      g.reserve(motions_[t].size() + 2);
      for (const auto& s : motions_[t])
        g.push_back(gear_torques(model, inverse_dynamics(model, s.q, s.qd, s.qdd), s.qd, s.qdd)(j));
      if (options_.dwell > 0) {
        // At rest at the last position (DriveCheckAccumulator's dwell): the gravity torque, twice.
        const Vector3d rest = Vector3d::Zero();
        const double held = inverse_dynamics(model, motions_[t].back().q, rest, rest)(j);
        g.push_back(held);
        g.push_back(held);
      }
      for (std::size_t i = 0; i < g.size(); ++i)
        if (std::abs(g[i]) > out.peak_gear) out.peak_gear = std::abs(g[i]), out.peak_motion = t, out.peak_sample = i;
      // The hot samples: the largest |tau_gear| and the largest |qdd_j|, kHot of each, in time order.
      constexpr std::size_t kHot = 24;
      std::vector<std::size_t> by_load(g.size()), by_acceleration(g.size());
      for (std::size_t i = 0; i < g.size(); ++i) by_load[i] = by_acceleration[i] = i;
      const std::size_t k = std::min(kHot, g.size());
      std::partial_sort(by_load.begin(), by_load.begin() + static_cast<std::ptrdiff_t>(k), by_load.end(),
                        [&](std::size_t a, std::size_t b) { return std::abs(g[a]) > std::abs(g[b]); });
      std::partial_sort(by_acceleration.begin(), by_acceleration.begin() + static_cast<std::ptrdiff_t>(k),
                        by_acceleration.end(), [&](std::size_t a, std::size_t b) {
                          return std::abs(sample(t, a, j).qdd) > std::abs(sample(t, b, j).qdd);
                        });
      std::vector<std::size_t> hot(by_load.begin(), by_load.begin() + static_cast<std::ptrdiff_t>(k));
      hot.insert(hot.end(), by_acceleration.begin(), by_acceleration.begin() + static_cast<std::ptrdiff_t>(k));
      std::sort(hot.begin(), hot.end());
      hot.erase(std::unique(hot.begin(), hot.end()), hot.end());
      out.hot.push_back(std::move(hot));
      out.gear.push_back(std::move(g));
    }
    return loads_cache_.emplace(key, std::move(out)).first->second;
  }

  /// The drive terms of one joint's candidate, as detail::friction_torque() reads a model.
  struct DriveTerms {
    using Scalar = double;
    FoldedCoefficients<double> k;
    double v_eps = 0;
    const FoldedCoefficients<double>& coefficients() const { return k; }
    const double& friction_regularisation() const { return v_eps; }
  };

  /// One sample of motion \p t as the drive checks see it (the dwell's two samples after the last).
  struct SampleView {
    double t, q, qd, qdd;
    const Vector3d* qd_all;
  };
  SampleView sample(std::size_t t, std::size_t i, int j) const {
    const auto& m = motions_[t];
    if (i < m.size()) return {m[i].t, m[i].q(j), m[i].qd(j), m[i].qdd(j), &m[i].qd};
    static const Vector3d rest = Vector3d::Zero();
    const double t_last = m.back().t;
    return {i == m.size() ? t_last : t_last + options_.dwell, m.back().q(j), 0.0, 0.0, &rest};
  }

  /// For a joint no other drive loads, its lightest pair that fits (checked once, in order): a bound of what the
  /// joint adds to any design far tighter than its lightest pair.
  void tighten_bounds() {
    for (int j = 0; j < 3; ++j) {
      bool loaded = loads_[j][j];
      for (int k = 0; k < 3; ++k) loaded = loaded || loads_[j][k];
      if (loaded) continue;
      const auto& list = pairs_[static_cast<std::size_t>(j)];
      double lightest = std::numeric_limits<double>::infinity();
      for (const SelectionPair& s : list) {
        chosen_[static_cast<std::size_t>(j)] = s;
        if (acceptable(check_joint(j).margin)) {
          lightest = s.weight;
          break;
        }
      }
      // None fits: no design does; the bound stays the lightest pair and the search finds nothing.
      if (std::isfinite(lightest)) min_weight_[static_cast<std::size_t>(j)] = lightest;
    }
  }

  /// Joint j's checks with the pairs chosen so far (every drive that loads j among them): the drive checks of one
  /// drive (detail::SingleDriveAccumulator, as check_drives() runs them) over what the joint carries.
  const JointOutcome& check_joint(int j) {
    const SelectionPair& own = chosen_[static_cast<std::size_t>(j)];
    // A check that no drive's mass changes (speeds, the joint's range and rates) failed once fails for good.
    const std::pair<int, std::size_t> pair_id{j, own.motor * catalog_.gearboxes.size() + own.gearbox};
    const auto hopeless = mass_independent_failure_.find(pair_id);
    if (hopeless != mass_independent_failure_.end()) return hopeless->second;
    std::array<double, 3> masses{0, 0, 0};
    for (int k = 0; k < 3; ++k)
      if (loads_[j][k]) masses[static_cast<std::size_t>(k)] = chosen_[static_cast<std::size_t>(k)].mass;
    // The joint's loads depend on its own pair only where its own drive rides beyond it.
    const bool self = loads_[j][j];
    const Key loads_key{j, self ? own.motor : 0, self ? own.gearbox : 0, masses[0], masses[1], masses[2]};
    const Key key{j, own.motor, own.gearbox, masses[0], masses[1], masses[2]};
    const auto found = cache_.find(key);
    if (found != cache_.end()) return found->second;
    const JointLoads& carried = loads_of(j, loads_key);
    ++checks_run_;

    const std::size_t jj = static_cast<std::size_t>(j);
    const Drived drive = fill_drive(base_.drives[jj], catalog_.motors[own.motor], catalog_.gearboxes[own.gearbox]);
    JointOutcome out;
    auto fail_early = [&](const char* check, bool independent) -> const JointOutcome& {
      out.margin = -std::numeric_limits<double>::infinity();
      out.first_failure = check;
      note_failure(pair_id, check);
      if (independent) return mass_independent_failure_.emplace(pair_id, out).first->second;
      return cache_.emplace(key, out).first->second;
    };
    // Quick refusals, each a check the full run would fail by more than rounding: the speeds (no mass changes them),
    // the gearbox's peak torque, the motor's torque where the gear carries most.
    constexpr double kSure = 1 + 1e-9;
    const double speed = std::abs(drive.gear_ratio) * peak_speed_[jj];
    if (drive.motor.max_speed && speed > *drive.motor.max_speed * kSure) return fail_early("max_speed", true);
    if (drive.gearbox.max_input_speed && speed > *drive.gearbox.max_input_speed * kSure)
      return fail_early("gearbox_input_speed", true);
    if (drive.gearbox.peak_torque && carried.peak_gear > *drive.gearbox.peak_torque * kSure)
      return fail_early("gearbox_peak_torque", false);

    // What acts on the motor side (the rotor's inertia, the friction) with this pair's drive, folded as the model
    // folds it.
    DriveTerms terms;
    terms.v_eps = base_.friction_regularisation;
    detail::fold_drive(drive, terms.k, j);
    const double rotor = terms.k.rotor(j);
    auto motor_side = [&](const SampleView& v) {
      return rotor * v.qdd + detail::friction_torque(terms, *v.qd_all, FrictionSign::exact)(j);
    };
    // A value surely above what the threshold allows: limit (1 - threshold), with room for rounding.
    const double allowed = (1 - threshold_) * kSure;
    auto motor_torque_at = [&](std::size_t t, std::size_t i) {
      const SampleView v = sample(t, i, j);
      const double ms = motor_side(v);
      const double through = (carried.gear[t][i] + ms) - ms;
      return ms / drive.gear_ratio + gear_input_torque(through, v.qd, drive.gear_ratio, drive.efficiency);
    };
    if (drive.motor.peak_torque) {
      // Where the gear carries most, and where this pair failed before (with other masses).
      const double limit = *drive.motor.peak_torque * allowed;
      if (std::abs(motor_torque_at(carried.peak_motion, carried.peak_sample)) > limit)
        return fail_early("peak_torque", false);
      const auto w = witness_.find(pair_id);
      if (w != witness_.end() && w->second.first < carried.gear.size() &&
          w->second.second < carried.gear[w->second.first].size() &&
          std::abs(motor_torque_at(w->second.first, w->second.second)) > limit)
        return fail_early("peak_torque", false);
    }

    // The hot samples alone: their largest |M_D| bounds the peak from below, and the trapezoids of the intervals
    // that end at them bound the integral of M_D^2 from below (every trapezoid adds >= 0).
    if (drive.motor.peak_torque || drive.motor.rated_torque) {
      for (std::size_t t = 0; t < motions_.size(); ++t) {
        const double duration_total = motions_[t].back().t - motions_[t].front().t + options_.dwell;
        double square = 0;
        for (std::size_t i : carried.hot[t]) {
          const double m = motor_torque_at(t, i);
          if (drive.motor.peak_torque && std::abs(m) > *drive.motor.peak_torque * allowed)
            return fail_early("peak_torque", false);
          if (i == 0) continue;
          const double before = motor_torque_at(t, i - 1);
          square += 0.5 * (sample(t, i, j).t - sample(t, i - 1, j).t) * (before * before + m * m);
        }
        if (drive.motor.rated_torque &&
            square > *drive.motor.rated_torque * *drive.motor.rated_torque * allowed * allowed * duration_total)
          return fail_early("rms_torque", false);
      }
    }

    bool fails_for_any_mass = false;
    const std::optional<double>& peak = drive.motor.peak_torque;
    const std::optional<double>& rated = drive.motor.rated_torque;
    const std::optional<double>& supply = drive.motor.supply_voltage;
    for (std::size_t t = 0; t < motions_.size(); ++t) {
      SingleDriveAccumulator acc;
      acc.configure(drive);
      const std::vector<double>& g = carried.gear[t];
      // The RMS torque's integral only grows: past rated^2 x the cycle's duration, the pair cannot pass.
      const double duration_total = motions_[t].back().t - motions_[t].front().t + options_.dwell;
      const double square_limit = rated ? *rated * *rated * allowed * allowed * duration_total : 0;
      double t_first = 0, t_prev = 0;
      for (int pass = 1; pass <= (acc.has_heat() ? 2 : 1); ++pass) {
        for (std::size_t i = 0; i < g.size(); ++i) {
          const SampleView v = sample(t, i, j);
          const double ms = motor_side(v);
          const double h = i == 0 ? 0.0 : v.t - t_prev;
          if (acc.add(v.t, h, i == 0, pass, v.q, v.qd, v.qdd, g[i] + ms, ms, 0.0) !=
              SingleDriveAccumulator::Overflow::none)
            throw Error("drive selection: the loads of joint " + std::to_string(j + 1) + " overflow with motor " +
                        catalog_.motors[own.motor].key + " and gearbox " + catalog_.gearboxes[own.gearbox].key);
          if (i == 0) t_first = v.t;
          t_prev = v.t;
          if (pass != 1) continue;
          // Early refusals on what only grows along the cycle: the peaks and the RMS torque's integral.
          const DriveFigures& f = acc.figures();
          if (peak && f.peak_torque > *peak * allowed) {
            witness_[pair_id] = {t, i};
            return fail_early("peak_torque", false);
          }
          if (rated && acc.torque_square_integral() > square_limit) return fail_early("rms_torque", false);
          if (supply && f.peak_voltage && *f.peak_voltage > *supply * allowed) return fail_early("voltage", false);
          if (drive.gearbox.peak_torque && f.peak_gear_torque > *drive.gearbox.peak_torque * allowed)
            return fail_early("gearbox_peak_torque", false);
        }
        const double duration = t_prev - t_first;
        if (pass == 1) {
          acc.finish_cycle(duration);
          acc.start_steady_cycle(duration);
        } else {
          acc.finish_heat(drive.motor.ambient_temperature);
        }
      }
      const DriveReport r = acc.report(drive, base_.limits[jj], j);
      for (const DriveCheck& c : r.checks) {
        if (!c.ok && !out.first_failure) out.first_failure = c.name();
        if (!c.ok && is_mass_independent(c.kind)) fails_for_any_mass = true;
        if (c.margin < out.margin) {
          out.margin = c.margin;
          out.worst = c;
          out.worst_motion = t;
        }
      }
    }
    if (out.margin >= 0) ever_failed_[pair_id].second = true;
    else note_failure(pair_id, out.first_failure.value_or("margin"));
    if (fails_for_any_mass) return mass_independent_failure_.emplace(pair_id, out).first->second;
    return cache_.emplace(key, out).first->second;
  }

  void note_failure(const std::pair<int, std::size_t>& pair_id, const std::string& check) {
    ever_failed_[pair_id].first = true;
    if (!failed_check_.count(pair_id)) failed_check_[pair_id] = check;
  }

  static bool is_mass_independent(DriveCheckKind k) {
    return k == DriveCheckKind::max_speed || k == DriveCheckKind::gearbox_input_speed ||
           k == DriveCheckKind::position || k == DriveCheckKind::velocity || k == DriveCheckKind::acceleration;
  }

  bool acceptable(double margin) const { return strict_ ? margin > threshold_ : margin >= threshold_; }

  double bound_of_rest(int level) const {
    double rest = 0;
    for (int l = level; l < 3; ++l) rest += min_weight_[static_cast<std::size_t>(order_[static_cast<std::size_t>(l)])];
    return rest;
  }

  /// Whether a design of objective \p value (weight sum, or worst margin) would enter the best list.
  bool enters(double weight, double margin, std::size_t k) const {
    if (best_.size() < k) return true;
    const DriveDesign& last = best_.back();
    if (options_.objective == SelectionObjective::margin) return margin > last.worst_margin;
    // Of two designs as light (or as cheap), the one with the larger worst margin.
    return weight < objective_of(last) || (weight == objective_of(last) && margin > last.worst_margin);
  }

  double objective_of(const DriveDesign& d) const {
    return options_.objective == SelectionObjective::cost ? d.cost.value_or(0) : d.mass;
  }

  void record(std::size_t k) {
    DriveDesign d;
    d.worst_margin = std::numeric_limits<double>::infinity();
    for (int j = 0; j < 3; ++j) {
      const SelectionPair& s = chosen_[static_cast<std::size_t>(j)];
      const JointOutcome& o = outcome_[static_cast<std::size_t>(j)];
      SelectedDrive& sd = d.drives[static_cast<std::size_t>(j)];
      sd.motor = s.motor;
      sd.gearbox = s.gearbox;
      sd.mass = s.mass;
      sd.cost = s.cost;
      sd.worst = o.worst;
      sd.worst_motion = o.worst_motion;
      d.mass += s.mass;
      d.worst_margin = std::min(d.worst_margin, o.margin);
    }
    if (chosen_[0].cost && chosen_[1].cost && chosen_[2].cost)
      d.cost = *chosen_[0].cost + *chosen_[1].cost + *chosen_[2].cost;
    ++result_.designs_visited;
    auto better = [&](const DriveDesign& a, const DriveDesign& b) {
      if (options_.objective == SelectionObjective::margin) return a.worst_margin > b.worst_margin;
      return objective_of(a) < objective_of(b) ||
             (objective_of(a) == objective_of(b) && a.worst_margin > b.worst_margin);
    };
    best_.insert(std::upper_bound(best_.begin(), best_.end(), d, better), d);
    if (best_.size() > k) best_.pop_back();
  }

  void search(bool separable, std::size_t k) {
    best_.clear();
    descend(0, 0.0, std::numeric_limits<double>::infinity(), separable, k);
  }

  void descend(int level, double weight, double margin, bool separable, std::size_t k) {
    if (level == 3) {
      if (enters(weight, margin, k)) record(k);
      return;
    }
    const int j = order_[static_cast<std::size_t>(level)];
    const double rest = bound_of_rest(level + 1);
    for (const SelectionPair& s : pairs_[static_cast<std::size_t>(j)]) {
      // Sorted by weight: once the lightest completion cannot enter, no later pair can.
      if (separable && best_.size() >= k && weight + s.weight + rest > objective_of(best_.back())) break;
      if (!separable && best_.size() >= k && !(margin > best_.back().worst_margin)) return;
      chosen_[static_cast<std::size_t>(j)] = s;
      double m = margin;
      bool ok = true;
      // Every joint whose loads are now known: checked.
      for (int i = 0; i < 3 && ok; ++i) {
        if (ready_at_[i] != level) continue;
        const JointOutcome& o = check_joint(i);
        outcome_[static_cast<std::size_t>(i)] = o;
        ok = acceptable(o.margin);
        m = std::min(m, o.margin);
      }
      if (!ok) continue;
      descend(level + 1, weight + s.weight, m, separable, k);
    }
  }

  /// The front of mass against worst margin: the lightest design, then again and again the lightest whose worst
  /// margin is larger than the last one's.
  void pareto_front() {
    const SelectionObjective objective = options_.objective;
    const std::vector<DriveDesign> kept = best_;
    options_.objective = SelectionObjective::mass;
    for (auto& list : pairs_) {
      for (SelectionPair& s : list) s.weight = s.mass;
      std::stable_sort(list.begin(), list.end(),
                       [](const SelectionPair& a, const SelectionPair& b) { return a.weight < b.weight; });
    }
    for (int j = 0; j < 3; ++j)
      min_weight_[static_cast<std::size_t>(j)] =
          pairs_[static_cast<std::size_t>(j)].empty() ? 0.0 : pairs_[static_cast<std::size_t>(j)].front().weight;
    threshold_ = 0;
    strict_ = false;
    while (result_.pareto.size() < options_.max_front) {
      search(true, 1);
      if (best_.empty()) break;
      // Among designs of the same mass the largest margin: the search keeps the first it meets, so look again at
      // that mass with the margin above it.
      DriveDesign d = best_.front();
      result_.pareto.push_back(d);
      if (!std::isfinite(d.worst_margin)) break;
      threshold_ = d.worst_margin;
      strict_ = true;
    }
    options_.objective = objective;
    best_ = kept;
  }

  /// Every joint on every motion, the whole design at once: what `rpr loads --require-fit` runs. Its figures are
  /// the design's; that it fits must agree with the search's per-joint checks.
  void verify(DriveDesign& d) const {
    const Model<double, N> model(with_design(base_, catalog_, d));
    DriveCheckOptions o;
    o.dwell = options_.dwell;
    double worst = std::numeric_limits<double>::infinity();
    std::array<std::optional<DriveCheck>, 3> joint_worst;
    std::array<std::size_t, 3> joint_motion{};
    for (std::size_t t = 0; t < motions_.size(); ++t) {
      const DriveCheckReport r = check_drives(model, motions_[t], o);
      for (std::size_t j = 0; j < 3; ++j)
        for (const DriveCheck& c : r.drives[j].checks) {
          worst = std::min(worst, c.margin);
          if (!joint_worst[j] || c.margin < joint_worst[j]->margin) {
            joint_worst[j] = c;
            joint_motion[j] = t;
          }
        }
    }
    if ((worst >= 0) != (d.worst_margin >= 0))
      throw Error("drive selection: the whole design's worst margin " + format_number(worst) +
                  " disagrees with its joints' " + format_number(d.worst_margin));
    d.worst_margin = worst;
    for (std::size_t j = 0; j < 3; ++j) {
      d.drives[j].worst = joint_worst[j];
      d.drives[j].worst_motion = joint_motion[j];
    }
  }

  Parametersd base_;
  const std::vector<Motion>& motions_;
  const Catalog& catalog_;
  SelectionOptions options_;
  bool loads_[3][3]{};              // loads_[j][k]: drive k's mass loads joint j
  std::array<int, 3> ready_at_{};   // the level after which joint j's loads are known
  std::array<int, 3> order_{};
  std::array<std::vector<SelectionPair>, 3> pairs_;
  std::array<double, 3> min_weight_{};
  std::array<SelectionPair, 3> chosen_{};
  std::array<JointOutcome, 3> outcome_{};
  std::map<Key, JointOutcome> cache_;
  std::map<Key, JointLoads> loads_cache_;
  std::array<std::size_t, 3> speed_refusals_{};  // pairs left out for their speeds
  std::map<std::pair<int, std::size_t>, std::pair<std::size_t, std::size_t>> witness_;  // (motion, sample) it failed at
  std::array<double, 3> peak_speed_{};  // max |qd_j| over every motion
  std::map<std::pair<int, std::size_t>, JointOutcome> mass_independent_failure_;
  std::map<std::pair<int, std::size_t>, std::pair<bool, bool>> ever_failed_;  // (failed once, fit once)
  std::map<std::pair<int, std::size_t>, std::string> failed_check_;
  std::vector<DriveDesign> best_;
  double threshold_ = 0;
  bool strict_ = false;
  std::size_t checks_run_ = 0;
  SelectionResult result_;
};

}  // namespace detail

template <int N, typename Motion>
SelectionResult select_drives(const Model<double, N>& model, const std::vector<Motion>& motions,
                              const Catalog& catalog, const SelectionOptions& options) {
  if (options.top < 1) throw ParameterError("top", "must be >= 1 (got " + std::to_string(options.top) + ")");
  if (!std::isfinite(options.dwell) || options.dwell < 0)
    throw ParameterError("dwell", "must be a finite number >= 0 (got " + format_number(options.dwell) + ")");
  if (motions.empty()) throw Error("drive selection: no motion given");
  detail::DriveSelector<N, Motion> selector(model, motions, catalog, options);
  return selector.run();
}

}  // namespace rpr
