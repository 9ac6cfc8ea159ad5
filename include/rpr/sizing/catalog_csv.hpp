/// \file catalog_csv.hpp
/// \brief The reader of part catalogs in CSV (MGDB's columns, rpr/sizing/catalog.hpp): a motors file, a gearboxes
/// file and, optionally, a compatibility file.
///
/// The CSV is plain: one header line, fields separated by commas, no quoting (a `"` is refused), blank lines and
/// lines starting with `#` skipped, CRLF line ends tolerated, spaces around a field dropped. Columns are found by
/// their header name (for_each_motor_column(), for_each_gearbox_column()); a required column missing from the header
/// is an error, an optional one may be absent, a column the reader does not know (`source` of the compatibility
/// file, MGDB's `type` of a motor, `L`, `omega_nl`, ...) is ignored. A value: an empty field is "not given" (never
/// guessed), and so are MGDB's `NaN`/`nan`, and for a limit `Inf`/`inf` (no limit); a number is the whole field read
/// by strtod, finite, inside its range (catalog_ranges()). A motor row without `max_cont_torque` but with MGDB's
/// `I_nom` [A] gets max_cont_torque = k_t I_nom.
///
/// The compatibility file has the header `motor,gearboxes` (an optional `source` column and any other column are
/// ignored; MGDB's header-less files need that line added). Each row names a motor key and, in one field separated
/// by spaces, the gearbox keys or prefix patterns (`HD_CSF*`) that fit it. A motor without a row fits no gearbox.
///
/// Every error is an rpr::FileError whose message names the place:
/// `FILE:LINE: column NAME (K): WHAT (got "TEXT")` (K the 1-based column number), or `FILE:LINE: WHAT`, or
/// `FILE: WHAT` for the file as a whole.
#pragma once

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

#include "rpr/core/errors.hpp"
#include "rpr/sizing/catalog.hpp"

namespace rpr {

/// \brief Reads a catalog from its files.
/// \param motors_csv the motors file (MGDB's motor columns).
/// \param gearboxes_csv the gearboxes file (MGDB's gearbox columns).
/// \param compatibility_csv the compatibility file (header `motor,gearboxes`), or none: every motor fits every
///        gearbox (Catalog::compatible empty).
/// \throws rpr::FileError if a file cannot be opened or read, or what it holds is invalid (the message names the
///         file, line and column).
inline Catalog read_catalog(const std::string& motors_csv, const std::string& gearboxes_csv,
                            const std::optional<std::string>& compatibility_csv = std::nullopt);

/// \brief Reads a catalog from the texts of its files (read_catalog() without the files).
/// \param motors_text the motors file's text.
/// \param motors_name the name messages give it (and Catalog::motors_file).
/// \param gearboxes_text the gearboxes file's text.
/// \param gearboxes_name the name messages give it (and Catalog::gearboxes_file).
/// \param compat_text the compatibility file's text, or none: every motor fits every gearbox.
/// \param compat_name the name messages give it (and Catalog::compatibility_file, if \p compat_text is given).
/// \throws rpr::FileError if what a text holds is invalid (the message names the file, line and column).
inline Catalog parse_catalog(const std::string& motors_text, const std::string& motors_name,
                             const std::string& gearboxes_text, const std::string& gearboxes_name,
                             const std::optional<std::string>& compat_text, const std::string& compat_name);

// ---- implementation ------------------------------------------------------------------------------------------------

namespace detail {

/// One row of a CSV file: its 1-based line and its trimmed fields.
struct CsvRow {
  std::size_t line = 0;
  std::vector<std::string> fields;
};

/// A CSV file: its header and rows, every row as many fields as the header.
struct CsvTable {
  std::string file;
  std::size_t header_line = 0;
  std::vector<std::string> header;
  std::vector<CsvRow> rows;

