#!/usr/bin/env python3
"""Plots the CSV files of the rpr tool (docs/tool.md) to a PNG: joint motion and motor torques.

    python3 tools/plot_csv.py traj.csv loads.csv -o loads.png [--title TEXT]
    python3 tools/plot_csv.py sim.csv -o sim.png
    python3 tools/plot_csv.py sim.csv --overlay traj.csv -o tracking.png

Installed with the tool as `rpr-plot` (bin/ next to `rpr`).

    python3 tools/plot_csv.py phase.csv -o phase.png
    python3 tools/plot_csv.py traj.csv loads.csv --model model.json -o loads.png

Give one or more CSV files written by `rpr trajectory`, `rpr loads` or `rpr simulate`; their columns are taken by
name (a later file's column of the same name is ignored). Panels, where the columns exist:
  revolute joints q1, q3 [rad] | slide q2 [m]
  motor torques motor1..3 [N m] | motor power power1..3 [W] (else joint velocities dq1..dq3)
--model FILE (a model file, e.g. from `rpr check --out`) draws each drive's peak motor torque, +-peak_torque, dashed
in the motor-torque panel.
--overlay CSV draws the same columns of another file dashed over them, e.g. the reference trajectory under the
simulated motion of `rpr simulate --track`, with the largest difference of each overlaid column in the legend (the
overlay interpolated linearly at the other file's times), also printed.
A phase-plane file of `rpr trajectory --time-optimal --phase-plane` (columns s, sdot, max_sdot) is drawn alone: the
path speed over s, the time-optimal solution under the maximum-velocity curve.
Needs numpy and matplotlib (pip install matplotlib); the build and the tests never need this script.
"""
import argparse
import sys

try:
    import numpy as np
except ImportError:
    sys.exit("rpr-plot needs numpy and matplotlib, which this Python does not have: "
             f"{sys.executable} -m pip install numpy matplotlib (in a virtual environment: python3 -m venv .venv && "
             ". .venv/bin/activate && pip install numpy matplotlib, then run rpr-plot with .venv/bin/python)")


def read(path):
    try:
        data = np.genfromtxt(path, delimiter=",", names=True, dtype=float, encoding="utf-8")
    except (OSError, ValueError) as e:
        sys.exit(f"{path}: not a CSV file with a header line: {str(e).strip().splitlines()[0]}")
    if data.shape == ():
        data = data.reshape(1)
    return {name: data[name] for name in data.dtype.names}


def peak_torques(path):
    """Each drive's peak motor torque [N m] from a model file (None where it has none)."""
    import json
    try:
        with open(path, encoding="utf-8") as f:
            model = json.load(f)
        drives = model.get("drives", [{}, {}, {}])
        return [d.get("motor", {}).get("peak_torque") for d in drives]
    except (OSError, ValueError, AttributeError) as e:
        sys.exit(f"{path}: not a model file: {e}")


