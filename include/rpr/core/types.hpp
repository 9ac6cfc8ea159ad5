/// \file types.hpp
/// \brief Fixed-size Eigen types used throughout rpr, templated on the scalar.
#pragma once

#include <Eigen/Core>
#include <type_traits>

namespace rpr {

template <typename Scalar> using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
template <typename Scalar> using Vector6 = Eigen::Matrix<Scalar, 6, 1>;
template <typename Scalar> using Matrix3 = Eigen::Matrix<Scalar, 3, 3>;
template <typename Scalar> using Matrix4 = Eigen::Matrix<Scalar, 4, 4>;
template <typename Scalar> using Matrix6 = Eigen::Matrix<Scalar, 6, 6>;
template <typename Scalar> using Matrix63 = Eigen::Matrix<Scalar, 6, 3>;

using Vector3d = Vector3<double>;
using Vector6d = Vector6<double>;
using Matrix3d = Matrix3<double>;
using Matrix4d = Matrix4<double>;
using Matrix6d = Matrix6<double>;
using Matrix63d = Matrix63<double>;

/// Number of joints of every scheme: revolute q1, prismatic q2, revolute q3.
inline constexpr int kNumJoints = 3;

namespace detail {

/// \brief A 3-vector argument given as any Eigen expression (a Vector3, a block, Vector3d::Zero(), a + b ...), as
/// the algorithms keep it: the argument itself when it is a Vector3<Scalar> already (no copy), else the vector it
/// evaluates to, once. Its scalar must be the model's and its size 3.
/// \param v the argument.
template <typename Scalar, typename Derived>
std::conditional_t<std::is_same<Derived, Vector3<Scalar>>::value, const Vector3<Scalar>&, Vector3<Scalar>> vector3_arg(
    const Eigen::MatrixBase<Derived>& v) {
  static_assert(std::is_same<typename Derived::Scalar, Scalar>::value,
                "rpr: a vector argument must have the model's scalar type (use .cast<Scalar>())");
  static_assert(Derived::SizeAtCompileTime == 3 || Derived::SizeAtCompileTime == Eigen::Dynamic,
                "rpr: a vector argument must have 3 entries (q1, q2, q3)");
  eigen_assert(v.size() == 3 && "rpr: a vector argument must have 3 entries (q1, q2, q3)");
  return v.derived();
}

}  // namespace detail

}  // namespace rpr
