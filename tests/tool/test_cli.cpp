// End-to-end tests of the rpr program: each command on good input, and each kind of bad input (exit code, one line
// on stderr naming the file and the field or line, no output file left behind).
#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <sstream>

#include "csv.hpp"
#include "loads.hpp"
#include "rpr/io/model_file.hpp"
#include "rpr/rpr.hpp"
#include "rpr/io/urdf.hpp"
#include "tool_test_support.hpp"
#include "trajectory.hpp"

namespace fs = std::filesystem;
using nlohmann::json;
using rpr_tool_test::run_rpr;
using rpr_tool_test::RunResult;
using rpr_tool_test::write_file;

#ifdef RPR_TOOL_HAS_IMPORT
#define RPR_DESCRIPTION_COMMANDS ", export, import"
#else
#define RPR_DESCRIPTION_COMMANDS ", export"
#endif
#ifdef RPR_TOOL_HAS_SIMULATE
#define RPR_COMMANDS "loads, select, trajectory, simulate, check" RPR_DESCRIPTION_COMMANDS
#else
#define RPR_COMMANDS "loads, select, trajectory, check" RPR_DESCRIPTION_COMMANDS
#endif

namespace {

/// Runs \p args in \p dir and checks: exit code \p code, exactly one line on stderr equal to \p line (or starting with
/// it if \p prefix), and the directory's files unchanged (no output, no temporary left).
void expect_failure(const fs::path& dir, const std::string& args, int code, const std::string& line,
                    bool prefix = false) {
  auto before = rpr_tool_test::list_dir(dir);
  const RunResult r = run_rpr(dir, args);
  INFO("rpr " << args << "\nstderr: " << r.err);
  CHECK(r.exit_code == code);
  const auto lines = r.err_lines();
  REQUIRE(lines.size() == 1);
  if (prefix)
    CHECK(lines[0].rfind(line, 0) == 0);
  else
    CHECK(lines[0] == line);
  auto after = rpr_tool_test::list_dir(dir);
  std::sort(before.begin(), before.end());
  std::sort(after.begin(), after.end());
  CHECK(after == before);
}

void expect_success(const fs::path& dir, const std::string& args, RunResult* result = nullptr) {
  const RunResult r = run_rpr(dir, args);
  INFO("rpr " << args << "\nstderr: " << r.err);
  REQUIRE(r.exit_code == 0);
  CHECK(r.err.empty());
  if (result) *result = r;
}

json builtin_json(int scheme) { return json::parse(rpr::model_to_json(rpr::builtin_model(scheme)).dump()); }

std::string csv_line(const std::vector<double>& v) {
  std::string s;
  for (double x : v) s += (s.empty() ? "" : ",") + rpr_tool::format_g(x);
  return s + "\n";
}

}  // namespace

TEST_CASE("cli: --help of every command exits 0", "[tool][cli]") {
  const fs::path dir = rpr_tool_test::work_dir("cli_help");
  for (const char* cmd : {"", "loads ", "select ", "trajectory ", "check ", "simulate ", "export ", "import "}) {
#ifndef RPR_TOOL_HAS_SIMULATE
    if (std::string(cmd) == "simulate ") continue;
#endif
#ifndef RPR_TOOL_HAS_IMPORT
    if (std::string(cmd) == "import ") continue;
#endif
    RunResult r;
    expect_success(dir, std::string(cmd) + "--help", &r);
    CHECK(r.out.find("Usage: rpr") != std::string::npos);
  }
  RunResult r;
  expect_success(dir, "--version", &r);
  CHECK(r.out.rfind("rpr ", 0) == 0);
}

TEST_CASE("cli: check prints the model with its defaults and derived figures", "[tool][cli]") {
  const fs::path dir = rpr_tool_test::work_dir("cli_check");
  RunResult r;
  expect_success(dir, "check --model '" + rpr_tool_test::data_file("model_minimal.json").string() + "'", &r);
  const json doc = json::parse(r.out);
  const json& m = doc["model"];
  CHECK(m["scheme"] == 2);
  CHECK(m["gravity"] == json::array({0.0, 0.0, -9.81}));
  CHECK(m["payload"] ==
        json::parse(R"({"mass": 0.0, "com": [0.0, 0.0, 0.0], "inertia": [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]})"));
  for (int j = 0; j < 3; ++j)
    CHECK(
        m["drives"][j] ==
        json::parse(R"({"rotor_inertia": 0.0, "gear_ratio": 1.0, "viscous": 0.0, "coulomb": 0.0, "efficiency": 1.0})"));
  CHECK(m["limits"] == json::parse("[{}, {}, {}]"));
  CHECK(m["friction_regularisation"] == 0.001);
  const json& d = doc["derived"];
  CHECK(d["total_mass"].get<double>() == Approx(19.0));
  CHECK(d["gripper_at_zero"] == json::array({0.0, 0.7, 0.0}));  // l2 + l3 along +y, at q2 = 0
  CHECK(d["reach"]["bounded"] == "radius");
  CHECK(d["reach"]["range"] == json::array({0.10000000000000003, 0.7}));
  CHECK(d["reach"]["formula"] == json::array({"|l2 - l3|", "l2 + l3"}));
  CHECK(d["mass_matrix_at_zero"].size() == 3);

  // --out writes the filled-in model, which reads back to the same model.
  expect_success(dir, "check --scheme 3 --out full.json", &r);
  RunResult again;
  expect_success(dir, "check --model full.json", &again);
  CHECK(again.out == r.out);
  CHECK(json::parse(rpr_tool_test::read_file(dir / "full.json")) == json::parse(r.out)["model"]);
}

TEST_CASE("cli: the main job - trajectory then loads", "[tool][cli]") {
  const fs::path dir = rpr_tool_test::work_dir("cli_main_job");
  RunResult r;
  expect_success(dir, "trajectory --from 0,0.3,0 --to 1.5,0.6,0.8 --duration 1.5 --dt 0.01 --out traj.csv", &r);
  CHECK(r.out.find("151 samples") != std::string::npos);
  expect_success(dir, "loads --scheme 1 --trajectory traj.csv --out loads.csv", &r);
  CHECK(rpr_tool_test::read_file(dir / "loads.csv")
            .rfind("t,tau1,tau2,tau3,tau_gear1,tau_gear2,tau_gear3,motor1,motor2,motor3,speed1,speed2,speed3,power1,power2,"
                   "power3\n",
                   0) == 0);
  for (const char* row : {"\n1 ", "\n2 ", "\n3 ", "peak |M_D|", "RMS M_D", "peak |n qd|", "peak |P|"})
    CHECK(r.out.find(row) != std::string::npos);

  // The CSV is the library's inverse dynamics, to the last bit.
  const rpr_tool::Trajectory traj = rpr_tool::read_trajectory_csv((dir / "traj.csv").string());
  const rpr_tool::CsvTable loads = rpr_tool::read_csv((dir / "loads.csv").string());
  REQUIRE(loads.rows.size() == traj.size());
  const rpr::ModelDescription m = rpr::builtin_model(1);
  const rpr_tool::LoadsTable expected = rpr_tool::compute_loads(m, traj);
  auto cell = [&loads](std::size_t k, const std::string& name, int j) {
    const int c = loads.column(name + std::to_string(j + 1));
    REQUIRE(c >= 0);
    return loads.rows[k][static_cast<std::size_t>(c)];
  };
  for (std::size_t k = 0; k < traj.size(); ++k) {
    CHECK(loads.rows[k][0] == traj.t[k]);
    for (int j = 0; j < 3; ++j) {
      CHECK(cell(k, "tau", j) == expected.tau[k](j));
      CHECK(cell(k, "tau_gear", j) == expected.gear[k](j));
      CHECK(cell(k, "motor", j) == expected.motor[k](j));
      CHECK(cell(k, "speed", j) == expected.speed[k](j));
      CHECK(cell(k, "power", j) == expected.power[k](j));
    }
  }
  // Without --out: the summary only.
  expect_success(dir, "loads --scheme 1 --trajectory traj.csv", &r);
  CHECK(r.out.find("peak |M_D|") != std::string::npos);
  // The smooth friction sign of the simulation, on request: the same as the exact one but where a joint is slow.
  expect_success(dir, "loads --scheme 1 --trajectory traj.csv --friction smooth --out smooth.csv", &r);
  CHECK(r.out.find("smooth friction sign") != std::string::npos);
  const rpr_tool::CsvTable smooth = rpr_tool::read_csv((dir / "smooth.csv").string());
  const std::size_t mid = traj.size() / 2;
  for (std::size_t i = 1; i < 7; ++i) {
    CHECK(smooth.rows[0][i] == loads.rows[0][i]);  // at rest both signs are 0
    CHECK(smooth.rows[mid][i] == Approx(loads.rows[mid][i]).epsilon(1e-4));
  }
}

TEST_CASE("cli: loads of a positions-only cubic motion equal those of the exact motion", "[tool][cli]") {
  const fs::path dir = rpr_tool_test::work_dir("cli_positions_only");
  const double a[3] = {0.1, 0.3, -0.2}, b[3] = {0.5, -0.1, 0.2}, c[3] = {-0.3, 0.2, 0.9}, d[3] = {0.8, -0.05, -0.4};
  std::string pos = "t,q1,q2,q3\n", full = "t,q1,q2,q3,dq1,dq2,dq3,ddq1,ddq2,ddq3\n";
  for (int k = 0; k <= 50; ++k) {
    const double t = 0.02 * k;
    std::vector<double> q{t}, qd, qdd;
    for (int j = 0; j < 3; ++j) {
      q.push_back(a[j] + t * (b[j] + t * (c[j] + t * d[j])));
      qd.push_back(b[j] + t * (2 * c[j] + 3 * d[j] * t));
      qdd.push_back(2 * c[j] + 6 * d[j] * t);
    }
    pos += csv_line(q);
    q.insert(q.end(), qd.begin(), qd.end());
    q.insert(q.end(), qdd.begin(), qdd.end());
    full += csv_line(q);
  }
  write_file(dir / "pos.csv", pos);
  write_file(dir / "full.csv", full);
  const std::string model = "--model '" + rpr_tool_test::data_file("arm_scheme3.json").string() + "'";
  RunResult r;
  expect_success(dir, "loads " + model + " --trajectory pos.csv --out a.csv", &r);
  CHECK(r.out.find("derived by a not-a-knot cubic spline") != std::string::npos);
  expect_success(dir, "loads " + model + " --trajectory full.csv --out b.csv");
  const rpr_tool::CsvTable A = rpr_tool::read_csv((dir / "a.csv").string());
  const rpr_tool::CsvTable B = rpr_tool::read_csv((dir / "b.csv").string());
  REQUIRE(A.rows.size() == B.rows.size());
  for (std::size_t k = 0; k < A.rows.size(); ++k)
    for (std::size_t i = 0; i < A.header.size(); ++i) {
      INFO("row " << k << " column " << A.header[i]);
      CHECK(A.rows[k][i] == Approx(B.rows[k][i]).margin(1e-7 * (1 + std::abs(B.rows[k][i]))));
    }
}

