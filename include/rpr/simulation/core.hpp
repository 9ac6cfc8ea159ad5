/// \file core.hpp
/// \brief What every forward-dynamics simulation does whatever its integrator: the state \f$x = (q, \dot q)\f$, the
/// right-hand side with joints held against their stops, the end-stop functions and events, the output times and
/// samples, the step callback, the statistics, and the recording of a failure with the SimulationError that reports
/// it (docs/simulation.md).
///
/// Internal (namespace rpr::detail), used by the drivers that advance the state: the fixed-step driver
/// (fixed_step_simulator.hpp) and the CVODE driver (cvode/simulator.hpp). Nothing here needs SUNDIALS.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <exception>
#include <functional>
#include <limits>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "rpr/algorithm/forward_dynamics.hpp"
#include "rpr/algorithm/inverse_dynamics.hpp"
#include "rpr/algorithm/linearization.hpp"
#include "rpr/core/format.hpp"
#include "rpr/parameters/validation.hpp"
#include "rpr/simulation/end_stops.hpp"
#include "rpr/simulation/options.hpp"
#include "rpr/simulation/result.hpp"

namespace rpr {
namespace detail {

/// \brief The output times of one run: t0, t0 + dt, ... (< t_end) and t_end itself; or a given increasing list.
class OutputTimes {
 public:
  /// \brief The grid t0, t0 + dt, ... (< t_end) closed by t_end (arguments already checked by output_grid()).
  OutputTimes(double t0, double t_end, double dt) : t0_(t0), t_end_(t_end), dt_(dt) {
    double n = std::ceil((t_end - t0) / dt - 1e-9);
    if (!(n >= 1)) n = 1;
    if (n > 1e12) throw ParameterError("dt_out", "gives more than 1e12 output times (got " + format_number(dt) + ")");
    n_ = static_cast<std::size_t>(n);
  }
  /// \brief The times of \p list (kept by reference; checked by output_list()).
  explicit OutputTimes(const std::vector<double>& list) : list_(&list) {}

  /// \brief The number of output times, the start time included.
  std::size_t size() const { return list_ != nullptr ? list_->size() : n_ + 1; }
  /// \brief Output time k (k = 0: the start time).
  double operator[](std::size_t k) const {
    if (list_ != nullptr) return (*list_)[k];
    return k >= n_ ? t_end_ : t0_ + static_cast<double>(k) * dt_;
  }
  /// \brief The end time.
  double back() const { return (*this)[size() - 1]; }

