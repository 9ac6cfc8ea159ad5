/// \file ranges.hpp
/// \brief The physical range of every quantity of a parameter set: one table (parameter_ranges()), the one place the
/// bounds are written; validate() enforces it and `rpr check --ranges` prints it.
#pragma once

#include <array>
#include <cstddef>
#include <string>

#include "rpr/core/errors.hpp"
#include "rpr/core/format.hpp"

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
  drive_mass,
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
inline const std::array<ParameterRange, 27>& parameter_ranges();

/// \brief The row of \p q in parameter_ranges().
inline const ParameterRange& parameter_range(RangedQuantity q);

// ---- implementation ------------------------------------------------------------------------------------------------

inline const std::array<ParameterRange, 27>& parameter_ranges() {
  using Q = RangedQuantity;
  using S = SignRule;
  // Wide enough for every real arm from a desk robot to a gantry, narrow enough that products of these values stay
  // far from overflow and underflow.
  static const std::array<ParameterRange, 27> table{{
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
      {Q::drive_mass, "drives[j].motor.mass, drives[j].gearbox.mass", S::non_negative, false, 0, 1e4, "kg",
       "a motor's or gearbox's mass"},
  }};
  return table;
}

inline const ParameterRange& parameter_range(RangedQuantity q) {
  const ParameterRange& r = parameter_ranges()[static_cast<std::size_t>(q)];
  if (r.quantity != q) throw Error("rpr: parameter_ranges() is not in the order of RangedQuantity");
  return r;
}

/// \brief A range as the messages and `rpr check --ranges` write it: "[1e-06, 10000] kg", or "<= 100 m" for a
/// magnitude with lower bound 0.
/// \param r the range.
inline std::string range_text(const ParameterRange& r) {
  const std::string unit = r.unit[0] != '\0' ? std::string(" ") + r.unit : std::string();
  if (r.on_magnitude && r.lower == 0) return "<= " + format_number(r.upper) + unit;
  return "[" + format_number(r.lower) + ", " + format_number(r.upper) + "]" + unit;
}

}  // namespace rpr
