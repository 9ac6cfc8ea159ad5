// End-to-end tests of `rpr select`: on the repository's catalogs the written model fits every motion (`rpr loads
// --require-fit`), and no design that differs from it in one joint's pair by a lighter pair fits; bad catalogs,
// impossible tasks and bad options fail with one line and write nothing.
#include <catch2/catch.hpp>
#include <algorithm>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "rpr/io/model_file.hpp"
#include "rpr/rpr.hpp"
#include "tool_test_support.hpp"

namespace fs = std::filesystem;
using nlohmann::json;
using rpr_tool_test::run_rpr;
using rpr_tool_test::RunResult;
using rpr_tool_test::write_file;

namespace {

const std::string kCatalogs = RPR_CATALOG_DIR;

std::string catalog_options() {
  return " --motors '" + kCatalogs + "/motors.csv' --gearboxes '" + kCatalogs + "/gearboxes.csv' --compatibility '" +
         kCatalogs + "/compatibility.csv'";
}

std::vector<rpr::MotionSample> read_motion(const fs::path& file) {
  const fs::path p = file;
  std::vector<rpr::MotionSample> out;
  std::istringstream in(rpr_tool_test::read_file(p));
  std::string line;
  std::getline(in, line);  // header t,q1,q2,q3,dq1,...
  while (std::getline(in, line)) {
    std::vector<double> v;
    std::istringstream row(line);
    for (std::string cell; std::getline(row, cell, ',');) v.push_back(std::stod(cell));
    REQUIRE(v.size() == 10);
    out.push_back(rpr::MotionSample{v[0], rpr::Vector3d(v[1], v[2], v[3]), rpr::Vector3d(v[4], v[5], v[6]),
                                    rpr::Vector3d(v[7], v[8], v[9])});
  }
  return out;
}

}  // namespace

TEST_CASE("cli: select writes a model that fits, and no lighter pair in one joint fits", "[tool][cli][select]") {
  const fs::path dir = rpr_tool_test::work_dir("cli_select");
  RunResult r;
  REQUIRE(run_rpr(dir, "trajectory --scheme 1 --from 0,0.2,0 --to 1.5,0.6,1.2 --duration 2.5 --dt 0.02 --out pick.csv")
              .exit_code == 0);
  REQUIRE(run_rpr(dir, "trajectory --scheme 1 --from 1.5,0.6,1.2 --to -1,0.3,-0.8 --duration 2.5 --dt 0.02 --out "
                       "place.csv")
              .exit_code == 0);
  r = run_rpr(dir, "select --scheme 1 --trajectory pick.csv --trajectory place.csv" + catalog_options() +
                       " --dwell 0.5 --top 3 --out-model best.json --summary summary.json");
  INFO(r.out << r.err);
  REQUIRE(r.exit_code == 0);
  CHECK(r.out.find("left out: KM_TBM(S)-6013-A: no mass") != std::string::npos);
  CHECK(r.out.find("Pareto front") != std::string::npos);
  for (const char* motion : {"pick.csv", "place.csv"})
    CHECK(run_rpr(dir, std::string("loads --model best.json --trajectory ") + motion + " --dwell 0.5 --require-fit")
              .exit_code == 0);

  // The summary names the parts; the best design's mass is theirs.
  const json summary = json::parse(rpr_tool_test::read_file(dir / "summary.json"));
  REQUIRE(summary["designs"].size() == 3);
  const rpr::Catalog catalog = rpr::read_catalog(kCatalogs + "/motors.csv", kCatalogs + "/gearboxes.csv",
                                                 kCatalogs + "/compatibility.csv");
  auto motor = [&](const std::string& key) {
    return std::find_if(catalog.motors.begin(), catalog.motors.end(), [&](const auto& m) { return m.key == key; }) -
           catalog.motors.begin();
  };
  auto gearbox = [&](const std::string& key) {
    return std::find_if(catalog.gearboxes.begin(), catalog.gearboxes.end(),
                        [&](const auto& g) { return g.key == key; }) -
           catalog.gearboxes.begin();
  };
  rpr::DriveDesign best;
  double mass = 0;
  for (std::size_t j = 0; j < 3; ++j) {
    const json& d = summary["designs"][0]["drives"][j];
    best.drives[j].motor = static_cast<std::size_t>(motor(d["motor"].get<std::string>()));
    best.drives[j].gearbox = static_cast<std::size_t>(gearbox(d["gearbox"].get<std::string>()));
    mass += *catalog.motors[best.drives[j].motor].mass + *catalog.gearboxes[best.drives[j].gearbox].mass;
  }
  CHECK(summary["designs"][0]["mass"].get<double>() == Approx(mass).epsilon(1e-12));
  for (std::size_t k = 1; k < summary["designs"].size(); ++k)
    CHECK(summary["designs"][k]["mass"].get<double>() >= summary["designs"][k - 1]["mass"].get<double>());

  // Every design lighter in one joint (the others kept) fails some motion: checked here by the library's own checks.
  const std::vector<std::vector<rpr::MotionSample>> motions{read_motion(dir / "pick.csv"),
                                                            read_motion(dir / "place.csv")};
  const rpr::Parametersd base = rpr::builtin_model(1).parameters;
  rpr::DriveCheckOptions options;
  options.dwell = 0.5;
  int lighter = 0;
  for (std::size_t j = 0; j < 3; ++j) {
    const double chosen = *catalog.motors[best.drives[j].motor].mass + *catalog.gearboxes[best.drives[j].gearbox].mass;
    for (std::size_t m = 0; m < catalog.motors.size(); ++m) {
      if (!catalog.motors[m].mass) continue;
      for (std::size_t g : (*catalog.compatible)[m]) {
        if (!catalog.gearboxes[g].mass || !rpr::serves_joint(catalog.gearboxes[g], static_cast<int>(j))) continue;
        if (!(*catalog.motors[m].mass + *catalog.gearboxes[g].mass < chosen)) continue;
        rpr::DriveDesign d = best;
        d.drives[j].motor = m;
        d.drives[j].gearbox = g;
        const rpr::Model1d model(rpr::with_design(base, catalog, d));
        bool fits = true;
        for (const auto& motion : motions) fits = fits && rpr::check_drives(model, motion, options).fits();
        INFO("joint " << j + 1 << ": " << catalog.motors[m].key << " + " << catalog.gearboxes[g].key);
        CHECK(!fits);
        ++lighter;
      }
    }
  }
  CHECK(lighter > 0);
}

