// The CSV reader and writer, the splines and the trajectory reader of the rpr tool.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string_view>

#include "csv.hpp"
#include "loads.hpp"
#include "read_ahead.hpp"
#include "spline.hpp"
#include "tool_test_support.hpp"
#include "trajectory.hpp"

namespace fs = std::filesystem;
using rpr_tool_test::write_file;

namespace {

/// The InputError message of reading \p text as a trajectory CSV (empty if none), with the directory removed.
std::string trajectory_error(const fs::path& dir, const std::string& text) {
  const fs::path path = dir / "traj.csv";
  write_file(path, text);
  try {
    rpr_tool::read_trajectory_csv(path.string());
  } catch (const rpr_tool::InputError& e) {
    std::string m = e.what();
    const std::string prefix = dir.string() + "/";
    return m.rfind(prefix, 0) == 0 ? m.substr(prefix.size()) : m;
  }
  return {};
}

}  // namespace

TEST_CASE("CSV: numbers", "[tool][csv]") {
  double x = 0;
  CHECK(rpr_tool::parse_number("1.5", x).empty());
  CHECK(x == 1.5);
  CHECK(rpr_tool::parse_number("-2e-3", x).empty());
  CHECK(x == -2e-3);
  CHECK(rpr_tool::parse_number("1e-320", x).empty());  // subnormal: a number
  CHECK(rpr_tool::parse_number("", x) == "empty field");
  CHECK(rpr_tool::parse_number("abc", x) == "not a number ('abc')");
  CHECK(rpr_tool::parse_number("1.5x", x) == "not a number ('1.5x')");
  CHECK(rpr_tool::parse_number("nan", x) == "not a finite number ('nan')");
  CHECK(rpr_tool::parse_number("-inf", x) == "not a finite number ('-inf')");
  CHECK(rpr_tool::parse_number("1e999", x) == "not a finite number ('1e999')");
  CHECK(rpr_tool::format_g(0.1) == "0.1");
  CHECK(rpr_tool::format_g(1.0 / 3.0) == "0.3333333333333333");
  CHECK(rpr_tool::format_g(-0.8) == "-0.8");
}

TEST_CASE("CSV: numbers not in from_chars' syntax are read as strtod reads them", "[tool][csv]") {
  double x = 0;
  CHECK(rpr_tool::parse_number("+1.5", x).empty());
  CHECK(x == 1.5);
  CHECK(rpr_tool::parse_number("0x10", x).empty());
  CHECK(x == 16);
  CHECK(rpr_tool::parse_number("1e-400", x).empty());  // underflow to zero: a number
  CHECK(x == 0);
  CHECK(rpr_tool::parse_number("+-1", x) == "not a number ('+-1')");
  CHECK(rpr_tool::parse_number("infinity", x) == "not a finite number ('infinity')");
  CHECK(rpr_tool::parse_number("1e", x) == "not a number ('1e')");
}

TEST_CASE("CSV: numbers are written in the shortest form that reads back exactly", "[tool][csv]") {
  auto written = [](double v) {
    char buf[32];
    return std::string(buf, rpr_tool::write_number(buf, v));
  };
  CHECK(written(0.1) == "0.1");
  CHECK(written(-0.0) == "0");
  CHECK(written(1e300) == "1e+300");
  CHECK(written(5e-324) == "5e-324");
  CHECK(written(1.0 / 3.0) == "0.3333333333333333");
  CHECK(written(-2.2250738585072014e-308) == "-2.2250738585072014e-308");  // the longest form: 24 characters
  // Random bit patterns (every finite one reads back as itself) and the parse of the reader takes them back.
  std::uint64_t state = 0x9E3779B97F4A7C15ull;
  int checked = 0;
  for (int k = 0; k < 200000; ++k) {
    state ^= state << 13;
    state ^= state >> 7;
    state ^= state << 17;
    double v;
    std::memcpy(&v, &state, sizeof v);
    if (!std::isfinite(v)) continue;
    char buf[32];
    char* end = rpr_tool::write_number(buf, v);
    REQUIRE(end - buf <= 24);
    double back = 0;
    REQUIRE(rpr_tool::parse_number(std::string_view(buf, static_cast<std::size_t>(end - buf)), back).empty());
    CHECK(back == v + 0.0);
    CHECK(std::strtod(std::string(buf, end).c_str(), nullptr) == v + 0.0);
    ++checked;
  }
  CHECK(checked > 190000);
}

