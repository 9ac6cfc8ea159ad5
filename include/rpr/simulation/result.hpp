/// \file result.hpp
/// \brief What a forward-dynamics simulation gives back: the motor-torque input type, the samples, the solver
/// statistics, the end-stop events, and the error that ends a failed run (docs/simulation.md).
///
/// Plain data; nothing here needs SUNDIALS.
#pragma once

#include <cstddef>
#include <exception>
#include <functional>
#include <memory>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "rpr/core/errors.hpp"
#include "rpr/core/types.hpp"

namespace rpr {

/// Motor torques M_D [N m] (motor side; joint side is n * M_D) as a function of (t, q, qd).
///
/// The simulator calls it at trial states too (every right-hand-side evaluation, difference quotients, samples), in
/// no particular order of t: it should be a function of its arguments. It may throw; the run then ends with a
/// SimulationError that carries the exception. A non-finite value ends the run the same way.
using MotorTorqueFunction = std::function<Vector3d(double t, const Vector3d& q, const Vector3d& qd)>;

/// \brief No motor torque: the arm moves under gravity and friction alone.
/// \f[ M_D(t, q, \dot q) = 0 \f]
inline MotorTorqueFunction zero_torque() {
  return [](double, const Vector3d&, const Vector3d&) -> Vector3d { return Vector3d::Zero(); };
}

/// \brief Constant motor torques.
/// \f[ M_D(t, q, \dot q) = M_{D,0} \f]
/// \param motor the motor torques M_D [N m] (motor side).
inline MotorTorqueFunction constant_torque(const Vector3d& motor) {
  return [motor](double, const Vector3d&, const Vector3d&) -> Vector3d { return motor; };
}

/// \brief The state at one output time, and the motor torque applied there.
struct Sample {
  double t;               ///< time [s]
  Vector3d q, qd;         ///< joint positions and velocities
  Vector3d motor_torque;  ///< M_D(t, q, qd) [N m], motor side
};

/// \brief Work done by one run, summed over the restarts that end-stop events cause.
///
/// CVODE: its own counters (CVodeGetNumSteps, CVodeGetNumErrTestFails, CVodeGetNonlinSolvStats,
/// CVodeGetNumJacEvals); rhs_evaluations and root_evaluations count every call of the right-hand side (difference
/// quotients included) and of the end-stop functions. Fixed-step integrators: steps (bisection steps included),
/// right-hand-side and end-stop evaluations; the other counters stay 0.
struct SimulationStats {
  long steps = 0, rhs_evaluations = 0, jacobian_evaluations = 0, error_test_failures = 0, nonlinear_iterations = 0,
       nonlinear_convergence_failures = 0, root_evaluations = 0;
  /// Restarts of the integrator after end-stop events (CVodeReInit for CVODE).
  long restarts = 0;
};

/// \brief A joint reaching one of its limits.
struct LimitEvent {
  int joint;       ///< 0, 1, 2 for joints 1, 2, 3
  bool upper;      ///< the upper limit (else the lower one)
  double t;        ///< time of the hit [s]
  Vector3d q, qd;  ///< the state at the hit, velocities before the impact
};

/// \brief The outcome of a simulation run (Simulator::run, FixedStepSimulator::run).
struct SimulationResult {
  /// The requested output times, in order; after an end-stop LimitAction::stop one more sample at the hit. Empty
  /// when a sample callback takes the samples (BasicSimulator::set_sample_callback).
  std::vector<Sample> samples;
  /// The number of samples produced (those in \c samples, or those handed to the sample callback).
  std::size_t sample_count = 0;
  double t = 0;  ///< time reached: the end time, or the hit under LimitAction::stop
  Vector3d q{Vector3d::Zero()}, qd{Vector3d::Zero()};  ///< state at t
  SimulationStats stats;
  /// Every end-stop hit, in time order (impacts under LimitAction::bounce, the one hit under stop).
  std::vector<LimitEvent> limit_events;
  bool stopped_at_limit = false;  ///< the run ended at a hit under LimitAction::stop
};

/// \brief How one period of sampled control (BasicSimulator::step) ended.
///
/// Marked [[nodiscard]]: a loop that ignores the status of step() gets a compiler warning, and a step() after
/// StepStatus::stopped throws rpr::Error, so a stop at a limit cannot go unnoticed.
enum class [[nodiscard]] StepStatus{
    reached,  ///< the end of the period was reached without a new end-stop hit in it
    hit,      ///< the end of the period was reached; joints hit their stops in it (LimitAction::bounce), each hit once
              ///< in BasicSimulator::limit_events()
    stopped,  ///< a joint hit its stop under LimitAction::stop: the state is the one at the hit, time() is the hit's
              ///< time (at or before the end of the period); stepping is over until the next start()
};

/// \brief A simulation run that failed: the integrator gave up, a callback threw or returned a non-finite value, or
/// the step limit was reached.
///
/// \c what() names the flag and the reason, the time reached and the last good state. The samples produced before the
/// failure are in partial(). Copying is cheap and does not throw (shared, immutable details).
class SimulationError : public Error {
 public:
  /// \brief Why the run ended.
  enum class Cause {
    solver,                     ///< CVODE returned a failure flag (flag_name() says which)
    too_much_work,              ///< SimulationOptions::max_steps steps without reaching the end
    motor_callback_threw,       ///< the MotorTorqueFunction threw (callback_exception() holds it)
    motor_callback_non_finite,  ///< the MotorTorqueFunction returned a NaN or an infinity
    step_callback_threw,        ///< the step callback threw (callback_exception() holds it)
    sample_callback_threw,      ///< the sample callback threw (callback_exception() holds it)
    non_finite_state,           ///< a fixed-step integrator produced a non-finite state or acceleration
  };

