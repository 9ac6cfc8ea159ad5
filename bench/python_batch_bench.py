#!/usr/bin/env python3
"""Throughput of rpr.inverse_dynamics on a NumPy batch, against the C++ batch function of the same build and against
Pinocchio's Python rnea called in a loop (docs/benchmarks.md, "Python package").

Usage (with the package installed, `pip install .`; Pinocchio optional, `pip install pin`):

    python3 bench/python_batch_bench.py                 # schemes 1-3, 100 000 states
    python3 bench/python_batch_bench.py --schemes 1 --rounds 9
    RPR_CPU_LEVEL=baseline python3 bench/python_batch_bench.py    # the copy of the module for any x86-64

What is timed, per scheme, on the example arm (rpr.Model.example) and random states in the ranges of rpr_bench
(q1, q3 in [-pi, pi], q2 in [0.05, 0.6] m, qd in [-2, 2], qdd in [-5, 5]; friction with the exact sign):
  python    rpr.inverse_dynamics(model, q, qd, qdd) on (N, 3) C-ordered float64 arrays, one thread: the call as a
            NumPy user makes it (argument conversion, the copy into the batch code's structure of arrays and back,
            the result array);
  C++       rpr::inverse_dynamics_batch on the same states as structure of arrays, timed inside the extension module
            (rpr._rpr._time_inverse_dynamics_batch): the same compiler, flags and code, as a C++ caller runs it;
  pinocchio pinocchio.rnea(model, data, q, qd, qdd) called in a Python loop over states, on the same arm
            (tools/make_pinocchio_reference.py builds the Pinocchio model), without the friction term rpr includes.
Times are the CPU time of the calling thread (time.thread_time, CLOCK_THREAD_CPUTIME_ID in C++): per round the best
of --repeats calls, Python and C++ alternating call by call, then the median over the rounds, so that a change of
load on a shared machine affects all sides alike; wall times are reported next to them.
"""

import argparse
import os
import statistics
import sys
import time

import numpy as np

import rpr

GOAL_RATIO_TO_CPP = 0.70
GOAL_SPEEDUP_OVER_PINOCCHIO = 100.0


def random_states(n, seed):
    rng = np.random.default_rng(seed)
    q = np.column_stack([rng.uniform(-np.pi, np.pi, n), rng.uniform(0.05, 0.6, n), rng.uniform(-np.pi, np.pi, n)])
    return q, rng.uniform(-2, 2, (n, 3)), rng.uniform(-5, 5, (n, 3))


def time_python_and_cpp(model, q, qd, qdd, soa, repeats):
    """CPU and wall seconds of one call of rpr.inverse_dynamics and of the C++ batch, the best of ``repeats`` calls
    of each, the two alternating call by call."""
    py, cpp = [], []
    for _ in range(repeats):
        c0, w0 = time.thread_time(), time.perf_counter()
        rpr.inverse_dynamics(model, q, qd, qdd)
        py.append((time.thread_time() - c0, time.perf_counter() - w0))
        times, _ = rpr._rpr._time_inverse_dynamics_batch(model, *soa, repeats=1)
        cpp.append(times[0])
    return min(py), min(cpp)


def load_pinocchio():
    try:
        import pinocchio  # noqa: F401
    except ImportError:
        return None
    sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tools"))
    import make_pinocchio_reference

    return make_pinocchio_reference


