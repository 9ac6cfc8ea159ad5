#!/usr/bin/env python3
"""Draws the three schemes at one pose: the links and the frames 0-3, for docs/model.md.

    python3 tools/draw_frames.py                                  # writes docs/img/frames.png
    python3 tools/draw_frames.py --q 0.5,0.3,0.6 --lengths 0.8,0.5,0.35 -o frames.png

The frames are the products A_0i = A_1 ... A_i of the matrices A_1, A_2, A_3 of docs/model.md ("Frames"), typed in
below as that page prints them; the links are drawn between the frame origins (column, arm or slide, end link). One
PNG with a panel per scheme, axes as arrows: x red, y green, z blue. Needs numpy and matplotlib
(pip install matplotlib); the build and the tests never need this script.
"""
import argparse

import numpy as np


def transforms(scheme, q, lengths):
    """A_1, A_2, A_3 of docs/model.md for `scheme` (4x4 numpy arrays), exactly as printed there."""
    q1, q2, q3 = q
    l1, l2, l3 = lengths
    c1, s1, c3, s3 = np.cos(q1), np.sin(q1), np.cos(q3), np.sin(q3)
    if scheme == 1:
        a1 = [[c1, -s1, 0, 0], [s1, c1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]
        a2 = [[0, 0, 1, 0], [1, 0, 0, l2], [0, 1, 0, q2], [0, 0, 0, 1]]
        a3 = [[c3, 0, -s3, -l3 * s3], [s3, 0, c3, l3 * c3], [0, -1, 0, 0], [0, 0, 0, 1]]
    elif scheme == 2:
        a1 = [[c1, -s1, 0, 0], [s1, c1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]
        a2 = [[0, -1, 0, 0], [1, 0, 0, l2], [0, 0, 1, q2], [0, 0, 0, 1]]
        a3 = [[s3, 0, c3, l3 * c3], [-c3, 0, s3, l3 * s3], [0, -1, 0, 0], [0, 0, 0, 1]]
    else:
        a1 = [[c1, 0, -s1, 0], [s1, 0, c1, 0], [0, -1, 0, l1], [0, 0, 0, 1]]
        a2 = [[0, 0, 1, 0], [-1, 0, 0, 0], [0, -1, 0, q2], [0, 0, 0, 1]]
        a3 = [[c3, 0, s3, l3 * s3], [s3, 0, -c3, -l3 * c3], [0, 1, 0, 0], [0, 0, 0, 1]]
    return [np.array(a, dtype=float) for a in (a1, a2, a3)]


def gripper(scheme, q, lengths):
    """The closed-form gripper point O3 of docs/model.md, to check the product of the A_i against."""
    q1, q2, q3 = q
    l1, l2, l3 = lengths
    s1, c1, s3, c3 = np.sin(q1), np.cos(q1), np.sin(q3), np.cos(q3)
    if scheme == 1:
        return np.array([(l3 * s3 - l2) * s1, (l2 - l3 * s3) * c1, q2 + l3 * c3])
    if scheme == 2:
        return np.array([-l2 * s1 - l3 * np.sin(q1 + q3), l2 * c1 + l3 * np.cos(q1 + q3), q2])
    return np.array([-(q2 + l3 * c3) * s1, (q2 + l3 * c3) * c1, l1 + l3 * s3])


def frames(scheme, q, lengths):
    """[A_00 = I, A_01, A_02, A_03]."""
    out = [np.eye(4)]
    for a in transforms(scheme, q, lengths):
        out.append(out[-1] @ a)
    return out


TITLES = {
    1: "Scheme 1: vertical slide,\npitching end link",
    2: "Scheme 2: vertical slide,\nhorizontal elbow",
    3: "Scheme 3: column, horizontal slide,\npitching end link",
}
AXIS_COLOURS = ("tab:red", "tab:green", "tab:blue")
LINK_COLOURS = ("0.72", "burlywood", "0.35")
LINK_WIDTHS = (8, 6, 4)


def links(scheme, f, lengths):
    """The links as segments in the base frame, link 1 first: [2x3 arrays]."""
    l1 = lengths[0]
    o1, o2, o3 = f[1][:3, 3], f[2][:3, 3], f[3][:3, 3]
    if scheme in (1, 2):
        # The column (link 1) turns about z0; its height l1 moves no frame. The arm (link 2) runs from the column
        # axis at the carriage's height q2 to O2; link 3 from O2 to the gripper O3.
        carriage = np.array([0.0, 0.0, o2[2]])
        return [np.array([[0, 0, 0], [0, 0, max(l1, o2[2])]]), np.array([carriage, o2]), np.array([o2, o3])]
    # Scheme 3: the column (link 1) up to O1, the slide (link 2) from the column top to joint 3 at O2, link 3.
    return [np.array([[0, 0, 0], o1]), np.array([o1, o2]), np.array([o2, o3])]


def draw(ax, scheme, q, lengths, arrow):
    """One panel; returns the points drawn (for the axis limits)."""
    f = frames(scheme, q, lengths)
    o3 = f[3][:3, 3]
    err = np.max(np.abs(o3 - gripper(scheme, q, lengths)))
    if err > 1e-12:
        raise SystemExit(f"scheme {scheme}: A_01 A_02 A_03 do not give the closed-form gripper (off by {err:g})")
    drawn = []
    for pts, colour, width in zip(links(scheme, f, lengths), LINK_COLOURS, LINK_WIDTHS):
        ax.plot(pts[:, 0], pts[:, 1], pts[:, 2], color=colour, linewidth=width, solid_capstyle="round", alpha=0.75)
        drawn.extend(pts)
    # Frame 0's arrows are drawn shorter, so that frame 1 shows where it shares their origin (schemes 1, 2).
    seen = []
    for i, t in enumerate(f):
        o, r = t[:3, 3], t[:3, :3]
        scale = arrow * (0.75 if i == 0 else 1.0)
        for k in range(3):
            d = r[:, k] * scale
            ax.quiver(o[0], o[1], o[2], d[0], d[1], d[2], color=AXIS_COLOURS[k], linewidth=2.0,
                      arrow_length_ratio=0.3)
            drawn.append(o + d)
        # The label goes opposite the frame's three arrows; a second frame at the same origin one step further.
        shared = sum(np.allclose(o, p) for p in seen)
        seen.append(o)
        away = -r.sum(axis=1)
        away = away / np.linalg.norm(away)
        ax.text(*(o + arrow * (0.55 + 0.55 * shared) * away), f"{i}", fontsize=12, fontweight="bold",
                color="black", ha="center", va="center")
    ax.scatter(*o3, color="black", s=20)
    ax.text(*(o3 + arrow * np.array([0.3, 0.3, 0.4])), "O3", fontsize=10)
    return np.array(drawn)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--q", default="0.5,0.3,0.6", help="joint positions q1 [rad], q2 [m], q3 [rad]")
    ap.add_argument("--lengths", default="0.8,0.5,0.35", help="l1, l2, l3 [m]")
    ap.add_argument("-o", "--out", default="docs/img/frames.png", help="output PNG (default docs/img/frames.png)")
    args = ap.parse_args()
    q = [float(v) for v in args.q.split(",")]
    lengths = [float(v) for v in args.lengths.split(",")]
    if len(q) != 3 or len(lengths) != 3 or min(lengths) <= 0:
        ap.error("--q and --lengths take three numbers each, lengths > 0")

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.lines import Line2D

    fig = plt.figure(figsize=(15, 5.8))
    arrow = 0.15 * max(lengths)
    for n in (1, 2, 3):
        ax = fig.add_subplot(1, 3, n, projection="3d")
        pts = draw(ax, n, q, lengths, arrow)
        # Equal scales on the three axes, a cube around what is drawn.
        lo, hi = pts.min(axis=0), pts.max(axis=0)
        centre, half = (lo + hi) / 2, 0.55 * max(hi - lo)
        ax.set_xlim(centre[0] - half, centre[0] + half)
        ax.set_ylim(centre[1] - half, centre[1] + half)
        ax.set_zlim(max(0.0, centre[2] - half), max(0.0, centre[2] - half) + 2 * half)
        ax.set_box_aspect((1, 1, 1))
        ax.view_init(elev=20, azim=-20)
        ax.set_xlabel("x0 [m]")
        ax.set_ylabel("y0 [m]")
        ax.set_zlabel("z0 [m]")
        ax.tick_params(labelsize=7)
        ax.set_title(TITLES[n], fontsize=11)
    handles = [Line2D([0], [0], color=c, linewidth=2, label=f"{a} axis") for c, a in zip(AXIS_COLOURS, "xyz")]
    handles += [Line2D([0], [0], color=c, linewidth=w, alpha=0.75, label=f"link {i}")
                for i, (c, w) in enumerate(zip(LINK_COLOURS, LINK_WIDTHS), start=1)]
    fig.legend(handles=handles, loc="lower center", ncol=6, fontsize=9, frameon=False)
    fig.suptitle(f"Frames 0-3 from docs/model.md's A_i at q = ({q[0]:g} rad, {q[1]:g} m, {q[2]:g} rad), "
                 f"l = ({lengths[0]:g}, {lengths[1]:g}, {lengths[2]:g}) m", fontsize=12, y=0.985)
    fig.subplots_adjust(left=0.0, right=0.98, bottom=0.08, top=0.85, wspace=0.05)
    fig.savefig(args.out, dpi=120)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
