// The model file (rpr/io/model_file.hpp): layout, defaults, round trip, the message of every kind of error, and the
// documentation's table of keys against the field lists it is made from.
#include <catch2/catch.hpp>
#include <cmath>
#include <functional>
#include <optional>

#include "rpr/io/model_file.hpp"
#include "rpr/rpr.hpp"
#include "tool/tool_test_support.hpp"

using nlohmann::json;
using rpr::model_from_json;
using rpr::model_to_json;
using rpr::ModelDescription;

namespace {

/// The built-in model of scheme 1 as a JSON document (every key present).
json full_model() { return json::parse(model_to_json(rpr::builtin_model(1)).dump()); }

/// The message model_from_json throws for \p j (empty if none).
std::string error_of(const json& j) {
  try {
    model_from_json(j);
  } catch (const rpr::ParameterError& e) {
    return e.what();
  }
  return {};
}

std::string field_of(const json& j) {
  try {
    model_from_json(j);
  } catch (const rpr::ParameterError& e) {
    return e.field();
  }
  return "(no error)";
}

}  // namespace

TEST_CASE("model JSON: the built-in models round-trip exactly", "[tool][json]") {
  for (int scheme = 1; scheme <= rpr::kSchemeCount; ++scheme) {
    const ModelDescription m = rpr::builtin_model(scheme);
    const std::string text = rpr::pretty_json(model_to_json(m));
    const ModelDescription back = model_from_json(rpr::parse_json_strict(text));
    CHECK(back.scheme == scheme);
    const rpr::Parametersd &p = m.parameters, &q = back.parameters;
    for (int i = 0; i < 3; ++i) {
      CHECK(p.lengths[i] == q.lengths[i]);
      CHECK(p.links[i].mass == q.links[i].mass);
      CHECK(p.links[i].com == q.links[i].com);
      CHECK(p.links[i].inertia == q.links[i].inertia);
      CHECK(p.drives[i].rotor_inertia == q.drives[i].rotor_inertia);
      CHECK(p.drives[i].gear_ratio == q.drives[i].gear_ratio);
      CHECK(p.drives[i].viscous == q.drives[i].viscous);
      CHECK(p.drives[i].coulomb == q.drives[i].coulomb);
    }
    CHECK(p.payload.mass == q.payload.mass);
    CHECK(p.payload.com == q.payload.com);
    CHECK(p.payload.inertia == q.payload.inertia);
    CHECK(p.gravity == q.gravity);
    CHECK(p.friction_regularisation == q.friction_regularisation);
    // Efficiencies, ratings and limits too: the document written again is the same, to the last bit.
    CHECK(model_to_json(back) == model_to_json(m));
    for (int j = 0; j < 3; ++j) {
      CHECK(q.drives[j].efficiency == p.drives[j].efficiency);
      CHECK(q.drives[j].motor.rated_torque == p.drives[j].motor.rated_torque);
      CHECK(q.drives[j].motor.resistance == p.drives[j].motor.resistance);
      CHECK(q.drives[j].gearbox.peak_torque == p.drives[j].gearbox.peak_torque);
      CHECK(q.limits[j].lower == p.limits[j].lower);
      CHECK(q.limits[j].upper == p.limits[j].upper);
      CHECK(q.limits[j].velocity == p.limits[j].velocity);
      CHECK(q.limits[j].acceleration == p.limits[j].acceleration);
    }
  }
}

