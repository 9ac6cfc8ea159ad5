/// \file regressor.hpp
/// \brief Parameter identification: inverse dynamics written linear in a minimal set of base parameters,
/// \f$ \tau = Y(q, \dot q, \ddot q)\, \theta \f$ (docs/identification.md).
///
/// The lengths l1, l2, l3 and the gravity vector g0 are taken as known: they enter the regressor Y. Everything else,
/// the inertial parameters of the links and the payload, the rotor inertias and the viscous and Coulomb friction of
/// the drives, enters through theta, grouped into the combinations that the joint torques can tell apart.
///
/// Notation (docs/model.md, "Folding the parameters"): J and h are the inertia tensor and the first moment of link 3
/// with the payload about the pivot, in column-frame axes at q3 = 0; S0 is the first moment of all bodies at
/// q2 = q3 = 0 without link 3's rotating part; J1zz, J2zz the inertias of links 1 and 2 about z0; m_s = m2 + m3 the
/// mass carried by the slide (m3 with the payload); r_j = I_rho_j n_j^2, b'_j = n_j^2 b_j, c'_j = |n_j| tau_c_j.
#pragma once

#include <array>
#include <cmath>

#include "rpr/algorithm/friction.hpp"
#include "rpr/algorithm/mass_matrix.hpp"

