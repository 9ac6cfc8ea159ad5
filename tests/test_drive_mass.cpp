// The drives' own masses in the links (rpr/parameters/drive_mass.hpp): the sums against their definition, the inverse,
// the dynamics against the same point mass added to the link by the robot descriptions' body sum, the gravity torque
// against the potential energy of the mount point found from the link frames, what the default mounts leave alone,
// and the model file and the URDF round trips.
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "rpr/io/model_file.hpp"
#include "test_support.hpp"

namespace {

/// A random mount and masses for every drive; drive 0 on the base by default, the others on random links.
rpr::Parametersd with_random_drive_masses(rpr::Parametersd p, std::mt19937& rng, bool default_mounts) {
  std::uniform_real_distribution<double> mass(0.2, 3.0), off(-0.2, 0.2);
  std::uniform_int_distribution<int> link(0, 3);
  for (int j = 0; j < 3; ++j) {
    rpr::Drived& d = p.drives[static_cast<std::size_t>(j)];
    d.motor.mass = mass(rng);
    d.gearbox.mass = mass(rng);
    if (!default_mounts) d.mount = rpr::DriveMount::on_link(link(rng), rpr::Vector3d(off(rng), off(rng), off(rng)));
  }
  return p;
}

/// Link i + 1's mass, first moment and inertia about the origin of its frame, from the body and the points on it.
struct AboutOrigin {
  double mass = 0;
  rpr::Vector3d moment{rpr::Vector3d::Zero()};
  rpr::Matrix3d inertia{rpr::Matrix3d::Zero()};
  void add(double m, const rpr::Vector3d& c, const rpr::Matrix3d& about_com) {
    mass += m;
    moment += m * c;
    inertia += about_com + m * (c.dot(c) * rpr::Matrix3d::Identity() - c * c.transpose());
  }
};

}  // namespace

TEST_CASE("drive masses: each link's mass, first moment and inertia are those of the link and the drives on it",
          "[drive_mass]") {
  std::mt19937 rng(41);
  for (int trial = 0; trial < 20; ++trial) {
    const rpr::Parametersd p = with_random_drive_masses(rpr_test::random_parameters(rng), rng, trial % 2 == 0);
    const auto bodies = rpr::links_with_drives(p);
    for (int i = 0; i < 3; ++i) {
      AboutOrigin expected, got;
      const rpr::RigidBodyd& link = p.links[static_cast<std::size_t>(i)];
      expected.add(link.mass, link.com, link.inertia);
      for (int j = 0; j < 3; ++j) {
        const rpr::DriveMount mount = rpr::drive_mount(p, j);
        if (mount.link == i + 1)
          expected.add(p.drives[static_cast<std::size_t>(j)].mass(), mount.position, rpr::Matrix3d::Zero());
      }
      const rpr::RigidBodyd& b = bodies[static_cast<std::size_t>(i)];
      got.add(b.mass, b.com, b.inertia);
      CHECK(got.mass == Approx(expected.mass).epsilon(1e-14));
      CHECK((got.moment - expected.moment).norm() <= 1e-12 * (1 + expected.moment.norm()));
      CHECK((got.inertia - expected.inertia).norm() <= 1e-12 * (1 + expected.inertia.norm()));
    }
    // And back.
    const auto bare = rpr::links_without_drives(bodies, p);
    for (int i = 0; i < 3; ++i) {
      const rpr::RigidBodyd &a = bare[static_cast<std::size_t>(i)], &b = p.links[static_cast<std::size_t>(i)];
      CHECK(a.mass == Approx(b.mass).epsilon(1e-12));
      CHECK((a.com - b.com).norm() <= 1e-12);
      CHECK((a.inertia - b.inertia).norm() <= 1e-10 * (1 + b.inertia.norm()));
    }
  }
}

TEST_CASE("drive masses: a link without drive masses is the parameters' link, bit for bit", "[drive_mass]") {
  std::mt19937 rng(42);
  rpr::Parametersd p = rpr_test::random_parameters(rng);
  p.drives[2].motor.mass = 1.5;  // on link 2 (the default mount of drive 3): links 1 and 3 untouched
  const auto bodies = rpr::links_with_drives(p);
  CHECK(bodies[0].mass == p.links[0].mass);
  CHECK(bodies[0].com == p.links[0].com);
  CHECK(bodies[0].inertia == p.links[0].inertia);
  CHECK(bodies[2].inertia == p.links[2].inertia);
  CHECK(bodies[1].mass == p.links[1].mass + 1.5);
}

