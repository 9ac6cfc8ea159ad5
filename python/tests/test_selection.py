"""rpr.select_drives: on the repository's catalogs the best design's model fits every motion; on a small catalog of
test parts the designs and the Pareto front equal those found by checking every design with rpr.check_drives on a
model whose drives are filled from the catalog rows here; the errors and an infeasible task."""

import itertools
import math
import pathlib

import numpy as np
import pytest

import rpr

CATALOGS = pathlib.Path(__file__).resolve().parents[2] / "examples" / "catalogs"


def quintic(q0, q1, duration, samples):
    """A rest-to-rest minimum-jerk motion as an (N, 10) array: t, q1..3, qd1..3, qdd1..3."""
    t = np.linspace(0.0, duration, samples)
    u = (t / duration)[:, None]
    d = (np.asarray(q1, dtype=float) - np.asarray(q0, dtype=float))[None, :]
    s = 10 * u**3 - 15 * u**4 + 6 * u**5
    ds = (30 * u**2 - 60 * u**3 + 30 * u**4) / duration
    dds = (60 * u - 180 * u**2 + 120 * u**3) / duration**2
    return np.column_stack([t, np.asarray(q0, dtype=float) + d * s, d * ds, d * dds])


def check(model, motion, dwell=0.0):
    return rpr.check_drives(model, motion[:, 0], motion[:, 1:4], motion[:, 4:7], motion[:, 7:10], dwell=dwell)


# A pick-and-place cycle: there in 2 s, back in 2 s (peak speeds 0.94, 0.19, 0.75 of the example arm's limits 3, 1,
# 4; accelerations 1.4, 0.29, 1.2 of 15, 6, 20).
PICK = quintic([0.0, 0.2, 0.0], [1.0, 0.4, 0.8], 2.0, 201)
PLACE = quintic([1.0, 0.4, 0.8], [0.0, 0.2, 0.0], 2.0, 201)


@pytest.mark.parametrize("scheme", range(1, rpr.SCHEME_COUNT + 1))
def test_best_design_of_the_repository_catalogs_fits(scheme):
    model = rpr.Model.example(scheme)
    for motion in (PICK, PLACE):
        checks = check(model, motion)["drives"]
        # Inside the joint limits with the example's own drives.
        assert all(d["checks"][name]["ok"] for d in checks for name in ("position", "velocity", "acceleration"))
    r = rpr.select_drives(model, [PICK, PLACE], CATALOGS / "motors.csv", str(CATALOGS / "gearboxes.csv"),
                          compatibility=CATALOGS / "compatibility.csv")
    assert r["objective"] == "mass"
    assert 1 <= len(r["designs"]) <= 5
    assert sum("no mass" in s for s in r["left_out"]) == 2
    masses = [d["mass"] for d in r["designs"]]
    assert masses == sorted(masses)
    for design in r["designs"]:
        assert design["mass"] == pytest.approx(sum(d["mass"] for d in design["drives"]), rel=1e-12)
        assert [d["drive"] for d in design["drives"]] == [1, 2, 3]
        m = design["model"]
        assert isinstance(m, rpr.Model) and m.scheme == scheme
        assert m.gear_ratios == pytest.approx([d["ratio"] for d in design["drives"]], rel=1e-12)
        reports = [check(m, motion) for motion in (PICK, PLACE)]
        assert all(rep["fits"] for rep in reports)
        worst = min(c["margin"] for rep in reports for d in rep["drives"] for c in d["checks"].values())
        assert design["worst_margin"] == pytest.approx(worst, rel=1e-9, abs=1e-12)
        for d in design["drives"]:
            assert d["worst_check"] in rpr_check_names()
            assert 1 <= d["motion"] <= 2 and d["margin"] >= design["worst_margin"]
    front = r["pareto"]
    assert front and front[0]["mass"] == masses[0]
    for a, b in zip(front, front[1:]):
        assert b["mass"] > a["mass"] and b["worst_margin"] > a["worst_margin"]
    assert len(r["joints"]) == 3 and all(j["pairs"] > 0 for j in r["joints"])
    assert r["joint_checks"] > 0 and r["designs_visited"] >= len(r["designs"])


def rpr_check_names():
    return set(check(rpr.Model.example(1), PICK)["drives"][0]["checks"])


# ---- a small catalog of test parts (made-up values of plausible size) ---------------------------------------------