  /// The 0-based index of the column \p name, if the header has it.
  std::optional<std::size_t> column(const std::string& name) const {
    for (std::size_t i = 0; i < header.size(); ++i)
      if (header[i] == name) return i;
    return std::nullopt;
  }
};

inline std::string csv_trim(const std::string& s) {
  const std::size_t first = s.find_first_not_of(" \t");
  if (first == std::string::npos) return "";
  const std::size_t last = s.find_last_not_of(" \t");
  return s.substr(first, last - first + 1);
}

inline FileError csv_line_error(const std::string& file, std::size_t line, const std::string& what) {
  return FileError(file + ":" + std::to_string(line) + ": " + what);
}

/// An error about column \p col of \p row, quoting \p text.
inline FileError csv_field_error(const CsvTable& t, const CsvRow& row, std::size_t col, const std::string& what,
                                 const std::string& text) {
  return csv_line_error(t.file, row.line,
                        "column " + t.header[col] + " (" + std::to_string(col + 1) + "): " + what + " (got \"" +
                            text + "\")");
}

/// An error about column \p col of \p row, quoting the field.
inline FileError csv_field_error(const CsvTable& t, const CsvRow& row, std::size_t col, const std::string& what) {
  return csv_field_error(t, row, col, what, row.fields[col]);
}

/// Splits \p text into a header and rows (the rules of the file comment above); \p check_header(table) runs on the
/// header before any row is read, so that a wrong header is reported as such rather than as rows of the wrong length.
template <typename CheckHeader>
CsvTable parse_csv_table(const std::string& text, const std::string& file, CheckHeader check_header) {
  CsvTable t;
  t.file = file;
  bool have_header = false;
  std::size_t number = 0;
  std::size_t pos = 0;
  while (pos < text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    std::string line = text.substr(pos, end - pos);
    pos = end + 1;
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (number == 1 && line.compare(0, 3, "\xEF\xBB\xBF") == 0) line.erase(0, 3);  // a UTF-8 byte-order mark
    const std::string trimmed = csv_trim(line);
    if (trimmed.empty() || trimmed[0] == '#') continue;

    CsvRow row;
    row.line = number;
    std::size_t start = 0;
    while (true) {
      const std::size_t comma = line.find(',', start);
      const std::size_t length = comma == std::string::npos ? std::string::npos : comma - start;
      row.fields.push_back(csv_trim(line.substr(start, length)));
      if (comma == std::string::npos) break;
      start = comma + 1;
    }
    for (std::size_t i = 0; i < row.fields.size(); ++i) {
      if (row.fields[i].find('"') == std::string::npos) continue;
      if (have_header && i < t.header.size())
        throw csv_field_error(t, row, i, "quoted fields are not supported");
      throw csv_line_error(file, number, "quoted fields are not supported (got \"" + row.fields[i] + "\")");
    }
    if (!have_header) {
      for (std::size_t i = 0; i < row.fields.size(); ++i) {
        if (row.fields[i].empty())
          throw csv_line_error(file, number, "the header's column " + std::to_string(i + 1) + " has no name");
        for (std::size_t k = 0; k < i; ++k)
          if (row.fields[k] == row.fields[i])
            throw csv_line_error(file, number,
                                 "the header names column " + row.fields[i] + " twice (columns " +
                                     std::to_string(k + 1) + " and " + std::to_string(i + 1) + ")");
      }
      t.header = std::move(row.fields);
      t.header_line = number;
      have_header = true;
      check_header(static_cast<const CsvTable&>(t));
      continue;
    }
    if (row.fields.size() != t.header.size())
      throw csv_line_error(file, number,
                           std::to_string(row.fields.size()) + " fields where the header (line " +
                               std::to_string(t.header_line) + ") has " + std::to_string(t.header.size()));
    t.rows.push_back(std::move(row));
  }
  if (!have_header) throw FileError(file + ": no header line (the file has no line that is not blank or a comment)");
  return t;
}

/// The header must name every column that is not optional.
inline void require_column(const CsvTable& t, const ColumnInfo& c, const char* alternative = nullptr) {
  if (c.required == ColumnRule::optional || t.column(c.name)) return;
  if (alternative != nullptr && t.column(alternative)) return;
  throw csv_line_error(t.file, t.header_line,
                       std::string("the header has no column ") + c.name +
                           (alternative != nullptr ? std::string(" (nor ") + alternative + ")" : std::string()) +
                           ", a required column");
}

/// The number in column \p col of \p row, or none (empty, `NaN`/`nan`, and for a limit `Inf`/`inf`).
inline std::optional<double> catalog_number(const CsvTable& t, const CsvRow& row, std::size_t col,
                                            const ColumnInfo& c) {
  const std::string& s = row.fields[col];
  if (s.empty() || s == "NaN" || s == "nan") return std::nullopt;
  if (s == "Inf" || s == "inf") {
    if (catalog_range(c.quantity).infinite_is_none) return std::nullopt;
    throw csv_field_error(t, row, col, "only a limit may be infinite (Inf: no limit)");
  }
  char* end = nullptr;
  const double x = std::strtod(s.c_str(), &end);
  if (end == s.c_str() || *end != '\0') throw csv_field_error(t, row, col, "not a number");
  if (!std::isfinite(x)) throw csv_field_error(t, row, col, "not a finite number");
  const std::string problem = catalog_value_problem(c.name, c.quantity, x);
  if (!problem.empty()) throw csv_field_error(t, row, col, problem);
  return x;
}

/// Reads column \p c of \p row into \p part.*member (a text, a number with a default, or an optional number).
template <typename Part, typename M>
void read_catalog_field(const CsvTable& t, const CsvRow& row, const ColumnInfo& c, Part& part, M Part::*member) {
  const std::optional<std::size_t> col = t.column(c.name);
  if (!col) return;  // an optional column the file does not have (require_column() checked the others)
  const bool required = c.required == ColumnRule::every_row;
  if constexpr (std::is_same<M, std::string>::value) {
    if (required && row.fields[*col].empty()) throw csv_field_error(t, row, *col, "every row must give a value");
    part.*member = row.fields[*col];
  } else {
    const std::optional<double> x = catalog_number(t, row, *col, c);
    if (required && !x) throw csv_field_error(t, row, *col, "every row must give a value");
    if constexpr (std::is_same<M, std::optional<double>>::value) {
      part.*member = x;
    } else if (x) {
      part.*member = static_cast<M>(*x);
    }
  }
}

/// A key must be unique in its file and free of `*`, `/` and `\`.
inline void check_catalog_key(const CsvTable& t, const CsvRow& row, const std::string& key,
                              std::map<std::string, std::size_t>& lines) {
  const std::size_t col = *t.column("key");
  if (key.find_first_of("*/\\") != std::string::npos)
    throw csv_field_error(t, row, col, "a key may not contain *, / or \\");
  const auto seen = lines.find(key);
  if (seen != lines.end())
    throw csv_field_error(t, row, col,
                          "duplicate key: lines " + std::to_string(seen->second) + " and " + std::to_string(row.line) +
                              " both have it");
  lines[key] = row.line;
}

/// The peak torque must not be below the continuous one.
inline void check_torque_order(const CsvTable& t, const CsvRow& row, const std::optional<double>& max_int,
                               const std::optional<double>& max_cont, const char* unit, const char* cont_what) {
  if (!max_int || !max_cont || *max_int >= *max_cont) return;
  throw csv_field_error(t, row, *t.column("max_int_torque"),
                        "max_int_torque " + format_number(*max_int) + " " + unit + " is below " + cont_what + " " +
                            format_number(*max_cont) + " " + unit + " (the peak torque must be >= the continuous one)");
}

/// The header of a motors file must name every required column.
inline void check_motor_header(const CsvTable& t) {
  for_each_motor_column([&](const ColumnInfo& c, auto) {
    require_column(t, c, std::string(c.name) == "max_cont_torque" ? motor_nominal_current_column().name : nullptr);
  });
}

/// The parts of a catalog file, a row each: every column of \p for_each_column read (read_catalog_field()), the key
/// checked unique, then \p finish_row(row, part) for what the part's own kind adds.
template <typename Part, typename ForEachColumn, typename FinishRow>
std::vector<Part> read_part_rows(const CsvTable& t, const char* what, ForEachColumn for_each_column,
                                 FinishRow finish_row) {
  if (t.rows.empty()) throw FileError(t.file + ": no " + what + " rows (an empty catalog)");
  std::map<std::string, std::size_t> lines;
  std::vector<Part> parts;
  for (const CsvRow& row : t.rows) {
    Part part;
    part.line = row.line;
    for_each_column([&](const ColumnInfo& c, auto member) { read_catalog_field(t, row, c, part, member); });
    check_catalog_key(t, row, part.key, lines);
    finish_row(row, part);
    parts.push_back(std::move(part));
  }
  return parts;
}

/// The motors: max_cont_torque from k_t I_nom where a row gives I_nom and no max_cont_torque.
inline std::vector<MotorPart> read_motor_rows(const CsvTable& t) {
  const ColumnInfo i_nom = motor_nominal_current_column();
  const std::optional<std::size_t> i_nom_col = t.column(i_nom.name);
  const auto columns = [](auto&& f) { for_each_motor_column(f); };
  return read_part_rows<MotorPart>(t, "motor", columns, [&](const CsvRow& row, MotorPart& m) {
    const char* cont_what = "max_cont_torque";
    if (i_nom_col) {
      const std::optional<double> current = catalog_number(t, row, *i_nom_col, i_nom);
      if (current && !m.max_cont_torque) {
        if (!m.torque_constant)
          throw csv_field_error(t, row, *i_nom_col,
                                "I_nom gives max_cont_torque = k_t x I_nom, and this row has no k_t value");
        const double torque = *m.torque_constant * *current;
        const std::string problem =
            catalog_value_problem("max_cont_torque (k_t x I_nom)", CatalogQuantity::motor_torque, torque);
        if (!problem.empty()) throw csv_field_error(t, row, *i_nom_col, problem);
        m.max_cont_torque = torque;
        cont_what = "max_cont_torque (k_t x I_nom)";
      }
    }
    check_torque_order(t, row, m.max_int_torque, m.max_cont_torque, "N m", cont_what);
  });
}

/// The header of a gearboxes file must name every required column.
inline void check_gearbox_header(const CsvTable& t) {
  for_each_gearbox_column([&](const ColumnInfo& c, auto) { require_column(t, c); });
}

/// The gearboxes: the kind of transmission from the type, the torque order in its unit.
inline std::vector<GearboxPart> read_gearbox_rows(const CsvTable& t) {
  const auto columns = [](auto&& f) { for_each_gearbox_column(f); };
  return read_part_rows<GearboxPart>(t, "gearbox", columns, [&](const CsvRow& row, GearboxPart& g) {
    g.kind = transmission_kind(g.type);
    check_torque_order(t, row, g.max_int_torque, g.max_cont_torque,
                       g.kind == TransmissionKind::linear ? "N" : "N m", "max_cont_torque");
  });
}

/// The header of a compatibility file must name the columns motor and gearboxes.
inline void check_compatibility_header(const CsvTable& t) {
  if (!t.column("motor") || !t.column("gearboxes")) {
    std::string header;
    for (const std::string& h : t.header) header += (header.empty() ? "" : ",") + h;
    throw csv_line_error(t.file, t.header_line,
                         "the header must name the columns motor and gearboxes (got \"" + header +
                             "\"); MGDB's header-less compatibility files need the line motor,gearboxes first");
  }
}

inline std::vector<std::vector<std::size_t>> read_compatibility_rows(const CsvTable& t,
                                                                     const std::vector<MotorPart>& motors,
                                                                     const std::vector<GearboxPart>& gearboxes) {
  const std::optional<std::size_t> motor_col = t.column("motor");
  const std::optional<std::size_t> gearboxes_col = t.column("gearboxes");
  std::map<std::string, std::size_t> motor_index;
  for (std::size_t i = 0; i < motors.size(); ++i) motor_index[motors[i].key] = i;
  std::vector<std::vector<std::size_t>> compatible(motors.size());
  std::vector<std::size_t> row_of(motors.size(), 0);  // the line of each motor's row, 0: none yet
  for (const CsvRow& row : t.rows) {
    const std::string& key = row.fields[*motor_col];
    if (key.empty()) throw csv_field_error(t, row, *motor_col, "every row must give a value");
    const auto found = motor_index.find(key);
    if (found == motor_index.end()) throw csv_field_error(t, row, *motor_col, "unknown motor key");
    const std::size_t m = found->second;
    if (row_of[m] != 0)
      throw csv_field_error(t, row, *motor_col,
                            "motor " + key + " is listed twice (lines " + std::to_string(row_of[m]) + " and " +
                                std::to_string(row.line) + ")");
    row_of[m] = row.line;
    std::istringstream patterns(row.fields[*gearboxes_col]);
    std::string pattern;
    while (patterns >> pattern) {
      const std::size_t star = pattern.find('*');
      if (star != std::string::npos && star + 1 != pattern.size())
        throw csv_field_error(t, row, *gearboxes_col, "a * may only end a key (a prefix wildcard)", pattern);
      const std::size_t before = compatible[m].size();
      for (std::size_t g = 0; g < gearboxes.size(); ++g)
        if (key_matches(pattern, gearboxes[g].key)) compatible[m].push_back(g);
      if (compatible[m].size() == before)
        throw csv_field_error(t, row, *gearboxes_col, pattern + " matches no gearbox key", pattern);
    }
    std::sort(compatible[m].begin(), compatible[m].end());
    compatible[m].erase(std::unique(compatible[m].begin(), compatible[m].end()), compatible[m].end());
  }
  return compatible;
}

inline std::string read_catalog_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FileError(path + ": cannot open: " + std::strerror(errno));
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw FileError(path + ": cannot read the catalog file");
  return text.str();
}

}  // namespace detail

