// rpr.Model: a manipulator from a model file or dict (the library's model-file reader, rpr/io/model_file.hpp), the example arms,
// the paper's uniform links; back to a dict or JSON text; payload, gravity and friction regularisation.
#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>
#include <nanobind/stl/array.h>
#include <nanobind/stl/filesystem.h>
#include <nanobind/stl/optional.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/variant.h>

#include <array>
#include <cerrno>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <variant>

#include "rpr/io/model_file.hpp"
#include "rpr/rpr.hpp"
#include "py_arrays.hpp"
#include "py_docs.hpp"
#include "py_model.hpp"

namespace rpr_py {

namespace {

using nlohmann::json;
using nlohmann::ordered_json;

/// A Python object (dicts, lists, tuples, numbers, strings, bools, None, NumPy arrays and scalars) as JSON; \p path
/// names it in errors ("links[1].com").
json to_json_value(nb::handle h, const std::string& path) {
  if (h.is_none()) return nullptr;
  if (PyBool_Check(h.ptr())) return h.ptr() == Py_True;
  if (PyLong_Check(h.ptr())) {
    int overflow = 0;
    const long long v = PyLong_AsLongLongAndOverflow(h.ptr(), &overflow);
    if (overflow == 0) return v;
    return PyLong_AsDouble(h.ptr());
  }
  if (PyFloat_Check(h.ptr())) return PyFloat_AsDouble(h.ptr());
  if (PyUnicode_Check(h.ptr())) return nb::cast<std::string>(h);
  if (PyDict_Check(h.ptr())) {
    json out = json::object();
    for (const auto& [key, value] : nb::borrow<nb::dict>(h)) {
      if (!PyUnicode_Check(key.ptr()))
        rpr_py::raise_parameter_error((path.empty() ? std::string() : path + ": ") + "keys must be strings (got " +
                                          nb::cast<std::string>(nb::repr(key)) + ")",
                                      path);
      const std::string k = nb::cast<std::string>(key);
      out[k] = to_json_value(value, path.empty() ? k : path + "." + k);
    }
    return out;
  }
  if (PyList_Check(h.ptr()) || PyTuple_Check(h.ptr())) {
    json out = json::array();
    std::size_t i = 0;
    for (const nb::handle e : h) {
      out.push_back(to_json_value(e, path + "[" + std::to_string(i) + "]"));
      ++i;
    }
    return out;
  }
  if (nb::hasattr(h, "tolist")) return to_json_value(h.attr("tolist")(), path);  // NumPy arrays and scalars
  raise_parameter_error((path.empty() ? std::string("the model") : path) + ": cannot be read as JSON (got " +
                            nb::cast<std::string>(nb::str(nb::handle(reinterpret_cast<PyObject*>(Py_TYPE(h.ptr()))))) +
                            ")",
                        path);
}

/// JSON as Python objects, in the document's order.
nb::object to_python(const ordered_json& j) {
  switch (j.type()) {
    case ordered_json::value_t::object: {
      nb::dict d;
      for (auto it = j.begin(); it != j.end(); ++it) d[it.key().c_str()] = to_python(*it);
      return std::move(d);
    }
    case ordered_json::value_t::array: {
      nb::list l;
      for (const auto& e : j) l.append(to_python(e));
      return std::move(l);
    }
    case ordered_json::value_t::number_integer:
      return nb::int_(j.get<long long>());
    case ordered_json::value_t::number_unsigned:
      return nb::int_(j.get<unsigned long long>());
    case ordered_json::value_t::number_float:
      return nb::float_(j.get<double>());
    case ordered_json::value_t::boolean:
      return nb::bool_(j.get<bool>());
    case ordered_json::value_t::string:
      return nb::str(j.get<std::string>().c_str());
    default:
      return nb::none();
  }
}

PyModel from_description(const rpr::ModelDescription& d) { return PyModel(d.scheme, d.parameters); }

rpr::ModelDescription description(const PyModel& m) { return {m.scheme(), m.parameters()}; }

PyModel from_dict(const nb::dict& d) { return from_description(rpr::model_from_json(to_json_value(d, ""))); }

PyModel from_file(const std::filesystem::path& path) {
  const std::string name = path.string();
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    PyErr_SetFromErrnoWithFilename(PyExc_OSError, name.c_str());
    throw nb::python_error();
  }
  std::ostringstream text;
  text << in.rdbuf();
  try {
    return from_description(rpr::model_from_json(rpr::parse_json_strict(text.str())));
  } catch (const rpr::ParameterError& e) {
    raise_parameter_error(rpr::located_message(name, e), e.field());
  }
}

nb::dict body_dict(const rpr::RigidBodyd& b) {
  nb::dict d;
  d["mass"] = b.mass;
  d["com"] = nb::make_tuple(b.com(0), b.com(1), b.com(2));
  const std::array<double, 6> e = b.inertia_entries();
  d["inertia"] = nb::make_tuple(e[0], e[1], e[2], e[3], e[4], e[5]);
  return d;
}

std::string model_repr(const PyModel& m) {
  using rpr::format_number;
  const rpr::Parametersd& p = m.parameters();
  const double total = m.visit([](const auto& model) { return model.total_mass(); });
  return "rpr.Model(scheme=" + std::to_string(m.scheme()) + ", lengths=(" + format_number(p.lengths[0]) + ", " +
         format_number(p.lengths[1]) + ", " + format_number(p.lengths[2]) + "), total_mass=" + format_number(total) +
         ", payload_mass=" + format_number(p.payload.mass) + ")";
}

using ModelClass = nb::class_<PyModel>;

/// The constructors: from a model file or dict, the example arm, the paper's uniform links.
void def_constructors(ModelClass& c) {
  c.def_static(
          "from_json",
          [](const std::variant<nb::dict, std::filesystem::path>& source) {
            if (const nb::dict* d = std::get_if<nb::dict>(&source)) return from_dict(*d);
            return from_file(std::get<std::filesystem::path>(source));
          },
          nb::arg("source"),
          "A model from a model file (a path) or from a dict in the same layout (docs/tool.md, \"Model file\").\n\n"
          "The layout is checked strictly: unknown keys, wrong types or counts and duplicate keys are errors; then "
          "the physics (finite numbers, positive lengths and masses, physically possible inertia tensors, non-zero "
          "gear ratios, ...).\n\n"
          "Args:\n"
          "    source: the path of a JSON model file, or a dict such as Model.to_dict() returns.\n\n"
          "Raises:\n"
          "    rpr.ParameterError: a ValueError whose field names the entry, e.g. \"links[1].mass\" or "
          "\"drives[0].gear_ratio\"; for a file the message starts with the file name.\n"
          "    OSError: the file cannot be read.")
      .def_static(
          "example", [](int scheme) { return from_description(rpr::builtin_model(scheme)); }, nb::arg("scheme"),
          rpr_py::scheme_doc("The realistic example arm of scheme {schemes}, the built-in model of the rpr tool and of the benchmarks: "
          "full inertia tensors, centres of mass off the link axes, a 1.2 kg payload, geared drives with rotor "
          "inertia and friction (rpr::example_parameters).\n\n"
          "Args:\n"
          "    scheme: {schemes}."))
      .def_static(
          "paper_uniform",
          [](int scheme, const std::array<double, 3>& lengths, const std::array<double, 3>& masses,
             const ArrayLike& principal, double payload_mass) {
            const VectorArray a = vector_array(principal, "principal");
            if (!a.batch || a.size != 3)
              throw rpr::ParameterError("principal", "expected shape (3, 3): (I_xi, I_yi, I_zi) of each link");
            const std::array<rpr::Vector3d, 3> moments{a.vector3(0), a.vector3(1), a.vector3(2)};
            return PyModel(scheme, rpr::paper_uniform_parameters(scheme, lengths, masses, moments, payload_mass));
          },
          nb::arg("scheme"), nb::arg("lengths"), nb::arg("masses"), nb::arg("principal"), nb::arg("payload_mass") = 0.0,
          rpr_py::scheme_doc("The paper's uniform links of scheme {schemes}: centres of mass where the paper puts them (docs/model.md), "
          "diagonal inertia tensors diag(I_xi, I_yi, I_zi) in frame-i axes, a point payload at the gripper O3, "
          "drives of ratio 1 without rotor inertia or friction (rpr::paper_uniform_parameters).\n\n"
          "Args:\n"
          "    scheme: {schemes}.\n"
          "    lengths: l1, l2, l3 [m].\n"
          "    masses: m1, m2, m3 [kg].\n"
          "    principal: shape (3, 3), row i the moments (I_xi, I_yi, I_zi) of link i+1 [kg m^2].\n"
          "    payload_mass: mass of the point payload at O3 [kg] (>= 0)."));
}

/// The model as a dict, a model file, URDF and MJCF.
void def_exports(ModelClass& c) {
  c.def(
          "to_dict",
          [](const PyModel& self) {
            return Dict(nb::borrow<nb::dict>(to_python(rpr::model_to_json(description(self)))));
          },
          "The model in the layout of the model file, every optional key present (defaults filled in): "
          "Model.from_json(model.to_dict()) gives the same model.")
      .def(
          "to_json",
          [](const PyModel& self, const std::optional<std::filesystem::path>& path) {
            const std::string text = rpr::pretty_json(rpr::model_to_json(description(self)));
            if (path) {
              std::ofstream out(*path, std::ios::binary);
              if (out) out << text;
              if (!out) {
                PyErr_SetFromErrnoWithFilename(PyExc_OSError, path->string().c_str());
                throw nb::python_error();
              }
            }
            return text;
          },
          nb::arg("path") = nb::none(),
          "The model file's JSON text (what `rpr check --out` writes); written to path too if one is given.")
      .def(
          "to_urdf",
          [](const PyModel& self) {
            rpr::UrdfExportOptions o;
            o.bounds = rpr::joint_bounds_of(self.parameters());
            return rpr::to_urdf(self.scheme(), self.parameters(), o);
          },
          "The URDF text of the model, as `rpr export --format urdf` writes it (rpr::to_urdf, docs/interop.md): the "
          "joint limits and, as effort, the drives' peak torque through the gear in <limit>, and the whole model "
          "(ratings, efficiency, limits) in <rpr:model>, so that `rpr import` reads it back as the same model.")
      .def(
          "to_mjcf",
          [](const PyModel& self) {
            rpr::MjcfExportOptions o;
            o.bounds = rpr::joint_bounds_of(self.parameters());
            return rpr::to_mjcf(self.scheme(), self.parameters(), o);
          },
          "The MJCF text of the model with the default options of rpr::MjcfExportOptions (rpr::to_mjcf, "
          "docs/interop.md): ranges and force limits from the model, a motor of gear n on each joint.");
}

/// The parameters users read and set: scheme, lengths, gravity, friction, gears, masses, payload.
void def_properties(ModelClass& c) {
  c.def_prop_ro("scheme", &PyModel::scheme, rpr_py::scheme_doc("The kinematic scheme: {schemes}."))
      .def_prop_ro(
          "lengths", [](const PyModel& self) { return self.parameters().lengths; }, "l1, l2, l3 [m].")
      .def_prop_rw(
          "gravity",
          [](const PyModel& self) {
            const rpr::Vector3d& g = self.parameters().gravity;
            return std::array<double, 3>{g(0), g(1), g(2)};
          },
          [](PyModel& self, const ArrayLike& g) {
            const rpr::Vector3d v = vector_of<3>(g, "gravity");
            self.visit_mutable([&](auto& model) { model.set_gravity(v); });
          },
          "The gravity vector g0 in the base frame [m/s^2] (default (0, 0, -9.81)); assign to tilt the base.")
      .def_prop_rw(
          "friction_regularisation", [](const PyModel& self) { return self.parameters().friction_regularisation; },
          [](PyModel& self, double v) {
            self.visit_mutable([&](auto& model) { model.set_friction_regularisation(v); });
          },
          "The velocity v_eps of the smooth friction sign v / sqrt(v^2 + v_eps^2), joint side [rad/s or m/s] (> 0).")
      .def_prop_ro(
          "gear_ratios",
          [](const PyModel& self) {
            const auto& d = self.parameters().drives;
            return std::array<double, 3>{d[0].gear_ratio, d[1].gear_ratio, d[2].gear_ratio};
          },
          "The gear ratios n_j (motor angle = n_j q_j; rad/m for the prismatic joint 2).")
      .def_prop_ro(
          "total_mass", [](const PyModel& self) { return self.visit([](const auto& x) { return x.total_mass(); }); },
          "The mass of the links and the payload [kg].")
      .def_prop_ro(
          "payload",
          [](const PyModel& self) {
            return nb::typed<nb::dict, nb::str, nb::any>(body_dict(self.parameters().payload));
          },
          "The payload held at the gripper: a dict with mass [kg], com (3 numbers, frame 3 [m]) and inertia "
          "(Ixx, Iyy, Izz, Ixy, Ixz, Iyz about the centre of mass, frame-3 axes [kg m^2]).")
      .def(
          "set_payload",
          [](PyModel& self, double mass, const ArrayLike& com, const ArrayLike& inertia) {
            const rpr::Vector3d c = vector_of<3>(com, "payload.com");
            const Eigen::Matrix<double, 6, 1> e = vector_of<6>(inertia, "payload.inertia");
            const rpr::RigidBodyd b = rpr::RigidBodyd::from_entries(mass, c, {e(0), e(1), e(2), e(3), e(4), e(5)});
            self.visit_mutable([&](auto& model) { model.set_payload(b); });
          },
          nb::arg("mass"), nb::arg("com") = std::array<double, 3>{0, 0, 0},
          nb::arg("inertia") = std::array<double, 6>{0, 0, 0, 0, 0, 0},
          "Grasp or release: replaces the payload (validated; mass 0: none) and refolds only what depends on it.\n\n"
          "Args:\n"
          "    mass: the payload's mass [kg] (>= 0).\n"
          "    com: its centre of mass in frame 3 [m].\n"
          "    inertia: Ixx, Iyy, Izz, Ixy, Ixz, Iyz about the centre of mass, frame-3 axes [kg m^2].");
}

/// Copies, pickling and the repr.
void def_copy_and_pickle(ModelClass& c) {
  c.def(
          "copy", [](const PyModel& self) { return PyModel(self); }, "An independent copy of the model.")
      .def("__copy__", [](const PyModel& self) { return PyModel(self); })
      .def(
          "__deepcopy__", [](const PyModel& self, nb::handle) { return PyModel(self); }, nb::arg("memo"))
      .def("__getstate__",
           [](const PyModel& self) {
             return nb::borrow<nb::dict>(to_python(rpr::model_to_json(description(self))));
           })
      .def("__setstate__", [](PyModel& self, const nb::dict& state) { new (&self) PyModel(from_dict(state)); })
      .def("__repr__", &model_repr);
}

}  // namespace

void bind_model(nb::module_& m) {
  ModelClass c(m, "Model",
               rpr_py::scheme_doc("A manipulator of one of the schemes {schemes} (the paper's Fig. 1-3): its "
                                  "parameters, validated, and the coefficients of its dynamics folded from them once "
                                  "(rpr::Model).\n\n"
                                  "Build it with Model.from_json (a model file or a dict in its layout, docs/tool.md "
                                  "\"Model file\"), Model.example or Model.paper_uniform. An invalid parameter raises "
                                  "rpr.ParameterError (a ValueError) whose field names it, e.g. "
                                  "\"links[1].inertia\". Models can be copied and pickled."));
  def_constructors(c);
  def_exports(c);
  def_properties(c);
  def_copy_and_pickle(c);
}

}  // namespace rpr_py
