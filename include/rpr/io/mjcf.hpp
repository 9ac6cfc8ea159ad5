/// \file mjcf.hpp
/// \brief MJCF: a model as a MuJoCo model file.
///
/// The bodies are those of rpr/io/chain.hpp: link i is a body in joint i's frame J_i, placed at C_{i-1} in its parent;
/// its joint turns about or slides along the body's z axis. docs/interop.md describes the file.
#pragma once

#include <array>
#include <cmath>
#include <string>

#include "rpr/core/version.hpp"
#include "rpr/io/chain.hpp"
#include "rpr/io/xml.hpp"

namespace rpr {

/// \brief How to_mjcf() writes a model.
struct MjcfExportOptions {
  std::string name;            ///< the model's name; empty: "rpr_schemeN"
  JointBounds bounds{};        ///< joint ranges and efforts to write (MJCF has no velocity bound); infinite: none
  bool visuals = true;         ///< simple shapes sized from the lengths (link_shapes()); they neither collide nor weigh
  bool merge_payload = false;  ///< link 3 and the payload as one body (else the payload is its own body, welded)
  bool actuators = true;       ///< a motor on each joint with gear n: its control is the motor torque M_D
  bool friction = true;        ///< the drives' damping n^2 b and frictionloss |n| tau_c (false: neither)
  bool constraints = true;     ///< false: MuJoCo's constraint solver off (no friction loss, no ranges, no contacts)
  double timestep = 0.002;     ///< [s]
  std::string integrator = "implicitfast";  ///< Euler, RK4, implicit or implicitfast
};

/// \brief The MJCF text of model \p parameters of scheme \p scheme.
///
/// Bodies link1, link2, link3 with hinge, slide, hinge joints along z, \c armature = \f$I_\rho n^2\f$, \c damping =
/// \f$n^2 b\f$, \c frictionloss = \f$|n| \tau_c\f$ (joint side, docs/model.md), each body's mass, centre of mass and
/// full tensor; the payload as a body welded at frame 3 (or merged into link 3); sites frame1, frame2 and gripper at
/// rpr's frames 1, 2, 3; the model's gravity.
/// \param scheme 1 .. kSchemeCount.
/// \param parameters the model (validated: ParameterError names the field).
/// \param options what to write.
std::string to_mjcf(int scheme, const Parametersd& parameters, const MjcfExportOptions& options = {});

// ---- implementation ------------------------------------------------------------------------------------------------

namespace detail {

inline std::string mjcf_inertial(const RigidBodyd& b, const std::string& indent) {
  const Matrix3d& I = b.inertia;
  return indent + "<inertial" + xml_attribute("pos", xml_vector(b.com)) + xml_attribute("mass", xml_number(b.mass)) +
         xml_attribute("fullinertia", xml_vector(I.diagonal()) + " " + xml_number(I(0, 1)) + " " + xml_number(I(0, 2)) +
                                          " " + xml_number(I(1, 2))) +
         "/>\n";
}

inline std::string mjcf_geom(const LinkShape& s, const std::array<double, 4>& colour, const std::string& indent) {
  std::string g = indent + "<geom";
  switch (s.kind) {
    case LinkShape::Kind::cylinder:
      g += xml_attribute("type", "cylinder") + xml_attribute("fromto", xml_vector(s.from) + " " + xml_vector(s.to)) +
           xml_attribute("size", xml_number(s.radius));
      break;
    case LinkShape::Kind::box:
      g += xml_attribute("type", "box") + xml_attribute("fromto", xml_vector(s.from) + " " + xml_vector(s.to)) +
           xml_attribute("size", xml_number(s.radius) + " " + xml_number(s.radius));
      break;
    case LinkShape::Kind::sphere:
      g += xml_attribute("type", "sphere") + xml_attribute("pos", xml_vector(s.from)) +
           xml_attribute("size", xml_number(s.radius));
      break;
  }
  const std::string rgba = xml_vector(Vector3d(colour[0], colour[1], colour[2])) + " " + xml_number(colour[3]);
  return g + xml_attribute("rgba", rgba) + "/>\n";
}

inline std::string mjcf_placement(const Placementd& X) {
  return xml_attribute("pos", xml_vector(X.translation)) + xml_attribute("quat", xml_quaternion(X.rotation));
}

}  // namespace detail

inline std::string to_mjcf(int scheme, const Parametersd& p, const MjcfExportOptions& o) {
  const JointBounds& bounds = o.bounds;
  const detail::DescriptionGeometry geometry = detail::description_geometry(scheme, p, bounds);
  const std::array<Placementd, 3>& C = geometry.C;
  const std::array<std::vector<LinkShape>, 3>& shapes = geometry.shapes;
  using detail::xml_attribute;
  using detail::xml_number;
  using detail::xml_vector;

  std::string s =
      "<mujoco" + xml_attribute("model", o.name.empty() ? "rpr_scheme" + std::to_string(scheme) : o.name) + ">\n";
  s += "  <!-- Written by rpr " RPR_VERSION_STRING
       ". Frames as in rpr's docs/model.md: body link<i> is in joint i's frame, the sites frame1, frame2 and gripper "
       "are rpr's frames 1, 2, 3. Joint side: armature I_rho n^2, damping n^2 b, frictionloss |n| tau_c; the motors' "
       "gear is n, their control the motor torque. MJCF has no joint velocity bound. -->\n";
  s += "  <compiler angle=\"radian\" inertiafromgeom=\"false\" autolimits=\"true\"/>\n";
  s += "  <option" + xml_attribute("timestep", xml_number(o.timestep)) + xml_attribute("integrator", o.integrator) +
       xml_attribute("gravity", xml_vector(p.gravity)) +
       (o.constraints ? "/>\n" : ">\n    <flag contact=\"disable\" constraint=\"disable\"/>\n  </option>\n");
  if (o.visuals) s += "  <default>\n    <geom contype=\"0\" conaffinity=\"0\"/>\n  </default>\n";
  s += "  <worldbody>\n";
  const std::array<RigidBodyd, 3> carried = links_with_drives(p);
  std::string indent = "    ";
  for (int i = 0; i < 3; ++i) {
    const std::string n = std::to_string(i + 1);
    const Drived& d = p.drives[i];
    s += indent + "<body" + xml_attribute("name", "link" + n) +
         detail::mjcf_placement(i == 0 ? Placementd{} : C[i - 1]) + ">\n";
    const std::string in = indent + "  ";
    s += in + "<joint" + xml_attribute("name", "joint" + n) +
         xml_attribute("type", kJointTypes[i] == JointType::prismatic ? "slide" : "hinge") +
         xml_attribute("axis", "0 0 1") +
         xml_attribute("armature", xml_number(d.rotor_inertia * d.gear_ratio * d.gear_ratio));
    if (o.friction)
      s += xml_attribute("damping", xml_number(d.gear_ratio * d.gear_ratio * d.viscous)) +
           xml_attribute("frictionloss", xml_number(std::abs(d.gear_ratio) * d.coulomb));
    if (std::isfinite(bounds.position.lower(i)) || std::isfinite(bounds.position.upper(i)))
      s += xml_attribute("range", xml_number(detail::written_bound(bounds.position.lower(i))) + " " +
                                      xml_number(detail::written_bound(bounds.position.upper(i))));
    if (std::isfinite(bounds.effort(i)))
      s += xml_attribute("actuatorfrcrange", xml_number(-bounds.effort(i)) + " " + xml_number(bounds.effort(i)));
    s += "/>\n";
    RigidBodyd body = transform_body(C[i], carried[i]);  // the link with the drives that ride on it
    if (i == 2 && o.merge_payload) body = combine_bodies(body, transform_body(C[2], p.payload));
    s += detail::mjcf_inertial(body, in);
    if (o.visuals)
      for (const LinkShape& shape : shapes[i]) s += detail::mjcf_geom(shape, geometry.colours[i], in);
    s += in + "<site" + xml_attribute("name", geometry.frame_names[i]) + detail::mjcf_placement(C[i]) +
         " size=\"0.01\" group=\"4\"/>\n";
    if (i == 2 && !o.merge_payload && p.payload.mass > 0)
      s += in + "<body name=\"payload\"" + detail::mjcf_placement(C[2]) + ">\n" +
           detail::mjcf_inertial(p.payload, in + "  ") + in + "</body>\n";
    indent += "  ";
  }
  for (int i = 2; i >= 0; --i) {
    indent.resize(indent.size() - 2);
    s += indent + "</body>\n";
  }
  s += "  </worldbody>\n";
  if (o.actuators) {
    s += "  <actuator>\n";
    for (int i = 0; i < 3; ++i)
      s += "    <motor" + xml_attribute("name", "motor" + std::to_string(i + 1)) +
           xml_attribute("joint", "joint" + std::to_string(i + 1)) +
           xml_attribute("gear", xml_number(p.drives[i].gear_ratio)) + "/>\n";
    s += "  </actuator>\n";
  }
  return s + "</mujoco>\n";
}

}  // namespace rpr
