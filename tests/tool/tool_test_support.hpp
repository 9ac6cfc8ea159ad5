// Support for the tests of the rpr tool: scratch directories in the build tree (one per test case, so that ctest can
// run test cases in parallel), files, and running the built rpr program.
#pragma once

#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace rpr_tool_test {

namespace fs = std::filesystem;

/// A fresh, empty directory build/.../work/<name>.
inline fs::path work_dir(const std::string& name) {
  const fs::path dir = fs::path(RPR_TOOL_TEST_WORK_DIR) / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

inline fs::path data_file(const std::string& name) { return fs::path(RPR_TOOL_TEST_DATA_DIR) / name; }

inline void write_file(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

inline std::string read_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// The names of the files in \p dir.
inline std::vector<std::string> list_dir(const fs::path& dir) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) out.push_back(e.path().filename().string());
  return out;
}

struct RunResult {
  int exit_code = -1;
  std::string out, err;
  /// The lines of stderr.
  std::vector<std::string> err_lines() const {
    std::vector<std::string> lines;
    std::istringstream s(err);
    for (std::string l; std::getline(s, l);) lines.push_back(l);
    return lines;
  }
};

#ifdef RPR_TOOL_EXE
/// Runs `rpr <args>` in \p dir (args are passed to /bin/sh as written), capturing exit code, stdout and stderr.
inline RunResult run_rpr(const fs::path& dir, const std::string& args) {
  const std::string out = (dir / ".stdout").string(), err = (dir / ".stderr").string();
  const std::string cmd =
      "cd '" + dir.string() + "' && '" + std::string(RPR_TOOL_EXE) + "' " + args + " > '" + out + "' 2> '" + err + "'";
  const int status = std::system(cmd.c_str());
  RunResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = read_file(out);
  r.err = read_file(err);
  fs::remove(out);
  fs::remove(err);
  return r;
}
#endif

}  // namespace rpr_tool_test
