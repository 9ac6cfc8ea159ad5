/// \file selection.hpp
/// \brief Which drives to buy: the exact choice of a motor and a gearbox per joint from part catalogs, for a set of
/// motions that must all fit, with each drive's own mass and rotor in the dynamics (docs/tool.md, "rpr select").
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
/// A pair's refusal leaves a witness that refuses it again at other masses of the drives that load its joint without
/// any dynamics (the torque through the gear is affine in those masses: least_motor_torque(),
/// least_square_integral()); the same witnesses give each joint, before the search, a bound of what it adds to any
/// design (the first pair not refused for every mass the loading drives can have).
/// Every design returned is checked once more whole (every joint, every motion) with check_drives().
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <deque>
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

/// \brief The least |M_D| at one sample over a range of the torque through the gear, tau_gear + c for c in
/// [least, most], less an allowance for rounding.
///
/// \f[ M_D(c) = \frac{F_m}{n} + g(\tau_{gear} + c), \quad
///     g(x) = \frac{x}{n\eta} \;\mathrm{where}\; x \dot q \ge 0, \quad \frac{\eta x}{n} \;\mathrm{where}\; x \dot q < 0 \f]
/// is monotone in c (both branches of g have the sign of n as their slope), so over the range it lies between its
/// values at the ends: the least |M_D| is the smaller end's, or 0 where the ends differ in sign.
/// \param tau_gear the torque through the gear where c = 0 [N m or N].
/// \param motor_side what acts on the motor side, F_m = n^2 I_rho qdd + F(qd) (joint side units).
/// \param qd the joint velocity (the sign of the power through the gear).
/// \param n gear ratio.
/// \param eta efficiency.
/// \param least the range's lower end.
/// \param most the range's upper end.
inline double least_motor_torque(double tau_gear, double motor_side, double qd, double n, double eta, double least,
                                 double most);

/// \brief The least |tau_gear + c| for c in [least, most] (0 where the range crosses -tau_gear), less an allowance
/// for rounding.
/// \param tau_gear the torque through the gear where c = 0.
/// \param least the range's lower end.
/// \param most the range's upper end.
inline double least_gear_torque(double tau_gear, double least, double most);

/// \brief A lower bound of the trapezoidal integral of M_D^2 over a motion when the masses of the drives that load
/// the joint change by d (d_k in [d_lo_k, d_hi_k]), from the integral J(a) at the masses a it was summed with.
///
/// The torque through the gear is affine in those masses, tau_gear,i(a + d) = tau_gear,i(a) + sum_k d_k b_k,i, and
/// M_D changes with it at a rate c_i between c_lo and c_hi, the least and the largest of 1 / (n eta) and eta / n.
/// With the trapezoids' weights w_i >= 0 and S+_k, S-_k the sums of w_i (M_i b_k,i)^+ and w_i (M_i b_k,i)^-:
/// \f[ J(a + d) = \sum_i w_i (M_i + \delta_i)^2 \ge J(a) + 2 \sum_i w_i M_i \delta_i
///     \ge J(a) + 2 \sum_k \min_{d_k} |d_k| \left(c_{lo} S^{\to}_k - c_{hi} S^{\leftarrow}_k\right) \f]
/// where S-> is S+ for d_k >= 0 and S- for d_k < 0 (S<- the other); each term is piecewise linear in d_k with its
/// kink at 0, so its least is at an end of the range or at 0. Less an allowance for rounding.
/// \param integral J(a).
/// \param up S+_k.
/// \param down S-_k.
/// \param n gear ratio.
/// \param eta efficiency.
/// \param d_lo the changes' lower ends.
/// \param d_hi the changes' upper ends.
inline double least_square_integral(double integral, const std::array<double, 3>& up, const std::array<double, 3>& down,
                                    double n, double eta, const std::array<double, 3>& d_lo,
                                    const std::array<double, 3>& d_hi);

