/// \file validation.hpp
/// \brief Checks that a parameter set is physically valid; every violation names its field. The physical range of
/// every quantity is a table (rpr/parameters/ranges.hpp), the one place the bounds are written; the ratings and the
/// drives' scalars are checked field by field from their lists (rpr/parameters/fields.hpp).
#pragma once

#include <Eigen/Eigenvalues>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <sstream>
#include <string>

#include "rpr/core/errors.hpp"
#include "rpr/core/format.hpp"
#include "rpr/core/scalar.hpp"
#include "rpr/parameters/fields.hpp"
#include "rpr/parameters/parameters.hpp"
#include "rpr/parameters/ranges.hpp"

namespace rpr {

/// \brief Throws ParameterError naming the first invalid field of \p p.
///
/// Rules: finite numbers, each within its physical range (parameter_ranges()); lengths and link masses > 0; payload
/// mass >= 0; inertia tensors symmetric, positive semi-definite, triangle inequalities; gear ratios != 0; rotor
/// inertia and friction >= 0; efficiency in (0, 1]; every rating given > 0 (temperatures: any sign), peak torques >=
/// rated torques, max_temperature > ambient_temperature; joint limits not NaN, lower < upper, velocity and
/// acceleration > 0 (infinite: none); friction regularisation velocity > 0. Fields are named as in the model file:
/// "drives[0].motor.rated_torque", "limits[1].position".
///
/// Non-finite input: a NaN or an infinity in any field is an error naming it ("must be a finite number (got nan)"),
/// except the infinite bounds of a JointLimit, which mean no limit.
template <typename Scalar> void validate(const Parameters<Scalar>& p);

/// \brief Throws ParameterError unless \p limit is a valid joint limit: bounds not NaN, each finite bound within the
/// physical range, lower < upper; velocity and acceleration > 0 and within range, or infinite (no limit).
/// \param limit the limit.
/// \param field its name, e.g. "limits[1]": the errors name "<field>.position", "<field>.velocity",
///        "<field>.acceleration".
inline void validate_joint_limit(const JointLimit& limit, const std::string& field);

/// \brief Throws ParameterError naming the first invalid rating of \p m (field "<field>.rated_torque", ...).
inline void validate_motor_rating(const MotorRating& m, const std::string& field);

/// \brief Throws ParameterError naming the first invalid rating of \p g (field "<field>.rated_torque", ...).
inline void validate_gearbox_rating(const GearboxRating& g, const std::string& field);

// ---- implementation ------------------------------------------------------------------------------------------------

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

/// \p x must be finite, have the sign of \p q's rule, and lie in its range.
inline void require_in_range(double x, const std::string& field, RangedQuantity q) {
  const ParameterRange& r = parameter_range(q);
  require_finite(x, field);
  switch (r.sign) {
    case SignRule::positive:
      if (!(x > 0)) throw ParameterError(field, "must be > 0 (got " + format_number(x) + ")");
      break;
    case SignRule::non_negative:
      if (!(x >= 0)) throw ParameterError(field, "must be >= 0 (got " + format_number(x) + ")");
      break;
    case SignRule::non_zero:
      if (x == 0) throw ParameterError(field, "must be non-zero");
      break;
    case SignRule::any:
      break;
  }
  const double v = r.on_magnitude ? std::abs(x) : x;
  if (!(v >= r.lower && v <= r.upper))
    throw ParameterError(field, std::string(r.on_magnitude ? "must have a magnitude " : "must be ") +
                                    (r.on_magnitude && r.lower == 0 ? "" : "in ") + range_text(r) +
                                    ", the physical range of " + r.meaning + " (got " + format_number(x) + ")");
}

inline void require_optional_in_range(const std::optional<double>& x, const std::string& field, RangedQuantity q) {
  if (x) require_in_range(*x, field, q);
}

template <typename Scalar>
void require_vector_in_range(const Vector3<Scalar>& v, const std::string& field, RangedQuantity q) {
  for (int i = 0; i < 3; ++i) require_in_range(value_of(v(i)), field + "[" + std::to_string(i) + "]", q);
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
      require_in_range(I(r, c), field, RangedQuantity::inertia);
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
void validate_body(const RigidBody<Scalar>& body, const std::string& field, bool is_payload) {
  require_in_range(value_of(body.mass), field + ".mass",
                   is_payload ? RangedQuantity::payload_mass : RangedQuantity::link_mass);
  require_vector_in_range(body.com, field + ".com", RangedQuantity::centre_of_mass);
  validate_inertia(body.inertia, field + ".inertia");
}

/// A peak rating must not be below the rated one.
inline void require_peak_not_below_rated(const std::optional<double>& rated, const std::optional<double>& peak,
                                         const std::string& field) {
  if (rated && peak && *peak < *rated)
    throw ParameterError(field + ".peak_torque",
                         "must be >= rated_torque (got " + format_number(*peak) + " < " + format_number(*rated) + ")");
}

/// Every field of a rating list (fields.hpp) within its range: \p object's optional members where given, the others
/// always.
template <typename T> struct FieldRangeCheck {
  const T& object;
  const std::string& prefix;
  void operator()(const FieldInfo& info, std::optional<double> T::*member) const {
    require_optional_in_range(object.*member, prefix + "." + info.key, info.quantity);
  }
  template <typename V> void operator()(const FieldInfo& info, V T::*member) const {
    require_in_range(value_of(object.*member), prefix + "." + info.key, info.quantity);
  }
};

template <typename Scalar> void validate_drive(const Drive<Scalar>& d, const std::string& f) {
  for_each_drive_field<Scalar>(FieldRangeCheck<Drive<Scalar>>{d, f});
  validate_motor_rating(d.motor, f + ".motor");
  validate_gearbox_rating(d.gearbox, f + ".gearbox");
  if (d.mount) {
    if (d.mount->link < 0 || d.mount->link > 3)
      throw ParameterError(f + ".mount.link", "must be 0 (the base), 1, 2 or 3 (got " +
                                                  std::to_string(d.mount->link) + ")");
    require_vector_in_range(d.mount->position, f + ".mount.position", RangedQuantity::centre_of_mass);
  }
}

}  // namespace detail

inline void validate_joint_limit(const JointLimit& l, const std::string& field) {
  const std::string position = field + ".position";
  if (std::isnan(l.lower) || std::isnan(l.upper))
    throw ParameterError(position, "a bound is NaN (got [" + detail::format_number(l.lower) + ", " +
                                       detail::format_number(l.upper) + "])");
  if (std::isfinite(l.lower)) detail::require_in_range(l.lower, position + "[0]", RangedQuantity::position_limit);
  if (std::isfinite(l.upper)) detail::require_in_range(l.upper, position + "[1]", RangedQuantity::position_limit);
  if (!(l.lower < l.upper))
    throw ParameterError(position, "lower must be < upper (got [" + detail::format_number(l.lower) + ", " +
                                       detail::format_number(l.upper) + "])");
  for_each_limit_rate_field([&](const FieldInfo& info, double JointLimit::*member) {
    if (l.*member != std::numeric_limits<double>::infinity())
      detail::require_in_range(l.*member, field + "." + info.key, info.quantity);
  });
}

inline void validate_motor_rating(const MotorRating& m, const std::string& f) {
  for_each_motor_field(detail::FieldRangeCheck<MotorRating>{m, f});
  detail::require_peak_not_below_rated(m.rated_torque, m.peak_torque, f);
  if (m.max_temperature && !(*m.max_temperature > m.ambient_temperature))
    throw ParameterError(f + ".max_temperature", "must be > ambient_temperature (got " +
                                                     detail::format_number(*m.max_temperature) +
                                                     " <= " + detail::format_number(m.ambient_temperature) + ")");
}

inline void validate_gearbox_rating(const GearboxRating& g, const std::string& f) {
  for_each_gearbox_field(detail::FieldRangeCheck<GearboxRating>{g, f});
  detail::require_peak_not_below_rated(g.rated_torque, g.peak_torque, f);
}

template <typename Scalar> void validate(const Parameters<Scalar>& p) {
  for (int i = 0; i < 3; ++i)
    detail::require_in_range(value_of(p.lengths[i]), "lengths[" + std::to_string(i) + "]", RangedQuantity::length);
  for (int i = 0; i < 3; ++i) detail::validate_body(p.links[i], "links[" + std::to_string(i) + "]", false);
  detail::validate_body(p.payload, "payload", true);
  for (int j = 0; j < 3; ++j) detail::validate_drive(p.drives[j], "drives[" + std::to_string(j) + "]");
  for (int j = 0; j < 3; ++j) validate_joint_limit(p.limits[j], "limits[" + std::to_string(j) + "]");
  detail::require_vector_in_range(p.gravity, "gravity", RangedQuantity::gravity);
  detail::require_in_range(value_of(p.friction_regularisation), "friction_regularisation",
                           RangedQuantity::friction_regularisation);
}

}  // namespace rpr
