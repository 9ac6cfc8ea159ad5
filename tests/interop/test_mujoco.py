"""MuJoCo on the MJCF files rpr exports: the joint accelerations of mj_forward equal rpr's forward dynamics to 1e-12
relative on random models, states and joint forces, the forces applied as qfrc_applied and as the motors' controls
(motor torques, gear n). MuJoCo's frictionloss is a soft constraint, not the Coulomb force |n| tau_c sgn(qd) of rpr's
model: the test checks its value and applies that force instead (as the benchmarks leave friction to rpr's side);
damping and armature are MuJoCo's own."""

import numpy as np
import pytest

from interop_support import (RPR, TOLERANCE, model_drives, random_model, random_states, relative, rpr_values, run,
                             write_json)

mujoco = pytest.importorskip("mujoco")


@pytest.mark.parametrize("merge", [False, True], ids=["payload welded", "payload merged"])
@pytest.mark.parametrize("scheme", [1, 2, 3])
def test_mujoco_on_exported_mjcf(scheme, merge, tmp_path):
    rng = np.random.default_rng(1620 + scheme + 10 * merge)
    for k in range(6):
        model = random_model(rng, scheme)
        model_file = write_json(tmp_path / "model.json", model)
        xml = tmp_path / "arm.xml"
        run(RPR, "export", "--model", model_file, "--format", "mjcf", "--out", xml, *(["--merge-payload"] * merge))
        m = mujoco.MjModel.from_xml_path(str(xml))
        d = mujoco.MjData(m)
        n, rotor, b, c = model_drives(model)
        assert relative(m.dof_armature, rotor * n * n) < 1e-15
        assert relative(m.dof_damping, n * n * b) < 1e-15
        assert relative(m.dof_frictionloss, np.abs(n) * c) < 1e-15
        assert relative(m.actuator_gear[:, 0], n) == 0
        assert relative(m.opt.gravity, model["gravity"]) == 0
        coulomb = m.dof_frictionloss.copy()
        m.dof_frictionloss[:] = 0
        states = random_states(rng)
        ref = rpr_values(model_file, states, tmp_path)
        gripper = m.site("gripper").id
        worst = dict(applied=0.0, motors=0.0, gripper=0.0)
        for i in range(len(states["q"])):
            q, qd, tau = states["q"][i], states["qd"][i], states["tau"][i]
            for way in ("applied", "motors"):
                mujoco.mj_resetData(m, d)
                d.qpos[:], d.qvel[:] = q, qd
                d.qfrc_applied[:] = -coulomb * np.sign(qd) + (tau if way == "applied" else 0)
                if way == "motors":
                    d.ctrl[:] = tau / n
                mujoco.mj_forward(m, d)
                worst[way] = max(worst[way], relative(d.qacc, ref["forward_dynamics"][i]))
            A = np.eye(4)
            A[:3, :3], A[:3, 3] = d.site_xmat[gripper].reshape(3, 3), d.site_xpos[gripper]
            worst["gripper"] = max(worst["gripper"], relative(A, ref["link_frames"][i][2]))
        print(f"scheme {scheme}, model {k}: largest relative differences {worst}")
        assert max(worst.values()) < TOLERANCE, worst