TEST_CASE("cli: trajectory to gripper positions by inverse kinematics", "[tool][cli]") {
  const fs::path dir = rpr_tool_test::work_dir("cli_xyz");
  for (int scheme = 1; scheme <= rpr::kSchemeCount; ++scheme) {
    // Inside the built-in models' joint limits, which the inverse kinematics keeps to.
    const rpr::Vector3d from = scheme == 3 ? rpr::Vector3d(0.2, 0.6, 0.9) : rpr::Vector3d(0.3, 0.5, 0.6);
    const rpr::Vector3d to = scheme == 3 ? rpr::Vector3d(-0.5, 0.4, 1.0) : rpr::Vector3d(-0.4, 0.6, 0.7);
    auto arg = [](const rpr::Vector3d& v) {
      return rpr_tool::format_g(v(0)) + "," + rpr_tool::format_g(v(1)) + "," + rpr_tool::format_g(v(2));
    };
    RunResult r;
    expect_success(dir,
                   "trajectory --scheme " + std::to_string(scheme) + " --from-xyz " + arg(from) + " --to-xyz " +
                       arg(to) + " --profile trapezoidal --duration 2 --out xyz.csv",
                   &r);
    CHECK(r.out.find("gripper from") != std::string::npos);
    const rpr_tool::Trajectory traj = rpr_tool::read_trajectory_csv((dir / "xyz.csv").string());
    rpr::with_model(scheme, rpr::builtin_model(scheme).parameters, [&](const auto& model) {
      CHECK((rpr::gripper_position(model, traj.q.front()) - from).norm() < 1e-12);
      CHECK((rpr::gripper_position(model, traj.q.back()) - to).norm() < 1e-12);
      return 0;
    });
    CHECK(traj.t.back() == 2.0);
  }
  // A joint start and a gripper target.
  expect_success(dir, "trajectory --scheme 2 --from 0,0.3,0 --to-xyz 0.2,0.5,0.3 --duration 1 --out mixed.csv");
  // A target that only a solution outside the joint limits reaches: refused, naming the joints.
  expect_failure(dir, "trajectory --scheme 2 --from 0,0.3,0 --to-xyz 0.2,0.6,0.9 --duration 1 --out outside.csv", 1,
                 "--to-xyz: (0.2, 0.6, 0.9) is reached only outside the model's joint limits: ", true);
}

TEST_CASE("cli: a bad model file - exit 1 - one line naming file and field - no output", "[tool][cli]") {
  const fs::path dir = rpr_tool_test::work_dir("cli_bad_model");
  write_file(dir / "traj.csv", "t,q1,q2,q3\n0,0,0.3,0\n1,0.5,0.4,0.2\n");
  struct Case {
    std::string text;
    std::string message;  // after "model.json: "
  };
  auto with = [](const std::function<void(json&)>& f) {
    json j = builtin_json(1);
    f(j);
    return j.dump(2);
  };
  const std::vector<Case> cases = {
      {"{\"scheme\": 1,\n \"lengths\": [1, 1, 1]\n",
       "invalid JSON: parse error at line 3, column 1: syntax error "
       "while parsing object - unexpected end of input; expected '}'"},
      {"",
       "invalid JSON: parse error at line 1, column 1: syntax error while parsing value - unexpected end of input; "
       "expected '[', '{', or a literal"},
      {with([](json& j) { j["payload"]["mas"] = 1; }), "payload.mas: unknown key (payload has mass, com, inertia)"},
      {with([](json& j) { j["links"][1]["mass"] = "heavy"; }),
       "links[1].mass: must be a number (got a string (\"heavy\"))"},
      {with([](json& j) {
         j["links"][2]["com"] = {0, 0};
       }),
       "links[2].com: must be an array of 3 numbers (got an array of 2 elements)"},
      {with([](json& j) { j["links"][1]["mass"] = -1; }), "links[1].mass: must be > 0 (got -1)"},
      {with([](json& j) { j["links"][0]["inertia"] = {1, 1, 3, 0, 0, 0}; }),
       "links[0].inertia: principal moments violate the triangle inequality (1 + 1 < 3)"},
      {with([](json& j) { j["drives"][1]["gear_ratio"] = 0; }), "drives[1].gear_ratio: must be non-zero"},
      {"{\"scheme\": 1, \"scheme\": 2}", "scheme: duplicate key"},
  };
  for (const Case& c : cases) {
    write_file(dir / "model.json", c.text);
    expect_failure(dir, "loads --model model.json --trajectory traj.csv --out loads.csv", 1,
                   "model.json: " + c.message);
    expect_failure(dir, "check --model model.json --out checked.json", 1, "model.json: " + c.message);
  }
  expect_failure(dir, "check --model missing.json", 1, "missing.json: cannot open: No such file or directory");
}

TEST_CASE("cli: a bad trajectory CSV - exit 1 - one line naming file and line - no output", "[tool][cli]") {
  const fs::path dir = rpr_tool_test::work_dir("cli_bad_csv");
  const std::string head = "t,q1,q2,q3,dq1,dq2,dq3,ddq1,ddq2,ddq3\n";
  std::string good;
  for (int k = 0; k < 20; ++k) good += csv_line({0.01 * k, 0.1 * k, 0.3, 0, 0, 0, 0, 0, 0, 0});
  struct Case {
    std::string text, message;
  };
  const std::vector<Case> cases = {
      {"t,q1,q2,q3,dq1,dq2,dq3,ddq1,ddq2,dqq3\n" + good,
       "traj.csv:1: header: unknown column 'dqq3' (expected t,q1,q2,q3,dq1,dq2,dq3,ddq1,ddq2,ddq3 or t,q1,q2,q3)"},
      {"t,q1,q3\n0,0,0\n1,1,1\n", "traj.csv:1: header: missing column q2"},
      {head + good + "0.2,0,0,0,0,0,0,0,abc,0\n", "traj.csv:22: column ddq2: not a number ('abc')"},
      {head + good + "0.2,0,0,0,0,0,0,0,1e400,0\n", "traj.csv:22: column ddq2: not a finite number ('1e400')"},
      {head + good + "0.2,0,0,0,0,0,nan,0,0,0\n", "traj.csv:22: column dq3: not a finite number ('nan')"},
      {head + good + "0.2,0,0,0,0,0,0,0,0\n", "traj.csv:22: expected 10 fields, got 9"},
      {head + good + "0.19,0,0,0,0,0,0,0,0,0\n", "traj.csv:22: column t: not increasing (0.19 after 0.19)"},
      {head + good + "0.1,0,0,0,0,0,0,0,0,0\n", "traj.csv:22: column t: not increasing (0.1 after 0.19)"},
      {"", "traj.csv: empty file (expected a header line of column names)"},
      {head, "traj.csv: no data rows after the header"},
  };
  for (const Case& c : cases) {
    write_file(dir / "traj.csv", c.text);
    expect_failure(dir, "loads --scheme 1 --trajectory traj.csv --out loads.csv", 1, c.message);
  }
  expect_failure(dir, "loads --scheme 1 --trajectory nothere.csv --out loads.csv", 1,
                 "nothere.csv: cannot open: No such file or directory");
  expect_failure(dir, "loads --scheme 1 --trajectory traj.csv --out no/such/dir/loads.csv", 1,
                 "traj.csv: no data rows after the header");
  write_file(dir / "traj.csv", head + good);
  expect_failure(dir, "loads --scheme 1 --trajectory traj.csv --out no/such/dir/loads.csv", 1,
                 "no/such/dir/loads.csv: cannot create the output file: No such file or directory");
}

TEST_CASE("cli: nothing non-finite is written - exit 1 - one line naming the sample, the quantity, the input",
          "[tool][cli]") {
  const fs::path dir = rpr_tool_test::work_dir("cli_non_finite");
  const std::string head = "t,q1,q2,q3,dq1,dq2,dq3,ddq1,ddq2,ddq3\n0,0,0.3,0,0,0,0,0,0,0\n";
  // An acceleration of 1e308: the inverse dynamics overflow.
  write_file(dir / "traj.csv", head + "0.01,0,0.3,0,0,0,0,1e308,0,0\n0.02,0,0.3,0,0,0,0,0,0,0\n");
  expect_failure(dir, "loads --scheme 1 --trajectory traj.csv --out loads.csv", 1,
                 "traj.csv:3 (t = 0.01 s): tau1 is not finite (inf): the inverse dynamics overflow with this sample's "
                 "ddq1 = 1e+308 (its largest input)");
  expect_failure(dir, "loads --scheme 1 --trajectory traj.csv", 1, "traj.csv:3 (t = 0.01 s): tau1 is not finite", true);
  // Finite loads whose square overflows in the RMS sum.
  write_file(dir / "traj.csv", head + "0.01,0,0.3,0,0,0,0,1e160,0,0\n");
  expect_failure(dir, "loads --scheme 1 --trajectory traj.csv --out loads.csv", 1,
                 "traj.csv:3 (t = 0.01 s): the integral of motor1^2 dt (for its RMS) overflows (motor1 = ", true);
  // A trajectory whose accelerations overflow within the ranges of the command line.
  expect_failure(dir, "trajectory --from 0,0,0 --to 1e6,0,0 --duration 1e-160 --dt 2.5e-161 --out t.csv", 1,
                 "rpr trajectory: sample 2 (t = 2.5e-161 s): ddq1 is not finite (inf): joint 1 moves 1000000 rad in "
                 "1e-160 s");
  // Out of the command line's ranges: usage errors (exit 2).
  const std::string see = " (see rpr trajectory --help)";
  const std::vector<std::pair<std::string, std::string>> out_of_range = {
      {"--from 0,0.3,0 --to 1e308,0.6,0.8 --duration 1.5",
       "--to: value 1 must have a magnitude of at most 1e6 (got 1e+308)"},
      {"--from 0,0,0 --to 1,1,1 --duration 2e9", "--duration: must be at most 1e9 s (got 2000000000)"},
      {"--from 0,0,0 --to 1,1,1 --duration 10 --dt 1e-9", "--dt: 1e-09 s gives more than 10^9 samples over 10 s"},
  };
  for (const auto& c : out_of_range)
    expect_failure(dir, "trajectory " + c.first + " --out t.csv", 2, "rpr trajectory: " + c.second + see);
}

TEST_CASE("cli: usage errors - exit 2 - one line", "[tool][cli]") {
  const fs::path dir = rpr_tool_test::work_dir("cli_usage");
  write_file(dir / "traj.csv", "t,q1,q2,q3\n0,0,0.3,0\n1,0.5,0.4,0.2\n");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"", "rpr: A subcommand is required (see rpr --help)"},
      {"frobnicate", "rpr: unknown command 'frobnicate' (the commands are: " RPR_COMMANDS ") (see rpr --help)"},
      {"loads --scheme 1", "rpr loads: --trajectory is required (see rpr loads --help)"},
      {"loads --trajectory traj.csv --out loads.csv",
       "rpr loads: --model FILE or --scheme N is required (see rpr loads --help)"},
      {"loads --scheme 4 --trajectory traj.csv",
       "rpr loads: --scheme: Value 4 not in range 1 to 3 (see rpr loads --help)"},
      {"loads --scheme x --trajectory traj.csv",
       "rpr loads: --scheme: Value x not in range 1 to 3 (see rpr loads --help)"},
      {"loads --model m.json --scheme 1 --trajectory traj.csv",
       "rpr loads: --model excludes --scheme (see rpr loads --help)"},
      {"loads --scheme 1 --trajectory traj.csv --bogus",
       "rpr loads: The following argument was not expected: --bogus (see rpr loads --help)"},
      {"trajectory --from 0,0 --to 1,1,1 --duration 1 --out t.csv",
       "rpr trajectory: --from: expected 3 comma-separated numbers, e.g. 0,0.5,0 (got 2 in '0,0') (see rpr trajectory "
       "--help)"},
      {"trajectory --from 0,a,0 --to 1,1,1 --duration 1 --out t.csv",
       "rpr trajectory: --from: value 2: not a number ('a') (see rpr trajectory --help)"},
      {"trajectory --from 0,0,0 --to 1,1,1 --duration -1 --out t.csv",
       "rpr trajectory: --duration: must be a number > 0 (got -1) (see rpr trajectory --help)"},
      {"trajectory --from 0,0,0 --to 1,1,1 --out t.csv",
       "rpr trajectory: --duration or --vmax/--amax: one of them must fix the duration of a quintic (see rpr "
       "trajectory --help)"},
      {"trajectory --from 0,0,0 --to 1,1,1 --duration 1 --profile cubic --out t.csv",
       "rpr trajectory: --profile: cubic not in {quintic,trapezoidal} (see rpr trajectory --help)"},
      {"trajectory --from 0,0,0 --to-xyz 1,1,1 --duration 1 --out t.csv",
       "rpr trajectory: --from-xyz/--to-xyz need the model's lengths: give --model FILE or --scheme N (see rpr "
       "trajectory --help)"},
      {"trajectory --to 1,1,1 --duration 1 --out t.csv",
       "rpr trajectory: give one of --from (joints) or --from-xyz (gripper) (see rpr trajectory --help)"},
      {"trajectory --from 0,0,0 --to 1,1,1 --duration 1 --vmax 1,0,1 --out t.csv",
       "rpr trajectory: --vmax: value 2 must be > 0 (got 0) (see rpr trajectory --help)"},
      {"check", "rpr check: --model FILE or --scheme N is required (see rpr check --help)"},
  };
  for (const auto& c : cases) expect_failure(dir, c.first, 2, c.second);
}

