/// \file parameters.hpp
/// \brief Physical parameters of an R-P-R manipulator: lengths, links, payload, drives and gravity.
///
/// Conventions are those of docs/model.md: link i's parameters are given in its own
/// frame i, the payload in the gripper frame 3, gravity in the base frame.
#pragma once

#include <array>

#include "rpr/core/types.hpp"

namespace rpr {

/// \brief A rigid body: mass, centre of mass and inertia tensor about the centre of mass.
///
/// \c com holds frame-i coordinates relative to the frame origin O_i; \c inertia is the tensor about the centre of
/// mass in frame-i axes (its entries, not products of inertia with a flipped sign).
template <typename Scalar> struct RigidBody {
  Scalar mass{0};
  Vector3<Scalar> com{Vector3<Scalar>::Zero()};
  Matrix3<Scalar> inertia{Matrix3<Scalar>::Zero()};

  /// \brief Builds a body from the six tensor entries [Ixx, Iyy, Izz, Ixy, Ixz, Iyz] of the model file.
  static RigidBody from_entries(const Scalar& mass, const Vector3<Scalar>& com, const std::array<Scalar, 6>& e) {
    RigidBody b;
    b.mass = mass;
    b.com = com;
    b.inertia << e[0], e[3], e[4],  //
        e[3], e[1], e[5],           //
        e[4], e[5], e[2];
    return b;
  }

  /// \brief The six entries [Ixx, Iyy, Izz, Ixy, Ixz, Iyz] of the tensor.
  std::array<Scalar, 6> inertia_entries() const {
    return {inertia(0, 0), inertia(1, 1), inertia(2, 2), inertia(0, 1), inertia(0, 2), inertia(1, 2)};
  }

  template <typename Other> RigidBody<Other> cast() const {
    RigidBody<Other> b;
    b.mass = Other(mass);
    b.com = com.template cast<Other>();
    b.inertia = inertia.template cast<Other>();
    return b;
  }
};

/// \brief A drive: motor behind a transmission. Motor angle = gear_ratio * q (gear_ratio in rad/m for the
/// prismatic joint). Rotor inertia, viscous and Coulomb friction are motor-side quantities.
template <typename Scalar> struct Drive {
  Scalar rotor_inertia{0};  ///< I_rho [kg m^2], >= 0
  Scalar gear_ratio{1};     ///< n, signed, non-zero
  Scalar viscous{0};        ///< b [N m s / rad], >= 0, motor side
  Scalar coulomb{0};        ///< tau_c [N m], >= 0, motor side

  template <typename Other> Drive<Other> cast() const {
    return Drive<Other>{Other(rotor_inertia), Other(gear_ratio), Other(viscous), Other(coulomb)};
  }
};

/// \brief Everything that defines one manipulator of a given scheme.
template <typename Scalar> struct Parameters {
  std::array<Scalar, 3> lengths{Scalar(1), Scalar(1), Scalar(1)};  ///< l1, l2, l3 [m]
  std::array<RigidBody<Scalar>, 3> links{};                        ///< links[0] is link 1
  RigidBody<Scalar> payload{};                                     ///< held at the gripper; mass 0: none
  std::array<Drive<Scalar>, 3> drives{};                           ///< drives[0] moves joint 1
  Vector3<Scalar> gravity{Scalar(0), Scalar(0), Scalar(-9.81)};    ///< g0 in the base frame [m/s^2]
  /// Regularisation velocity v_eps of the smooth friction sign sgn(v) ~ v / sqrt(v^2 + v_eps^2), joint side
  /// [rad/s or m/s]. Used only where the smooth friction is asked for (simulation).
  Scalar friction_regularisation{Scalar(1e-3)};

  template <typename Other> Parameters<Other> cast() const {
    Parameters<Other> p;
    for (int i = 0; i < 3; ++i) {
      p.lengths[i] = Other(lengths[i]);
      p.links[i] = links[i].template cast<Other>();
      p.drives[i] = drives[i].template cast<Other>();
    }
    p.payload = payload.template cast<Other>();
    p.gravity = gravity.template cast<Other>();
    p.friction_regularisation = Other(friction_regularisation);
    return p;
  }
};

using RigidBodyd = RigidBody<double>;
using Drived = Drive<double>;
using Parametersd = Parameters<double>;

}  // namespace rpr
