// Reading the reference data files (tests/data/*.json), whose models use the model-file layout.
#pragma once

#include <nlohmann/json.hpp>

#include "test_support.hpp"

namespace rpr_test {

using nlohmann::json;

inline rpr::Vector3d vec3(const json& j) { return {j.at(0).get<double>(), j.at(1).get<double>(), j.at(2).get<double>()}; }

template <int R, int C> inline Eigen::Matrix<double, R, C> mat(const json& j) {
  Eigen::Matrix<double, R, C> m;
  for (int r = 0; r < R; ++r)
    for (int c = 0; c < C; ++c) m(r, c) = j.at(r).at(c).get<double>();
  return m;
}

inline rpr::RigidBodyd body_from_json(const json& j) {
  const json& e = j.at("inertia");
  std::array<double, 6> entries;
  for (int i = 0; i < 6; ++i) entries[i] = e.at(i).get<double>();
  return rpr::RigidBodyd::from_entries(j.at("mass").get<double>(), vec3(j.at("com")), entries);
}

/// The model-file layout (keys as in docs/tool.md); test data is trusted, so no validation here beyond rpr's own.
inline rpr::Parametersd parameters_from_json(const json& m) {
  rpr::Parametersd p;
  for (int i = 0; i < 3; ++i) {
    p.lengths[i] = m.at("lengths").at(i).get<double>();
    p.links[i] = body_from_json(m.at("links").at(i));
    const json& d = m.at("drives").at(i);
    p.drives[i] = rpr::Drived{d.at("rotor_inertia").get<double>(), d.at("gear_ratio").get<double>(),
                              d.at("viscous").get<double>(), d.at("coulomb").get<double>()};
  }
  p.payload = body_from_json(m.at("payload"));
  p.gravity = vec3(m.at("gravity"));
  return p;
}

}  // namespace rpr_test
