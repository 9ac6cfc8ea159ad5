// The joint path of straight gripper segments (rpr/planning/gripper_path.hpp): the gripper on the segments by forward
// kinematics, q' and q'' against central differences of q(s), the arm at rest at each waypoint, the closed-form
// bang-coast-bang motion of the slide along a segment it alone moves, every limit met along a path, and bad input.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "planning_fixtures.hpp"
#include "rpr/rpr.hpp"

namespace {

using rpr_test::unconstrained_parameters;

// Joint poses away from every scheme's singularities, on one branch of each (q3 of one sign: scheme 2's elbow), and
// the gripper points they reach.
std::vector<rpr::Vector3d> example_poses() {
  return {rpr::Vector3d(0.2, 0.35, 0.3), rpr::Vector3d(0.7, 0.5, 0.15), rpr::Vector3d(1.1, 0.4, 0.45),
          rpr::Vector3d(0.8, 0.3, 0.6)};
}
template <int N> std::vector<rpr::Vector3d> gripper_points(const rpr::Model<double, N>& model) {
  std::vector<rpr::Vector3d> w;
  for (const rpr::Vector3d& q : example_poses()) w.push_back(rpr::gripper_position(model, q));
  return w;
}

// The distance of p from the polyline through w.
double distance_to_polyline(const std::vector<rpr::Vector3d>& w, const rpr::Vector3d& p) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k + 1 < w.size(); ++k) {
    const rpr::Vector3d d = w[k + 1] - w[k];
    const double t = std::min(1.0, std::max(0.0, (p - w[k]).dot(d) / d.squaredNorm()));
    best = std::min(best, (w[k] + t * d - p).norm());
  }
  return best;
}

}  // namespace

TEST_CASE("gripper path: on the segments, at rest at each waypoint, derivatives as differences of q(s)",
          "[planning][gripper_path]") {
  for (int scheme = 1; scheme <= rpr::kSchemeCount; ++scheme) {
    CAPTURE(scheme);
    rpr::with_model(scheme, rpr::example_parameters(scheme), [&](const auto& model) {
      constexpr int N = std::decay_t<decltype(model)>::scheme;
      const std::vector<rpr::Vector3d> w = gripper_points(model);
      const rpr::GripperPolylinePath<N> path(model, w, example_poses().front());
      const std::vector<rpr::Vector3d> qw = path.joint_waypoints();
      REQUIRE(qw.size() == w.size());
      // The branch of the first pose, kept: the joint waypoints are the poses the points came from.
      for (std::size_t i = 0; i < w.size(); ++i) CHECK((qw[i] - example_poses()[i]).norm() < 1e-9);
      const double m = static_cast<double>(w.size() - 1);
      for (int i = 0; i <= 600; ++i) {
        const double s = i / 600.0;
        CAPTURE(s);
        const rpr::PathPoint p = path.evaluate(s);
        // Forward kinematics puts the gripper where the blend along the segment says.
        const std::size_t k = std::min(static_cast<std::size_t>(s * m), w.size() - 2);
        const double sigma = s * m - static_cast<double>(k), lambda = sigma * sigma * (3 - 2 * sigma);
        CHECK((rpr::gripper_position(model, p.q) - (w[k] + lambda * (w[k + 1] - w[k]))).norm() < 1e-12);
        const double to_corner = std::abs(s * m - std::round(s * m)) / m;
        if (to_corner < 1e-12) {
          CHECK(p.dq.norm() < 1e-12);  // at rest at a waypoint whatever the path speed
          continue;
        }
        if (to_corner < 2e-4) continue;  // q'' jumps at a waypoint: no central difference across it
        const double h = 1e-5;
        const rpr::PathPoint a = path.evaluate(s - h), b = path.evaluate(s + h);
        CHECK(((b.q - a.q) / (2 * h) - p.dq).norm() < 1e-6 * (1 + p.dq.norm()));
        CHECK(((b.dq - a.dq) / (2 * h) - p.ddq).norm() < 1e-5 * (1 + p.ddq.norm()));
      }
    });
  }
}

