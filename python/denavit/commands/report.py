"""``denavit report``: the robot's model, every A_i and T_0^n at a configuration, and the
sections other commands add (Jacobian and singularity diagnosis, dynamics)."""

from __future__ import annotations

import importlib

import numpy as np

from .common import DEFAULT_Q_DEG, add_robot_args, dump_json, fmt_matrix, fmt_vector, load_robot, read_q

HELP = """Report a robot at a configuration: the DH table (or joint list for URDF robots),
every A_i(q_i) and the running products T_0^i, then further sections (Jacobian, singularity
diagnosis, dynamics) as they are available.

With no ROBOT: the course notes' 6-DOF arm (elbow_spherical_wrist, d1 = 0.4, a2 = 0.4,
a3 = 0.35, d6 = 0.1 m) at q = (30, 45, -60, 20, 40, 10) deg. Other robots default to the middle
of their joint limits (zero where unlimited).

Conventions: standard DH A_i = Rot_z(theta) Trans_z(d) Trans_x(a) Rot_x(alpha); modified (Craig)
A_i = Rot_x(alpha_{i-1}) Trans_x(a_{i-1}) Rot_z(theta) Trans_z(d). Units m and rad (angles shown
in degrees in the table)."""


def register(sub) -> None:
    p = sub.add_parser("report", help="DH table, A_i and T_0^n at a configuration (the main job)", description=HELP)
    add_robot_args(p)
    p.set_defaults(func=run)


def kinematics_section(robot, q):
    """Title, text and JSON of the kinematics part of the report."""
    out = {"robot": robot.name, "dof": robot.dof, "joint_names": robot.joint_names, "q": q}
    lines = [f"Robot: {robot.name}  ({robot.dof} joints, end effector '{robot.end_effector}')"]
    lines.append("q = " + fmt_vector(q) + "  (rad / m)")
    table = robot.dh_table()
    if table is not None:
        conv = robot.dh_convention
        out["dh_convention"] = conv
        out["dh_table"] = table
        lines.append(f"\nDH table ({conv} convention; +q marks the joint variable)")
        lines.append(f"  {'link':>4} {'a (m)':>10} {'alpha (deg)':>12} {'d (m)':>10} {'theta (deg)':>12}  joint")
        for i, row in enumerate(table):
            rev = row["joint"] == "revolute"
            th = f"{np.degrees(row['theta']):.2f}" + ("+q" if rev else "")
            d = f"{row['d']:.4f}" + ("" if rev else "+q")
            lines.append(
                f"  {i + 1:>4} {row['a']:>10.4f} {np.degrees(row['alpha']):>12.2f} {d:>10} {th:>12}  {row['joint']} ({row['name']})"
            )
        a = robot.dh_a_matrices(q)
        out["A"] = a
        base = robot.base
        if not np.allclose(base, np.eye(4)):
            lines.append("\nbase =")
            lines.append(fmt_matrix(base))
        t = base.copy()
        products = []
        for i, ai in enumerate(a):
            lines.append(f"\nA_{i + 1}(q{i + 1} = {q[i]:.4f}) =")
            lines.append(fmt_matrix(ai))
            t = t @ ai
            products.append(t)
        out["T"] = products
        lines.append(f"\nT_0^{len(a)} = A_1 ... A_{len(a)} =")
        lines.append(fmt_matrix(products[-1]))
        tool = robot.tool
        if not np.allclose(tool, np.eye(4)):
            lines.append("\ntool =")
            lines.append(fmt_matrix(tool))
    else:
        lines.append("\nJoints (configuration order):")
        for i, (n, t) in enumerate(zip(robot.joint_names, robot.joint_types)):
            lo, hi = robot.lower_limits[i], robot.upper_limits[i]
            lines.append(f"  {i:>3}  {n:<28} {t:<10} limits [{lo:.4g}, {hi:.4g}]")
    ee = robot.fk(q)
    out["end_effector_pose"] = ee
    lines.append(f"\nEnd effector '{robot.end_effector}' in world:")
    lines.append(fmt_matrix(ee))
    lines.append("  position " + fmt_vector(ee[:3, 3]) + " m")
    return "Kinematics", "\n".join(lines), out


def run(args) -> int:
    robot = load_robot(args.robot)
    q = read_q(robot, args, DEFAULT_Q_DEG if args.robot == "elbow_spherical_wrist" else None)
    sections = [kinematics_section(robot, q)]
    from ..cli import COMMAND_MODULES

    for name in COMMAND_MODULES:
        if name == "report":
            continue
        try:
            mod = importlib.import_module(f"denavit.commands.{name}")
        except ModuleNotFoundError:
            continue
        if hasattr(mod, "report_section"):
            sec = mod.report_section(robot, q, args)
            if sec is not None:
                sections.append(sec)
    if args.json:
        print(dump_json({title.lower(): data for title, _, data in sections}))
    else:
        for title, text, _ in sections:
            print(f"== {title} " + "=" * max(0, 70 - len(title)))
            print(text)
            print()
    return 0
