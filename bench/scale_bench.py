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
ru_maxrss, its CPU time user + system time (os.wait4). Prints a Markdown table with the machine, the load average
before and after, and the ratios of the rates (by wall time, and by CPU time, which the load disturbs less).

This is a script run by hand (it writes files of up to 6 GB, one at a time, and takes minutes), not a test:

    python3 bench/scale_bench.py --rpr build/rpr

The files go to /dev/shm (memory) by default, so that the times are the programs' and not the disk's (a virtual
disk that writes 100 MB/s would take 25 s for the 2.5 GB of loads of 10^7 samples); --work DIR puts them elsewhere.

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


TIME = "/usr/bin/time"


def run(cmd, cwd):
    """Runs cmd; returns (wall seconds, peak resident memory in MB, CPU seconds: user + system).

    The memory is measured by /usr/bin/time where it exists: the ru_maxrss that os.wait4 gives for a child of this
    script counts the pages of the script's own image the child had before its exec (some 15 MB of Python)."""
    timed = os.path.exists(TIME)
    full = [TIME, "-f", "@@ %M %U %S"] + cmd if timed else cmd
    start = time.monotonic()
    p = subprocess.Popen(full, cwd=cwd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    _, status, usage = os.wait4(p.pid, 0)
    wall = time.monotonic() - start
    err = p.stderr.read().decode()
    code = os.waitstatus_to_exitcode(status)
    if code != 0:
        sys.exit("failed (%d): %s\n%s" % (code, " ".join(cmd), err))
    if timed:
        kb, user, system = err.strip().split("\n")[-1].split()[1:]
        return wall, int(kb) / 1024.0, float(user) + float(system)
    return wall, usage.ru_maxrss / 1024.0, usage.ru_utime + usage.ru_stime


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
    ap.add_argument("--work", default="/dev/shm/rpr_scale" if os.path.isdir("/dev/shm") else "/tmp/rpr_scale",
                    help="where the files go (default: in memory, /dev/shm, so that the disk's write speed does not "
                         "set the times)")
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
    rows = []  # (what, samples, MB of the file, wall s, CPU s, peak MB, note)

    for size in [int(float(s)) for s in a.sizes.split(",") if s]:
        dt = 1000.0 / size
        traj = os.path.join(w, "traj_%d.csv" % size)
        t, m, c = run([rpr, "trajectory", "--from", "0,0.3,0", "--to", "1.5,0.6,0.8", "--duration", "1000", "--dt",
                       repr(dt), "--out", traj], w)
        mb = os.path.getsize(traj) / 1e6
        rows.append(("rpr trajectory (writes the file)", size + 1, mb, t, c, m, ""))
        t_py, m_py, c_py = run([sys.executable, "-c", PYTHON_CSV_READ, traj], w)
        rows.append(("Python csv.reader, reading only", size + 1, mb, t_py, c_py, m_py, "the reference"))
        t_wc, m_wc, c_wc = run(["wc", "-l", traj], w)
        rows.append(("wc -l", size + 1, mb, t_wc, c_wc, m_wc, ""))
        t_n, m_n, c_n = run([rpr, "loads", "--scheme", "1", "--trajectory", traj], w)
        rows.append(("rpr loads (no --out)", size + 1, mb, t_n, c_n, m_n,
                     "%.1fx Python's rate (CPU: %.1fx)" % (t_py / t_n, c_py / c_n)))
        out = os.path.join(w, "loads_%d.csv" % size)
        t_o, m_o, c_o = run([rpr, "loads", "--scheme", "1", "--trajectory", traj, "--out", out], w)
        rows.append(("rpr loads --out", size + 1, mb, t_o, c_o, m_o, "%.1fx Python's rate (CPU: %.1fx); writes %.0f MB"
                     % (t_py / t_o, c_py / c_o, os.path.getsize(out) / 1e6)))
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
        t, m, c = run([rpr, "simulate", "--scheme", "1", "--torque", torque, "--q0", "0,0,0.5", "--dq0", "1,0,0",
                       "--duration", repr(hours * 3600), "--dt-out", "0.01", "--out", out], w)
        n = int(round(hours * 3600 * 100)) + 1
        rows.append(("rpr simulate, %g h at 100 Hz" % hours, n, os.path.getsize(out) / 1e6, t, c, m, "file: the output"))
        sim_mem.append(m)
        if not a.keep:
            os.remove(out)

    head["load average at end"] = load_average()
    print("Machine: %s; %s; rpr at %s; load average %s at the start, %s at the end." % (
        head["machine"], head["date"], head["commit"], head["load average at start"], head["load average at end"]))
    print()
    print("| run | samples | file [MB] | wall [s] | CPU [s] | peak memory [MB] | note |")
    print("|---|---:|---:|---:|---:|---:|---|")
    for what, n, mb, t, c, m, note in rows:
        print("| %s | %d | %.0f | %.2f | %.2f | %.1f | %s |" % (what, n, mb, t, c, m, note))
    if len(sim_mem) >= 2:
        print()
        print("rpr simulate: peak memory %s MB over the durations (largest / smallest = %.3f)." % (
            ", ".join("%.1f" % m for m in sim_mem), max(sim_mem) / min(sim_mem)))
    if not a.keep:
        shutil.rmtree(w, ignore_errors=True)


if __name__ == "__main__":
    main()
