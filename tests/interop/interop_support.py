"""What the interop tests share: random models as model files, random states, running the rpr tool and rpr_values,
reading the exported files' extra data, Pinocchio's joint coordinates, relative differences, and a URDF's frames
changed at random (rotations, offsets along the axes) as another tool might write the same arm."""

import json
import os
import subprocess
import xml.etree.ElementTree as ET

import numpy as np

RPR = os.environ.get("RPR_EXE", "rpr")
RPR_VALUES = os.environ.get("RPR_VALUES_EXE", "rpr_values")
TOLERANCE = 1e-12
DRAKE = "{http://drake.mit.edu}"
RPR_NS = "{urn:rpr:model}"


def run(*args):
    """Runs a program; its stdout."""
    done = subprocess.run([str(a) for a in args], capture_output=True, text=True)
    assert done.returncode == 0, f"{args}: exit {done.returncode}\n{done.stderr}"
    return done.stdout


def rotation(rng):
    """A random rotation matrix."""
    q = rng.normal(size=4)
    w, x, y, z = q / np.linalg.norm(q)
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                     [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                     [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])


def body(rng, mass):
    """A body of the model file: a box of random sides, turned at random, its centre of mass off the frame's origin."""
    a, b, c = rng.uniform(0.03, 0.6, 3)
    R = rotation(rng)
    I = R @ np.diag(mass / 12 * np.array([b * b + c * c, a * a + c * c, a * a + b * b])) @ R.T
    I = 0.5 * (I + I.T)
    return {"mass": mass, "com": list(rng.uniform(-0.4, 0.4, 3)),
            "inertia": [I[0, 0], I[1, 1], I[2, 2], I[0, 1], I[0, 2], I[1, 2]]}


def random_model(rng, scheme):
    """A random valid model file: full tensors, offset centres of mass, a payload, tilted gravity, geared drives."""
    g = np.array([rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1) - 2])
    ratio = [100.0, 2000.0, 100.0]
    return {
        "scheme": scheme,
        "lengths": list(rng.uniform(0.2, 1.5, 3)),
        "gravity": list(9.81 * g / np.linalg.norm(g)),
        "links": [body(rng, rng.uniform(0.5, 20)) for _ in range(3)],
        "payload": body(rng, rng.uniform(0.1, 3)),
        "drives": [{"rotor_inertia": 1e-4 * rng.uniform(), "gear_ratio": rng.choice([-1, 1]) * r * rng.uniform(0.05, 1),
                    "viscous": 1e-4 * rng.uniform(), "coulomb": 0.05 * rng.uniform()} for r in ratio],
    }


def random_states(rng, count=40):
    """States q, qd, qdd and joint forces tau; no velocity is 0 (the exact friction sign jumps there)."""
    q = np.c_[rng.uniform(-np.pi, np.pi, count), rng.uniform(-1, 1, count), rng.uniform(-np.pi, np.pi, count)]
    qd = rng.uniform(0.05, 2, (count, 3)) * rng.choice([-1, 1], (count, 3))
    return {"q": q, "qd": qd, "qdd": rng.uniform(-5, 5, (count, 3)), "tau": rng.uniform(-50, 50, (count, 3))}


def write_json(path, data):
    path.write_text(json.dumps(data, default=lambda a: a.tolist()))
    return path


def rpr_values(model_path, states, work):
    """rpr's M, inverse and forward dynamics and link frames at the states, as numpy arrays."""
    out = json.loads(run(RPR_VALUES, model_path, write_json(work / "states.json", states)))
    return {k: np.array(v) for k, v in out.items() if k != "scheme"}


def relative(a, b):
    """max |a - b| / max |b|."""
    return np.abs(np.asarray(a) - np.asarray(b)).max() / np.abs(np.asarray(b)).max()


def model_drives(model):
    """Gear ratios, rotor inertias, viscous and Coulomb friction of a model file, as arrays."""
    d = model["drives"]
    return tuple(np.array([x[k] for x in d]) for k in ("gear_ratio", "rotor_inertia", "viscous", "coulomb"))


