#!/usr/bin/env python3
"""Generate tests/data/pinocchio_reference.json: reference vectors for rpr computed by Pinocchio.

Pinocchio (an independent rigid-body dynamics library) evaluates, for many random physically valid
parameter sets and states of all three R-P-R schemes of docs/model.md, the link frames, the gripper
Jacobian, M(q), C(q,qd)qd, G(q), inverse dynamics, forward dynamics and the energies.

Usage (from the repository root):

    pip install pin cmeel-urdfdom-headers      # Pinocchio 4.x from PyPI, numpy
    python3 tools/make_pinocchio_reference.py  # writes tests/data/pinocchio_reference.json
    python3 tools/make_pinocchio_reference.py --out other.json --seed 7 --per-scheme 40

The output is deterministic for a given seed, numpy and Pinocchio version.

How the model is built (see docs/model.md, "Frames"): every A_i of docs/model.md has the form
    A_i(q_i) = Z_i(q_i) * C_i,      C_i = A_i(0) constant,
where Z_i is the joint motion expressed in frame i-1: a rotation about z_{i-1} (joints 1, 3) or a
translation along z_{i-1} (joint 2). Hence in Pinocchio
    joint i   = JointModelRZ / JointModelPZ / JointModelRZ   (joint frame = frame i-1 after the motion)
    placement of joint i in its parent joint = C_{i-1}       (C_0 = identity: joint 1 sits in the base)
    link i's inertia (given in frame i) appended to joint i with body placement C_i
    frames "link1", "link2", "link3" at (joint i, C_i); "gripper" = (joint 3, C_3), origin O3.
The script asserts (and aborts otherwise) that Pinocchio's link placements equal the products of
docs/model.md's matrices written out literally below, that the gripper equals docs/model.md's
closed-form gripper O3, and it cross-checks M, G, C qd, the energies and the Jacobian against an
independent numpy implementation of docs/model.md's definitions.

Pinocchio 4.1 facts relied upon (checked in its sources, src/algorithm/*.hxx, and asserted below):
  * crba, rnea, nonLinearEffects (rnea with qdd = 0), aba all include model.armature
    (rnea adds armature .* qdd itself, so nothing is added by hand here);
  * computeKineticEnergy includes 1/2 sum armature_j qd_j^2 (asserted: T == 1/2 qd^T M qd);
  * computePotentialEnergy returns V = - sum_i m_i g0 . p_com_i, the same sign as docs/model.md
    (asserted against a numpy evaluation of docs/model.md's V);
  * model.friction / model.damping are not used by these algorithms; docs/model.md's friction
    F_j = n_j^2 b_j qd_j + |n_j| tau_c_j sgn(qd_j) is evaluated in numpy and added here.
"""

import argparse
import json
import math
import os
import sys

import numpy as np
import pinocchio as pin

SCRIPT = "tools/make_pinocchio_reference.py"
DEFAULT_SEED = 20190229
DEFAULT_PER_SCHEME = 40
TOL_KIN = 1e-12  # frames / gripper against docs/model.md
TOL_DYN = 1e-9  # relative, exact independent numpy cross-checks
TOL_FD = 1e-6  # relative, finite-difference (Christoffel) cross-check


