// Part catalogs: the types, column lists and drive of rpr/sizing/catalog.hpp, the CSV reader of
// rpr/sizing/catalog_csv.hpp, on the repository's catalogs (examples/catalogs) and on small texts.
#include <catch2/catch.hpp>

#include <algorithm>
#include <set>
#include <string>

#include "rpr/sizing/catalog.hpp"
#include "rpr/sizing/catalog_csv.hpp"

using Catch::Matchers::Contains;
using Catch::Matchers::Equals;
using Catch::Matchers::StartsWith;

namespace {

const std::string kMotorHeader =
    "key,manufacturer,ID,mass,inertia,k_t,R,V,max_int_torque,max_cont_torque,max_int_speed,Rth1,Rth2\n";
const std::string kMotorRow = "MM_1,maxon,1,2.1,0.000134,0.123,0.365,48,,0.8,575.959,1.85,1.3\n";
const std::string kMotors = kMotorHeader + kMotorRow;
const std::string kGearboxHeader =
    "key,manufacturer,ID,ratio,mass,inertia,type,efficiency,direction,max_int_torque,max_cont_torque\n";
const std::string kGearboxRow = "HD_1,Harmonic Drive,1,50,0.52,3.3e-06,strain_wave,,-1,18,5.4\n";
const std::string kGearboxes = kGearboxHeader + kGearboxRow + "HW_1,HIWIN,1,628.3185,1.1,3e-05,screw,0.85,1,6900,\n";

rpr::Catalog parse(const std::string& motors, const std::string& gearboxes = kGearboxes,
                   const std::optional<std::string>& compat = std::nullopt) {
  return rpr::parse_catalog(motors, "m.csv", gearboxes, "g.csv", compat, "c.csv");
}

// The message of the FileError parse() throws ("" if it throws none).
std::string error_of(const std::string& motors, const std::string& gearboxes = kGearboxes,
                     const std::optional<std::string>& compat = std::nullopt) {
  try {
    parse(motors, gearboxes, compat);
  } catch (const rpr::FileError& e) {
    return e.what();
  }
  return "";
}

std::size_t gearbox_index(const rpr::Catalog& c, const std::string& key) {
  for (std::size_t i = 0; i < c.gearboxes.size(); ++i)
    if (c.gearboxes[i].key == key) return i;
  FAIL("no gearbox " << key);
  return 0;
}

std::size_t motor_index(const rpr::Catalog& c, const std::string& key) {
  for (std::size_t i = 0; i < c.motors.size(); ++i)
    if (c.motors[i].key == key) return i;
  FAIL("no motor " << key);
  return 0;
}

std::string dir() { return RPR_CATALOG_DIR; }

}  // namespace

// ---- catalog.hpp ---------------------------------------------------------------------------------------------------

TEST_CASE("catalog ranges are in the order of CatalogQuantity; the columns are listed once with their ranges' units",
          "[catalog]") {
  for (std::size_t i = 0; i < rpr::catalog_ranges().size(); ++i)
    CHECK_NOTHROW(rpr::catalog_range(static_cast<rpr::CatalogQuantity>(i)));
  CHECK_THROWS_AS(rpr::catalog_range(rpr::CatalogQuantity::text), rpr::Error);
  CHECK(rpr::catalog_range_text(rpr::catalog_range(rpr::CatalogQuantity::rotor_inertia)) == "[0, 1] kg m^2");
  CHECK(rpr::catalog_range_text(rpr::catalog_range(rpr::CatalogQuantity::direction)) == "1 or -1");
  // The ratings a Drive also has take their bounds from parameter_ranges().
  CHECK(rpr::catalog_range(rpr::CatalogQuantity::efficiency).upper ==
        rpr::parameter_range(rpr::RangedQuantity::efficiency).upper);

  std::set<std::string> motor_names, gearbox_names;
  rpr::for_each_motor_column([&](const rpr::ColumnInfo& c, auto) {
    CHECK(motor_names.insert(c.name).second);
    if (c.quantity != rpr::CatalogQuantity::text) CHECK(std::string(c.unit) == rpr::catalog_range(c.quantity).unit);
  });
  rpr::for_each_gearbox_column([&](const rpr::ColumnInfo& c, auto) {
    CHECK(gearbox_names.insert(c.name).second);
    if (c.quantity != rpr::CatalogQuantity::text) CHECK(std::string(c.unit) == rpr::catalog_range(c.quantity).unit);
  });
  CHECK(motor_names.size() == 17);
  CHECK(gearbox_names.size() == 14);
  CHECK(motor_names.count("k_t") == 1);
  CHECK(motor_names.count(rpr::motor_nominal_current_column().name) == 0);
  CHECK(std::string(rpr::motor_nominal_current_column().unit) == "A");
}

