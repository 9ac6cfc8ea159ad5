#!/usr/bin/env python3
"""Drive sizing over a sweep of payloads and gear ratios: which gear ratio of joint 1 lets a given servo motor move
the example arm of scheme 1 along a point-to-point motion, for payloads of 0 to 10 kg (docs/python.md).

For every payload and gear ratio the script builds the model (rpr.Model.from_json on the example's dict with the
payload and the ratio changed), evaluates inverse dynamics over the whole motion as one batch, and reads off the
figures a drive is sized by: the peak and the RMS motor torque and the peak motor speed. A motor fits when its peak
torque covers the peak, its rated (continuous) torque the RMS, and its top speed the peak speed. A higher ratio
lowers the torque the load asks of the motor but raises the reflected rotor inertia I_rho n^2 and the speed, so the
RMS torque has a minimum and the usable ratios a window, which closes as the payload grows.

    pip install matplotlib
    python3 python/examples/drive_sizing.py                      # writes drive_sizing.png
    python3 python/examples/drive_sizing.py --out docs/img/python_drive_sizing.png
"""

import argparse

import numpy as np

import rpr

# The motion: point to point from Q_START to Q_END in DURATION seconds, a minimum-jerk (quintic) profile per joint.
Q_START = np.array([0.0, 0.3, 0.0])
Q_END = np.array([1.5, 0.6, 0.8])
DURATION = 1.0
RATE = 1000.0  # samples per second

# The motor considered for joint 1 (a small servo): rated torque, peak torque [N m], top speed [rad/s].
MOTOR_RATED = 0.21
MOTOR_PEAK = 0.63
MOTOR_SPEED = 5000 * 2 * np.pi / 60

PAYLOADS = np.linspace(0.0, 10.0, 21)  # kg
RATIOS = np.geomspace(20.0, 400.0, 48)  # gear ratio of joint 1


def point_to_point(q0, q1, duration, rate):
    """Times and q, qd, qdd (each (N, 3)) of a minimum-jerk move: s(u) = 10 u^3 - 15 u^4 + 6 u^5, u = t / T."""
    t = np.linspace(0.0, duration, int(round(duration * rate)) + 1)
    u = (t / duration)[:, None]
    d = (q1 - q0)[None, :]
    s = 10 * u**3 - 15 * u**4 + 6 * u**5
    ds = (30 * u**2 - 60 * u**3 + 30 * u**4) / duration
    dds = (60 * u - 180 * u**2 + 120 * u**3) / duration**2
    return t, q0 + d * s, d * ds, d * dds


def drive_figures(model, t, q, qd, qdd):
    """Peak and RMS motor torque [N m] and peak motor speed [rad/s] of each drive over the motion."""
    motor = rpr.motor_torques(model, rpr.inverse_dynamics(model, q, qd, qdd))
    speed = qd * np.asarray(model.gear_ratios)
    # RMS over time, the trapezoidal rule on M_D^2 (as `rpr loads` computes it).
    square = motor**2
    integral = np.sum(0.5 * (square[1:] + square[:-1]) * np.diff(t)[:, None], axis=0)
    rms = np.sqrt(integral / (t[-1] - t[0]))
    return np.max(np.abs(motor), axis=0), rms, np.max(np.abs(speed), axis=0)


def sweep():
    """Peak and RMS motor torque and peak speed of drive 1 for every payload (rows) and gear ratio (columns)."""
    t, q, qd, qdd = point_to_point(Q_START, Q_END, DURATION, RATE)
    base = rpr.Model.example(1).to_dict()
    peak, rms, speed = (np.empty((len(PAYLOADS), len(RATIOS))) for _ in range(3))
    for i, payload in enumerate(PAYLOADS):
        for k, ratio in enumerate(RATIOS):
            d = dict(base)
            d["payload"] = dict(base["payload"], mass=float(payload))
            d["drives"] = [dict(base["drives"][0], gear_ratio=float(ratio))] + base["drives"][1:]
            p, r, s = drive_figures(rpr.Model.from_json(d), t, q, qd, qdd)
            peak[i, k], rms[i, k], speed[i, k] = p[0], r[0], s[0]
    return peak, rms, speed


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--out", default="drive_sizing.png", help="the figure (PNG)")
    args = parser.parse_args()

    peak, rms, speed = sweep()
    # How far each motor limit is used: the motor fits where all three are at most 1.
    usage = np.maximum.reduce([peak / MOTOR_PEAK, rms / MOTOR_RATED, speed / MOTOR_SPEED])
    for i, payload in enumerate(PAYLOADS):
        fits = RATIOS[usage[i] <= 1]
        best = RATIOS[np.argmin(rms[i])]
        window = f"{fits.min():.0f} .. {fits.max():.0f}" if fits.size else "none"
        print(f"payload {payload:4.1f} kg: lowest RMS torque {rms[i].min():.3f} N m at ratio {best:.0f}; "
              f"ratios that fit the motor: {window}")

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import matplotlib.ticker

    fig, (left, right) = plt.subplots(1, 2, figsize=(11, 4.3))
    for i in range(0, len(PAYLOADS), 4):
        line, = left.semilogx(RATIOS, rms[i], label=f"payload {PAYLOADS[i]:.1f} kg")
        left.semilogx(RATIOS, peak[i], "--", color=line.get_color(), linewidth=0.8)
    left.axhline(MOTOR_RATED, color="k", linewidth=1)
    left.axhline(MOTOR_PEAK, color="k", linewidth=1, linestyle="--")
    left.text(RATIOS[0], MOTOR_RATED, " rated torque", va="bottom")
    left.text(RATIOS[0], MOTOR_PEAK, " peak torque", va="bottom")
    left.set_xlabel("gear ratio of joint 1")
    left.set_ylabel("motor torque of drive 1 [N m]")
    left.set_title("RMS (solid) and peak (dashed) motor torque")
    left.set_ylim(0, 2.5 * MOTOR_PEAK)
    left.legend(fontsize=8)

    mesh = right.pcolormesh(RATIOS, PAYLOADS, usage, shading="nearest", cmap="RdYlGn_r", vmin=0, vmax=2)
    right.contour(RATIOS, PAYLOADS, usage, levels=[1.0], colors="k")
    right.set_xscale("log")
    right.set_xlabel("gear ratio of joint 1")
    right.set_ylabel("payload [kg]")
    right.set_title("the motor fits inside the black line")
    fig.colorbar(mesh, ax=right, label="largest of peak, RMS, speed over the motor's")
    for ax in (left, right):
        ax.set_xticks([20, 30, 50, 100, 200, 400])
        ax.xaxis.set_major_formatter(matplotlib.ticker.ScalarFormatter())
        ax.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
    states = int(round(DURATION * RATE)) + 1
    fig.suptitle(f"Drive 1 of the scheme-1 example arm, q = {Q_START.tolist()} to {Q_END.tolist()} in {DURATION} s: "
                 f"{peak.size} models x {states} states of inverse dynamics")
    fig.tight_layout()
    fig.savefig(args.out, dpi=110)
    print(f"figure: {args.out}")


if __name__ == "__main__":
    main()
