"""The time-optimal motion along a spline through joint waypoints by rpr.time_optimal and by toppra on the same
problem (the same not-a-knot spline; joint velocity, acceleration and torque limits; Coulomb friction as toppra's
dry-friction term; 1000 grid points unless --gridpoints): both durations, both run times from one run, rpr's uniform
slowing for its samples between the grid points, and the phase plane.

    python python/examples/time_optimal_vs_toppra.py [--scheme N] [--repeat R] [--gridpoints K] [--out phase_plane.png]

Needs numpy, toppra and (for --out) matplotlib.
"""
import argparse
import time

import numpy as np

import rpr


def problem(scheme):
    """The model (drives stating a plain joint-torque bound), its frictionless twin for toppra's inverse dynamics,
    the limits and the waypoints."""
    d = rpr.Model.example(scheme).to_dict()
    tau_max = np.array([60.0, 250.0, 15.0])
    coulomb = np.array([0.02, 0.01, 0.01])
    vlim = np.array([2.0, 0.8, 3.0])
    alim = np.array([8.0, 4.0, 12.0])
    for j in range(3):
        n = d["drives"][j]["gear_ratio"]
        d["drives"][j] = {"rotor_inertia": d["drives"][j]["rotor_inertia"], "gear_ratio": n,
                          "coulomb": float(coulomb[j]), "motor": {"peak_torque": float(tau_max[j] / abs(n))}}
        d["limits"][j]["velocity"] = float(vlim[j])
        d["limits"][j]["acceleration"] = float(alim[j])
    model = rpr.Model.from_json(d)
    for drive in d["drives"]:
        drive["coulomb"] = 0.0
    frictionless = rpr.Model.from_json(d)
    dry = np.array([abs(drive["gear_ratio"]) * c for drive, c in zip(d["drives"], coulomb)])
    waypoints = np.array([[-0.6, 0.25, -0.8], [0.2, 0.5, 0.3], [0.9, 0.35, 1.1], [1.3, 0.6, 0.2]])
    return model, frictionless, dry, tau_max, vlim, alim, waypoints


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scheme", type=int, default=1)
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--gridpoints", type=int, default=1000, help="grid points of both (default 1000)")
    ap.add_argument("--out", default=None, help="PNG of the phase plane")
    args = ap.parse_args()
    import toppra
    import toppra.algorithm as algo
    import toppra.constraint as constraint

    model, frictionless, dry, tau_max, vlim, alim, waypoints = problem(args.scheme)

    def rpr_run():
        return rpr.time_optimal(model, waypoints, gridpoints=args.gridpoints, cycle_checks=False)

    def toppra_run():
        path = toppra.SplineInterpolator(np.linspace(0, 1, len(waypoints)), waypoints)
        torque = constraint.JointTorqueConstraint(
            lambda q, qd, qdd: rpr.inverse_dynamics(frictionless, q, qd, qdd), np.column_stack([-tau_max, tau_max]),
            dry, discretization_scheme=constraint.DiscretizationType.Interpolation)
        solver = algo.TOPPRA([constraint.JointVelocityConstraint(np.column_stack([-vlim, vlim])),
                              constraint.JointAccelerationConstraint(np.column_stack([-alim, alim])), torque],
                             path, gridpoints=np.linspace(0, 1, args.gridpoints), parametrizer="ParametrizeConstAccel")
        return solver, solver.compute_trajectory()

    def timed(f):
        times = []
        for _ in range(args.repeat):
            t0 = time.perf_counter()
            out = f()
            times.append(time.perf_counter() - t0)
        return out, float(np.median(times))

    r, t_rpr = timed(rpr_run)
    (solver, traj), t_toppra = timed(toppra_run)
    print(f"scheme {args.scheme}, {len(waypoints)} waypoints, {args.gridpoints} grid points, median of {args.repeat} "
          "runs")
    print(f"rpr.time_optimal:            duration {r['duration']:.6f} s, {1e3 * t_rpr:8.2f} ms (every sample checked)")
    print(f"toppra compute_trajectory:   duration {traj.duration:.6f} s, {1e3 * t_toppra:8.2f} ms")
    print(f"durations differ by {100 * (r['duration'] / traj.duration - 1):+.3f} %; rpr is {t_toppra / t_rpr:.1f}x "
          "faster")
    print(f"rpr's uniform slowing for its samples between the grid points: margin_scale = 1 + "
          f"{r['margin_scale'] - 1:.2g}")
    tau = rpr.inverse_dynamics(model, r["q"], r["qd"], r["qdd"])
    print(f"rpr's largest |tau| / limit over its samples: {np.max(np.abs(tau) / tau_max):.6f}")
    ts = np.linspace(0, traj.duration, 2000)
    q, qd, qdd = traj(ts), traj(ts, 1), traj(ts, 2)
    tau_t = rpr.inverse_dynamics(model, q, qd, qdd)
    print(f"toppra's largest |tau| / limit between its grid points: {np.max(np.abs(tau_t) / tau_max):.6f}")
    if args.out:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        _, sd_vec, _ = solver.compute_parameterization(0, 0)
        fig, ax = plt.subplots(figsize=(7, 4))
        finite = np.isfinite(r["max_sdot"])
        ax.plot(r["s"][finite], r["max_sdot"][finite], color="0.6", label="maximum-velocity curve (rpr)")
        ax.plot(r["s"], r["sdot"], label=f"rpr: {r['duration']:.4f} s")
        ax.plot(np.linspace(0, 1, len(sd_vec)), sd_vec, "--", label=f"toppra: {traj.duration:.4f} s")
        ax.set_xlabel("s")
        ax.set_ylabel("path speed ds/dt [1/s]")
        ax.set_ylim(0, 1.1 * max(np.max(r["sdot"]), np.max(sd_vec)))
        ax.legend()
        ax.set_title(f"scheme {args.scheme}: the phase plane of the time-optimal motion")
        fig.tight_layout()
        fig.savefig(args.out, dpi=110)
        print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