TEST_CASE("cli: select refuses bad catalogs, impossible tasks and bad options, writing nothing", "[tool][cli][select]") {
  const fs::path dir = rpr_tool_test::work_dir("cli_select_errors");
  REQUIRE(run_rpr(dir, "trajectory --scheme 1 --from 0,0.2,0 --to 1.5,0.6,1.2 --duration 2.5 --dt 0.05 --out pick.csv")
              .exit_code == 0);
  // A malformed number: the file, the line and the column.
  std::string motors = rpr_tool_test::read_file(kCatalogs + "/motors.csv");
  const std::size_t second_line = motors.find('\n') + 1;
  const std::size_t mass = motors.find(",2.1,", second_line);
  REQUIRE(mass != std::string::npos);
  motors.replace(mass, 5, ",2.1x,");
  write_file(dir / "motors.csv", motors);
  const std::string gearboxes = " --gearboxes '" + kCatalogs + "/gearboxes.csv'";
  auto expect_one_line = [&](const std::string& args, int code, const std::string& start) {
    auto before = rpr_tool_test::list_dir(dir);
    const RunResult r = run_rpr(dir, args);
    INFO("rpr " << args << "\nstdout: " << r.out << "\nstderr: " << r.err);
    CHECK(r.exit_code == code);
    REQUIRE(r.err_lines().size() == 1);
    CHECK(r.err_lines()[0].find(start) != std::string::npos);
    auto after = rpr_tool_test::list_dir(dir);
    std::sort(before.begin(), before.end());
    std::sort(after.begin(), after.end());
    CHECK(after == before);
  };
  expect_one_line("select --scheme 1 --trajectory pick.csv --motors motors.csv" + gearboxes + " --out-model best.json",
                  1, "motors.csv:2: column mass");
  // No motor turns fast enough: exit 4, the reasons per joint on stdout.
  std::string slow = "key,manufacturer,ID,mass,inertia,k_t,R,V,max_int_torque,max_cont_torque,max_int_speed,Rth1,Rth2\n"
                     "TX_1,test,1,0.5,1e-5,0.05,1,48,3,1,1,,\n";
  write_file(dir / "slow.csv", slow);
  expect_one_line("select --scheme 1 --trajectory pick.csv --motors slow.csv" + gearboxes + " --out-model best.json",
                  4, "rpr select: no design fits every motion");
  const RunResult r = run_rpr(dir, "select --scheme 1 --trajectory pick.csv --motors slow.csv" + gearboxes +
                                       " --out-model best.json");
  CHECK(r.out.find("joint 1:") != std::string::npos);
  CHECK(r.out.find("max_speed") != std::string::npos);
  expect_one_line("select --scheme 1 --trajectory pick.csv --motors slow.csv" + gearboxes +
                      " --top 0 --out-model best.json",
                  2, "--top");
  expect_one_line("select --scheme 1 --trajectory pick.csv --motors slow.csv" + gearboxes +
                      " --objective speed --out-model best.json",
                  2, "--objective");
}
