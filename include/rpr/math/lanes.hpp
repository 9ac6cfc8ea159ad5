/// \file lanes.hpp
/// \brief Several doubles processed at once: a thin value type over Eigen's packet math, and a vectorised,
/// branch-free sin/cos accurate to about 1 ulp (docs/batch.md).
///
/// The packet width is whatever the compiler is allowed: 2 doubles with SSE2 (the x86-64 baseline, no flags needed),
/// 4 with -mavx / -mavx2, 8 with -mavx512f, 2 with NEON on AArch64, 1 if Eigen's vectorisation is disabled; a Lanes
/// holds kPackets of them (2 for 2-double packets, else 1), kWidth doubles in all. The code is correct for any of
/// them. It relies on IEEE double arithmetic with round-to-nearest: do not compile it with -ffast-math (or
/// -fassociative-math), which would remove the rounding steps of the range reduction.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstddef>
#include <cstring>

#include "rpr/math/fdlibm.hpp"

namespace rpr {
namespace simd {

/// Eigen's widest packet of doubles for the compile flags in effect.
using Packet = Eigen::internal::packet_traits<double>::type;

/// Number of Eigen packets per Lanes: with 2-double packets (SSE2, NEON) two independent packets per operation hide
/// latency (measured 5-10 % faster); AVX and AVX-512 packets are wide enough alone. RPR_SIMD_PACKETS overrides it.
#ifdef RPR_SIMD_PACKETS
inline constexpr int kPackets = RPR_SIMD_PACKETS;
#else
inline constexpr int kPackets = Eigen::internal::packet_traits<double>::size <= 2 ? 2 : 1;
#endif

/// Number of doubles in a Lanes: kPackets times the packet size.
inline constexpr int kWidth = kPackets * Eigen::internal::packet_traits<double>::size;

/// \brief kWidth doubles ("lanes") computed together; arithmetic works lane by lane.
///
/// A double converts implicitly (broadcast to every lane), so expressions read like scalar code.
struct Lanes {
  static constexpr int P = kPackets;
  static constexpr int S = Eigen::internal::packet_traits<double>::size;
  Packet v[P];

