// The generated-code benchmarks of rpr_bench: Pinocchio's RNEA, ABA and CRBA through CppADCodeGen, the fastest way to
// run Pinocchio's algorithms on a fixed model.
//
// At start-up, for each scheme's Pinocchio model (bench/pinocchio_models.hpp): the algorithm is recorded on CppAD
// scalars (ABA and CRBA in Convention::LOCAL, the cheaper recording), the tape optimised as Pinocchio's code
// generators do (optimize("no_compare_op")), C code generated for y = f(x) (no Jacobian), compiled with Pinocchio's
// default for generated code (CodeGenBase::compileLib: gcc with -Ofast in place of CppADCodeGen's -O2) into a shared
// library in the build tree, and loaded. The timed loop calls the generated C function directly
// (<name>_forward_zero, found with dlsym), not through CppADCodeGen's model classes: only the packing of the inputs
// into one array, which any caller does, is left around it. The friction is handled as in bench/pinocchio_bench.cpp:
// generated RNEA + F(qd), generated ABA on tau - F(qd); CRBA gives the upper triangle (six entries, row by row).
//
// Pinocchio's own code generators (pinocchio/codegen/cppadcg-algo.hpp, CodeGenRNEA, CodeGenABA, CodeGenCRBA) record
// ABA and CRBA in Convention::WORLD and always generate the Jacobian too; GeneratedFunction below is their recording
// and compilation on CodeGenBase with these two choices changed.
//
// The codegen headers come before any other Pinocchio header: they make Pinocchio's math work on CppAD's types.
#include <pinocchio/codegen/cppadcg-algo.hpp>
// Then the standard library and the benchmark's own headers.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "pinocchio_case.hpp"
#include "pinocchio_codegen_side.hpp"

#ifndef RPR_BENCH_CODEGEN_DIR
#error "RPR_BENCH_CODEGEN_DIR (the directory for the generated libraries) is set by bench/CMakeLists.txt"
#endif
#ifndef RPR_BENCH_CODEGEN_CC
#define RPR_BENCH_CODEGEN_CC "/usr/bin/gcc"  // Pinocchio's default (CodeGenBase::compileLib)
#endif

namespace rpr_bench {

namespace {

/// The C function CppADCodeGen generates for the zero-order forward pass y = f(x): in[0] points to x, out[0] to y.
/// The generated RNEA, ABA and CRBA call no atomic functions, so the last argument is left empty.
using ForwardZero = void (*)(const double* const* in, double* const* out, LangCAtomicFun atomic);

enum class Algorithm { rnea, aba, crba };

const char* name_of(Algorithm a) { return a == Algorithm::rnea ? "rnea" : a == Algorithm::aba ? "aba" : "crba"; }

/// The flags Pinocchio compiles generated code with: CppADCodeGen's GccCompiler defaults with the first, -O2,
/// replaced by -Ofast (CodeGenBase::compileLib).
void use_pinocchio_flags(CppAD::cg::GccCompiler<double>& compiler) {
  std::vector<std::string> flags = compiler.getCompileFlags();
  flags[0] = "-Ofast";
  compiler.setCompileFlags(flags);
}

/// One generated algorithm: x = (q, qd, qdd) -> tau for RNEA, x = (q, qd, tau) -> qdd for ABA, x = q -> the upper
/// triangle of M, row by row, for CRBA.
class GeneratedFunction final : public pinocchio::CodeGenBase<double> {
 public:
  using Base = pinocchio::CodeGenBase<double>;

  /// The library is <directory>/<prefix>cg_<algorithm>_<model name>.so.
  GeneratedFunction(const pinocchio::Model& model, Algorithm algorithm, const std::string& directory,
                    const std::string& prefix)
      : Base(model, algorithm == Algorithm::crba ? model.nq : model.nq + 2 * model.nv,
             algorithm == Algorithm::crba ? model.nv * (model.nv + 1) / 2 : model.nv, name_of(algorithm),
             directory + "/" + prefix + "cg_" + name_of(algorithm)),
        algorithm_(algorithm) {
    build_jacobian = false;
  }

  /// Records the algorithm on the CppAD tape (called by initLib).
  void buildMap() override {
    CppAD::Independent(ad_X);
    const Eigen::Index nq = ad_model.nq, nv = ad_model.nv;
    const ADConfigVectorType q = ad_X.head(nq);
    switch (algorithm_) {
      case Algorithm::rnea: {
        const ADTangentVectorType v = ad_X.segment(nq, nv), a = ad_X.segment(nq + nv, nv);
        ad_Y = pinocchio::rnea(ad_model, ad_data, q, v, a);
        break;
      }
      case Algorithm::aba: {
        const ADTangentVectorType v = ad_X.segment(nq, nv), tau = ad_X.segment(nq + nv, nv);
        ad_Y = pinocchio::aba(ad_model, ad_data, q, v, tau, pinocchio::Convention::LOCAL);
        break;
      }
      case Algorithm::crba: {
        pinocchio::crba(ad_model, ad_data, q, pinocchio::Convention::LOCAL);
        Eigen::Index k = 0;
        for (Eigen::Index i = 0; i < nv; ++i)
          for (Eigen::Index j = i; j < nv; ++j) ad_Y[k++] = ad_data.M(i, j);
        break;
      }
    }
    ad_fun.Dependent(ad_X, ad_Y);
    ad_fun.optimize("no_compare_op");
  }