TEST_CASE("transmission kinds, joints served and key patterns", "[catalog]") {
  CHECK(rpr::transmission_kind("screw") == rpr::TransmissionKind::linear);
  CHECK(rpr::transmission_kind("rack") == rpr::TransmissionKind::linear);
  CHECK(rpr::transmission_kind("belt") == rpr::TransmissionKind::linear);
  CHECK(rpr::transmission_kind("strain_wave") == rpr::TransmissionKind::rotary);
  CHECK(rpr::transmission_kind("planetary") == rpr::TransmissionKind::rotary);

  rpr::GearboxPart gear, screw;
  screw.kind = rpr::TransmissionKind::linear;
  CHECK(rpr::serves_joint(gear, 0));
  CHECK_FALSE(rpr::serves_joint(gear, 1));
  CHECK(rpr::serves_joint(gear, 2));
  CHECK_FALSE(rpr::serves_joint(screw, 0));
  CHECK(rpr::serves_joint(screw, 1));
  CHECK_FALSE(rpr::serves_joint(screw, 2));
  CHECK_THROWS_AS(rpr::serves_joint(gear, 3), rpr::Error);
  CHECK_THROWS_AS(rpr::serves_joint(gear, -1), rpr::Error);

  CHECK(rpr::key_matches("HD_CSF-14-50-2UH", "HD_CSF-14-50-2UH"));
  CHECK_FALSE(rpr::key_matches("HD_CSF-14-50", "HD_CSF-14-50-2UH"));
  CHECK(rpr::key_matches("HD_CSF*", "HD_CSF-14-50-2UH"));
  CHECK(rpr::key_matches("HD_CSF*", "HD_CSF"));
  CHECK_FALSE(rpr::key_matches("HD_CSF*", "HD_CS"));
  CHECK_FALSE(rpr::key_matches("HD_CSF*", "BK_HD_CSF"));
  CHECK(rpr::key_matches("*", "anything"));
  CHECK_THROWS_AS(rpr::key_matches("HD_*_2UH", "HD_CSF_2UH"), rpr::Error);
}

