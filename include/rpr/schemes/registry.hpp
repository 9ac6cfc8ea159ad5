/// \file registry.hpp
/// \brief The schemes rpr knows, and choosing one at run time: code written once against the common interface of
/// Model<Scalar, N>.
///
/// A scheme is registered by including its file here (docs/architecture.md, "Adding a scheme"); the number of
/// schemes and every run-time dispatch follow from that list.
#pragma once

#include <string>
#include <type_traits>
#include <utility>

#include "rpr/core/errors.hpp"
#include "rpr/model/model.hpp"
#include "rpr/model/presets.hpp"

// The registered schemes, numbered 1, 2, ... without gaps.
#include "rpr/schemes/scheme1.hpp"
#include "rpr/schemes/scheme2.hpp"
#include "rpr/schemes/scheme3.hpp"

namespace rpr {
namespace detail {

template <int N, typename = void> struct IsRegisteredScheme : std::false_type {};
template <int N> struct IsRegisteredScheme<N, std::void_t<decltype(Scheme<N>::number)>> : std::true_type {};

template <int N> constexpr int count_schemes_from() {
  if constexpr (IsRegisteredScheme<N>::value)
    return count_schemes_from<N + 1>();
  else
    return N - 1;
}

}  // namespace detail

/// Number of registered schemes; they are numbered 1 .. kSchemeCount.
inline constexpr int kSchemeCount = detail::count_schemes_from<1>();

/// \brief "1, 2 or 3": the valid scheme numbers, for messages.
std::string scheme_numbers();

/// \brief Calls \p f with std::integral_constant<int, scheme>; every branch must return one type.
/// \param scheme 1 .. kSchemeCount; anything else throws ParameterError("scheme").
/// \param f a generic callable taking `auto n`; n() is the scheme number, a constant expression.
template <typename F> decltype(auto) visit_scheme(int scheme, F&& f);

/// \brief Calls \p f with Model<Scalar, scheme> built from \p parameters; the result of every branch must have one
/// type.
///
/// Example: `double e = rpr::with_model(scheme, params, [&](const auto& m) { return rpr::kinetic_energy(m, q, qd); });`
/// \param scheme 1, 2 or 3 (the paper's Fig. 1-3); anything else throws ParameterError("scheme").
/// \param parameters the parameter set (validated by the Model constructor).
/// \param f a generic callable taking `const Model<Scalar, N>&`.
template <typename Scalar, typename F>
decltype(auto) with_model(int scheme, const Parameters<Scalar>& parameters, F&& f);

/// \brief The paper's uniform links of scheme \p scheme (paper_uniform_parameters<N>).
/// \param scheme 1, 2 or 3.
/// \param lengths l1, l2, l3.
/// \param masses m1, m2, m3.
/// \param principal (I_xi, I_yi, I_zi) of each link.
/// \param payload_mass mass of the point payload at O3 (>= 0).
template <typename Scalar>
Parameters<Scalar> paper_uniform_parameters(int scheme, const std::array<Scalar, 3>& lengths,
                                            const std::array<Scalar, 3>& masses,
                                            const std::array<Vector3<Scalar>, 3>& principal,
                                            const Scalar& payload_mass = Scalar(0));

/// \brief The realistic example arm of scheme \p scheme (example_parameters<N>).
/// \param scheme 1, 2 or 3.
Parametersd example_parameters(int scheme);

// ---- implementation ------------------------------------------------------------------------------------------------

inline std::string scheme_numbers() {
  std::string out;
  for (int n = 1; n <= kSchemeCount; ++n)
    out += (n == 1 ? "" : (n == kSchemeCount ? " or " : ", ")) + std::to_string(n);
  return out;
}

namespace detail {

template <int N, typename F> decltype(auto) visit_scheme_from(int scheme, F&& f) {
  if constexpr (N < kSchemeCount) {
    if (scheme != N) return visit_scheme_from<N + 1>(scheme, std::forward<F>(f));
  } else {
    if (scheme != N)
      throw ParameterError("scheme", "must be " + scheme_numbers() + " (got " + std::to_string(scheme) + ")");
  }
  return std::forward<F>(f)(std::integral_constant<int, N>{});
}

}  // namespace detail

template <typename F> decltype(auto) visit_scheme(int scheme, F&& f) {
  return detail::visit_scheme_from<1>(scheme, std::forward<F>(f));
}

template <typename Scalar, typename F>
decltype(auto) with_model(int scheme, const Parameters<Scalar>& parameters, F&& f) {
  return visit_scheme(scheme, [&](auto n) -> decltype(auto) {
    return std::forward<F>(f)(Model<Scalar, decltype(n)::value>(parameters));
  });
}

template <typename Scalar>
Parameters<Scalar> paper_uniform_parameters(int scheme, const std::array<Scalar, 3>& lengths,
                                            const std::array<Scalar, 3>& masses,
                                            const std::array<Vector3<Scalar>, 3>& principal,
                                            const Scalar& payload_mass) {
  return visit_scheme(scheme, [&](auto n) {
    return paper_uniform_parameters<decltype(n)::value>(lengths, masses, principal, payload_mass);
  });
}

inline Parametersd example_parameters(int scheme) {
  return visit_scheme(scheme, [](auto n) { return example_parameters<decltype(n)::value>(); });
}

}  // namespace rpr
