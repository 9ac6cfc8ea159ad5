"""rpr.time_optimal: the time-optimal motion along the spline through joint waypoints, against the closed form of a
velocity- and acceleration-limited move, against its own constraints at every sample, and against toppra (where
installed) on the same spline and the same constraints."""
import numpy as np
import pytest

import rpr


def limited_model(scheme, velocity, acceleration, drives=None):
    """The example arm with the given joint limits; drives replaced where given."""
    d = rpr.Model.example(scheme).to_dict()
    for j in range(3):
        d["limits"][j]["velocity"] = velocity[j]
        d["limits"][j]["acceleration"] = acceleration[j]
        if drives is not None:
            d["drives"][j] = drives[j]
    return rpr.Model.from_json(d)


@pytest.mark.parametrize("scheme", range(1, rpr.SCHEME_COUNT + 1))
def test_one_joint_with_velocity_and_acceleration_limits_is_bang_coast_bang(scheme):
    # Joint 3 alone over D = 1 rad, |qd3| <= 1 rad/s, |qdd3| <= 2 rad/s^2: T = D / v + v / a = 1.5 s, the other
    # limits far away (the example drives move joint 3 much faster).
    m = limited_model(scheme, [3.0, 1.0, 1.0], [15.0, 6.0, 2.0])
    r = rpr.time_optimal(m, [[0.1, 0.4, -0.5], [0.1, 0.4, 0.5]], gridpoints=1000, dt=1e-3)
    assert r["duration"] == pytest.approx(1.5, rel=2e-3)
    assert r["q"].shape == (len(r["t"]), 3) and r["t"][-1] == pytest.approx(r["duration"])
    assert np.max(np.abs(r["qd"][:, 2])) <= 1.0 * (1 + 1e-6)
    assert np.max(np.abs(r["qdd"][:, 2])) <= 2.0 * (1 + 1e-6)
    assert np.allclose(r["q"][0], [0.1, 0.4, -0.5]) and np.allclose(r["q"][-1], [0.1, 0.4, 0.5])
    names = {a["constraint"] for a in r["active"]}
    assert "joint 3 velocity" in names and "joint 3 acceleration" in names


def test_the_motion_passes_the_drive_checks_and_the_phase_plane_is_below_its_limit():
    m = rpr.Model.example(1)
    waypoints = [[0.0, 0.3, 0.0], [0.6, 0.5, 0.4], [1.2, 0.35, 0.9]]
    r = rpr.time_optimal(m, waypoints)
    report = rpr.check_drives(m, r["t"], r["q"], r["qd"], r["qdd"])
    assert report["fits"], report
    assert np.all(r["sdot"] <= r["max_sdot"] * (1 + 1e-9))
    assert r["s"][0] == 0 and r["s"][-1] == 1 and r["s"].shape == r["sdot"].shape


def test_bad_waypoints_are_named():
    m = rpr.Model.example(1)
    with pytest.raises(rpr.ParameterError, match="waypoints"):
        rpr.time_optimal(m, [0.0, 0.3, 0.0])
    with pytest.raises(rpr.Error, match="waypoint"):
        rpr.time_optimal(m, [[0.0, 0.3, 0.0], [0.0, 0.3, 0.0]])
    with pytest.raises(rpr.Error, match="joint 2"):  # the slide's range is [0.05, 0.8] m
        rpr.time_optimal(m, [[0.0, 0.3, 0.0], [0.0, 1.5, 0.0]])


