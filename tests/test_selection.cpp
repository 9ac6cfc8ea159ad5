// The selection of drives from catalogs (rpr/sizing/selection.hpp) against enumerating every design with the drive
// checks: the lightest fitting design, the best K, the largest worst margin and the Pareto front, for every scheme;
// the same with winding temperatures, a dwell and drives off the joints' axes; the couplings (the heavier drive 3
// makes joints 1 and 2 need more); what an infeasible task reports; the bounds a refusal gives at other masses
// against evaluating the motor torques there.
#include <catch2/catch.hpp>
#include <array>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "test_support.hpp"

namespace {

/// A small generated catalog (test data, not real parts): motors of growing torque and mass, rotary gears of several
/// ratios and ratings, two screws. Every pair compatible.
rpr::Catalog generated_catalog() {
  rpr::Catalog c;
  for (int k = 0; k < 4; ++k) {
    rpr::MotorPart m;
    m.key = "TM_" + std::to_string(k);
    m.mass = 0.3 * std::pow(1.6, k);
    m.inertia = 1e-5 * std::pow(1.7, k);
    m.max_cont_torque = 0.08 * std::pow(1.9, k);
    m.max_int_torque = 3 * *m.max_cont_torque;
    m.max_int_speed = 700;
    m.torque_constant = 0.06;
    m.resistance = 0.8;
    m.voltage = 48;
    c.motors.push_back(m);
  }
  const double ratios[4] = {40, 60, 100, 140};
  for (int k = 0; k < 4; ++k) {
    rpr::GearboxPart g;
    g.key = "TG_" + std::to_string(k);
    g.type = "planetary";
    g.ratio = ratios[k];
    g.mass = 0.5 + 0.25 * k;
    g.inertia = 2e-6 * (1 + k);
    g.efficiency = 0.8;
    g.max_int_torque = 40 + 30 * k;
    g.max_cont_torque = 20 + 15 * k;
    g.max_input_speed = 650;
    c.gearboxes.push_back(g);
  }
  for (int k = 0; k < 2; ++k) {
    rpr::GearboxPart g;
    g.key = "TS_" + std::to_string(k);
    g.type = "screw";
    g.kind = rpr::TransmissionKind::linear;
    g.ratio = 600 + 900 * k;
    g.mass = 1.0 + 0.4 * k;
    g.inertia = 2e-5;
    g.efficiency = 0.85;
    g.max_int_torque = 4000;
    g.max_input_speed = 650;
    c.gearboxes.push_back(g);
  }
  return c;
}

/// A smooth motion inside the example arm's ranges: q_j = middle + a sin(w t), 120 samples over 2 s.
std::vector<rpr::MotionSample> motion(const rpr::Parametersd& p, double scale) {
  std::vector<rpr::MotionSample> out;
  const double w = 2 * M_PI / 2.0;
  for (int i = 0; i < 120; ++i) {
    rpr::MotionSample s;
    s.t = 2.0 * i / 119.0;
    for (int j = 0; j < 3; ++j) {
      const rpr::JointLimit& l = p.limits[static_cast<std::size_t>(j)];
      const double mid = 0.5 * (l.lower + l.upper), a = scale * 0.25 * (l.upper - l.lower);
      s.q(j) = mid + a * std::sin(w * s.t);
      s.qd(j) = a * w * std::cos(w * s.t);
      s.qdd(j) = -a * w * w * std::sin(w * s.t);
    }
    out.push_back(s);
  }
  return out;
}

/// The example arm without acceleration and velocity limits that the motion might break (only the drives decide).
rpr::Parametersd arm(int scheme) {
  rpr::Parametersd p = rpr::example_parameters(scheme);
  for (rpr::JointLimit& l : p.limits) l = rpr::JointLimit(l.lower, l.upper);
  return p;
}

struct Enumerated {
  double mass, margin;
  bool fits;
};

/// The same parts with their windings' heat (the temperature limit binds for some pairs).
rpr::Catalog heated_catalog() {
  rpr::Catalog c = generated_catalog();
  for (std::size_t k = 0; k < c.motors.size(); ++k) {
    rpr::MotorPart& m = c.motors[k];
    m.rth1 = 0.6;
    m.rth2 = 0.4;
    m.thermal_time_constant = 15 + 10 * static_cast<double>(k);
    m.max_temperature = 38 + 9 * static_cast<double>(k);
  }
  return c;
}

/// Every design, checked whole with check_drives().
template <int N>
std::vector<Enumerated> enumerate(const rpr::Parametersd& p, const rpr::Catalog& c,
                                  const std::vector<std::vector<rpr::MotionSample>>& motions, double dwell = 0) {
  rpr::DriveCheckOptions options;
  options.dwell = dwell;
  std::vector<Enumerated> out;
  auto serves = [&](std::size_t g, int j) { return rpr::serves_joint(c.gearboxes[g], j); };
  for (std::size_t m1 = 0; m1 < c.motors.size(); ++m1)
    for (std::size_t g1 = 0; g1 < c.gearboxes.size(); ++g1)
      for (std::size_t m2 = 0; m2 < c.motors.size(); ++m2)
        for (std::size_t g2 = 0; g2 < c.gearboxes.size(); ++g2)
          for (std::size_t m3 = 0; m3 < c.motors.size(); ++m3)
            for (std::size_t g3 = 0; g3 < c.gearboxes.size(); ++g3) {
              if (!serves(g1, 0) || !serves(g2, 1) || !serves(g3, 2)) continue;
              rpr::DriveDesign d;
              d.drives[0].motor = m1, d.drives[0].gearbox = g1;
              d.drives[1].motor = m2, d.drives[1].gearbox = g2;
              d.drives[2].motor = m3, d.drives[2].gearbox = g3;
              const rpr::Model<double, N> model(rpr::with_design(p, c, d));
              double margin = std::numeric_limits<double>::infinity();
              for (const auto& motion : motions) {
                const rpr::DriveCheckReport r = rpr::check_drives(model, motion, options);
                for (const rpr::DriveReport& dr : r.drives)
                  for (const rpr::DriveCheck& check : dr.checks) margin = std::min(margin, check.margin);
              }
              const double mass = *c.motors[m1].mass + *c.gearboxes[g1].mass + *c.motors[m2].mass +
                                  *c.gearboxes[g2].mass + *c.motors[m3].mass + *c.gearboxes[g3].mass;
              out.push_back({mass, margin, margin >= 0});
            }
  return out;
}

/// select_drives() against enumerate(): the best K by mass, the largest worst margin, the Pareto front.
template <int N>
void compare_with_enumeration(const rpr::Parametersd& p, const rpr::Catalog& c,
                              const std::vector<std::vector<rpr::MotionSample>>& motions, double dwell) {
  const std::vector<Enumerated> all = enumerate<N>(p, c, motions, dwell);
  std::vector<double> fitting;
  double best_margin = -std::numeric_limits<double>::infinity();
  for (const Enumerated& e : all)
    if (e.fits) fitting.push_back(e.mass), best_margin = std::max(best_margin, e.margin);
  std::sort(fitting.begin(), fitting.end());
  INFO("scheme " << N << ": " << fitting.size() << " of " << all.size() << " designs fit");
  REQUIRE(!fitting.empty());
  REQUIRE(fitting.size() < all.size());  // the catalog is tight enough that the choice matters

  rpr::SelectionOptions o;
  o.top = 4;
  o.dwell = dwell;
  const rpr::SelectionResult r = rpr::select_drives(rpr::Model<double, N>(p), motions, c, o);
  REQUIRE(r.designs.size() == std::min<std::size_t>(4, fitting.size()));
  for (std::size_t k = 0; k < r.designs.size(); ++k) {
    CHECK(r.designs[k].mass == Approx(fitting[k]).epsilon(1e-12));
    CHECK(r.designs[k].worst_margin >= 0);
  }
  // The search checked far fewer designs than there are.
  CHECK(r.designs_visited < all.size());

  // The largest worst margin.
  o.objective = rpr::SelectionObjective::margin;
  o.top = 1;
  o.pareto = false;
  const rpr::SelectionResult by_margin = rpr::select_drives(rpr::Model<double, N>(p), motions, c, o);
  REQUIRE(by_margin.designs.size() == 1);
  CHECK(by_margin.designs[0].worst_margin == Approx(best_margin).epsilon(1e-12));

  // The Pareto front: every fitting design not beaten by a lighter-or-equal one of larger-or-equal margin.
  std::vector<Enumerated> front;
  for (const Enumerated& e : all) {
    if (!e.fits) continue;
    bool dominated = false;
    for (const Enumerated& f : all)
      dominated = dominated || (f.fits && f.mass <= e.mass && f.margin >= e.margin &&
                                (f.mass < e.mass || f.margin > e.margin));
    if (!dominated) front.push_back(e);
  }
  std::sort(front.begin(), front.end(), [](const Enumerated& a, const Enumerated& b) { return a.mass < b.mass; });
  front.erase(std::unique(front.begin(), front.end(),
                          [](const Enumerated& a, const Enumerated& b) {
                            return a.mass == b.mass && a.margin == b.margin;
                          }),
              front.end());
  REQUIRE(r.pareto.size() == std::min<std::size_t>(front.size(), 20));
  for (std::size_t k = 0; k < r.pareto.size(); ++k) {
    CHECK(r.pareto[k].mass == Approx(front[k].mass).epsilon(1e-12));
    CHECK(r.pareto[k].worst_margin == Approx(front[k].margin).epsilon(1e-12));
  }
}

}  // namespace

