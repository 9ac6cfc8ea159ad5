// rpr._cpu: the x86-64 micro-architecture levels the processor supports, so that the package imports the copy of
// its module built for the highest of them (python/rpr/_load.py). Apart from the other modules: asking must not
// import a module whose code the processor might not run.
#include <nanobind/nanobind.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/vector.h>

#include <string>
#include <vector>

namespace {

/// The levels x86-64-v2, -v3, -v4 (the psABI's) that this processor and its operating system support, lowest
/// first; none on another architecture. GCC's cpu-model checks the operating system's support of the AVX and
/// AVX-512 register state (XGETBV) as well as the CPUID bits.
std::vector<std::string> supported_levels() {
  std::vector<std::string> levels;
#if defined(__x86_64__) && defined(__GNUC__)
  __builtin_cpu_init();
#if !defined(__clang__) && __GNUC__ >= 12
  if (__builtin_cpu_supports("x86-64-v2")) levels.push_back("x86-64-v2");
  if (__builtin_cpu_supports("x86-64-v3")) levels.push_back("x86-64-v3");
  if (__builtin_cpu_supports("x86-64-v4")) levels.push_back("x86-64-v4");
#else
  // The levels' defining features, where the compiler does not name the levels themselves.
  const bool v2 = __builtin_cpu_supports("sse4.2") && __builtin_cpu_supports("popcnt") &&
                  __builtin_cpu_supports("ssse3");
  const bool v3 = v2 && __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma") &&
                  __builtin_cpu_supports("bmi2") && __builtin_cpu_supports("avx");
  const bool v4 = v3 && __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") &&
                  __builtin_cpu_supports("avx512cd") && __builtin_cpu_supports("avx512dq") &&
                  __builtin_cpu_supports("avx512vl");
  if (v2) levels.push_back("x86-64-v2");
  if (v3) levels.push_back("x86-64-v3");
  if (v4) levels.push_back("x86-64-v4");
#endif
#endif
  return levels;
}

}  // namespace

NB_MODULE(_cpu, m) {
  m.doc() = "The x86-64 levels this processor supports (rpr.cpu_level names the module copy in use).";
  m.def("supported_levels", &supported_levels,
        "The x86-64 micro-architecture levels (x86-64-v2, x86-64-v3, x86-64-v4) this processor and its operating "
        "system support, lowest first; empty on another architecture.");
}
