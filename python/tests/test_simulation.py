"""rpr.simulate against the physics the C++ simulation tests check (tests/test_simulation.cpp): energy conservation,
the analytic fall of scheme 2's slide and the time it hits an end stop; the integrators against each other; motor
torques given as constants and as Python functions; options, errors and failures."""

import numpy as np
import pytest

import rpr

Q0, QD0 = np.array([0.3, 0.1, 0.5]), np.array([0.8, 0.2, -1.0])
INTEGRATORS = ["cvode_bdf", "cvode_adams", "rk4", "semi_implicit_euler"] if rpr.has_cvode else [
    "rk4", "semi_implicit_euler"]
CVODE = [i for i in INTEGRATORS if i.startswith("cvode")]


def frictionless(scheme):
    """The example arm without friction and without position ranges (the end stops are the tests' own)."""
    d = rpr.Model.example(scheme).to_dict()
    for drive in d["drives"]:
        drive["viscous"] = drive["coulomb"] = 0.0
    del d["limits"]
    return rpr.Model.from_json(d)


def slide_acceleration(m):
    """The free fall of scheme 2's vertical slide, rotor inertia included: a = g m / (m + I_rho2 n2^2)."""
    d = m.to_dict()
    mass = d["links"][1]["mass"] + d["links"][2]["mass"] + d["payload"]["mass"]
    n2, rotor = d["drives"][1]["gear_ratio"], d["drives"][1]["rotor_inertia"]
    return 9.81 * mass / (mass + rotor * n2 * n2)


def total_energy(m, q, qd):
    return rpr.kinetic_energy(m, q, qd) + rpr.potential_energy(m, q)


@pytest.mark.parametrize("scheme", range(1, rpr.SCHEME_COUNT + 1))
def test_without_torque_and_friction_the_energy_is_conserved(scheme):
    m = frictionless(scheme)
    E0 = total_energy(m, Q0, QD0)
    scale = rpr.kinetic_energy(m, Q0, QD0) + abs(rpr.potential_energy(m, Q0))
    for integrator in CVODE or ["rk4"]:
        r = rpr.simulate(m, Q0, QD0, 5.0, dt_out=0.1, integrator=integrator, rtol=1e-12, atol=1e-12,
                         fixed_step=1e-4)
        assert r.t.shape == (51,) and r.q.shape == (51, 3) and r.qd.shape == (51, 3)
        assert r.t[0] == 0.0 and r.t[-1] == 5.0
        assert np.max(np.abs(total_energy(m, r.q, r.qd) - E0)) / scale < 1e-8
        assert r.stats["steps"] > 0 and r.stats["rhs_evaluations"] > 0


def test_scheme_2_slide_falls_with_the_analytic_acceleration():
    m = frictionless(2)
    a = slide_acceleration(m)
    for integrator in INTEGRATORS[:3]:
        r = rpr.simulate(m, Q0, QD0, 2.0, dt_out=0.05, integrator=integrator, fixed_step=1e-3)
        q2 = Q0[1] + QD0[1] * r.t - 0.5 * a * r.t ** 2
        assert np.max(np.abs(r.q[:, 1] - q2)) < 1e-8, integrator
        assert np.max(np.abs(r.qd[:, 1] - (QD0[1] - a * r.t))) < 1e-8, integrator


def test_an_end_stop_hit_is_located_at_its_analytic_time():
    m = frictionless(2)
    a = slide_acceleration(m)
    lower, q20, v0 = -0.3, 0.1, 0.2
    t_hit = (v0 + np.sqrt(v0 * v0 + 2 * a * (q20 - lower))) / a
    limits = [[-np.inf, np.inf], [lower, 1.0], [-np.inf, np.inf]]
    for integrator in INTEGRATORS:
        r = rpr.simulate(m, [0.2, q20, -0.3], [1.0, v0, 0.7], 5.0, integrator=integrator, fixed_step=1e-3,
                         limits=limits, on_limit="stop", dt_out=0.1)
        assert r.stopped_at_limit
        assert len(r.limit_events) == 1
        ev = r.limit_events[0]
        assert ev["joint"] == 1 and not ev["upper"] and ev["t"] == r.t[-1] and ev["q"][1] == lower
        assert ev["qd"][1] < 0
        assert abs(r.t[-1] - t_hit) < (1e-3 if integrator == "semi_implicit_euler" else 1e-8)


