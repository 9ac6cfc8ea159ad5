#!/usr/bin/env python3
"""Independent symbolic derivation (sympy) of the R-P-R dynamics straight from docs/model.md.

For each scheme 1, 2, 3 the script
  * builds A_1, A_2, A_3 exactly as docs/model.md prints them and A_0i = A_1 ... A_i;
  * places link i's centre of mass at A_0i * c_i (general symbolic c_i) and differentiates it
    (v_ci = d/dt, by the chain rule in q, qd);
  * takes omega_i in frame i from the skew matrix R_0i^T dR_0i/dt;
  * T = sum m_i |v_ci|^2 / 2 + omega_i^T I_i omega_i / 2 with a general symmetric tensor
    I_i = [[Ixx,Ixy,Ixz],[Ixy,Iyy,Iyz],[Ixz,Iyz,Izz]] per link, plus a general rigid payload in frame 3;
  * V = - sum m g0 . p_com with a general gravity vector g0 = (gx, gy, gz);
  * M = Hessian of T in qd; C from Christoffel symbols; G = dV/dq; rotor terms I_rho_j n_j^2 on the diagonal.
It asserts dM/dt - 2C skew-symmetric and M qdd + C qd = d/dt dT/dqd - dT/dq (identities, no trig needed).

Options
  --check-omega      compare omega_i with the omega lists printed in the paper and the gripper O3 with
                     docs/model.md's closed form (also: paper's centre-of-mass vectors r_iu, r_0iu, v_0iu).
  --paper-case       the paper's uniform links (docs/model.md's c_i table, diagonal tensors diag(I_xi, I_yi, I_zi)
                     in frame-i axes, point payload m_p at O3, gravity (0, 0, -g)): print per scheme the
                     corrected equations of motion in the paper's form with simplified a_k, compare with the
                     paper's printed a_k and say which printed coefficient corresponds to which expression.
  --emit-json FILE   numeric reference values (paper case, fixed parameters) for a handful of states.

Run from the repository root:
    python3 tools/derive_symbolic.py --check-omega --paper-case --emit-json tests/data/paper_case.json
"""

import argparse
import json
import os
import sys
import time

import sympy as sp

SCRIPT = "tools/derive_symbolic.py"

# ----------------------------------------------------------------------------------------------
# symbols
# ----------------------------------------------------------------------------------------------
q1, q2, q3 = sp.symbols("q1 q2 q3", real=True)
qd1, qd2, qd3 = sp.symbols("qd1 qd2 qd3", real=True)
qdd1, qdd2, qdd3 = sp.symbols("qdd1 qdd2 qdd3", real=True)
Q = [q1, q2, q3]
QD = [qd1, qd2, qd3]
QDD = [qdd1, qdd2, qdd3]
l1, l2, l3 = sp.symbols("l1 l2 l3", positive=True)
m1, m2, m3, mp = sp.symbols("m1 m2 m3 m_p", positive=True)
g = sp.Symbol("g", positive=True)
gx, gy, gz = sp.symbols("gx gy gz", real=True)
Irho = sp.symbols("I_rho1 I_rho2 I_rho3", nonnegative=True)
nn = sp.symbols("n1 n2 n3", real=True)

# general centre of mass (frame i, relative to O_i) and inertia entries of link i
COM = [sp.Matrix(sp.symbols(f"c{i}x c{i}y c{i}z", real=True)) for i in (1, 2, 3)]
IENT = [sp.symbols(f"I{i}xx I{i}yy I{i}zz I{i}xy I{i}xz I{i}yz", real=True) for i in (1, 2, 3)]
# general payload, frame 3 relative to O3
COMP = sp.Matrix(sp.symbols("cpx cpy cpz", real=True))
IENTP = sp.symbols("Ipxx Ipyy Ipzz Ipxy Ipxz Ipyz", real=True)
MASSES = [m1, m2, m3]

# the paper's diagonal entries I_xi, I_yi, I_zi (frame-i axes)
Ix = sp.symbols("Ix1 Ix2 Ix3", positive=True)
Iy = sp.symbols("Iy1 Iy2 Iy3", positive=True)
Iz = sp.symbols("Iz1 Iz2 Iz3", positive=True)

s1, c1, s3, c3 = sp.sin(q1), sp.cos(q1), sp.sin(q3), sp.cos(q3)


def tensor(e):
    xx, yy, zz, xy, xz, yz = e
    return sp.Matrix([[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]])


# ----------------------------------------------------------------------------------------------
# docs/model.md, written out literally
# ----------------------------------------------------------------------------------------------
def hom(rows):
    return sp.Matrix(rows + [[0, 0, 0, 1]])


def model_A(scheme):
    if scheme == 1:
        A1 = hom([[c1, -s1, 0, 0], [s1, c1, 0, 0], [0, 0, 1, 0]])
        A2 = hom([[0, 0, 1, 0], [1, 0, 0, l2], [0, 1, 0, q2]])
        A3 = hom([[c3, 0, -s3, -l3 * s3], [s3, 0, c3, l3 * c3], [0, -1, 0, 0]])
    elif scheme == 2:
        A1 = hom([[c1, -s1, 0, 0], [s1, c1, 0, 0], [0, 0, 1, 0]])
        A2 = hom([[0, -1, 0, 0], [1, 0, 0, l2], [0, 0, 1, q2]])
        A3 = hom([[s3, 0, c3, l3 * c3], [-c3, 0, s3, l3 * s3], [0, -1, 0, 0]])
    elif scheme == 3:
        A1 = hom([[c1, 0, -s1, 0], [s1, 0, c1, 0], [0, -1, 0, l1]])
        A2 = hom([[0, 0, 1, 0], [-1, 0, 0, 0], [0, -1, 0, q2]])
        A3 = hom([[c3, 0, s3, l3 * s3], [s3, 0, -c3, -l3 * c3], [0, 1, 0, 0]])
    else:
        raise ValueError(scheme)
    return [A1, A2, A3]


def model_gripper(scheme):
    if scheme == 1:
        return sp.Matrix([(l3 * s3 - l2) * s1, (l2 - l3 * s3) * c1, q2 + l3 * c3])
    if scheme == 2:
        return sp.Matrix([-l2 * s1 - l3 * sp.sin(q1 + q3), l2 * c1 + l3 * sp.cos(q1 + q3), q2])
    return sp.Matrix([-(q2 + l3 * c3) * s1, (q2 + l3 * c3) * c1, l1 + l3 * s3])


# docs/model.md's table: the paper's uniform links as c_i in frame-i coordinates
PAPER_COM = {
    1: [(0, 0, l1 / 2), (-l2 / 2, 0, 0), (0, 0, -l3 / 2)],
    2: [(0, 0, l1 / 2), (-l2 / 2, 0, 0), (0, 0, -l3 / 2)],
    3: [(0, l1 / 2, 0), (0, 0, 0), (0, 0, -l3 / 2)],
}

# ----------------------------------------------------------------------------------------------
# the paper's printed formulas (Alekseeva 2019), transcribed literally
# ----------------------------------------------------------------------------------------------
h3 = l3 / 2
# angular velocities omega_i (frame i)
PAPER_OMEGA = {
    1: [(0, 0, qd1), (0, qd1, 0), (s3 * qd1, -qd3, c3 * qd1)],
    2: [(0, 0, qd1), (0, 0, qd1), (0, -(qd1 + qd3), 0)],
    3: [(0, -qd1, 0), (qd1, 0, 0), (c3 * qd1, qd3, s3 * qd1)],
}
# centre-of-mass positions r_0iu in the base frame (r_01u = r_1u)
PAPER_R0U = {
    1: [(0, 0, l1 / 2), (-l2 / 2 * s1, l2 / 2 * c1, q2),
        (-h3 * s1 * s3 - l2 * s1, -h3 * c1 * s3 + l2 * c1, h3 * c3 + q2)],
    2: [(0, 0, l1 / 2), (-l2 / 2 * s1, l2 / 2 * c1, q2),
        (-h3 * sp.cos(q1 + q3) - l2 * s1, -h3 * sp.sin(q1 + q3) + l2 * c1, q2)],
    3: [(0, 0, l1 / 2), (-q2 * s1, q2 * c1, l1),
        (-h3 * s1 * c3 - q2 * s1, -h3 * c1 * c3 + q2 * c1, h3 * s3)],
}
# centre-of-mass velocities v_0iu
PAPER_V0U = {
    1: [(0, 0, 0), (-l2 / 2 * c1 * qd1, -l2 / 2 * s1 * qd1, qd2),
        (-h3 * c1 * s3 * qd1 + h3 * s1 * c3 * qd3 - l2 * c1 * qd1,
         -h3 * s1 * s3 * qd1 - h3 * c1 * c3 * qd3 - l2 * s1 * qd1,
         -h3 * s3 * qd3 + qd2)],
    2: [(0, 0, 0), (-l2 / 2 * c1 * qd1, -l2 / 2 * s1 * qd1, qd2),
        (-h3 * sp.cos(q1 + q3) * (qd1 + qd3) - l2 * c1 * qd1,
         -h3 * sp.sin(q1 + q3) * (qd1 + qd3) - l2 * s1 * qd1, qd2)],
    3: [(0, 0, 0), (-qd2 * s1 - q2 * c1 * qd1, qd2 * c1 - q2 * s1 * qd1, 0),
        (-h3 * c1 * c3 * qd1 + h3 * s1 * s3 * qd3 - qd2 * s1 - q2 * c1 * qd1,
         h3 * s1 * c3 * qd1 + h3 * c1 * s3 * qd3 - qd2 * s1 - q2 * c1 * qd1,
         h3 * c3 * qd3)],
}
# the paper's r_iu: centre of mass of link i in frame i-1 coordinates, relative to O_{i-1}
PAPER_RIU = {
    1: [(0, 0, l1 / 2), (0, l2 / 2, q2), (-h3 * s3, h3 * c3, 0)],
    2: [(0, 0, l1 / 2), (0, l2 / 2, q2), (h3 * c3, h3 * s3, 0)],
    3: [(0, 0, l1 / 2), (0, 0, q2), (h3 * s3, -h3 * c3, 0)],
}
# the paper's scheme-1 A_3 (translation column differs from docs/model.md)
PAPER_A3_S1 = hom([[c3, 0, -s3, l3 * s3], [s3, 0, c3, l3 * c3], [0, -1, 0, 0]])

