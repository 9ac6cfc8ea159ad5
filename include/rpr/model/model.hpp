/// \file model.hpp
/// \brief The model of one manipulator: its parameters and the coefficients folded from them once.
///
/// All per-call algorithms (kinematics, mass_matrix, coriolis_matrix, gravity_torque, inverse_dynamics,
/// forward_dynamics, ...) take a `const Model&` and do no allocation; everything that depends only on the parameters
/// lives here, computed when the model is built (docs/model.md, "Folded coefficients").
#pragma once

#include <string>

#include "rpr/model/parameters.hpp"
#include "rpr/schemes/scheme.hpp"
#include "rpr/model/validation.hpp"

namespace rpr {

/// \brief Coefficients of M(q) and G(q) that depend on the parameters only (docs/model.md, eq. (M) and (G)).
///
/// With s = sin q3, c = cos q3, C2 = cos 2q3, S2 = sin 2q3:
/// \f[ M_{11} = k_0 + k_c c + k_s s + k_{c2} C_2 + k_{s2} S_2 + q_2 (k_q + k_{qq} q_2 + k_{qc} c + k_{qs} s) \f]
/// \f[ M_{12} = k_{12},\; M_{13} = k_{13,0} + k_{13,c} c + k_{13,s} s,\; M_{22} = k_{22},\;
///     M_{23} = k_{23,c} c + k_{23,s} s,\; M_{33} = k_{33} \f]
/// Rotor terms I_rho n^2 are included in k_0, k_22, k_33. Terms a scheme does not have are zero and skipped.
template <typename Scalar> struct FoldedCoefficients {
  Scalar m11_0{0}, m11_c{0}, m11_s{0}, m11_c2{0}, m11_s2{0};
  Scalar m11_q{0}, m11_qq{0}, m11_qc{0}, m11_qs{0};
  Scalar m12{0};
  Scalar m13_0{0}, m13_c{0}, m13_s{0};
  Scalar m22{0};
  Scalar m23_c{0}, m23_s{0};
  Scalar m33{0};
  /// First moment sum(m c) of all bodies in the column frame at q2 = 0, without link 3's rotating part.
  Vector3<Scalar> first_moment0{Vector3<Scalar>::Zero()};
  /// First moment of link 3 with payload about the pivot, column frame, q3 = 0: h0 = m3 r0.
  Vector3<Scalar> h0{Vector3<Scalar>::Zero()};
  /// Mass carried by the slide: links 2, 3 and payload.
  Scalar slide_mass{0};
  /// Reflected rotor inertias I_rho_j n_j^2.
  Vector3<Scalar> rotor{Vector3<Scalar>::Zero()};
  /// Friction at the joint: viscous n^2 b and Coulomb |n| tau_c.
  Vector3<Scalar> viscous{Vector3<Scalar>::Zero()};
  Vector3<Scalar> coulomb{Vector3<Scalar>::Zero()};
};

/// \brief A body expressed in the column frame: mass, first moment about a reference point, inertia about that point.
template <typename Scalar> struct ColumnBody {
  Scalar mass{0};
  Vector3<Scalar> first_moment{Vector3<Scalar>::Zero()};  ///< m (c - reference)
  Matrix3<Scalar> inertia{Matrix3<Scalar>::Zero()};       ///< about the reference point, column axes
  Vector3<Scalar> com{Vector3<Scalar>::Zero()};           ///< c - reference
};

/// \brief A manipulator of scheme \p SchemeN (1, 2, 3: the paper's Fig. 1-3) with scalar type \p Scalar_.
///
/// Build it from Parameters (validated; ParameterError names the bad field). set_payload() and set_gravity() change
/// what a grasp or a tilted base changes, and refold only what depends on it.
template <typename Scalar_, int SchemeN> class Model {
  static_assert(SchemeN >= 1 && SchemeN <= 3, "the schemes are 1, 2 and 3");

 public:
  using Scalar = Scalar_;
  using Traits = SchemeTraits<SchemeN>;
  static constexpr int scheme = SchemeN;
  static constexpr int slide_axis = Traits::slide_axis;
  static constexpr int joint3_axis = Traits::joint3_axis;

  explicit Model(const Parameters<Scalar>& parameters) : p_(parameters) {
    validate(p_);
    fold_links12();
    fold_drives();
    fold_link3();
    check_joint3_inertia();
  }

  const Parameters<Scalar>& parameters() const { return p_; }
  const FoldedCoefficients<Scalar>& coefficients() const { return k_; }
  const Vector3<Scalar>& gravity() const { return p_.gravity; }
  const Scalar& friction_regularisation() const { return p_.friction_regularisation; }
  Scalar l1() const { return p_.lengths[0]; }
  Scalar l2() const { return p_.lengths[1]; }
  Scalar l3() const { return p_.lengths[2]; }

  /// \brief Grasp or release: replaces the payload (validated) and refolds link 3's terms only.
  void set_payload(const RigidBody<Scalar>& payload) {
    detail::validate_body(payload, "payload", true);
    p_.payload = payload;
    fold_link3();
    check_joint3_inertia();
  }

  /// \brief A new gravity vector in the base frame (the base stands on a slope). Nothing needs refolding.
  void set_gravity(const Vector3<Scalar>& g) {
    detail::require_finite_vector(g, "gravity");
    p_.gravity = g;
  }

  /// \brief The regularisation velocity of the smooth friction sign (joint side, > 0).
  void set_friction_regularisation(const Scalar& v) {
    detail::require_positive(value_of(v), "friction_regularisation");
    p_.friction_regularisation = v;
  }

  /// \brief Link 3 together with the payload, about the pivot (the origin of frame 2), column axes, q3 = 0.
  const ColumnBody<Scalar>& link3_with_payload() const { return body3_; }

  /// \brief Total mass of the links and the payload.
  Scalar total_mass() const { return p_.links[0].mass + p_.links[1].mass + body3_.mass; }

 private:
  /// A body given in a frame (rotation R and origin o in the column frame) as a ColumnBody about \p reference.
  static ColumnBody<Scalar> to_column(const RigidBody<Scalar>& b, const Matrix3<Scalar>& R, const Vector3<Scalar>& o,
                                      const Vector3<Scalar>& reference) {
    ColumnBody<Scalar> out;
    out.mass = b.mass;
    out.com = o + R * b.com - reference;
    out.first_moment = b.mass * out.com;
    // Parallel-axis (Huygens-Steiner) theorem: J = K + m (|r|^2 E - r r^T).
    const Matrix3<Scalar> K = R * b.inertia * R.transpose();
    out.inertia = K + b.mass * (out.com.squaredNorm() * Matrix3<Scalar>::Identity() - out.com * out.com.transpose());
    return out;
  }

  void fold_links12() {
    const Vector3<Scalar> origin = Vector3<Scalar>::Zero();
    const Vector3<Scalar> p0 = Traits::template pivot0<Scalar>(l1(), l2());
    // Links 1 and 2 about the base origin, which lies on the axis of joint 1.
    body1_ = to_column(p_.links[0], Traits::template R_C1<Scalar>(), Traits::template origin1<Scalar>(l1()), origin);
    body2_ = to_column(p_.links[1], Traits::template R_C2<Scalar>(), p0, origin);
  }

  void fold_drives() {
    for (int j = 0; j < 3; ++j) {
      const Drive<Scalar>& d = p_.drives[j];
      k_.rotor(j) = d.rotor_inertia * d.gear_ratio * d.gear_ratio;
      k_.viscous(j) = d.viscous * d.gear_ratio * d.gear_ratio;
      using std::abs;
      k_.coulomb(j) = d.coulomb * abs(d.gear_ratio);
    }
  }

  /// Everything that depends on link 3 or the payload, and the coefficient set (cheap: a few dozen flops).
  void fold_link3() {
    const Vector3<Scalar> origin = Vector3<Scalar>::Zero();
    const Matrix3<Scalar> R3 = Traits::template R_C3_zero<Scalar>();
    const Vector3<Scalar> o3 = Traits::template gripper0<Scalar>(l3());
    const ColumnBody<Scalar> link3 = to_column(p_.links[2], R3, o3, origin);
    const ColumnBody<Scalar> load = to_column(p_.payload, R3, o3, origin);
    body3_.mass = link3.mass + load.mass;
    body3_.first_moment = link3.first_moment + load.first_moment;
    body3_.inertia = link3.inertia + load.inertia;
    body3_.com = body3_.first_moment / body3_.mass;
    fold_coefficients();
  }

  void fold_coefficients() {
    const Scalar m2 = body2_.mass, m3 = body3_.mass;
    const Vector3<Scalar>& h = body3_.first_moment;
    const Matrix3<Scalar>& J = body3_.inertia;
    const Vector3<Scalar> p0 = Traits::template pivot0<Scalar>(l1(), l2());
    const Scalar J1zz = body1_.inertia(2, 2);
    const Scalar J2zz = body2_.inertia(2, 2);  // at q2 = 0
    FoldedCoefficients<Scalar> k;
    k.rotor = k_.rotor;
    k.viscous = k_.viscous;
    k.coulomb = k_.coulomb;
    k.slide_mass = m2 + m3;
    k.h0 = h;
    k.first_moment0 = body1_.first_moment + body2_.first_moment + m3 * p0;
    k.m22 = m2 + m3 + k.rotor(1);
    if constexpr (SchemeN == 1) {
      // Pivot p = (0, l2, q2), u = e_t; derivation in docs/model.md, scheme 1.
      k.m11_0 = J1zz + J2zz + m3 * l2() * l2() + (J(1, 1) + J(2, 2)) / Scalar(2) + k.rotor(0);
      k.m11_c = Scalar(2) * l2() * h.y();
      k.m11_s = Scalar(-2) * l2() * h.z();
      k.m11_c2 = (J(2, 2) - J(1, 1)) / Scalar(2);
      k.m11_s2 = J(1, 2);
      k.m13_c = J(0, 2);
      k.m13_s = J(0, 1);
      k.m23_c = h.y();
      k.m23_s = -h.z();
      k.m33 = J(0, 0) + k.rotor(2);
    } else if constexpr (SchemeN == 2) {
      // Pivot p = (0, l2, q2), u = z0: only J_zz of link 3 about its axis enters.
      k.m11_0 = J1zz + J2zz + m3 * l2() * l2() + J(2, 2) + k.rotor(0);
      k.m11_c = Scalar(2) * l2() * h.y();
      k.m11_s = Scalar(2) * l2() * h.x();
      k.m13_0 = J(2, 2);
      k.m13_c = l2() * h.y();
      k.m13_s = l2() * h.x();
      k.m33 = J(2, 2) + k.rotor(2);
    } else {
      // Pivot p = (0, q2, l1), u = e_t, d2 = e_r: M11 grows with the radius q2.
      const Vector3<Scalar> c2 = body2_.com;  // link 2's centre of mass at q2 = 0
      k.m11_0 = J1zz + J2zz + (J(1, 1) + J(2, 2)) / Scalar(2) + k.rotor(0);
      k.m11_c2 = (J(2, 2) - J(1, 1)) / Scalar(2);
      k.m11_s2 = J(1, 2);
      k.m11_q = Scalar(2) * m2 * c2.y();
      k.m11_qq = m2 + m3;
      k.m11_qc = Scalar(2) * h.y();
      k.m11_qs = Scalar(-2) * h.z();
      k.m12 = m2 * c2.x() + h.x();
      k.m13_c = J(0, 2);
      k.m13_s = J(0, 1);
      k.m23_c = -h.z();
      k.m23_s = -h.y();
      k.m33 = J(0, 0) + k.rotor(2);
    }
    k_ = k;
  }

  void check_joint3_inertia() const {
    // M33 is constant; zero would make M singular (a point mass on joint 3's axis and no rotor).
    if (!(value_of(k_.m33) > 0))
      throw ParameterError("links[2].inertia",
                           "link 3 with the payload has no moment of inertia about joint 3's axis and drives[2] has no "
                           "rotor inertia: the mass matrix is singular");
  }

  Parameters<Scalar> p_;
  ColumnBody<Scalar> body1_, body2_, body3_;
  FoldedCoefficients<Scalar> k_;
};

template <int N> using Modeld = Model<double, N>;
template <int N> using Modelf = Model<float, N>;
using Model1d = Model<double, 1>;
using Model2d = Model<double, 2>;
using Model3d = Model<double, 3>;

}  // namespace rpr