  /// Records, generates the C code (kept in \p sources), compiles it with Pinocchio's flags into the library (object
  /// files in \p scratch, removed afterwards), loads it and looks the function up.
  void generate(const std::string& sources, const std::string& scratch) {
    initLib();
    CppAD::cg::SaveFilesModelLibraryProcessor<double>::saveLibrarySourcesTo(*libcgen_ptr, sources);
    CppAD::cg::GccCompiler<double> compiler(RPR_BENCH_CODEGEN_CC);
    use_pinocchio_flags(compiler);
    compiler.setTemporaryFolder(scratch);
    dynamicLibManager_ptr->createDynamicLibrary(compiler, false);
    loadLib(false);
    function_ = reinterpret_cast<ForwardZero>(dynamicLib_ptr->loadFunction(function_name + "_forward_zero"));
  }

  /// The path of the shared library.
  std::string library() const {
    return dynamicLibManager_ptr->getLibraryName() + CppAD::cg::system::SystemInfo<>::DYNAMIC_LIB_EXTENSION;
  }

  ForwardZero function() const { return function_; }

 private:
  Algorithm algorithm_;
  ForwardZero function_ = nullptr;
};

/// y = f(x) through the generated function.
inline void call(ForwardZero f, const double* x, double* y) {
  const double* in[1] = {x};
  double* out[1] = {y};
  f(in, out, LangCAtomicFun{});
}

/// x = (a, b, c), the input of the generated RNEA and ABA.
inline void pack(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c, double x[9]) {
  for (int j = 0; j < 3; ++j) {
    x[j] = a(j);
    x[3 + j] = b(j);
    x[6 + j] = c(j);
  }
}

/// Relative difference as in bench/rpr_bench.cpp: max |a - b| / max |b|.
template <typename A, typename B> double relative(const A& a, const B& b) {
  return (a - b).cwiseAbs().maxCoeff() / std::max(1e-300, b.cwiseAbs().maxCoeff());
}

}  // namespace

struct PinocchioCodegenCase {
  std::shared_ptr<PinocchioCase> pin;
  std::unique_ptr<GeneratedFunction> rnea, aba, crba;

