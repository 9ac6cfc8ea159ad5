#!/usr/bin/env python3
"""Seeded mutation test of the rpr program: every command, thousands of times, on mutated inputs.

Each case starts from good inputs (a model file of the built-in model of a scheme, a trajectory CSV, a motor-torque
CSV, a command line that works) and mutates some of them: model JSON values replaced by extreme numbers or values of
the wrong type, keys dropped, added or repeated, the text truncated; CSV cells replaced by bad or huge numbers, rows
made ragged, times repeated or reversed, headers changed, files truncated; numbers and lists on the command line
replaced, options dropped or repeated. It runs the program in a fresh directory and asserts:

- exit 0: nothing on stderr but whole lines of warnings ("rpr trajectory: warning: ..."), every file written holds
  only finite numbers (CSV cells, JSON numbers), and the numbers printed on stdout are finite;
- exit 1, 2 or 3: exactly one line on stderr, no output file, no temporary left; after exit 3 (a failed simulation)
  the samples reached may be in <out>.partial.csv, which then holds only finite numbers;
- never anything else: no other exit code (4 "does not fit" and 6 "nothing checked" need --require-fit; 5 is an
  internal error), no signal, no sanitizer report, no hang.

Usage: fuzz_cli.py --rpr PATH [--cases N] [--seed S] [--work DIR] [--jobs J] [--timeout SECONDS]
"""

import argparse
import concurrent.futures
import json
import math
import os
import random
import re
import shutil
import subprocess
import sys
import time

EXTREME_NUMBERS = [
    "0", "-0", "1", "-1", "1e308", "-1e308", "1.7976931348623157e308", "1e-300", "-1e-300", "5e-324", "1e-320",
    "1e300", "-1e300", "1e160", "1e154", "1e6", "-1e6", "1e7", "123456789", "0.5", "2", "3", "1e-3", "1e5",
]
BAD_CELLS = ["", "abc", "1e400", "-1e400", "nan", "NaN", "inf", "-inf", "infinity", "1e", "0x1p3", "+1", "1..2",
             "1,2", " ", "1e-400", "--1", "+-1", "\"1\"", "1 2", "\x00", "9" * 400]
JSON_REPLACEMENTS = ['"x"', "null", "true", "[]", "{}", "[1, 2]", '{"a": 1}', "1e309", "-1e309", "1e999",
                     "[[[[[[[[[[1]]]]]]]]]]", '"' + "a" * 100 + '"']
TRAJ_COLUMNS = ["t", "q1", "q2", "q3", "dq1", "dq2", "dq3", "ddq1", "ddq2", "ddq3"]
SANITIZER = re.compile(r"Sanitizer|runtime error:|LeakSanitizer|SUMMARY:")
NON_FINITE_WORD = re.compile(r"(?<![A-Za-z_])(nan|inf|infinity)(?![A-Za-z_])", re.IGNORECASE)


def fmt(x):
    return repr(float(x))


class Inputs:
    """The good inputs of a case, before mutation."""

    def __init__(self, rng, models):
        self.rng = rng
        self.scheme = rng.randint(1, 3)
        self.model = json.loads(json.dumps(models[self.scheme]))
        self.model_text = None

    def trajectory(self, full=True):
        rng = self.rng
        n = rng.randint(2, 40)
        dt = rng.choice([0.001, 0.01, 0.05])
        a = [rng.uniform(-1, 1) for _ in range(3)]
        w = [rng.uniform(0.5, 6) for _ in range(3)]
        base = [0.0, 0.4, 0.0]
        rows = []
        for k in range(n):
            t = k * dt
            q = [base[j] + a[j] * math.sin(w[j] * t) for j in range(3)]
            qd = [a[j] * w[j] * math.cos(w[j] * t) for j in range(3)]
            qdd = [-a[j] * w[j] * w[j] * math.sin(w[j] * t) for j in range(3)]
            rows.append([t] + q + (qd + qdd if full else []))
        header = TRAJ_COLUMNS if full else TRAJ_COLUMNS[:4]
        return [list(header)], [[fmt(v) for v in r] for r in rows]

    def motor_table(self):
        rng = self.rng
        n = rng.randint(2, 20)
        rows = [[fmt(0.05 * k)] + [fmt(rng.uniform(-0.5, 0.5)) for _ in range(3)] for k in range(n)]
        return [["t", "motor1", "motor2", "motor3"]], rows


