/// \file spline_path.hpp
/// \brief Cubic splines: one signal through its knots (not-a-knot or clamped ends), and the joint path q(s),
/// s in [0, 1], through joint waypoints at s_i = i / (n - 1), with its first and second derivatives in s.
///
/// The not-a-knot ends are those of SciPy's `CubicSpline` by default (and so of toppra's `SplineInterpolator`): the
/// third derivative is continuous at the second and at the second-to-last knot, so that the first two and the last
/// two pieces are one cubic each; 3 knots give the parabola through them, 2 the straight line. Clamped ends give the
/// first derivatives at both ends.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "rpr/core/errors.hpp"
#include "rpr/core/format.hpp"
#include "rpr/core/types.hpp"

namespace rpr {

/// \brief Value, first and second derivative of an interpolant at one abscissa.
struct SplinePoint {
  double y = 0;    ///< value
  double yd = 0;   ///< first derivative
  double ydd = 0;  ///< second derivative
};

/// \brief How the ends of a cubic spline are closed.
enum class SplineEnds {
  not_a_knot,  ///< third derivative continuous at the second and the second-to-last knot (SciPy's default)
  clamped,     ///< the first derivatives at both ends are given
};

/// \brief The cubic spline through (t_i, y_i), strictly increasing t, at least 2 knots: piecewise cubic, twice
/// continuously differentiable.
///
/// On the piece [t_i, t_{i+1}], with h_i = t_{i+1} - t_i, d_i = (y_{i+1} - y_i) / h_i and the slopes s_i at the knots,
/// \f[ y(t) = y_i + s_i u + \frac{3 d_i - 2 s_i - s_{i+1}}{h_i} u^2 + \frac{s_i + s_{i+1} - 2 d_i}{h_i^2} u^3,
///     \quad u = t - t_i \f]
/// and the slopes solve the tridiagonal system of C2 continuity at the inner knots,
/// \f[ h_i s_{i-1} + 2 (h_{i-1} + h_i) s_i + h_{i-1} s_{i+1} = 3 (h_i d_{i-1} + h_{i-1} d_i), \f]
/// closed by the end conditions (the formulation of de Boor, "A Practical Guide to Splines"), solved by the Thomas
/// algorithm in O(n).
class CubicSpline {
 public:
  CubicSpline() = default;

  /// \brief The not-a-knot spline through (\p t, \p y).
  /// \param t the knots, strictly increasing, at least 2.
  /// \param y the values, as many as knots.
  /// \throws Error if there are fewer than 2 knots, not as many values as knots, or t does not increase strictly.
  CubicSpline(std::vector<double> t, std::vector<double> y)
      : CubicSpline(std::move(t), std::move(y), SplineEnds::not_a_knot, 0.0, 0.0) {}

  /// \brief The spline through (\p t, \p y) with the given ends.
  /// \param t the knots, strictly increasing, at least 2.
  /// \param y the values, as many as knots.
  /// \param ends not-a-knot or clamped.
  /// \param first_slope the first derivative at t_0 (clamped ends only).
  /// \param last_slope the first derivative at t_{n-1} (clamped ends only).
  /// \throws Error as the not-a-knot constructor.
  CubicSpline(std::vector<double> t, std::vector<double> y, SplineEnds ends, double first_slope, double last_slope);

  /// \brief Value and derivatives at \p x; outside [t_0, t_{n-1}] the end pieces are extended.
  /// \param x the abscissa.
  /// \return y, y' and y'' at x.
  SplinePoint operator()(double x) const { return evaluate_piece(piece_index(x), x); }

  /// \brief Value and derivatives at the knot \p i (the second derivative from the piece on its right, the last
  /// knot's from the left: the spline is C2, both agree up to rounding).
  /// \param i the knot's index.
  /// \return y, y' and y'' at t_i.
  SplinePoint at_knot(std::size_t i) const { return evaluate_piece(std::min(i, t_.size() - 2), t_[i]); }

  /// \brief The third derivative on the piece \p i, [t_i, t_{i+1}] (constant there).
  /// \param i the piece's index.
  /// \return \f$ 6 (s_i + s_{i+1} - 2 d_i) / h_i^2 \f$.
  double third_derivative(std::size_t i) const;

  /// \brief The knots.
  const std::vector<double>& knots() const { return t_; }

  /// \brief Index i of the piece [t_i, t_{i+1}] holding \p x (the first or last piece outside the knots).
  /// \param x the abscissa.
  /// \return i in [0, n - 2].
  std::size_t piece_index(double x) const;

  /// \brief Value and derivatives at \p x by the cubic of piece \p i (splines on the same knots share piece_index()).
  /// \param i the piece's index, in [0, n - 2].
  /// \param x the abscissa.
  /// \return y, y' and y'' at x.
  SplinePoint evaluate_piece(std::size_t i, double x) const;

