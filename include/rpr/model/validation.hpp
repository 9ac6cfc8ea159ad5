/// \file validation.hpp
/// \brief Checks that a parameter set is physically valid; every violation names its field. The physical range of
/// every quantity is a table (parameter_ranges()), the one place the bounds are written.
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
#include "rpr/model/parameters.hpp"

namespace rpr {

/// \brief The quantities of a parameter set that have a physical range (one row of parameter_ranges() each).
enum class RangedQuantity {
  length,
  centre_of_mass,
  link_mass,
  payload_mass,
  inertia,
  rotor_inertia,
  gear_ratio,
  viscous,
  coulomb,
  efficiency,
  gravity,
  friction_regularisation,
  position_limit,
  velocity_limit,
  acceleration_limit,
  motor_torque,
  motor_speed,
  torque_constant,
  resistance,
  supply_voltage,
  thermal_resistance,
  thermal_time_constant,
  max_temperature,
  ambient_temperature,
  gearbox_torque,
  gearbox_input_speed,
};

/// \brief The sign a quantity must have before its range is looked at (the message of a sign error says so).
enum class SignRule { any, positive, non_negative, non_zero };

/// \brief The physical range of one quantity: nonsense no datasheet has (a gear ratio of 1e-300, a 1e9 kg link) is
/// rejected by validate(), naming the field and the range, before it can turn into infinite motor torques.
struct ParameterRange {
  RangedQuantity quantity;
  const char* field;    ///< the fields it applies to, e.g. "drives[j].gear_ratio" (i, j: every index)
  SignRule sign;        ///< checked first
  bool on_magnitude;    ///< the bounds hold for |x| (else for x)
  double lower, upper;  ///< inclusive bounds
  const char* unit;     ///< e.g. "kg m^2"; "" for a pure number
  const char* meaning;  ///< what the quantity is, for messages: "a gear ratio"
};

/// \brief Every physical range validate() enforces, in the order of RangedQuantity (docs/tool.md, "Physical
/// ranges"; `rpr check` prints them).
inline const std::array<ParameterRange, 26>& parameter_ranges();

/// \brief The row of \p q in parameter_ranges().
inline const ParameterRange& parameter_range(RangedQuantity q);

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

inline const std::array<ParameterRange, 26>& parameter_ranges() {
  using Q = RangedQuantity;
  using S = SignRule;
  // Wide enough for every real arm from a desk robot to a gantry, narrow enough that products of these values stay
  // far from overflow and underflow.
  static const std::array<ParameterRange, 26> table{{
      {Q::length, "lengths[i]", S::positive, false, 1e-4, 100, "m", "a link length"},
      {Q::centre_of_mass, "links[i].com[k], payload.com[k]", S::any, true, 0, 100, "m", "a centre-of-mass coordinate"},
      {Q::link_mass, "links[i].mass", S::positive, false, 1e-6, 1e4, "kg", "a link's mass"},
      {Q::payload_mass, "payload.mass", S::non_negative, false, 0, 1e4, "kg", "a payload's mass"},
      {Q::inertia, "links[i].inertia, payload.inertia", S::any, true, 0, 1e6, "kg m^2", "an inertia tensor entry"},
      {Q::rotor_inertia, "drives[j].rotor_inertia", S::non_negative, false, 0, 100, "kg m^2", "a rotor inertia"},
      {Q::gear_ratio, "drives[j].gear_ratio", S::non_zero, true, 1e-3, 1e5, "", "a gear ratio"},
      {Q::viscous, "drives[j].viscous", S::non_negative, false, 0, 1e4, "N m s/rad", "a viscous friction coefficient"},
      {Q::coulomb, "drives[j].coulomb", S::non_negative, false, 0, 1e4, "N m", "a Coulomb friction torque"},
      {Q::efficiency, "drives[j].efficiency", S::positive, false, 0.01, 1, "", "a transmission efficiency"},
      {Q::gravity, "gravity[k]", S::any, true, 0, 1e3, "m/s^2", "a gravity component"},
      {Q::friction_regularisation, "friction_regularisation", S::positive, false, 1e-12, 1e3, "rad/s or m/s",
       "a friction regularisation velocity"},
      {Q::position_limit, "limits[j].position", S::any, true, 0, 1e4, "rad or m", "a position limit"},
      {Q::velocity_limit, "limits[j].velocity", S::positive, false, 1e-9, 1e5, "rad/s or m/s", "a velocity limit"},
      {Q::acceleration_limit, "limits[j].acceleration", S::positive, false, 1e-9, 1e7, "rad/s^2 or m/s^2",
       "an acceleration limit"},
      {Q::motor_torque, "drives[j].motor.rated_torque, drives[j].motor.peak_torque", S::positive, false, 1e-6, 1e5,
       "N m", "a motor torque"},
      {Q::motor_speed, "drives[j].motor.max_speed", S::positive, false, 1e-3, 1e5, "rad/s", "a motor speed"},
      {Q::torque_constant, "drives[j].motor.torque_constant", S::positive, false, 1e-5, 100, "N m/A",
       "a torque constant"},
      {Q::resistance, "drives[j].motor.resistance", S::positive, false, 1e-5, 1e4, "ohm", "a winding resistance"},
      {Q::supply_voltage, "drives[j].motor.supply_voltage", S::positive, false, 0.1, 1e5, "V", "a supply voltage"},
      {Q::thermal_resistance, "drives[j].motor.thermal_resistance", S::positive, false, 1e-4, 1e3, "K/W",
       "a thermal resistance"},
      {Q::thermal_time_constant, "drives[j].motor.thermal_time_constant", S::positive, false, 1e-3, 1e6, "s",
       "a thermal time constant"},
      {Q::max_temperature, "drives[j].motor.max_temperature", S::any, false, -50, 500, "deg C",
       "a winding temperature limit"},
      {Q::ambient_temperature, "drives[j].motor.ambient_temperature", S::any, false, -100, 200, "deg C",
       "an ambient temperature"},
      {Q::gearbox_torque, "drives[j].gearbox.rated_torque, drives[j].gearbox.peak_torque", S::positive, false, 1e-6,
       1e7, "N m or N", "a gearbox output torque"},
      {Q::gearbox_input_speed, "drives[j].gearbox.max_input_speed", S::positive, false, 1e-3, 1e5, "rad/s",
       "a gearbox input speed"},
  }};
  return table;
}

inline const ParameterRange& parameter_range(RangedQuantity q) {
  const ParameterRange& r = parameter_ranges()[static_cast<std::size_t>(q)];
  if (r.quantity != q) throw Error("rpr: parameter_ranges() is not in the order of RangedQuantity");
  return r;
}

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

/// "[1e-06, 10000] kg" or "<= 100 m" (a magnitude with lower bound 0).
inline std::string range_text(const ParameterRange& r) {
  const std::string unit = r.unit[0] != '\0' ? std::string(" ") + r.unit : std::string();
  if (r.on_magnitude && r.lower == 0) return "<= " + format_number(r.upper) + unit;
  return "[" + format_number(r.lower) + ", " + format_number(r.upper) + "]" + unit;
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

template <typename Scalar> void validate_drive(const Drive<Scalar>& d, const std::string& f) {
  require_in_range(value_of(d.rotor_inertia), f + ".rotor_inertia", RangedQuantity::rotor_inertia);
  require_in_range(value_of(d.gear_ratio), f + ".gear_ratio", RangedQuantity::gear_ratio);
  require_in_range(value_of(d.viscous), f + ".viscous", RangedQuantity::viscous);
  require_in_range(value_of(d.coulomb), f + ".coulomb", RangedQuantity::coulomb);
  require_in_range(value_of(d.efficiency), f + ".efficiency", RangedQuantity::efficiency);
  validate_motor_rating(d.motor, f + ".motor");
  validate_gearbox_rating(d.gearbox, f + ".gearbox");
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
  const double inf = std::numeric_limits<double>::infinity();
  if (l.velocity != inf) detail::require_in_range(l.velocity, field + ".velocity", RangedQuantity::velocity_limit);
  if (l.acceleration != inf)
    detail::require_in_range(l.acceleration, field + ".acceleration", RangedQuantity::acceleration_limit);
}

inline void validate_motor_rating(const MotorRating& m, const std::string& f) {
  using detail::require_optional_in_range;
  using Q = RangedQuantity;
  require_optional_in_range(m.rated_torque, f + ".rated_torque", Q::motor_torque);
  require_optional_in_range(m.peak_torque, f + ".peak_torque", Q::motor_torque);
  detail::require_peak_not_below_rated(m.rated_torque, m.peak_torque, f);
  require_optional_in_range(m.max_speed, f + ".max_speed", Q::motor_speed);
  require_optional_in_range(m.torque_constant, f + ".torque_constant", Q::torque_constant);
  require_optional_in_range(m.resistance, f + ".resistance", Q::resistance);
  require_optional_in_range(m.supply_voltage, f + ".supply_voltage", Q::supply_voltage);
  require_optional_in_range(m.thermal_resistance, f + ".thermal_resistance", Q::thermal_resistance);
  require_optional_in_range(m.thermal_time_constant, f + ".thermal_time_constant", Q::thermal_time_constant);
  require_optional_in_range(m.max_temperature, f + ".max_temperature", Q::max_temperature);
  detail::require_in_range(m.ambient_temperature, f + ".ambient_temperature", Q::ambient_temperature);
  if (m.max_temperature && !(*m.max_temperature > m.ambient_temperature))
    throw ParameterError(f + ".max_temperature", "must be > ambient_temperature (got " +
                                                     detail::format_number(*m.max_temperature) +
                                                     " <= " + detail::format_number(m.ambient_temperature) + ")");
}

inline void validate_gearbox_rating(const GearboxRating& g, const std::string& f) {
  using Q = RangedQuantity;
  detail::require_optional_in_range(g.rated_torque, f + ".rated_torque", Q::gearbox_torque);
  detail::require_optional_in_range(g.peak_torque, f + ".peak_torque", Q::gearbox_torque);
  detail::require_peak_not_below_rated(g.rated_torque, g.peak_torque, f);
  detail::require_optional_in_range(g.max_input_speed, f + ".max_input_speed", Q::gearbox_input_speed);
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
