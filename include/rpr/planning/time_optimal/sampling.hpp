/// \file sampling.hpp
/// \brief The time-optimal motion (time_optimal_parameterization()) sampled in time: held (sample_time_optimal()) or
/// handed one sample at a time (for_each_time_optimal_sample()).
#pragma once

#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include "rpr/core/errors.hpp"
#include "rpr/core/format.hpp"
#include "rpr/core/types.hpp"
#include "rpr/planning/spline_path.hpp"
#include "rpr/planning/time_optimal/types.hpp"

namespace rpr {

/// \brief A sampled motion: times and joint positions, velocities and accelerations.
struct SampledMotion {
  std::vector<double> t;                ///< [s]
  std::vector<Vector3d> q, qd, qdd;     ///< joint positions, velocities, accelerations
};

/// \brief The motion of \p result sampled every \p dt from t = 0, the last sample at the duration.
///
/// On [t_i, t_{i+1}] the path acceleration is u_i, so with \f$ \tau = t - t_i \f$
/// \f[ s = s_i + \sqrt{x_i}\,\tau + u_i \tau^2 / 2, \quad \dot s = \sqrt{x_i} + u_i \tau, \quad
///     \dot q = q'(s)\,\dot s, \quad \ddot q = q'(s)\,u_i + q''(s)\,\dot s^2. \f]
/// \param result the time-optimal parameterisation.
/// \param path the path it was computed on.
/// \param dt the time step [s], > 0.
/// \return times, positions, velocities, accelerations.
/// \throws Error for a dt that is not finite and > 0, or that gives more than 10^8 samples.
template <typename Path>
SampledMotion sample_time_optimal(const TimeOptimalResult& result, const Path& path, double dt);

/// \brief The samples of sample_time_optimal() handed one at a time to \p f, in constant memory (computed, not held):
/// the same times and the same values.
/// \param result the time-optimal parameterisation.
/// \param path the path it was computed on.
/// \param dt the time step [s], > 0.
/// \param f called as f(double t, const Vector3d& q, const Vector3d& qd, const Vector3d& qdd) for each sample.
/// \throws Error for a dt that is not finite and > 0, or a result without its grid (fewer than two points, or x and t
///         not one per point).
template <typename Path, typename F>
void for_each_time_optimal_sample(const TimeOptimalResult& result, const Path& path, double dt, F&& f);

template <typename Path>
SampledMotion sample_time_optimal(const TimeOptimalResult& result, const Path& path, double dt) {
  if (!(dt > 0 && std::isfinite(dt))) throw Error("time-optimal motion: the sampling step dt must be finite and > 0");
  if (!(result.duration / dt <= 1e8))  // the samples are held: about 80 bytes each
    throw Error("time-optimal motion: dt = " + detail::format_number(dt) + " s gives more than 10^8 samples over " +
                detail::format_number(result.duration) + " s");
  SampledMotion m;
  const std::size_t count = static_cast<std::size_t>(std::floor(result.duration / dt * (1 - 1e-12))) + 2;
  m.t.reserve(count);
  m.q.reserve(count);
  m.qd.reserve(count);
  m.qdd.reserve(count);
  for_each_time_optimal_sample(result, path, dt,
                               [&m](double t, const Vector3d& q, const Vector3d& qd, const Vector3d& qdd) {
                                 m.t.push_back(t);
                                 m.q.push_back(q);
                                 m.qd.push_back(qd);
                                 m.qdd.push_back(qdd);
                               });
  return m;
}

template <typename Path, typename F>
void for_each_time_optimal_sample(const TimeOptimalResult& result, const Path& path, double dt, F&& f) {
  if (!(dt > 0 && std::isfinite(dt))) throw Error("time-optimal motion: the sampling step dt must be finite and > 0");
  const std::size_t K = result.s.size();
  if (K < 2 || result.x.size() != K || result.t.size() != K)
    throw Error("time-optimal motion: the result to sample has " + std::to_string(K) +
                " grid points (at least 2, with x and t for each)");
  const double T = result.duration;
  // The segment the sample is on: its control u, which joins the grid's x exactly, and sdot at its start.
  std::size_t i = 0;
  const auto control = [&result](std::size_t m) {
    return (result.x[m + 1] - result.x[m]) / (2 * (result.s[m + 1] - result.s[m]));
  };
  double u = control(0), v0 = std::sqrt(result.x[0]);
  for (std::size_t k = 0;; ++k) {
    double t = static_cast<double>(k) * dt;
    const bool last = t >= T * (1 - 1e-12);
    if (last) t = T;
    const std::size_t segment = i;
    while (i + 2 < K && t >= result.t[i + 1]) ++i;
    if (i != segment) {
      u = control(i);
      v0 = std::sqrt(result.x[i]);
    }
    const double tau = t - result.t[i];
    const double s = last ? result.s[K - 1]
                          : std::min(std::max(result.s[i] + v0 * tau + u * tau * tau / 2, result.s[i]),
                                     result.s[i + 1]);
    const double sdot = last ? std::sqrt(result.x[K - 1]) : std::max(0.0, v0 + u * tau);
    const PathPoint p = path.evaluate(s);
    const Vector3d qd = p.dq * sdot;
    const Vector3d qdd = p.dq * u + p.ddq * (sdot * sdot);
    f(t, p.q, qd, qdd);
    if (last) break;
  }
}

}  // namespace rpr
