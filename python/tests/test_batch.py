"""Batches against single calls for every function, and the arrays the package takes and gives: shapes, dtypes,
memory orders, broadcasting, threads, and the errors for a wrong shape."""

import numpy as np
import pytest

import rpr
from conftest import random_states, rel_error

N = 37  # not a multiple of the batch code's packet width


def single_and_batch_cases():
    """(name, function of (model, q, qd, qdd) for one state or a batch): every function of the states."""
    tau = lambda m, q: np.asarray(q) * [30.0, 400.0, -8.0]  # noqa: E731  (the same for one state and a batch)
    return [
        ("inverse_dynamics", lambda m, q, qd, qdd: rpr.inverse_dynamics(m, q, qd, qdd)),
        ("inverse_dynamics smooth", lambda m, q, qd, qdd: rpr.inverse_dynamics(m, q, qd, qdd, friction="smooth")),
        ("forward_dynamics", lambda m, q, qd, qdd: rpr.forward_dynamics(m, q, qd, tau(m, q))),
        ("forward_dynamics smooth", lambda m, q, qd, qdd: rpr.forward_dynamics(m, q, qd, tau(m, q), "smooth")),
        ("mass_matrix", lambda m, q, qd, qdd: rpr.mass_matrix(m, q)),
        ("inverse_mass_matrix", lambda m, q, qd, qdd: rpr.inverse_mass_matrix(m, q)),
        ("coriolis_matrix", lambda m, q, qd, qdd: rpr.coriolis_matrix(m, q, qd)),
        ("coriolis_vector", lambda m, q, qd, qdd: rpr.coriolis_vector(m, q, qd)),
        ("gravity_torque", lambda m, q, qd, qdd: rpr.gravity_torque(m, q)),
        ("friction_torque", lambda m, q, qd, qdd: rpr.friction_torque(m, qd)),
        ("motor_torques", lambda m, q, qd, qdd: rpr.motor_torques(m, qdd)),
        ("joint_torques", lambda m, q, qd, qdd: rpr.joint_torques(m, qdd)),
        ("kinetic_energy", lambda m, q, qd, qdd: rpr.kinetic_energy(m, q, qd)),
        ("potential_energy", lambda m, q, qd, qdd: rpr.potential_energy(m, q)),
        ("mass_matrix_partials", lambda m, q, qd, qdd: np.stack(rpr.mass_matrix_partials(m, q), axis=-3)),
        ("gravity_torque_jacobian", lambda m, q, qd, qdd: rpr.gravity_torque_jacobian(m, q)),
        ("inverse_dynamics_derivatives",
         lambda m, q, qd, qdd: np.stack(rpr.inverse_dynamics_derivatives(m, q, qd, qdd), axis=-3)),
        ("forward_dynamics_derivatives",
         lambda m, q, qd, qdd: np.stack(rpr.forward_dynamics_derivatives(m, q, qd, tau(m, q)), axis=-3)),
        ("regressor", lambda m, q, qd, qdd: rpr.regressor(m, q, qd, qdd)),
        ("link_frames", lambda m, q, qd, qdd: rpr.link_frames(m, q)),
        ("gripper_pose", lambda m, q, qd, qdd: rpr.gripper_pose(m, q)),
        ("gripper_position", lambda m, q, qd, qdd: rpr.gripper_position(m, q)),
        ("link_kinematics",
         lambda m, q, qd, qdd: np.stack([v for v in rpr.link_kinematics(m, q, qd, qdd).values()], axis=-3)),
        ("gripper_jacobian", lambda m, q, qd, qdd: rpr.gripper_jacobian(m, q)),
        ("gripper_velocity", lambda m, q, qd, qdd: rpr.gripper_velocity(m, q, qd)),
        ("gripper_jacobian_dot_times_qd", lambda m, q, qd, qdd: rpr.gripper_jacobian_dot_times_qd(m, q, qd)),
        ("inverse_kinematics_nearest",
         lambda m, q, qd, qdd: rpr.inverse_kinematics_nearest(m, rpr.gripper_position(m, q), q + 0.01)),
        ("inverse_velocity_kinematics", lambda m, q, qd, qdd: rpr.inverse_velocity_kinematics(m, q, qd)["qd"]),
        ("position_jacobian_conditioning",
         lambda m, q, qd, qdd: np.stack([rpr.position_jacobian_conditioning(m, q)[k] for k in ("det", "sigma_min")],
                                        axis=-1)),
    ]


