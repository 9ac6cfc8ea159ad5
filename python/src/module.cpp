// The extension module rpr._rpr (docs/python.md): the array conversions every binding shares, the translation of
// the library's exceptions, and the module's parts.
#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>
#include <nanobind/stl/variant.h>

#include <algorithm>
#include <string>
#include <thread>

#include "py_arrays.hpp"
#include "py_model.hpp"
#include "rpr/core/version.hpp"

namespace rpr_py {

namespace {

std::string shape_text(const nb::ndarray<const double, nb::device::cpu>& a) {
  std::string out = "(";
  for (std::size_t d = 0; d < a.ndim(); ++d) out += (d ? ", " : "") + std::to_string(a.shape(d));
  return out + (a.ndim() == 1 ? ",)" : ")");
}

/// \p object as a float64 array on the CPU: as it is if it is one, else converted by NumPy (numpy.asarray).
nb::ndarray<const double, nb::device::cpu> float64_array(const nb::handle object, const char* name, nb::object& owner) {
  nb::ndarray<const double, nb::device::cpu> a;
  if (nb::try_cast(object, a, /*convert=*/false)) return a;
  try {
    owner = nb::module_::import_("numpy").attr("asarray")(object, "float64");
  } catch (const nb::python_error& e) {
    throw rpr::ParameterError(name, std::string("must be an array of numbers (") + e.what() + ")");
  }
  if (!nb::try_cast(owner, a, /*convert=*/false))
    throw rpr::ParameterError(name, "must be an array of numbers in CPU memory");
  return a;
}

}  // namespace

VectorArray vector_array(const ArrayLike& arg, const char* name, int entries) {
  VectorArray v;
  const nb::ndarray<const double, nb::device::cpu> a = float64_array(arg.object, name, v.owner);
  const std::size_t k = static_cast<std::size_t>(entries);
  const bool one = a.ndim() == 1 && a.shape(0) == k;
  const bool many = a.ndim() == 2 && a.shape(1) == k;
  if (!one && !many)
    throw rpr::ParameterError(
        name, "expected shape (" + std::to_string(k) + ",) or (N, " + std::to_string(k) + "), got " + shape_text(a));
  v.data = a.data();
  v.batch = many;
  v.size = many ? a.shape(0) : 1;
  v.state_stride = many ? a.stride(0) : 0;
  v.entry_stride = a.stride(a.ndim() - 1);
  if (!v.owner.is_valid()) v.owner = nb::borrow(arg.object);  // the view's memory stays alive with the object
  return v;
}

std::vector<double> number_list(const ArrayLike& arg, const char* name) {
  nb::object owner;
  const nb::ndarray<const double, nb::device::cpu> a = float64_array(arg.object, name, owner);
  if (a.ndim() != 1) throw rpr::ParameterError(name, "expected shape (K,), got " + shape_text(a));
  std::vector<double> out(a.shape(0));
  for (std::size_t k = 0; k < out.size(); ++k) out[k] = a.data()[static_cast<std::ptrdiff_t>(k) * a.stride(0)];
  return out;
}

States join_states(const std::pair<const char*, VectorArray*>* arguments, std::size_t count) {
  States s;
  const char* first_batch = nullptr;
  for (std::size_t k = 0; k < count; ++k) {
    const auto& [name, v] = arguments[k];
    if (!v->batch) continue;
    if (first_batch == nullptr) {
      first_batch = name;
      s = States{v->size, true};
    } else if (v->size != s.size) {
      throw rpr::ParameterError(name,
                                std::to_string(v->size) + " states, " + first_batch + " has " + std::to_string(s.size));
    }
  }
  for (std::size_t k = 0; k < count; ++k)
    if (!arguments[k].second->batch) arguments[k].second->state_stride = 0;  // one state for all
  return s;
}

Output new_output(const States& states, std::initializer_list<std::size_t> dims) {
  std::size_t shape[8];
  std::size_t ndim = 0, total = 1;
  if (states.batch) shape[ndim++] = states.size;
  for (const std::size_t d : dims) shape[ndim++] = d;
  for (std::size_t d = 0; d < ndim; ++d) total *= shape[d];
  double* data = new double[std::max<std::size_t>(total, 1)];
  nb::capsule owner(data, [](void* p) noexcept { delete[] static_cast<double*>(p); });
  return Output{Array(data, ndim, shape, owner), data};
}

std::variant<double, Array> scalar_or_array(const Array& a, const States& states) {
  if (states.batch) return a;
  return a.data()[0];
}

std::string state_prefix(const char* name, const States& states, std::size_t i) {
  return states.batch ? std::string(name) + "[" + std::to_string(i) + "]: " : std::string();
}

rpr::FrictionSign friction_sign(const std::string& name) {
  if (name == "exact") return rpr::FrictionSign::exact;
  if (name == "smooth") return rpr::FrictionSign::smooth;
  throw rpr::ParameterError("friction", "must be \"exact\" or \"smooth\" (got \"" + name + "\")");
}

unsigned thread_count(int threads) {
  if (threads < 0)
    throw rpr::ParameterError("threads", "must be >= 1, or 0 for one per core (got " + std::to_string(threads) + ")");
  if (threads == 0) return std::max(1u, std::thread::hardware_concurrency());
  return static_cast<unsigned>(threads);
}

namespace {

/// Raises the exception class \p name of rpr._errors with (what, extra) as its arguments.
void raise_error(const char* name, const char* what, const char* extra = nullptr) {
  const nb::object cls = nb::module_::import_("rpr._errors").attr(name);
  const nb::object instance = extra != nullptr ? cls(what, extra) : cls(what);
  PyErr_SetObject(cls.ptr(), instance.ptr());
}

}  // namespace

const char* ik_status_name(rpr::IkStatus s) {
  using rpr::IkStatus;
  static constexpr std::pair<IkStatus, const char*> names[] = {
      {IkStatus::ok, "ok"},
      {IkStatus::singular_axis, "singular_axis"},
      {IkStatus::out_of_reach, "out_of_reach"},
      {IkStatus::outside_joint_limits, "outside_joint_limits"}};
  return name_of(s, names);
}

const char* singularity_name(rpr::Singularity s) {
  using rpr::Singularity;
  static constexpr std::pair<Singularity, const char*> names[] = {
      {Singularity::none, "none"},
      {Singularity::gripper_on_joint1_axis, "gripper_on_joint1_axis"},
      {Singularity::link3_along_slide, "link3_along_slide"},
      {Singularity::elbow_stretched_or_folded, "elbow_stretched_or_folded"}};
  return name_of(s, names);
}

void raise_parameter_error(const std::string& message, const std::string& field) {
  raise_error("ParameterError", message.c_str(), field.c_str());
  throw nb::python_error();
}

void bind_errors(nb::module_&) {
  // rpr::ParameterError -> rpr.ParameterError (a ValueError) with its field, rpr::IkError -> rpr.IkError with its
  // status, rpr::FileError -> rpr.FileError, any other rpr::Error -> rpr.Error (rpr::SimulationError:
  // bind_simulation).
  nb::register_exception_translator([](const std::exception_ptr& p, void*) {
    try {
      std::rethrow_exception(p);
    } catch (const rpr::ParameterError& e) {
      raise_error("ParameterError", e.what(), e.field().c_str());
    } catch (const rpr::IkError& e) {
      raise_error("IkError", e.what(), ik_status_name(e.status()));
    } catch (const rpr::FileError& e) {
      raise_error("FileError", e.what());
    } catch (const rpr::Error& e) {
      raise_error("Error", e.what());
    }
  });
}

}  // namespace rpr_py