TEMPLATE_LIST_TEST_CASE("drive masses: the dynamics are those of the links with the point masses added by hand",
                        "[drive_mass]", rpr_test::DoubleCases) {
  constexpr int N = TestType::scheme;
  std::mt19937 rng(43 + N);
  for (int trial = 0; trial < 10; ++trial) {
    const rpr::Parametersd base = rpr_test::random_parameters(rng);
    const rpr::Parametersd p = with_random_drive_masses(base, rng, trial % 2 == 0);
    // The same masses as bodies of the robot descriptions' own sum (rpr/io/chain.hpp), no drive masses.
    rpr::Parametersd by_hand = p;
    for (int j = 0; j < 3; ++j) {
      rpr::Drived& d = by_hand.drives[static_cast<std::size_t>(j)];
      const rpr::DriveMount mount = rpr::drive_mount(p, j);
      if (mount.link > 0) {
        rpr::RigidBodyd& link = by_hand.links[static_cast<std::size_t>(mount.link - 1)];
        link = rpr::combine_bodies(link, rpr::RigidBodyd{d.mass(), mount.position, rpr::Matrix3d::Zero()});
      }
      d.motor.mass = 0;
      d.gearbox.mass = 0;
      d.mount.reset();
    }
    const rpr::Model<double, N> model(p), reference(by_hand);
    const rpr_test::State s = rpr_test::random_state(rng);
    const rpr::Vector3d tau = rpr::inverse_dynamics(model, s.q, s.qd, s.qdd);
    const rpr::Vector3d expected = rpr::inverse_dynamics(reference, s.q, s.qd, s.qdd);
    CHECK((tau - expected).norm() <= 1e-10 * (1 + expected.norm()));
    CHECK(model.total_mass() == Approx(reference.total_mass()).epsilon(1e-14));
  }
}

TEMPLATE_LIST_TEST_CASE("drive masses: the gravity torque of a drive's mass is the gradient of its potential energy at "
                        "the mount point", "[drive_mass]", rpr_test::DoubleCases) {
  constexpr int N = TestType::scheme;
  std::mt19937 rng(44 + N);
  const rpr::Parametersd base = rpr_test::random_parameters(rng);
  for (int link = 1; link <= 3; ++link) {
    rpr::Parametersd p = base;
    const double m = 2.5;
    const rpr::Vector3d at(0.03, -0.05, 0.07);
    p.drives[0].motor.mass = m;
    p.drives[0].mount = rpr::DriveMount::on_link(link, at);
    const rpr::Model<double, N> with(p), without(base);
    const rpr::Vector3d q = rpr_test::random_state(rng).q;
    const rpr::Vector3d dG = rpr::gravity_torque(with, q) - rpr::gravity_torque(without, q);
    // V = -m g0 . x(q), x the mount point in the base frame from the frames of the kinematics; central differences.
    auto energy = [&](const rpr::Vector3d& qq) {
      const auto F = rpr::link_frames(without, qq);
      const rpr::Vector3d x = (F[static_cast<std::size_t>(link - 1)] * at.homogeneous()).template head<3>();
      return -m * base.gravity.dot(x);
    };
    rpr::Vector3d gradient;
    for (int k = 0; k < 3; ++k) {
      const double h = 1e-6;
      rpr::Vector3d a = q, b = q;
      a(k) += h;
      b(k) -= h;
      gradient(k) = (energy(a) - energy(b)) / (2 * h);
    }
    INFO("link " << link);
    CHECK((dG - gradient).norm() <= 1e-6 * (1 + gradient.norm()));
  }
}