def mutate_csv(rng, header, rows):
    """Applies one to three mutations to a CSV given as header and rows of cells; returns the text."""
    header = [list(h) for h in header]
    rows = [list(r) for r in rows]
    text_mutation = None
    for _ in range(rng.randint(1, 3)):
        kind = rng.randrange(13)
        if kind == 0 and rows:  # a bad cell
            r = rng.choice(rows)
            r[rng.randrange(len(r))] = rng.choice(BAD_CELLS)
        elif kind == 1 and rows:  # a huge or tiny number
            r = rng.choice(rows)
            r[rng.randrange(len(r))] = rng.choice(EXTREME_NUMBERS)
        elif kind == 2 and rows:  # a ragged row
            r = rng.choice(rows)
            if rng.random() < 0.5 and len(r) > 1:
                r.pop()
            else:
                r.append(rng.choice(EXTREME_NUMBERS))
        elif kind == 3 and len(rows) > 1:  # a repeated time
            k = rng.randrange(1, len(rows))
            rows[k][0] = rows[k - 1][0]
        elif kind == 4 and len(rows) > 1:  # reversed times
            rows.reverse()
        elif kind == 5:  # the header: a column dropped, renamed or repeated
            h = header[0]
            choice = rng.randrange(3)
            if choice == 0 and len(h) > 1:
                h.pop(rng.randrange(len(h)))
            elif choice == 1:
                h[rng.randrange(len(h))] = rng.choice(["x", "Q1", "", "t ", "ddq4", "motor4"])
            else:
                h.append(rng.choice(h))
        elif kind == 6 and rows:  # rows dropped: the last ones, or one
            if rng.random() < 0.3:
                del rows[rng.randrange(len(rows)):]
            else:
                rows.pop(rng.randrange(len(rows)))
        elif kind == 7:  # truncated text
            text_mutation = "truncate"
        elif kind == 8:  # line ends and blank lines, a byte-order mark
            text_mutation = rng.choice(["crlf", "blank", "bom", "no_final_newline"])
        elif kind == 9 and rows:  # a whole column of huge values
            c = rng.randrange(len(rows[0]))
            v = rng.choice(["1e300", "-1e300", "1e160", "1e308"])
            for r in rows:
                if c < len(r):
                    r[c] = v
        elif kind == 10 and rows:  # a time far away
            rows[-1][0] = rng.choice(["1e300", "1e308", "1e9", "1e20"])
        elif kind == 11 and rows:  # negative times
            for r in rows:
                r[0] = "-" + r[0] if not r[0].startswith("-") else r[0]
            rows.reverse()
        elif kind == 12:  # many rows copied
            rows = rows * rng.randint(2, 5)
    text = "\n".join(",".join(r) for r in header + rows) + "\n"
    if text_mutation == "truncate":
        text = text[: rng.randrange(len(text) + 1)]
    elif text_mutation == "crlf":
        text = text.replace("\n", "\r\n")
    elif text_mutation == "blank":
        lines = text.split("\n")
        lines.insert(rng.randrange(len(lines) + 1), "  ")
        text = "\n".join(lines)
    elif text_mutation == "bom":
        text = "\ufeff" + text
    elif text_mutation == "no_final_newline":
        text = text.rstrip("\n")
    return text


def csv_text(rng, header, rows, mutate):
    """The CSV as text: mutated (in most cases that mutate) or as it is."""
    if mutate and rng.random() < 0.6:
        return mutate_csv(rng, header, rows)
    return "\n".join(",".join(r) for r in header + rows) + "\n"


