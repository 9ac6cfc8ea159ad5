// Drive sizing: rpr.check_drives, the figures and checks of every drive over a motion (rpr::DriveCheckAccumulator),
// and rpr.holding_loads, the static holding check (rpr::holding_loads), as dicts.
#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>
#include <nanobind/stl/optional.h>
#include <nanobind/stl/string.h>

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

#include "py_arrays.hpp"
#include "py_docs.hpp"
#include "py_model.hpp"

namespace rpr_py {

MotionArrays read_motion_arrays(const ArrayLike& t_arg, const ArrayLike& q_arg, const ArrayLike& qd_arg,
                                const ArrayLike& qdd_arg, const std::optional<ArrayLike>& tau_arg,
                                const std::string& prefix) {
  const std::string t_name = prefix + "t", q_name = prefix + "q", qd_name = prefix + "qd", qdd_name = prefix + "qdd",
                    tau_name = prefix + "tau";
  MotionArrays m;
  m.t = number_list(t_arg, t_name.c_str());
  m.q = vector_array(q_arg, q_name.c_str());
  m.qd = vector_array(qd_arg, qd_name.c_str());
  m.qdd = vector_array(qdd_arg, qdd_name.c_str());
  States states;
  if (tau_arg) {
    m.tau = vector_array(*tau_arg, tau_name.c_str());
    m.has_tau = true;
    states = join_states({{q_name.c_str(), &m.q}, {qd_name.c_str(), &m.qd}, {qdd_name.c_str(), &m.qdd},
                          {tau_name.c_str(), &m.tau}});
  } else {
    states = join_states({{q_name.c_str(), &m.q}, {qd_name.c_str(), &m.qd}, {qdd_name.c_str(), &m.qdd}});
  }
  if (m.t.empty()) throw rpr::ParameterError(t_name, "no samples");
  if (states.batch && states.size != m.t.size())
    throw rpr::ParameterError(t_name, std::to_string(m.t.size()) + " times for " + std::to_string(states.size) +
                                          " states");
  return m;
}

namespace {

using namespace nb::literals;

/// None for an absent value, else the float.
nb::object optional_float(const std::optional<double>& x) { return x ? nb::object(nb::float_(*x)) : nb::none(); }

/// One check as a dict: value, limit, margin, ok, time (None for the integral checks).
Dict check_dict(const rpr::DriveCheck& c) {
  Dict d;
  d["value"] = c.value;
  d["limit"] = c.limit;
  d["margin"] = c.margin;
  d["ok"] = c.ok;
  d["time"] = optional_float(c.time);
  return d;
}

/// The figures of one drive by the names of rpr::DriveFigures (rpr::for_each_figure); those its ratings do not allow
/// are None.
Dict figures_dict(const rpr::DriveFigures& f) {
  Dict d;
  rpr::for_each_figure(f, [&](const char* key, const auto& x) {
    if constexpr (std::is_same_v<std::decay_t<decltype(x)>, double>)
      d[key] = x;
    else
      d[key] = optional_float(x);
  });
  return d;
}

Dict report_dict(const rpr::DriveCheckReport& r) {
  Dict out;
  out["fits"] = r.fits();
  out["duration"] = r.duration;
  out["samples"] = r.samples;
  nb::list drives;
  for (const rpr::DriveReport& drive : r.drives) {
    Dict checks;
    for (const rpr::DriveCheck& c : drive.checks) checks[c.name()] = check_dict(c);
    Dict d;
    d["fits"] = drive.fits();
    d["figures"] = figures_dict(drive.figures);
    d["checks"] = checks;
    drives.append(d);
  }
  out["drives"] = drives;
  if (const std::optional<rpr::WorstCheck> worst = r.worst()) {
    Dict w = check_dict(worst->check);
    w["drive"] = worst->drive;
    w["check"] = worst->check.name();
    out["worst"] = w;
  } else {
    out["worst"] = nb::none();
  }
  return out;
}

/// The drive checks of the samples (t[i], q[i], qd[i], qdd[i]) and, if given, their joint-side forces tau[i].
Dict check_drives(const PyModel& model, const ArrayLike& t_arg, const ArrayLike& q_arg, const ArrayLike& qd_arg,
                  const ArrayLike& qdd_arg, const std::optional<ArrayLike>& tau_arg, double dwell,
                  const std::string& friction) {
  const MotionArrays motion = read_motion_arrays(t_arg, q_arg, qd_arg, qdd_arg, tau_arg, "");
  const std::vector<double>& t = motion.t;
  const VectorArray &q = motion.q, &qd = motion.qd, &qdd = motion.qdd, &tau = motion.tau;
  rpr::DriveCheckOptions options;
  options.dwell = dwell;
  options.friction = friction_sign(friction);
  const rpr::DriveCheckReport report = model.visit([&](const auto& m) {
    constexpr int N = std::decay_t<decltype(m)>::scheme;
    rpr::DriveCheckAccumulator<N> acc(m, options);
    do {
      for (std::size_t i = 0; i < t.size(); ++i) {
        if (tau_arg)
          acc.add(t[i], q.vector3(i), qd.vector3(i), qdd.vector3(i), tau.vector3(i));
        else
          acc.add(t[i], q.vector3(i), qd.vector3(i), qdd.vector3(i));
      }
    } while (acc.next_pass());
    return acc.report();
  });
  return report_dict(report);
}

nb::list holding_loads(const PyModel& model, int grid_points, double tolerance) {
  rpr::HoldingCheckOptions options;
  options.grid_points = grid_points;
  options.tolerance = tolerance;
  const std::array<rpr::HoldingLoad, 3> loads = model.visit([&](const auto& m) { return rpr::holding_loads(m, options); });
  nb::list out;
  for (const rpr::HoldingLoad& h : loads) {
    Dict d;
    d["bounded"] = h.bounded;
    d["joint_torque"] = h.joint_torque;
    Output position = new_output(States{}, {3});
    store(h.position, position.data);
    d["position"] = position.array;
    d["motor_torque"] = h.motor_torque;
    d["check"] = h.check ? nb::object(check_dict(*h.check)) : nb::none();
    out.append(d);
  }
  return out;
}

}  // namespace

void bind_sizing(nb::module_& m) {
  m.def("check_drives", &check_drives, "model"_a, "t"_a, "q"_a, "qd"_a, "qdd"_a, "tau"_a = nb::none(), "dwell"_a = 0.0,
        "friction"_a = "exact",
        "Does a motion fit the drives? Every figure and check of drive sizing over the cycle of the samples "
        "(rpr::check_drives, docs/tool.md \"Definitions\").\n\n"
        "The motor torque goes through the gear's efficiency eta: M_D = tau / (n eta) where the motor drives the "
        "load (tau qd >= 0), eta tau / n where the load drives back. The figures: peak and RMS motor torque, peak "
        "speed and power, regenerated energy, the gearbox's peak and mean cubic torque, the positions, peak velocity "
        "and acceleration, and with the motor's electrical and thermal ratings its current, voltage, copper loss and "
        "the peak winding temperature of the periodic steady cycle. A check is made for every rating and joint limit "
        "the model gives (peak_torque, rms_torque, max_speed, voltage, winding_temperature, gearbox_peak_torque, "
        "gearbox_rated_torque, gearbox_input_speed, position, velocity, acceleration). Integrals by the trapezoidal "
        "rule over the samples, the thermal model exactly between them.\n\n"
        "Args:\n" RPR_PY_ARGS_MODEL
        "    t: the sample times [s], shape (N,), increasing.\n"
        "    q, qd, qdd: the motion, shape (N, 3) (a (3,) argument stands for all N samples).\n"
        "    tau: the joint-side forces of the samples, shape (N, 3); None computes them by inverse dynamics.\n"
        "    dwell: seconds at rest at the last position after the motion (the holding torque counts in the RMS "
        "torque and the heat).\n" RPR_PY_ARGS_FRICTION
        "\nReturns:\n"
        "    a dict: fits (every check passes), duration [s], samples, worst (the failing check with the largest "
        "value / limit: drive 0-2, check, value, limit, margin, ok, time; None if all fit), and drives, a list of "
        "three dicts (drives[0] moves joint 1): fits, figures (by name; None where a rating it needs is not given) "
        "and checks (by name: value, limit, margin = (limit - value) / limit, ok, time of a peak or None).\n\n"
        "Raises:\n"
        "    rpr.ParameterError: a wrong shape, as many times as states, a negative dwell.\n"
        "    rpr.Error: a sample not finite or not after the one before, naming the sample and the quantity.\n");
  m.def("holding_loads", &holding_loads, "model"_a, "grid_points"_a = 25, "tolerance"_a = 1e-10,
        "The static holding check: the largest gravity torque each drive must hold at rest anywhere inside the "
        "joint limits, max |G_j(q)|, and its motor torque |G_j| / (|n_j| eta_j) against the motor's rated torque "
        "(rpr::holding_loads). A revolute joint without a position range counts a full turn.\n\n"
        "Args:\n" RPR_PY_ARGS_MODEL
        "    grid_points: grid points per joint over its range (>= 2), the best of them then refined.\n"
        "    tolerance: the refinement stops below this fraction of each range.\n"
        "\nReturns:\n"
        "    a list of three dicts: bounded (False where the gravity torque grows without bound with an unlimited "
        "slide; the other entries are then 0), joint_torque, position (a q where it occurs), motor_torque, and check "
        "(value, limit, margin, ok, time; None without a rated torque).\n");
}

}  // namespace rpr_py
