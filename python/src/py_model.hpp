// The model as the Python module holds it: rpr::Model<double, N> of any registered scheme, chosen at run time; the
// argument conversions every binding shares (friction sign, threads); the module's parts, bound in one file each.
#pragma once

#include <nanobind/nanobind.h>
#include <nanobind/stl/variant.h>

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "py_arrays.hpp"
#include "rpr/rpr.hpp"

namespace rpr_py {

namespace nb = nanobind;

namespace model_variants {
template <std::size_t... I>
auto model_variant(std::index_sequence<I...>) -> std::variant<rpr::Model<double, static_cast<int>(I) + 1>...>;
}  // namespace model_variants

/// rpr::Model<double, N> for N = 1 .. rpr::kSchemeCount: the schemes of the registry (rpr/schemes/registry.hpp).
using AnyModel = decltype(model_variants::model_variant(std::make_index_sequence<rpr::kSchemeCount>{}));

/// \brief rpr.Model: one manipulator of any scheme, validated and folded once (rpr::Model).
class PyModel {
 public:
  /// \brief Validates \p parameters and folds them for scheme \p scheme (rpr::ParameterError names the field).
  PyModel(int scheme, const rpr::Parametersd& parameters)
      : model_(rpr::visit_scheme(scheme, [&](auto n) {
          return AnyModel(std::in_place_type<rpr::Model<double, decltype(n)::value>>, parameters);
        })) {}

  /// \brief Calls \p f with the rpr::Model<double, N> held.
  template <typename F> decltype(auto) visit(F&& f) const { return std::visit(std::forward<F>(f), model_); }
  template <typename F> decltype(auto) visit_mutable(F&& f) { return std::visit(std::forward<F>(f), model_); }

  int scheme() const {
    return visit([](const auto& m) { return std::decay_t<decltype(m)>::scheme; });
  }
  const rpr::Parametersd& parameters() const {
    return visit([](const auto& m) -> const rpr::Parametersd& { return m.parameters(); });
  }

 private:
  AnyModel model_;
};

/// \brief The friction sign named by \p name: "exact" or "smooth" (rpr::FrictionSign).
rpr::FrictionSign friction_sign(const std::string& name);

/// \brief The number of threads asked for: n >= 1, or 0 for one per core.
unsigned thread_count(int threads);

/// \brief The name of \p value in \p table (values and their names), "" where it has none.
template <typename E, std::size_t K> const char* name_of(E value, const std::pair<E, const char*> (&table)[K]) {
  for (const auto& entry : table)
    if (entry.first == value) return entry.second;
  return "";
}

/// \brief The Python names of the library's enumerations: "out_of_reach", "link3_along_slide", ...
const char* ik_status_name(rpr::IkStatus s);
const char* singularity_name(rpr::Singularity s);

/// \brief Raises rpr.ParameterError with \p message and \p field (throws nb::python_error): for a message that is
/// not "<field>: <reason>", such as one that starts with a file name.
[[noreturn]] void raise_parameter_error(const std::string& message, const std::string& field);

/// \brief A result of shape (states..., dims...) with \p f(model, i, out) writing state i's entries (C order) at
/// out, for every state, without the GIL, over \p threads threads (thread_count); \p f gets the rpr::Model<double, N>.
template <typename F>
Array evaluate(const PyModel& model, const States& states, std::initializer_list<std::size_t> dims, int threads,
               const F& f) {
  const unsigned n_threads = thread_count(threads);
  Output out = new_output(states, dims);
  std::size_t width = 1;
  for (const std::size_t d : dims) width *= d;
  model.visit([&](const auto& m) {
    for_each_state(states.size, n_threads, [&](std::size_t i) { f(m, i, out.data + i * width); });
  });
  return out.array;
}

/// \brief A state argument and its name, for map_states.
struct Arg {
  const char* name;
  const ArrayLike& value;
};

/// \brief The K state arguments of one call, read and joined (vector_array, join_states).
template <std::size_t K> struct StateArgs {
  std::array<VectorArray, K> arrays;
  States states;

  explicit StateArgs(const Arg (&args)[K]) {
    std::array<std::pair<const char*, VectorArray*>, K> named;
    for (std::size_t k = 0; k < K; ++k) {
      arrays[k] = vector_array(args[k].value, args[k].name);
      named[k] = {args[k].name, &arrays[k]};
    }
    states = join_states(named.data(), K);
  }

  /// \brief f(model, argument 1 of state i, ..., argument K of state i).
  template <typename F, typename M> decltype(auto) apply(const F& f, const M& model, std::size_t i) const {
    return apply(f, model, i, std::make_index_sequence<K>{});
  }

 private:
  template <typename F, typename M, std::size_t... J>
  decltype(auto) apply(const F& f, const M& model, std::size_t i, std::index_sequence<J...>) const {
    return f(model, arrays[J].vector3(i)...);
  }
};

/// \brief f(model, x_1, ..., x_K) for every state of the arguments \p args (3-vectors), stored as a result of shape
/// (states..., dims...): the form of every function of the states with one result.
template <std::size_t K, typename F>
Array map_states(const PyModel& model, const Arg (&args)[K], std::initializer_list<std::size_t> dims, int threads,
                 const F& f) {
  const StateArgs<K> a(args);
  return evaluate(model, a.states, dims, threads,
                  [&](const auto& m, std::size_t i, double* out) { store(a.apply(f, m, i), out); });
}

/// \brief A float for one state, the array of shape (N,) for a batch: the result of a scalar function.
std::variant<double, Array> scalar_or_array(const Array& a, const States& states);

/// \brief A motion as rpr.check_drives takes it: the times t (N,), q, qd, qdd (and tau if given) of shape (N, 3) or
/// (3,) (one row for every time), read and checked together.
struct MotionArrays {
  std::vector<double> t;
  VectorArray q, qd, qdd, tau;
  bool has_tau = false;

  /// \brief Sample i as rpr::MotionSample.
  rpr::MotionSample sample(std::size_t i) const { return {t[i], q.vector3(i), qd.vector3(i), qdd.vector3(i)}; }
};

/// \brief Reads the arguments of a motion; errors are rpr::ParameterError naming \p prefix + the argument ("t", "q",
/// ...): a wrong shape, no times, as many times as states.
MotionArrays read_motion_arrays(const ArrayLike& t, const ArrayLike& q, const ArrayLike& qd, const ArrayLike& qdd,
                                const std::optional<ArrayLike>& tau, const std::string& prefix);

void bind_errors(nb::module_& m);
void bind_model(nb::module_& m);
void bind_dynamics(nb::module_& m);
void bind_kinematics(nb::module_& m);
void bind_simulation(nb::module_& m);
void bind_sizing(nb::module_& m);
void bind_selection(nb::module_& m);
void bind_planning(nb::module_& m);

}  // namespace rpr_py