MOTOR_HEADER = ("key,manufacturer,ID,mass,inertia,k_t,R,V,max_int_torque,max_cont_torque,max_int_speed,Rth1,Rth2,"
                "thermal_time_constant,max_temperature,cost")
MOTORS = [
    # key,    mass, inertia, k_t,  R,    V,  peak, cont, speed, Rth1, Rth2, tau_th, T_max, cost
    ("TM_S", 0.35, 1.2e-5, 0.035, 0.9, 24, 0.35, 0.12, 900, 4.0, 4.5, 25, 125, 90),
    ("TM_M", 0.80, 5.0e-5, 0.07, 0.45, 48, 1.2, 0.40, 700, 2.0, 3.0, 35, 125, 180),
    ("TM_L", 1.90, 1.5e-4, 0.12, 0.35, 48, 3.4, 0.85, 600, 1.5, 1.8, 60, 125, 350),
]
GEARBOX_HEADER = ("key,manufacturer,ID,ratio,mass,inertia,type,efficiency,direction,max_int_torque,max_cont_torque,"
                  "max_input_speed,cost")
GEARBOXES = [
    # key,    ratio, mass, inertia, type, efficiency, direction, peak, cont, input speed, cost
    ("TG_50", 50, 0.30, 3e-6, "strain_wave", None, -1, 25, 9, 400, 250),
    ("TG_100", 100, 0.55, 4e-6, "planetary", 0.75, 1, 50, 20, 500, 200),
    ("TG_160", 160, 1.10, 1.2e-5, "strain_wave", 0.85, -1, 110, 40, 400, 420),
    ("TS_5", 1256.637, 1.10, 3.0e-5, "screw", 0.85, 1, 7000, None, 520, 150),
    ("TS_10", 628.3185, 1.20, 3.2e-5, "screw", 0.90, 1, 6000, 3000, 700, 160),
]


def field(x):
    return "" if x is None else repr(x) if isinstance(x, float) else str(x)


def write_catalog(directory, motors=MOTORS, gearboxes=GEARBOXES, motor_rows=None):
    """motors.csv and gearboxes.csv in \\p directory; motor_rows replaces the motors' rows by these lines."""
    directory = pathlib.Path(directory)
    lines = motor_rows if motor_rows is not None else [
        ",".join([m[0], "Test", m[0][3:]] + [field(x) for x in m[1:]]) for m in motors]
    (directory / "motors.csv").write_text("\n".join([MOTOR_HEADER] + lines) + "\n")
    (directory / "gearboxes.csv").write_text("\n".join(
        [GEARBOX_HEADER] + [",".join([g[0], "Test", g[0][3:]] + [field(x) for x in g[1:]]) for g in gearboxes]) + "\n")
    return directory / "motors.csv", directory / "gearboxes.csv"


def filled_drive(base, motor, gearbox):
    """The drive of docs/tool.md "rpr select" from the rows: rotor_inertia = motor + gearbox inertia, gear_ratio =
    ratio x direction, the gearbox's efficiency (else base's), the ratings and masses; friction and mount kept."""
    _, m_mass, m_inertia, k_t, r, v, peak, cont, speed, rth1, rth2, tau_th, t_max, _ = motor
    _, ratio, g_mass, g_inertia, _, efficiency, direction, g_peak, g_cont, g_speed, _ = gearbox
    d = dict(base)
    d["rotor_inertia"] = m_inertia + g_inertia
    d["gear_ratio"] = ratio * direction
    if efficiency is not None:
        d["efficiency"] = efficiency
    ambient = base["motor"].get("ambient_temperature", 25.0)
    d["motor"] = {"rated_torque": cont, "peak_torque": peak, "max_speed": speed, "torque_constant": k_t,
                  "resistance": r, "supply_voltage": v, "thermal_resistance": rth1 + rth2,
                  "thermal_time_constant": tau_th, "max_temperature": t_max, "ambient_temperature": ambient,
                  "mass": m_mass}
    d["gearbox"] = {"rated_torque": g_cont, "peak_torque": g_peak, "max_input_speed": g_speed, "mass": g_mass}
    for part in (d["motor"], d["gearbox"]):
        for key in [k for k, x in part.items() if x is None]:
            del part[key]
    return d


def serves(gearbox, joint):
    return (gearbox[4] in ("screw", "rack", "belt")) == (joint == 1)


