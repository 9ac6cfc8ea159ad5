// rpr.simulate: forward-dynamics simulation with end stops, on rpr::Simulator (CVODE BDF and Adams, RK4,
// semi-implicit Euler) where the module is built with SUNDIALS, else on rpr::FixedStepSimulator (RK4, semi-implicit
// Euler); the samples as arrays, the solver statistics, the end-stop events.
#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>
#include <nanobind/stl/optional.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/variant.h>

#include <optional>
#include <string>
#include <type_traits>
#include <variant>
#include <vector>

#include "py_arrays.hpp"
#include "py_model.hpp"
#ifdef RPR_PYTHON_HAS_CVODE
#include "rpr/rpr.hpp"
#include "rpr/simulation.hpp"
#endif

namespace rpr_py {

namespace {

using namespace nb::literals;

#ifdef RPR_PYTHON_HAS_CVODE
constexpr bool kHasCvode = true;
template <class ModelT> using SimulatorOf = rpr::Simulator<ModelT>;
#else
constexpr bool kHasCvode = false;
template <class ModelT> using SimulatorOf = rpr::FixedStepSimulator<ModelT>;
#endif

/// rpr.SimulationResult: the samples as arrays, the statistics and the end-stop events of one run.
struct PySimulationResult {
  Array t, q, qd, motor_torque;
  nb::typed<nb::dict, nb::str, int> stats;
  nb::typed<nb::list, Dict> limit_events;
  bool stopped_at_limit = false;
};

Array vector3_array(const rpr::Vector3d& v) {
  Output out = new_output(States{}, {3});
  store(v.transpose(), out.data);
  return out.array;
}

PySimulationResult to_python(const rpr::SimulationResult& r) {
  PySimulationResult out;
  const States s{r.samples.size(), true};
  Output t = new_output(s, {}), q = new_output(s, {3}), qd = new_output(s, {3}), motor = new_output(s, {3});
  for (std::size_t k = 0; k < r.samples.size(); ++k) {
    const rpr::Sample& x = r.samples[k];
    t.data[k] = x.t;
    store(x.q.transpose(), q.data + 3 * k);
    store(x.qd.transpose(), qd.data + 3 * k);
    store(x.motor_torque.transpose(), motor.data + 3 * k);
  }
  out.t = t.array;
  out.q = q.array;
  out.qd = qd.array;
  out.motor_torque = motor.array;
  const rpr::SimulationStats& st = r.stats;
  out.stats["steps"] = st.steps;
  out.stats["rhs_evaluations"] = st.rhs_evaluations;
  out.stats["jacobian_evaluations"] = st.jacobian_evaluations;
  out.stats["error_test_failures"] = st.error_test_failures;
  out.stats["nonlinear_iterations"] = st.nonlinear_iterations;
  out.stats["nonlinear_convergence_failures"] = st.nonlinear_convergence_failures;
  out.stats["root_evaluations"] = st.root_evaluations;
  out.stats["restarts"] = st.restarts;
  for (const rpr::LimitEvent& e : r.limit_events) {
    Dict d;
    d["joint"] = e.joint;
    d["upper"] = e.upper;
    d["t"] = e.t;
    d["q"] = vector3_array(e.q);
    d["qd"] = vector3_array(e.qd);
    out.limit_events.append(d);
  }
  out.stopped_at_limit = r.stopped_at_limit;
  return out;
}

const char* cause_name(rpr::SimulationError::Cause c) {
  using Cause = rpr::SimulationError::Cause;
  static constexpr std::pair<Cause, const char*> names[] = {
      {Cause::solver, "solver"},
      {Cause::too_much_work, "too_much_work"},
      {Cause::motor_callback_threw, "motor_callback_threw"},
      {Cause::motor_callback_non_finite, "motor_callback_non_finite"},
      {Cause::step_callback_threw, "step_callback_threw"},
      {Cause::non_finite_state, "non_finite_state"}};
  return name_of(c, names);
}

/// Raises rpr.SimulationError for \p e (with the partial result); an exception of the motor-torque function itself
/// is raised as it is.
[[noreturn]] void raise_simulation_error(const rpr::SimulationError& e) {
  if (e.callback_exception()) std::rethrow_exception(e.callback_exception());
  const nb::object cls = nb::module_::import_("rpr._errors").attr("SimulationError");
  const nb::object error = cls(e.what(), e.flag_name(), cause_name(e.cause()), e.t(), vector3_array(e.q()),
                               vector3_array(e.qd()), nb::cast(to_python(e.partial())));
  PyErr_SetObject(cls.ptr(), error.ptr());
  throw nb::python_error();
}

rpr::Integrator integrator_of(const std::optional<std::string>& name) {
  if (!name) return kHasCvode ? rpr::Integrator::cvode_bdf : rpr::Integrator::rk4;
  for (const rpr::Integrator i : {rpr::Integrator::cvode_bdf, rpr::Integrator::cvode_adams, rpr::Integrator::rk4,
                                  rpr::Integrator::semi_implicit_euler}) {
    if (*name != rpr::to_string(i)) continue;
    if (!kHasCvode && rpr::is_cvode(i))
      throw rpr::ParameterError("integrator", *name +
                                                  " needs SUNDIALS, which this build of the rpr package does not have "
                                                  "(rpr.has_cvode is False): use \"rk4\" or \"semi_implicit_euler\", "
                                                  "or reinstall with SUNDIALS 6 (Debian: libsundials-dev)");
    return i;
  }
  throw rpr::ParameterError(
      "integrator",
      "must be \"cvode_bdf\", \"cvode_adams\", \"rk4\" or \"semi_implicit_euler\" (got \"" + *name + "\")");
}

rpr::LimitAction limit_action(const std::string& name) {
  if (name == "stop") return rpr::LimitAction::stop;
  if (name == "bounce") return rpr::LimitAction::bounce;
  throw rpr::ParameterError("on_limit", "must be \"stop\" or \"bounce\" (got \"" + name + "\")");
}

/// The motor argument of simulate: a Python function motor(t, q, qd) -> M_D, or constant motor torques.
using MotorArg = std::optional<std::variant<nb::typed<nb::callable, ArrayLike(double, Array, Array)>, ArrayLike>>;

/// The motor-torque function: none (zero), constant motor torques (shape (3,)), or a Python callable (t, q, qd)
/// returning them.
rpr::MotorTorqueFunction motor_function(const nb::object& motor) {
  if (motor.is_none()) return rpr::zero_torque();
  if (!PyCallable_Check(motor.ptr())) return rpr::constant_torque(vector_of<3>(ArrayLike{motor}, "motor"));
  return [motor](double t, const rpr::Vector3d& q, const rpr::Vector3d& qd) -> rpr::Vector3d {
    const nb::object r = motor(t, vector3_array(q), vector3_array(qd));
    return vector_of<3>(ArrayLike{r}, "motor");
  };
}

PySimulationResult simulate(const PyModel& model, const ArrayLike& q0_arg, const ArrayLike& qd0_arg,
                            std::optional<double> t_end, double dt_out, double t0,
                            const std::optional<ArrayLike>& times_arg, const MotorArg& motor_arg,
                            const std::optional<std::string>& integrator, double rtol, const ArrayLike& atol,
                            long max_steps, double initial_step, double max_step, double fixed_step,
                            bool analytic_jacobian, const std::string& friction, const std::optional<ArrayLike>& limits,
                            bool model_end_stops, const std::string& on_limit, double restitution, double rest_velocity,
                            double event_time_tolerance) {
  const rpr::Vector3d q0 = vector_of<3>(q0_arg, "q0"), qd0 = vector_of<3>(qd0_arg, "qd0");
  rpr::SimulationOptions o;
  o.integrator = integrator_of(integrator);
  o.rtol = rtol;
  double atol_all = 0;
  if (nb::try_cast(atol.object, atol_all))
    o.atol.setConstant(atol_all);
  else
    o.atol = vector_of<6>(atol, "atol");
  o.max_steps = max_steps;
  o.initial_step = initial_step;
  o.max_step = max_step;
  o.fixed_step = fixed_step;
  o.analytic_jacobian = analytic_jacobian;
  o.friction = friction_sign(friction);
  if (limits) {
    const VectorArray l = vector_array(*limits, "limits", 2);
    if (!l.batch || l.size != 3)
      throw rpr::ParameterError("limits", "expected shape (3, 2): (lower, upper) of each joint");
    for (int j = 0; j < 3; ++j) o.limits[j] = rpr::JointLimit{l.at(j, 0), l.at(j, 1)};
  }
  o.model_end_stops = model_end_stops;
  o.on_limit = limit_action(on_limit);
  o.restitution = restitution;
  o.rest_velocity = rest_velocity;
  o.event_time_tolerance = event_time_tolerance;

  std::vector<double> times;
  if (times_arg) {
    if (t_end) throw rpr::ParameterError("t_end", "give either t_end or times, not both");
    times = number_list(*times_arg, "times");
  } else if (!t_end) {
    throw rpr::ParameterError("t_end", "missing: give t_end (with dt_out) or times");
  }

  const nb::object motor = !motor_arg                                      ? nb::none()
                           : std::holds_alternative<ArrayLike>(*motor_arg) ? std::get<ArrayLike>(*motor_arg).object
                                                                           : nb::object(std::get<0>(*motor_arg));
  const bool python_motor = !motor.is_none() && PyCallable_Check(motor.ptr());
  const rpr::MotorTorqueFunction motor_fn = motor_function(motor);
  rpr::SimulationResult result;
  try {
    std::optional<nb::gil_scoped_release> release;
    if (!python_motor) release.emplace();  // a Python motor function needs the GIL at every evaluation
    model.visit([&](const auto& m) {
      SimulatorOf<std::decay_t<decltype(m)>> sim(m, o);
      if (times_arg)
        sim.run(times, q0, qd0, motor_fn, result);
      else
        sim.run(t0, *t_end, q0, qd0, dt_out, motor_fn, result);
    });
  } catch (const rpr::SimulationError& e) {
    raise_simulation_error(e);
  }
  return to_python(result);
}

}  // namespace

void bind_simulation(nb::module_& m) {
  m.attr("has_cvode") = kHasCvode;
  nb::class_<PySimulationResult>(m, "SimulationResult",
                                 "The outcome of rpr.simulate: the samples, the solver statistics and the end-stop "
                                 "events.")
      .def_prop_ro(
          "t", [](const PySimulationResult& r) { return r.t; }, nb::rv_policy::automatic,
          "Sample times [s], shape (K,): t0, t0 + dt_out, ... and t_end (or the given times); after an end-stop "
          "hit under on_limit=\"stop\", one more sample at the hit.")
      .def_prop_ro(
          "q", [](const PySimulationResult& r) { return r.q; }, nb::rv_policy::automatic,
          "Joint positions at the samples, shape (K, 3).")
      .def_prop_ro(
          "qd", [](const PySimulationResult& r) { return r.qd; }, nb::rv_policy::automatic,
          "Joint velocities at the samples, shape (K, 3).")
      .def_prop_ro(
          "motor_torque", [](const PySimulationResult& r) { return r.motor_torque; }, nb::rv_policy::automatic,
          "The motor torques M_D applied at the samples [N m], shape (K, 3).")
      .def_ro("stats", &PySimulationResult::stats,
              "Work done, summed over the restarts at end-stop events: steps, rhs_evaluations, jacobian_evaluations, "
              "error_test_failures, nonlinear_iterations, nonlinear_convergence_failures, root_evaluations, restarts "
              "(CVODE's own counters; the fixed-step integrators count steps and evaluations, the rest stays 0).")
      .def_ro("limit_events", &PySimulationResult::limit_events,
              "Every end-stop hit in time order, each a dict: joint (0, 1, 2), upper (bool), t, q, qd (velocities "
              "before the impact).")
      .def_ro("stopped_at_limit", &PySimulationResult::stopped_at_limit,
              "Whether the run ended at an end-stop hit under on_limit=\"stop\".")
      .def("__repr__", [](const PySimulationResult& r) {
        const std::size_t k = r.t.shape(0);
        return "rpr.SimulationResult(" + std::to_string(k) +
               " samples, t = " + rpr::format_number(k ? r.t.data()[0] : 0.0) + " .. " +
               rpr::format_number(k ? r.t.data()[k - 1] : 0.0) + " s, " +
               std::to_string(nb::cast<long>(r.stats["steps"])) + " steps" +
               (r.stopped_at_limit ? ", stopped at a limit)" : ")");
      });

  const rpr::SimulationOptions defaults;
  m.def("simulate", &simulate, "model"_a, "q0"_a, "qd0"_a, "t_end"_a = nb::none(), nb::kw_only(), "dt_out"_a = 0.01,
        "t0"_a = 0.0, "times"_a = nb::none(), "motor"_a = nb::none(), "integrator"_a = nb::none(),
        "rtol"_a = defaults.rtol, "atol"_a = defaults.atol(0), "max_steps"_a = defaults.max_steps,
        "initial_step"_a = defaults.initial_step, "max_step"_a = defaults.max_step,
        "fixed_step"_a = defaults.fixed_step, "analytic_jacobian"_a = defaults.analytic_jacobian,
        "friction"_a = "smooth", "limits"_a = nb::none(),
        "model_end_stops"_a = defaults.model_end_stops, "on_limit"_a = "stop", "restitution"_a = defaults.restitution,
        "rest_velocity"_a = defaults.rest_velocity, "event_time_tolerance"_a = defaults.event_time_tolerance,
        "Forward-dynamics simulation from (q0, qd0) under motor torques, with joint end stops "
        "(rpr::Simulator; docs/simulation.md). The state x = (q, qd) follows\n\n"
        "    qdd = M(q)^-1 (n * M_D(t, q, qd) - C(q, qd) qd - G(q) - F(qd))\n\n"
        "Args:\n"
        "    model: the manipulator (rpr.Model).\n"
        "    q0, qd0: initial joint positions and velocities, shape (3,).\n"
        "    t_end: end time [s]; samples at t0, t0 + dt_out, ... and t_end. Or give times instead.\n"
        "    dt_out: sample interval [s].\n"
        "    t0: start time [s].\n"
        "    times: increasing sample times [s], the first one the start time (instead of t_end, dt_out, t0).\n"
        "    motor: the motor torques M_D [N m]: None (zero), shape (3,) (constant), or a callable "
        "motor(t, q, qd) -> (3,) (called at every right-hand-side evaluation, trial states included, so it must be "
        "a function of its arguments; an exception it raises ends the run and propagates).\n"
        "    integrator: \"cvode_bdf\" (BDF with the analytic Jacobian), \"cvode_adams\", \"rk4\", "
        "\"semi_implicit_euler\"; None: cvode_bdf where rpr.has_cvode, else rk4.\n"
        "    rtol, atol: CVODE's relative and absolute tolerances (atol one number or 6, for q1..qd3).\n"
        "    max_steps: most internal steps of the run.\n"
        "    initial_step, max_step: CVODE's first and largest step [s] (0: CVODE's choice, no limit).\n"
        "    fixed_step: the step of rk4 and semi_implicit_euler [s].\n"
        "    analytic_jacobian: BDF uses the analytic Jacobian of the right-hand side.\n"
        "    friction: the Coulomb friction sign, \"smooth\" (differentiable) or \"exact\".\n"
        "    limits: end stops, shape (3, 2), rows (lower, upper) (inf: no stop), or None.\n"
        "    model_end_stops: the model's own position ranges are end stops too (each joint stops at the narrower "
        "of the two ranges); False: only limits.\n"
        "    on_limit: at a limit, \"stop\" the run or \"bounce\" (impact with restitution).\n"
        "    restitution: coefficient of restitution of an impact, in [0, 1].\n"
        "    rest_velocity: below this speed after an impact a joint rests against its stop [rad/s or m/s].\n"
        "    event_time_tolerance: fixed-step integrators locate an end-stop hit to this time [s].\n\n"
        "Returns:\n"
        "    rpr.SimulationResult: t, q, qd, motor_torque arrays, stats, limit_events, stopped_at_limit.\n\n"
        "Raises:\n"
        "    rpr.ParameterError: a bad option or argument, named (\"rtol\", \"q0[1]\", ...).\n"
        "    rpr.SimulationError: the run failed (e.partial holds the samples before the failure).");
}

}  // namespace rpr_py
