"""rpr export then rpr import gives back the model file; and a URDF of the same arm with other frames (rotated,
moved along the joints' axes, renamed, turned as a whole), as another tool might write it, imports as a model whose
dynamics are Pinocchio's on that file."""

import json

import numpy as np
import pytest

from interop_support import RPR, TOLERANCE, random_model, random_states, reframed_urdf, run, write_json


def numbers(x):
    """Every number of a model file, in order."""
    if isinstance(x, dict):
        return [v for k in x for v in numbers(x[k])]
    if isinstance(x, list):
        return [v for e in x for v in numbers(e)]
    return [x]


@pytest.mark.parametrize("scheme", [1, 2, 3])
def test_export_then_import_gives_back_the_model(scheme, tmp_path):
    rng = np.random.default_rng(1630 + scheme)
    for _ in range(5):
        model_file = write_json(tmp_path / "model.json", random_model(rng, scheme))
        original = json.loads(run(RPR, "check", "--model", model_file))["model"]  # with the defaults filled in
        run(RPR, "export", "--model", model_file, "--format", "urdf", "--out", tmp_path / "arm.urdf")
        run(RPR, "import", "--urdf", tmp_path / "arm.urdf", "--out", tmp_path / "back.json")
        back = json.loads((tmp_path / "back.json").read_text())
        assert back["scheme"] == scheme
        a, b = np.array(numbers(back)), np.array(numbers(original))
        assert a.shape == b.shape
        assert np.all(np.abs(a - b) <= 1e-13 * np.maximum(np.abs(b), 1e-3)), np.abs(a - b).max()


@pytest.mark.parametrize("scheme", [1, 2, 3])
def test_import_of_a_urdf_with_other_frames(scheme, tmp_path):
    pytest.importorskip("pinocchio")
    from test_pinocchio import compare
    rng = np.random.default_rng(1640 + scheme)
    for k in range(4):
        model_file = write_json(tmp_path / "model.json", random_model(rng, scheme))
        run(RPR, "export", "--model", model_file, "--format", "urdf", "--out", tmp_path / "arm.urdf")
        foreign = tmp_path / "foreign.urdf"
        reframed_urdf(tmp_path / "arm.urdf", foreign, rng)
        out = run(RPR, "import", "--urdf", foreign, "--out", tmp_path / "imported.json", "--tip", "arm_gripper",
                  "--payload", "arm_payload")
        assert f"scheme {scheme}" in out
        # Pinocchio on the foreign file, with URDF's gravity (0, 0, -9.81) in its root frame; rpr on the import.
        worst = compare(foreign, tmp_path / "imported.json", random_states(rng), tmp_path, frames=())
        print(f"scheme {scheme}, model {k}: largest relative differences {worst}")
        assert max(worst.values()) < TOLERANCE, worst