/// One candidate pair of a joint.
struct SelectionPair {
  std::size_t motor = 0, gearbox = 0;
  std::size_t id = 0;  ///< its place among the joint's pairs as collected (where the search keeps what it learnt)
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
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k)
        if (k != j && loads_[j][k]) loading_[static_cast<std::size_t>(j)].push_back(k);
    compute_unit_loads();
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
    if (!separable || tighten_bounds()) search(separable, static_cast<std::size_t>(std::max(1, options_.top)));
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
      const std::size_t jj = static_cast<std::size_t>(j);
      e.pairs = pairs_[jj].size() + speed_refusals_[jj];
      // Pairs refused for their speeds are checked once and never fit.
      e.checked = e.never_fit = speed_refusals_[jj];
      e.by_check = speed_by_check_[jj];
      for (const PairMemo& memo : memos_[jj]) {
        ++e.checked;
        if (memo.failed && !memo.fit) {
          ++e.never_fit;
          ++e.by_check[memo.first_check];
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

  void speed_refused(int j, const char* check) {
    ++speed_refusals_[static_cast<std::size_t>(j)];
    ++speed_by_check_[static_cast<std::size_t>(j)][check];
  }

  /// unit_loads_[j][k]: the torque through joint j's gear of a unit mass on drive k, per motion and sample (the
  /// dwell's two samples at the end): tau_gear is affine in the masses of the drives that load the joint,
  /// tau_gear(m) = tau_gear(a) + sum_k (m_k - a_k) b_k.
  void compute_unit_loads() {
    Parametersd bare = base_;
    for (Drived& d : bare.drives) d.motor.mass = d.gearbox.mass = 0;
    const Model<double, N> without(bare);
    const Vector3d rest = Vector3d::Zero();
    for (int j = 0; j < 3; ++j)
      for (int k : loading_[static_cast<std::size_t>(j)]) {
        Parametersd with_mass = bare;
        with_mass.drives[static_cast<std::size_t>(k)].gearbox.mass = 1;
        const Model<double, N> with(with_mass);
        auto& per_motion = unit_loads_[static_cast<std::size_t>(j)][static_cast<std::size_t>(k)];
        for (const auto& m : motions_) {
          std::vector<double> b;
          b.reserve(m.size() + 2);
          for (const auto& s : m)
            b.push_back(gear_torques(with, inverse_dynamics(with, s.q, s.qd, s.qdd), s.qd, s.qdd)(j) -
                        gear_torques(without, inverse_dynamics(without, s.q, s.qd, s.qdd), s.qd, s.qdd)(j));
          if (options_.dwell > 0) {
            const double held = inverse_dynamics(with, m.back().q, rest, rest)(j) -
                                inverse_dynamics(without, m.back().q, rest, rest)(j);
            b.push_back(held);
            b.push_back(held);
          }
          per_motion.push_back(std::move(b));
        }
      }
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
          if (motor_speed && speed > *motor_speed) return speed_refused(j, "max_speed");
          if (input_speed && speed > *input_speed) return speed_refused(j, "gearbox_input_speed");
          SelectionPair s;
          s.motor = m;
          s.gearbox = g;
          s.id = list.size();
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
      memo_slot_[static_cast<std::size_t>(j)].assign(list.size(), 0);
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

  /// Per joint, a bound of what it adds to any design far tighter than its lightest pair: the first pair, in
  /// order, that is not refused for every mass the drives loading it can have (each between the lightest and the
  /// heaviest of its joint's pairs). Each pair is checked with the lightest of those drives and refused for the
  /// whole range where what it proved there says so (peak_refuses(), square_refuses()); a joint none of whose
  /// pairs can fit makes every design fail (returns false).
  bool tighten_bounds() {
    for (int j = 0; j < 3; ++j) {
      const std::size_t jj = static_cast<std::size_t>(j);
      MassBox box;
      for (int k : loading_[jj]) {
        const auto& other = pairs_[static_cast<std::size_t>(k)];
        if (other.empty()) return false;
        auto lightest = std::min_element(other.begin(), other.end(), [](const SelectionPair& a, const SelectionPair& b) {
          return a.mass < b.mass;
        });
        auto heaviest = std::max_element(other.begin(), other.end(), [](const SelectionPair& a, const SelectionPair& b) {
          return a.mass < b.mass;
        });
        chosen_[static_cast<std::size_t>(k)] = *lightest;
        box.lo[static_cast<std::size_t>(k)] = lightest->mass;
        box.hi[static_cast<std::size_t>(k)] = heaviest->mass;
      }
      bool bounded = false;
      for (const SelectionPair& s : pairs_[jj]) {
        chosen_[jj] = s;
        if (acceptable(check_joint(j).margin) || !refuses(j, memo_of(j, s), box)) {
          min_weight_[jj] = std::max(min_weight_[jj], s.weight);
          bounded = true;
          break;
        }
      }
      if (!bounded) return false;
    }
    return true;
  }


  /// What a pair's failures prove beyond the masses they were found with. Joint j's gear torque is affine in the
  /// masses of the drives that load it (unit_loads_), and the motor torque M_D = (motor side) / n +
  /// gear_input_torque(tau_gear) changes with tau_gear at a rate c between min(1/(n eta), eta/n) and max(...):
  /// - a peak (of M_D, or of tau_gear) that failed at one sample fails at other masses wherever the affine law gives
  ///   a value there still above the limit;
  /// - the integral of M_D^2 by trapezoids (weights w_i >= 0) at masses m is, with delta_i the change of M_i,
  ///   \f$ J(m) = \sum_i w_i (M_i + \delta_i)^2 \ge J(a) + 2 \sum_i w_i M_i \delta_i \f$, and
  ///   \f$ \delta_i = c_i \sum_k (m_k - a_k) b_{k,i} \f$ bounds the sum per drive k by the sums S+_k, S-_k of
  ///   \f$ w_i (M_i b_{k,i})^\pm \f$. The RMS torque is sqrt(J / T) and the mean winding temperature of the steady
  ///   cycle is T_amb + R_th R J / (k_t^2 T) (its peak is at least that): either refused at a stays refused at m
  ///   where the bound is above its limit.
  /// Each bound keeps an allowance for rounding, far below the refusals' own 1e-9 of the limit.
  struct PeakWitness {
    bool set = false, gear = false;  ///< gear: the gearbox's peak (tau_gear itself), else the motor's (M_D)
    std::size_t motion = 0, sample = 0;
    double tau_gear = 0, motor_side = 0;  ///< at the masses it failed with
    std::array<double, 3> masses{};
  };
  /// The sums of a square witness over the intervals summed: J, and S+_k, S-_k.
  struct SquareSums {
    double integral = 0;
    std::array<double, 3> up{}, down{};
  };
  struct SquareWitness {
    bool set = false;
    const char* check = "";
    std::size_t motion = 0;
    SquareSums sums;
    std::array<double, 3> masses{};
  };
  /// What the search keeps of one pair of a joint once it is checked.
  struct PairMemo {
    std::optional<JointOutcome> independent;  ///< a check that no mass changes failed: fails for good
    PeakWitness peak;
    SquareWitness square;
    bool failed = false, fit = false;  ///< failed once, fit once
    std::string first_check;           ///< the first check it failed
    // The pair's ratings as fill_drive() gives them (from its first check on).
    bool rated = false;
    double n = 1, eta = 1;
    std::optional<double> peak_torque, gear_peak, rated_torque;
    double heat = 0, ambient = 0, max_temperature = 0;  ///< heat: k_t^2 / (R R_th); 0: no temperature checked
  };

  static constexpr double kSure = 1 + 1e-9;  // a refusal: the limit exceeded by more than rounding

  PairMemo& memo_of(int j, const SelectionPair& s) {
    std::uint32_t& slot = memo_slot_[static_cast<std::size_t>(j)][s.id];
    auto& pool = memos_[static_cast<std::size_t>(j)];
    if (slot == 0) {
      pool.emplace_back();
      slot = static_cast<std::uint32_t>(pool.size());
    }
    return pool[slot - 1];
  }

  static void rate(PairMemo& memo, const Drived& drive) {
    memo.rated = true;
    memo.n = drive.gear_ratio;
    memo.eta = drive.efficiency;
    memo.peak_torque = drive.motor.peak_torque;
    memo.gear_peak = drive.gearbox.peak_torque;
    memo.rated_torque = drive.motor.rated_torque;
    const MotorRating& m = drive.motor;
    if (m.torque_constant && m.resistance && m.thermal_resistance && m.thermal_time_constant && m.max_temperature &&
        *m.resistance > 0 && *m.thermal_resistance > 0) {
      memo.heat = *m.torque_constant * *m.torque_constant / (*m.resistance * *m.thermal_resistance);
      memo.ambient = m.ambient_temperature;
      memo.max_temperature = *m.max_temperature;
    }
  }

  /// A value surely above what the threshold allows: limit (1 - threshold), with room for rounding.
  double allowed() const { return (1 - threshold_) * kSure; }

  double cycle_duration(std::size_t t) const { return motions_[t].back().t - motions_[t].front().t + options_.dwell; }

  /// The largest integral of M_D^2 over motion t that the RMS torque and the mean winding temperature allow, and
  /// which check sets it (+inf: neither is checked).
  std::pair<double, const char*> square_limit(const PairMemo& memo, std::size_t t) const {
    const double duration = cycle_duration(t), a = allowed();
    std::pair<double, const char*> out{std::numeric_limits<double>::infinity(), "rms_torque"};
    if (memo.rated_torque) out.first = *memo.rated_torque * *memo.rated_torque * a * a * duration;
    if (memo.heat > 0) {
      const double hot = (memo.max_temperature * a - memo.ambient) * memo.heat * duration;
      if (hot < out.first) out = {hot, "winding_temperature"};
    }
    return out;
  }

  /// The masses of the drives that load a joint, each within [lo_k, hi_k] (one design: lo = hi).
  struct MassBox {
    std::array<double, 3> lo{}, hi{};
  };
  static MassBox point(const std::array<double, 3>& m) { return MassBox{m, m}; }

  /// Whether the pair's peak witness refuses every mass of \p box: the change of tau_gear at the witness's sample
  /// spans an interval over the box (least_motor_torque()).
  bool peak_refuses(int j, const PairMemo& memo, const MassBox& box) const {
    const PeakWitness& w = memo.peak;
    double least = 0, most = 0;
    for (int k : loading_[static_cast<std::size_t>(j)]) {
      const std::size_t kk = static_cast<std::size_t>(k);
      const double b = unit_loads_[static_cast<std::size_t>(j)][kk][w.motion][w.sample];
      const double x = (box.lo[kk] - w.masses[kk]) * b, y = (box.hi[kk] - w.masses[kk]) * b;
      least += std::min(x, y);
      most += std::max(x, y);
    }
    if (w.gear) return memo.gear_peak && least_gear_torque(w.tau_gear, least, most) > *memo.gear_peak * allowed();
    return memo.peak_torque &&
           least_motor_torque(w.tau_gear, w.motor_side, sample(w.motion, w.sample, j).qd, memo.n, memo.eta, least,
                              most) > *memo.peak_torque * allowed();
  }

  /// Whether the pair's square witness refuses every mass of \p box (least_square_integral()).
  bool square_refuses(const PairMemo& memo, const MassBox& box) const {
    const SquareWitness& w = memo.square;
    std::array<double, 3> d_lo{}, d_hi{};
    for (std::size_t k = 0; k < 3; ++k) {
      d_lo[k] = box.lo[k] - w.masses[k];
      d_hi[k] = box.hi[k] - w.masses[k];
    }
    return least_square_integral(w.sums.integral, w.sums.up, w.sums.down, memo.n, memo.eta, d_lo, d_hi) >
           square_limit(memo, w.motion).first;
  }

  /// Whether what the pair proved refuses every mass of \p box.
  bool refuses(int j, const PairMemo& memo, const MassBox& box) const {
    return memo.independent || (memo.peak.set && peak_refuses(j, memo, box)) ||
           (memo.square.set && square_refuses(memo, box));
  }

  /// The sums of a square witness, an interval at a time (the trapezoid between samples i0 and i1 of motion t).
  void add_interval(SquareSums& sums, int j, std::size_t t, double h, std::size_t i0, double m0, std::size_t i1,
                    double m1) const {
    const double half = 0.5 * h;
    sums.integral += half * (m0 * m0 + m1 * m1);
    add_products(sums, j, t, half, i0, m0, i1, m1);
  }
  void add_products(SquareSums& sums, int j, std::size_t t, double half, std::size_t i0, double m0, std::size_t i1,
                    double m1) const {
    for (int k : loading_[static_cast<std::size_t>(j)]) {
      const std::size_t kk = static_cast<std::size_t>(k);
      const auto& b = unit_loads_[static_cast<std::size_t>(j)][kk][t];
      const double y0 = m0 * b[i0], y1 = m1 * b[i1];
      sums.up[kk] += half * (std::max(y0, 0.0) + std::max(y1, 0.0));
      sums.down[kk] += half * (std::max(-y0, 0.0) + std::max(-y1, 0.0));
    }
  }

  /// Joint j's checks with the pairs chosen so far (every drive that loads j among them): the drive checks of one
  /// drive (detail::SingleDriveAccumulator, as check_drives() runs them) over what the joint carries.
  const JointOutcome& check_joint(int j) {
    const std::size_t jj = static_cast<std::size_t>(j);
    const SelectionPair& own = chosen_[jj];
    PairMemo& memo = memo_of(j, own);
    // A check that no drive's mass changes (speeds, the joint's range and rates) failed once fails for good.
    if (memo.independent) return *memo.independent;
    std::array<double, 3> masses{0, 0, 0};
    for (int k = 0; k < 3; ++k)
      if (loads_[j][k]) masses[static_cast<std::size_t>(k)] = chosen_[static_cast<std::size_t>(k)].mass;
    // The joint's loads depend on its own pair only where its own drive rides beyond it.
    const bool self = loads_[j][j];
    const Key loads_key{j, self ? own.motor : 0, self ? own.gearbox : 0, masses[0], masses[1], masses[2]};
    const Key key{j, own.motor, own.gearbox, masses[0], masses[1], masses[2]};
    const auto found = cache_.find(key);
    if (found != cache_.end()) return found->second;
    // What the pair's earlier failures prove at these masses: no dynamics needed.
    if (memo.peak.set && peak_refuses(j, memo, point(masses)))
      return refused(memo, memo.peak.gear ? "gearbox_peak_torque" : "peak_torque");
    if (memo.square.set && square_refuses(memo, point(masses))) return refused(memo, memo.square.check);

    const JointLoads& carried = loads_of(j, loads_key);
    PairCheck c{j, own, memo, masses, key, carried,
                fill_drive(base_.drives[jj], catalog_.motors[own.motor], catalog_.gearboxes[own.gearbox])};
    ++checks_run_;
    if (!memo.rated) rate(memo, c.drive);
    // What acts on the motor side (the rotor's inertia, the friction) with this pair's drive, folded as the model
    // folds it.
    c.terms.v_eps = base_.friction_regularisation;
    detail::fold_drive(c.drive, c.terms.k, j);
    if (const JointOutcome* r = quick_refusal(c)) return *r;
    if (const JointOutcome* r = hot_sample_refusal(c)) return *r;
    bool fails_for_any_mass = false;
    for (std::size_t t = 0; t < motions_.size(); ++t)
      if (const JointOutcome* r = check_motion(c, t, fails_for_any_mass)) return *r;
    if (c.out.margin >= 0) memo.fit = true;
    else note_failure(memo, c.out.first_failure.value_or("margin"));
    if (fails_for_any_mass) return *(memo.independent = c.out);
    return cache_.emplace(key, c.out).first->second;
  }

  /// One check of joint j's pair (check_joint()): the masses and key it runs at, the loads the joint carries, the
  /// pair's drive and its motor-side terms, the outcome so far.
  struct PairCheck {
    int j;
    const SelectionPair& own;
    PairMemo& memo;
    std::array<double, 3> masses;
    Key key;
    const JointLoads& carried;
    Drived drive;
    DriveTerms terms{};
    JointOutcome out{};
  };

  /// The torque on the motor side of joint c.j's gear at a sample: the rotor's inertia and the friction.
  double motor_side(const PairCheck& c, const SampleView& v) const {
    return c.terms.k.rotor(c.j) * v.qdd + detail::friction_torque(c.terms, *v.qd_all, FrictionSign::exact)(c.j);
  }

  /// The motor torque M_D at sample i of motion t.
  double motor_torque_at(const PairCheck& c, std::size_t t, std::size_t i) const {
    const SampleView v = sample(t, i, c.j);
    const double ms = motor_side(c, v);
    const double through = (c.carried.gear[t][i] + ms) - ms;
    return ms / c.drive.gear_ratio + gear_input_torque(through, v.qd, c.drive.gear_ratio, c.drive.efficiency);
  }

  /// The pair fails \p check before the full run: for good (\p independent), by a witness that refuses these masses
  /// again (\p witnessed: not kept in the cache), or at these masses.
  const JointOutcome& fail_early(PairCheck& c, const char* check, bool independent, bool witnessed = false) {
    c.out.margin = -std::numeric_limits<double>::infinity();
    c.out.first_failure = check;
    note_failure(c.memo, check);
    if (independent) return *(c.memo.independent = c.out);
    if (witnessed) return refused(c.memo, check);
    return cache_.emplace(c.key, c.out).first->second;
  }

  /// A peak refused at sample i of motion t (the gearbox's: \p gear, else the motor's) becomes the pair's witness.
  const JointOutcome& witness_peak(PairCheck& c, bool gear, std::size_t t, std::size_t i) {
    c.memo.peak = PeakWitness{true, gear, t, i, c.carried.gear[t][i], motor_side(c, sample(t, i, c.j)), c.masses};
    return fail_early(c, gear ? "gearbox_peak_torque" : "peak_torque", false, true);
  }

  /// An integral of M_D^2 refused on motion t by \p check becomes the pair's witness.
  const JointOutcome& witness_square(PairCheck& c, const char* check, std::size_t t, const SquareSums& sums) {
    c.memo.square = SquareWitness{true, check, t, sums, c.masses};
    return fail_early(c, check, false, true);
  }

  /// Quick refusals, each a check the full run would fail by more than rounding: the speeds (no mass changes them),
  /// the gearbox's peak torque, the motor's torque where the gear carries most. \return the outcome, or null.
  const JointOutcome* quick_refusal(PairCheck& c) {
    const Drived& drive = c.drive;
    const double a = allowed();
    const double speed = std::abs(drive.gear_ratio) * peak_speed_[static_cast<std::size_t>(c.j)];
    if (drive.motor.max_speed && speed > *drive.motor.max_speed * kSure) return &fail_early(c, "max_speed", true);
    if (drive.gearbox.max_input_speed && speed > *drive.gearbox.max_input_speed * kSure)
      return &fail_early(c, "gearbox_input_speed", true);
    if (drive.gearbox.peak_torque && c.carried.peak_gear > *drive.gearbox.peak_torque * a)
      return &witness_peak(c, true, c.carried.peak_motion, c.carried.peak_sample);
    if (drive.motor.peak_torque &&
        std::abs(motor_torque_at(c, c.carried.peak_motion, c.carried.peak_sample)) > *drive.motor.peak_torque * a)
      return &witness_peak(c, false, c.carried.peak_motion, c.carried.peak_sample);
    return nullptr;
  }

  /// The hot samples alone: their largest |M_D| bounds the peak from below, and the trapezoids of the intervals that
  /// end at them bound the integral of M_D^2 from below (every trapezoid adds >= 0). \return the outcome, or null.
  const JointOutcome* hot_sample_refusal(PairCheck& c) {
    const std::optional<double>& peak = c.drive.motor.peak_torque;
    if (!(peak || c.memo.rated_torque || c.memo.heat > 0)) return nullptr;
    const double a = allowed();
    for (std::size_t t = 0; t < motions_.size(); ++t) {
      const auto [square_limit_t, square_check] = square_limit(c.memo, t);
      SquareSums sums;
      for (std::size_t i : c.carried.hot[t]) {
        const double m = motor_torque_at(c, t, i);
        if (peak && std::abs(m) > *peak * a) return &witness_peak(c, false, t, i);
        if (i == 0) continue;
        add_interval(sums, c.j, t, sample(t, i, c.j).t - sample(t, i - 1, c.j).t, i - 1,
                     motor_torque_at(c, t, i - 1), i, m);
      }
      if (sums.integral > square_limit_t) return &witness_square(c, square_check, t, sums);
    }
    return nullptr;
  }

  /// The full run of the drive checks on motion t, refusing early on what only grows along the cycle (the peaks and
  /// the integral of M_D^2); the checks' worst margin goes into c.out, and \p fails_for_any_mass is set when a check
  /// that no mass changes fails. \return the outcome of an early refusal, or null.
  const JointOutcome* check_motion(PairCheck& c, std::size_t t, bool& fails_for_any_mass) {
    const Drived& drive = c.drive;
    const int j = c.j;
    const double a = allowed();
    const std::optional<double>& peak = drive.motor.peak_torque;
    const std::optional<double>& supply = drive.motor.supply_voltage;
    SingleDriveAccumulator acc;
    acc.configure(drive, /*cycle_figures=*/true);
    const std::vector<double>& g = c.carried.gear[t];
    // The integral of M_D^2 only grows: past what the RMS torque or the mean temperature allows, the pair fails.
    const auto [square_limit_t, square_check] = square_limit(c.memo, t);
    SquareSums sums;
    double t_first = 0, t_prev = 0, m_prev = 0;
    for (int pass = 1; pass <= (acc.has_heat() ? 2 : 1); ++pass) {
      for (std::size_t i = 0; i < g.size(); ++i) {
        const SampleView v = sample(t, i, j);
        const double ms = motor_side(c, v);
        const double h = i == 0 ? 0.0 : v.t - t_prev;
        if (acc.add(v.t, h, i == 0, pass, v.q, v.qd, v.qdd, g[i] + ms, ms, 0.0) !=
            SingleDriveAccumulator::Overflow::none)
          throw Error("drive selection: the loads of joint " + std::to_string(j + 1) + " overflow with motor " +
                      catalog_.motors[c.own.motor].key + " and gearbox " + catalog_.gearboxes[c.own.gearbox].key);
        if (i == 0) t_first = v.t;
        t_prev = v.t;
        if (pass != 1) continue;
        const DriveFigures& f = acc.figures();
        const double m = acc.last_motor_torque();
        if (i > 0) add_products(sums, j, t, 0.5 * h, i - 1, m_prev, i, m);
        m_prev = m;
        if (peak && f.peak_torque > *peak * a) return &witness_peak(c, false, t, i);
        if (acc.torque_square_integral() > square_limit_t) {
          sums.integral = acc.torque_square_integral();
          return &witness_square(c, square_check, t, sums);
        }
        if (supply && f.peak_voltage && *f.peak_voltage > *supply * a) return &fail_early(c, "voltage", false);
        if (drive.gearbox.peak_torque && f.peak_gear_torque > *drive.gearbox.peak_torque * a)
          return &witness_peak(c, true, t, i);
      }
      const double duration = t_prev - t_first;
      if (pass == 1) {
        acc.finish_cycle(duration);
        acc.start_steady_cycle(duration);
      } else {
        acc.finish_heat(drive.motor.ambient_temperature);
      }
    }
    const DriveReport r = acc.report(drive, base_.limits[static_cast<std::size_t>(j)], j);
    for (const DriveCheck& check : r.checks) {
      if (!check.ok && !c.out.first_failure) c.out.first_failure = check.name();
      if (!check.ok && is_mass_independent(check.kind)) fails_for_any_mass = true;
      if (check.margin < c.out.margin) {
        c.out.margin = check.margin;
        c.out.worst = check;
        c.out.worst_motion = t;
      }
    }
    return nullptr;
  }

  /// The outcome of a pair refused by what it proved before.
  const JointOutcome& refused(PairMemo& memo, const char* check) {
    note_failure(memo, check);
    refused_.margin = -std::numeric_limits<double>::infinity();
    refused_.worst.reset();
    refused_.worst_motion = 0;
    refused_.first_failure = check;
    return refused_;
  }

  static void note_failure(PairMemo& memo, const std::string& check) {
    if (!memo.failed) memo.first_check = check;
    memo.failed = true;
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
      best_.clear();
      if (!tighten_bounds()) break;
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
  std::array<std::map<std::string, std::size_t>, 3> speed_by_check_;
  std::array<double, 3> peak_speed_{};  // max |qd_j| over every motion
  std::array<std::vector<int>, 3> loading_;  // loading_[j]: the other drives whose masses load joint j
  std::array<std::array<std::vector<std::vector<double>>, 3>, 3> unit_loads_;
  std::array<std::vector<std::uint32_t>, 3> memo_slot_;  // per pair id: 1 + its place in memos_, 0: none yet
  std::array<std::deque<PairMemo>, 3> memos_;
  JointOutcome refused_;
  std::vector<DriveDesign> best_;
  double threshold_ = 0;
  bool strict_ = false;
  std::size_t checks_run_ = 0;
  SelectionResult result_;
};

/// The rounding allowance of the bounds from a failure, relative to the sizes they sum.
constexpr double kWitnessRounding = 1e-12;

/// The least |v| over values between u and v (0 where they differ in sign).
inline double least_between(double u, double v) {
  return (u > 0 && v > 0) || (u < 0 && v < 0) ? std::min(std::abs(u), std::abs(v)) : 0.0;
}

inline double least_motor_torque(double tau_gear, double motor_side, double qd, double n, double eta, double least,
                                 double most) {
  auto motor = [&](double change) { return motor_side / n + gear_input_torque(tau_gear + change, qd, n, eta); };
  const double size = std::abs(motor_side) + std::abs(tau_gear) + std::max(std::abs(least), std::abs(most));
  return least_between(motor(least), motor(most)) - kWitnessRounding * size / (std::abs(n) * std::min(eta, 1.0));
}

inline double least_gear_torque(double tau_gear, double least, double most) {
  const double size = std::abs(tau_gear) + std::max(std::abs(least), std::abs(most));
  return least_between(tau_gear + least, tau_gear + most) - kWitnessRounding * size;
}

inline double least_square_integral(double integral, const std::array<double, 3>& up, const std::array<double, 3>& down,
                                    double n, double eta, const std::array<double, 3>& d_lo,
                                    const std::array<double, 3>& d_hi) {
  const double a = 1 / (n * eta), b = eta / n;
  const double c_lo = std::min(a, b), c_hi = std::max(a, b), steepest = std::max(std::abs(a), std::abs(b));
  double bound = integral, size = integral;
  for (std::size_t k = 0; k < 3; ++k) {
    // The least of sum_i c_i X_i over c_i in [c_lo, c_hi], X_i = d w_i M_i b_k,i: c_lo X+ - c_hi X-.
    auto change = [&](double d) {
      const double toward = d >= 0 ? up[k] : down[k], against = d >= 0 ? down[k] : up[k];
      return 2 * std::abs(d) * (c_lo * toward - c_hi * against);
    };
    double least = std::min(change(d_lo[k]), change(d_hi[k]));
    if (d_lo[k] < 0 && d_hi[k] > 0) least = std::min(least, 0.0);
    bound += least;
    size += 2 * std::max(std::abs(d_lo[k]), std::abs(d_hi[k])) * steepest * (up[k] + down[k]);
  }
  return bound - kWitnessRounding * size;
}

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