def every_design(model, motions, motors=MOTORS, gearboxes=GEARBOXES, dwell=0.0):
    """(mass, worst margin, fits, pairs) of every design, each checked whole with rpr.check_drives."""
    base = model.to_dict()
    pairs = [[(m, g) for m in motors for g in gearboxes if serves(g, j)] for j in range(3)]
    out = []
    for design in itertools.product(*pairs):
        d = dict(base)
        d["drives"] = [filled_drive(base["drives"][j], *design[j]) for j in range(3)]
        m = rpr.Model.from_json(d)
        reports = [check(m, motion, dwell) for motion in motions]
        fits = all(rep["fits"] for rep in reports)
        worst = min(c["margin"] for rep in reports for dr in rep["drives"] for c in dr["checks"].values())
        mass = 0.0
        for mo, g in design:
            mass += mo[1] + g[2]
        out.append((mass, worst, fits, [(mo[0], g[0]) for mo, g in design]))
    return out


# A faster cycle for the small catalog, so that the small parts do not all fit: 0.8 s each way.
FAST = [quintic([0.0, 0.2, 0.0], [1.0, 0.4, 1.0], 0.8, 161), quintic([1.0, 0.4, 1.0], [0.0, 0.2, 0.0], 0.8, 161)]


@pytest.mark.parametrize("scheme", range(1, rpr.SCHEME_COUNT + 1))
def test_equals_checking_every_design(scheme, tmp_path):
    model = rpr.Model.example(scheme)
    motors, gearboxes = write_catalog(tmp_path)
    everything = every_design(model, FAST)
    fitting = sorted(((mass, -worst) for mass, worst, fits, _ in everything if fits))
    assert 0 < len(fitting) < len(everything)  # the task separates the parts
    r = rpr.select_drives(model, FAST, motors, gearboxes, top=6)
    assert r["left_out"] == []
    assert r["designs"][0]["mass"] == fitting[0][0]
    assert [d["mass"] for d in r["designs"]] == pytest.approx([f[0] for f in fitting[:6]], rel=1e-12)
    # Of the lightest designs, the one with the largest worst margin first.
    assert r["designs"][0]["worst_margin"] == pytest.approx(-fitting[0][1], rel=1e-9)
    # The front: the lightest design, then each lightest with a larger worst margin.
    front = []
    for mass, negative in fitting:
        if not front or -negative > front[-1][1]:
            front.append((mass, -negative))
    assert [p["mass"] for p in r["pareto"]] == [f[0] for f in front]
    assert [p["worst_margin"] for p in r["pareto"]] == pytest.approx([f[1] for f in front], rel=1e-9)
    # The pairs reported make the model of the design.
    best = r["designs"][0]
    keys = [(d["motor"], d["gearbox"]) for d in best["drives"]]
    matches = [e for e in everything if e[3] == keys]
    assert len(matches) == 1 and matches[0][2]
    # Pairs per joint: 3 motors x 3 rotary gearboxes for joints 1 and 3, x 2 screws for the slide.
    assert [j["pairs"] for j in r["joints"]] == [9, 6, 9]


def test_motion_forms_and_the_other_objectives(tmp_path):
    model = rpr.Model.example(1)
    motors, gearboxes = write_catalog(tmp_path)
    as_array = rpr.select_drives(model, FAST, str(motors), str(gearboxes), pareto=False)
    as_tuples = rpr.select_drives(model, [(m[:, 0], m[:, 1:4], m[:, 4:7], m[:, 7:10]) for m in FAST], motors,
                                  gearboxes, pareto=False)
    as_dicts = rpr.select_drives(model, [{"t": m[:, 0], "q": m[:, 1:4], "qd": m[:, 4:7], "qdd": m[:, 7:10],
                                          "duration": m[-1, 0]} for m in FAST], motors, gearboxes, pareto=False)
    strip = lambda r: [{k: v for k, v in d.items() if k != "model"} for d in r["designs"]]  # noqa: E731
    assert strip(as_array) == strip(as_tuples) == strip(as_dicts)
    assert as_array["pareto"] == []
    # rpr.time_optimal's result is a motion dict too (its other keys ignored).
    timed = rpr.time_optimal(model, [[0.0, 0.2, 0.0], [0.5, 0.3, 0.5], [1.0, 0.4, 1.0]], gridpoints=200)
    from_timed = rpr.select_drives(model, [timed], motors, gearboxes, top=1, pareto=False)
    assert isinstance(from_timed["designs"], list) and from_timed["joint_checks"] > 0
    by_cost = rpr.select_drives(model, FAST, motors, gearboxes, objective="cost", top=3, pareto=False)
    costs = [d["cost"] for d in by_cost["designs"]]
    assert all(c is not None for c in costs) and costs == sorted(costs)
    by_margin = rpr.select_drives(model, FAST, motors, gearboxes, objective="margin", top=3, pareto=False)
    margins = [d["worst_margin"] for d in by_margin["designs"]]
    assert margins == sorted(margins, reverse=True)
    fitting = [e for e in every_design(model, FAST) if e[2]]
    assert margins[0] == pytest.approx(max(e[1] for e in fitting), rel=1e-9)
    # A dwell at rest after each motion: the holding torque counts in the RMS torque and the heat.
    dwelled = rpr.select_drives(model, FAST, motors, gearboxes, dwell=1.0, top=1, pareto=False)
    lightest = min(e[0] for e in every_design(model, FAST, dwell=1.0) if e[2])
    assert dwelled["designs"][0]["mass"] == lightest


