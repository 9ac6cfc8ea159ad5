// Fixtures of the planning tests (test_planning_time_optimal.cpp, test_planning_gripper_path.cpp).
#pragma once

#include "rpr/rpr.hpp"

namespace rpr_test {

/// The example arm of a scheme without any drive rating or joint limit: the tests add the ones they mean.
inline rpr::Parametersd unconstrained_parameters(int scheme) {
  rpr::Parametersd p = rpr::example_parameters(scheme);
  for (auto& d : p.drives) {
    d.motor = rpr::MotorRating();
    d.gearbox = rpr::GearboxRating();
  }
  for (auto& l : p.limits) l = rpr::JointLimit();
  return p;
}

}  // namespace rpr_test
