// Batched inverse and forward dynamics (rpr::inverse_dynamics_batch, rpr::forward_dynamics_batch) against the loop
// that calls rpr::inverse_dynamics (rpr::forward_dynamics) per state, on the example arm of each scheme.
// Items processed = states; compare items_per_second of rpr/batch_* with rpr/scalar_loop_* of the same scheme.
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <vector>

#include <rpr/batch/batch.hpp>
#include <rpr/rpr.hpp>

namespace {

/// N random states as structure of arrays: q1, q3 in [-pi, pi], q2 in [-0.5, 0.5], qd in [-2, 2], qdd in [-5, 5].
struct States {
  std::vector<double> data[9], out[3];
  explicit States(std::size_t n) {
    std::mt19937 rng(42);
    std::uniform_real_distribution<double> angle(-M_PI, M_PI), slide(-0.5, 0.5), vel(-2.0, 2.0), acc(-5.0, 5.0);
    for (auto& v : data) v.resize(n);
    for (auto& v : out) v.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      data[0][i] = angle(rng), data[1][i] = slide(rng), data[2][i] = angle(rng);
      for (int j = 3; j < 6; ++j) data[j][i] = vel(rng);
      for (int j = 6; j < 9; ++j) data[j][i] = acc(rng);
    }
  }
  std::size_t size() const { return data[0].size(); }
  const double* at(int a, std::size_t i) const { return data[a].data() + i; }
};

/// Number of states per batch.
constexpr std::size_t kStates = 10000;

/// The example arm of scheme N; Tilted: its base tilted by 10 degrees (gravity no longer along z0).
template <int N, bool Tilted> rpr::Model<double, N> bench_model() {
  rpr::Model<double, N> model(rpr::example_parameters(N));
  if (Tilted) model.set_gravity(rpr::Vector3d(0.0, 9.81 * std::sin(0.1745), -9.81 * std::cos(0.1745)));
  return model;
}

template <int N, bool Tilted> void scalar_loop_inverse_dynamics(benchmark::State& state) {
  const rpr::Model<double, N> model = bench_model<N, Tilted>();
  States x(kStates);
  for (auto _ : state) {
    for (std::size_t i = 0; i < x.size(); ++i) {
      const rpr::Vector3d q(x.data[0][i], x.data[1][i], x.data[2][i]);
      const rpr::Vector3d qd(x.data[3][i], x.data[4][i], x.data[5][i]);
      const rpr::Vector3d qdd(x.data[6][i], x.data[7][i], x.data[8][i]);
      const rpr::Vector3d tau = rpr::inverse_dynamics(model, q, qd, qdd);
      x.out[0][i] = tau(0), x.out[1][i] = tau(1), x.out[2][i] = tau(2);
    }
    benchmark::DoNotOptimize(x.out[0].data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * kStates));
}

template <int N, bool Tilted, unsigned Threads> void batch_inverse_dynamics(benchmark::State& state) {
  const rpr::Model<double, N> model = bench_model<N, Tilted>();
  States x(kStates);
  rpr::StateBatch in;
  in.size = x.size();
  for (int j = 0; j < 3; ++j) in.q[j] = x.at(j, 0), in.qd[j] = x.at(3 + j, 0), in.qdd[j] = x.at(6 + j, 0);
  const rpr::TorqueBatch out{{x.out[0].data(), x.out[1].data(), x.out[2].data()}};
  rpr::BatchOptions options;
  options.threads = Threads;
  for (auto _ : state) {
    rpr::inverse_dynamics_batch(model, in, out, options);
    benchmark::DoNotOptimize(x.out[0].data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * kStates));
}

template <int N, bool Tilted> void scalar_loop_forward_dynamics(benchmark::State& state) {
  const rpr::Model<double, N> model = bench_model<N, Tilted>();
  States x(kStates);  // data[6..8] serve as tau
  for (auto _ : state) {
    for (std::size_t i = 0; i < x.size(); ++i) {
      const rpr::Vector3d q(x.data[0][i], x.data[1][i], x.data[2][i]);
      const rpr::Vector3d qd(x.data[3][i], x.data[4][i], x.data[5][i]);
      const rpr::Vector3d tau(x.data[6][i], x.data[7][i], x.data[8][i]);
      const rpr::Vector3d qdd = rpr::forward_dynamics(model, q, qd, tau, rpr::FrictionSign::smooth);
      x.out[0][i] = qdd(0), x.out[1][i] = qdd(1), x.out[2][i] = qdd(2);
    }
    benchmark::DoNotOptimize(x.out[0].data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * kStates));
}

template <int N, bool Tilted, unsigned Threads> void batch_forward_dynamics(benchmark::State& state) {
  const rpr::Model<double, N> model = bench_model<N, Tilted>();
  States x(kStates);
  rpr::ForceBatch in;
  in.size = x.size();
  for (int j = 0; j < 3; ++j) in.q[j] = x.at(j, 0), in.qd[j] = x.at(3 + j, 0), in.tau[j] = x.at(6 + j, 0);
  const rpr::AccelerationBatch out{{x.out[0].data(), x.out[1].data(), x.out[2].data()}};
  rpr::BatchOptions options;
  options.friction = rpr::FrictionSign::smooth;
  options.threads = Threads;
  for (auto _ : state) {
    rpr::forward_dynamics_batch(model, in, out, options);
    benchmark::DoNotOptimize(x.out[0].data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * kStates));
}

}  // namespace

// Names as rpr_bench will have them: rpr/batch_<function>/schemeN beside rpr/scalar_loop_<function>/schemeN.
#define RPR_BATCH_BENCHMARKS(N)                                                                                      \
  BENCHMARK(scalar_loop_inverse_dynamics<N, false>)->Name("rpr/scalar_loop_inverse_dynamics/scheme" #N);             \
  BENCHMARK(batch_inverse_dynamics<N, false, 1>)->Name("rpr/batch_inverse_dynamics/scheme" #N);                      \
  BENCHMARK(scalar_loop_inverse_dynamics<N, true>)->Name("rpr/scalar_loop_inverse_dynamics_tilted/scheme" #N);       \
  BENCHMARK(batch_inverse_dynamics<N, true, 1>)->Name("rpr/batch_inverse_dynamics_tilted/scheme" #N);                \
  BENCHMARK(scalar_loop_forward_dynamics<N, false>)->Name("rpr/scalar_loop_forward_dynamics/scheme" #N);             \
  BENCHMARK(batch_forward_dynamics<N, false, 1>)->Name("rpr/batch_forward_dynamics/scheme" #N)
RPR_BATCH_BENCHMARKS(1);
RPR_BATCH_BENCHMARKS(2);
RPR_BATCH_BENCHMARKS(3);
// Two threads over the same batch (the machine's cores permitting): wall-clock time.
BENCHMARK(batch_inverse_dynamics<1, false, 2>)->Name("rpr/batch_inverse_dynamics_2threads/scheme1")->UseRealTime();

BENCHMARK_MAIN();
