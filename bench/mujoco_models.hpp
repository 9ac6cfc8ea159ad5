// MJCF models of the three R-P-R schemes of docs/model.md for MuJoCo (rpr_bench with -DRPR_BENCH_MUJOCO=ON): the
// library's export (rpr/io/mjcf.hpp, docs/interop.md) with what the benchmark times:
//   body "link<i>"   in joint i's frame, placed at C_{i-1} in its parent; joint <i> hinge (joints 1, 3) or slide
//                    (joint 2) along the body's z axis, armature = I_rho n^2, no damping, no friction loss, no range;
//   inertial         link i's mass, centre of mass and full tensor; link 3's body also carries the payload (one
//                    combined rigid body);
//   option           the model's gravity, integrator RK4, contacts and the whole constraint solver disabled.
// No geoms and no motors. The XML is a plain string (no MuJoCo needed to write it).
#pragma once

#include <rpr/io/mjcf.hpp>
#include <string>

namespace rpr_bench {

/// The MJCF text of the model of scheme \p scheme with parameters \p p, RK4 step \p timestep [s].
inline std::string mujoco_xml(int scheme, const rpr::Parametersd& p, double timestep) {
  rpr::MjcfExportOptions o;
  o.visuals = false;
  o.merge_payload = true;
  o.actuators = false;
  o.friction = false;
  o.constraints = false;
  o.timestep = timestep;
  o.integrator = "RK4";
  return rpr::to_mjcf(scheme, p, o);
}

}  // namespace rpr_bench