p3w, prw = m3 * g, mp * g  # the paper's weights p_3 and p_r (its p_c, p_e read as p_r)


PAPER_EPS_S1 = [(0, 0, qdd1), (0, qdd1, 0),
                (qdd1 * s3 + qd1 * qd3 * c3, -qdd3, qdd1 * c3 - qd1 * qd3 * s3)]
# alpha(0,2), alpha(0,3) of the printed A_02u, A_03u (scheme 1); in A_03u each printed row shows
# "-sin q1 cos q3 - cos q1", which are two entries (-sin q1 cos q3 | -cos q1)
PAPER_R02U_S1 = [[-s1, 0, c1], [c1, 0, s1], [0, 1, 0]]
PAPER_R03U_S1 = [[-s1 * c3, -c1, s1 * s3], [c1 * c3, -s1, -c1 * s3], [s3, 0, c3]]


def paper_coeffs(scheme):
    """Printed a_k of the paper (it has no payload inertia)."""
    if scheme == 1:
        return {
            "a1": Iz[0] + m2 * (l2 / 2) ** 2 + Iy[1] + Ix[2] * s3 ** 2 + Iz[2] * c3 ** 2
            - m3 * l2 * l3 * s3 + m3 * l2 ** 2 + m3 * (l3 / 2) ** 2 * s3 ** 2,
            "a2": m2 + m3,
            "a3": m3 * (l3 / 2) ** 2 + Iy[2],
            "a4": -l2 ** 2 * m3 * s3,
            "a5": -m3 * l2 * l3 * c3 + (Ix[2] - Iz[1] + m3 * (l3 / 2) ** 2) * sp.sin(2 * q3),
            "a6": -m3 * l3 * c3,
        }
    if scheme == 2:
        return {
            "a1": Iz[0] + m2 * (l2 / 4) ** 2 + Iz[1] + Iz[2] * s3 ** 2 + m3 * (l3 / 2) ** 2
            - m3 * l2 * l3 * c3 + m3 * l2 ** 2,
            "a2": m2 + m3,
            "a3": m3 * (l3 / 2) ** 2 + Iy[2],
            "a4": m3 * (l3 / 2) ** 2 - m3 * l2 * l3 * c3 + 2 * Iy[2],
            "a5": -m3 * l3 * l2 * s3,
        }
    return {
        "a1": Iy[0] + m2 * q2 ** 2 + Ix[1] + Iz[2] * s3 ** 2 + (m3 * (l3 / 2) ** 2 + Ix[2]) * c3 ** 2
        - l3 * s3 + m3 * q2 ** 2,
        "a2": m2 + m3,
        "a3": m3 * (l3 / 2) ** 2 + Iy[2],
        "a4": -m3 * l2 * l3 * s3,
        "a6": (2 * m2 + 2 * m3) * q2,
        "a7": -l3 * s3 + (Iz[2] - Ix[2] - m3 * (l3 / 2) ** 2) * sp.sin(2 * q3),
        "a8": -m3 * l3 * c3,
    }


def paper_printed_mcg(scheme, a):
    """M, C qd, G as printed (loads moved to the left-hand side: G = - (load on the right))."""
    z = sp.Integer(0)
    if scheme == 1:
        M = sp.Matrix([[a["a1"], z, z], [z, a["a2"], a["a4"] / 2], [z, a["a4"] / 2, a["a3"]]])
        Cqd = sp.Matrix([a["a5"] * qd1 * qd3, a["a6"] / 2 * qd3 ** 2, -a["a5"] / 2 * qd1 ** 2])
        G = sp.Matrix([z, z, -h3 * s3 * (p3w + 2 * prw)])
        drive_signs = (-1, 1, -1)
    elif scheme == 2:
        M = sp.Matrix([[a["a1"], z, a["a4"] / 2], [z, a["a2"], z], [a["a4"] / 2, z, a["a3"]]])
        Cqd = sp.Matrix([a["a5"] * qd1 * qd3 + a["a5"] / 2 * qd3 ** 2, z, -a["a5"] / 2 * qd1 ** 2])
        G = sp.Matrix([z, z, z])
        drive_signs = (-1, 1, 1)
    else:
        M = sp.Matrix([[a["a1"], z, z], [z, a["a2"], a["a4"] / 2], [z, a["a4"] / 2, a["a3"]]])
        Cqd = sp.Matrix([a["a6"] * qd1 * qd2 + a["a7"] * qd1 * qd3,
                         a["a8"] / 2 * qd3 ** 2 - a["a6"] / 2 * qd1 ** 2,
                         -a["a7"] / 2 * qd1 ** 2])
        G = sp.Matrix([z, z, h3 * c3 ** 2 * (p3w + 2 * prw)])
        drive_signs = (-1, 1, 1)
    return M, Cqd, G, drive_signs


# ----------------------------------------------------------------------------------------------
# helpers
# ----------------------------------------------------------------------------------------------
def ddt(e):
    """Total time derivative of an expression / matrix in q (chain rule)."""
    if isinstance(e, sp.MatrixBase):
        return e.applyfunc(ddt)
    return sum(sp.diff(e, Q[j]) * QD[j] + sp.diff(e, QD[j]) * QDD[j] for j in range(3))


def canon(e):
    """Canonical form: trig of single angles, sin(q)^2 -> 1 - cos(q)^2, expanded. Zero iff identically zero
    as a trigonometric polynomial in q1, q3."""
    e = sp.expand(sp.expand_trig(sp.expand(e)))
    for a in (q1, q3):
        e = e.subs(sp.sin(a) ** 2, 1 - sp.cos(a) ** 2)
    return sp.expand(e)


def is_zero(e):
    return canon(e) == 0


def nice(e, collect_syms=None):
    """Readable simplified form: collect in the physical parameters, simplify each coefficient."""
    e = canon(e)
    if e == 0:
        return sp.Integer(0)
    syms = collect_syms or []
    if not syms:
        return sp.trigsimp(sp.factor_terms(e))
    d = sp.collect(e, syms, evaluate=False)
    out = sp.Integer(0)
    for k, v in d.items():
        v = sp.trigsimp(v)
        v2 = sp.factor(v)
        if sp.count_ops(v2) < sp.count_ops(v):
            v = v2
        out += k * v
    return out


def plain(e):
    """Expanded canonical form (no trig rewriting into phase-shifted forms)."""
    return sp.factor_terms(canon(e))


def skew_vec(W):
    return sp.Matrix([W[2, 1], W[0, 2], W[1, 0]])


# ----------------------------------------------------------------------------------------------
# general derivation
# ----------------------------------------------------------------------------------------------
class Scheme:
    def __init__(self, scheme):
        self.scheme = scheme
        self.A = model_A(scheme)
        self.A0 = []
        acc = sp.eye(4)
        for Ai in self.A:
            acc = acc * Ai
            self.A0.append(acc.applyfunc(lambda x: sp.expand(x)))
        self.R0 = [A[:3, :3] for A in self.A0]
        self.O = [A[:3, 3] for A in self.A0]
        # angular velocity in frame i
        self.omega = []
        for R in self.R0:
            W = (R.T * ddt(R)).applyfunc(canon)
            assert (W + W.T).applyfunc(canon) == sp.zeros(3), "R^T dR/dt not skew"
            self.omega.append(skew_vec(W))

    def com_base(self, i, c):
        return (self.A0[i] * sp.Matrix([c[0], c[1], c[2], 1]))[:3, 0]

    def dynamics(self):
        """General M(q), C(q,qd), G(q) (links + general payload + general gravity)."""
        T = sp.Integer(0)
        V = sp.Integer(0)
        g0 = sp.Matrix([gx, gy, gz])
        bodies = [(MASSES[i], COM[i], tensor(IENT[i]), i) for i in range(3)]
        bodies.append((mp, COMP, tensor(IENTP), 2))
        for mass, c, I, i in bodies:
            p = self.com_base(i, c)
            v = ddt(p)
            w = self.omega[i]
            T += mass * (v.T * v)[0] / 2 + (w.T * I * w)[0] / 2
            V += -mass * (g0.T * p)[0]
        T = canon(T)
        self.T = T
        self.V = V
        M = sp.Matrix(3, 3, lambda a, b: canon(sp.diff(T, QD[a], QD[b])))
        self.M = M
        dM = [M.diff(qq).applyfunc(canon) for qq in Q]  # dM[i][k, j] = dM_kj/dq_i
        C = sp.zeros(3)
        for k in range(3):
            for j in range(3):
                C[k, j] = canon(sum((dM[i][k, j] + dM[j][k, i] - dM[k][i, j]) / 2 * QD[i] for i in range(3)))
        self.C = C
        self.G = sp.Matrix([canon(sp.diff(V, qq)) for qq in Q])
        # checks: dM/dt - 2C skew; Lagrange identity
        Md = sp.Matrix(3, 3, lambda a, b: sum(dM[i][a, b] * QD[i] for i in range(3)))
        N = Md - 2 * C
        assert (N + N.T).applyfunc(canon) == sp.zeros(3), "dM/dt - 2C not skew-symmetric"
        qddv = sp.Matrix(QDD)
        qdv = sp.Matrix(QD)
        lag = sp.Matrix([ddt(sp.diff(T, QD[j])) - sp.diff(T, Q[j]) for j in range(3)])
        assert (lag - M * qddv - C * qdv).applyfunc(canon) == sp.zeros(3, 1), "Lagrange identity fails"
        return M, C, self.G


