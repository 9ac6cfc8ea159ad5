// The simulation benchmarks of rpr_bench (docs/benchmarks.md, "Simulation benchmarks").
//
// Tracking case (10 s, friction on; bench/simulation_cases.hpp), every scheme N, r = 1e-6, 1e-10:
//   rpr/simulation/schemeN/cvode_bdf/rtolR            CVODE BDF at rtol = atol = r
//   rpr/simulation/schemeN/cvode_adams/rtolR          CVODE Adams at rtol = atol = r
//   rpr/simulation/schemeN/rk4/error_of_cvode_M_rtolR RK4 at the largest step (dividing 10 s evenly) whose final-state
//                                                     error is at most that of the CVODE run M at r
// Free motion (2 s), e = 1e-6, 1e-10:
//   rpr/free_motion/schemeN/errE                      rpr's fastest way to a final-state error <= e (one of the five
//                                                     below, chosen by timing them at set-up)
//   rpr/free_motion/schemeN/errE/{rk4,cvode_adams,cvode_bdf,dopri5,dop853}  each method at its cheapest setting
//                                                     reaching e
//   mujoco/rk4_free_motion/schemeN/errE               (with -DRPR_BENCH_MUJOCO=ON) bench/mujoco_bench.cpp
//
// Every iteration is one whole simulation from the initial state (the Simulator and its result are built once; a
// repeated run allocates nothing). Counters: steps, rhs (right-hand-side evaluations), error (final-state error
// against the reference), h (RK4 step). The searches for tolerances and steps run, untimed, the first time a
// benchmark of a case runs.
#include "simulation_side.hpp"

#include <benchmark/benchmark.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <limits>
#include <map>
#include <vector>

#ifdef RPR_BENCH_MUJOCO
#include "mujoco_side.hpp"
#endif