namespace rpr {

/// \brief The base parameters of scheme \p N: their number, names and meanings (docs/identification.md).
///
/// `names[k]` and `meanings[k]` describe entry k of theta = base_parameters(model), column k of regressor().
template <int N> struct BaseParameterSet;

template <> struct BaseParameterSet<1> {
  static constexpr int size = 18;
  static constexpr std::array<const char*, size> names = {
      "M11_0", "M11_c2", "M11_s2", "M13_c", "M13_s", "M33", "h_y", "h_z", "M22", "m_s", "S_x", "S0_y",
      "b1",    "b2",     "b3",     "c1",    "c2",    "c3"};
  static constexpr std::array<const char*, size> meanings = {
      "J1zz + J2zz + m3 l2^2 + (Jyy + Jzz)/2 + r1",
      "(Jzz - Jyy)/2",
      "Jyz",
      "Jxz",
      "Jxy",
      "Jxx + r3",
      "first moment of link 3 + payload, e_r (q3 = 0)",
      "first moment of link 3 + payload, z0 (q3 = 0)",
      "m2 + m3 + r2",
      "m2 + m3 (slide mass, seen by gravity only)",
      "S0_x + h_x (total first moment along e_t)",
      "S0_y (links 1, 2 and m3 at the pivot, along e_r)",
      "n1^2 b1",
      "n2^2 b2",
      "n3^2 b3",
      "|n1| tau_c1",
      "|n2| tau_c2",
      "|n3| tau_c3"};
};

template <> struct BaseParameterSet<2> {
  static constexpr int size = 15;
  static constexpr std::array<const char*, size> names = {"M11_0", "Jzz", "M33", "h_x", "h_y", "M22", "m_s", "S0_x",
                                                          "S0_y",  "b1",  "b2",  "b3",  "c1",  "c2",  "c3"};
  static constexpr std::array<const char*, size> meanings = {
      "J1zz + J2zz + m3 l2^2 + Jzz + r1",
      "Jzz (link 3 + payload about joint 3's axis)",
      "Jzz + r3",
      "first moment of link 3 + payload, e_t (q3 = 0)",
      "first moment of link 3 + payload, e_r (q3 = 0)",
      "m2 + m3 + r2",
      "m2 + m3 (slide mass, seen by gravity only)",
      "S0_x (links 1, 2 and m3 at the pivot, along e_t)",
      "S0_y (links 1, 2 and m3 at the pivot, along e_r)",
      "n1^2 b1",
      "n2^2 b2",
      "n3^2 b3",
      "|n1| tau_c1",
      "|n2| tau_c2",
      "|n3| tau_c3"};
};

template <> struct BaseParameterSet<3> {
  static constexpr int size = 20;
  static constexpr std::array<const char*, size> names = {
      "M11_0", "M11_c2", "M11_s2", "M13_c", "M13_s", "M33", "m2c2_y", "M12", "h_y", "h_z", "m_s", "M22", "S_x", "S0_y",
      "b1",    "b2",     "b3",     "c1",    "c2",    "c3"};
  static constexpr std::array<const char*, size> meanings = {
      "J1zz + J2zz + (Jyy + Jzz)/2 + r1",
      "(Jzz - Jyy)/2",
      "Jyz",
      "Jxz",
      "Jxy",
      "Jxx + r3",
      "m2 c2_y (link 2 along the slide, q2 = 0)",
      "m2 c2_x + h_x",
      "first moment of link 3 + payload, e_r (q3 = 0)",
      "first moment of link 3 + payload, z0 (q3 = 0)",
      "m2 + m3 (mass carried by the slide)",
      "m2 + m3 + r2",
      "S0_x + h_x (total first moment along e_t)",
      "S0_y (links 1 and 2 at q2 = 0, along e_r)",
      "n1^2 b1",
      "n2^2 b2",
      "n3^2 b3",
      "|n1| tau_c1",
      "|n2| tau_c2",
      "|n3| tau_c3"};
};

/// Number of base parameters of scheme \p N: 18, 15 and 20 for schemes 1, 2 and 3.
template <int N> inline constexpr int kBaseParameterCount = BaseParameterSet<N>::size;

/// The vector of base parameters theta of scheme \p N.
template <typename Scalar, int N> using BaseParameterVector = Eigen::Matrix<Scalar, kBaseParameterCount<N>, 1>;

/// The regressor Y of scheme \p N: 3 rows (joints) by kBaseParameterCount<N> columns.
template <typename Scalar, int N> using RegressorMatrix = Eigen::Matrix<Scalar, 3, kBaseParameterCount<N>>;

/// \brief Names of the base parameters of scheme \p N (entry k names theta(k)).
template <int N> constexpr const std::array<const char*, kBaseParameterCount<N>>& base_parameter_names() {
  return BaseParameterSet<N>::names;
}

/// \brief Meanings of the base parameters of scheme \p N, as combinations of the physical parameters.
template <int N> constexpr const std::array<const char*, kBaseParameterCount<N>>& base_parameter_meanings() {
  return BaseParameterSet<N>::meanings;
}

/// \brief The base parameters theta of a model: the identifiable combinations of its link, payload and drive
/// parameters, for which inverse_dynamics(model, q, qd, qdd) = regressor(model, q, qd, qdd) * theta.
///
/// All entries are read off the folded coefficients (FoldedCoefficients); see BaseParameterSet<N>::meanings and
/// docs/identification.md. For example, in scheme 1
/// \f[ \theta = \left(M_{11,0},\ \tfrac{J_{zz}-J_{yy}}2,\ J_{yz},\ J_{xz},\ J_{xy},\ J_{xx}+r_3,\ h_y,\ h_z,
///     \ m_s + r_2,\ m_s,\ S_{0x}+h_x,\ S_{0y},\ b'_1, b'_2, b'_3,\ c'_1, c'_2, c'_3\right)^T. \f]
/// \param model the manipulator.
/// \return theta, kBaseParameterCount<N> entries.
template <typename Scalar, int N> BaseParameterVector<Scalar, N> base_parameters(const Model<Scalar, N>& model) {
  const FoldedCoefficients<Scalar>& k = model.coefficients();
  BaseParameterVector<Scalar, N> theta;
  int f = 0;  // index of the first friction entry
  if constexpr (N == 1) {
    theta << k.m11_0, k.m11_c2, k.m11_s2, k.m13_c, k.m13_s, k.m33, k.h0.y(), k.h0.z(), k.m22, k.slide_mass,
        Scalar(k.first_moment0.x() + k.h0.x()), k.first_moment0.y(), Scalar(0), Scalar(0), Scalar(0), Scalar(0),
        Scalar(0), Scalar(0);
    f = 12;
  } else if constexpr (N == 2) {
    theta << k.m11_0, k.m13_0, k.m33, k.h0.x(), k.h0.y(), k.m22, k.slide_mass, k.first_moment0.x(),
        k.first_moment0.y(), Scalar(0), Scalar(0), Scalar(0), Scalar(0), Scalar(0), Scalar(0);
    f = 9;
  } else {
    theta << k.m11_0, k.m11_c2, k.m11_s2, k.m13_c, k.m13_s, k.m33, Scalar(k.m11_q / Scalar(2)), k.m12, k.h0.y(),
        k.h0.z(), k.slide_mass, k.m22, Scalar(k.first_moment0.x() + k.h0.x()), k.first_moment0.y(), Scalar(0),
        Scalar(0), Scalar(0), Scalar(0), Scalar(0), Scalar(0);
    f = 14;
  }
  for (int j = 0; j < 3; ++j) {
    theta(f + j) = k.viscous(j);
    theta(f + 3 + j) = k.coulomb(j);
  }
  return theta;
}

namespace detail {

/// \brief Generalized forces M qdd + C qd of an inertial term whose only entries are M_ij = M_ji = f(q2, q3).
///
/// With D_p = df/dq_p (E_ij + E_ji) (E_ii if i = j), C qd = sum_p qd_p D_p qd - 1/2 e_p qd^T D_p qd (docs/model.md).
/// \param f the entry, \param f2 its derivative in q2, \param f3 its derivative in q3.
template <typename S>
void add_mass_entry(Vector3<S>& col, int i, int j, const S& f, const S& f2, const S& f3, const Vector3<S>& qd,
                    const Vector3<S>& qdd) {
  const S fdot = f2 * qd(1) + f3 * qd(2);
  if (i == j) {
    col(i) += f * qdd(i) + fdot * qd(i);
    const S w = S(0.5) * qd(i) * qd(i);
    col(1) -= f2 * w;
    col(2) -= f3 * w;
  } else {
    col(i) += f * qdd(j) + fdot * qd(j);
    col(j) += f * qdd(i) + fdot * qd(i);
    const S w = qd(i) * qd(j);
    col(1) -= f2 * w;
    col(2) -= f3 * w;
  }
}

/// Gravity forces of a unit first moment v added to S (column frame): V = -g . S, G1 = g_x v_y - g_y v_x.
template <typename S> void add_first_moment(Vector3<S>& col, const Vector3<S>& g, const Vector3<S>& v) {
  col(0) += g.x() * v.y() - g.y() * v.x();
}

/// Gravity forces of a unit component e_a of h, the first moment of link 3 about the pivot: S += Rot_u(q3) e_a and
/// G3 = -g . (u x Rot_u(q3) e_a).
template <int U, typename S>
void add_link3_moment(Vector3<S>& col, const Vector3<S>& g, const S& s3, const S& c3, int a) {
  Vector3<S> e = Vector3<S>::Zero();
  e(a) = S(1);
  const Vector3<S> h = rotate_about<U>(s3, c3, e);
  add_first_moment(col, g, h);
  col(2) -= g.dot(axis_cross<U>(h));
}

/// Gravity forces of the slide mass: S += q2 d2, G2 = -g . d2.
template <int D, typename S> void add_slide_mass(Vector3<S>& col, const Vector3<S>& g, const S& q2) {
  Vector3<S> v = Vector3<S>::Zero();
  v(D) = q2;
  add_first_moment(col, g, v);
  col(1) -= g(D);
}

}  // namespace detail

/// \brief The regressor Y(q, qd, qdd) of inverse dynamics in the base parameters:
/// \f[ \tau = M(q)\ddot q + C(q,\dot q)\dot q + G(q) + F(\dot q)
///          = Y(q, \dot q, \ddot q)\, \theta . \f]
///
/// Column k is the generalized force of theta_k = 1 with all other base parameters 0: for an inertial parameter,
/// \f$ M_k \ddot q + C_k(q, \dot q)\dot q \f$ with \f$ M_k = \partial M / \partial \theta_k \f$ and C_k its
/// Christoffel form, plus the gravity forces \f$ G_k = \partial G / \partial \theta_k \f$ if the parameter is a
/// first moment or a mass; for friction, \f$ \dot q_j e_j \f$ (viscous) and \f$ \mathrm{sgn}(\dot q_j) e_j \f$
/// (Coulomb). The model supplies only the lengths and the gravity vector (and the regularisation velocity of the
/// smooth sign); Y does not depend on its inertial or drive parameters. Fixed size, no allocation.
/// \param model the manipulator (lengths, gravity).
/// \param q joint positions.
/// \param qd joint velocities.
/// \param qdd joint accelerations.
/// \param mode the friction sign, as in inverse_dynamics (exact by default, sgn 0 = 0).
/// \return the 3 x kBaseParameterCount<N> matrix Y.
template <typename Scalar, int N>
RegressorMatrix<Scalar, N> regressor(const Model<Scalar, N>& model, const Vector3<Scalar>& q,
                                     const Vector3<Scalar>& qd, const Vector3<Scalar>& qdd,
                                     FrictionSign mode = FrictionSign::exact) {
  using S = Scalar;
  using ModelT = Model<Scalar, N>;
  constexpr int U = ModelT::joint3_axis;
  constexpr int D = ModelT::slide_axis;
  using detail::add_first_moment;
  using detail::add_link3_moment;
  using detail::add_mass_entry;
  using detail::add_slide_mass;

  const JointTrig<S> t(q);
  const S &s = t.s3, &c = t.c3, q2 = q(1);
  const S C2 = c * c - s * s, S2 = S(2) * s * c;  // cos 2q3, sin 2q3
  const S zero(0), one(1), two(2);
  const Vector3<S> g = detail::base_to_column(t.s1, t.c1, model.gravity());

  RegressorMatrix<S, N> Y = RegressorMatrix<S, N>::Zero();
  Vector3<S> col;
  int k = 0;
  // Start a new column, run the body that fills it, store it.
  auto column = [&](auto&& fill) {
    col.setZero();
    fill();
    Y.col(k++) = col;
  };
  if constexpr (N == 1) {
    const S l2 = model.l2();
    column([&] { add_mass_entry(col, 0, 0, one, zero, zero, qd, qdd); });                 // M11_0
    column([&] { add_mass_entry(col, 0, 0, C2, zero, S(-two * S2), qd, qdd); });            // M11_c2
    column([&] { add_mass_entry(col, 0, 0, S2, zero, S(two * C2), qd, qdd); });             // M11_s2
    column([&] { add_mass_entry(col, 0, 2, c, zero, S(-s), qd, qdd); });                  // M13_c
    column([&] { add_mass_entry(col, 0, 2, s, zero, c, qd, qdd); });                      // M13_s
    column([&] { add_mass_entry(col, 2, 2, one, zero, zero, qd, qdd); });                 // M33
    column([&] {                                                                           // h_y
      add_mass_entry(col, 0, 0, S(two * l2 * c), zero, S(-two * l2 * s), qd, qdd);
      add_mass_entry(col, 1, 2, c, zero, S(-s), qd, qdd);
      add_link3_moment<U>(col, g, s, c, kY);
    });
    column([&] {  // h_z
      add_mass_entry(col, 0, 0, S(-two * l2 * s), zero, S(-two * l2 * c), qd, qdd);
      add_mass_entry(col, 1, 2, S(-s), zero, S(-c), qd, qdd);
      add_link3_moment<U>(col, g, s, c, kZ);
    });
    column([&] { add_mass_entry(col, 1, 1, one, zero, zero, qd, qdd); });                 // M22
    column([&] { add_slide_mass<D>(col, g, q2); });                                       // m_s
    column([&] { add_first_moment(col, g, Vector3<S>(one, zero, zero)); });               // S_x
    column([&] { add_first_moment(col, g, Vector3<S>(zero, one, zero)); });               // S0_y
  } else if constexpr (N == 2) {
    const S l2 = model.l2();
    column([&] { add_mass_entry(col, 0, 0, one, zero, zero, qd, qdd); });  // M11_0
    column([&] { add_mass_entry(col, 0, 2, one, zero, zero, qd, qdd); });  // Jzz
    column([&] { add_mass_entry(col, 2, 2, one, zero, zero, qd, qdd); });  // M33
    column([&] {                                                            // h_x
      add_mass_entry(col, 0, 0, S(two * l2 * s), zero, S(two * l2 * c), qd, qdd);
      add_mass_entry(col, 0, 2, S(l2 * s), zero, S(l2 * c), qd, qdd);
      add_link3_moment<U>(col, g, s, c, kX);
    });
    column([&] {  // h_y
      add_mass_entry(col, 0, 0, S(two * l2 * c), zero, S(-two * l2 * s), qd, qdd);
      add_mass_entry(col, 0, 2, S(l2 * c), zero, S(-l2 * s), qd, qdd);
      add_link3_moment<U>(col, g, s, c, kY);
    });
    column([&] { add_mass_entry(col, 1, 1, one, zero, zero, qd, qdd); });    // M22
    column([&] { add_slide_mass<D>(col, g, q2); });                          // m_s
    column([&] { add_first_moment(col, g, Vector3<S>(one, zero, zero)); });  // S0_x
    column([&] { add_first_moment(col, g, Vector3<S>(zero, one, zero)); });  // S0_y
  } else {
    column([&] { add_mass_entry(col, 0, 0, one, zero, zero, qd, qdd); });       // M11_0
    column([&] { add_mass_entry(col, 0, 0, C2, zero, S(-two * S2), qd, qdd); });  // M11_c2
    column([&] { add_mass_entry(col, 0, 0, S2, zero, S(two * C2), qd, qdd); });   // M11_s2
    column([&] { add_mass_entry(col, 0, 2, c, zero, S(-s), qd, qdd); });        // M13_c
    column([&] { add_mass_entry(col, 0, 2, s, zero, c, qd, qdd); });            // M13_s
    column([&] { add_mass_entry(col, 2, 2, one, zero, zero, qd, qdd); });       // M33
    column([&] { add_mass_entry(col, 0, 0, S(two * q2), two, zero, qd, qdd); });    // m2c2_y
    column([&] { add_mass_entry(col, 0, 1, one, zero, zero, qd, qdd); });       // M12
    column([&] {                                                                 // h_y
      add_mass_entry(col, 0, 0, S(two * q2 * c), S(two * c), S(-two * q2 * s), qd, qdd);
      add_mass_entry(col, 1, 2, S(-s), zero, S(-c), qd, qdd);
      add_link3_moment<U>(col, g, s, c, kY);
    });
    column([&] {  // h_z
      add_mass_entry(col, 0, 0, S(-two * q2 * s), S(-two * s), S(-two * q2 * c), qd, qdd);
      add_mass_entry(col, 1, 2, S(-c), zero, s, qd, qdd);
      add_link3_moment<U>(col, g, s, c, kZ);
    });
    column([&] {  // m_s
      add_mass_entry(col, 0, 0, S(q2 * q2), S(two * q2), zero, qd, qdd);
      add_slide_mass<D>(col, g, q2);
    });
    column([&] { add_mass_entry(col, 1, 1, one, zero, zero, qd, qdd); });    // M22
    column([&] { add_first_moment(col, g, Vector3<S>(one, zero, zero)); });  // S_x
    column([&] { add_first_moment(col, g, Vector3<S>(zero, one, zero)); });  // S0_y
  }
  // Friction: viscous n^2 b and Coulomb |n| tau_c of each drive.
  for (int j = 0; j < 3; ++j) {
    Y(j, k + j) = qd(j);
    Y(j, k + 3 + j) = friction_sign(qd(j), mode, model.friction_regularisation());
  }
  return Y;
}

/// \brief Which base parameters the joint torques can determine under the model's gravity.
///
/// theta is minimal for a tilted gravity vector (components both along z0 and across it). Some entries are seen by
/// gravity only, and their columns of Y vanish identically when the gravity component they need is zero:
///  - S_x, S0_y (schemes 1, 3) and S0_x, S0_y (scheme 2) need horizontal gravity: with g0 along z0, G1 = 0 and the
///    horizontal first moment of the arm has no effect on any torque;
///  - m_s in schemes 1 and 2 (vertical slide) needs a vertical component; in scheme 3 it is also an inertia and
///    always identifiable.
/// All other columns are identifiable from the inertial and friction terms alone. Dropping the columns flagged false
/// (and the same entries of theta) leaves a regressor of full column rank on an exciting trajectory.
/// \param model the manipulator (its gravity vector).
/// \param tolerance a gravity component counts as zero if its size is at most tolerance * |g0| (or |g0| = 0).
/// \return entry k is true if theta(k) is identifiable.
template <typename Scalar, int N>
std::array<bool, kBaseParameterCount<N>> identifiable_columns(const Model<Scalar, N>& model,
                                                              double tolerance = 1e-9) {
  std::array<bool, kBaseParameterCount<N>> ok;
  ok.fill(true);
  const double gx = value_of(model.gravity().x()), gy = value_of(model.gravity().y()),
               gz = value_of(model.gravity().z());
  const double norm = std::sqrt(gx * gx + gy * gy + gz * gz);
  const bool horizontal = norm > 0 && std::sqrt(gx * gx + gy * gy) > tolerance * norm;
  const bool vertical = norm > 0 && std::abs(gz) > tolerance * norm;
  if constexpr (N == 1) {
    ok[9] = vertical;     // m_s
    ok[10] = horizontal;  // S_x
    ok[11] = horizontal;  // S0_y
  } else if constexpr (N == 2) {
    ok[6] = vertical;    // m_s
    ok[7] = horizontal;  // S0_x
    ok[8] = horizontal;  // S0_y
  } else {
    ok[12] = horizontal;  // S_x
    ok[13] = horizontal;  // S0_y
  }
  return ok;
}

}  // namespace rpr