TEST_CASE("cli: impossible requests - exit 1 - no output", "[tool][cli]") {
  const fs::path dir = rpr_tool_test::work_dir("cli_impossible");
  expect_failure(
      dir, "trajectory --scheme 3 --from 0,0.5,0 --to-xyz 0,0.5,3 --duration 1 --out t.csv", 1,
      "--to-xyz: (0, 0.5, 3) is out of reach: its height 3 m must lie in [l1 - l3, l1 + l3] = [0.45, 1.15] m");
  expect_failure(dir, "trajectory --from 0,0,0 --to 2,0,0 --duration 1 --vmax 1,1,1 --out t.csv", 1,
                 "--duration 1 s is too short for joint 1 (2 rad) within --vmax/--amax: it needs at least 3.75 s");
  expect_failure(dir, "trajectory --from 0,0,0 --to 0,0,0 --vmax 1,1,1 --out t.csv", 1,
                 "the start and the target are the same: give --duration for a motion at rest");
}

TEST_CASE("cli: check - limits, ratings, the holding check, the ignored lengths, the ranges", "[tool][cli]") {
  const fs::path dir = rpr_tool_test::work_dir("cli_check_sizing");
  RunResult r;
  expect_success(dir, "check --scheme 1", &r);
  const json doc = json::parse(r.out);
  const json& m = doc["model"];
  CHECK(m["limits"][1]["position"] == json::array({0.05, 0.8}));
  CHECK(m["drives"][0]["motor"]["rated_torque"] == 0.8);
  CHECK(m["drives"][2]["gearbox"]["peak_torque"] == 54.0);
  const json& d = doc["derived"];
  CHECK(d["ignored_lengths"] == json::array({"l1"}));
  // The slide holds the weight above it: (m2 + m3 + payload) g / (n eta), against the rated torque.
  const rpr::Parametersd p = rpr::builtin_model(1).parameters;
  const double hold = (p.links[1].mass + p.links[2].mass + p.payload.mass) * 9.81;
  const json& h = d["holding"][1];
  CHECK(h["drive"] == 2);
  CHECK(h["joint_torque"].get<double>() == Approx(hold));
  CHECK(h["motor_torque"].get<double>() == Approx(hold / (p.drives[1].gear_ratio * p.drives[1].efficiency)));
  CHECK(h["rated_torque"] == *p.drives[1].motor.rated_torque);
  CHECK(h["ok"] == true);
  expect_success(dir, "check --scheme 3", &r);
  CHECK(json::parse(r.out)["derived"]["ignored_lengths"] == json::array({"l2"}));
  // The ranges, and usage errors around them.
  expect_success(dir, "check --ranges", &r);
  CHECK(r.out.find("drives[j].gear_ratio: non-zero, magnitude [0.001, 100000] (a gear ratio)") != std::string::npos);
  CHECK(r.out.find("drives[j].efficiency: > 0, [0.01, 1] (a transmission efficiency)") != std::string::npos);
  expect_failure(dir, "check --ranges --scheme 1", 2,
                 "rpr check: --ranges takes no model and no --out (see rpr check --help)");
  // A holding torque above the rated torque fails the check (and is still printed).
  json j = builtin_json(1);
  j["drives"][1]["motor"]["rated_torque"] = 0.1;
  j["drives"][1]["motor"]["peak_torque"] = 0.5;
  write_file(dir / "weak.json", j.dump());
  expect_success(dir, "check --model weak.json", &r);
  CHECK(json::parse(r.out)["derived"]["holding"][1]["ok"] == false);
}

TEST_CASE("cli: the model file round-trips through check --out - every new key", "[tool][cli]") {
  const fs::path dir = rpr_tool_test::work_dir("cli_round_trip_keys");
  json j = builtin_json(2);
  j["limits"] = json::parse(R"([{"position": [-3.0, 3.0], "velocity": 2.5, "acceleration": 12.0},
                                {"position": [null, 0.7]}, {"velocity": 4}])");
  j["drives"][0] = json::parse(R"({"gear_ratio": 100, "rotor_inertia": 3e-5, "viscous": 1e-5, "coulomb": 0.01,
      "efficiency": 0.9,
      "motor": {"rated_torque": 0.32, "peak_torque": 0.95, "max_speed": 630, "torque_constant": 0.052,
                "resistance": 1.1, "supply_voltage": 48, "thermal_resistance": 2.5, "thermal_time_constant": 900,
                "max_temperature": 120, "ambient_temperature": 30, "mass": 0.48},
      "gearbox": {"rated_torque": 25, "peak_torque": 60, "max_input_speed": 700, "mass": 0.52},
      "mount": {"link": 1, "position": [0.01, -0.02, 0.03]}})");
  write_file(dir / "in.json", j.dump(2));
  RunResult r;
  expect_success(dir, "check --model in.json --out out.json", &r);
  const json out = json::parse(rpr_tool_test::read_file(dir / "out.json"));
  CHECK(out["limits"] == j["limits"]);
  CHECK(out["drives"][0]["motor"] == j["drives"][0]["motor"]);
  CHECK(out["drives"][0]["gearbox"] == j["drives"][0]["gearbox"]);
  CHECK(out["drives"][0]["mount"] == j["drives"][0]["mount"]);
  CHECK(out["drives"][0]["efficiency"] == 0.9);
  RunResult again;
  expect_success(dir, "check --model out.json --out out2.json", &again);
  CHECK(again.out == r.out);
  CHECK(rpr_tool_test::read_file(dir / "out2.json") == rpr_tool_test::read_file(dir / "out.json"));
}

TEST_CASE("cli: a bad value of every new model key - exit 1 - the field named, loads included", "[tool][cli]") {
  const fs::path dir = rpr_tool_test::work_dir("cli_bad_new_keys");
  write_file(dir / "traj.csv", "t,q1,q2,q3\n0,0,0.3,0\n1,0.5,0.4,0.2\n");
  auto with = [](const std::function<void(json&)>& f) {
    json j = builtin_json(1);
    f(j);
    return j.dump(2);
  };
  const std::vector<std::pair<std::string, std::string>> cases = {
      // A gear ratio no datasheet has: it would give infinite motor torques.
      {with([](json& j) { j["drives"][0]["gear_ratio"] = -1e-300; }),
       "drives[0].gear_ratio: must have a magnitude in [0.001, 100000], the physical range of a gear ratio (got "
       "-1e-300)"},
      {with([](json& j) { j["links"][1]["mass"] = 1e30; }),
       "links[1].mass: must be in [1e-06, 10000] kg, the physical range of a link's mass (got 1e+30)"},
      {with([](json& j) { j["drives"][2]["efficiency"] = 0; }), "drives[2].efficiency: must be > 0 (got 0)"},
      {with([](json& j) { j["drives"][0]["motor"]["rated_torque"] = -1; }),
       "drives[0].motor.rated_torque: must be > 0 (got -1)"},
      {with([](json& j) { j["drives"][0]["motor"]["thermal_time_constant"] = "long"; }),
       "drives[0].motor.thermal_time_constant: must be a number (got a string (\"long\"))"},
      {with([](json& j) { j["drives"][2]["gearbox"]["max_input_speed"] = 0; }),
       "drives[2].gearbox.max_input_speed: must be > 0 (got 0)"},
      {with([](json& j) { j["drives"][2]["gearbox"]["torque"] = 1; }),
       "drives[2].gearbox.torque: unknown key (drives[2].gearbox has rated_torque, peak_torque, max_input_speed, "
       "mass)"},
      {with([](json& j) {
         j["limits"][1]["position"] = {0.8, 0.05};
       }),
       "limits[1].position: lower must be < upper (got [0.8, 0.05])"},
      {with([](json& j) { j["limits"][0]["velocity"] = -2; }), "limits[0].velocity: must be > 0 (got -2)"},
      {with([](json& j) { j["limits"][2]["acceleration"] = 1e300; }),
       "limits[2].acceleration: must be in [1e-09, 1e+07] rad/s^2 or m/s^2, the physical range of an acceleration "
       "limit (got 1e+300)"},
  };
  for (const auto& c : cases) {
    write_file(dir / "model.json", c.first);
    expect_failure(dir, "loads --model model.json --trajectory traj.csv --out loads.csv", 1, "model.json: " + c.second);
    expect_failure(dir, "check --model model.json --out checked.json", 1, "model.json: " + c.second);
  }
}

