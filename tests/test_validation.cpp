// Every validation rule rejects a bad value with a message that names the field.
#include <array>
#include <catch2/catch.hpp>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

#include "test_support.hpp"

using namespace rpr_test;

namespace {

/// Builds a model of every scheme from a good parameter set spoiled by \p spoil; expects ParameterError naming
/// \p field with \p reason in its message.
void expect_rejected(const std::function<void(rpr::Parametersd&)>& spoil, const std::string& field,
                     const std::string& reason) {
  for (int scheme = 1; scheme <= rpr::kSchemeCount; ++scheme) {
    rpr::Parametersd p = rpr::example_parameters(scheme);
    spoil(p);
    try {
      rpr::with_model(scheme, p, [](const auto&) { return 0; });
      FAIL("accepted an invalid " << field);
    } catch (const rpr::ParameterError& e) {
      CHECK(e.field() == field);
      CHECK_THAT(e.what(), Catch::StartsWith(field + ": ") && Catch::Contains(reason));
    }
  }
}

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

}  // namespace

TEST_CASE("example_parameters: inertia tensors symmetric to the last bit, as a model file writes them",
          "[validation]") {
  for (int scheme = 1; scheme <= rpr::kSchemeCount; ++scheme) {
    const rpr::Parametersd p = rpr::example_parameters(scheme);
    for (const rpr::RigidBodyd* b : {&p.links[0], &p.links[1], &p.links[2], &p.payload}) {
      INFO("scheme " << scheme);
      CHECK(b->inertia(0, 1) == b->inertia(1, 0));
      CHECK(b->inertia(0, 2) == b->inertia(2, 0));
      CHECK(b->inertia(1, 2) == b->inertia(2, 1));
      // from_entries (what the tool's model file gives) reproduces the tensor exactly
      CHECK(rpr::RigidBodyd::from_entries(b->mass, b->com, b->inertia_entries()).inertia == b->inertia);
    }
  }
}

TEST_CASE("valid parameters are accepted", "[validation]") {
  for (int scheme = 1; scheme <= rpr::kSchemeCount; ++scheme) {
    CHECK_NOTHROW(rpr::with_model(scheme, rpr::example_parameters(scheme), [](const auto&) { return 0; }));
    std::mt19937 rng(scheme);
    for (int k = 0; k < 20; ++k)
      CHECK_NOTHROW(rpr::with_model(scheme, random_parameters(rng), [](const auto&) { return 0; }));
  }
  // Degenerate but physical: a thin rod (Izz = 0, Ixx = Iyy), a point payload, a massless payload.
  rpr::Parametersd p = rpr::example_parameters(1);
  p.links[2].inertia = rpr::Vector3d(0.02, 0.02, 0.0).asDiagonal();
  p.payload = rpr::RigidBodyd{0.5, rpr::Vector3d::Zero(), rpr::Matrix3d::Zero()};
  CHECK_NOTHROW(rpr::Model1d(p));
  p.payload = rpr::RigidBodyd{};
  CHECK_NOTHROW(rpr::Model1d(p));
  // Float models validate with float tolerances.
  CHECK_NOTHROW(rpr::Model<float, 3>(rpr::example_parameters(3).cast<float>()));
}

TEST_CASE("lengths must be positive and finite", "[validation]") {
  expect_rejected([](auto& p) { p.lengths[0] = 0.0; }, "lengths[0]", "must be > 0");
  expect_rejected([](auto& p) { p.lengths[1] = -0.5; }, "lengths[1]", "must be > 0 (got -0.5)");
  expect_rejected([](auto& p) { p.lengths[2] = kNaN; }, "lengths[2]", "finite");
}

TEST_CASE("link masses must be positive", "[validation]") {
  expect_rejected([](auto& p) { p.links[1].mass = -1.0; }, "links[1].mass", "must be > 0 (got -1)");
  expect_rejected([](auto& p) { p.links[0].mass = 0.0; }, "links[0].mass", "must be > 0");
  expect_rejected([](auto& p) { p.links[2].mass = kInf; }, "links[2].mass", "finite");
}

TEST_CASE("centres of mass must be finite", "[validation]") {
  expect_rejected([](auto& p) { p.links[2].com.y() = kNaN; }, "links[2].com[1]", "finite");
  expect_rejected([](auto& p) { p.payload.com.z() = kInf; }, "payload.com[2]", "finite");
}

