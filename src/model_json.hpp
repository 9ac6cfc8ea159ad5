/// \file model_json.hpp
/// \brief The model file of the rpr tool (JSON): reading with strict checks, and writing with every default filled in.
///
/// Layout and defaults: docs/tool.md, "Model file". The same layout is used under the key "model" of
/// tests/data/pinocchio_reference.json. This header belongs to the tool, not to the library: include/rpr does not
/// depend on nlohmann_json.
///
/// Errors: model_from_json() throws rpr::ParameterError whose field() names the offending entry in the spelling the
/// library's validate() uses ("links[1].inertia", "drives[0].gear_ratio", 0-based indices), so that a JSON error
/// ("links[1].mass: must be a number (got string)") and a physics error ("links[1].mass: must be > 0 (got -1)") read
/// alike. A problem with the document as a whole has an empty field(). read_model_file() prefixes the file name and
/// throws rpr_tool::InputError.
#pragma once

#include <array>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <initializer_list>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "errors.hpp"
#include "rpr/rpr.hpp"

namespace rpr_tool {

/// \brief A model file's content: the scheme and the parameter set.
struct ModelDescription {
  int scheme = 1;
  rpr::Parametersd parameters{};
};

/// \brief The built-in default model of scheme \p scheme: rpr::example_parameters(scheme), its tensors taken as their
/// six entries [Ixx, Iyy, Izz, Ixy, Ixz, Iyz] (symmetric to the last bit), exactly as its model file
/// (`rpr check --out`) reads back.
inline ModelDescription builtin_model(int scheme) {
  ModelDescription m{scheme, rpr::example_parameters(scheme)};
  auto symmetric = [](rpr::RigidBodyd& b) { b = rpr::RigidBodyd::from_entries(b.mass, b.com, b.inertia_entries()); };
  for (rpr::RigidBodyd& b : m.parameters.links) symmetric(b);
  symmetric(m.parameters.payload);
  return m;
}

namespace json_detail {

using nlohmann::json;

// clang-format off
inline std::string type_name(const json& j) {
  switch (j.type()) {
    case json::value_t::null: return "null";
    case json::value_t::boolean: return "a boolean";
    case json::value_t::string: return "a string";
    case json::value_t::array: return "an array";
    case json::value_t::object: return "an object";
    case json::value_t::binary: return "binary data";
    case json::value_t::discarded: return "nothing";
    default: return "a number";
  }
}
// clang-format on

/// What a value is, for messages: `a string ("abc")`, `an array of 2 elements`, `1.5`.
inline std::string describe(const json& j) {
  if (j.is_number()) return j.dump();
  if (j.is_string()) {
    const std::string s = j.dump();
    return "a string (" + (s.size() > 40 ? s.substr(0, 37) + "...\"" : s) + ")";
  }
  if (j.is_array()) return "an array of " + std::to_string(j.size()) + (j.size() == 1 ? " element" : " elements");
  return type_name(j);
}

[[noreturn]] inline void fail(const std::string& field, const std::string& reason) {
  throw rpr::ParameterError(field, reason);
}

inline std::string join(std::initializer_list<const char*> names) {
  std::string out;
  for (const char* n : names) out += (out.empty() ? "" : ", ") + std::string(n);
  return out;
}

inline std::string child(const std::string& parent, const std::string& key) {
  return parent.empty() ? key : parent + "." + key;
}

/// \p j must be an object whose keys are all in \p allowed.
inline void check_object(const json& j, const std::string& field, std::initializer_list<const char*> allowed) {
  if (!j.is_object()) fail(field, "must be an object with keys " + join(allowed) + " (got " + describe(j) + ")");
  for (auto it = j.begin(); it != j.end(); ++it) {
    bool known = false;
    for (const char* a : allowed) known = known || it.key() == a;
    if (!known)
      fail(child(field, it.key()),
           "unknown key (" + (field.empty() ? std::string("the model") : field) + " has " + join(allowed) + ")");
  }
}

inline const json& required(const json& obj, const std::string& field, const char* key) {
  const auto it = obj.find(key);
  if (it == obj.end()) fail(child(field, key), "missing (required)");
  return *it;
}

inline double number(const json& j, const std::string& field) {
  if (!j.is_number()) fail(field, "must be a number (got " + describe(j) + ")");
  return j.get<double>();
}

template <std::size_t K> std::array<double, K> numbers(const json& j, const std::string& field) {
  if (!j.is_array() || j.size() != K)
    fail(field, "must be an array of " + std::to_string(K) + " numbers (got " + describe(j) + ")");
  std::array<double, K> out{};
  for (std::size_t i = 0; i < K; ++i) out[i] = number(j[i], field + "[" + std::to_string(i) + "]");
  return out;
}

inline rpr::Vector3d vector3(const json& j, const std::string& field) {
  const std::array<double, 3> a = numbers<3>(j, field);
  return {a[0], a[1], a[2]};
}

inline rpr::RigidBodyd body(const json& j, const std::string& field, bool is_payload) {
  check_object(j, field, {"mass", "com", "inertia"});
  const double mass = number(required(j, field, "mass"), field + ".mass");
  rpr::Vector3d com = rpr::Vector3d::Zero();
  std::array<double, 6> inertia{};
  if (!is_payload || j.contains("com")) com = vector3(required(j, field, "com"), field + ".com");
  if (!is_payload || j.contains("inertia")) inertia = numbers<6>(required(j, field, "inertia"), field + ".inertia");
  return rpr::RigidBodyd::from_entries(mass, com, inertia);
}

/// An optional number: \p out is set if \p key is present.
inline void optional_number(const json& j, const std::string& field, const char* key, std::optional<double>& out) {
  if (j.contains(key)) out = number(j[key], child(field, key));
}

inline rpr::MotorRating motor(const json& j, const std::string& field) {
  check_object(j, field,
               {"rated_torque", "peak_torque", "max_speed", "torque_constant", "resistance", "supply_voltage",
                "thermal_resistance", "thermal_time_constant", "max_temperature", "ambient_temperature"});
  rpr::MotorRating m;
  optional_number(j, field, "rated_torque", m.rated_torque);
  optional_number(j, field, "peak_torque", m.peak_torque);
  optional_number(j, field, "max_speed", m.max_speed);
  optional_number(j, field, "torque_constant", m.torque_constant);
  optional_number(j, field, "resistance", m.resistance);
  optional_number(j, field, "supply_voltage", m.supply_voltage);
  optional_number(j, field, "thermal_resistance", m.thermal_resistance);
  optional_number(j, field, "thermal_time_constant", m.thermal_time_constant);
  optional_number(j, field, "max_temperature", m.max_temperature);
  if (j.contains("ambient_temperature"))
    m.ambient_temperature = number(j["ambient_temperature"], field + ".ambient_temperature");
  return m;
}

inline rpr::GearboxRating gearbox(const json& j, const std::string& field) {
  check_object(j, field, {"rated_torque", "peak_torque", "max_input_speed"});
  rpr::GearboxRating g;
  optional_number(j, field, "rated_torque", g.rated_torque);
  optional_number(j, field, "peak_torque", g.peak_torque);
  optional_number(j, field, "max_input_speed", g.max_input_speed);
  return g;
}

inline rpr::Drived drive(const json& j, const std::string& field) {
  check_object(j, field, {"rotor_inertia", "gear_ratio", "viscous", "coulomb", "efficiency", "motor", "gearbox"});
  rpr::Drived d;  // rotor 0, ratio 1, no friction, efficiency 1, no ratings
  if (j.contains("rotor_inertia")) d.rotor_inertia = number(j["rotor_inertia"], field + ".rotor_inertia");
  if (j.contains("gear_ratio")) d.gear_ratio = number(j["gear_ratio"], field + ".gear_ratio");
  if (j.contains("viscous")) d.viscous = number(j["viscous"], field + ".viscous");
  if (j.contains("coulomb")) d.coulomb = number(j["coulomb"], field + ".coulomb");
  if (j.contains("efficiency")) d.efficiency = number(j["efficiency"], field + ".efficiency");
  if (j.contains("motor")) d.motor = motor(j["motor"], field + ".motor");
  if (j.contains("gearbox")) d.gearbox = gearbox(j["gearbox"], field + ".gearbox");
  return d;
}

/// A joint limit: {"position": [lower, upper], "velocity": v, "acceleration": a}, every key optional; a bound of the
/// position given as null is no bound on that side.
inline rpr::JointLimit limit(const json& j, const std::string& field) {
  check_object(j, field, {"position", "velocity", "acceleration"});
  rpr::JointLimit l;
  if (j.contains("position")) {
    const json& p = j["position"];
    const std::string f = field + ".position";
    if (!p.is_array() || p.size() != 2)
      fail(f, "must be an array of 2 numbers [lower, upper] (got " + describe(p) + ")");
    const double inf = std::numeric_limits<double>::infinity();
    l.lower = p[0].is_null() ? -inf : number(p[0], f + "[0]");
    l.upper = p[1].is_null() ? inf : number(p[1], f + "[1]");
  }
  if (j.contains("velocity")) l.velocity = number(j["velocity"], field + ".velocity");
  if (j.contains("acceleration")) l.acceleration = number(j["acceleration"], field + ".acceleration");
  return l;
}

inline const json& array3(const json& j, const std::string& field, const char* what) {
  if (!j.is_array() || j.size() != 3)
    fail(field, std::string("must be an array of 3 ") + what + " (got " + describe(j) + ")");
  return j;
}

/// A compact pretty printer: arrays of numbers on one line; short arrays of such arrays, and short objects of
/// scalars and arrays of scalars, on one line too; everything else one element a line.
template <typename J> bool is_flat(const J& j) {
  if (!j.is_array() && !j.is_object()) return true;
  bool scalars = true, nested_flat = true, scalars_or_arrays = true;
  for (const auto& e : j) {
    scalars = scalars && !e.is_array() && !e.is_object();
    nested_flat = nested_flat && e.is_array() && is_flat(e);
    bool scalar_array = e.is_array();
    for (const auto& x : e) scalar_array = scalar_array && !x.is_array() && !x.is_object();
    scalars_or_arrays = scalars_or_arrays && ((!e.is_array() && !e.is_object()) || scalar_array);
  }
  if (j.is_array() && scalars) return true;
  return (scalars || (j.is_array() && nested_flat) || (j.is_object() && scalars_or_arrays)) && j.dump().size() <= 100;
}

template <typename J> void pretty(std::ostringstream& os, const J& j, int indent) {
  const std::string pad(static_cast<std::size_t>(indent + 2), ' ');
  if (is_flat(j)) {
    if (!j.is_array() && !j.is_object()) {
      os << j.dump();
      return;
    }
    os << (j.is_array() ? '[' : '{');
    bool first = true;
    for (auto it = j.begin(); it != j.end(); ++it) {
      os << (first ? "" : ", ");
      if (j.is_object()) os << J(it.key()).dump() << ": ";
      pretty(os, *it, indent);
      first = false;
    }
    os << (j.is_array() ? ']' : '}');
    return;
  }
  const bool obj = j.is_object();
  os << (obj ? "{\n" : "[\n");
  bool first = true;
  for (auto it = j.begin(); it != j.end(); ++it) {
    os << (first ? "" : ",\n") << pad;
    if (obj) os << J(it.key()).dump() << ": ";
    pretty(os, *it, indent + 2);
    first = false;
  }
  os << '\n' << std::string(static_cast<std::size_t>(indent), ' ') << (obj ? '}' : ']');
}

}  // namespace json_detail

/// \brief Reads a model from a parsed JSON document: layout and defaults of docs/tool.md, unknown keys are errors.
///
/// Checks the layout (keys, types, counts) and then the physics: rpr::validate() and the Model constructor's checks,
/// by building the model once. Throws rpr::ParameterError naming the field (empty field: the document itself).
inline ModelDescription model_from_json(const nlohmann::json& j) {
  using namespace json_detail;
  if (!j.is_object()) fail("", "the model must be a JSON object (got " + describe(j) + ")");
  check_object(j, "",
               {"scheme", "lengths", "gravity", "links", "payload", "drives", "limits", "friction_regularisation"});
  ModelDescription m;
  const json& scheme = required(j, "", "scheme");
  if (!scheme.is_number_integer() || scheme.get<long long>() < 1 || scheme.get<long long>() > rpr::kSchemeCount)
    fail("scheme", "must be " + rpr::scheme_numbers() + " (got " + describe(scheme) + ")");
  m.scheme = scheme.get<int>();
  rpr::Parametersd& p = m.parameters;
  p.lengths = numbers<3>(required(j, "", "lengths"), "lengths");
  if (j.contains("gravity")) p.gravity = vector3(j["gravity"], "gravity");
  const json& links = array3(required(j, "", "links"), "links", "link objects");
  for (std::size_t i = 0; i < 3; ++i) p.links[i] = body(links[i], "links[" + std::to_string(i) + "]", false);
  if (j.contains("payload")) p.payload = body(j["payload"], "payload", true);
  if (j.contains("drives")) {
    const json& drives = array3(j["drives"], "drives", "drive objects");
    for (std::size_t i = 0; i < 3; ++i) p.drives[i] = drive(drives[i], "drives[" + std::to_string(i) + "]");
  }
  if (j.contains("limits")) {
    const json& limits = array3(j["limits"], "limits", "limit objects");
    for (std::size_t i = 0; i < 3; ++i) p.limits[i] = limit(limits[i], "limits[" + std::to_string(i) + "]");
  }
  if (j.contains("friction_regularisation"))
    p.friction_regularisation = number(j["friction_regularisation"], "friction_regularisation");
  // The physics: validate() names the field; the Model constructor adds the check of a singular mass matrix.
  rpr::with_model(m.scheme, p, [](const auto&) { return 0; });
  return m;
}

/// \brief The model as JSON, every optional key present with its value (defaults filled in), in the documented order.
inline nlohmann::ordered_json model_to_json(const ModelDescription& m) {
  using nlohmann::ordered_json;
  const rpr::Parametersd& p = m.parameters;
  auto vec = [](const rpr::Vector3d& v) { return ordered_json::array({v(0), v(1), v(2)}); };
  auto body = [&](const rpr::RigidBodyd& b) {
    ordered_json o;
    o["mass"] = b.mass;
    o["com"] = vec(b.com);
    const std::array<double, 6> e = b.inertia_entries();
    o["inertia"] = ordered_json(std::vector<double>(e.begin(), e.end()));
    return o;
  };
  ordered_json j;
  j["scheme"] = m.scheme;
  j["lengths"] = ordered_json::array({p.lengths[0], p.lengths[1], p.lengths[2]});
  j["gravity"] = vec(p.gravity);
  j["links"] = ordered_json::array({body(p.links[0]), body(p.links[1]), body(p.links[2])});
  j["payload"] = body(p.payload);
  j["drives"] = ordered_json::array();
  auto optional = [](ordered_json& o, const char* key, const std::optional<double>& x) {
    if (x) o[key] = *x;
  };
  for (const rpr::Drived& d : p.drives) {
    ordered_json o;
    o["rotor_inertia"] = d.rotor_inertia;
    o["gear_ratio"] = d.gear_ratio;
    o["viscous"] = d.viscous;
    o["coulomb"] = d.coulomb;
    o["efficiency"] = d.efficiency;
    const rpr::MotorRating& m = d.motor;
    if (m.any() || m.ambient_temperature != rpr::MotorRating().ambient_temperature) {
      ordered_json r = ordered_json::object();
      optional(r, "rated_torque", m.rated_torque);
      optional(r, "peak_torque", m.peak_torque);
      optional(r, "max_speed", m.max_speed);
      optional(r, "torque_constant", m.torque_constant);
      optional(r, "resistance", m.resistance);
      optional(r, "supply_voltage", m.supply_voltage);
      optional(r, "thermal_resistance", m.thermal_resistance);
      optional(r, "thermal_time_constant", m.thermal_time_constant);
      optional(r, "max_temperature", m.max_temperature);
      r["ambient_temperature"] = m.ambient_temperature;
      o["motor"] = r;
    }
    if (d.gearbox.any()) {
      ordered_json r = ordered_json::object();
      optional(r, "rated_torque", d.gearbox.rated_torque);
      optional(r, "peak_torque", d.gearbox.peak_torque);
      optional(r, "max_input_speed", d.gearbox.max_input_speed);
      o["gearbox"] = r;
    }
    j["drives"].push_back(o);
  }
  j["limits"] = ordered_json::array();
  for (const rpr::JointLimit& l : p.limits) {
    ordered_json o = ordered_json::object();
    auto bound = [](double x) { return std::isfinite(x) ? ordered_json(x) : ordered_json(nullptr); };
    if (std::isfinite(l.lower) || std::isfinite(l.upper))
      o["position"] = ordered_json::array({bound(l.lower), bound(l.upper)});
    if (std::isfinite(l.velocity)) o["velocity"] = l.velocity;
    if (std::isfinite(l.acceleration)) o["acceleration"] = l.acceleration;
    j["limits"].push_back(o);
  }
  j["friction_regularisation"] = p.friction_regularisation;
  return j;
}

/// \brief JSON text, indented, short arrays on one line (what `rpr check` prints).
template <typename J> std::string pretty_json(const J& j) {
  std::ostringstream os;
  json_detail::pretty(os, j, 0);
  os << '\n';
  return os.str();
}

/// \brief Parses JSON text strictly: a syntax error, a number out of range or a duplicate key (which JSON parsers
/// otherwise resolve silently, last one wins) throws rpr::ParameterError; its field() is the path of the duplicate
/// key, empty for a syntax error (whose reason gives line and column).
inline nlohmann::json parse_json_strict(const std::string& text) {
  using nlohmann::json;
  struct Frame {
    bool array = false;
    std::size_t index = 0;
    std::string key;
    std::vector<std::string> keys;
  };
  std::vector<Frame> stack;
  auto path = [&]() {
    std::string out;
    for (const Frame& f : stack) {
      if (f.array)
        out += "[" + std::to_string(f.index) + "]";
      else if (!f.key.empty())
        out += (out.empty() ? "" : ".") + f.key;
    }
    return out;
  };
  auto finished_value = [&]() {
    if (!stack.empty() && stack.back().array) ++stack.back().index;
  };
  json::parser_callback_t cb = [&](int, json::parse_event_t event, json& parsed) {
    switch (event) {
      case json::parse_event_t::object_start:
        stack.push_back(Frame{});
        break;
      case json::parse_event_t::array_start:
        stack.push_back(Frame{true, 0, {}, {}});
        break;
      case json::parse_event_t::object_end:
      case json::parse_event_t::array_end:
        stack.pop_back();
        finished_value();
        break;
      case json::parse_event_t::key: {
        Frame& f = stack.back();
        f.key = parsed.get<std::string>();
        for (const std::string& k : f.keys)
          if (k == f.key) json_detail::fail(path(), "duplicate key");
        f.keys.push_back(f.key);
        break;
      }
      case json::parse_event_t::value:
        finished_value();
        break;
    }
    return true;
  };
  try {
    return json::parse(text, cb, /*allow_exceptions=*/true, /*ignore_comments=*/false);
  } catch (const json::exception& e) {
    std::string what = e.what();
    const std::size_t close = what.find("] ");
    if (what.rfind("[json.exception.", 0) == 0 && close != std::string::npos) what = what.substr(close + 2);
    json_detail::fail("", "invalid JSON: " + what);
  }
}

/// \brief "file: field: reason" (or "file: reason" when the field is empty) from a ParameterError.
inline std::string located_message(const std::string& file, const rpr::ParameterError& e) {
  if (e.field().empty()) {
    const std::string what = e.what();
    return file + ": " + (what.rfind(": ", 0) == 0 ? what.substr(2) : what);
  }
  return file + ": " + e.what();
}

/// \brief Reads and checks a model file. Throws InputError "file: field: reason" (one line).
inline ModelDescription read_model_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open: " + std::strerror(errno));
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw InputError(path + ": cannot read the model file");
  try {
    return model_from_json(parse_json_strict(text.str()));
  } catch (const rpr::ParameterError& e) {
    throw InputError(located_message(path, e));
  }
}

}  // namespace rpr_tool
