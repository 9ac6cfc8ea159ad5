/// \file simulation.hpp
/// \brief Forward-dynamics simulation of a manipulator on SUNDIALS CVODE (BDF or Adams) or a fixed-step integrator
/// (RK4, semi-implicit Euler), with joint end stops (docs/simulation.md).
///
/// The state is \f$x = (q, \dot q)\f$ and the right-hand side
/// \f[ \dot x = \begin{bmatrix} \dot q \\ \ddot q \end{bmatrix},\qquad
///     \ddot q = M(q)^{-1}\left(n \circ M_D(t, q, \dot q) - C(q,\dot q)\dot q - G(q) - F(\dot q)\right) \f]
/// with the motor torques \f$M_D\f$ from a MotorTorqueFunction and the friction F of SimulationOptions::friction.
/// Link the CMake target rpr::simulation (rpr::rpr plus SUNDIALS' cvode, nvecserial, sunmatrixdense,
/// sunlinsoldense).
///
/// Jacobian (BDF): analytic from rpr/derivatives.hpp (forward_dynamics_derivatives) plus difference quotients of the
/// motor-torque function for the control's dependence on the state; while a joint rests against a stop, or with
/// SimulationOptions::analytic_jacobian = false, CVODE's dense difference quotients.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <exception>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "rpr/simulation/end_stops.hpp"
#include "rpr/simulation/fixed_step.hpp"
#include "rpr/algorithm/forward_dynamics.hpp"
#include "rpr/algorithm/inverse_dynamics.hpp"
#include "rpr/simulation/options.hpp"
#include "rpr/simulation/result.hpp"
#include "rpr/simulation/cvode/handles.hpp"
#include "rpr/model/validation.hpp"

#include "rpr/algorithm/derivatives.hpp"

namespace rpr {
namespace detail {

/// The output times of one run: t0, t0 + dt, ... (< t_end) and t_end itself; or a given increasing list.
class OutputTimes {
 public:
  OutputTimes(double t0, double t_end, double dt) : t0_(t0), t_end_(t_end), dt_(dt) {
    double n = std::ceil((t_end - t0) / dt - 1e-9);
    if (!(n >= 1)) n = 1;
    if (n > 1e12) throw ParameterError("dt_out", "gives more than 1e12 output times (got " + format_number(dt) + ")");
    n_ = static_cast<std::size_t>(n);
  }
  explicit OutputTimes(const std::vector<double>& list) : list_(&list) {}

  std::size_t size() const { return list_ != nullptr ? list_->size() : n_ + 1; }
  double operator[](std::size_t k) const {
    if (list_ != nullptr) return (*list_)[k];
    return k >= n_ ? t_end_ : t0_ + static_cast<double>(k) * dt_;
  }
  double back() const { return (*this)[size() - 1]; }

