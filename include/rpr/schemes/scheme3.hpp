/// \file scheme3.hpp
/// \brief Scheme 3 (the paper's Fig. 3): a column of height l1 turning about z0 (q1), at its top a horizontal slide
/// along the arm direction (q2, the distance of joint 3 from the column axis), and at its end link 3 (length l3)
/// pitching about a horizontal axis across the slide (q3, its elevation: radially outward at q3 = 0, rising for
/// q3 > 0).
///
/// Everything that is particular to this scheme is here: its frames in the column frame, the zero pattern of its
/// mass matrix, how the parameters fold into the coefficients of M, the branches and the reach of its inverse
/// kinematics, the blocks of its Jacobian, the columns of its regressor, and where its example arm's centres of mass
/// sit. The algorithms (rpr/algorithm/) read these through rpr::Scheme<3>.
#pragma once

#include <array>
#include <cmath>

#include "rpr/schemes/common.hpp"

namespace rpr {

/// \brief Scheme 3: horizontal slide, pitching end link (docs/model.md, "Scheme 3").
///
/// Zero pattern: the full matrix but for a constant in M13; M11 has the second harmonic of q3 and grows with the
/// radius q2, so M depends on q2 too.
template <>
struct Scheme<3> : detail::AxisAndArmJacobian, MassMatrixPattern<kM11SecondHarmonic | kM11DependsOnQ2 | kM12 | kM23> {
  static constexpr int number = 3;

  // ---- Frames in the column frame C (axes e_t, e_r, z0) ------------------------------------------------------------

  static constexpr int slide_axis = kY;   ///< d2 = e_r: q2 is the radius of joint 3
  static constexpr int joint3_axis = kX;  ///< u = e_t: q3 is the elevation of link 3
  /// Which of l1, l2, l3 enter the kinematics: l2 does not (the radius is q2 alone).
  static constexpr std::array<bool, 3> uses_length = {true, false, true};
  /// Pivot (origin of frame 2, on joint 3's axis) at q2 = 0: on the column axis at the column's top.
  template <typename S> static Vector3<S> pivot0(const S& l1, const S& /*l2*/) { return {S(0), S(0), l1}; }
  /// Origin of frame 1: the column's top.
  template <typename S> static Vector3<S> origin1(const S& l1) { return {S(0), S(0), l1}; }
  /// Gripper O3 relative to the pivot at q3 = 0: link 3 points radially outward.
  template <typename S> static Vector3<S> gripper0(const S& l3) { return {S(0), l3, S(0)}; }
  /// R_C1: frame 1 in the column frame (A_1 of docs/model.md: y1 points down the column).
  template <typename S> static Matrix3<S> R_C1() { return detail::rotation_rows<S>(1, 0, 0, 0, 0, 1, 0, -1, 0); }
  /// R_C2: frame 2 in the column frame.
  template <typename S> static Matrix3<S> R_C2() { return detail::rotation_rows<S>(0, 0, 1, 0, -1, 0, 1, 0, 0); }
  /// R_C3(0): frame 3 in the column frame at q3 = 0; R_C3(q3) = R_u(q3) R_C3(0).
  template <typename S> static Matrix3<S> R_C3_zero() { return detail::rotation_rows<S>(0, 1, 0, 0, 0, 1, 1, 0, 0); }

  // ---- Folding -------------------------------------------------------------------------------------------------

  /// \brief The coefficients of M11, M12, M13, M23 and M33 (docs/model.md, scheme 3): pivot p = (0, q2, l1),
  /// u = e_t, d2 = e_r, so M11 grows with the radius q2.
  ///
  /// \f[ M_{11} = J_{1zz} + J_{2zz} + \tfrac12(J_{yy} + J_{zz}) + r_1 + \tfrac12(J_{zz} - J_{yy}) C_2 + J_{yz} S_2
  ///     + q_2 (2 m_2 c_{2y} + (m_2 + m_3) q_2 + 2 h_y c - 2 h_z s),\quad M_{12} = m_2 c_{2x} + h_x, \f]
  /// \f[ M_{13} = J_{xz} c + J_{xy} s,\quad M_{23} = -(h_z c + h_y s),\quad M_{33} = J_{xx} + r_3 \f]
  /// with c2 link 2's centre of mass at q2 = 0.
  /// \param in the bodies in the column frame.
  /// \param k receives the coefficients; its rotor terms k.rotor are read.
  template <typename S> static void fold_mass_matrix(const FoldInput<S>& in, FoldedCoefficients<S>& k) {
    const S& m2 = in.link2.mass;
    k.m11_0 = in.link1.inertia(2, 2) + in.link2.inertia(2, 2) + (in.J(1, 1) + in.J(2, 2)) / S(2) + k.rotor(0);
    k.m11_c2 = (in.J(2, 2) - in.J(1, 1)) / S(2);
    k.m11_s2 = in.J(1, 2);
    k.m11_q = S(2) * m2 * in.link2.com.y();
    k.m11_qq = m2 + in.m3;
    k.m11_qc = S(2) * in.h.y();
    k.m11_qs = S(-2) * in.h.z();
    k.m12 = m2 * in.link2.com.x() + in.h.x();
    k.m13_c = in.J(0, 2);
    k.m13_s = in.J(0, 1);
    k.m23_c = -in.h.z();
    k.m23_s = -in.h.y();
    k.m33 = in.J(0, 0) + k.rotor(2);
  }

  // ---- Inverse kinematics ---------------------------------------------------------------------------------------

