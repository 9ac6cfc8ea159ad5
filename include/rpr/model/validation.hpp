/// \file validation.hpp
/// \brief Checks that a parameter set is physically valid; every violation names its field.
#pragma once

#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>

#include "rpr/core/errors.hpp"
#include "rpr/core/format.hpp"
#include "rpr/core/scalar.hpp"
#include "rpr/model/parameters.hpp"

namespace rpr {
/// \brief Throws ParameterError naming the first invalid field of \p p.
///
/// Rules: finite numbers; lengths and link masses > 0; payload mass >= 0; inertia tensors symmetric, positive
/// semi-definite, triangle inequalities; gear ratios != 0; rotor inertia and friction >= 0; friction regularisation
/// velocity > 0.
template <typename Scalar> void validate(const Parameters<Scalar>& p);

namespace detail {

inline void require_finite(double x, const std::string& field) {
  if (!std::isfinite(x)) throw ParameterError(field, "must be a finite number (got " + format_number(x) + ")");
}

inline void require_positive(double x, const std::string& field) {
  require_finite(x, field);
  if (!(x > 0)) throw ParameterError(field, "must be > 0 (got " + format_number(x) + ")");
}

inline void require_non_negative(double x, const std::string& field) {
  require_finite(x, field);
  if (!(x >= 0)) throw ParameterError(field, "must be >= 0 (got " + format_number(x) + ")");
}

template <typename Scalar> void require_finite_vector(const Vector3<Scalar>& v, const std::string& field) {
  for (int i = 0; i < 3; ++i) require_finite(value_of(v(i)), field + "[" + std::to_string(i) + "]");
}

/// \brief An inertia tensor about the centre of mass must be symmetric, positive semi-definite, and its principal
/// moments must satisfy the triangle inequalities (A + B >= C for every ordering): otherwise no mass distribution has
/// it. Tolerances are relative to the trace, a few hundred ulps of the scalar type, so that a tensor rounded to float
/// passes.
template <typename Scalar> void validate_inertia(const Matrix3<Scalar>& inertia, const std::string& field) {
  Matrix3d I;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) {
      I(r, c) = value_of(inertia(r, c));
      require_finite(I(r, c), field);
    }
  const double scale = std::max(I.diagonal().cwiseAbs().sum(), I.cwiseAbs().maxCoeff());
  const double tol = 256.0 * epsilon_of<Scalar>() * scale;
  if ((I - I.transpose()).cwiseAbs().maxCoeff() > tol) throw ParameterError(field, "tensor is not symmetric");
  Eigen::SelfAdjointEigenSolver<Matrix3d> eig(I, Eigen::EigenvaluesOnly);
  const Vector3d p = eig.eigenvalues();  // ascending
  if (p(0) < -tol)
    throw ParameterError(field, "tensor is not positive semi-definite (principal moments " + format_number(p(0)) +
                                    ", " + format_number(p(1)) + ", " + format_number(p(2)) + ")");
  if (p(0) + p(1) < p(2) - tol)
    throw ParameterError(field, "principal moments violate the triangle inequality (" + format_number(p(0)) + " + " +
                                    format_number(p(1)) + " < " + format_number(p(2)) + ")");
}

template <typename Scalar>
void validate_body(const RigidBody<Scalar>& body, const std::string& field, bool mass_may_be_zero) {
  if (mass_may_be_zero)
    require_non_negative(value_of(body.mass), field + ".mass");
  else
    require_positive(value_of(body.mass), field + ".mass");
  require_finite_vector(body.com, field + ".com");
  validate_inertia(body.inertia, field + ".inertia");
}

}  // namespace detail

template <typename Scalar> void validate(const Parameters<Scalar>& p) {
  using detail::require_finite;
  for (int i = 0; i < 3; ++i) detail::require_positive(value_of(p.lengths[i]), "lengths[" + std::to_string(i) + "]");
  for (int i = 0; i < 3; ++i) detail::validate_body(p.links[i], "links[" + std::to_string(i) + "]", false);
  detail::validate_body(p.payload, "payload", true);
  for (int j = 0; j < 3; ++j) {
    const std::string f = "drives[" + std::to_string(j) + "]";
    detail::require_non_negative(value_of(p.drives[j].rotor_inertia), f + ".rotor_inertia");
    const double n = value_of(p.drives[j].gear_ratio);
    require_finite(n, f + ".gear_ratio");
    if (n == 0) throw ParameterError(f + ".gear_ratio", "must be non-zero");
    detail::require_non_negative(value_of(p.drives[j].viscous), f + ".viscous");
    detail::require_non_negative(value_of(p.drives[j].coulomb), f + ".coulomb");
  }
  detail::require_finite_vector(p.gravity, "gravity");
  detail::require_positive(value_of(p.friction_regularisation), "friction_regularisation");
}

}  // namespace rpr