TEST_CASE("cli: loads - the drive checks by hand, the verdict, --summary, --require-fit, --dwell", "[tool][cli]") {
  const fs::path dir = rpr_tool_test::work_dir("cli_loads_checks");
  // The minimal model (scheme 2) held at rest: the slide carries links 2 and 3, tau2 = (5 + 2) g, and its motor,
  // holding (the motor drives the load), gives M_D = tau2 / (n eta) = 68.67 / 80.
  json j = json::parse(rpr_tool_test::read_file(rpr_tool_test::data_file("model_minimal.json")));
  j["drives"] = json::parse(R"([{}, {"gear_ratio": 100, "efficiency": 0.8,
      "motor": {"rated_torque": 0.5, "peak_torque": 1.0, "torque_constant": 0.1, "resistance": 1.0}}, {}])");
  write_file(dir / "model.json", j.dump());
  std::string traj = "t,q1,q2,q3,dq1,dq2,dq3,ddq1,ddq2,ddq3\n";
  for (int k = 0; k <= 4; ++k) traj += csv_line({0.5 * k, 0, 0.3, 0, 0, 0, 0, 0, 0, 0});
  write_file(dir / "rest.csv", traj);
  const double tau2 = 7.0 * 9.81, m = tau2 / 80.0, current = m / 0.1, copper = 1.0 * current * current;
  {
    const rpr::ModelDescription model = rpr::read_model_file((dir / "model.json").string());
    REQUIRE(rpr::with_model(2, model.parameters, [](const auto& mo) {
              return rpr::gravity_torque(mo, rpr::Vector3d(0, 0.3, 0))(1);
            }) == Approx(tau2).epsilon(1e-14));
  }
  RunResult r;
  expect_success(dir, "loads --model model.json --trajectory rest.csv --out loads.csv --summary summary.json", &r);
  CHECK(r.out.find("drive checks over the cycle of 2 s (margin = (limit - value) / limit):") != std::string::npos);
  CHECK(r.out.find("\ndoes not fit: drive 2 rms_torque 171.6") != std::string::npos);
  CHECK(r.out.find("\nfits\n") == std::string::npos);
  // The loads CSV has the motor torque through the efficiency.
  const rpr_tool::CsvTable loads = rpr_tool::read_csv((dir / "loads.csv").string());
  CHECK(loads.rows[2][static_cast<std::size_t>(loads.column("motor2"))] == Approx(m).epsilon(1e-14));
  const json summary = json::parse(rpr_tool_test::read_file(dir / "summary.json"));
  CHECK(summary["fits"] == false);
  REQUIRE(summary["drives"].size() == 3);
  CHECK(summary["drives"][0]["checks"].empty());
  const json& f = summary["drives"][1]["figures"];
  CHECK(f["peak_torque"].get<double>() == Approx(m).epsilon(1e-14));
  CHECK(f["rms_torque"].get<double>() == Approx(m).epsilon(1e-14));
  CHECK(f["rms_current"].get<double>() == Approx(current).epsilon(1e-14));
  CHECK(f["peak_voltage"].get<double>() == Approx(1.0 * current).epsilon(1e-14));
  CHECK(f["copper_loss_energy"].get<double>() == Approx(2.0 * copper).epsilon(1e-14));
  CHECK(f["regenerated_energy"] == 0.0);
  const json& c = summary["drives"][1]["checks"];
  REQUIRE(c.size() == 2);
  CHECK(c[0]["name"] == "peak_torque");
  CHECK(c[0]["value"].get<double>() == Approx(m).epsilon(1e-14));
  CHECK(c[0]["limit"] == 1.0);
  CHECK(c[0]["margin"].get<double>() == Approx(1.0 - m).epsilon(1e-13));
  CHECK(c[0]["ok"] == true);
  CHECK(c[1]["name"] == "rms_torque");
  CHECK(c[1]["margin"].get<double>() == Approx((0.5 - m) / 0.5).epsilon(1e-13));
  CHECK(c[1]["ok"] == false);
  // --require-fit: exit 4, and the outputs are still written.
  fs::remove(dir / "summary.json");
  const RunResult failed =
      run_rpr(dir, "loads --model model.json --trajectory rest.csv --summary summary.json --require-fit");
  CHECK(failed.exit_code == 4);
  CHECK(failed.err.empty());
  CHECK(fs::exists(dir / "summary.json"));
  // --dwell: 2 s more at rest; the copper loss per cycle doubles, the RMS does not change.
  expect_success(dir, "loads --model model.json --trajectory rest.csv --dwell 2 --summary dwell.json", &r);
  CHECK(r.out.find("drive checks over the cycle of 4 s, 2 s of it at rest") != std::string::npos);
  const json dwell = json::parse(rpr_tool_test::read_file(dir / "dwell.json"));
  CHECK(dwell["duration"] == 4.0);
  CHECK(dwell["drives"][1]["figures"]["copper_loss_energy"].get<double>() == Approx(4.0 * copper).epsilon(1e-14));
  CHECK(dwell["drives"][1]["figures"]["rms_torque"].get<double>() == Approx(m).epsilon(1e-14));
  // Thermal ratings: a second pass over the file; at a constant loss the steady cycle is at T_amb + R_th P.
  j["drives"][1]["motor"]["rated_torque"] = 0.9;
  j["drives"][1]["motor"]["thermal_resistance"] = 2.0;
  j["drives"][1]["motor"]["thermal_time_constant"] = 100.0;
  j["drives"][1]["motor"]["max_temperature"] = 120.0;
  write_file(dir / "model.json", j.dump());
  expect_success(dir, "loads --model model.json --trajectory rest.csv --summary hot.json", &r);
  const json hot = json::parse(rpr_tool_test::read_file(dir / "hot.json"));
  const json& hc = hot["drives"][1]["checks"];
  REQUIRE(hc.size() == 3);
  CHECK(hc[2]["name"] == "winding_temperature");
  CHECK(hc[2]["value"].get<double>() == Approx(25.0 + 2.0 * copper).epsilon(1e-12));
  CHECK(hc[2]["ok"] == false);
  CHECK(r.out.find("\ndoes not fit: drive 2 winding_temperature ") != std::string::npos);
  // Everything within the ratings: "fits", exit 0 with --require-fit.
  j["drives"][1]["motor"]["thermal_resistance"] = 0.5;
  write_file(dir / "model.json", j.dump());
  expect_success(dir, "loads --model model.json --trajectory rest.csv --require-fit", &r);
  CHECK(r.out.find("\nfits\n") != std::string::npos);
  // Without ratings or limits: no checks table, and it says that nothing was checked.
  const std::string minimal = "'" + rpr_tool_test::data_file("model_minimal.json").string() + "'";
  expect_success(dir, "loads --model " + minimal + " --trajectory rest.csv", &r);
  CHECK(r.out.find("drive checks") == std::string::npos);
  CHECK(r.out.find("\nno ratings or limits: nothing checked\n") != std::string::npos);
  CHECK(r.out.find("\nfits\n") == std::string::npos);
  // --require-fit cannot be met by nothing: exit 6, one line on stderr, the outputs written.
  {
    const RunResult none =
        run_rpr(dir, "loads --model " + minimal + " --trajectory rest.csv --out none.csv --require-fit");
    CHECK(none.exit_code == 6);
    CHECK(none.err_lines() ==
          std::vector<std::string>{"rpr loads: --require-fit: the model has no ratings or limits: nothing checked"});
    CHECK(fs::exists(dir / "none.csv"));
  }
  // The README's main job: the built-in arm's drives are checked.
  expect_success(dir, "trajectory --scheme 1 --from 0,0.3,0 --to 1.5,0.6,0.8 --duration 1.5 --out traj.csv");
  expect_success(dir, "loads --scheme 1 --trajectory traj.csv", &r);
  CHECK(r.out.find("drive checks over the cycle of 1.5 s") != std::string::npos);
  CHECK((r.out.find("\nfits\n") != std::string::npos || r.out.find("\ndoes not fit: ") != std::string::npos));
  // A position so far outside its range that the check's percentage overflows: exit 1, nothing written.
  write_file(dir / "far.csv",
             "t,q1,q2,q3,dq1,dq2,dq3,ddq1,ddq2,ddq3\n0,1e308,0.3,0,0,0,0,0,0,0\n1,1e308,0.3,0,0,0,0,0,0,0\n");
  expect_failure(dir, "loads --scheme 1 --trajectory far.csv --out far_loads.csv", 1,
                 "far.csv: drive 1 position: the value 1e+308 is too far beyond its limit 2.9 for a percentage");
  // Usage errors.
  expect_failure(dir, "loads --model model.json --trajectory rest.csv --dwell -1", 2,
                 "rpr loads: --dwell: must lie in [0, 1000000000] (got -1) (see rpr loads --help)");
}

TEST_CASE("cli: trajectory against the model's joint limits - a warning per joint, or --within-limits refuses",
          "[tool][cli]") {
  const fs::path dir = rpr_tool_test::work_dir("cli_trajectory_limits");
  // The built-in arm's slide: 1 m/s and 6 m/s^2. A quintic over 0.5 m in 0.5 s peaks at 15 D / (8 T) = 1.875 m/s and
  // 10 D / (sqrt 3 T^2) = 11.547 m/s^2.
  const RunResult r = run_rpr(dir, "trajectory --scheme 1 --from 0,0.1,0 --to 0,0.6,0 --duration 0.5 --out fast.csv");
  CHECK(r.exit_code == 0);
  CHECK(r.err_lines() ==
        std::vector<std::string>{
            "rpr trajectory: warning: joint 2 reaches 1.875 m/s, 1.875 times its velocity limit 1 m/s "
            "(limits[1].velocity)",
            "rpr trajectory: warning: joint 2 reaches 11.547005383792516 m/s^2, 1.9245008972987527 times its "
            "acceleration limit 6 m/s^2 (limits[1].acceleration)"});
  CHECK(fs::exists(dir / "fast.csv"));
  expect_failure(dir, "trajectory --scheme 1 --from 0,0.1,0 --to 0,0.6,0 --duration 0.5 --within-limits --out f2.csv",
                 1,
                 "rpr trajectory: --within-limits: joint 2 reaches 1.875 m/s, 1.875 times its velocity limit 1 m/s "
                 "(limits[1].velocity) (and 1 more)");
  // Slow enough: no warning; outside the position range: one.
  expect_success(dir, "trajectory --scheme 1 --from 0,0.1,0 --to 0,0.6,0 --duration 2 --within-limits --out ok.csv");
  const RunResult low = run_rpr(dir, "trajectory --scheme 1 --from 0,0.3,0 --to 0,0.01,0 --duration 2 --out low.csv");
  CHECK(low.err_lines() ==
        std::vector<std::string>{"rpr trajectory: warning: joint 2 moves over [0.01, 0.3] m, outside its position "
                                 "range [0.05, 0.8] (limits[1].position)"});
  // Without a model there are no limits to keep.
  expect_failure(dir, "trajectory --from 0,0.1,0 --to 0,0.6,0 --duration 2 --within-limits --out x.csv", 2,
                 "rpr trajectory: --within-limits needs --model FILE or --scheme N (see rpr trajectory --help)");
}

