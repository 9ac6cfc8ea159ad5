/// \file spline.hpp
/// \brief Interpolation of sampled signals: the not-a-knot cubic spline (derivatives of a positions-only trajectory),
/// quintic Hermite interpolation (a reference given with velocities and accelerations), and linear interpolation.
#pragma once

#include <algorithm>
#include <cassert>
#include <stdexcept>
#include <vector>

namespace rpr_tool {

/// \brief Value, first and second derivative of an interpolant at one time.
struct Point {
  double y = 0, yd = 0, ydd = 0;
};

/// \brief Index i of the interval [t_i, t_{i+1}] holding \p x (clamped to the first and last interval).
inline std::size_t find_interval(const std::vector<double>& t, double x) {
  assert(t.size() >= 2);
  const auto it = std::upper_bound(t.begin(), t.end(), x);
  const std::size_t k = static_cast<std::size_t>(it - t.begin());
  return k == 0 ? 0 : std::min(k - 1, t.size() - 2);
}

/// \brief The not-a-knot cubic spline through (t_i, y_i), strictly increasing t, at least 2 points.
///
/// Piecewise cubic, twice continuously differentiable; the not-a-knot end conditions (third derivative continuous at
/// t_1 and t_{n-2}) make the first two and the last two pieces one cubic each, so a cubic polynomial is reproduced
/// exactly, with its derivatives. With 3 points it is the parabola through them, with 2 the straight line.
/// The slopes solve a tridiagonal system (the formulation of de Boor, "A Practical Guide to Splines", and MATLAB's
/// spline), evaluated analytically on each piece from its cubic Hermite form.
class CubicSpline {
 public:
  CubicSpline() = default;
  CubicSpline(std::vector<double> t, std::vector<double> y) : t_(std::move(t)), y_(std::move(y)) {
    const std::size_t n = t_.size();
    if (n < 2 || y_.size() != n) throw std::invalid_argument("CubicSpline: need at least 2 points, as many t as y");
    for (std::size_t i = 0; i + 1 < n; ++i)
      if (!(t_[i + 1] > t_[i])) throw std::invalid_argument("CubicSpline: t must increase strictly");
    s_.assign(n, 0.0);
    std::vector<double> h(n - 1), d(n - 1);
    for (std::size_t i = 0; i + 1 < n; ++i) {
      h[i] = t_[i + 1] - t_[i];
      d[i] = (y_[i + 1] - y_[i]) / h[i];
    }
    if (n == 2) {
      s_[0] = s_[1] = d[0];
      return;
    }
    if (n == 3) {  // the parabola through the three points
      const double c = (d[1] - d[0]) / (h[0] + h[1]);  // y = y0 + d0 (x-t0) + c (x-t0)(x-t1)
      s_[0] = d[0] - c * h[0];
      s_[1] = d[0] + c * h[0];
      s_[2] = d[0] + c * (2 * (t_[2] - t_[0]) - h[0]);
      return;
    }
    // Tridiagonal system sub[i] s[i-1] + diag[i] s[i] + sup[i] s[i+1] = rhs[i].
    std::vector<double> sub(n, 0.0), diag(n, 0.0), sup(n, 0.0), rhs(n, 0.0);
    for (std::size_t i = 1; i + 1 < n; ++i) {
      sub[i] = h[i];
      diag[i] = 2 * (h[i - 1] + h[i]);
      sup[i] = h[i - 1];
      rhs[i] = 3 * (h[i] * d[i - 1] + h[i - 1] * d[i]);
    }
    const double x31 = h[0] + h[1];
    diag[0] = h[1];
    sup[0] = x31;
    rhs[0] = ((h[0] + 2 * x31) * h[1] * d[0] + h[0] * h[0] * d[1]) / x31;
    const std::size_t m = n - 1;
    const double xn = h[m - 1] + h[m - 2];
    sub[m] = xn;
    diag[m] = h[m - 2];
    rhs[m] = (h[m - 1] * h[m - 1] * d[m - 2] + (2 * xn + h[m - 1]) * h[m - 2] * d[m - 1]) / xn;
    // Thomas algorithm.
    for (std::size_t i = 1; i < n; ++i) {
      const double w = sub[i] / diag[i - 1];
      diag[i] -= w * sup[i - 1];
      rhs[i] -= w * rhs[i - 1];
    }
    s_[m] = rhs[m] / diag[m];
    for (std::size_t i = m; i-- > 0;) s_[i] = (rhs[i] - sup[i] * s_[i + 1]) / diag[i];
  }

