/// \file fdlibm.hpp
/// \brief The sine and cosine kernels of fdlibm on [-pi/4, pi/4], written once for every lane type: the two-lane
/// GCC vector of rpr/math/trig.hpp and the packet lanes of rpr/math/lanes.hpp.
///
/// The polynomial coefficients and the kernels are fdlibm's k_sin.c and k_cos.c (FreeBSD msun, musl's __sin.c and
/// __cos.c), with their notice:
///
///     Copyright (C) 1993 by Sun Microsystems, Inc. All rights reserved.
///     Developed at SunPro, a Sun Microsystems, Inc. business.
///     Permission to use, copy, modify, and distribute this software is freely granted, provided that this notice
///     is preserved.
#pragma once

#include <Eigen/Core>

namespace rpr {
namespace detail {

/// \brief sin(y0 + y1) and cos(y0 + y1) for |y0| <= ~pi/4 and a tail |y1| below half an ulp of y0, lane by lane:
/// fdlibm's __kernel_sin (with iy = 1) and __kernel_cos.
///
/// \f[ \sin y \approx y + y^3 P(y^2),\qquad \cos y \approx 1 - y^2/2 + y^4 Q(y^2) \f]
/// minimax polynomials of degree 13 and 14 on [-pi/4, pi/4], error below 1 ulp; the tail y1 of the reduced argument
/// enters to first order. P is evaluated by Horner's rule, which takes the fewest operations (the batch
/// lanes are bound by throughput). \p V is any type with +, - and *
/// (also with a double on either side).
/// \param y0 the reduced argument.
/// \param y1 its tail (the rounding error of y0).
/// \param s receives the sine.
/// \param c receives the cosine.
template <typename V> EIGEN_ALWAYS_INLINE void fdlibm_sin_cos(const V& y0, const V& y1, V& s, V& c) {
  constexpr double S1 = -1.66666666666666324348e-01, S2 = 8.33333333332248946124e-03, S3 = -1.98412698298579493134e-04,
                   S4 = 2.75573137070700676789e-06, S5 = -2.50507602534068634195e-08, S6 = 1.58969099521155010221e-10;
  constexpr double C1 = 4.16666666666666019037e-02, C2 = -1.38888888888741095749e-03, C3 = 2.48015872894767294178e-05,
                   C4 = -2.75573143513906633035e-07, C5 = 2.08757232129817482790e-09, C6 = -1.13596475577881948265e-11;
  const V z = y0 * y0, zz = z * z;
  const V rs = S2 + z * (S3 + z * (S4 + z * (S5 + z * S6)));
  const V v = z * y0;
  s = y0 - ((z * (0.5 * y1 - v * rs) - y1) - v * S1);
  const V rc = z * (C1 + z * (C2 + z * C3)) + zz * zz * (C4 + z * (C5 + z * C6));
  const V hz = 0.5 * z;
  const V w = 1.0 - hz;
  c = w + (((1.0 - w) - hz) + (z * rc - y0 * y1));
}

}  // namespace detail
}  // namespace rpr