TEST_CASE("inertia tensors must be symmetric positive semi-definite and satisfy the triangle inequality",
          "[validation]") {
  expect_rejected([](auto& p) { p.links[1].inertia(0, 1) += 0.01; }, "links[1].inertia", "not symmetric");
  expect_rejected([](auto& p) { p.links[0].inertia = rpr::Vector3d(0.1, -0.05, 0.1).asDiagonal(); }, "links[0].inertia",
                  "not positive semi-definite");
  expect_rejected([](auto& p) { p.links[1].inertia = rpr::Vector3d(0.1, 0.1, 0.3).asDiagonal(); }, "links[1].inertia",
                  "principal moments violate the triangle inequality");
  // A rotated tensor that violates it only in its principal axes.
  expect_rejected(
      [](auto& p) {
        const rpr::Matrix3d R = Eigen::AngleAxisd(0.6, rpr::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
        p.links[2].inertia = R * rpr::Vector3d(0.01, 0.02, 0.05).asDiagonal() * R.transpose();
      },
      "links[2].inertia", "triangle inequality");
  expect_rejected([](auto& p) { p.payload.inertia(2, 2) = kNaN; }, "payload.inertia", "finite");
  expect_rejected([](auto& p) { p.payload.inertia = rpr::Vector3d(0.0, 0.0, 0.01).asDiagonal(); }, "payload.inertia",
                  "triangle inequality");
}

TEST_CASE("payload mass may be zero but not negative", "[validation]") {
  expect_rejected([](auto& p) { p.payload.mass = -0.1; }, "payload.mass", "must be >= 0 (got -0.1)");
  rpr::Model2d model(rpr::example_parameters(2));
  CHECK_THROWS_WITH(model.set_payload(rpr::RigidBodyd{-2.0, rpr::Vector3d::Zero(), rpr::Matrix3d::Zero()}),
                    Catch::StartsWith("payload.mass: must be >= 0"));
  // A rejected payload leaves the model as it was.
  CHECK(model.parameters().payload.mass == rpr::example_parameters(2).payload.mass);
}

TEST_CASE("drives: gear ratio non-zero, rotor inertia and friction non-negative", "[validation]") {
  expect_rejected([](auto& p) { p.drives[0].gear_ratio = 0.0; }, "drives[0].gear_ratio", "non-zero");
  expect_rejected([](auto& p) { p.drives[1].gear_ratio = kNaN; }, "drives[1].gear_ratio", "finite");
  expect_rejected([](auto& p) { p.drives[2].rotor_inertia = -1e-5; }, "drives[2].rotor_inertia", "must be >= 0");
  expect_rejected([](auto& p) { p.drives[1].viscous = -1.0; }, "drives[1].viscous", "must be >= 0");
  expect_rejected([](auto& p) { p.drives[0].coulomb = -0.1; }, "drives[0].coulomb", "must be >= 0");
  // Negative gear ratios are fine: they only say which way the motor turns.
  rpr::Parametersd p = rpr::example_parameters(1);
  p.drives[1].gear_ratio = -2000;
  CHECK_NOTHROW(rpr::Model1d(p));
}

TEST_CASE("gravity must be finite and the regularisation velocity positive", "[validation]") {
  expect_rejected([](auto& p) { p.gravity.x() = kNaN; }, "gravity[0]", "finite");
  expect_rejected([](auto& p) { p.friction_regularisation = 0.0; }, "friction_regularisation", "must be > 0");
  rpr::Model3d model(rpr::example_parameters(3));
  CHECK_THROWS_AS(model.set_gravity(rpr::Vector3d(0, kInf, 0)), rpr::ParameterError);
  CHECK_THROWS_WITH(model.set_friction_regularisation(-1.0), Catch::StartsWith("friction_regularisation: "));
}

TEST_CASE("a link 3 without inertia about its joint axis and no rotor is rejected", "[validation]") {
  // Scheme 2: link 3 turns about z; a point mass on that axis and no rotor leave M singular.
  rpr::Parametersd p = rpr::example_parameters(2);
  p.links[2] = rpr::RigidBodyd{1.0, rpr::Vector3d(0, 0, -p.lengths[2]), rpr::Matrix3d::Zero()};  // at the pivot
  p.payload = rpr::RigidBodyd{};
  p.drives[2].rotor_inertia = 0.0;
  CHECK_THROWS_WITH(rpr::Model2d(p), Catch::StartsWith("links[2].inertia: ") && Catch::Contains("singular"));
  p.drives[2].rotor_inertia = 1e-5;
  CHECK_NOTHROW(rpr::Model2d(p));
}

TEST_CASE("the scheme must be 1, 2 or 3", "[validation]") {
  CHECK_THROWS_WITH(rpr::example_parameters(4), "scheme: must be 1, 2 or 3 (got 4)");
  CHECK_THROWS_WITH(rpr::with_model(0, rpr::example_parameters(1), [](const auto&) { return 0; }),
                    "scheme: must be 1, 2 or 3 (got 0)");
}

TEST_CASE("physical ranges: nonsense no datasheet has is rejected, naming the field and the range", "[validation]") {
  // A gear ratio of -1e-300 would give infinite motor torques.
  expect_rejected([](auto& p) { p.drives[0].gear_ratio = -1e-300; }, "drives[0].gear_ratio",
                  "must have a magnitude in [0.001, 100000], the physical range of a gear ratio (got -1e-300)");
  expect_rejected([](auto& p) { p.drives[2].gear_ratio = 2e5; }, "drives[2].gear_ratio", "magnitude in [0.001");
  expect_rejected([](auto& p) { p.lengths[2] = 1e-9; }, "lengths[2]", "must be in [0.0001, 100] m");
  expect_rejected([](auto& p) { p.lengths[0] = 1e3; }, "lengths[0]", "the physical range of a link length");
  expect_rejected([](auto& p) { p.links[1].mass = 1e9; }, "links[1].mass", "must be in [1e-06, 10000] kg");
  expect_rejected([](auto& p) { p.links[0].mass = 1e-300; }, "links[0].mass", "[1e-06, 10000] kg");
  expect_rejected([](auto& p) { p.payload.mass = 2e4; }, "payload.mass", "must be in [0, 10000] kg");
  expect_rejected([](auto& p) { p.links[2].com.y() = -1e3; }, "links[2].com[1]", "must have a magnitude <= 100 m");
  expect_rejected([](auto& p) { p.payload.com.z() = 1e200; }, "payload.com[2]", "magnitude <= 100 m");
  expect_rejected([](auto& p) { p.links[0].inertia *= 1e10; }, "links[0].inertia", "magnitude <= 1e+06 kg m^2");
  expect_rejected([](auto& p) { p.drives[1].rotor_inertia = 1e3; }, "drives[1].rotor_inertia",
                  "must be in [0, 100] kg m^2");
  expect_rejected([](auto& p) { p.drives[0].viscous = 1e5; }, "drives[0].viscous", "[0, 10000] N m s/rad");
  expect_rejected([](auto& p) { p.drives[2].coulomb = 1e300; }, "drives[2].coulomb", "[0, 10000] N m");
  expect_rejected([](auto& p) { p.gravity.z() = -1e4; }, "gravity[2]", "magnitude <= 1000 m/s^2");
  expect_rejected([](auto& p) { p.friction_regularisation = 1e-300; }, "friction_regularisation", "[1e-12, 1000]");
  // The range just inside is accepted.
  rpr::Parametersd p = rpr::example_parameters(1);
  p.drives[0].gear_ratio = -1e-3;
  p.drives[1].gear_ratio = 1e5;
  CHECK_NOTHROW(rpr::Model1d(p));
}

TEST_CASE("physical ranges: one table, in the order of its enumeration, each row sane", "[validation]") {
  const auto& table = rpr::parameter_ranges();
  for (std::size_t i = 0; i < table.size(); ++i) {
    const rpr::ParameterRange& r = table[i];
    INFO(r.field);
    CHECK(static_cast<std::size_t>(r.quantity) == i);
    CHECK(&rpr::parameter_range(r.quantity) == &r);
    CHECK(r.lower <= r.upper);
    CHECK(std::string(r.meaning).size() > 3);
    if (r.sign == rpr::SignRule::positive || r.sign == rpr::SignRule::non_zero) CHECK(r.lower > 0);
  }
  CHECK(static_cast<std::size_t>(rpr::RangedQuantity::drive_mass) + 1 == table.size());
}

TEST_CASE("drives: efficiency and ratings, each bad value named", "[validation]") {
  using rpr::MotorRating;
  expect_rejected([](auto& p) { p.drives[1].efficiency = 0.0; }, "drives[1].efficiency", "must be > 0 (got 0)");
  expect_rejected([](auto& p) { p.drives[1].efficiency = 1.2; }, "drives[1].efficiency", "must be in [0.01, 1]");
  expect_rejected([](auto& p) { p.drives[0].efficiency = kNaN; }, "drives[0].efficiency", "finite");
  // Every motor rating: a negative value, and one far outside the range.
  const std::vector<std::pair<std::string, std::function<void(MotorRating&, double)>>> motor = {
      {"rated_torque", [](MotorRating& m, double x) { m.rated_torque = x; }},
      {"peak_torque", [](MotorRating& m, double x) { m.peak_torque = x; }},
      {"max_speed", [](MotorRating& m, double x) { m.max_speed = x; }},
      {"torque_constant", [](MotorRating& m, double x) { m.torque_constant = x; }},
      {"resistance", [](MotorRating& m, double x) { m.resistance = x; }},
      {"supply_voltage", [](MotorRating& m, double x) { m.supply_voltage = x; }},
      {"thermal_resistance", [](MotorRating& m, double x) { m.thermal_resistance = x; }},
      {"thermal_time_constant", [](MotorRating& m, double x) { m.thermal_time_constant = x; }},
  };
  for (const auto& f : motor) {
    const std::string field = "drives[2].motor." + f.first;
    expect_rejected(
        [&](auto& p) {
          p.drives[2].motor = MotorRating();
          f.second(p.drives[2].motor, -1.0);
        },
        field, "must be > 0 (got -1)");
    expect_rejected(
        [&](auto& p) {
          p.drives[2].motor = MotorRating();
          f.second(p.drives[2].motor, 1e12);
        },
        field, "the physical range of");
    expect_rejected(
        [&](auto& p) {
          p.drives[2].motor = MotorRating();
          f.second(p.drives[2].motor, kInf);
        },
        field, "must be a finite number (got inf)");
  }
  expect_rejected([](auto& p) { p.drives[0].motor.max_temperature = 900.0; }, "drives[0].motor.max_temperature",
                  "must be in [-50, 500] deg C");
  expect_rejected([](auto& p) { p.drives[0].motor.ambient_temperature = -300.0; },
                  "drives[0].motor.ambient_temperature", "must be in [-100, 200] deg C");
  expect_rejected([](auto& p) { p.drives[0].motor.ambient_temperature = kNaN; }, "drives[0].motor.ambient_temperature",
                  "finite");
  expect_rejected(
      [](auto& p) { p.drives[0].motor = MotorRating().with_max_temperature(40.0).with_ambient_temperature(40.0); },
      "drives[0].motor.max_temperature", "must be > ambient_temperature (got 40 <= 40)");
  expect_rejected([](auto& p) { p.drives[1].motor = MotorRating().with_rated_torque(1.0).with_peak_torque(0.5); },
                  "drives[1].motor.peak_torque", "must be >= rated_torque (got 0.5 < 1)");
  // Every gearbox rating.
  expect_rejected([](auto& p) { p.drives[0].gearbox = rpr::GearboxRating().with_rated_torque(0.0); },
                  "drives[0].gearbox.rated_torque", "must be > 0 (got 0)");
  expect_rejected([](auto& p) { p.drives[0].gearbox = rpr::GearboxRating().with_peak_torque(1e9); },
                  "drives[0].gearbox.peak_torque", "[1e-06, 1e+07] N m or N");
  expect_rejected([](auto& p) { p.drives[0].gearbox = rpr::GearboxRating().with_max_input_speed(-5.0); },
                  "drives[0].gearbox.max_input_speed", "must be > 0 (got -5)");
  expect_rejected(
      [](auto& p) { p.drives[2].gearbox = rpr::GearboxRating().with_rated_torque(20.0).with_peak_torque(10.0); },
      "drives[2].gearbox.peak_torque", "must be >= rated_torque (got 10 < 20)");
}

TEST_CASE("joint limits: position range, velocity and acceleration, each bad value named", "[validation]") {
  using rpr::JointLimit;
  expect_rejected([](auto& p) { p.limits[1] = JointLimit(0.5, 0.2); }, "limits[1].position",
                  "lower must be < upper (got [0.5, 0.2])");
  expect_rejected([](auto& p) { p.limits[0] = JointLimit(1.0, 1.0); }, "limits[0].position", "lower must be < upper");
  expect_rejected([](auto& p) { p.limits[2] = JointLimit(kNaN, 1.0); }, "limits[2].position", "a bound is NaN");
  expect_rejected([](auto& p) { p.limits[2] = JointLimit(-1e6, 1.0); }, "limits[2].position[0]",
                  "magnitude <= 10000 rad or m");
  expect_rejected([](auto& p) { p.limits[0] = JointLimit().with_velocity(0.0); }, "limits[0].velocity",
                  "must be > 0 (got 0)");
  expect_rejected([](auto& p) { p.limits[0] = JointLimit().with_velocity(kNaN); }, "limits[0].velocity", "finite");
  expect_rejected([](auto& p) { p.limits[1] = JointLimit().with_acceleration(-2.0); }, "limits[1].acceleration",
                  "must be > 0 (got -2)");
  expect_rejected([](auto& p) { p.limits[1] = JointLimit().with_acceleration(1e9); }, "limits[1].acceleration",
                  "the physical range of an acceleration limit");
  // Infinite bounds are no limit; a one-sided range is fine.
  rpr::Parametersd p = rpr::example_parameters(3);
  p.limits = {JointLimit(), JointLimit(-kInf, 0.5), JointLimit(-1.0, kInf)};
  CHECK_NOTHROW(rpr::Model3d(p));
  CHECK_FALSE(p.limits[1].has_position_range());
  CHECK(JointLimit(-1, 1).has_position_range());
}

TEST_CASE("named construction: every with_ function sets its own field, positional braces do not compile",
          "[validation]") {
  static_assert(!std::is_aggregate<rpr::Drived>::value, "Drive must not be brace-initialised by position");
  static_assert(!std::is_aggregate<rpr::MotorRating>::value, "MotorRating must not be brace-initialised by position");
  static_assert(!std::is_aggregate<rpr::GearboxRating>::value, "GearboxRating: no positional braces");
  static_assert(!std::is_constructible<rpr::Drived, double, double>::value, "no positional Drive constructor");
  const rpr::Drived d = rpr::Drived()
                            .with_gear_ratio(120)
                            .with_rotor_inertia(1.3e-4)
                            .with_viscous(2e-4)
                            .with_coulomb(0.03)
                            .with_efficiency(0.8)
                            .with_motor(rpr::MotorRating().with_rated_torque(0.3))
                            .with_gearbox(rpr::GearboxRating().with_peak_torque(60));
  CHECK(d.gear_ratio == 120);
  CHECK(d.rotor_inertia == 1.3e-4);
  CHECK(d.viscous == 2e-4);
  CHECK(d.coulomb == 0.03);
  CHECK(d.efficiency == 0.8);
  CHECK(d.motor.rated_torque == 0.3);
  CHECK_FALSE(d.motor.peak_torque.has_value());
  CHECK(d.gearbox.peak_torque == 60.0);
  const rpr::MotorRating m = rpr::MotorRating()
                                 .with_rated_torque(1)
                                 .with_peak_torque(2)
                                 .with_max_speed(3)
                                 .with_torque_constant(4)
                                 .with_resistance(5)
                                 .with_supply_voltage(6)
                                 .with_thermal_resistance(7)
                                 .with_thermal_time_constant(8)
                                 .with_max_temperature(9)
                                 .with_ambient_temperature(10);
  const std::array<std::optional<double>, 9> got = {
      m.rated_torque,   m.peak_torque,    m.max_speed,          m.torque_constant,
      m.resistance,     m.supply_voltage, m.thermal_resistance, m.thermal_time_constant,
      m.max_temperature};
  for (std::size_t i = 0; i < got.size(); ++i) CHECK(got[i] == static_cast<double>(i + 1));
  CHECK(m.ambient_temperature == 10);
  const rpr::GearboxRating g = rpr::GearboxRating().with_rated_torque(1).with_peak_torque(2).with_max_input_speed(3);
  CHECK((g.rated_torque == 1.0 && g.peak_torque == 2.0 && g.max_input_speed == 3.0));
  const rpr::JointLimit l = rpr::JointLimit::position(-1, 2).with_velocity(3).with_acceleration(4);
  CHECK((l.lower == -1 && l.upper == 2 && l.velocity == 3 && l.acceleration == 4));
  const rpr::RigidBodyd b =
      rpr::RigidBodyd().with_mass(2).with_com(rpr::Vector3d(1, 2, 3)).with_inertia(rpr::Matrix3d::Identity());
  CHECK((b.mass == 2 && b.com == rpr::Vector3d(1, 2, 3) && b.inertia == rpr::Matrix3d::Identity()));
  // The ratings and the limits survive a cast of the parameters (they are double in every scalar).
  rpr::Parametersd p = rpr::example_parameters(1);
  const rpr::Parameters<float> pf = p.cast<float>();
  CHECK(pf.drives[0].motor.rated_torque == p.drives[0].motor.rated_torque);
  CHECK(pf.drives[2].gearbox.peak_torque == p.drives[2].gearbox.peak_torque);
  CHECK(pf.drives[1].efficiency == static_cast<float>(p.drives[1].efficiency));
  CHECK(pf.limits[1].upper == p.limits[1].upper);
}

TEST_CASE("Model construction and its setters: NaN and inf in every field are rejected by name", "[validation]") {
  using P = rpr::Parametersd;
  const std::vector<std::pair<std::string, std::function<void(P&, double)>>> fields = {
      {"lengths[1]", [](P& p, double x) { p.lengths[1] = x; }},
      {"links[0].mass", [](P& p, double x) { p.links[0].mass = x; }},
      {"links[1].com[2]", [](P& p, double x) { p.links[1].com(2) = x; }},
      {"links[2].inertia", [](P& p, double x) { p.links[2].inertia(0, 1) = p.links[2].inertia(1, 0) = x; }},
      {"payload.mass", [](P& p, double x) { p.payload.mass = x; }},
      {"payload.com[0]", [](P& p, double x) { p.payload.com(0) = x; }},
      {"payload.inertia", [](P& p, double x) { p.payload.inertia(2, 2) = x; }},
      {"drives[0].rotor_inertia", [](P& p, double x) { p.drives[0].rotor_inertia = x; }},
      {"drives[1].gear_ratio", [](P& p, double x) { p.drives[1].gear_ratio = x; }},
      {"drives[2].viscous", [](P& p, double x) { p.drives[2].viscous = x; }},
      {"drives[0].coulomb", [](P& p, double x) { p.drives[0].coulomb = x; }},
      {"drives[1].efficiency", [](P& p, double x) { p.drives[1].efficiency = x; }},
      {"drives[0].motor.rated_torque", [](P& p, double x) { p.drives[0].motor.rated_torque = x; }},
      {"drives[2].gearbox.max_input_speed", [](P& p, double x) { p.drives[2].gearbox.max_input_speed = x; }},
      {"limits[1].position", [](P& p, double x) { p.limits[1].upper = -x; }},  // NaN, or -inf as the upper bound
      {"limits[0].velocity", [](P& p, double x) { p.limits[0].velocity = -x; }},
      {"gravity[1]", [](P& p, double x) { p.gravity(1) = x; }},
      {"friction_regularisation", [](P& p, double x) { p.friction_regularisation = x; }},
  };
  for (const auto& f : fields)
    for (double bad : {kNaN, kInf}) {
      INFO(f.first << " = " << bad);
      expect_rejected([&](P& p) { f.second(p, bad); }, f.first, "");
    }
  // The setters leave the model unchanged when they reject.
  rpr::Model1d model(rpr::example_parameters(1));
  const rpr::Parametersd before = model.parameters();
  CHECK_THROWS_WITH(model.set_gravity(rpr::Vector3d(0, 0, kNaN)), Catch::StartsWith("gravity[2]: "));
  CHECK_THROWS_WITH(model.set_friction_regularisation(kInf), Catch::StartsWith("friction_regularisation: "));
  CHECK_THROWS_WITH(model.set_payload(before.payload.with_mass(kNaN)), Catch::StartsWith("payload.mass: "));
  CHECK(model.parameters().gravity == before.gravity);
  CHECK(model.parameters().friction_regularisation == before.friction_regularisation);
  CHECK(model.parameters().payload.mass == before.payload.mass);
}
