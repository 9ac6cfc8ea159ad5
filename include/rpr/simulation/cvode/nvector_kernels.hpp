/// \file nvector_kernels.hpp
/// \brief The vector kernels CVODE calls on every step, compiled with rpr's (the user's) optimisation flags and put
/// into the operation table of rpr's serial N_Vectors (docs/simulation.md, "Cost of a CVODE step").
///
/// Why: a CVODE step on a six-state system is mostly bookkeeping on short vectors: some 30-50 calls of N_Vector
/// operations (linear sums, weighted RMS norms, the error weights) for one or two right-hand sides of ~60 ns. Where
/// the SUNDIALS library was built without optimisation (Debian 12's libsundials 6.4.1+dfsg1-3 is: its loops keep their
/// counters in memory), those calls are most of the step's time. The vectors stay SUNDIALS serial vectors (same
/// content, same ID, so SUNLinSol_Dense and N_VGetArrayPointer work unchanged); only the function pointers of the
/// operations below are replaced, and every clone CVODE makes copies them.
///
/// Each kernel computes exactly what the serial implementation of SUNDIALS 6 computes, with the same special cases
/// of N_VLinearSum and in the same order of operations, so that the results are the same to the bit
/// (tests/test_nvector_kernels.cpp compares each kernel with N_V*_Serial on random vectors).
#pragma once

#include <nvector/nvector_serial.h>
#include <sundials/sundials_nvector.h>

#include <cmath>