# ----------------------------------------------------------------------------------------------
# docs/model.md, written out literally
# ----------------------------------------------------------------------------------------------
def model_md_A(scheme, i, qi, l1, l2, l3):
    """A_i of docs/model.md (4x4), i = 1, 2, 3."""
    c, s = math.cos(qi), math.sin(qi)
    if scheme == 1:
        if i == 1:
            m = [[c, -s, 0, 0], [s, c, 0, 0], [0, 0, 1, 0]]
        elif i == 2:
            m = [[0, 0, 1, 0], [1, 0, 0, l2], [0, 1, 0, qi]]
        else:
            m = [[c, 0, -s, -l3 * s], [s, 0, c, l3 * c], [0, -1, 0, 0]]
    elif scheme == 2:
        if i == 1:
            m = [[c, -s, 0, 0], [s, c, 0, 0], [0, 0, 1, 0]]
        elif i == 2:
            m = [[0, -1, 0, 0], [1, 0, 0, l2], [0, 0, 1, qi]]
        else:
            m = [[s, 0, c, l3 * c], [-c, 0, s, l3 * s], [0, -1, 0, 0]]
    elif scheme == 3:
        if i == 1:
            m = [[c, 0, -s, 0], [s, 0, c, 0], [0, -1, 0, l1]]
        elif i == 2:
            m = [[0, 0, 1, 0], [-1, 0, 0, 0], [0, -1, 0, qi]]
        else:
            m = [[c, 0, s, l3 * s], [s, 0, -c, -l3 * c], [0, 1, 0, 0]]
    else:
        raise ValueError("scheme must be 1, 2 or 3")
    return np.array(m + [[0, 0, 0, 1]], dtype=float)


def model_md_frames(scheme, q, lengths):
    """[A_01, A_02, A_03] from docs/model.md's matrices."""
    l1, l2, l3 = lengths
    T = np.eye(4)
    out = []
    for i in range(3):
        T = T @ model_md_A(scheme, i + 1, q[i], l1, l2, l3)
        out.append(T.copy())
    return out


def model_md_gripper(scheme, q, lengths):
    """docs/model.md's closed-form gripper O3."""
    l1, l2, l3 = lengths
    q1, q2, q3 = q
    s1, c1, s3, c3 = math.sin(q1), math.cos(q1), math.sin(q3), math.cos(q3)
    if scheme == 1:
        return np.array([(l3 * s3 - l2) * s1, (l2 - l3 * s3) * c1, q2 + l3 * c3])
    if scheme == 2:
        return np.array([-l2 * s1 - l3 * math.sin(q1 + q3), l2 * c1 + l3 * math.cos(q1 + q3), q2])
    return np.array([-(q2 + l3 * c3) * s1, (q2 + l3 * c3) * c1, l1 + l3 * s3])


# ----------------------------------------------------------------------------------------------
# Pinocchio model
# ----------------------------------------------------------------------------------------------
def _R(rows):
    return np.array(rows, dtype=float)


def constant_parts(scheme, lengths):
    """C_1, C_2, C_3 (pin.SE3) with A_i(q_i) = Z_i(q_i) * C_i, C_i = A_i(q_i = 0)."""
    l1, l2, l3 = lengths
    if scheme == 1:
        C1 = pin.SE3(np.eye(3), np.zeros(3))
        C2 = pin.SE3(_R([[0, 0, 1], [1, 0, 0], [0, 1, 0]]), np.array([0.0, l2, 0.0]))
        C3 = pin.SE3(_R([[1, 0, 0], [0, 0, 1], [0, -1, 0]]), np.array([0.0, l3, 0.0]))
    elif scheme == 2:
        C1 = pin.SE3(np.eye(3), np.zeros(3))
        C2 = pin.SE3(_R([[0, -1, 0], [1, 0, 0], [0, 0, 1]]), np.array([0.0, l2, 0.0]))
        C3 = pin.SE3(_R([[0, 0, 1], [-1, 0, 0], [0, -1, 0]]), np.array([l3, 0.0, 0.0]))
    elif scheme == 3:
        C1 = pin.SE3(_R([[1, 0, 0], [0, 0, 1], [0, -1, 0]]), np.array([0.0, 0.0, l1]))
        C2 = pin.SE3(_R([[0, 0, 1], [-1, 0, 0], [0, -1, 0]]), np.zeros(3))
        C3 = pin.SE3(_R([[1, 0, 0], [0, 0, -1], [0, 1, 0]]), np.array([0.0, -l3, 0.0]))
    else:
        raise ValueError("scheme must be 1, 2 or 3")
    return [C1, C2, C3]