TEST_CASE("cli: trajectory --fastest - the analytic shortest quintic for a velocity limit, and its errors",
          "[tool][cli]") {
  const fs::path dir = rpr_tool_test::work_dir("cli_fastest");
  // The minimal model (no ratings) with a speed limit on joint 1 only: the shortest quintic over D is
  // T = 15 D / (8 v), where its peak speed 15 D / (8 T) reaches v.
  json j = json::parse(rpr_tool_test::read_file(rpr_tool_test::data_file("model_minimal.json")));
  const double v = 2.0, D = 1.5;
  j["limits"] = json::parse(R"([{"velocity": 2.0}, {}, {}])");
  write_file(dir / "model.json", j.dump());
  RunResult r;
  expect_success(dir, "trajectory --model model.json --from 0,0,0 --to 1.5,0,0 --fastest --dt 0.001 --out fast.csv",
                 &r);
  const rpr_tool::Trajectory traj = rpr_tool::read_trajectory_csv((dir / "fast.csv").string());
  const double T = 15.0 * D / (8.0 * v);
  CHECK(traj.t.back() == Approx(T).epsilon(1e-3));
  CHECK(traj.t.back() >= T * (1 - 1e-9));  // the duration found passes
  CHECK(r.out.find("limited by drive 1 velocity") != std::string::npos);
  double peak = 0;
  for (const rpr::Vector3d& qd : traj.qd) peak = std::max(peak, std::abs(qd(0)));
  CHECK(peak <= v);
  CHECK(peak == Approx(v).epsilon(1e-3));
  // An acceleration limit as well, tighter: T = sqrt(10 D / (sqrt(3) a)).
  j["limits"] = json::parse(R"([{"velocity": 2.0, "acceleration": 1.0}, {}, {}])");
  write_file(dir / "model.json", j.dump());
  expect_success(dir, "trajectory --model model.json --from 0,0,0 --to 1.5,0,0 --fastest --dt 0.001 --out fast.csv",
                 &r);
  CHECK(rpr_tool::read_trajectory_csv((dir / "fast.csv").string()).t.back() ==
        Approx(std::sqrt(10.0 * D / (std::sqrt(3.0) * 1.0))).epsilon(1e-3));
  CHECK(r.out.find("limited by drive 1 acceleration") != std::string::npos);
  // --vmax tighter than the model's limits: it sets the duration.
  expect_success(dir, "trajectory --model model.json --from 0,0,0 --to 1.5,0,0 --fastest --vmax 0.5,1,1 --out f.csv",
                 &r);
  CHECK(r.out.find("limited by --vmax/--amax") != std::string::npos);
  CHECK(rpr_tool::read_trajectory_csv((dir / "f.csv").string()).t.back() == Approx(15.0 * D / (8.0 * 0.5)));
  // The built-in arm: its checks pass at the duration found, and the limiting check is named.
  expect_success(dir, "trajectory --scheme 1 --from 0,0.3,0 --to 1.5,0.6,0.8 --fastest --out b.csv", &r);
  CHECK(r.out.find("fastest: ") != std::string::npos);
  CHECK(r.out.find("limited by drive ") != std::string::npos);
  // Errors: a slide that cannot hold its weight fails however slow; a target outside the range; no model; no
  // limits at all; --duration with --fastest.
  json weak = builtin_json(1);
  weak["drives"][1]["motor"]["rated_torque"] = 0.05;
  weak["drives"][1]["motor"]["peak_torque"] = 0.5;
  write_file(dir / "weak.json", weak.dump());
  expect_failure(dir, "trajectory --model weak.json --from 0,0.3,0 --to 0.5,0.4,0 --fastest --out x.csv", 1,
                 "--fastest: even a motion of ", true);
  const RunResult failed =
      run_rpr(dir, "trajectory --model weak.json --from 0,0.3,0 --to 0.5,0.4,0 --fastest --out x.csv");
  CHECK(failed.err.find("does not fit the drives: drive 2 rms_torque ") != std::string::npos);
  expect_failure(dir, "trajectory --scheme 1 --from 0,0.3,0 --to 0.5,0.95,0 --fastest --out x.csv", 1,
                 "--fastest: even a motion of ", true);
  const RunResult outside = run_rpr(dir, "trajectory --scheme 1 --from 0,0.3,0 --to 0.5,0.95,0 --fastest --out x.csv");
  CHECK(outside.err.find("drive 2 position ") != std::string::npos);
  expect_failure(dir, "trajectory --from 0,0,0 --to 1,0,0 --fastest --out x.csv", 2,
                 "rpr trajectory: --fastest needs the model's drives: give --model FILE or --scheme N (see rpr "
                 "trajectory --help)");
  expect_failure(dir, "trajectory --scheme 1 --from 0,0.3,0 --to 1,0.3,0 --fastest --duration 1 --out x.csv", 2,
                 "rpr trajectory: --duration and --fastest exclude each other (see rpr trajectory --help)");
  expect_failure(dir, "trajectory --from 0,0,0 --to 1,0,0 --duration 1 --dwell 2 --out x.csv", 2,
                 "rpr trajectory: --dwell goes with --fastest (see rpr trajectory --help)");
  expect_failure(dir,
                 "trajectory --model '" + rpr_tool_test::data_file("model_minimal.json").string() +
                     "' --from 0,0,0 --to 1,0,0 --fastest --out x.csv",
                 1,
                 "--fastest: every check passes however short the motion: the model has no ratings or limits that "
                 "bound its duration (give drives[j].motor ratings or limits[j])");
}

#ifdef RPR_TOOL_HAS_SIMULATE

namespace {

/// A model file in \p dir: the built-in model of \p scheme, without friction if \p frictionless.
std::string write_model(const fs::path& dir, int scheme, bool frictionless) {
  json j = builtin_json(scheme);
  if (frictionless)
    for (auto& d : j["drives"]) d["viscous"] = d["coulomb"] = 0.0;
  // The simulator's transmissions are lossless: loads' motor torques reproduce the motion only with efficiency 1.
  for (auto& d : j["drives"]) d["efficiency"] = 1.0;
  const std::string name = "model" + std::to_string(scheme) + (frictionless ? "_frictionless" : "") + ".json";
  write_file(dir / name, j.dump(2));
  return name;
}

/// Largest |q_sim(t) - q_traj(t)| over the rows of \p sim (times that are samples of \p traj).
double max_position_error(const rpr_tool::CsvTable& sim, const rpr_tool::Trajectory& traj) {
  double e = 0;
  for (const auto& row : sim.rows) {
    const auto it = std::lower_bound(traj.t.begin(), traj.t.end(), row[0] - 1e-12);
    REQUIRE(it != traj.t.end());
    REQUIRE(std::abs(*it - row[0]) < 1e-12);
    const rpr::Vector3d& q = traj.q[static_cast<std::size_t>(it - traj.t.begin())];
    for (int j = 0; j < 3; ++j) e = std::max(e, std::abs(row[1 + static_cast<std::size_t>(j)] - q(j)));
  }
  return e;
}

}  // namespace

TEST_CASE("cli: simulate - free fall of the slide and constant torques", "[tool][cli][simulate]") {
  const fs::path dir = rpr_tool_test::work_dir("cli_simulate_basic");
  // Scheme 2 without drives: the vertical slide falls freely, links 1 and 3 stay (gravity has no torque on them).
  const std::string minimal = "--model '" + rpr_tool_test::data_file("model_minimal.json").string() + "'";
  RunResult r;
  expect_success(dir, "simulate " + minimal + " --duration 0.5 --out sim.csv", &r);
  const rpr_tool::CsvTable sim = rpr_tool::read_csv((dir / "sim.csv").string());
  CHECK(sim.header ==
        std::vector<std::string>{"t", "q1", "q2", "q3", "dq1", "dq2", "dq3", "motor1", "motor2", "motor3"});
  REQUIRE(sim.rows.size() == 51);
  for (std::size_t k = 0; k < sim.rows.size(); ++k) {
    const double t = 0.01 * static_cast<double>(k);
    CHECK(sim.rows[k][0] == Approx(t).margin(1e-12));
    CHECK(sim.rows[k][2] == Approx(-9.81 * t * t / 2).margin(1e-7));
    CHECK(sim.rows[k][5] == Approx(-9.81 * t).margin(1e-7));
    CHECK(std::abs(sim.rows[k][1]) < 1e-9);
    CHECK(std::abs(sim.rows[k][3]) < 1e-9);
    CHECK(sim.rows[k][7] == 0);
  }
  CHECK(sim.rows.back()[0] == 0.5);
  // The same fall with each adaptive Runge-Kutta method: its rows from the dense output, on the analytic parabola.
  for (const char* integrator : {"dopri5", "dop853"}) {
    INFO(integrator);
    expect_success(dir, "simulate " + minimal + " --duration 0.5 --integrator " + integrator + " --out rk.csv");
    const rpr_tool::CsvTable rk = rpr_tool::read_csv((dir / "rk.csv").string());
    REQUIRE(rk.rows.size() == 51);
    for (std::size_t k = 0; k < rk.rows.size(); ++k) {
      const double t = 0.01 * static_cast<double>(k);
      CHECK(rk.rows[k][0] == Approx(t).margin(1e-12));
      CHECK(rk.rows[k][2] == Approx(-9.81 * t * t / 2).margin(1e-7));
      CHECK(rk.rows[k][5] == Approx(-9.81 * t).margin(1e-7));
    }
  }
  // Constant torques are applied as given; --dt-out sets the rows.
  expect_success(dir,
                 "simulate --scheme 1 --q0 0,0.4,0 --torque 0.1,0.06,-0.01 --duration 0.2 --dt-out 0.05 --out c.csv");
  const rpr_tool::CsvTable c = rpr_tool::read_csv((dir / "c.csv").string());
  REQUIRE(c.rows.size() == 5);
  for (const auto& row : c.rows) {
    CHECK(row[7] == 0.1);
    CHECK(row[8] == 0.06);
    CHECK(row[9] == -0.01);
  }
  CHECK(c.rows[0][2] == 0.4);
  CHECK(c.rows.back()[4] > 0);  // joint 1 accelerates in the direction of its torque
}

TEST_CASE("cli: round trip - trajectory then loads then open-loop simulate reproduces the motion",
          "[tool][cli][simulate]") {
  const fs::path dir = rpr_tool_test::work_dir("cli_round_trip");
  for (int scheme = 1; scheme <= rpr::kSchemeCount; ++scheme) {
    for (bool frictionless : {true, false}) {
      INFO("scheme " << scheme << (frictionless ? " without friction" : " with friction (smooth sign)"));
      const std::string model = write_model(dir, scheme, frictionless);
      const std::string from = scheme == 3 ? "0,0.5,0" : "0,0.4,0", to = scheme == 3 ? "0.8,0.6,0.4" : "0.8,0.5,0.4";
      expect_success(dir, "trajectory --from " + from + " --to " + to + " --duration 1 --dt 0.001 --out traj.csv");
      // With friction, loads takes the simulation's smooth sign, so that the two models agree near rest too.
      expect_success(dir, "loads --model " + model + " --trajectory traj.csv --out loads.csv" +
                              (frictionless ? "" : " --friction smooth"));
      expect_success(dir, "simulate --model " + model + " --q0 " + from +
                              " --motor-csv loads.csv --rtol 1e-10 --atol 1e-12 --dt-out 0.01 --out sim.csv");
      const rpr_tool::CsvTable sim = rpr_tool::read_csv((dir / "sim.csv").string());
      const rpr_tool::Trajectory traj = rpr_tool::read_trajectory_csv((dir / "traj.csv").string());
      CHECK(sim.rows.size() == 101);
      CHECK(sim.rows.back()[0] == 1.0);  // the duration defaults to the motor CSV's last time
      CHECK(max_position_error(sim, traj) < 1e-4);
      if (frictionless) {  // an explicit adaptive method on the same non-stiff problem
        expect_success(dir, "simulate --model " + model + " --q0 " + from +
                                " --motor-csv loads.csv --integrator dop853 --rtol 1e-10 --atol 1e-12 --dt-out 0.01 "
                                "--out sim853.csv");
        CHECK(max_position_error(rpr_tool::read_csv((dir / "sim853.csv").string()), traj) < 1e-4);
      }
    }
  }
}

TEST_CASE("cli: simulate --track follows a trajectory by computed torque", "[tool][cli][simulate]") {
  const fs::path dir = rpr_tool_test::work_dir("cli_track");
  expect_success(dir,
                 "trajectory --from 0,0.4,0 --to 1,0.6,0.5 --profile trapezoidal --vmax 2,1,2 --amax 4,2,4 "
                 "--dt 0.005 --out traj.csv");
  const rpr_tool::Trajectory traj = rpr_tool::read_trajectory_csv((dir / "traj.csv").string());
  // Starting on the reference (the default): it stays on it.
  expect_success(dir, "simulate --scheme 1 --track traj.csv --dt-out 0.005 --out on.csv");
  CHECK(max_position_error(rpr_tool::read_csv((dir / "on.csv").string()), traj) < 1e-6);
  // Starting off it: the error decays as (1 + 20 t) exp(-20 t) (Kp = 400, Kd = 40) and the arm ends at the target.
  expect_success(dir, "simulate --scheme 1 --track traj.csv --q0 0.05,0.42,-0.05 --duration 2 --out off.csv");
  const rpr_tool::CsvTable off = rpr_tool::read_csv((dir / "off.csv").string());
  CHECK(std::abs(off.rows[0][1] - 0.05) < 1e-15);
  for (int j = 0; j < 3; ++j)
    CHECK(off.rows.back()[1 + static_cast<std::size_t>(j)] == Approx(traj.q.back()(j)).margin(1e-6));
  // Softer gains: still converges.
  expect_success(dir,
                 "simulate --scheme 1 --track traj.csv --q0 0.05,0.42,-0.05 --kp 100,100,100 --kd 20,20,20 "
                 "--duration 3 --out soft.csv");
}

