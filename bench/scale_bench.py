#!/usr/bin/env python3
"""The rpr tool at scale: wall time and peak memory of `rpr loads` and `rpr simulate` on long inputs.

Generates trajectories of 10^6 and 10^7 samples with `rpr trajectory` (a quintic over 1000 s at 1 kHz and 10 kHz,
every number written in full), then times, on each file and in this one run:

- `rpr loads --scheme 1 --trajectory F --out L` (read, inverse dynamics, write) and without `--out` (read and
  dynamics only);
- Python's csv module merely reading F (`for row in csv.reader(f): pass`), the reference rate, and `wc -l` (the
  bytes read and counted);

and `rpr simulate --scheme 1` over 10 h and 100 h with 100 Hz output (3.6 and 36 million rows), holding the slide
with its motor's holding torque so that the arm settles and the integrator takes long steps, whose memory must not
grow with the duration. Each program runs in its own process; its peak resident memory is that process's
ru_maxrss (os.wait4). Prints a Markdown table with the machine, the load average before and after, and the ratios.

This is a script run by hand (it writes some 10 GB of files and takes minutes), not a test:

    python3 bench/scale_bench.py --rpr build/rpr --work /tmp/rpr_scale

Options: --sizes 1e6,1e7 (samples), --hours 10,100 (simulated), --keep (leave the files).
"""

import argparse
import datetime
import json
import os
import platform
import shutil
import subprocess
import sys
import time


def run(cmd, cwd, stdout=subprocess.DEVNULL):
    """Runs cmd; returns (wall seconds, peak resident memory in MB, exit code)."""
    start = time.monotonic()
    p = subprocess.Popen(cmd, cwd=cwd, stdout=stdout, stderr=subprocess.PIPE)
    _, status, usage = os.wait4(p.pid, 0)
    wall = time.monotonic() - start
    p.returncode = os.waitstatus_to_exitcode(status)
    err = p.stderr.read().decode() if p.stderr else ""
    if p.returncode != 0:
        sys.exit("failed (%d): %s\n%s" % (p.returncode, " ".join(cmd), err))
    return wall, usage.ru_maxrss / 1024.0, p.returncode


def load_average():
    with open("/proc/loadavg") as f:
        return " ".join(f.read().split()[:3])


def cpu_model():
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


PYTHON_CSV_READ = "import csv, sys\nwith open(sys.argv[1], newline='') as f:\n    for row in csv.reader(f): pass\n"


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--rpr", default="build/rpr")
    ap.add_argument("--work", default="/tmp/rpr_scale")
    ap.add_argument("--sizes", default="1e6,1e7")
    ap.add_argument("--hours", default="10,100")
    ap.add_argument("--keep", action="store_true")
    a = ap.parse_args()
    rpr = os.path.abspath(a.rpr)
    os.makedirs(a.work, exist_ok=True)
    w = a.work

    commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], capture_output=True, text=True,
                            cwd=os.path.dirname(os.path.abspath(__file__))).stdout.strip()
    head = {
        "date": datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC"),
        "machine": "%s, %d cores, %.0f GB" % (cpu_model(), os.cpu_count(),
                                               os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES") / 1e9),
        "load average at start": load_average(),
        "commit": commit,
    }
    rows = []  # (what, samples, MB of input, wall s, peak MB, note)

    for size in [int(float(s)) for s in a.sizes.split(",") if s]:
        dt = 1000.0 / size
        traj = os.path.join(w, "traj_%d.csv" % size)
        t, m, _ = run([rpr, "trajectory", "--from", "0,0.3,0", "--to", "1.5,0.6,0.8", "--duration", "1000", "--dt",
                       repr(dt), "--out", traj], w)
        mb = os.path.getsize(traj) / 1e6
        rows.append(("rpr trajectory (writes the file)", size + 1, mb, t, m, ""))
        t_py, m_py, _ = run([sys.executable, "-c", PYTHON_CSV_READ, traj], w)
        rows.append(("Python csv.reader, reading only", size + 1, mb, t_py, m_py, "reference"))
        t_wc, m_wc, _ = run(["wc", "-l", traj], w)
        rows.append(("wc -l", size + 1, mb, t_wc, m_wc, ""))
        t_n, m_n, _ = run([rpr, "loads", "--scheme", "1", "--trajectory", traj], w)
        rows.append(("rpr loads (no --out)", size + 1, mb, t_n, m_n, "%.1fx Python's rate" % (t_py / t_n)))
        out = os.path.join(w, "loads_%d.csv" % size)
        t_o, m_o, _ = run([rpr, "loads", "--scheme", "1", "--trajectory", traj, "--out", out], w)
        rows.append(("rpr loads --out", size + 1, mb, t_o, m_o,
                     "%.1fx Python's rate; writes %.0f MB" % (t_py / t_o, os.path.getsize(out) / 1e6)))
        if not a.keep:
            os.remove(out)
            os.remove(traj)

    # The slide of scheme 1 held by its motor's holding torque at q = 0 (rpr check), the other joints free.
    check = json.loads(subprocess.run([rpr, "check", "--scheme", "1"], capture_output=True, text=True,
                                      check=True).stdout)
    hold = check["derived"]["motor_holding_torque_at_zero"]
    torque = ",".join(repr(x) for x in hold)
    sim_mem = []
    for hours in [float(h) for h in a.hours.split(",") if h]:
        out = os.path.join(w, "sim_%gh.csv" % hours)
        t, m, _ = run([rpr, "simulate", "--scheme", "1", "--torque", torque, "--q0", "0,0,0.5", "--dq0", "1,0,0",
                       "--duration", repr(hours * 3600),
                       "--dt-out", "0.01", "--out", out], w)
        n = int(round(hours * 3600 * 100)) + 1
        rows.append(("rpr simulate, %g h at 100 Hz" % hours, n, os.path.getsize(out) / 1e6, t, m, "MB: of the output"))
        sim_mem.append(m)
        if not a.keep:
            os.remove(out)

    head["load average at end"] = load_average()
    print("Machine: %s; %s; rpr at %s; load average %s at the start, %s at the end." % (
        head["machine"], head["date"], head["commit"], head["load average at start"], head["load average at end"]))
    print()
    print("| run | samples | file [MB] | wall [s] | peak memory [MB] | note |")
    print("|---|---:|---:|---:|---:|---|")
    for what, n, mb, t, m, note in rows:
        print("| %s | %d | %.0f | %.2f | %.1f | %s |" % (what, n, mb, t, m, note))
    if len(sim_mem) >= 2:
        print()
        print("rpr simulate: peak memory %s MB over the durations (largest / smallest = %.3f)." % (
            ", ".join("%.1f" % m for m in sim_mem), max(sim_mem) / min(sim_mem)))
    if not a.keep:
        shutil.rmtree(w, ignore_errors=True)


if __name__ == "__main__":
    main()
