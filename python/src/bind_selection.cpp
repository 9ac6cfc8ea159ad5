// Drive selection: rpr.select_drives, the best motor and gearbox per joint from part catalogs for a set of motions
// (rpr::select_drives, rpr::read_catalog), as dicts in the layout of `rpr select --summary`.
#include <nanobind/nanobind.h>
#include <nanobind/stl/filesystem.h>
#include <nanobind/stl/optional.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/vector.h>

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "py_arrays.hpp"
#include "py_docs.hpp"
#include "py_model.hpp"

namespace rpr_py {

namespace {

using namespace nb::literals;

using Motion = std::vector<rpr::MotionSample>;

nb::object optional_float(const std::optional<double>& x) { return x ? nb::object(nb::float_(*x)) : nb::none(); }

/// The objective named \p name: "mass", "cost" or "margin".
rpr::SelectionObjective objective_of(const std::string& name) {
  if (name == "mass") return rpr::SelectionObjective::mass;
  if (name == "cost") return rpr::SelectionObjective::cost;
  if (name == "margin") return rpr::SelectionObjective::margin;
  throw rpr::ParameterError("objective", "must be \"mass\", \"cost\" or \"margin\" (got \"" + name + "\")");
}

/// Motion \p k of the list: a dict with t, q, qd, qdd (other keys, such as rpr.time_optimal's, ignored; no tau:
/// the forces depend on the design), a tuple (t, q, qd, qdd), each as rpr.check_drives takes them, or an array of
/// shape (N, 10): t, q1..3, qd1..3, qdd1..3 per row.
Motion read_motion(nb::handle motion, std::size_t k) {
  const std::string name = "motions[" + std::to_string(k) + "]";
  const auto part = [&](nb::handle h) { return ArrayLike{nb::borrow(h)}; };
  std::optional<MotionArrays> arrays;
  if (nb::isinstance<nb::dict>(motion)) {
    const nb::dict d = nb::borrow<nb::dict>(motion);
    if (d.contains("tau"))
      throw rpr::ParameterError(name + ".tau",
                                "not taken: the forces depend on the drives chosen (inverse dynamics of each design)");
    for (const char* key : {"t", "q", "qd", "qdd"})
      if (!d.contains(key)) throw rpr::ParameterError(name + "." + key, "missing (a motion dict has t, q, qd, qdd)");
    arrays = read_motion_arrays(part(d["t"]), part(d["q"]), part(d["qd"]), part(d["qdd"]), std::nullopt, name + ".");
  } else if (nb::isinstance<nb::tuple>(motion)) {
    const nb::tuple t = nb::borrow<nb::tuple>(motion);
    if (t.size() != 4)
      throw rpr::ParameterError(name, "a motion tuple is (t, q, qd, qdd) (got " + std::to_string(t.size()) +
                                          " entries)");
    arrays = read_motion_arrays(part(t[0]), part(t[1]), part(t[2]), part(t[3]), std::nullopt, name + ".");
  }
  Motion samples;
  if (arrays) {
    samples.reserve(arrays->t.size());
    for (std::size_t i = 0; i < arrays->t.size(); ++i) samples.push_back(arrays->sample(i));
    return samples;
  }
  const VectorArray a = vector_array(ArrayLike{nb::borrow(motion)}, name.c_str(), 10);
  samples.reserve(a.size);
  for (std::size_t i = 0; i < a.size; ++i) {
    rpr::MotionSample s;
    s.t = a.at(i, 0);
    for (int j = 0; j < 3; ++j) {
      s.q(j) = a.at(i, 1 + j);
      s.qd(j) = a.at(i, 4 + j);
      s.qdd(j) = a.at(i, 7 + j);
    }
    samples.push_back(s);
  }
  return samples;
}

/// A design as `rpr select --summary` writes it (cost and a drive's worst check None where absent), and the model
/// with its drives.
Dict design_dict(const rpr::Catalog& c, const rpr::DriveDesign& d, int scheme, const rpr::Parametersd& base) {
  Dict o;
  o["mass"] = d.mass;
  o["cost"] = optional_float(d.cost);
  o["worst_margin"] = d.worst_margin;
  nb::list drives;
  for (std::size_t j = 0; j < 3; ++j) {
    const rpr::SelectedDrive& s = d.drives[j];
    const rpr::GearboxPart& g = c.gearboxes[s.gearbox];
    Dict x;
    x["drive"] = j + 1;
    x["motor"] = c.motors[s.motor].key;
    x["gearbox"] = g.key;
    x["ratio"] = g.ratio * g.direction;
    x["mass"] = s.mass;
    x["worst_check"] = s.worst ? nb::object(nb::str(s.worst->name())) : nb::none();
    x["margin"] = s.worst ? nb::object(nb::float_(s.worst->margin)) : nb::none();
    x["motion"] = s.worst ? nb::object(nb::int_(s.worst_motion + 1)) : nb::none();
    drives.append(x);
  }
  o["drives"] = drives;
  o["model"] = nb::cast(PyModel(scheme, rpr::with_design(base, c, d)));
  return o;
}

Dict select_drives(const PyModel& model, const nb::sequence& motions_arg, const std::filesystem::path& motors,
                   const std::filesystem::path& gearboxes, const std::optional<std::filesystem::path>& compatibility,
                   const std::string& objective, int top, double dwell, bool pareto) {
  rpr::SelectionOptions options;
  options.objective = objective_of(objective);
  options.top = top;
  options.dwell = dwell;
  options.pareto = pareto;
  if (top < 1) throw rpr::ParameterError("top", "must be >= 1 (got " + std::to_string(top) + ")");
  std::vector<Motion> motions;
  std::size_t k = 0;
  for (const nb::handle m : motions_arg) motions.push_back(read_motion(m, k++));
  if (motions.empty()) throw rpr::ParameterError("motions", "no motion given");
  rpr::Catalog catalog;
  rpr::SelectionResult r;
  {
    nb::gil_scoped_release release;
    catalog = rpr::read_catalog(motors.string(), gearboxes.string(),
                                compatibility ? std::optional<std::string>(compatibility->string()) : std::nullopt);
    r = model.visit([&](const auto& m) { return rpr::select_drives(m, motions, catalog, options); });
  }
  const int scheme = model.scheme();
  const rpr::Parametersd& base = model.parameters();
  Dict out;
  out["objective"] = objective;
  nb::list designs, front;
  for (const rpr::DriveDesign& d : r.designs) designs.append(design_dict(catalog, d, scheme, base));
  for (const rpr::DriveDesign& d : r.pareto) front.append(design_dict(catalog, d, scheme, base));
  out["designs"] = designs;
  out["pareto"] = front;
  nb::list left_out;
  for (const std::string& s : r.left_out) left_out.append(nb::str(s.c_str()));
  out["left_out"] = left_out;
  out["joint_checks"] = r.joint_checks;
  out["designs_visited"] = r.designs_visited;
  nb::list joints;
  for (const rpr::JointExclusions& e : r.joints) {
    Dict j;
    j["pairs"] = e.pairs;
    j["checked"] = e.checked;
    j["never_fit"] = e.never_fit;
    Dict by_check;
    for (const auto& [check, count] : e.by_check) by_check[check.c_str()] = count;
    j["by_check"] = by_check;
    joints.append(j);
  }
  out["joints"] = joints;
  return out;
}

}  // namespace

void bind_selection(nb::module_& m) {
  m.def("select_drives", &select_drives, "model"_a, "motions"_a, "motors"_a, "gearboxes"_a,
        "compatibility"_a = nb::none(), "objective"_a = "mass", "top"_a = 5, "dwell"_a = 0.0, "pareto"_a = true,
        "Which drives to buy: one motor and one gearbox per joint from part catalogs such that every motion fits "
        "every drive check, the drives' own masses and rotors in the dynamics; the best designs, exactly, as "
        "`rpr select` (rpr::select_drives, docs/tool.md \"rpr select\").\n\n"
        "A part fills a drive as rpr::fill_drive: rotor_inertia = motor inertia + gearbox inertia, gear_ratio = "
        "ratio x direction, efficiency = the gearbox's (the model's where the catalog has none), the motor's and the "
        "gearbox's ratings and masses; the model's friction and mounts are kept. A part without a mass is left out "
        "(and listed). The search is a branch and bound over the joints whose result is that of checking every "
        "design; it runs without the GIL.\n\n"
        "Args:\n" RPR_PY_ARGS_MODEL
        "    motions: a list of motions that must all fit, each an array of shape (N, 10) (t, q1..3, qd1..3, "
        "qdd1..3 per row, the columns of a trajectory CSV), a tuple (t, q, qd, qdd) or a dict with t, q, qd, qdd "
        "(other keys ignored: rpr.time_optimal's result is one), the arrays as rpr.check_drives takes them.\n"
        "    motors, gearboxes: the catalog files (CSV, MGDB's columns: examples/catalogs/README.md).\n"
        "    compatibility: the file of which gearboxes fit which motor; None: every pair fits.\n"
        "    objective: \"mass\" (the drives' total mass; of two as light, the larger worst margin first), \"cost\" "
        "(parts without a cost left out) or \"margin\" (the largest worst margin).\n"
        "    top: how many of the best designs (>= 1).\n"
        "    dwell: seconds at rest after each motion [s], as for rpr.check_drives.\n"
        "    pareto: also the Pareto front of total mass against worst margin.\n"
        "\nReturns:\n"
        "    a dict in the layout of `rpr select --summary`: objective; designs, best first (empty: none fits) and "
        "pareto, the front lightest first, each design a dict of mass [kg], cost (None where a part has none), "
        "worst_margin (the smallest (limit - value) / limit of every check, joint and motion), drives (three dicts: "
        "drive 1-3, motor and gearbox keys, ratio (signed), mass, worst_check, its margin and motion (1-based), None "
        "without a check) and model (the rpr.Model with the design's drives); left_out (the parts left out, with "
        "why); joint_checks and designs_visited (the search's work); joints, per joint: pairs (candidate pairs), "
        "checked, never_fit and by_check (check name -> pairs it excluded).\n\n"
        "Raises:\n"
        "    rpr.FileError: a catalog file cannot be read or a row is malformed (the message names file, line and "
        "column).\n"
        "    rpr.ParameterError: a bad objective (a ValueError naming the accepted values), top < 1, a negative dwell, "
        "a motion of a wrong shape.\n"
        "    rpr.Error: a motion not valid (as rpr.check_drives), no joint with a candidate pair.\n");
}

}  // namespace rpr_py
