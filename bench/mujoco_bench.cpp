// The MuJoCo benchmarks of rpr_bench: MuJoCo's own RK4 (mj_step with integrator RK4: four mj_forward passes per
// step) over the free-motion case (bench/simulation_cases.hpp), on MJCF models written from docs/model.md's
// frames (bench/mujoco_models.hpp). One mjData per model, allocated once; every iteration resets it (mj_resetData),
// sets the initial state and steps through the whole 2 s.
#include "mujoco_side.hpp"

#include <array>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <memory>
#include <random>

#include <mujoco/mujoco.h>

#include "mujoco_models.hpp"

namespace rpr_bench {

namespace {

struct MujocoCase {
  FreeMotionCase c;
  mjModel* m = nullptr;
  mjData* d = nullptr;
  std::map<double, long> steps_for_target;

  explicit MujocoCase(int scheme) : c(free_motion_case(scheme)) {
    const std::string xml = mujoco_xml(scheme, c.parameters, 1e-3);
    char error[1000] = "";
    mjSpec* spec = mj_parseXMLString(xml.c_str(), nullptr, error, sizeof error);
    if (spec != nullptr) {
      m = mj_compile(spec, nullptr);
      if (m == nullptr) std::snprintf(error, sizeof error, "%s", mjs_getError(spec));
      mj_deleteSpec(spec);
    }
    if (m == nullptr) {
      std::fprintf(stderr, "rpr_bench: MuJoCo rejects the model of scheme %d: %s\n%s", scheme, error, xml.c_str());
      std::exit(EXIT_FAILURE);
    }
    d = mj_makeData(m);
  }
  ~MujocoCase() {
    mj_deleteData(d);
    mj_deleteModel(m);
  }
  MujocoCase(const MujocoCase&) = delete;
  MujocoCase& operator=(const MujocoCase&) = delete;

  void set_state(const rpr::Vector3d& q, const rpr::Vector3d& qd) {
    for (int j = 0; j < 3; ++j) {
      d->qpos[j] = q(j);
      d->qvel[j] = qd(j);
    }
  }
  /// The whole free motion in \p steps RK4 steps; the final state in q, qd.
  void run(long steps, rpr::Vector3d& q, rpr::Vector3d& qd) {
    m->opt.timestep = c.duration / static_cast<double>(steps);
    mj_resetData(m, d);
    set_state(c.q0, c.qd0);
    for (long k = 0; k < steps; ++k) mj_step(m, d);
    for (int j = 0; j < 3; ++j) {
      q(j) = d->qpos[j];
      qd(j) = d->qvel[j];
    }
  }
};

/// MuJoCo's qacc against rpr::forward_dynamics on random states and joint forces (applied as qfrc_applied).
void check_against_rpr(MujocoCase& mc, int scheme) {
  std::mt19937_64 rng(20261213u + static_cast<unsigned>(scheme));
  std::uniform_real_distribution<double> angle(-3.14159, 3.14159), slide(0.05, 0.6), vel(-2, 2), force(-40, 40);
  double worst = 0;
  rpr::with_model(scheme, mc.c.parameters, [&](const auto& model) {
    for (int k = 0; k < 1024; ++k) {
      const rpr::Vector3d q(angle(rng), slide(rng), angle(rng)), qd(vel(rng), vel(rng), vel(rng));
      const rpr::Vector3d tau(force(rng), 10 * force(rng), force(rng));
      mj_resetData(mc.m, mc.d);
      mc.set_state(q, qd);
      for (int j = 0; j < 3; ++j) mc.d->qfrc_applied[j] = tau(j);
      mj_forward(mc.m, mc.d);
      const rpr::Vector3d qdd = rpr::forward_dynamics(model, q, qd, tau);
      const rpr::Vector3d qacc(mc.d->qacc[0], mc.d->qacc[1], mc.d->qacc[2]);
      worst = std::max(worst, (qacc - qdd).cwiseAbs().maxCoeff() / std::max(1e-300, qdd.cwiseAbs().maxCoeff()));
    }
    return 0;
  });
  char line[160];
  std::snprintf(line, sizeof line, "max relative difference of qacc over 1024 states: %.1e", worst);
  if (!(worst <= 1e-9)) {
    std::fprintf(stderr, "rpr_bench: rpr and MuJoCo disagree on scheme %d (limit 1e-9): %s\n", scheme, line);
    std::exit(EXIT_FAILURE);
  }
  benchmark::AddCustomContext("check_rpr_vs_mujoco_scheme" + std::to_string(scheme), line);
}

MujocoCase& mujoco_case(int scheme) {
  static std::array<std::unique_ptr<MujocoCase>, 3> cases;
  std::unique_ptr<MujocoCase>& c = cases[static_cast<std::size_t>(scheme - 1)];
  if (!c) {
    c = std::make_unique<MujocoCase>(scheme);
    check_against_rpr(*c, scheme);
  }
  return *c;
}

}  // namespace

std::string mujoco_version() { return mj_versionString(); }

benchmark::internal::Benchmark* register_mujoco_free_motion(int scheme, double target, const std::string& tag,
                                                            std::function<CaseRunner&()> reference) {
  mujoco_case(scheme);  // the start-up check
  const std::string name = "mujoco/rk4_free_motion/scheme" + std::to_string(scheme) + "/err" + tag;
  return benchmark::RegisterBenchmark(name.c_str(), [scheme, target, reference](benchmark::State& st) {
    MujocoCase& mc = mujoco_case(scheme);
    const CaseRunner& ref = reference();
    rpr::Vector3d q, qd;
    auto it = mc.steps_for_target.find(target);
    if (it == mc.steps_for_target.end()) {
      const long n = smallest_rk4_steps(
          [&](long k) {
            mc.run(k, q, qd);
            const double e = state_error(q, qd, ref.q_ref, ref.qd_ref);
            return std::isfinite(e) ? e : std::numeric_limits<double>::infinity();
          },
          target);
      it = mc.steps_for_target.emplace(target, n).first;
    }
    const long steps = it->second;
    if (steps == 0) {
      st.SkipWithError("MuJoCo's RK4 does not reach the error with up to 2^26 steps");
      return;
    }
    for (auto _ : st) {
      mc.run(steps, q, qd);
      benchmark::DoNotOptimize(q.data());
      benchmark::ClobberMemory();
    }
    mc.run(steps, q, qd);
    st.counters["steps"] = static_cast<double>(steps);
    st.counters["rhs"] = 4.0 * static_cast<double>(steps);
    st.counters["error"] = state_error(q, qd, ref.q_ref, ref.qd_ref);
    st.counters["h"] = mc.c.duration / static_cast<double>(steps);
    char label[80];
    std::snprintf(label, sizeof label, "mujoco rk4 h=%.6g s (%ld steps)", mc.c.duration / static_cast<double>(steps),
                  steps);
    st.SetLabel(label);
  });
}

}  // namespace rpr_bench