def paper_subs(scheme):
    """Substitution general -> the paper's uniform case (payload: point mass m_p at O3, g0 = (0,0,-g))."""
    d = {gx: 0, gy: 0, gz: -g}
    for i in range(3):
        for k in range(3):
            d[COM[i][k]] = PAPER_COM[scheme][i][k]
        xx, yy, zz, xy, xz, yz = IENT[i]
        d.update({xx: Ix[i], yy: Iy[i], zz: Iz[i], xy: 0, xz: 0, yz: 0})
    for k in range(3):
        d[COMP[k]] = 0
    for e in IENTP:
        d[e] = 0
    return d


# coefficient extraction in the paper's form
def quad_coeffs(e):
    """{monomial in qd: coefficient} of a quadratic form in qd."""
    e = canon(e)
    if e == 0:
        return {}
    P = sp.Poly(e, *QD)
    out = {}
    for mon, coef in P.terms():
        key = sp.Mul(*[v ** k for v, k in zip(QD, mon)])
        out[key] = coef
    return out


def corrected_coeffs(scheme, M, Cqd):
    """Corrected a_k read off M and C qd in the paper's structure, plus checks of that structure."""
    cq = [quad_coeffs(Cqd[k]) for k in range(3)]
    a = {}
    a["a1"], a["a2"], a["a3"] = M[0, 0], M[1, 1], M[2, 2]
    if scheme == 1:
        a["a4"] = 2 * M[1, 2]
        a["a5"] = cq[0].get(qd1 * qd3, 0)
        a["a6"] = 2 * cq[1].get(qd3 ** 2, 0)
        expect_M = sp.Matrix([[a["a1"], 0, 0], [0, a["a2"], a["a4"] / 2], [0, a["a4"] / 2, a["a3"]]])
        expect_C = sp.Matrix([a["a5"] * qd1 * qd3, a["a6"] / 2 * qd3 ** 2, -a["a5"] / 2 * qd1 ** 2])
    elif scheme == 2:
        a["a4"] = 2 * M[0, 2]
        a["a5"] = cq[0].get(qd1 * qd3, 0)
        expect_M = sp.Matrix([[a["a1"], 0, a["a4"] / 2], [0, a["a2"], 0], [a["a4"] / 2, 0, a["a3"]]])
        expect_C = sp.Matrix([a["a5"] * qd1 * qd3 + a["a5"] / 2 * qd3 ** 2, 0, -a["a5"] / 2 * qd1 ** 2])
    else:
        a["a4"] = 2 * M[1, 2]
        a["a6"] = cq[0].get(qd1 * qd2, 0)
        a["a7"] = cq[0].get(qd1 * qd3, 0)
        a["a8"] = 2 * cq[1].get(qd3 ** 2, 0)
        expect_M = sp.Matrix([[a["a1"], 0, 0], [0, a["a2"], a["a4"] / 2], [0, a["a4"] / 2, a["a3"]]])
        expect_C = sp.Matrix([a["a6"] * qd1 * qd2 + a["a7"] * qd1 * qd3,
                              a["a8"] / 2 * qd3 ** 2 - a["a6"] / 2 * qd1 ** 2,
                              -a["a7"] / 2 * qd1 ** 2])
    struct_ok = ((M - expect_M).applyfunc(canon) == sp.zeros(3)
                 and (Cqd - expect_C).applyfunc(canon) == sp.zeros(3, 1))
    return a, struct_ok


PARAM_SYMS = list(Ix) + list(Iy) + list(Iz) + [m1, m2, m3, mp, g]


def fmt(e):
    return sp.sstr(e)


# ----------------------------------------------------------------------------------------------
# --check-omega
# ----------------------------------------------------------------------------------------------
def check_omega(schemes):
    print("=" * 100)
    print("CHECK: angular velocities omega_i (frame i), gripper O3, and the paper's printed kinematics")
    print("=" * 100)
    all_ok = True
    for s in (1, 2, 3):
        S = schemes[s]
        print(f"\nScheme {s}")
        for i in range(3):
            w = S.omega[i]
            pw = sp.Matrix(PAPER_OMEGA[s][i])
            ok = (w - pw).applyfunc(canon) == sp.zeros(3, 1)
            all_ok &= ok
            print(f"  omega_{i+1} (docs/model.md frames) = {fmt(list(w.applyfunc(sp.trigsimp)))}"
                  f"   paper: {fmt(list(pw))}   {'EQUAL' if ok else 'DIFFERENT'}")
        O3 = S.O[2]
        ok = (O3 - model_gripper(s)).applyfunc(canon) == sp.zeros(3, 1)
        all_ok &= ok
        print(f"  gripper O3 = A_03 [0,0,0,1] = {fmt(list(O3.applyfunc(sp.trigsimp)))}"
              f"   docs/model.md formula: {'EQUAL' if ok else 'DIFFERENT'}")
        # O3 lies on z3 from O2 at distance l3 (frame 3 at the gripper, z3 along link 3)
        ok = (O3 - S.O[1] - l3 * S.R0[2][:, 2]).applyfunc(canon) == sp.zeros(3, 1)
        all_ok &= ok
        print(f"  O3 = O2 + l3 z3 (z3 along link 3): {'yes' if ok else 'NO'}")
        # centre-of-mass positions with docs/model.md's c_i table vs the paper's printed r_0iu / r_iu / v_0iu
        for i in range(3):
            p = S.com_base(i, PAPER_COM[s][i])
            pr = sp.Matrix(PAPER_R0U[s][i])
            okp = (p - pr).applyfunc(canon) == sp.zeros(3, 1)
            # r_iu read as: centre of mass of link i in frame i-1 coordinates relative to O_{i-1}
            if i == 0:
                riu = p
            else:
                riu = S.R0[i - 1].T * (p - S.O[i - 1])
            okr = (riu - sp.Matrix(PAPER_RIU[s][i])).applyfunc(canon) == sp.zeros(3, 1)
            v = ddt(p)
            okv = (v - sp.Matrix(PAPER_V0U[s][i])).applyfunc(canon) == sp.zeros(3, 1)
            line = (f"  link {i+1}: c_{i+1} = {fmt(PAPER_COM[s][i])}: r_0{i+1}u = {fmt(list(p.applyfunc(sp.trigsimp)))}\n"
                    f"          paper r_{i+1}u (frame {i}) {'EQUAL' if okr else 'DIFFERENT'};"
                    f" paper r_0{i+1}u {'EQUAL' if okp else 'DIFFERENT'};"
                    f" paper v_0{i+1}u {'EQUAL' if okv else 'DIFFERENT'}")
            print(line)
            if not okp:
                print(f"          printed r_0{i+1}u = {fmt(list(pr))}")
                print(f"          correct - printed = {fmt(list((p - pr).applyfunc(plain)))}")
            if not okv:
                print(f"          v_0{i+1}u (d/dt of r_0{i+1}u) = {fmt(list(v.applyfunc(plain)))}")
                print(f"          printed v_0{i+1}u = {fmt(list(PAPER_V0U[s][i]))}")
                print(f"          correct - printed = {fmt(list((v - sp.Matrix(PAPER_V0U[s][i])).applyfunc(plain)))}")
                dpr = ddt(pr)
                okd = (dpr - sp.Matrix(PAPER_V0U[s][i])).applyfunc(canon) == sp.zeros(3, 1)
                print(f"          printed v_0{i+1}u is the time derivative of the printed r_0{i+1}u: {okd}")
        # angular accelerations epsilon_i = d omega_i / dt (frame-i components)
        eps = [ddt(w).applyfunc(plain) for w in S.omega]
        print(f"  epsilon_i = d omega_i/dt: {[fmt(list(e)) for e in eps]}")
        if s == 1:
            ok = (eps[2] - sp.Matrix(PAPER_EPS_S1[2])).applyfunc(canon) == sp.zeros(3, 1) and all(
                (eps[i] - sp.Matrix(PAPER_EPS_S1[i])).applyfunc(canon) == sp.zeros(3, 1) for i in range(2))
            print(f"  paper's epsilon_1..3 (scheme 1): {'EQUAL' if ok else 'DIFFERENT'}")
            R03p = sp.Matrix(PAPER_R03U_S1)
            ok = (R03p - S.R0[2]).applyfunc(canon) == sp.zeros(3)
            print(f"  paper's alpha(0,3) of A_03u (scheme 1, row entries as printed): {'EQUAL' if ok else 'DIFFERENT'}")
            R02p = sp.Matrix(PAPER_R02U_S1)
            ok = (R02p - S.R0[1]).applyfunc(canon) == sp.zeros(3)
            print(f"  paper's alpha(0,2) of A_02u (scheme 1): {'EQUAL' if ok else 'DIFFERENT'}")
        # the paper's component formulas for omega (Makarov), as printed and corrected
        for i in range(3):
            R = S.R0[i]
            Rd = ddt(R)
            wx = sum(R[k, 2] * Rd[k, 1] for k in range(3))
            wy_corr = sum(R[k, 0] * Rd[k, 2] for k in range(3))
            wy_print = R[0, 0] * Rd[2, 0] + R[1, 0] * Rd[1, 2] + R[2, 0] * Rd[2, 2]
            wz = sum(R[k, 1] * Rd[k, 0] for k in range(3))
            okc = (sp.Matrix([wx, wy_corr, wz]) - S.omega[i]).applyfunc(canon) == sp.zeros(3, 1)
            okp = canon(wy_print - S.omega[i][1]) == 0
            print(f"  omega_{i+1}: component formulas with a11*da13+a21*da23+a31*da33 for omega_y reproduce it: {okc};"
                  f" printed a11*da31+a21*da23+a31*da33 gives omega_y = {fmt(plain(wy_print))}"
                  f" ({'same' if okp else 'WRONG'})")
        if s == 1:
            # the paper's own A3 for scheme 1 has +l3*sin(q3) in its translation
            A03p = (S.A[0] * S.A[1] * PAPER_A3_S1)
            rot_ok = (A03p[:3, :3] - S.R0[2]).applyfunc(canon) == sp.zeros(3)
            print(f"  paper's printed scheme-1 A_3: rotation equals docs/model.md: {rot_ok}; its gripper would be "
                  f"{fmt(list(A03p[:3, 3].applyfunc(sp.trigsimp)))} (not on z3: "
                  f"{fmt(list((A03p[:3,3]-S.O[1]-l3*S.R0[2][:,2]).applyfunc(sp.trigsimp)))} off)")
    print(f"\nomega_i of all schemes equal the paper's lists and O3 equals docs/model.md's formula: {all_ok}")
    return all_ok