TEST_CASE("CSV: a file of several read blocks streams row by row", "[tool][csv]") {
  const fs::path dir = rpr_tool_test::work_dir("csv_blocks");
  // About 3.4 MB: rows cross the 1 MiB blocks of the reader anywhere; the last line has no line end.
  std::string text = "a,b,c\n";
  const int rows = 60000;
  auto value = [](int k, int i) { return std::sin(0.001 * k + i) * std::pow(10.0, (k + i) % 7 - 3); };
  for (int k = 0; k < rows; ++k) {
    for (int i = 0; i < 3; ++i) text += (i ? "," : "") + rpr_tool::format_g(value(k, i));
    if (k % 1000 == 0) text += "\r\n\n";  // CR-LF, and a blank line (counted)
    if (k + 1 < rows) text += "\n";
  }
  write_file(dir / "big.csv", text);
  rpr_tool::CsvReader reader((dir / "big.csv").string());
  CHECK(reader.header() == std::vector<std::string>{"a", "b", "c"});
  double row[3];
  int k = 0, extra_lines = 0;
  while (reader.next(row)) {
    REQUIRE(k < rows);
    for (int i = 0; i < 3; ++i) REQUIRE(row[i] == value(k, i));
    CHECK(reader.line() == 2 + k + extra_lines);
    if (k % 1000 == 0) extra_lines += 2;
    ++k;
  }
  CHECK(k == rows);
  CHECK(reader.rows() == rows);
  // A line longer than 1 MiB is refused, naming it.
  write_file(dir / "long.csv", "a\n1\n" + std::string(std::size_t(1) << 21, '7') + "\n");
  rpr_tool::CsvReader long_reader((dir / "long.csv").string());
  CHECK(long_reader.next(row));
  try {
    long_reader.next(row);
    FAIL("no error");
  } catch (const rpr_tool::InputError& e) {
    CHECK(std::string(e.what()) == (dir / "long.csv").string() + ":3: line longer than 1048576 bytes");
  }
}

TEST_CASE("read ahead: blocks in order, the producer's error after the items before it", "[tool][csv]") {
  for (std::size_t block : {1u, 7u, 64u}) {
    int produced = 0;
    rpr_tool::ReadAhead<int> items(
        [&produced](int& item) {
          if (produced == 1000) throw rpr_tool::InputError("item 1000");
          item = produced++;
          return true;
        },
        block);
    int expected = 0;
    try {
      for (auto b = items.next(); b.second > 0; b = items.next())
        for (std::size_t i = 0; i < b.second; ++i) CHECK(b.first[i] == expected++);
      FAIL("no error");
    } catch (const rpr_tool::InputError& e) {
      CHECK(std::string(e.what()) == "item 1000");
    }
    CHECK(expected == 1000);
  }
  // An end without an error; and a consumer that stops early (the destructor stops the producer).
  rpr_tool::ReadAhead<int> three(
      [n = 0](int& item) mutable {
        item = 5;
        return n++ < 3;
      },
      2);
  auto b = three.next();
  REQUIRE(b.second == 2);
  CHECK(b.first[0] == 5);
  CHECK(three.next().second == 1);
  CHECK(three.next().second == 0);
  rpr_tool::ReadAhead<int> endless([](int& item) { return (item = 1); }, 16);
  CHECK(endless.next().second == 16);
}