CASES = single_and_batch_cases()


@pytest.mark.parametrize("name,f", CASES, ids=[c[0] for c in CASES])
def test_a_batch_gives_the_single_results(example, name, f):
    q, qd, qdd = random_states(N, seed=example.scheme)
    batch = f(example, q, qd, qdd)
    single = np.stack([np.asarray(f(example, q[i], qd[i], qdd[i])) for i in range(N)])
    assert batch.dtype == np.float64 and batch.shape == single.shape and batch.shape[0] == N
    if name.startswith(("inverse_dynamics", "forward_dynamics")) and "derivatives" not in name:
        # The batch code (vectorised sin/cos, 1 ulp) against the per-state functions: docs/batch.md's bounds.
        assert rel_error(batch, single) < 1e-13
    else:
        assert np.array_equal(batch, single)  # the same per-state function, state by state


def test_inverse_kinematics_batches_give_the_single_results():
    m = rpr.Model.example(3)
    q = random_states(N)[0]
    x = rpr.gripper_position(m, q)
    batch = rpr.inverse_kinematics(m, x)
    for i in range(N):
        one = rpr.inverse_kinematics(m, x[i])
        assert one["count"] == batch["count"][i] and one["status"] == batch["status"][i]
        assert np.array_equal(one["q"], batch["q"][i, : one["count"]])


def test_dtypes_and_memory_orders_of_the_input_do_not_change_the_result():
    m = rpr.Model.example(1)
    q, qd, qdd = random_states(N)
    ref = rpr.inverse_dynamics(m, q, qd, qdd)
    assert ref.flags["C_CONTIGUOUS"]
    fortran = [np.asfortranarray(x) for x in (q, qd, qdd)]
    assert not fortran[0].flags["C_CONTIGUOUS"]
    assert np.array_equal(rpr.inverse_dynamics(m, *fortran), ref)
    wide = [np.repeat(x, 2, axis=0)[::2] for x in (q, qd, qdd)]  # strided views
    assert np.array_equal(rpr.inverse_dynamics(m, *wide), ref)
    lists = [x.tolist() for x in (q, qd, qdd)]
    assert np.array_equal(rpr.inverse_dynamics(m, *lists), ref)
    as_float32 = [x.astype(np.float32) for x in (q, qd, qdd)]
    expected = rpr.inverse_dynamics(m, *[x.astype(np.float64) for x in as_float32])
    assert np.array_equal(rpr.inverse_dynamics(m, *as_float32), expected)
    ints = rpr.inverse_dynamics(m, [0, 1, 0], [0, 0, 0], [1, 2, 3])
    assert ints.dtype == np.float64 and np.array_equal(ints, rpr.inverse_dynamics(m, [0.0, 1, 0], [0.0] * 3, [1.0, 2, 3]))
    assert np.array_equal(rpr.mass_matrix(m, np.asfortranarray(q)), rpr.mass_matrix(m, q))


def test_one_state_next_to_a_batch_stands_for_every_state():
    m = rpr.Model.example(2)
    q, qd, qdd = random_states(N)
    got = rpr.inverse_dynamics(m, q, [0.1, 0.2, 0.3], qdd)
    assert np.array_equal(got, rpr.inverse_dynamics(m, q, np.tile([0.1, 0.2, 0.3], (N, 1)), qdd))
    assert rpr.kinetic_energy(m, q, qd[0]).shape == (N,)


def test_single_states_give_single_results():
    m = rpr.Model.example(1)
    q = [0.1, 0.2, 0.3]
    assert rpr.inverse_dynamics(m, q, q, q).shape == (3,)
    assert rpr.mass_matrix(m, q).shape == (3, 3)
    assert rpr.link_frames(m, q).shape == (3, 4, 4)
    assert rpr.gripper_jacobian(m, q).shape == (6, 3)
    assert rpr.regressor(m, q, q, q).shape == (3, 18)
    assert isinstance(rpr.kinetic_energy(m, q, q), float)
    assert isinstance(rpr.potential_energy(m, q), float)
    # A batch of one state is a batch.
    assert rpr.inverse_dynamics(m, [q], [q], [q]).shape == (1, 3)
    assert rpr.mass_matrix(m, np.zeros((0, 3))).shape == (0, 3, 3)
    assert rpr.inverse_dynamics(m, np.zeros((0, 3)), np.zeros((0, 3)), np.zeros((0, 3))).shape == (0, 3)