TEST_CASE("model JSON: optional keys take their documented defaults", "[tool][json]") {
  const ModelDescription m = rpr::read_model_file(rpr_tool_test::data_file("model_minimal.json").string());
  CHECK(m.scheme == 2);
  const rpr::Parametersd& p = m.parameters;
  CHECK(p.gravity == rpr::Vector3d(0, 0, -9.81));
  CHECK(p.payload.mass == 0);
  CHECK(p.payload.com == rpr::Vector3d::Zero());
  CHECK(p.payload.inertia == rpr::Matrix3d::Zero());
  for (const rpr::Drived& d : p.drives) {
    CHECK(d.rotor_inertia == 0);
    CHECK(d.gear_ratio == 1);
    CHECK(d.viscous == 0);
    CHECK(d.coulomb == 0);
  }
  CHECK(p.friction_regularisation == 1e-3);
  CHECK(p.links[1].inertia(1, 1) == 0.07);

  // Entries of payload and drives may be partial.
  const ModelDescription a = rpr::read_model_file(rpr_tool_test::data_file("arm_scheme3.json").string());
  CHECK(a.parameters.payload.mass == 2.0);
  CHECK(a.parameters.payload.com == rpr::Vector3d::Zero());
  CHECK(a.parameters.drives[1].gear_ratio == 1000.0);
  CHECK(a.parameters.drives[1].coulomb == 0.0);
  CHECK(a.parameters.drives[2].rotor_inertia == 0.0);
  CHECK(a.parameters.drives[2].gear_ratio == 50.0);

  // The tensor entries are [Ixx, Iyy, Izz, Ixy, Ixz, Iyz], the tensor's own entries.
  json j = full_model();
  j["links"][0]["inertia"] = {1.0, 2.0, 2.5, 0.1, -0.2, 0.3};
  const rpr::Matrix3d I = model_from_json(j).parameters.links[0].inertia;
  CHECK(I(0, 0) == 1.0);
  CHECK(I(1, 1) == 2.0);
  CHECK(I(2, 2) == 2.5);
  CHECK(I(0, 1) == 0.1);
  CHECK(I(1, 0) == 0.1);
  CHECK(I(0, 2) == -0.2);
  CHECK(I(1, 2) == 0.3);

  j = full_model();
  j["friction_regularisation"] = 0.02;
  CHECK(model_from_json(j).parameters.friction_regularisation == 0.02);
}