def inertia_tensor(six):
    ixx, iyy, izz, ixy, ixz, iyz = six
    return np.array([[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]], dtype=float)


def pin_inertia(body):
    """pin.Inertia of a body given in its own frame (mass, COM rel. origin, inertia about COM)."""
    return pin.Inertia(float(body["mass"]), np.array(body["com"], dtype=float), inertia_tensor(body["inertia"]))


def build_pinocchio_model(md):
    """pinocchio.Model of one rpr model (dict in the project's model-file layout)."""
    scheme = md["scheme"]
    C = constant_parts(scheme, md["lengths"])
    model = pin.Model()
    model.name = "rpr_scheme%d" % scheme
    joint_models = [pin.JointModelRZ(), pin.JointModelPZ(), pin.JointModelRZ()]
    parent = 0
    parent_frame = 0  # "universe"
    placement = pin.SE3.Identity()
    for i in range(3):
        jid = model.addJoint(parent, joint_models[i], placement, "joint%d" % (i + 1))
        Y = pin_inertia(md["links"][i])
        if i == 2:
            Y = Y + pin_inertia(md["payload"])  # payload: rigid body fixed in frame 3
        model.appendBodyToJoint(jid, Y, C[i])
        parent_frame = model.addBodyFrame("link%d" % (i + 1), jid, C[i], parent_frame)
        parent = jid
        placement = C[i]
    model.addFrame(pin.Frame("gripper", parent, parent_frame, C[2], pin.FrameType.OP_FRAME))
    model.gravity.linear = np.array(md["gravity"], dtype=float)
    armature = [d["rotor_inertia"] * d["gear_ratio"] ** 2 for d in md["drives"]]
    model.armature = np.array(armature, dtype=float)
    return model


def friction(md, qd):
    """docs/model.md: F_j = n_j^2 b_j qd_j + |n_j| tau_c_j sgn(qd_j), sgn exact with sgn(0) = 0."""
    out = np.zeros(3)
    for j, d in enumerate(md["drives"]):
        n = d["gear_ratio"]
        sgn = 1.0 if qd[j] > 0 else (-1.0 if qd[j] < 0 else 0.0)
        out[j] = n * n * d["viscous"] * qd[j] + abs(n) * d["coulomb"] * sgn
    return out


# ----------------------------------------------------------------------------------------------
# Independent numpy evaluation of docs/model.md's definitions (for the self-checks only)
# ----------------------------------------------------------------------------------------------
def numpy_bodies(md):
    """List of (frame index 0..2, mass, com in frame, inertia about com in frame)."""
    out = []
    for i in range(3):
        b = md["links"][i]
        out.append((i, b["mass"], np.array(b["com"]), inertia_tensor(b["inertia"])))
    p = md["payload"]
    out.append((2, p["mass"], np.array(p["com"]), inertia_tensor(p["inertia"])))
    return out


def numpy_jacobians(md, q, point_in_frame3=None):
    """Returns frames, per-body (Jv of COM, Jw) in the base frame, and the gripper 6x3 Jacobian."""
    scheme = md["scheme"]
    F = model_md_frames(scheme, q, md["lengths"])
    axes_T = [np.eye(4)] + F[:2]  # joint j moves along / about z_{j-1} through O_{j-1}
    revolute = [True, False, True]

    def jac_point(p, upto):
        Jv = np.zeros((3, 3))
        Jw = np.zeros((3, 3))
        for j in range(upto + 1):
            z = axes_T[j][:3, 2]
            o = axes_T[j][:3, 3]
            if revolute[j]:
                Jv[:, j] = np.cross(z, p - o)
                Jw[:, j] = z
            else:
                Jv[:, j] = z
        return Jv, Jw

    per_body = []
    for (i, m, c, I) in numpy_bodies(md):
        p = F[i][:3, :3] @ c + F[i][:3, 3]
        Jv, Jw = jac_point(p, i)
        per_body.append((i, m, p, I, Jv, Jw))
    Jv, Jw = jac_point(F[2][:3, 3], 2)
    return F, per_body, np.vstack([Jv, Jw])


