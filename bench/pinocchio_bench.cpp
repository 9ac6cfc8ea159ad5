// The Pinocchio benchmarks of rpr_bench: RNEA, ABA and CRBA on the same models and states as rpr's benchmarks.
//
// Pinocchio's intended usage: one pinocchio::Data per model, allocated once outside the timed loop, the algorithms
// writing into it. The friction F(qd) of docs/model.md is not part of a Pinocchio model, so the inverse- and
// forward-dynamics loops add it exactly as rpr does: rnea(q, qd, qdd) + F(qd) against rpr::inverse_dynamics, and
// aba(q, qd, tau - F(qd)) against rpr::forward_dynamics (rpr_bench::friction, bench/pinocchio_models.hpp).
// CRBA fills only the upper triangle of data.M (Pinocchio's convention); it is timed as it is, without the
// symmetrisation (the cross-check symmetrises it), whereas rpr::mass_matrix returns the full matrix.
#include "pinocchio_side.hpp"

#include <array>
#include <utility>

#include <pinocchio/algorithm/aba.hpp>
#include <pinocchio/algorithm/crba.hpp>
#include <pinocchio/algorithm/rnea.hpp>

#include "pinocchio_models.hpp"

namespace rpr_bench {

struct PinocchioCase {
  int scheme;
  pinocchio::Model model;
  std::array<double, 3> gear_ratio, viscous, coulomb;
  std::vector<State> states;

  Eigen::Vector3d friction(const Eigen::Vector3d& qd) const {
    return rpr_bench::friction(gear_ratio, viscous, coulomb, qd);
  }
};

namespace {

/// The layout of rpr_bench::body_inertia: mass, com, then the tensor entries Ixx, Iyy, Izz, Ixy, Ixz, Iyz.
std::array<double, 10> pack(const rpr::RigidBodyd& b) {
  const std::array<double, 6> e = b.inertia_entries();
  return {b.mass, b.com.x(), b.com.y(), b.com.z(), e[0], e[1], e[2], e[3], e[4], e[5]};
}

/// The timed loop shared by the Pinocchio benchmarks: f(data, state) on a new state every iteration, with one
/// pinocchio::Data allocated once, outside the timed loop.
template <typename F> void cycle(benchmark::State& st, const PinocchioCase& c, F f) {
  pinocchio::Data data(c.model);
  std::size_t i = 0;
  for (auto _ : st) {
    f(data, c.states[i]);
    i = (i + 1) & (kStates - 1);
  }
}

void rnea_loop(benchmark::State& st, const PinocchioCase& c) {
  cycle(st, c, [&c](pinocchio::Data& data, const State& s) {
    Eigen::Vector3d tau = pinocchio::rnea(c.model, data, s.q, s.qd, s.qdd) + c.friction(s.qd);
    benchmark::DoNotOptimize(tau);
  });
}

void aba_loop(benchmark::State& st, const PinocchioCase& c) {
  cycle(st, c, [&c](pinocchio::Data& data, const State& s) {
    const Eigen::Vector3d u = s.tau - c.friction(s.qd);
    Eigen::Vector3d qdd = pinocchio::aba(c.model, data, s.q, s.qd, u);
    benchmark::DoNotOptimize(qdd);
  });
}

void crba_loop(benchmark::State& st, const PinocchioCase& c) {
  cycle(st, c, [&c](pinocchio::Data& data, const State& s) {
    pinocchio::crba(c.model, data, s.q);
    benchmark::DoNotOptimize(data.M);
    benchmark::ClobberMemory();
  });
}

}  // namespace

std::shared_ptr<PinocchioCase> make_pinocchio_case(int scheme, const rpr::Parametersd& p,
                                                   const std::vector<State>& states) {
  std::array<std::array<double, 10>, 4> bodies{pack(p.links[0]), pack(p.links[1]), pack(p.links[2]), pack(p.payload)};
  std::array<double, 3> armature{}, gear{}, viscous{}, coulomb{};
  for (int j = 0; j < 3; ++j) {
    const rpr::Drived& d = p.drives[static_cast<std::size_t>(j)];
    armature[j] = d.rotor_inertia * d.gear_ratio * d.gear_ratio;
    gear[j] = d.gear_ratio;
    viscous[j] = d.viscous;
    coulomb[j] = d.coulomb;
  }
  auto c = std::make_shared<PinocchioCase>(PinocchioCase{
      scheme,
      build_pinocchio_model(scheme, p.lengths, {p.gravity.x(), p.gravity.y(), p.gravity.z()}, bodies, armature), gear,
      viscous, coulomb, states});
  return c;
}

std::vector<PinocchioResult> pinocchio_evaluate(const PinocchioCase& c) {
  pinocchio::Data data(c.model);
  std::vector<PinocchioResult> out;
  out.reserve(c.states.size());
  for (const State& s : c.states) {
    PinocchioResult r;
    r.tau = pinocchio::rnea(c.model, data, s.q, s.qd, s.qdd) + c.friction(s.qd);
    r.qdd = pinocchio::aba(c.model, data, s.q, s.qd, Eigen::Vector3d(s.tau - c.friction(s.qd)));
    pinocchio::crba(c.model, data, s.q);
    data.M.triangularView<Eigen::StrictlyLower>() = data.M.transpose().triangularView<Eigen::StrictlyLower>();
    r.M = data.M;
    out.push_back(r);
  }
  return out;
}

benchmark::internal::Benchmark* register_pinocchio_benchmark(const std::shared_ptr<PinocchioCase>& c,
                                                             const std::string& algorithm) {
  void (*loop)(benchmark::State&, const PinocchioCase&) = nullptr;
  if (algorithm == "rnea")
    loop = rnea_loop;
  else if (algorithm == "aba")
    loop = aba_loop;
  else if (algorithm == "crba")
    loop = crba_loop;
  else
    throw std::invalid_argument("register_pinocchio_benchmark: unknown algorithm " + algorithm);
  const std::string name = "pinocchio/" + algorithm + "/scheme" + std::to_string(c->scheme);
  return benchmark::RegisterBenchmark(name.c_str(), [c, loop](benchmark::State& st) { loop(st, *c); });
}

std::string pinocchio_version() { return PINOCCHIO_VERSION; }

}  // namespace rpr_bench