TEMPLATE_LIST_TEST_CASE("selection: the same best designs, margin and Pareto front as enumerating every design",
                        "[selection]", rpr_test::DoubleCases) {
  constexpr int N = TestType::scheme;
  const rpr::Parametersd p = arm(N);
  const std::vector<std::vector<rpr::MotionSample>> motions{motion(p, 1.0), motion(p, 0.6)};
  compare_with_enumeration<N>(p, generated_catalog(), motions, 0);
}

// What a pair's failure proves at other masses (the witnesses of the search) is exercised where the winding
// temperature binds, with a dwell, and with drive 2 off joint 1's axis and drive 3 off the slide's line: joint 1
// then carries two drives whose masses change its torques with either sign along the motion.
TEMPLATE_LIST_TEST_CASE("selection: as enumerating with winding temperatures, a dwell and drives off the joints' axes",
                        "[selection]", rpr_test::DoubleCases) {
  constexpr int N = TestType::scheme;
  rpr::Parametersd p = arm(N);
  p.drives[1].mount = rpr::DriveMount::on_link(1, rpr::Vector3d(0.12, -0.05, 0.03));
  p.drives[2].mount = rpr::DriveMount::on_link(2, rpr::Vector3d(-0.08, 0.06, -0.1));
  const std::vector<std::vector<rpr::MotionSample>> motions{motion(p, 1.0), motion(p, 0.6)};
  compare_with_enumeration<N>(p, heated_catalog(), motions, 0.7);
}

