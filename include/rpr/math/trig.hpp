/// \file trig.hpp
/// \brief sin and cos of the two joint angles q1 and q3 together: a two-lane fast path for double, std::sin and
/// std::cos for every other scalar.
///
/// At the size of rpr's closed forms the sines and cosines of q1 and q3 are about half the instructions of an
/// evaluation: glibc's sincos (which GCC calls for a sin/cos pair of one argument) takes about 130 instructions and
/// branches on the size of its argument, branches that are mispredicted when the angles do not repeat. For two
/// double angles, sin_cos2() instead evaluates both in the two lanes of one 128-bit vector (SSE2, NEON): reduction
/// by pi/2 (Cody-Waite, pi/2 in two parts, the remainder kept as a head and a tail), fdlibm's kernels, and the
/// quadrant applied by a table look-up; its only branches are domain checks that go the same way for every ordinary
/// angle. The results are within about an ulp of the exact values; tests/test_trig.cpp compares them with std::sin
/// and std::cos (limit 1e-15 relative; the largest difference seen is 2.2e-16). Angles the fast path does not take,
/// which go to std::sin and std::cos: |x| > 2^19, NaN and infinities, and angles within |x| 2^-15 of a non-zero
/// multiple of pi/2 (there the two-part reduction would lose digits to cancellation).
///
/// One angle alone: sin_cos1() takes a double angle through the same fast path, for the evaluations of a state that
/// need only q3's sine and cosine because gravity is along the base axis z0 (q1 does not enter): inverse dynamics,
/// forward dynamics and gravity there take 21-25 %, 10-16 % and 39-90 % less time than on the general path, which
/// forms q1's too and turns gravity into the column frame. sin_cos() stays with std::sin and std::cos: for M and C
/// alone glibc's sincos, its branches predicted, measured 5-9 % faster than the lanes on one angle. float,
/// Eigen::AutoDiffScalar and every other scalar use std::sin and std::cos (or the scalar's own, found by
/// argument-dependent lookup); so does double when compiled with -ffast-math, which may reorder the error terms of the
/// reduction.
///
/// The lanes are a GCC/Clang vector type where available (its arithmetic is built in, so it is inlined whatever the
/// size of the caller), Eigen::Array2d otherwise.
///
/// The kernels on [-pi/4, pi/4] are fdlibm's, shared with the batch lanes (rpr/math/fdlibm.hpp, with their notice).
#pragma once

#include <Eigen/Core>
#include <cmath>

#include "rpr/core/types.hpp"
#include "rpr/math/fdlibm.hpp"

