#!/usr/bin/env python3
"""Renders MJCF files that `rpr export --format mjcf` wrote, side by side, with MuJoCo's offscreen renderer: the arm's
shapes on a floor, and rpr's frames 1, 2, 3 (the sites frame1, frame2, gripper) as axes, x red, y green, z blue.

    MUJOCO_GL=egl python3 tools/render_mjcf.py --q 0.5,0.3,0.6 --out docs/img/interop_mujoco.png arm1.xml arm2.xml arm3.xml

Needs the mujoco package (PyPI) and numpy, and matplotlib to write the PNG with titles. MUJOCO_GL=egl renders
without a display (Mesa's EGL)."""

import argparse
import os

import numpy as np

os.environ.setdefault("MUJOCO_GL", "egl")
import mujoco  # noqa: E402

SCENERY = """
    <light pos="0.5 -1 3" dir="-0.2 0.4 -1" diffuse="0.8 0.8 0.8"/>
    <geom name="floor" type="plane" size="3 3 0.01" material="floor"/>
"""
ASSETS = """
  <asset>
    <texture name="sky" type="skybox" builtin="gradient" rgb1="1 1 1" rgb2="0.75 0.8 0.88" width="64" height="64"/>
    <texture name="grid" type="2d" builtin="checker" rgb1="0.92 0.92 0.9" rgb2="0.85 0.85 0.83" width="64" height="64"/>
    <material name="floor" texture="grid" texrepeat="8 8"/>
  </asset>
"""


def render(path, q, width, height):
    xml = open(path).read().replace("<worldbody>", ASSETS + "  <worldbody>" + SCENERY, 1)
    model = mujoco.MjModel.from_xml_string(xml)
    model.vis.global_.offwidth, model.vis.global_.offheight = max(width, 640), max(height, 480)
    model.site_size[:] = 0.004
    data = mujoco.MjData(model)
    data.qpos[:] = q
    mujoco.mj_forward(model, data)
    option = mujoco.MjvOption()
    option.frame = mujoco.mjtFrame.mjFRAME_SITE
    option.sitegroup[4] = 1
    model.vis.scale.framelength = 0.7
    model.vis.scale.framewidth = 0.05
    camera = mujoco.MjvCamera()
    camera.lookat[:] = [0.05, 0.25, 0.6]
    camera.distance, camera.azimuth, camera.elevation = 2.3, 215, -20
    with mujoco.Renderer(model, height, width) as renderer:
        renderer.update_scene(data, camera, option)
        return renderer.render()


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("files", nargs="+")
    parser.add_argument("--q", default="0.5,0.3,0.6", help="q1,q2,q3 (rad, m, rad)")
    parser.add_argument("--titles", default="", help="comma-separated titles, one per file")
    parser.add_argument("--out", required=True)
    parser.add_argument("--size", default="560,560", help="width,height of each picture in pixels")
    args = parser.parse_args()
    q = [float(x) for x in args.q.split(",")]
    width, height = (int(x) for x in args.size.split(","))
    titles = args.titles.split(",") if args.titles else [os.path.basename(f) for f in args.files]
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, len(args.files), figsize=(len(args.files) * width / 100, height / 100 + 0.4), dpi=100)
    for ax, path, title in zip(np.atleast_1d(axes), args.files, titles):
        ax.imshow(render(path, q, width, height))
        ax.set_title(title, fontsize=11)
        ax.axis("off")
    fig.tight_layout()
    fig.savefig(args.out)


if __name__ == "__main__":
    main()