# ----------------------------------------------------------------------------------------------
# --paper-case
# ----------------------------------------------------------------------------------------------
def paper_case(schemes, verbose=True):
    res = {}
    for s in (1, 2, 3):
        S = schemes[s]
        d = paper_subs(s)
        M = S.M.subs(d).applyfunc(canon)
        C = S.C.subs(d).applyfunc(canon)
        G = S.G.subs(d).applyfunc(canon)
        Cqd = (C * sp.Matrix(QD)).applyfunc(canon)
        a, struct_ok = corrected_coeffs(s, M, Cqd)
        a_nice = {k: nice(v, PARAM_SYMS) for k, v in a.items()}
        a0 = {k: nice(v.subs(mp, 0), PARAM_SYMS) for k, v in a.items()}
        pa = paper_coeffs(s)
        res[s] = dict(M=M, C=C, Cqd=Cqd, G=G, a=a, a_nice=a_nice, a_nopayload=a0, paper=pa, struct_ok=struct_ok)
        if not verbose:
            continue
        print("\n" + "=" * 100)
        print(f"PAPER CASE, scheme {s}: uniform links (docs/model.md c_i), diag(I_xi, I_yi, I_zi) in frame-i axes,")
        print("point payload m_p at O3, gravity (0, 0, -g). Equations  (M + diag(I_rho n^2)) qdd + C qd + G = n M_D - F")
        print("=" * 100)
        print("M(q) entries:")
        for i in range(3):
            for j in range(i, 3):
                print(f"  M[{i}][{j}] = {fmt(nice(M[i, j], PARAM_SYMS))}")
        print("C(q,qd) qd grouped by velocity products:")
        for k in range(3):
            cq = quad_coeffs(Cqd[k])
            parts = [f"({fmt(nice(v, PARAM_SYMS))})*{fmt(mon)}" for mon, v in cq.items()]
            print(f"  (C qd)[{k}] = " + (" + ".join(parts) if parts else "0"))
        print("G(q) = dV/dq:")
        for k in range(3):
            print(f"  G[{k}] = {fmt(nice(G[k], [g]))}")
        print(f"structure of the paper's equations reproduced exactly by M, C qd: {struct_ok}")
        print("corrected equations in the paper's form (a_k below):")
        for line in paper_form_lines(s, G):
            print("  " + line)
        print("corrected coefficients (with payload m_p; set m_p = 0 for the paper's payload-free inertia):")
        for k in a:
            print(f"  {k} = {fmt(a_nice[k])}")
        print("the same in the paper's style (checked below): a_k = links part + payload part")
        for k, (lk, pk) in CORRECTED_A[s].items():
            print(f"  {k} = {lk}  +  [{pk}]")
        print("comparison with the printed coefficients (m_p = 0, i.e. links only):")
        for k in a:
            diff = nice(a0[k] - pa[k], PARAM_SYMS)
            status = "agrees" if diff == 0 else "DIFFERS"
            print(f"  {k}: printed {fmt(pa[k])}")
            print(f"      corrected {fmt(a0[k])}   -> {status}" + ("" if diff == 0 else f"; corrected - printed = {fmt(diff)}"))
        pM, pC, pG, signs = paper_printed_mcg(s, pa)
        dG = (G - pG).applyfunc(lambda x: nice(x, [g]))
        print(f"  printed G (load moved to left): {fmt(list(pG))}; corrected - printed = {fmt(list(dG))}")
        print(f"  printed drive terms: {['%+d*n%d*(M%dD+M%dC)' % (sg, j+1, j+1, j+1) for j, sg in enumerate(signs)]}"
              f"; docs/model.md: +n_j*M_jD on the right, friction F_j on the left")
    return res


def paper_form_lines(s, G):
    Gs = [fmt(nice(G[k], [g])) for k in range(3)]
    lines = _paper_form_lines(s, Gs)
    return [ln.replace(" + 0 + ", " + ").replace(" + (0) + ", " + ") for ln in lines]


def _paper_form_lines(s, Gs):
    if s == 1:
        return [f"(I_rho1*n1**2 + a1)*qdd1 + a5*qd1*qd3 + {Gs[0]} + F1 = n1*M1D",
                f"(I_rho2*n2**2 + a2)*qdd2 + a4/2*qdd3 + a6/2*qd3**2 + {Gs[1]} + F2 = n2*M2D",
                f"(I_rho3*n3**2 + a3)*qdd3 + a4/2*qdd2 - a5/2*qd1**2 + ({Gs[2]}) + F3 = n3*M3D"]
    if s == 2:
        return [f"(I_rho1*n1**2 + a1)*qdd1 + a4/2*qdd3 + a5*qd1*qd3 + a5/2*qd3**2 + {Gs[0]} + F1 = n1*M1D",
                f"(I_rho2*n2**2 + a2)*qdd2 + {Gs[1]} + F2 = n2*M2D",
                f"(I_rho3*n3**2 + a3)*qdd3 + a4/2*qdd1 - a5/2*qd1**2 + {Gs[2]} + F3 = n3*M3D"]
    return [f"(I_rho1*n1**2 + a1)*qdd1 + a6*qd1*qd2 + a7*qd1*qd3 + {Gs[0]} + F1 = n1*M1D",
            f"(I_rho2*n2**2 + a2)*qdd2 + a4/2*qdd3 + a8/2*qd3**2 - a6/2*qd1**2 + {Gs[1]} + F2 = n2*M2D",
            f"(I_rho3*n3**2 + a3)*qdd3 + a4/2*qdd2 - a7/2*qd1**2 + ({Gs[2]}) + F3 = n3*M3D"]