  /// \brief Builds the error; \c what() is composed from the parts.
  /// \param cause why the run ended.
  /// \param flag_name the CVODE flag (CVodeGetReturnFlagName), e.g. "CV_TOO_MUCH_WORK"; for failures outside CVODE
  ///        an rpr name in the same style, e.g. "RPR_TOO_MUCH_WORK".
  /// \param reason a sentence on what went wrong.
  /// \param t the time reached [s].
  /// \param q joint positions at t (the last good state).
  /// \param qd joint velocities at t.
  /// \param partial the result up to the failure.
  /// \param callback_exception the exception a callback threw, if one did.
  SimulationError(Cause cause, const std::string& flag_name, const std::string& reason, double t, const Vector3d& q,
                  const Vector3d& qd, SimulationResult partial, std::exception_ptr callback_exception = nullptr)
      : Error(compose(flag_name, reason, t, q, qd)),
        d_(std::make_shared<const Details>(
            Details{cause, flag_name, reason, t, q, qd, std::move(partial), std::move(callback_exception)})) {}

  /// \brief The CVODE flag name, e.g. "CV_TOO_MUCH_WORK", "CV_UNREC_RHSFUNC_ERR"; or "RPR_..." for failures outside
  /// CVODE (fixed-step integrators, the step callback, the step limit of a fixed-step run).
  const std::string& flag_name() const noexcept { return d_->flag; }
  /// \brief Why the run ended.
  Cause cause() const noexcept { return d_->cause; }
  /// \brief The reason alone, without the flag and the state.
  const std::string& reason() const noexcept { return d_->reason; }
  /// \brief The time reached [s].
  double t() const noexcept { return d_->t; }
  /// \brief Joint positions of the last good state.
  const Vector3d& q() const noexcept { return d_->q; }
  /// \brief Joint velocities of the last good state.
  const Vector3d& qd() const noexcept { return d_->qd; }
  /// \brief The result up to the failure: the samples produced before it, the statistics, the events; its t, q, qd
  /// are the last good state.
  const SimulationResult& partial() const noexcept { return d_->partial; }
  /// \brief The exception a callback threw (null otherwise), for std::rethrow_exception.
  const std::exception_ptr& callback_exception() const noexcept { return d_->callback_exception; }

 private:
  struct Details {
    Cause cause;
    std::string flag, reason;
    double t;
    Vector3d q, qd;
    SimulationResult partial;
    std::exception_ptr callback_exception;
  };

  static std::string compose(const std::string& flag, const std::string& reason, double t, const Vector3d& q,
                             const Vector3d& qd) {
    std::ostringstream os;
    os.precision(10);
    os << "simulation failed: " << flag << ": " << reason << "; time reached t = " << t << " s, last good state q = ("
       << q(0) << ", " << q(1) << ", " << q(2) << "), qd = (" << qd(0) << ", " << qd(1) << ", " << qd(2) << ")";
    return os.str();
  }

  std::shared_ptr<const Details> d_;
};

}  // namespace rpr
