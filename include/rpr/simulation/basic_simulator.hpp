/// \file basic_simulator.hpp
/// \brief The interface rpr::FixedStepSimulator and rpr::Simulator share: run from an initial state under a
/// motor-torque function, sampled control one period at a time (start, step), options, model, step and sample
/// callbacks, copies and moves (docs/simulation.md).
///
/// Nothing here needs SUNDIALS; the integration itself is the engine's (fixed_step_simulator.hpp,
/// cvode/simulator.hpp).
#pragma once

#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "rpr/core/errors.hpp"
#include "rpr/core/types.hpp"
#include "rpr/simulation/core.hpp"
#include "rpr/simulation/options.hpp"
#include "rpr/simulation/result.hpp"

namespace rpr {

namespace detail {
template <class ModelT> class FixedStepEngine;  // fixed_step_simulator.hpp
template <class ModelT> class CvodeEngine;      // cvode/simulator.hpp
}  // namespace detail

/// \brief A forward-dynamics simulator of the manipulator \p Engine::model_type on the integrator engine \p Engine:
/// the interface of rpr::FixedStepSimulator and rpr::Simulator, which are the types to use.
///
/// It owns its engine (the model, the options and, for CVODE, the SUNDIALS objects), created once by the constructor
/// or set_options(); nothing is allocated per step or per right-hand-side evaluation. Two ways to drive it: run()
/// integrates over a time span under a MotorTorqueFunction; start() and step() advance it one control period at a
/// time with the motor torques held (sampled control), keeping the integrator's and the end stops' state between
/// periods. Movable; copying builds a new, independent simulator with the same model, options and step callback (not
/// the state of a stepping). Not thread-safe: one run or stepping at a time per object.
/// \tparam Engine detail::FixedStepEngine<ModelT> or detail::CvodeEngine<ModelT>.
template <class Engine> class BasicSimulator {
 public:
  /// The simulated manipulator's type, rpr::Model<double, N>.
  using model_type = typename Engine::model_type;
  /// Called at every accepted internal step with (t, q, qd).
  using StepCallback = typename Engine::StepCallback;
  /// Called with every sample as it is produced.
  using SampleCallback = typename Engine::SampleCallback;

  /// \brief A simulator of \p model (copied) with \p options.
  /// \param model the manipulator.
  /// \param options the integrator and its settings; validated (ParameterError names the option, e.g.
  ///        "rtol: must be > 0 (got 0)"). The default: SimulationOptions{} (FixedStepSimulator: with rk4).
  explicit BasicSimulator(const model_type& model, SimulationOptions options = Engine::default_options())
      : impl_(std::make_unique<Engine>(model, options)) {}

  /// \brief A new simulator with the model, options and callbacks of \p other (its own engine).
  /// \param other the simulator to copy.
  BasicSimulator(const BasicSimulator& other) : impl_(std::make_unique<Engine>(other.impl().model, other.impl().given)) {
    impl_->step_cb = other.impl().step_cb;
    impl_->sample_cb = other.impl().sample_cb;
  }
  /// \brief Replaces this simulator by a copy of \p other.
  /// \param other the simulator to copy.
  BasicSimulator& operator=(const BasicSimulator& other) {
    if (this != &other) {
      BasicSimulator copy(other);
      impl_ = std::move(copy.impl_);
    }
    return *this;
  }
  /// \brief Takes over the engine of \p other, which is left empty (any use but assignment throws Error).
  BasicSimulator(BasicSimulator&&) noexcept = default;
  /// \brief Frees this simulator's engine and takes over that of \p other, which is left empty.
  BasicSimulator& operator=(BasicSimulator&&) noexcept = default;
  /// \brief Frees the engine (for CVODE: its memory first, the SUNDIALS context last).
  ~BasicSimulator() = default;

  /// \brief Simulates from t0 to t_end and samples at t0, t0 + dt_out, ... (< t_end) and at t_end itself; ends a
  /// stepping under way
  /// (CVODE: by CVodeGetDky interpolation; the fixed-step integrators land on every sample time).
  /// \param t0 start time [s].
  /// \param t_end end time [s] (> t0).
  /// \param q0 initial joint positions (inside the limits, or on one).
  /// \param qd0 initial joint velocities.
  /// \param dt_out sample interval [s] (> 0).
  /// \param motor motor torques M_D(t, q, qd) [N m].
  /// \return the samples, the final state, statistics and end-stop events.
  /// \throws ParameterError for a bad argument (before anything runs), SimulationError when the run fails.
  /// Non-finite input: a NaN or an infinity in t0, t_end, dt_out, q0 or qd0 is a ParameterError naming it; motor
  /// torques that are not finite end the run with SimulationError (Cause::motor_callback_non_finite), keeping the
  /// samples reached in partial().
  SimulationResult run(double t0, double t_end, const Vector3d& q0, const Vector3d& qd0, double dt_out,
                       const MotorTorqueFunction& motor) {
    SimulationResult result;
    run(t0, t_end, q0, qd0, dt_out, motor, result);
    return result;
  }

  /// \brief Simulates and samples at the given increasing times; the first one is the start time.
  /// \param times the sample times [s], at least two, strictly increasing.
  /// \param q0 initial joint positions at times[0].
  /// \param qd0 initial joint velocities at times[0].
  /// \param motor motor torques M_D(t, q, qd) [N m].
  /// \return the samples, the final state, statistics and end-stop events.
  /// \throws ParameterError for a bad argument, SimulationError when the run fails.
  /// Non-finite input: a non-finite time, q0 or qd0 is a ParameterError naming it; non-finite motor torques end the
  /// run with SimulationError (Cause::motor_callback_non_finite).
  SimulationResult run(const std::vector<double>& times, const Vector3d& q0, const Vector3d& qd0,
                       const MotorTorqueFunction& motor) {
    SimulationResult result;
    run(times, q0, qd0, motor, result);
    return result;
  }

  /// \brief As run(t0, t_end, q0, qd0, dt_out, motor), into \p result, reusing its storage: a repeated run of the
  /// same length allocates nothing (for loops and benchmarks).
  /// \param t0 start time [s].
  /// \param t_end end time [s] (> t0).
  /// \param q0 initial joint positions.
  /// \param qd0 initial joint velocities.
  /// \param dt_out sample interval [s] (> 0).
  /// \param motor motor torques M_D(t, q, qd) [N m].
  /// \param result overwritten with the outcome (on a SimulationError: the partial result).
  void run(double t0, double t_end, const Vector3d& q0, const Vector3d& qd0, double dt_out,
           const MotorTorqueFunction& motor, SimulationResult& result) {
    impl().run(detail::output_grid(t0, t_end, dt_out), q0, qd0, motor, result);
  }

  /// \brief As run(times, q0, qd0, motor), into \p result, reusing its storage.
  /// \param times the sample times [s], at least two, strictly increasing.
  /// \param q0 initial joint positions at times[0].
  /// \param qd0 initial joint velocities at times[0].
  /// \param motor motor torques M_D(t, q, qd) [N m].
  /// \param result overwritten with the outcome (on a SimulationError: the partial result).
  void run(const std::vector<double>& times, const Vector3d& q0, const Vector3d& qd0, const MotorTorqueFunction& motor,
           SimulationResult& result) {
    impl().run(detail::output_list(times), q0, qd0, motor, result);
  }

  /// \brief Starts sampled control (zero-order hold) from the state (q0, qd0) at t0: step() then advances the
  /// simulation one control period at a time (docs/simulation.md, "Sampled control").
  ///
  /// Ends a stepping under way. The contacts at t0 (a joint on a limit moving or pushed into it) are found by the
  /// first step(), with its torque.
  /// \param t0 start time [s] (finite).
  /// \param q0 initial joint positions (inside the limits, or on one).
  /// \param qd0 initial joint velocities.
  /// \throws ParameterError for a bad argument (naming "t0", "q0[j]", "qd0[j]").
  void start(double t0, const Vector3d& q0, const Vector3d& qd0) { impl().start(t0, q0, qd0); }

  /// \brief Advances the simulation by one control period of length \p dt with the motor torques held constant
  /// (zero-order hold), from time() to time() + dt.
  ///
  /// The integrator goes on from where the last period left it: CVODE keeps its step size, order and history and
  /// is given time() + dt as its new stop time (it starts again only after an end-stop event), the fixed-step
  /// integrators continue with steps of SimulationOptions::fixed_step from time(), the last one landing on
  /// time() + dt, and the adaptive Runge-Kutta integrators (dopri5, dop853) start their step size again each period,
  /// where the held torques jump. The end-stop state (which joints rest on their stops) is kept, so a joint resting on
  /// a stop is one hit, not one per period. At the start of the period a joint resting on a stop that the new torque no
  /// longer presses onto it is released.
  /// \param dt the period [s] (> 0).
  /// \param motor_torques the motor torques M_D [N m] (motor side, finite), held over the period.
  /// \return StepStatus::reached, StepStatus::hit (new entries in limit_events()), or StepStatus::stopped (a hit
  ///         under LimitAction::stop: the state is the hit's; the next step() throws Error).
  /// \throws ParameterError for a bad argument ("dt", "motor_torques[j]"), Error if start() was not called or the
  ///         stepping ended (stopped at a limit, failed, or ended by run() or set_options()), SimulationError when
  ///         the integration fails (the stepping is then over; partial() holds the events and statistics).
  StepStatus step(double dt, const Vector3d& motor_torques) { return impl().step(dt, motor_torques); }

  /// \brief The time reached by start() and step() [s]. \throws Error before start().
  double time() const { return impl().stepping_state().t; }
  /// \brief The joint positions reached by start() and step(). \throws Error before start().
  const Vector3d& q() const { return impl().stepping_state().q; }
  /// \brief The joint velocities reached by start() and step(). \throws Error before start().
  const Vector3d& qd() const { return impl().stepping_state().qd; }
  /// \brief Every end-stop hit since start(), in time order. \throws Error before start().
  const std::vector<LimitEvent>& limit_events() const { return impl().stepping_state().limit_events; }
  /// \brief The work done since start(), as SimulationResult::stats of a run. \throws Error before start().
  const SimulationStats& stats() const { return impl().stepping_state().stats; }

  /// \brief A function called after every accepted internal step (not at end-stop events) with (t, q, qd);
  /// an empty function removes it. If it throws, the run ends with a SimulationError (Cause::step_callback_threw).
  /// \param cb the callback.
  void set_step_callback(StepCallback cb) { impl().step_cb = std::move(cb); }

  /// \brief A function called with every sample as it is produced, in time order, instead of keeping the samples in
  /// SimulationResult::samples (which stays empty; SimulationResult::sample_count counts them): a run's memory does
  /// not grow with its number of samples, which can go to a file as they come. An empty function removes it. If it
  /// throws, the run ends with a SimulationError (Cause::sample_callback_threw) after the samples before.
  /// \param cb the callback.
  void set_sample_callback(SampleCallback cb) { impl().sample_cb = std::move(cb); }

  /// \brief The options as given (set_options(options()) changes nothing).
  const SimulationOptions& options() const { return impl().given; }

  /// \brief The end stops in effect: SimulationOptions::limits, narrowed to the model's own position ranges under
  /// SimulationOptions::model_end_stops.
  const JointLimits& end_stops() const { return impl().opt.limits; }

  /// \brief Validates and applies new options, ending a stepping; on a ParameterError the old ones stay. (Simulator:
  /// the CVODE memory is rebuilt only when the method changes between BDF and Adams, or is first needed; otherwise the
  /// existing one is reconfigured. FixedStepSimulator: a CVODE integrator is rejected, naming "integrator".) \param
  /// options the new options.
  void set_options(const SimulationOptions& options) { impl().set_options(options); }

  /// \brief The simulated manipulator.
  const model_type& model() const { return impl().model; }

  /// \brief Replaces the simulated manipulator (e.g. after a grasp changed the payload); nothing is reallocated. A
  /// stepping goes on with the new model from the next step().
  /// \param model the new model.
  void set_model(const model_type& model) { impl().model = model; }

 private:
  Engine& impl() {
    if (!impl_) throw Error(std::string(Engine::simulator_name) + ": used after being moved from");
    return *impl_;
  }
  const Engine& impl() const {
    if (!impl_) throw Error(std::string(Engine::simulator_name) + ": used after being moved from");
    return *impl_;
  }

  std::unique_ptr<Engine> impl_;
};

}  // namespace rpr