namespace rpr_bench {

std::string Setting::describe(double duration) const {
  char s[120];
  if (integrator == rpr::Integrator::rk4)
    std::snprintf(s, sizeof s, "rk4 h=%.6g s (%ld steps)", duration / static_cast<double>(steps), steps);
  else
    std::snprintf(s, sizeof s, "%s rtol=atol=%.3g", rpr::to_string(integrator).c_str(), rtol);
  return s;
}

double CaseRunner::error(const Setting& s) {
  try {
    set(s);
    const rpr::SimulationResult& r = run();
    const double e = state_error(r.q, r.qd, q_ref, qd_ref);
    return std::isfinite(e) ? e : std::numeric_limits<double>::infinity();
  } catch (const rpr::SimulationError&) {
    return std::numeric_limits<double>::infinity();
  }
}

namespace {

/// The simulator of one case of scheme N, with the motor torques \p Motor computes from (model, t, q, qd).
template <int N, class Motor> class Runner final : public CaseRunner {
 public:
  Runner(const rpr::Parametersd& p, const rpr::Vector3d& q0, const rpr::Vector3d& qd0, double duration, Motor motor)
      : model_(p), sim_(model_), q0_(q0), qd0_(qd0), motor_(std::move(motor)) {
    duration_ = duration;
    motor_fn_ = [this](double t, const rpr::Vector3d& q, const rpr::Vector3d& qd) {
      return motor_(model_, t, q, qd);
    };
  }
  void set(const Setting& s) override {
    rpr::SimulationOptions o;
    o.integrator = s.integrator;
    o.max_steps = 100000000;
    o.model_end_stops = false;  // free motion, as the peers integrate it
    if (s.integrator == rpr::Integrator::rk4) {
      o.fixed_step = duration_ / static_cast<double>(s.steps);
    } else {
      o.rtol = s.rtol;
      o.atol.setConstant(s.atol > 0 ? s.atol : s.rtol);
    }
    sim_.set_options(o);
  }
  const rpr::SimulationResult& run() override {
    sim_.run(0.0, duration_, q0_, qd0_, duration_, motor_fn_, result_);
    return result_;
  }

 private:
  rpr::Model<double, N> model_;
  rpr::Simulator<rpr::Model<double, N>> sim_;
  rpr::Vector3d q0_, qd0_;
  Motor motor_;
  rpr::MotorTorqueFunction motor_fn_;
  rpr::SimulationResult result_;
};

template <int N, class Motor>
std::unique_ptr<CaseRunner> make_runner(const rpr::Parametersd& p, const rpr::Vector3d& q0, const rpr::Vector3d& qd0,
                                        double duration, Motor motor) {
  return std::make_unique<Runner<N, Motor>>(p, q0, qd0, duration, std::move(motor));
}

/// Sets the reference final state of \p r: CVODE Adams at rtol 1e-15, atol 1e-17, checked against RK4 with
/// \p rk4_steps steps. Aborts if they differ by more than 1e-11 (a tenth of the tightest error benchmarked).
void set_reference(CaseRunner& r, long rk4_steps, const char* what, int scheme) {
  Setting tightest{rpr::Integrator::cvode_adams, 1e-15, 0};
  tightest.atol = 1e-17;
  r.set(tightest);
  const rpr::SimulationResult& a = r.run();
  r.q_ref = a.q;
  r.qd_ref = a.qd;
  const double d = r.error(Setting{rpr::Integrator::rk4, 0, rk4_steps});
  if (!(d <= 1e-11)) {
    std::fprintf(stderr,
                 "rpr_bench: the reference of the %s case of scheme %d is not confirmed: CVODE Adams at 1e-15 and "
                 "RK4 with %ld steps differ by %.3g in the final state (limit 1e-11)\n",
                 what, scheme, rk4_steps, d);
    std::exit(EXIT_FAILURE);
  }
}

struct ZeroTorque {
  template <class M> rpr::Vector3d operator()(const M&, double, const rpr::Vector3d&, const rpr::Vector3d&) const {
    return rpr::Vector3d::Zero();
  }
};

struct TrackingController {
  TrackingCase c;
  template <class M>
  rpr::Vector3d operator()(const M& model, double t, const rpr::Vector3d& q, const rpr::Vector3d& qd) const {
    rpr::Vector3d qr, qdr, qddr;
    c.reference(t, qr, qdr, qddr);
    const rpr::Vector3d tau = rpr::inverse_dynamics(model, qr, qdr, qddr, rpr::FrictionSign::smooth) +
                              c.kp.cwiseProduct(qr - q) + c.kd.cwiseProduct(qdr - qd);
    return rpr::motor_torques(model, tau);
  }
};

double cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

/// CPU time of one run with each of \p settings (infinity where reached[m] is false): the least of runs made in
/// rounds, one run of each setting per round, for at least 20 rounds and 300 ms, so that a change of load on the
/// machine affects all of them alike.
template <std::size_t K>
std::array<double, K> time_runs(CaseRunner& r, const std::array<Setting, K>& settings,
                                const std::array<bool, K>& reached) {
  std::array<double, K> best;
  best.fill(std::numeric_limits<double>::infinity());
  double spent = 0;
  for (int round = 0; round < 20 || spent < 0.3; ++round) {
    for (std::size_t m = 0; m < K; ++m) {
      if (!reached[m]) continue;
      r.set(settings[m]);
      if (round == 0) r.run();  // warm-up
      const double t0 = cpu_seconds();
      r.run();
      const double dt = cpu_seconds() - t0;
      best[m] = std::min(best[m], dt);
      spent += dt;
    }
  }
  return best;
}

}  // namespace

long smallest_rk4_steps(const std::function<double(long)>& error_of_steps, double target) {
  // Doubling, then bisection: the RK4 error falls with the number of steps.
  long hi = 8;
  while (!(error_of_steps(hi) <= target)) {
    hi *= 2;
    if (hi > (1L << 26)) return 0;
  }
  long lo = hi == 8 ? 0 : hi / 2;
  while (hi - lo > 1) {
    const long mid = lo + (hi - lo) / 2;
    if (error_of_steps(mid) <= target)
      hi = mid;
    else
      lo = mid;
  }
  return hi;
}

namespace {

/// The largest rtol on the grid 10^(-3 - k/4), k = 0..44 (1e-3 ... 1e-14), from which on every tighter grid value
/// reaches \p target too (so that a lucky loose tolerance is not taken); 0 if none does.
double loosest_rtol(CaseRunner& r, rpr::Integrator method, double target) {
  std::vector<double> rtol, err;
  for (int k = 0; k <= 44; ++k) {
    rtol.push_back(std::pow(10.0, -3.0 - k / 4.0));
    err.push_back(r.error(Setting{method, rtol.back(), 0}));
  }
  double best = 0;
  for (int k = 44; k >= 0 && err[static_cast<std::size_t>(k)] <= target; --k) best = rtol[static_cast<std::size_t>(k)];
  return best;
}

/// rpr's cheapest setting of each method for one error target of the free-motion case, and the fastest of them.
struct FreeMotionChoice {
  std::array<Setting, 5> settings;  // in the order of kMethods
  std::array<double, 5> seconds{};  // CPU time of one run at set-up (infinity: the method does not reach it)
  int fastest = 0;
};

constexpr int kMethodCount = 5;
const char* const kMethods[kMethodCount] = {"rk4", "cvode_adams", "cvode_bdf", "dopri5", "dop853"};
const rpr::Integrator kIntegrators[kMethodCount] = {rpr::Integrator::rk4, rpr::Integrator::cvode_adams,
                                                    rpr::Integrator::cvode_bdf, rpr::Integrator::dopri5,
                                                    rpr::Integrator::dop853};

FreeMotionChoice choose(CaseRunner& r, double target) {
  FreeMotionChoice c;
  std::array<bool, kMethodCount> reached{};
  for (int m = 0; m < kMethodCount; ++m) {
    Setting s{kIntegrators[m], 0, 0};
    if (m == 0) {
      s.steps = smallest_rk4_steps([&](long n) { return r.error(Setting{rpr::Integrator::rk4, 0, n}); }, target);
      reached[0] = s.steps > 0;
    } else {
      s.rtol = loosest_rtol(r, kIntegrators[m], target);
      reached[static_cast<std::size_t>(m)] = s.rtol > 0;
    }
    c.settings[static_cast<std::size_t>(m)] = s;
  }
  c.seconds = time_runs(r, c.settings, reached);
  c.fastest = static_cast<int>(std::min_element(c.seconds.begin(), c.seconds.end()) - c.seconds.begin());
  return c;
}

/// The timed loop: one whole simulation per iteration, with the counters of the last run.
void simulate(benchmark::State& st, CaseRunner& r, const Setting& s) {
  r.set(s);
  const rpr::SimulationResult& res = r.run();  // warm-up; every run overwrites this same result
  for (auto _ : st) {
    r.run();
    benchmark::DoNotOptimize(res.q.data());
    benchmark::ClobberMemory();
  }
  st.counters["steps"] = static_cast<double>(res.stats.steps);
  st.counters["rhs"] = static_cast<double>(res.stats.rhs_evaluations);
  st.counters["error"] = state_error(res.q, res.qd, r.q_ref, r.qd_ref);
  if (s.integrator == rpr::Integrator::rk4) st.counters["h"] = r.duration() / static_cast<double>(s.steps);
  st.SetLabel(s.describe(r.duration()));
}

std::string tag(double x) { return x == 1e-6 ? "1e-6" : "1e-10"; }

/// Lazily built state of one scheme: the runners, their references, the searches.
struct SchemeState {
  int scheme = 1;
  std::unique_ptr<CaseRunner> tracking, free_motion;
  std::map<std::string, Setting> tracking_rk4;  // key: "cvode_bdf_rtol1e-6" etc.
  std::map<double, FreeMotionChoice> free_choice;