# ----------------------------------------------------------------------------------------------
# errata of docs/errata.md, machine-checked: each check is
#   (quantity, index, printed, corrected, payload)
# quantity: M, Cqd, G (paper case), com / v_com (link centres of mass, base frame), A0 (A_0i entries),
# omega (omega_i in frame i). 'corrected' must equal this derivation (links only, m_p = 0, unless payload
# is True); 'printed' must differ from it. Entries with 'delta' give corrected - printed due to this entry
# alone (for coefficients printed with several errors).
# ----------------------------------------------------------------------------------------------
ERRATA = [
    ("E1", 1, [("A0", (0, 0, 1), "-sin(q1)*cos(q1)", "-sin(q1)", False)]),
    ("E2", 1, [("omega", (1, 1), "qd1*cos(q1)**2", "qd1", False),
               ("omega", (2, 1), "qd1*sin(q1)*sin(q3)*cos(q1)*cos(q3) - qd3*sin(q1)*cos(q3)**2"
                                 " - qd3*cos(q1)**2*cos(q3)**2 + qd3*cos(q3)**2 - qd3", "-qd3", False)]),
    ("E3", 1, [("com", (1,), "[-l2*sin(q1) + q2*cos(q1), l2*cos(q1) + q2*sin(q1), l2/2 + q2]",
                "[-l2/2*sin(q1), l2/2*cos(q1), q2]", False)]),
    ("E4", 1, [("G", (2,), "g*l3*(m3/2 + m_p)*sin(q3)", "-g*l3*(m3/2 + m_p)*sin(q3)", True)]),
    ("E6", 1, [("gripper", None, "[-(l2 + l3*sin(q3))*sin(q1), (l2 + l3*sin(q3))*cos(q1), q2 + l3*cos(q3)]",
                "[(l3*sin(q3) - l2)*sin(q1), (l2 - l3*sin(q3))*cos(q1), q2 + l3*cos(q3)]", False)]),
    ("E7", 1, [("com", (2,), "[-l3/2*sin(q1)*sin(q3) - l2*sin(q1), -l3/2*cos(q1)*sin(q3) + l2*cos(q1), l3/2*cos(q3) + q2]",
                "[l3/2*sin(q1)*sin(q3) - l2*sin(q1), -l3/2*cos(q1)*sin(q3) + l2*cos(q1), l3/2*cos(q3) + q2]", False)]),
    ("E8", 1, [("v_com", (2,),
                "[-l3/2*cos(q1)*sin(q3)*qd1 + l3/2*sin(q1)*cos(q3)*qd3 - l2*cos(q1)*qd1,"
                " -l3/2*sin(q1)*sin(q3)*qd1 - l3/2*cos(q1)*cos(q3)*qd3 - l2*sin(q1)*qd1, -l3/2*sin(q3)*qd3 + qd2]",
                "[l3/2*cos(q1)*sin(q3)*qd1 + l3/2*sin(q1)*cos(q3)*qd3 - l2*cos(q1)*qd1,"
                " l3/2*sin(q1)*sin(q3)*qd1 - l3/2*cos(q1)*cos(q3)*qd3 - l2*sin(q1)*qd1, -l3/2*sin(q3)*qd3 + qd2]", False)]),
    ("E9", 1, [("M", (1, 2), "-l2**2*m3*sin(q3)/2", "-m3*l3*sin(q3)/2", False),
               ("M", (2, 1), "-l2**2*m3*sin(q3)/2", "-m3*l3*sin(q3)/2", False)]),
    ("E10", 1, [("Cqd", (0,), "(-m3*l2*l3*cos(q3) + (Ix3 - Iz2 + m3*(l3/2)**2)*sin(2*q3))*qd1*qd3",
                 "(-m3*l2*l3*cos(q3) + (Ix3 - Iz3 + m3*(l3/2)**2)*sin(2*q3))*qd1*qd3", False),
                ("Cqd", (2,), "-(-m3*l2*l3*cos(q3) + (Ix3 - Iz2 + m3*(l3/2)**2)*sin(2*q3))/2*qd1**2",
                 "-(-m3*l2*l3*cos(q3) + (Ix3 - Iz3 + m3*(l3/2)**2)*sin(2*q3))/2*qd1**2", False)]),
    ("E11", 1, [("G", (1,), "0", "g*(m2 + m3 + m_p)", True)]),
    ("E13", 1, [("M", (0, 0), "Iz1 + m2*(l2/2)**2 + Iy2 + Ix3*sin(q3)**2 + Iz3*cos(q3)**2 - m3*l2*l3*sin(q3) + m3*l2**2 + m3*(l3/2)**2*sin(q3)**2",
                 "Iz1 + m2*(l2/2)**2 + Iy2 + Ix3*sin(q3)**2 + Iz3*cos(q3)**2 - m3*l2*l3*sin(q3) + m3*l2**2 + m3*(l3/2)**2*sin(q3)**2 + m_p*(l2 - l3*sin(q3))**2", True),
                ("M", (1, 1), "m2 + m3", "m2 + m3 + m_p", True),
                ("M", (2, 2), "m3*(l3/2)**2 + Iy3", "m3*(l3/2)**2 + Iy3 + m_p*l3**2", True),
                ("M", (1, 2), "-m3*l3*sin(q3)/2", "-m3*l3*sin(q3)/2 - m_p*l3*sin(q3)", True),
                ("Cqd", (0,), "(-m3*l2*l3*cos(q3) + (Ix3 - Iz3 + m3*(l3/2)**2)*sin(2*q3))*qd1*qd3",
                 "(-m3*l2*l3*cos(q3) + (Ix3 - Iz3 + m3*(l3/2)**2)*sin(2*q3) - 2*m_p*l2*l3*cos(q3) + m_p*l3**2*sin(2*q3))*qd1*qd3", True),
                ("Cqd", (1,), "-m3*l3*cos(q3)/2*qd3**2", "-(m3*l3/2 + m_p*l3)*cos(q3)*qd3**2", True),
                ("Cqd", (2,), "-(-m3*l2*l3*cos(q3) + (Ix3 - Iz3 + m3*(l3/2)**2)*sin(2*q3))/2*qd1**2",
                 "-(-m3*l2*l3*cos(q3) + (Ix3 - Iz3 + m3*(l3/2)**2)*sin(2*q3) - 2*m_p*l2*l3*cos(q3) + m_p*l3**2*sin(2*q3))/2*qd1**2", True)]),
    ("E14", 2, [("com", (2,), "[-l3/2*cos(q1 + q3) - l2*sin(q1), -l3/2*sin(q1 + q3) + l2*cos(q1), q2]",
                 "[-l3/2*sin(q1 + q3) - l2*sin(q1), l3/2*cos(q1 + q3) + l2*cos(q1), q2]", False)]),
    ("E15", 2, [("M", (0, 0), PAPER_A1_S2 := "Iz1 + m2*(l2/4)**2 + Iz2 + Iz3*sin(q3)**2 + m3*(l3/2)**2 - m3*l2*l3*cos(q3) + m3*l2**2",
                 "Iz1 + m2*(l2/2)**2 + Iz2 + Iy3 + m3*(l3/2)**2 + m3*l2*l3*cos(q3) + m3*l2**2", False)],
     "3*m2*l2**2/16"),
    ("E16", 2, [("M", (0, 0), PAPER_A1_S2, "Iz1 + m2*(l2/2)**2 + Iz2 + Iy3 + m3*(l3/2)**2 + m3*l2*l3*cos(q3) + m3*l2**2", False)],
     "Iy3 - Iz3*sin(q3)**2"),
    ("E17", 2, [("M", (0, 0), PAPER_A1_S2, "Iz1 + m2*(l2/2)**2 + Iz2 + Iy3 + m3*(l3/2)**2 + m3*l2*l3*cos(q3) + m3*l2**2", False)],
     "2*m3*l2*l3*cos(q3)"),
    ("E18", 2, [("M", (0, 2), PAPER_A4H_S2 := "(m3*(l3/2)**2 - m3*l2*l3*cos(q3) + 2*Iy3)/2",
                 "(2*m3*(l3/2)**2 + m3*l2*l3*cos(q3) + 2*Iy3)/2", False)],
     "m3*(l3/2)**2/2"),
    ("E19", 2, [("M", (0, 2), PAPER_A4H_S2, "(2*m3*(l3/2)**2 + m3*l2*l3*cos(q3) + 2*Iy3)/2", False)],
     "m3*l2*l3*cos(q3)"),
    ("E20", 2, [("G", (1,), "0", "g*(m2 + m3 + m_p)", True)]),
    ("E21", 2, [("M", (0, 0), "Iz1 + m2*(l2/2)**2 + Iz2 + Iy3 + m3*(l3/2)**2 + m3*l2*l3*cos(q3) + m3*l2**2",
                 "Iz1 + m2*(l2/2)**2 + Iz2 + Iy3 + m3*(l3/2)**2 + m3*l2*l3*cos(q3) + m3*l2**2 + m_p*(l2**2 + l3**2 + 2*l2*l3*cos(q3))", True),
                ("M", (1, 1), "m2 + m3", "m2 + m3 + m_p", True),
                ("M", (2, 2), "m3*(l3/2)**2 + Iy3", "m3*(l3/2)**2 + Iy3 + m_p*l3**2", True),
                ("M", (0, 2), "m3*(l3/2)**2 + m3*l2*l3*cos(q3)/2 + Iy3",
                 "m3*(l3/2)**2 + m3*l2*l3*cos(q3)/2 + Iy3 + m_p*(l3**2 + l2*l3*cos(q3))", True),
                ("Cqd", (0,), "-m3*l2*l3*sin(q3)*(qd1*qd3 + qd3**2/2)", "-(m3 + 2*m_p)*l2*l3*sin(q3)*(qd1*qd3 + qd3**2/2)", True),
                ("Cqd", (2,), "m3*l2*l3*sin(q3)/2*qd1**2", "(m3 + 2*m_p)*l2*l3*sin(q3)/2*qd1**2", True)]),
    ("E22", 3, [("com", (2,), PAPER_R03_S3 := "[-l3/2*sin(q1)*cos(q3) - q2*sin(q1), -l3/2*cos(q1)*cos(q3) + q2*cos(q1), l3/2*sin(q3)]",
                 "[-l3/2*sin(q1)*cos(q3) - q2*sin(q1), l3/2*cos(q1)*cos(q3) + q2*cos(q1), l1 + l3/2*sin(q3)]", False)],
     "[0, l3*cos(q1)*cos(q3), 0]"),
    ("E23", 3, [("com", (2,), PAPER_R03_S3,
                 "[-l3/2*sin(q1)*cos(q3) - q2*sin(q1), l3/2*cos(q1)*cos(q3) + q2*cos(q1), l1 + l3/2*sin(q3)]", False)],
     "[0, 0, l1]"),
    ("E24", 3, [("v_com", (2,), PAPER_V03_S3 := "[-l3/2*cos(q1)*cos(q3)*qd1 + l3/2*sin(q1)*sin(q3)*qd3 - qd2*sin(q1) - q2*cos(q1)*qd1,"
                 " l3/2*sin(q1)*cos(q3)*qd1 + l3/2*cos(q1)*sin(q3)*qd3 - qd2*sin(q1) - q2*cos(q1)*qd1, l3/2*cos(q3)*qd3]",
                 V03_S3 := "[-l3/2*cos(q1)*cos(q3)*qd1 + l3/2*sin(q1)*sin(q3)*qd3 - qd2*sin(q1) - q2*cos(q1)*qd1,"
                 " -l3/2*sin(q1)*cos(q3)*qd1 - l3/2*cos(q1)*sin(q3)*qd3 + qd2*cos(q1) - q2*sin(q1)*qd1, l3/2*cos(q3)*qd3]", False)],
     "[0, -l3*sin(q1)*cos(q3)*qd1 - l3*cos(q1)*sin(q3)*qd3, 0]"),
    ("E25", 3, [("v_com", (2,), PAPER_V03_S3, V03_S3, False)],
     "[0, qd2*cos(q1) - q2*sin(q1)*qd1 + qd2*sin(q1) + q2*cos(q1)*qd1, 0]"),
    ("E26", 3, [("M", (0, 0), "Iy1 + m2*q2**2 + Ix2 + Iz3*sin(q3)**2 + (m3*(l3/2)**2 + Ix3)*cos(q3)**2 - l3*sin(q3) + m3*q2**2",
                 "Iy1 + m2*q2**2 + Ix2 + Iz3*sin(q3)**2 + (m3*(l3/2)**2 + Ix3)*cos(q3)**2 + m3*l3*q2*cos(q3) + m3*q2**2", False)]),
    ("E27", 3, [("M", (1, 2), "-m3*l2*l3*sin(q3)/2", "-m3*l3*sin(q3)/2", False),
                ("M", (2, 1), "-m3*l2*l3*sin(q3)/2", "-m3*l3*sin(q3)/2", False)]),
    ("E28", 3, [("Cqd", (0,), "(2*m2 + 2*m3)*q2*qd1*qd2 + (-m3*l3*q2*sin(q3) + (Iz3 - Ix3 - m3*(l3/2)**2)*sin(2*q3))*qd1*qd3",
                 "((2*m2 + 2*m3)*q2 + m3*l3*cos(q3))*qd1*qd2 + (-m3*l3*q2*sin(q3) + (Iz3 - Ix3 - m3*(l3/2)**2)*sin(2*q3))*qd1*qd3", False),
                ("Cqd", (1,), "-m3*l3*cos(q3)/2*qd3**2 - (2*m2 + 2*m3)*q2/2*qd1**2",
                 "-m3*l3*cos(q3)/2*qd3**2 - ((2*m2 + 2*m3)*q2 + m3*l3*cos(q3))/2*qd1**2", False)]),
    ("E29", 3, [("Cqd", (0,), "((2*m2 + 2*m3)*q2 + m3*l3*cos(q3))*qd1*qd2 + (-l3*sin(q3) + (Iz3 - Ix3 - m3*(l3/2)**2)*sin(2*q3))*qd1*qd3",
                 "((2*m2 + 2*m3)*q2 + m3*l3*cos(q3))*qd1*qd2 + (-m3*l3*q2*sin(q3) + (Iz3 - Ix3 - m3*(l3/2)**2)*sin(2*q3))*qd1*qd3", False),
                ("Cqd", (2,), "-(-l3*sin(q3) + (Iz3 - Ix3 - m3*(l3/2)**2)*sin(2*q3))/2*qd1**2",
                 "-(-m3*l3*q2*sin(q3) + (Iz3 - Ix3 - m3*(l3/2)**2)*sin(2*q3))/2*qd1**2", False)]),
    ("E30", 3, [("G", (2,), "l3/2*cos(q3)**2*(m3*g + 2*m_p*g)", "l3/2*cos(q3)*(m3*g + 2*m_p*g)", True)]),
    ("E31", 3, [("M", (0, 0), "Iy1 + m2*q2**2 + Ix2 + Iz3*sin(q3)**2 + (m3*(l3/2)**2 + Ix3)*cos(q3)**2 + m3*l3*q2*cos(q3) + m3*q2**2",
                 "Iy1 + m2*q2**2 + Ix2 + Iz3*sin(q3)**2 + (m3*(l3/2)**2 + Ix3)*cos(q3)**2 + m3*l3*q2*cos(q3) + m3*q2**2 + m_p*(q2 + l3*cos(q3))**2", True),
                ("M", (1, 1), "m2 + m3", "m2 + m3 + m_p", True),
                ("M", (2, 2), "m3*(l3/2)**2 + Iy3", "m3*(l3/2)**2 + Iy3 + m_p*l3**2", True),
                ("M", (1, 2), "-m3*l3*sin(q3)/2", "-m3*l3*sin(q3)/2 - m_p*l3*sin(q3)", True),
                ("Cqd", (0,), "((2*m2 + 2*m3)*q2 + m3*l3*cos(q3))*qd1*qd2 + (-m3*l3*q2*sin(q3) + (Iz3 - Ix3 - m3*(l3/2)**2)*sin(2*q3))*qd1*qd3",
                 "((2*m2 + 2*m3)*q2 + m3*l3*cos(q3) + 2*m_p*(q2 + l3*cos(q3)))*qd1*qd2"
                 " + (-m3*l3*q2*sin(q3) + (Iz3 - Ix3 - m3*(l3/2)**2)*sin(2*q3) - 2*m_p*l3*sin(q3)*(q2 + l3*cos(q3)))*qd1*qd3", True),
                ("Cqd", (1,), "-m3*l3*cos(q3)/2*qd3**2 - ((2*m2 + 2*m3)*q2 + m3*l3*cos(q3))/2*qd1**2",
                 "-(m3*l3/2 + m_p*l3)*cos(q3)*qd3**2 - ((2*m2 + 2*m3)*q2 + m3*l3*cos(q3) + 2*m_p*(q2 + l3*cos(q3)))/2*qd1**2", True),
                ("Cqd", (2,), "-(-m3*l3*q2*sin(q3) + (Iz3 - Ix3 - m3*(l3/2)**2)*sin(2*q3))/2*qd1**2",
                 "-(-m3*l3*q2*sin(q3) + (Iz3 - Ix3 - m3*(l3/2)**2)*sin(2*q3) - 2*m_p*l3*sin(q3)*(q2 + l3*cos(q3)))/2*qd1**2", True)]),
]