TEST_CASE("fill_drive: inertias summed, signed ratio, efficiency fallback, ratings from the parts", "[catalog]") {
  const rpr::Catalog c = rpr::read_catalog(dir() + "/motors.csv", dir() + "/gearboxes.csv");
  const rpr::Drived base = rpr::Drived()
                               .with_viscous(2e-4)
                               .with_coulomb(0.03)
                               .with_efficiency(0.9)
                               .with_gear_ratio(7)
                               .with_rotor_inertia(1)
                               .with_motor(rpr::MotorRating()
                                               .with_ambient_temperature(40)
                                               .with_peak_torque(99)
                                               .with_thermal_resistance(99)
                                               .with_mass(99))
                               .with_gearbox(rpr::GearboxRating().with_max_input_speed(99).with_mass(99));
  const rpr::MotorPart& re65 = c.motors[motor_index(c, "MM_353297")];
  const rpr::GearboxPart& csf = c.gearboxes[gearbox_index(c, "HD_CSF-25-50-2UH")];

  const rpr::Drived d = rpr::fill_drive(base, re65, csf);
  CHECK(d.viscous == 2e-4);
  CHECK(d.coulomb == 0.03);
  CHECK(d.rotor_inertia == Approx(0.000134 + 4.13e-05).epsilon(1e-14));
  CHECK(d.gear_ratio == -50);  // direction -1
  CHECK(d.efficiency == 0.9);  // the CSF row gives no efficiency: base's
  CHECK(d.motor.rated_torque == 0.8);
  CHECK_FALSE(d.motor.peak_torque);  // the sheet gives none; base's 99 is not kept
  CHECK(d.motor.max_speed == 575.959);
  CHECK(d.motor.torque_constant == 0.123);
  CHECK(d.motor.resistance == 0.365);
  CHECK(d.motor.supply_voltage == 48);
  CHECK(*d.motor.thermal_resistance == Approx(1.85 + 1.3).epsilon(1e-14));
  CHECK(d.motor.thermal_time_constant == 123);
  CHECK(d.motor.max_temperature == 125);
  CHECK(d.motor.ambient_temperature == 40);
  CHECK(d.motor.mass == 2.1);
  CHECK(d.gearbox.rated_torque == 39);
  CHECK(d.gearbox.peak_torque == 98);
  CHECK(d.gearbox.max_input_speed == 366.519);
  CHECK(d.gearbox.mass == 1.5);

  // A planetary unit with an efficiency and direction +1; a motor without Rth2 (lumped Rth1).
  const rpr::MotorPart& megaflux = c.motors[motor_index(c, "AM_MF0060020_48V")];
  const rpr::GearboxPart& npt = c.gearboxes[gearbox_index(c, "BK_AG3400-NPT025-MA_R16")];
  const rpr::Drived e = rpr::fill_drive(base, megaflux, npt);
  CHECK(e.gear_ratio == 16);
  CHECK(e.efficiency == 0.95);
  CHECK(e.motor.thermal_resistance == 3.1);
  CHECK_FALSE(e.motor.max_speed);
  CHECK_FALSE(e.motor.thermal_time_constant);
  CHECK_FALSE(e.gearbox.max_input_speed);  // empty in the row: base's 99 is not kept

  // A motor without Rth1 and without a mass.
  const rpr::MotorPart& tbm = c.motors[motor_index(c, "KM_TBM(S)-6025-A")];
  const rpr::Drived f = rpr::fill_drive(base, tbm, csf);
  CHECK_FALSE(f.motor.thermal_resistance);
  CHECK_FALSE(f.motor.resistance);
  CHECK(f.motor.mass == 0);
  CHECK(f.motor.peak_torque == 2.56);

  const rpr::Drive<float> g = rpr::fill_drive(rpr::Drive<float>(), re65, csf);
  CHECK(g.gear_ratio == -50.0f);
}

// ---- catalog_csv.hpp: the repository's catalogs --------------------------------------------------------------------

