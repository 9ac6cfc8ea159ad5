/// \file batch.hpp
/// \brief Inverse and forward dynamics of many states at once: structure-of-arrays in and out, several states per
/// instruction (rpr::simd, Eigen's packet math), optionally over several threads (docs/batch.md).
///
/// The equations are those of inverse_dynamics and forward_dynamics, evaluated lane by lane with the same folded
/// coefficients; sin and cos come from rpr::simd::sincos (about 1 ulp). Results agree with the per-state functions to
/// rounding (tests/test_batch.cpp: 1e-14 relative). No allocation unless threads > 1 (std::thread).
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <thread>
#include <type_traits>
#include <vector>

#include "rpr/algorithm/friction.hpp"
#include "rpr/model/model.hpp"
#include "rpr/math/lanes.hpp"

namespace rpr {

/// \brief Inputs of inverse_dynamics_batch: \p size states as structure of arrays.
///
/// q[j][i] is joint j+1 of state i (q1 [rad], q2 [m], q3 [rad]); likewise qd and qdd. Nine arrays of \p size doubles,
/// no alignment needed.
struct StateBatch {
  std::size_t size = 0;
  std::array<const double*, 3> q{}, qd{}, qdd{};
};

/// \brief Output of inverse_dynamics_batch: tau[j][i] is the joint-side generalized force of joint j+1 in state i.
struct TorqueBatch {
  std::array<double*, 3> tau{};
};

/// \brief Inputs of forward_dynamics_batch: \p size states (q, qd) and the joint-side generalized forces tau.
struct ForceBatch {
  std::size_t size = 0;
  std::array<const double*, 3> q{}, qd{}, tau{};
};

/// \brief Output of forward_dynamics_batch: qdd[j][i] is the acceleration of joint j+1 in state i.
struct AccelerationBatch {
  std::array<double*, 3> qdd{};
};

/// \brief How a batch is evaluated.
struct BatchOptions {
  FrictionSign friction = FrictionSign::exact;  ///< as in inverse_dynamics / forward_dynamics
  unsigned threads = 1;  ///< > 1: split the batch into that many chunks, one std::thread each (the caller runs one)
};

namespace detail {

using simd::Lanes;

/// The folded coefficients of a model, broadcast to every lane once per batch.
template <int N> struct PackedModel {
  Lanes m11_0, m11_c, m11_s, m11_c2, m11_s2, m11_q, m11_qq, m11_qc, m11_qs;
  Lanes m12, m13_0, m13_c, m13_s, m22, m23_c, m23_s, m33;
  Lanes S0[3], h0[3], slide_mass, g0[3], viscous[3], coulomb[3], v_eps;

  explicit PackedModel(const Model<double, N>& model) {
    const FoldedCoefficients<double>& k = model.coefficients();
    m11_0 = k.m11_0, m11_c = k.m11_c, m11_s = k.m11_s, m11_c2 = k.m11_c2, m11_s2 = k.m11_s2;
    m11_q = k.m11_q, m11_qq = k.m11_qq, m11_qc = k.m11_qc, m11_qs = k.m11_qs;
    m12 = k.m12, m13_0 = k.m13_0, m13_c = k.m13_c, m13_s = k.m13_s;
    m22 = k.m22, m23_c = k.m23_c, m23_s = k.m23_s, m33 = k.m33;
    for (int j = 0; j < 3; ++j) {
      S0[j] = k.first_moment0(j);
      h0[j] = k.h0(j);
      g0[j] = model.gravity()(j);
      viscous[j] = k.viscous(j);
      coulomb[j] = k.coulomb(j);
    }
    slide_mass = k.slide_mass;
    v_eps = model.friction_regularisation();
  }
};

/// M(q) (upper triangle) and C qd + G + F of kWidth states: the terms shared by inverse and forward dynamics.
struct LaneTerms {
  Lanes M11, M12, M13, M22, M23, M33;
  Lanes C[3], G[3], F[3];  // C(q, qd) qd, G(q), F(qd)
};

/// Coulomb friction coulomb * sgn(v) of friction.hpp, lane by lane: exact (sgn 0 = 0; as coulomb >= 0 this is
/// copysign(coulomb, v) for v != 0, bit for bit) or smooth, coulomb * v / sqrt(v^2 + v_eps^2).
template <bool Smooth> inline Lanes lane_coulomb(const Lanes& coulomb, const Lanes& v, const Lanes& v_eps) {
  if constexpr (Smooth) {
    return coulomb * (v / simd::sqrt(v * v + v_eps * v_eps));
  } else {
    const Lanes signed_coulomb = simd::bit_or(simd::bit_and(v, -0.0), coulomb);
    return simd::bit_and_not(signed_coulomb, simd::equal(v, 0.0));
  }
}

/// Everything but M qdd, for kWidth states: the formulas of mass_matrix.hpp, coriolis.hpp, gravity.hpp and
/// friction.hpp with the zero pattern of scheme N.
///
/// \p Vertical: the model's gravity is along z0 (g0x = g0y = 0). Then q1 does not enter the dynamics: g_C = g0 and
/// the terms of g_Cx, g_Cy are zero, so sin q1 and cos q1 are not needed. They are replaced by 0 * (q1 - q1), which is
/// 0, or NaN where q1 is inf or NaN (as sin and cos would make it), so the results stay those of the general path.
template <int N, bool Smooth, bool Vertical>
inline void lane_terms(const PackedModel<N>& k, const Lanes (&q)[3], const Lanes (&qd)[3], LaneTerms& o) {
  constexpr int U = Model<double, N>::joint3_axis;
  constexpr int D = Model<double, N>::slide_axis;
  Lanes s, c;
  simd::sincos(q[2], s, c);
  const Lanes& q2 = q[1];
  const Lanes C2 = c * c - s * s, S2 = 2.0 * s * c;

  // Mass matrix (mass_matrix.hpp).
  Lanes m11 = k.m11_0;
  if constexpr (N != 3) m11 += k.m11_c * c + k.m11_s * s;
  if constexpr (N != 2) m11 += k.m11_c2 * C2 + k.m11_s2 * S2;
  if constexpr (N == 3) m11 += q2 * (k.m11_q + k.m11_qq * q2 + k.m11_qc * c + k.m11_qs * s);
  o.M11 = m11;
  o.M12 = N == 3 ? k.m12 : Lanes(0.0);
  o.M13 = (N == 2 ? k.m13_0 + k.m13_c * c : k.m13_c * c) + k.m13_s * s;
  o.M22 = k.m22;
  o.M23 = N == 2 ? Lanes(0.0) : k.m23_c * c + k.m23_s * s;
  o.M33 = k.m33;

  // Partials of M in q3 (and q2, scheme 3) and C qd = sum_p qd_p D_p qd - 1/2 e_p qd^T D_p qd (coriolis.hpp).
  Lanes d11;
  if constexpr (N == 1) d11 = (k.m11_s * c - k.m11_c * s) + 2.0 * (k.m11_s2 * C2 - k.m11_c2 * 2.0 * s * c);
  if constexpr (N == 2) d11 = k.m11_s * c - k.m11_c * s;
  if constexpr (N == 3) d11 = 2.0 * (k.m11_s2 * C2 - k.m11_c2 * 2.0 * s * c) + q2 * (k.m11_qs * c - k.m11_qc * s);
  const Lanes d13 = k.m13_s * c - k.m13_c * s;
  Lanes v3[3];
  v3[0] = d11 * qd[0] + d13 * qd[2];
  if constexpr (N != 2) {
    const Lanes d23 = k.m23_s * c - k.m23_c * s;
    v3[1] = d23 * qd[2];
    v3[2] = d13 * qd[0] + d23 * qd[1];
  } else {
    v3[1] = 0.0;
    v3[2] = d13 * qd[0];
  }
  Lanes* cqd = o.C;
  for (int j = 0; j < 3; ++j) cqd[j] = qd[2] * v3[j];
  cqd[2] -= 0.5 * (qd[0] * v3[0] + qd[1] * v3[1] + qd[2] * v3[2]);
  if constexpr (N == 3) {
    const Lanes d2_11 = k.m11_q + 2.0 * k.m11_qq * q2 + k.m11_qc * c + k.m11_qs * s;
    const Lanes v2 = d2_11 * qd[0];
    cqd[0] += qd[1] * v2;
    cqd[1] -= 0.5 * (qd[0] * v2);
  }

  // Gravity (gravity.hpp): g in the column frame, S = S0 + q2 m_s d2 + Rot_u(q3) h0.
  Lanes h[3];
  if constexpr (U == kX) {
    h[0] = k.h0[0];
    h[1] = c * k.h0[1] - s * k.h0[2];
    h[2] = s * k.h0[1] + c * k.h0[2];
  } else {
    h[0] = c * k.h0[0] - s * k.h0[1];
    h[1] = s * k.h0[0] + c * k.h0[1];
    h[2] = k.h0[2];
  }
  if constexpr (Vertical) {
    const Lanes zero = 0.0 * (q[0] - q[0]);  // g_Cx = g_Cy = 0 (NaN for q1 inf or NaN)
    o.G[0] = zero;
    o.G[1] = D == kZ ? Lanes(-(k.slide_mass * k.g0[2])) : zero;
    o.G[2] = U == kX ? zero - k.g0[2] * h[1] : zero;
  } else {
    Lanes s1, c1;
    simd::sincos(q[0], s1, c1);
    const Lanes g[3] = {c1 * k.g0[0] + s1 * k.g0[1], c1 * k.g0[1] - s1 * k.g0[0], k.g0[2]};
    Lanes Sx = k.S0[0] + h[0], Sy = k.S0[1] + h[1];
    if constexpr (D == kX) Sx += q2 * k.slide_mass;
    if constexpr (D == kY) Sy += q2 * k.slide_mass;
    o.G[0] = g[0] * Sy - g[1] * Sx;
    o.G[1] = -(k.slide_mass * g[D]);
    // G3 = -g . (u x h)
    if constexpr (U == kX)
      o.G[2] = g[1] * h[2] - g[2] * h[1];
    else
      o.G[2] = g[0] * h[1] - g[1] * h[0];
  }

  // Friction (friction.hpp).
  for (int j = 0; j < 3; ++j)
    o.F[j] = k.viscous[j] * qd[j] + lane_coulomb<Smooth>(k.coulomb[j], qd[j], k.v_eps);
}

/// tau = M qdd + C qd + G + F for kWidth states.
template <int N, bool Smooth, bool Vertical>
inline void lane_inverse_dynamics(const PackedModel<N>& k, const Lanes (&q)[3], const Lanes (&qd)[3],
                                  const Lanes (&qdd)[3], Lanes (&tau)[3]) {
  LaneTerms t;
  lane_terms<N, Smooth, Vertical>(k, q, qd, t);
  // M qdd row by row, then + C qd + G + F: the order of inverse_dynamics (zero entries of M skipped).
  if constexpr (N == 3) {
    tau[0] = t.M11 * qdd[0] + t.M12 * qdd[1] + t.M13 * qdd[2];
    tau[1] = t.M12 * qdd[0] + t.M22 * qdd[1] + t.M23 * qdd[2];
  } else {
    tau[0] = t.M11 * qdd[0] + t.M13 * qdd[2];
    tau[1] = N == 2 ? t.M22 * qdd[1] : t.M22 * qdd[1] + t.M23 * qdd[2];
  }
  tau[2] = N == 2 ? t.M13 * qdd[0] + t.M33 * qdd[2] : t.M13 * qdd[0] + t.M23 * qdd[1] + t.M33 * qdd[2];
  for (int j = 0; j < 3; ++j) tau[j] = ((tau[j] + t.C[j]) + t.G[j]) + t.F[j];
}

/// qdd = M^-1 (tau - C qd - G - F) for kWidth states, by the cofactors of solve_mass_matrix.
template <int N, bool Smooth, bool Vertical>
inline void lane_forward_dynamics(const PackedModel<N>& k, const Lanes (&q)[3], const Lanes (&qd)[3],
                                  const Lanes (&tau)[3], Lanes (&qdd)[3]) {
  LaneTerms t;
  lane_terms<N, Smooth, Vertical>(k, q, qd, t);
  Lanes b[3];
  for (int j = 0; j < 3; ++j) b[j] = ((tau[j] - t.C[j]) - t.G[j]) - t.F[j];
  const Lanes &b0 = b[0], &b1 = b[1], &b2 = b[2];
  const Lanes &a = t.M11, &c = t.M13, &d = t.M22, &f = t.M33;
  if constexpr (N == 2) {
    const Lanes det = a * f - c * c;
    qdd[0] = (f * b0 - c * b2) / det;
    qdd[1] = b1 / d;
    qdd[2] = (a * b2 - c * b0) / det;
  } else {
    const Lanes &bb = t.M12, &e = t.M23;
    Lanes A00 = d * f - e * e, A01 = c * e, A02 = -(c * d), A11 = a * f - c * c, A12 = -(a * e), A22 = a * d;
    Lanes det = a * A00 + c * A02;
    if constexpr (N == 3) {
      A01 = c * e - bb * f;
      A02 = bb * e - c * d;
      A12 = bb * c - a * e;
      A22 = a * d - bb * bb;
      det = a * A00 + bb * A01 + c * A02;
    }
    const Lanes inv_det = 1.0 / det;
    qdd[0] = inv_det * (A00 * b0 + A01 * b1 + A02 * b2);
    qdd[1] = inv_det * (A01 * b0 + A11 * b1 + A12 * b2);
    qdd[2] = inv_det * (A02 * b0 + A12 * b1 + A22 * b2);
  }
}

/// Runs \p kernel(in[3][3] lanes, out[3] lanes) over states [begin, end): full packets, then one padded packet.
/// \p in are three groups of three arrays, \p out three arrays.
template <typename Kernel>
void for_each_packet(const std::array<std::array<const double*, 3>, 3>& in, const std::array<double*, 3>& out,
                     std::size_t begin, std::size_t end, const Kernel& kernel) {
  constexpr std::size_t W = simd::kWidth;
  Lanes x[3][3], y[3];
  std::size_t i = begin;
  for (; i + W <= end; i += W) {
    for (int a = 0; a < 3; ++a)
      for (int j = 0; j < 3; ++j) x[a][j] = Lanes::load(in[a][j] + i);
    kernel(x[0], x[1], x[2], y);
    for (int j = 0; j < 3; ++j) y[j].store(out[j] + i);
  }
  if (i < end) {
    // The last states, padded with zeros (a harmless state) to one full packet.
    const std::size_t n = end - i;
    double buffer[3][3][W] = {}, result[3][W];
    for (int a = 0; a < 3; ++a)
      for (int j = 0; j < 3; ++j) {
        std::copy(in[a][j] + i, in[a][j] + end, buffer[a][j]);
        x[a][j] = Lanes::load(buffer[a][j]);
      }
    kernel(x[0], x[1], x[2], y);
    for (int j = 0; j < 3; ++j) {
      y[j].store(result[j]);
      std::copy(result[j], result[j] + n, out[j] + i);
    }
  }
}

/// Splits [0, size) into chunks whose boundaries are multiples of the packet width (so that every state is computed
/// exactly as in one thread) and runs \p range(begin, end) on each, the first on the calling thread.
template <typename Range> void run_chunks(std::size_t size, unsigned threads, const Range& range) {
  constexpr std::size_t W = simd::kWidth;
  constexpr std::size_t kMinChunk = 512;  // below this, a thread costs more than it saves
  std::size_t chunks = std::max<std::size_t>(1, std::min<std::size_t>(threads, size / kMinChunk));
  if (chunks <= 1) {
    range(std::size_t(0), size);
    return;
  }
  std::size_t per = (size + chunks - 1) / chunks;
  per = (per + W - 1) / W * W;
  std::vector<std::thread> pool;
  pool.reserve(chunks - 1);
  for (std::size_t c = 1; c < chunks; ++c) {
    const std::size_t b = std::min(size, c * per), e = std::min(size, (c + 1) * per);
    if (b < e) pool.emplace_back([&range, b, e] { range(b, e); });
  }
  range(std::size_t(0), std::min(size, per));
  for (std::thread& t : pool) t.join();
}

/// Calls \p run(smooth, vertical) with std::true_type / std::false_type for the friction sign and for vertical
/// gravity (g0 along z0: the kernels skip sin q1, cos q1).
template <int N, typename Run> void dispatch(const Model<double, N>& model, const BatchOptions& options, Run& run) {
  const bool smooth = options.friction == FrictionSign::smooth;
  const bool vertical = model.gravity().x() == 0.0 && model.gravity().y() == 0.0;
  if (smooth && vertical) run(std::true_type{}, std::true_type{});
  if (smooth && !vertical) run(std::true_type{}, std::false_type{});
  if (!smooth && vertical) run(std::false_type{}, std::true_type{});
  if (!smooth && !vertical) run(std::false_type{}, std::false_type{});
}

}  // namespace detail

/// \brief Inverse dynamics of many states: for every state i,
/// \f[ \tau_i = M(q_i)\ddot q_i + C(q_i,\dot q_i)\dot q_i + G(q_i)
///     + F(\dot q_i), \f]
/// the same as rpr::inverse_dynamics(model, q_i, qd_i, qdd_i, options.friction) to rounding, rpr::simd::kWidth states
/// per instruction. Inputs and outputs are structure of arrays; the output arrays may be input arrays (in place) but
/// must not overlap them otherwise.
/// \param model the manipulator.
/// \param states q, qd, qdd of states.size states.
/// \param out receives tau (three arrays of states.size doubles).
/// \param options friction sign (exact by default) and number of threads (1 by default: no allocation).
template <int N>
void inverse_dynamics_batch(const Model<double, N>& model, const StateBatch& states, const TorqueBatch& out,
                            const BatchOptions& options = {}) {
  const detail::PackedModel<N> k(model);
  const std::array<std::array<const double*, 3>, 3> in = {states.q, states.qd, states.qdd};
  auto run = [&](auto smooth, auto vertical) {
    constexpr bool Smooth = decltype(smooth)::value, Vertical = decltype(vertical)::value;
    const auto kernel = [&k](const simd::Lanes(&q)[3], const simd::Lanes(&qd)[3], const simd::Lanes(&qdd)[3],
                             simd::Lanes(&tau)[3]) {
      detail::lane_inverse_dynamics<N, Smooth, Vertical>(k, q, qd, qdd, tau);
    };
    detail::run_chunks(states.size, options.threads,
                       [&](std::size_t b, std::size_t e) { detail::for_each_packet(in, out.tau, b, e, kernel); });
  };
  detail::dispatch(model, options, run);
}

/// \brief Forward dynamics of many states: for every state i,
/// \f[ \ddot q_i = M(q_i)^{-1}
///     \left(\tau_i - C(q_i,\dot q_i)\dot q_i - G(q_i) - F(\dot q_i)\right), \f]
/// the same as rpr::forward_dynamics(model, q_i, qd_i, tau_i, options.friction) to rounding. Structure of arrays in
/// and out; the output may be input arrays (in place) but must not overlap them otherwise.
/// \param model the manipulator.
/// \param in q, qd, tau of in.size states.
/// \param out receives qdd (three arrays of in.size doubles).
/// \param options friction sign (exact by default; FrictionSign::smooth for integration) and number of threads.
template <int N>
void forward_dynamics_batch(const Model<double, N>& model, const ForceBatch& in, const AccelerationBatch& out,
                            const BatchOptions& options = {}) {
  const detail::PackedModel<N> k(model);
  const std::array<std::array<const double*, 3>, 3> arrays = {in.q, in.qd, in.tau};
  auto run = [&](auto smooth, auto vertical) {
    constexpr bool Smooth = decltype(smooth)::value, Vertical = decltype(vertical)::value;
    const auto kernel = [&k](const simd::Lanes(&q)[3], const simd::Lanes(&qd)[3], const simd::Lanes(&tau)[3],
                             simd::Lanes(&qdd)[3]) {
      detail::lane_forward_dynamics<N, Smooth, Vertical>(k, q, qd, tau, qdd);
    };
    detail::run_chunks(in.size, options.threads,
                       [&](std::size_t b, std::size_t e) { detail::for_each_packet(arrays, out.qdd, b, e, kernel); });
  };
  detail::dispatch(model, options, run);
}

}  // namespace rpr
