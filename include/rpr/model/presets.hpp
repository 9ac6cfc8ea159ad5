/// \file presets.hpp
/// \brief Ready-made parameter sets: the paper's uniform links, and a realistic example arm per scheme.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <string>

#include "rpr/core/errors.hpp"
#include "rpr/model/parameters.hpp"

namespace rpr {

/// \brief The paper's uniform links: centres of mass where the paper puts them (its r_iu, MODEL.md's table),
/// diagonal tensors diag(I_xi, I_yi, I_zi) in frame-i axes, and a point payload of mass \p payload_mass at O3
/// (the paper's load p_r = payload_mass * g). Drives are left at rotor inertia 0, ratio 1, no friction.
/// \param scheme 1, 2 or 3.
/// \param lengths l1, l2, l3.
/// \param masses m1, m2, m3.
/// \param principal (I_xi, I_yi, I_zi) of each link.
/// \param payload_mass mass of the point payload at O3 (>= 0).
template <typename Scalar>
Parameters<Scalar> paper_uniform_parameters(int scheme, const std::array<Scalar, 3>& lengths,
                                            const std::array<Scalar, 3>& masses,
                                            const std::array<Vector3<Scalar>, 3>& principal,
                                            const Scalar& payload_mass = Scalar(0)) {
  if (scheme < 1 || scheme > 3) throw ParameterError("scheme", "must be 1, 2 or 3 (got " + std::to_string(scheme) + ")");
  Parameters<Scalar> p;
  p.lengths = lengths;
  const Scalar half(0.5);
  const Vector3<Scalar> com[3] = {
      scheme == 3 ? Vector3<Scalar>(Scalar(0), half * lengths[0], Scalar(0))
                  : Vector3<Scalar>(Scalar(0), Scalar(0), half * lengths[0]),
      scheme == 3 ? Vector3<Scalar>::Zero() : Vector3<Scalar>(-half * lengths[1], Scalar(0), Scalar(0)),
      Vector3<Scalar>(Scalar(0), Scalar(0), -half * lengths[2])};
  for (int i = 0; i < 3; ++i) {
    p.links[i].mass = masses[i];
    p.links[i].com = com[i];
    p.links[i].inertia = principal[i].asDiagonal();
  }
  p.payload.mass = payload_mass;
  return p;
}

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

/// \brief A realistic arm of scheme \p scheme, the built-in default model of the rpr tool and the benchmarks:
/// full inertia tensors, centres of mass off the link axes, a 1.2 kg payload and geared drives with friction.
/// \param scheme 1, 2 or 3.
inline Parametersd example_parameters(int scheme) {
  if (scheme < 1 || scheme > 3) throw ParameterError("scheme", "must be 1, 2 or 3 (got " + std::to_string(scheme) + ")");
  Parametersd p;
  p.lengths = {0.8, 0.5, 0.35};
  const double l1 = p.lengths[0], l2 = p.lengths[1], l3 = p.lengths[2];
  // Link frames differ between schemes; the centres of mass sit near the middle of each link, slightly off axis.
  const Vector3d com1 = scheme == 3 ? Vector3d(0.01, 0.5 * l1, -0.015) : Vector3d(0.01, -0.015, 0.5 * l1);
  const Vector3d com2 = scheme == 3 ? Vector3d(0.02, -0.01, -0.15) : Vector3d(-0.5 * l2, 0.012, -0.02);
  const Vector3d com3(0.008, -0.01, -0.45 * l3);
  p.links[0] = RigidBodyd{18.0, com1, detail::box_inertia(18.0, 0.16, 0.16, l1, detail::tilt(0.05, -0.03, 0.2))};
  p.links[1] = RigidBodyd{7.5, com2, detail::box_inertia(7.5, l2, 0.09, 0.07, detail::tilt(0.1, 0.04, -0.06))};
  p.links[2] = RigidBodyd{2.8, com3, detail::box_inertia(2.8, 0.06, 0.05, l3, detail::tilt(-0.08, 0.05, 0.3))};
  p.payload = RigidBodyd{1.2, Vector3d(0.0, 0.01, 0.04), detail::box_inertia(1.2, 0.08, 0.06, 0.1, detail::tilt(0, 0, 0.4))};
  // Servo motors behind harmonic gears (joints 1, 3) and a ball screw with 3.14 mm lead (joint 2: 2000 rad/m).
  p.drives[0] = Drived{1.3e-4, 120.0, 2.0e-4, 0.03};
  p.drives[1] = Drived{4.0e-5, 2000.0, 5.0e-5, 0.01};
  p.drives[2] = Drived{3.3e-5, -80.0, 1.0e-4, 0.015};
  return p;
}

}  // namespace rpr