 private:
  /// The pieces' u^2 and u^3 coefficients (the class's description), formed once.
  void store_pieces();

  std::vector<double> t_, y_, s_, c2_, c3_;
};

/// \brief A point of a joint path: the positions and their first and second derivatives in the path parameter s.
struct PathPoint {
  Vector3d q = Vector3d::Zero();    ///< q(s) [rad, m, rad]
  Vector3d dq = Vector3d::Zero();   ///< q'(s) = dq/ds
  Vector3d ddq = Vector3d::Zero();  ///< q''(s) = d^2q/ds^2
};

/// \brief The joint path q(s), s in [0, 1]: per joint the cubic spline through the waypoints q_i at
/// \f$ s_i = i / (n - 1) \f$, with not-a-knot (default) or clamped ends.
///
/// Along the path, with \f$ \dot s \f$ the path speed, \f$ \dot q = q'(s)\,\dot s \f$ and
/// \f$ \ddot q = q'(s)\,\ddot s + q''(s)\,\dot s^2 \f$.
class CubicSplinePath {
 public:
  /// \brief The path through \p waypoints with not-a-knot ends.
  /// \param waypoints q_0 ... q_{n-1}, n >= 2, finite, no two consecutive ones equal.
  /// \throws Error naming the waypoint (its index from 0) and the joint for fewer than two waypoints, a non-finite
  /// entry, or a waypoint equal to the one before it (a segment of zero length).
  explicit CubicSplinePath(const std::vector<Vector3d>& waypoints)
      : CubicSplinePath(waypoints, SplineEnds::not_a_knot, Vector3d::Zero(), Vector3d::Zero()) {}

  /// \brief The path through \p waypoints with the given ends.
  /// \param waypoints as the not-a-knot constructor.
  /// \param ends not-a-knot or clamped.
  /// \param first_derivative q'(0) (clamped ends only; zero: the path starts tangentially at rest).
  /// \param last_derivative q'(1) (clamped ends only).
  /// \throws Error as the not-a-knot constructor, and for non-finite end derivatives.
  CubicSplinePath(const std::vector<Vector3d>& waypoints, SplineEnds ends, const Vector3d& first_derivative,
                  const Vector3d& last_derivative);

  /// \brief q(s), q'(s), q''(s); outside [0, 1] the end pieces are extended.
  /// \param s the path parameter.
  /// \return the positions and their derivatives in s.
  PathPoint evaluate(double s) const;

  /// \brief The spline of joint \p j (0, 1, 2).
  const CubicSpline& joint(int j) const { return joints_[static_cast<std::size_t>(j)]; }

  /// \brief The waypoints' path parameters s_i = i / (n - 1).
  const std::vector<double>& knots() const { return joints_[0].knots(); }

