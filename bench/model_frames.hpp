// The constant parts C_1, C_2, C_3 of the link transforms of docs/model.md, A_i(q_i) = Z_i(q_i) C_i (C_i = A_i at
// q_i = 0; Z_i the joint motion in frame i-1: rotation about z_{i-1} for joints 1 and 3, translation along z_{i-1} for
// joint 2), written out from its tables, not from rpr's derivation (include/rpr/schemes/). The Pinocchio and MuJoCo
// models of rpr_bench are built on them (bench/pinocchio_models.hpp, bench/mujoco_models.hpp);
// tools/make_pinocchio_reference.py writes the same matrices.
//
// Plain Eigen; depends on nothing else.
#pragma once

#include <Eigen/Core>
#include <array>
#include <stdexcept>

namespace rpr_bench {

/// A rigid transform: x_parent = R x_child + p.
struct Placement {
  Eigen::Matrix3d R;
  Eigen::Vector3d p;
};

/// C_1, C_2, C_3 of scheme \p scheme (1, 2, 3) for the link lengths l1, l2, l3.
inline std::array<Placement, 3> model_frames(int scheme, const std::array<double, 3>& lengths) {
  const double l1 = lengths[0], l2 = lengths[1], l3 = lengths[2];
  auto pl = [](double r00, double r01, double r02, double r10, double r11, double r12, double r20, double r21,
               double r22, double px, double py, double pz) {
    Placement c;
    c.R << r00, r01, r02, r10, r11, r12, r20, r21, r22;
    c.p = Eigen::Vector3d(px, py, pz);
    return c;
  };
  const Placement identity{Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero()};
  switch (scheme) {
    case 1:
      return {identity, pl(0, 0, 1, 1, 0, 0, 0, 1, 0, 0.0, l2, 0.0), pl(1, 0, 0, 0, 0, 1, 0, -1, 0, 0.0, l3, 0.0)};
    case 2:
      return {identity, pl(0, -1, 0, 1, 0, 0, 0, 0, 1, 0.0, l2, 0.0), pl(0, 0, 1, -1, 0, 0, 0, -1, 0, l3, 0.0, 0.0)};
    case 3:
      return {pl(1, 0, 0, 0, 0, 1, 0, -1, 0, 0.0, 0.0, l1), pl(0, 0, 1, -1, 0, 0, 0, -1, 0, 0.0, 0.0, 0.0),
              pl(1, 0, 0, 0, 0, -1, 0, 1, 0, 0.0, -l3, 0.0)};
    default:
      throw std::invalid_argument("rpr_bench::model_frames: scheme must be 1, 2 or 3");
  }
}

}  // namespace rpr_bench