TEST_CASE("cli: simulate --track with the controller's own model and at a control rate", "[tool][cli][simulate]") {
  const fs::path dir = rpr_tool_test::work_dir("cli_track_belief_rate");
  expect_success(dir, "trajectory --scheme 3 --from 0,0.2,0 --to 1,0.5,0.8 --duration 1 --dt 0.001 --out traj.csv");
  const rpr_tool::Trajectory traj = rpr_tool::read_trajectory_csv((dir / "traj.csv").string());
  const std::string exact = write_model(dir, 3, false);
  json wrong = builtin_json(3);
  wrong["payload"]["mass"] = 3.0 * wrong["payload"]["mass"].get<double>() + 0.5;  // the controller's wrong belief
  write_file(dir / "wrong_payload.json", wrong.dump(2));
  const auto error_of = [&](const std::string& file) {
    return max_position_error(rpr_tool::read_csv((dir / file).string()), traj);
  };

  // The controller's model equal to the plant's: the same run, to the byte.
  expect_success(dir, "simulate --model " + exact + " --track traj.csv --out plant.csv");
  expect_success(dir,
                 "simulate --model " + exact + " --track traj.csv --controller-model " + exact + " --out belief.csv");
  CHECK(rpr_tool_test::read_file(dir / "plant.csv") == rpr_tool_test::read_file(dir / "belief.csv"));
  CHECK(error_of("plant.csv") < 1e-8);
  // A wrong payload in the controller's model: a tracking error that the feedback bounds.
  expect_success(dir, "simulate --model " + exact + " --track traj.csv --controller-model wrong_payload.json " +
                          "--out wrong.csv");
  CHECK(error_of("wrong.csv") > 1e-3);
  CHECK(error_of("wrong.csv") < 0.2);

  // Sampled control: the rows at the control instants of --dt-out, the error of the held torques shrinking with the
  // period toward the continuous controller's.
  double previous = 1;
  for (const char* rate : {"100", "1000", "10000"}) {
    const std::string out = std::string("rate") + rate + ".csv";
    expect_success(dir, "simulate --model " + exact + " --track traj.csv --control-rate " + rate + " --out " + out);
    const rpr_tool::CsvTable table = rpr_tool::read_csv((dir / out).string());
    CHECK(table.rows.size() == 101);
    const double e = error_of(out);
    INFO("rate " << rate << " Hz: error " << e);
    CHECK(e < previous / 3);
    CHECK(e > 10 * error_of("plant.csv"));
    previous = e;
  }
  CHECK(previous < 1e-5);
  // The same sampled control on an explicit integrator: the same motion to the integrators' accuracy.
  expect_success(dir, "simulate --model " + exact +
                          " --track traj.csv --control-rate 1000 --integrator dop853 "
                          "--rtol 1e-10 --out rate1000_dop853.csv");
  const rpr_tool::CsvTable a = rpr_tool::read_csv((dir / "rate1000.csv").string());
  const rpr_tool::CsvTable b = rpr_tool::read_csv((dir / "rate1000_dop853.csv").string());
  REQUIRE(a.rows.size() == b.rows.size());
  for (std::size_t r = 0; r < a.rows.size(); ++r)
    for (std::size_t c = 0; c < 4; ++c) CHECK(std::abs(a.rows[r][c] - b.rows[r][c]) < 1e-6);

  const std::string see = " (see rpr simulate --help)";
  expect_failure(dir, "simulate --scheme 3 --duration 1 --control-rate 100 --out s.csv", 2,
                 "rpr simulate: --control-rate goes with --track" + see);
  expect_failure(dir, "simulate --scheme 3 --duration 1 --controller-model " + exact + " --out s.csv", 2,
                 "rpr simulate: --controller-model goes with --track" + see);
  expect_failure(dir, "simulate --scheme 3 --track traj.csv --control-rate 30 --out s.csv", 2,
                 "rpr simulate: --dt-out (0.01 s) must be a whole number of control periods (1 / 30 Hz)" + see);
  expect_failure(dir, "simulate --scheme 3 --track traj.csv --control-rate 0 --out s.csv", 2,
                 "rpr simulate: --control-rate: must be a number > 0 (got 0)" + see);
  expect_failure(dir, "simulate --scheme 2 --track traj.csv --controller-model " + exact + " --out s.csv", 1,
                 exact + ": scheme 3: the controller's model must be of the plant's scheme 2");
}

TEST_CASE("cli: simulate - bad input and usage errors", "[tool][cli][simulate]") {
  const fs::path dir = rpr_tool_test::work_dir("cli_simulate_errors");
  write_file(dir / "traj.csv", "t,q1,q2,q3\n0,0,0.3,0\n1,0.5,0.4,0.2\n");
  write_file(dir / "motors.csv", "t,motor1,motor2\n0,0,0\n1,0,0\n");
  write_file(dir / "motors_bad.csv", "t,motor1,motor2,motor3\n0,0,0,0\n1,0,x,0\n");
  const std::string see = " (see rpr simulate --help)";
  const std::vector<std::pair<std::string, std::string>> usage = {
      {"simulate --scheme 1 --out s.csv",
       "rpr simulate: --duration is required (it defaults to the file's last time "
       "only with --motor-csv or --track)" +
           see},
      {"simulate --scheme 1 --duration 1", "rpr simulate: --out is required" + see},
      {"simulate --scheme 1 --duration 1 --q0 1,2 --out s.csv",
       "rpr simulate: --q0: expected 3 comma-separated numbers, e.g. 0,0.5,0 (got 2 in '1,2')" + see},
      {"simulate --scheme 1 --duration 0 --out s.csv", "rpr simulate: --duration: must be a number > 0 (got 0)" + see},
      {"simulate --scheme 1 --duration 1 --rtol 0 --out s.csv",
       "rpr simulate: --rtol: must be a number > 0 (got 0)" + see},
      {"simulate --scheme 1 --duration 1 --atol 1,1,1,1,1 --out s.csv",
       "rpr simulate: --atol: expected 1 number, or 6 (q1,q2,q3,dq1,dq2,dq3) (got 5)" + see},
      {"simulate --scheme 1 --duration 1 --torque 1,1,1 --track traj.csv --out s.csv",
       "rpr simulate: give at most one of --torque, --motor-csv and --track" + see},
      {"simulate --scheme 1 --duration 1 --kp 1,1,1 --out s.csv", "rpr simulate: --kp and --kd go with --track" + see},
      {"simulate --scheme 1 --duration 1 --integrator euler --out s.csv",
       "rpr simulate: --integrator: euler not in {cvode_bdf,cvode_adams,dopri5,dop853,rk4,semi_implicit_euler}" + see},
  };
  for (const auto& c : usage) expect_failure(dir, c.first, 2, c.second);
  expect_failure(dir, "simulate --scheme 1 --motor-csv motors.csv --out s.csv", 1,
                 "motors.csv:1: header: missing column motor3 (a motor-torque CSV has columns t,motor1,motor2,motor3, "
                 "as rpr loads writes)");
  expect_failure(dir, "simulate --scheme 1 --motor-csv motors_bad.csv --out s.csv", 1,
                 "motors_bad.csv:3: column motor2: not a number ('x')");
  expect_failure(dir, "simulate --scheme 1 --motor-csv none.csv --out s.csv", 1,
                 "none.csv: cannot open: No such file or directory");
  write_file(dir / "traj.csv", "t,q1,q2,q3\n0,0,0.3,0\n0,0.5,0.4,0.2\n");
  expect_failure(dir, "simulate --scheme 1 --track traj.csv --out s.csv", 1,
                 "traj.csv:3: column t: not increasing (0 after 0)");
  write_file(dir / "model.json", "{\"scheme\": 2}");
  expect_failure(dir, "simulate --model model.json --duration 1 --out s.csv", 1,
                 "model.json: lengths: missing (required)");
  // Numbers on the command line out of their ranges.
  expect_failure(dir, "simulate --scheme 1 --q0 1e7,0,0 --duration 1 --out s.csv", 2,
                 "rpr simulate: --q0: value 1 must have a magnitude of at most 1e6 (got 10000000)" + see);
  expect_failure(dir, "simulate --scheme 1 --torque 1e300,1e300,1e300 --duration 1 --out s.csv", 2,
                 "rpr simulate: --torque: value 1 must have a magnitude of at most 1e6 (got 1e+300)" + see);
  expect_failure(dir, "simulate --scheme 1 --rtol 1e-20 --duration 1 --out s.csv", 2,
                 "rpr simulate: --rtol: must lie in [1e-15, 1] (got 1e-20)" + see);
  expect_failure(dir, "simulate --scheme 1 --duration 1e10 --out s.csv", 2,
                 "rpr simulate: --duration: must be at most 1e9 s (got 10000000000)" + see);
  expect_failure(dir, "simulate --scheme 1 --duration 1e9 --dt-out 0.1 --out s.csv", 2,
                 "rpr simulate: --dt-out: 0.1 s gives more than 10^9 rows over 1000000000 s" + see);
}

TEST_CASE("cli: simulate - a failed run keeps the samples it reached in <out>.partial.csv", "[tool][cli][simulate]") {
  const fs::path dir = rpr_tool_test::work_dir("cli_simulate_partial");
  // Torques that jump to 1e300 N m after t = 0.5 s: the state becomes non-finite in the next step (no end stops:
  // the arm starts at q = 0, below the slide's range).
  write_file(dir / "motors.csv", "t,motor1,motor2,motor3\n0,0,0,0\n0.5,0,0,0\n0.50001,1e300,1e300,1e300\n");
  write_file(dir / "sim.csv", "an older result\n");
  const RunResult r =
      run_rpr(dir, "simulate --scheme 1 --motor-csv motors.csv --integrator rk4 --end-stops none --out sim.csv");
  INFO(r.err);
  CHECK(r.exit_code == 3);
  REQUIRE(r.err_lines().size() == 1);
  const std::string line = r.err_lines()[0];
  CHECK(line.rfind("rpr simulate: simulation failed: RPR_NON_FINITE_STATE: ", 0) == 0);
  const std::string tail = "; the 51 samples up to t = 0.5 s are in sim.partial.csv";
  CHECK(line.size() > tail.size());
  CHECK(line.substr(line.size() - tail.size()) == tail);
  // The file of a complete run is left as it was; the partial one has the samples up to the failure.
  CHECK(rpr_tool_test::read_file(dir / "sim.csv") == "an older result\n");
  auto files = rpr_tool_test::list_dir(dir);
  std::sort(files.begin(), files.end());
  CHECK(files == std::vector<std::string>{"motors.csv", "sim.csv", "sim.partial.csv"});
  const rpr_tool::CsvTable partial = rpr_tool::read_csv((dir / "sim.partial.csv").string());
  REQUIRE(partial.rows.size() == 51);
  CHECK(partial.rows.back()[0] == 0.5);
  // The same run up to t = 0.5 s succeeds and gives the same rows.
  expect_success(
      dir, "simulate --scheme 1 --motor-csv motors.csv --integrator rk4 --end-stops none --duration 0.5 --out sim.csv");
  const rpr_tool::CsvTable full = rpr_tool::read_csv((dir / "sim.csv").string());
  REQUIRE(full.rows.size() == partial.rows.size());
  for (std::size_t k = 0; k < full.rows.size(); ++k) CHECK(full.rows[k] == partial.rows[k]);
}