def test_threads_give_the_results_of_one_thread():
    m = rpr.Model.example(3)
    q, qd, qdd = random_states(5000)
    for f in (lambda t: rpr.inverse_dynamics(m, q, qd, qdd, threads=t),
              lambda t: rpr.forward_dynamics(m, q, qd, qdd, threads=t),
              lambda t: rpr.mass_matrix(m, q, threads=t)):
        one = f(1)
        for threads in (2, 3, 0):
            assert np.array_equal(f(threads), one)


@pytest.mark.parametrize("bad,shape", [([1.0, 2.0], "(2,)"), (np.zeros((4, 2)), "(4, 2)"),
                                       (np.zeros((2, 3, 3)), "(2, 3, 3)"), (1.0, "()"), (np.zeros(0), "(0,)")])
def test_a_wrong_shape_is_a_value_error_naming_the_argument(bad, shape):
    m = rpr.Model.example(1)
    with pytest.raises(rpr.ParameterError) as e:
        rpr.inverse_dynamics(m, [0, 0, 0], bad, [0, 0, 0])
    assert isinstance(e.value, ValueError)
    assert e.value.field == "qd"
    assert str(e.value) == f"qd: expected shape (3,) or (N, 3), got {shape}"


def test_other_argument_errors_name_the_argument():
    m = rpr.Model.example(1)
    with pytest.raises(rpr.ParameterError, match=r"^qdd: 5 states, q has 4$") as e:
        rpr.inverse_dynamics(m, np.zeros((4, 3)), [0, 0, 0], np.zeros((5, 3)))
    assert e.value.field == "qdd"
    with pytest.raises(rpr.ParameterError, match=r"^q: must be an array of numbers") as e:
        rpr.mass_matrix(m, ["a", "b", "c"])
    with pytest.raises(rpr.ParameterError, match=r'^friction: must be "exact" or "smooth" \(got "sign"\)$'):
        rpr.inverse_dynamics(m, [0, 0, 0], [0, 0, 0], [0, 0, 0], friction="sign")
    with pytest.raises(rpr.ParameterError, match=r"^threads: must be >= 1, or 0 for one per core \(got -1\)$"):
        rpr.mass_matrix(m, [0, 0, 0], threads=-1)
    with pytest.raises(rpr.ParameterError, match=r"^lambda_max: must be > 0 \(got 0\)$"):
        rpr.inverse_velocity_kinematics(m, [0, 0, 0], [0, 0, 0], lambda_max=0)


def test_non_finite_inputs_give_non_finite_outputs():
    m = rpr.Model.example(1)
    q, qd, qdd = random_states(8)
    q[3, 2] = np.nan
    tau = rpr.inverse_dynamics(m, q, qd, qdd)
    assert np.any(np.isnan(tau[3])) and np.all(np.isfinite(np.delete(tau, 3, axis=0)))


def test_batches_are_the_library_batch_results_to_the_bit(example):
    """The batch path reads NumPy's (N, 3) arrays in place with the kernels of rpr::inverse_dynamics_batch: the same
    numbers as that function on the states as structure of arrays (for the tilted gravity of the fixture and for
    vertical gravity, where the kernels skip q1)."""
    q, qd, qdd = random_states(1001, seed=example.scheme)
    soa = [np.ascontiguousarray(x.T) for x in (q, qd, qdd)]
    for model in (example, rpr.Model.example(example.scheme)):
        for friction in ("exact", "smooth"):
            _, tau = rpr._rpr._time_inverse_dynamics_batch(model, *soa, repeats=1, friction=friction)
            assert np.array_equal(rpr.inverse_dynamics(model, q, qd, qdd, friction=friction), tau.T)