def urdf_extras(path):
    """What a URDF of rpr's export has beyond URDF's joints: <rpr:model>'s gravity (None without it), and the
    armature I_rho n^2 of each joint from its transmission (drake:rotor_inertia, drake:gear_ratio), by joint name."""
    root = ET.parse(path).getroot()
    model = root.find(f"{RPR_NS}model")
    gravity = None if model is None else np.array([float(x) for x in model.get("gravity").split()])
    armature = {}
    for t in root.findall("transmission"):
        actuator = t.find("actuator")
        n = float(actuator.find(f"{DRAKE}gear_ratio").get("value"))
        armature[t.find("joint").get("name")] = float(actuator.find(f"{DRAKE}rotor_inertia").get("value")) * n * n
    return gravity, armature


def pinocchio_configuration(model, q):
    """Pinocchio's configuration of joint coordinates q: (cos, sin) for a continuous joint, the coordinate else."""
    out = []
    for joint, qj in zip(model.joints[1:], q):
        out += [np.cos(qj), np.sin(qj)] if joint.nq == 2 else [qj]
    return np.array(out)


# ---- a URDF's frames changed as another tool might have them -------------------------------------------------------

def rpy_matrix(rpy):
    r, p, y = rpy
    Rx = np.array([[1, 0, 0], [0, np.cos(r), -np.sin(r)], [0, np.sin(r), np.cos(r)]])
    Ry = np.array([[np.cos(p), 0, np.sin(p)], [0, 1, 0], [-np.sin(p), 0, np.cos(p)]])
    Rz = np.array([[np.cos(y), -np.sin(y), 0], [np.sin(y), np.cos(y), 0], [0, 0, 1]])
    return Rz @ Ry @ Rx


def matrix_rpy(R):
    return np.array([np.arctan2(R[2, 1], R[2, 2]), np.arctan2(-R[2, 0], np.hypot(R[0, 0], R[1, 0])),
                     np.arctan2(R[1, 0], R[0, 0])])


def numbers(text):
    return np.array([float(x) for x in text.split()])


def text(v):
    return " ".join(repr(float(x)) for x in v)


def pose(element):
    """The homogeneous matrix of an element's <origin> (identity without one)."""
    T = np.eye(4)
    o = element.find("origin")
    if o is not None:
        T[:3, :3] = rpy_matrix(numbers(o.get("rpy", "0 0 0")))
        T[:3, 3] = numbers(o.get("xyz", "0 0 0"))
    return T


def set_pose(element, T):
    o = element.find("origin")
    if o is None:
        o = ET.SubElement(element, "origin")
    o.set("xyz", text(T[:3, 3]))
    o.set("rpy", text(matrix_rpy(T[:3, :3])))


def reframed_urdf(source, target, rng, keep_origin=("gripper",), prefix="arm_"):
    """The URDF of source with every link in another frame: a random rotation, and a random offset along the joint's
    axis for a link that a revolute joint moves (URDF's revolute axes pass through the joint frame's origin),
    anywhere for the others but the links in keep_origin; links and joints renamed with prefix; no <rpr:model> and
    no visuals.
    The robot is the same; its root frame is turned and moved, so gravity (0, 0, -9.81) in it is another direction
    for the arm."""
    tree = ET.parse(source)
    root = tree.getroot()
    joints = root.findall("joint")
    G = {}
    for link in root.findall("link"):
        g = np.eye(4)
        g[:3, :3] = rotation(rng)
        name = link.get("name")
        moved_by = [j for j in joints if j.find("child").get("link") == name]
        if moved_by and moved_by[0].get("type") in ("revolute", "continuous"):
            g[:3, 3] = rng.uniform(-0.5, 0.5) * numbers(moved_by[0].find("axis").get("xyz"))
        elif name not in keep_origin:
            g[:3, 3] = rng.uniform(-0.5, 0.5, 3)
        G[name] = g
        for visual in link.findall("visual"):
            link.remove(visual)
        inertial = link.find("inertial")
        if inertial is not None:
            set_pose(inertial, np.linalg.inv(g) @ pose(inertial))
    for j in joints:
        parent, child = j.find("parent").get("link"), j.find("child").get("link")
        set_pose(j, np.linalg.inv(G[parent]) @ pose(j) @ G[child])
        axis = j.find("axis")
        if axis is not None:
            axis.set("xyz", text(G[child][:3, :3].T @ numbers(axis.get("xyz"))))
    for model in root.findall(f"{RPR_NS}model"):
        root.remove(model)
    for element in root.iter():
        if element.tag in ("link", "joint") and element.get("name"):
            element.set("name", prefix + element.get("name"))
        if element.tag in ("parent", "child"):
            element.set("link", prefix + element.get("link"))
    tree.write(target)
    return G
