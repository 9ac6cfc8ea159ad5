/// \file simulator.hpp
/// \brief Forward-dynamics simulation of a manipulator on SUNDIALS CVODE (BDF or Adams) or a fixed-step integrator
/// (RK4, semi-implicit Euler), with joint end stops: rpr::Simulator and its CVODE driver (docs/simulation.md).
///
/// Link the CMake target rpr::simulation (rpr::rpr plus SUNDIALS' cvode, nvecserial, sunmatrixdense,
/// sunlinsoldense). The state, the right-hand side, the end stops, the samples and the errors are the simulation
/// core's (rpr/simulation/core.hpp); the fixed-step integrators are FixedStepSimulator's driver
/// (rpr/simulation/fixed_step_simulator.hpp), so both simulators give the same results for them.
///
/// Jacobian (BDF): A + B du/dx, A and B of the model's linearization (rpr/algorithm/linearization.hpp, on
/// forward_dynamics_derivatives), du/dx by difference quotients of the motor-torque function; while a joint rests
/// against a stop, or with SimulationOptions::analytic_jacobian = false, CVODE's dense difference quotients.
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <string>

#include "rpr/core/types.hpp"
#include "rpr/simulation/basic_simulator.hpp"
#include "rpr/simulation/core.hpp"
#include "rpr/simulation/cvode/handles.hpp"
#include "rpr/simulation/fixed_step_simulator.hpp"
#include "rpr/simulation/options.hpp"
#include "rpr/simulation/result.hpp"

