"""``denavit plot``: pictures of a robot (needs matplotlib): the arm at q with its frames, the
manipulability ellipsoid, a two-joint singularity map."""

from __future__ import annotations

import argparse
import sys

from .common import DEFAULT_Q_DEG, add_robot_args, dump_json, load_robot, read_q, positive_int

HELP = """Draw a robot and save the picture (--out FILE.png; any format matplotlib writes).

  denavit plot ur5 --q 0 -1 1 0 1 0 --out ur5.png            the arm at q with its frames
  denavit plot planar_2r --q 0.3 1.2 --ellipsoid --out e.png    plus the manipulability ellipsoid
  denavit plot planar_2r --map 1 2 --out map.png                singularity map over joints 1, 2

The arm is drawn in 3D, or in its plane for planar arms (every joint axis parallel). Links are
lines between joint and frame origins; joints are orange (circles revolute, squares prismatic)
with a stroke along the axis; frames are red/green/blue x/y/z triads. The velocity
manipulability ellipsoid is {J_v qdot : |qdot| <= 1} (radii sqrt(eig(J_v J_v^T)), m per rad/s,
times --scale). The singularity map scans two joints (1-based, the others at --q) over their
limits (or [-180, 180] deg) and colours Yoshikawa's manipulability: the product of the Jacobian's
singular values (linear rows for arms under 6 joints, all rows otherwise); singular
configurations are its zeros (outlined in red).

Needs matplotlib: pip install 'denavit[plot]'."""


def register(sub) -> None:
    p = sub.add_parser("plot", help="draw the arm, its manipulability ellipsoid or a singularity map (--out FILE.png)",
                       description=HELP, formatter_class=argparse.RawDescriptionHelpFormatter)
    add_robot_args(p)
    p.add_argument("--out", "-o", required=True, metavar="FILE", help="where to save the picture (.png, .svg, .pdf)")
    p.add_argument("--ellipsoid", action="store_true", help="add the velocity manipulability ellipsoid at the end effector")
    p.add_argument("--force", action="store_true", help="with --ellipsoid: the force ellipsoid instead")
    p.add_argument("--scale", type=float, default=0.5, help="ellipsoid radii scale (default 0.5)")
    p.add_argument("--map", nargs=2, type=positive_int, metavar=("I", "J"), help="singularity map over joints I and J (1-based)")
    p.add_argument("--n", type=positive_int, default=101, help="grid points per joint for --map (default 101)")
    p.add_argument("--measure", default="manipulability", choices=["manipulability", "min_singular", "inverse_condition"],
                   help="what --map colours (default manipulability)")
    p.add_argument("--no-progress", action="store_true", help="no progress bar on stderr for --map")
    p.set_defaults(func=run)


def run(args) -> int:
    import matplotlib

    matplotlib.use("Agg")
    from .. import plot

    robot = load_robot(args.robot)
    q = read_q(robot, args, DEFAULT_Q_DEG if args.robot == "elbow_spherical_wrist" else None)
    info = {"robot": robot.name, "q": q, "out": args.out}
    if args.map:
        i, j = (k - 1 for k in args.map)
        plot.plot_singularity_map(robot, (i, j), q0=q, n=args.n, measure=args.measure, out=args.out,
                                  progress=not args.no_progress and not args.json)
        info["map"] = [i + 1, j + 1]
    elif args.ellipsoid:
        kind = "force" if args.force else "velocity"
        plot.plot_manipulability(robot, q, kind=kind, scale=args.scale, out=args.out)
        c, radii, axes = plot.manipulability_ellipsoid(robot, q, kind=kind)
        info.update(ellipsoid={"kind": kind, "centre": c, "radii": radii, "axes": axes})
    else:
        plot.plot_arm(robot, q, out=args.out)
    if args.json:
        print(dump_json(info))
    else:
        print(f"wrote {args.out}", file=sys.stderr)
    return 0