TEST_CASE("selection: the written design fits, and its drives' masses load the joints that carry them",
          "[selection]") {
  const rpr::Parametersd p = arm(1);
  const rpr::Catalog c = generated_catalog();
  const std::vector<std::vector<rpr::MotionSample>> motions{motion(p, 1.0)};
  const rpr::SelectionResult r = rpr::select_drives(rpr::Model1d(p), motions, c);
  REQUIRE(r.feasible());
  const rpr::Parametersd best = rpr::with_design(p, c, r.designs.front());
  CHECK(rpr::check_drives(rpr::Model1d(best), motions[0]).fits());
  // Its masses are in the model: drive 3's on link 2 raises what the slide carries.
  CHECK(best.drives[2].mass() == Approx(r.designs.front().drives[2].mass));
  CHECK(rpr::Model1d(best).link_bodies()[1].mass == Approx(p.links[1].mass + best.drives[2].mass()));
}

TEST_CASE("selection: a task no design meets says which joint and which check exclude the parts", "[selection]") {
  const rpr::Parametersd p = arm(1);
  rpr::Catalog c = generated_catalog();
  for (rpr::MotorPart& m : c.motors) m.max_int_speed = 1;  // no motor turns fast enough
  const std::vector<std::vector<rpr::MotionSample>> motions{motion(p, 1.0)};
  const rpr::SelectionResult r = rpr::select_drives(rpr::Model1d(p), motions, c);
  CHECK(!r.feasible());
  CHECK(r.joints[2].never_fit == r.joints[2].pairs);
  std::size_t counted = 0;
  for (const auto& entry : r.joints[2].by_check) counted += entry.second;
  CHECK(counted == r.joints[2].pairs);
  // Parts without a mass are left out, and said so.
  c = generated_catalog();
  c.motors[0].mass.reset();
  const rpr::SelectionResult s = rpr::select_drives(rpr::Model1d(p), motions, c);
  REQUIRE(s.left_out.size() == 1);
  CHECK(s.left_out[0] == "TM_0: no mass");
  rpr::SelectionOptions bad;
  bad.top = 0;
  CHECK_THROWS_WITH(rpr::select_drives(rpr::Model1d(p), motions, c, bad), Catch::Contains("top"));
}

