/// \file fixed_step.hpp
/// \brief One step of the fixed-step integrators behind Integrator::rk4 and Integrator::semi_implicit_euler, on the
/// state x = (q, qd) of a manipulator (docs/simulation.md, "Fixed-step integrators").
///
/// Generic over the right-hand side: \p f is called as `int f(double t, const Vector6d& x, Vector6d& xdot)` and
/// returns 0 on success; any other value aborts the step and is returned. No allocation.
#pragma once

#include "rpr/core/types.hpp"

namespace rpr {

/// \brief One step of the classic fourth-order Runge-Kutta method.
///
/// \f[ k_1 = f(t, x),\; k_2 = f(t + \tfrac h2, x + \tfrac h2 k_1),\; k_3 = f(t + \tfrac h2, x + \tfrac h2 k_2),\;
///     k_4 = f(t + h, x + h k_3),\quad x^+ = x + \tfrac h6 (k_1 + 2k_2 + 2k_3 + k_4) \f]
/// \param f the right-hand side, x' = f(t, x).
/// \param t the time at the start of the step.
/// \param x the state at t.
/// \param h the step.
/// \param out receives the state at t + h (may not alias \p x).
/// \return 0, or the first non-zero value \p f returned.
template <typename F> int rk4_step(F&& f, double t, const Vector6d& x, double h, Vector6d& out) {
  Vector6d k1, k2, k3, k4;
  if (const int s = f(t, x, k1)) return s;
  out = x + (0.5 * h) * k1;
  if (const int s = f(t + 0.5 * h, out, k2)) return s;
  out = x + (0.5 * h) * k2;
  if (const int s = f(t + 0.5 * h, out, k3)) return s;
  out = x + h * k3;
  if (const int s = f(t + h, out, k4)) return s;
  out = x + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  return 0;
}

/// \brief One step of the semi-implicit (symplectic) Euler method: the velocity first, then the position with the
/// new velocity (first order; for a conservative arm the energy error stays bounded instead of drifting).
///
/// \f[ \dot q^+ = \dot q + h\,\ddot q(t, q, \dot q),\qquad q^+ = q + h\,\dot q^+ \f]
/// (Both updates are explicit; "semi-implicit" refers to the position using the updated velocity.)
/// \param f the right-hand side, x' = f(t, x) = (qd, qdd).
/// \param t the time at the start of the step.
/// \param x the state at t.
/// \param h the step.
/// \param out receives the state at t + h (may not alias \p x).
/// \return 0, or the value \p f returned.
template <typename F> int semi_implicit_euler_step(F&& f, double t, const Vector6d& x, double h, Vector6d& out) {
  Vector6d xdot;
  if (const int s = f(t, x, xdot)) return s;
  out.tail<3>() = x.tail<3>() + h * xdot.tail<3>();
  out.head<3>() = x.head<3>() + h * out.tail<3>();
  return 0;
}

}  // namespace rpr
