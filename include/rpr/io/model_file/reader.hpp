/// \file reader.hpp
/// \brief Reading a model file (JSON) strictly: unknown or repeated keys, wrong types and counts are errors naming the
/// field, then the physics is validated as Model<Scalar, N> does. Layout and defaults: docs/tool.md, "Model file".
///
/// The ratings' and drives' keys come from the field lists of rpr/parameters/fields.hpp, as the writer's do.
#pragma once

#include <cerrno>
#include <cstring>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "rpr/io/model_file/description.hpp"
#include "rpr/io/model_file/json_values.hpp"
#include "rpr/model/model.hpp"
#include "rpr/parameters/fields.hpp"

namespace rpr {

/// \brief Reads a model from a parsed JSON document: the layout and defaults of docs/tool.md, unknown keys are errors.
///
/// Checks the layout (keys, types, counts) and then the physics: validate() and the Model constructor's check of the
/// mass matrix, by building the model once.
/// \param document the parsed JSON (parse_json_strict() also refuses repeated keys).
/// \return the scheme and the parameters.
/// \throws ParameterError naming the field in validate()'s spelling ("drives[0].gear_ratio", 0-based); an empty
///         field() for the document as a whole.
ModelDescription model_from_json(const nlohmann::json& document);

/// \brief Parses JSON text strictly: a syntax error, a number out of range or a repeated key (which JSON parsers
/// otherwise resolve silently, the last one winning) throws ParameterError, whose field() is the path of the
/// repeated key, empty for a syntax error (whose reason gives the line and column).
/// \param text the whole document.
nlohmann::json parse_json_strict(const std::string& text);

/// \brief Reads and checks a model file.
/// \param path the file.
/// \throws FileError "file: field: reason" (one line) when the file cannot be read or its model is invalid.
ModelDescription read_model_file(const std::string& path);

/// \brief "file: field: reason", or "file: reason" when the error's field is empty.
/// \param file the name to start the message with.
/// \param error what was wrong.
std::string located_message(const std::string& file, const ParameterError& error);

// ---- implementation ------------------------------------------------------------------------------------------------

namespace detail {
namespace json {

/// The keys a field list names, in its order.
template <typename ForEach> std::vector<std::string> keys_of(ForEach for_each, std::vector<std::string> extra = {}) {
  std::vector<std::string> keys;
  for_each([&](const FieldInfo& info, auto) { keys.push_back(info.key); });
  keys.insert(keys.end(), extra.begin(), extra.end());
  return keys;
}

/// Reads the keys of a field list that \p j has into \p object; absent keys keep their defaults.
template <typename T> struct FieldReader {
  const nlohmann::json& j;
  const std::string& field;
  T& object;
  template <typename V> void operator()(const FieldInfo& info, V T::*member) const {
    const auto it = j.find(info.key);
    if (it != j.end()) object.*member = number(*it, child(field, info.key));
  }
};

inline RigidBodyd body(const nlohmann::json& j, const std::string& field, bool is_payload) {
  check_object(j, field, {"mass", "com", "inertia"});
  const double mass = number(required(j, field, "mass"), field + ".mass");
  Vector3d com = Vector3d::Zero();
  std::array<double, 6> inertia{};
  if (!is_payload || j.contains("com")) com = vector3(required(j, field, "com"), field + ".com");
  if (!is_payload || j.contains("inertia")) inertia = numbers<6>(required(j, field, "inertia"), field + ".inertia");
  return RigidBodyd::from_entries(mass, com, inertia);
}

inline MotorRating motor(const nlohmann::json& j, const std::string& field) {
  check_object(j, field, keys_of([](auto f) { for_each_motor_field(f); }));
  MotorRating m;
  for_each_motor_field(FieldReader<MotorRating>{j, field, m});
  return m;
}

inline GearboxRating gearbox(const nlohmann::json& j, const std::string& field) {
  check_object(j, field, keys_of([](auto f) { for_each_gearbox_field(f); }));
  GearboxRating g;
  for_each_gearbox_field(FieldReader<GearboxRating>{j, field, g});
  return g;
}

inline Drived drive(const nlohmann::json& j, const std::string& field) {
  check_object(j, field, keys_of([](auto f) { for_each_drive_field<double>(f); }, {"motor", "gearbox", "mount"}));
  Drived d;  // rotor 0, ratio 1, no friction, efficiency 1, no ratings
  for_each_drive_field<double>(FieldReader<Drived>{j, field, d});
  if (j.contains("motor")) d.motor = motor(j["motor"], field + ".motor");
  if (j.contains("gearbox")) d.gearbox = gearbox(j["gearbox"], field + ".gearbox");
  if (j.contains("mount")) {
    // {"link": 0-3, "position": [x, y, z]}: where the drive's mass rides.
    const nlohmann::json& m = j["mount"];
    const std::string f = field + ".mount";
    check_object(m, f, {"link", "position"});
    const nlohmann::json& link = required(m, f, "link");
    if (!link.is_number_integer() || link.get<long long>() < 0 || link.get<long long>() > 3)
      fail(f + ".link", "must be the integer 0 (the base), 1, 2 or 3 (got " + describe(link) + ")");
    d.mount = DriveMount::on_link(static_cast<int>(link.get<long long>()),
                                  m.contains("position") ? vector3(m["position"], f + ".position") : Vector3d::Zero());
  }
  return d;
}

/// A joint limit: {"position": [lower, upper], "velocity": v, "acceleration": a}, every key optional; a bound of the
/// position given as null is no bound on that side.
inline JointLimit limit(const nlohmann::json& j, const std::string& field) {
  std::vector<std::string> keys{"position"};
  for (const std::string& k : keys_of([](auto f) { for_each_limit_rate_field(f); })) keys.push_back(k);
  check_object(j, field, keys);
  JointLimit l;
  if (j.contains("position")) {
    const nlohmann::json& p = j["position"];
    const std::string f = field + ".position";
    if (!p.is_array() || p.size() != 2)
      fail(f, "must be an array of 2 numbers [lower, upper] (got " + describe(p) + ")");
    const double inf = std::numeric_limits<double>::infinity();
    l.lower = p[0].is_null() ? -inf : number(p[0], f + "[0]");
    l.upper = p[1].is_null() ? inf : number(p[1], f + "[1]");
  }
  for_each_limit_rate_field(FieldReader<JointLimit>{j, field, l});
  return l;
}

/// Where a strict parse is in the document, for the message about a repeated key.
struct ParseFrame {
  bool array = false;
  std::size_t index = 0;
  std::string key;
  std::vector<std::string> keys;
};

inline std::string parse_path(const std::vector<ParseFrame>& stack) {
  std::string out;
  for (const ParseFrame& f : stack) {
    if (f.array)
      out += "[" + std::to_string(f.index) + "]";
    else if (!f.key.empty())
      out += (out.empty() ? "" : ".") + f.key;
  }
  return out;
}

}  // namespace json
}  // namespace detail

inline ModelDescription model_from_json(const nlohmann::json& j) {
  using namespace detail::json;
  if (!j.is_object()) fail("", "the model must be a JSON object (got " + describe(j) + ")");
  check_object(j, "",
               {"scheme", "lengths", "gravity", "links", "payload", "drives", "limits", "friction_regularisation"});
  ModelDescription m;
  const nlohmann::json& scheme = required(j, "", "scheme");
  if (!scheme.is_number_integer() || scheme.get<long long>() < 1 || scheme.get<long long>() > kSchemeCount)
    fail("scheme", "must be " + scheme_numbers() + " (got " + describe(scheme) + ")");
  m.scheme = scheme.get<int>();
  Parametersd& p = m.parameters;
  p.lengths = numbers<3>(required(j, "", "lengths"), "lengths");
  if (j.contains("gravity")) p.gravity = vector3(j["gravity"], "gravity");
  const nlohmann::json& links = array3(required(j, "", "links"), "links", "link objects");
  for (std::size_t i = 0; i < 3; ++i) p.links[i] = body(links[i], "links[" + std::to_string(i) + "]", false);
  if (j.contains("payload")) p.payload = body(j["payload"], "payload", true);
  if (j.contains("drives")) {
    const nlohmann::json& drives = array3(j["drives"], "drives", "drive objects");
    for (std::size_t i = 0; i < 3; ++i) p.drives[i] = drive(drives[i], "drives[" + std::to_string(i) + "]");
  }
  if (j.contains("limits")) {
    const nlohmann::json& limits = array3(j["limits"], "limits", "limit objects");
    for (std::size_t i = 0; i < 3; ++i) p.limits[i] = limit(limits[i], "limits[" + std::to_string(i) + "]");
  }
  if (j.contains("friction_regularisation"))
    p.friction_regularisation = number(j["friction_regularisation"], "friction_regularisation");
  // The physics: validate() names the field; the Model constructor adds the check of a singular mass matrix.
  with_model(m.scheme, p, [](const auto&) { return 0; });
  return m;
}

inline nlohmann::json parse_json_strict(const std::string& text) {
  using nlohmann::json;
  using detail::json::ParseFrame;
  std::vector<ParseFrame> stack;
  auto finished_value = [&]() {
    if (!stack.empty() && stack.back().array) ++stack.back().index;
  };
  json::parser_callback_t cb = [&](int, json::parse_event_t event, json& parsed) {
    switch (event) {
      case json::parse_event_t::object_start:
        stack.push_back(ParseFrame{});
        break;
      case json::parse_event_t::array_start:
        stack.push_back(ParseFrame{true, 0, {}, {}});
        break;
      case json::parse_event_t::object_end:
      case json::parse_event_t::array_end:
        stack.pop_back();
        finished_value();
        break;
      case json::parse_event_t::key: {
        ParseFrame& f = stack.back();
        f.key = parsed.get<std::string>();
        for (const std::string& k : f.keys)
          if (k == f.key) detail::json::fail(detail::json::parse_path(stack), "duplicate key");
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
    detail::json::fail("", "invalid JSON: " + what);
  }
}

inline std::string located_message(const std::string& file, const ParameterError& e) {
  if (e.field().empty()) {
    const std::string what = e.what();
    return file + ": " + (what.rfind(": ", 0) == 0 ? what.substr(2) : what);
  }
  return file + ": " + e.what();
}

inline ModelDescription read_model_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FileError(path + ": cannot open: " + std::strerror(errno));
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw FileError(path + ": cannot read the model file");
  try {
    return model_from_json(parse_json_strict(text.str()));
  } catch (const ParameterError& e) {
    throw FileError(located_message(path, e));
  }
}

}  // namespace rpr