namespace rpr {
namespace detail {

#if defined(__GNUC__)
/// Two doubles in one vector register.
typedef double Lanes2 __attribute__((vector_size(16)));
#else
using Lanes2 = Eigen::Array2d;
#endif

/// Largest |x| the fast path takes: n = round(x 2/pi) < 2^19, so that n times the 31-bit head of pi/2 is exact.
inline constexpr double kFastTrigLimit = 0x1p19;

/// \brief Reduction x = n pi/2 + (y0 + y1), |y0 + y1| <= ~pi/4, on each lane, for |x| <= kFastTrigLimit;
/// \p fn is n as a double.
EIGEN_ALWAYS_INLINE void reduce_pio2(const Lanes2& x, Lanes2& fn, Lanes2& y0, Lanes2& y1) {
  constexpr double two_over_pi = 0x1.45f306dc9c883p-1;
  constexpr double pio2_hi = 0x1.921fb544p+0;        // the first 31 bits of pi/2
  constexpr double pio2_lo = 0x1.0b4611a626331p-34;  // pi/2 - pio2_hi, rounded
  constexpr double round_to_int = 0x1.8p52;          // adding and subtracting it rounds to the nearest integer
  fn = (x * two_over_pi + round_to_int) - round_to_int;
  const Lanes2 r = x - fn * pio2_hi;  // exact
  const Lanes2 w = fn * pio2_lo;
  y0 = r - w;
  y1 = (r - y0) - w;  // the rounding error of y0
}

/// Whether the reduced angle \p y0 of \p x (|x| <= kFastTrigLimit) is accurate to ~2^-70 relative: false when
/// digits cancelled, x being near a non-zero multiple of pi/2.
EIGEN_ALWAYS_INLINE bool reduction_is_accurate(double x, double y0) { return !(std::abs(y0) < 0x1p-15 * std::abs(x)); }

/// x = n pi/2 + y: sin x and cos x from sin y and cos y by the quadrant n mod 4, without a branch.
EIGEN_ALWAYS_INLINE void apply_quadrant(double fn, double sy, double cy, double& s, double& c) {
  const double by_quadrant[4] = {sy, cy, -sy, -cy};
  const unsigned n = static_cast<unsigned>(static_cast<long long>(fn));
  s = by_quadrant[n & 3u];
  c = by_quadrant[(n + 1u) & 3u];
}

/// \brief s = sin x, c = cos x: std::sin and std::cos for every scalar (the scalar's own by argument-dependent
/// lookup).
template <typename Scalar> void sin_cos(const Scalar& x, Scalar& s, Scalar& c) {
  using std::cos;
  using std::sin;
  s = sin(x);
  c = cos(x);
}

/// std::sin and std::cos of a double, out of line: the fallback of sin_cos2(), kept from weighing on the inlining of
/// its callers (inlined three times into link_kinematics, it pushed an Eigen product there out of line).
EIGEN_DONT_INLINE inline void sin_cos_std(double x, double& s, double& c) {
  s = std::sin(x);
  c = std::cos(x);
}

/// \brief sin and cos of two angles a and b: sin_cos() on each, for any scalar.
template <typename Scalar>
void sin_cos2(const Scalar& a, const Scalar& b, Scalar& sa, Scalar& ca, Scalar& sb, Scalar& cb) {
  sin_cos(a, sa, ca);
  sin_cos(b, sb, cb);
}

/// \brief sin and cos of two double angles: both at once through the fast path, in the two lanes of a vector; an
/// angle the fast path does not take goes to std::sin and std::cos.
EIGEN_ALWAYS_INLINE void sin_cos2(const double& a, const double& b, double& sa, double& ca, double& sb, double& cb) {
#if defined(__FAST_MATH__)
  sin_cos(a, sa, ca);
  sin_cos(b, sb, cb);
#else
  if (!(std::abs(a) <= kFastTrigLimit && std::abs(b) <= kFastTrigLimit)) {  // rare, or NaN: one at a time
    sin_cos_std(a, sa, ca);
    sin_cos_std(b, sb, cb);
    return;
  }
  const Lanes2 x = {a, b};
  Lanes2 fn, y0, y1, sy, cy;
  reduce_pio2(x, fn, y0, y1);
  fdlibm_sin_cos(y0, y1, sy, cy);
  if (reduction_is_accurate(a, y0[0]))
    apply_quadrant(fn[0], sy[0], cy[0], sa, ca);
  else
    sin_cos_std(a, sa, ca);
  if (reduction_is_accurate(b, y0[1]))
    apply_quadrant(fn[1], sy[1], cy[1], sb, cb);
  else
    sin_cos_std(b, sb, cb);
#endif
}

/// \brief sin and cos of one angle: sin_cos() for any scalar.
template <typename Scalar> void sin_cos1(const Scalar& x, Scalar& s, Scalar& c) { sin_cos(x, s, c); }

/// \brief sin and cos of one double angle through the fast path: sin_cos2() with the angle in both lanes (the second
/// lane's results are dead and not formed).
EIGEN_ALWAYS_INLINE void sin_cos1(const double& x, double& s, double& c) {
  double s_unused, c_unused;
  sin_cos2(x, x, s, c, s_unused, c_unused);
}

}  // namespace detail

/// \brief sin and cos of the joint angles, computed once per call and shared by the terms of one evaluation
/// (detail::sin_cos2: both angles at once through the two-lane fast path for double, std::sin and std::cos
/// otherwise).
template <typename Scalar> struct JointTrig {
  Scalar s1, c1;  ///< sin q1, cos q1
  Scalar s3, c3;  ///< sin q3, cos q3

  /// \brief The sines and cosines of q1 and q3.
  /// \param q joint positions.
  EIGEN_ALWAYS_INLINE explicit JointTrig(const Vector3<Scalar>& q) { detail::sin_cos2(q(0), q(2), s1, c1, s3, c3); }
  /// \brief From sines and cosines the caller computed.
  JointTrig(const Scalar& sin_q1, const Scalar& cos_q1, const Scalar& sin_q3, const Scalar& cos_q3)
      : s1(sin_q1), c1(cos_q1), s3(sin_q3), c3(cos_q3) {}
};

}  // namespace rpr