  CaseRunner& tracking_runner() {
    if (!tracking) tracking = make_tracking_runner(scheme);
    return *tracking;
  }
  CaseRunner& free_runner() {
    if (!free_motion) free_motion = make_free_motion_runner(scheme);
    return *free_motion;
  }
  const FreeMotionChoice& choice(double target) {
    auto it = free_choice.find(target);
    if (it == free_choice.end()) it = free_choice.emplace(target, choose(free_runner(), target)).first;
    return it->second;
  }
};

SchemeState& scheme_state(int scheme) {
  static std::array<SchemeState, rpr::kSchemeCount> states;
  SchemeState& s = states[static_cast<std::size_t>(scheme - 1)];
  s.scheme = scheme;
  return s;
}

}  // namespace

std::unique_ptr<CaseRunner> make_free_motion_runner(int scheme) {
  const FreeMotionCase c = free_motion_case(scheme);
  std::unique_ptr<CaseRunner> r;
  rpr::visit_scheme(scheme, [&](auto n) { r = make_runner<decltype(n)::value>(c.parameters, c.q0, c.qd0, c.duration, ZeroTorque{}); });
  set_reference(*r, 100000, "free-motion", scheme);
  return r;
}

std::unique_ptr<CaseRunner> make_tracking_runner(int scheme) {
  const TrackingCase c = tracking_case(scheme);
  std::unique_ptr<CaseRunner> r;
  rpr::visit_scheme(scheme, [&](auto n) { r = make_runner<decltype(n)::value>(c.parameters, c.q0, c.qd0, c.duration, TrackingController{c}); });
  set_reference(*r, 1000000, "tracking", scheme);
  return r;
}

void register_simulation_benchmarks(int scheme) {
  const std::string n = "/scheme" + std::to_string(scheme);
  // Tracking: CVODE at two tolerances, RK4 at the same final-state error.
  for (double rtol : {1e-6, 1e-10}) {
    for (int m = 1; m <= 2; ++m) {
      const std::string method = kMethods[m == 1 ? 2 : 1];  // BDF first
      const rpr::Integrator integ = kIntegrators[m == 1 ? 2 : 1];
      const std::string key = method + "_rtol" + tag(rtol);
      benchmark::RegisterBenchmark(("rpr/simulation" + n + "/" + method + "/rtol" + tag(rtol)).c_str(),
                                   [scheme, integ, rtol](benchmark::State& st) {
                                     SchemeState& s = scheme_state(scheme);
                                     simulate(st, s.tracking_runner(), Setting{integ, rtol, 0});
                                   })
          ->Unit(benchmark::kMillisecond);
      benchmark::RegisterBenchmark(
          ("rpr/simulation" + n + "/rk4/error_of_" + key).c_str(),
          [scheme, integ, rtol, key](benchmark::State& st) {
            SchemeState& s = scheme_state(scheme);
            CaseRunner& r = s.tracking_runner();
            auto it = s.tracking_rk4.find(key);
            if (it == s.tracking_rk4.end()) {
              const double target = r.error(Setting{integ, rtol, 0});
              const long steps = smallest_rk4_steps(
                  [&](long k) { return r.error(Setting{rpr::Integrator::rk4, 0, k}); }, target);
              it = s.tracking_rk4.emplace(key, Setting{rpr::Integrator::rk4, 0, steps}).first;
            }
            if (it->second.steps == 0) {
              st.SkipWithError("RK4 does not reach the error of the CVODE run with up to 2^26 steps");
              return;
            }
            simulate(st, r, it->second);
          })
          ->Unit(benchmark::kMillisecond);
    }
  }
  // Free motion at two final-state errors; MuJoCo's RK4 next to rpr's fastest.
  for (double target : {1e-6, 1e-10}) {
    const std::string base = "rpr/free_motion" + n + "/err" + tag(target);
#ifdef RPR_BENCH_MUJOCO
    register_mujoco_free_motion(scheme, target, tag(target),
                                [scheme]() -> CaseRunner& { return scheme_state(scheme).free_runner(); })
        ->Unit(benchmark::kMicrosecond);
#endif
    benchmark::RegisterBenchmark(base.c_str(),
                                 [scheme, target](benchmark::State& st) {
                                   SchemeState& s = scheme_state(scheme);
                                   const FreeMotionChoice& c = s.choice(target);
                                   simulate(st, s.free_runner(), c.settings[static_cast<std::size_t>(c.fastest)]);
                                 })
        ->Unit(benchmark::kMicrosecond);
    for (int m = 0; m < kMethodCount; ++m) {
      benchmark::RegisterBenchmark((base + "/" + kMethods[m]).c_str(),
                                   [scheme, target, m](benchmark::State& st) {
                                     SchemeState& s = scheme_state(scheme);
                                     const FreeMotionChoice& c = s.choice(target);
                                     const Setting& set = c.settings[static_cast<std::size_t>(m)];
                                     if (!std::isfinite(c.seconds[static_cast<std::size_t>(m)])) {
                                       st.SkipWithError("this method does not reach the error on the search grid");
                                       return;
                                     }
                                     simulate(st, s.free_runner(), set);
                                   })
          ->Unit(benchmark::kMicrosecond);
    }
  }
}

}  // namespace rpr_bench
