"""``denavit symbolic`` and ``denavit report --symbolic``: A_i, T_0^n and J(q) of a DH robot as
simplified expressions in the course notes' shorthand (needs sympy)."""

from __future__ import annotations

import argparse

import numpy as np

from .common import add_robot_args, dump_json, load_robot

HELP = """Derive every A_i(q_i), the products T_0^i and the geometric Jacobian J(q) of a DH robot
symbolically (sympy), simplified and printed in the course notes' shorthand:
c1 = cos(q1), s1 = sin(q1), c23 = cos(q2 + q3), s234 = sin(q2 + q3 + q4).

Joint variables are q1..qn (a revolute q_i adds to theta_i, a prismatic q_i to d_i). Non-zero
link lengths a_i and offsets d_i are symbols (a2, d1, ...) unless --numeric is given; twist
angles are exact (pi/2). Standard DH: A_i = Rot_z(theta_i) Trans_z(d_i) Trans_x(a_i) Rot_x(alpha_i).
J has rows [linear; angular] in world axes at the end-effector origin (the notes' J).

Needs sympy: pip install 'denavit[symbolic]'. A 6-DOF arm takes some seconds."""

PARTS = ("A", "T", "J")


def _symbolic_args(p) -> None:
    p.add_argument("--numeric", action="store_true", help="use the robot's numbers for the link parameters instead of symbols")
    p.add_argument("--latex", action="store_true", help="print LaTeX instead of text")


def register(sub) -> None:
    p = sub.add_parser("symbolic", help="A_i, T_0^n and J(q) as simplified expressions (sympy)", description=HELP,
                       formatter_class=argparse.RawDescriptionHelpFormatter)
    add_robot_args(p, q=False)
    _symbolic_args(p)
    p.add_argument("--parts", nargs="+", default=list(PARTS), metavar="PART",
                   help="what to derive: A (every A_i), T (every T_0^i), T3 (one product), tool, J. Default: A T J")
    p.set_defaults(func=run)
    report = sub.choices.get("report")
    if report is not None:
        g = report.add_argument_group("symbolic section (sympy)")
        g.add_argument("--symbolic", action="store_true", help="add A_i, T_0^n and J(q) in the notes' shorthand")
        g.add_argument("--symbolic-numeric", action="store_true", help="with --symbolic: numbers instead of parameter symbols")
        g.add_argument("--symbolic-latex", action="store_true", help="with --symbolic: LaTeX instead of text")


def _derive(robot, parts, numeric: bool, latex: bool):
    from ..symbolic import derive, to_text

    sk = derive(robot, numeric=numeric)
    text = sk.latex(parts) if latex else sk.text(parts)
    data = {
        "robot": robot.name,
        "convention": sk.convention,
        "parameters": {str(k): v for k, v in sk.parameters.items()},
        "shorthand": "c1 = cos(q1), s23 = sin(q2 + q3), ...",
        "latex": sk.latex(parts),
    }
    for name, _, m in sk._items(parts):
        s = sk.shorthand(m)
        data[name] = [[to_text(s[r, c]) for c in range(s.cols)] for r in range(s.rows)]
    return sk, text, data


def run(args) -> int:
    robot = load_robot(args.robot)
    _, text, data = _derive(robot, args.parts, args.numeric, args.latex)
    print(dump_json(data) if args.json else text)
    return 0


def report_section(robot, q, args):
    if not getattr(args, "symbolic", False):
        return None
    if robot.dh_links() is None:
        return "Symbolic", "(not a DH robot: no symbolic derivation)", {"available": False}
    sk, text, data = _derive(robot, PARTS, args.symbolic_numeric, args.symbolic_latex)
    # Check the derivation against the numeric kinematics at the report's q.
    err = float(np.abs(sk.fk_function()(q) - robot.fk(q)).max())
    text += f"\n\ncheck: the symbolic end-effector pose at q equals fk(q) to {err:.1e}"
    data["check_fk_max_error"] = err
    return "Symbolic (notes' shorthand)", text, data
