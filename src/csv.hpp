/// \file csv.hpp
/// \brief Numeric CSV files of the rpr tool: strict reading (every error names file and line) and writing with %.17g
/// through a temporary file that is renamed into place only when complete.
#pragma once

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include "errors.hpp"

namespace rpr_tool {

/// \brief A numeric table read from a CSV file.
struct CsvTable {
  std::string path;
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
  std::vector<long> lines;  ///< the 1-based line number of each row in the file

  /// Index of column \p name, or -1.
  int column(const std::string& name) const {
    for (std::size_t i = 0; i < header.size(); ++i)
      if (header[i] == name) return static_cast<int>(i);
    return -1;
  }
  /// "file:line" of row \p r.
  std::string where(std::size_t r) const { return path + ":" + std::to_string(lines[r]); }
};

/// \brief The shortest of %.15g, %.16g, %.17g that reads back as \p x (numbers in messages).
inline std::string format_g(double x) {
  char buf[40];
  for (int digits = 15; digits <= 17; ++digits) {
    std::snprintf(buf, sizeof buf, "%.*g", digits, x);
    if (std::strtod(buf, nullptr) == x) break;
  }
  return buf;
}

/// \brief \p x to 6 significant digits (derived numbers in messages: bounds, limits).
inline std::string format_short(double x) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.6g", x);
  return buf;
}

/// \brief \p x > 0 rounded up to 6 significant digits (a minimum that, given back, is enough).
inline std::string format_up(double x) {
  if (!(x > 0) || !std::isfinite(x)) return format_short(x);
  const double unit = std::pow(10.0, std::floor(std::log10(x)) - 5);
  return format_short(std::ceil(x / unit * (1 - 1e-14)) * unit);
}

namespace csv_detail {

inline std::string trim(const std::string& s) {
  const char* ws = " \t\r";
  const std::size_t b = s.find_first_not_of(ws);
  if (b == std::string::npos) return {};
  return s.substr(b, s.find_last_not_of(ws) - b + 1);
}

inline std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    out.push_back(trim(line.substr(start, comma == std::string::npos ? std::string::npos : comma - start)));
    if (comma == std::string::npos) return out;
    start = comma + 1;
  }
}

inline std::string quoted(const std::string& s) { return "'" + (s.size() > 40 ? s.substr(0, 37) + "..." : s) + "'"; }

}  // namespace csv_detail

/// \brief Parses one CSV field as a finite number; returns an empty string on success, else the reason.
inline std::string parse_number(const std::string& field, double& value) {
  if (field.empty()) return "empty field";
  errno = 0;
  char* end = nullptr;
  value = std::strtod(field.c_str(), &end);
  if (end != field.c_str() + field.size()) return "not a number (" + csv_detail::quoted(field) + ")";
  // nan, inf and overflow (strtod gives inf) are refused; underflow to a subnormal or zero is a number.
  if (!std::isfinite(value)) return "not a finite number (" + csv_detail::quoted(field) + ")";
  return {};
}

