"""``denavit ik``: inverse kinematics of a robot for a target position or pose, numeric
(one solution, with limits and restarts) or closed form (``--all``: every solution)."""

from __future__ import annotations

import argparse

import numpy as np

import denavit

from .common import ProgressBar, add_robot_args, dump_json, fmt_vector, load_robot, non_negative_int

HELP = """Inverse kinematics for a target given as x y z (position only) or x y z roll pitch yaw
(a full pose; rpy in the URDF convention R = Rz(yaw) Ry(pitch) Rx(roll), radians unless --deg).

Numeric (default): Levenberg-Marquardt with adaptive damping, joint limits honoured, seeded
random restarts; prints q, the status (converged / not_converged / unreachable / singular),
the position and orientation errors and, when it missed, why (outside the workspace, or only
outside the joint limits). Exit status 0 when it converged, 1 otherwise.

--all: every closed-form solution (PPP, planar 2R, and any six-joint chain of a DH or URDF model
with a spherical wrist at either end or three parallel axes, e.g. the Puma 560
and the notes' elbow arm, UR-type arms), each marked inside or outside the joint limits, with the
status ok / singular / unreachable and, for a singular family, the free joint combination.

--targets FILE: many targets, solved in parallel with a progress bar on stderr (--no-progress
hides it): a text file with one target per line (x y z or x y z roll pitch yaw, separated by
spaces or commas; '#' starts a comment) or a .npy array of shape (N, 3), (N, 6) or (N, 4, 4).
Prints one line per target and a summary; exit status 0 when every target converged.

Examples:
  denavit ik puma560 --target 0.5 0.2 0.3
  denavit ik ur5 --target 0.4 0.1 0.3 180 0 0 --deg --all
  denavit ik puma560 --targets poses.txt --json > solutions.json"""


#: The fields of an IkResult the CLI prints as JSON.
RESULT_FIELDS = ("q", "success", "status", "iterations", "attempts", "position_error", "orientation_error", "detail")


def register(sub) -> None:
    p = sub.add_parser("ik", help="inverse kinematics (numeric, or every closed-form solution with --all)", description=HELP,
                       formatter_class=argparse.RawDescriptionHelpFormatter)
    add_robot_args(p, q=False)
    which = p.add_mutually_exclusive_group(required=True)
    which.add_argument("--target", nargs="+", type=float, metavar="V", help="x y z [roll pitch yaw] (m, rad)")
    which.add_argument("--targets", metavar="FILE", help="many targets: a text file (x y z [roll pitch yaw] per line) or .npy")
    p.add_argument("--no-progress", action="store_true", help="no progress bar on stderr for --targets")
    p.add_argument("--deg", action="store_true", help="roll pitch yaw (and printed angles) in degrees")
    p.add_argument("--all", action="store_true", help="every closed-form solution")
    p.add_argument("--frame", default=None, help="the frame to place (default: the end effector)")
    p.add_argument("--q0", nargs="+", type=float, default=None, help="initial guess (rad / m)")
    p.add_argument("--seed", type=non_negative_int, default=0, help="seed of the random restarts (default 0)")
    p.set_defaults(func=run)


def rpy_matrix(r: float, p: float, y: float) -> np.ndarray:
    cr, sr, cp, sp, cy, sy = np.cos(r), np.sin(r), np.cos(p), np.sin(p), np.cos(y), np.sin(y)
    rz = np.array([[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]])
    ry = np.array([[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]])
    rx = np.array([[1, 0, 0], [0, cr, -sr], [0, sr, cr]])
    return rz @ ry @ rx


def parse_target(values, deg: bool):
    v = list(values)
    if len(v) == 3:
        return np.array(v, dtype=float), True
    if len(v) == 6:
        rpy = np.radians(v[3:]) if deg else np.array(v[3:], dtype=float)
        t = np.eye(4)
        t[:3, :3] = rpy_matrix(*rpy)
        t[:3, 3] = v[:3]
        return t, False
    raise ValueError(f"--target takes 3 (x y z) or 6 (x y z roll pitch yaw) values, got {len(v)}")


def read_targets(path: str, deg: bool):
    """The targets of ``--targets FILE`` as an (N, 3) array of positions or (N, 4, 4) poses, and
    whether they are positions."""
    if path.lower().endswith(".npy"):
        a = np.load(path, allow_pickle=False)
    else:
        rows = []
        with open(path) as f:
            for k, line in enumerate(f, 1):
                line = line.split("#", 1)[0].replace(",", " ").split()
                if line:
                    try:
                        rows.append([float(x) for x in line])
                    except ValueError:
                        raise ValueError(f"{path}:{k}: not numbers: {' '.join(line)}") from None
        widths = sorted({len(r) for r in rows})
        if len(widths) > 1:
            raise ValueError(f"{path}: every line needs the same number of values (3 or 6), got {widths}")
        a = np.array(rows, dtype=float).reshape(len(rows), widths[0] if rows else 3)
    a = np.asarray(a, dtype=float)
    if a.ndim == 3 and a.shape[1:] == (4, 4):
        return a, False
    if a.ndim == 2 and a.shape[1] == 3:
        return a, True
    if a.ndim == 2 and a.shape[1] == 6:
        return np.array([parse_target(r, deg)[0] for r in a]).reshape(len(a), 4, 4), False
    raise ValueError(f"{path}: expected N rows of 3 (x y z) or 6 (x y z roll pitch yaw) values, or (N, 4, 4) poses; got shape {a.shape}")


