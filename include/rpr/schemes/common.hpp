/// \file common.hpp
/// \brief The vocabulary in which a scheme file (rpr/schemes/schemeN.hpp) describes its scheme: the workspace
/// reach, the singularities of its Jacobian, the columns of its regressor, and the small helpers of its closed-form
/// inverse kinematics.
///
/// What a scheme file must provide is listed in docs/architecture.md ("Adding a scheme"); rpr::Scheme<N> is
/// declared in rpr/model/model.hpp and specialised once per scheme.
#pragma once

#include <cmath>

#include "rpr/core/scalar.hpp"
#include "rpr/core/types.hpp"
#include "rpr/math/axes.hpp"
#include "rpr/model/model.hpp"

namespace rpr {

/// \brief The singularity that the smallest singular value of the position Jacobian belongs to.
enum class Singularity {
  none,                       ///< not singular
  gripper_on_joint1_axis,     ///< schemes 1, 3: the gripper is on the joint-1 axis, q1 does not move it
  link3_along_slide,          ///< schemes 1, 3: cos q3 = 0, joint 3 moves the gripper along the slide axis
  elbow_stretched_or_folded,  ///< scheme 2: sin q3 = 0, the horizontal arm is stretched (q3 = 0) or folded (q3 = pi)
};

/// \brief Where the gripper point can be without joint limits: one of its cylindrical coordinates (the distance
/// from the joint-1 axis, or the height) is bounded by the links, the other is set by the slide and unbounded.
struct Reach {
  /// The coordinate the links bound.
  enum class Coordinate {
    radius,  ///< distance of the gripper from the joint-1 axis [m]
    height,  ///< height of the gripper above the base plane [m]
  };
  Coordinate bounded = Coordinate::radius;
  double lower = 0;                   ///< smallest value [m]
  double upper = 0;                   ///< largest value [m]
  const char* lower_formula = "";     ///< lower in the lengths, e.g. "max(0, l2 - l3)"
  const char* upper_formula = "";     ///< upper in the lengths, e.g. "l2 + l3"
};

/// \brief What a base parameter needs in order to show in the joint torques (docs/identification.md).
enum class IdentifiedBy {
  motion,              ///< the inertial or friction terms: always identifiable on an exciting motion
  horizontal_gravity,  ///< seen by gravity only, through its component across z0
  vertical_gravity,    ///< seen by gravity only, through its component along z0
};

/// \brief A folded coefficient times a factor: \f$ f\, l_i\, k_c \f$, or \f$ f\, k_c \f$ without a length.
struct CoefficientTerm {
  Coefficient coefficient = Coefficient::m11_0;
  double factor = 0;  ///< 0: the term is unused
  int length = -1;    ///< 0, 1, 2: times l1, l2, l3; -1: no length
};

/// \brief One base parameter theta_k of a scheme, i.e. one column of its regressor.
///
/// \c parameter reads theta_k off the folded coefficients (base_parameters()); \c column is the image of
/// theta_k = 1 in the folded coefficients, so that column k of the regressor is
/// \f$ Y_k = \sum_{terms} f\, l\, \partial\tau/\partial k_c \f$ (regressor()).
struct RegressorColumn {
  const char* name;
  const char* meaning;
  IdentifiedBy identified_by;
  CoefficientTerm parameter[2];
  CoefficientTerm column[3];
};

/// The friction columns every scheme ends with: viscous n^2 b and Coulomb |n| tau_c of each drive.
inline constexpr RegressorColumn kFrictionColumns[6] = {
    {"b1", "n1^2 b1", IdentifiedBy::motion, {{Coefficient::viscous_1, 1}}, {{Coefficient::viscous_1, 1}}},
    {"b2", "n2^2 b2", IdentifiedBy::motion, {{Coefficient::viscous_2, 1}}, {{Coefficient::viscous_2, 1}}},
    {"b3", "n3^2 b3", IdentifiedBy::motion, {{Coefficient::viscous_3, 1}}, {{Coefficient::viscous_3, 1}}},
    {"c1", "|n1| tau_c1", IdentifiedBy::motion, {{Coefficient::coulomb_1, 1}}, {{Coefficient::coulomb_1, 1}}},
    {"c2", "|n2| tau_c2", IdentifiedBy::motion, {{Coefficient::coulomb_2, 1}}, {{Coefficient::coulomb_2, 1}}},
    {"c3", "|n3| tau_c3", IdentifiedBy::motion, {{Coefficient::coulomb_3, 1}}, {{Coefficient::coulomb_3, 1}}},
};

/// \brief An inverse-kinematics problem as every scheme's branch formulas see it: the target in cylindrical
/// coordinates about the joint-1 axis.
template <typename Scalar> struct IkTarget {
  Scalar l1, l2, l3;      ///< the lengths
  Scalar x, y, z;         ///< the target in the base frame [m]
  Scalar rho;             ///< its distance from the joint-1 axis (0 on the axis)
  Scalar phi;             ///< the q1 that points e_r at it, atan2(-x, y) (the caller's q1 on the axis)
  double rho_value;       ///< rho as a double, before snapping onto the axis
  bool on_axis;           ///< within rounding of the joint-1 axis: q1 is free
};

namespace detail {

inline constexpr double kPi = 3.14159265358979323846;

/// Rounding tolerance of the workspace-boundary tests: \p ulps epsilons of the scalar, relative to \p scale.
template <typename Scalar> double ik_tolerance(double scale, double ulps) {
  return ulps * epsilon_of<Scalar>() * scale;
}

/// \brief sqrt(1 - x^2) for |x| <= 1 (x snapped onto +-1 within \p tol); false if |x| > 1 + tol.
/// \param x the sine or cosine, snapped in place.
/// \param root receives sqrt(1 - x^2).
/// \param tol the rounding tolerance.
template <typename Scalar> bool complement(Scalar& x, Scalar& root, double tol) {
  using std::sqrt;
  const double v = value_of(x);
  if (std::abs(v) > 1 + tol) return false;
  if (std::abs(v) >= 1 - tol) {
    x = Scalar(v > 0 ? 1 : -1);
    root = Scalar(0);
  } else {
    root = sqrt(Scalar(1) - x * x);
  }
  return true;
}

/// \brief The normalised position Jacobian in the column frame as two blocks: a (row ra, column ca) and B (rows
/// rb, columns cb), J_C = R_z(q1)^T J_p, J_n = J_C diag(1/L, 1, 1/l3) (docs/derivatives_and_ik.md, "Singularities").
template <typename Scalar> struct JacobianBlocks {
  Scalar a;
  Eigen::Matrix<Scalar, 2, 2> B;
  int ra, ca;
  int rb[2], cb[2];
  Scalar L;    ///< l2 + l3: the joint-1 column's scale
  Scalar det;  ///< det of the (unnormalised) position Jacobian
};

}  // namespace detail
}  // namespace rpr