 private:
  const std::vector<double>* list_ = nullptr;
  double t0_ = 0, t_end_ = 0, dt_ = 0;
  std::size_t n_ = 0;
};

/// \brief The 6x6 Jacobian of \f$\dot x = (\dot q, \ddot q)\f$ from the partials of the accelerations:
/// \f[ \frac{\partial \dot x}{\partial x} = \begin{bmatrix} 0 & I \\ A & B \end{bmatrix},\quad
///     A = \frac{\partial \ddot q}{\partial q} + \frac{\partial \ddot q}{\partial \tau}\frac{\partial \tau}{\partial q},
///     \quad B = \frac{\partial \ddot q}{\partial \dot q} + \frac{\partial \ddot q}{\partial \tau}
///     \frac{\partial \tau}{\partial \dot q} \f]
/// \param qdd_q \f$\partial\ddot q/\partial q\f$ at fixed tau (forward_dynamics_derivatives' d_dq).
/// \param qdd_qd \f$\partial\ddot q/\partial\dot q\f$ at fixed tau (d_dqd).
/// \param qdd_tau \f$\partial\ddot q/\partial\tau = M^{-1}\f$ (DynamicsDerivatives::d_dthird).
/// \param tau_q \f$\partial\tau/\partial q\f$ of the control (zero for an open-loop torque).
/// \param tau_qd \f$\partial\tau/\partial\dot q\f$ of the control.
inline Eigen::Matrix<double, 6, 6> state_jacobian(const Matrix3d& qdd_q, const Matrix3d& qdd_qd,
                                                  const Matrix3d& qdd_tau, const Matrix3d& tau_q,
                                                  const Matrix3d& tau_qd) {
  Eigen::Matrix<double, 6, 6> J = Eigen::Matrix<double, 6, 6>::Zero();
  J.topRightCorner<3, 3>().setIdentity();
  J.bottomLeftCorner<3, 3>() = qdd_q + qdd_tau * tau_q;
  J.bottomRightCorner<3, 3>() = qdd_qd + qdd_tau * tau_qd;
  return J;
}

/// \brief Forward difference quotients of the joint-side control torques \f$\tau(t, q, \dot q)\f$, increments
/// \f$\sqrt{\epsilon}\max(|x_i|, 1)\f$.
/// \param tau_of callable (t, q, qd) -> Vector3d; may throw.
/// \param t time.
/// \param q joint positions.
/// \param qd joint velocities.
/// \param tau0 tau_of(t, q, qd).
/// \param tau_q receives \f$\partial\tau/\partial q\f$.
/// \param tau_qd receives \f$\partial\tau/\partial\dot q\f$.
template <typename F>
void control_difference_quotients(F&& tau_of, double t, const Vector3d& q, const Vector3d& qd, const Vector3d& tau0,
                                  Matrix3d& tau_q, Matrix3d& tau_qd) {
  const double s = std::sqrt(std::numeric_limits<double>::epsilon());
  for (int i = 0; i < 3; ++i) {
    Vector3d qp = q, qdp = qd;
    const double hq = s * std::max(std::abs(q(i)), 1.0), hqd = s * std::max(std::abs(qd(i)), 1.0);
    qp(i) += hq;
    qdp(i) += hqd;
    tau_q.col(i) = (tau_of(t, qp, qd) - tau0) / (qp(i) - q(i));
    tau_qd.col(i) = (tau_of(t, q, qdp) - tau0) / (qdp(i) - qd(i));
  }
}

/// The text of an exception held by \p e.
inline std::string describe(const std::exception_ptr& e) {
  try {
    std::rethrow_exception(e);
  } catch (const std::exception& x) {
    return x.what();
  } catch (...) {
    return "an exception not derived from std::exception";
  }
}

inline std::string format_vector(const Vector3d& v) {
  return "(" + format_number(v(0)) + ", " + format_number(v(1)) + ", " + format_number(v(2)) + ")";
}

}  // namespace detail

/// \brief Integrates the forward dynamics of a manipulator of type \p ModelT (rpr::Model<double, N>, N = 1, 2, 3)
/// from an initial state under a motor-torque function, with joint end stops.
///
/// One Simulator owns its SUNDIALS objects (context, vectors, dense matrix and linear solver or fixed-point solver,
/// CVODE memory), created once by the constructor or set_options(); every run() restarts them with CVodeReInit, and
/// nothing is allocated per step or per right-hand-side evaluation. Movable; copying builds a new, independent
/// simulator with the same model, options and step callback. Not thread-safe: one run at a time per object.
template <class ModelT> class Simulator {
  static_assert(std::is_same<typename ModelT::Scalar, double>::value,
                "rpr::Simulator integrates in double: use rpr::Model<double, N>");
  static constexpr int N = ModelT::scheme;

 public:
  using model_type = ModelT;
  /// Called at every accepted internal step with (t, q, qd).
  using StepCallback = std::function<void(double, const Vector3d&, const Vector3d&)>;

  /// \brief A simulator of \p model (copied) with \p options.
  /// \param model the manipulator.
  /// \param options the integrator and its settings; validated (ParameterError names the option, e.g.
  ///        "rtol: must be > 0 (got 0)").
  explicit Simulator(const ModelT& model, SimulationOptions options = {})
      : impl_(std::make_unique<Impl>(model, options)) {}

  /// \brief A new simulator with the model, options and step callback of \p other (its own SUNDIALS objects).
  /// \param other the simulator to copy.
  Simulator(const Simulator& other) : impl_(std::make_unique<Impl>(other.impl().model, other.impl().opt)) {
    impl_->step_cb = other.impl().step_cb;
  }
  /// \brief Replaces this simulator by a copy of \p other.
  /// \param other the simulator to copy.
  Simulator& operator=(const Simulator& other) {
    if (this != &other) {
      Simulator copy(other);
      impl_ = std::move(copy.impl_);
    }
    return *this;
  }
  /// \brief Takes over the SUNDIALS objects of \p other, which is left empty (any use but assignment throws Error).
  Simulator(Simulator&&) noexcept = default;
  /// \brief Frees this simulator's SUNDIALS objects and takes over those of \p other, which is left empty.
  Simulator& operator=(Simulator&&) noexcept = default;
  /// \brief Frees the SUNDIALS objects: CVODE memory first, the context last.
  ~Simulator() = default;

  /// \brief Simulates from t0 to t_end and samples at t0, t0 + dt_out, ... (< t_end) and at t_end itself
  /// (CVODE: by CVodeGetDky interpolation; fixed-step integrators land on every sample time).
  /// \param t0 start time [s].
  /// \param t_end end time [s] (> t0).
  /// \param q0 initial joint positions (inside the limits, or on one).
  /// \param qd0 initial joint velocities.
  /// \param dt_out sample interval [s] (> 0).
  /// \param motor motor torques M_D(t, q, qd) [N m].
  /// \return the samples, the final state, statistics and end-stop events.
  /// \throws ParameterError for a bad argument (before anything runs), SimulationError when the run fails.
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
  SimulationResult run(const std::vector<double>& times, const Vector3d& q0, const Vector3d& qd0,
                       const MotorTorqueFunction& motor) {
    SimulationResult result;
    run(times, q0, qd0, motor, result);
    return result;
  }

  /// \brief As run(t0, t_end, q0, qd0, dt_out, motor), into \p result, reusing its storage: a repeated run of the
  /// same length allocates nothing. (Addition to the interface, for benchmarks and loops.)
  /// \param t0 start time [s].
  /// \param t_end end time [s] (> t0).
  /// \param q0 initial joint positions.
  /// \param qd0 initial joint velocities.
  /// \param dt_out sample interval [s] (> 0).
  /// \param motor motor torques M_D(t, q, qd) [N m].
  /// \param result overwritten with the outcome (on a SimulationError: the partial result).
  void run(double t0, double t_end, const Vector3d& q0, const Vector3d& qd0, double dt_out,
           const MotorTorqueFunction& motor, SimulationResult& result) {
    detail::require_finite(t0, "t0");
    detail::require_finite(t_end, "t_end");
    if (!(t_end > t0))
      throw ParameterError("t_end", "must be > t0 (got " + detail::format_number(t_end) + " <= " +
                                        detail::format_number(t0) + ")");
    detail::require_positive(dt_out, "dt_out");
    impl().run(detail::OutputTimes(t0, t_end, dt_out), q0, qd0, motor, result);
  }

  /// \brief As run(times, q0, qd0, motor), into \p result, reusing its storage. (Addition.)
  /// \param times the sample times [s], at least two, strictly increasing.
  /// \param q0 initial joint positions at times[0].
  /// \param qd0 initial joint velocities at times[0].
  /// \param motor motor torques M_D(t, q, qd) [N m].
  /// \param result overwritten with the outcome (on a SimulationError: the partial result).
  void run(const std::vector<double>& times, const Vector3d& q0, const Vector3d& qd0,
           const MotorTorqueFunction& motor, SimulationResult& result) {
    if (times.size() < 2)
      throw ParameterError("times", "needs at least two entries, the start and an end time (got " +
                                        std::to_string(times.size()) + ")");
    for (std::size_t k = 0; k < times.size(); ++k) {
      detail::require_finite(times[k], "times[" + std::to_string(k) + "]");
      if (k > 0 && !(times[k] > times[k - 1]))
        throw ParameterError("times[" + std::to_string(k) + "]",
                             "must be > times[" + std::to_string(k - 1) + "]: the times must increase (got " +
                                 detail::format_number(times[k]) + " after " + detail::format_number(times[k - 1]) +
                                 ")");
    }
    impl().run(detail::OutputTimes(times), q0, qd0, motor, result);
  }

  /// \brief A function called after every accepted internal step (not at end-stop events) with (t, q, qd);
  /// an empty function removes it. If it throws, the run ends with a SimulationError (Cause::step_callback_threw).
  /// \param cb the callback.
  void set_step_callback(std::function<void(double, const Vector3d&, const Vector3d&)> cb) {
    impl().step_cb = std::move(cb);
  }

  /// \brief The options in use.
  const SimulationOptions& options() const { return impl().opt; }

  /// \brief Validates and applies new options. The CVODE memory is rebuilt only when the method changes between
  /// BDF and Adams (or is first needed); otherwise the existing one is reconfigured.
  /// \param options the new options.
  void set_options(const SimulationOptions& options) { impl().set_options(options); }

  /// \brief The simulated manipulator.
  const ModelT& model() const { return impl().model; }

  /// \brief Replaces the simulated manipulator (e.g. after a grasp changed the payload); nothing is reallocated.
  /// (Addition.)
  /// \param model the new model.
  void set_model(const ModelT& model) { impl().model = model; }

  /// \brief Whether the analytic Jacobian is available (always, since rpr/derivatives.hpp exists; kept so that code
  /// written against the first version still compiles). (Addition.)
  static constexpr bool analytic_jacobian_available() { return true; }

 private:
  using Cause = SimulationError::Cause;
  using Vector6 = Eigen::Matrix<double, 6, 1>;
  using RootValues = std::array<double, 6>;
  using RootMask = std::array<bool, 6>;

  /// Everything the C callbacks reach, at a stable address (user data of CVODE).
  struct Impl {
    Impl(const ModelT& m, const SimulationOptions& o) : model(m) { set_options(o); }
    Impl(const Impl&) = delete;
    Impl& operator=(const Impl&) = delete;

    // ---- configuration ------------------------------------------------------------------------------------------
    ModelT model;
    SimulationOptions opt;
    StepCallback step_cb;
    int nroots = 0;                  // end-stop functions: one per finite limit
    std::array<int, 6> slot_joint{};  // joint of each
    std::array<bool, 6> slot_upper{}; // its side

    // ---- state of the run -----------------------------------------------------------------------------------------
    const MotorTorqueFunction* motor = nullptr;
    HeldJoints held{};
    SimulationStats base;  // fixed-step counts; CVODE counters of the finished segments
    long rhs_calls = 0, root_calls = 0;
    bool failed = false;  // a callback failed: cause, reason, exception
    Cause failure_cause = Cause::solver;
    std::string failure_reason;
    std::exception_ptr failure_exception;
    bool rhs_not_finite = false;  // the last right-hand side was not finite (recoverable for CVODE)
    double rhs_not_finite_t = 0;
    std::string solver_message;  // CVODE's last error message
    double good_t = 0;           // last good state
    Vector6 good_x = Vector6::Zero();

    // ---- SUNDIALS, in order of construction (destroyed in reverse: CVODE memory first, context last) -------------
    detail::sun::Context ctx;
    detail::sun::Vector y, abstol, dky;
    detail::sun::Matrix A;
    detail::sun::LinearSolver ls;
    detail::sun::NonlinearSolver nls;
    detail::sun::CvodeMemory mem;
    int lmm = 0;               // CV_BDF or CV_ADAMS once built
    int cvode_nroots = 0;      // root functions registered with CVodeRootInit
    bool segment_live = false; // CVODE's counters belong to the current segment and are not yet in base
    std::array<int, 6> rootsfound{};
    std::array<int, 6> rootdir{};

    // ---- options --------------------------------------------------------------------------------------------------
    void set_options(const SimulationOptions& o) {
      validate(o);
      opt = o;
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
      if (detail::is_cvode(opt.integrator)) {
        const int wanted = opt.integrator == Integrator::cvode_bdf ? CV_BDF : CV_ADAMS;
        if (!mem || lmm != wanted) build_cvode(wanted);
        configure_cvode();
      }
    }

    void build_cvode(int method) {
      mem.reset();
      nls.reset();
      ls.reset();
      A.reset();
      lmm = 0;
      cvode_nroots = 0;
      if (!ctx) {
        ctx = detail::sun::make_context();
        y = detail::sun::make_vector(6, ctx.get());
        abstol = detail::sun::make_vector(6, ctx.get());
        dky = detail::sun::make_vector(6, ctx.get());
      }
      mem = detail::sun::make_cvode(method, ctx.get());
      void* m = mem.get();
      N_VConst(0.0, y.get());
      detail::sun::check(CVodeInit(m, &Impl::rhs_callback, 0.0, y.get()), "CVodeInit");
      detail::sun::check(CVodeSetUserData(m, this), "CVodeSetUserData");
      detail::sun::check(CVodeSetErrHandlerFn(m, &Impl::error_callback, this), "CVodeSetErrHandlerFn");
      if (method == CV_BDF) {
        A = detail::sun::make_dense_matrix(6, ctx.get());
        ls = detail::sun::make_dense_linear_solver(y.get(), A.get(), ctx.get());
        detail::sun::check(CVodeSetLinearSolver(m, ls.get(), A.get()), "CVodeSetLinearSolver");
      } else {
        nls = detail::sun::make_fixed_point_solver(y.get(), ctx.get());
        detail::sun::check(CVodeSetNonlinearSolver(m, nls.get()), "CVodeSetNonlinearSolver");
      }
      lmm = method;
    }

    void configure_cvode() {
      void* m = mem.get();
      double* a = N_VGetArrayPointer(abstol.get());
      for (int i = 0; i < 6; ++i) a[i] = opt.atol(i);
      detail::sun::check(CVodeSVtolerances(m, opt.rtol, abstol.get()), "CVodeSVtolerances");
      detail::sun::check(CVodeSetMaxNumSteps(m, opt.max_steps), "CVodeSetMaxNumSteps");
      detail::sun::check(CVodeSetInitStep(m, opt.initial_step), "CVodeSetInitStep");
      detail::sun::check(CVodeSetMaxStep(m, opt.max_step), "CVodeSetMaxStep");
      if (nroots != cvode_nroots) {
        detail::sun::check(CVodeRootInit(m, nroots, nroots > 0 ? &Impl::root_callback : nullptr), "CVodeRootInit");
        cvode_nroots = nroots;
      }
      if (nroots > 0) {
        rootdir.fill(-1);  // only a decreasing g: reaching a stop, or the stop's push dropping to zero
        detail::sun::check(CVodeSetRootDirection(m, rootdir.data()), "CVodeSetRootDirection");
        detail::sun::check(CVodeSetNoInactiveRootWarn(m), "CVodeSetNoInactiveRootWarn");
      }
    }

    bool use_analytic_jacobian() const {
      return opt.analytic_jacobian && !detail::any_held(held);
    }

    // ---- the model's right-hand side and end-stop functions (noexcept: called from C) -----------------------------
    void record_failure(Cause cause, const char* what, std::exception_ptr e, double t,
                        const Vector3d* value = nullptr) noexcept {
      if (failed) return;
      failed = true;
      failure_cause = cause;
      failure_exception = std::move(e);
      try {
        failure_reason = std::string(what) + " at t = " + detail::format_number(t);
        if (value != nullptr) failure_reason += ": " + detail::format_vector(*value);
        if (failure_exception) failure_reason += ": " + detail::describe(failure_exception);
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
        record_failure(Cause::motor_callback_non_finite, "the motor torque callback returned a non-finite value",
                       nullptr, t, &m);
        return false;
      }
      return true;
    }

    /// x' = f(t, x): 0, 1 (not finite: recoverable for CVODE), -1 (callback failed: unrecoverable).
    int derivative(double t, const double* x, double* xdot, Vector3d* reaction) noexcept {
      ++rhs_calls;
      if (failed) return -1;  // a callback failed: no further calls (the run ends at the next return from CVODE)
      for (int i = 0; i < 6; ++i)
        if (!std::isfinite(x[i])) return not_finite(t);
      const Vector3d q(x[0], x[1], x[2]), qd(x[3], x[4], x[5]);
      Vector3d m;
      if (!call_motor(t, q, qd, m)) return -1;
      const Vector3d qdd =
          held_forward_dynamics<N>(model, q, qd, joint_torques(model, m), opt.friction, held, reaction);
      if (!qdd.allFinite()) return not_finite(t);
      for (int j = 0; j < 3; ++j) {
        const bool h = held[j] != StopSide::none;
        xdot[j] = h ? 0.0 : qd(j);
        xdot[3 + j] = qdd(j);
      }
      rhs_not_finite = false;
      return 0;
    }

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
      if (detail::any_held(held)) {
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

    static int rhs_callback(sunrealtype t, N_Vector yv, N_Vector ydot, void* user) noexcept {
      return static_cast<Impl*>(user)->derivative(t, N_VGetArrayPointer(yv), N_VGetArrayPointer(ydot), nullptr);
    }

    static int root_callback(sunrealtype t, N_Vector yv, sunrealtype* g, void* user) noexcept {
      return static_cast<Impl*>(user)->root_values(t, N_VGetArrayPointer(yv), g);
    }

    static void error_callback(int code, const char* /*module*/, const char* function, char* msg,
                               void* user) noexcept {
      if (code >= 0) return;  // warnings (CV_WARNING) are not errors: ignored
      try {
        static_cast<Impl*>(user)->solver_message = std::string(function) + ": " + msg;
      } catch (...) {
      }
    }

    /// The analytic Jacobian: forward_dynamics_derivatives for the model, difference quotients for the control.
    int analytic_jacobian(double t, const double* x, double* J) noexcept {
      const Vector3d q(x[0], x[1], x[2]), qd(x[3], x[4], x[5]);
      Vector3d m;
      if (!call_motor(t, q, qd, m)) return -1;
      try {
        const Vector3d tau = joint_torques(model, m);
        const auto d = forward_dynamics_derivatives(model, q, qd, tau, opt.friction);
        Matrix3d tau_q, tau_qd;
        const auto tau_of = [this](double tt, const Vector3d& qq, const Vector3d& vv) -> Vector3d {
          return joint_torques(model, (*motor)(tt, qq, vv));
        };
        detail::control_difference_quotients(tau_of, t, q, qd, tau, tau_q, tau_qd);
        const Eigen::Matrix<double, 6, 6> Jx = detail::state_jacobian(d.d_dq, d.d_dqd, d.d_dthird, tau_q, tau_qd);
        if (!Jx.allFinite()) return 1;
        Eigen::Map<Eigen::Matrix<double, 6, 6>> out(J);  // SUNDenseMatrix: column-major, leading dimension 6
        out = Jx;
      } catch (...) {
        record_failure(Cause::motor_callback_threw, "the motor torque callback threw", std::current_exception(), t);
        return -1;
      }
      return 0;
    }

    static int jacobian_callback(sunrealtype t, N_Vector yv, N_Vector /*fy*/, SUNMatrix Jm, void* user,
                                 N_Vector /*tmp1*/, N_Vector /*tmp2*/, N_Vector /*tmp3*/) noexcept {
      return static_cast<Impl*>(user)->analytic_jacobian(t, N_VGetArrayPointer(yv), SUNDenseMatrix_Data(Jm));
    }

    // ---- the run --------------------------------------------------------------------------------------------------
    struct MotorScope {
      Impl& w;
      ~MotorScope() { w.motor = nullptr; }
    };

    void run(const detail::OutputTimes& times, const Vector3d& q0, const Vector3d& qd0,
             const MotorTorqueFunction& motor_fn, SimulationResult& out) {
      detail::require_finite_vector(q0, "q0");
      detail::require_finite_vector(qd0, "qd0");
      if (!motor_fn) throw ParameterError("motor", "is an empty function");
      for (int j = 0; j < 3; ++j) {
        const std::string f = "q0[" + std::to_string(j) + "]";
        if (q0(j) < opt.limits[j].lower)
          throw ParameterError(f, "is below limits[" + std::to_string(j) + "].lower (" +
                                      detail::format_number(q0(j)) + " < " +
                                      detail::format_number(opt.limits[j].lower) + ")");
        if (q0(j) > opt.limits[j].upper)
          throw ParameterError(f, "is above limits[" + std::to_string(j) + "].upper (" +
                                      detail::format_number(q0(j)) + " > " +
                                      detail::format_number(opt.limits[j].upper) + ")");
      }
      out.samples.clear();
      if (times.size() < 10000000) out.samples.reserve(times.size() + 1);
      out.limit_events.clear();
      out.stats = SimulationStats{};
      out.stopped_at_limit = false;

      motor = &motor_fn;
      MotorScope scope{*this};
      held = HeldJoints{};
      base = SimulationStats{};
      rhs_calls = root_calls = 0;
      failed = false;
      failure_reason.clear();
      failure_exception = nullptr;
      rhs_not_finite = false;
      solver_message.clear();
      segment_live = false;

      double t = times[0];
      Vector6 x;
      x << q0, qd0;
      good_t = t;
      good_x = x;
      emit(t, x, out);
      const int s = initial_contacts(t, x, out);
      if (s < 0) fail_callback(out);
      if (s > 0) return stop_at(t, x, out);
      if (detail::is_cvode(opt.integrator))
        run_cvode(times, t, x, out);
      else
        run_fixed(times, t, x, out);
    }

    // ---- CVODE ----------------------------------------------------------------------------------------------------
    void reinit(double t, const Vector6& x, double t_stop) {
      void* m = mem.get();
      std::copy(x.data(), x.data() + 6, N_VGetArrayPointer(y.get()));
      detail::sun::check(CVodeReInit(m, t, y.get()), "CVodeReInit");
      detail::sun::check(CVodeSetStopTime(m, t_stop), "CVodeSetStopTime");
      if (lmm == CV_BDF)
        detail::sun::check(CVodeSetJacFn(m, use_analytic_jacobian() ? &Impl::jacobian_callback : nullptr),
                        "CVodeSetJacFn");
      segment_live = false;
    }

    /// Adds CVODE's counters of the current segment to base (they restart with the next CVodeReInit).
    void harvest() {
      if (!segment_live || !mem) return;
      base = stats_now();
      base.rhs_evaluations = base.root_evaluations = 0;
      segment_live = false;
    }

    SimulationStats stats_now() const {
      SimulationStats s = base;
      if (segment_live && mem) {
        void* m = mem.get();
        long v = 0, w = 0;
        if (CVodeGetNumSteps(m, &v) == CV_SUCCESS) s.steps += v;
        if (CVodeGetNumErrTestFails(m, &v) == CV_SUCCESS) s.error_test_failures += v;
        if (CVodeGetNonlinSolvStats(m, &v, &w) == CV_SUCCESS) {
          s.nonlinear_iterations += v;
          s.nonlinear_convergence_failures += w;
        }
        if (lmm == CV_BDF && CVodeGetNumJacEvals(m, &v) == CV_SUCCESS) s.jacobian_evaluations += v;
      }
      s.rhs_evaluations = rhs_calls;
      s.root_evaluations = root_calls;
      return s;
    }

    void run_cvode(const detail::OutputTimes& times, double t, Vector6 x, SimulationResult& out) {
      const double t_last = times.back();
      std::size_t k = 1;
      reinit(t, x, t_last);
      void* m = mem.get();
      for (;;) {
        sunrealtype tret = t;
        const int flag = CVode(m, t_last, y.get(), &tret, CV_ONE_STEP);
        segment_live = true;
        if (flag < 0) fail_cvode(flag, out);
        // A callback failure CVODE recovered from (the fixed-point solver retries a failed right-hand side with a
        // smaller step) still ends the run, at the last good state before this call.
        if (failed) fail_callback(out);
        const Vector6 xr = Eigen::Map<const Vector6>(N_VGetArrayPointer(y.get()));
        while (k < times.size() && times[k] <= tret) {
          const double tk = times[k];
          if (tk == tret) {
            emit(tk, xr, out);
          } else {
            const int f = CVodeGetDky(m, tk, 0, dky.get());
            if (f < 0) fail_cvode(f, out);
            emit(tk, Eigen::Map<const Vector6>(N_VGetArrayPointer(dky.get())), out);
          }
          ++k;
        }
        x = xr;
        t = tret;
        RootMask hit{};
        bool any = false;
        if (flag == CV_ROOT_RETURN) {
          detail::sun::check(CVodeGetRootInfo(m, rootsfound.data()), "CVodeGetRootInfo");
          for (int i = 0; i < nroots; ++i) any |= (hit[i] = rootsfound[i] != 0);
        } else {
          good_t = t;
          good_x = x;
          call_step_callback(t, x, out);
          any = penetrations(x, hit);
        }
        if (any) {
          const int s = handle_hits(t, x, hit, out);
          if (s < 0) fail_callback(out);
          if (s > 0) return stop_at(t, x, out);
          if (t < t_last) {
            harvest();
            reinit(t, x, t_last);
            ++base.restarts;
            good_t = t;
            good_x = x;
            continue;
          }
        }
        if (flag == CV_TSTOP_RETURN || t >= t_last) return finish(t_last, x, out);
        long nst = 0;
        CVodeGetNumSteps(m, &nst);
        if (base.steps + nst >= opt.max_steps)
          fail(Cause::too_much_work, detail::sun::flag_name(CV_TOO_MUCH_WORK),
               "max_steps = " + std::to_string(opt.max_steps) + " steps taken before reaching the end time " +
                   detail::format_number(t_last),
               out);
      }
    }

    // ---- fixed-step integrators -----------------------------------------------------------------------------------
    int fixed_step(double t, const Vector6& x, double h, Vector6& out) noexcept {
      ++base.steps;
      const auto f = [this](double tt, const Vector6& xx, Vector6& xd) {
        return derivative(tt, xx.data(), xd.data(), nullptr);
      };
      const int s = opt.integrator == Integrator::rk4 ? rk4_step(f, t, x, h, out)
                                                      : semi_implicit_euler_step(f, t, x, h, out);
      if (s == 0 && !out.allFinite()) return not_finite(t + h);
      return s;
    }

    int roots_at(double t, const Vector6& x, RootValues& g) noexcept {
      return nroots > 0 ? root_values(t, x.data(), g.data()) : 0;
    }

    static bool crossed(const RootValues& g0, const RootValues& g1, int n, RootMask* hit) {
      bool any = false;
      for (int i = 0; i < n; ++i) {
        const bool c = g0[i] > 0 && g1[i] <= 0;
        if (hit != nullptr) (*hit)[i] = c;
        any |= c;
      }
      return any;
    }

    void run_fixed(const detail::OutputTimes& times, double t, Vector6 x, SimulationResult& out) {
      const double h = opt.fixed_step;
      std::size_t k = 1;
      RootValues g0{}, g1{}, gm{};
      if (roots_at(t, x, g0) != 0) fail_fixed(out);
      double grid0 = t;  // steps of h from here; restarts at every sample and event
      long n = 0;
      while (k < times.size()) {
        const double target = times[k];
        double t1 = grid0 + static_cast<double>(n + 1) * h;
        if (t1 >= target - 1e-6 * h) t1 = target;  // the last step before a sample lands on it
        Vector6 x1;
        if (fixed_step(t, x, t1 - t, x1) != 0) fail_fixed(out);
        if (roots_at(t1, x1, g1) != 0) fail_fixed(out);
        RootMask hit{};
        bool any = false;
        double te = t1;
        if (crossed(g0, g1, nroots, nullptr)) {
          // Bisection of the step length: re-step from (t, x) until the first crossing is bracketed to
          // event_time_tolerance; the event is at the right end of the bracket (g <= 0 there).
          double lo = 0, hi = t1 - t;
          while (hi - lo > opt.event_time_tolerance) {
            const double mid = 0.5 * (lo + hi);
            Vector6 xm;
            if (fixed_step(t, x, mid, xm) != 0 || roots_at(t + mid, xm, gm) != 0) fail_fixed(out);
            if (crossed(g0, gm, nroots, nullptr)) {
              hi = mid;
              x1 = xm;
              g1 = gm;
            } else {
              lo = mid;
            }
          }
          if (hi < t1 - t) te = t + hi;
          any = crossed(g0, g1, nroots, &hit);
        } else {
          good_t = t1;
          good_x = x1;
          call_step_callback(t1, x1, out);
          any = penetrations(x1, hit);
          ++n;
        }
        t = te;
        x = x1;
        if (k < times.size() && times[k] <= t) {  // only when the step ended on the sample time
          emit(times[k], x, out);
          ++k;
          grid0 = t;
          n = 0;
        }
        if (any) {
          const int s = handle_hits(t, x, hit, out);
          if (s < 0) fail_callback(out);
          if (s > 0) return stop_at(t, x, out);
          ++base.restarts;
          grid0 = t;
          n = 0;
          good_t = t;
          good_x = x;
          if (roots_at(t, x, g1) != 0) fail_fixed(out);
        }
        g0 = g1;
        if (k < times.size() && base.steps >= opt.max_steps)
          fail(Cause::too_much_work, "RPR_TOO_MUCH_WORK",
               "max_steps = " + std::to_string(opt.max_steps) + " steps taken before reaching the end time " +
                   detail::format_number(times.back()),
               out);
      }
      finish(times.back(), x, out);
    }

    // ---- end stops ------------------------------------------------------------------------------------------------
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

    /// The impact of joint j on its stop (end_stops.hpp); a joint left slower than rest_velocity is stopped
    /// (plastic impact) and rests against the stop if the stop has to push to hold it.
    bool apply_impact(double t, Vector6& x, int j, StopSide side) {
      const Vector3d q = x.template head<3>(), qd = x.template tail<3>();
      Vector3d after = impact_velocity<N>(model, q, qd, j, opt.restitution, held);
      if (std::abs(after(j)) <= opt.rest_velocity) {
        after = impact_velocity<N>(model, q, qd, j, 0.0, held);
        HeldJoints trial = held;
        trial[j] = side;
        Vector3d m, r;
        if (!call_motor(t, q, after, m)) return false;
        held_forward_dynamics<N>(model, q, after, joint_torques(model, m), opt.friction, trial, &r);
        const double push = side == StopSide::lower ? r(j) : -r(j);
        if (push > 0) held[j] = side;
      }
      x.template tail<3>() = after;
      return true;
    }

    // ---- output and failure ---------------------------------------------------------------------------------------
    void emit(double t, const Vector6& x, SimulationResult& out) {
      const Vector3d q = x.template head<3>(), qd = x.template tail<3>();
      Vector3d m;
      if (!call_motor(t, q, qd, m)) fail_callback(out);
      out.samples.push_back(Sample{t, q, qd, m});
    }

    void call_step_callback(double t, const Vector6& x, SimulationResult& out) {
      if (!step_cb) return;
      try {
        step_cb(t, x.template head<3>(), x.template tail<3>());
      } catch (...) {
        record_failure(Cause::step_callback_threw, "the step callback threw", std::current_exception(), t);
        fail_callback(out);
      }
    }

    void finish(double t, const Vector6& x, SimulationResult& out) {
      harvest();
      out.t = t;
      out.q = x.template head<3>();
      out.qd = x.template tail<3>();
      out.stats = stats_now();
    }

    void stop_at(double t, const Vector6& x, SimulationResult& out) {
      out.stopped_at_limit = true;
      if (out.samples.empty() || out.samples.back().t != t) emit(t, x, out);
      finish(t, x, out);
    }

    [[noreturn]] void fail(Cause cause, const std::string& flag, const std::string& reason, SimulationResult& out) {
      harvest();
      out.t = good_t;
      out.q = good_x.template head<3>();
      out.qd = good_x.template tail<3>();
      out.stats = stats_now();
      throw SimulationError(cause, flag, reason, good_t, out.q, out.qd, out, failure_exception);
    }

    static const char* rpr_flag(Cause c) {
      switch (c) {
        case Cause::motor_callback_threw: return "RPR_MOTOR_CALLBACK_THREW";
        case Cause::motor_callback_non_finite: return "RPR_MOTOR_CALLBACK_NON_FINITE";
        case Cause::step_callback_threw: return "RPR_STEP_CALLBACK_THREW";
        case Cause::non_finite_state: return "RPR_NON_FINITE_STATE";
        case Cause::too_much_work: return "RPR_TOO_MUCH_WORK";
        case Cause::solver: break;
      }
      return "RPR_SOLVER_FAILURE";
    }

    /// A callback failed outside CVODE's own calls (samples, impacts, step callback) or in a fixed-step run.
    [[noreturn]] void fail_callback(SimulationResult& out) { fail(failure_cause, rpr_flag(failure_cause), failure_reason, out); }

    [[noreturn]] void fail_fixed(SimulationResult& out) {
      if (failed) fail_callback(out);
      fail(Cause::non_finite_state, rpr_flag(Cause::non_finite_state),
           "the state or the accelerations became non-finite at t = " + detail::format_number(rhs_not_finite_t) +
               " (fixed_step too large for the dynamics?)",
           out);
    }

    [[noreturn]] void fail_cvode(int flag, SimulationResult& out) {
      const std::string name = detail::sun::flag_name(flag);
      if (failed) fail(failure_cause, name, failure_reason, out);
      std::string reason = solver_message.empty() ? "CVODE failed" : solver_message;
      if (rhs_not_finite)
        reason += " (the right-hand side was not finite at t = " + detail::format_number(rhs_not_finite_t) + ")";
      fail(Cause::solver, name, reason, out);
    }
  };

  Impl& impl() {
    if (!impl_) throw Error("rpr::Simulator: used after being moved from");
    return *impl_;
  }
  const Impl& impl() const {
    if (!impl_) throw Error("rpr::Simulator: used after being moved from");
    return *impl_;
  }

  std::unique_ptr<Impl> impl_;
};

}  // namespace rpr