def run_many(robot, args) -> int:
    targets, is_position = read_targets(args.targets, args.deg)
    q0 = None if args.q0 is None else np.asarray(args.q0, dtype=float)
    axes = "position" if is_position else "all"
    n = len(targets)
    bar = ProgressBar(f"ik: {n} targets", enabled=not args.no_progress and n > 1)
    res = robot.ik(targets, q0=q0, frame=args.frame, axes=axes, seed=args.seed, progress=bar)
    ok = int(np.sum(res.success))
    if args.json:
        results = [{f: getattr(res, f)[k] for f in RESULT_FIELDS} for k in range(n)]
        print(dump_json({"robot": robot.name, "targets": n, "converged": ok, "results": results}))
    else:
        unit = "deg / m" if args.deg else "rad / m"
        print(f"{robot.name}: {ok} of {n} targets converged  (q in {unit})")
        for k in range(n):
            ori = "" if is_position else f", ori {res.orientation_error[k]:.1e} rad"
            print(f"  {k + 1:>4}: {res.status[k]:<13} pos {res.position_error[k]:.1e} m{ori}"
                  f"  q = {fmt_vector(_angles(robot, res.q[k], args.deg))}")
            if res.detail[k]:
                print(f"        {res.detail[k]}")
    return 0 if ok == n else 1


def _angles(robot, q, deg):
    if not deg:
        return q
    rev = np.array([t == "revolute" for t in robot.joint_types])
    return np.where(rev, np.degrees(q), q)


def run(args) -> int:
    robot = load_robot(args.robot)
    if args.targets is not None:
        if args.all:
            raise ValueError("--all solves one --target; numeric IK takes --targets FILE")
        return run_many(robot, args)
    target, is_position = parse_target(args.target, args.deg)
    unit = "deg / m" if args.deg else "rad / m"
    if args.all:
        sol = robot.ik_all(target, frame=args.frame)
        out = {
            "robot": robot.name,
            "solver": sol.solver,
            "status": sol.status,
            "solutions": sol.solutions,
            "within_limits": sol.within_limits.tolist(),
            "free": None if sol.free is None else sol.free.to_dict(),
            "detail": sol.detail,
        }
        if args.json:
            print(dump_json(out))
        else:
            print(f"{robot.name}: closed form '{sol.solver}', status {sol.status}, {len(sol)} solution(s)  ({unit})")
            for k, (s, w) in enumerate(zip(sol.solutions, sol.within_limits)):
                print(f"  {k + 1}: {fmt_vector(_angles(robot, s, args.deg))}{'' if w else '  (outside the joint limits)'}")
            if sol.free:
                print(f"  family: {sol.free}")
            if sol.detail:
                print(f"  {sol.detail}")
        return 0 if sol.status != "unreachable" else 1
    q0 = None if args.q0 is None else np.asarray(args.q0, dtype=float)
    axes = "position" if is_position else "all"
    res = robot.ik(target, q0=q0, frame=args.frame, axes=axes, seed=args.seed)
    out = {"robot": robot.name, **{f: getattr(res, f) for f in RESULT_FIELDS}}
    if args.json:
        print(dump_json(out))
    else:
        print(f"{robot.name}: {res.status} after {res.iterations} iterations ({res.attempts} attempt(s))")
        print(f"  q = {fmt_vector(_angles(robot, res.q, args.deg), prec=6)}  ({unit})")
        ori = "" if is_position else f", orientation error {res.orientation_error:.3e} rad"
        print(f"  position error {res.position_error:.3e} m{ori}")
        if res.detail:
            print(f"  {res.detail}")
    return 0 if res.success else 1


def report_section(robot, q, args):
    """The inverse-kinematics section of `denavit report`: every closed-form solution for the pose
    FK(q) when a closed form applies (marking the report's own q), else a numeric round trip."""
    q = np.asarray(q, dtype=float)
    target = robot.fk(q)
    try:
        sol = robot.ik_all(target)
    except denavit.InvalidParameterError as e:
        res = robot.ik(target)
        text = (
            f"no closed form ({e}).\nnumeric IK of FK(q) from a random start: {res.status}, "
            f"{res.iterations} iterations, errors {res.position_error:.1e} m / {res.orientation_error:.1e} rad\n"
            f"  q = {fmt_vector(res.q, prec=6)}"
        )
        return "Inverse kinematics", text, {"closed_form": None, "numeric": {"q": res.q, "status": res.status}}
    lines = [f"closed form '{sol.solver}' for the pose FK(q): status {sol.status}, {len(sol)} solution(s)"]
    for k, (s, w) in enumerate(zip(sol.solutions, sol.within_limits)):
        d = np.abs(np.angle(np.exp(1j * (s - q))))
        mark = "  <- this q" if np.all(d < 1e-6) else ""
        lines.append(f"  {k + 1}: {fmt_vector(s)}{'' if w else '  (outside the limits)'}{mark}")
    if sol.free:
        lines.append(f"  family: {sol.free}")
    if sol.detail:
        lines.append(f"  {sol.detail}")
    data = {"solver": sol.solver, "status": sol.status, "solutions": sol.solutions, "within_limits": sol.within_limits.tolist(),
            "free": None if sol.free is None else sol.free.to_dict()}
    return "Inverse kinematics", "\n".join(lines), {"closed_form": data}
