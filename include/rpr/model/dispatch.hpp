/// \file dispatch.hpp
/// \brief Choosing the scheme at run time: code written once against the common interface of Model<Scalar, N>.
#pragma once

#include <string>
#include <utility>

#include "rpr/core/errors.hpp"
#include "rpr/model/model.hpp"

namespace rpr {

/// \brief Calls \p f with Model<Scalar, scheme> built from \p parameters; the result of every branch must have one type.
///
/// Example: `double e = rpr::with_model(scheme, params, [&](const auto& m) { return rpr::kinetic_energy(m, q, qd); });`
/// \param scheme 1, 2 or 3 (the paper's Fig. 1-3); anything else throws ParameterError("scheme").
/// \param parameters the parameter set (validated by the Model constructor).
/// \param f a generic callable taking `const Model<Scalar, N>&`.
template <typename Scalar, typename F> decltype(auto) with_model(int scheme, const Parameters<Scalar>& parameters, F&& f) {
  switch (scheme) {
    case 1: return std::forward<F>(f)(Model<Scalar, 1>(parameters));
    case 2: return std::forward<F>(f)(Model<Scalar, 2>(parameters));
    case 3: return std::forward<F>(f)(Model<Scalar, 3>(parameters));
    default: throw ParameterError("scheme", "must be 1, 2 or 3 (got " + std::to_string(scheme) + ")");
  }
}

}  // namespace rpr