def numpy_M(md, q):
    F, per_body, _ = numpy_jacobians(md, q)
    M = np.zeros((3, 3))
    for (i, m, p, I, Jv, Jw) in per_body:
        R = F[i][:3, :3]
        M += m * Jv.T @ Jv + Jw.T @ (R @ I @ R.T) @ Jw
    return M


def numpy_G_V(md, q):
    g = np.array(md["gravity"])
    _, per_body, _ = numpy_jacobians(md, q)
    G = np.zeros(3)
    V = 0.0
    for (i, m, p, I, Jv, Jw) in per_body:
        G -= m * Jv.T @ g
        V -= m * g.dot(p)
    return G, V


def numpy_Cqd_fd(md, q, qd, h=1e-6):
    """C(q,qd) qd from the Christoffel symbols of docs/model.md, dM/dq by central differences."""
    dM = []
    for i in range(3):
        e = np.zeros(3)
        e[i] = h
        dM.append((numpy_M(md, q + e) - numpy_M(md, q - e)) / (2 * h))
    out = np.zeros(3)
    for k in range(3):
        for i in range(3):
            for j in range(3):
                gam = 0.5 * (dM[i][k, j] + dM[j][k, i] - dM[k][i, j])
                out[k] += gam * qd[i] * qd[j]
    return out


def check(name, a, b, tol, case_label):
    a = np.asarray(a, dtype=float)
    b = np.asarray(b, dtype=float)
    scale = max(1.0, float(np.max(np.abs(b))) if b.size else 1.0)
    err = float(np.max(np.abs(a - b))) if a.size else 0.0
    if not np.all(np.isfinite(a)) or err > tol * scale:
        sys.exit("SELF-CHECK FAILED (%s, %s): error %.3e > %.1e * %.3g\n%s\nvs\n%s"
                 % (case_label, name, err, tol, scale, a, b))


# ----------------------------------------------------------------------------------------------
# Random parameters
# ----------------------------------------------------------------------------------------------
PAPER_COM = {  # docs/model.md's table, c_i in frame-i coordinates, as functions of (l1, l2, l3)
    1: lambda l1, l2, l3: [(0, 0, l1 / 2), (-l2 / 2, 0, 0), (0, 0, -l3 / 2)],
    2: lambda l1, l2, l3: [(0, 0, l1 / 2), (-l2 / 2, 0, 0), (0, 0, -l3 / 2)],
    3: lambda l1, l2, l3: [(0, l1 / 2, 0), (0, 0, 0), (0, 0, -l3 / 2)],
}


def random_rotation(rng):
    x = rng.normal(size=4)
    w, a, b, c = x / np.linalg.norm(x)
    return np.array([
        [1 - 2 * (b * b + c * c), 2 * (a * b - c * w), 2 * (a * c + b * w)],
        [2 * (a * b + c * w), 1 - 2 * (a * a + c * c), 2 * (b * c - a * w)],
        [2 * (a * c - b * w), 2 * (b * c + a * w), 1 - 2 * (a * a + b * b)],
    ])


def six_of(I):
    I = 0.5 * (I + I.T)
    return [float(I[0, 0]), float(I[1, 1]), float(I[2, 2]), float(I[0, 1]), float(I[0, 2]), float(I[1, 2])]