  /// Generated RNEA + F(qd), as the benchmark computes it.
  Eigen::Vector3d inverse_dynamics(const State& s) const {
    double x[9], y[3];
    pack(s.q, s.qd, s.qdd, x);
    call(rnea->function(), x, y);
    return Eigen::Map<const Eigen::Vector3d>(y) + pin->friction(s.qd);
  }
  /// Generated ABA on tau - F(qd).
  Eigen::Vector3d forward_dynamics(const State& s) const {
    double x[9], y[3];
    pack(s.q, s.qd, s.tau - pin->friction(s.qd), x);
    call(aba->function(), x, y);
    return Eigen::Map<const Eigen::Vector3d>(y);
  }
  /// Generated CRBA, made symmetric.
  Eigen::Matrix3d mass_matrix(const State& s) const {
    double y[6];
    call(crba->function(), s.q.data(), y);
    Eigen::Matrix3d M;
    M << y[0], y[1], y[2], y[1], y[3], y[4], y[2], y[4], y[5];
    return M;
  }
};

namespace {

[[noreturn]] void fail(int scheme, const std::string& what) {
  std::fprintf(stderr, "rpr_bench: Pinocchio's generated code for scheme %d: %s\n", scheme, what.c_str());
  std::exit(EXIT_FAILURE);
}

/// The timed loop shared by the generated-code benchmarks: f(state) on a new state every iteration.
template <typename F> void cycle(benchmark::State& st, const std::vector<State>& states, F f) {
  std::size_t i = 0;
  for (auto _ : st) {
    f(states[i]);
    i = (i + 1) & (kStates - 1);
  }
}

void rnea_loop(benchmark::State& st, const PinocchioCodegenCase& g) {
  const ForwardZero rnea = g.rnea->function();
  const PinocchioCase& c = *g.pin;
  cycle(st, c.states, [rnea, &c](const State& s) {
    double x[9], y[3];
    pack(s.q, s.qd, s.qdd, x);
    call(rnea, x, y);
    Eigen::Vector3d tau = Eigen::Map<const Eigen::Vector3d>(y) + c.friction(s.qd);
    benchmark::DoNotOptimize(tau);
  });
}

void aba_loop(benchmark::State& st, const PinocchioCodegenCase& g) {
  const ForwardZero aba = g.aba->function();
  const PinocchioCase& c = *g.pin;
  cycle(st, c.states, [aba, &c](const State& s) {
    double x[9];
    Eigen::Vector3d qdd;
    pack(s.q, s.qd, s.tau - c.friction(s.qd), x);
    call(aba, x, qdd.data());
    benchmark::DoNotOptimize(qdd);
  });
}

void crba_loop(benchmark::State& st, const PinocchioCodegenCase& g) {
  const ForwardZero crba = g.crba->function();
  cycle(st, g.pin->states, [crba](const State& s) {
    double y[6];
    call(crba, s.q.data(), y);
    benchmark::DoNotOptimize(y);
    benchmark::ClobberMemory();
  });
}

}  // namespace

std::shared_ptr<PinocchioCodegenCase> make_pinocchio_codegen_case(const std::shared_ptr<PinocchioCase>& c) {
  const int scheme = c->scheme;
  const auto start = std::chrono::steady_clock::now();
  auto g = std::make_shared<PinocchioCodegenCase>();
  g->pin = c;
  const std::string dir = RPR_BENCH_CODEGEN_DIR;
  // Per process: two runs at once do not write each other's libraries; a library is removed once loaded.
  const std::string prefix = "p" + std::to_string(getpid()) + "_";
  try {
    std::filesystem::create_directories(dir);
    for (Algorithm a : {Algorithm::rnea, Algorithm::aba, Algorithm::crba}) {
      auto f = std::make_unique<GeneratedFunction>(c->model, a, dir, prefix);
      const std::string name = std::string(name_of(a)) + "_" + c->model.name;
      f->generate(dir + "/sources_" + name, dir + "/" + prefix + "tmp_" + name);
      std::filesystem::remove(f->library());  // stays mapped
      (a == Algorithm::rnea ? g->rnea : a == Algorithm::aba ? g->aba : g->crba) = std::move(f);
    }
  } catch (const std::exception& e) {
    fail(scheme, e.what());
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  // Against plain Pinocchio, friction added in the same way.
  const std::vector<PinocchioResult> ref = pinocchio_evaluate(*c);
  double tau = 0, qdd = 0, M = 0;
  for (std::size_t i = 0; i < c->states.size(); ++i) {
    tau = std::max(tau, relative(g->inverse_dynamics(c->states[i]), ref[i].tau));
    qdd = std::max(qdd, relative(g->forward_dynamics(c->states[i]), ref[i].qdd));
    M = std::max(M, relative(g->mass_matrix(c->states[i]), ref[i].M));
  }
  char line[300];
  std::snprintf(line, sizeof line,
                "max relative difference over %zu states: RNEA %.1e, ABA %.1e, CRBA %.1e (generated and compiled in "
                "%.1f s)",
                c->states.size(), tau, qdd, M, seconds);
  if (!(tau <= 1e-9 && qdd <= 1e-9 && M <= 1e-9)) fail(scheme, std::string("disagrees with Pinocchio: ") + line);
  benchmark::AddCustomContext("check_pinocchio_codegen_vs_pinocchio_scheme" + std::to_string(scheme), line);
  return g;
}

benchmark::internal::Benchmark* register_pinocchio_codegen_benchmark(const std::shared_ptr<PinocchioCodegenCase>& g,
                                                                     const std::string& algorithm) {
  void (*loop)(benchmark::State&, const PinocchioCodegenCase&) = nullptr;
  if (algorithm == "rnea")
    loop = rnea_loop;
  else if (algorithm == "aba")
    loop = aba_loop;
  else if (algorithm == "crba")
    loop = crba_loop;
  else
    throw std::invalid_argument("register_pinocchio_codegen_benchmark: unknown algorithm " + algorithm);
  const std::string name = "pinocchio_codegen/" + algorithm + "/scheme" + std::to_string(g->pin->scheme);
  return benchmark::RegisterBenchmark(name.c_str(), [g, loop](benchmark::State& st) { loop(st, *g); });
}

std::string pinocchio_codegen_compiler() {
  CppAD::cg::GccCompiler<double> compiler(RPR_BENCH_CODEGEN_CC);
  use_pinocchio_flags(compiler);
  std::string out = compiler.getCompilerPath();
  for (const std::string& f : compiler.getCompileFlags()) out += " " + f;
  out += " -fPIC; library:";
  for (const std::string& f : compiler.getCompileLibFlags()) out += " " + f;
  return out;
}

}  // namespace rpr_bench
