// rpr's N_Vector kernels (rpr/simulation/cvode/nvector_kernels.hpp) against SUNDIALS' own serial implementation, N_V*_Serial: the
// same values to the bit, on random vectors, for the special coefficients of the linear sums (+-1, a = +-b) and with
// the output aliasing an input; and that rpr's vectors (and CVODE's clones of them) carry the kernels.
#include <catch2/catch.hpp>

#include <cstring>
#include <functional>
#include <random>
#include <vector>

#include <rpr/simulation/cvode/handles.hpp>

namespace {

constexpr sunindextype kLength = 6;

/// A plain serial vector (SUNDIALS' own kernels) and helpers.
struct Vectors {
  rpr::detail::sun::Context ctx = rpr::detail::sun::make_context();
  std::mt19937_64 rng{20261213};

  N_Vector serial() { return N_VNew_Serial(kLength, ctx.get()); }
  void fill(N_Vector v, bool with_zero = false) {
    std::uniform_real_distribution<double> u(-3, 3);
    for (sunindextype i = 0; i < kLength; ++i) NV_Ith_S(v, i) = u(rng);
    if (with_zero) NV_Ith_S(v, 2) = 0.0;
  }
};

bool same_bits(N_Vector a, N_Vector b) {
  return std::memcmp(NV_DATA_S(a), NV_DATA_S(b), sizeof(double) * kLength) == 0;
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

void copy(N_Vector from, N_Vector to) { std::memcpy(NV_DATA_S(to), NV_DATA_S(from), sizeof(double) * kLength); }

}  // namespace

TEST_CASE("nvector kernels: linear sums equal N_VLinearSum_Serial to the bit, every case and alias", "[nvector]") {
  namespace k = rpr::detail::sun::nvk;
  Vectors v;
  N_Vector x = v.serial(), y = v.serial(), z1 = v.serial(), z2 = v.serial(), x2 = v.serial(), y2 = v.serial();
  const double coefficients[] = {1.0, -1.0, 0.5, -0.5, 2.0, 0.0, 1e-7};
  int checked = 0;
  for (double a : coefficients) {
    for (double b : {1.0, -1.0, a, -a, 0.37, 0.0}) {
      for (int alias = 0; alias < 3; ++alias) {  // z separate, z = x, z = y
        v.fill(x);
        v.fill(y);
        copy(x, x2);
        copy(y, y2);
        N_Vector zs = alias == 0 ? z1 : (alias == 1 ? x : y);
        N_Vector zr = alias == 0 ? z2 : (alias == 1 ? x2 : y2);
        N_VLinearSum_Serial(a, x, b, y, zs);
        k::linear_sum(a, x2, b, y2, zr);
        INFO("a = " << a << ", b = " << b << ", alias " << alias);
        CHECK(same_bits(zs, zr));
        CHECK(same_bits(x, x2));
        CHECK(same_bits(y, y2));
        ++checked;
      }
    }
  }
  CHECK(checked == 7 * 6 * 3);
  for (N_Vector w : {x, y, z1, z2, x2, y2}) N_VDestroy_Serial(w);
}

TEST_CASE("nvector kernels: element-wise operations and reductions equal the serial ones", "[nvector]") {
  namespace k = rpr::detail::sun::nvk;
  Vectors v;
  N_Vector x = v.serial(), y = v.serial(), a = v.serial(), b = v.serial();
  for (int trial = 0; trial < 20; ++trial) {
    v.fill(x, trial % 4 == 0);
    v.fill(y);
    const double c = 0.1 * (trial - 10);
    N_VProd_Serial(x, y, a);
    k::prod(x, y, b);
    CHECK(same_bits(a, b));
    N_VDiv_Serial(y, x, a);
    k::div(y, x, b);
    CHECK(same_bits(a, b));
    N_VScale_Serial(c, x, a);
    k::scale(c, x, b);
    CHECK(same_bits(a, b));
    for (double s : {1.0, -1.0}) {
      N_VScale_Serial(s, x, a);
    k::scale(s, x, b);
      CHECK(same_bits(a, b));
    }
    N_VAbs_Serial(x, a);
    k::abs(x, b);
    CHECK(same_bits(a, b));
    N_VInv_Serial(y, a);
    k::inv(y, b);
    CHECK(same_bits(a, b));
    N_VAddConst_Serial(x, c, a);
    k::add_const(x, c, b);
    CHECK(same_bits(a, b));
    N_VConst_Serial(c, a);
    k::constant(c, b);
    CHECK(same_bits(a, b));
    N_VCompare_Serial(1.0, x, a);
    k::compare(1.0, x, b);
    CHECK(same_bits(a, b));
    N_VConst_Serial(7.0, a);
    N_VConst_Serial(7.0, b);
    CHECK(N_VInvTest_Serial(x, a) == k::inv_test(x, b));
    CHECK(same_bits(a, b));
    CHECK(same_bits(N_VDotProd_Serial(x, y), k::dot_prod(x, y)));
    CHECK(same_bits(N_VMaxNorm_Serial(x), k::max_norm(x)));
    CHECK(same_bits(N_VMin_Serial(x), k::min(x)));
    CHECK(same_bits(N_VWrmsNorm_Serial(x, y), k::wrms_norm(x, y)));
    CHECK(same_bits(N_VWSqrSumLocal_Serial(x, y), k::wsqr_sum_local(x, y)));
  }
  N_VConst_Serial(0.0, x);
  CHECK(same_bits(N_VWrmsNorm_Serial(x, y), k::wrms_norm(x, y)));
  for (N_Vector w : {x, y, a, b}) N_VDestroy_Serial(w);
}

TEST_CASE("nvector kernels: fused linear combination and scale-add-multi equal the serial ones", "[nvector]") {
  namespace k = rpr::detail::sun::nvk;
  Vectors v;
  std::vector<N_Vector> X, X2, Y, Y2, Z, Z2;
  for (int j = 0; j < 5; ++j) {
    for (auto* list : {&X, &X2, &Y, &Y2, &Z, &Z2}) list->push_back(v.serial());
  }
  N_Vector zs = v.serial(), zr = v.serial();
  for (int nvec = 1; nvec <= 5; ++nvec) {
    for (int alias = 0; alias < 2; ++alias) {  // z separate, z = X[0]
      for (double c0 : {1.0, 0.75}) {
        std::vector<double> c{c0, 0.5, -1.25, 2.0, 1.0};
        for (int j = 0; j < 5; ++j) {
          v.fill(X[static_cast<std::size_t>(j)]);
          copy(X[static_cast<std::size_t>(j)], X2[static_cast<std::size_t>(j)]);
        }
        N_Vector outs = alias ? X[0] : zs, outr = alias ? X2[0] : zr;
        REQUIRE(N_VLinearCombination_Serial(nvec, c.data(), X.data(), outs) == 0);
        REQUIRE(k::linear_combination(nvec, c.data(), X2.data(), outr) == 0);
        INFO("nvec " << nvec << ", alias " << alias << ", c0 " << c0);
        CHECK(same_bits(outs, outr));
      }
    }
    for (int alias = 0; alias < 2; ++alias) {  // Z separate, Z = Y
      std::vector<double> a{0.3, 1.0, -1.0, 2.5, -0.7};
      v.fill(zs);
      copy(zs, zr);
      for (int j = 0; j < 5; ++j) {
        v.fill(Y[static_cast<std::size_t>(j)]);
        copy(Y[static_cast<std::size_t>(j)], Y2[static_cast<std::size_t>(j)]);
      }
      REQUIRE(N_VScaleAddMulti_Serial(nvec, a.data(), zs, Y.data(), alias ? Y.data() : Z.data()) == 0);
      REQUIRE(k::scale_add_multi(nvec, a.data(), zr, Y2.data(), alias ? Y2.data() : Z2.data()) == 0);
      for (int j = 0; j < nvec; ++j) {
        INFO("nvec " << nvec << ", alias " << alias << ", j " << j);
        CHECK(same_bits(alias ? Y[static_cast<std::size_t>(j)] : Z[static_cast<std::size_t>(j)],
                        alias ? Y2[static_cast<std::size_t>(j)] : Z2[static_cast<std::size_t>(j)]));
      }
    }
  }
  for (auto* list : {&X, &X2, &Y, &Y2, &Z, &Z2})
    for (N_Vector w : *list) N_VDestroy_Serial(w);
  N_VDestroy_Serial(zs);
  N_VDestroy_Serial(zr);
}

TEST_CASE("nvector kernels: rpr's vectors and their clones use them", "[nvector]") {
  rpr::detail::sun::Context ctx = rpr::detail::sun::make_context();
  rpr::detail::sun::Vector v = rpr::detail::sun::make_vector(kLength, ctx.get());
  CHECK(N_VGetVectorID(v.get()) == SUNDIALS_NVEC_SERIAL);  // still a serial vector for SUNLinSol_Dense
  CHECK(v.get()->ops->nvlinearsum == &rpr::detail::sun::nvk::linear_sum);
  CHECK(v.get()->ops->nvwrmsnorm == &rpr::detail::sun::nvk::wrms_norm);
  CHECK(v.get()->ops->nvlinearcombination == &rpr::detail::sun::nvk::linear_combination);
  N_Vector c = N_VClone(v.get());
  REQUIRE(c != nullptr);
  CHECK(c->ops->nvlinearsum == &rpr::detail::sun::nvk::linear_sum);
  CHECK(c->ops->nvscaleaddmulti == &rpr::detail::sun::nvk::scale_add_multi);
  N_VDestroy(c);
}
