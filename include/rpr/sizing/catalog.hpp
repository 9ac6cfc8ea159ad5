/// \file catalog.hpp
/// \brief Part catalogs for drive selection: motors and gearboxes (or linear transmissions) as a datasheet gives
/// them, which gearboxes fit which motor, the columns of the catalog files listed once, the physical range of each
/// catalog value, and the drive a motor and a gearbox make.
///
/// The column names and units are those of the Motor-Gearbox Database MGDB (SI throughout; examples/catalogs/
/// README.md); the files are read by rpr/sizing/catalog_csv.hpp. A value a datasheet does not give is an empty
/// optional, never a guess: the selection leaves out a part whose missing value it needs, and says so.
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "rpr/core/errors.hpp"
#include "rpr/core/format.hpp"
#include "rpr/parameters/parameters.hpp"
#include "rpr/parameters/ranges.hpp"

namespace rpr {

/// \brief What a transmission turns its input into: a rotation (a gearbox; ratio input/output speed, torques in
/// N m) or a translation (a screw, rack or belt; ratio in rad/m, output torques are forces in N).
enum class TransmissionKind { rotary, linear };

/// \brief One motor of a catalog, in SI units (MGDB's columns).
struct MotorPart {
  std::string key;                              ///< code + `_` + ID, unique in its file; no `*`, `/`, `\`
  std::string manufacturer;                     ///< the vendor
  std::string id;                               ///< the vendor's part number (MGDB's `ID`)
  std::string source;                           ///< the `source` column if the file has one, else ""
  std::size_t line = 0;                         ///< its 1-based line in its file (for messages)
  std::optional<double> mass;                   ///< [kg]; empty: unknown (the selection leaves the part out)
  double inertia = 0;                           ///< rotor inertia [kg m^2] (required)
  std::optional<double> torque_constant;        ///< k_t [N m/A]
  std::optional<double> resistance;             ///< R, terminal to terminal [ohm]
  std::optional<double> voltage;                ///< V, nominal voltage [V]
  std::optional<double> max_int_torque;         ///< peak (intermittent) torque [N m]
  std::optional<double> max_cont_torque;        ///< continuous torque [N m] (or k_t I_nom)
  std::optional<double> max_int_speed;          ///< largest speed [rad/s]
  std::optional<double> rth1;                   ///< winding to housing, or lumped with rth2 empty [K/W]
  std::optional<double> rth2;                   ///< housing to ambient [K/W]
  std::optional<double> thermal_time_constant;  ///< of the winding [s]
  std::optional<double> max_temperature;        ///< largest winding temperature [deg C]
  std::optional<double> cost;                   ///< a price (one currency throughout a catalog)
};

/// \brief One gearbox or linear transmission of a catalog, in SI units (MGDB's columns).
struct GearboxPart {
  std::string key;                                   ///< code + `_` + ID, unique in its file; no `*`, `/`, `\`
  std::string manufacturer;                          ///< the vendor
  std::string id;                                    ///< the vendor's part number (MGDB's `ID`)
  std::string type;                                  ///< e.g. `strain_wave`, `planetary`, `screw`
  std::string source;                                ///< the `source` column if the file has one, else ""
  std::size_t line = 0;                              ///< its 1-based line in its file (for messages)
  double ratio = 1;                                  ///< input / output speed, > 0 (rad/m for a linear transmission)
  std::optional<double> mass;                        ///< [kg]; empty: unknown
  double inertia = 0;                                ///< at the input [kg m^2] (required)
  TransmissionKind kind = TransmissionKind::rotary;  ///< transmission_kind(type)
  std::optional<double> efficiency;                  ///< rated efficiency; empty: unknown
  int direction = 1;                                 ///< +1 output turns with the input, -1 against (empty field: +1)
  std::optional<double> max_int_torque;              ///< repeated peak output torque [N m, or N for linear]
  std::optional<double> max_cont_torque;             ///< rated continuous output torque [N m, or N for linear]
  std::optional<double> max_input_speed;             ///< largest input speed [rad/s]
  std::optional<double> cost;                        ///< a price (one currency throughout a catalog)
};

/// \brief A catalog: its motors, its gearboxes and which of them fit together.
struct Catalog {
  std::vector<MotorPart> motors;
  std::vector<GearboxPart> gearboxes;
  /// compatible[i] = indices into gearboxes that fit motors[i], sorted, each once; empty optional = no
  /// compatibility file: every pair fits. With a compatibility file, a motor without a row fits no gearbox.
  std::optional<std::vector<std::vector<std::size_t>>> compatible;
  std::string motors_file;         ///< the name the motors were read under
  std::string gearboxes_file;      ///< the name the gearboxes were read under
  std::string compatibility_file;  ///< the name the compatibility was read under ("" without one)
};

/// \brief The quantities of a catalog that have a physical range (one row of catalog_ranges() each); \c text marks
/// a text column and has no row.
enum class CatalogQuantity {
  part_mass,
  rotor_inertia,
  gearbox_inertia,
  motor_torque,
  nominal_current,
  motor_speed,
  torque_constant,
  resistance,
  supply_voltage,
  thermal_resistance,
  thermal_time_constant,
  max_temperature,
  gear_ratio,
  efficiency,
  direction,
  gearbox_torque,
  gearbox_input_speed,
  cost,
  text,
};

/// \brief The physical range of one catalog quantity: a value outside it is refused with the range, what the
/// quantity is and, where a unit slip is the likely cause, a hint ("kg cm^2 given as kg m^2?").
struct CatalogRange {
  CatalogQuantity quantity;
  SignRule sign;          ///< checked first
  double lower, upper;    ///< inclusive bounds (a lower bound 0 with SignRule::positive: exclusive)
  const char* unit;       ///< e.g. "kg m^2"; "" for a pure number
  bool infinite_is_none;  ///< a limit: MGDB's `Inf`/`inf` reads as "not given" (no limit)
  const char* meaning;    ///< what the quantity is, for messages: "a rotor's inertia"
  const char* hint;       ///< the likely slip behind a value outside the range, or ""
};

/// \brief How much of a column a catalog file must have.
enum class ColumnRule {
  optional,   ///< the column may be absent from the header; its values may be empty
  in_header,  ///< the header must name the column; a row's value may be empty (not given)
  every_row,  ///< the header must name the column, and every row must give a value
};

/// \brief What one column of a catalog file is.
struct ColumnInfo {
  const char* name;          ///< as the header spells it (MGDB's name): "k_t"
  const char* unit;          ///< the range's unit, "" for a text column or a pure number
  CatalogQuantity quantity;  ///< its range (catalog_range()), CatalogQuantity::text for a text column
  ColumnRule required;       ///< whether the header must name it and every row give it
  const char* meaning;       ///< what it is, for the documentation
};

/// \brief Every catalog range, in the order of CatalogQuantity (without \c text). The rows for quantities a
/// Drive also has take their bounds from parameter_ranges(), so that a part the reader accepts makes a valid drive.
inline const std::array<CatalogRange, 18>& catalog_ranges();

/// \brief The row of \p q in catalog_ranges().
/// \param q the quantity.
/// \throws rpr::Error for CatalogQuantity::text (no range) or a table out of order.
inline const CatalogRange& catalog_range(CatalogQuantity q);

/// \brief A catalog range as messages write it: "[0, 1] kg m^2", "(0, 1]" for a positive quantity with lower
/// bound 0, "1 or -1" for the direction.
/// \param r the range.
inline std::string catalog_range_text(const CatalogRange& r);

/// \brief Calls \p f(info, member) for every column of a motor catalog (MGDB's names), in the files' order. The
/// column `I_nom` [A], which may stand in for `max_cont_torque` (as k_t I_nom), is motor_nominal_current_column().
/// \param f a callable taking (const ColumnInfo&, M MotorPart::*) for M std::string, double and
///        std::optional<double>.
template <typename F> void for_each_motor_column(F&& f);

/// \brief The column `I_nom` [A] of a motor catalog (MGDB's nominal current): where a row gives no
/// `max_cont_torque`, its max_cont_torque is k_t I_nom.
inline ColumnInfo motor_nominal_current_column();

/// \brief Calls \p f(info, member) for every column of a gearbox catalog (MGDB's names), in the files' order.
/// \param f a callable taking (const ColumnInfo&, M GearboxPart::*) for M std::string, double, int (the
///        direction) and std::optional<double>.
template <typename F> void for_each_gearbox_column(F&& f);

/// \brief The kind of a transmission from its catalog `type`: `screw`, `rack` and `belt` are linear, anything else
/// rotary.
/// \param type the `type` column, as written (lower case).
inline TransmissionKind transmission_kind(const std::string& type);

/// \brief Whether a transmission can serve a joint: the slide (joint index 1) only a linear one, the revolute
/// joints (indices 0 and 2) only a rotary one.
/// \param gearbox the transmission.
/// \param joint the joint's index, 0, 1 or 2 (0 is joint 1).
/// \throws rpr::Error if \p joint is not 0, 1 or 2.
inline bool serves_joint(const GearboxPart& gearbox, int joint);

/// \brief The drive a motor and a gearbox make, on top of \p base: a copy of \p base (its viscous and Coulomb
/// friction, its ambient temperature kept) with the parts' inertias, ratio, efficiency and ratings.
///
/// rotor_inertia = motor inertia + gearbox inertia (at the input); gear_ratio = ratio x direction; efficiency =
/// the gearbox's if given, else base's. Motor ratings: rated_torque = max_cont_torque, peak_torque =
/// max_int_torque, max_speed = max_int_speed, torque_constant = k_t, resistance = R, supply_voltage = V,
/// thermal_resistance = Rth1 + Rth2 (Rth1 alone if Rth2 is empty: lumped; empty if Rth1 is empty),
/// thermal_time_constant, max_temperature, mass (0 if unknown). Gearbox ratings: rated_torque = max_cont_torque,
/// peak_torque = max_int_torque, max_input_speed, mass (0 if unknown). A rating the catalog does not give is
/// empty in the result, whatever base had.
/// \param base the drive whose friction and ambient temperature are kept.
/// \param motor the motor.
/// \param gearbox the gearbox (or linear transmission).
template <typename Scalar>
Drive<Scalar> fill_drive(const Drive<Scalar>& base, const MotorPart& motor, const GearboxPart& gearbox);

/// \brief Whether a gearbox key matches a compatibility pattern: equal, or, for a pattern ending in `*` (a prefix
/// wildcard), starting with the pattern before the `*` (`HD_CSF*` matches `HD_CSF-14-50-2UH`; `*` matches all).
/// \param pattern a key, or a key prefix followed by `*`.
/// \param key the gearbox key.
/// \throws rpr::Error if \p pattern has a `*` other than at its end (the reader refuses such patterns first,
///         naming their line).
inline bool key_matches(const std::string& pattern, const std::string& key);

// ---- implementation ------------------------------------------------------------------------------------------------

inline const std::array<CatalogRange, 18>& catalog_ranges() {
  using Q = CatalogQuantity;
  using S = SignRule;
  // A row of parameter_ranges() with the catalog's own quantity, limit flag, meaning and hint.
  const auto like = [](Q q, RangedQuantity r, bool limit, const char* meaning, const char* hint) {
    const ParameterRange& p = parameter_range(r);
    return CatalogRange{q, p.sign, p.lower, p.upper, p.unit, limit, meaning, hint};
  };
  static const std::array<CatalogRange, 18> table{{
      {Q::part_mass, S::non_negative, 0, 1000, "kg", false, "a part's mass", "g given as kg?"},
      {Q::rotor_inertia, S::non_negative, 0, 1, "kg m^2", false, "a rotor's inertia", "kg cm^2 given as kg m^2?"},
      {Q::gearbox_inertia, S::non_negative, 0, 1, "kg m^2", false, "a gearbox's inertia at its input",
       "kg cm^2 given as kg m^2?"},
      like(Q::motor_torque, RangedQuantity::motor_torque, true, "a motor torque", "mN m given as N m?"),
      {Q::nominal_current, S::positive, 1e-6, 1e5, "A", true, "a nominal current", "mA given as A?"},
      like(Q::motor_speed, RangedQuantity::motor_speed, true, "a motor speed", "rpm given as rad/s?"),
      like(Q::torque_constant, RangedQuantity::torque_constant, false, "a torque constant", "mN m/A given as N m/A?"),
      like(Q::resistance, RangedQuantity::resistance, false, "a winding resistance", ""),
      like(Q::supply_voltage, RangedQuantity::supply_voltage, false, "a nominal voltage", ""),
      like(Q::thermal_resistance, RangedQuantity::thermal_resistance, false, "a thermal resistance", ""),
      like(Q::thermal_time_constant, RangedQuantity::thermal_time_constant, false, "a winding's thermal time constant",
           "minutes given as seconds?"),
      like(Q::max_temperature, RangedQuantity::max_temperature, false, "a winding temperature limit", ""),
      {Q::gear_ratio, S::positive, parameter_range(RangedQuantity::gear_ratio).lower,
       parameter_range(RangedQuantity::gear_ratio).upper, "", false,
       "a gear ratio, input / output speed (rad/m for a linear transmission; the sign is the direction's)", ""},
      like(Q::efficiency, RangedQuantity::efficiency, false, "a transmission efficiency", "a percentage?"),
      {Q::direction, S::non_zero, -1, 1, "", false, "a direction: 1 the output turns with the input, -1 against",
       ""},
      like(Q::gearbox_torque, RangedQuantity::gearbox_torque, true, "a gearbox output torque (a force for linear)",
           ""),
      like(Q::gearbox_input_speed, RangedQuantity::gearbox_input_speed, true, "a gearbox input speed",
           "rpm given as rad/s?"),
      {Q::cost, S::non_negative, 0, 1e9, "", false, "a price", ""},
  }};
  return table;
}

inline const CatalogRange& catalog_range(CatalogQuantity q) {
  if (q == CatalogQuantity::text) throw Error("rpr: catalog_range(): a text column has no range");
  const CatalogRange& r = catalog_ranges()[static_cast<std::size_t>(q)];
  if (r.quantity != q) throw Error("rpr: catalog_ranges() is not in the order of CatalogQuantity");
  return r;
}

inline std::string catalog_range_text(const CatalogRange& r) {
  if (r.quantity == CatalogQuantity::direction) return "1 or -1";
  const std::string unit = r.unit[0] != '\0' ? std::string(" ") + r.unit : std::string();
  const bool open_lower = r.sign == SignRule::positive && r.lower == 0;
  return (open_lower ? "(" : "[") + format_number(r.lower) + ", " + format_number(r.upper) + "]" + unit;
}

namespace detail {

/// A column whose unit is its range's.
inline ColumnInfo catalog_column(const char* name, CatalogQuantity q, ColumnRule rule, const char* meaning) {
  return ColumnInfo{name, q == CatalogQuantity::text ? "" : catalog_range(q).unit, q, rule, meaning};
}

/// What is wrong with the value \p x of column \p name (quantity \p q), or "" if nothing: the sign, then the range,
/// with the quantity's meaning and hint: "inertia 5 kg m^2 is outside [0, 1] kg m^2 (a rotor's inertia; kg cm^2
/// given as kg m^2?)".
inline std::string catalog_value_problem(const char* name, CatalogQuantity q, double x) {
  const CatalogRange& r = catalog_range(q);
  const std::string value = std::string(name) + " " + format_number(x) + (r.unit[0] != '\0' ? " " : "") + r.unit;
  const std::string why =
      std::string(" (") + r.meaning + (r.hint[0] != '\0' ? std::string("; ") + r.hint : std::string()) + ")";
  if (q == CatalogQuantity::direction) {
    if (x == 1 || x == -1) return "";
    return value + " must be 1 or -1 (" + r.meaning + ")";
  }
  if (r.sign == SignRule::positive && !(x > 0)) return value + " must be > 0 (" + r.meaning + ")";
  if (r.sign == SignRule::non_negative && !(x >= 0)) return value + " must be >= 0 (" + r.meaning + ")";
  if (r.sign == SignRule::non_zero && x == 0) return value + " must not be 0 (" + r.meaning + ")";
  if (x < r.lower || x > r.upper) return value + " is outside " + catalog_range_text(r) + why;
  return "";
}

}  // namespace detail

template <typename F> void for_each_motor_column(F&& f) {
  using Q = CatalogQuantity;
  using R = ColumnRule;
  using M = MotorPart;
  const auto c = detail::catalog_column;
  f(c("key", Q::text, R::every_row, "manufacturer code + `_` + ID, unique; no `*`, `/` or `\\`"), &M::key);
  f(c("manufacturer", Q::text, R::every_row, "vendor"), &M::manufacturer);
  f(c("ID", Q::text, R::every_row, "vendor article/part number (or MGDB's ID)"), &M::id);
  f(c("mass", Q::part_mass, R::in_header, "the motor's mass (empty: unknown)"), &M::mass);
  f(c("inertia", Q::rotor_inertia, R::every_row, "rotor inertia"), &M::inertia);
  f(c("k_t", Q::torque_constant, R::in_header, "torque constant"), &M::torque_constant);
  f(c("R", Q::resistance, R::in_header, "terminal resistance, phase to phase"), &M::resistance);
  f(c("V", Q::supply_voltage, R::in_header, "nominal (design) voltage"), &M::voltage);
  f(c("max_int_torque", Q::motor_torque, R::in_header, "peak (intermittent) torque, >= `max_cont_torque`"),
    &M::max_int_torque);
  f(c("max_cont_torque", Q::motor_torque, R::in_header,
      "continuous (nominal) torque; the header may have `I_nom` instead (then k_t x I_nom)"),
    &M::max_cont_torque);
  f(c("max_int_speed", Q::motor_speed, R::in_header, "largest permissible speed"), &M::max_int_speed);
  f(c("Rth1", Q::thermal_resistance, R::in_header, "winding to housing (or lumped, with `Rth2` empty)"), &M::rth1);
  f(c("Rth2", Q::thermal_resistance, R::in_header, "housing to ambient"), &M::rth2);
  f(c("thermal_time_constant", Q::thermal_time_constant, R::optional, "of the winding"), &M::thermal_time_constant);
  f(c("max_temperature", Q::max_temperature, R::optional, "largest winding temperature"), &M::max_temperature);
  f(c("cost", Q::cost, R::optional, "a price"), &M::cost);
  f(c("source", Q::text, R::optional, "the document the values come from"), &M::source);
}

inline ColumnInfo motor_nominal_current_column() {
  return detail::catalog_column("I_nom", CatalogQuantity::nominal_current, ColumnRule::optional,
                                "nominal (largest RMS) current: max_cont_torque = k_t x I_nom where a row gives no "
                                "`max_cont_torque`");
}

template <typename F> void for_each_gearbox_column(F&& f) {
  using Q = CatalogQuantity;
  using R = ColumnRule;
  using G = GearboxPart;
  const auto c = detail::catalog_column;
  f(c("key", Q::text, R::every_row, "manufacturer code + `_` + ID, unique; no `*`, `/` or `\\`"), &G::key);
  f(c("manufacturer", Q::text, R::every_row, "vendor"), &G::manufacturer);
  f(c("ID", Q::text, R::every_row, "vendor article/part number (or MGDB's ID)"), &G::id);
  f(c("ratio", Q::gear_ratio, R::every_row, "input speed / output speed (rad/m for a linear transmission)"),
    &G::ratio);
  f(c("mass", Q::part_mass, R::in_header, "the gearbox's mass (empty: unknown)"), &G::mass);
  f(c("inertia", Q::gearbox_inertia, R::every_row, "inertia at the input"), &G::inertia);
  f(c("type", Q::text, R::every_row, "`strain_wave`, `planetary`, ...; `screw`, `rack`, `belt`: linear"), &G::type);
  f(c("efficiency", Q::efficiency, R::in_header, "rated efficiency (empty: unknown)"), &G::efficiency);
  f(c("direction", Q::direction, R::in_header, "1 the output turns with the input, -1 against (empty: 1)"),
    &G::direction);
  f(c("max_int_torque", Q::gearbox_torque, R::in_header, "repeated peak output torque, >= `max_cont_torque`"),
    &G::max_int_torque);
  f(c("max_cont_torque", Q::gearbox_torque, R::in_header, "rated continuous output torque"), &G::max_cont_torque);
  f(c("max_input_speed", Q::gearbox_input_speed, R::optional, "largest input speed"), &G::max_input_speed);
  f(c("cost", Q::cost, R::optional, "a price"), &G::cost);
  f(c("source", Q::text, R::optional, "the document the values come from"), &G::source);
}

inline TransmissionKind transmission_kind(const std::string& type) {
  if (type == "screw" || type == "rack" || type == "belt") return TransmissionKind::linear;
  return TransmissionKind::rotary;
}

inline bool serves_joint(const GearboxPart& gearbox, int joint) {
  if (joint < 0 || joint > 2) throw Error("rpr: serves_joint(): joint index " + std::to_string(joint) +
                                          " is not 0, 1 or 2");
  return (gearbox.kind == TransmissionKind::linear) == (joint == 1);
}

template <typename Scalar>
Drive<Scalar> fill_drive(const Drive<Scalar>& base, const MotorPart& motor, const GearboxPart& gearbox) {
  Drive<Scalar> d = base;
  d.rotor_inertia = Scalar(motor.inertia + gearbox.inertia);
  d.gear_ratio = Scalar(gearbox.ratio * gearbox.direction);
  if (gearbox.efficiency) d.efficiency = Scalar(*gearbox.efficiency);

  d.motor.rated_torque = motor.max_cont_torque;
  d.motor.peak_torque = motor.max_int_torque;
  d.motor.max_speed = motor.max_int_speed;
  d.motor.torque_constant = motor.torque_constant;
  d.motor.resistance = motor.resistance;
  d.motor.supply_voltage = motor.voltage;
  d.motor.thermal_resistance.reset();
  if (motor.rth1) d.motor.thermal_resistance = *motor.rth1 + motor.rth2.value_or(0);
  d.motor.thermal_time_constant = motor.thermal_time_constant;
  d.motor.max_temperature = motor.max_temperature;

  d.gearbox.rated_torque = gearbox.max_cont_torque;
  d.gearbox.peak_torque = gearbox.max_int_torque;
  d.gearbox.max_input_speed = gearbox.max_input_speed;

  // The parts' masses (0 where the catalog does not give them).
  d.motor.mass = motor.mass.value_or(0);
  d.gearbox.mass = gearbox.mass.value_or(0);
  return d;
}

inline bool key_matches(const std::string& pattern, const std::string& key) {
  const std::size_t star = pattern.find('*');
  if (star == std::string::npos) return pattern == key;
  if (star + 1 != pattern.size())
    throw Error("rpr: key pattern \"" + pattern + "\": a * may only end a pattern (a prefix wildcard)");
  return key.size() >= star && key.compare(0, star, pattern, 0, star) == 0;
}

}  // namespace rpr
