// The model file reader of the rpr tool: layout, defaults, round trip, and the message of every kind of error.
#include <catch2/catch.hpp>
#include <functional>

#include "model_json.hpp"
#include "tool_test_support.hpp"

using nlohmann::json;
using rpr_tool::ModelDescription;
using rpr_tool::model_from_json;
using rpr_tool::model_to_json;

namespace {

/// The built-in model of scheme 1 as a JSON document (every key present).
json full_model() { return json::parse(model_to_json(rpr_tool::builtin_model(1)).dump()); }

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
  for (int scheme = 1; scheme <= 3; ++scheme) {
    const ModelDescription m = rpr_tool::builtin_model(scheme);
    const std::string text = rpr_tool::pretty_json(model_to_json(m));
    const ModelDescription back = model_from_json(rpr_tool::parse_json_strict(text));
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
  }
}

TEST_CASE("model JSON: optional keys take their documented defaults", "[tool][json]") {
  const ModelDescription m = rpr_tool::read_model_file(rpr_tool_test::data_file("model_minimal.json").string());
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
  const ModelDescription a = rpr_tool::read_model_file(rpr_tool_test::data_file("arm_scheme3.json").string());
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
      {"unknown top-level key", [](json& j) { j["lenghts"] = {1, 1, 1}; },
       "lenghts: unknown key (the model has scheme, lengths, gravity, links, payload, drives, "
       "friction_regularisation)"},
      {"unknown link key", [](json& j) { j["links"][1]["maas"] = 1; },
       "links[1].maas: unknown key (links[1] has mass, com, inertia)"},
      {"unknown drive key", [](json& j) { j["drives"][2]["ratio"] = 1; },
       "drives[2].ratio: unknown key (drives[2] has rotor_inertia, gear_ratio, viscous, coulomb)"},
      {"unknown payload key", [](json& j) { j["payload"]["inertia_tensor"] = 1; },
       "payload.inertia_tensor: unknown key (payload has mass, com, inertia)"},
      {"lengths count", [](json& j) { j["lengths"] = {1, 2}; },
       "lengths: must be an array of 3 numbers (got an array of 2 elements)"},
      {"lengths not an array", [](json& j) { j["lengths"] = 1; }, "lengths: must be an array of 3 numbers (got 1)"},
      {"length type", [](json& j) { j["lengths"][1] = "0.5"; },
       "lengths[1]: must be a number (got a string (\"0.5\"))"},
      {"length null", [](json& j) { j["lengths"][2] = nullptr; }, "lengths[2]: must be a number (got null)"},
      {"length negative", [](json& j) { j["lengths"][0] = -0.8; }, "lengths[0]: must be > 0 (got -0.8)"},
      {"gravity count", [](json& j) { j["gravity"] = {0, -9.81}; },
       "gravity: must be an array of 3 numbers (got an array of 2 elements)"},
      {"links count", [](json& j) { j["links"].erase(2); },
       "links: must be an array of 3 link objects (got an array of 2 elements)"},
      {"link not an object", [](json& j) { j["links"][0] = {1, 2}; },
       "links[0]: must be an object with keys mass, com, inertia (got an array of 2 elements)"},
      {"link mass missing", [](json& j) { j["links"][1].erase("mass"); }, "links[1].mass: missing (required)"},
      {"link com missing", [](json& j) { j["links"][0].erase("com"); }, "links[0].com: missing (required)"},
      {"link mass type", [](json& j) { j["links"][1]["mass"] = true; },
       "links[1].mass: must be a number (got a boolean)"},
      {"link mass negative", [](json& j) { j["links"][1]["mass"] = -1; }, "links[1].mass: must be > 0 (got -1)"},
      {"link mass zero", [](json& j) { j["links"][2]["mass"] = 0; }, "links[2].mass: must be > 0 (got 0)"},
      {"com count", [](json& j) { j["links"][2]["com"] = {0, 0, 0, 0}; },
       "links[2].com: must be an array of 3 numbers (got an array of 4 elements)"},
      {"inertia count", [](json& j) { j["links"][1]["inertia"] = {1, 1, 1}; },
       "links[1].inertia: must be an array of 6 numbers (got an array of 3 elements)"},
      {"inertia entry type", [](json& j) { j["links"][1]["inertia"][4] = "x"; },
       "links[1].inertia[4]: must be a number (got a string (\"x\"))"},
      {"inertia triangle", [](json& j) { j["links"][2]["inertia"] = {1, 1, 3, 0, 0, 0}; },
       "links[2].inertia: principal moments violate the triangle inequality (1 + 1 < 3)"},
      {"inertia indefinite", [](json& j) { j["links"][0]["inertia"] = {-1, 2, 2, 0, 0, 0}; },
       "links[0].inertia: tensor is not positive semi-definite (principal moments -1, 2, 2)"},
      {"payload mass missing", [](json& j) { j["payload"].erase("mass"); }, "payload.mass: missing (required)"},
      {"payload mass negative", [](json& j) { j["payload"]["mass"] = -0.5; },
       "payload.mass: must be >= 0 (got -0.5)"},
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
      {"not an object", [](json& j) { j = json::array({1, 2}); },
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
      (void)rpr_tool::parse_json_strict(text);
    } catch (const rpr::ParameterError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  CHECK(parse_error("{\"scheme\": 1,\n \"lengths\": [1, 1, 1],\n}") ==
        ": invalid JSON: parse error at line 3, column 1: syntax error while parsing object key - unexpected '}'; "
        "expected string literal");
  CHECK(parse_error("") .find("invalid JSON: parse error at line 1, column 1") != std::string::npos);
  CHECK(parse_error("{\"lengths\": [1, 1e999, 1]}") == ": invalid JSON: number overflow parsing '1e999'");
  CHECK(parse_error("{\"scheme\": 1, \"scheme\": 2}") == "scheme: duplicate key");
  CHECK(parse_error("{\"links\": [{}, {\"mass\": 1, \"com\": [0, 0, 0], \"mass\": 2}]}") == "links[1].mass: duplicate key");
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
      rpr_tool::read_model_file(path.string());
    } catch (const rpr_tool::InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  json j = full_model();
  j["links"][1]["mass"] = -1;
  CHECK(message(j.dump(2)) == (dir / "model.json").string() + ": links[1].mass: must be > 0 (got -1)");
  CHECK(message("[1, 2]") == (dir / "model.json").string() + ": the model must be a JSON object (got an array of 2 elements)");
  CHECK(message("{\"scheme\": 1,") .rfind((dir / "model.json").string() + ": invalid JSON: parse error at line 1", 0) == 0);
  try {
    rpr_tool::read_model_file((dir / "missing.json").string());
    FAIL("no error");
  } catch (const rpr_tool::InputError& e) {
    CHECK(std::string(e.what()) == (dir / "missing.json").string() + ": cannot open: No such file or directory");
  }
}

TEST_CASE("model JSON: pretty printing keeps number arrays on one line", "[tool][json]") {
  const std::string text = rpr_tool::pretty_json(model_to_json(rpr_tool::builtin_model(2)));
  CHECK(text.find("\"lengths\": [0.8, 0.5, 0.35]") != std::string::npos);
  CHECK(text.find("{\"rotor_inertia\": 0.00013, \"gear_ratio\": 120.0, \"viscous\": 0.0002, \"coulomb\": 0.03}") !=
        std::string::npos);
  CHECK(json::parse(text) == json::parse(model_to_json(rpr_tool::builtin_model(2)).dump()));
}