# corrected a_k in the paper's style (links only) and the payload additions (point mass m_p at O3)
CORRECTED_A = {
    1: {"a1": ("Iz1 + m2*(l2/2)**2 + Iy2 + Ix3*sin(q3)**2 + Iz3*cos(q3)**2 - m3*l2*l3*sin(q3) + m3*l2**2 + m3*(l3/2)**2*sin(q3)**2",
               "m_p*(l2 - l3*sin(q3))**2"),
        "a2": ("m2 + m3", "m_p"),
        "a3": ("m3*(l3/2)**2 + Iy3", "m_p*l3**2"),
        "a4": ("-m3*l3*sin(q3)", "-2*m_p*l3*sin(q3)"),
        "a5": ("-m3*l2*l3*cos(q3) + (Ix3 - Iz3 + m3*(l3/2)**2)*sin(2*q3)", "-2*m_p*l2*l3*cos(q3) + m_p*l3**2*sin(2*q3)"),
        "a6": ("-m3*l3*cos(q3)", "-2*m_p*l3*cos(q3)")},
    2: {"a1": ("Iz1 + m2*(l2/2)**2 + Iz2 + Iy3 + m3*(l3/2)**2 + m3*l2*l3*cos(q3) + m3*l2**2",
               "m_p*(l2**2 + l3**2 + 2*l2*l3*cos(q3))"),
        "a2": ("m2 + m3", "m_p"),
        "a3": ("m3*(l3/2)**2 + Iy3", "m_p*l3**2"),
        "a4": ("2*m3*(l3/2)**2 + m3*l2*l3*cos(q3) + 2*Iy3", "2*m_p*(l3**2 + l2*l3*cos(q3))"),
        "a5": ("-m3*l3*l2*sin(q3)", "-2*m_p*l2*l3*sin(q3)")},
    3: {"a1": ("Iy1 + m2*q2**2 + Ix2 + Iz3*sin(q3)**2 + (m3*(l3/2)**2 + Ix3)*cos(q3)**2 + m3*l3*q2*cos(q3) + m3*q2**2",
               "m_p*(q2 + l3*cos(q3))**2"),
        "a2": ("m2 + m3", "m_p"),
        "a3": ("m3*(l3/2)**2 + Iy3", "m_p*l3**2"),
        "a4": ("-m3*l3*sin(q3)", "-2*m_p*l3*sin(q3)"),
        "a6": ("(2*m2 + 2*m3)*q2 + m3*l3*cos(q3)", "2*m_p*(q2 + l3*cos(q3))"),
        "a7": ("-m3*l3*q2*sin(q3) + (Iz3 - Ix3 - m3*(l3/2)**2)*sin(2*q3)",
               "-2*m_p*l3*q2*sin(q3) - m_p*l3**2*sin(2*q3)"),
        "a8": ("-m3*l3*cos(q3)", "-2*m_p*l3*cos(q3)")},
}

_LOC = {str(x): x for x in [q1, q2, q3, qd1, qd2, qd3, l1, l2, l3, m1, m2, m3, mp, g] + list(Ix) + list(Iy) + list(Iz)}