def test_the_models_position_ranges_are_end_stops_unless_model_end_stops_is_false():
    d = frictionless(2).to_dict()
    lower, q20, v0 = -0.3, 0.1, 0.2
    d["limits"] = [{"position": [-3.0, 3.0]}, {"position": [lower, 1.0]}, {"position": [-3.0, 3.0]}]
    m = rpr.Model.from_json(d)
    a = slide_acceleration(m)
    t_hit = (v0 + np.sqrt(v0 * v0 + 2 * a * (q20 - lower))) / a
    r = rpr.simulate(m, [0.2, q20, -0.3], [1.0, v0, 0.7], 5.0, integrator="rk4", fixed_step=1e-3, dt_out=0.1)
    assert r.stopped_at_limit and r.limit_events[0]["joint"] == 1 and abs(r.t[-1] - t_hit) < 1e-8
    free = rpr.simulate(m, [0.2, q20, -0.3], [1.0, v0, 0.7], t_hit + 0.5, integrator="rk4", fixed_step=1e-3,
                        dt_out=0.1, model_end_stops=False)
    assert not free.stopped_at_limit and free.q[-1, 1] < lower
    with pytest.raises(rpr.ParameterError, match="limits\\[1\\]"):
        rpr.simulate(m, [0.2, q20, -0.3], [1.0, v0, 0.7], 1.0, integrator="rk4",
                     limits=[[-np.inf, np.inf], [2.0, 3.0], [-np.inf, np.inf]])


def test_the_integrators_agree():
    m = frictionless(1)
    ref = rpr.simulate(m, Q0, QD0, 1.0, integrator="rk4", fixed_step=2e-4, dt_out=0.25)
    for integrator in CVODE:
        r = rpr.simulate(m, Q0, QD0, 1.0, integrator=integrator, rtol=1e-11, atol=1e-12, dt_out=0.25)
        assert np.array_equal(r.t, ref.t)
        assert np.max(np.abs(r.q - ref.q)) < 1e-8 and np.max(np.abs(r.qd - ref.qd)) < 1e-8


def test_motor_torques_constant_and_from_a_python_function():
    m = rpr.Model.example(3)
    motor = np.array([0.5, 0.05, -0.2])
    const = rpr.simulate(m, Q0, QD0, 0.5, motor=motor, integrator="rk4", dt_out=0.1)
    fn = rpr.simulate(m, Q0, QD0, 0.5, motor=lambda t, q, qd: motor, integrator="rk4", dt_out=0.1)
    assert np.array_equal(const.q, fn.q)
    assert np.all(const.motor_torque == motor)
    calls = []

    def damping(t, q, qd):
        assert q.shape == (3,) and qd.shape == (3,) and q.dtype == np.float64
        calls.append(t)
        return -0.01 * qd

    r = rpr.simulate(m, Q0, QD0, 0.5, motor=damping, integrator="rk4", fixed_step=1e-3, dt_out=0.1)
    assert len(calls) >= 4 * 500
    assert np.allclose(r.motor_torque, -0.01 * r.qd, rtol=0, atol=1e-15)


def test_samples_at_given_times():
    m = rpr.Model.example(1)
    times = [0.0, 0.1, 0.15, 0.4]
    # Free motion: the example arm would reach an end of its ranges before 0.4 s.
    r = rpr.simulate(m, Q0, QD0, times=times, integrator="rk4", model_end_stops=False)
    assert r.t.tolist() == times
    grid = rpr.simulate(m, Q0, QD0, 0.4, dt_out=0.05, integrator="rk4", model_end_stops=False)
    assert np.allclose(r.q[-1], grid.q[-1], rtol=0, atol=1e-9)


