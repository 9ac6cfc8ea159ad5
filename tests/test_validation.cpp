// Every validation rule rejects a bad value with a message that names the field.
#include <catch2/catch.hpp>

#include <functional>
#include <limits>
#include <string>

#include "test_support.hpp"

using namespace rpr_test;

namespace {

/// Builds a model of every scheme from a good parameter set spoiled by \p spoil; expects ParameterError naming
/// \p field with \p reason in its message.
void expect_rejected(const std::function<void(rpr::Parametersd&)>& spoil, const std::string& field,
                     const std::string& reason) {
  for (int scheme = 1; scheme <= 3; ++scheme) {
    rpr::Parametersd p = rpr::example_parameters(scheme);
    spoil(p);
    try {
      rpr::with_model(scheme, p, [](const auto&) { return 0; });
      FAIL("accepted an invalid " << field);
    } catch (const rpr::ParameterError& e) {
      CHECK(e.field() == field);
      CHECK_THAT(e.what(), Catch::StartsWith(field + ": ") && Catch::Contains(reason));
    }
  }
}

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

}  // namespace

TEST_CASE("example_parameters: inertia tensors symmetric to the last bit, as a model file writes them", "[validation]") {
  for (int scheme = 1; scheme <= 3; ++scheme) {
    const rpr::Parametersd p = rpr::example_parameters(scheme);
    for (const rpr::RigidBodyd* b : {&p.links[0], &p.links[1], &p.links[2], &p.payload}) {
      INFO("scheme " << scheme);
      CHECK(b->inertia(0, 1) == b->inertia(1, 0));
      CHECK(b->inertia(0, 2) == b->inertia(2, 0));
      CHECK(b->inertia(1, 2) == b->inertia(2, 1));
      // from_entries (what the tool's model file gives) reproduces the tensor exactly
      CHECK(rpr::RigidBodyd::from_entries(b->mass, b->com, b->inertia_entries()).inertia == b->inertia);
    }
  }
}

TEST_CASE("valid parameters are accepted", "[validation]") {
  for (int scheme = 1; scheme <= 3; ++scheme) {
    CHECK_NOTHROW(rpr::with_model(scheme, rpr::example_parameters(scheme), [](const auto&) { return 0; }));
    std::mt19937 rng(scheme);
    for (int k = 0; k < 20; ++k)
      CHECK_NOTHROW(rpr::with_model(scheme, random_parameters(rng), [](const auto&) { return 0; }));
  }
  // Degenerate but physical: a thin rod (Izz = 0, Ixx = Iyy), a point payload, a massless payload.
  rpr::Parametersd p = rpr::example_parameters(1);
  p.links[2].inertia = rpr::Vector3d(0.02, 0.02, 0.0).asDiagonal();
  p.payload = rpr::RigidBodyd{0.5, rpr::Vector3d::Zero(), rpr::Matrix3d::Zero()};
  CHECK_NOTHROW(rpr::Model1d(p));
  p.payload = rpr::RigidBodyd{};
  CHECK_NOTHROW(rpr::Model1d(p));
  // Float models validate with float tolerances.
  CHECK_NOTHROW(rpr::Model<float, 3>(rpr::example_parameters(3).cast<float>()));
}

TEST_CASE("lengths must be positive and finite", "[validation]") {
  expect_rejected([](auto& p) { p.lengths[0] = 0.0; }, "lengths[0]", "must be > 0");
  expect_rejected([](auto& p) { p.lengths[1] = -0.5; }, "lengths[1]", "must be > 0 (got -0.5)");
  expect_rejected([](auto& p) { p.lengths[2] = kNaN; }, "lengths[2]", "finite");
}

TEST_CASE("link masses must be positive", "[validation]") {
  expect_rejected([](auto& p) { p.links[1].mass = -1.0; }, "links[1].mass", "must be > 0 (got -1)");
  expect_rejected([](auto& p) { p.links[0].mass = 0.0; }, "links[0].mass", "must be > 0");
  expect_rejected([](auto& p) { p.links[2].mass = kInf; }, "links[2].mass", "finite");
}

TEST_CASE("centres of mass must be finite", "[validation]") {
  expect_rejected([](auto& p) { p.links[2].com.y() = kNaN; }, "links[2].com[1]", "finite");
  expect_rejected([](auto& p) { p.payload.com.z() = kInf; }, "payload.com[2]", "finite");
}

