/// \file cli_common.hpp
/// \brief What the subcommands of the rpr tool share: the model choice (--model FILE or --scheme N), lists of three
/// numbers on the command line, and the registry of subcommands.
#pragma once

#include <CLI/CLI.hpp>
#include <cmath>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "csv.hpp"
#include "errors.hpp"
#include "rpr/io/model_file.hpp"
#include "rpr/rpr.hpp"

namespace rpr_tool {

/// \brief --model FILE or --scheme N (a built-in default model, rpr::example_parameters(N)).
struct ModelChoice {
  std::string file;
  int scheme = 0;
  CLI::Option* file_option = nullptr;
  CLI::Option* scheme_option = nullptr;

  /// Adds both options to \p cmd (mutually exclusive).
  void add_to(CLI::App& cmd) {
    file_option = cmd.add_option("--model", file, "Model file (JSON, docs/tool.md \"Model file\")");
    scheme_option = cmd.add_option("--scheme", scheme,
                                   "Use the built-in default model of scheme " + rpr::scheme_numbers() +
                                       " instead of a model file")
                        ->check(CLI::Range(1, rpr::kSchemeCount));
    file_option->excludes(scheme_option);
  }
  bool given() const { return file_option->count() > 0 || scheme_option->count() > 0; }

  /// The model: read and checked from the file, or the built-in one. Throws UsageError if neither option was given.
  rpr::ModelDescription load() const {
    if (file_option->count() > 0) return rpr::read_model_file(file);
    if (scheme_option->count() > 0) return rpr::builtin_model(scheme);
    throw UsageError("--model FILE or --scheme N is required");
  }
};

/// \brief The largest magnitude of a number in a list on the command line: joint positions and velocities, gripper
/// positions, speed and acceleration limits, motor torques, gains (docs/tool.md, "Numbers on the command line").
/// Beyond any arm's datasheet, and far enough from overflow that what is computed from such numbers stays finite.
constexpr double kMaxListValue = 1e6;
/// The longest duration on the command line [s] (about 30 years).
constexpr double kMaxDuration = 1e9;
/// The most rows a command writes.
constexpr double kMaxRows = 1e9;

/// \brief Parses "a,b,c" (three finite numbers, each of magnitude at most kMaxListValue) given to option \p name;
/// throws UsageError otherwise.
inline rpr::Vector3d parse_triplet(const std::string& text, const std::string& name) {
  rpr::Vector3d v;
  std::size_t start = 0;
  int count = 0;
  std::string problem;
  while (true) {
    const std::size_t comma = text.find(',', start);
    const std::string field =
        csv_text::trim(text.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
    double x = 0;
    const std::string reason = parse_number(field, x);
    if (!reason.empty() && problem.empty()) problem = "value " + std::to_string(count + 1) + ": " + reason;
    if (count < 3) v(count) = x;
    ++count;
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  if (count != 3)
    throw UsageError(name + ": expected 3 comma-separated numbers, e.g. 0,0.5,0 (got " + std::to_string(count) +
                     " in '" + text + "')");
  if (!problem.empty()) throw UsageError(name + ": " + problem);
  for (int j = 0; j < 3; ++j)
    if (!(std::abs(v(j)) <= kMaxListValue))
      throw UsageError(name + ": value " + std::to_string(j + 1) + " must have a magnitude of at most 1e6 (got " +
                       format_g(v(j)) + ")");
  return v;
}

/// \brief Like parse_triplet() and each value must be > 0.
inline rpr::Vector3d parse_positive_triplet(const std::string& text, const std::string& name) {
  const rpr::Vector3d v = parse_triplet(text, name);
  for (int j = 0; j < 3; ++j)
    if (!(v(j) > 0))
      throw UsageError(name + ": value " + std::to_string(j + 1) + " must be > 0 (got " + format_g(v(j)) + ")");
  return v;
}

/// \brief A checked positive number option.
inline void require_positive_option(double x, const std::string& name) {
  if (!(x > 0) || !std::isfinite(x)) throw UsageError(name + ": must be a number > 0 (got " + format_g(x) + ")");
}

/// \brief A checked number option in [lo, hi].
inline void require_option_in(double x, double lo, double hi, const std::string& name) {
  if (!(x >= lo && x <= hi))
    throw UsageError(name + ": must lie in [" + format_g(lo) + ", " + format_g(hi) + "] (got " + format_g(x) + ")");
}

/// \brief A checked duration option: > 0 and at most kMaxDuration.
inline void require_duration_option(double x, const std::string& name) {
  require_positive_option(x, name);
  if (x > kMaxDuration) throw UsageError(name + ": must be at most 1e9 s (got " + format_g(x) + ")");
}

/// \brief Rows every \p dt (option \p name) over \p duration: at most kMaxRows of them (UsageError otherwise).
inline void require_row_count(double duration, double dt, const std::string& name, const std::string& rows) {
  if (!(duration / dt <= kMaxRows))
    throw UsageError(name + ": " + format_g(dt) + " s gives more than 10^9 " + rows + " over " + format_g(duration) +
                     " s");
}

/// What a subcommand does once the command line is parsed (returns the exit code).
using Action = std::function<int()>;

// The subcommands (one source file each). Each adds itself to \p app and sets \p action when it is chosen.
void add_loads_command(CLI::App& app, Action& action);
void add_select_command(CLI::App& app, Action& action);
void add_trajectory_command(CLI::App& app, Action& action);
void add_check_command(CLI::App& app, Action& action);
void add_export_command(CLI::App& app, Action& action);
#ifdef RPR_TOOL_HAS_IMPORT
void add_import_command(CLI::App& app, Action& action);
#endif
#ifdef RPR_TOOL_HAS_SIMULATE
void add_simulate_command(CLI::App& app, Action& action);
#endif

}  // namespace rpr_tool