def test_errors(tmp_path):
    model = rpr.Model.example(1)
    motors, gearboxes = write_catalog(tmp_path)
    rows = [",".join([m[0], "Test", m[0][3:]] + [field(x) for x in m[1:]]) for m in MOTORS]
    rows[1] = rows[1].replace(",0.8,", ",0.8kg,", 1)  # line 3: the mass
    (tmp_path / "bad").mkdir()
    bad_motors, _ = write_catalog(tmp_path / "bad", motor_rows=rows)
    with pytest.raises(rpr.FileError) as e:
        rpr.select_drives(model, FAST, bad_motors, gearboxes)
    message = str(e.value)
    assert str(bad_motors) in message and ":3:" in message and "column mass" in message
    assert isinstance(e.value, rpr.Error)
    with pytest.raises(rpr.FileError, match="cannot open"):
        rpr.select_drives(model, FAST, tmp_path / "none.csv", gearboxes)
    with pytest.raises(ValueError) as e:
        rpr.select_drives(model, FAST, motors, gearboxes, objective="speed")
    assert all(name in str(e.value) for name in ("mass", "cost", "margin", "speed"))
    with pytest.raises(rpr.ParameterError) as e:
        rpr.select_drives(model, FAST, motors, gearboxes, top=0)
    assert e.value.field == "top"
    with pytest.raises(rpr.ParameterError) as e:
        rpr.select_drives(model, FAST, motors, gearboxes, dwell=-1.0)
    assert e.value.field == "dwell"
    with pytest.raises(rpr.ParameterError) as e:
        rpr.select_drives(model, [FAST[0], FAST[1][:, :9]], motors, gearboxes)
    assert e.value.field == "motions[1]"
    with pytest.raises(rpr.ParameterError) as e:
        rpr.select_drives(model, [(FAST[0][:, 0], FAST[0][:5, 1:4], FAST[0][:, 4:7], FAST[0][:, 7:10])], motors,
                          gearboxes)
    assert e.value.field.startswith("motions[0].")
    with pytest.raises(rpr.ParameterError) as e:
        rpr.select_drives(model, [], motors, gearboxes)
    assert e.value.field == "motions"
    not_in_order = FAST[0].copy()
    not_in_order[5, 0] = not_in_order[4, 0]
    with pytest.raises(rpr.Error):
        rpr.select_drives(model, [not_in_order], motors, gearboxes)


def test_infeasible_task(tmp_path):
    model = rpr.Model.example(2)
    slow = [m[:8] + (1.0,) + m[9:] for m in MOTORS]  # max_int_speed 1 rad/s
    motors, gearboxes = write_catalog(tmp_path, motors=slow)
    r = rpr.select_drives(model, FAST, motors, gearboxes)
    assert r["designs"] == [] and r["pareto"] == []
    # The speeds are checked before any dynamics, for every joint: every pair fails, on the motor's speed.
    for j in r["joints"]:
        assert j["never_fit"] == j["checked"] == j["pairs"] > 0
        assert max(j["by_check"], key=j["by_check"].get) == "max_speed"
    assert r["joints"][2]["pairs"] == 9
    for j in r["joints"]:
        assert j["never_fit"] <= j["checked"] <= j["pairs"]
        assert sum(j["by_check"].values()) == j["never_fit"]
