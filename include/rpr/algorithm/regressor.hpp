/// \file regressor.hpp
/// \brief Parameter identification: inverse dynamics written linear in a minimal set of base parameters,
/// \f$ \tau = Y(q, \dot q, \ddot q)\, \theta \f$ (docs/identification.md).
///
/// The lengths l1, l2, l3 and the gravity vector g0 are taken as known: they enter the regressor Y. Everything else,
/// the inertial parameters of the links and the payload, the rotor inertias and the viscous and Coulomb friction of
/// the drives, enters through theta, grouped into the combinations that the joint torques can tell apart.
///
/// Each scheme lists its base parameters once, as a table of regressor columns (rpr::Scheme<N>::regressor_columns,
/// followed by the friction columns kFrictionColumns): a name, a meaning, how theta_k is read off the folded
/// coefficients, the folded coefficients that theta_k = 1 stands for, and whether it needs a gravity component to be
/// seen. The regressor, base_parameters(), the names and meanings and identifiable_columns() are all produced from
/// that table.
///
/// Notation (docs/model.md, "Folding the parameters"): J and h are the inertia tensor and the first moment of link 3
/// with the payload about the pivot, in column-frame axes at q3 = 0; S0 is the first moment of all bodies at
/// q2 = q3 = 0 without link 3's rotating part; J1zz, J2zz the inertias of links 1 and 2 about z0; m_s = m2 + m3 the
/// mass carried by the slide (m3 with the payload); r_j = I_rho_j n_j^2, b'_j = n_j^2 b_j, c'_j = |n_j| tau_c_j.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <iterator>
#include <utility>

#include "rpr/algorithm/friction.hpp"
#include "rpr/algorithm/mass_matrix.hpp"

