"""``denavit export-urdf``: write any robot (built-in, DH table file or URDF) as URDF."""

from __future__ import annotations

import sys

from .common import add_robot_args, dump_json, load_robot

HELP = """Write a robot as URDF, for RViz, Pinocchio, MuJoCo or any URDF tool.

The URDF tree mirrors denavit's: each moving link's frame is its joint frame, so the joint's
<origin> is the joint placement at q = 0 and <axis> its axis; the link's <inertial> is that
body's mass, centre of mass and inertia about the centre of mass, in the joint frame. Every
other frame (the DH link frames link1..linkN, base, tool, welded URDF links) becomes a massless
link on a fixed joint. Revolute joints without limits are written as continuous. Gravity and the
DH table (standard: A_i = Rot_z(theta) Trans_z(d) Trans_x(a) Rot_x(alpha)) are kept in comments.
Loading the file back gives the same kinematics and dynamics to ~1e-15.

Links whose inertia is not physically consistent (the published Puma 560 has a rotor inertia
without mass, and a link that breaks the triangle inequality) are written as they are, with a
comment; strict readers (denavit's own URDF reader, MuJoCo) refuse them, Pinocchio reads them.

Examples:
  denavit export-urdf ur5 -o ur5.urdf
  denavit export-urdf my_arm.toml > my_arm.urdf"""


def register(sub) -> None:
    p = sub.add_parser(
        "export-urdf",
        help="write a robot (built-in, DH table, URDF) as URDF",
        description=HELP,
        formatter_class=__import__("argparse").RawDescriptionHelpFormatter,
    )
    add_robot_args(p, q=False)
    p.add_argument("-o", "--output", metavar="FILE", help="write to FILE instead of standard output")
    p.set_defaults(func=run)


def run(args) -> int:
    robot = load_robot(args.robot)
    xml = robot.to_urdf(args.output) if args.output else robot.to_urdf()
    if args.json:
        print(dump_json({"robot": robot.name, "file": args.output, "urdf": None if args.output else xml}))
    elif args.output:
        print(f"wrote {args.output} ({robot.name}: {robot.dof} joints, {len(robot.frame_names)} frames)", file=sys.stderr)
    else:
        sys.stdout.write(xml)
    return 0