def json_paths(value, path=()):
    """Every path to a value inside a JSON document (dict keys and list indices)."""
    yield path
    if isinstance(value, dict):
        for k, v in value.items():
            yield from json_paths(v, path + (k,))
    elif isinstance(value, list):
        for i, v in enumerate(value):
            yield from json_paths(v, path + (i,))


def mutate_model(rng, model):
    """Mutates a model document; returns its text."""
    doc = json.loads(json.dumps(model))
    raw = {}  # path -> raw JSON text to splice in
    truncate = False
    for _ in range(rng.randint(1, 3)):
        paths = [p for p in json_paths(doc) if p]
        path = rng.choice(paths)
        parent = doc
        for key in path[:-1]:
            parent = parent[key]
        last = path[-1]
        kind = rng.randrange(7)
        if kind in (0, 1):  # an extreme number
            parent[last] = float(rng.choice(EXTREME_NUMBERS))
        elif kind == 2:  # a wrong type or an unparseable number
            marker = "@@RAW%d@@" % len(raw)
            raw[marker] = rng.choice(JSON_REPLACEMENTS)
            parent[last] = marker
        elif kind == 3 and isinstance(parent, dict):  # a key dropped
            del parent[last]
        elif kind == 4 and isinstance(parent, dict):  # a key added
            parent[rng.choice(["mass ", "extra", "Mass", "gear", "scheme2"])] = 1
        elif kind == 5 and isinstance(parent, list):  # an element dropped or added
            if rng.random() < 0.5:
                parent.pop(last)
            else:
                parent.append(rng.choice([0.0, 1e308, "x"]))
        elif kind == 6:
            truncate = True
    text = json.dumps(doc, indent=1)
    for marker, value in raw.items():
        text = text.replace('"%s"' % marker, value)
    if rng.random() < 0.05:  # a key repeated
        text = text.replace('"scheme"', '"scheme": 1, "scheme"', 1)
    if truncate:
        text = text[: rng.randrange(len(text) + 1)]
    return text


def triple(rng, values):
    return ",".join(fmt(v) for v in values)


def mutate_list(rng, text):
    """A command-line list "a,b,c" mutated: a value replaced, the count changed, emptied."""
    parts = text.split(",")
    kind = rng.randrange(5)
    if kind == 0:
        parts[rng.randrange(len(parts))] = rng.choice(EXTREME_NUMBERS + BAD_CELLS[:12])
    elif kind == 1:
        parts.pop()
    elif kind == 2:
        parts.append(rng.choice(EXTREME_NUMBERS))
    elif kind == 3:
        parts = [rng.choice(EXTREME_NUMBERS) for _ in parts]
    else:
        return ""
    return ",".join(parts)


# Durations and intervals a mutation puts on the command line: out of range, malformed, or small enough that the run
# stays short (a valid request for 10^8 rows would only be slow).
SCALARS = ["-1", "0", "-0", "abc", "", "nan", "inf", "-inf", "1e10", "1e300", "1e308", "-1e308", "5e-324", "1e-300",
           "1e-320", "1e-3", "0.5", "2", "0x1p-2", "+1", "1e400"]


def mutate_scalar(rng):
    return rng.choice(SCALARS)


