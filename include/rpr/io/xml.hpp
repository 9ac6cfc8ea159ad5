/// \file xml.hpp
/// \brief What the URDF and MJCF writers share: XML text (escaped attribute values, numbers that read back exactly)
/// and the rotations of the robot descriptions (roll-pitch-yaw angles, quaternions).
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <string>

#include "rpr/core/format.hpp"
#include "rpr/core/types.hpp"
#include "rpr/schemes/common.hpp"

namespace rpr {
namespace detail {

/// \brief \p text as an XML attribute value or element text: & < > " ' escaped.
inline std::string xml_escape(const std::string& text) {
  std::string out;
  for (const char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

/// \brief A number as the shortest text that reads back as the same double, without an exponent where the number
/// has at most 16 digits before the point ("0.35", "200", "-9.81", "1e+16", "1.3e-05").
inline std::string xml_number(double x) {
  if (x == 0) return "0";  // not "-0"
  const std::string shortest = format_number(x);
  const std::size_t e = shortest.find('e');
  if (e == std::string::npos || !std::isfinite(x)) return shortest;
  const int exponent = std::atoi(shortest.c_str() + e + 1);
  if (exponent < 0 || exponent >= 16) return shortest;
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.*g", exponent + 1, x);  // as many digits as the integer part has
  return buf;
}

/// \brief "x y z", the numbers as xml_number().
inline std::string xml_vector(const Vector3d& v) {
  return xml_number(v.x()) + " " + xml_number(v.y()) + " " + xml_number(v.z());
}

/// \brief name="value" with a leading space, the value escaped.
inline std::string xml_attribute(const char* name, const std::string& value) {
  return std::string(" ") + name + "=\"" + xml_escape(value) + "\"";
}

/// \brief The roll, pitch and yaw angles of URDF of the rotation \p R: \f$R = R_z(y) R_y(p) R_x(r)\f$, with
/// \f$p \in [-\pi/2, \pi/2]\f$ (at \f$|p| = \pi/2\f$, where only r - y or r + y is defined, r = 0).
/// \param R a rotation matrix.
inline Vector3d roll_pitch_yaw(const Matrix3d& R) {
  const double pitch = std::atan2(-R(2, 0), std::hypot(R(0, 0), R(1, 0)));
  if (std::hypot(R(0, 0), R(1, 0)) > 1e-12) return {std::atan2(R(2, 1), R(2, 2)), pitch, std::atan2(R(1, 0), R(0, 0))};
  return {0.0, pitch, std::atan2(-R(0, 1), R(1, 1))};
}

/// \brief The sine and cosine of \p angle, exact (0, 1 or -1) where it is a multiple of pi/2 to within rounding: a
/// quarter turn written as 1.5707963267948966 is a quarter turn.
inline void quarter_exact_sin_cos(double angle, double& s, double& c) {
  const double quarters = angle / (kPi / 2);
  const double k = std::round(quarters);
  if (std::abs(quarters - k) <= 4 * std::numeric_limits<double>::epsilon() * std::max(1.0, std::abs(k))) {
    const int m = static_cast<int>(std::fmod(std::fmod(k, 4.0) + 4.0, 4.0));
    static const double kSin[4] = {0, 1, 0, -1}, kCos[4] = {1, 0, -1, 0};
    s = kSin[m];
    c = kCos[m];
    return;
  }
  s = std::sin(angle);
  c = std::cos(angle);
}

/// \brief The rotation of URDF's roll, pitch and yaw angles \p rpy: \f$R_z(y) R_y(p) R_x(r)\f$, quarter turns exact.
/// \param rpy roll, pitch, yaw [rad].
inline Matrix3d rotation_from_roll_pitch_yaw(const Vector3d& rpy) {
  double sr, cr, sp, cp, sy, cy;
  quarter_exact_sin_cos(rpy.x(), sr, cr);
  quarter_exact_sin_cos(rpy.y(), sp, cp);
  quarter_exact_sin_cos(rpy.z(), sy, cy);
  Matrix3d Rx, Ry, Rz;
  Rx << 1, 0, 0, 0, cr, -sr, 0, sr, cr;
  Ry << cp, 0, sp, 0, 1, 0, -sp, 0, cp;
  Rz << cy, -sy, 0, sy, cy, 0, 0, 0, 1;
  return Rz * Ry * Rx;
}

/// \brief "w x y z": the unit quaternion of the rotation \p R, as MJCF's quat attribute has it.
inline std::string xml_quaternion(const Matrix3d& R) {
  const Eigen::Quaterniond q(R);
  return xml_number(q.w()) + " " + xml_number(q.x()) + " " + xml_number(q.y()) + " " + xml_number(q.z());
}

}  // namespace detail
}  // namespace rpr