namespace rpr {

/// Number of base parameters of scheme \p N: 18, 15 and 20 for schemes 1, 2 and 3.
template <int N>
inline constexpr int kBaseParameterCount = static_cast<int>(std::size(Scheme<N>::regressor_columns)) + 6;

/// The vector of base parameters theta of scheme \p N.
template <typename Scalar, int N> using BaseParameterVector = Eigen::Matrix<Scalar, kBaseParameterCount<N>, 1>;

/// The regressor Y of scheme \p N: 3 rows (joints) by kBaseParameterCount<N> columns.
template <typename Scalar, int N> using RegressorMatrix = Eigen::Matrix<Scalar, 3, kBaseParameterCount<N>>;

/// \brief The regressor columns of scheme \p N: the scheme's own (rpr::Scheme<N>::regressor_columns), then the
/// friction columns.
template <int N> constexpr const std::array<RegressorColumn, kBaseParameterCount<N>>& regressor_columns();

/// \brief Names of the base parameters of scheme \p N (entry k names theta(k)).
template <int N> constexpr const std::array<const char*, kBaseParameterCount<N>>& base_parameter_names();

/// \brief Meanings of the base parameters of scheme \p N, as combinations of the physical parameters.
template <int N> constexpr const std::array<const char*, kBaseParameterCount<N>>& base_parameter_meanings();

/// \brief The base parameters theta of a model: the identifiable combinations of its link, payload and drive
/// parameters, for which inverse_dynamics(model, q, qd, qdd) = regressor(model, q, qd, qdd) * theta.
///
/// Each entry is read off the folded coefficients (FoldedCoefficients) as its column of the table says; see
/// base_parameter_meanings() and docs/identification.md. For example, in scheme 1
/// \f[ \theta = \left(M_{11,0},\ \tfrac{J_{zz}-J_{yy}}2,\ J_{yz},\ J_{xz},\ J_{xy},\ J_{xx}+r_3,\ h_y,\ h_z,
///     \ m_s + r_2,\ m_s,\ S_{0x}+h_x,\ S_{0y},\ b'_1, b'_2, b'_3,\ c'_1, c'_2, c'_3\right)^T. \f]
/// Non-finite input: none is taken; the model's parameters are finite (Model validates them).
/// \param model the manipulator.
/// \return theta, kBaseParameterCount<N> entries.
template <typename Scalar, int N> BaseParameterVector<Scalar, N> base_parameters(const Model<Scalar, N>& model);

/// \brief The regressor Y(q, qd, qdd) of inverse dynamics in the base parameters:
/// \f[ \tau = M(q)\ddot q + C(q,\dot q)\dot q + G(q) + F(\dot q)
///          = Y(q, \dot q, \ddot q)\, \theta . \f]
///
/// tau is linear in the folded coefficients k: \f$\tau = \sum_c k_c\, \partial\tau/\partial k_c\f$, where
/// \f$\partial\tau/\partial k_c\f$ is \f$M_c \ddot q + C_c(q, \dot q)\dot q\f$ for a coefficient of M (M_c its
/// entry and C_c its Christoffel form), the gravity forces \f$G_c\f$ for a first moment or a mass, and
/// \f$\dot q_j e_j\f$, \f$\mathrm{sgn}(\dot q_j) e_j\f$ for friction. Column k of Y is
/// \f$\sum f\, \partial\tau/\partial k_c\f$ over the coefficients that theta_k = 1 stands for (its table row).
/// The model supplies only the lengths and the gravity vector (and the regularisation velocity of the smooth sign);
/// Y does not depend on its inertial or drive parameters. Fixed size, no allocation.
/// Non-finite input is not checked (no branch on the hot path): the entries that depend on a NaN or an infinity come
/// out NaN or infinite.
/// \param model the manipulator (lengths, gravity).
/// \param q joint positions.
/// \param qd joint velocities.
/// \param qdd joint accelerations.
/// \param mode the friction sign, as in inverse_dynamics (exact by default, sgn 0 = 0).
/// \return the 3 x kBaseParameterCount<N> matrix Y.
template <typename Scalar, int N, typename Q, typename Qd, typename Qdd>
RegressorMatrix<Scalar, N> regressor(const Model<Scalar, N>& model, const Eigen::MatrixBase<Q>& q,
                                     const Eigen::MatrixBase<Qd>& qd, const Eigen::MatrixBase<Qdd>& qdd,
                                     FrictionSign mode = FrictionSign::exact);

/// \brief Which base parameters the joint torques can determine under the model's gravity.
///
/// theta is minimal for a tilted gravity vector (components both along z0 and across it). Some entries are seen by
/// gravity only, and their columns of Y vanish identically when the gravity component they need is zero
/// (RegressorColumn::identified_by):
///  - S_x, S0_y (schemes 1, 3) and S0_x, S0_y (scheme 2) need horizontal gravity: with g0 along z0, G1 = 0 and the
///    horizontal first moment of the arm has no effect on any torque;
///  - m_s in schemes 1 and 2 (vertical slide) needs a vertical component; in scheme 3 it is also an inertia and
///    always identifiable.
/// All other columns are identifiable from the inertial and friction terms alone. Dropping the columns flagged false
/// (and the same entries of theta) leaves a regressor of full column rank on an exciting trajectory.
/// Non-finite input: none is taken; the model's parameters are finite (Model validates them).
/// \param model the manipulator (its gravity vector).
/// \param tolerance a gravity component counts as zero if its size is at most tolerance * |g0| (or |g0| = 0).
/// \return entry k is true if theta(k) is identifiable.
template <typename Scalar, int N>
std::array<bool, kBaseParameterCount<N>> identifiable_columns(const Model<Scalar, N>& model, double tolerance = 1e-9);

namespace detail {

/// The table of scheme N, the scheme's columns followed by the friction columns, and its names and meanings.
template <int N> struct RegressorTable {
  static constexpr std::size_t own = std::size(Scheme<N>::regressor_columns);
  static constexpr std::size_t size = own + std::size(kFrictionColumns);

  template <std::size_t... I> static constexpr std::array<const char*, size> names_of(std::index_sequence<I...>) {
    return {{columns[I].name...}};
  }
  template <std::size_t... I> static constexpr std::array<const char*, size> meanings_of(std::index_sequence<I...>) {
    return {{columns[I].meaning...}};
  }

  static constexpr std::array<RegressorColumn, size> columns =
      join_columns(Scheme<N>::regressor_columns, kFrictionColumns);
  static constexpr std::array<const char*, size> names = names_of(std::make_index_sequence<size>{});
  static constexpr std::array<const char*, size> meanings = meanings_of(std::make_index_sequence<size>{});
};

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

/// Gravity forces of a unit component e_a of h, the first moment of link 3 about the pivot: S += R_u(q3) e_a and
/// G3 = -g . (u x R_u(q3) e_a).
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

/// What the generalized forces per unit of a folded coefficient depend on, for one state.
template <typename S> struct RegressorState {
  S power[3], dpower[3];  ///< q2^p and its derivative in q2, p = 0, 1, 2
  S trig[5], dtrig[5];    ///< 1, cos q3, sin q3, cos 2q3, sin 2q3 and their derivatives in q3
  Vector3<S> qd, qdd;
  Vector3<S> g;     ///< gravity in the column frame
  Vector3<S> sign;  ///< the friction sign of each joint's velocity
  S q2, s, c;       ///< q2, sin q3, cos q3
};

/// Where each coefficient of M stands (docs/model.md, eq. (M)): entry (i, j) of M, times q2^power times trig(q3),
/// one of 1, cos q3, sin q3, cos 2q3, sin 2q3 (0 .. 4). In the order of Coefficient, m11_0 to m33.
struct MassMatrixTerm {
  int i, j, power, trig;
};
inline constexpr MassMatrixTerm kMassMatrixTerms[] = {
    {0, 0, 0, 0}, {0, 0, 0, 1}, {0, 0, 0, 2}, {0, 0, 0, 3}, {0, 0, 0, 4},  // m11_0, m11_c, m11_s, m11_c2, m11_s2
    {0, 0, 1, 0}, {0, 0, 2, 0}, {0, 0, 1, 1}, {0, 0, 1, 2},                // m11_q, m11_qq, m11_qc, m11_qs
    {0, 1, 0, 0}, {0, 2, 0, 0}, {0, 2, 0, 1}, {0, 2, 0, 2},                // m12, m13_0, m13_c, m13_s
    {1, 1, 0, 0}, {1, 2, 0, 1}, {1, 2, 0, 2}, {2, 2, 0, 0}};               // m22, m23_c, m23_s, m33

/// \brief The generalized forces per unit of folded coefficient \p k, \f$\partial\tau/\partial k\f$, added to \p col
/// times \p f (docs/model.md, eq. (M) and (G)).
template <int N, typename S>
void add_coefficient_forces(Vector3<S>& col, Coefficient k, const S& f, const RegressorState<S>& x) {
  constexpr int U = Scheme<N>::joint3_axis, D = Scheme<N>::slide_axis;
  const int i = static_cast<int>(k);
  Vector3<S> t = Vector3<S>::Zero();
  if (k < Coefficient::first_moment0_x) {  // an entry of M: f(q2, q3) = q2^p trig(q3)
    const MassMatrixTerm& m = kMassMatrixTerms[i];
    add_mass_entry(t, m.i, m.j, S(x.power[m.power] * x.trig[m.trig]), S(x.dpower[m.power] * x.trig[m.trig]),
                   S(x.power[m.power] * x.dtrig[m.trig]), x.qd, x.qdd);
  } else if (k <= Coefficient::first_moment0_z) {  // gravity: S = S0 + q2 m_slide d2 + R_u(q3) h0
    add_first_moment(t, x.g, Vector3<S>(Vector3<S>::Unit(i - static_cast<int>(Coefficient::first_moment0_x))));
  } else if (k <= Coefficient::h0_z) {
    add_link3_moment<U>(t, x.g, x.s, x.c, i - static_cast<int>(Coefficient::h0_x));
  } else if (k == Coefficient::slide_mass) {
    add_slide_mass<D>(t, x.g, x.q2);
  } else if (k <= Coefficient::viscous_3) {  // friction: viscous n^2 b and Coulomb |n| tau_c of each drive
    const int j = i - static_cast<int>(Coefficient::viscous_1);
    t(j) = x.qd(j);
  } else {
    const int j = i - static_cast<int>(Coefficient::coulomb_1);
    t(j) = x.sign(j);
  }
  col += f * t;
}

/// The factor of a coefficient term: its number, times the length it names.
template <typename Scalar, int N> Scalar term_factor(const Model<Scalar, N>& model, const CoefficientTerm& term) {
  const Scalar f(term.factor);
  return term.length < 0 ? f : Scalar(f * model.parameters().lengths[static_cast<std::size_t>(term.length)]);
}

}  // namespace detail

template <int N> constexpr const std::array<RegressorColumn, kBaseParameterCount<N>>& regressor_columns() {
  return detail::RegressorTable<N>::columns;
}

template <int N> constexpr const std::array<const char*, kBaseParameterCount<N>>& base_parameter_names() {
  return detail::RegressorTable<N>::names;
}

template <int N> constexpr const std::array<const char*, kBaseParameterCount<N>>& base_parameter_meanings() {
  return detail::RegressorTable<N>::meanings;
}

template <typename Scalar, int N> BaseParameterVector<Scalar, N> base_parameters(const Model<Scalar, N>& model) {
  const FoldedCoefficients<Scalar>& k = model.coefficients();
  BaseParameterVector<Scalar, N> theta;
  for (int i = 0; i < kBaseParameterCount<N>; ++i) {
    const RegressorColumn& col = regressor_columns<N>()[static_cast<std::size_t>(i)];
    Scalar value = Scalar(col.parameter[0].factor) * coefficient(k, col.parameter[0].coefficient);
    if (col.parameter[1].factor != 0)
      value = value + Scalar(col.parameter[1].factor) * coefficient(k, col.parameter[1].coefficient);
    theta(i) = value;
  }
  return theta;
}

template <typename Scalar, int N, typename Q, typename Qd, typename Qdd>
RegressorMatrix<Scalar, N> regressor(const Model<Scalar, N>& model, const Eigen::MatrixBase<Q>& q_arg,
                                     const Eigen::MatrixBase<Qd>& qd_arg, const Eigen::MatrixBase<Qdd>& qdd_arg,
                                     FrictionSign mode) {
  const auto& q = detail::vector3_arg<Scalar>(q_arg);
  const auto& qd = detail::vector3_arg<Scalar>(qd_arg);
  const auto& qdd = detail::vector3_arg<Scalar>(qdd_arg);
  const JointTrig<Scalar> t(q);
  detail::RegressorState<Scalar> x;
  const Scalar &q2 = q(1), &s = t.s3, &c = t.c3, c2 = c * c - s * s, s2 = Scalar(2) * s * c, one(1), zero(0);
  const Scalar power[3] = {one, q2, q2 * q2}, dpower[3] = {zero, one, Scalar(2) * q2};
  const Scalar trig[5] = {one, c, s, c2, s2}, dtrig[5] = {zero, Scalar(-s), c, Scalar(-2 * s2), Scalar(2 * c2)};
  for (int p = 0; p < 3; ++p) x.power[p] = power[p], x.dpower[p] = dpower[p];
  for (int f = 0; f < 5; ++f) x.trig[f] = trig[f], x.dtrig[f] = dtrig[f];
  x.q2 = q2;
  x.s = s;
  x.c = c;
  x.qd = qd;
  x.qdd = qdd;
  x.g = detail::base_to_column(t.s1, t.c1, model.gravity());
  for (int j = 0; j < 3; ++j) x.sign(j) = friction_sign(qd(j), mode, model.friction_regularisation());
  RegressorMatrix<Scalar, N> Y;
  for (int i = 0; i < kBaseParameterCount<N>; ++i) {
    Vector3<Scalar> col = Vector3<Scalar>::Zero();
    for (const CoefficientTerm& term : regressor_columns<N>()[static_cast<std::size_t>(i)].column)
      if (term.factor != 0)
        detail::add_coefficient_forces<N>(col, term.coefficient, detail::term_factor(model, term), x);
    Y.col(i) = col;
  }
  return Y;
}

template <typename Scalar, int N>
std::array<bool, kBaseParameterCount<N>> identifiable_columns(const Model<Scalar, N>& model, double tolerance) {
  const double gx = value_of(model.gravity().x()), gy = value_of(model.gravity().y()),
               gz = value_of(model.gravity().z());
  const double norm = std::sqrt(gx * gx + gy * gy + gz * gz);
  const bool horizontal = norm > 0 && std::sqrt(gx * gx + gy * gy) > tolerance * norm;
  const bool vertical = norm > 0 && std::abs(gz) > tolerance * norm;
  std::array<bool, kBaseParameterCount<N>> ok;
  for (int i = 0; i < kBaseParameterCount<N>; ++i) {
    switch (regressor_columns<N>()[static_cast<std::size_t>(i)].identified_by) {
      case IdentifiedBy::motion:
        ok[static_cast<std::size_t>(i)] = true;
        break;
      case IdentifiedBy::horizontal_gravity:
        ok[static_cast<std::size_t>(i)] = horizontal;
        break;
      case IdentifiedBy::vertical_gravity:
        ok[static_cast<std::size_t>(i)] = vertical;
        break;
    }
  }
  return ok;
}

}  // namespace rpr
