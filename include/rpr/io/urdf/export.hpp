/// \file export.hpp
/// \brief A model as a URDF robot (urdf_robot()) and its XML text (urdf_text(), to_urdf()): links in the joints'
/// frames, joints with their limits and dynamics, transmissions with the drives, and what URDF cannot say in
/// \<rpr:model\> (docs/interop.md).
#pragma once

#include <Eigen/QR>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "rpr/core/errors.hpp"
#include "rpr/core/version.hpp"
#include "rpr/io/chain.hpp"
#include "rpr/io/xml.hpp"
#include "rpr/io/urdf/types.hpp"
#include "rpr/parameters/fields.hpp"

namespace rpr {

/// \brief The URDF robot of model \p parameters of scheme \p scheme.
///
/// The links are base (rpr's base frame), link1, link2, link3 (each in its joint's frame J_i of rpr/io/chain.hpp,
/// which is where URDF puts a joint), and the massless frames frame1, frame2 and gripper (rpr's frames 1, 2 and 3,
/// fixed at C_i); the payload, when it has mass, is the link payload fixed to gripper. Joints 1 and 3 are continuous
/// (revolute where a position range is given), joint 2 prismatic, each along z; \<dynamics damping\> is
/// \f$n^2 b\f$ and friction \f$|n| \tau_c\f$, the joint-side friction of docs/model.md; each joint's \<transmission\>
/// carries n and the rotor inertia (URDF's joints have no armature: its reflected inertia is \f$I_\rho n^2\f$).
/// URDF has no gravity: the model's is in \<rpr:model\>, with the lengths and the friction regularisation.
/// \param scheme 1 .. kSchemeCount.
/// \param parameters the model (validated: ParameterError names the field).
/// \param options name, joint bounds, visuals.
UrdfRobot urdf_robot(int scheme, const Parametersd& parameters, const UrdfExportOptions& options = {});

/// \brief The XML text of \p robot: links and joints in the order of the chain, numbers that read back exactly.
/// \param robot the robot.
std::string urdf_text(const UrdfRobot& robot);

/// \brief The URDF text of a model: urdf_text(urdf_robot(scheme, parameters, options)).
/// \param scheme 1 .. kSchemeCount.
/// \param parameters the model.
/// \param options name, joint bounds, visuals.
std::string to_urdf(int scheme, const Parametersd& parameters, const UrdfExportOptions& options = {});

// ---- implementation ------------------------------------------------------------------------------------------------

namespace detail {

/// The visual of a link shape: a cylinder or box along its z from one end to the other, a sphere at its centre.
inline UrdfVisual urdf_visual(const LinkShape& s, const std::string& material) {
  UrdfVisual v;
  v.kind = s.kind;
  v.material = material;
  const Vector3d d = s.to - s.from;
  const double length = d.norm();
  Matrix3d R = Matrix3d::Identity();
  if (length > 0) {
    const Vector3d z = d / length;
    const Vector3d helper = std::abs(z.x()) < 0.9 ? Vector3d::UnitX() : Vector3d::UnitY();
    const Vector3d y = z.cross(helper).normalized();
    R.col(0) = y.cross(z);
    R.col(1) = y;
    R.col(2) = z;
  }
  v.origin = UrdfPose::of(Placementd{R, 0.5 * (s.from + s.to)});
  switch (s.kind) {
    case LinkShape::Kind::cylinder:
      v.size = Vector3d(s.radius, length, 0);
      break;
    case LinkShape::Kind::box:
      v.size = Vector3d(2 * s.radius, 2 * s.radius, length);
      break;
    case LinkShape::Kind::sphere:
      v.size = Vector3d(s.radius, 0, 0);
      break;
  }
  return v;
}

inline UrdfInertial urdf_inertial(const RigidBodyd& b) {
  UrdfInertial in;
  in.origin.xyz = b.com;
  in.mass = b.mass;
  in.inertia = b.inertia_entries();
  return in;
}

}  // namespace detail

inline UrdfRobot urdf_robot(int scheme, const Parametersd& p, const UrdfExportOptions& options) {
  const JointBounds& bounds = options.bounds;
  const detail::DescriptionGeometry geometry = detail::description_geometry(scheme, p, bounds);
  const std::array<Placementd, 3>& C = geometry.C;
  const std::array<std::vector<LinkShape>, 3>& shapes = geometry.shapes;
  static const char* const kMaterials[3] = {"rpr_column", "rpr_arm", "rpr_end_link"};

  UrdfRobot r;
  r.name = options.name.empty() ? "rpr_scheme" + std::to_string(scheme) : options.name;
  r.rpr = UrdfRprModel{scheme, p.lengths, p.gravity, p.friction_regularisation, {}, {}};
  for (int i = 0; i < 3; ++i) {
    r.rpr->drives.push_back({"joint" + std::to_string(i + 1), p.drives[i]});
    r.rpr->limits.push_back({"joint" + std::to_string(i + 1), p.limits[i]});
  }
  if (options.visuals)
    for (int i = 0; i < 3; ++i) r.materials.push_back({kMaterials[i], geometry.colours[i]});
  r.links.push_back(UrdfLink{"base", {}, {}});
  const std::array<RigidBodyd, 3> carried = links_with_drives(p);  // the inertials: the links with their drives
  for (int i = 0; i < 3; ++i) {
    const std::string n = std::to_string(i + 1);
    const Drived& d = p.drives[i];
    UrdfJoint j;
    j.name = "joint" + n;
    j.parent = i == 0 ? "base" : "link" + std::to_string(i);
    j.child = "link" + n;
    if (i > 0) j.origin = UrdfPose::of(C[i - 1]);
    j.axis = Vector3d::UnitZ();
    const bool ranged = std::isfinite(bounds.position.lower(i)) || std::isfinite(bounds.position.upper(i));
    const bool prismatic = kJointTypes[i] == JointType::prismatic;
    j.type = prismatic ? "prismatic" : (ranged ? "revolute" : "continuous");
    // A revolute or prismatic joint must have a <limit> with all four numbers; a continuous one needs effort and
    // velocity once it has a <limit> at all.
    if (prismatic || ranged || std::isfinite(bounds.velocity(i)) || std::isfinite(bounds.effort(i))) {
      UrdfLimit lim;
      if (j.type != "continuous") {
        lim.lower = detail::written_bound(bounds.position.lower(i));
        lim.upper = detail::written_bound(bounds.position.upper(i));
      }
      lim.effort = detail::written_bound(bounds.effort(i));
      lim.velocity = detail::written_bound(bounds.velocity(i));
      j.limit = lim;
    }
    j.damping = d.gear_ratio * d.gear_ratio * d.viscous;
    j.friction = std::abs(d.gear_ratio) * d.coulomb;
    r.joints.push_back(j);

    UrdfLink link{"link" + n, detail::urdf_inertial(transform_body(C[i], carried[i])), {}};
    if (options.visuals)
      for (const LinkShape& s : shapes[i]) link.visuals.push_back(detail::urdf_visual(s, kMaterials[i]));
    r.links.push_back(link);
    UrdfJoint fixed;
    fixed.name = std::string(geometry.frame_names[i]) + "_joint";
    fixed.type = "fixed";
    fixed.parent = link.name;
    fixed.child = geometry.frame_names[i];
    fixed.origin = UrdfPose::of(C[i]);
    r.joints.push_back(fixed);
    r.links.push_back(UrdfLink{geometry.frame_names[i], {}, {}});

    UrdfTransmission t;
    t.name = "joint" + n + "_transmission";
    t.joint = j.name;
    t.actuator = "motor" + n;
    t.mechanical_reduction = d.gear_ratio;
    t.gear_ratio = d.gear_ratio;
    t.rotor_inertia = d.rotor_inertia;
    r.transmissions.push_back(t);
  }
  if (p.payload.mass > 0) {
    UrdfJoint fixed;
    fixed.name = "payload_joint";
    fixed.type = "fixed";
    fixed.parent = "gripper";
    fixed.child = "payload";
    r.joints.push_back(fixed);
    r.links.push_back(UrdfLink{"payload", detail::urdf_inertial(p.payload), {}});
  }
  return r;
}

namespace detail {

inline std::string urdf_pose_element(const UrdfPose& pose, const std::string& indent) {
  return indent + "<origin" + xml_attribute("xyz", xml_vector(pose.xyz)) + xml_attribute("rpy", xml_vector(pose.rpy)) +
         "/>\n";
}

inline std::string urdf_link_element(const UrdfLink& link) {
  if (!link.inertial && link.visuals.empty()) return "  <link" + xml_attribute("name", link.name) + "/>\n";
  std::string s = "  <link" + xml_attribute("name", link.name) + ">\n";
  if (link.inertial) {
    const UrdfInertial& in = *link.inertial;
    static const char* const kNames[6] = {"ixx", "iyy", "izz", "ixy", "ixz", "iyz"};
    s += "    <inertial>\n" + urdf_pose_element(in.origin, "      ");
    s += "      <mass" + xml_attribute("value", xml_number(in.mass)) + "/>\n      <inertia";
    for (int k = 0; k < 6; ++k) s += xml_attribute(kNames[k], xml_number(in.inertia[k]));
    s += "/>\n    </inertial>\n";
  }
  for (const UrdfVisual& v : link.visuals) {
    s += "    <visual>\n" + urdf_pose_element(v.origin, "      ") + "      <geometry>";
    switch (v.kind) {
      case LinkShape::Kind::cylinder:
        s += "<cylinder" + xml_attribute("radius", xml_number(v.size.x())) +
             xml_attribute("length", xml_number(v.size.y())) + "/>";
        break;
      case LinkShape::Kind::box:
        s += "<box" + xml_attribute("size", xml_vector(v.size)) + "/>";
        break;
      case LinkShape::Kind::sphere:
        s += "<sphere" + xml_attribute("radius", xml_number(v.size.x())) + "/>";
        break;
    }
    s += "</geometry>\n";
    if (!v.material.empty()) s += "      <material" + xml_attribute("name", v.material) + "/>\n";
    s += "    </visual>\n";
  }
  return s + "  </link>\n";
}

inline std::string urdf_joint_element(const UrdfJoint& j) {
  std::string s = "  <joint" + xml_attribute("name", j.name) + xml_attribute("type", j.type) + ">\n";
  s += "    <parent" + xml_attribute("link", j.parent) + "/>\n    <child" + xml_attribute("link", j.child) + "/>\n";
  s += urdf_pose_element(j.origin, "    ");
  if (j.type == "fixed") return s + "  </joint>\n";
  s += "    <axis" + xml_attribute("xyz", xml_vector(j.axis)) + "/>\n";
  if (j.limit) {
    s += "    <limit";
    if (j.limit->lower) s += xml_attribute("lower", xml_number(*j.limit->lower));
    if (j.limit->upper) s += xml_attribute("upper", xml_number(*j.limit->upper));
    if (j.limit->effort) s += xml_attribute("effort", xml_number(*j.limit->effort));
    if (j.limit->velocity) s += xml_attribute("velocity", xml_number(*j.limit->velocity));
    s += "/>\n";
  }
  s += "    <dynamics" + xml_attribute("damping", xml_number(j.damping)) +
       xml_attribute("friction", xml_number(j.friction)) + "/>\n";
  return s + "  </joint>\n";
}

/// The attributes of a field list (rpr/parameters/fields.hpp): a rating where it is given, a value always, a bound
/// where it is finite.
template <typename T> struct XmlFieldAttributes {
  const T& object;
  std::string& out;
  void operator()(const FieldInfo& info, std::optional<double> T::*member) const {
    if (object.*member) out += xml_attribute(info.key, xml_number(*(object.*member)));
  }
  void operator()(const FieldInfo& info, double T::*member) const {
    if (std::isfinite(object.*member)) out += xml_attribute(info.key, xml_number(object.*member));
  }
};

inline std::string rpr_drive_element(const UrdfRprDrive& d) {
  std::string s = "    <rpr:drive" + xml_attribute("joint", d.joint);
  for_each_drive_field<double>(XmlFieldAttributes<Drived>{d.drive, s});
  if (d.drive.mount)
    s += xml_attribute("mount_link", std::to_string(d.drive.mount->link)) +
         xml_attribute("mount_xyz", xml_vector(d.drive.mount->position));
  std::string motor, gearbox;
  for_each_motor_field(XmlFieldAttributes<MotorRating>{d.drive.motor, motor});
  for_each_gearbox_field(XmlFieldAttributes<GearboxRating>{d.drive.gearbox, gearbox});
  s += ">\n      <rpr:motor" + motor + "/>\n";
  if (!gearbox.empty()) s += "      <rpr:gearbox" + gearbox + "/>\n";
  return s + "    </rpr:drive>\n";
}

inline std::string rpr_limit_element(const UrdfRprLimit& l) {
  std::string s = "    <rpr:limit" + xml_attribute("joint", l.joint);
  if (std::isfinite(l.limit.lower)) s += xml_attribute("lower", xml_number(l.limit.lower));
  if (std::isfinite(l.limit.upper)) s += xml_attribute("upper", xml_number(l.limit.upper));
  for_each_limit_rate_field(XmlFieldAttributes<JointLimit>{l.limit, s});
  return s + "/>\n";
}

inline std::string urdf_transmission_element(const UrdfTransmission& t) {
  std::string s = "  <transmission" + xml_attribute("name", t.name) + ">\n";
  s += "    <type>transmission_interface/SimpleTransmission</type>\n";
  s += "    <joint" + xml_attribute("name", t.joint) +
       "><hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface></joint>\n";
  s += "    <actuator" + xml_attribute("name", t.actuator) + ">\n";
  if (t.mechanical_reduction)
    s += "      <mechanicalReduction>" + xml_number(*t.mechanical_reduction) + "</mechanicalReduction>\n";
  if (t.gear_ratio) s += "      <drake:gear_ratio" + xml_attribute("value", xml_number(*t.gear_ratio)) + "/>\n";
  if (t.rotor_inertia)
    s += "      <drake:rotor_inertia" + xml_attribute("value", xml_number(*t.rotor_inertia)) + "/>\n";
  return s + "    </actuator>\n  </transmission>\n";
}

}  // namespace detail

inline std::string urdf_text(const UrdfRobot& robot) {
  std::string s = "<?xml version=\"1.0\"?>\n";
  s += "<!-- Written by rpr " RPR_VERSION_STRING
       ". Frames as in rpr's docs/model.md: link<i> is in joint i's frame, frame1, frame2 and gripper are rpr's frames "
       "1, 2, 3. <dynamics>: joint-side viscous n^2 b and Coulomb |n| tau_c; the transmissions hold the gear ratio n "
       "and the motor's rotor inertia I_rho (reflected at the joint: I_rho n^2, which URDF's joints cannot hold). URDF "
       "has no gravity: the model's is in <rpr:model>. 1e16 stands for no bound. -->\n";
  s += "<robot" + detail::xml_attribute("name", robot.name) + detail::xml_attribute("xmlns:rpr", kUrdfRprNamespace) +
       detail::xml_attribute("xmlns:drake", kUrdfDrakeNamespace) + ">\n";
  if (robot.rpr) {
    const UrdfRprModel& m = *robot.rpr;
    s += "  <rpr:model";
    if (m.scheme > 0) s += detail::xml_attribute("scheme", std::to_string(m.scheme));
    s += detail::xml_attribute("lengths", detail::xml_vector(Vector3d(m.lengths[0], m.lengths[1], m.lengths[2]))) +
         detail::xml_attribute("gravity", detail::xml_vector(m.gravity)) +
         detail::xml_attribute("friction_regularisation", detail::xml_number(m.friction_regularisation));
    if (m.drives.empty() && m.limits.empty()) {
      s += "/>\n";
    } else {
      s += ">\n";
      for (const UrdfRprDrive& d : m.drives) s += detail::rpr_drive_element(d);
      for (const UrdfRprLimit& l : m.limits) s += detail::rpr_limit_element(l);
      s += "  </rpr:model>\n";
    }
  }
  for (const UrdfMaterial& m : robot.materials) {
    const Vector3d rgb(m.rgba[0], m.rgba[1], m.rgba[2]);
    s += "  <material" + detail::xml_attribute("name", m.name) + "><color" +
         detail::xml_attribute("rgba", detail::xml_vector(rgb) + " " + detail::xml_number(m.rgba[3])) +
         "/></material>\n";
  }
  // Depth first from the links that are nobody's child: each joint just before its child link.
  std::vector<bool> written(robot.links.size(), false);
  std::function<void(const std::string&)> write_below = [&](const std::string& parent) {
    for (const UrdfJoint& j : robot.joints) {
      if (j.parent != parent) continue;
      s += detail::urdf_joint_element(j);
      for (std::size_t k = 0; k < robot.links.size(); ++k)
        if (!written[k] && robot.links[k].name == j.child) {
          written[k] = true;
          s += detail::urdf_link_element(robot.links[k]);
          write_below(j.child);
        }
    }
  };
  for (std::size_t k = 0; k < robot.links.size(); ++k) {
    bool is_child = false;
    for (const UrdfJoint& j : robot.joints) is_child = is_child || j.child == robot.links[k].name;
    if (is_child || written[k]) continue;
    written[k] = true;
    s += detail::urdf_link_element(robot.links[k]);
    write_below(robot.links[k].name);
  }
  for (std::size_t k = 0; k < robot.links.size(); ++k)
    if (!written[k]) s += detail::urdf_link_element(robot.links[k]);
  for (const UrdfTransmission& t : robot.transmissions) s += detail::urdf_transmission_element(t);
  return s + "</robot>\n";
}

inline std::string to_urdf(int scheme, const Parametersd& parameters, const UrdfExportOptions& options) {
  return urdf_text(urdf_robot(scheme, parameters, options));
}

}  // namespace rpr