TEST_CASE("the repository's catalogs read: 22 motors, 30 gearboxes, compatibility for every motor", "[catalog]") {
  const rpr::Catalog c =
      rpr::read_catalog(dir() + "/motors.csv", dir() + "/gearboxes.csv", dir() + "/compatibility.csv");
  REQUIRE(c.motors.size() == 22);
  REQUIRE(c.gearboxes.size() == 30);
  REQUIRE(c.compatible);
  REQUIRE(c.compatible->size() == 22);
  for (const auto& fits : *c.compatible) {
    CHECK_FALSE(fits.empty());
    CHECK(std::is_sorted(fits.begin(), fits.end()));
    CHECK(std::adjacent_find(fits.begin(), fits.end()) == fits.end());
  }
  CHECK(c.motors_file == dir() + "/motors.csv");
  CHECK(c.compatibility_file == dir() + "/compatibility.csv");

  // MM_353297 fits every HD_CSF*, HW_* and BK_* row and the two GP 81 A gearheads, nothing else.
  std::vector<std::size_t> expected;
  for (std::size_t g = 0; g < c.gearboxes.size(); ++g) {
    const std::string& k = c.gearboxes[g].key;
    if (k.rfind("HD_CSF", 0) == 0 || k.rfind("HW_", 0) == 0 || k.rfind("BK_", 0) == 0 || k == "MM_701935" ||
        k == "MM_701936")
      expected.push_back(g);
  }
  CHECK(expected.size() == 9 + 6 + 7 + 2);
  CHECK((*c.compatible)[motor_index(c, "MM_353297")] == expected);
  // The frameless motors do not fit the Beckhoff units.
  const auto& tbm = (*c.compatible)[motor_index(c, "KM_TBM(S)-6013-A")];
  CHECK(tbm.size() == 9 + 6);
  CHECK(std::find(tbm.begin(), tbm.end(), gearbox_index(c, "BK_AG3400-NPT015-MA_R16")) == tbm.end());

  const rpr::MotorPart& re65 = c.motors[motor_index(c, "MM_353297")];
  CHECK(re65.line == 2);
  CHECK(re65.manufacturer == "maxon");
  CHECK(re65.id == "353297");
  CHECK(re65.mass == 2.1);
  CHECK(re65.inertia == 0.000134);
  CHECK(re65.torque_constant == 0.123);
  CHECK(re65.rth1 == 1.85);
  CHECK(re65.rth2 == 1.3);
  CHECK_FALSE(re65.max_int_torque);
  CHECK_FALSE(re65.cost);
  CHECK_THAT(re65.source, StartsWith("maxon data sheet RE 65"));
  const rpr::MotorPart& tbm_motor = c.motors[motor_index(c, "KM_TBM(S)-6025-A")];
  CHECK_FALSE(tbm_motor.mass);
  CHECK(tbm_motor.max_int_torque == 2.56);

  const rpr::GearboxPart& csf = c.gearboxes[gearbox_index(c, "HD_CSF-25-50-2UH")];
  CHECK(csf.ratio == 50);
  CHECK(csf.direction == -1);
  CHECK_FALSE(csf.efficiency);
  CHECK(csf.max_int_torque == 98);
  CHECK(csf.max_cont_torque == 39);
  CHECK(csf.max_input_speed == 366.519);
  CHECK(csf.type == "strain_wave");
  CHECK(csf.kind == rpr::TransmissionKind::rotary);
  const rpr::GearboxPart& screw = c.gearboxes[gearbox_index(c, "HW_R20-20K2-FSCDIN")];
  CHECK(screw.kind == rpr::TransmissionKind::linear);
  CHECK(screw.ratio == 314.1593);
  CHECK(screw.max_int_torque == 15300);
  CHECK_FALSE(screw.max_cont_torque);
  CHECK(rpr::serves_joint(screw, 1));
  CHECK_FALSE(rpr::serves_joint(screw, 0));
  CHECK_FALSE(c.gearboxes[gearbox_index(c, "BK_AG3400-NPT025-MA_R16")].max_input_speed);

  // Without a compatibility file every pair fits.
  CHECK_FALSE(rpr::read_catalog(dir() + "/motors.csv", dir() + "/gearboxes.csv").compatible);
}

TEST_CASE("read_catalog: a file that cannot be opened", "[catalog]") {
  CHECK_THROWS_WITH(rpr::read_catalog(dir() + "/no_such.csv", dir() + "/gearboxes.csv"),
                    Contains("no_such.csv: cannot open"));
}

// ---- catalog_csv.hpp: the rules of the format ----------------------------------------------------------------------

TEST_CASE("CSV: comments, blank lines, CRLF, spaces, unknown and optional columns", "[catalog]") {
  const std::string motors =
      "# a comment\r\n"
      "\r\n"
      "key, manufacturer ,ID,type,mass,inertia,k_t,R,V,L,max_int_torque,max_cont_torque,max_int_speed,Rth1,Rth2,"
      "source\r\n"
      "  # indented comment\r\n"
      " MM_1 ,maxon,1,DC,2.1,0.000134,0.123,0.365,48,1e-4,,0.8,575.959,1.85,1.3, a datasheet \r\n";
  const rpr::Catalog c = parse(motors);
  REQUIRE(c.motors.size() == 1);
  const rpr::MotorPart& m = c.motors[0];
  CHECK(m.key == "MM_1");
  CHECK(m.manufacturer == "maxon");
  CHECK(m.line == 5);
  CHECK(m.source == "a datasheet");
  CHECK(m.max_cont_torque == 0.8);
  CHECK_FALSE(m.thermal_time_constant);  // an optional column the file does not have
  CHECK(parse(kMotors).motors[0].source.empty());
  REQUIRE(c.gearboxes.size() == 2);
  CHECK(c.gearboxes[1].kind == rpr::TransmissionKind::linear);
  CHECK(c.gearboxes[1].line == 3);
}