TEMPLATE_LIST_TEST_CASE("drive masses: by default a drive rides before its joint: drive 1 changes nothing, no drive "
                        "loads its own joint, drive 3 loads the slide with its weight",
                        "[drive_mass]", rpr_test::DoubleCases) {
  constexpr int N = TestType::scheme;
  std::mt19937 rng(45 + N);
  const rpr::Parametersd base = rpr_test::random_parameters(rng);
  const rpr_test::State s = rpr_test::random_state(rng);
  const rpr::Vector3d tau0 = rpr::inverse_dynamics(rpr::Model<double, N>(base), s.q, s.qd, s.qdd);
  for (int j = 0; j < 3; ++j) {
    rpr::Parametersd p = base;
    p.drives[static_cast<std::size_t>(j)].gearbox.mass = 4.0;
    const rpr::Vector3d tau = rpr::inverse_dynamics(rpr::Model<double, N>(p), s.q, s.qd, s.qdd);
    INFO("drive " << j + 1);
    if (j == 0) CHECK(tau == tau0);
    CHECK(tau(j) == Approx(tau0(j)).margin(1e-9 * (1 + std::abs(tau0(j)))));  // nothing distal to its own joint
  }
  // Drive 3 at O2 on link 2 moves with the slide: at rest, the slide carries its weight along the slide's axis.
  rpr::Parametersd p = base;
  p.drives[2].motor.mass = 3.0;
  const rpr::Vector3d rest = rpr::Vector3d::Zero();
  const rpr::Model<double, N> with(p), without(base);
  // The slide's direction in the base frame: how O2 moves with q2.
  rpr::Vector3d up = s.q, down = s.q;
  up(1) += 1e-6;
  down(1) -= 1e-6;
  const rpr::Vector3d slide_axis =
      (rpr::link_frames(without, up)[1].template block<3, 1>(0, 3) -
       rpr::link_frames(without, down)[1].template block<3, 1>(0, 3)) / 2e-6;
  const double expected = -3.0 * base.gravity.dot(slide_axis);
  const double dG = (rpr::inverse_dynamics(with, s.q, rest, rest) - rpr::inverse_dynamics(without, s.q, rest, rest))(1);
  CHECK(dG == Approx(expected).margin(1e-7));
}

TEST_CASE("drive masses: the model file and the URDF carry the masses and mounts whole", "[drive_mass][io]") {
  std::mt19937 rng(46);
  for (int scheme = 1; scheme <= 3; ++scheme) {
    rpr::ModelDescription m = rpr::builtin_model(scheme);
    m.parameters = with_random_drive_masses(m.parameters, rng, false);
    const rpr::ModelDescription back = rpr::model_from_json(rpr::model_to_json(m));
    for (int j = 0; j < 3; ++j) {
      const rpr::Drived &a = back.parameters.drives[static_cast<std::size_t>(j)],
                        &b = m.parameters.drives[static_cast<std::size_t>(j)];
      CHECK(a.motor.mass == b.motor.mass);
      CHECK(a.gearbox.mass == b.gearbox.mass);
      REQUIRE(a.mount);
      CHECK(a.mount->link == b.mount->link);
      CHECK(a.mount->position == b.mount->position);
    }
    // URDF: the inertials are the links with their drives; import takes the drives off again.
    const rpr::UrdfImport in = rpr::from_urdf(rpr::urdf_robot(scheme, m.parameters));
    for (int i = 0; i < 3; ++i) {
      const rpr::RigidBodyd &a = in.parameters.links[static_cast<std::size_t>(i)],
                            &b = m.parameters.links[static_cast<std::size_t>(i)];
      CHECK(a.mass == Approx(b.mass).epsilon(1e-12));
      CHECK((a.com - b.com).norm() <= 1e-10);
      CHECK((a.inertia - b.inertia).norm() <= 1e-9 * (1 + b.inertia.norm()));
      CHECK(in.parameters.drives[static_cast<std::size_t>(i)].mass() ==
            m.parameters.drives[static_cast<std::size_t>(i)].mass());
    }
  }
}

TEST_CASE("drive masses: bad masses and mounts are refused, naming the field", "[drive_mass][validation]") {
  rpr::Parametersd p = rpr::example_parameters(1);
  p.drives[1].motor.mass = -1;
  CHECK_THROWS_WITH(rpr::Model1d(p), Catch::Contains("drives[1].motor.mass"));
  p = rpr::example_parameters(1);
  p.drives[2].mount = rpr::DriveMount::on_link(4);
  CHECK_THROWS_WITH(rpr::Model1d(p), Catch::Contains("drives[2].mount.link"));
  p = rpr::example_parameters(1);
  p.drives[2].mount = rpr::DriveMount::on_link(2, rpr::Vector3d(0, 1e3, 0));
  CHECK_THROWS_WITH(rpr::Model1d(p), Catch::Contains("drives[2].mount.position"));
  // A model file's mount with a link that is not an integer.
  nlohmann::json j = rpr::model_to_json(rpr::builtin_model(1));
  j["drives"][2]["mount"] = {{"link", 1.5}};
  CHECK_THROWS_WITH(rpr::model_from_json(j), Catch::Contains("drives[2].mount.link"));
}
