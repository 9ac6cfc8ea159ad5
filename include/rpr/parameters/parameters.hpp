/// \file parameters.hpp
/// \brief Physical parameters of an R-P-R manipulator: lengths, links, payload, drives with their ratings, joint
/// limits and gravity.
///
/// Conventions are those of docs/model.md: link i's parameters are given in its own frame i, the payload in the
/// gripper frame 3, gravity in the base frame. The drives' ratings and the joint limits do not enter the dynamics:
/// the drive checks (rpr/sizing/drive_checks.hpp), the end stops of the simulator and the inverse kinematics read
/// them.
///
/// Construction by name: a Drive, a MotorRating, a GearboxRating and a JointLimit are built with functions named
/// after their fields, `Drived().with_gear_ratio(120).with_rotor_inertia(1.3e-4)`, so that no two numbers can be
/// swapped by their order; positional brace-initialisation of these types does not compile.
#pragma once

#include <array>
#include <limits>
#include <optional>

#include "rpr/core/types.hpp"

namespace rpr {

namespace detail {
/// A copy of \p object with \p member set to \p value: the body of every with_...() function.
template <typename T, typename M, typename V> T with_member(const T& object, M T::*member, const V& value);
}  // namespace detail

/// \brief A rigid body: mass, centre of mass and inertia tensor about the centre of mass.
///
/// \c com holds frame-i coordinates relative to the frame origin O_i; \c inertia is the tensor about the centre of
/// mass in frame-i axes (its entries, not products of inertia with a flipped sign). The three members have different
/// types, so that `RigidBodyd{mass, com, inertia}` cannot mix them up; the with_...() functions name them.
template <typename Scalar> struct RigidBody {
  Scalar mass{0};
  Vector3<Scalar> com{Vector3<Scalar>::Zero()};
  Matrix3<Scalar> inertia{Matrix3<Scalar>::Zero()};

  /// \brief Builds a body from the six tensor entries [Ixx, Iyy, Izz, Ixy, Ixz, Iyz] of the model file.
  /// \param mass [kg].
  /// \param com centre of mass in frame i [m].
  /// \param e the entries [Ixx, Iyy, Izz, Ixy, Ixz, Iyz] of the tensor about the centre of mass [kg m^2].
  static RigidBody from_entries(const Scalar& mass, const Vector3<Scalar>& com, const std::array<Scalar, 6>& e) {
    RigidBody b;
    b.mass = mass;
    b.com = com;
    b.inertia << e[0], e[3], e[4],  //
        e[3], e[1], e[5],           //
        e[4], e[5], e[2];
    return b;
  }

  /// \brief A copy with the mass \p m [kg].
  RigidBody with_mass(const Scalar& m) const { return detail::with_member(*this, &RigidBody::mass, m); }
  /// \brief A copy with the centre of mass \p c (frame i, relative to O_i) [m].
  RigidBody with_com(const Vector3<Scalar>& c) const { return detail::with_member(*this, &RigidBody::com, c); }
  /// \brief A copy with the inertia tensor \p I about the centre of mass, frame-i axes [kg m^2].
  RigidBody with_inertia(const Matrix3<Scalar>& I) const { return detail::with_member(*this, &RigidBody::inertia, I); }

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

/// \brief What a joint may do: its position range (the end stops), its largest speed and acceleration.
///
/// Joint-side units: [rad, rad/s, rad/s^2] for joints 1 and 3, [m, m/s, m/s^2] for the slide. An infinite bound is
/// no limit (the default). One type serves the model (Parameters::limits, checked by the drive checks), the
/// simulator (SimulationOptions::limits: the end stops) and the inverse kinematics (solutions inside the range).
struct JointLimit {
  double lower = -std::numeric_limits<double>::infinity();        ///< smallest position [rad or m]
  double upper = +std::numeric_limits<double>::infinity();        ///< largest position [rad or m]
  double velocity = std::numeric_limits<double>::infinity();      ///< largest |qd| [rad/s or m/s]
  double acceleration = std::numeric_limits<double>::infinity();  ///< largest |qdd| [rad/s^2 or m/s^2]

  /// \brief No limit at all.
  JointLimit() = default;
  /// \brief The position range [\p lower, \p upper] alone: `JointLimit{-0.2, 0.6}`.
  JointLimit(double lower, double upper) : lower(lower), upper(upper) {}

  /// \brief The position range [\p lower, \p upper] alone (the named form of JointLimit(lower, upper)).
  static JointLimit position(double lower, double upper) { return JointLimit(lower, upper); }
  /// \brief A copy with the position range [\p lo, \p hi].
  JointLimit with_position(double lo, double hi) const {
    JointLimit l = *this;
    l.lower = lo;
    l.upper = hi;
    return l;
  }
  /// \brief A copy with the speed limit |qd| <= \p v.
  JointLimit with_velocity(double v) const { return detail::with_member(*this, &JointLimit::velocity, v); }
  /// \brief A copy with the acceleration limit |qdd| <= \p a.
  JointLimit with_acceleration(double a) const { return detail::with_member(*this, &JointLimit::acceleration, a); }
  /// \brief Whether both position bounds are finite (a range the drive checks can measure against).
  bool has_position_range() const {
    return lower > -std::numeric_limits<double>::infinity() && upper < std::numeric_limits<double>::infinity();
  }
};

/// \brief The limits of the three joints; limits[0] is joint 1.
using JointLimits = std::array<JointLimit, 3>;

/// \brief A motor's datasheet ratings, motor side; each one is optional, and a drive check is made only where the
/// ratings it needs are given (docs/tool.md, "Definitions").
struct MotorRating {
  std::optional<double> rated_torque;           ///< continuous (rated) torque [N m]
  std::optional<double> peak_torque;            ///< peak torque [N m], >= rated_torque
  std::optional<double> max_speed;              ///< largest speed [rad/s]
  std::optional<double> torque_constant;        ///< k_t [N m / A] (= the back-EMF constant [V s / rad], SI)
  std::optional<double> resistance;             ///< winding resistance R [ohm] (terminal to terminal)
  std::optional<double> supply_voltage;         ///< the largest voltage the drive can apply [V]
  std::optional<double> thermal_resistance;     ///< R_th, winding to ambient [K / W]
  std::optional<double> thermal_time_constant;  ///< tau_th of the winding [s]
  std::optional<double> max_temperature;        ///< largest winding temperature [deg C]
  double ambient_temperature = 25;              ///< T_amb [deg C]
  /// The motor's mass [kg]: a point mass at the drive's mount (Drive::mount), in the dynamics of the link it rides on.
  double mass = 0;

  MotorRating() {}  // user-provided: no positional brace-initialisation (use the with_...() functions)

  /// \brief A copy with rated_torque \p x [N m].
  MotorRating with_rated_torque(double x) const { return detail::with_member(*this, &MotorRating::rated_torque, x); }
  /// \brief A copy with peak_torque \p x [N m].
  MotorRating with_peak_torque(double x) const { return detail::with_member(*this, &MotorRating::peak_torque, x); }
  /// \brief A copy with max_speed \p x [rad/s].
  MotorRating with_max_speed(double x) const { return detail::with_member(*this, &MotorRating::max_speed, x); }
  /// \brief A copy with torque_constant \p x [N m / A].
  MotorRating with_torque_constant(double x) const {
    return detail::with_member(*this, &MotorRating::torque_constant, x);
  }
  /// \brief A copy with resistance \p x [ohm].
  MotorRating with_resistance(double x) const { return detail::with_member(*this, &MotorRating::resistance, x); }
  /// \brief A copy with supply_voltage \p x [V].
  MotorRating with_supply_voltage(double x) const {
    return detail::with_member(*this, &MotorRating::supply_voltage, x);
  }
  /// \brief A copy with thermal_resistance \p x [K / W].
  MotorRating with_thermal_resistance(double x) const {
    return detail::with_member(*this, &MotorRating::thermal_resistance, x);
  }
  /// \brief A copy with thermal_time_constant \p x [s].
  MotorRating with_thermal_time_constant(double x) const {
    return detail::with_member(*this, &MotorRating::thermal_time_constant, x);
  }
  /// \brief A copy with max_temperature \p x [deg C].
  MotorRating with_max_temperature(double x) const {
    return detail::with_member(*this, &MotorRating::max_temperature, x);
  }
  /// \brief A copy with ambient_temperature \p x [deg C].
  MotorRating with_ambient_temperature(double x) const {
    return detail::with_member(*this, &MotorRating::ambient_temperature, x);
  }
  /// \brief A copy with the mass \p x [kg].
  MotorRating with_mass(double x) const { return detail::with_member(*this, &MotorRating::mass, x); }

  /// \brief Whether any rating is given (the ambient temperature alone is none).
  bool any() const {
    return rated_torque || peak_torque || max_speed || torque_constant || resistance || supply_voltage ||
           thermal_resistance || thermal_time_constant || max_temperature;
  }
};

/// \brief A gearbox's (or screw's) datasheet ratings; its torques are on the joint side ([N m], or [N] for the
/// slide), its input speed on the motor side. Each one is optional.
struct GearboxRating {
  std::optional<double> rated_torque;     ///< rated output torque, against the mean cubic torque [N m or N]
  std::optional<double> peak_torque;      ///< peak output torque [N m or N], >= rated_torque
  std::optional<double> max_input_speed;  ///< largest input (motor) speed [rad/s]
  /// The gearbox's mass [kg]: with the motor's, a point mass at the drive's mount (Drive::mount).
  double mass = 0;

  GearboxRating() {}  // user-provided: no positional brace-initialisation (use the with_...() functions)

  /// \brief A copy with rated_torque \p x [N m or N].
  GearboxRating with_rated_torque(double x) const {
    return detail::with_member(*this, &GearboxRating::rated_torque, x);
  }
  /// \brief A copy with peak_torque \p x [N m or N].
  GearboxRating with_peak_torque(double x) const { return detail::with_member(*this, &GearboxRating::peak_torque, x); }
  /// \brief A copy with max_input_speed \p x [rad/s].
  GearboxRating with_max_input_speed(double x) const {
    return detail::with_member(*this, &GearboxRating::max_input_speed, x);
  }
  /// \brief A copy with the mass \p x [kg].
  GearboxRating with_mass(double x) const { return detail::with_member(*this, &GearboxRating::mass, x); }

  /// \brief Whether any rating is given.
  bool any() const { return rated_torque || peak_torque || max_input_speed; }
};

/// \brief Where a drive's motor and gearbox ride: on which link, and where in that link's frame.
///
/// The drive is a point mass (the motor's and the gearbox's masses) at \c position in frame \c link (docs/model.md,
/// "Drive masses"); link 0 is the base, which does not move (the mass enters nothing), links 1-3 the moving links.
struct DriveMount {
  int link = 0;                                  ///< 0: the base; 1, 2, 3: link 1, 2, 3
  Vector3d position{Vector3d::Zero()};           ///< in frame \c link, relative to its origin [m]

  /// \brief On link \p link (0: the base) at \p position in its frame.
  static DriveMount on_link(int link, const Vector3d& position = Vector3d::Zero()) {
    DriveMount m;
    m.link = link;
    m.position = position;
    return m;
  }
};

/// \brief A drive: motor behind a transmission. Motor angle = gear_ratio * q (gear_ratio in rad/m for the
/// prismatic joint). Rotor inertia, viscous and Coulomb friction are motor-side quantities.
///
/// The efficiency and the ratings are for the drive checks: the dynamics (M, C, G, F, the simulator) treat the
/// transmission as lossless apart from its friction. Built by name:
/// `Drived().with_gear_ratio(120).with_rotor_inertia(1.3e-4).with_viscous(2e-4).with_coulomb(0.03)`.
template <typename Scalar> struct Drive {
  Scalar rotor_inertia{0};  ///< I_rho [kg m^2], >= 0
  Scalar gear_ratio{1};     ///< n, signed, non-zero
  Scalar viscous{0};        ///< b [N m s / rad], >= 0, motor side
  Scalar coulomb{0};        ///< tau_c [N m], >= 0, motor side
  Scalar efficiency{1};     ///< eta of the transmission, in (0, 1] (docs/tool.md, "Definitions")
  MotorRating motor{};      ///< the motor's ratings and mass (none by default)
  GearboxRating gearbox{};  ///< the gearbox's ratings and mass (none by default)
  /// Where the drive's mass rides; none: on the link before its joint, at that link's frame origin (drive 1 on the
  /// base, drive 2 at O1 on link 1, drive 3 at O2 on link 2; default_drive_mount()).
  std::optional<DriveMount> mount{};

  Drive() {}  // user-provided: no positional brace-initialisation (use the with_...() functions)

  /// \brief A copy with the rotor inertia I_rho \p x [kg m^2].
  Drive with_rotor_inertia(const Scalar& x) const { return detail::with_member(*this, &Drive::rotor_inertia, x); }
  /// \brief A copy with the gear ratio n \p x (motor angle / joint position).
  Drive with_gear_ratio(const Scalar& x) const { return detail::with_member(*this, &Drive::gear_ratio, x); }
  /// \brief A copy with the motor-side viscous friction b \p x [N m s / rad].
  Drive with_viscous(const Scalar& x) const { return detail::with_member(*this, &Drive::viscous, x); }
  /// \brief A copy with the motor-side Coulomb friction tau_c \p x [N m].
  Drive with_coulomb(const Scalar& x) const { return detail::with_member(*this, &Drive::coulomb, x); }
  /// \brief A copy with the transmission efficiency eta \p x.
  Drive with_efficiency(const Scalar& x) const { return detail::with_member(*this, &Drive::efficiency, x); }
  /// \brief A copy with the motor ratings \p m.
  Drive with_motor(const MotorRating& m) const { return detail::with_member(*this, &Drive::motor, m); }
  /// \brief A copy with the gearbox ratings \p g.
  Drive with_gearbox(const GearboxRating& g) const { return detail::with_member(*this, &Drive::gearbox, g); }
  /// \brief A copy riding on \p m (DriveMount::on_link()).
  Drive with_mount(const DriveMount& m) const {
    Drive copy = *this;
    copy.mount = m;
    return copy;
  }
  /// \brief The drive's mass, motor and gearbox [kg].
  double mass() const { return motor.mass + gearbox.mass; }

  template <typename Other> Drive<Other> cast() const {
    Drive<Other> d;
    d.rotor_inertia = Other(rotor_inertia);
    d.gear_ratio = Other(gear_ratio);
    d.viscous = Other(viscous);
    d.coulomb = Other(coulomb);
    d.efficiency = Other(efficiency);
    d.motor = motor;
    d.gearbox = gearbox;
    d.mount = mount;
    return d;
  }
};

/// \brief Everything that defines one manipulator of a given scheme.
template <typename Scalar> struct Parameters {
  std::array<Scalar, 3> lengths{Scalar(1), Scalar(1), Scalar(1)};  ///< l1, l2, l3 [m]
  std::array<RigidBody<Scalar>, 3> links{};                        ///< links[0] is link 1
  RigidBody<Scalar> payload{};                                     ///< held at the gripper; mass 0: none
  std::array<Drive<Scalar>, 3> drives{};                           ///< drives[0] moves joint 1
  JointLimits limits{};                                            ///< limits[0] is joint 1's; none by default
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
    p.limits = limits;
    p.gravity = gravity.template cast<Other>();
    p.friction_regularisation = Other(friction_regularisation);
    return p;
  }
};

namespace detail {
template <typename T, typename M, typename V> T with_member(const T& object, M T::*member, const V& value) {
  T copy = object;
  copy.*member = value;
  return copy;
}
}  // namespace detail

using RigidBodyd = RigidBody<double>;
using Drived = Drive<double>;
using Parametersd = Parameters<double>;

}  // namespace rpr