def random_inertia(rng, mass, size, kind):
    """Valid rotational inertia about the COM (6 entries) of a body of the given mass and size."""
    if kind == "zero":
        return [0.0] * 6
    if kind == "diag":  # axis-aligned uniform box, off-diagonal entries exactly zero
        a, b, c = rng.uniform(0.05, 1.0, size=3) * size
        return [mass * (b * b + c * c) / 12, mass * (a * a + c * c) / 12, mass * (a * a + b * b) / 12, 0.0, 0.0, 0.0]
    if kind == "points":  # random point cloud, tensor computed directly (general, rotated)
        k = 5
        w = rng.uniform(0.1, 1.0, size=k)
        w *= mass / w.sum()
        pts = rng.normal(size=(k, 3)) * size * rng.uniform(0.05, 0.5, size=3)
        pts = pts @ random_rotation(rng).T
        pts -= (w[:, None] * pts).sum(axis=0) / mass
        I = np.zeros((3, 3))
        for wi, p in zip(w, pts):
            I += wi * (p.dot(p) * np.eye(3) - np.outer(p, p))
        return six_of(I)
    if kind == "rod":  # slender rod: principal moments (I, I, 0), semidefinite edge case
        Ir = mass * size * size / 12
        d = np.array([Ir, Ir, 0.0])
    else:  # "box": random box dimensions, random orientation
        a, b, c = rng.uniform(0.03, 1.0, size=3) * size
        d = mass / 12 * np.array([b * b + c * c, a * a + c * c, a * a + b * b])
    R = random_rotation(rng)
    return six_of(R @ np.diag(d) @ R.T)


def random_gravity(rng, kind):
    if kind == "default":
        return [0.0, 0.0, -9.81]
    if kind == "any":  # arbitrary direction
        u = rng.normal(size=3)
    else:  # "tilted": a slope of up to ~35 degrees
        tilt = rng.uniform(0.02, 0.6)
        az = rng.uniform(-math.pi, math.pi)
        u = np.array([math.sin(tilt) * math.cos(az), math.sin(tilt) * math.sin(az), -math.cos(tilt)])
    g = 9.81 * u / np.linalg.norm(u)
    return [float(x) for x in g]


def log_uniform(rng, lo, hi):
    return float(math.exp(rng.uniform(math.log(lo), math.log(hi))))


def random_model(rng, scheme, flags):
    lengths = [float(x) for x in rng.uniform(0.2, 1.5, size=3)]
    l1, l2, l3 = lengths
    nominal = PAPER_COM[scheme](l1, l2, l3)
    links = []
    for i in range(3):
        m = float(rng.uniform(0.5, 20.0))
        size = max(lengths[i], 0.3)
        if flags.get("nominal"):
            com = [float(x) for x in nominal[i]]
            kind = "diag"
        else:
            com = [float(nominal[i][k] + rng.uniform(-0.4, 0.4) * size) for k in range(3)]
            kind = rng.choice(["box", "box", "points", "rod"])
        links.append({"mass": m, "com": com, "inertia": random_inertia(rng, m, size, kind)})

    pk = flags.get("payload", "random")
    if pk == "massless":
        payload = {"mass": 0.0, "com": [float(x) for x in rng.uniform(-0.2, 0.2, size=3)], "inertia": [0.0] * 6}
    elif pk == "point":
        payload = {"mass": float(rng.uniform(0.1, 10.0)), "com": [0.0, 0.0, 0.0], "inertia": [0.0] * 6}
    else:
        pm = float(rng.uniform(0.1, 10.0))
        payload = {"mass": pm, "com": [float(x) for x in rng.uniform(-0.25, 0.25, size=3)],
                   "inertia": random_inertia(rng, pm, 0.3, rng.choice(["box", "points"]))}

    drives = []
    for j in range(3):
        if j == 1:
            n = log_uniform(rng, 50.0, 3000.0)  # rad/m
            rotor = 0.0 if rng.uniform() < 0.1 else log_uniform(rng, 1e-7, 5e-5)
        else:
            n = log_uniform(rng, 1.0, 150.0)
            rotor = 0.0 if rng.uniform() < 0.1 else log_uniform(rng, 1e-6, 5e-4)
        n = n if rng.uniform() < 0.5 else -n
        visc = 0.0 if rng.uniform() < 0.1 else log_uniform(rng, 1e-7, 1e-4)
        coul = 0.0 if rng.uniform() < 0.1 else float(rng.uniform(0.0, 0.3))
        drives.append({"rotor_inertia": rotor, "gear_ratio": n, "viscous": visc, "coulomb": coul})

    return {"scheme": scheme, "lengths": lengths, "gravity": random_gravity(rng, flags.get("gravity", "tilted")),
            "links": links, "payload": payload, "drives": drives}


