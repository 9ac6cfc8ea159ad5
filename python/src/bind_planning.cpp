// rpr.time_optimal: the time-optimal motion along the cubic spline through joint waypoints, or along straight gripper
// segments through points in space (rpr/planning/), on NumPy arrays: the sampled motion, the duration and the phase
// plane.
#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>
#include <nanobind/stl/optional.h>
#include <nanobind/stl/string.h>

#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "py_arrays.hpp"
#include "py_model.hpp"

namespace rpr_py {

namespace {

using namespace nb::literals;

/// A new (n,) float64 array of \p v.
Array array_of(const std::vector<double>& v) {
  Output out = new_output(States{v.size(), true}, {});
  for (std::size_t i = 0; i < v.size(); ++i) out.data[i] = v[i];
  return out.array;
}

/// A new (n, 3) float64 array of \p v.
Array array_of(const std::vector<rpr::Vector3d>& v) {
  Output out = new_output(States{v.size(), true}, {3});
  for (std::size_t i = 0; i < v.size(); ++i) store(v[i], out.data + 3 * i);
  return out.array;
}

/// The rows of \p a, shape (n, 3), named \p name in errors.
std::vector<rpr::Vector3d> waypoint_rows(const ArrayLike& a, const char* name) {
  const VectorArray w = vector_array(a, name);
  if (!w.batch)
    throw rpr::ParameterError(name, "expected shape (n, 3) with n >= 2 waypoints, got (3,)");
  std::vector<rpr::Vector3d> out(w.size);
  for (std::size_t i = 0; i < w.size; ++i) out[i] = w.vector3(i);
  return out;
}

Dict time_optimal(const PyModel& model, const std::optional<ArrayLike>& waypoints_arg, int gridpoints, double dt,
                  double dwell, bool cycle_checks, double start_speed, double end_speed,
                  const std::optional<ArrayLike>& gripper_arg, const std::optional<ArrayLike>& reference_arg) {
  if (waypoints_arg.has_value() == gripper_arg.has_value())
    throw rpr::ParameterError(waypoints_arg ? "gripper_waypoints" : "waypoints",
                              "give either waypoints (joint positions) or gripper_waypoints (points in space)");
  if (reference_arg && !gripper_arg)
    throw rpr::ParameterError("reference", "chooses the branch of gripper_waypoints only");
  const std::vector<rpr::Vector3d> waypoints =
      waypoints_arg ? waypoint_rows(*waypoints_arg, "waypoints") : waypoint_rows(*gripper_arg, "gripper_waypoints");
  const rpr::Vector3d reference = reference_arg ? vector_of<3>(*reference_arg, "reference") : rpr::Vector3d::Zero();
  rpr::TimeOptimalOptions o;
  o.gridpoints = gridpoints;
  o.dt = dt;
  o.dwell = dwell;
  o.cycle_checks = cycle_checks;
  o.start_speed = start_speed;
  o.end_speed = end_speed;
  rpr::TimeOptimalResult r;
  rpr::SampledMotion m;
  {
    nb::gil_scoped_release release;
    const auto solve = [&](const auto& mdl, const auto& path) {
      r = rpr::time_optimal_parameterization(mdl, path, o);
      m = rpr::sample_time_optimal(r, path, o.dt);
    };
    model.visit([&](const auto& mdl) {
      constexpr int N = std::decay_t<decltype(mdl)>::scheme;
      if (gripper_arg) solve(mdl, rpr::GripperPolylinePath<N>(mdl, waypoints, reference));
      else solve(mdl, rpr::CubicSplinePath(waypoints));
    });
  }
  std::vector<double> sdot(r.x.size()), max_sdot(r.max_x.size());
  for (std::size_t i = 0; i < r.x.size(); ++i) sdot[i] = std::sqrt(std::max(0.0, r.x[i]));
  for (std::size_t i = 0; i < r.max_x.size(); ++i) max_sdot[i] = std::sqrt(r.max_x[i]);  // inf: nothing bounds it
  nb::list active;
  for (const rpr::ActiveInterval& a : rpr::active_intervals(r)) {
    nb::dict d;
    d["s_begin"] = a.s_begin;
    d["s_end"] = a.s_end;
    d["constraint"] = a.constraint.name();
    active.append(d);
  }
  nb::dict out;
  out["t"] = array_of(m.t);
  out["q"] = array_of(m.q);
  out["qd"] = array_of(m.qd);
  out["qdd"] = array_of(m.qdd);
  out["duration"] = r.duration;
  out["s"] = array_of(r.s);
  out["sdot"] = array_of(sdot);
  out["max_sdot"] = array_of(max_sdot);
  out["active"] = active;
  out["time_scale"] = r.time_scale;
  out["margin_scale"] = r.margin_scale;
  return Dict(out);
}

}  // namespace

void bind_planning(nb::module_& m) {
  m.def("time_optimal", &time_optimal, "model"_a, "waypoints"_a = nb::none(), "gridpoints"_a = 1000, "dt"_a = 1e-3,
        "dwell"_a = 0.0, "cycle_checks"_a = true, "start_speed"_a = 0.0, "end_speed"_a = 0.0,
        "gripper_waypoints"_a = nb::none(), "reference"_a = nb::none(),
        "The time-optimal motion along a path, under the model's joint limits and drive ratings "
        "(rpr::time_optimal_parameterization, docs/time_optimal.md): reachability analysis on a grid of s, every "
        "sample of the result checked with the drive checks, slowed uniformly where a check of the whole cycle needs "
        "it. The path is the cubic spline through joint waypoints (not-a-knot ends, waypoint i at s = i / (n - 1)), "
        "or the straight segments of the gripper through gripper_waypoints, the arm at rest at each "
        "(rpr::GripperPolylinePath: the inverse kinematics on one continuous branch).\n\n"
        "Args:\n"
        "    model: the manipulator (rpr.Model), with its limits and ratings.\n"
        "    waypoints: joint positions, shape (n, 3), n >= 2.\n"
        "    gridpoints: grid points on s in [0, 1].\n"
        "    dt: the sampling step of the result [s].\n"
        "    dwell: seconds at rest at the end, in the cycle's checks.\n"
        "    cycle_checks: also meet the RMS, thermal and gearbox mean-cubic checks of the cycle.\n"
        "    start_speed, end_speed: path speeds ds/dt at the ends [1/s] (0: rest).\n"
        "    gripper_waypoints: instead of waypoints, gripper points O3 in the base frame [m], shape (n, 3).\n"
        "    reference: joint values (3,) whose nearest solution at the first gripper waypoint fixes the branch "
        "(default zeros; the solution is taken inside the joint ranges where one is).\n\n"
        "Returns:\n"
        "    dict: t (K,), q, qd, qdd (K, 3), duration [s], the phase plane s, sdot and max_sdot (the maximum-velocity "
        "curve, inf where nothing bounds it) on the grid, active (the constraints active along the path: s_begin, "
        "s_end, constraint), time_scale (the slowing for the cycle's checks), margin_scale (the slowing that takes the "
        "samples between the grid points back within the pointwise limits).\n\n"
        "Raises:\n"
        "    rpr.ParameterError: both or neither of waypoints and gripper_waypoints.\n"
        "    rpr.Error: a path outside a joint's range, or where a drive cannot hold the arm still, naming the joint, "
        "s and the check; gripper waypoints out of reach, or a segment through a singularity, naming the waypoint or "
        "the segment and s.\n");
}

}  // namespace rpr_py