namespace rpr {

/// \brief Integrates the forward dynamics of a manipulator of type \p ModelT (rpr::Model<double, N>, N = 1, 2, 3)
/// from an initial state under a motor-torque function, with joint end stops, on any Integrator: CVODE BDF or Adams,
/// or the fixed-step rk4 and semi_implicit_euler (with the results of FixedStepSimulator).
///
/// The state is \f$x = (q, \dot q)\f$ and the right-hand side
/// \f[ \dot x = \begin{bmatrix} \dot q \\ \ddot q \end{bmatrix},\qquad
///     \ddot q = M(q)^{-1}\left(n \circ M_D(t, q, \dot q) - C(q,\dot q)\dot q - G(q) - F(\dot q)\right) \f]
/// with the motor torques \f$M_D\f$ from a MotorTorqueFunction and the friction F of SimulationOptions::friction.
///
/// One Simulator owns its SUNDIALS objects (context, vectors, dense matrix and linear solver or fixed-point solver,
/// CVODE memory), created once by the constructor or set_options(); every run() and start() restarts them with
/// CVodeReInit, a step() goes on where the last one ended, and nothing is allocated per step or per right-hand-side
/// evaluation. The interface is BasicSimulator's: run(), start(), step(), time(), q(), qd(), limit_events(), stats(),
/// options(), set_options(), model(), set_model(), set_step_callback().
template <class ModelT> class Simulator : public BasicSimulator<detail::CvodeEngine<ModelT>> {
 public:
  using BasicSimulator<detail::CvodeEngine<ModelT>>::BasicSimulator;

  /// \brief Whether CVODE BDF gets the analytic Jacobian of the right-hand side (forward_dynamics_derivatives plus
  /// difference quotients of the control) where SimulationOptions::analytic_jacobian asks for it: always.
  static constexpr bool analytic_jacobian_available() { return true; }
};

namespace detail {

/// \brief The engine of Simulator: the simulation core, its SUNDIALS objects and the CVODE driver; the explicit
/// integrators go to integrate_explicit() and step_explicit(). Everything the C callbacks reach, at a stable address (CVODE's user
/// data).
template <class ModelT> class CvodeEngine : public SimulationCore<ModelT> {
 public:
  using Core = SimulationCore<ModelT>;
  using Core::base;
  using Core::failed;
  using Core::failure_cause;
  using Core::failure_reason;
  using Core::good_t;
  using Core::good_x;
  using Core::held;
  using Core::nroots;
  using Core::opt;
  using Core::rhs_not_finite;
  using Core::rhs_not_finite_t;
  using typename Core::Cause;
  using typename Core::RootMask;
  using typename Core::Vector6;

  static constexpr const char* simulator_name = "rpr::Simulator";

  /// SimulationOptions{}: CVODE BDF.
  static SimulationOptions default_options() { return SimulationOptions{}; }

  CvodeEngine(const ModelT& m, const SimulationOptions& o) : Core(m) { set_options(o); }

  /// Validates and applies \p o; builds the CVODE memory for a CVODE integrator if the method changed.
  void set_options(const SimulationOptions& o) {
    rpr::validate(o);
    this->apply_options(o);
    if (is_cvode(opt.integrator)) {
      const int wanted = opt.integrator == Integrator::cvode_bdf ? CV_BDF : CV_ADAMS;
      if (!mem || lmm != wanted) build_cvode(wanted);
      configure_cvode();
    }
  }

  void run(const OutputTimes& times, const Vector3d& q0, const Vector3d& qd0, const MotorTorqueFunction& motor_fn,
           SimulationResult& out) {
    solver_message.clear();
    segment_live = false;
    this->simulate(times, q0, qd0, motor_fn, out,
                   [this](const OutputTimes& ts, double t, const Vector6& x, SimulationResult& r) {
                     if (is_cvode(opt.integrator))
                       run_cvode(ts, t, x, r);
                     else
                       integrate_explicit(*this, ts, t, x, r);
                   });
  }

  void start(double t0, const Vector3d& q0, const Vector3d& qd0) {
    solver_message.clear();
    segment_live = false;
    this->start_stepping(t0, q0, qd0);
    cvode_fresh = cvode_stale = false;
  }

  StepStatus step(double dt, const Vector3d& motor_torques) {
    return this->step_stepping(dt, motor_torques, [this](double& t, Vector6& x, double target, bool restart) {
      if (!is_cvode(opt.integrator)) return step_explicit(*this, t, x, target);
      return step_cvode(t, x, target, restart);
    });
  }

  /// Adds CVODE's counters of the current segment to base (they restart with the next CVodeReInit).
  void fold_solver_counters() override {
    if (!segment_live || !mem) return;
    base = this->stats();
    base.rhs_evaluations = base.root_evaluations = 0;
    segment_live = false;
  }

  void add_solver_counters(SimulationStats& s) const override {
    if (!segment_live || !mem) return;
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

 private:
  // ---- SUNDIALS, in order of construction (destroyed in reverse: CVODE memory first, context last) -------------
  sun::Context ctx;
  sun::Vector y, abstol, dky;
  sun::Matrix A;
  sun::LinearSolver ls;
  sun::NonlinearSolver nls;
  sun::CvodeMemory mem;
  int lmm = 0;                // CV_BDF or CV_ADAMS once built
  int cvode_nroots = 0;       // root functions registered with CVodeRootInit
  bool segment_live = false;  // CVODE's counters belong to the current segment and are not yet in base
  std::array<int, 6> rootsfound{};
  std::array<int, 6> rootdir{};
  std::string solver_message;  // CVODE's last error message
  bool cvode_fresh = false;    // stepping: CVODE holds the state reached by the last period
  bool cvode_stale = false;    // an event at the end of an interval changed the state after CVODE's last step

  // ---- options --------------------------------------------------------------------------------------------------
  void build_cvode(int method) {
    mem.reset();
    nls.reset();
    ls.reset();
    A.reset();
    lmm = 0;
    cvode_nroots = 0;
    if (!ctx) {
      ctx = sun::make_context();
      y = sun::make_vector(6, ctx.get());
      abstol = sun::make_vector(6, ctx.get());
      dky = sun::make_vector(6, ctx.get());
    }
    mem = sun::make_cvode(method, ctx.get());
    void* m = mem.get();
    N_VConst(0.0, y.get());
    sun::check(CVodeInit(m, &CvodeEngine::rhs_callback, 0.0, y.get()), "CVodeInit");
    sun::check(CVodeSetUserData(m, this), "CVodeSetUserData");
    sun::check(CVodeSetErrHandlerFn(m, &CvodeEngine::error_callback, this), "CVodeSetErrHandlerFn");
    if (method == CV_BDF) {
      A = sun::make_dense_matrix(6, ctx.get());
      ls = sun::make_dense_linear_solver(y.get(), A.get(), ctx.get());
      sun::check(CVodeSetLinearSolver(m, ls.get(), A.get()), "CVodeSetLinearSolver");
    } else {
      nls = sun::make_fixed_point_solver(y.get(), ctx.get());
      sun::check(CVodeSetNonlinearSolver(m, nls.get()), "CVodeSetNonlinearSolver");
    }
    lmm = method;
  }

  void configure_cvode() {
    void* m = mem.get();
    double* a = N_VGetArrayPointer(abstol.get());
    for (int i = 0; i < 6; ++i) a[i] = opt.atol(i);
    sun::check(CVodeSVtolerances(m, opt.rtol, abstol.get()), "CVodeSVtolerances");
    sun::check(CVodeSetMaxNumSteps(m, opt.max_steps), "CVodeSetMaxNumSteps");
    sun::check(CVodeSetInitStep(m, opt.initial_step), "CVodeSetInitStep");
    sun::check(CVodeSetMaxStep(m, opt.max_step), "CVodeSetMaxStep");
    if (nroots != cvode_nroots) {
      sun::check(CVodeRootInit(m, nroots, nroots > 0 ? &CvodeEngine::root_callback : nullptr), "CVodeRootInit");
      cvode_nroots = nroots;
    }
    if (nroots > 0) {
      rootdir.fill(-1);  // only a decreasing g: reaching a stop, or the stop's push dropping to zero
      sun::check(CVodeSetRootDirection(m, rootdir.data()), "CVodeSetRootDirection");
      sun::check(CVodeSetNoInactiveRootWarn(m), "CVodeSetNoInactiveRootWarn");
    }
  }

  bool use_analytic_jacobian() const { return opt.analytic_jacobian && !any_held(held); }

  // ---- C callbacks ----------------------------------------------------------------------------------------------
  static int rhs_callback(sunrealtype t, N_Vector yv, N_Vector ydot, void* user) noexcept {
    return static_cast<CvodeEngine*>(user)->derivative(t, N_VGetArrayPointer(yv), N_VGetArrayPointer(ydot), nullptr);
  }

  static int root_callback(sunrealtype t, N_Vector yv, sunrealtype* g, void* user) noexcept {
    return static_cast<CvodeEngine*>(user)->root_values(t, N_VGetArrayPointer(yv), g);
  }

  static void error_callback(int code, const char* /*module*/, const char* function, char* msg, void* user) noexcept {
    if (code >= 0) return;  // warnings (CV_WARNING) are not errors: ignored
    try {
      static_cast<CvodeEngine*>(user)->solver_message = std::string(function) + ": " + msg;
    } catch (...) {
    }
  }

  /// SUNDenseMatrix: column-major, leading dimension 6, as analytic_jacobian() writes it.
  static int jacobian_callback(sunrealtype t, N_Vector yv, N_Vector /*fy*/, SUNMatrix Jm, void* user, N_Vector /*tmp1*/,
                               N_Vector /*tmp2*/, N_Vector /*tmp3*/) noexcept {
    return static_cast<CvodeEngine*>(user)->analytic_jacobian(t, N_VGetArrayPointer(yv), SUNDenseMatrix_Data(Jm));
  }

  // ---- the CVODE driver -----------------------------------------------------------------------------------------
  void reinit(double t, const Vector6& x, double t_stop) {
    void* m = mem.get();
    std::copy(x.data(), x.data() + 6, N_VGetArrayPointer(y.get()));
    sun::check(CVodeReInit(m, t, y.get()), "CVodeReInit");
    sun::check(CVodeSetStopTime(m, t_stop), "CVodeSetStopTime");
    if (lmm == CV_BDF)
      sun::check(CVodeSetJacFn(m, use_analytic_jacobian() ? &CvodeEngine::jacobian_callback : nullptr),
                 "CVodeSetJacFn");
    segment_live = false;
  }

  /// One CVODE step at a time (CV_ONE_STEP) to the last output time: samples by CVodeGetDky, end-stop events by
  /// CVODE's root finder (and penetrations found after a step), a CVodeReInit after every event.
  void run_cvode(const OutputTimes& times, double t, Vector6 x, SimulationResult& out) {
    const double t_last = times.back();
    std::size_t k = 1;
    reinit(t, x, t_last);
    void* m = mem.get();
    const auto sample = [&](double tret, const Vector6& xr) {
      while (k < times.size() && times[k] <= tret) {
        const double tk = times[k];
        if (tk == tret) {
          this->emit(tk, xr, out);
        } else {
          const int f = CVodeGetDky(m, tk, 0, dky.get());
          if (f < 0) fail_cvode(f, out);
          this->emit(tk, Eigen::Map<const Vector6>(N_VGetArrayPointer(dky.get())), out);
        }
        ++k;
      }
    };
    if (advance_cvode(t, x, t_last, out, sample)) return this->stop_at(t, x, out);
    this->finish(t_last, x, out);
  }

  /// One period of sampled control with CVODE: from (t, x) to \p target. CVODE goes on from where the last period
  /// left it, with \p target as its new stop time; it starts again (CVodeReInit) only after an event changed the
  /// state or the held joints (\p restart, or an event at the end of the last period), and at the first period.
  /// \return true if the run stopped at a limit ((t, x): the hit).
  bool step_cvode(double& t, Vector6& x, double target, bool restart) {
    const bool continued = cvode_fresh && !restart;
    if (!continued) {
      if (cvode_fresh) {
        fold_solver_counters();
        ++base.restarts;
      }
      reinit(t, x, target);
      cvode_fresh = true;
    } else {
      sun::check(CVodeSetStopTime(mem.get(), target), "CVodeSetStopTime");
    }
    cvode_stale = false;
    const bool stopped = advance_cvode(
        t, x, target, this->stepped, [](double, const Vector6&) {}, continued);
    if (cvode_stale) {  // an event at the end of the period changed the state outside CVODE
      cvode_stale = false;
      cvode_fresh = false;
      if (!stopped) {
        fold_solver_counters();
        ++base.restarts;
      }
    }
    return stopped;
  }

  /// CVODE from its current state (t, x) to \p target, one step at a time (CV_ONE_STEP): \p sample(t, x) after every
  /// step, the end-stop events found by its root finder (and penetrations found after a step) handled with a
  /// CVodeReInit after each, or, for one at target, cvode_stale set. \return true if the run stopped at a limit
  /// ((t, x): the hit), false at target ((t, x): the state there).
  template <class Sample>
  bool advance_cvode(double& t, Vector6& x, double target, SimulationResult& out, Sample&& sample,
                     bool restart_on_first_failure = false) {
    void* m = mem.get();
    bool first = restart_on_first_failure;
    for (;;) {
      sunrealtype tret = t;
      const int flag = CVode(m, target, y.get(), &tret, CV_ONE_STEP);
      segment_live = true;
      if (flag < 0 && first && !failed && (flag == CV_ERR_FAILURE || flag == CV_CONV_FAILURE)) {
        // The motor torque jumped at the start of the period and CVODE's history (of the previous torque) could not
        // take the step: start again from (t, x).
        first = false;
        solver_message.clear();
        fold_solver_counters();
        reinit(t, x, target);
        ++base.restarts;
        continue;
      }
      first = false;
      if (flag < 0) fail_cvode(flag, out);
      // A callback failure CVODE recovered from (the fixed-point solver retries a failed right-hand side with a
      // smaller step) still ends the run, at the last good state before this call.
      if (failed) this->fail_callback(out);
      const Vector6 xr = Eigen::Map<const Vector6>(N_VGetArrayPointer(y.get()));
      sample(tret, xr);
      x = xr;
      t = tret;
      RootMask hit{};
      bool any = false;
      if (flag == CV_ROOT_RETURN) {
        sun::check(CVodeGetRootInfo(m, rootsfound.data()), "CVodeGetRootInfo");
        for (int i = 0; i < nroots; ++i) any |= (hit[i] = rootsfound[i] != 0);
      } else {
        good_t = t;
        good_x = x;
        this->call_step_callback(t, x, out);
        any = this->penetrations(x, hit);
      }
      if (any) {
        const int s = this->handle_hits(t, x, hit, out);
        if (s < 0) this->fail_callback(out);
        if (s > 0) return true;
        if (t < target) {
          fold_solver_counters();
          reinit(t, x, target);
          ++base.restarts;
          good_t = t;
          good_x = x;
          continue;
        }
        cvode_stale = true;
      }
      if (flag == CV_TSTOP_RETURN || t >= target) {
        t = target;
        return false;
      }
      long nst = 0;
      CVodeGetNumSteps(m, &nst);
      if (base.steps + nst - this->steps_before >= opt.max_steps)
        this->fail_too_much_work(sun::flag_name(CV_TOO_MUCH_WORK), target, out);
    }
  }

  /// CVODE returned a failure \p flag: the callback's failure if one was recorded, else CVODE's message.
  [[noreturn]] void fail_cvode(int flag, SimulationResult& out) {
    const std::string name = sun::flag_name(flag);
    if (failed) this->fail(failure_cause, name, failure_reason, out);
    std::string reason = solver_message.empty() ? "CVODE failed" : solver_message;
    if (rhs_not_finite)
      reason += " (the right-hand side was not finite at t = " + format_number(rhs_not_finite_t) + ")";
    this->fail(Cause::solver, name, reason, out);
  }
};

}  // namespace detail
}  // namespace rpr
