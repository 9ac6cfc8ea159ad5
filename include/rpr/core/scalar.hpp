/// \file scalar.hpp
/// \brief Scalar-type helpers: the plain value of a double, float or Eigen::AutoDiffScalar.
#pragma once

#include <cmath>
#include <limits>
#include <type_traits>

namespace Eigen {
template <typename DerivativeType> class AutoDiffScalar;
}  // namespace Eigen

namespace rpr {

/// \brief The plain double value of a scalar (the value part of an autodiff scalar).
/// Used where a decision is taken on the number itself: validation, the sign of a velocity.
/// \param x the scalar.
template <typename Scalar> double value_of(const Scalar& x);

/// \brief Machine epsilon of the floating-point type under \p Scalar.
template <typename Scalar> double epsilon_of();

namespace detail {

template <typename T, typename Enable = void> struct ScalarValue {
  static double get(const T& x) { return static_cast<double>(x); }
  /// Machine epsilon of the underlying floating-point type.
  static double epsilon() { return static_cast<double>(std::numeric_limits<T>::epsilon()); }
};

template <typename Derivative> struct ScalarValue<Eigen::AutoDiffScalar<Derivative>> {
  using Inner = typename std::decay<decltype(std::declval<Eigen::AutoDiffScalar<Derivative>>().value())>::type;
  static double get(const Eigen::AutoDiffScalar<Derivative>& x) { return ScalarValue<Inner>::get(x.value()); }
  static double epsilon() { return ScalarValue<Inner>::epsilon(); }
};

}  // namespace detail

template <typename Scalar> double value_of(const Scalar& x) { return detail::ScalarValue<Scalar>::get(x); }

template <typename Scalar> double epsilon_of() { return detail::ScalarValue<Scalar>::epsilon(); }

}  // namespace rpr