def make_case(rng, models):
    """One case: the files to write, the arguments, the output files the command may write."""
    inp = Inputs(rng, models)
    files = {}
    outputs = []
    mutate = rng.random() < 0.85  # some cases stay good: the success path is checked too
    model_args = ["--scheme", str(inp.scheme)]
    if rng.random() < 0.7:
        files["model.json"] = mutate_model(rng, inp.model) if mutate and rng.random() < 0.4 else json.dumps(inp.model)
        model_args = ["--model", "model.json"]
    command = rng.choice(["loads", "loads", "trajectory", "simulate", "simulate", "check", "select"])
    opts = []  # (name, value) pairs of the command line

    if command == "loads":
        full = rng.random() < 0.8
        header, rows = inp.trajectory(full)
        files["traj.csv"] = csv_text(rng, header, rows, mutate)
        opts = [("--trajectory", "traj.csv")]
        if rng.random() < 0.7:
            opts.append(("--out", "loads.csv"))
            outputs.append("loads.csv")
        if rng.random() < 0.3:
            opts.append(("--friction", rng.choice(["exact", "smooth", "smoth"])))
    elif command == "select":
        # Drive selection from small generated catalogs (test data): motors, rotary gears and screws.
        header, rows = inp.trajectory(rng.random() < 0.8)
        files["traj.csv"] = csv_text(rng, header, rows, mutate)
        motor_header = [["key", "manufacturer", "ID", "mass", "inertia", "k_t", "R", "V", "max_int_torque",
                         "max_cont_torque", "max_int_speed", "Rth1", "Rth2", "thermal_time_constant",
                         "max_temperature"]]
        motors = []
        for k in range(rng.randint(1, 4)):
            cont = 0.1 * 2 ** k
            motors.append(["TM_%d" % k, "test", str(k), fmt(0.3 + 0.4 * k), fmt(1e-5 * (k + 1)), "0.06", "0.8", "48",
                           fmt(3 * cont), fmt(cont), fmt(rng.choice([600, 900, 1200])), "1.5", "3",
                           rng.choice(["", "30"]), rng.choice(["", "125"])])
        gear_header = [["key", "manufacturer", "ID", "ratio", "mass", "inertia", "type", "efficiency", "direction",
                        "max_int_torque", "max_cont_torque", "max_input_speed"]]
        gears = [["TG_%d" % k, "test", str(k), fmt(rng.choice([30, 50, 100, 160])), fmt(0.5 + 0.3 * k), "2e-6",
                  "planetary", rng.choice(["", "0.8"]), rng.choice(["1", "-1", ""]), fmt(60 + 60 * k),
                  fmt(30 + 30 * k), "700"] for k in range(rng.randint(1, 3))]
        gears += [["TS_%d" % k, "test", str(k), fmt(rng.choice([600, 1200, 2500])), "1.2", "2e-5", "screw", "0.85", "1",
                   "5000", "", "700"] for k in range(rng.randint(1, 2))]
        files["motors.csv"] = csv_text(rng, motor_header, motors, mutate and rng.random() < 0.5)
        files["gearboxes.csv"] = csv_text(rng, gear_header, gears, mutate and rng.random() < 0.5)
        opts = [("--trajectory", "traj.csv"), ("--motors", "motors.csv"), ("--gearboxes", "gearboxes.csv")]
        if rng.random() < 0.3:
            compat = [[m[0], " ".join(rng.sample([g[0] for g in gears] + ["TG_*", "TS_*", "XX_1"], 2)), "test"]
                      for m in motors]
            files["compat.csv"] = csv_text(rng, [["motor", "gearboxes", "source"]], compat, mutate)
            opts.append(("--compatibility", "compat.csv"))
        if rng.random() < 0.3:
            opts.append(("--objective", rng.choice(["mass", "cost", "margin", "speed"])))
        if rng.random() < 0.3:
            opts.append(("--top", rng.choice(["1", "3", "0", "x"])))
        if rng.random() < 0.3:
            opts.append(("--dwell", fmt(rng.uniform(0, 1))))
        opts.append(("--out-model", "best.json"))
        outputs.append("best.json")
        if rng.random() < 0.4:
            opts.append(("--summary", "summary.json"))
            outputs.append("summary.json")
    elif command == "trajectory" and rng.random() < 0.3:
        # The time-optimal motion along the spline through waypoints (inside the built-in models' joint ranges).
        n = rng.randint(2, 5)
        slide = (0.35, 0.7) if inp.scheme == 3 else (0.1, 0.7)
        rows = [[fmt(rng.uniform(-1.5, 1.5)), fmt(rng.uniform(*slide)), fmt(rng.uniform(-1.5, 1.5))] for _ in range(n)]
        if rng.random() < 0.4:
            # Straight gripper segments through points in space (some out of reach or through a singularity).
            rows = [[fmt(rng.uniform(-0.8, 0.8)), fmt(rng.uniform(-0.8, 0.8)), fmt(rng.uniform(0.0, 1.2))]
                    for _ in range(n)]
            files["waypoints.csv"] = csv_text(rng, [["x", "y", "z"]], rows, mutate)
            opts = [("--time-optimal", None), ("--gripper-waypoints", "waypoints.csv")]
        else:
            files["waypoints.csv"] = csv_text(rng, [["q1", "q2", "q3"]], rows, mutate)
            opts = [("--time-optimal", None), ("--waypoints", "waypoints.csv")]
        opts += [("--gridpoints", str(rng.choice([20, 100, 300]))), ("--dt", fmt(rng.choice([0.005, 0.01, 0.05])))]
        if rng.random() < 0.3:
            opts.append(("--dwell", fmt(rng.uniform(0, 1))))
        if rng.random() < 0.3:
            opts.append(("--phase-plane", "phase.csv"))
            outputs.append("phase.csv")
        opts.append(("--out", "t.csv"))
        outputs.append("t.csv")
    elif command == "trajectory":
        if inp.scheme == 3:
            start, target = [0.0, 0.5, 0.0], [rng.uniform(-2, 2), rng.uniform(0.3, 0.8), rng.uniform(-1, 1)]
        else:
            start, target = [0.0, 0.3, 0.0], [rng.uniform(-2, 2), rng.uniform(0.1, 0.6), rng.uniform(-1, 1)]
        opts = [("--from", triple(rng, start)), ("--to", triple(rng, target))]
        if rng.random() < 0.2:
            opts[1] = ("--to-xyz", triple(rng, [rng.uniform(-0.7, 0.7), rng.uniform(-0.7, 0.7), rng.uniform(0, 1.2)]))
        if rng.random() < 0.7:
            opts.append(("--duration", fmt(rng.uniform(0.1, 3))))
        if rng.random() < 0.4:
            opts.append(("--vmax", triple(rng, [rng.uniform(0.5, 3) for _ in range(3)])))
        if rng.random() < 0.4:
            opts.append(("--amax", triple(rng, [rng.uniform(0.5, 6) for _ in range(3)])))
        if rng.random() < 0.4:
            opts.append(("--profile", rng.choice(["quintic", "trapezoidal"])))
        opts.append(("--dt", fmt(rng.choice([0.01, 0.02, 0.05]))))
        opts.append(("--out", "t.csv"))
        outputs.append("t.csv")
    elif command == "simulate":
        opts = [("--duration", fmt(rng.choice([0.05, 0.1, 0.2]))), ("--dt-out", fmt(rng.choice([0.01, 0.02])))]
        source = rng.randrange(4)
        if source == 1:
            opts.append(("--torque", triple(rng, [rng.uniform(-0.2, 0.2) for _ in range(3)])))
        elif source == 2:
            header, rows = inp.motor_table()
            files["motors.csv"] = csv_text(rng, header, rows, mutate)
            opts.append(("--motor-csv", "motors.csv"))
        elif source == 3:
            header, rows = inp.trajectory(rng.random() < 0.7)
            files["traj.csv"] = csv_text(rng, header, rows, mutate)
            opts.append(("--track", "traj.csv"))
            if rng.random() < 0.3:
                opts.append(("--kp", triple(rng, [rng.uniform(50, 500) for _ in range(3)])))
        if rng.random() < 0.3:
            opts.append(("--q0", triple(rng, [0.1, 0.4, 0.1])))
        if rng.random() < 0.2:
            opts.append(("--dq0", triple(rng, [0.1, 0.0, -0.1])))
        # CVODE on the good inputs; on mutated ones the fixed-step integrators (2000 steps of 1e-4 s at most): a
        # mutated reference that is finite but wild (q3 = 1e7 at one sample) is a valid request that CVODE works on
        # for its million steps before it fails, seconds that would only slow the test.
        integrators = ["rk4", "semi_implicit_euler"]
        if not mutate:
            integrators += ["cvode_bdf", "cvode_adams"]
        if mutate or rng.random() < 0.3:
            opts.append(("--integrator", rng.choice(integrators)))
        if rng.random() < 0.2:
            opts.append(("--rtol", rng.choice(["1e-6", "1e-8"])))
        if rng.random() < 0.1:
            opts.append(("--atol", rng.choice(["1e-8", "1e-9,1e-9,1e-9,1e-8,1e-8,1e-8"])))
        opts.append(("--out", "sim.csv"))
        outputs.append("sim.csv")
    else:  # check
        if rng.random() < 0.5:
            opts.append(("--out", "checked.json"))
            outputs.append("checked.json")

    # Mutations of the command line.
    if mutate and rng.random() < 0.5:
        for _ in range(rng.randint(1, 2)):
            if not opts:
                break
            k = rng.randrange(len(opts))
            name, value = opts[k]
            kind = rng.randrange(4)
            if kind == 0 and value is not None and "," in value:
                opts[k] = (name, mutate_list(rng, value))
            elif kind == 1 and name in ("--duration", "--dt", "--dt-out", "--rtol", "--atol"):
                opts[k] = (name, mutate_scalar(rng))
            elif kind == 2 and not (command == "simulate" and name in ("--duration", "--integrator")):
                opts.pop(k)  # (simulate's duration and integrator stay: the run stays short, as above)
            else:
                opts.insert(rng.randrange(len(opts) + 1), (name, value))
        if rng.random() < 0.1:
            model_args = rng.choice([[], ["--scheme", rng.choice(["0", "4", "x"])], ["--model", "missing.json"]])
    args = [command] + model_args
    for name, value in opts:
        args += [name] if value is None else [name, value]  # a flag has no value
    return files, args, outputs


