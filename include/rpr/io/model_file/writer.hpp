/// \file writer.hpp
/// \brief Writing a model file (JSON): every key present with its value (defaults filled in) in the documented order,
/// so that reading it back gives the same model to the last bit; and the compact indented text `rpr check` prints.
#pragma once

#include <array>
#include <cmath>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "rpr/io/model_file/description.hpp"
#include "rpr/parameters/fields.hpp"

namespace rpr {

/// \brief The model as JSON, every optional key present with its value (defaults filled in), in the documented order:
/// model_from_json(model_to_json(m)) is \p m.
/// \param model the scheme and the parameters.
nlohmann::ordered_json model_to_json(const ModelDescription& model);

/// \brief JSON text, indented, short arrays and small objects on one line (what `rpr check` prints).
/// \param document a parsed or built JSON value (nlohmann::json or nlohmann::ordered_json).
template <typename J> std::string pretty_json(const J& document);

// ---- implementation ------------------------------------------------------------------------------------------------

namespace detail {
namespace json {

/// Writes the fields of a field list into \p o: a rating where it is given, a value always.
template <typename T> struct FieldWriter {
  nlohmann::ordered_json& o;
  const T& object;
  void operator()(const FieldInfo& info, std::optional<double> T::*member) const {
    if (object.*member) o[info.key] = *(object.*member);
  }
  template <typename V> void operator()(const FieldInfo& info, V T::*member) const { o[info.key] = object.*member; }
};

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
  const bool obj = j.is_object();
  if (is_flat(j)) {
    if (!j.is_array() && !obj) {
      os << j.dump();
      return;
    }
    os << (obj ? '{' : '[');
    bool first = true;
    for (auto it = j.begin(); it != j.end(); ++it) {
      os << (first ? "" : ", ");
      if (obj) os << J(it.key()).dump() << ": ";
      pretty(os, *it, indent);
      first = false;
    }
    os << (obj ? '}' : ']');
    return;
  }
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

inline nlohmann::ordered_json vector_json(const Vector3d& v) { return nlohmann::ordered_json::array({v(0), v(1), v(2)}); }

inline nlohmann::ordered_json body_json(const RigidBodyd& b) {
  nlohmann::ordered_json o;
  o["mass"] = b.mass;
  o["com"] = vector_json(b.com);
  const std::array<double, 6> e = b.inertia_entries();
  o["inertia"] = nlohmann::ordered_json(std::vector<double>(e.begin(), e.end()));
  return o;
}

inline nlohmann::ordered_json drive_json(const Drived& d) {
  using nlohmann::ordered_json;
  ordered_json o;
  for_each_drive_field<double>(FieldWriter<Drived>{o, d});
  // A motor without ratings is written only where its ambient temperature is not the default.
  if (d.motor.any() || d.motor.ambient_temperature != MotorRating().ambient_temperature || d.motor.mass != 0) {
    ordered_json r = ordered_json::object();
    for_each_motor_field(FieldWriter<MotorRating>{r, d.motor});
    o["motor"] = r;
  }
  if (d.gearbox.any() || d.gearbox.mass != 0) {
    ordered_json r = ordered_json::object();
    for_each_gearbox_field(FieldWriter<GearboxRating>{r, d.gearbox});
    o["gearbox"] = r;
  }
  if (d.mount) o["mount"] = ordered_json{{"link", d.mount->link}, {"position", vector_json(d.mount->position)}};
  return o;
}

inline nlohmann::ordered_json limit_json(const JointLimit& l) {
  using nlohmann::ordered_json;
  ordered_json o = ordered_json::object();
  auto bound = [](double x) { return std::isfinite(x) ? ordered_json(x) : ordered_json(nullptr); };
  if (std::isfinite(l.lower) || std::isfinite(l.upper))
    o["position"] = ordered_json::array({bound(l.lower), bound(l.upper)});
  // An infinite rate is no limit: the key is left out.
  for_each_limit_rate_field([&](const FieldInfo& info, double JointLimit::*member) {
    if (std::isfinite(l.*member)) o[info.key] = l.*member;
  });
  return o;
}

}  // namespace json
}  // namespace detail

inline nlohmann::ordered_json model_to_json(const ModelDescription& m) {
  using nlohmann::ordered_json;
  using namespace detail::json;
  const Parametersd& p = m.parameters;
  ordered_json j;
  j["scheme"] = m.scheme;
  j["lengths"] = ordered_json::array({p.lengths[0], p.lengths[1], p.lengths[2]});
  j["gravity"] = vector_json(p.gravity);
  j["links"] = ordered_json::array({body_json(p.links[0]), body_json(p.links[1]), body_json(p.links[2])});
  j["payload"] = body_json(p.payload);
  j["drives"] = ordered_json::array({drive_json(p.drives[0]), drive_json(p.drives[1]), drive_json(p.drives[2])});
  j["limits"] = ordered_json::array({limit_json(p.limits[0]), limit_json(p.limits[1]), limit_json(p.limits[2])});
  j["friction_regularisation"] = p.friction_regularisation;
  return j;
}

template <typename J> std::string pretty_json(const J& j) {
  std::ostringstream os;
  detail::json::pretty(os, j, 0);
  os << '\n';
  return os.str();
}

}  // namespace rpr