 private:
  CubicSpline joints_[3];
};

// ---- implementation ------------------------------------------------------------------------------------------------

inline CubicSpline::CubicSpline(std::vector<double> t, std::vector<double> y, SplineEnds ends, double first_slope,
                                double last_slope)
    : t_(std::move(t)), y_(std::move(y)) {
  const std::size_t n = t_.size();
  if (n < 2 || y_.size() != n) throw Error("cubic spline: needs at least 2 knots and as many values as knots");
  for (std::size_t i = 0; i + 1 < n; ++i)
    if (!(t_[i + 1] > t_[i]))
      throw Error("cubic spline: the knots must increase strictly (knot " + std::to_string(i + 1) + ")");
  s_.assign(n, 0.0);
  std::vector<double> h(n - 1), d(n - 1);
  for (std::size_t i = 0; i + 1 < n; ++i) {
    h[i] = t_[i + 1] - t_[i];
    d[i] = (y_[i + 1] - y_[i]) / h[i];
  }
  if (ends == SplineEnds::not_a_knot && n == 2) {  // the straight line
    s_[0] = s_[1] = d[0];
    store_pieces();
    return;
  }
  if (ends == SplineEnds::not_a_knot && n == 3) {  // the parabola through the three points
    const double c = (d[1] - d[0]) / (h[0] + h[1]);  // y = y0 + d0 (x-t0) + c (x-t0)(x-t1)
    s_[0] = d[0] - c * h[0];
    s_[1] = d[0] + c * h[0];
    s_[2] = d[0] + c * (2 * (t_[2] - t_[0]) - h[0]);
    store_pieces();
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
  const std::size_t m = n - 1;
  if (ends == SplineEnds::clamped) {
    diag[0] = 1;
    rhs[0] = first_slope;
    diag[m] = 1;
    rhs[m] = last_slope;
  } else {
    const double x31 = h[0] + h[1];
    diag[0] = h[1];
    sup[0] = x31;
    rhs[0] = ((h[0] + 2 * x31) * h[1] * d[0] + h[0] * h[0] * d[1]) / x31;
    const double xn = h[m - 1] + h[m - 2];
    sub[m] = xn;
    diag[m] = h[m - 2];
    rhs[m] = (h[m - 1] * h[m - 1] * d[m - 2] + (2 * xn + h[m - 1]) * h[m - 2] * d[m - 1]) / xn;
  }
  for (std::size_t i = 1; i < n; ++i) {  // Thomas algorithm: the system is diagonally dominant but for its ends
    const double w = sub[i] / diag[i - 1];
    diag[i] -= w * sup[i - 1];
    rhs[i] -= w * rhs[i - 1];
  }
  s_[m] = rhs[m] / diag[m];
  for (std::size_t i = m; i-- > 0;) s_[i] = (rhs[i] - sup[i] * s_[i + 1]) / diag[i];
  store_pieces();
}

inline void CubicSpline::store_pieces() {
  const std::size_t pieces = t_.size() - 1;
  c2_.assign(pieces, 0.0);
  c3_.assign(pieces, 0.0);
  for (std::size_t i = 0; i < pieces; ++i) {
    const double h = t_[i + 1] - t_[i];
    const double d = (y_[i + 1] - y_[i]) / h;
    c2_[i] = (3 * d - 2 * s_[i] - s_[i + 1]) / h;
    c3_[i] = (s_[i] + s_[i + 1] - 2 * d) / (h * h);
  }
}

inline std::size_t CubicSpline::piece_index(double x) const {
  const auto it = std::upper_bound(t_.begin(), t_.end(), x);
  const std::size_t k = static_cast<std::size_t>(it - t_.begin());
  return k == 0 ? 0 : std::min(k - 1, t_.size() - 2);
}

inline double CubicSpline::third_derivative(std::size_t i) const {
  const double h = t_[i + 1] - t_[i];
  const double d = (y_[i + 1] - y_[i]) / h;
  return 6 * (s_[i] + s_[i + 1] - 2 * d) / (h * h);
}

inline SplinePoint CubicSpline::evaluate_piece(std::size_t i, double x) const {
  const double u = x - t_[i];
  const double c2 = c2_[i], c3 = c3_[i];
  return {y_[i] + u * (s_[i] + u * (c2 + u * c3)), s_[i] + u * (2 * c2 + 3 * c3 * u), 2 * c2 + 6 * c3 * u};
}

inline CubicSplinePath::CubicSplinePath(const std::vector<Vector3d>& waypoints, SplineEnds ends,
                                        const Vector3d& first_derivative, const Vector3d& last_derivative) {
  const std::size_t n = waypoints.size();
  if (n < 2)
    throw Error("path: needs at least 2 waypoints, got " + std::to_string(n));
  for (std::size_t i = 0; i < n; ++i)
    for (int j = 0; j < 3; ++j)
      if (!std::isfinite(waypoints[i](j)))
        throw Error("path: waypoint " + std::to_string(i) + ", joint " + std::to_string(j + 1) +
                    ": not finite (" + detail::format_number(waypoints[i](j)) + ")");
  for (std::size_t i = 1; i < n; ++i)
    if (waypoints[i] == waypoints[i - 1])
      throw Error("path: waypoint " + std::to_string(i) + " repeats waypoint " + std::to_string(i - 1) + " " +
                  detail::format_vector(waypoints[i]) + ": a segment of zero length");
  if (ends == SplineEnds::clamped && !(first_derivative.allFinite() && last_derivative.allFinite()))
    throw Error("path: the clamped end derivatives must be finite");
  std::vector<double> s(n);
  for (std::size_t i = 0; i < n; ++i) s[i] = static_cast<double>(i) / static_cast<double>(n - 1);
  s[n - 1] = 1.0;
  for (int j = 0; j < 3; ++j) {
    std::vector<double> y(n);
    for (std::size_t i = 0; i < n; ++i) y[i] = waypoints[i](j);
    joints_[j] = CubicSpline(s, std::move(y), ends, first_derivative(j), last_derivative(j));
  }
}

inline PathPoint CubicSplinePath::evaluate(double s) const {
  PathPoint p;
  const std::size_t piece = joints_[0].piece_index(s);  // the joints' splines share their knots
  for (int j = 0; j < 3; ++j) {
    const SplinePoint y = joints_[j].evaluate_piece(piece, s);
    p.q(j) = y.y;
    p.dq(j) = y.yd;
    p.ddq(j) = y.ydd;
  }
  return p;
}

}  // namespace rpr