TEST_CASE("CSV: MGDB's NaN and Inf, I_nom for max_cont_torque, an empty direction", "[catalog]") {
  const std::string header =
      "key,manufacturer,ID,mass,inertia,k_t,R,V,max_int_torque,I_nom,max_int_speed,Rth1,Rth2\n";
  const rpr::Catalog c = parse(header + "MM_1,maxon,1,NaN,1e-5,0.1,0.3,24,Inf,6.8,inf,nan,\n");
  const rpr::MotorPart& m = c.motors[0];
  CHECK_FALSE(m.mass);
  CHECK_FALSE(m.max_int_torque);
  CHECK_FALSE(m.max_int_speed);
  CHECK_FALSE(m.rth1);
  CHECK(*m.max_cont_torque == Approx(0.1 * 6.8).epsilon(1e-14));

  // Both columns: a row's max_cont_torque wins, I_nom stands in where it is empty.
  const std::string both =
      "key,manufacturer,ID,mass,inertia,k_t,R,V,max_int_torque,max_cont_torque,I_nom,max_int_speed,Rth1,Rth2\n"
      "MM_1,maxon,1,1,1e-5,0.1,0.3,24,,0.5,6.8,,,\n"
      "MM_2,maxon,2,1,1e-5,0.1,0.3,24,,,2,,,\n";
  const rpr::Catalog b = parse(both);
  CHECK(b.motors[0].max_cont_torque == 0.5);
  CHECK(*b.motors[1].max_cont_torque == Approx(0.2).epsilon(1e-14));

  CHECK_THAT(error_of(header + "MM_1,maxon,1,1,1e-5,,0.3,24,,6.8,,,\n"),
             Contains("m.csv:2: column I_nom (10): I_nom gives max_cont_torque = k_t x I_nom, and this row has no "
                      "k_t value (got \"6.8\")"));
  CHECK_THAT(error_of(header + "MM_1,maxon,1,1,1e-5,0.1,0.3,24,0.5,6.8,,,\n"),
             Contains("m.csv:2: column max_int_torque (9): max_int_torque 0.5 N m is below max_cont_torque "
                      "(k_t x I_nom) 0.68 N m"));
  // Only a limit may be infinite; an overflow is not MGDB's spelling.
  CHECK_THAT(error_of(kMotorHeader + "MM_1,maxon,1,Inf,1e-5,0.1,0.3,24,,,,,\n"),
             Contains("m.csv:2: column mass (4): only a limit may be infinite"));
  CHECK_THAT(error_of(kMotorHeader + "MM_1,maxon,1,1,1e-5,0.1,0.3,24,1e999,,,,\n"),
             Contains("m.csv:2: column max_int_torque (9): not a finite number (got \"1e999\")"));

  const rpr::Catalog g =
      parse(kMotors, kGearboxHeader + "HD_1,Harmonic Drive,1,50,NaN,3.3e-06,harmonic,NaN,,Inf,inf\n");
  CHECK(g.gearboxes[0].direction == 1);
  CHECK_FALSE(g.gearboxes[0].efficiency);
  CHECK_FALSE(g.gearboxes[0].max_int_torque);
  CHECK_FALSE(g.gearboxes[0].max_cont_torque);
}

