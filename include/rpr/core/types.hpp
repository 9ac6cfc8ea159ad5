/// \file types.hpp
/// \brief Fixed-size Eigen types used throughout rpr, templated on the scalar.
#pragma once

#include <Eigen/Core>

namespace rpr {

template <typename Scalar> using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
template <typename Scalar> using Vector6 = Eigen::Matrix<Scalar, 6, 1>;
template <typename Scalar> using Matrix3 = Eigen::Matrix<Scalar, 3, 3>;
template <typename Scalar> using Matrix4 = Eigen::Matrix<Scalar, 4, 4>;
template <typename Scalar> using Matrix63 = Eigen::Matrix<Scalar, 6, 3>;

using Vector3d = Vector3<double>;
using Vector6d = Vector6<double>;
using Matrix3d = Matrix3<double>;
using Matrix4d = Matrix4<double>;
using Matrix63d = Matrix63<double>;

/// Number of joints of every scheme: revolute q1, prismatic q2, revolute q3.
inline constexpr int kNumJoints = 3;

}  // namespace rpr
