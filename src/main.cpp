// rpr: the command-line tool of the rpr library (docs/tool.md). Drive loads along a motion, point-to-point
// trajectories, simulation and model checks, for sizing drives and checking designs without writing C++.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include <string>

#include "cli_common.hpp"
#include "errors.hpp"
#include "rpr/core/version.hpp"

namespace {

/// One line: newlines of a multi-line message become "; ".
std::string one_line(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  for (std::size_t i = 0; (i = s.find('\n', i)) != std::string::npos;) s.replace(i, 1, "; ");
  return s;
}

void report(const std::string& message) { std::fprintf(stderr, "%s\n", one_line(message).c_str()); }

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"rpr: kinematics and dynamics of three-link R-P-R manipulators (docs/tool.md)", "rpr"};
  app.set_version_flag("--version", std::string("rpr ") + RPR_VERSION_STRING);
  app.require_subcommand(1);
  app.fallthrough(false);
  rpr_tool::Action action;
  rpr_tool::add_loads_command(app, action);
  rpr_tool::add_select_command(app, action);
  rpr_tool::add_trajectory_command(app, action);
#ifdef RPR_TOOL_HAS_SIMULATE
  rpr_tool::add_simulate_command(app, action);
#endif
  rpr_tool::add_check_command(app, action);
  rpr_tool::add_export_command(app, action);
#ifdef RPR_TOOL_HAS_IMPORT
  rpr_tool::add_import_command(app, action);
#endif

  std::string command = "rpr";
  if (argc > 1 && argv[1][0] != '-') {
    std::string names;
    bool known = false;
    for (const CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) {
      names += (names.empty() ? "" : ", ") + sub->get_name();
      known = known || sub->get_name() == argv[1];
    }
    if (!known) {
      report("rpr: unknown command '" + std::string(argv[1]) + "' (the commands are: " + names + ") (see rpr --help)");
      return rpr_tool::kExitUsage;
    }
  }
  try {
    app.parse(argc, argv);
    for (const CLI::App* sub : app.get_subcommands()) command += " " + sub->get_name();
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
    for (const CLI::App* sub : app.get_subcommands()) command += " " + sub->get_name();
    report(command + ": " + e.what() + " (see " + command + " --help)");
    return rpr_tool::kExitUsage;
  }
  try {
    return action();
  } catch (const rpr_tool::UsageError& e) {
    report(command + ": " + e.what() + " (see " + command + " --help)");
    return rpr_tool::kExitUsage;
  } catch (const rpr_tool::InputError& e) {
    report(e.what());
    return rpr_tool::kExitInput;
  } catch (const rpr::FileError& e) {
    report(e.what());
    return rpr_tool::kExitInput;
  } catch (const rpr_tool::SimulationFailed& e) {
    report(e.what());
    return rpr_tool::kExitSimulation;
  } catch (const rpr::ParameterError& e) {
    report(command + ": " + e.what());
    return rpr_tool::kExitInput;
  } catch (const std::exception& e) {
    report(command + ": internal error: " + e.what());
    return rpr_tool::kExitInternal;
  }
}