  /// \brief The reach: the gripper's height l1 + l3 sin q3 lies in [l1 - l3, l1 + l3]; its distance from the
  /// joint-1 axis is set by the slide.
  static Reach reach(double l1, double /*l2*/, double l3) {
    return {Reach::Coordinate::height, l1 - l3, l1 + l3, "l1 - l3", "l1 + l3"};
  }

  /// \brief Every joint solution of \f$O_3 = R_z(q_1)(0,\ R,\ l_1 + l_3 s_3)\f$, \f$R = q_2 + l_3 c_3\f$:
  /// \f$s_3 = (z - l_1)/l_3\f$, \f$c_3 = \pm\sqrt{1 - s_3^2}\f$, \f$R = \pm\rho\f$ with \f$q_1 = \varphi\f$ or
  /// \f$\varphi + \pi\f$, \f$q_2 = R - l_3 c_3\f$: up to 4 solutions.
  /// \param t the target.
  /// \param push called as push(q1, q2, q3) for each solution.
  template <typename S, typename Push> static void inverse_kinematics(const IkTarget<S>& t, Push&& push) {
    using std::atan2;
    const double tol = detail::ik_tolerance<S>(1 + (std::abs(value_of(t.z)) + value_of(t.l1)) / value_of(t.l3), 8);
    S s3 = (t.z - t.l1) / t.l3, c3;
    if (!detail::complement(s3, c3, tol)) return;
    const S elevation = atan2(s3, c3), mirrored = atan2(s3, S(-c3));  // the two signs of cos q3
    for (int branch = 0; branch < (t.on_axis ? 1 : 2); ++branch) {    // R = +rho (q1 = phi), R = -rho (phi + pi)
      const S R = branch == 0 ? t.rho : S(-t.rho);
      const S q1 = branch == 0 ? t.phi : S(t.phi + S(detail::kPi));
      push(q1, S(R - t.l3 * c3), elevation);
      if (value_of(c3) != 0) push(q1, S(R + t.l3 * c3), mirrored);
    }
  }

  /// \brief The column-frame position Jacobian \f$J_C = [-R, 0, 0;\ 0, 1, -l_3 s_3;\ 0, 0, l_3 c_3]\f$,
  /// \f$R = q_2 + l_3 c_3\f$, as its blocks: \f$\det J = -l_3 c_3 (q_2 + l_3 c_3)\f$.
  template <typename S>
  static detail::JacobianBlocks<S> jacobian_blocks(const S& l2, const S& l3, const S& q2, const S& s3, const S& c3) {
    return detail::axis_and_arm_blocks(l2, l3, S(q2 + l3 * c3), S(1), S(-s3), S(0), c3, c3);
  }

  // ---- Regressor: the base parameters, before the friction columns (docs/identification.md) --------------------

  static constexpr std::array<RegressorColumn, 14> regressor_columns = detail::join_columns(
      std::array<RegressorColumn, 1>{{own_column("M11_0", "J1zz + J2zz + (Jyy + Jzz)/2 + r1", Coefficient::m11_0)}},
      kPitchingLink3Columns,
      std::array<RegressorColumn, 8>{{
          {"m2c2_y",
           "m2 c2_y (link 2 along the slide, q2 = 0)",
           IdentifiedBy::motion,
           {{Coefficient::m11_q, 0.5}},
           {{Coefficient::m11_q, 2}}},
          own_column("M12", "m2 c2_x + h_x", Coefficient::m12),
          image_column("h_y", "first moment of link 3 + payload, e_r (q3 = 0)", Coefficient::h0_y,
                       {Coefficient::m11_qc, 2}, {Coefficient::m23_s, -1}, {Coefficient::h0_y, 1}),
          image_column("h_z", "first moment of link 3 + payload, z0 (q3 = 0)", Coefficient::h0_z,
                       {Coefficient::m11_qs, -2}, {Coefficient::m23_c, -1}, {Coefficient::h0_z, 1}),
          image_column("m_s", "m2 + m3 (mass carried by the slide)", Coefficient::slide_mass, {Coefficient::m11_qq, 1},
                       {Coefficient::slide_mass, 1}),
          own_column("M22", "m2 + m3 + r2", Coefficient::m22),
          kPitchingLink3FirstMomentColumn,
          own_column("S0_y", "S0_y (links 1 and 2 at q2 = 0, along e_r)", Coefficient::first_moment0_y,
                     IdentifiedBy::horizontal_gravity),
      }});

  // ---- Where the links' centres of mass sit (frame-i coordinates) ------------------------------------------------

  /// \brief The paper's uniform links (its r_iu): the column's middle, link 2 at its frame origin, link 3's middle.
  /// \param l the lengths l1, l2, l3.
  template <typename S> static std::array<Vector3<S>, 3> paper_centres_of_mass(const std::array<S, 3>& l) {
    const S half(0.5);
    return {Vector3<S>(S(0), half * l[0], S(0)), Vector3<S>::Zero(), Vector3<S>(S(0), S(0), -half * l[2])};
  }

  /// \brief The example arm's centres of mass: near the middle of each link, slightly off its axis.
  /// \param l the lengths l1, l2, l3.
  static std::array<Vector3d, 3> example_centres_of_mass(const std::array<double, 3>& l) {
    return {Vector3d(0.01, 0.5 * l[0], -0.015), Vector3d(0.02, -0.01, -0.15), Vector3d(0.008, -0.01, -0.45 * l[2])};
  }
};

}  // namespace rpr
