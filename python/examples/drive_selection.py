#!/usr/bin/env python3
"""Drive selection from part catalogs: which motor and gearbox per joint to buy for the example arm of each scheme
and a pick-and-place cycle, from the repository's catalogs (examples/catalogs), with rpr.select_drives
(docs/python.md, "Selecting drives").

The cycle is two motions, each a minimum-jerk (quintic) rest-to-rest move, with a dwell at rest after each (the
gripper closing or opening): both must fit every drive check with the drives' own masses and rotors in the dynamics.
The script prints, per scheme, the lightest design (per joint: motor, gearbox, signed ratio, the pair's mass and its
worst check) and the Pareto front of total drive mass against worst margin, and draws the three fronts.

    pip install matplotlib
    python3 python/examples/drive_selection.py                   # writes drive_selection.png
    python3 python/examples/drive_selection.py --out docs/img/selection_pareto.png
"""

import argparse
import pathlib
import time

import numpy as np

import rpr

CATALOGS = pathlib.Path(__file__).resolve().parents[2] / "examples" / "catalogs"

# The cycle: pick at Q_PICK, place at Q_PLACE, DURATION seconds each way, DWELL seconds at rest after each move.
Q_PICK = np.array([0.0, 0.2, 0.0])
Q_PLACE = np.array([1.2, 0.45, 1.0])
DURATION = 1.2
DWELL = 0.5
SAMPLES = 201


def quintic(q0, q1, duration, samples):
    """A rest-to-rest minimum-jerk move as an (N, 10) array: t, q1..3, qd1..3, qdd1..3."""
    t = np.linspace(0.0, duration, samples)
    u = (t / duration)[:, None]
    d = (q1 - q0)[None, :]
    s = 10 * u**3 - 15 * u**4 + 6 * u**5
    ds = (30 * u**2 - 60 * u**3 + 30 * u**4) / duration
    dds = (60 * u - 180 * u**2 + 120 * u**3) / duration**2
    return np.column_stack([t, q0 + d * s, d * ds, d * dds])


def print_design(design):
    print(f"  total {design['mass']:.3f} kg, worst margin {100 * design['worst_margin']:.1f} %")
    print(f"  {'joint':<6}{'motor':<20}{'gearbox':<22}{'ratio':>10}{'mass_kg':>9}  worst check")
    for d in design["drives"]:
        worst = f"{d['worst_check']} {100 * d['margin']:.1f} % (motion {d['motion']})" if d["worst_check"] else "-"
        print(f"  {d['drive']:<6}{d['motor']:<20}{d['gearbox']:<22}{d['ratio']:>10.5g}{d['mass']:>9.3f}  {worst}")


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--out", default="drive_selection.png", help="the figure (PNG)")
    args = parser.parse_args()

    motions = [quintic(Q_PICK, Q_PLACE, DURATION, SAMPLES), quintic(Q_PLACE, Q_PICK, DURATION, SAMPLES)]
    print(f"cycle: q = {Q_PICK.tolist()} -> {Q_PLACE.tolist()} -> back, {DURATION} s each way "
          f"({SAMPLES} samples), {DWELL} s at rest after each")
    fronts = {}
    for scheme in range(1, rpr.SCHEME_COUNT + 1):
        model = rpr.Model.example(scheme)
        for motion in motions:  # inside the joint limits: the checks of the example's own drives
            report = rpr.check_drives(model, motion[:, 0], motion[:, 1:4], motion[:, 4:7], motion[:, 7:10])
            assert all(d["checks"][c]["ok"] for d in report["drives"] for c in ("position", "velocity",
                                                                               "acceleration"))
        start = time.perf_counter()
        r = rpr.select_drives(model, motions, CATALOGS / "motors.csv", CATALOGS / "gearboxes.csv",
                              CATALOGS / "compatibility.csv", top=1, dwell=DWELL)
        seconds = time.perf_counter() - start
        print(f"\nscheme {scheme}: {r['joint_checks']} joint checks, {r['designs_visited']} designs reached, "
              f"{seconds:.1f} s; left out: {', '.join(r['left_out'])}")
        if not r["designs"]:
            print("  no design fits: never fit per joint", [j["never_fit"] for j in r["joints"]])
            continue
        print_design(r["designs"][0])
        fronts[scheme] = [(p["mass"], 100 * p["worst_margin"]) for p in r["pareto"]]
        print("  Pareto front (total mass kg, worst margin %):",
              " ".join(f"({m:.3f}, {w:.1f})" for m, w in fronts[scheme]))

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7.0, 4.4))
    for (scheme, front), marker in zip(fronts.items(), "osD^v"):
        mass = [m for m, _ in front]
        margin = [w for _, w in front]
        ax.step(mass, margin, where="post", alpha=0.5)
        ax.plot(mass, margin, marker, color=ax.lines[-1].get_color(), label=f"scheme {scheme}")
    ax.set_xlabel("total drive mass [kg]")
    ax.set_ylabel("worst margin [%]")
    ax.set_title("Pareto fronts of the example arms on examples/catalogs (pick and place)")
    ax.grid(True, alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(args.out, dpi=110)
    print(f"\nwrote {args.out}")


if __name__ == "__main__":
    main()
