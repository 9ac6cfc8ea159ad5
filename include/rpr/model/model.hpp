/// \file model.hpp
/// \brief The model of one manipulator: its parameters and the coefficients folded from them once.
///
/// All per-call algorithms (kinematics, mass_matrix, coriolis_matrix, gravity_torque, inverse_dynamics,
/// forward_dynamics, ...) take a `const Model&` and do no allocation; everything that depends only on the parameters
/// lives here, computed when the model is built (docs/model.md, "Folding the parameters"). What differs between the
/// schemes comes from rpr::Scheme<N> (rpr/schemes/schemeN.hpp).
#pragma once

#include <array>
#include <string>

#include <utility>

#include "rpr/parameters/coefficients.hpp"
#include "rpr/parameters/drive_mass.hpp"
#include "rpr/parameters/parameters.hpp"
#include "rpr/parameters/validation.hpp"
#include "rpr/schemes/registry.hpp"

namespace rpr {

/// \brief A manipulator of scheme \p SchemeN (1, 2, 3: the paper's Fig. 1-3) with scalar type \p Scalar_.
///
/// Build it from Parameters (validated; ParameterError names the bad field). set_payload() and set_gravity() change
/// what a grasp or a tilted base changes, and refold only what depends on it.
template <typename Scalar_, int SchemeN> class Model {
 public:
  using Scalar = Scalar_;
  using SchemeT = Scheme<SchemeN>;
  static constexpr int scheme = SchemeN;

  /// \brief Validates \p parameters and folds them.
  ///
  /// Non-finite input: a NaN or an infinity in any field (but the infinite bounds of a JointLimit, which mean no
  /// limit) throws ParameterError naming it; so does a value outside its physical range (parameter_ranges()).
  /// \param parameters the manipulator's parameters (copied).
  /// \throws ParameterError naming the first invalid field.
  explicit Model(const Parameters<Scalar>& parameters);

  /// \brief The parameters the model was built from (with the current payload and gravity).
  const Parameters<Scalar>& parameters() const { return p_; }
  /// \brief The folded coefficients of M(q), G(q) and the friction.
  const FoldedCoefficients<Scalar>& coefficients() const { return k_; }
  /// \brief g0 in the base frame [m/s^2].
  const Vector3<Scalar>& gravity() const { return p_.gravity; }
  /// \brief v_eps of the smooth friction sign [rad/s or m/s].
  const Scalar& friction_regularisation() const { return p_.friction_regularisation; }
  Scalar l1() const { return p_.lengths[0]; }  ///< l1 [m]
  Scalar l2() const { return p_.lengths[1]; }  ///< l2 [m]
  Scalar l3() const { return p_.lengths[2]; }  ///< l3 [m]

  /// \brief Grasp or release: replaces the payload (validated) and refolds link 3's terms only.
  ///
  /// Non-finite input, or any invalid payload: ParameterError naming the field; the model is left unchanged.
  /// \param payload the new payload, in frame 3 (mass 0: none).
  void set_payload(const RigidBody<Scalar>& payload);

  /// \brief A new gravity vector in the base frame (the base stands on a slope). Nothing needs refolding.
  ///
  /// Non-finite input, or a component outside the physical range: ParameterError("gravity[k]"); the model is left
  /// unchanged.
  /// \param g g0 [m/s^2], finite.
  void set_gravity(const Vector3<Scalar>& g);

  /// \brief The regularisation velocity of the smooth friction sign (joint side, > 0).
  ///
  /// Non-finite input, or a value outside the physical range: ParameterError("friction_regularisation"); the model
  /// is left unchanged.
  /// \param v v_eps [rad/s or m/s].
  void set_friction_regularisation(const Scalar& v);

  /// \brief Link 3 together with the payload, about the pivot (the origin of frame 2), column axes, q3 = 0.
  const ColumnBody<Scalar>& link3_with_payload() const { return body3_; }

  /// \brief The links as the dynamics see them: each with the drives that ride on it (links_with_drives(); docs/model.md,
  /// "Drive masses"). Without drive masses, the parameters' links.
  const std::array<RigidBody<Scalar>, 3>& link_bodies() const { return bodies_; }

  /// \brief Total mass of the moving parts: the links with the drives they carry, and the payload.
  Scalar total_mass() const { return bodies_[0].mass + bodies_[1].mass + body3_.mass; }

 private:
  void fold_links12();
  void fold_drives();
  void fold_link3();
  void check_joint3_inertia() const;

  Parameters<Scalar> p_;
  std::array<RigidBody<Scalar>, 3> bodies_;
  ColumnBody<Scalar> body1_, body2_, body3_;
  FoldedCoefficients<Scalar> k_;
};

/// \brief Calls \p f with Model<Scalar, scheme> built from \p parameters; the result of every branch must have one
/// type.
///
/// Example: `double e = rpr::with_model(scheme, params, [&](const auto& m) { return rpr::kinetic_energy(m, q, qd); });`
/// \param scheme 1, 2 or 3 (the paper's Fig. 1-3); anything else throws ParameterError("scheme").
/// \param parameters the parameter set (validated by the Model constructor).
/// \param f a generic callable taking `const Model<Scalar, N>&`.
template <typename Scalar, typename F>
decltype(auto) with_model(int scheme, const Parameters<Scalar>& parameters, F&& f);

namespace detail {

/// \brief Drive \p j's joint-side terms into \p k: the reflected rotor I_rho n^2, the viscous friction n^2 b and the
/// Coulomb friction |n| tau_c (docs/model.md, "Drives, friction, inverse and forward dynamics").
template <typename Scalar> void fold_drive(const Drive<Scalar>& d, FoldedCoefficients<Scalar>& k, int j) {
  using std::abs;
  k.rotor(j) = d.rotor_inertia * d.gear_ratio * d.gear_ratio;
  k.viscous(j) = d.viscous * d.gear_ratio * d.gear_ratio;
  k.coulomb(j) = d.coulomb * abs(d.gear_ratio);
}

}  // namespace detail

template <int N> using Modeld = Model<double, N>;
template <int N> using Modelf = Model<float, N>;
using Model1d = Model<double, 1>;
using Model2d = Model<double, 2>;
using Model3d = Model<double, 3>;

// ---- implementation ------------------------------------------------------------------------------------------------

template <typename Scalar, typename F>
decltype(auto) with_model(int scheme, const Parameters<Scalar>& parameters, F&& f) {
  return visit_scheme(scheme, [&](auto n) -> decltype(auto) {
    return std::forward<F>(f)(Model<Scalar, decltype(n)::value>(parameters));
  });
}

template <typename Scalar, int N> Model<Scalar, N>::Model(const Parameters<Scalar>& parameters) : p_(parameters) {
  validate(p_);
  bodies_ = links_with_drives(p_);
  fold_links12();
  fold_drives();
  fold_link3();
  check_joint3_inertia();
}

template <typename Scalar, int N> void Model<Scalar, N>::set_payload(const RigidBody<Scalar>& payload) {
  detail::validate_body(payload, "payload", true);
  const RigidBody<Scalar> previous = p_.payload;
  p_.payload = payload;
  fold_link3();
  try {
    check_joint3_inertia();
  } catch (...) {
    p_.payload = previous;
    fold_link3();
    throw;
  }
}

template <typename Scalar, int N> void Model<Scalar, N>::set_gravity(const Vector3<Scalar>& g) {
  detail::require_vector_in_range(g, "gravity", RangedQuantity::gravity);
  p_.gravity = g;
}

template <typename Scalar, int N> void Model<Scalar, N>::set_friction_regularisation(const Scalar& v) {
  detail::require_in_range(value_of(v), "friction_regularisation", RangedQuantity::friction_regularisation);
  p_.friction_regularisation = v;
}

template <typename Scalar, int N> void Model<Scalar, N>::fold_links12() {
  const Vector3<Scalar> origin = Vector3<Scalar>::Zero();
  const RigidBody<Scalar>&b1 = bodies_[0], &b2 = bodies_[1];
  // Links 1 and 2 about the base origin, which lies on the axis of joint 1.
  body1_ = detail::to_column(b1.mass, b1.com, b1.inertia, SchemeT::template R_C1<Scalar>(),
                             SchemeT::template origin1<Scalar>(l1()), origin);
  body2_ = detail::to_column(b2.mass, b2.com, b2.inertia, SchemeT::template R_C2<Scalar>(),
                             SchemeT::template pivot0<Scalar>(l1(), l2()), origin);
}

template <typename Scalar, int N> void Model<Scalar, N>::fold_drives() {
  for (int j = 0; j < 3; ++j) detail::fold_drive(p_.drives[j], k_, j);
}

/// Everything that depends on link 3 or the payload, and the coefficient set (cheap: a few dozen flops).
template <typename Scalar, int N> void Model<Scalar, N>::fold_link3() {
  const Vector3<Scalar> origin = Vector3<Scalar>::Zero();
  const Matrix3<Scalar> R3 = SchemeT::template R_C3_zero<Scalar>();
  const Vector3<Scalar> o3 = SchemeT::template gripper0<Scalar>(l3());
  const RigidBody<Scalar>&b3 = bodies_[2], &load = p_.payload;
  const ColumnBody<Scalar> link3 = detail::to_column(b3.mass, b3.com, b3.inertia, R3, o3, origin);
  const ColumnBody<Scalar> payload = detail::to_column(load.mass, load.com, load.inertia, R3, o3, origin);
  body3_.mass = link3.mass + payload.mass;
  body3_.first_moment = link3.first_moment + payload.first_moment;
  body3_.inertia = link3.inertia + payload.inertia;
  body3_.com = body3_.first_moment / body3_.mass;

  // The terms every scheme has the same way; then the scheme's own coefficients of M.
  FoldedCoefficients<Scalar> k;
  k.rotor = k_.rotor;
  k.viscous = k_.viscous;
  k.coulomb = k_.coulomb;
  const Scalar m3 = body3_.mass;
  k.slide_mass = body2_.mass + m3;
  k.h0 = body3_.first_moment;
  k.first_moment0 = body1_.first_moment + body2_.first_moment + m3 * SchemeT::template pivot0<Scalar>(l1(), l2());
  k.m22 = body2_.mass + m3 + k.rotor(1);
  const FoldInput<Scalar> in{body1_, body2_, body3_.first_moment, body3_.inertia, m3, p_.lengths[1]};
  SchemeT::fold_mass_matrix(in, k);
  k_ = k;
}

template <typename Scalar, int N> void Model<Scalar, N>::check_joint3_inertia() const {
  // M33 is constant; zero would make M singular (a point mass on joint 3's axis and no rotor).
  if (!(value_of(k_.m33) > 0))
    throw ParameterError("links[2].inertia",
                         "link 3 with the payload has no moment of inertia about joint 3's axis and drives[2] has no "
                         "rotor inertia: the mass matrix is singular");
}

}  // namespace rpr