TEST_CASE("model JSON: every kind of error names its field", "[tool][json]") {
  struct Case {
    const char* name;
    std::function<void(json&)> mutate;
    const char* message;
  };
  const std::vector<Case> cases = {
      {"missing scheme", [](json& j) { j.erase("scheme"); }, "scheme: missing (required)"},
      {"scheme 4", [](json& j) { j["scheme"] = 4; }, "scheme: must be 1, 2 or 3 (got 4)"},
      {"scheme 1.5", [](json& j) { j["scheme"] = 1.5; }, "scheme: must be 1, 2 or 3 (got 1.5)"},
      {"scheme string", [](json& j) { j["scheme"] = "1"; }, "scheme: must be 1, 2 or 3 (got a string (\"1\"))"},
      {"unknown top-level key",
       [](json& j) {
         j["lenghts"] = {1, 1, 1};
       },
       "lenghts: unknown key (the model has scheme, lengths, gravity, links, payload, drives, limits, "
       "friction_regularisation)"},
      {"unknown link key", [](json& j) { j["links"][1]["maas"] = 1; },
       "links[1].maas: unknown key (links[1] has mass, com, inertia)"},
      {"unknown drive key", [](json& j) { j["drives"][2]["ratio"] = 1; },
       "drives[2].ratio: unknown key (drives[2] has rotor_inertia, gear_ratio, viscous, coulomb, efficiency, motor, "
       "gearbox, mount)"},
      {"unknown payload key", [](json& j) { j["payload"]["inertia_tensor"] = 1; },
       "payload.inertia_tensor: unknown key (payload has mass, com, inertia)"},
      {"lengths count",
       [](json& j) {
         j["lengths"] = {1, 2};
       },
       "lengths: must be an array of 3 numbers (got an array of 2 elements)"},
      {"lengths not an array", [](json& j) { j["lengths"] = 1; }, "lengths: must be an array of 3 numbers (got 1)"},
      {"length type", [](json& j) { j["lengths"][1] = "0.5"; },
       "lengths[1]: must be a number (got a string (\"0.5\"))"},
      {"length null", [](json& j) { j["lengths"][2] = nullptr; }, "lengths[2]: must be a number (got null)"},
      {"length negative", [](json& j) { j["lengths"][0] = -0.8; }, "lengths[0]: must be > 0 (got -0.8)"},
      {"gravity count",
       [](json& j) {
         j["gravity"] = {0, -9.81};
       },
       "gravity: must be an array of 3 numbers (got an array of 2 elements)"},
      {"links count", [](json& j) { j["links"].erase(2); },
       "links: must be an array of 3 link objects (got an array of 2 elements)"},
      {"link not an object",
       [](json& j) {
         j["links"][0] = {1, 2};
       },
       "links[0]: must be an object with keys mass, com, inertia (got an array of 2 elements)"},
      {"link mass missing", [](json& j) { j["links"][1].erase("mass"); }, "links[1].mass: missing (required)"},
      {"link com missing", [](json& j) { j["links"][0].erase("com"); }, "links[0].com: missing (required)"},
      {"link mass type", [](json& j) { j["links"][1]["mass"] = true; },
       "links[1].mass: must be a number (got a boolean)"},
      {"link mass negative", [](json& j) { j["links"][1]["mass"] = -1; }, "links[1].mass: must be > 0 (got -1)"},
      {"link mass zero", [](json& j) { j["links"][2]["mass"] = 0; }, "links[2].mass: must be > 0 (got 0)"},
      {"com count",
       [](json& j) {
         j["links"][2]["com"] = {0, 0, 0, 0};
       },
       "links[2].com: must be an array of 3 numbers (got an array of 4 elements)"},
      {"inertia count",
       [](json& j) {
         j["links"][1]["inertia"] = {1, 1, 1};
       },
       "links[1].inertia: must be an array of 6 numbers (got an array of 3 elements)"},
      {"inertia entry type", [](json& j) { j["links"][1]["inertia"][4] = "x"; },
       "links[1].inertia[4]: must be a number (got a string (\"x\"))"},
      {"inertia triangle", [](json& j) { j["links"][2]["inertia"] = {1, 1, 3, 0, 0, 0}; },
       "links[2].inertia: principal moments violate the triangle inequality (1 + 1 < 3)"},
      {"inertia indefinite", [](json& j) { j["links"][0]["inertia"] = {-1, 2, 2, 0, 0, 0}; },
       "links[0].inertia: tensor is not positive semi-definite (principal moments -1, 2, 2)"},
      {"payload mass missing", [](json& j) { j["payload"].erase("mass"); }, "payload.mass: missing (required)"},
      {"payload mass negative", [](json& j) { j["payload"]["mass"] = -0.5; }, "payload.mass: must be >= 0 (got -0.5)"},
      {"payload not an object", [](json& j) { j["payload"] = 1.2; },
       "payload: must be an object with keys mass, com, inertia (got 1.2)"},
      {"drives count", [](json& j) { j["drives"] = json::array({json::object()}); },
       "drives: must be an array of 3 drive objects (got an array of 1 element)"},
      {"gear ratio zero", [](json& j) { j["drives"][0]["gear_ratio"] = 0; }, "drives[0].gear_ratio: must be non-zero"},
      {"gear ratio type", [](json& j) { j["drives"][0]["gear_ratio"] = json::array(); },
       "drives[0].gear_ratio: must be a number (got an array of 0 elements)"},
      {"rotor negative", [](json& j) { j["drives"][1]["rotor_inertia"] = -1e-5; },
       "drives[1].rotor_inertia: must be >= 0 (got -1e-05)"},
      {"coulomb negative", [](json& j) { j["drives"][2]["coulomb"] = -1; }, "drives[2].coulomb: must be >= 0 (got -1)"},
      {"regularisation zero", [](json& j) { j["friction_regularisation"] = 0; },
       "friction_regularisation: must be > 0 (got 0)"},
      {"singular joint 3",
       [](json& j) {
         j["links"][2]["inertia"] = {0, 0, 0, 0, 0, 0};
         j["links"][2]["com"] = {0, 0, -0.35};  // on joint 3's axis (scheme 1: l3 below O3)
         j["payload"] = {{"mass", 0}};
         j["drives"][2]["rotor_inertia"] = 0;
       },
       "links[2].inertia: link 3 with the payload has no moment of inertia about joint 3's axis and drives[2] has no "
       "rotor inertia: the mass matrix is singular"},
      {"not an object",
       [](json& j) {
         j = json::array({1, 2});
       },
       ": the model must be a JSON object (got an array of 2 elements)"},
  };
  for (const Case& c : cases) {
    INFO(c.name);
    json j = full_model();
    c.mutate(j);
    CHECK(error_of(j) == c.message);
  }
  // Fields are named as the library's validate() names them.
  json j = full_model();
  j["links"][1]["inertia"] = {1, 1, 3, 0, 0, 0};
  CHECK(field_of(j) == "links[1].inertia");
}

