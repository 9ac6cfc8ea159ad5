// rpr select: the best motor and gearbox per joint from part catalogs for a set of motions (docs/tool.md,
// "rpr select"; the library's rpr/sizing/selection.hpp).
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "cli_common.hpp"
#include "trajectory.hpp"

namespace rpr_tool {

namespace {

struct SelectOptions {
  ModelChoice model;
  std::vector<std::string> trajectories;
  std::string motors, gearboxes, compatibility, objective = "mass", out_model, summary;
  int top = 5;
  double dwell = 0;
};

std::vector<rpr::MotionSample> read_motion(const std::string& path) {
  TrajectoryReader reader(path);
  std::vector<rpr::MotionSample> samples;
  TrajectorySample s;
  while (reader.next(s)) samples.push_back(rpr::MotionSample{s.t, s.q, s.qd, s.qdd});
  return samples;
}

std::string worst_text(const rpr::SelectedDrive& d) {
  if (!d.worst) return "no check";
  char margin[32];
  std::snprintf(margin, sizeof margin, "%.1f %%", 100 * d.worst->margin);
  return std::string(d.worst->name()) + " " + margin;
}

nlohmann::ordered_json design_json(const rpr::Catalog& c, const rpr::DriveDesign& d) {
  nlohmann::ordered_json o;
  o["mass"] = d.mass;
  if (d.cost) o["cost"] = *d.cost;
  o["worst_margin"] = d.worst_margin;
  o["drives"] = nlohmann::ordered_json::array();
  for (int j = 0; j < 3; ++j) {
    const rpr::SelectedDrive& s = d.drives[static_cast<std::size_t>(j)];
    nlohmann::ordered_json x;
    x["drive"] = j + 1;
    x["motor"] = c.motors[s.motor].key;
    x["gearbox"] = c.gearboxes[s.gearbox].key;
    x["ratio"] = c.gearboxes[s.gearbox].ratio * c.gearboxes[s.gearbox].direction;
    x["mass"] = s.mass;
    if (s.worst) {
      x["worst_check"] = s.worst->name();
      x["margin"] = s.worst->margin;
      x["motion"] = s.worst_motion + 1;
    }
    o["drives"].push_back(x);
  }
  return o;
}

/// The selection the options ask for: the catalogs, the motions and the search.
rpr::SelectionResult select(const SelectOptions& o, const rpr::ModelDescription& m, rpr::Catalog& catalog) {
  try {
    catalog = rpr::read_catalog(o.motors, o.gearboxes,
                                o.compatibility.empty() ? std::nullopt : std::optional<std::string>(o.compatibility));
  } catch (const rpr::FileError& e) {
    throw InputError(e.what());
  }
  std::vector<std::vector<rpr::MotionSample>> motions;
  for (const std::string& t : o.trajectories) motions.push_back(read_motion(t));
  rpr::SelectionOptions so;
  so.objective = o.objective == "cost"     ? rpr::SelectionObjective::cost
                 : o.objective == "margin" ? rpr::SelectionObjective::margin
                                           : rpr::SelectionObjective::mass;
  so.top = o.top;
  so.dwell = o.dwell;
  rpr::SelectionResult r;
  rpr::with_model(m.scheme, m.parameters, [&](const auto& model) {
    try {
      r = rpr::select_drives(model, motions, catalog, so);
    } catch (const rpr::ParameterError&) {
      throw;
    } catch (const rpr::Error& e) {
      throw InputError(std::string("rpr select: ") + e.what());
    }
    return 0;
  });
  return r;
}

/// Why no design fits: per joint, its pairs and the check that excluded most of them.
void print_exclusions(const rpr::SelectionResult& r) {
  std::printf("no design fits every motion:\n");
  for (int j = 0; j < 3; ++j) {
    const rpr::JointExclusions& e = r.joints[static_cast<std::size_t>(j)];
    std::string most;
    std::size_t count = 0;
    for (const auto& [check, n] : e.by_check)
      if (n > count) most = check, count = n;
    std::printf("  joint %d: %zu candidate pairs, %zu checked, %zu never fit%s\n", j + 1, e.pairs, e.checked,
                e.never_fit,
                count > 0 ? (" (most excluded by " + most + ": " + std::to_string(count) + ")").c_str() : "");
  }
}

/// The model with the best design, and the summary if asked: both whole or not at all.
void write_outputs(const SelectOptions& o, const rpr::ModelDescription& m, const rpr::Catalog& catalog,
                   const rpr::SelectionResult& r) {
  rpr::ModelDescription best = m;
  best.parameters = rpr::with_design(m.parameters, catalog, r.designs.front());
  std::unique_ptr<AtomicOutput> model_out, summary_out;
  model_out = std::make_unique<AtomicOutput>(o.out_model);
  std::fputs(rpr::pretty_json(rpr::model_to_json(best)).c_str(), model_out->file());
  if (!o.summary.empty()) {
    nlohmann::ordered_json doc;
    doc["objective"] = o.objective;
    doc["designs"] = nlohmann::ordered_json::array();
    for (const rpr::DriveDesign& d : r.designs) doc["designs"].push_back(design_json(catalog, d));
    doc["pareto"] = nlohmann::ordered_json::array();
    for (const rpr::DriveDesign& d : r.pareto) doc["pareto"].push_back(design_json(catalog, d));
    doc["joint_checks"] = r.joint_checks;
    doc["designs_visited"] = r.designs_visited;
    summary_out = std::make_unique<AtomicOutput>(o.summary);
    std::fputs((doc.dump(2) + "\n").c_str(), summary_out->file());
  }
  model_out->commit();
  if (summary_out) summary_out->commit();
}

/// The best designs, a row per drive, and the Pareto front.
void print_designs(const SelectOptions& o, const rpr::Catalog& catalog, const rpr::SelectionResult& r) {
  std::printf("best %zu design%s by %s (%zu joint checks, %zu designs reached):\n", r.designs.size(),
              r.designs.size() == 1 ? "" : "s", o.objective.c_str(), r.joint_checks, r.designs_visited);
  std::printf("%4s %9s %9s  %-7s %-22s %-22s %10s  %s\n", "rank", "mass_kg", "margin_%", "joint", "motor", "gearbox",
              "ratio", "worst check");
  for (std::size_t k = 0; k < r.designs.size(); ++k) {
    const rpr::DriveDesign& d = r.designs[k];
    for (int j = 0; j < 3; ++j) {
      const rpr::SelectedDrive& s = d.drives[static_cast<std::size_t>(j)];
      const rpr::GearboxPart& g = catalog.gearboxes[s.gearbox];
      char mass[32] = "", margin[32] = "", ratio[32];
      if (j == 0) {
        std::snprintf(mass, sizeof mass, "%.3f", d.mass);
        std::snprintf(margin, sizeof margin, "%.1f", 100 * d.worst_margin);
      }
      std::snprintf(ratio, sizeof ratio, "%.5g", g.ratio * g.direction);
      std::printf("%4s %9s %9s  %-7d %-22s %-22s %10s  %s\n", j == 0 ? std::to_string(k + 1).c_str() : "", mass,
                  margin, j + 1, catalog.motors[s.motor].key.c_str(), g.key.c_str(), ratio, worst_text(s).c_str());
    }
  }
  if (!r.pareto.empty()) {
    std::printf("Pareto front, total mass against worst margin:");
    for (const rpr::DriveDesign& d : r.pareto) std::printf(" (%.3f kg, %.1f %%)", d.mass, 100 * d.worst_margin);
    std::printf("\n");
  }
}

int run(const SelectOptions& o) {
  require_option_in(o.dwell, 0, kMaxDuration, "--dwell");
  if (o.top < 1 || o.top > 1000) throw UsageError("--top: must be in [1, 1000] (got " + std::to_string(o.top) + ")");
  const rpr::ModelDescription m = o.model.load();
  rpr::Catalog catalog;
  const rpr::SelectionResult r = select(o, m, catalog);
  for (const std::string& s : r.left_out) std::printf("left out: %s\n", s.c_str());
  if (!r.feasible()) {
    print_exclusions(r);
    std::fprintf(stderr, "rpr select: no design fits every motion (nothing written)\n");
    return kExitDoesNotFit;
  }
  write_outputs(o, m, catalog, r);
  print_designs(o, catalog, r);
  std::printf("wrote %s\n", o.out_model.c_str());
  return kExitOk;
}

}  // namespace

void add_select_command(CLI::App& app, Action& action) {
  auto opt = std::make_shared<SelectOptions>();
  CLI::App* cmd = app.add_subcommand(
      "select",
      "Choose a motor and a gearbox per joint from part catalogs (MGDB's CSV columns) so that every motion fits "
      "every drive check, the drives' own masses and rotors in the dynamics; the best designs by total mass, cost or "
      "worst margin, exactly (docs/tool.md \"rpr select\")");
  opt->model.add_to(*cmd);
  cmd->add_option("--trajectory", opt->trajectories,
                  "A motion that must fit (trajectory CSV as for loads); give it once per motion")
      ->required();
  cmd->add_option("--motors", opt->motors, "motors.csv")->required();
  cmd->add_option("--gearboxes", opt->gearboxes, "gearboxes.csv (screws, racks and belts serve the slide)")
      ->required();
  cmd->add_option("--compatibility", opt->compatibility,
                  "compatibility.csv: motor, then the gearbox keys that fit it (`*` at the end: any key so starting); "
                  "without it every pair fits");
  cmd->add_option("--objective", opt->objective, "mass (default), cost or margin")
      ->check(CLI::IsMember({"mass", "cost", "margin"}));
  cmd->add_option("--top", opt->top, "How many of the best designs to print and write in the summary (default 5)");
  cmd->add_option("--dwell", opt->dwell, "Seconds at rest after each motion, as for loads [s]");
  cmd->add_option("--out-model", opt->out_model, "Write the model with the best design's drives here (JSON)")
      ->required();
  cmd->add_option("--summary", opt->summary, "Write the best designs and the Pareto front as JSON here");
  cmd->callback([&action, opt]() { action = [opt]() { return run(*opt); }; });
}

}  // namespace rpr_tool