 private:
  const std::vector<double>* list_ = nullptr;
  double t0_ = 0, t_end_ = 0, dt_ = 0;
  std::size_t n_ = 0;
};

/// \brief The output times of a run from \p t0 to \p t_end every \p dt_out; ParameterError names a bad argument.
/// \param t0 start time [s] (finite).
/// \param t_end end time [s] (finite, > t0).
/// \param dt_out sample interval [s] (> 0).
inline OutputTimes output_grid(double t0, double t_end, double dt_out) {
  require_finite(t0, "t0");
  require_finite(t_end, "t_end");
  if (!(t_end > t0))
    throw ParameterError("t_end", "must be > t0 (got " + format_number(t_end) + " <= " + format_number(t0) + ")");
  require_positive(dt_out, "dt_out");
  return OutputTimes(t0, t_end, dt_out);
}

/// \brief The output times of a run sampled at \p times; ParameterError names a bad entry ("times[2]").
/// \param times at least two finite, strictly increasing times [s]; the first one is the start time.
inline OutputTimes output_list(const std::vector<double>& times) {
  if (times.size() < 2)
    throw ParameterError(
        "times", "needs at least two entries, the start and an end time (got " + std::to_string(times.size()) + ")");
  for (std::size_t k = 0; k < times.size(); ++k) {
    require_finite(times[k], "times[" + std::to_string(k) + "]");
    if (k > 0 && !(times[k] > times[k - 1]))
      throw ParameterError("times[" + std::to_string(k) + "]",
                           "must be > times[" + std::to_string(k - 1) + "]: the times must increase (got " +
                               format_number(times[k]) + " after " + format_number(times[k - 1]) + ")");
  }
  return OutputTimes(times);
}

/// \brief Forward difference quotients of a control law \f$u(t, q, \dot q)\f$, increments
/// \f$\sqrt{\epsilon}\max(|x_i|, 1)\f$.
/// \param u_of callable (t, q, qd) -> Vector3d; may throw.
/// \param t time.
/// \param q joint positions.
/// \param qd joint velocities.
/// \param u0 u_of(t, q, qd).
/// \param u_q receives \f$\partial u/\partial q\f$.
/// \param u_qd receives \f$\partial u/\partial\dot q\f$.
template <typename F>
void control_difference_quotients(F&& u_of, double t, const Vector3d& q, const Vector3d& qd, const Vector3d& u0,
                                  Matrix3d& u_q, Matrix3d& u_qd) {
  const double s = std::sqrt(std::numeric_limits<double>::epsilon());
  for (int i = 0; i < 3; ++i) {
    Vector3d qp = q, qdp = qd;
    const double hq = s * std::max(std::abs(q(i)), 1.0), hqd = s * std::max(std::abs(qd(i)), 1.0);
    qp(i) += hq;
    qdp(i) += hqd;
    u_q.col(i) = (u_of(t, qp, qd) - u0) / (qp(i) - q(i));
    u_qd.col(i) = (u_of(t, q, qdp) - u0) / (qdp(i) - qd(i));
  }
}

/// \brief The state and the physics of one simulator, shared by its drivers.
///
/// The right-hand side is
/// \f[ \dot x = \begin{bmatrix} \dot q \\ \ddot q \end{bmatrix},\qquad
///     \ddot q = M(q)^{-1}\left(n \circ M_D(t, q, \dot q) - C(q,\dot q)\dot q - G(q) - F(\dot q)\right) \f]
/// solved on the free joints while some rest against their stops (held_forward_dynamics()). Each finite limit is
/// one end-stop slot with a function g that decreases through 0 at an event: a free joint reaching the stop, or a
/// resting joint whose stop stops pushing. A driver integrates from the state simulate() hands it, calls
/// handle_hits() at the events it locates, emit() at the output times, and finish(), stop_at() or fail() at the end.
///
/// The functions a C solver calls (derivative(), root_values(), analytic_jacobian()) do not throw: a callback that
/// fails is recorded (record_failure()) and reported by fail_callback() when control is back in C++. Nothing is
/// allocated per step. A driver with counters of its own (CVODE) adds them by overriding fold_solver_counters() and
/// add_solver_counters().
template <class ModelT> class SimulationCore {
  static_assert(std::is_same<typename ModelT::Scalar, double>::value,
                "rpr::Simulator and rpr::FixedStepSimulator integrate in double: use rpr::Model<double, N>");

 public:
  using model_type = ModelT;
  static constexpr int N = ModelT::scheme;
  using Cause = SimulationError::Cause;
  using Vector6 = Vector6d;
  /// g of each end-stop slot.
  using RootValues = std::array<double, 6>;
  /// A flag per end-stop slot.
  using RootMask = std::array<bool, 6>;
  /// Called with (t, q, qd) after every accepted step.
  using StepCallback = std::function<void(double, const Vector3d&, const Vector3d&)>;
  /// Called with every sample, which is then not kept in the result.
  using SampleCallback = std::function<void(const Sample&)>;

  explicit SimulationCore(const ModelT& m) : model(m) {}
  SimulationCore(const SimulationCore&) = delete;
  SimulationCore& operator=(const SimulationCore&) = delete;
  virtual ~SimulationCore() = default;

  // ---- configuration ------------------------------------------------------------------------------------------
  ModelT model;
  SimulationOptions opt;    // in effect: limits are the end stops (with the model's ranges where asked)
  SimulationOptions given;  // as given (options())
  StepCallback step_cb;
  SampleCallback sample_cb;
  int nroots = 0;                    // end-stop slots: one per finite limit
  std::array<int, 6> slot_joint{};   // joint of each
  std::array<bool, 6> slot_upper{};  // its side

  // ---- state of the run ---------------------------------------------------------------------------------------
  const MotorTorqueFunction* motor = nullptr;
  HeldJoints held{};
  SimulationStats base;  // counts of the fixed-step driver; a solver's counters of its finished segments
  long rhs_calls = 0, root_calls = 0;
  bool failed = false;  // a callback failed: cause, reason, exception
  Cause failure_cause = Cause::solver;
  std::string failure_reason;
  std::exception_ptr failure_exception;
  bool rhs_not_finite = false;  // the last right-hand side was not finite (recoverable for CVODE)
  double rhs_not_finite_t = 0;
  double last_sample_t = 0;  // time of the last sample (of out.sample_count)
  double good_t = 0;         // last good state
  Vector6 good_x = Vector6::Zero();
  long steps_before = 0;  // steps of this run or stepping before the current call (max_steps counts per call)

  // ---- state of the stepping (start(), step()) ------------------------------------------------------------------
  enum class Stepping { off, running, stopped, failed };
  Stepping stepping = Stepping::off;
  SimulationResult stepped;                // t, q, qd reached, the events and statistics since start(); no samples
  Vector3d held_motor = Vector3d::Zero();  // the motor torque of the current period
  const MotorTorqueFunction held_motor_fn{
      [this](double, const Vector3d&, const Vector3d&) -> Vector3d { return held_motor; }};

  /// Takes options already validated: the end stops (with the model's own ranges under model_end_stops; a
  /// ParameterError where the two do not overlap, the old options kept) and the slots of their finite bounds.
  void apply_options(const SimulationOptions& o) {
    JointLimits stops = o.limits;
    if (o.model_end_stops) stops = narrower_end_stops(o.limits, model.parameters().limits);
    opt = o;
    opt.limits = stops;
    given = o;
    stepping = Stepping::off;
    nroots = 0;
    for (int j = 0; j < 3; ++j) {
      if (std::isfinite(opt.limits[j].lower)) {
        slot_joint[nroots] = j;
        slot_upper[nroots++] = false;
      }
      if (std::isfinite(opt.limits[j].upper)) {
        slot_joint[nroots] = j;
        slot_upper[nroots++] = true;
      }
    }
  }

  // ---- the run --------------------------------------------------------------------------------------------------

  /// Checks the initial state, resets the run, records the first sample and the contacts at the start, then calls
  /// integrate(times, t, x, out) for the rest, unless the run already stopped at a limit.
  template <class Integrate>
  void simulate(const OutputTimes& times, const Vector3d& q0, const Vector3d& qd0, const MotorTorqueFunction& motor_fn,
                SimulationResult& out, Integrate&& integrate) {
    if (!motor_fn) throw ParameterError("motor", "is an empty function");
    reset_run(q0, qd0, out);
    out.samples.clear();
    out.sample_count = 0;
    if (!sample_cb && times.size() < 10000000) out.samples.reserve(times.size() + 1);
    motor = &motor_fn;
    MotorScope scope{*this};
    const double t = times[0];
    Vector6 x;
    x << q0, qd0;
    good_t = t;
    good_x = x;
    emit(t, x, out);
    const int s = initial_contacts(t, x, out);
    if (s < 0) fail_callback(out);
    if (s > 0) return stop_at(t, x, out);
    integrate(times, t, x, out);
  }

  /// Checks the initial state (finite, inside the limits or on one) and resets the state of the run and \p out
  /// (but its samples); ends any stepping.
  void reset_run(const Vector3d& q0, const Vector3d& qd0, SimulationResult& out) {
    require_finite_vector(q0, "q0");
    require_finite_vector(qd0, "qd0");
    for (int j = 0; j < 3; ++j) {
      const std::string f = "q0[" + std::to_string(j) + "]";
      if (q0(j) < opt.limits[j].lower)
        throw ParameterError(f, "is below limits[" + std::to_string(j) + "].lower (" + format_number(q0(j)) + " < " +
                                    format_number(opt.limits[j].lower) + ")");
      if (q0(j) > opt.limits[j].upper)
        throw ParameterError(f, "is above limits[" + std::to_string(j) + "].upper (" + format_number(q0(j)) + " > " +
                                    format_number(opt.limits[j].upper) + ")");
    }
    stepping = Stepping::off;
    out.limit_events.clear();
    out.stats = SimulationStats{};
    out.stopped_at_limit = false;
    held = HeldJoints{};
    base = SimulationStats{};
    rhs_calls = root_calls = 0;
    steps_before = 0;
    failed = false;
    failure_reason.clear();
    failure_exception = nullptr;
    rhs_not_finite = false;
  }

  // ---- sampled control: BasicSimulator::start() and step() -------------------------------------------------------

  /// Starts stepping from (t0, q0, qd0) under the held motor torque; the contacts at t0 are found by the first step,
  /// with its torque.
  void start_stepping(double t0, const Vector3d& q0, const Vector3d& qd0) {
    require_finite(t0, "t0");
    reset_run(q0, qd0, stepped);
    stepped.samples.clear();
    stepped.sample_count = 0;
    motor = &held_motor_fn;
    held_motor.setZero();
    stepped.t = good_t = t0;
    stepped.q = q0;
    stepped.qd = qd0;
    good_x << q0, qd0;
    stepping = Stepping::running;
  }

  /// One period of sampled control: the motor torque \p u held from time() to time() + dt. \p advance(t, x, target,
  /// restart) integrates from (t, x) to target (restart: the state or the held joints changed at t, so a solver
  /// with a history starts again) and returns true if the run stopped at a limit, (t, x) then being the hit.
  template <class Advance> StepStatus step_stepping(double dt, const Vector3d& u, Advance&& advance) {
    require_stepping();
    if (!(std::isfinite(dt) && dt > 0)) require_positive(dt, "dt");  // the messages are built only on failure
    if (!u.allFinite()) require_finite_vector(u, "motor_torques");
    const double target = stepped.t + dt;
    if (!(target > stepped.t))
      throw ParameterError("dt",
                           "does not advance t = " + format_number(stepped.t) + " (got " + format_number(dt) + ")");
    stepping = Stepping::failed;  // until this period is complete
    held_motor = u;
    steps_before = stats().steps;
    const std::size_t events_before = stepped.limit_events.size();
    double t = stepped.t;
    Vector6 x, x_before;
    x << stepped.q, stepped.qd;
    x_before = x;
    const HeldJoints held_before = held;
    good_t = t;
    good_x = x;
    const int s = input_changed(t, x, stepped);
    if (s < 0) fail_callback(stepped);
    const bool stopped = s > 0 || advance(t, x, target, held != held_before || x != x_before);
    stepped.t = stopped ? t : target;
    stepped.q = x.template head<3>();
    stepped.qd = x.template tail<3>();
    stepped.stats = stats();
    stepped.stopped_at_limit = stopped;
    good_t = stepped.t;
    good_x = x;
    stepping = stopped ? Stepping::stopped : Stepping::running;
    if (stopped) return StepStatus::stopped;
    return stepped.limit_events.size() > events_before ? StepStatus::hit : StepStatus::reached;
  }

  /// Throws rpr::Error unless stepping is under way (start() called, not stopped at a limit, not failed).
  void require_stepping() const {
    switch (stepping) {
      case Stepping::running:
        return;
      case Stepping::off:
        throw Error("step: call start(t0, q0, qd0) first (run() and set_options() end the stepping)");
      case Stepping::stopped: {
        const LimitEvent& e = stepped.limit_events.back();
        throw Error("step: stopped at a limit (LimitAction::stop): joint " + std::to_string(e.joint + 1) + " hit its " +
                    (e.upper ? "upper" : "lower") + " limit at t = " + format_number(e.t) +
                    "; call start() to go on from a new state");
      }
      case Stepping::failed:
        break;
    }
    throw Error("step: the last step failed with a SimulationError; call start() to go on from a new state");
  }

  /// The state of the stepping (t, q, qd, events, statistics); rpr::Error before start().
  const SimulationResult& stepping_state() const {
    if (stepping == Stepping::off) throw Error("call start(t0, q0, qd0) first (run() and set_options() end it)");
    return stepped;
  }

  /// At a change of the input at (t, x): a held joint whose stop no longer has to push is released, and a free joint
  /// on a stop that moves or is pushed into it hits it (initial_contacts()). Returns as handle_hits().
  int input_changed(double t, Vector6& x, SimulationResult& out) {
    if (any_held(held)) {
      RootValues g{};
      if (root_values(t, x.data(), g.data()) != 0) return -1;
      RootMask release{};
      bool any = false;
      for (int i = 0; i < nroots; ++i) {
        const StopSide side = slot_upper[i] ? StopSide::upper : StopSide::lower;
        any |= (release[i] = held[slot_joint[i]] == side && g[i] <= 0);
      }
      if (any && handle_hits(t, x, release, out) < 0) return -1;
    }
    return initial_contacts(t, x, out);
  }

  // ---- the model's right-hand side and end-stop functions (noexcept: called from C) -----------------------------

  /// Keeps the first failure of a callback: its cause, a reason naming \p what, t (and \p value), and the exception.
  void record_failure(Cause cause, const char* what, std::exception_ptr e, double t,
                      const Vector3d* value = nullptr) noexcept {
    if (failed) return;
    failed = true;
    failure_cause = cause;
    failure_exception = std::move(e);
    try {
      failure_reason = std::string(what) + " at t = " + format_number(t);
      if (value != nullptr) failure_reason += ": " + format_vector(*value);
      if (failure_exception) failure_reason += ": " + describe(failure_exception);
    } catch (...) {
    }
  }

  /// M_D(t, q, qd) into \p m; false (failure recorded) if the callback threw or gave a non-finite value.
  bool call_motor(double t, const Vector3d& q, const Vector3d& qd, Vector3d& m) noexcept {
    try {
      m = (*motor)(t, q, qd);
    } catch (...) {
      record_failure(Cause::motor_callback_threw, "the motor torque callback threw", std::current_exception(), t);
      return false;
    }
    if (!m.allFinite()) {
      record_failure(Cause::motor_callback_non_finite, "the motor torque callback returned a non-finite value", nullptr,
                     t, &m);
      return false;
    }
    return true;
  }

  /// x' = f(t, x): 0, 1 (not finite: recoverable for CVODE), -1 (callback failed: unrecoverable). \p reaction, if
  /// not null, receives the stops' generalized forces on the held joints.
  int derivative(double t, const double* x, double* xdot, Vector3d* reaction) noexcept {
    ++rhs_calls;
    if (failed) return -1;  // a callback failed: no further calls (the run ends at the next return from CVODE)
    for (int i = 0; i < 6; ++i)
      if (!std::isfinite(x[i])) return not_finite(t);
    const Vector3d q(x[0], x[1], x[2]), qd(x[3], x[4], x[5]);
    Vector3d m;
    if (!call_motor(t, q, qd, m)) return -1;
    const Vector3d qdd =
        rpr::held_forward_dynamics<N>(model, q, qd, rpr::joint_torques(model, m), opt.friction, held, reaction);
    if (!qdd.allFinite()) return not_finite(t);
    for (int j = 0; j < 3; ++j) {
      const bool h = held[j] != StopSide::none;
      xdot[j] = h ? 0.0 : qd(j);
      xdot[3 + j] = qdd(j);
    }
    rhs_not_finite = false;
    return 0;
  }

  /// Records a non-finite state or acceleration at t; returns 1 (recoverable for CVODE).
  int not_finite(double t) noexcept {
    rhs_not_finite = true;
    rhs_not_finite_t = t;
    return 1;
  }

  /// The end-stop functions g_i (a stop is reached when one decreases through 0): q_j - lower or upper - q_j for a
  /// free joint; for a joint resting on the stop, the stop's push (the reaction, positive while it pushes).
  int root_values(double t, const double* x, double* g) noexcept {
    ++root_calls;
    Vector3d r = Vector3d::Zero();
    if (any_held(held)) {
      double xdot[6];
      if (derivative(t, x, xdot, &r) != 0) return -1;
    }
    for (int i = 0; i < nroots; ++i) {
      const int j = slot_joint[i];
      const bool up = slot_upper[i];
      const StopSide side = up ? StopSide::upper : StopSide::lower;
      if (held[j] == side)
        g[i] = up ? -r(j) : r(j);
      else
        g[i] = up ? opt.limits[j].upper - x[j] : x[j] - opt.limits[j].lower;
    }
    return 0;
  }

  /// The analytic Jacobian of x' into \p J (6x6, column-major), A + B du/dx: A and B of the model's linearization
  /// (linearize(), motor-side input), the control's du/dx by difference quotients. 0, 1 (not finite), -1 (callback
  /// failed).
  int analytic_jacobian(double t, const double* x, double* J) noexcept {
    const Vector3d q(x[0], x[1], x[2]), qd(x[3], x[4], x[5]);
    Vector3d m;
    if (!call_motor(t, q, qd, m)) return -1;
    try {
      const StateSpace<double> lin = rpr::linearize(model, q, qd, m, InputSide::motor, opt.friction);
      Matrix3d m_q, m_qd;
      control_difference_quotients(*motor, t, q, qd, m, m_q, m_qd);
      Eigen::Matrix<double, 3, 6> du_dx;
      du_dx << m_q, m_qd;
      const Matrix6d Jx = lin.A + lin.B * du_dx;
      if (!Jx.allFinite()) return 1;
      Eigen::Map<Matrix6d> out(J);
      out = Jx;
    } catch (...) {
      record_failure(Cause::motor_callback_threw, "the motor torque callback threw", std::current_exception(), t);
      return -1;
    }
    return 0;
  }

  // ---- end stops ------------------------------------------------------------------------------------------------

  /// The limit of end-stop slot \p slot.
  double bound(int slot) const {
    const JointLimit& l = opt.limits[slot_joint[slot]];
    return slot_upper[slot] ? l.upper : l.lower;
  }

  /// Free joints found beyond a stop at the end of a step (a crossing the root functions could not see, e.g. one
  /// that started exactly on the stop): put back on the stop and handled as a hit there.
  bool penetrations(const Vector6& x, RootMask& hit) const {
    bool any = false;
    for (int i = 0; i < nroots; ++i) {
      const int j = slot_joint[i];
      const bool beyond = slot_upper[i] ? x(j) > bound(i) : x(j) < bound(i);
      hit[i] = held[j] == StopSide::none && beyond;
      any |= hit[i];
    }
    return any;
  }

  /// At the start: a joint on a limit that moves into it (or rests and is accelerated into it) hits it now.
  int initial_contacts(double t, Vector6& x, SimulationResult& out) {
    RootMask hit{};
    bool any = false, have_qdd = false;
    double xdot[6] = {0, 0, 0, 0, 0, 0};
    for (int i = 0; i < nroots; ++i) {
      const int j = slot_joint[i];
      if (x(j) != bound(i)) continue;
      const double sign = slot_upper[i] ? 1.0 : -1.0;  // into the stop
      bool into = sign * x(3 + j) > 0;
      if (!into && x(3 + j) == 0) {
        if (!have_qdd) {
          const int s = derivative(t, x.data(), xdot, nullptr);
          if (s < 0) return -1;
          have_qdd = true;
        }
        into = sign * xdot[3 + j] > 0;
      }
      any |= (hit[i] = into);
    }
    return any ? handle_hits(t, x, hit, out) : 0;
  }

  /// The events of the slots in \p hit at time t: a resting joint whose stop stops pushing leaves it; a free joint
  /// is put on its stop, the hit recorded, and under bounce the impact applied. +1: stop the run, 0: go on,
  /// -1: a callback failed.
  int handle_hits(double t, Vector6& x, const RootMask& hit, SimulationResult& out) {
    bool stop = false;
    std::array<StopSide, 3> impact{};
    for (int i = 0; i < nroots; ++i) {
      if (!hit[i]) continue;
      const int j = slot_joint[i];
      const StopSide side = slot_upper[i] ? StopSide::upper : StopSide::lower;
      if (held[j] == side) {  // the reaction fell to zero: the joint leaves the stop
        held[j] = StopSide::none;
        x(3 + j) = 0.0;
        continue;
      }
      if (held[j] != StopSide::none) continue;
      x(j) = bound(i);
      out.limit_events.push_back(LimitEvent{j, slot_upper[i], t, x.template head<3>(), x.template tail<3>()});
      if (opt.on_limit == LimitAction::stop)
        stop = true;
      else
        impact[j] = side;
    }
    if (stop) return 1;
    for (int j = 0; j < 3; ++j)
      if (impact[j] != StopSide::none && !apply_impact(t, x, j, impact[j])) return -1;
    return 0;
  }

  /// The impact of joint j on its stop (impact_velocity()); a joint left slower than rest_velocity is stopped
  /// (plastic impact) and rests against the stop if the stop has to push to hold it.
  bool apply_impact(double t, Vector6& x, int j, StopSide side) {
    const Vector3d q = x.template head<3>(), qd = x.template tail<3>();
    Vector3d after = rpr::impact_velocity<N>(model, q, qd, j, opt.restitution, held);
    if (std::abs(after(j)) <= opt.rest_velocity) {
      after = rpr::impact_velocity<N>(model, q, qd, j, 0.0, held);
      HeldJoints trial = held;
      trial[j] = side;
      Vector3d m, r;
      if (!call_motor(t, q, after, m)) return false;
      rpr::held_forward_dynamics<N>(model, q, after, rpr::joint_torques(model, m), opt.friction, trial, &r);
      const double push = side == StopSide::lower ? r(j) : -r(j);
      if (push > 0) held[j] = side;
    }
    x.template tail<3>() = after;
    return true;
  }

  // ---- output, statistics and failure ---------------------------------------------------------------------------

  /// The sample of state \p x at time t, with the motor torque there: appended to the result, or handed to the
  /// sample callback (if it throws, the run fails).
  void emit(double t, const Vector6& x, SimulationResult& out) {
    const Vector3d q = x.template head<3>(), qd = x.template tail<3>();
    Vector3d m;
    if (!call_motor(t, q, qd, m)) fail_callback(out);
    last_sample_t = t;
    ++out.sample_count;
    if (!sample_cb) return out.samples.push_back(Sample{t, q, qd, m});
    try {
      sample_cb(Sample{t, q, qd, m});
    } catch (...) {
      --out.sample_count;
      record_failure(Cause::sample_callback_threw, "the sample callback threw", std::current_exception(), t);
      fail_callback(out);
    }
  }

  /// Calls the step callback after an accepted step; if it throws, the run fails.
  void call_step_callback(double t, const Vector6& x, SimulationResult& out) {
    if (!step_cb) return;
    try {
      step_cb(t, x.template head<3>(), x.template tail<3>());
    } catch (...) {
      record_failure(Cause::step_callback_threw, "the step callback threw", std::current_exception(), t);
      fail_callback(out);
    }
  }

  /// The statistics so far: the finished segments, the live one's solver counters, every evaluation.
  SimulationStats stats() const {
    SimulationStats s = base;
    add_solver_counters(s);
    s.rhs_evaluations = rhs_calls;
    s.root_evaluations = root_calls;
    return s;
  }

  /// Adds the counters of a solver's current segment to base (they restart with the solver). None by default.
  virtual void fold_solver_counters() {}
  /// Adds the counters of a solver's current segment, not yet in base, to \p s. None by default.
  virtual void add_solver_counters(SimulationStats& /*s*/) const {}

  /// The run ends at (t, x): the final state and the statistics.
  void finish(double t, const Vector6& x, SimulationResult& out) {
    fold_solver_counters();
    out.t = t;
    out.q = x.template head<3>();
    out.qd = x.template tail<3>();
    out.stats = stats();
  }

  /// The run ends at a hit under LimitAction::stop: the sample at the hit, then finish().
  void stop_at(double t, const Vector6& x, SimulationResult& out) {
    out.stopped_at_limit = true;
    if (out.sample_count == 0 || last_sample_t != t) emit(t, x, out);
    finish(t, x, out);
  }

  /// The run fails: \p out becomes the partial result at the last good state, thrown in a SimulationError.
  [[noreturn]] void fail(Cause cause, const std::string& flag, const std::string& reason, SimulationResult& out) {
    fold_solver_counters();
    out.t = good_t;
    out.q = good_x.template head<3>();
    out.qd = good_x.template tail<3>();
    out.stats = stats();
    throw SimulationError(cause, flag, reason, good_t, out.q, out.qd, out, failure_exception);
  }

  /// The rpr flag name of a failure outside CVODE, e.g. "RPR_TOO_MUCH_WORK".
  static const char* rpr_flag(Cause c) {
    static constexpr std::pair<Cause, const char*> names[] = {
        {Cause::too_much_work, "RPR_TOO_MUCH_WORK"},
        {Cause::motor_callback_threw, "RPR_MOTOR_CALLBACK_THREW"},
        {Cause::motor_callback_non_finite, "RPR_MOTOR_CALLBACK_NON_FINITE"},
        {Cause::step_callback_threw, "RPR_STEP_CALLBACK_THREW"},
        {Cause::sample_callback_threw, "RPR_SAMPLE_CALLBACK_THREW"},
        {Cause::non_finite_state, "RPR_NON_FINITE_STATE"},
    };
    for (const auto& n : names)
      if (n.first == c) return n.second;
    return "RPR_SOLVER_FAILURE";
  }

  /// A callback failed outside a solver's own calls (samples, impacts, step callback) or in a fixed-step run.
  [[noreturn]] void fail_callback(SimulationResult& out) {
    fail(failure_cause, rpr_flag(failure_cause), failure_reason, out);
  }

  /// The run has taken max_steps steps before reaching \p t_end.
  [[noreturn]] void fail_too_much_work(const std::string& flag, double t_end, SimulationResult& out) {
    fail(Cause::too_much_work, flag,
         "max_steps = " + std::to_string(opt.max_steps) + " steps taken before reaching the end time " +
             format_number(t_end),
         out);
  }

 private:
  /// Clears the motor function when the run ends, however it ends.
  struct MotorScope {
    SimulationCore& core;
    ~MotorScope() { core.motor = nullptr; }
  };

  /// The text of an exception held by \p e.
  static std::string describe(const std::exception_ptr& e) {
    try {
      std::rethrow_exception(e);
    } catch (const std::exception& x) {
      return x.what();
    } catch (...) {
      return "an exception not derived from std::exception";
    }
  }
};

}  // namespace detail
}  // namespace rpr
