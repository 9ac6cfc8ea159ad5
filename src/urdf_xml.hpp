/// \file urdf_xml.hpp
/// \brief Reading a URDF file into rpr::UrdfRobot, on tinyxml2: the elements the import uses (links with their
/// inertials, joints, transmissions, <rpr:model>), strictly; visuals, collisions, materials and simulator extensions
/// are skipped.
///
/// Errors: InputError "file:line: element: reason", e.g. "arm.urdf:14: joint 'elbow' <origin xyz>: expected 3
/// numbers (got "0 0")". A xacro file (elements xacro:...) is refused: expand it first.
#pragma once

#include <tinyxml2.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "errors.hpp"
#include "rpr/io/urdf.hpp"
#include "rpr/parameters/fields.hpp"

namespace rpr_tool {

/// \brief The robot of URDF text \p text; \p file names it in messages.
/// \throws InputError "file:line: element: reason".
rpr::UrdfRobot parse_urdf(const std::string& text, const std::string& file);

/// \brief Reads and parses the URDF file \p path.
/// \throws InputError naming the file (and the line).
rpr::UrdfRobot read_urdf_file(const std::string& path);

// ---- implementation ------------------------------------------------------------------------------------------------

namespace urdf_detail {

using tinyxml2::XMLElement;

/// Where an element is, for messages: "file:line: what"; and the prefixes the file binds to the namespaces of
/// <rpr:model> and Drake's elements (another writer may bind other prefixes to them, e.g. ns0:).
struct Place {
  const std::string& file;
  std::string rpr = "rpr:";
  std::string drake = "drake:";
  [[noreturn]] void fail(const XMLElement* e, const std::string& what, const std::string& reason) const {
    throw InputError(file + ":" + std::to_string(e ? e->GetLineNum() : 0) + ": " + what + ": " + reason);
  }
};

inline bool parse_numbers(const char* text, std::vector<double>& out) {
  out.clear();
  const char* s = text;
  while (true) {
    while (*s == ' ' || *s == '\t' || *s == '\n' || *s == '\r') ++s;
    if (*s == '\0') return true;
    char* end = nullptr;
    errno = 0;
    const double x = std::strtod(s, &end);
    if (end == s || errno == ERANGE || !std::isfinite(x)) return false;
    if (*end != '\0' && *end != ' ' && *end != '\t' && *end != '\n' && *end != '\r') return false;
    out.push_back(x);
    s = end;
  }
}

/// The numbers of attribute \p name of \p e: exactly \p count of them; empty if the attribute is absent.
inline std::optional<std::vector<double>> numbers(const Place& at, const XMLElement* e, const char* name,
                                                  std::size_t count, const std::string& what) {
  const char* text = e->Attribute(name);
  if (!text) return std::nullopt;
  std::vector<double> v;
  if (!parse_numbers(text, v) || v.size() != count)
    at.fail(e, what + " <" + e->Name() + " " + name + ">",
            "expected " + (count == 1 ? std::string("a number") : std::to_string(count) + " numbers") + " (got \"" +
                text + "\")");
  return v;
}

inline std::optional<double> number(const Place& at, const XMLElement* e, const char* name, const std::string& what) {
  const auto v = numbers(at, e, name, 1, what);
  return v ? std::optional<double>((*v)[0]) : std::nullopt;
}

inline double required_number(const Place& at, const XMLElement* e, const char* name, const std::string& what) {
  const auto v = number(at, e, name, what);
  if (!v) at.fail(e, what + " <" + e->Name() + ">", std::string("no attribute ") + name + " (required)");
  return *v;
}

inline rpr::Vector3d vector3(const Place& at, const XMLElement* e, const char* name, const rpr::Vector3d& absent,
                             const std::string& what) {
  const auto v = numbers(at, e, name, 3, what);
  return v ? rpr::Vector3d((*v)[0], (*v)[1], (*v)[2]) : absent;
}

inline std::string required_text(const Place& at, const XMLElement* e, const char* name, const std::string& what) {
  const char* text = e->Attribute(name);
  if (!text || !*text)
    at.fail(e, what.empty() ? std::string("<") + e->Name() + ">" : what,
            std::string("no attribute ") + name + " (required)");
  return text;
}

/// The one child element \p name of \p e, or null; two of them is an error.
inline const XMLElement* single(const Place& at, const XMLElement* e, const char* name, const std::string& what) {
  const XMLElement* c = e->FirstChildElement(name);
  if (c && c->NextSiblingElement(name))
    at.fail(c->NextSiblingElement(name), what, std::string("a second <") + name + ">");
  return c;
}

inline rpr::UrdfPose pose(const Place& at, const XMLElement* parent, const std::string& what) {
  rpr::UrdfPose p;
  if (const XMLElement* o = single(at, parent, "origin", what)) {
    p.xyz = vector3(at, o, "xyz", rpr::Vector3d::Zero(), what);
    p.rpy = vector3(at, o, "rpy", rpr::Vector3d::Zero(), what);
  }
  return p;
}

inline rpr::UrdfLink link(const Place& at, const XMLElement* e) {
  rpr::UrdfLink l;
  l.name = required_text(at, e, "name", "<link>");
  const std::string what = "link '" + l.name + "'";
  if (const XMLElement* in = single(at, e, "inertial", what)) {
    rpr::UrdfInertial inertial;
    inertial.origin = pose(at, in, what + " <inertial>");
    const XMLElement* mass = single(at, in, "mass", what);
    if (!mass) at.fail(in, what + " <inertial>", "no <mass> (required)");
    inertial.mass = required_number(at, mass, "value", what);
    const XMLElement* tensor = single(at, in, "inertia", what);
    if (!tensor) at.fail(in, what + " <inertial>", "no <inertia> (required)");
    static const char* const kNames[6] = {"ixx", "iyy", "izz", "ixy", "ixz", "iyz"};
    for (int k = 0; k < 6; ++k) inertial.inertia[k] = required_number(at, tensor, kNames[k], what);
    l.inertial = inertial;
  }
  return l;
}

inline rpr::UrdfJoint joint(const Place& at, const XMLElement* e) {
  rpr::UrdfJoint j;
  j.name = required_text(at, e, "name", "<joint>");
  const std::string what = "joint '" + j.name + "'";
  j.type = required_text(at, e, "type", what);
  for (const char* side : {"parent", "child"}) {
    const XMLElement* c = single(at, e, side, what);
    if (!c) at.fail(e, what, std::string("no <") + side + "> (required)");
    (std::strcmp(side, "parent") == 0 ? j.parent : j.child) = required_text(at, c, "link", what + " <" + side + ">");
  }
  j.origin = pose(at, e, what);
  if (const XMLElement* a = single(at, e, "axis", what)) j.axis = vector3(at, a, "xyz", j.axis, what);
  if (const XMLElement* lim = single(at, e, "limit", what)) {
    rpr::UrdfLimit l;
    l.lower = number(at, lim, "lower", what);
    l.upper = number(at, lim, "upper", what);
    l.effort = number(at, lim, "effort", what);
    l.velocity = number(at, lim, "velocity", what);
    j.limit = l;
  }
  if (const XMLElement* d = single(at, e, "dynamics", what)) {
    j.damping = number(at, d, "damping", what).value_or(0.0);
    j.friction = number(at, d, "friction", what).value_or(0.0);
  }
  return j;
}

inline std::optional<double> element_number(const Place& at, const XMLElement* e, const std::string& what) {
  if (!e) return std::nullopt;
  std::vector<double> v;
  const char* text = e->GetText();
  if (!text || !parse_numbers(text, v) || v.size() != 1)
    at.fail(e, what + " <" + e->Name() + ">", std::string("expected a number (got \"") + (text ? text : "") + "\")");
  return v[0];
}

inline rpr::UrdfTransmission transmission(const Place& at, const XMLElement* e) {
  rpr::UrdfTransmission t;
  t.name = required_text(at, e, "name", "<transmission>");
  const std::string what = "transmission '" + t.name + "'";
  const XMLElement* j = e->FirstChildElement("joint");
  if (!j) at.fail(e, what, "no <joint> (required)");
  if (j->NextSiblingElement("joint"))
    at.fail(j->NextSiblingElement("joint"), what, "drives a second joint: rpr reads transmissions of one joint");
  t.joint = required_text(at, j, "name", what + " <joint>");
  // ROS: <mechanicalReduction> in the actuator (or, in the old layout, in the transmission itself).
  t.mechanical_reduction = element_number(at, single(at, e, "mechanicalReduction", what), what);
  if (const XMLElement* a = single(at, e, "actuator", what)) {
    if (const char* name = a->Attribute("name")) t.actuator = name;
    if (const auto r = element_number(at, single(at, a, "mechanicalReduction", what), what)) t.mechanical_reduction = r;
    if (const XMLElement* g = single(at, a, (at.drake + "gear_ratio").c_str(), what))
      t.gear_ratio = required_number(at, g, "value", what);
    if (const XMLElement* r = single(at, a, (at.drake + "rotor_inertia").c_str(), what))
      t.rotor_inertia = required_number(at, r, "value", what);
  }
  return t;
}

/// Reads the attributes of a field list (rpr/parameters/fields.hpp) into \p object; any other attribute but those in
/// \p also is an error, as an unknown key of the model file is.
template <typename T> struct XmlFieldReader {
  const Place& at;
  const XMLElement* e;
  const std::string& what;
  T& object;
  template <typename V> void operator()(const rpr::FieldInfo& info, V T::*member) const {
    if (const auto x = number(at, e, info.key, what)) object.*member = *x;
  }
};

template <typename ForEach>
void check_attributes(const Place& at, const XMLElement* e, const std::string& what, ForEach for_each,
                      std::vector<std::string> also) {
  for_each([&](const rpr::FieldInfo& info, auto) { also.push_back(info.key); });
  for (const tinyxml2::XMLAttribute* a = e->FirstAttribute(); a; a = a->Next()) {
    bool known = false;
    for (const std::string& k : also) known = known || k == a->Name();
    if (!known) {
      std::string list;
      for (const std::string& k : also) list += (list.empty() ? "" : ", ") + k;
      at.fail(e, what, std::string("unknown attribute ") + a->Name() + " (<" + e->Name() + "> has " + list + ")");
    }
  }
}

inline rpr::UrdfRprDrive rpr_drive(const Place& at, const XMLElement* e) {
  rpr::UrdfRprDrive d;
  d.joint = required_text(at, e, "joint", "<rpr:drive>");
  const std::string what = "<rpr:drive joint='" + d.joint + "'>";
  check_attributes(at, e, what, [](auto f) { rpr::for_each_drive_field<double>(f); },
                   {"joint", "mount_link", "mount_xyz"});
  rpr::for_each_drive_field<double>(XmlFieldReader<rpr::Drived>{at, e, what, d.drive});
  // Where the drive's mass rides: both attributes or neither (the default mount).
  const auto link = number(at, e, "mount_link", what);
  const auto xyz = numbers(at, e, "mount_xyz", 3, what);
  if (link.has_value() != xyz.has_value())
    at.fail(e, what, "mount_link and mount_xyz come together (one of them is missing)");
  if (link) {
    if (*link != 0 && *link != 1 && *link != 2 && *link != 3)
      at.fail(e, what + " <" + e->Name() + " mount_link>", "must be 0 (the base), 1, 2 or 3");
    d.drive.mount = rpr::DriveMount::on_link(static_cast<int>(*link), rpr::Vector3d((*xyz)[0], (*xyz)[1], (*xyz)[2]));
  }
  for (const XMLElement* c = e->FirstChildElement(); c; c = c->NextSiblingElement()) {
    const std::string name = c->Name();
    if (name != at.rpr + "motor" && name != at.rpr + "gearbox")
      at.fail(c, what, "unknown element <" + name + "> (it holds <rpr:motor> and <rpr:gearbox>)");
  }
  if (const XMLElement* m = single(at, e, (at.rpr + "motor").c_str(), what)) {
    check_attributes(at, m, what + " <rpr:motor>", [](auto f) { rpr::for_each_motor_field(f); }, {});
    rpr::for_each_motor_field(XmlFieldReader<rpr::MotorRating>{at, m, what, d.drive.motor});
  }
  if (const XMLElement* g = single(at, e, (at.rpr + "gearbox").c_str(), what)) {
    check_attributes(at, g, what + " <rpr:gearbox>", [](auto f) { rpr::for_each_gearbox_field(f); }, {});
    rpr::for_each_gearbox_field(XmlFieldReader<rpr::GearboxRating>{at, g, what, d.drive.gearbox});
  }
  return d;
}

inline rpr::UrdfRprLimit rpr_limit(const Place& at, const XMLElement* e) {
  rpr::UrdfRprLimit l;
  l.joint = required_text(at, e, "joint", "<rpr:limit>");
  const std::string what = "<rpr:limit joint='" + l.joint + "'>";
  check_attributes(at, e, what, [](auto f) { rpr::for_each_limit_rate_field(f); }, {"joint", "lower", "upper"});
  if (const auto x = number(at, e, "lower", what)) l.limit.lower = *x;
  if (const auto x = number(at, e, "upper", what)) l.limit.upper = *x;
  rpr::for_each_limit_rate_field(XmlFieldReader<rpr::JointLimit>{at, e, what, l.limit});
  return l;
}

inline rpr::UrdfRprModel rpr_model(const Place& at, const XMLElement* e) {
  const std::string what = "<rpr:model>";
  rpr::UrdfRprModel m;
  if (const auto s = number(at, e, "scheme", what)) {
    if (*s != std::floor(*s)) at.fail(e, what, "scheme must be a whole number");
    m.scheme = static_cast<int>(*s);
  }
  const auto lengths = numbers(at, e, "lengths", 3, what);
  if (!lengths) at.fail(e, what, "no attribute lengths (required)");
  m.lengths = {(*lengths)[0], (*lengths)[1], (*lengths)[2]};
  m.gravity = vector3(at, e, "gravity", m.gravity, what);
  m.friction_regularisation = number(at, e, "friction_regularisation", what).value_or(m.friction_regularisation);
  for (const XMLElement* c = e->FirstChildElement(); c; c = c->NextSiblingElement()) {
    const std::string name = c->Name();
    if (name == at.rpr + "drive")
      m.drives.push_back(rpr_drive(at, c));
    else if (name == at.rpr + "limit")
      m.limits.push_back(rpr_limit(at, c));
    else
      at.fail(c, what, "unknown element <" + name + "> (it holds <rpr:drive> and <rpr:limit>)");
  }
  return m;
}

}  // namespace urdf_detail

inline rpr::UrdfRobot parse_urdf(const std::string& text, const std::string& file) {
  using namespace urdf_detail;
  tinyxml2::XMLDocument doc;
  if (doc.Parse(text.c_str(), text.size()) != tinyxml2::XML_SUCCESS)
    throw InputError(file + ":" + std::to_string(doc.ErrorLineNum()) + ": not XML: " + doc.ErrorStr());
  Place at{file};
  const XMLElement* root = doc.RootElement();
  if (!root || std::strcmp(root->Name(), "robot") != 0)
    at.fail(root, "the document",
            std::string("the root element is <") + (root ? root->Name() : "") + ">, not <robot>: not a URDF file");
  for (const tinyxml2::XMLAttribute* a = root->FirstAttribute(); a; a = a->Next()) {
    const std::string name = a->Name();
    if (name.rfind("xmlns:", 0) != 0) continue;
    if (std::strcmp(a->Value(), rpr::kUrdfRprNamespace) == 0) at.rpr = name.substr(6) + ":";
    if (std::strcmp(a->Value(), rpr::kUrdfDrakeNamespace) == 0) at.drake = name.substr(6) + ":";
  }
  rpr::UrdfRobot robot;
  if (const char* name = root->Attribute("name")) robot.name = name;
  for (const XMLElement* e = root->FirstChildElement(); e; e = e->NextSiblingElement()) {
    const std::string name = e->Name();
    if (name.rfind("xacro:", 0) == 0)
      at.fail(e, "<" + name + ">", "a xacro file: expand it first (xacro FILE > FILE.urdf)");
    if (name == "link") robot.links.push_back(link(at, e));
    if (name == "joint") robot.joints.push_back(joint(at, e));
    if (name == "transmission") robot.transmissions.push_back(transmission(at, e));
    if (name == at.rpr + "model") {
      if (robot.rpr) at.fail(e, "<rpr:model>", "a second <rpr:model>");
      robot.rpr = rpr_model(at, e);
    }
  }
  return robot;
}

inline rpr::UrdfRobot read_urdf_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open: " + std::strerror(errno));
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw InputError(path + ": cannot read the file");
  return parse_urdf(text.str(), path);
}

}  // namespace rpr_tool