// The bounds the search draws from a pair's failure (rpr/sizing/selection.hpp: the torque through the gear affine in
// the masses of the drives that load the joint) against evaluating the motor torques at masses across the range:
// random gears, efficiencies, loads and sample times, M_D and its trapezoidal integral computed directly.
TEST_CASE("selection: what a failure proves at other masses holds for every mass in the range", "[selection]") {
  std::mt19937 rng(20261224);
  auto uniform = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
  constexpr int K = 40;
  int tight = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const double n = (trial % 2 ? -1 : 1) * uniform(5, 200), eta = uniform(0.4, 1.0);
    std::array<double, K> t{}, gear{}, side{}, qd{};
    std::array<std::array<double, K>, 3> b{};
    for (int i = 0; i < K; ++i) {
      t[i] = i == 0 ? 0.0 : t[i - 1] + uniform(0.001, 0.05);
      gear[i] = uniform(-5, 5);
      side[i] = uniform(-1, 1);
      qd[i] = uniform(-1, 1);
      for (auto& bk : b) bk[i] = uniform(-2, 2);
    }
    std::array<double, 3> a{}, lo{}, hi{};
    for (std::size_t k = 0; k < 3; ++k) {
      a[k] = uniform(0, 3);
      lo[k] = trial % 5 == 0 ? a[k] : uniform(0, 3);  // every fifth box is the point a itself
      hi[k] = trial % 5 == 0 ? a[k] : lo[k] + uniform(0, 3);
    }
    auto change_at = [&](const std::array<double, 3>& m, int i) {
      double c = 0;
      for (std::size_t k = 0; k < 3; ++k) c += (m[k] - a[k]) * b[k][static_cast<std::size_t>(i)];
      return c;
    };
    auto motor = [&](const std::array<double, 3>& m, int i) {
      const std::size_t u = static_cast<std::size_t>(i);
      return side[u] / n + rpr::gear_input_torque(gear[u] + change_at(m, i), qd[u], n, eta);
    };
    auto square_integral = [&](const std::array<double, 3>& m) {
      double J = 0;
      for (int i = 1; i < K; ++i) {
        const double m0 = motor(m, i - 1), m1 = motor(m, i);
        J += 0.5 * (t[static_cast<std::size_t>(i)] - t[static_cast<std::size_t>(i) - 1]) * (m0 * m0 + m1 * m1);
      }
      return J;
    };
    // The sums S+_k, S-_k with each sample's own trapezoid weight.
    std::array<double, 3> up{}, down{};
    for (int i = 0; i < K; ++i) {
      const std::size_t u = static_cast<std::size_t>(i);
      const double w = 0.5 * ((i > 0 ? t[u] - t[u - 1] : 0.0) + (i + 1 < K ? t[u + 1] - t[u] : 0.0));
      for (std::size_t k = 0; k < 3; ++k) {
        const double y = w * motor(a, i) * b[k][u];
        (y > 0 ? up[k] : down[k]) += std::abs(y);
      }
    }
    std::array<double, 3> d_lo{}, d_hi{};
    for (std::size_t k = 0; k < 3; ++k) d_lo[k] = lo[k] - a[k], d_hi[k] = hi[k] - a[k];
    const double bound = rpr::detail::least_square_integral(square_integral(a), up, down, n, eta, d_lo, d_hi);
    // The masses tried: the box's corners and random points inside.
    std::vector<std::array<double, 3>> tried;
    for (int corner = 0; corner < 8; ++corner)
      tried.push_back({corner & 1 ? hi[0] : lo[0], corner & 2 ? hi[1] : lo[1], corner & 4 ? hi[2] : lo[2]});
    for (int r = 0; r < 40; ++r) tried.push_back({uniform(lo[0], hi[0]), uniform(lo[1], hi[1]), uniform(lo[2], hi[2])});
    const int i = trial % K;
    // The change of tau_gear over the box is extreme at its corners.
    double least = std::numeric_limits<double>::infinity(), most = -least;
    for (int corner = 0; corner < 8; ++corner) {
      least = std::min(least, change_at(tried[static_cast<std::size_t>(corner)], i));
      most = std::max(most, change_at(tried[static_cast<std::size_t>(corner)], i));
    }
    const double peak = rpr::detail::least_motor_torque(gear[static_cast<std::size_t>(i)], side[static_cast<std::size_t>(i)],
                                                        qd[static_cast<std::size_t>(i)], n, eta, least, most);
    const double gear_peak = rpr::detail::least_gear_torque(gear[static_cast<std::size_t>(i)], least, most);
    double smallest_motor = std::numeric_limits<double>::infinity();
    for (const auto& m : tried) {
      INFO("trial " << trial << ", masses " << m[0] << ", " << m[1] << ", " << m[2]);
      REQUIRE(square_integral(m) >= bound);
      REQUIRE(std::abs(motor(m, i)) >= peak);
      REQUIRE(std::abs(gear[static_cast<std::size_t>(i)] + change_at(m, i)) >= gear_peak);
      smallest_motor = std::min(smallest_motor, std::abs(motor(m, i)));
    }
    // Not vacuous: at the point a the integral's bound is the integral, and where M_D keeps its sign over the box the
    // peak's bound is the least |M_D| of the corners.
    if (trial % 5 == 0) CHECK(bound == Approx(square_integral(a)).epsilon(1e-9));
    if (peak > 0) {
      CHECK(peak == Approx(smallest_motor).epsilon(1e-9));
      ++tight;
    }
  }
  CHECK(tight > 30);
}