  Lanes() = default;
  /// Broadcast \p x to every lane.
  Lanes(double x) {  // NOLINT: implicit on purpose
    for (int i = 0; i < P; ++i) v[i] = Eigen::internal::pset1<Packet>(x);
  }
  /// Load kWidth doubles from \p p (no alignment needed).
  static Lanes load(const double* p) {
    Lanes l;
    for (int i = 0; i < P; ++i) l.v[i] = Eigen::internal::ploadu<Packet>(p + i * S);
    return l;
  }
  /// Store kWidth doubles to \p p (no alignment needed).
  void store(double* p) const {
    for (int i = 0; i < P; ++i) Eigen::internal::pstoreu(p + i * S, v[i]);
  }
  template <typename F> static Lanes map(const Lanes& a, F f) {
    Lanes r;
    for (int i = 0; i < P; ++i) r.v[i] = f(a.v[i]);
    return r;
  }
  template <typename F> static Lanes map(const Lanes& a, const Lanes& b, F f) {
    Lanes r;
    for (int i = 0; i < P; ++i) r.v[i] = f(a.v[i], b.v[i]);
    return r;
  }
};

#define RPR_SIMD_BINARY(name, expr)                                                 \
  inline Lanes name(const Lanes& a, const Lanes& b) {                               \
    return Lanes::map(a, b, [](const Packet& x, const Packet& y) { return expr; }); \
  }
RPR_SIMD_BINARY(operator+, Eigen::internal::padd(x, y))
RPR_SIMD_BINARY(operator-, Eigen::internal::psub(x, y))
RPR_SIMD_BINARY(operator*, Eigen::internal::pmul(x, y))
RPR_SIMD_BINARY(operator/, Eigen::internal::pdiv(x, y))
RPR_SIMD_BINARY(less, Eigen::internal::pcmp_lt(x, y))
RPR_SIMD_BINARY(less_equal, Eigen::internal::pcmp_le(x, y))
RPR_SIMD_BINARY(equal, Eigen::internal::pcmp_eq(x, y))
RPR_SIMD_BINARY(bit_and, Eigen::internal::pand(x, y))
RPR_SIMD_BINARY(bit_and_not, Eigen::internal::pandnot(x, y))
RPR_SIMD_BINARY(bit_xor, Eigen::internal::pxor(x, y))
RPR_SIMD_BINARY(bit_or, Eigen::internal::por(x, y))
#undef RPR_SIMD_BINARY
inline Lanes operator-(const Lanes& a) {
  return Lanes::map(a, [](const Packet& x) { return Eigen::internal::pnegate(x); });
}
inline Lanes& operator+=(Lanes& a, const Lanes& b) { return a = a + b; }
inline Lanes& operator-=(Lanes& a, const Lanes& b) { return a = a - b; }
inline Lanes& operator*=(Lanes& a, const Lanes& b) { return a = a * b; }
inline Lanes select(const Lanes& mask, const Lanes& a, const Lanes& b) {
  Lanes r;
  for (int i = 0; i < Lanes::P; ++i) r.v[i] = Eigen::internal::pselect(mask.v[i], a.v[i], b.v[i]);
  return r;
}
inline Lanes abs(const Lanes& a) {
  return Lanes::map(a, [](const Packet& x) { return Eigen::internal::pabs(x); });
}
/// The sign of every lane as a number, +1, -1, or 0 for +-0 (and +-1 with the sign bit of a NaN), without a branch:
/// 1 with the sign bit of the lane, masked to zero where the lane equals zero.
inline Lanes signum(const Lanes& a) {
  return bit_and_not(bit_or(bit_and(a, Lanes(-0.0)), Lanes(1.0)), equal(a, Lanes(0.0)));
}
/// Correctly rounded square root. (Eigen 3.4's psqrt for AVX-512 doubles is an rsqrt14 estimate refined by Newton
/// steps under EIGEN_FAST_MATH, its default: not correctly rounded, and NaN for +inf; the instruction is used instead.)
inline Lanes sqrt(const Lanes& a) {
#if defined(EIGEN_VECTORIZE_AVX512)
  return Lanes::map(a, [](const Packet& x) { return Packet(_mm512_sqrt_pd(x)); });
#else
  return Lanes::map(a, [](const Packet& x) { return Eigen::internal::psqrt(x); });
#endif
}
inline double sum(const Lanes& a) {
  Packet s = a.v[0];
  for (int i = 1; i < Lanes::P; ++i) s = Eigen::internal::padd(s, a.v[i]);
  return Eigen::internal::predux(s);
}

namespace detail {

/// The double with the given bit pattern.
inline double from_bits(unsigned long long bits) {
  static_assert(sizeof(double) == sizeof(unsigned long long), "IEEE binary64 expected");
  double d;
  std::memcpy(&d, &bits, sizeof d);
  return d;
}

// pi/2 as pio2_1 + pio2_2 + pio2_2t (fdlibm's split, e_rem_pio2.c): the first two have 33 significant bits, so
// their products with a quadrant number n below 2^20 are exact.
inline constexpr double kInvPio2 = 6.36619772367581382433e-01;  // 2/pi
inline constexpr double kPio2_1 = 1.57079632673412561417e+00;
inline constexpr double kPio2_2 = 6.07710050630396597660e-11;
inline constexpr double kPio2_2t = 2.02226624879595063154e-21;  // pi/2 - pio2_1 - pio2_2
/// 1.5 * 2^52: adding it rounds a double of magnitude below 2^51 to an integer, held in the low mantissa bits.
inline constexpr double kRoundMagic = 6755399441055744.0;
inline constexpr double kTwo52 = 4503599627370496.0;
/// Above this magnitude (and for inf and NaN) the lanes are recomputed with std::sin and std::cos.
inline constexpr double kReductionLimit = 1e5;

}  // namespace detail

/// \brief sin and cos of every lane, branch-free, with a Cody-Waite reduction by pi/2 and fdlibm's kernels.
///
/// With \f$ n = \mathrm{round}(2x/\pi) \f$ (by adding and subtracting 1.5 * 2^52) the reduced argument
/// \f$ y = x - n\pi/2 \f$ is carried as y0 + y1: pi/2 is split in three parts, the products of n with the first
/// two are exact (33-bit parts, |n| < 2^20), the sum is formed by error-free TwoSum, so y is accurate to about
/// 2^-100 absolute. Then \f$ |y| \lesssim \pi/4 \f$ and
/// \f[ \sin y \approx y + y^3 P(y^2),\qquad \cos y \approx 1 - y^2/2 + y^4 Q(y^2) \f]
/// (FreeBSD msun k_sin.c, k_cos.c, with the tail y1; error below 1 ulp on [-pi/4, pi/4]); the quadrant n mod 4,
/// read from the mantissa bits of the rounding sum, swaps and negates them.
/// Accurate to 1 ulp for |x| <= 1e5 (tests/test_batch.cpp compares with std::sin, std::cos: at most 1 ulp apart,
/// about 3 % of arguments differ at all). Lanes with |x| > 1e5, inf or NaN are recomputed by std::sin and std::cos
/// (a rarely taken branch), so every input is handled. sin(+-0) = +-0, sin x = x for tiny x.
/// Needs IEEE round-to-nearest double arithmetic; it is insensitive to FMA contraction but not to -ffast-math.
inline void sincos(const Lanes& x, Lanes& s, Lanes& c) {
  using namespace detail;
  const Lanes t = x * kInvPio2 + kRoundMagic;
  const Lanes n = t - kRoundMagic;  // nearest integer to 2x/pi
  // y = x - n pi/2 = hi - lo. The signs are chosen so that y0 keeps the sign of x = -0.
  const Lanes r1 = x - n * kPio2_1;  // exact (Sterbenz)
  const Lanes w = n * kPio2_2;       // exact
  const Lanes hi = r1 - w;
  const Lanes bb = hi - r1;
  Lanes lo = (bb + w) + ((hi - bb) - r1);  // TwoSum: hi - (r1 - w) exactly
  lo = lo + n * kPio2_2t;                  // the rest of n pi/2 (rounding of this product: below 1e-32)
  const Lanes y0 = hi - lo;                // Fast2Sum: |lo| <= |hi| but for |y| < 3e-16 (then y1 is ~exact still)
  const Lanes y1 = (hi - y0) - lo;

  // Kernels on [-pi/4, pi/4] with the tail y1 (rpr/math/fdlibm.hpp).
  Lanes sin_y, cos_y;
  rpr::detail::fdlibm_sin_cos(y0, y1, sin_y, cos_y);

  // Quadrant: the low bits of n sit in the mantissa of t (t = 1.5 * 2^52 + n), read as 2^52 + (n & bit).
  const Lanes bit0 = bit_and(t, from_bits(0x4330000000000001ull));             // 2^52 + (n & 1)
  const Lanes bit1 = bit_and(t, from_bits(0x4330000000000002ull));             // 2^52 + (n & 2)
  const Lanes bit1_next = bit_and(t + 1.0, from_bits(0x4330000000000002ull));  // 2^52 + ((n + 1) & 2)
  // n odd: swap sin y and cos y (by xor, exact).
  const Lanes swap = bit_and(bit_xor(sin_y, cos_y), equal(bit0, kTwo52 + 1.0));
  const Lanes sign_s = (kTwo52 + 1.0) - bit1;       // -1 if n & 2, else 1
  const Lanes sign_c = (kTwo52 + 1.0) - bit1_next;  // -1 if (n + 1) & 2, else 1
  s = sign_s * bit_xor(sin_y, swap);
  c = sign_c * bit_xor(cos_y, swap);

  // Rare: lanes out of the reduction's range, inf, NaN.
  const Lanes in_range = less_equal(abs(x), kReductionLimit);
  if (sum(bit_and_not(Lanes(1.0), in_range)) != 0.0) {
    double xs[kWidth], ss[kWidth], cs[kWidth];
    x.store(xs);
    s.store(ss);
    c.store(cs);
    for (int i = 0; i < kWidth; ++i)
      if (!(std::abs(xs[i]) <= kReductionLimit)) {
        ss[i] = std::sin(xs[i]);
        cs[i] = std::cos(xs[i]);
      }
    s = Lanes::load(ss);
    c = Lanes::load(cs);
  }
}

/// \brief sin and cos of \p n doubles with the vectorised kernel (the tail padded to a full packet).
///
/// Arrays may not overlap, except that \p s or \p c may be \p x itself.
/// \param x arguments.
/// \param s receives sin x[i].
/// \param c receives cos x[i].
/// \param n number of values.
inline void sincos(const double* x, double* s, double* c, std::size_t n) {
  std::size_t i = 0;
  Lanes sl, cl;
  for (; i + kWidth <= n; i += kWidth) {
    sincos(Lanes::load(x + i), sl, cl);
    sl.store(s + i);
    cl.store(c + i);
  }
  if (i < n) {
    double xs[kWidth] = {}, ss[kWidth], cs[kWidth];
    for (std::size_t j = 0; i + j < n; ++j) xs[j] = x[i + j];
    sincos(Lanes::load(xs), sl, cl);
    sl.store(ss);
    cl.store(cs);
    for (std::size_t j = 0; i + j < n; ++j) {
      s[i + j] = ss[j];
      c[i + j] = cs[j];
    }
  }
}

}  // namespace simd
}  // namespace rpr

namespace Eigen {

/// rpr::simd::Lanes as the scalar of fixed-size Eigen vectors and matrices, so that the closed forms written for one
/// state (Vector3<Scalar>, Matrix3<Scalar>) run unchanged on kWidth states at once (rpr/batch/batch.hpp). Eigen does
/// not vectorise over it; each Lanes operation is itself a packet operation.
template <> struct NumTraits<rpr::simd::Lanes> : NumTraits<double> {
  typedef rpr::simd::Lanes Real;
  typedef rpr::simd::Lanes NonInteger;
  typedef rpr::simd::Lanes Nested;
  enum {
    IsComplex = 0,
    IsInteger = 0,
    IsSigned = 1,
    RequireInitialization = 0,
    ReadCost = 1,
    AddCost = 1,
    MulCost = 1,
  };
};

}  // namespace Eigen
