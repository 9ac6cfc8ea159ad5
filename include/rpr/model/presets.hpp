/// \file presets.hpp
/// \brief Ready-made parameter sets of scheme N: the paper's uniform links, and a realistic example arm.
///
/// Where a scheme's links have their centres of mass is the scheme's own (rpr::Scheme<N>); the forms that take the
/// scheme as a run-time number are in rpr/schemes/registry.hpp.
#pragma once

#include <Eigen/Geometry>
#include <array>

#include "rpr/model/model.hpp"
#include "rpr/model/parameters.hpp"

namespace rpr {

/// \brief The paper's uniform links of scheme \p N: centres of mass where the paper puts them (its r_iu, the c_i
/// table of docs/model.md), diagonal tensors diag(I_xi, I_yi, I_zi) in frame-i axes, and a point payload of mass
/// \p payload_mass at O3 (the paper's load p_r = payload_mass * g). Drives are left at rotor inertia 0, ratio 1, no
/// friction.
/// \param lengths l1, l2, l3.
/// \param masses m1, m2, m3.
/// \param principal (I_xi, I_yi, I_zi) of each link.
/// \param payload_mass mass of the point payload at O3 (>= 0).
template <int N, typename Scalar>
Parameters<Scalar> paper_uniform_parameters(const std::array<Scalar, 3>& lengths, const std::array<Scalar, 3>& masses,
                                            const std::array<Vector3<Scalar>, 3>& principal,
                                            const Scalar& payload_mass = Scalar(0));

/// \brief A realistic arm of scheme \p N, the built-in default model of the rpr tool and the benchmarks: full
/// inertia tensors, centres of mass off the link axes, a 1.2 kg payload and geared drives with friction.
template <int N> Parametersd example_parameters();

namespace detail {

/// Inertia about the centre of mass of a solid box a x b x c, turned by \p R (body axes to frame axes).
inline Matrix3d box_inertia(double m, double a, double b, double c, const Matrix3d& R) {
  const Vector3d d(b * b + c * c, a * a + c * c, a * a + b * b);
  const Matrix3d I = R * (m / 12.0 * d).asDiagonal() * R.transpose();
  return 0.5 * (I + I.transpose());  // symmetric to the last bit (the product alone is so only to rounding)
}

inline Matrix3d tilt(double ax, double ay, double az) {
  return (Eigen::AngleAxisd(az, Vector3d::UnitZ()) * Eigen::AngleAxisd(ay, Vector3d::UnitY()) *
          Eigen::AngleAxisd(ax, Vector3d::UnitX()))
      .toRotationMatrix();
}

}  // namespace detail

template <int N, typename Scalar>
Parameters<Scalar> paper_uniform_parameters(const std::array<Scalar, 3>& lengths, const std::array<Scalar, 3>& masses,
                                            const std::array<Vector3<Scalar>, 3>& principal,
                                            const Scalar& payload_mass) {
  Parameters<Scalar> p;
  p.lengths = lengths;
  const std::array<Vector3<Scalar>, 3> com = Scheme<N>::paper_centres_of_mass(lengths);
  for (int i = 0; i < 3; ++i) {
    p.links[i].mass = masses[i];
    p.links[i].com = com[i];
    p.links[i].inertia = principal[i].asDiagonal();
  }
  p.payload.mass = payload_mass;
  return p;
}

template <int N> Parametersd example_parameters() {
  Parametersd p;
  p.lengths = {0.8, 0.5, 0.35};
  const double l1 = p.lengths[0], l2 = p.lengths[1], l3 = p.lengths[2];
  const std::array<Vector3d, 3> com = Scheme<N>::example_centres_of_mass(p.lengths);
  p.links[0] = RigidBodyd{18.0, com[0], detail::box_inertia(18.0, 0.16, 0.16, l1, detail::tilt(0.05, -0.03, 0.2))};
  p.links[1] = RigidBodyd{7.5, com[1], detail::box_inertia(7.5, l2, 0.09, 0.07, detail::tilt(0.1, 0.04, -0.06))};
  p.links[2] = RigidBodyd{2.8, com[2], detail::box_inertia(2.8, 0.06, 0.05, l3, detail::tilt(-0.08, 0.05, 0.3))};
  p.payload =
      RigidBodyd{1.2, Vector3d(0.0, 0.01, 0.04), detail::box_inertia(1.2, 0.08, 0.06, 0.1, detail::tilt(0, 0, 0.4))};
  // Servo motors behind harmonic gears (joints 1, 3) and a ball screw with 3.14 mm lead (joint 2: 2000 rad/m).
  p.drives[0] = Drived{1.3e-4, 120.0, 2.0e-4, 0.03};
  p.drives[1] = Drived{4.0e-5, 2000.0, 5.0e-5, 0.01};
  p.drives[2] = Drived{3.3e-5, -80.0, 1.0e-4, 0.015};
  return p;
}

}  // namespace rpr
