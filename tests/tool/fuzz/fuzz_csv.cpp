// libFuzzer target: the CSV reader and the trajectory reader on any bytes (written to a scratch file, as the tool
// reads files). Every input must be read to its end or refused with an InputError naming the file and line; a value
// read must be finite; nothing else may escape. Built with -DRPR_LIBFUZZER=ON (clang): tests/tool/fuzz/README.md.
#include <unistd.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "csv.hpp"
#include "trajectory.hpp"

namespace {

const std::string& scratch_file() {
  static const std::string path = "/tmp/rpr_fuzz_csv_" + std::to_string(::getpid()) + ".csv";
  return path;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string& path = scratch_file();
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) std::abort();
  std::fwrite(data, 1, size, f);
  std::fclose(f);
  try {
    rpr_tool::CsvReader csv(path);
    std::vector<double> row(csv.header().size());
    while (csv.next(row.data()))
      for (double x : row)
        if (!std::isfinite(x)) std::abort();
  } catch (const rpr_tool::InputError&) {
  }
  try {
    rpr_tool::TrajectoryReader traj(path);
    rpr_tool::TrajectorySample s;
    double last = -INFINITY;
    while (traj.next(s)) {
      if (!(s.t > last) || !s.q.allFinite()) std::abort();
      last = s.t;
    }
  } catch (const rpr_tool::InputError&) {
  }
  return 0;
}
