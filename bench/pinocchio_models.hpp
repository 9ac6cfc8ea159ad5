// Pinocchio models of the three R-P-R schemes of docs/model.md, for benchmarks and cross-checks.
//
// Mirrors tools/make_pinocchio_reference.py exactly (same joints, placements, inertias, frames,
// gravity and armature), so a model built here reproduces the values in
// tests/data/pinocchio_reference.json.
//
// Construction (docs/model.md, "Frames"): every A_i has the form A_i(q_i) = Z_i(q_i) * C_i with
// C_i = A_i(q_i = 0) constant and Z_i the joint motion in frame i-1 (rotation about z_{i-1} for
// joints 1 and 3, translation along z_{i-1} for joint 2). Therefore
//   joint i          : JointModelRZ, JointModelPZ, JointModelRZ
//   joint placement  : C_{i-1} in the parent joint frame (C_0 = identity)
//   link i inertia   : given in frame i, appended to joint i with body placement C_i
//   frames           : "link1", "link2", "link3" (BODY) at (joint i, C_i); "gripper" (OP_FRAME)
//                      at (joint 3, C_3), origin O3.
// The payload (fixed in frame 3) is added to link 3's inertia. armature_j = I_rho_j * n_j^2
// (reflected rotor inertia); Pinocchio >= 3 uses model.armature in crba, rnea, aba and
// computeKineticEnergy. The friction F(qd) of docs/model.md is not part of the Pinocchio model: add
// rpr_bench::friction() yourself (the python generator does the same), and rpr_bench::friction_derivative() to
// derivatives in qd.
//
// Header-only; depends on Pinocchio (>= 3; tested with 4.1.0 from PyPI), Eigen and rpr/io/chain.hpp (the C_i) only.
// Build hints: see tools/README.md.
#pragma once

#include <array>
#include <cmath>
#include <pinocchio/config.hpp>
#include <stdexcept>
#include <string>

#include <rpr/io/chain.hpp>
#if PINOCCHIO_MAJOR_VERSION >= 4
#include <pinocchio/multibody.hpp>
#else
#include <pinocchio/multibody/model.hpp>
#endif

namespace rpr_bench {

/// Constant parts C_1, C_2, C_3 of the A_i of docs/model.md (C_i = A_i at q_i = 0; rpr::constant_link_transforms).
inline std::array<pinocchio::SE3, 3> constant_parts(int scheme, const std::array<double, 3>& lengths) {
  const std::array<rpr::Placementd, 3> c = rpr::constant_link_transforms(scheme, lengths);
  return {pinocchio::SE3(c[0].rotation, c[0].translation), pinocchio::SE3(c[1].rotation, c[1].translation),
          pinocchio::SE3(c[2].rotation, c[2].translation)};
}

/// Spatial inertia of a body given in its own frame:
/// b = {mass, com x, y, z (relative to the frame origin), Ixx, Iyy, Izz, Ixy, Ixz, Iyz (tensor entries
/// about the COM, frame axes; tensor [[Ixx,Ixy,Ixz],[Ixy,Iyy,Iyz],[Ixz,Iyz,Izz]])}.
inline pinocchio::Inertia body_inertia(const std::array<double, 10>& b) {
  Eigen::Matrix3d I;
  I << b[4], b[7], b[8],  //
      b[7], b[5], b[9],   //
      b[8], b[9], b[6];
  return pinocchio::Inertia(b[0], Eigen::Vector3d(b[1], b[2], b[3]), I);
}

/// Pinocchio model of one rpr model.
///   bodies[0..2]: links 1..3, bodies[3]: payload (in frame 3), layout as in body_inertia();
///   gravity: g0 in the base frame; armature[j] = rotor_inertia_j * gear_ratio_j^2.
inline pinocchio::Model build_pinocchio_model(int scheme, const std::array<double, 3>& lengths,
                                              const std::array<double, 3>& gravity,
                                              const std::array<std::array<double, 10>, 4>& bodies,
                                              const std::array<double, 3>& armature) {
  const std::array<pinocchio::SE3, 3> C = constant_parts(scheme, lengths);
  pinocchio::Model model;
  model.name = "rpr_scheme" + std::to_string(scheme);

  pinocchio::JointIndex parent = 0;
  pinocchio::FrameIndex parent_frame = 0;  // "universe"
  pinocchio::SE3 placement = pinocchio::SE3::Identity();
  for (int i = 0; i < 3; ++i) {
    const std::string jname = "joint" + std::to_string(i + 1);
    pinocchio::JointIndex jid;
    if (i == 1)
      jid = model.addJoint(parent, pinocchio::JointModelPZ(), placement, jname);
    else
      jid = model.addJoint(parent, pinocchio::JointModelRZ(), placement, jname);
    pinocchio::Inertia Y = body_inertia(bodies[i]);
    if (i == 2) Y += body_inertia(bodies[3]);  // payload: rigid body fixed in frame 3
    model.appendBodyToJoint(jid, Y, C[i]);
    parent_frame = model.addBodyFrame("link" + std::to_string(i + 1), jid, C[i], static_cast<int>(parent_frame));
    parent = jid;
    placement = C[i];
  }
  model.addFrame(pinocchio::Frame("gripper", parent, parent_frame, C[2], pinocchio::OP_FRAME));
  model.gravity.linear(Eigen::Vector3d(gravity[0], gravity[1], gravity[2]));
  model.armature = Eigen::Vector3d(armature[0], armature[1], armature[2]);
  return model;
}

/// The joint-side friction of docs/model.md, F_j = n_j^2 b_j qd_j + |n_j| tau_c_j sgn(qd_j), sgn exact (sgn 0 = 0).
inline Eigen::Vector3d friction(const std::array<double, 3>& gear_ratio, const std::array<double, 3>& viscous,
                                const std::array<double, 3>& coulomb, const Eigen::Vector3d& qd) {
  Eigen::Vector3d F;
  for (int j = 0; j < 3; ++j) {
    const double n = gear_ratio[j];
    const double sgn = qd[j] > 0 ? 1.0 : (qd[j] < 0 ? -1.0 : 0.0);
    F[j] = n * n * viscous[j] * qd[j] + std::abs(n) * coulomb[j] * sgn;
  }
  return F;
}

/// The diagonal of dF/dqd of friction(): n_j^2 b_j. The exact sign contributes nothing (its derivative is taken as 0,
/// also at qd_j = 0, where it jumps), as in rpr's derivatives with the exact sign.
inline Eigen::Vector3d friction_derivative(const std::array<double, 3>& gear_ratio,
                                           const std::array<double, 3>& viscous) {
  return {gear_ratio[0] * gear_ratio[0] * viscous[0], gear_ratio[1] * gear_ratio[1] * viscous[1],
          gear_ratio[2] * gear_ratio[2] * viscous[2]};
}

}  // namespace rpr_bench
