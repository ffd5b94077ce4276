"""Helpers shared by the CLI subcommands: loading a robot, reading q, printing matrices."""

from __future__ import annotations

import json
import math
import os

import numpy as np

from .. import Robot, models
from ..batch import ProgressBar  # noqa: F401  (re-exported: one bar for the CLI and the API)

#: The robot `denavit report` uses when none is named: the notes' 6-DOF arm (example 6).
DEFAULT_ROBOT = "elbow_spherical_wrist"
#: Its documented configuration, in degrees: a generic pose away from every singularity.
DEFAULT_Q_DEG = (30.0, 45.0, -60.0, 20.0, 40.0, 10.0)


def add_robot_args(p, q=True) -> None:
    p.add_argument(
        "robot",
        nargs="?",
        default=DEFAULT_ROBOT,
        help=f"a built-in name ({', '.join(models.NAMES)}), a .urdf file, or a DH table file "
        f"(.toml / .json). Default: {DEFAULT_ROBOT}",
    )
    if q:
        p.add_argument("--q", nargs="+", type=float, metavar="Q", help="joint values (rad and m; see --deg)")
        p.add_argument("--deg", action="store_true", help="revolute joint values given in degrees")
    p.add_argument("--json", action="store_true", help="print JSON for scripts instead of tables")


def load_robot(spec: str) -> Robot:
    if spec in models.NAMES or spec.lower().replace("-", "_") in models.NAMES:
        return models.by_name(spec)
    if not os.path.exists(spec):
        raise ValueError(f"'{spec}' is neither a built-in robot ({', '.join(models.NAMES)}) nor an existing file")
    if spec.lower().endswith(".urdf") or spec.lower().endswith(".xml"):
        return Robot.from_urdf(spec)
    return Robot.from_dh_file(spec)


def read_q(robot: Robot, args, default_deg=None) -> np.ndarray:
    """q from --q (with --deg for revolute joints), else the default configuration."""
    revolute = np.array([t == "revolute" for t in robot.joint_types])
    if args.q is not None:
        q = np.asarray(args.q, dtype=float)
        if q.shape != (robot.dof,):
            raise ValueError(f"--q needs {robot.dof} values for {robot.name}, got {q.size}")
        if args.deg:
            q = np.where(revolute, np.radians(q), q)
        return q
    if default_deg is not None and len(default_deg) == robot.dof:
        return np.where(revolute, np.radians(default_deg), 0.0)
    # Any other robot: the middle of the limits where finite, else zero.
    lo, hi = robot.lower_limits, robot.upper_limits
    finite = np.isfinite(lo) & np.isfinite(hi)
    return np.where(finite, 0.5 * (np.where(finite, lo, 0.0) + np.where(finite, hi, 0.0)), 0.0)


def fmt_matrix(m, indent: str = "  ", prec: int = 4) -> str:
    m = np.atleast_2d(np.asarray(m, dtype=float))
    w = prec + 4
    rows = []
    for r in m:
        rows.append(indent + "[" + " ".join(f"{(0.0 if abs(x) < 0.5 * 10**-prec else x):{w}.{prec}f}" for x in r) + " ]")
    return "\n".join(rows)


def fmt_vector(v, prec: int = 4) -> str:
    return "[" + ", ".join(f"{(0.0 if abs(x) < 0.5 * 10**-prec else x):.{prec}f}" for x in np.asarray(v, float)) + "]"


def to_jsonable(x):
    if isinstance(x, np.ndarray):
        return [to_jsonable(v) for v in x] if x.ndim else to_jsonable(x.item())
    if isinstance(x, (list, tuple)):
        return [to_jsonable(v) for v in x]
    if isinstance(x, dict):
        return {k: to_jsonable(v) for k, v in x.items()}
    if isinstance(x, (float, np.floating)):
        x = float(x)
        return x if math.isfinite(x) else str(x)
    if isinstance(x, np.integer):
        return int(x)
    if isinstance(x, np.bool_):
        return bool(x)
    return x


def dump_json(obj) -> str:
    return json.dumps(to_jsonable(obj), indent=2)




def non_negative_int(s: str) -> int:
    """argparse type: an integer >= 0 (a clear usage error otherwise, never a traceback)."""
    import argparse

    try:
        v = int(s)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected an integer, got {s!r}") from None
    if v < 0:
        raise argparse.ArgumentTypeError(f"expected an integer >= 0, got {v}")
    if v > 2**63 - 1:
        raise argparse.ArgumentTypeError(f"{v} is too large")
    return v


def positive_int(s: str) -> int:
    """argparse type: an integer >= 1."""
    import argparse

    v = non_negative_int(s)
    if v < 1:
        raise argparse.ArgumentTypeError(f"expected an integer >= 1, got {v}")
    return v


def save_npy_atomically(path: str, array, inputs=()) -> str:
    """Write ``array`` as .npy to ``path`` (``.npy`` appended as ``np.save`` does) through a
    temporary file in the same folder and ``os.replace``: a reader or a crash sees the old file
    or the new one, never half of one. Refuses (ValueError) to write over any of ``inputs``.
    Returns the path written."""
    import tempfile

    if not path.endswith(".npy"):
        path += ".npy"
    for src in inputs:
        if src and os.path.exists(src) and os.path.exists(path) and os.path.samefile(src, path):
            raise ValueError(f"refusing to write {path}: it is an input of this command")
    folder = os.path.dirname(os.path.abspath(path))
    fd, tmp = tempfile.mkstemp(prefix=f".{os.path.basename(path)}.", suffix=".tmp", dir=folder)
    try:
        with os.fdopen(fd, "wb") as f:
            np.save(f, array)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        try:
            os.unlink(tmp)
        except OSError:
            pass
        raise
    return path