TEST_CASE("model JSON: syntax errors - number overflow and duplicate keys", "[tool][json]") {
  auto parse_error = [](const std::string& text) {
    try {
      (void)rpr::parse_json_strict(text);
    } catch (const rpr::ParameterError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  CHECK(parse_error("{\"scheme\": 1,\n \"lengths\": [1, 1, 1],\n}") ==
        ": invalid JSON: parse error at line 3, column 1: syntax error while parsing object key - unexpected '}'; "
        "expected string literal");
  CHECK(parse_error("").find("invalid JSON: parse error at line 1, column 1") != std::string::npos);
  CHECK(parse_error("{\"lengths\": [1, 1e999, 1]}") == ": invalid JSON: number overflow parsing '1e999'");
  CHECK(parse_error("{\"scheme\": 1, \"scheme\": 2}") == "scheme: duplicate key");
  CHECK(parse_error("{\"links\": [{}, {\"mass\": 1, \"com\": [0, 0, 0], \"mass\": 2}]}") ==
        "links[1].mass: duplicate key");
  CHECK(parse_error("{\"a\": [[1], {\"b\": {\"c\": 1, \"c\": 2}}]}") == "a[1].b.c: duplicate key");
  CHECK(parse_error("{\"a\": 1} // comment").find("invalid JSON") != std::string::npos);
  CHECK(parse_error("{\"a\": {\"b\": 1}, \"c\": {\"b\": 2}}").empty());  // the same key in different objects is fine
}

TEST_CASE("model JSON: read_model_file puts the file name first - on one line", "[tool][json]") {
  const auto dir = rpr_tool_test::work_dir("json_read_model_file");
  auto message = [&](const std::string& text) {
    const auto path = dir / "model.json";
    rpr_tool_test::write_file(path, text);
    try {
      rpr::read_model_file(path.string());
    } catch (const rpr::FileError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  json j = full_model();
  j["links"][1]["mass"] = -1;
  CHECK(message(j.dump(2)) == (dir / "model.json").string() + ": links[1].mass: must be > 0 (got -1)");
  CHECK(message("[1, 2]") ==
        (dir / "model.json").string() + ": the model must be a JSON object (got an array of 2 elements)");
  CHECK(message("{\"scheme\": 1,").rfind((dir / "model.json").string() + ": invalid JSON: parse error at line 1", 0) ==
        0);
  try {
    rpr::read_model_file((dir / "missing.json").string());
    FAIL("no error");
  } catch (const rpr::FileError& e) {
    CHECK(std::string(e.what()) == (dir / "missing.json").string() + ": cannot open: No such file or directory");
  }
}

TEST_CASE("model JSON: pretty printing keeps number arrays on one line", "[tool][json]") {
  const std::string text = rpr::pretty_json(model_to_json(rpr::builtin_model(2)));
  CHECK(text.find("\"lengths\": [0.8, 0.5, 0.35]") != std::string::npos);
  CHECK(text.find("{\"position\": [-2.9, 2.9], \"velocity\": 3.0, \"acceleration\": 15.0}") != std::string::npos);
  CHECK(text.find("\"gearbox\": {\"rated_torque\": 24.0, \"peak_torque\": 54.0, \"max_input_speed\": ") !=
        std::string::npos);
  CHECK(json::parse(text) == json::parse(model_to_json(rpr::builtin_model(2)).dump()));
}

TEST_CASE("model JSON: limits, efficiency and ratings - defaults, one-sided ranges, every bad value named",
          "[tool][json]") {
  // Absent: no limits, efficiency 1, no ratings (the minimal model), and the writer says so.
  const ModelDescription minimal = rpr::read_model_file(rpr_tool_test::data_file("model_minimal.json").string());
  for (int j = 0; j < 3; ++j) {
    const rpr::Drived& d = minimal.parameters.drives[static_cast<std::size_t>(j)];
    CHECK(d.efficiency == 1.0);
    CHECK_FALSE(d.motor.any());
    CHECK_FALSE(d.gearbox.any());
    CHECK_FALSE(minimal.parameters.limits[static_cast<std::size_t>(j)].has_position_range());
    CHECK(std::isinf(minimal.parameters.limits[static_cast<std::size_t>(j)].velocity));
  }
  const json written = json::parse(model_to_json(minimal).dump());
  CHECK(written["limits"] == json::parse("[{}, {}, {}]"));
  CHECK(written["drives"][0] ==
        json::parse(R"({"rotor_inertia": 0.0, "gear_ratio": 1.0, "viscous": 0.0, "coulomb": 0.0, "efficiency": 1.0})"));

  // The issue's layout, partial entries and a one-sided range (null: no bound on that side).
  json j = full_model();
  j["limits"] = json::parse(R"([{"position": [-3.0, 3.0], "velocity": 2.5, "acceleration": 12.0},
                                {"position": [null, 0.7]}, {}])");
  j["drives"][0] = json::parse(R"({"gear_ratio": 100, "rotor_inertia": 3e-5, "viscous": 1e-5, "coulomb": 0.01,
      "efficiency": 0.9,
      "motor": {"rated_torque": 0.32, "peak_torque": 0.95, "max_speed": 630, "torque_constant": 0.052,
                "resistance": 1.1, "supply_voltage": 48, "thermal_resistance": 2.5, "thermal_time_constant": 900,
                "max_temperature": 120, "ambient_temperature": 25},
      "gearbox": {"rated_torque": 25, "peak_torque": 60, "max_input_speed": 700}})");
  j["drives"][1] = json::parse(R"({"gear_ratio": 2000, "motor": {"rated_torque": 0.2}})");
  const ModelDescription m = model_from_json(j);
  const rpr::Parametersd& p = m.parameters;
  CHECK(p.limits[0].lower == -3.0);
  CHECK(p.limits[0].upper == 3.0);
  CHECK(p.limits[0].velocity == 2.5);
  CHECK(p.limits[0].acceleration == 12.0);
  CHECK(std::isinf(p.limits[1].lower));
  CHECK(p.limits[1].upper == 0.7);
  CHECK(p.drives[0].efficiency == 0.9);
  CHECK(p.drives[0].motor.thermal_time_constant == 900.0);
  CHECK(p.drives[0].motor.ambient_temperature == 25.0);
  CHECK(p.drives[0].gearbox.max_input_speed == 700.0);
  CHECK(p.drives[1].motor.rated_torque == 0.2);
  CHECK_FALSE(p.drives[1].motor.peak_torque.has_value());
  CHECK(p.drives[1].motor.ambient_temperature == 25.0);  // the default
  const json back = json::parse(model_to_json(m).dump());
  CHECK(back["limits"][1] == json::parse(R"({"position": [null, 0.7]})"));
  CHECK(back["drives"][1]["motor"] == json::parse(R"({"rated_torque": 0.2, "ambient_temperature": 25.0, "mass": 0.0})"));
  CHECK_FALSE(back["drives"][1].contains("gearbox"));
  CHECK(model_to_json(model_from_json(back)) == model_to_json(m));

  // A bad value of every new field: the error names it.
  struct Case {
    std::function<void(json&)> mutate;
    std::string message;
  };
  const std::vector<Case> cases = {
      {[](json& k) { k["limits"] = json::array({json::object()}); },
       "limits: must be an array of 3 limit objects (got an array of 1 element)"},
      {[](json& k) {
         k["limits"][0]["positon"] = {0, 1};
       },
       "limits[0].positon: unknown key (limits[0] has position, velocity, acceleration)"},
      {[](json& k) { k["limits"][1]["position"] = {0.5}; },
       "limits[1].position: must be an array of 2 numbers [lower, upper] (got an array of 1 element)"},
      {[](json& k) {
         k["limits"][1]["position"] = {0.5, "x"};
       },
       "limits[1].position[1]: must be a number (got a string (\"x\"))"},
      {[](json& k) {
         k["limits"][1]["position"] = {0.6, 0.2};
       },
       "limits[1].position: lower must be < upper (got [0.6, 0.2])"},
      {[](json& k) {
         k["limits"][2]["position"] = {-1e300, 1};
       },
       "limits[2].position[0]: must have a magnitude <= 10000 rad or m, the physical range of a position limit (got "
       "-1e+300)"},
      {[](json& k) { k["limits"][0]["velocity"] = 0; }, "limits[0].velocity: must be > 0 (got 0)"},
      {[](json& k) { k["limits"][0]["velocity"] = nullptr; }, "limits[0].velocity: must be a number (got null)"},
      {[](json& k) { k["limits"][2]["acceleration"] = -1; }, "limits[2].acceleration: must be > 0 (got -1)"},
      {[](json& k) { k["drives"][0]["efficiency"] = 0; }, "drives[0].efficiency: must be > 0 (got 0)"},
      {[](json& k) { k["drives"][0]["efficiency"] = 1.1; },
       "drives[0].efficiency: must be in [0.01, 1], the physical range of a transmission efficiency (got 1.1)"},
      {[](json& k) { k["drives"][1]["efficiency"] = "0.9"; },
       "drives[1].efficiency: must be a number (got a string (\"0.9\"))"},
      {[](json& k) { k["drives"][0]["motor"] = 1; },
       "drives[0].motor: must be an object with keys rated_torque, peak_torque, max_speed, torque_constant, "
       "resistance, supply_voltage, thermal_resistance, thermal_time_constant, max_temperature, ambient_temperature, "
       "mass (got 1)"},
      {[](json& k) { k["drives"][0]["motor"]["rated_torq"] = 1; },
       "drives[0].motor.rated_torq: unknown key (drives[0].motor has rated_torque, peak_torque, max_speed, "
       "torque_constant, resistance, supply_voltage, thermal_resistance, thermal_time_constant, max_temperature, "
       "ambient_temperature, mass)"},
      {[](json& k) { k["drives"][0]["motor"]["rated_torque"] = -0.3; },
       "drives[0].motor.rated_torque: must be > 0 (got -0.3)"},
      {[](json& k) { k["drives"][0]["motor"]["peak_torque"] = 0.1; },
       "drives[0].motor.peak_torque: must be >= rated_torque (got 0.1 < 0.8)"},
      {[](json& k) { k["drives"][0]["motor"]["max_speed"] = 1e9; },
       "drives[0].motor.max_speed: must be in [0.001, 100000] rad/s, the physical range of a motor speed (got 1e+09)"},
      {[](json& k) { k["drives"][0]["motor"]["torque_constant"] = 0; },
       "drives[0].motor.torque_constant: must be > 0 (got 0)"},
      {[](json& k) { k["drives"][0]["motor"]["resistance"] = -1; }, "drives[0].motor.resistance: must be > 0 (got -1)"},
      {[](json& k) { k["drives"][0]["motor"]["supply_voltage"] = true; },
       "drives[0].motor.supply_voltage: must be a number (got a boolean)"},
      {[](json& k) { k["drives"][0]["motor"]["thermal_resistance"] = 0; },
       "drives[0].motor.thermal_resistance: must be > 0 (got 0)"},
      {[](json& k) { k["drives"][0]["motor"]["thermal_time_constant"] = -900; },
       "drives[0].motor.thermal_time_constant: must be > 0 (got -900)"},
      {[](json& k) { k["drives"][0]["motor"]["max_temperature"] = 20; },
       "drives[0].motor.max_temperature: must be > ambient_temperature (got 20 <= 25)"},
      {[](json& k) { k["drives"][0]["motor"]["ambient_temperature"] = 1000; },
       "drives[0].motor.ambient_temperature: must be in [-100, 200] deg C, the physical range of an ambient "
       "temperature (got 1000)"},
      {[](json& k) { k["drives"][0]["gearbox"] = json::array(); },
       "drives[0].gearbox: must be an object with keys rated_torque, peak_torque, max_input_speed, mass (got an array "
       "of 0 elements)"},
      {[](json& k) { k["drives"][0]["gearbox"]["rated_torque"] = 0; },
       "drives[0].gearbox.rated_torque: must be > 0 (got 0)"},
      {[](json& k) { k["drives"][0]["gearbox"]["peak_torque"] = 1; },
       "drives[0].gearbox.peak_torque: must be >= rated_torque (got 1 < 39)"},
      {[](json& k) { k["drives"][0]["gearbox"]["max_input_speed"] = -1; },
       "drives[0].gearbox.max_input_speed: must be > 0 (got -1)"},
      {[](json& k) { k["drives"][0]["gearbox"]["backlash"] = 1; },
       "drives[0].gearbox.backlash: unknown key (drives[0].gearbox has rated_torque, peak_torque, max_input_speed, "
       "mass)"},
      {[](json& k) { k["drives"][0]["gear_ratio"] = -1e-300; },
       "drives[0].gear_ratio: must have a magnitude in [0.001, 100000], the physical range of a gear ratio (got "
       "-1e-300)"},
  };
  for (const Case& c : cases) {
    json k = full_model();
    c.mutate(k);
    INFO(k.dump());
    CHECK(error_of(k) == c.message);
  }
}

namespace {

/// The keys docs/tool.md's table of the model file lists with the prefix \p prefix ("motor." gives "rated_torque").
std::vector<std::string> documented_keys(const std::string& prefix) {
  std::ifstream in(std::string(RPR_DOCS_DIR) + "/tool.md");
  REQUIRE(in);
  std::vector<std::string> keys;
  std::string line;
  const std::string start = "| `" + prefix;
  bool in_section = false;  // the table of section "## Model file", up to its first subsection
  while (std::getline(in, line)) {
    if (line.rfind("## ", 0) == 0 || line.rfind("### ", 0) == 0) in_section = line == "## Model file";
    if (!in_section || line.rfind(start, 0) != 0) continue;
    const std::size_t end = line.find('`', start.size());
    const std::string key = line.substr(start.size(), end - start.size());
    if (key.find('.') == std::string::npos) keys.push_back(key);  // drives[j].motor.x is not a key of drives[j]
  }
  return keys;
}

template <typename ForEach> std::vector<std::string> listed_keys(ForEach for_each) {
  std::vector<std::string> keys;
  for_each([&](const rpr::FieldInfo& info, auto) { keys.push_back(info.key); });
  return keys;
}

}  // namespace

TEST_CASE("model file: docs/tool.md's table names every listed field, in order, and no other", "[io][json][docs]") {
  using Keys = std::vector<std::string>;
  CHECK(documented_keys("motor.") == listed_keys([](auto f) { rpr::for_each_motor_field(f); }));
  CHECK(documented_keys("gearbox.") == listed_keys([](auto f) { rpr::for_each_gearbox_field(f); }));
  Keys drive = listed_keys([](auto f) { rpr::for_each_drive_field<double>(f); });
  drive.push_back("motor");
  drive.push_back("gearbox");
  drive.push_back("mount");
  CHECK(documented_keys("drives[j].") == drive);
  Keys limit{"position"};
  for (const std::string& k : listed_keys([](auto f) { rpr::for_each_limit_rate_field(f); })) limit.push_back(k);
  CHECK(documented_keys("limits[j].") == limit);
}

TEST_CASE("model file: every listed field is read and written (a changed value survives the round trip)",
          "[io][json]") {
  // Each field in turn set to a value no default has; the written file must carry it and read back to it.
  rpr::ModelDescription m = rpr::builtin_model(1);
  int changed = 0;
  rpr::for_each_drive_field<double>([&](const rpr::FieldInfo& info, double rpr::Drived::*member) {
    rpr::ModelDescription c = m;
    c.parameters.drives[2].*member = 0.5 * (c.parameters.drives[2].*member) + 0.25;
    const json j = json::parse(model_to_json(c).dump());
    CHECK(j["drives"][2][info.key].get<double>() == c.parameters.drives[2].*member);
    CHECK(model_from_json(j).parameters.drives[2].*member == c.parameters.drives[2].*member);
    ++changed;
  });
  auto value = [](const auto& x) {
    if constexpr (std::is_same_v<std::decay_t<decltype(x)>, double>) return x;
    else return *x;
  };
  rpr::for_each_gearbox_field([&](const rpr::FieldInfo& info, auto member) {
    rpr::ModelDescription c = m;
    c.parameters.drives[1].gearbox.*member = 123.0;
    c.parameters.drives[1].gearbox.peak_torque = 200.0;
    const json j = json::parse(model_to_json(c).dump());
    CHECK(j["drives"][1]["gearbox"][info.key].get<double>() == value(c.parameters.drives[1].gearbox.*member));
    CHECK(model_from_json(j).parameters.drives[1].gearbox.*member == c.parameters.drives[1].gearbox.*member);
    ++changed;
  });
  rpr::for_each_motor_field([&](const rpr::FieldInfo& info, auto member) {
    rpr::ModelDescription c = m;
    c.parameters.drives[0].motor.*member = 12.5;
    c.parameters.drives[0].motor.peak_torque = 200.0;
    c.parameters.drives[0].motor.max_temperature = 150.0;
    c.parameters.drives[0].motor.ambient_temperature = 20.0;
    if (std::string(info.key) == "max_temperature") c.parameters.drives[0].motor.max_temperature = 123.0;
    if (std::string(info.key) == "ambient_temperature") c.parameters.drives[0].motor.ambient_temperature = 23.0;
    const json j = json::parse(model_to_json(c).dump());
    CHECK(j["drives"][0]["motor"][info.key].get<double>() == value(c.parameters.drives[0].motor.*member));
    CHECK(model_from_json(j).parameters.drives[0].motor.*member == c.parameters.drives[0].motor.*member);
    ++changed;
  });
  CHECK(changed == 5 + 4 + 11);
}
