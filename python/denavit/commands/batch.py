"""``denavit batch``: one quantity over many configurations (a file of rows, or random samples
inside the joint limits), written as .npy, with a progress bar: datasets for learning, maps."""

from __future__ import annotations

import argparse
import os
import sys

import numpy as np

from ..batch import ProgressBar, map_chunked, sampling_limits
from .common import add_robot_args, dump_json, load_robot, non_negative_int, positive_int, save_npy_atomically

#: quantity -> (Robot method, inputs it takes besides q, what one row of the result is)
QUANTITIES = {
    "fk": ("fk", (), "(4, 4) world pose of the end effector (or --frame)"),
    "fk-frames": ("fk_frames", (), "(nframes, 4, 4) world poses of every frame, frame_names order"),
    "jacobian": ("jacobian", (), "(6, dof) geometric Jacobian, rows [linear; angular], world axes"),
    "manipulability": ("manipulability", (), "Yoshikawa's sqrt(det(J J^T)), a number"),
    "mass-matrix": ("mass_matrix", (), "(dof, dof) D(q)"),
    "gravity": ("gravity_torques", (), "(dof,) g(q), N m or N"),
    "nonlinear": ("nonlinear_effects", ("v",), "(dof,) C(q, v) v + g(q)"),
    "coriolis": ("coriolis_matrix", ("v",), "(dof, dof) C(q, v)"),
    "inverse-dynamics": ("inverse_dynamics", ("v", "a"), "(dof,) tau = D a + C v + g"),
    "forward-dynamics": ("forward_dynamics", ("v", "tau"), "(dof,) qddot = D^-1 (tau - C v - g)"),
}

HELP = """Compute one quantity over many configurations and write it as a .npy array.

Rows come from --q-file (a .npy of shape (N, dof), or a text/CSV file with one configuration per
line, radians and metres in joint_names order) or, with --random N, from uniform samples inside
the joint limits (+-pi for unlimited revolute joints, +-1 m for unlimited prismatic ones),
reproducible with --seed. Quantities that need velocities, accelerations or torques read them
from --v-file / --a-file / --tau-file (same shapes as q) or, with --random, sample them
uniformly in [-1, 1]. The work runs on all cores with one batched call per --chunk rows and a
progress bar on stderr (--no-progress hides it). The result has shape (N, *row shape):

""" + "\n".join(f"  {k:17s} {v[2]}" for k, v in QUANTITIES.items()) + """

Examples:
  denavit batch ur5 manipulability --random 1000000 -o ur5_manip.npy
  denavit batch puma560 inverse-dynamics --random 100000 --save-inputs -o puma_id.npy
  denavit batch arm.urdf gravity --q-file q.npy -o g.npy --json"""


def register(sub) -> None:
    p = sub.add_parser(
        "batch",
        help="one quantity over many configurations (file or random), to .npy, with progress",
        description=HELP,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    add_robot_args(p, q=False)
    p.add_argument("quantity", choices=sorted(QUANTITIES), help="what to compute per row")
    src = p.add_mutually_exclusive_group(required=True)
    src.add_argument("--q-file", metavar="FILE", help="configurations: .npy (N, dof) or text, one row per line")
    src.add_argument("--random", type=non_negative_int, metavar="N", help="N uniform samples inside the joint limits")
    for name in ("v", "a", "tau"):
        p.add_argument(f"--{name}-file", metavar="FILE", help=f"{name} rows (same shape as q), when the quantity needs them")
    p.add_argument("--seed", type=non_negative_int, default=0, help="random seed for --random (default 0)")
    p.add_argument("--frame", help="frame for fk / jacobian / manipulability (default: the end effector)")
    p.add_argument("--chunk", type=positive_int, default=65536, help="rows per batched call (default 65536)")
    p.add_argument("-o", "--output", metavar="FILE.npy", required=True, help="where to write the result")
    p.add_argument("--save-inputs", action="store_true", help="also write FILE_q.npy (and _v, _a, _tau) next to it")
    p.add_argument("--no-progress", action="store_true", help="no progress bar on stderr")
    p.set_defaults(func=run)


def _read_rows(path: str, dof: int, what: str) -> np.ndarray:
    if path.endswith(".npy"):
        x = np.load(path, allow_pickle=False)
    else:
        x = np.loadtxt(path, delimiter="," if path.endswith(".csv") else None, ndmin=2)
    x = np.asarray(x, dtype=float)
    if x.ndim == 1 and x.size == dof:
        x = x[None, :]
    if x.ndim != 2 or x.shape[1] != dof:
        raise ValueError(f"{what} file {path}: expected shape (N, {dof}), got {x.shape}")
    return np.ascontiguousarray(x)


def run(args) -> int:
    robot = load_robot(args.robot)
    method, extra, row = QUANTITIES[args.quantity]
    rng = np.random.default_rng(args.seed)
    if args.random is not None:
        if args.random < 0:
            raise ValueError(f"--random: expected a number of samples >= 0, got {args.random}")
        lo, hi = sampling_limits(robot)
        q = lo + rng.random((args.random, robot.dof)) * (hi - lo)
    else:
        q = _read_rows(args.q_file, robot.dof, "q")
    inputs = {"q": q}
    for name in extra:
        path = getattr(args, f"{name}_file")
        if path:
            x = _read_rows(path, robot.dof, name)
            if x.shape[0] != q.shape[0]:
                raise ValueError(f"--{name}-file: {x.shape[0]} rows for {q.shape[0]} configurations")
        elif args.random is not None:
            x = rng.uniform(-1.0, 1.0, q.shape)
        else:
            raise ValueError(f"{args.quantity} needs --{name}-file (or use --random)")
        inputs[name] = x
    kwargs = {"frame": args.frame} if args.frame and method in ("fk", "jacobian", "manipulability") else {}
    bar = ProgressBar(f"{args.quantity}: {q.shape[0]} rows", enabled=not args.no_progress)
    out = map_chunked(robot, method, *inputs.values(), chunk=args.chunk, progress=bar, **kwargs)
    # every file this command reads; none of them is ever written
    input_files = [args.q_file] + [getattr(args, f"{name}_file", None) for name in ("v", "a", "tau")]
    stem = args.output[:-4] if args.output.endswith(".npy") else args.output
    targets = [args.output] + ([f"{stem}_{name}.npy" for name in inputs] if args.save_inputs else [])
    for t in targets:  # all checked before anything is written
        for src in input_files:
            tp = t if t.endswith(".npy") else t + ".npy"
            if src and os.path.exists(src) and os.path.exists(tp) and os.path.samefile(src, tp):
                raise ValueError(f"refusing to write {tp}: it is an input of this command (choose another -o)")
    saved = [save_npy_atomically(args.output, out, input_files)]
    if args.save_inputs:
        for name, x in inputs.items():
            saved.append(save_npy_atomically(f"{stem}_{name}.npy", x, input_files))
    summary = {
        "robot": robot.name,
        "quantity": args.quantity,
        "rows": int(q.shape[0]),
        "shape": list(out.shape),
        "row": row,
        "files": saved,
        "joint_names": robot.joint_names,
    }
    if out.size:
        summary.update(min=float(np.min(out)), max=float(np.max(out)))
    if args.json:
        print(dump_json(summary))
    else:
        print(f"wrote {args.output}: {args.quantity} of {robot.name}, shape {out.shape} ({row})", file=sys.stderr)
    return 0