def P(e):
    return sp.sympify(e, locals=_LOC)


def check_errata(schemes, pres):
    print("\n" + "=" * 100)
    print("ERRATA (docs/errata.md): code-ready printed / corrected expressions checked against this derivation")
    print("=" * 100)
    all_ok = True
    for s in (1, 2, 3):
        for k, (lk, pk) in CORRECTED_A[s].items():
            a = pres[s]["a"][k]
            ok0 = is_zero(a.subs(mp, 0) - P(lk))
            ok1 = is_zero(a - P(lk) - P(pk))
            all_ok &= ok0 and ok1
            print(f"  scheme {s} corrected {k} (paper style, links only / payload addition) matches: {ok0 and ok1}")
    for entry in ERRATA:
        eid, s, checks = entry[0], entry[1], entry[2]
        delta = entry[3] if len(entry) > 3 else None
        S = schemes[s]
        R = pres[s]
        res = []
        for quantity, idx, printed, corrected, payload in checks:
            if quantity in ("M", "Cqd", "G"):
                mat = {"M": R["M"], "Cqd": R["Cqd"], "G": R["G"]}[quantity]
                ref = mat[idx] if len(idx) == 2 else mat[idx[0]]
            elif quantity == "com":
                ref = S.com_base(idx[0], PAPER_COM[s][idx[0]])
            elif quantity == "v_com":
                ref = ddt(S.com_base(idx[0], PAPER_COM[s][idx[0]]))
            elif quantity == "gripper":
                ref = S.O[2]
            elif quantity == "A0":
                ref = S.A0[idx[0]][idx[1], idx[2]]
            elif quantity == "omega":
                ref = S.omega[idx[0]][idx[1]]
            else:
                raise ValueError(quantity)
            if not payload and not isinstance(ref, sp.MatrixBase):
                ref = ref.subs(mp, 0)
            cor = P(corrected)
            cor = sp.Matrix(cor) if isinstance(cor, (list, tuple)) else cor
            if isinstance(ref, sp.MatrixBase):
                ok_c = (ref - cor).applyfunc(canon) == sp.zeros(3, 1)
            else:
                ok_c = is_zero(ref - cor)
            ok_p = True
            if printed is not None:
                pr = P(printed)
                pr = sp.Matrix(pr) if isinstance(pr, (list, tuple)) else pr
                if isinstance(ref, sp.MatrixBase):
                    ok_p = (ref - pr).applyfunc(canon) != sp.zeros(3, 1)
                else:
                    ok_p = not is_zero(ref - pr)
                if delta is not None:
                    d = P(delta)
                    d = sp.Matrix(d) if isinstance(d, (list, tuple)) else d
                    # the delta is part of corrected - printed; the other entries sharing this quantity give the rest
                    ok_p = ok_p and (d != 0)
            res.append(ok_c and ok_p)
            all_ok &= ok_c and ok_p
        print(f"  {eid} (scheme {s}): corrected = derivation and printed differs: {all(res)}")
    # the deltas of entries sharing one printed quantity add up to corrected - printed
    groups = {}
    for entry in ERRATA:
        if len(entry) > 3:
            q_, idx, printed, corrected, _ = entry[2][0]
            groups.setdefault((entry[1], q_, idx, printed, corrected), []).append((entry[0], entry[3]))
    for (s, q_, idx, printed, corrected), items in groups.items():
        cp = P(corrected)
        pp = P(printed)
        parts = [(sp.Matrix(P(d)) if isinstance(P(d), (list, tuple)) else P(d)) for _, d in items]
        tot = parts[0]
        for x in parts[1:]:
            tot = tot + x
        diff = (sp.Matrix(cp) - sp.Matrix(pp)) if isinstance(cp, (list, tuple)) else cp - pp
        if isinstance(diff, sp.MatrixBase):
            ok = (diff - tot).applyfunc(canon) == sp.zeros(3, 1)
        else:
            ok = is_zero(diff - tot)
        all_ok &= ok
        print(f"  scheme {s} {q_}{list(idx)}: deltas of {[e for e, _ in items]} add up to corrected - printed: {ok}")
    print(f"all errata checks pass: {all_ok}")
    return all_ok


# ----------------------------------------------------------------------------------------------
# --emit-json
# ----------------------------------------------------------------------------------------------
NUM = {
    "g": 9.81,
    "l": [0.8, 0.6, 0.4],
    "m": [12.0, 6.0, 3.0],
    # (I_xi, I_yi, I_zi): diagonal entries of link i's tensor about its centre of mass, frame-i axes
    "I": [[0.30, 0.25, 0.12], [0.03, 0.19, 0.17], [0.045, 0.040, 0.008]],
    "m_p": 1.5,
    "rotor_inertia": [2.0e-4, 1.5e-5, 1.0e-4],
    "gear_ratio": [80.0, 1200.0, -50.0],
    "viscous": [1.0e-3, 2.0e-4, 5.0e-4],
    "coulomb": [0.05, 0.02, 0.03],
}
STATES = [
    ([0.3, 0.5, 0.7], [0.4, -0.2, 0.9], [1.1, -0.6, 0.5]),
    ([-1.2, 1.1, -0.4], [-0.7, 0.3, -0.5], [-0.3, 0.8, 1.4]),
    ([2.5, 0.25, 2.0], [1.3, 0.6, -1.1], [0.2, -1.5, -0.9]),
    ([0.0, 0.8, 0.0], [0.0, 0.5, 0.0], [0.5, 0.0, -0.5]),
    ([-2.9, 0.35, -1.3], [-1.5, -0.9, 1.7], [0.0, 0.4, -0.2]),
]
G0_TILTED = [1.2, -0.7, -9.65]


def num_subs(mp_value):
    d = {g: NUM["g"], l1: NUM["l"][0], l2: NUM["l"][1], l3: NUM["l"][2],
         m1: NUM["m"][0], m2: NUM["m"][1], m3: NUM["m"][2], mp: mp_value}
    for i in range(3):
        d[Ix[i]], d[Iy[i]], d[Iz[i]] = NUM["I"][i]
    return d


def to_float(e, d):
    v = sp.N(sp.sympify(e).subs(d), 30)
    return float(v)


def sgn(x):
    return (x > 0) - (x < 0)