TEST_CASE("loads: a non-finite load names the quantity and what it came from", "[tool][loads]") {
  rpr_tool::TrajectorySample s;
  s.qd = rpr::Vector3d(0.5, 1e300, 2);
  s.qdd = rpr::Vector3d(1, 2, 3);
  const rpr::Vector3d n(1e-10, 1e10, 1);
  rpr_tool::LoadSample l;
  l.tau = rpr::Vector3d(1e300, 1, 1);
  l.motor = l.tau.cwiseQuotient(n);
  l.speed = n.cwiseProduct(s.qd);
  l.power = l.motor.cwiseProduct(l.speed);
  CHECK(rpr_tool::non_finite_load(s, l, n) == "motor1 = tau1 / n1 overflows (tau1 = 1e+300, n1 = 1e-10)");
  l.motor(0) = 1;
  l.power(0) = 0.5;
  CHECK(rpr_tool::non_finite_load(s, l, n) == "speed2 = n2 dq2 overflows (n2 = 10000000000, dq2 = 1e+300)");
  l.speed(1) = 1;
  l.motor(2) = 1e200;
  l.speed(2) = 1e200;
  l.power = l.motor.cwiseProduct(l.speed);
  CHECK(rpr_tool::non_finite_load(s, l, n) == "power3 = motor3 speed3 overflows (motor3 = 1e+200, speed3 = 1e+200)");
  l.tau(1) = std::nan("");
  s.q(2) = -1e305;
  CHECK(rpr_tool::non_finite_load(s, l, n) ==
        "tau2 is not finite (nan): the inverse dynamics overflow with this sample's q3 = -1e+305 (its largest input)");
  s.q(2) = 0.25;  // moderate inputs: the model's parameters are named
  s.qd(1) = 1.5;
  CHECK(rpr_tool::non_finite_load(s, l, n) ==
        "tau2 is not finite (nan): the inverse dynamics overflow with the model's masses, inertias, lengths or "
        "friction (this sample's largest input is ddq3 = 3)");
  l = rpr_tool::LoadSample{};
  CHECK(rpr_tool::non_finite_load(s, l, n).empty());
}

TEST_CASE("CSV: reading a trajectory - every kind of error with its line", "[tool][csv]") {
  const fs::path dir = rpr_tool_test::work_dir("csv_trajectory_errors");
  const std::string head = "t,q1,q2,q3,dq1,dq2,dq3,ddq1,ddq2,ddq3\n";
  const std::string row0 = "0,0,0,0,0,0,0,0,0,0\n", row1 = "0.1,0,0,0,0,0,0,0,0,0\n";
  CHECK(trajectory_error(dir, head + row0 + row1).empty());
  CHECK(trajectory_error(dir, "t,q1,q2,q3\n0,0,0,0\n1,1,1,1\n").empty());
  CHECK(trajectory_error(dir, "\xEF\xBB\xBFt , q1,q2,q3\r\n0, 0,0,0\r\n\r\n1,1,1,1\r\n\n")
            .empty());                                                     // BOM, CR-LF, spaces
  CHECK(trajectory_error(dir, "q3,q2,q1,t\n0,0,0,0\n1,1,1,1\n").empty());  // any column order
  CHECK(trajectory_error(dir, "") == "traj.csv: empty file (expected a header line of column names)");
  CHECK(trajectory_error(dir, head) == "traj.csv: no data rows after the header");
  CHECK(trajectory_error(dir, head + row0) == "traj.csv: a trajectory needs at least 2 rows (got 1)");
  CHECK(trajectory_error(dir, "t,q1,q2,q3,dq1,dq2,dq3,ddq1,ddq2,dqq3\n" + row0 + row1) ==
        "traj.csv:1: header: unknown column 'dqq3' (expected t,q1,q2,q3,dq1,dq2,dq3,ddq1,ddq2,ddq3 or t,q1,q2,q3)");
  CHECK(trajectory_error(dir, "t,q1,q2\n0,0,0\n1,1,1\n") == "traj.csv:1: header: missing column q3");
  CHECK(trajectory_error(dir, "t,q1,q2,q3,dq1,dq2,dq3\n0,0,0,0,0,0,0\n1,1,1,1,0,0,0\n") ==
        "traj.csv:1: header: missing column ddq1 (give all of dq1..ddq3, or only t,q1,q2,q3 to have them derived)");
  CHECK(trajectory_error(dir, "t,q1,q1,q3\n0,0,0,0\n") == "traj.csv:1: header: column q1 appears twice");
  CHECK(trajectory_error(dir, "t,q1,,q3\n0,0,0,0\n") == "traj.csv:1: header: column 3 has no name");
  CHECK(trajectory_error(dir, head + row0 + row1 + "0.2,0,0,0,0,0,0,0,x,0\n") ==
        "traj.csv:4: column ddq2: not a number ('x')");
  CHECK(trajectory_error(dir, head + row0 + "\n" + row1 + "0.2,0,0,0,0,0,0,0,x,0\n") ==
        "traj.csv:5: column ddq2: not a number ('x')");  // physical line numbers, blank lines counted
  CHECK(trajectory_error(dir, head + row0 + "0.1,0,0,inf,0,0,0,0,0,0\n") ==
        "traj.csv:3: column q3: not a finite number ('inf')");
  CHECK(trajectory_error(dir, head + row0 + "0.1,0,0,0,0,0,0,0,0\n") == "traj.csv:3: expected 10 fields, got 9");
  CHECK(trajectory_error(dir, head + row0 + "0.1,0,0,0,0,0,0,0,0,0,0\n") == "traj.csv:3: expected 10 fields, got 11");
  CHECK(trajectory_error(dir, head + row0 + "0.1,0,0,0,,0,0,0,0,0\n") == "traj.csv:3: column dq1: empty field");
  CHECK(trajectory_error(dir, head + row1 + row0) == "traj.csv:3: column t: not increasing (0 after 0.1)");
  CHECK(trajectory_error(dir, head + row0 + row0) == "traj.csv:3: column t: not increasing (0 after 0)");
  try {
    rpr_tool::read_trajectory_csv((dir / "missing.csv").string());
    FAIL("no error");
  } catch (const rpr_tool::InputError& e) {
    CHECK(std::string(e.what()) == (dir / "missing.csv").string() + ": cannot open: No such file or directory");
  }
}

