"""``denavit view``: the robot in 3-D in the browser (live, with a slider per joint), or one
self-contained HTML file of it at q (``--html``)."""

from __future__ import annotations

import argparse
import os
import time

import numpy as np

from .common import add_robot_args, load_robot, read_q

HELP = """The robot in 3-D in the browser.

Live (default): serves a page on http://127.0.0.1:PORT/ (127.0.0.1 only) with a slider per joint
(within its limits; +-180 deg for unlimited revolute joints), the tool pose, manipulability and
the singularity verdict with its causes, the manipulability ellipsoid and the lost directions
drawn at the tool; frames and joint axes on request. Every number is computed by denavit's core.
URDF meshes (STL, OBJ, DAE) are drawn where the URDF has them, else links are capsules from
joint to joint. Runs until Ctrl-C. Works offline: three.js ships inside the package.

--html FILE writes one self-contained page (scripts and meshes inlined) of the robot at q, or,
with --trajectory, of a (T, dof) trajectory (a .npy or whitespace/comma text file, one row per
frame) played at --rate frames per second.

Examples:
  denavit view puma560
  denavit view ur5_robot.urdf --q 0 -90 90 0 90 0 --deg --port 7000 --no-browser
  denavit view puma560 --q 0 45 -90 0 30 0 --deg --html puma.html"""


def register(sub) -> None:
    p = sub.add_parser("view", help="the robot in 3-D in the browser (live sliders), or one HTML file",
                       description=HELP, formatter_class=argparse.RawDescriptionHelpFormatter)
    add_robot_args(p)
    p.add_argument("--port", type=int, default=0, help="port on 127.0.0.1 (default: a free one)")
    p.add_argument("--no-browser", action="store_true", help="do not open a browser; print the URL")
    p.add_argument("--html", metavar="FILE", help="write a self-contained page instead of serving one")
    p.add_argument("--trajectory", metavar="FILE", help="(T, dof) joint values for --html (.npy, or text rows)")
    p.add_argument("--rate", type=float, default=30.0, help="trajectory frames per second (default 30)")
    p.set_defaults(func=run)


def _urdf(spec: str):
    return spec if os.path.exists(spec) and spec.lower().endswith((".urdf", ".xml")) else None


def _trajectory(path: str, robot, deg: bool) -> np.ndarray:
    Q = np.load(path) if path.endswith(".npy") else np.loadtxt(path, delimiter="," if path.endswith(".csv") else None, ndmin=2)
    Q = np.asarray(Q, dtype=float)
    if Q.ndim != 2 or Q.shape[1] != robot.dof:
        raise ValueError(f"--trajectory needs rows of {robot.dof} joint values for {robot.name}, got shape {Q.shape}")
    if deg:
        Q = np.where(np.array([t == "revolute" for t in robot.joint_types]), np.radians(Q), Q)
    return Q


def run(args) -> int:
    from ..viewer import Viewer, save_html

    robot = load_robot(args.robot)
    urdf = _urdf(args.robot)
    q = read_q(robot, args) if args.q is not None else None
    if args.html:
        Q = _trajectory(args.trajectory, robot, args.deg) if args.trajectory else q
        save_html(robot, args.html, Q, urdf=urdf, rate=args.rate)
        print(f"wrote {args.html}")
        return 0
    if args.trajectory:
        raise ValueError("--trajectory goes with --html (from Python: Viewer.display(Q, rate=...))")
    viewer = Viewer(robot, open_browser=not args.no_browser, urdf=urdf, port=args.port, q=q)
    for w in viewer.warnings:
        print(f"warning: {w}")
    print(f"denavit view: {robot.name} at {viewer.url} (Ctrl-C stops)", flush=True)
    try:
        while True:
            time.sleep(3600)
    except KeyboardInterrupt:
        pass
    finally:
        viewer.close()
    return 0
