// rpr check: validates a model and prints it with every default filled in, with derived figures
// (docs/tool.md, "rpr check").
#include <cmath>
#include <cstdio>
#include <memory>

#include "cli_common.hpp"

namespace rpr_tool {

namespace {

struct CheckOptions {
  ModelChoice model;
  std::string out;
};

nlohmann::ordered_json vec(const rpr::Vector3d& v) { return nlohmann::ordered_json::array({v(0), v(1), v(2)}); }

nlohmann::ordered_json range(double lo, double hi) { return nlohmann::ordered_json::array({lo, hi}); }

/// The derived figures: total mass, M, G and the motor holding torques at q = 0, the gripper at q = 0, the reach.
nlohmann::ordered_json derived_figures(const ModelDescription& m) {
  nlohmann::ordered_json d;
  rpr::with_model(m.scheme, m.parameters, [&](const auto& model) {
    const rpr::Vector3d zero = rpr::Vector3d::Zero();
    d["total_mass"] = model.total_mass();
    const rpr::Matrix3d M = rpr::mass_matrix(model, zero);
    d["mass_matrix_at_zero"] = nlohmann::ordered_json::array(
        {vec(M.row(0).transpose()), vec(M.row(1).transpose()), vec(M.row(2).transpose())});
    const rpr::Vector3d G = rpr::gravity_torque(model, zero);
    d["gravity_torque_at_zero"] = vec(G);
    d["motor_holding_torque_at_zero"] = vec(rpr::motor_torques(model, G));
    d["gripper_at_zero"] = vec(rpr::gripper_position(model, zero));
    return 0;
  });
  // The gripper's distance from joint 1's axis and its height: the links bound one of them (rpr::reach), the
  // other is set by the slide. One type per field, as the Python package's reach(): the bounded coordinate's name,
  // its interval and the interval's formulas.
  const rpr::Reach r = rpr::with_model(m.scheme, m.parameters, [](const auto& model) { return rpr::reach(model); });
  nlohmann::ordered_json reach;
  reach["bounded"] = r.bounded == rpr::Reach::Coordinate::radius ? "radius" : "height";
  reach["range"] = range(r.lower, r.upper);
  reach["formula"] = nlohmann::ordered_json::array({r.lower_formula, r.upper_formula});
  d["reach"] = reach;
  return d;
}

/// Throws InputError naming the first derived figure in \p j that is not finite (JSON would write it as null).
void require_finite_figures(const nlohmann::ordered_json& j, const std::string& path, const std::string& model) {
  if (j.is_number_float() && !std::isfinite(j.get<double>()))
    throw InputError(model + ": derived." + path +
                     " is not finite: the model's masses, inertias or lengths overflow it");
  if (j.is_object())
    for (auto it = j.begin(); it != j.end(); ++it)
      require_finite_figures(*it, path + (path.empty() ? "" : ".") + it.key(), model);
  if (j.is_array())
    for (std::size_t i = 0; i < j.size(); ++i)
      require_finite_figures(j[i], path + "[" + std::to_string(i) + "]", model);
}

}  // namespace

void add_check_command(CLI::App& app, Action& action) {
  auto opt = std::make_shared<CheckOptions>();
  CLI::App* cmd = app.add_subcommand(
      "check",
      "Validate a model and print it as JSON with every default filled in, with derived figures: total mass, mass "
      "matrix, gravity and motor holding torques and gripper position at q = 0, reach");
  opt->model.add_to(*cmd);
  cmd->add_option("--out", opt->out, "Also write the model with defaults filled in (a model file) here");
  cmd->callback([&action, opt]() {
    action = [opt]() {
      if (!opt->model.given()) throw UsageError("--model FILE or --scheme N is required");
      const ModelDescription m = opt->model.load();
      nlohmann::ordered_json doc;
      doc["model"] = model_to_json(m);
      doc["derived"] = derived_figures(m);
      require_finite_figures(doc["derived"], "", opt->model.file.empty() ? "the built-in model" : opt->model.file);
      if (!opt->out.empty()) {
        AtomicOutput out(opt->out);
        std::fputs(pretty_json(doc["model"]).c_str(), out.file());
        out.commit();
      }
      std::fputs(pretty_json(doc).c_str(), stdout);
      return 0;
    };
  });
}

}  // namespace rpr_tool