/// \brief Reads a numeric CSV file: a header line of column names, then rows of numbers, comma-separated.
///
/// Spaces around fields are ignored; blank lines are skipped; a UTF-8 byte-order mark and CR-LF line ends are
/// accepted. \p check_header sees the column names before any row is read (and throws InputError to refuse them).
/// Throws InputError: "file: cannot open: ...", "file: empty", "file:17: expected 10 fields, got 9",
/// "file:17: column ddq2: not a number ('x')", "file: no data rows".
inline CsvTable read_csv(const std::string& path,
                         const std::function<void(const CsvTable&)>& check_header = nullptr) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open: " + std::strerror(errno));
  CsvTable table;
  table.path = path;
  std::string line;
  long number = 0;
  bool have_header = false;
  while (std::getline(in, line)) {
    ++number;
    if (number == 1 && line.rfind("\xEF\xBB\xBF", 0) == 0) line.erase(0, 3);
    if (csv_detail::trim(line).empty()) continue;
    std::vector<std::string> fields = csv_detail::split(line);
    if (!have_header) {
      for (std::size_t i = 0; i < fields.size(); ++i) {
        if (fields[i].empty())
          throw InputError(path + ":" + std::to_string(number) + ": header: column " + std::to_string(i + 1) +
                           " has no name");
        for (std::size_t k = 0; k < i; ++k)
          if (fields[k] == fields[i])
            throw InputError(path + ":" + std::to_string(number) + ": header: column " + fields[i] + " appears twice");
      }
      table.header = fields;
      have_header = true;
      if (check_header) check_header(table);
      continue;
    }
    if (fields.size() != table.header.size())
      throw InputError(path + ":" + std::to_string(number) + ": expected " + std::to_string(table.header.size()) +
                       " fields, got " + std::to_string(fields.size()));
    std::vector<double> row(fields.size());
    for (std::size_t i = 0; i < fields.size(); ++i) {
      const std::string reason = parse_number(fields[i], row[i]);
      if (!reason.empty())
        throw InputError(path + ":" + std::to_string(number) + ": column " + table.header[i] + ": " + reason);
    }
    table.rows.push_back(std::move(row));
    table.lines.push_back(number);
  }
  if (in.bad()) throw InputError(path + ": read error");
  if (!have_header) throw InputError(path + ": empty file (expected a header line of column names)");
  if (table.rows.empty()) throw InputError(path + ": no data rows after the header");
  return table;
}

/// \brief An output file written to a temporary in the same directory and renamed into place by commit().
/// If commit() is not reached (an error), the destructor removes the temporary: no partial output is left behind.
class AtomicOutput {
 public:
  explicit AtomicOutput(std::string path) : path_(std::move(path)) {
    std::string tmpl = path_ + ".tmp-XXXXXX";
    std::vector<char> name(tmpl.begin(), tmpl.end());
    name.push_back('\0');
    const int fd = ::mkstemp(name.data());
    if (fd < 0) throw InputError(path_ + ": cannot create the output file: " + std::strerror(errno));
    temp_ = name.data();
    file_ = ::fdopen(fd, "w");
    if (!file_) {
      ::close(fd);
      std::remove(temp_.c_str());
      throw InputError(path_ + ": cannot create the output file: " + std::strerror(errno));
    }
  }
  AtomicOutput(const AtomicOutput&) = delete;
  AtomicOutput& operator=(const AtomicOutput&) = delete;
  ~AtomicOutput() {
    if (file_) std::fclose(file_);
    if (!committed_) std::remove(temp_.c_str());
  }

  std::FILE* file() { return file_; }
  const std::string& path() const { return path_; }

  /// Flushes, closes and renames the temporary to the final name (mode 0644 less the umask, like a new file).
  void commit() {
    const bool write_error = std::ferror(file_) != 0;
    const int closed = std::fclose(file_);
    file_ = nullptr;
    if (write_error || closed != 0) throw InputError(path_ + ": write error: " + std::strerror(errno));
    const mode_t mask = ::umask(0);
    ::umask(mask);
    ::chmod(temp_.c_str(), 0666 & ~mask);
    if (std::rename(temp_.c_str(), path_.c_str()) != 0)
      throw InputError(path_ + ": cannot write the output file: " + std::strerror(errno));
    committed_ = true;
  }

 private:
  std::string path_, temp_;
  std::FILE* file_ = nullptr;
  bool committed_ = false;
};

/// \brief Writes a CSV: a header line, then rows of numbers formatted with %.17g (round-trip exact).
class CsvWriter {
 public:
  CsvWriter(std::FILE* f, const std::vector<std::string>& header) : f_(f) {
    for (std::size_t i = 0; i < header.size(); ++i) std::fprintf(f_, "%s%s", i ? "," : "", header[i].c_str());
    std::fputc('\n', f_);
  }
  void row(const std::vector<double>& values) {
    // + 0.0 writes a negative zero (e.g. -80 * 0) as 0.
    for (std::size_t i = 0; i < values.size(); ++i) std::fprintf(f_, "%s%.17g", i ? "," : "", values[i] + 0.0);
    std::fputc('\n', f_);
  }

 private:
  std::FILE* f_;
};

}  // namespace rpr_tool
