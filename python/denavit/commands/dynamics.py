"""``denavit dynamics``: D(q), C(q, qdot), g(q) and tau = D qddot + C qdot + g at a state, and
the dynamics section of ``denavit report``."""

from __future__ import annotations

import argparse

import numpy as np

from .common import DEFAULT_Q_DEG, add_robot_args, dump_json, fmt_matrix, fmt_vector, load_robot, read_q

#: The joint velocity used when --qd is not given, and by ``denavit report``: 1 rad/s (or m/s)
#: on every joint, so that C(q, qdot) is not trivially zero.
DEFAULT_QD = 1.0
#: The joint acceleration used when --qdd is not given, and by ``denavit report``: zero, so that
#: tau = C(q, qdot) qdot + g(q) (the torques that hold the motion at constant speed).
DEFAULT_QDD = 0.0

HELP = f"""Rigid-body dynamics at a state (q, qdot, qddot), in the course notes' form

    D(q) qddot + C(q, qdot) qdot + g(q) = tau

D(q) by the composite rigid-body algorithm, tau by the recursive Newton-Euler algorithm,
C(q, qdot) the Christoffel-consistent Coriolis matrix (C_kj = sum_i c_ijk qdot_i with
c_ijk = 1/2 (dd_kj/dq_i + dd_ki/dq_j - dd_ij/dq_k), so Ddot - 2C is skew-symmetric), and
g(q) = dV/dq with V = -sum_i m_i g . c_i.

Defaults: q as for `denavit report`, qdot = {DEFAULT_QD:g} on every joint, qddot = {DEFAULT_QDD:g}
(`denavit report` uses the same qdot and qddot). Units: rad, rad/s, rad/s^2 (m, m/s, m/s^2 for
prismatic joints), N m / N; --deg reads q, qdot and qddot of revolute joints in degrees.
Gravity is the robot's (default [0, 0, -9.81] m/s^2; the planar 2R arm uses [0, -9.81, 0]).

Examples:
  denavit dynamics puma560 --q 0 45 -90 0 30 0 --deg --qd 10 0 0 0 0 0
  denavit dynamics planar_2r --q 0.3 0.5 --qd 1 -1 --qdd 0 2 --json
  denavit dynamics ur5 --christoffel"""


def register(sub) -> None:
    p = sub.add_parser(
        "dynamics",
        help="D(q), C(q, qdot), g(q) and tau at a state",
        description=HELP,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    add_robot_args(p)
    p.add_argument("--qd", nargs="+", type=float, metavar="QD", help=f"joint velocities (default {DEFAULT_QD:g} each)")
    p.add_argument("--qdd", nargs="+", type=float, metavar="QDD", help=f"joint accelerations (default {DEFAULT_QDD:g} each)")
    p.add_argument("--christoffel", action="store_true", help="also list the non-zero Christoffel symbols c_ijk")
    p.set_defaults(func=run)


def _read_rate(robot, values, default, what, deg):
    if values is None:
        return np.full(robot.dof, default)
    x = np.asarray(values, dtype=float)
    if x.shape != (robot.dof,):
        raise ValueError(f"--{what} needs {robot.dof} values for {robot.name}, got {x.size}")
    if deg:
        revolute = np.array([t == "revolute" for t in robot.joint_types])
        x = np.where(revolute, np.radians(x), x)
    return x


def dynamics_at(robot, q, qd, qdd, christoffel=False):
    """Text and JSON of the dynamics at (q, qd, qdd)."""
    d = robot.mass_matrix(q)
    c = robot.coriolis_matrix(q, qd)
    g = robot.gravity_torques(q)
    tau = robot.inverse_dynamics(q, qd, qdd)
    out = {
        "robot": robot.name,
        "joint_names": robot.joint_names,
        "gravity": robot.gravity,
        "q": q,
        "qd": qd,
        "qdd": qdd,
        "D": d,
        "C": c,
        "g": g,
        "tau": tau,
        "kinetic_energy": robot.kinetic_energy(q, qd),
        "potential_energy": robot.potential_energy(q),
    }
    lines = [
        f"State: q = {fmt_vector(q)}, qdot = {fmt_vector(qd)}, qddot = {fmt_vector(qdd)}",
        f"gravity = {fmt_vector(robot.gravity)} m/s^2",
        "\nD(q) (mass matrix, CRBA) =",
        fmt_matrix(d),
        "\nC(q, qdot) (Christoffel-consistent Coriolis matrix) =",
        fmt_matrix(c),
        "\ng(q) = dV/dq = " + fmt_vector(g),
        ("\ntau = D qddot + C qdot + g + F(qdot) (RNEA; D with the armature, F the friction) = "
         if robot.has_actuators else "\ntau = D qddot + C qdot + g (RNEA) = ") + fmt_vector(tau),
        f"\nkinetic energy 1/2 qdot^T D qdot = {out['kinetic_energy']:.6g} J, "
        f"potential energy = {out['potential_energy']:.6g} J",
    ]
    if robot.total_mass > 0:
        com = robot.center_of_mass(q)
        out["center_of_mass"] = com
        lines.append("centre of mass (world) = " + fmt_vector(com) + " m")
    if christoffel:
        cs = robot.christoffel(q)
        out["christoffel"] = cs
        scale = max(np.abs(cs).max(), 1e-300)
        nz = [(i, j, k) for i, j, k in zip(*np.nonzero(np.abs(cs) > 1e-12 * scale)) if i <= j]
        lines.append("\nChristoffel symbols c_ijk (1-based, c_ijk = c_jik so i <= j shown):")
        for i, j, k in nz:
            lines.append(f"  c_{i + 1}{j + 1}{k + 1} = {cs[i, j, k]: .6g}")
        if not nz:
            lines.append("  all zero")
    return "\n".join(lines), out


def report_section(robot, q, args):
    """The dynamics section of `denavit report`: at the report's q, with qdot = DEFAULT_QD on
    every joint and qddot = DEFAULT_QDD (so tau = C qdot + g)."""
    qd = np.full(robot.dof, DEFAULT_QD)
    qdd = np.full(robot.dof, DEFAULT_QDD)
    text, out = dynamics_at(robot, q, qd, qdd)
    head = f"(at the report's q, qdot = {DEFAULT_QD:g} rad/s or m/s on every joint, qddot = {DEFAULT_QDD:g})"
    return "Dynamics", head + "\n" + text, out


def run(args) -> int:
    robot = load_robot(args.robot)
    q = read_q(robot, args, DEFAULT_Q_DEG if args.robot == "elbow_spherical_wrist" else None)
    qd = _read_rate(robot, args.qd, DEFAULT_QD, "qd", args.deg)
    qdd = _read_rate(robot, args.qdd, DEFAULT_QDD, "qdd", args.deg)
    text, out = dynamics_at(robot, q, qd, qdd, christoffel=args.christoffel)
    if args.json:
        print(dump_json(out))
    else:
        print(f"Dynamics of {robot.name} ({robot.dof} joints: {', '.join(robot.joint_names)})")
        print(text)
    return 0