def random_state(rng, flags):
    q = np.array([rng.uniform(-math.pi, math.pi), rng.uniform(-1.0, 1.0), rng.uniform(-math.pi, math.pi)])
    qd = rng.uniform(-2.0, 2.0, size=3)
    qdd = rng.uniform(-5.0, 5.0, size=3)
    tau_in = rng.uniform(-1.0, 1.0, size=3) * np.array([80.0, 300.0, 40.0])
    for j in flags.get("qd_zero", []):
        qd[j] = 0.0
    if flags.get("q_zero"):
        q[:] = 0.0
    if flags.get("static"):
        qdd[:] = 0.0
    return q, qd, qdd, tau_in


def case_flags(k):
    """Deterministic special cases by index within a scheme; the rest are fully random."""
    table = {
        0: {"nominal": True, "gravity": "default", "payload": "point"},
        1: {"gravity": "default"},
        2: {"payload": "massless"},
        3: {"qd_zero": [0]},
        4: {"qd_zero": [1], "gravity": "default"},
        5: {"qd_zero": [2], "payload": "massless"},
        6: {"qd_zero": [0, 1, 2], "static": True},
        7: {"qd_zero": [0, 2], "gravity": "any"},
        8: {"q_zero": True, "gravity": "default", "payload": "point"},
        9: {"gravity": "any"},
        10: {"nominal": True, "payload": "massless", "gravity": "default"},
        11: {"gravity": "any", "payload": "point"},
        17: {"gravity": "default"},
        23: {"gravity": "default", "qd_zero": [1]},
        29: {"gravity": "any"},
        35: {"payload": "massless", "qd_zero": [2]},
    }
    return table.get(k, {})


def describe(flags):
    parts = []
    if flags.get("nominal"):
        parts.append("paper-like uniform links (docs/model.md c_i, diagonal inertia)")
    if flags.get("payload") == "massless":
        parts.append("massless payload")
    if flags.get("payload") == "point":
        parts.append("point payload at O3")
    g = flags.get("gravity", "tilted")
    parts.append({"default": "default gravity", "any": "gravity in an arbitrary direction",
                  "tilted": "tilted gravity"}[g])
    if flags.get("qd_zero"):
        parts.append("qd exactly zero at joints %s" % ",".join(str(j + 1) for j in flags["qd_zero"]))
    if flags.get("q_zero"):
        parts.append("q = 0")
    if flags.get("static"):
        parts.append("qdd = 0")
    return "; ".join(parts)


# ----------------------------------------------------------------------------------------------
# One case
# ----------------------------------------------------------------------------------------------
def tolist(a):
    return [float(x) for x in np.asarray(a, dtype=float).ravel()]


def tomat(a):
    return [[float(x) for x in row] for row in np.asarray(a, dtype=float)]