  /// Value and derivatives at \p x; outside [t_0, t_n-1] the end pieces are extended (callers clamp if they want).
  Point operator()(double x) const { return eval(find_interval(t_, x), x); }

  /// Value and derivatives at the knot \p i (the second derivative from the piece on its right; the last from the
  /// left: the spline is C2, both agree up to rounding).
  Point at_knot(std::size_t i) const { return eval(std::min(i, t_.size() - 2), t_[i]); }

  const std::vector<double>& knots() const { return t_; }

 private:
  Point eval(std::size_t i, double x) const {
    const double h = t_[i + 1] - t_[i];
    const double d = (y_[i + 1] - y_[i]) / h;
    const double u = x - t_[i];
    // y = y_i + s_i u + c2 u^2 + c3 u^3
    const double c2 = (3 * d - 2 * s_[i] - s_[i + 1]) / h;
    const double c3 = (s_[i] + s_[i + 1] - 2 * d) / (h * h);
    return {y_[i] + u * (s_[i] + u * (c2 + u * c3)), s_[i] + u * (2 * c2 + 3 * c3 * u), 2 * c2 + 6 * c3 * u};
  }

  std::vector<double> t_, y_, s_;
};

/// \brief Quintic Hermite interpolation: on each interval the quintic that matches value, first and second derivative
/// at both ends. Twice continuously differentiable; reproduces any quintic polynomial exactly.
class QuinticHermite {
 public:
  QuinticHermite() = default;
  QuinticHermite(std::vector<double> t, std::vector<double> y, std::vector<double> yd, std::vector<double> ydd)
      : t_(std::move(t)), y_(std::move(y)), yd_(std::move(yd)), ydd_(std::move(ydd)) {
    if (t_.size() < 2 || y_.size() != t_.size() || yd_.size() != t_.size() || ydd_.size() != t_.size())
      throw std::invalid_argument("QuinticHermite: need at least 2 points and as many values as times");
  }

  Point operator()(double x) const {
    const std::size_t i = find_interval(t_, x);
    const double h = t_[i + 1] - t_[i];
    const double u = x - t_[i];
    // y = a0 + a1 u + a2 u^2 + a3 u^3 + a4 u^4 + a5 u^5 with the end conditions at u = 0 and u = h.
    const double a0 = y_[i], a1 = yd_[i], a2 = ydd_[i] / 2;
    const double dy = y_[i + 1] - a0 - a1 * h - a2 * h * h;  // what a3 h^3 + a4 h^4 + a5 h^5 must give
    const double dv = yd_[i + 1] - a1 - 2 * a2 * h;          // 3 a3 h^2 + 4 a4 h^3 + 5 a5 h^4
    const double da = ydd_[i + 1] - 2 * a2;                  // 6 a3 h + 12 a4 h^2 + 20 a5 h^3
    const double h2 = h * h, h3 = h2 * h;
    const double a3 = (10 * dy - 4 * dv * h + da * h2 / 2) / h3;
    const double a4 = (-15 * dy + 7 * dv * h - da * h2) / (h3 * h);
    const double a5 = (6 * dy - 3 * dv * h + da * h2 / 2) / (h3 * h2);
    return {a0 + u * (a1 + u * (a2 + u * (a3 + u * (a4 + u * a5)))),
            a1 + u * (2 * a2 + u * (3 * a3 + u * (4 * a4 + u * 5 * a5))),
            2 * a2 + u * (6 * a3 + u * (12 * a4 + u * 20 * a5))};
  }

 private:
  std::vector<double> t_, y_, yd_, ydd_;
};

/// \brief Piecewise-linear interpolation of (t_i, y_i), held constant outside [t_0, t_n-1]; one point: constant.
inline double interpolate_linear(const std::vector<double>& t, const std::vector<double>& y, double x) {
  if (t.size() == 1 || x <= t.front()) return y.front();
  if (x >= t.back()) return y.back();
  const std::size_t i = find_interval(t, x);
  const double w = (x - t[i]) / (t[i + 1] - t[i]);
  return (1 - w) * y[i] + w * y[i + 1];
}

}  // namespace rpr_tool