#ifndef RPR_PY_MODULE
#define RPR_PY_MODULE _rpr
#endif
// The module's name is RPR_PY_MODULE (_rpr, or _rpr_x86_64_v3 for a copy built for that level:
// python/CMakeLists.txt); the second macro expands it before NB_MODULE pastes it into PyInit_<name>.
#define RPR_PY_NB_MODULE(name, variable) NB_MODULE(name, variable)
#define RPR_PY_STRING(name) RPR_PY_STRING_(name)
#define RPR_PY_STRING_(name) #name

RPR_PY_NB_MODULE(RPR_PY_MODULE, m) {
  m.doc() =
      "The compiled part of rpr: closed-form kinematics and dynamics of three-link R-P-R manipulators on NumPy "
      "arrays (docs/python.md). Import rpr, not this module.";
  m.attr("__version__") = RPR_VERSION_STRING;
  m.attr("SCHEME_COUNT") = rpr::kSchemeCount;
  m.attr("_module_name") = RPR_PY_STRING(RPR_PY_MODULE);
  rpr_py::bind_errors(m);
  rpr_py::bind_model(m);
  rpr_py::bind_dynamics(m);
  rpr_py::bind_kinematics(m);
  rpr_py::bind_simulation(m);
  rpr_py::bind_sizing(m);
  rpr_py::bind_selection(m);
  rpr_py::bind_planning(m);
}