def compute_case(md, q, qd, qdd, tau_in, label):
    scheme = md["scheme"]
    model = build_pinocchio_model(md)
    data = model.createData()
    gid = model.getFrameId("gripper")
    link_ids = [model.getFrameId("link%d" % (i + 1)) for i in range(3)]
    arm = np.array(model.armature)
    check("armature", arm, [d["rotor_inertia"] * d["gear_ratio"] ** 2 for d in md["drives"]], 1e-15, label)
    check("gravity", model.gravity.linear, md["gravity"], 0.0, label)

    # Kinematics
    pin.forwardKinematics(model, data, q, qd)
    pin.updateFramePlacements(model, data)
    frames = [data.oMf[f].homogeneous.copy() for f in link_ids]
    grip = data.oMf[gid].translation.copy()
    ref = model_md_frames(scheme, q, md["lengths"])
    for i in range(3):
        check("A_0%d" % (i + 1), frames[i], ref[i], TOL_KIN, label)
    check("gripper frame", data.oMf[gid].homogeneous, ref[2], TOL_KIN, label)
    check("gripper O3", grip, model_md_gripper(scheme, q, md["lengths"]), TOL_KIN, label)

    # Dynamics
    M = pin.crba(model, data, q)  # includes armature on the diagonal
    M = np.triu(M) + np.triu(M, 1).T
    M = 0.5 * (M + M.T)
    G = pin.computeGeneralizedGravity(model, data, q).copy()
    nle = pin.nonLinearEffects(model, data, q, qd).copy()
    Cqd = nle - G
    F = friction(md, qd)
    tau = pin.rnea(model, data, q, qd, qdd).copy() + F  # rnea already adds armature .* qdd
    qdd_fd = pin.aba(model, data, q, qd, tau_in - F).copy()  # aba includes armature
    T = pin.computeKineticEnergy(model, data, q, qd)  # includes 1/2 sum armature qd^2
    pin.forwardKinematics(model, data, q)
    V = pin.computePotentialEnergy(model, data)  # V = - sum m g0 . p_com (same sign as docs/model.md)
    J = pin.computeFrameJacobian(model, data, q, gid, pin.LOCAL_WORLD_ALIGNED).copy()  # [linear; angular]

    # Independent cross-checks against docs/model.md's definitions (numpy)
    M_np = numpy_M(md, q) + np.diag(arm)
    check("M", M, M_np, TOL_DYN, label)
    G_np, V_np = numpy_G_V(md, q)
    check("G", G, G_np, TOL_DYN, label)
    check("V", V, V_np, TOL_DYN, label)
    check("T", T, 0.5 * qd @ M_np @ qd, TOL_DYN, label)
    _, _, J_np = numpy_jacobians(md, q)
    check("jacobian", J, J_np, TOL_DYN, label)
    check("Cqd (Christoffel, finite differences)", Cqd, numpy_Cqd_fd(md, q, qd), TOL_FD, label)
    check("tau = M qdd + C qd + G + F", tau, M_np @ qdd + Cqd + G + F, TOL_DYN, label)
    check("forward dynamics", M_np @ qdd_fd + Cqd + G + F, tau_in, TOL_DYN, label)
    # Gripper Jacobian linear part = d(gripper O3)/dq (central differences)
    h = 1e-6
    Jfd = np.column_stack([(model_md_gripper(scheme, q + h * e, md["lengths"])
                            - model_md_gripper(scheme, q - h * e, md["lengths"])) / (2 * h) for e in np.eye(3)])
    check("jacobian linear vs d(O3)/dq", J[:3], Jfd, TOL_FD, label)

    return {
        "M": tomat(M), "G": tolist(G), "Cqd": tolist(Cqd), "tau": tolist(tau), "qdd_fd": tolist(qdd_fd),
        "frames": [tomat(A) for A in frames],
        "kinetic_energy": float(T), "potential_energy": float(V),
        "jacobian": tomat(J),
    }


def self_check_placements(rng):
    """Extra kinematic check over many random q and lengths, independent of the case list."""
    for scheme in (1, 2, 3):
        for _ in range(200):
            md = random_model(rng, scheme, {})
            model = build_pinocchio_model(md)
            data = model.createData()
            q = np.array([rng.uniform(-4, 4), rng.uniform(-2, 2), rng.uniform(-4, 4)])
            pin.framesForwardKinematics(model, data, q)
            ref = model_md_frames(scheme, q, md["lengths"])
            for i in range(3):
                check("A_0%d (sweep)" % (i + 1), data.oMf[model.getFrameId("link%d" % (i + 1))].homogeneous,
                      ref[i], TOL_KIN, "scheme %d sweep" % scheme)
            check("gripper O3 (sweep)", data.oMf[model.getFrameId("gripper")].translation,
                  model_md_gripper(scheme, q, md["lengths"]), TOL_KIN, "scheme %d sweep" % scheme)