TEST_CASE("CSV: written numbers round-trip - the output appears only on commit", "[tool][csv]") {
  const fs::path dir = rpr_tool_test::work_dir("csv_write");
  rpr_tool::Trajectory traj;
  for (int k = 0; k < 4; ++k) {
    traj.t.push_back(0.1 * k);
    traj.q.emplace_back(1.0 / 3.0 + k, -2e-17 * k, std::exp(1.0) * k);
    traj.qd.emplace_back(std::sqrt(2.0), -0.0, 1e300);
    traj.qdd.emplace_back(5e-324, 0.1, -7);
  }
  const fs::path path = dir / "out.csv";
  {
    rpr_tool::AtomicOutput out(path.string());
    rpr_tool::write_trajectory_csv(out.file(), traj);
    CHECK(!fs::exists(path));
    CHECK(rpr_tool_test::list_dir(dir).size() == 1);  // the temporary
    out.commit();
  }
  CHECK(rpr_tool_test::list_dir(dir) == std::vector<std::string>{"out.csv"});
  CHECK(rpr_tool_test::read_file(path).find("-0,") == std::string::npos);  // no negative zero
  const rpr_tool::Trajectory back = rpr_tool::read_trajectory_csv(path.string());
  REQUIRE(back.size() == traj.size());
  CHECK(!back.derived);
  for (std::size_t k = 0; k < traj.size(); ++k) {
    CHECK(back.t[k] == traj.t[k]);
    CHECK(back.q[k] == traj.q[k]);
    CHECK(back.qd[k] == traj.qd[k]);
    CHECK(back.qdd[k] == traj.qdd[k]);
  }
  {
    rpr_tool::AtomicOutput out((dir / "abandoned.csv").string());
    std::fputs("partial", out.file());
  }  // no commit: an error happened
  CHECK(rpr_tool_test::list_dir(dir) == std::vector<std::string>{"out.csv"});
}

