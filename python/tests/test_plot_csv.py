"""The plot script of the tool's CSV files (tools/plot_csv.py, installed as rpr-plot): figures, overlays, errors."""
import pathlib
import subprocess
import sys

import numpy as np
import pytest

SCRIPT = pathlib.Path(__file__).resolve().parents[2] / "tools" / "plot_csv.py"


def write_csv(path, columns):
    names = list(columns)
    rows = np.column_stack([columns[n] for n in names])
    np.savetxt(path, rows, delimiter=",", header=",".join(names), comments="")


def run(*args):
    return subprocess.run([sys.executable, str(SCRIPT), *map(str, args)], capture_output=True, text=True)


def test_overlay_prints_the_largest_difference_of_each_column(tmp_path):
    pytest.importorskip("matplotlib")
    # A "simulated" q1 = sin t against a "reference" sampled ten times more finely with an offset that peaks at
    # t = 0.5: the printed difference is that of the linear interpolation of the reference, known to 1e-4.
    t = np.linspace(0.0, 1.0, 101)
    tr = np.linspace(0.0, 1.0, 1001)
    offset = 0.01 * np.exp(-(((tr - 0.5) / 0.1) ** 2))
    write_csv(tmp_path / "sim.csv", {"t": t, "q1": np.sin(t), "q2": 0.3 + 0 * t, "q3": np.cos(t)})
    write_csv(tmp_path / "ref.csv", {"t": tr, "q1": np.sin(tr) + offset, "q2": 0.3 + 0 * tr})
    r = run(tmp_path / "sim.csv", "--overlay", tmp_path / "ref.csv", "-o", tmp_path / "out.png")
    assert r.returncode == 0, r.stderr
    assert (tmp_path / "out.png").stat().st_size > 10000
    found = dict(
        line.split(": ", 1)[1].split(": max difference ") for line in r.stdout.splitlines() if "max difference" in line
    )
    assert set(found) == {"q1", "q2"}  # q3 is not in the overlay
    assert abs(float(found["q1"]) - 0.01) < 1e-4
    assert float(found["q2"]) == 0.0


def test_errors_name_the_file(tmp_path):
    pytest.importorskip("matplotlib")
    write_csv(tmp_path / "sim.csv", {"t": np.arange(3.0), "q1": np.arange(3.0)})
    write_csv(tmp_path / "other.csv", {"t": np.arange(3.0), "power1": np.arange(3.0)})
    (tmp_path / "model.json").write_text('{\n "scheme": 1,\n "lengths": [1, 2, 3]\n}\n')
    r = run(tmp_path / "sim.csv", "--overlay", tmp_path / "other.csv", "-o", tmp_path / "a.png")
    assert r.returncode != 0 and "other.csv: no column in common with" in r.stderr
    r = run(tmp_path / "sim.csv", "--overlay", tmp_path / "model.json", "-o", tmp_path / "b.png")
    assert r.returncode != 0 and "model.json: not a CSV file with a header line" in r.stderr
    assert not (tmp_path / "a.png").exists() and not (tmp_path / "b.png").exists()


def test_without_numpy_it_says_how_to_get_it(tmp_path):
    # -S -I: a Python without site-packages, as a system Python without numpy is.
    r = subprocess.run([sys.executable, "-S", "-I", str(SCRIPT), "a.csv", "-o", str(tmp_path / "a.png")],
                       capture_output=True, text=True)
    assert r.returncode == 1
    assert "rpr-plot needs numpy and matplotlib" in r.stderr and "pip install numpy matplotlib" in r.stderr
    assert not (tmp_path / "a.png").exists()


def test_phase_plane_and_peak_torques(tmp_path):
    pytest.importorskip("matplotlib")
    # A phase-plane file as rpr trajectory --time-optimal --phase-plane writes it: the maximum-velocity curve empty
    # (unbounded) at the ends, where the arm stands.
    s = np.linspace(0.0, 1.0, 51)
    lines = ["s,sdot,max_sdot,t"]
    for i, x in enumerate(s):
        cap = "" if i in (0, 50) else f"{2.0 + np.sin(3 * x):.6g}"
        lines.append(f"{x:.6g},{min(1.5, 4 * x * (1 - x) * 1.5):.6g},{cap},{x:.6g}")
    (tmp_path / "phase.csv").write_text("\n".join(lines) + "\n")
    r = run(tmp_path / "phase.csv", "-o", tmp_path / "phase.png")
    assert r.returncode == 0, r.stderr
    assert (tmp_path / "phase.png").stat().st_size > 10000
    # Mixed with a time series it is refused, naming the file.
    write_csv(tmp_path / "traj.csv", {"t": np.arange(3.0), "q1": np.arange(3.0)})
    r = run(tmp_path / "phase.csv", tmp_path / "traj.csv", "-o", tmp_path / "mixed.png")
    assert r.returncode != 0 and "phase.csv: a phase-plane file (columns s, sdot) is plotted alone" in r.stderr
    assert not (tmp_path / "mixed.png").exists()
    # Motor torques with the model's peak torques as limits; a file that is not a model is named.
    t = np.linspace(0.0, 1.0, 21)
    write_csv(tmp_path / "loads.csv", {"t": t, "motor1": np.sin(t), "motor2": 0 * t, "motor3": np.cos(t)})
    (tmp_path / "model.json").write_text('{"drives": [{"motor": {"peak_torque": 2.5}}, {}, {"motor": {}}]}')
    r = run(tmp_path / "loads.csv", "--model", tmp_path / "model.json", "-o", tmp_path / "loads.png")
    assert r.returncode == 0, r.stderr
    assert (tmp_path / "loads.png").stat().st_size > 10000
    (tmp_path / "bad.json").write_text("[1, 2")
    r = run(tmp_path / "loads.csv", "--model", tmp_path / "bad.json", "-o", tmp_path / "bad.png")
    assert r.returncode != 0 and "bad.json: not a model file" in r.stderr
    assert not (tmp_path / "bad.png").exists()