# ----------------------------------------------------------------------------------------------
# Output
# ----------------------------------------------------------------------------------------------
CASE_KEYS = ["label", "model", "q", "qd", "qdd", "tau_in", "M", "G", "Cqd", "tau", "qdd_fd",
             "frames", "kinetic_energy", "potential_energy", "jacobian"]


def dump(doc, path):
    """One line per case key; numbers as Python float repr (shortest round-trip)."""
    def js(v):
        return json.dumps(v, separators=(",", ":"), allow_nan=False)

    lines = ["{"]
    for key in doc:
        if key == "cases":
            continue
        lines.append(" %s: %s," % (js(key), js(doc[key])))
    lines.append(' "cases": [')
    for n, case in enumerate(doc["cases"]):
        lines.append("  {")
        body = ["   %s: %s" % (js(k), js(case[k])) for k in CASE_KEYS]
        lines.append(",\n".join(body))
        lines.append("  }" + ("," if n + 1 < len(doc["cases"]) else ""))
    lines.append(" ]")
    lines.append("}")
    text = "\n".join(lines) + "\n"
    json.loads(text)  # well-formed
    with open(path, "w") as f:
        f.write(text)
    return len(text)


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--seed", type=int, default=DEFAULT_SEED)
    ap.add_argument("--per-scheme", type=int, default=DEFAULT_PER_SCHEME)
    ap.add_argument("--out", default=os.path.join(here, "..", "tests", "data", "pinocchio_reference.json"))
    args = ap.parse_args()

    rng = np.random.default_rng(args.seed)
    cases = []
    for scheme in (1, 2, 3):
        for k in range(args.per_scheme):
            flags = case_flags(k)
            md = random_model(rng, scheme, flags)
            q, qd, qdd, tau_in = random_state(rng, flags)
            label = "scheme %d case %d: %s" % (scheme, k, describe(flags))
            out = compute_case(md, q, qd, qdd, tau_in, label)
            case = {"label": label, "model": md, "q": tolist(q), "qd": tolist(qd), "qdd": tolist(qdd),
                    "tau_in": tolist(tau_in)}
            case.update(out)
            cases.append(case)
    self_check_placements(np.random.default_rng(args.seed + 1))

    doc = {
        "generator": "%s (pinocchio %s, numpy %s)" % (SCRIPT, pin.__version__, np.__version__),
        "seed": args.seed,
        "description": (
            "Reference values computed by Pinocchio for the models of docs/model.md. Per case: model (project "
            "model-file layout), q, qd, qdd, tau_in; M = M(q) + diag(I_rho n^2) (3x3, row-major); G = G(q); "
            "Cqd = C(q,qd) qd; tau = (M + diag(I_rho n^2)) qdd + C qd + G + F(qd) with exact sgn; "
            "qdd_fd = forward dynamics for joint-side tau_in (friction F(qd) included, exact sgn); "
            "frames = [A_01, A_02, A_03] (4x4, row-major); kinetic_energy includes 1/2 qd^T diag(I_rho n^2) qd; "
            "potential_energy = -sum m g0 . p_com; jacobian = 6x3 geometric Jacobian of the gripper O3 in "
            "base-frame axes (rows: linear velocity; angular velocity)."),
        "cases": cases,
    }
    out = os.path.normpath(args.out)
    os.makedirs(os.path.dirname(out), exist_ok=True)
    size = dump(doc, out)
    print("wrote %s: %d cases, %d bytes; all self-checks passed" % (out, len(cases), size))


if __name__ == "__main__":
    main()