TEST_CASE("spline: the not-a-knot cubic spline reproduces a cubic with its derivatives", "[tool][spline]") {
  auto f = [](double t) { return 0.3 - 1.2 * t + 0.7 * t * t - 2.1 * t * t * t; };
  auto fd = [](double t) { return -1.2 + 1.4 * t - 6.3 * t * t; };
  auto fdd = [](double t) { return 1.4 - 12.6 * t; };
  for (std::size_t n : {4u, 5u, 9u, 40u}) {
    // Uneven knots.
    std::vector<double> t, y;
    for (std::size_t k = 0; k < n; ++k) {
      const double x = static_cast<double>(k) / static_cast<double>(n - 1);
      t.push_back(1.5 * x + 0.2 * std::sin(3.0 * x));
      y.push_back(f(t.back()));
    }
    const rpr_tool::CubicSpline s(t, y);
    for (std::size_t k = 0; k < n; ++k) {
      const rpr_tool::Point p = s.at_knot(k);
      CHECK(p.y == Approx(f(t[k])).margin(1e-12));
      CHECK(p.yd == Approx(fd(t[k])).margin(1e-10));
      CHECK(p.ydd == Approx(fdd(t[k])).margin(1e-9));
    }
    for (double x = t.front(); x <= t.back(); x += 0.0137) {
      const rpr_tool::Point p = s(x);
      CHECK(p.y == Approx(f(x)).margin(1e-12));
      CHECK(p.yd == Approx(fd(x)).margin(1e-10));
      CHECK(p.ydd == Approx(fdd(x)).margin(1e-9));
    }
  }
}

TEST_CASE("spline: 2 points give the line - 3 the parabola - a sine converges at fourth order", "[tool][spline]") {
  const rpr_tool::CubicSpline line({0.0, 2.0}, {1.0, 5.0});
  CHECK(line(1.0).y == Approx(3.0));
  CHECK(line(1.0).yd == Approx(2.0));
  CHECK(line(1.0).ydd == Approx(0.0).margin(1e-15));
  const rpr_tool::CubicSpline parabola({0.0, 0.5, 2.0}, {1.0, 1.25, 5.0});  // 1 + t^2
  for (double x : {0.0, 0.3, 1.1, 2.0}) {
    CHECK(parabola(x).y == Approx(1 + x * x));
    CHECK(parabola(x).yd == Approx(2 * x));
    CHECK(parabola(x).ydd == Approx(2.0));
  }
  auto max_error = [](int n) {
    std::vector<double> t, y;
    for (int k = 0; k <= n; ++k) {
      t.push_back(3.0 * k / n);
      y.push_back(std::sin(t.back()));
    }
    const rpr_tool::CubicSpline s(t, y);
    double e = 0;
    for (double x = 0; x <= 3.0; x += 0.001) e = std::max(e, std::abs(s(x).y - std::sin(x)));
    return e;
  };
  const double e1 = max_error(20), e2 = max_error(40);
  CHECK(e1 < 1e-5);
  CHECK(e1 / e2 > 12.0);  // 16 for fourth order
}

TEST_CASE("spline: quintic Hermite reproduces a quintic - linear interpolation holds its ends", "[tool][spline]") {
  auto f = [](double t) {
    return 0.5 + t - 2 * t * t + 0.3 * std::pow(t, 3) + 1.1 * std::pow(t, 4) - 0.4 * std::pow(t, 5);
  };
  auto fd = [](double t) { return 1 - 4 * t + 0.9 * t * t + 4.4 * std::pow(t, 3) - 2.0 * std::pow(t, 4); };
  auto fdd = [](double t) { return -4 + 1.8 * t + 13.2 * t * t - 8.0 * std::pow(t, 3); };
  std::vector<double> t{0.0, 0.25, 0.9, 1.0, 1.7}, y, yd, ydd;
  for (double x : t) {
    y.push_back(f(x));
    yd.push_back(fd(x));
    ydd.push_back(fdd(x));
  }
  const rpr_tool::QuinticHermite h(t, y, yd, ydd);
  for (double x = 0; x <= 1.7; x += 0.01) {
    CHECK(h(x).y == Approx(f(x)).margin(1e-12));
    CHECK(h(x).yd == Approx(fd(x)).margin(1e-11));
    CHECK(h(x).ydd == Approx(fdd(x)).margin(1e-10));
  }
  const std::vector<double> lt{0.0, 1.0, 3.0}, ly{2.0, 4.0, 0.0};
  CHECK(rpr_tool::interpolate_linear(lt, ly, -1.0) == 2.0);
  CHECK(rpr_tool::interpolate_linear(lt, ly, 0.5) == Approx(3.0));
  CHECK(rpr_tool::interpolate_linear(lt, ly, 2.0) == Approx(2.0));
  CHECK(rpr_tool::interpolate_linear(lt, ly, 9.0) == 0.0);
  CHECK(rpr_tool::interpolate_linear({1.0}, {7.0}, 5.0) == 7.0);
}