def plot_phase_plane(plt, paths, out, title):
    """The phase plane of each file: sdot over s, the maximum-velocity curve (empty where unbounded) above it."""
    fig, ax = plt.subplots(figsize=(8, 5), constrained_layout=True)
    top = 0.0
    for path in paths:
        cols = read(path)
        label = f" ({path})" if len(paths) > 1 else ""
        line = ax.plot(cols["s"], cols["sdot"], label="time-optimal sdot" + label)[0]
        if "max_sdot" in cols:
            ax.plot(cols["s"], cols["max_sdot"], "--", color=line.get_color(), alpha=0.8,
                    label="maximum-velocity curve" + label)
        top = max(top, float(np.max(cols["sdot"])))
    ax.set_ylim(0, 1.5 * top if top > 0 else 1)  # the curve is unbounded where the arm stands (q' = 0)
    ax.set_xlabel("s")
    ax.set_ylabel("path speed ds/dt [1/s]")
    ax.set_title(title or "Phase plane", fontsize=10)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    fig.savefig(out, dpi=100)
    print(f"wrote {out}")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("csv", nargs="+", help="CSV files of rpr trajectory, loads or simulate")
    ap.add_argument("-o", "--out", required=True, help="output PNG")
    ap.add_argument("--title", default=None, help="figure title")
    ap.add_argument("--overlay", default=None, help="CSV whose columns are drawn dashed over the others'")
    ap.add_argument("--model", default=None, help="model file whose peak motor torques are drawn as limits")
    args = ap.parse_args()

    try:
        import matplotlib
    except ImportError:
        sys.exit("rpr-plot needs matplotlib, which this Python does not have: "
                 f"{sys.executable} -m pip install matplotlib (or in a virtual environment: pip install matplotlib)")

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    phase = [path for path in args.csv if {"s", "sdot"} <= set(read(path))]
    if phase:
        if len(phase) != len(args.csv) or args.overlay or args.model:
            sys.exit(f"{phase[0]}: a phase-plane file (columns s, sdot) is plotted alone, without --overlay or --model")
        plot_phase_plane(plt, phase, args.out, args.title)
        return
    peaks = peak_torques(args.model) if args.model else [None, None, None]

    # (t, column) per name: each file keeps its own time axis.
    series = {}
    for path in args.csv:
        cols = read(path)
        if "t" not in cols:
            sys.exit(f"{path}: no column t")
        for name, values in cols.items():
            if name != "t" and name not in series:
                series[name] = (cols["t"], values)

    overlay = {}
    if args.overlay:
        cols = read(args.overlay)
        if "t" not in cols:
            sys.exit(f"{args.overlay}: no column t")
        overlay = {name: (cols["t"], v) for name, v in cols.items() if name != "t"}
        if not any(name in series for name in overlay):
            sys.exit(f"{args.overlay}: no column in common with {', '.join(args.csv)}")

    differences = []

    def plot(ax, names, labels, ylabel, title):
        drawn = False
        for name, label in zip(names, labels):
            if name in series:
                t, y = series[name]
                line = ax.plot(t, y, label=label)[0]
                drawn = True
                if name in overlay:
                    to, yo = overlay[name]
                    text = f"{label} ({args.overlay})"
                    inside = (t >= to[0]) & (t <= to[-1])
                    if np.any(inside):  # the overlay interpolated linearly at the plotted file's times
                        d = np.max(np.abs(y[inside] - np.interp(t[inside], to, yo)))
                        text += f", max diff {d:.3g}"
                        differences.append(f"{name}: max difference {d:.6g}")
                    ax.plot(to, yo, "--", color=line.get_color(), alpha=0.8, label=text)
        ax.set_title(title, fontsize=10)
        ax.set_xlabel("t [s]")
        ax.set_ylabel(ylabel)
        ax.grid(True, alpha=0.3)
        if drawn:
            ax.legend(fontsize=8)
        else:
            ax.text(0.5, 0.5, "no data", ha="center", va="center", transform=ax.transAxes)
        return drawn

    fig, axes = plt.subplots(2, 2, figsize=(10, 7), constrained_layout=True)
    plot(axes[0, 0], ["q1", "q3"], ["q1", "q3"], "angle [rad]", "Revolute joints")
    plot(axes[0, 1], ["q2"], ["q2"], "position [m]", "Slide (joint 2)")
    if plot(axes[1, 0], ["motor1", "motor2", "motor3"], ["drive 1", "drive 2", "drive 3"], "M_D [N m]",
            "Motor torques"):
        colors = {line.get_label(): line.get_color() for line in axes[1, 0].get_lines()}
        for j, peak in enumerate(peaks):
            if peak is not None and f"motor{j + 1}" in series:
                color = colors.get(f"drive {j + 1}", f"C{j}")
                axes[1, 0].axhline(peak, ls=":", color=color, label=f"peak torque drive {j + 1}")
                axes[1, 0].axhline(-peak, ls=":", color=color)
        if any(p is not None for p in peaks):
            axes[1, 0].legend(fontsize=8)
    if any(f"power{j}" in series for j in (1, 2, 3)):
        plot(axes[1, 1], ["power1", "power2", "power3"], ["drive 1", "drive 2", "drive 3"], "P [W]",
             "Motor mechanical power M_D n qd")
    else:
        plot(axes[1, 1], ["dq1", "dq2", "dq3"], ["dq1 [rad/s]", "dq2 [m/s]", "dq3 [rad/s]"], "velocity",
             "Joint velocities")
    if args.title:
        fig.suptitle(args.title)
    fig.savefig(args.out, dpi=100)
    print(f"wrote {args.out}")
    for line in differences:
        print(f"overlay {args.overlay}: {line}")


if __name__ == "__main__":
    main()
