// The Pinocchio benchmarks of rpr_bench: RNEA, ABA and CRBA, and the derivatives of RNEA and ABA
// (computeRNEADerivatives, computeABADerivatives), on the same models and states as rpr's benchmarks.
//
// Pinocchio's intended usage: one pinocchio::Data per model, allocated once outside the timed loop, the algorithms
// writing into it. The friction F(qd) of docs/model.md is not part of a Pinocchio model, so the inverse- and
// forward-dynamics loops add it exactly as rpr does: rnea(q, qd, qdd) + F(qd) against rpr::inverse_dynamics, and
// aba(q, qd, tau - F(qd)) against rpr::forward_dynamics (rpr_bench::friction, bench/pinocchio_models.hpp).
// CRBA fills only the upper triangle of data.M (Pinocchio's convention); it is timed as it is, without the
// symmetrisation (the cross-check symmetrises it), whereas rpr::mass_matrix returns the full matrix.
// The derivatives take the friction in the same way: computeRNEADerivatives(q, qd, qdd) with dF/dqd added to
// data.dtau_dv, against rpr::inverse_dynamics_derivatives; computeABADerivatives(q, qd, tau - F(qd)) with
// -M^-1 dF/dqd added to data.ddq_dv (the chain rule through tau - F(qd)), against rpr::forward_dynamics_derivatives.
// Both with the exact sign, whose derivative is taken as 0 (rpr_bench::friction_derivative).
#include "pinocchio_side.hpp"

#include <array>
#include <utility>

#include <pinocchio/algorithm/aba-derivatives.hpp>
#include <pinocchio/algorithm/aba.hpp>
#include <pinocchio/algorithm/crba.hpp>
#include <pinocchio/algorithm/rnea-derivatives.hpp>
#include <pinocchio/algorithm/rnea.hpp>

#include "pinocchio_case.hpp"

namespace rpr_bench {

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

/// d tau/d q, d tau/d qd (dF/dqd added) and M in data.dtau_dq, data.dtau_dv, data.M (upper triangle).
void rnea_derivatives(const PinocchioCase& c, pinocchio::Data& data, const State& s) {
  pinocchio::computeRNEADerivatives(c.model, data, s.q, s.qd, s.qdd);
  data.dtau_dv.diagonal() += c.friction_derivative();
}

/// d qdd/d q, d qdd/d qd and M^-1 in data.ddq_dq, data.ddq_dv, data.Minv, at the joint force tau - F(qd):
/// d qdd/d qd = ddq_dv(tau - F) - M^-1 dF/dqd, column j of M^-1 scaled by dF_j/dqd_j.
void aba_derivatives(const PinocchioCase& c, pinocchio::Data& data, const State& s) {
  const Eigen::Vector3d u = s.tau - c.friction(s.qd);
  pinocchio::computeABADerivatives(c.model, data, s.q, s.qd, u);
  const Eigen::Vector3d dF = c.friction_derivative();
  for (int j = 0; j < 3; ++j) data.ddq_dv.col(j) -= dF(j) * data.Minv.col(j);
}

void rnea_derivatives_loop(benchmark::State& st, const PinocchioCase& c) {
  cycle(st, c, [&c](pinocchio::Data& data, const State& s) {
    rnea_derivatives(c, data, s);
    benchmark::DoNotOptimize(data.dtau_dq.data());
    benchmark::DoNotOptimize(data.dtau_dv.data());
    benchmark::DoNotOptimize(data.M.data());
    benchmark::ClobberMemory();
  });
}

void aba_derivatives_loop(benchmark::State& st, const PinocchioCase& c) {
  cycle(st, c, [&c](pinocchio::Data& data, const State& s) {
    aba_derivatives(c, data, s);
    benchmark::DoNotOptimize(data.ddq_dq.data());
    benchmark::DoNotOptimize(data.ddq_dv.data());
    benchmark::DoNotOptimize(data.Minv.data());
    benchmark::ClobberMemory();
  });
}

/// The upper triangle of \p A copied into its lower one.
Eigen::Matrix3d symmetric_from_upper(const Eigen::MatrixXd& A) {
  Eigen::Matrix3d S = A;
  S.triangularView<Eigen::StrictlyLower>() = S.transpose().triangularView<Eigen::StrictlyLower>();
  return S;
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
    r.M = symmetric_from_upper(data.M);
    rnea_derivatives(c, data, s);
    r.dtau_dq = data.dtau_dq;
    r.dtau_dqd = data.dtau_dv;
    r.dtau_dqdd = symmetric_from_upper(data.M);
    aba_derivatives(c, data, s);
    r.dqdd_dq = data.ddq_dq;
    r.dqdd_dqd = data.ddq_dv;
    r.dqdd_dtau = symmetric_from_upper(data.Minv);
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
  else if (algorithm == "rnea_derivatives")
    loop = rnea_derivatives_loop;
  else if (algorithm == "aba_derivatives")
    loop = aba_derivatives_loop;
  else
    throw std::invalid_argument("register_pinocchio_benchmark: unknown algorithm " + algorithm);
  const std::string name = "pinocchio/" + algorithm + "/scheme" + std::to_string(c->scheme);
  return benchmark::RegisterBenchmark(name.c_str(), [c, loop](benchmark::State& st) { loop(st, *c); });
}

std::string pinocchio_version() { return PINOCCHIO_VERSION; }

}  // namespace rpr_bench