TEST_CASE("inertia tensors must be symmetric positive semi-definite and satisfy the triangle inequality",
          "[validation]") {
  expect_rejected([](auto& p) { p.links[1].inertia(0, 1) += 0.01; }, "links[1].inertia", "not symmetric");
  expect_rejected([](auto& p) { p.links[0].inertia = rpr::Vector3d(0.1, -0.05, 0.1).asDiagonal(); },
                  "links[0].inertia", "not positive semi-definite");
  expect_rejected([](auto& p) { p.links[1].inertia = rpr::Vector3d(0.1, 0.1, 0.3).asDiagonal(); }, "links[1].inertia",
                  "principal moments violate the triangle inequality");
  // A rotated tensor that violates it only in its principal axes.
  expect_rejected(
      [](auto& p) {
        const rpr::Matrix3d R = Eigen::AngleAxisd(0.6, rpr::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
        p.links[2].inertia = R * rpr::Vector3d(0.01, 0.02, 0.05).asDiagonal() * R.transpose();
      },
      "links[2].inertia", "triangle inequality");
  expect_rejected([](auto& p) { p.payload.inertia(2, 2) = kNaN; }, "payload.inertia", "finite");
  expect_rejected([](auto& p) { p.payload.inertia = rpr::Vector3d(0.0, 0.0, 0.01).asDiagonal(); }, "payload.inertia",
                  "triangle inequality");
}

TEST_CASE("payload mass may be zero but not negative", "[validation]") {
  expect_rejected([](auto& p) { p.payload.mass = -0.1; }, "payload.mass", "must be >= 0 (got -0.1)");
  rpr::Model2d model(rpr::example_parameters(2));
  CHECK_THROWS_WITH(model.set_payload(rpr::RigidBodyd{-2.0, rpr::Vector3d::Zero(), rpr::Matrix3d::Zero()}),
                    Catch::StartsWith("payload.mass: must be >= 0"));
  // A rejected payload leaves the model as it was.
  CHECK(model.parameters().payload.mass == rpr::example_parameters(2).payload.mass);
}

TEST_CASE("drives: gear ratio non-zero, rotor inertia and friction non-negative", "[validation]") {
  expect_rejected([](auto& p) { p.drives[0].gear_ratio = 0.0; }, "drives[0].gear_ratio", "non-zero");
  expect_rejected([](auto& p) { p.drives[1].gear_ratio = kNaN; }, "drives[1].gear_ratio", "finite");
  expect_rejected([](auto& p) { p.drives[2].rotor_inertia = -1e-5; }, "drives[2].rotor_inertia", "must be >= 0");
  expect_rejected([](auto& p) { p.drives[1].viscous = -1.0; }, "drives[1].viscous", "must be >= 0");
  expect_rejected([](auto& p) { p.drives[0].coulomb = -0.1; }, "drives[0].coulomb", "must be >= 0");
  // Negative gear ratios are fine: they only say which way the motor turns.
  rpr::Parametersd p = rpr::example_parameters(1);
  p.drives[1].gear_ratio = -2000;
  CHECK_NOTHROW(rpr::Model1d(p));
}

TEST_CASE("gravity must be finite and the regularisation velocity positive", "[validation]") {
  expect_rejected([](auto& p) { p.gravity.x() = kNaN; }, "gravity[0]", "finite");
  expect_rejected([](auto& p) { p.friction_regularisation = 0.0; }, "friction_regularisation", "must be > 0");
  rpr::Model3d model(rpr::example_parameters(3));
  CHECK_THROWS_AS(model.set_gravity(rpr::Vector3d(0, kInf, 0)), rpr::ParameterError);
  CHECK_THROWS_WITH(model.set_friction_regularisation(-1.0), Catch::StartsWith("friction_regularisation: "));
}

TEST_CASE("a link 3 without inertia about its joint axis and no rotor is rejected", "[validation]") {
  // Scheme 2: link 3 turns about z; a point mass on that axis and no rotor leave M singular.
  rpr::Parametersd p = rpr::example_parameters(2);
  p.links[2] = rpr::RigidBodyd{1.0, rpr::Vector3d(0, 0, -p.lengths[2]), rpr::Matrix3d::Zero()};  // at the pivot
  p.payload = rpr::RigidBodyd{};
  p.drives[2].rotor_inertia = 0.0;
  CHECK_THROWS_WITH(rpr::Model2d(p), Catch::StartsWith("links[2].inertia: ") && Catch::Contains("singular"));
  p.drives[2].rotor_inertia = 1e-5;
  CHECK_NOTHROW(rpr::Model2d(p));
}

TEST_CASE("the scheme must be 1, 2 or 3", "[validation]") {
  CHECK_THROWS_WITH(rpr::example_parameters(4), "scheme: must be 1, 2 or 3 (got 4)");
  CHECK_THROWS_WITH(rpr::with_model(0, rpr::example_parameters(1), [](const auto&) { return 0; }),
                    "scheme: must be 1, 2 or 3 (got 0)");
}