inline Catalog parse_catalog(const std::string& motors_text, const std::string& motors_name,
                             const std::string& gearboxes_text, const std::string& gearboxes_name,
                             const std::optional<std::string>& compat_text, const std::string& compat_name) {
  Catalog c;
  c.motors_file = motors_name;
  c.gearboxes_file = gearboxes_name;
  c.motors = detail::read_motor_rows(detail::parse_csv_table(motors_text, motors_name, detail::check_motor_header));
  c.gearboxes =
      detail::read_gearbox_rows(detail::parse_csv_table(gearboxes_text, gearboxes_name, detail::check_gearbox_header));
  if (compat_text) {
    c.compatibility_file = compat_name;
    c.compatible = detail::read_compatibility_rows(
        detail::parse_csv_table(*compat_text, compat_name, detail::check_compatibility_header), c.motors, c.gearboxes);
  }
  return c;
}

inline Catalog read_catalog(const std::string& motors_csv, const std::string& gearboxes_csv,
                            const std::optional<std::string>& compatibility_csv) {
  const std::string motors = detail::read_catalog_file(motors_csv);
  const std::string gearboxes = detail::read_catalog_file(gearboxes_csv);
  std::optional<std::string> compat;
  if (compatibility_csv) compat = detail::read_catalog_file(*compatibility_csv);
  return parse_catalog(motors, motors_csv, gearboxes, gearboxes_csv, compat, compatibility_csv.value_or(""));
}

}  // namespace rpr
