/// \file fields.hpp
/// \brief The scalar fields of a drive, its motor's and gearbox's ratings and a joint limit, each listed once: its key
/// (as the model file, the robot descriptions' extension and the Python dicts spell it), its physical range and what
/// it means. The validation, the model file's reader and writer, the URDF extension and the documentation's table of
/// keys are all made from these lists, so that a field added here reaches all of them.
///
/// Each for_each_...() calls \c f(info, member) once per field, in the documented order: \c info is a FieldInfo,
/// \c member a pointer to the member, of type `std::optional<double> T::*` (a rating, absent: not checked) or
/// `double T::*` / `Scalar T::*` (a value with a default).
#pragma once

#include <optional>

#include "rpr/parameters/parameters.hpp"
#include "rpr/parameters/ranges.hpp"

namespace rpr {

/// \brief What one scalar field is.
struct FieldInfo {
  const char* key;          ///< its name in the model file: "rated_torque"
  RangedQuantity quantity;  ///< its physical range (parameter_range()) and unit
  const char* meaning;      ///< what it is and what it is checked against, for the documentation
};

/// \brief Calls \p f(info, member) for every field of a MotorRating, in the documented order.
/// \param f a callable taking (const FieldInfo&, std::optional<double> MotorRating::*) and
///        (const FieldInfo&, double MotorRating::*).
template <typename F> void for_each_motor_field(F&& f);

/// \brief Calls \p f(info, member) for every field of a GearboxRating, in the documented order.
/// \param f a callable taking (const FieldInfo&, std::optional<double> GearboxRating::*) and
///        (const FieldInfo&, double GearboxRating::*).
template <typename F> void for_each_gearbox_field(F&& f);

/// \brief Calls \p f(info, member) for every scalar field of a Drive<Scalar> (its ratings are visited by
/// for_each_motor_field() and for_each_gearbox_field()), in the documented order.
/// \param f a callable taking (const FieldInfo&, Scalar Drive<Scalar>::*).
template <typename Scalar, typename F> void for_each_drive_field(F&& f);

/// \brief Calls \p f(info, member) for the velocity and acceleration bounds of a JointLimit (infinite: none); the
/// position range, a pair of bounds, is read and written as one array.
/// \param f a callable taking (const FieldInfo&, double JointLimit::*).
template <typename F> void for_each_limit_rate_field(F&& f);

// ---- implementation ------------------------------------------------------------------------------------------------

template <typename F> void for_each_motor_field(F&& f) {
  using Q = RangedQuantity;
  using M = MotorRating;
  f(FieldInfo{"rated_torque", Q::motor_torque, "continuous (rated) torque, against the RMS torque and the holding torque"},
    &M::rated_torque);
  f(FieldInfo{"peak_torque", Q::motor_torque, "peak torque, >= `rated_torque`, against the peak torque"},
    &M::peak_torque);
  f(FieldInfo{"max_speed", Q::motor_speed, "largest speed"}, &M::max_speed);
  f(FieldInfo{"torque_constant", Q::torque_constant, "k_t (SI: also the back-EMF constant [V s/rad])"},
    &M::torque_constant);
  f(FieldInfo{"resistance", Q::resistance, "winding resistance R, terminal to terminal"}, &M::resistance);
  f(FieldInfo{"supply_voltage", Q::supply_voltage, "the largest voltage the amplifier applies"}, &M::supply_voltage);
  f(FieldInfo{"thermal_resistance", Q::thermal_resistance,
              "R_th, winding to ambient (a datasheet's winding-housing plus housing-ambient)"},
    &M::thermal_resistance);
  f(FieldInfo{"thermal_time_constant", Q::thermal_time_constant, "tau_th (a datasheet's motor time constant)"},
    &M::thermal_time_constant);
  f(FieldInfo{"max_temperature", Q::max_temperature, "largest winding temperature, > `ambient_temperature`"},
    &M::max_temperature);
  f(FieldInfo{"ambient_temperature", Q::ambient_temperature, "T_amb"}, &M::ambient_temperature);
  f(FieldInfo{"mass", Q::drive_mass, "the motor's mass, a point mass at the drive's `mount` (docs/model.md)"},
    &M::mass);
}

template <typename F> void for_each_gearbox_field(F&& f) {
  using Q = RangedQuantity;
  using G = GearboxRating;
  f(FieldInfo{"rated_torque", Q::gearbox_torque,
              "rated output torque, against the mean cubic torque through the gear"},
    &G::rated_torque);
  f(FieldInfo{"peak_torque", Q::gearbox_torque,
              "peak output torque, >= `rated_torque`, against the peak torque through the gear"},
    &G::peak_torque);
  f(FieldInfo{"max_input_speed", Q::gearbox_input_speed, "largest input speed, against the peak motor speed"},
    &G::max_input_speed);
  f(FieldInfo{"mass", Q::drive_mass, "the gearbox's mass, with the motor's at the drive's `mount`"}, &G::mass);
}

template <typename Scalar, typename F> void for_each_drive_field(F&& f) {
  using Q = RangedQuantity;
  using D = Drive<Scalar>;
  f(FieldInfo{"rotor_inertia", Q::rotor_inertia, "motor rotor inertia I_rho"}, &D::rotor_inertia);
  f(FieldInfo{"gear_ratio", Q::gear_ratio, "n: motor angle = n q (rad/m for the slide), signed, non-zero"},
    &D::gear_ratio);
  f(FieldInfo{"viscous", Q::viscous, "motor-side viscous friction b"}, &D::viscous);
  f(FieldInfo{"coulomb", Q::coulomb, "motor-side Coulomb friction tau_c"}, &D::coulomb);
  f(FieldInfo{"efficiency", Q::efficiency,
              "eta of the transmission: only the torque through the gear pays its losses (\"Definitions\"); the "
              "dynamics and `simulate` do not use it"},
    &D::efficiency);
}

template <typename F> void for_each_limit_rate_field(F&& f) {
  using Q = RangedQuantity;
  f(FieldInfo{"velocity", Q::velocity_limit, "largest |qd|"}, &JointLimit::velocity);
  f(FieldInfo{"acceleration", Q::acceleration_limit, "largest |qdd|"}, &JointLimit::acceleration);
}

}  // namespace rpr