def finite_csv(path):
    """None if every cell after the header is a finite number, else what is wrong. An empty cell is allowed only in
    the column max_sdot of a phase plane (the maximum-velocity curve where nothing bounds it)."""
    with open(path, newline="") as f:
        lines = f.read().split("\n")
    if not lines or not lines[0]:
        return "no header"
    header = lines[0].split(",")
    for n, line in enumerate(lines[1:], start=2):
        if not line:
            continue
        for c, cell in enumerate(line.split(",")):
            if cell == "" and c < len(header) and header[c] == "max_sdot":
                continue
            try:
                x = float(cell)
            except ValueError:
                return "line %d: not a number %r" % (n, cell)
            if not math.isfinite(x):
                return "line %d: not finite %r" % (n, cell)
    return None


def finite_json(path):
    problems = []

    def constant(name):
        problems.append(name)
        return 0.0

    with open(path) as f:
        doc = json.load(f, parse_constant=constant)
    for p in json_paths(doc):
        v = doc
        for key in p:
            v = v[key]
        if isinstance(v, float) and not math.isfinite(v):
            problems.append("%s = %r" % ("/".join(map(str, p)), v))
    return "; ".join(problems) if problems else None


def run_case(rpr, work, index, case, timeout):
    files, args, outputs = case
    d = os.path.join(work, "case%d" % index)
    shutil.rmtree(d, ignore_errors=True)
    os.makedirs(d)
    for name, text in files.items():
        with open(os.path.join(d, name), "w", encoding="utf-8", newline="", errors="surrogatepass") as f:
            f.write(text)
    before = set(os.listdir(d))
    try:
        r = subprocess.run([rpr] + args, cwd=d, capture_output=True, timeout=timeout)
    except subprocess.TimeoutExpired:
        return "hang (more than %g s)" % timeout, None
    err = r.stderr.decode("utf-8", "replace")
    out = r.stdout.decode("utf-8", "replace")
    after = set(os.listdir(d))
    new = after - before
    problem = None
    if SANITIZER.search(err):
        problem = "sanitizer report: " + err[-2000:]
    elif r.returncode < 0:
        problem = "killed by signal %d: %s" % (-r.returncode, err[-500:])
    elif r.returncode == 0:
        # Warnings are allowed: whole lines "rpr <command>: warning: ...".
        if any(line and not re.match(r"rpr [a-z]+: warning: ", line) for line in err.split("\n")):
            problem = "exit 0 with stderr: " + err[:300]
        elif NON_FINITE_WORD.search(out) or (args[0] == "check" and re.search(r"\bnull\b", out)):
            problem = "exit 0, non-finite number on stdout (JSON writes it as null): " + out[:500]
        else:
            for name in sorted(new):
                path = os.path.join(d, name)
                why = finite_json(path) if name.endswith(".json") else finite_csv(path)
                if why:
                    problem = "exit 0, %s: %s" % (name, why)
                    break
            if not problem and ".tmp-" in " ".join(new):
                problem = "exit 0, a temporary left: %s" % sorted(new)
    elif r.returncode in (1, 2, 3):
        lines = err.split("\n")
        if len(lines) != 2 or lines[1] != "" or not lines[0].strip():
            problem = "exit %d without exactly one line on stderr: %r" % (r.returncode, err[:500])
        else:
            allowed = set()
            if r.returncode == 3:
                allowed = {o[: -len(".csv")] + ".partial.csv" for o in outputs}
            extra = new - allowed
            if extra:
                problem = "exit %d, files left: %s" % (r.returncode, sorted(extra))
            for name in sorted(new & allowed):
                why = finite_csv(os.path.join(d, name))
                if why:
                    problem = "exit 3, %s: %s" % (name, why)
    elif r.returncode == 4 and args[0] == "select":
        # No design fits: the reasons on stdout, one line on stderr, nothing written.
        lines = err.split("\n")
        if len(lines) != 2 or lines[1] != "" or not lines[0].strip():
            problem = "exit 4 without exactly one line on stderr: %r" % err[:500]
        elif new:
            problem = "exit 4, files left: %s" % sorted(new)
    else:
        problem = "exit %d: %s" % (r.returncode, err[:500])
    if problem is None:
        shutil.rmtree(d, ignore_errors=True)
    return problem, r.returncode


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--rpr", required=True, help="the rpr program")
    ap.add_argument("--cases", type=int, default=2000)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--work", default="fuzz_work", help="scratch directory (emptied first)")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--timeout", type=float, default=30.0, help="seconds per run before it counts as a hang")
    a = ap.parse_args()
    # Each case runs in its own directory: a program named by a relative path must not depend on that.
    if os.sep in a.rpr:
        a.rpr = os.path.abspath(a.rpr)
    a.work = os.path.abspath(a.work)

    shutil.rmtree(a.work, ignore_errors=True)
    os.makedirs(a.work)
    # The good model files: the built-in models, as `rpr check` writes them.
    models = {}
    for scheme in (1, 2, 3):
        path = os.path.join(a.work, "model%d.json" % scheme)
        subprocess.run([a.rpr, "check", "--scheme", str(scheme), "--out", path], check=True, capture_output=True)
        with open(path) as f:
            models[scheme] = json.load(f)

    rng = random.Random(a.seed)
    cases = [make_case(rng, models) for _ in range(a.cases)]
    start = time.monotonic()
    codes = {}
    failures = []
    with concurrent.futures.ThreadPoolExecutor(max_workers=a.jobs) as pool:
        futures = [pool.submit(run_case, a.rpr, a.work, i, c, a.timeout) for i, c in enumerate(cases)]
        for i, fut in enumerate(futures):
            problem, code = fut.result()
            codes[code] = codes.get(code, 0) + 1
            if problem:
                failures.append((i, problem))
    elapsed = time.monotonic() - start
    for i, problem in failures[:20]:
        files, args, _ = cases[i]
        print("case %d: rpr %s\n  %s\n  files kept in %s" % (i, " ".join(repr(x) for x in args), problem,
                                                             os.path.join(a.work, "case%d" % i)))
    summary = ", ".join("exit %s: %d" % (k, v) for k, v in sorted(codes.items(), key=lambda kv: str(kv[0])))
    print("fuzz: %d cases (seed %d) in %.1f s; %s" % (a.cases, a.seed, elapsed, summary))
    print("%d passed, %d failed" % (a.cases - len(failures), len(failures)))
    if not failures:
        shutil.rmtree(a.work, ignore_errors=True)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