namespace rpr {
namespace detail {
namespace sun {

/// \brief Puts the kernels below into the operation table of the serial vector \p v (and so of its clones).
/// \param v a vector made by N_VNew_Serial.
inline void use_rpr_vector_kernels(N_Vector v);

/// The kernels, one per N_Vector operation they replace.
namespace nvk {

using Real = sunrealtype;

inline sunindextype len(N_Vector v) { return NV_LENGTH_S(v); }
inline Real* dat(N_Vector v) { return NV_DATA_S(v); }

/// y <- a x + y (the serial Vaxpy: a = +-1 without the product).
inline void axpy(Real a, N_Vector x, N_Vector y) {
  const sunindextype n = len(x);
  const Real* xd = dat(x);
  Real* yd = dat(y);
  if (a == 1) {
    for (sunindextype i = 0; i < n; ++i) yd[i] += xd[i];
  } else if (a == -1) {
    for (sunindextype i = 0; i < n; ++i) yd[i] -= xd[i];
  } else {
    for (sunindextype i = 0; i < n; ++i) yd[i] += a * xd[i];
  }
}

/// z = a x + b y with the serial implementation's cases (sum, difference, a x +- y, c (x +- y), general).
inline void linear_sum(Real a, N_Vector x, Real b, N_Vector y, N_Vector z) {
  if (b == 1 && z == y) return axpy(a, x, y);
  if (a == 1 && z == x) return axpy(b, y, x);
  const sunindextype n = len(x);
  const Real *xd = dat(x), *yd = dat(y);
  Real* zd = dat(z);
  if (a == 1 && b == 1) {
    for (sunindextype i = 0; i < n; ++i) zd[i] = xd[i] + yd[i];
    return;
  }
  bool test;
  if ((test = (a == 1 && b == -1)) || (a == -1 && b == 1)) {  // z = v2 - v1
    const Real* v1 = test ? yd : xd;
    const Real* v2 = test ? xd : yd;
    for (sunindextype i = 0; i < n; ++i) zd[i] = v2[i] - v1[i];
    return;
  }
  if ((test = (a == 1)) || b == 1) {  // z = c v1 + v2
    const Real c = test ? b : a;
    const Real* v1 = test ? yd : xd;
    const Real* v2 = test ? xd : yd;
    for (sunindextype i = 0; i < n; ++i) zd[i] = c * v1[i] + v2[i];
    return;
  }
  if ((test = (a == -1)) || b == -1) {  // z = c v1 - v2
    const Real c = test ? b : a;
    const Real* v1 = test ? yd : xd;
    const Real* v2 = test ? xd : yd;
    for (sunindextype i = 0; i < n; ++i) zd[i] = c * v1[i] - v2[i];
    return;
  }
  if (a == b) {
    for (sunindextype i = 0; i < n; ++i) zd[i] = a * (xd[i] + yd[i]);
    return;
  }
  if (a == -b) {
    for (sunindextype i = 0; i < n; ++i) zd[i] = a * (xd[i] - yd[i]);
    return;
  }
  for (sunindextype i = 0; i < n; ++i) zd[i] = (a * xd[i]) + (b * yd[i]);
}

inline void constant(Real c, N_Vector z) {
  const sunindextype n = len(z);
  Real* zd = dat(z);
  for (sunindextype i = 0; i < n; ++i) zd[i] = c;
}

inline void prod(N_Vector x, N_Vector y, N_Vector z) {
  const sunindextype n = len(x);
  const Real *xd = dat(x), *yd = dat(y);
  Real* zd = dat(z);
  for (sunindextype i = 0; i < n; ++i) zd[i] = xd[i] * yd[i];
}

inline void div(N_Vector x, N_Vector y, N_Vector z) {
  const sunindextype n = len(x);
  const Real *xd = dat(x), *yd = dat(y);
  Real* zd = dat(z);
  for (sunindextype i = 0; i < n; ++i) zd[i] = xd[i] / yd[i];
}

/// z = c x (the serial cases c = 1, -1 and z = x give the same values as the product).
inline void scale(Real c, N_Vector x, N_Vector z) {
  const sunindextype n = len(x);
  const Real* xd = dat(x);
  Real* zd = dat(z);
  for (sunindextype i = 0; i < n; ++i) zd[i] = c * xd[i];
}

inline void abs(N_Vector x, N_Vector z) {
  const sunindextype n = len(x);
  const Real* xd = dat(x);
  Real* zd = dat(z);
  for (sunindextype i = 0; i < n; ++i) zd[i] = std::abs(xd[i]);
}

inline void inv(N_Vector x, N_Vector z) {
  const sunindextype n = len(x);
  const Real* xd = dat(x);
  Real* zd = dat(z);
  for (sunindextype i = 0; i < n; ++i) zd[i] = Real(1) / xd[i];
}

inline void add_const(N_Vector x, Real b, N_Vector z) {
  const sunindextype n = len(x);
  const Real* xd = dat(x);
  Real* zd = dat(z);
  for (sunindextype i = 0; i < n; ++i) zd[i] = xd[i] + b;
}

inline Real dot_prod(N_Vector x, N_Vector y) {
  const sunindextype n = len(x);
  const Real *xd = dat(x), *yd = dat(y);
  Real sum = 0;
  for (sunindextype i = 0; i < n; ++i) sum += xd[i] * yd[i];
  return sum;
}

inline Real max_norm(N_Vector x) {
  const sunindextype n = len(x);
  const Real* xd = dat(x);
  Real m = 0;
  for (sunindextype i = 0; i < n; ++i)
    if (std::abs(xd[i]) > m) m = std::abs(xd[i]);
  return m;
}

inline Real wsqr_sum_local(N_Vector x, N_Vector w) {
  const sunindextype n = len(x);
  const Real *xd = dat(x), *wd = dat(w);
  Real sum = 0;
  for (sunindextype i = 0; i < n; ++i) {
    const Real p = xd[i] * wd[i];
    sum += p * p;
  }
  return sum;
}

/// sqrt(sum (x_i w_i)^2 / n), 0 for a sum <= 0 (SUNRsqrt).
inline Real wrms_norm(N_Vector x, N_Vector w) {
  const Real s = wsqr_sum_local(x, w) / static_cast<Real>(len(x));
  return s <= 0 ? Real(0) : std::sqrt(s);
}

inline Real min(N_Vector x) {
  const sunindextype n = len(x);
  const Real* xd = dat(x);
  Real m = xd[0];
  for (sunindextype i = 1; i < n; ++i)
    if (xd[i] < m) m = xd[i];
  return m;
}

inline void compare(Real c, N_Vector x, N_Vector z) {
  const sunindextype n = len(x);
  const Real* xd = dat(x);
  Real* zd = dat(z);
  for (sunindextype i = 0; i < n; ++i) zd[i] = (std::abs(xd[i]) >= c) ? Real(1) : Real(0);
}

inline sunbooleantype inv_test(N_Vector x, N_Vector z) {
  const sunindextype n = len(x);
  const Real* xd = dat(x);
  Real* zd = dat(z);
  sunbooleantype no_zero = SUNTRUE;
  for (sunindextype i = 0; i < n; ++i) {
    if (xd[i] == 0)
      no_zero = SUNFALSE;
    else
      zd[i] = Real(1) / xd[i];
  }
  return no_zero;
}

/// z = sum_j c_j X_j (serial: one vector is a scale, two a linear sum, more accumulate in order of j).
inline int linear_combination(int nvec, Real* c, N_Vector* X, N_Vector z) {
  if (nvec < 1) return -1;
  if (nvec == 1) {
    scale(c[0], X[0], z);
    return 0;
  }
  if (nvec == 2) {
    linear_sum(c[0], X[0], c[1], X[1], z);
    return 0;
  }
  const sunindextype n = len(z);
  Real* zd = dat(z);
  if (X[0] == z && c[0] == 1) {
    for (int j = 1; j < nvec; ++j) {
      const Real* xd = dat(X[j]);
      for (sunindextype i = 0; i < n; ++i) zd[i] += c[j] * xd[i];
    }
    return 0;
  }
  if (X[0] == z) {
    for (sunindextype i = 0; i < n; ++i) zd[i] *= c[0];
  } else {
    const Real* xd = dat(X[0]);
    for (sunindextype i = 0; i < n; ++i) zd[i] = c[0] * xd[i];
  }
  for (int j = 1; j < nvec; ++j) {
    const Real* xd = dat(X[j]);
    for (sunindextype i = 0; i < n; ++i) zd[i] += c[j] * xd[i];
  }
  return 0;
}

/// Z_j = a_j x + Y_j (serial: one vector is a linear sum).
inline int scale_add_multi(int nvec, Real* a, N_Vector x, N_Vector* Y, N_Vector* Z) {
  if (nvec < 1) return -1;
  if (nvec == 1) {
    linear_sum(a[0], x, Real(1), Y[0], Z[0]);
    return 0;
  }
  const sunindextype n = len(x);
  const Real* xd = dat(x);
  for (int j = 0; j < nvec; ++j) {
    const Real* yd = dat(Y[j]);
    Real* zd = dat(Z[j]);
    if (Y == Z) {
      for (sunindextype i = 0; i < n; ++i) zd[i] += a[j] * xd[i];
    } else {
      for (sunindextype i = 0; i < n; ++i) zd[i] = a[j] * xd[i] + yd[i];
    }
  }
  return 0;
}

}  // namespace nvk

inline void use_rpr_vector_kernels(N_Vector v) {
  N_Vector_Ops o = v->ops;
  o->nvlinearsum = nvk::linear_sum;
  o->nvconst = nvk::constant;
  o->nvprod = nvk::prod;
  o->nvdiv = nvk::div;
  o->nvscale = nvk::scale;
  o->nvabs = nvk::abs;
  o->nvinv = nvk::inv;
  o->nvaddconst = nvk::add_const;
  o->nvdotprod = nvk::dot_prod;
  o->nvmaxnorm = nvk::max_norm;
  o->nvwrmsnorm = nvk::wrms_norm;
  o->nvmin = nvk::min;
  o->nvcompare = nvk::compare;
  o->nvinvtest = nvk::inv_test;
  o->nvwsqrsumlocal = nvk::wsqr_sum_local;
  o->nvdotprodlocal = nvk::dot_prod;
  o->nvmaxnormlocal = nvk::max_norm;
  o->nvminlocal = nvk::min;
  o->nvinvtestlocal = nvk::inv_test;
  o->nvlinearcombination = nvk::linear_combination;
  o->nvscaleaddmulti = nvk::scale_add_multi;
}

}  // namespace sun
}  // namespace detail
}  // namespace rpr