TEST_CASE("cli: simulate - the model's position limits are end stops", "[tool][cli][simulate]") {
  const fs::path dir = rpr_tool_test::work_dir("cli_end_stops");
  // Scheme 2 without drives: the slide falls freely from 0 onto its stop at -0.1 at t1 = sqrt(2 * 0.1 / g).
  json j = json::parse(rpr_tool_test::read_file(rpr_tool_test::data_file("model_minimal.json")));
  j["limits"] = json::parse(R"([{}, {"position": [-0.1, 1.0]}, {}])");
  write_file(dir / "model.json", j.dump());
  const double t1 = std::sqrt(2 * 0.1 / 9.81);
  RunResult r;
  expect_success(dir, "simulate --model model.json --duration 0.5 --out stop.csv", &r);
  CHECK(r.out.find("end stop: joint 2 hit its lower stop (q2 = -0.1) at t = ") != std::string::npos);
  CHECK(r.out.find("the run stopped at the hit (--end-stops stop)") != std::string::npos);
  const rpr_tool::CsvTable stop = rpr_tool::read_csv((dir / "stop.csv").string());
  CHECK(stop.rows.back()[0] == Approx(t1).epsilon(1e-6));
  CHECK(stop.rows.back()[2] == Approx(-0.1).margin(1e-9));
  // Bounce with e = 0.5: it leaves at half the speed and lands again after t1 more (2 * 0.5 g t1 / g).
  expect_success(dir, "simulate --model model.json --duration 0.3 --end-stops bounce --restitution 0.5 --out b.csv",
                 &r);
  const std::size_t first = r.out.find("end stop: joint 2 hit its lower stop");
  REQUIRE(first != std::string::npos);
  const std::size_t second = r.out.find("end stop: joint 2 hit its lower stop", first + 1);
  REQUIRE(second != std::string::npos);
  auto time_after = [&](std::size_t at) { return std::stod(r.out.substr(r.out.find("at t = ", at) + 7)); };
  CHECK(time_after(first) == Approx(t1).epsilon(1e-6));
  CHECK(time_after(second) == Approx(2 * t1).epsilon(1e-5));
  CHECK(rpr_tool::read_csv((dir / "b.csv").string()).rows.back()[0] == 0.3);
  // none: it falls through.
  expect_success(dir, "simulate --model model.json --duration 0.5 --end-stops none --out none.csv", &r);
  CHECK(r.out.find("end stop") == std::string::npos);
  CHECK(rpr_tool::read_csv((dir / "none.csv").string()).rows.back()[2] == Approx(-9.81 * 0.125).margin(1e-7));
  // Usage and input errors.
  expect_failure(dir, "simulate --model model.json --duration 1 --restitution 0.5 --out s.csv", 2,
                 "rpr simulate: --restitution goes with --end-stops bounce (see rpr simulate --help)");
  expect_failure(dir, "simulate --model model.json --duration 1 --end-stops bounce --restitution 2 --out s.csv", 2,
                 "rpr simulate: --restitution: must be a number in [0, 1] (got 2) (see rpr simulate --help)");
  expect_failure(dir, "simulate --model model.json --duration 1 --end-stops wall --out s.csv", 2,
                 "rpr simulate: --end-stops: wall not in {stop,bounce,none} (see rpr simulate --help)");
  expect_failure(dir, "simulate --model model.json --duration 1 --q0 0,2,0 --out s.csv", 1,
                 "rpr simulate: q0[1]: is above limits[1].upper (2 > 1)");
}

#endif  // RPR_TOOL_HAS_SIMULATE

TEST_CASE("cli: export writes URDF and MJCF, import reads the URDF back", "[tool][cli][interop]") {
  const fs::path dir = rpr_tool_test::work_dir("cli_export_import");
  for (int scheme = 1; scheme <= rpr::kSchemeCount; ++scheme) {
    const std::string n = std::to_string(scheme);
    RunResult r;
    expect_success(dir, "check --scheme " + n + " --out model.json", &r);
    expect_success(dir, "export --model model.json --format urdf --out arm.urdf", &r);
    CHECK(r.out ==
          "arm.urdf: URDF of the scheme-" + n + " model (URDF has no gravity: the model's is in <rpr:model>)\n");
    // Without bound options, the model's own: its limits, and as effort the gearbox's peak torque or the motor's
    // peak torque through the gear (eta |n| M_peak), the smaller.
    const rpr::Parametersd p = rpr::read_model_file((dir / "model.json").string()).parameters;
    rpr::UrdfExportOptions own;
    for (int j = 0; j < 3; ++j) {
      const rpr::JointLimit& l = p.limits[static_cast<std::size_t>(j)];
      const rpr::Drived& d = p.drives[static_cast<std::size_t>(j)];
      own.bounds.position.lower(j) = l.lower;
      own.bounds.position.upper(j) = l.upper;
      own.bounds.velocity(j) = l.velocity;
      const double through_gear =
          d.motor.peak_torque ? d.efficiency * std::abs(d.gear_ratio) * *d.motor.peak_torque : 1e300;
      own.bounds.effort(j) = std::min(d.gearbox.peak_torque.value_or(1e300), through_gear);
      if (own.bounds.effort(j) == 1e300) own.bounds.effort(j) = std::numeric_limits<double>::infinity();
    }
    CHECK(std::isfinite(own.bounds.position.upper(1)));  // the built-in arms have a slide range
    CHECK(rpr_tool_test::read_file(dir / "arm.urdf") == rpr::to_urdf(scheme, p, own));
    // "none" everywhere: no bounds, the library's default.
    expect_success(dir,
                   "export --model model.json --format urdf --out free.urdf --lower none,none,none --upper "
                   "none,none,none --max-velocity none,none,none --max-effort none,none,none");
    CHECK(rpr_tool_test::read_file(dir / "free.urdf") == rpr::to_urdf(scheme, p));
    // Joint limits from the command line, as the library writes them.
    expect_success(dir,
                   "export --model model.json --format urdf --out limited.urdf --lower -1,none,-2 --upper 1,0.5,none "
                   "--max-velocity none,0.25,3 --max-effort 40,none,none",
                   &r);
    rpr::UrdfExportOptions limited;
    limited.bounds.position.lower << -1, -std::numeric_limits<double>::infinity(), -2;
    limited.bounds.position.upper << 1, 0.5, std::numeric_limits<double>::infinity();
    limited.bounds.velocity(1) = 0.25;
    limited.bounds.velocity(2) = 3;
    limited.bounds.effort(0) = 40;
    CHECK(rpr_tool_test::read_file(dir / "limited.urdf") ==
          rpr::to_urdf(scheme, rpr::read_model_file((dir / "model.json").string()).parameters, limited));
    expect_success(dir, "export --scheme " + n + " --format mjcf --out arm.xml --no-visuals --timestep 0.001", &r);
    const std::string mjcf = rpr_tool_test::read_file(dir / "arm.xml");
    CHECK(mjcf.find("<geom") == std::string::npos);
    CHECK(mjcf.find("timestep=\"0.001\"") != std::string::npos);
#ifdef RPR_TOOL_HAS_IMPORT
    expect_success(dir, "import --urdf arm.urdf --out back.json", &r);
    CHECK(r.out.rfind("arm.urdf: scheme " + n + " (within ", 0) == 0);
    const rpr::ModelDescription a = rpr::read_model_file((dir / "model.json").string());
    const rpr::ModelDescription b = rpr::read_model_file((dir / "back.json").string());
    CHECK(b.scheme == scheme);
    for (int i = 0; i < 3; ++i) {
      CHECK((b.parameters.links[i].com - a.parameters.links[i].com).norm() < 1e-15);
      CHECK((b.parameters.links[i].inertia - a.parameters.links[i].inertia).norm() < 1e-15);
      CHECK(b.parameters.drives[i].viscous == Approx(a.parameters.drives[i].viscous).epsilon(1e-15));
    }
    CHECK(b.parameters.lengths == a.parameters.lengths);
    CHECK(b.parameters.gravity == a.parameters.gravity);
    // The whole model: drives with their ratings and efficiency, and the joint limits, bit for bit.
    const json ja = json::parse(rpr::model_to_json(a).dump()), jb = json::parse(rpr::model_to_json(b).dump());
    CHECK(jb["drives"] == ja["drives"]);
    CHECK(jb["limits"] == ja["limits"]);
    CHECK(r.out.find("drives and joint limits of 'joint1', 'joint2', 'joint3': whole from <rpr:model>") !=
          std::string::npos);
    CHECK(r.out.find("not in the URDF") == std::string::npos);
    // A URDF without rpr's element: the limits <limit> holds are written, and what it could not give is named.
    std::string foreign = rpr_tool_test::read_file(dir / "arm.urdf");
    const std::size_t from = foreign.find("  <rpr:model"), to = foreign.find("</rpr:model>\n");
    REQUIRE(from != std::string::npos);
    REQUIRE(to != std::string::npos);
    foreign.erase(from, to + 13 - from);
    rpr_tool_test::write_file(dir / "foreign.urdf", foreign);
    expect_success(dir, "import --urdf foreign.urdf --out foreign.json", &r);
    const rpr::ModelDescription c = rpr::read_model_file((dir / "foreign.json").string());
    for (int j = 0; j < 3; ++j) {
      INFO("joint " << j + 1);
      CHECK(c.parameters.limits[j].velocity == a.parameters.limits[j].velocity);
      CHECK(c.parameters.limits[j].upper == a.parameters.limits[j].upper);
      CHECK(c.parameters.limits[j].acceleration == std::numeric_limits<double>::infinity());
      CHECK_FALSE(c.parameters.drives[j].motor.any());
    }
    CHECK(r.out.find("joint limits written from the URDF's <limit>:") != std::string::npos);
    CHECK(r.out.find("'joint1': acceleration limit, motor and gearbox ratings, efficiency (1 written)") !=
          std::string::npos);
    CHECK(r.out.find("effort limits in the URDF, not written") != std::string::npos);
#endif
  }
  // MJCF with the constraint solver off; "-" is not standard output, and no file named "-" is left.
  RunResult r;
  expect_success(dir, "export --scheme 1 --format mjcf --out free.xml --no-constraints", &r);
  CHECK(rpr_tool_test::read_file(dir / "free.xml").find("<flag contact=\"disable\" constraint=\"disable\"/>") !=
        std::string::npos);
  expect_failure(dir, "export --scheme 1 --format urdf --out -", 2,
                 "rpr export: '-' as an output file: the outputs are written to files (renamed into place when "
                 "complete), not to standard output: give a file name (see rpr export --help)");
}

TEST_CASE("cli: export and import - bad input and usage errors", "[tool][cli][interop]") {
  const fs::path dir = rpr_tool_test::work_dir("cli_export_import_errors");
  expect_failure(dir, "export --scheme 1 --format sdf --out arm.sdf", 2,
                 "rpr export: --format: sdf not in {urdf,mjcf} (see rpr export --help)");
  expect_failure(dir, "export --format urdf --out arm.urdf", 2,
                 "rpr export: --model FILE or --scheme N is required (see rpr export --help)");
  expect_failure(dir, "export --scheme 1 --format urdf --out arm.urdf --lower 1,none,0 --upper 0.5,1,1", 2,
                 "rpr export: --lower, --upper: joint 1: lower 1 is above upper 0.5 (see rpr export --help)");
  expect_failure(dir, "export --scheme 1 --format urdf --out arm.urdf --max-effort 1,0,2", 2,
                 "rpr export: --max-effort: value 2 must be > 0 (got 0) (see rpr export --help)");
#ifdef RPR_TOOL_HAS_IMPORT
  expect_failure(dir, "import --urdf missing.urdf --out m.json", 1,
                 "missing.urdf: cannot open: No such file or directory");
  write_file(dir / "bad.urdf",
             "<robot name=\"r\">\n  <link name=\"a\">\n    <inertial><mass value=\"x\"/></inertial>\n"
             "  </link>\n</robot>\n");
  expect_failure(dir, "import --urdf bad.urdf --out m.json", 1,
                 "bad.urdf:3: link 'a' <mass value>: expected a number (got \"x\")");
  std::string text = rpr::to_urdf(1, rpr::example_parameters(1));
  const std::string from = "<joint name=\"payload_joint\" type=\"fixed\">";
  text.replace(text.find(from), from.size(), "<joint name=\"payload_joint\" type=\"revolute\">");
  write_file(dir / "four.urdf", text);
  expect_failure(dir, "import --urdf four.urdf --out m.json", 1,
                 "four.urdf: the robot has 4 moving joints ('joint1', 'joint2', 'joint3', 'payload_joint'): an R-P-R "
                 "arm has three, in a chain");
  expect_failure(dir, "import --urdf four.urdf --out m.json --tolerance 0", 2,
                 "rpr import: --tolerance: must be a number > 0 (got 0) (see rpr import --help)");
#endif
}