def time_pinocchio(tools, model, q, qd, qdd, count):
    """Per state, CPU and wall seconds of the loop that gives what rpr.inverse_dynamics gives, tau for every state:
    ``for i in range(n): tau[i] = pinocchio.rnea(model, data, q[i], qd[i], qdd[i])``; and the CPU seconds of the
    rnea calls alone (arguments prepared beforehand, results dropped). Checks first that rnea plus rpr's friction
    term equals rpr.inverse_dynamics."""
    import pinocchio as pin

    md = model.to_dict()
    pm = tools.build_pinocchio_model(md)
    data = pm.createData()
    tau = rpr.inverse_dynamics(model, q[:100], qd[:100], qdd[:100])
    for i in range(100):
        ref = pin.rnea(pm, data, q[i], qd[i], qdd[i]) + tools.friction(md, qd[i])
        if np.max(np.abs(ref - tau[i])) > 1e-9 * max(1.0, np.max(np.abs(tau[i]))):
            raise SystemExit(f"pinocchio and rpr differ at state {i}: {ref} against {tau[i]}")
    out = np.empty((count, 3))
    c0, w0 = time.thread_time(), time.perf_counter()
    for i in range(count):
        out[i] = pin.rnea(pm, data, q[i], qd[i], qdd[i])
    loop_cpu, loop_wall = (time.thread_time() - c0) / count, (time.perf_counter() - w0) / count
    rows = [(q[i], qd[i], qdd[i]) for i in range(count)]
    c0 = time.thread_time()
    for a, b, c in rows:
        pin.rnea(pm, data, a, b, c)
    return loop_cpu, loop_wall, (time.thread_time() - c0) / count


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--schemes", type=int, nargs="+", default=[1, 2, 3])
    parser.add_argument("--states", type=int, default=100_000, help="batch size (default 100000)")
    parser.add_argument("--rounds", type=int, default=7, help="interleaved rounds (median taken; default 7)")
    parser.add_argument("--repeats", type=int, default=20, help="calls per round, the best kept (default 20)")
    parser.add_argument("--pinocchio-states", type=int, default=20_000, help="states of the Pinocchio loop")
    args = parser.parse_args()

    tools = load_pinocchio()
    level = getattr(rpr, "cpu_level", "baseline")
    print(f"rpr {rpr.__version__} (module copy for {level}; RPR_CPU_LEVEL chooses another), numpy {np.__version__}, "
          f"batch of {args.states} states, "
          f"{args.rounds} rounds x {args.repeats} calls; load average {os.getloadavg()[0]:.2f}")
    if tools is None:
        print("pinocchio not installed (pip install pin): its column is left out")
    print()
    print("| scheme | Python [ns/state] | C++ batch [ns/state] | Python / C++ throughput | Python states/s "
          "| pinocchio.rnea loop [ns/state] | rnea calls alone [ns/call] | speed-up over the loop |")
    print("|---|---:|---:|---:|---:|---:|---:|---:|")
    ratio_met, speedup_met = True, tools is not None
    for scheme in args.schemes:
        model = rpr.Model.example(scheme)
        q, qd, qdd = random_states(args.states, seed=scheme)
        soa = [np.ascontiguousarray(x.T) for x in (q, qd, qdd)]
        _, tau = rpr._rpr._time_inverse_dynamics_batch(model, *soa, repeats=1)
        if not np.array_equal(rpr.inverse_dynamics(model, q, qd, qdd), tau.T):
            raise SystemExit(f"scheme {scheme}: rpr.inverse_dynamics differs from rpr::inverse_dynamics_batch")
        py, cpp, pin_times = [], [], []
        for _ in range(args.rounds):
            p, c = time_python_and_cpp(model, q, qd, qdd, soa, args.repeats)
            py.append(p)
            cpp.append(c)
            if tools is not None:
                pin_times.append(time_pinocchio(tools, model, q, qd, qdd, args.pinocchio_states))
        n = args.states
        py_ns = 1e9 * statistics.median(c for c, _ in py) / n
        cpp_ns = 1e9 * statistics.median(c for c, _ in cpp) / n
        py_wall = 1e9 * statistics.median(w for _, w in py) / n
        cpp_wall = 1e9 * statistics.median(w for _, w in cpp) / n
        ratio = cpp_ns / py_ns
        ratio_met &= ratio >= GOAL_RATIO_TO_CPP
        pin_cell = call_cell = speedup_cell = "-"
        if pin_times:
            pin_ns = 1e9 * statistics.median(c for c, _, _ in pin_times)
            pin_wall = 1e9 * statistics.median(w for _, w, _ in pin_times)
            speedup = pin_ns / py_ns
            speedup_met &= speedup >= GOAL_SPEEDUP_OVER_PINOCCHIO
            pin_cell = f"{pin_ns:.0f} (wall {pin_wall:.0f})"
            call_cell = f"{1e9 * statistics.median(a for _, _, a in pin_times):.0f}"
            speedup_cell = f"{speedup:.0f}x"
        print(f"| {scheme} | {py_ns:.1f} (wall {py_wall:.1f}) | {cpp_ns:.1f} (wall {cpp_wall:.1f}) | {ratio:.0%} "
              f"| {1e9 / py_ns / 1e6:.1f} M | {pin_cell} | {call_cell} | {speedup_cell} |")
    print()
    print(f"goal: Python >= {GOAL_RATIO_TO_CPP:.0%} of the C++ batch throughput: {'met' if ratio_met else 'NOT met'}")
    if tools is not None:
        print(f"goal: >= {GOAL_SPEEDUP_OVER_PINOCCHIO:.0f}x faster per state than pinocchio.rnea in a loop: "
              f"{'met' if speedup_met else 'NOT met'}")
    return 0 if ratio_met and (tools is None or speedup_met) else 1


if __name__ == "__main__":
    sys.exit(main())
