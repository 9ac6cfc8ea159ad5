#!/usr/bin/env python3
"""Markdown tables from a rpr_bench run: ns per call, and the Pinocchio / rpr ratios against the goals of issue #5.

    ./build/bench/rpr_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true \\
        --benchmark_format=json --benchmark_out=bench.json --benchmark_out_format=json
    python3 tools/bench_ratios.py bench.json                 # median of the repetitions, CPU time
    python3 tools/bench_ratios.py bench.json --stat min --time real_time

With repetitions, the figure of each benchmark is the chosen aggregate (median, mean or min; rpr_bench adds "min");
without, the statistic is taken over the iteration entries in the file. A ratio is Pinocchio's time per call divided
by rpr's, both from the same run. Only the Python standard library is used.
"""
import argparse
import json
import statistics
import sys
from collections import defaultdict

TO_NS = {"ns": 1.0, "us": 1e3, "ms": 1e6, "s": 1e9}
SCHEMES = (1, 2, 3)
# (rpr benchmark, Pinocchio benchmark, goal for Pinocchio / rpr)
COMPARISONS = (
    ("inverse_dynamics", "rnea", 20.0),
    ("forward_dynamics", "aba", 40.0),
    ("mass_matrix", "crba", 8.0),
)
RPR_ONLY = ("inverse_dynamics", "forward_dynamics", "mass_matrix", "coriolis_matrix", "gravity", "kinematics")
STAT_FUNCTIONS = {"median": statistics.median, "mean": statistics.mean, "min": min}


def load(path, stat, time_field):
    """{benchmark name: (time per call in ns, items_per_second or None)}."""
    with open(path) as f:
        data = json.load(f)
    aggregates, iterations = {}, defaultdict(list)
    for b in data["benchmarks"]:
        if "error_message" in b:
            continue
        scale = TO_NS[b.get("time_unit", "ns")]
        entry = (b[time_field] * scale, b.get("items_per_second"))
        if b.get("run_type") == "aggregate":
            if b.get("aggregate_name") == stat:
                aggregates[b["run_name"]] = entry
        else:
            iterations[b.get("run_name", b["name"])].append(entry)
    out = dict(aggregates)
    f = STAT_FUNCTIONS[stat]
    for name, entries in iterations.items():
        if name not in out:
            items = [e[1] for e in entries if e[1] is not None]
            out[name] = (f([e[0] for e in entries]), f(items) if items else None)
    return data.get("context", {}), out


def fmt(ns):
    return f"{ns:.1f}" if ns < 1000 else f"{ns:.0f}"


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("json", help="Google Benchmark JSON output of rpr_bench")
    ap.add_argument("--stat", choices=sorted(STAT_FUNCTIONS), default="median",
                    help="aggregate of the repetitions (default: median)")
    ap.add_argument("--time", choices=("cpu_time", "real_time"), default="cpu_time",
                    help="time field (default: cpu_time, which leaves out time the process was not running)")
    args = ap.parse_args()
    context, t = load(args.json, args.stat, args.time)
    if not t:
        sys.exit(f"{args.json}: no benchmark results")

    print(f"Statistic: {args.stat} of the repetitions, {args.time}; ns per call.\n")
    keys = ("date", "host_name", "num_cpus", "mhz_per_cpu", "load_avg", "load_average_at_start", "compiler",
            "build_flags", "pinocchio_version", "library_build_type")
    for k in keys:
        if k in context:
            print(f"- {k}: {context[k]}")
    for k in sorted(context):
        if k.startswith("check_"):
            print(f"- {k}: {context[k]}")
    print()

    have_pinocchio = any(name.startswith("pinocchio/") for name in t)
    if have_pinocchio:
        print("| scheme | rpr function | rpr [ns] | Pinocchio | Pinocchio [ns] | ratio | goal | met |")
        print("|---|---|---:|---|---:|---:|---:|---|")
        for rpr_name, pin_name, goal in COMPARISONS:
            for n in SCHEMES:
                a, b = t.get(f"rpr/{rpr_name}/scheme{n}"), t.get(f"pinocchio/{pin_name}/scheme{n}")
                if a is None or b is None:
                    continue
                ratio = b[0] / a[0]
                print(f"| {n} | {rpr_name} | {fmt(a[0])} | {pin_name.upper()} | {fmt(b[0])} | {ratio:.1f} | "
                      f"{goal:g} | {'yes' if ratio >= goal else 'no'} |")
        print()

    print("| rpr function | scheme 1 [ns] | scheme 2 [ns] | scheme 3 [ns] |")
    print("|---|---:|---:|---:|")
    for name in RPR_ONLY:
        cells = [t.get(f"rpr/{name}/scheme{n}") for n in SCHEMES]
        print(f"| {name} | " + " | ".join(fmt(c[0]) if c else "-" for c in cells) + " |")
    cells = [t.get(f"rpr/inverse_dynamics_trajectory/scheme{n}") for n in SCHEMES]
    if any(cells):
        print("| inverse_dynamics_trajectory, 100 000 states: ms per trajectory | " +
              " | ".join(f"{c[0] / 1e6:.2f}" if c else "-" for c in cells) + " |")
        print("| inverse_dynamics_trajectory: million states per second | " +
              " | ".join(f"{c[1] / 1e6:.1f}" if c and c[1] else "-" for c in cells) + " |")


if __name__ == "__main__":
    main()
