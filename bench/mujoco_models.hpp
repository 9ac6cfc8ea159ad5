// MJCF models of the three R-P-R schemes of docs/model.md for MuJoCo (rpr_bench with -DRPR_BENCH_MUJOCO=ON).
//
// Built from the frames of docs/model.md (bench/model_frames.hpp) as the Pinocchio models are:
//   body "link<i>"   placed at C_{i-1} in its parent (C_0 = identity), so that its frame is the frame of joint i;
//   joint <i>        hinge (joints 1, 3) or slide (joint 2) along the body's z axis, armature = I_rho n^2,
//                    no damping, no limits, no friction loss;
//   inertial         link i's mass, centre of mass and full tensor, given in frame i = C_i in the body frame, moved
//                    into the body frame; link 3's body also carries the payload (one combined rigid body);
//   option           the model's gravity, integrator RK4, contacts and the whole constraint solver disabled.
// No geoms: nothing collides and nothing is drawn. The XML is a plain string (no MuJoCo needed to write it).
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <cstdio>
#include <string>

#include <rpr/model/parameters.hpp>

#include "model_frames.hpp"

namespace rpr_bench {

/// Mass, centre of mass and tensor about it of links \p a and \p b together (both in one frame).
inline rpr::RigidBodyd combine(const rpr::RigidBodyd& a, const rpr::RigidBodyd& b) {
  if (b.mass == 0) return a;
  rpr::RigidBodyd c;
  c.mass = a.mass + b.mass;
  c.com = (a.mass * a.com + b.mass * b.com) / c.mass;
  auto shift = [&](const rpr::RigidBodyd& x) {  // parallel-axis term of x about c.com
    const Eigen::Vector3d d = x.com - c.com;
    return Eigen::Matrix3d(x.mass * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose()));
  };
  c.inertia = a.inertia + shift(a) + b.inertia + shift(b);
  return c;
}

/// The MJCF text of the model of scheme \p scheme with parameters \p p, RK4 step \p timestep [s].
inline std::string mujoco_xml(int scheme, const rpr::Parametersd& p, double timestep) {
  const std::array<Placement, 3> C = model_frames(scheme, p.lengths);
  auto num = [](double x) {
    char s[40];
    std::snprintf(s, sizeof s, "%.17g", x);
    return std::string(s);
  };
  auto vec = [&](const Eigen::Vector3d& v) { return num(v.x()) + " " + num(v.y()) + " " + num(v.z()); };
  std::string xml = "<mujoco model=\"rpr_scheme" + std::to_string(scheme) + "\">\n";
  xml += "  <compiler angle=\"radian\" inertiafromgeom=\"false\"/>\n";
  xml += "  <option timestep=\"" + num(timestep) + "\" integrator=\"RK4\" gravity=\"" + vec(p.gravity) + "\">\n";
  xml += "    <flag contact=\"disable\" constraint=\"disable\"/>\n  </option>\n  <worldbody>\n";
  std::string indent = "    ";
  for (int i = 0; i < 3; ++i) {
    const Placement parent = i == 0 ? Placement{Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero()}
                                    : C[static_cast<std::size_t>(i - 1)];
    const Eigen::Quaterniond qp(parent.R);
    xml += indent + "<body name=\"link" + std::to_string(i + 1) + "\" pos=\"" + vec(parent.p) + "\" quat=\"" +
           num(qp.w()) + " " + num(qp.x()) + " " + num(qp.y()) + " " + num(qp.z()) + "\">\n";
    const rpr::Drived& d = p.drives[static_cast<std::size_t>(i)];
    xml += indent + "  <joint name=\"joint" + std::to_string(i + 1) + "\" type=\"" + (i == 1 ? "slide" : "hinge") +
           "\" axis=\"0 0 1\" armature=\"" + num(d.rotor_inertia * d.gear_ratio * d.gear_ratio) + "\"/>\n";
    const rpr::RigidBodyd b = i == 2 ? combine(p.links[2], p.payload) : p.links[static_cast<std::size_t>(i)];
    const Placement& c = C[static_cast<std::size_t>(i)];
    const Eigen::Vector3d com = c.p + c.R * b.com;
    const Eigen::Matrix3d I = c.R * b.inertia * c.R.transpose();
    xml += indent + "  <inertial pos=\"" + vec(com) + "\" mass=\"" + num(b.mass) + "\" fullinertia=\"" +
           num(I(0, 0)) + " " + num(I(1, 1)) + " " + num(I(2, 2)) + " " + num(0.5 * (I(0, 1) + I(1, 0))) + " " +
           num(0.5 * (I(0, 2) + I(2, 0))) + " " + num(0.5 * (I(1, 2) + I(2, 1))) + "\"/>\n";
    indent += "  ";
  }
  for (int i = 2; i >= 0; --i) {
    indent.resize(indent.size() - 2);
    xml += indent + "</body>\n";
  }
  xml += "  </worldbody>\n</mujoco>\n";
  return xml;
}

}  // namespace rpr_bench
