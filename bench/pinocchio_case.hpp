// The Pinocchio model of one scheme with its friction and the benchmark states, shared by the two translation units
// that include Pinocchio (bench/pinocchio_bench.cpp, bench/pinocchio_codegen_bench.cpp); opaque everywhere else
// (bench/pinocchio_side.hpp).
#pragma once

#include <array>
#include <vector>

#include "bench_states.hpp"
#include "pinocchio_models.hpp"

namespace rpr_bench {

struct PinocchioCase {
  int scheme;
  pinocchio::Model model;
  std::array<double, 3> gear_ratio, viscous, coulomb;
  std::vector<State> states;

  /// F(qd) of docs/model.md, exact sign.
  Eigen::Vector3d friction(const Eigen::Vector3d& qd) const {
    return rpr_bench::friction(gear_ratio, viscous, coulomb, qd);
  }
  /// The diagonal of dF/dqd.
  Eigen::Vector3d friction_derivative() const { return rpr_bench::friction_derivative(gear_ratio, viscous); }
};

}  // namespace rpr_bench