TEST_CASE("CSV errors name the file, the line and the column", "[catalog]") {
  SECTION("a required column missing from the header") {
    const std::string header = "key,manufacturer,ID,mass,inertia,k_t,V,max_int_torque,max_cont_torque,max_int_speed,"
                               "Rth1,Rth2\n";
    CHECK_THAT(error_of(header + "MM_1,maxon,1,2.1,0.000134,0.123,48,,0.8,575.959,1.85,1.3\n"),
               Equals("m.csv:1: the header has no column R, a required column"));
    CHECK_THAT(error_of("key,manufacturer,ID,mass,inertia,k_t,R,V,max_int_torque,max_int_speed,Rth1,Rth2\n"),
               Equals("m.csv:1: the header has no column max_cont_torque (nor I_nom), a required column"));
    CHECK_THAT(error_of(kMotors, "key,manufacturer,ID,mass,inertia,type,efficiency,direction,max_int_torque,"
                                 "max_cont_torque\n"),
               Equals("g.csv:1: the header has no column ratio, a required column"));
  }
  SECTION("a bad number") {
    CHECK_THAT(error_of(kMotorHeader + "MM_1,maxon,1,2.1,0.000134,0.123,1.2x,48,,0.8,575.959,1.85,1.3\n"),
               Equals("m.csv:2: column R (7): not a number (got \"1.2x\")"));
  }
  SECTION("a negative mass") {
    CHECK_THAT(error_of(kMotorHeader + "MM_1,maxon,1,-1,0.000134,0.123,0.365,48,,0.8,575.959,1.85,1.3\n"),
               Equals("m.csv:2: column mass (4): mass -1 kg must be >= 0 (a part's mass) (got \"-1\")"));
  }
  SECTION("a rotor inertia of 5 kg m^2 (units off)") {
    CHECK_THAT(error_of(kMotorHeader + "MM_1,maxon,1,2.1,5,0.123,0.365,48,,0.8,575.959,1.85,1.3\n"),
               Equals("m.csv:2: column inertia (5): inertia 5 kg m^2 is outside [0, 1] kg m^2 (a rotor's inertia; "
                      "kg cm^2 given as kg m^2?) (got \"5\")"));
  }
  SECTION("a required value missing") {
    CHECK_THAT(error_of(kMotorHeader + "MM_1,maxon,1,2.1,,0.123,0.365,48,,0.8,575.959,1.85,1.3\n"),
               Equals("m.csv:2: column inertia (5): every row must give a value (got \"\")"));
    CHECK_THAT(error_of(kMotors, kGearboxHeader + "HD_1,Harmonic Drive,1,50,0.52,3.3e-06,,,-1,18,5.4\n"),
               Equals("g.csv:2: column type (7): every row must give a value (got \"\")"));
  }
  SECTION("a duplicate key names both lines") {
    CHECK_THAT(error_of(kMotors + "\n# another\n" + kMotorRow),
               Equals("m.csv:5: column key (1): duplicate key: lines 2 and 5 both have it (got \"MM_1\")"));
    CHECK_THAT(error_of(kMotors, kGearboxes + kGearboxRow), Contains("g.csv:4: column key (1): duplicate key: lines 2 "
                                                                     "and 4"));
  }
  SECTION("a key with *, / or \\") {
    CHECK_THAT(error_of(kMotorHeader + "MM/1,maxon,1,2.1,0.000134,0.123,0.365,48,,0.8,575.959,1.85,1.3\n"),
               Equals("m.csv:2: column key (1): a key may not contain *, / or \\ (got \"MM/1\")"));
    CHECK_THAT(error_of(kMotors, kGearboxHeader + "HD*1,Harmonic Drive,1,50,0.52,3.3e-06,strain_wave,,-1,18,5.4\n"),
               Contains("g.csv:2: column key (1): a key may not contain"));
  }
  SECTION("a row with a different number of fields than the header") {
    CHECK_THAT(error_of(kMotorHeader + "MM_1,maxon,1,2.1,0.000134,0.123,0.365,48,,0.8,575.959,1.85\n"),
               Equals("m.csv:2: 12 fields where the header (line 1) has 13"));
    CHECK_THAT(error_of(kMotors, kGearboxes + "HD_2,Harmonic Drive,2,50,0.52,3.3e-06,strain_wave,,-1,18,5.4,1\n"),
               Equals("g.csv:4: 12 fields where the header (line 1) has 11"));
  }
  SECTION("an empty catalog") {
    CHECK_THAT(error_of(kMotorHeader), Equals("m.csv: no motor rows (an empty catalog)"));
    CHECK_THAT(error_of(kMotors, kGearboxHeader + "# nothing\n"), Equals("g.csv: no gearbox rows (an empty catalog)"));
    CHECK_THAT(error_of("# only a comment\n\n"), StartsWith("m.csv: no header line"));
  }
  SECTION("a quoted field") {
    CHECK_THAT(error_of(kMotorHeader + "MM_1,\"maxon, Inc\",1,2.1,0.000134,0.123,0.365,48,,0.8,575.959,1.85,1.3\n"),
               Equals("m.csv:2: column manufacturer (2): quoted fields are not supported (got \"\"maxon\")"));
  }
  SECTION("a peak torque below the continuous one") {
    CHECK_THAT(error_of(kMotorHeader + "MM_1,maxon,1,2.1,0.000134,0.123,0.365,48,0.5,0.8,575.959,1.85,1.3\n"),
               Equals("m.csv:2: column max_int_torque (9): max_int_torque 0.5 N m is below max_cont_torque 0.8 N m "
                      "(the peak torque must be >= the continuous one) (got \"0.5\")"));
    CHECK_THAT(error_of(kMotors, kGearboxHeader + "HW_1,HIWIN,1,628.3185,1.1,3e-05,screw,0.85,1,6900,7000\n"),
               Contains("g.csv:2: column max_int_torque (10): max_int_torque 6900 N is below max_cont_torque 7000 N"));
  }
  SECTION("gearbox ratio, direction and efficiency out of range") {
    CHECK_THAT(error_of(kMotors, kGearboxHeader + "HD_1,Harmonic Drive,1,-50,0.52,3.3e-06,strain_wave,,-1,18,5.4\n"),
               Contains("g.csv:2: column ratio (4): ratio -50 must be > 0"));
    CHECK_THAT(error_of(kMotors, kGearboxHeader + "HD_1,Harmonic Drive,1,50,0.52,3.3e-06,strain_wave,,2,18,5.4\n"),
               Contains("g.csv:2: column direction (9): direction 2 must be 1 or -1"));
    CHECK_THAT(error_of(kMotors, kGearboxHeader + "HD_1,Harmonic Drive,1,50,0.52,3.3e-06,strain_wave,95,1,18,5.4\n"),
               Contains("g.csv:2: column efficiency (8): efficiency 95 is outside [0.01, 1] (a transmission "
                        "efficiency; a percentage?)"));
  }
}

