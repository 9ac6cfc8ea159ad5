// The two-lane sin/cos of rpr/math/trig.hpp against std::sin and std::cos: every result within 1e-15 relative, on
// random angles of every size the fast path takes and on the hard cases (near multiples of pi/2, at the limits of its
// domain); std where the fast path does not apply; std for one angle and for every scalar but double.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "test_support.hpp"

namespace {

/// |a - b| / |b|, and 0 when both are 0; NaN when either is NaN.
double rel_diff(double a, double b) {
  if (a == b) return 0.0;
  return std::abs(a - b) / std::abs(b);
}

/// The angles of the test: random over ranges up to the limit and beyond, and the cases near multiples of pi/2,
/// on both sides of the cancellation threshold of the reduction.
std::vector<double> angles() {
  std::vector<double> x;
  std::mt19937_64 rng(20190229);
  for (double range : {0.78, 1.0, 3.2, 10.0, 100.0, 1e4, 5e5, 6e5}) {
    std::uniform_real_distribution<double> u(-range, range);
    for (int i = 0; i < 20000; ++i) x.push_back(u(rng));
  }
  const long double pio2 = 1.570796326794896619231321691639751442L;
  for (long k = -340000; k <= 340000; k += (std::labs(k) < 300 ? 1 : 997)) {
    const double xk = static_cast<double>(k * pio2);
    for (double f : {0.0, 1e-12, 1e-9, 1e-6, 0x1p-15, 3.1e-5, 3.2e-5, 1e-4, 1e-3, 0.1, 0.5, 0.78}) {
      const double d = f * std::max(1.0, std::abs(xk));
      x.push_back(xk + d);
      x.push_back(xk - d);
    }
    x.push_back(std::nextafter(xk, 1e300));
    x.push_back(std::nextafter(xk, -1e300));
  }
  for (double v : {0.0, 1e-310, 1e-20, 0.7853981633974483, 0.7853981633974484, 0x1p19, std::nextafter(0x1p19, 1e300),
                   1e6, 1e300}) {
    x.push_back(v);
    x.push_back(-v);
  }
  return x;
}

}  // namespace

/// Whether sin_cos2 takes \p x through its fast path (the same tests as in rpr/math/trig.hpp).
bool takes_fast_path(double x) {
  if (!(std::abs(x) <= rpr::detail::kFastTrigLimit)) return false;
  rpr::detail::Lanes2 fn, y0, y1;
  rpr::detail::reduce_pio2(rpr::detail::Lanes2{x, 0.0}, fn, y0, y1);
  return rpr::detail::reduction_is_accurate(x, y0[0]);
}

TEST_CASE("sin_cos2 agrees with std::sin and std::cos", "[trig]") {
  const std::vector<double> x = angles();
  double worst = 0.0, worst_x = 0.0;
  std::size_t fast = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    // Each angle once in each lane, next to another angle of the list.
    const double y = x[(i * 7919) % x.size()];
    double s[4], c[4];
    rpr::detail::sin_cos2(x[i], y, s[0], c[0], s[1], c[1]);
    rpr::detail::sin_cos2(y, x[i], s[2], c[2], s[3], c[3]);
    const double e =
        std::max({rel_diff(s[0], std::sin(x[i])), rel_diff(c[0], std::cos(x[i])), rel_diff(s[3], std::sin(x[i])),
                  rel_diff(c[3], std::cos(x[i])), rel_diff(s[1], std::sin(y)), rel_diff(c[1], std::cos(y)),
                  rel_diff(s[2], std::sin(y)), rel_diff(c[2], std::cos(y))});
    if (!(e <= worst)) {  // also catches a NaN
      worst = e;
      worst_x = x[i];
    }
    if (takes_fast_path(x[i])) ++fast;
  }
  INFO("worst relative difference " << worst << " at x = " << worst_x << " (or its partner)");
  CHECK(worst <= 1e-15);
  // It is the fast path that was tested: it takes all but the angles next to a multiple of pi/2 (a third of the
  // list) and those beyond 2^19.
  CHECK(fast > x.size() / 2);
}