def test_bad_options_and_arguments_are_named():
    m = rpr.Model.example(1)
    cases = [
        (dict(rtol=0.0), "rtol"), (dict(atol=[1e-10] * 5), "atol"), (dict(atol=-1.0), "atol[0]"),
        (dict(max_steps=0), "max_steps"), (dict(fixed_step=0.0, integrator="rk4"), "fixed_step"),
        (dict(friction="none"), "friction"), (dict(on_limit="wall"), "on_limit"),
        (dict(integrator="euler"), "integrator"), (dict(limits=[[0, 1], [0, 1]]), "limits"),
        (dict(limits=[[1, 0], [-1, 1], [-1, 1]]), "limits[0]"), (dict(restitution=2.0), "restitution"),
        (dict(dt_out=0.0), "dt_out"), (dict(motor=[1.0, 2.0]), "motor"),
    ]
    for kwargs, field in cases:
        with pytest.raises(rpr.ParameterError) as e:
            rpr.simulate(m, Q0, QD0, 1.0, **kwargs)
        assert e.value.field == field, kwargs
    with pytest.raises(rpr.ParameterError) as e:
        rpr.simulate(m, [0, 0], QD0, 1.0)
    assert e.value.field == "q0"
    with pytest.raises(rpr.ParameterError) as e:
        rpr.simulate(m, Q0, QD0)
    assert e.value.field == "t_end"
    with pytest.raises(rpr.ParameterError) as e:
        rpr.simulate(m, Q0, QD0, 1.0, times=[0, 1])
    assert e.value.field == "t_end"
    with pytest.raises(rpr.ParameterError) as e:
        rpr.simulate(m, Q0, QD0, times=[0.0, 1.0, 0.5])
    assert e.value.field == "times[2]"
    with pytest.raises(rpr.ParameterError) as e:
        rpr.simulate(m, Q0, QD0, 1.0, motor=lambda t, q, qd: [1.0, 2.0])
    assert e.value.field == "motor"


def test_failures_raise_simulation_error_with_the_partial_result():
    m = rpr.Model.example(1)
    with pytest.raises(rpr.SimulationError) as e:
        rpr.simulate(m, Q0, QD0, 1.0, integrator="rk4", max_steps=50)
    err = e.value
    assert err.flag == "RPR_TOO_MUCH_WORK" and err.cause == "too_much_work"
    assert isinstance(err.partial, rpr.SimulationResult) and err.partial.t.shape[0] >= 1
    assert 0 < err.t < 1.0 and err.q.shape == (3,)
    with pytest.raises(rpr.SimulationError) as e:
        rpr.simulate(m, Q0, QD0, 1.0, motor=lambda t, q, qd: [np.nan, 0, 0], integrator="rk4")
    assert e.value.cause == "motor_callback_non_finite"
    with pytest.raises(ZeroDivisionError):
        rpr.simulate(m, Q0, QD0, 1.0, motor=lambda t, q, qd: 1 / 0)


@pytest.mark.skipif(rpr.has_cvode, reason="this build has SUNDIALS")
def test_without_sundials_cvode_is_refused_by_name():
    with pytest.raises(rpr.ParameterError, match="needs SUNDIALS") as e:
        rpr.simulate(rpr.Model.example(1), Q0, QD0, 1.0, integrator="cvode_bdf")
    assert e.value.field == "integrator"


@pytest.mark.skipif(not rpr.has_cvode, reason="this build has no SUNDIALS")
def test_the_default_integrator_is_cvode_bdf_with_sundials():
    m = rpr.Model.example(1)
    r = rpr.simulate(m, Q0, QD0, 1.0)
    assert r.stats["jacobian_evaluations"] > 0  # BDF's Newton iteration, not a fixed-step method
