/// \file scheme2.hpp
/// \brief Scheme 2 (the paper's Fig. 2): a column turning about z0 (q1), a carriage sliding vertically on it (q2),
/// a horizontal arm of length l2, and at its end link 3 (length l3) turning about a vertical axis in the horizontal
/// plane (q3; stretched along the arm at q3 = 0, counter-clockwise seen from above for q3 > 0): a horizontal 2R arm
/// on a vertical slide.
///
/// Everything that is particular to this scheme is here: its frames in the column frame (the slide and the arm
/// are those of rpr/schemes/vertical_slide.hpp), the zero pattern of its mass matrix, how the parameters fold into
/// the coefficients of M, the branches and the reach of its inverse kinematics, the blocks of its Jacobian and the
/// columns of its regressor. The algorithms (rpr/algorithm/) read these through rpr::Scheme<2>.
#pragma once

#include <cmath>

#include "rpr/schemes/vertical_slide.hpp"

namespace rpr {

/// \brief Scheme 2: vertical slide, horizontal elbow (docs/model.md, "Scheme 2").
///
/// Zero pattern: M12 = M23 = 0, so q2 decouples from (q1, q3); M11 has the first harmonic of q3 only, M13 a constant.
template <> struct Scheme<2> : detail::VerticalSlideArm, MassMatrixPattern<kM11FirstHarmonic | kM13Constant> {
  static constexpr int number = 2;

  // ---- Frames in the column frame C (axes e_t, e_r, z0) ------------------------------------------------------------

  static constexpr int joint3_axis = kZ;  ///< u = z0: link 3 turns in the horizontal plane
  /// Gripper O3 relative to the pivot at q3 = 0: link 3 stretched along the arm.
  template <typename S> static Vector3<S> gripper0(const S& l3) { return {S(0), l3, S(0)}; }
  /// R_C2: frame 2 in the column frame (A_2 of docs/model.md).
  template <typename S> static Matrix3<S> R_C2() { return detail::rotation_rows<S>(0, -1, 0, 1, 0, 0, 0, 0, 1); }
  /// R_C3(0): frame 3 in the column frame at q3 = 0; R_C3(q3) = R_u(q3) R_C3(0).
  template <typename S> static Matrix3<S> R_C3_zero() { return detail::rotation_rows<S>(1, 0, 0, 0, 0, 1, 0, -1, 0); }

  // ---- Folding -------------------------------------------------------------------------------------------------

  /// \brief The coefficients of M11, M13 and M33 (docs/model.md, scheme 2): pivot p = (0, l2, q2), u = z0, so only
  /// link 3's inertia J_zz about its own axis enters.
  ///
  /// \f[ M_{11} = J_{1zz} + J_{2zz} + m_3 l_2^2 + J_{zz} + r_1 + 2 l_2 (h_y c + h_x s),\quad
  ///     M_{13} = J_{zz} + l_2 (h_y c + h_x s),\quad M_{33} = J_{zz} + r_3 \f]
  /// \param in the bodies in the column frame and l2.
  /// \param k receives the coefficients; its rotor terms k.rotor are read.
  template <typename S> static void fold_mass_matrix(const FoldInput<S>& in, FoldedCoefficients<S>& k) {
    const S& Jzz = in.J(2, 2);
    k.m11_0 = in.link1.inertia(2, 2) + in.link2.inertia(2, 2) + in.m3 * in.l2 * in.l2 + Jzz + k.rotor(0);
    k.m11_c = S(2) * in.l2 * in.h.y();
    k.m11_s = S(2) * in.l2 * in.h.x();
    k.m13_0 = Jzz;
    k.m13_c = in.l2 * in.h.y();
    k.m13_s = in.l2 * in.h.x();
    k.m33 = Jzz + k.rotor(2);
  }

  // ---- Inverse kinematics ---------------------------------------------------------------------------------------

  /// \brief The reach: a horizontal 2R arm (l2, l3) reaches distances from the joint-1 axis in
  /// [|l2 - l3|, l2 + l3]; the height is set by the slide.
  static Reach reach(double /*l1*/, double l2, double l3) {
    return {Reach::Coordinate::radius, std::abs(l2 - l3), l2 + l3, "|l2 - l3|", "l2 + l3"};
  }

  /// \brief Every joint solution of the horizontal 2R arm on the vertical slide: \f$q_2 = z\f$,
  /// \f$c_3 = (\rho^2 - l_2^2 - l_3^2)/(2 l_2 l_3)\f$, \f$s_3 = \pm\sqrt{1 - c_3^2}\f$ (the two elbows),
  /// \f$q_1 = \varphi - \mathrm{atan2}(l_3 s_3, l_2 + l_3 c_3)\f$: up to 2 solutions.
  /// \param t the target.
  /// \param push called as push(q1, q2, q3) for each solution.
  template <typename S, typename Push> static void inverse_kinematics(const IkTarget<S>& t, Push&& push) {
    using std::atan2;
    const double L2 = value_of(t.l2), L3 = value_of(t.l3);
    S c3 = (t.x * t.x + t.y * t.y - t.l2 * t.l2 - t.l3 * t.l3) / (S(2) * t.l2 * t.l3), s3;
    const double tol = detail::ik_tolerance<S>(1 + (t.rho_value * t.rho_value + L2 * L2 + L3 * L3) / (2 * L2 * L3), 8);
    if (!detail::complement(c3, s3, tol)) return;
    if (t.on_axis) {  // l2 = l3 and the arm folded back onto the axis: q1 is free
      push(t.phi, t.z, S(detail::kPi));
      return;
    }
    push(S(t.phi - atan2(t.l3 * s3, t.l2 + t.l3 * c3)), t.z, S(atan2(s3, c3)));
    if (value_of(s3) != 0) push(S(t.phi - atan2(-t.l3 * s3, t.l2 + t.l3 * c3)), t.z, S(atan2(-s3, c3)));
  }

  /// \brief The column-frame position Jacobian
  /// \f$J_C = [-(l_2 + l_3 c_3), 0, -l_3 c_3;\ -l_3 s_3, 0, -l_3 s_3;\ 0, 1, 0]\f$ as its blocks:
  /// \f$\det J = -l_2 l_3 s_3\f$.
  template <typename S>
  static detail::JacobianBlocks<S> jacobian_blocks(const S& l2, const S& l3, const S& /*q2*/, const S& s3,
                                                   const S& c3) {
    detail::JacobianBlocks<S> b;
    b.L = l2 + l3;
    b.a = S(1);  // the slide alone moves the gripper vertically
    b.ra = kZ, b.ca = 1;
    b.rb[0] = kX, b.rb[1] = kY, b.cb[0] = 0, b.cb[1] = 2;
    b.B << -(l2 + l3 * c3) / b.L, -c3, -l3 * s3 / b.L, -s3;
    b.det = -l2 * l3 * s3;
    return b;
  }
  /// The 1x1 block is the slide's constant 1: joint 1 never decouples.
  static constexpr Singularity axis_singularity = Singularity::none;
  /// The 2x2 block B is singular at sin q3 = 0: the arm stretched or folded.
  static constexpr Singularity block_singularity = Singularity::elbow_stretched_or_folded;

  // ---- Regressor: the base parameters, before the friction columns (docs/identification.md) --------------------

  static constexpr std::array<RegressorColumn, 9> regressor_columns = {{
      own_column("M11_0", "J1zz + J2zz + m3 l2^2 + Jzz + r1", Coefficient::m11_0),
      own_column("Jzz", "Jzz (link 3 + payload about joint 3's axis)", Coefficient::m13_0),
      own_column("M33", "Jzz + r3", Coefficient::m33),
      image_column("h_x", "first moment of link 3 + payload, e_t (q3 = 0)", Coefficient::h0_x,
                   {Coefficient::m11_s, 2, 1}, {Coefficient::m13_s, 1, 1}, {Coefficient::h0_x, 1}),
      image_column("h_y", "first moment of link 3 + payload, e_r (q3 = 0)", Coefficient::h0_y,
                   {Coefficient::m11_c, 2, 1}, {Coefficient::m13_c, 1, 1}, {Coefficient::h0_y, 1}),
      own_column("M22", "m2 + m3 + r2", Coefficient::m22),
      own_column("m_s", "m2 + m3 (slide mass, seen by gravity only)", Coefficient::slide_mass,
                 IdentifiedBy::vertical_gravity),
      own_column("S0_x", "S0_x (links 1, 2 and m3 at the pivot, along e_t)", Coefficient::first_moment0_x,
                 IdentifiedBy::horizontal_gravity),
      own_column("S0_y", "S0_y (links 1, 2 and m3 at the pivot, along e_r)", Coefficient::first_moment0_y,
                 IdentifiedBy::horizontal_gravity),
  }};
};

}  // namespace rpr
