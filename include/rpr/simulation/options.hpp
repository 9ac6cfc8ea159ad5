/// \file options.hpp
/// \brief What a forward-dynamics simulation is asked to do: the integrator, its tolerances and steps, the friction
/// model, and the joint end stops (docs/simulation.md).
///
/// Plain data and its validation; nothing here needs SUNDIALS.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <limits>
#include <string>

#include "rpr/algorithm/friction.hpp"
#include "rpr/core/errors.hpp"
#include "rpr/parameters/validation.hpp"

namespace rpr {

/// \brief The time integrator of a simulation: rpr::Simulator runs them all, rpr::FixedStepSimulator (no SUNDIALS)
/// the explicit ones: rk4, semi_implicit_euler, dopri5 and dop853.
enum class Integrator {
  cvode_bdf,            ///< CVODE, variable-order BDF (orders 1-5), Newton iteration with a dense linear solver
  cvode_adams,          ///< CVODE, variable-order Adams-Moulton (orders 1-12), fixed-point (functional) iteration
  rk4,                  ///< classic fourth-order Runge-Kutta, fixed step SimulationOptions::fixed_step
  semi_implicit_euler,  ///< semi-implicit (symplectic) Euler, first order, fixed step SimulationOptions::fixed_step
  dopri5,  ///< Dormand-Prince 5(4), adaptive steps under rtol and atol, dense output of order 4 (smooth motion)
  dop853,  ///< Dormand-Prince 8(5,3), adaptive steps under rtol and atol, dense output of order 7 (tight tolerances)
};

/// \brief What a joint does when it reaches one of its limits (its end stop).
enum class LimitAction {
  stop,    ///< the run ends at the hit, which is reported (joint, side, time, state)
  bounce,  ///< an impact with restitution coefficient SimulationOptions::restitution, then the run goes on
};

/// \brief Everything a simulator can be told; the defaults are a good start (docs/simulation.md, "Options").
struct SimulationOptions {
  Integrator integrator = Integrator::cvode_bdf;
  /// Relative tolerance of the CVODE local error test (> 0).
  double rtol = 1e-8;
  /// Absolute tolerances of the CVODE local error test, per component of x = (q1, q2, q3, qd1, qd2, qd3) (each > 0).
  Eigen::Matrix<double, 6, 1> atol = Eigen::Matrix<double, 6, 1>::Constant(1e-10);
  /// Most internal steps in one run, all integrators (> 0); more end the run with a SimulationError
  /// ("CV_TOO_MUCH_WORK" for CVODE).
  long max_steps = 1000000;
  /// First CVODE step [s] (>= 0); 0: CVODE estimates it.
  double initial_step = 0;
  /// Largest CVODE step [s] (>= 0); 0: no limit.
  double max_step = 0;
  /// Step of the fixed-step integrators rk4 and semi_implicit_euler [s] (> 0). The last step before a sample time
  /// or an end-stop event is shortened to land on it exactly.
  double fixed_step = 1e-4;
  /// Use the analytic Jacobian of the right-hand side where it is available, CVODE's difference quotients otherwise.
  /// Simulator::analytic_jacobian_available() tells which one a build uses (docs/simulation.md, "Jacobian").
  bool analytic_jacobian = true;
  /// The sign function of Coulomb friction; smooth (v / sqrt(v^2 + v_eps^2), v_eps = the model's
  /// friction_regularisation()) keeps the right-hand side differentiable.
  FrictionSign friction = FrictionSign::smooth;
  /// End stops: the position range [lower, upper] of each joint (rpr::JointLimit, the model's type); limits[0] is
  /// joint 1. An infinite bound is no stop; the velocity and acceleration limits are not used by the simulator. With
  /// model_end_stops (the default) the model's own position ranges are end stops as well, and each joint stops at
  /// the narrower of the two ranges (the simulator's end_stops()).
  JointLimits limits{};
  /// The model's own position ranges (`model.parameters().limits`) are end stops too, as `rpr simulate` runs; false:
  /// only `limits` (infinite by default: no end stops). Taken from the model when the options are set (construction,
  /// set_options()); set_model() keeps the end stops in effect.
  bool model_end_stops = true;
  /// What a joint does at a finite limit.
  LimitAction on_limit = LimitAction::stop;
  /// Coefficient of restitution e of an end-stop impact under LimitAction::bounce, in [0, 1]:
  /// the joint's velocity leaves the stop at -e times its velocity of approach.
  double restitution = 0.0;
  /// LimitAction::bounce: a joint that leaves an impact slower than this (always when restitution = 0) comes to rest
  /// against its stop and stays there while the stop pushes (docs/simulation.md, "End stops") [rad/s or m/s] (>= 0).
  double rest_velocity = 1e-4;
  /// Fixed-step integrators: an end-stop event is located by bisection of the step to within this time [s] (> 0).
  /// (CVODE locates it by its own root finder, to about 100 units in the last place of t.)
  double event_time_tolerance = 1e-10;
};

/// \brief The name of an integrator as the options, the tool and the Python package spell it, e.g. "cvode_bdf".
/// \param i the integrator.
inline std::string to_string(Integrator i) {
  switch (i) {
    case Integrator::cvode_bdf:
      return "cvode_bdf";
    case Integrator::cvode_adams:
      return "cvode_adams";
    case Integrator::rk4:
      return "rk4";
    case Integrator::semi_implicit_euler:
      return "semi_implicit_euler";
    case Integrator::dopri5:
      return "dopri5";
    case Integrator::dop853:
      return "dop853";
  }
  return "unknown";
}

/// \brief Whether the integrator is one of CVODE's (needs rpr::Simulator, target rpr::simulation, and SUNDIALS).
/// \param i the integrator.
inline bool is_cvode(Integrator i) { return i == Integrator::cvode_bdf || i == Integrator::cvode_adams; }


/// \brief The end stops of both ranges, each joint's the narrower: [max(lower), min(upper)] (the other members of
/// \p limits kept).
/// \param limits the options' end stops (SimulationOptions::limits).
/// \param model_ranges the model's own limits (`model.parameters().limits`).
/// \throws ParameterError naming limits[j] where the two ranges of joint j do not overlap.
inline JointLimits narrower_end_stops(const JointLimits& limits, const JointLimits& model_ranges);

/// \brief Throws ParameterError naming the first invalid option, e.g. "rtol: must be > 0 (got 0)".
///
/// Rules: rtol, atol[i], fixed_step, event_time_tolerance finite and > 0; max_steps > 0; initial_step, max_step,
/// rest_velocity finite and >= 0, initial_step <= max_step when both are set; restitution in [0, 1]; each limit
/// lower < upper, not NaN (infinite bounds are no stop); the enumerations hold one of their values.
/// \param o the options.
inline void validate(const SimulationOptions& o) {
  using detail::format_number;
  switch (o.integrator) {
    case Integrator::cvode_bdf:
    case Integrator::cvode_adams:
    case Integrator::rk4:
    case Integrator::semi_implicit_euler:
    case Integrator::dopri5:
    case Integrator::dop853:
      break;
    default:
      throw ParameterError("integrator", "is not one of the Integrator values");
  }
  detail::require_positive(o.rtol, "rtol");
  for (int i = 0; i < 6; ++i) detail::require_positive(o.atol(i), "atol[" + std::to_string(i) + "]");
  if (!(o.max_steps > 0)) throw ParameterError("max_steps", "must be > 0 (got " + std::to_string(o.max_steps) + ")");
  detail::require_non_negative(o.initial_step, "initial_step");
  detail::require_non_negative(o.max_step, "max_step");
  if (o.max_step > 0 && o.initial_step > o.max_step)
    throw ParameterError("initial_step", "must be <= max_step (got " + format_number(o.initial_step) + " > " +
                                             format_number(o.max_step) + ")");
  detail::require_positive(o.fixed_step, "fixed_step");
  switch (o.friction) {
    case FrictionSign::exact:
    case FrictionSign::smooth:
      break;
    default:
      throw ParameterError("friction", "is not one of the FrictionSign values");
  }
  for (int j = 0; j < 3; ++j) {
    const JointLimit& l = o.limits[j];
    const std::string f = "limits[" + std::to_string(j) + "]";
    if (std::isnan(l.lower) || std::isnan(l.upper)) throw ParameterError(f, "a bound is NaN");
    if (!(l.lower < l.upper))
      throw ParameterError(
          f, "lower must be < upper (got " + format_number(l.lower) + ", " + format_number(l.upper) + ")");
  }
  switch (o.on_limit) {
    case LimitAction::stop:
    case LimitAction::bounce:
      break;
    default:
      throw ParameterError("on_limit", "is not one of the LimitAction values");
  }
  detail::require_finite(o.restitution, "restitution");
  if (!(o.restitution >= 0 && o.restitution <= 1))
    throw ParameterError("restitution", "must be in [0, 1] (got " + format_number(o.restitution) + ")");
  detail::require_non_negative(o.rest_velocity, "rest_velocity");
  detail::require_positive(o.event_time_tolerance, "event_time_tolerance");
}

inline JointLimits narrower_end_stops(const JointLimits& limits, const JointLimits& model_ranges) {
  JointLimits out = limits;
  for (std::size_t j = 0; j < 3; ++j) {
    out[j].lower = std::max(limits[j].lower, model_ranges[j].lower);
    out[j].upper = std::min(limits[j].upper, model_ranges[j].upper);
    if (!(out[j].lower < out[j].upper))
      throw ParameterError("limits[" + std::to_string(j) + "]",
                           "[" + detail::format_number(limits[j].lower) + ", " + detail::format_number(limits[j].upper) +
                               "] and the model's position range [" + detail::format_number(model_ranges[j].lower) +
                               ", " + detail::format_number(model_ranges[j].upper) +
                               "] do not overlap (model_end_stops = false: only limits)");
  }
  return out;
}

}  // namespace rpr
