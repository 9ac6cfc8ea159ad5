"""Pinocchio on the URDF files rpr exports: RNEA, CRBA and ABA equal rpr's inverse dynamics, mass matrix and
forward dynamics to 1e-12 relative on random models and states. URDF has no gravity and its joints no armature: the
gravity is set from the file's <rpr:model> and the armature I_rho n^2 from its transmissions, as the benchmarks do;
the friction n^2 b qd + |n| tau_c sgn(qd) is added from the <dynamics> Pinocchio reads (model.damping,
model.friction)."""

import numpy as np
import pytest

from interop_support import (RPR, TOLERANCE, model_drives, pinocchio_configuration, random_model,
                             random_states, relative, rpr_values, run, urdf_extras, write_json)

pin = pytest.importorskip("pinocchio")


def pinocchio_model(urdf):
    model = pin.buildModelFromUrdf(str(urdf))
    gravity, armature = urdf_extras(urdf)
    if gravity is not None:
        model.gravity.linear = gravity
    for joint_id in range(1, model.njoints):
        model.armature[model.joints[joint_id].idx_v] = armature[model.names[joint_id]]
    return model


def compare(urdf, model_file, states, work, frames=("frame1", "frame2", "gripper")):
    """The largest relative differences of M, tau, qdd and (for a file with rpr's frames, named by frames) the link
    frames over the states."""
    model = pinocchio_model(urdf)
    data = model.createData()
    ref = rpr_values(model_file, states, work)
    worst = dict(M=0.0, tau=0.0, qdd=0.0, frames=0.0)
    frames = [model.getFrameId(name) for name in frames]
    for k in range(len(states["q"])):
        q = pinocchio_configuration(model, states["q"][k])
        qd, qdd, tau = states["qd"][k], states["qdd"][k], states["tau"][k]
        F = model.damping * qd + model.friction * np.sign(qd)
        M = pin.crba(model, data, q)
        M = np.triu(M) + np.triu(M, 1).T
        worst["M"] = max(worst["M"], relative(M, ref["mass_matrix"][k]))
        worst["tau"] = max(worst["tau"], relative(pin.rnea(model, data, q, qd, qdd) + F, ref["inverse_dynamics"][k]))
        worst["qdd"] = max(worst["qdd"], relative(pin.aba(model, data, q, qd, tau - F), ref["forward_dynamics"][k]))
        pin.framesForwardKinematics(model, data, q)
        for i, f in enumerate(frames):
            worst["frames"] = max(worst["frames"], relative(data.oMf[f].homogeneous, ref["link_frames"][k][i]))
    return worst


@pytest.mark.parametrize("scheme", [1, 2, 3])
def test_pinocchio_on_exported_urdf(scheme, tmp_path):
    rng = np.random.default_rng(1600 + scheme)
    for k in range(6):
        model = random_model(rng, scheme)
        model_file = write_json(tmp_path / "model.json", model)
        urdf = tmp_path / "arm.urdf"
        run(RPR, "export", "--model", model_file, "--format", "urdf", "--out", urdf)
        worst = compare(urdf, model_file, random_states(rng), tmp_path)
        print(f"scheme {scheme}, model {k}: largest relative differences {worst}")
        assert max(worst.values()) < TOLERANCE, worst
        # What Pinocchio read from the file: the joint-side friction of the drives.
        n, _, b, c = model_drives(model)
        pm = pin.buildModelFromUrdf(str(urdf))
        assert relative(pm.damping, n * n * b) < 1e-15 and relative(pm.friction, np.abs(n) * c) < 1e-15


@pytest.mark.parametrize("scheme", [1, 2, 3])
def test_pinocchio_on_exported_urdf_with_joint_limits(scheme, tmp_path):
    """With position ranges the revolute joints are URDF revolute joints (Pinocchio's RZ, one coordinate) rather
    than continuous ones; the limits arrive as given."""
    rng = np.random.default_rng(1610 + scheme)
    model_file = write_json(tmp_path / "model.json", random_model(rng, scheme))
    bounds = {"lower": [-2.5, -0.8, -1.5], "upper": [2.5, 0.9, 1.0], "velocity": [2.0, 0.5, None],
              "effort": [300.0, None, 80.0]}
    urdf = tmp_path / "arm.urdf"
    option = lambda v: ",".join("none" if x is None else repr(x) for x in v)  # noqa: E731
    run(RPR, "export", "--model", model_file, "--format", "urdf", "--out", urdf, "--lower", option(bounds["lower"]),
        "--upper", option(bounds["upper"]), "--max-velocity", option(bounds["velocity"]), "--max-effort",
        option(bounds["effort"]))
    pm = pin.buildModelFromUrdf(str(urdf))
    assert pm.nq == 3 and [pm.joints[i].shortname() for i in (1, 2, 3)] == ["JointModelRZ", "JointModelPZ",
                                                                           "JointModelRZ"]
    assert list(pm.lowerPositionLimit) == bounds["lower"] and list(pm.upperPositionLimit) == bounds["upper"]
    assert list(pm.velocityLimit) == [2.0, 0.5, 1e16] and list(pm.effortLimit) == [300.0, 1e16, 80.0]
    worst = compare(urdf, model_file, random_states(rng), tmp_path)
    assert max(worst.values()) < TOLERANCE, worst