TEST_CASE("trajectory: a positions-only cubic motion gets exact velocities and accelerations", "[tool][spline]") {
  const fs::path dir = rpr_tool_test::work_dir("trajectory_derived");
  // q_j(t) = a_j + b_j t + c_j t^2 + d_j t^3 sampled unevenly.
  const double a[3] = {0.1, 0.3, -0.2}, b[3] = {0.5, -0.1, 0.2}, c[3] = {-0.3, 0.2, 0.9}, d[3] = {0.8, -0.05, -0.4};
  std::string text = "t,q1,q2,q3\n";
  std::vector<double> ts;
  for (int k = 0; k <= 30; ++k) ts.push_back(0.05 * k + 0.01 * std::sin(k));
  for (double t : ts) {
    text += rpr_tool::format_g(t);
    for (int j = 0; j < 3; ++j) text += "," + rpr_tool::format_g(a[j] + t * (b[j] + t * (c[j] + t * d[j])));
    text += "\n";
  }
  write_file(dir / "cubic.csv", text);
  const rpr_tool::Trajectory traj = rpr_tool::read_trajectory_csv((dir / "cubic.csv").string());
  CHECK(traj.derived);
  for (std::size_t k = 0; k < ts.size(); ++k)
    for (int j = 0; j < 3; ++j) {
      const double t = ts[k];
      CHECK(traj.qd[k](j) == Approx(b[j] + t * (2 * c[j] + 3 * d[j] * t)).margin(1e-9));
      CHECK(traj.qdd[k](j) == Approx(2 * c[j] + 6 * d[j] * t).margin(1e-8));
    }
  // The reference follows the same spline between samples and holds the ends outside.
  const rpr_tool::Reference ref(traj);
  rpr::Vector3d q, qd, qdd;
  ref(0.777, q, qd, qdd);
  for (int j = 0; j < 3; ++j) {
    const double t = 0.777;
    CHECK(q(j) == Approx(a[j] + t * (b[j] + t * (c[j] + t * d[j]))).margin(1e-12));
    CHECK(qd(j) == Approx(b[j] + t * (2 * c[j] + 3 * d[j] * t)).margin(1e-9));
  }
  ref(100.0, q, qd, qdd);
  CHECK(q == traj.q.back());
  CHECK(qd == rpr::Vector3d::Zero());
  CHECK(qdd == rpr::Vector3d::Zero());
}

TEST_CASE("loads: RMS over time by the trapezoidal rule", "[tool][loads]") {
  CHECK(rpr_tool::rms_trapezoidal({0.0, 1.0, 3.0}, {2.0, -2.0, 2.0}) == Approx(2.0));
  // Weighted by time, not by sample count: y^2 = 0 on [0, 1], 4 -> 4 on [1, 1.01].
  CHECK(rpr_tool::rms_trapezoidal({0.0, 1.0, 1.0 + 1e-9, 1.01}, {0.0, 0.0, 2.0, 2.0}) ==
        Approx(std::sqrt((0.5e-9 * 4 + 0.01 * 4) / 1.01)).epsilon(1e-6));
  std::vector<double> t, y;
  for (int k = 0; k <= 1000; ++k) {
    t.push_back(2 * 3.14159265358979323846 * k / 1000.0);
    y.push_back(3.0 * std::sin(t.back()));
  }
  CHECK(rpr_tool::rms_trapezoidal(t, y) == Approx(3.0 / std::sqrt(2.0)).epsilon(1e-6));
}
