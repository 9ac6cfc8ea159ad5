/// \file scheme1.hpp
/// \brief Scheme 1 (the paper's Fig. 1): a column turning about z0 (q1), a carriage sliding vertically on it (q2,
/// the height of the arm), a horizontal arm of length l2, and at its end link 3 (length l3) pitching about a
/// horizontal axis across the arm (q3; straight up at q3 = 0, tipping toward the column for q3 > 0).
///
/// Everything that is particular to this scheme is here: its frames in the column frame (the slide and the arm
/// are those of rpr/schemes/vertical_slide.hpp), the zero pattern of its mass matrix, how the parameters fold into
/// the coefficients of M, the branches and the reach of its inverse kinematics, the blocks of its Jacobian and the
/// columns of its regressor. The algorithms (rpr/algorithm/) read these through rpr::Scheme<1>.
#pragma once

#include <algorithm>
#include <cmath>

#include "rpr/schemes/vertical_slide.hpp"

namespace rpr {

/// \brief Scheme 1: vertical slide, pitching end link (docs/model.md, "Scheme 1").
///
/// Zero pattern: M12 = 0 and no constant in M13; M11 has both harmonics of q3 and does not depend on q2.
template <>
struct Scheme<1> : detail::VerticalSlideArm,
                   detail::AxisAndArmJacobian,
                   MassMatrixPattern<kM11FirstHarmonic | kM11SecondHarmonic | kM23> {
  static constexpr int number = 1;

  // ---- Frames in the column frame C (axes e_t, e_r, z0) ------------------------------------------------------------

  static constexpr int joint3_axis = kX;  ///< u = e_t: link 3 pitches
  /// Gripper O3 relative to the pivot at q3 = 0: link 3 points straight up.
  template <typename S> static Vector3<S> gripper0(const S& l3) { return {S(0), S(0), l3}; }
  /// R_C2: frame 2 in the column frame (A_2 of docs/model.md).
  template <typename S> static Matrix3<S> R_C2() { return detail::rotation_rows<S>(0, 0, 1, 1, 0, 0, 0, 1, 0); }
  /// R_C3(0): frame 3 in the column frame at q3 = 0; R_C3(q3) = R_u(q3) R_C3(0).
  template <typename S> static Matrix3<S> R_C3_zero() { return detail::rotation_rows<S>(0, -1, 0, 1, 0, 0, 0, 0, 1); }

  // ---- Folding -------------------------------------------------------------------------------------------------

  /// \brief The coefficients of M11, M13, M23 and M33 (docs/model.md, scheme 1): pivot p = (0, l2, q2), u = e_t.
  ///
  /// \f[ M_{11} = J_{1zz} + J_{2zz} + m_3 l_2^2 + \tfrac12(J_{yy} + J_{zz}) + r_1 + 2 l_2 (h_y c - h_z s)
  ///     + \tfrac12(J_{zz} - J_{yy}) C_2 + J_{yz} S_2,\quad M_{13} = J_{xz} c + J_{xy} s,\quad
  ///     M_{23} = h_y c - h_z s,\quad M_{33} = J_{xx} + r_3 \f]
  /// \param in the bodies in the column frame and l2.
  /// \param k receives the coefficients; its rotor terms k.rotor are read.
  template <typename S> static void fold_mass_matrix(const FoldInput<S>& in, FoldedCoefficients<S>& k) {
    k.m11_0 = in.link1.inertia(2, 2) + in.link2.inertia(2, 2) + in.m3 * in.l2 * in.l2 +
              (in.J(1, 1) + in.J(2, 2)) / S(2) + k.rotor(0);
    k.m11_c = S(2) * in.l2 * in.h.y();
    k.m11_s = S(-2) * in.l2 * in.h.z();
    k.m11_c2 = (in.J(2, 2) - in.J(1, 1)) / S(2);
    k.m11_s2 = in.J(1, 2);
    k.m13_c = in.J(0, 2);
    k.m13_s = in.J(0, 1);
    k.m23_c = in.h.y();
    k.m23_s = -in.h.z();
    k.m33 = in.J(0, 0) + k.rotor(2);
  }

  // ---- Inverse kinematics ---------------------------------------------------------------------------------------

  /// \brief The reach: the gripper's distance from the joint-1 axis, |l2 - l3 sin q3|, lies in
  /// [max(0, l2 - l3), l2 + l3]; its height is set by the slide.
  static Reach reach(double /*l1*/, double l2, double l3) {
    return {Reach::Coordinate::radius, std::max(0.0, l2 - l3), l2 + l3, "max(0, l2 - l3)", "l2 + l3"};
  }

  /// \brief Every joint solution of \f$O_3 = R_z(q_1)(0,\ r,\ q_2 + l_3 c_3)\f$, \f$r = l_2 - l_3 s_3\f$:
  /// \f$r = \pm\rho\f$ with \f$q_1 = \varphi\f$ or \f$\varphi + \pi\f$, \f$s_3 = (l_2 - r)/l_3\f$,
  /// \f$c_3 = \pm\sqrt{1 - s_3^2}\f$, \f$q_2 = z - l_3 c_3\f$: up to 4 solutions.
  /// \param t the target.
  /// \param push called as push(q1, q2, q3) for each solution.
  template <typename S, typename Push> static void inverse_kinematics(const IkTarget<S>& t, Push&& push) {
    using std::atan2;
    const double tol = detail::ik_tolerance<S>(1 + (value_of(t.l2) + t.rho_value) / value_of(t.l3), 8);
    for (int branch = 0; branch < (t.on_axis ? 1 : 2); ++branch) {  // r = +rho (q1 = phi), r = -rho (phi + pi)
      const S r = branch == 0 ? t.rho : S(-t.rho);
      S s3 = (t.l2 - r) / t.l3, c3;
      if (!detail::complement(s3, c3, tol)) continue;
      const S q1 = branch == 0 ? t.phi : S(t.phi + S(detail::kPi));
      push(q1, S(t.z - t.l3 * c3), S(atan2(s3, c3)));
      if (value_of(c3) != 0) push(q1, S(t.z + t.l3 * c3), S(atan2(s3, S(-c3))));
    }
  }

  /// \brief The column-frame position Jacobian \f$J_C = [-r, 0, 0;\ 0, 0, -l_3 c_3;\ 0, 1, -l_3 s_3]\f$,
  /// \f$r = l_2 - l_3 s_3\f$, as its blocks: \f$\det J = -l_3 c_3 (l_2 - l_3 s_3)\f$.
  template <typename S>
  static detail::JacobianBlocks<S> jacobian_blocks(const S& l2, const S& l3, const S& /*q2*/, const S& s3,
                                                   const S& c3) {
    return detail::axis_and_arm_blocks(l2, l3, S(l2 - l3 * s3), S(0), S(-c3), S(1), S(-s3), c3);
  }

  // ---- Regressor: the base parameters, before the friction columns (docs/identification.md) --------------------

  static constexpr std::array<RegressorColumn, 12> regressor_columns = detail::join_columns(
      std::array<RegressorColumn, 1>{
          {own_column("M11_0", "J1zz + J2zz + m3 l2^2 + (Jyy + Jzz)/2 + r1", Coefficient::m11_0)}},
      kPitchingLink3Columns,
      std::array<RegressorColumn, 6>{{
          image_column("h_y", "first moment of link 3 + payload, e_r (q3 = 0)", Coefficient::h0_y,
                       {Coefficient::m11_c, 2, 1}, {Coefficient::m23_c, 1}, {Coefficient::h0_y, 1}),
          image_column("h_z", "first moment of link 3 + payload, z0 (q3 = 0)", Coefficient::h0_z,
                       {Coefficient::m11_s, -2, 1}, {Coefficient::m23_s, -1}, {Coefficient::h0_z, 1}),
          own_column("M22", "m2 + m3 + r2", Coefficient::m22),
          own_column("m_s", "m2 + m3 (slide mass, seen by gravity only)", Coefficient::slide_mass,
                     IdentifiedBy::vertical_gravity),
          kPitchingLink3FirstMomentColumn,
          own_column("S0_y", "S0_y (links 1, 2 and m3 at the pivot, along e_r)", Coefficient::first_moment0_y,
                     IdentifiedBy::horizontal_gravity),
      }});
};

}  // namespace rpr