def emit_json(schemes, pres, path):
    t0 = time.time()
    dnum = num_subs(NUM["m_p"])
    dnum0 = num_subs(0.0)
    out = {
        "generator": f"{SCRIPT} (sympy {sp.__version__})",
        "description": (
            "The paper's uniform case (Alekseeva 2019) under docs/model.md, derived symbolically by "
            f"{SCRIPT} from docs/model.md's A_i with general c_i, I_i, payload and g0, then specialised: "
            "c_i from docs/model.md's table, link tensors diag(Ix_i, Iy_i, Iz_i) in frame-i axes, point payload m_p at O3 "
            "(com 0, inertia 0), gravity (0, 0, -g). Per state: M_q = M(q) (links + payload, no rotor); "
            "M = M(q) + diag(I_rho n^2) (3x3 row-major, as in pinocchio_reference.json); Cqd = C(q,qd) qd (Christoffel); "
            "G = dV/dq; F = n^2 b qd + |n| tau_c sgn(qd) (sgn 0 = 0); tau = M qdd + Cqd + G + F (joint side, "
            "tau_j = n_j M_jD); tau_no_friction = tau - F; "
            "gripper = O3; com = link centres of mass in the base frame; v_com their velocities; omega = omega_i in "
            "frame i; coefficients = the paper's a_k (corrected, with payload) at the state; "
            "coefficients_no_payload = the corrected a_k with m_p = 0 (the paper's inertia omits the payload); "
            "coefficients_printed = the paper's printed a_k evaluated literally (no payload inertia). "
            "links_only: M_q, Cqd, G with m_p = 0 (compare with the printed forms). "
            "G_tilted: G with gravity g0_tilted (general direction). "
            "printed_literal: the paper's printed M, C qd (a_k as printed, no payload) and its load term moved to the "
            "left (G_with_payload_weight, p_3 = m3 g, p_c = p_e = p_r = m_p g). "
            "errata (per state): docs/errata.md entries of this scheme, printed and corrected values of the quantity "
            "named (M[i][j], Cqd[i], G[i], com[i] / v_com[i] = link i+1 centre of mass / velocity in the base frame, "
            "gripper, A0[i][r][c] = entry (r, c) of A_0,i+1, omega[i][k]); evaluated with the m_p given in the record "
            "(0 = links only). Per scheme, errata lists the same entries as sympy-syntax expressions."),
        "parameters": {
            "g": NUM["g"], "l": NUM["l"], "m": NUM["m"],
            "I_xyz": NUM["I"], "m_p": NUM["m_p"],
            "rotor_inertia": NUM["rotor_inertia"], "gear_ratio": NUM["gear_ratio"],
            "viscous": NUM["viscous"], "coulomb": NUM["coulomb"], "g0_tilted": G0_TILTED,
        },
        "coefficient_structure": {
            "1": ["M[0][0]=a1", "M[1][1]=a2", "M[2][2]=a3", "M[1][2]=M[2][1]=a4/2", "M[0][1]=M[0][2]=0",
                  "Cqd[0]=a5*qd1*qd3", "Cqd[1]=a6/2*qd3^2", "Cqd[2]=-a5/2*qd1^2"],
            "2": ["M[0][0]=a1", "M[1][1]=a2", "M[2][2]=a3", "M[0][2]=M[2][0]=a4/2", "M[0][1]=M[1][2]=0",
                  "Cqd[0]=a5*qd1*qd3+a5/2*qd3^2", "Cqd[1]=0", "Cqd[2]=-a5/2*qd1^2"],
            "3": ["M[0][0]=a1", "M[1][1]=a2", "M[2][2]=a3", "M[1][2]=M[2][1]=a4/2", "M[0][1]=M[0][2]=0",
                  "Cqd[0]=a6*qd1*qd2+a7*qd1*qd3", "Cqd[1]=a8/2*qd3^2-a6/2*qd1^2", "Cqd[2]=-a7/2*qd1^2"],
        },
        "schemes": [],
    }
    g0t = sp.Matrix(G0_TILTED)
    for s in (1, 2, 3):
        S = schemes[s]
        R = pres[s]
        coms = PAPER_COM[s]
        model = {
            "scheme": s, "lengths": NUM["l"], "gravity": [0.0, 0.0, -NUM["g"]],
            "links": [{"mass": NUM["m"][i], "com": [to_float(x, dnum) for x in coms[i]],
                       "inertia": [NUM["I"][i][0], NUM["I"][i][1], NUM["I"][i][2], 0.0, 0.0, 0.0]}
                      for i in range(3)],
            "payload": {"mass": NUM["m_p"], "com": [0.0, 0.0, 0.0], "inertia": [0.0] * 6},
            "drives": [{"rotor_inertia": NUM["rotor_inertia"][j], "gear_ratio": NUM["gear_ratio"][j],
                        "viscous": NUM["viscous"][j], "coulomb": NUM["coulomb"][j]} for j in range(3)],
        }
        # general path (independent of the simplified forms): general M/C/G with numbers substituted
        dgen = dict(paper_subs(s))
        dgen = {k: sp.sympify(v).subs(dnum) for k, v in dgen.items()}
        dgen.update(dnum)
        dgen_t = dict(dgen)
        dgen_t.update({gx: G0_TILTED[0], gy: G0_TILTED[1], gz: G0_TILTED[2]})
        states = []
        for qv, qdv, qddv in STATES:
            dst = {Q[j]: qv[j] for j in range(3)}
            dst.update({QD[j]: qdv[j] for j in range(3)})
            dst.update({QDD[j]: qddv[j] for j in range(3)})
            dall = dict(dnum)
            dall.update(dst)
            dall0 = dict(dnum0)
            dall0.update(dst)
            Mq = [[to_float(R["M"][i, j], dall) for j in range(3)] for i in range(3)]
            Cqd = [to_float(R["Cqd"][k], dall) for k in range(3)]
            G = [to_float(R["G"][k], dall) for k in range(3)]
            # cross-check against the general (unsimplified, general-parameter) derivation
            dg = dict(dgen)
            dg.update(dst)
            Mg = [[to_float(S.M[i, j], dg) for j in range(3)] for i in range(3)]
            Cg = [to_float((S.C * sp.Matrix(QD))[k], dg) for k in range(3)]
            Gg = [to_float(S.G[k], dg) for k in range(3)]
            for a_, b_ in zip(sum(Mq, []) + Cqd + G, sum(Mg, []) + Cg + Gg):
                assert abs(a_ - b_) <= 1e-12 * (1 + abs(a_)), (s, qv, a_, b_)
            dgt = dict(dgen_t)
            dgt.update(dst)
            Gt = [to_float(S.G[k], dgt) for k in range(3)]
            rot = [NUM["rotor_inertia"][j] * NUM["gear_ratio"][j] ** 2 for j in range(3)]
            Mt = [[Mq[i][j] + (rot[i] if i == j else 0.0) for j in range(3)] for i in range(3)]
            F = [NUM["gear_ratio"][j] ** 2 * NUM["viscous"][j] * qdv[j]
                 + abs(NUM["gear_ratio"][j]) * NUM["coulomb"][j] * sgn(qdv[j]) for j in range(3)]
            tau_nf = [sum(Mt[k][j] * qddv[j] for j in range(3)) + Cqd[k] + G[k] for k in range(3)]
            tau = [tau_nf[k] + F[k] for k in range(3)]
            # kinematics
            gripper = [to_float(x, dall) for x in S.O[2]]
            com_b = [[to_float(x, dall) for x in S.com_base(i, coms[i])] for i in range(3)]
            v_b = [[to_float(x, dall) for x in ddt(S.com_base(i, coms[i]))] for i in range(3)]
            om = [[to_float(x, dall) for x in S.omega[i]] for i in range(3)]
            coeff = {k: to_float(v, dall) for k, v in R["a"].items()}
            coeff0 = {k: to_float(v, dall0) for k, v in R["a"].items()}
            coeffp = {k: to_float(v, dall0) for k, v in R["paper"].items()}
            links_only = {
                "M_q": [[to_float(R["M"][i, j], dall0) for j in range(3)] for i in range(3)],
                "Cqd": [to_float(R["Cqd"][k], dall0) for k in range(3)],
                "G": [to_float(R["G"][k], dall0) for k in range(3)],
            }
            pM, pC, pG, _ = paper_printed_mcg(s, R["paper"])
            printed = {
                "M_q": [[to_float(pM[i, j], dall0) for j in range(3)] for i in range(3)],
                "Cqd": [to_float(pC[k], dall0) for k in range(3)],
                "G_with_payload_weight": [to_float(pG[k], dall) for k in range(3)],
            }
            # errata of docs/errata.md evaluated at this state (m_p = 0 unless the entry involves the payload)
            errata_vals = {}
            for entry in ERRATA:
                if entry[1] != s:
                    continue
                recs = []
                for quantity, idx, printed_e, corrected_e, payload in entry[2]:
                    dd = dall if payload else dall0
                    rec = {"quantity": quantity, "index": list(idx) if idx is not None else [],
                           "m_p": NUM["m_p"] if payload else 0.0}
                    for key, ex in (("printed", printed_e), ("corrected", corrected_e)):
                        if ex is None:
                            continue
                        v = P(ex)
                        rec[key] = ([to_float(x, dd) for x in v] if isinstance(v, (list, tuple)) else to_float(v, dd))
                    recs.append(rec)
                errata_vals[entry[0]] = recs
            states.append({
                "q": qv, "qd": qdv, "qdd": qddv,
                "M_q": Mq, "M": Mt, "Cqd": Cqd, "G": G, "F": F, "tau": tau, "tau_no_friction": tau_nf,
                "G_tilted": Gt,
                "gripper": gripper, "com": com_b, "v_com": v_b, "omega": om,
                "coefficients": coeff, "coefficients_no_payload": coeff0, "coefficients_printed": coeffp,
                "links_only": links_only, "printed_literal": printed,
                "errata": errata_vals,
            })
        out["schemes"].append({
            "scheme": s,
            "model": model,
            "coefficient_formulas": {k: fmt(v) for k, v in R["a_nice"].items()},
            "coefficient_formulas_printed": {k: fmt(v) for k, v in R["paper"].items()},
            "coefficient_formulas_paper_style": {k: {"links": v[0], "payload_addition": v[1]}
                                                 for k, v in CORRECTED_A[s].items()},
            "errata": [{"id": e[0], "checks": [{"quantity": c[0], "index": list(c[1]) if c[1] is not None else [],
                                                 "printed": c[2], "corrected": c[3], "uses_payload": c[4]}
                                                for c in e[2]],
                        **({"delta_this_entry": e[3]} if len(e) > 3 else {})}
                       for e in ERRATA if e[1] == s],
            "G_formula": [fmt(nice(R["G"][k], [g])) for k in range(3)],
            "states": states,
        })
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    with open(path, "w") as f:
        json.dump(out, f, indent=1)
        f.write("\n")
    print(f"\nwrote {path} ({len(STATES)} states per scheme; {time.time() - t0:.1f} s)")


# ----------------------------------------------------------------------------------------------
def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--check-omega", action="store_true")
    ap.add_argument("--paper-case", action="store_true")
    ap.add_argument("--emit-json", metavar="FILE")
    ap.add_argument("--print-general", action="store_true", help="print the general M, C qd, G (long)")
    args = ap.parse_args(argv)
    t0 = time.time()
    schemes = {s: Scheme(s) for s in (1, 2, 3)}
    for s in (1, 2, 3):
        schemes[s].dynamics()
    print(f"general derivation (general c_i, I_i, payload, g0) done for schemes 1-3 in {time.time() - t0:.1f} s; "
          "dM/dt - 2C skew-symmetric and Lagrange identity verified")
    if args.print_general:
        for s in (1, 2, 3):
            S = schemes[s]
            print(f"\nScheme {s} general:")
            for i in range(3):
                for j in range(i, 3):
                    print(f"  M[{i}][{j}] = {fmt(S.M[i, j])}")
            for k in range(3):
                print(f"  G[{k}] = {fmt(S.G[k])}")
    ok = True
    if args.check_omega:
        ok &= check_omega(schemes)
    pres = None
    if args.paper_case or args.emit_json:
        pres = paper_case(schemes, verbose=args.paper_case)
        ok &= all(pres[s]["struct_ok"] for s in (1, 2, 3))
        if args.paper_case:
            ok &= check_errata(schemes, pres)
    if args.emit_json:
        emit_json(schemes, pres, args.emit_json)
    print(f"\ntotal {time.time() - t0:.1f} s")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