TEST_CASE("sin_cos1 agrees with std::sin and std::cos for one double angle", "[trig]") {
  double worst = 0.0, worst_x = 0.0;
  for (const double x : angles()) {
    double s, c;
    rpr::detail::sin_cos1(x, s, c);
    const double e = std::max(rel_diff(s, std::sin(x)), rel_diff(c, std::cos(x)));
    if (!(e <= worst)) {  // also catches a NaN
      worst = e;
      worst_x = x;
    }
  }
  INFO("worst relative difference " << worst << " at x = " << worst_x);
  CHECK(worst <= 1e-15);
  for (double v : {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    double s, c;
    rpr::detail::sin_cos1(v, s, c);
    CHECK(std::isnan(s));
    CHECK(std::isnan(c));
  }
  double s, c;
  rpr::detail::sin_cos1(-0.0, s, c);
  CHECK((s == 0.0 && std::signbit(s) && c == 1.0));
}

TEST_CASE("sin_cos2: signed zero, and std where the fast path declines", "[trig]") {
  double s, c, s2, c2;
  rpr::detail::sin_cos2(-0.0, 0.0, s, c, s2, c2);
  CHECK(s == 0.0);
  CHECK(std::signbit(s));
  CHECK(c == 1.0);
  CHECK(s2 == 0.0);
  CHECK_FALSE(std::signbit(s2));
  CHECK(c2 == 1.0);
  for (double v : {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
                   -std::numeric_limits<double>::infinity()}) {
    CHECK_FALSE(takes_fast_path(v));
    rpr::detail::sin_cos2(0.5, v, s, c, s2, c2);
    CHECK(rel_diff(s, std::sin(0.5)) <= 1e-15);
    CHECK(rel_diff(c, std::cos(0.5)) <= 1e-15);
    CHECK(std::isnan(s2));
    CHECK(std::isnan(c2));
  }
  // Beyond 2^19 and next to a multiple of pi/2: std itself, in either lane.
  for (double v : {1e6, -3e7, std::nextafter(3.141592653589793, 4.0), 1.5707963267948966, -4.71238898038469}) {
    CHECK_FALSE(takes_fast_path(v));
    rpr::detail::sin_cos2(v, 0.25, s, c, s2, c2);
    CHECK(s == std::sin(v));
    CHECK(c == std::cos(v));
    rpr::detail::sin_cos2(0.25, v, s2, c2, s, c);
    CHECK(s == std::sin(v));
    CHECK(c == std::cos(v));
  }
}

TEST_CASE("sin_cos and sin_cos2 are std::sin and std::cos for one angle, float and autodiff scalars", "[trig]") {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-10.0f, 10.0f);
  for (int i = 0; i < 1000; ++i) {
    const float x = u(rng), y = u(rng);
    float s, c, s2, c2;
    rpr::detail::sin_cos2(x, y, s, c, s2, c2);
    CHECK(s == std::sin(x));
    CHECK(c == std::cos(x));
    CHECK(s2 == std::sin(y));
    CHECK(c2 == std::cos(y));
    double sd, cd;
    rpr::detail::sin_cos(double(x), sd, cd);
    CHECK(sd == std::sin(double(x)));
    CHECK(cd == std::cos(double(x)));
  }
  rpr_test::AD a(0.7), b(-2.0), s, c, s2, c2;
  a.derivatives()(0) = 1.0;
  rpr::detail::sin_cos2(a, b, s, c, s2, c2);
  CHECK(s.value() == std::sin(0.7));
  CHECK(c.value() == std::cos(0.7));
  CHECK(s.derivatives()(0) == std::cos(0.7));
  CHECK(c.derivatives()(0) == -std::sin(0.7));
  CHECK(s2.value() == std::sin(-2.0));
}