@pytest.mark.parametrize("scheme", range(1, rpr.SCHEME_COUNT + 1))
def test_gripper_waypoints_give_straight_segments_at_rest_at_each_corner(scheme):
    # The gripper points of three poses, on the branch of the first: every sample's gripper (by forward kinematics)
    # on the two segments, the arm standing at the middle corner, every drive check passed.
    m = rpr.Model.example(scheme)
    poses = np.array([[0.2, 0.35, 0.3], [0.7, 0.5, 0.15], [1.1, 0.4, 0.45]])  # one branch: q3 of one sign
    points = rpr.gripper_position(m, poses)
    r = rpr.time_optimal(m, gripper_waypoints=points, reference=poses[0], gridpoints=500, dt=2e-3)
    p = rpr.gripper_position(m, r["q"])

    def distance(x):
        best = np.inf
        for a, b in zip(points[:-1], points[1:]):
            t = np.clip(np.dot(x - a, b - a) / np.dot(b - a, b - a), 0.0, 1.0)
            best = min(best, np.linalg.norm(a + t * (b - a) - x))
        return best

    assert max(distance(x) for x in p) < 1e-9
    assert np.allclose(r["q"][0], poses[0], atol=1e-9) and np.allclose(r["q"][-1], poses[-1], atol=1e-9)
    corner = int(np.argmin(np.linalg.norm(p - points[1], axis=1)))
    assert np.linalg.norm(r["qd"][corner]) < 0.05 * np.max(np.linalg.norm(r["qd"], axis=1))
    assert rpr.check_drives(m, r["t"], r["q"], r["qd"], r["qdd"])["fits"]
    with pytest.raises(rpr.ParameterError, match="either waypoints"):
        rpr.time_optimal(m, poses, gripper_waypoints=points)
    with pytest.raises(rpr.ParameterError, match="either waypoints"):
        rpr.time_optimal(m)
    with pytest.raises(rpr.ParameterError, match="reference"):
        rpr.time_optimal(m, poses, reference=poses[0])
    with pytest.raises(rpr.Error, match="waypoint 1 is waypoint 0 again"):
        rpr.time_optimal(m, gripper_waypoints=[points[0], points[0]])
    with pytest.raises(rpr.Error, match="waypoint 0: .*out of reach"):
        rpr.time_optimal(m, gripper_waypoints=[100 * points[0], points[1]])


@pytest.mark.parametrize("scheme", range(1, rpr.SCHEME_COUNT + 1))
def test_the_duration_agrees_with_toppra_on_the_same_spline_and_constraints(scheme):
    toppra = pytest.importorskip("toppra")
    import toppra.algorithm as algo
    import toppra.constraint as constraint

    # Drives that state a plain joint-torque bound: efficiency 1, no gearbox or speed ratings, motor peak torque
    # tau_max / |n|, so |M_D| <= peak is |tau| <= tau_max; Coulomb friction as toppra's dry-friction term.
    example = rpr.Model.example(scheme).to_dict()
    tau_max = np.array([60.0, 250.0, 15.0])
    coulomb = np.array([0.02, 0.01, 0.01])
    drives = []
    for j in range(3):
        n = example["drives"][j]["gear_ratio"]
        drives.append({"rotor_inertia": example["drives"][j]["rotor_inertia"], "gear_ratio": n,
                       "coulomb": float(coulomb[j]), "motor": {"peak_torque": float(tau_max[j] / abs(n))}})
    vlim = np.array([2.0, 0.8, 3.0])
    alim = np.array([8.0, 4.0, 12.0])
    m = limited_model(scheme, vlim, alim, drives)
    frictionless = m.to_dict()
    for d in frictionless["drives"]:
        d["coulomb"] = 0.0
    m0 = rpr.Model.from_json(frictionless)
    dry = np.array([abs(d["gear_ratio"]) * d["coulomb"] for d in m.to_dict()["drives"]])

    rng = np.random.default_rng(scheme)
    for trial in range(3):
        lo = np.array([-1.5, 0.15, -1.5])
        hi = np.array([1.5, 0.7, 1.5])
        waypoints = lo + (hi - lo) * rng.uniform(0.2, 0.8, (4, 3))
        r = rpr.time_optimal(m, waypoints, gridpoints=1000, cycle_checks=False)

        path = toppra.SplineInterpolator(np.linspace(0, 1, len(waypoints)), waypoints)
        torque = constraint.JointTorqueConstraint(
            lambda q, qd, qdd: rpr.inverse_dynamics(m0, q, qd, qdd), np.column_stack([-tau_max, tau_max]), dry,
            discretization_scheme=constraint.DiscretizationType.Interpolation)
        solver = algo.TOPPRA([constraint.JointVelocityConstraint(np.column_stack([-vlim, vlim])),
                              constraint.JointAccelerationConstraint(np.column_stack([-alim, alim])), torque],
                             path, gridpoints=np.linspace(0, 1, 1000), parametrizer="ParametrizeConstAccel")
        trajectory = solver.compute_trajectory()
        assert trajectory is not None
        assert r["duration"] == pytest.approx(trajectory.duration, rel=0.01), (trial, r["duration"],
                                                                               trajectory.duration)
        # rpr's motion meets every constraint at every sample (toppra's only at its grid points).
        tau = rpr.inverse_dynamics(m, r["q"], r["qd"], r["qdd"])
        assert np.all(np.abs(tau) <= tau_max * (1 + 1e-6))
        assert np.all(np.abs(r["qd"]) <= vlim * (1 + 1e-6))
        assert np.all(np.abs(r["qdd"]) <= alim * (1 + 1e-6))