TEST_CASE("gripper path: the slide's bang-coast-bang along a segment the slide alone moves, at rest at each corner",
          "[planning][gripper_path]") {
  for (int scheme = 1; scheme <= rpr::kSchemeCount; ++scheme) {
    for (const int segments : {1, 2}) {
      for (const double distance : {0.3, 0.1}) {  // with and without a coasting phase (per segment: / segments)
        CAPTURE(scheme, segments, distance);
        rpr::Parametersd p = unconstrained_parameters(scheme);
        const double v = 0.5, a = 2.0;
        p.limits[1] = rpr::JointLimit().with_velocity(v).with_acceleration(a);
        rpr::with_model(scheme, p, [&](const auto& model) {
          constexpr int N = std::decay_t<decltype(model)>::scheme;
          // Moving q2 alone moves the gripper along a straight line (the slide's axis): the segment's inverse
          // kinematics keeps q1 and q3 and runs q2 linearly in the blend.
          const rpr::Vector3d start(0.2, 0.25, 0.3);
          std::vector<rpr::Vector3d> w;
          for (int i = 0; i <= segments; ++i)
            w.push_back(rpr::gripper_position(model, start + rpr::Vector3d(0, distance * i / segments, 0)));
          const rpr::GripperPolylinePath<N> path(model, w, start);
          const double d = distance / segments;
          const double exact = segments * (d >= v * v / a ? d / v + v / a : 2 * std::sqrt(d / a));
          // The blend's zero speed at the corners makes the grid's error first order in the grid step: about 5 / K
          // of the duration, converging to the closed form.
          rpr::TimeOptimalOptions fine;
          fine.gridpoints = 4000;
          const double error_fine = rpr::time_optimal_parameterization(model, path, fine).duration / exact - 1;
          const rpr::TimeOptimalResult r = rpr::time_optimal_parameterization(model, path);
          const double error = r.duration / exact - 1;
          CAPTURE(error, error_fine);
          CHECK(error >= -1e-9);  // never faster than the limits allow
          CHECK(error < 6e-3);
          CHECK(error_fine >= -1e-9);
          CHECK(error_fine < 1.6e-3);
          CHECK(error_fine < error / 3);
          const rpr::SampledMotion motion = rpr::sample_time_optimal(r, path, 1e-3);
          for (std::size_t k = 0; k < motion.t.size(); ++k) {
            CHECK(std::abs(motion.qd[k](1)) <= v * (1 + 1e-9));
            CHECK(std::abs(motion.qdd[k](1)) <= a * (1 + 1e-9));
            CHECK(std::abs(motion.q[k](0) - start(0)) < 1e-9);
            CHECK(std::abs(motion.q[k](2) - start(2)) < 1e-9);
          }
          if (segments == 2) {  // the arm stands at the middle waypoint: the sample nearest it is slow
            const double corner = start(1) + d;
            std::size_t nearest = 0;
            for (std::size_t k = 0; k < motion.t.size(); ++k)
              if (std::abs(motion.q[k](1) - corner) < std::abs(motion.q[nearest](1) - corner)) nearest = k;
            CHECK(std::abs(motion.qd[nearest](1)) < 2 * std::sqrt(2 * a * 1e-3 * v));
          }
        });
      }
    }
  }
}

TEST_CASE("gripper path: the time-optimal motion keeps the gripper on the segments and meets the drives' limits",
          "[planning][gripper_path]") {
  for (int scheme = 1; scheme <= rpr::kSchemeCount; ++scheme) {
    CAPTURE(scheme);
    const rpr::Parametersd p = rpr::example_parameters(scheme);
    rpr::with_model(scheme, p, [&](const auto& model) {
      constexpr int N = std::decay_t<decltype(model)>::scheme;
      const std::vector<rpr::Vector3d> w = gripper_points(model);
      const rpr::GripperPolylinePath<N> path(model, w, example_poses().front());
      rpr::TimeOptimalOptions options;
      options.gridpoints = 600;
      options.cycle_checks = false;
      const rpr::TimeOptimalResult r = rpr::time_optimal_parameterization(model, path, options);
      REQUIRE(r.duration > 0);
      const rpr::SampledMotion m = rpr::sample_time_optimal(r, path, options.dt);
      double off = 0;
      for (std::size_t k = 0; k < m.t.size(); ++k)
        off = std::max(off, distance_to_polyline(w, rpr::gripper_position(model, m.q[k])));
      CHECK(off < 1e-9);
      rpr::DriveCheckAccumulator<N> acc(model);
      do {
        for (std::size_t k = 0; k < m.t.size(); ++k) acc.add(m.t[k], m.q[k], m.qd[k], m.qdd[k]);
      } while (acc.next_pass());
      for (const auto& drive : acc.report().drives)
        for (const auto& c : drive.checks)
          if (c.kind != rpr::DriveCheckKind::rms_torque && c.kind != rpr::DriveCheckKind::winding_temperature &&
              c.kind != rpr::DriveCheckKind::gearbox_rated_torque) {
            CAPTURE(c.name());
            CHECK(c.ok);
          }
    });
  }
}

TEST_CASE("gripper path: bad input names the waypoint or the segment and s", "[planning][gripper_path]") {
  for (int scheme = 1; scheme <= rpr::kSchemeCount; ++scheme) {
    CAPTURE(scheme);
    rpr::with_model(scheme, rpr::example_parameters(scheme), [&](const auto& model) {
      constexpr int N = std::decay_t<decltype(model)>::scheme;
      using Path = rpr::GripperPolylinePath<N>;
      const std::vector<rpr::Vector3d> w = gripper_points(model);
      const rpr::Vector3d q0 = example_poses().front();
      using Catch::Matchers::Contains;
      CHECK_THROWS_WITH(Path(model, {w[0]}, q0), Contains("at least 2 waypoints, got 1"));
      std::vector<rpr::Vector3d> bad = w;
      bad[2](1) = std::nan("");
      CHECK_THROWS_WITH(Path(model, bad, q0), Contains("waypoint 2: y = nan is not finite"));
      bad = w;
      bad[2] = bad[1];
      CHECK_THROWS_WITH(Path(model, bad, q0), Contains("waypoint 2 is waypoint 1 again"));
      bad = w;
      bad[0] *= 100;  // far out of reach
      CHECK_THROWS_WITH(Path(model, bad, q0), Contains("waypoint 0: ") && Contains("out of reach"));
      // A segment through the far side of the column axis: out of the reach, or through a singularity, on the way.
      bad = {w[0], rpr::Vector3d(-w[0](0), -w[0](1), w[0](2))};
      CHECK_THROWS_WITH(Path(model, bad, q0), Contains("segment 0 (waypoints 0 to 1) at s = "));
      CHECK_THROWS_WITH(Path(model, w, q0, 0.0), Contains("min_sigma"));
    });
  }
}
