// End-to-end tests of the rpr program: each command on good input, and each kind of bad input (exit code, one line
// on stderr naming the file and the field or line, no output file left behind).
#include <catch2/catch.hpp>
#include <cmath>
#include <functional>
#include <limits>

#include "csv.hpp"
#include "loads.hpp"
#include "model_json.hpp"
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
#define RPR_COMMANDS "loads, trajectory, simulate, check" RPR_DESCRIPTION_COMMANDS
#else
#define RPR_COMMANDS "loads, trajectory, check" RPR_DESCRIPTION_COMMANDS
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

json builtin_json(int scheme) { return json::parse(rpr_tool::model_to_json(rpr_tool::builtin_model(scheme)).dump()); }

std::string csv_line(const std::vector<double>& v) {
  std::string s;
  for (double x : v) s += (s.empty() ? "" : ",") + rpr_tool::format_g(x);
  return s + "\n";
}

}  // namespace

TEST_CASE("cli: --help of every command exits 0", "[tool][cli]") {
  const fs::path dir = rpr_tool_test::work_dir("cli_help");
  for (const char* cmd : {"", "loads ", "trajectory ", "check ", "simulate ", "export ", "import "}) {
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
    CHECK(m["drives"][j] ==
          json::parse(R"({"rotor_inertia": 0.0, "gear_ratio": 1.0, "viscous": 0.0, "coulomb": 0.0})"));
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
            .rfind("t,tau1,tau2,tau3,motor1,motor2,motor3,speed1,speed2,speed3,power1,power2,power3\n", 0) == 0);
  for (const char* row : {"\n1 ", "\n2 ", "\n3 ", "peak |M_D|", "RMS M_D", "peak |n qd|", "peak |P|"})
    CHECK(r.out.find(row) != std::string::npos);

  // The CSV is the library's inverse dynamics, to the last bit.
  const rpr_tool::Trajectory traj = rpr_tool::read_trajectory_csv((dir / "traj.csv").string());
  const rpr_tool::CsvTable loads = rpr_tool::read_csv((dir / "loads.csv").string());
  REQUIRE(loads.rows.size() == traj.size());
  const rpr_tool::ModelDescription m = rpr_tool::builtin_model(1);
  const rpr_tool::LoadsTable expected = rpr_tool::compute_loads(m, traj);
  for (std::size_t k = 0; k < traj.size(); ++k) {
    CHECK(loads.rows[k][0] == traj.t[k]);
    for (int j = 0; j < 3; ++j) {
      CHECK(loads.rows[k][1 + static_cast<std::size_t>(j)] == expected.tau[k](j));
      CHECK(loads.rows[k][4 + static_cast<std::size_t>(j)] == expected.motor[k](j));
      CHECK(loads.rows[k][7 + static_cast<std::size_t>(j)] == expected.speed[k](j));
      CHECK(loads.rows[k][10 + static_cast<std::size_t>(j)] == expected.power[k](j));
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
  for (int scheme = 1; scheme <= 3; ++scheme) {
    const rpr::Vector3d from = scheme == 3 ? rpr::Vector3d(0.2, 0.6, 0.9) : rpr::Vector3d(0.3, 0.5, 0.2);
    const rpr::Vector3d to = scheme == 3 ? rpr::Vector3d(-0.5, 0.4, 1.0) : rpr::Vector3d(-0.4, 0.6, 0.6);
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
    rpr::with_model(scheme, rpr_tool::builtin_model(scheme).parameters, [&](const auto& model) {
      CHECK((rpr::gripper_position(model, traj.q.front()) - from).norm() < 1e-12);
      CHECK((rpr::gripper_position(model, traj.q.back()) - to).norm() < 1e-12);
      return 0;
    });
    CHECK(traj.t.back() == 2.0);
  }
  // A joint start and a gripper target.
  expect_success(dir, "trajectory --scheme 2 --from 0,0,0 --to-xyz 0.2,0.5,0.3 --duration 1 --out mixed.csv");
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

#ifdef RPR_TOOL_HAS_SIMULATE

namespace {

/// A model file in \p dir: the built-in model of \p scheme, without friction if \p frictionless.
std::string write_model(const fs::path& dir, int scheme, bool frictionless) {
  json j = builtin_json(scheme);
  if (frictionless)
    for (auto& d : j["drives"]) d["viscous"] = d["coulomb"] = 0.0;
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
  for (int scheme = 1; scheme <= 3; ++scheme) {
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
  // Torques that jump to 1e300 N m after t = 0.5 s: the state becomes non-finite in the next step.
  write_file(dir / "motors.csv", "t,motor1,motor2,motor3\n0,0,0,0\n0.5,0,0,0\n0.50001,1e300,1e300,1e300\n");
  write_file(dir / "sim.csv", "an older result\n");
  const RunResult r = run_rpr(dir, "simulate --scheme 1 --motor-csv motors.csv --integrator rk4 --out sim.csv");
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
  expect_success(dir, "simulate --scheme 1 --motor-csv motors.csv --integrator rk4 --duration 0.5 --out sim.csv");
  const rpr_tool::CsvTable full = rpr_tool::read_csv((dir / "sim.csv").string());
  REQUIRE(full.rows.size() == partial.rows.size());
  for (std::size_t k = 0; k < full.rows.size(); ++k) CHECK(full.rows[k] == partial.rows[k]);
}

#endif  // RPR_TOOL_HAS_SIMULATE

TEST_CASE("cli: export writes URDF and MJCF; import reads the URDF back", "[tool][cli][interop]") {
  const fs::path dir = rpr_tool_test::work_dir("cli_export_import");
  for (int scheme = 1; scheme <= 3; ++scheme) {
    const std::string n = std::to_string(scheme);
    RunResult r;
    expect_success(dir, "check --scheme " + n + " --out model.json", &r);
    expect_success(dir, "export --model model.json --format urdf --out arm.urdf", &r);
    CHECK(r.out ==
          "arm.urdf: URDF of the scheme-" + n + " model (URDF has no gravity: the model's is in <rpr:model>)\n");
    CHECK(rpr_tool_test::read_file(dir / "arm.urdf") ==
          rpr::to_urdf(scheme, rpr_tool::read_model_file((dir / "model.json").string()).parameters));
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
          rpr::to_urdf(scheme, rpr_tool::read_model_file((dir / "model.json").string()).parameters, limited));
    expect_success(dir, "export --scheme " + n + " --format mjcf --out arm.xml --no-visuals --timestep 0.001", &r);
    const std::string mjcf = rpr_tool_test::read_file(dir / "arm.xml");
    CHECK(mjcf.find("<geom") == std::string::npos);
    CHECK(mjcf.find("timestep=\"0.001\"") != std::string::npos);
#ifdef RPR_TOOL_HAS_IMPORT
    expect_success(dir, "import --urdf arm.urdf --out back.json", &r);
    CHECK(r.out.rfind("arm.urdf: scheme " + n + " (within ", 0) == 0);
    const rpr_tool::ModelDescription a = rpr_tool::read_model_file((dir / "model.json").string());
    const rpr_tool::ModelDescription b = rpr_tool::read_model_file((dir / "back.json").string());
    CHECK(b.scheme == scheme);
    for (int i = 0; i < 3; ++i) {
      CHECK((b.parameters.links[i].com - a.parameters.links[i].com).norm() < 1e-15);
      CHECK((b.parameters.links[i].inertia - a.parameters.links[i].inertia).norm() < 1e-15);
      CHECK(b.parameters.drives[i].viscous == Approx(a.parameters.drives[i].viscous).epsilon(1e-15));
    }
    CHECK(b.parameters.lengths == a.parameters.lengths);
    CHECK(b.parameters.gravity == a.parameters.gravity);
#endif
  }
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