TEST_CASE("cli: trajectory --time-optimal - along the waypoints, every drive check passes, and its errors",
          "[tool][cli][time_optimal]") {
  const fs::path dir = rpr_tool_test::work_dir("cli_time_optimal");
  write_file(dir / "w.csv", "q1,q2,q3\n-0.6,0.2,-0.9\n0.1,0.45,-0.2\n0.8,0.35,0.7\n1.2,0.6,1.1\n");
  for (int scheme = 1; scheme <= rpr::kSchemeCount; ++scheme) {
    CAPTURE(scheme);
    const std::string model = "--scheme " + std::to_string(scheme);
    RunResult r;
    expect_success(dir, "trajectory --time-optimal --waypoints w.csv " + model + " --dt 0.005 --out t.csv", &r);
    CHECK(r.out.find("time-optimal along the not-a-knot spline through 4 waypoints") != std::string::npos);
    CHECK(r.out.find("active constraints along the path") != std::string::npos);
    const rpr_tool::Trajectory traj = rpr_tool::read_trajectory_csv((dir / "t.csv").string());
    REQUIRE(traj.size() > 10);
    CHECK(traj.t[1] == Approx(0.005));
    CHECK(r.out.find(" in " + rpr_tool::format_g(traj.t.back()) + " s") != std::string::npos);
    CHECK((traj.q.front() - rpr::Vector3d(-0.6, 0.2, -0.9)).norm() < 1e-12);
    CHECK((traj.q.back() - rpr::Vector3d(1.2, 0.6, 1.1)).norm() < 1e-12);
    CHECK(traj.qd.front().norm() == 0);
    CHECK(traj.qd.back().norm() < 1e-12);
    // The written motion fits the drives by rpr's own checks.
    expect_success(dir, "loads " + model + " --trajectory t.csv --require-fit", &r);
    CHECK(r.out.find("fits") != std::string::npos);
    // With a dwell at the end the cycle's checks count it too.
    expect_success(dir, "trajectory --time-optimal --waypoints w.csv " + model + " --dwell 0.5 --out td.csv");
    expect_success(dir, "loads " + model + " --trajectory td.csv --dwell 0.5 --require-fit");
    // A finer grid is no slower (to the grid's resolution).
    expect_success(dir, "trajectory --time-optimal --waypoints w.csv " + model + " --gridpoints 200 --out t200.csv");
    const rpr_tool::Trajectory coarse = rpr_tool::read_trajectory_csv((dir / "t200.csv").string());
    CHECK(traj.t.back() <= coarse.t.back() * 1.01);
  }
  // Bad input: exit 1, one line naming the waypoint or the joint and s, nothing written.
  write_file(dir / "repeated.csv", "q1,q2,q3\n0,0.3,0\n0,0.3,0\n1,0.4,0.5\n");
  expect_failure(dir, "trajectory --time-optimal --waypoints repeated.csv --scheme 1 --out bad.csv", 1,
                 "rpr trajectory --time-optimal: repeated.csv: path: waypoint 1 repeats waypoint 0 (0, 0.3, 0): a "
                 "segment of zero length");
  write_file(dir / "outside.csv", "q1,q2,q3\n0,0.3,0\n0.5,0.95,0.2\n");
  expect_failure(dir, "trajectory --time-optimal --waypoints outside.csv --scheme 1 --out bad.csv", 1,
                 "rpr trajectory --time-optimal: outside.csv: time-optimal motion: joint 2 leaves its position range "
                 "[0.05, 0.8] at s = ",
                 true);
  write_file(dir / "one.csv", "q1,q2,q3\n0,0.3,0\n");
  expect_failure(dir, "trajectory --time-optimal --waypoints one.csv --scheme 1 --out bad.csv", 1,
                 "rpr trajectory --time-optimal: one.csv: path: needs at least 2 waypoints, got 1");
  write_file(dir / "columns.csv", "q1,q2\n0,0.3\n1,0.4\n");
  expect_failure(dir, "trajectory --time-optimal --waypoints columns.csv --scheme 1 --out bad.csv", 1,
                 "columns.csv:1: header: expected the columns q1,q2,q3 (missing q3)");
  // Usage: exit 2.
  expect_failure(dir, "trajectory --time-optimal --scheme 1 --out bad.csv", 2,
                 "rpr trajectory: --time-optimal needs one path: --waypoints FILE (columns q1,q2,q3) or "
                 "--gripper-waypoints FILE (columns x,y,z) (see rpr trajectory --help)");
  expect_failure(dir, "trajectory --time-optimal --waypoints w.csv --out bad.csv", 2,
                 "rpr trajectory: --time-optimal needs the model's joint limits and drives: give --model FILE or "
                 "--scheme N (see rpr trajectory --help)");
  expect_failure(dir, "trajectory --time-optimal --waypoints w.csv --scheme 1 --from 0,0,0 --out bad.csv", 2,
                 "rpr trajectory: --time-optimal takes the path from --waypoints or --gripper-waypoints: it excludes "
                 "--from, --to, "
                 "--from-xyz, --to-xyz, --profile, --duration, --vmax, --amax and --fastest (see rpr trajectory "
                 "--help)");
  expect_failure(dir, "trajectory --waypoints w.csv --from 0,0.3,0 --to 1,0.4,0 --out bad.csv", 2,
                 "rpr trajectory: --waypoints, --gripper-waypoints, --phase-plane and --gridpoints go with "
                 "--time-optimal (see rpr trajectory --help)");
  expect_failure(dir, "trajectory --time-optimal --waypoints w.csv --scheme 1 --gridpoints 1 --out bad.csv", 2,
                 "rpr trajectory: --gridpoints must be in [2, 10000000], got 1 (see rpr trajectory --help)");
}

TEST_CASE("cli: trajectory --time-optimal --gripper-waypoints - straight gripper segments, the phase plane, errors",
          "[tool][cli][time_optimal]") {
  const fs::path dir = rpr_tool_test::work_dir("cli_time_optimal_gripper");
  const std::vector<rpr::Vector3d> poses{rpr::Vector3d(0.2, 0.35, 0.3), rpr::Vector3d(0.7, 0.5, 0.15),
                                         rpr::Vector3d(1.1, 0.4, -0.25)};
  for (int scheme = 1; scheme <= rpr::kSchemeCount; ++scheme) {
    CAPTURE(scheme);
    const std::string model = "--scheme " + std::to_string(scheme);
    std::vector<rpr::Vector3d> w;
    std::string csv = "x,y,z\n";
    rpr::with_model(scheme, rpr::example_parameters(scheme), [&](const auto& m) {
      for (const rpr::Vector3d& q : poses) w.push_back(rpr::gripper_position(m, q));
      return 0;
    });
    for (const rpr::Vector3d& p : w)
      csv += rpr_tool::format_g(p(0)) + "," + rpr_tool::format_g(p(1)) + "," + rpr_tool::format_g(p(2)) + "\n";
    write_file(dir / "g.csv", csv);
    RunResult r;
    expect_success(dir, "trajectory --time-optimal --gripper-waypoints g.csv " + model +
                            " --dt 0.005 --gridpoints 400 --phase-plane phase.csv --out t.csv",
                   &r);
    CHECK(r.out.find("time-optimal along straight gripper segments (at rest at each waypoint) through 3 waypoints") !=
          std::string::npos);
    CHECK(r.out.find("phase plane (s, sdot, max_sdot, t on the grid) -> phase.csv") != std::string::npos);
    const rpr_tool::Trajectory traj = rpr_tool::read_trajectory_csv((dir / "t.csv").string());
    REQUIRE(traj.size() > 10);
    // Every sample's gripper on the two segments, by the library's forward kinematics.
    rpr::with_model(scheme, rpr::example_parameters(scheme), [&](const auto& m) {
      double off = 0;
      for (std::size_t k = 0; k < traj.size(); ++k) {
        const rpr::Vector3d p = rpr::gripper_position(m, traj.q[k]);
        double best = std::numeric_limits<double>::infinity();
        for (std::size_t i = 0; i + 1 < w.size(); ++i) {
          const rpr::Vector3d d = w[i + 1] - w[i];
          const double t = std::min(1.0, std::max(0.0, (p - w[i]).dot(d) / d.squaredNorm()));
          best = std::min(best, (w[i] + t * d - p).norm());
        }
        off = std::max(off, best);
      }
      CHECK(off < 1e-9);
      CHECK((rpr::gripper_position(m, traj.q.front()) - w.front()).norm() < 1e-12);
      CHECK((rpr::gripper_position(m, traj.q.back()) - w.back()).norm() < 1e-12);
      return 0;
    });
    expect_success(dir, "loads " + model + " --trajectory t.csv --require-fit", &r);
    // The phase plane: one row per grid point, the solution under the maximum-velocity curve, the time law's end at
    // the duration.
    const std::string phase = rpr_tool_test::read_file(dir / "phase.csv");
    CHECK(phase.rfind("s,sdot,max_sdot,t\n", 0) == 0);
    std::size_t rows = 0;
    double last_t = 0;
    std::istringstream lines(phase.substr(phase.find('\n') + 1));
    for (std::string line; std::getline(lines, line); ++rows) {
      double s = 0, sdot = 0, max_sdot = 0, t = 0;
      REQUIRE(std::sscanf(line.c_str(), "%lf,%lf,%lf,%lf", &s, &sdot, &max_sdot, &t) == 4);
      CHECK(sdot <= max_sdot * (1 + 1e-9) + 1e-12);
      last_t = t;
    }
    CHECK(rows == 400);
    CHECK(last_t == Approx(traj.t.back()).epsilon(1e-9));
  }
  // Bad input: exit 1, naming the file and the waypoint or segment; nothing written.
  const rpr::Vector3d p0 = rpr::gripper_position(rpr::Model<double, 1>(rpr::example_parameters(1)), poses[0]);
  write_file(dir / "far.csv", "x,y,z\n" + rpr_tool::format_g(p0(0)) + "," + rpr_tool::format_g(p0(1)) + "," +
                                  rpr_tool::format_g(p0(2)) + "\n50,0,0\n");
  expect_failure(dir,
                 "trajectory --time-optimal --gripper-waypoints far.csv --scheme 1 --phase-plane p.csv "
                 "--out bad.csv",
                 1,
                 "rpr trajectory --time-optimal: far.csv: gripper path: segment 0 (waypoints 0 to 1) at s = ", true);
  write_file(dir / "joints.csv", "q1,q2,q3\n0,0.3,0\n1,0.4,0.5\n");
  expect_failure(dir, "trajectory --time-optimal --gripper-waypoints joints.csv --scheme 1 --out bad.csv", 1,
                 "joints.csv:1: header: expected the columns x,y,z (missing x)");
  expect_failure(dir,
                 "trajectory --time-optimal --gripper-waypoints joints.csv --waypoints joints.csv --scheme 1 "
                 "--out bad.csv",
                 2,
                 "rpr trajectory: --time-optimal needs one path: --waypoints FILE (columns q1,q2,q3) or "
                 "--gripper-waypoints FILE (columns x,y,z) (see rpr trajectory --help)");
}