TEST_CASE("compatibility: patterns, unknown keys, the required header", "[catalog]") {
  const std::string motors = kMotors + "MM_2,maxon,2,2.1,0.000134,0.123,0.365,48,,0.8,575.959,1.85,1.3\n";
  const rpr::Catalog c = parse(motors, kGearboxes, std::string("motor,gearboxes,source\nMM_1,HW_1 HD_*  HD_1,a\n"));
  REQUIRE(c.compatible);
  CHECK((*c.compatible)[0] == std::vector<std::size_t>{0, 1});
  CHECK((*c.compatible)[1].empty());  // no row: fits nothing
  CHECK(c.compatibility_file == "c.csv");

  CHECK_THAT(error_of(motors, kGearboxes, std::string("motor,gearboxes\nMM_9,HD_1\n")),
             Equals("c.csv:2: column motor (1): unknown motor key (got \"MM_9\")"));
  CHECK_THAT(error_of(motors, kGearboxes, std::string("motor,gearboxes\nMM_1,HD_1 XX_*\n")),
             Equals("c.csv:2: column gearboxes (2): XX_* matches no gearbox key (got \"XX_*\")"));
  CHECK_THAT(error_of(motors, kGearboxes, std::string("motor,gearboxes\nMM_1,HD_*_1\n")),
             Equals("c.csv:2: column gearboxes (2): a * may only end a key (a prefix wildcard) (got \"HD_*_1\")"));
  CHECK_THAT(error_of(motors, kGearboxes, std::string("motor,gearboxes\nMM_1,HD_1\nMM_2,HD_1\nMM_1,HW_1\n")),
             Equals("c.csv:4: column motor (1): motor MM_1 is listed twice (lines 2 and 4) (got \"MM_1\")"));
  CHECK_THAT(error_of(motors, kGearboxes, std::string("MM_1,HD_1,HW_1\nMM_2,HD_1\n")),
             Contains("c.csv:1: the header must name the columns motor and gearboxes"));
  CHECK_THAT(error_of(motors, kGearboxes, std::string("motor,gearboxes\nMM_1,HD_1,x\n")),
             Equals("c.csv:2: 3 fields where the header (line 1) has 2"));
}
