/// \file scheme1.hpp
/// \brief Scheme 1 (the paper's Fig. 1): a column turning about z0 (q1), a carriage sliding vertically on it (q2,
/// the height of the arm), a horizontal arm of length l2, and at its end link 3 (length l3) pitching about a
/// horizontal axis across the arm (q3; straight up at q3 = 0, tipping toward the column for q3 > 0).
///
/// Everything that is particular to this scheme is here: its frames in the column frame, the zero pattern of its
/// mass matrix, how the parameters fold into the coefficients of M, the branches and the reach of its inverse
/// kinematics, the blocks of its Jacobian, the columns of its regressor, and where its example arm's centres of
/// mass sit. The algorithms (rpr/algorithm/) read these through rpr::Scheme<1>.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>

#include "rpr/schemes/common.hpp"

namespace rpr {

/// \brief Scheme 1: vertical slide, pitching end link (docs/model.md, "Scheme 1").
template <> struct Scheme<1> {
  static constexpr int number = 1;

  // ---- Geometry in the column frame C (axes e_t, e_r, z0) --------------------------------------------------------

  static constexpr int slide_axis = kZ;   ///< d2 = z0: q2 is the height of the arm
  static constexpr int joint3_axis = kX;  ///< u = e_t: link 3 pitches
  /// Which of l1, l2, l3 enter the kinematics: l1 does not (the arm's height is q2 alone).
  static constexpr std::array<bool, 3> uses_length = {false, true, true};

  /// Pivot (origin of frame 2, on joint 3's axis) at q2 = 0: the end of the horizontal arm l2.
  template <typename S> static Vector3<S> pivot0(const S& /*l1*/, const S& l2) { return {S(0), l2, S(0)}; }
  /// Origin of frame 1.
  template <typename S> static Vector3<S> origin1(const S& /*l1*/) { return Vector3<S>::Zero(); }
  /// Gripper O3 relative to the pivot at q3 = 0: link 3 points straight up.
  template <typename S> static Vector3<S> gripper0(const S& l3) { return {S(0), S(0), l3}; }
  /// R_C1: frame 1 in the column frame.
  template <typename S> static Matrix3<S> R_C1() { return Matrix3<S>::Identity(); }
  /// R_C2: frame 2 in the column frame (A_2 of docs/model.md).
  template <typename S> static Matrix3<S> R_C2() {
    Matrix3<S> R;
    R << 0, 0, 1, 1, 0, 0, 0, 1, 0;
    return R;
  }
  /// R_C3(0): frame 3 in the column frame at q3 = 0; R_C3(q3) = R_u(q3) R_C3(0).
  template <typename S> static Matrix3<S> R_C3_zero() {
    Matrix3<S> R;
    R << 0, -1, 0, 1, 0, 0, 0, 0, 1;
    return R;
  }

  // ---- Zero pattern of M(q) (FoldedCoefficients) -----------------------------------------------------------------

  static constexpr bool m11_first_harmonic = true;   ///< M11 has k_c cos q3 + k_s sin q3
  static constexpr bool m11_second_harmonic = true;  ///< M11 has k_c2 cos 2q3 + k_s2 sin 2q3
  static constexpr bool m11_depends_on_q2 = false;   ///< M11 has q2 (k_q + k_qq q2 + k_qc c + k_qs s)
  static constexpr bool has_m12 = false;             ///< M12 = k_12 (else 0)
  static constexpr bool has_m13_constant = false;    ///< M13 has k_13,0
  static constexpr bool has_m23 = true;              ///< M23 = k_23,c c + k_23,s s (else 0)

  /// \brief The coefficients of M11, M13, M23 and M33 (docs/model.md, scheme 1): pivot p = (0, l2, q2), u = e_t.
  ///
  /// \f[ M_{11} = J_{1zz} + J_{2zz} + m_3 l_2^2 + \tfrac12(J_{yy} + J_{zz}) + r_1 + 2 l_2 (h_y c - h_z s)
  ///     + \tfrac12(J_{zz} - J_{yy}) C_2 + J_{yz} S_2,\quad M_{13} = J_{xz} c + J_{xy} s,\quad
  ///     M_{23} = h_y c - h_z s,\quad M_{33} = J_{xx} + r_3 \f]
  /// \param link1 link 1 about the base origin, column axes.
  /// \param link2 link 2 about the base origin at q2 = 0.
  /// \param link3 link 3 with the payload about the pivot at q3 = 0.
  /// \param l the lengths l1, l2, l3.
  /// \param k receives the coefficients; its rotor terms k.rotor are read.
  template <typename S>
  static void fold_mass_matrix(const ColumnBody<S>& link1, const ColumnBody<S>& link2, const ColumnBody<S>& link3,
                               const std::array<S, 3>& l, FoldedCoefficients<S>& k) {
    const Vector3<S>& h = link3.first_moment;
    const Matrix3<S>& J = link3.inertia;
    const S& l2 = l[1];
    k.m11_0 = link1.inertia(2, 2) + link2.inertia(2, 2) + link3.mass * l2 * l2 + (J(1, 1) + J(2, 2)) / S(2) +
              k.rotor(0);
    k.m11_c = S(2) * l2 * h.y();
    k.m11_s = S(-2) * l2 * h.z();
    k.m11_c2 = (J(2, 2) - J(1, 1)) / S(2);
    k.m11_s2 = J(1, 2);
    k.m13_c = J(0, 2);
    k.m13_s = J(0, 1);
    k.m23_c = h.y();
    k.m23_s = -h.z();
    k.m33 = J(0, 0) + k.rotor(2);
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
    const double L2 = value_of(t.l2), L3 = value_of(t.l3);
    const double tol = detail::ik_tolerance<S>(1 + (L2 + t.rho_value) / L3, 8);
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
    detail::JacobianBlocks<S> b;
    b.L = l2 + l3;
    const S radius = l2 - l3 * s3;
    b.a = -radius / b.L;
    b.ra = kX, b.ca = 0;
    b.rb[0] = kY, b.rb[1] = kZ, b.cb[0] = 1, b.cb[1] = 2;
    b.B << S(0), -c3, S(1), -s3;
    b.det = -radius * l3 * c3;
    return b;
  }
  /// The 1x1 block a vanishes on the joint-1 axis (r = 0).
  static constexpr Singularity axis_singularity = Singularity::gripper_on_joint1_axis;
  /// The 2x2 block B is singular at cos q3 = 0: link 3 horizontal, joint 3 moves the gripper vertically.
  static constexpr Singularity block_singularity = Singularity::link3_along_slide;

  // ---- Regressor: the base parameters, before the friction columns (docs/identification.md) --------------------

  static constexpr RegressorColumn regressor_columns[12] = {
      {"M11_0", "J1zz + J2zz + m3 l2^2 + (Jyy + Jzz)/2 + r1", IdentifiedBy::motion,
       {{Coefficient::m11_0, 1}}, {{Coefficient::m11_0, 1}}},
      {"M11_c2", "(Jzz - Jyy)/2", IdentifiedBy::motion, {{Coefficient::m11_c2, 1}}, {{Coefficient::m11_c2, 1}}},
      {"M11_s2", "Jyz", IdentifiedBy::motion, {{Coefficient::m11_s2, 1}}, {{Coefficient::m11_s2, 1}}},
      {"M13_c", "Jxz", IdentifiedBy::motion, {{Coefficient::m13_c, 1}}, {{Coefficient::m13_c, 1}}},
      {"M13_s", "Jxy", IdentifiedBy::motion, {{Coefficient::m13_s, 1}}, {{Coefficient::m13_s, 1}}},
      {"M33", "Jxx + r3", IdentifiedBy::motion, {{Coefficient::m33, 1}}, {{Coefficient::m33, 1}}},
      {"h_y", "first moment of link 3 + payload, e_r (q3 = 0)", IdentifiedBy::motion, {{Coefficient::h0_y, 1}},
       {{Coefficient::m11_c, 2, 1}, {Coefficient::m23_c, 1}, {Coefficient::h0_y, 1}}},
      {"h_z", "first moment of link 3 + payload, z0 (q3 = 0)", IdentifiedBy::motion, {{Coefficient::h0_z, 1}},
       {{Coefficient::m11_s, -2, 1}, {Coefficient::m23_s, -1}, {Coefficient::h0_z, 1}}},
      {"M22", "m2 + m3 + r2", IdentifiedBy::motion, {{Coefficient::m22, 1}}, {{Coefficient::m22, 1}}},
      {"m_s", "m2 + m3 (slide mass, seen by gravity only)", IdentifiedBy::vertical_gravity,
       {{Coefficient::slide_mass, 1}}, {{Coefficient::slide_mass, 1}}},
      {"S_x", "S0_x + h_x (total first moment along e_t)", IdentifiedBy::horizontal_gravity,
       {{Coefficient::first_moment0_x, 1}, {Coefficient::h0_x, 1}}, {{Coefficient::first_moment0_x, 1}}},
      {"S0_y", "S0_y (links 1, 2 and m3 at the pivot, along e_r)", IdentifiedBy::horizontal_gravity,
       {{Coefficient::first_moment0_y, 1}}, {{Coefficient::first_moment0_y, 1}}},
  };

  // ---- Where the links' centres of mass sit (frame-i coordinates) ------------------------------------------------

  /// \brief The paper's uniform links (its r_iu): the column's middle, the arm's middle, link 3's middle.
  /// \param l the lengths l1, l2, l3.
  template <typename S> static std::array<Vector3<S>, 3> paper_centres_of_mass(const std::array<S, 3>& l) {
    const S half(0.5);
    return {Vector3<S>(S(0), S(0), half * l[0]), Vector3<S>(-half * l[1], S(0), S(0)),
            Vector3<S>(S(0), S(0), -half * l[2])};
  }

  /// \brief The example arm's centres of mass: near the middle of each link, slightly off its axis.
  /// \param l the lengths l1, l2, l3.
  static std::array<Vector3d, 3> example_centres_of_mass(const std::array<double, 3>& l) {
    return {Vector3d(0.01, -0.015, 0.5 * l[0]), Vector3d(-0.5 * l[1], 0.012, -0.02),
            Vector3d(0.008, -0.01, -0.45 * l[2])};
  }
};

}  // namespace rpr
