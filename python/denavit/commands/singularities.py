"""``denavit singularities``: the singularity report at a configuration, a search for a nearby
singular configuration, and manipulability scans over one or two joints drawn as a heat map
with the singular loci; plus the velocity-kinematics section of ``denavit report``."""

from __future__ import annotations

import argparse

import numpy as np

from .common import DEFAULT_Q_DEG, ProgressBar, add_robot_args, dump_json, fmt_matrix, fmt_vector, load_robot, read_q, positive_int

HELP = """Velocity kinematics and singularities, [v; w] = J(q) qdot.

Without --joints: the singularity report of the end effector at q (singular values, rank with
the tolerance used, manipulability, condition number, the directions the tool cannot move in,
the self-motions, and the kind: wrist / elbow / shoulder for arms with a spherical wrist,
else translational / rotational / mixed). --search moves from q to a nearby singular
configuration (within the joint limits) and reports that.

With --joints I [J]: scans the manipulability sqrt(det(J J^T)) over a K x K grid of joints I and
J (1-based, q1 is the first joint, or joint names; the others stay at q), prints the singular
loci found, and with --out writes a heat map (PNG) with the loci drawn on it.

The rank tolerance defaults to 1e-8 * sigma_max (--tol sets an absolute one). --axes selects
task rows: all, position, orientation, or row indices such as 0,1 (vx, vy) for a planar arm.

Examples:
  denavit singularities puma560 --q 0 45 -90 0 0 0 --deg
  denavit singularities elbow_spherical_wrist --search
  denavit singularities puma560 --joints 3 5 --grid 80 --out map.png
  denavit singularities planar_2r --joints 2 --axes 0,1 --json"""


def register(sub) -> None:
    p = sub.add_parser(
        "singularities",
        help="singularity report, search, and manipulability heat maps with singular loci",
        description=HELP,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    add_robot_args(p)
    p.add_argument("--frame", help="the frame to analyse (default: the end effector)")
    p.add_argument("--axes", default="all", help="task rows: all, position, orientation, or indices like 0,1 (default all)")
    p.add_argument("--tol", type=float, help="absolute rank tolerance (default 1e-8 * sigma_max)")
    p.add_argument("--search", action="store_true", help="search for a nearby singular configuration from q")
    p.add_argument("--joints", nargs="+", metavar="I", help="one or two joints to scan (1-based indices or names)")
    p.add_argument("--grid", type=positive_int, default=60, metavar="K", help="grid points per scanned joint (default 60)")
    p.add_argument("--range", nargs=2, type=float, action="append", metavar=("LO", "HI"), dest="ranges",
                   help="scan range of a scanned joint (rad or m; repeat per joint; default: its limits)")
    p.add_argument("--out", metavar="PNG", help="write the heat map (or curve, for one joint) to this file")
    p.add_argument("--no-progress", action="store_true", help="no progress bar on stderr")
    p.set_defaults(func=run)


def parse_axes(s):
    if isinstance(s, (list, tuple)):
        return list(s)
    s = str(s).strip()
    if s and (s[0].isdigit()):
        return [int(x) for x in s.replace(" ", "").split(",") if x]
    return s


def _joint(robot, s) -> int:
    if s in robot.joint_names:
        return robot.joint_names.index(s)
    try:
        i = int(s)
    except ValueError:
        raise ValueError(f"joint '{s}' is neither a name ({', '.join(robot.joint_names)}) nor a 1-based index") from None
    if not 1 <= i <= robot.dof:
        raise ValueError(f"joint index {i} is not in 1..{robot.dof} (indices are 1-based: q1 is the first joint)")
    return i - 1


KIND_COLORS = {"wrist": "red", "elbow": "orange", "shoulder": "magenta", "translational": "red",
               "rotational": "cyan", "mixed": "white"}


def locus_kinds(robot, q, scan, frame=None, axes="all"):
    """The kind of each locus point (the scanned joints set, the others at q); the first cause
    of each point goes to ``scan["causes"]`` (for the map's legend)."""
    js = [robot.joint_names.index(n) for n in scan["joints"]]
    kinds = []
    causes = scan.setdefault("causes", [])
    for p in np.asarray(scan["loci"]):
        qq = np.array(q, dtype=float)
        qq[js] = p
        rep = robot.singularity(qq, frame=frame, axes=axes)
        if not rep.is_singular:  # refined to sigma_min / sigma_max <= 1e-7 on the grid line
            rep = robot.singularity(qq, frame=frame, axes=axes, tol=1e-6 * rep.singular_values[0])
        kinds.append(rep.kind)
        causes.append(str(rep.causes[0]) if rep.causes else "")
    return kinds


def kind_label(scan, kinds, kind):
    """Legend text of a kind: the kind and the cause of its first locus point."""
    causes = scan.get("causes") or []
    cause = next((c for k, c in zip(kinds, causes) if k == kind and c), "")
    return f"{kind} singularity" + (f": {cause}" if cause else "")


def plot_scan(robot, scan, path, title=""):
    """Write the scan as a PNG: a heat map of the manipulability (two joints) or a curve (one
    joint), with the singular loci drawn in red."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    names = scan["joints"]
    vals = scan["values"]
    w = np.asarray(scan["manipulability"])
    loci = np.asarray(scan["loci"])
    fig, ax = plt.subplots(figsize=(7.5, 6) if len(names) == 2 else (7.5, 4.5), dpi=120)
    if len(names) == 2:
        extent = [vals[1][0], vals[1][-1], vals[0][0], vals[0][-1]]
        im = ax.imshow(w, origin="lower", extent=extent, aspect="auto", cmap="viridis", interpolation="bilinear")
        fig.colorbar(im, ax=ax, label="manipulability sqrt(det(J J^T))")
        kinds = scan.get("kinds") or ["singular"] * len(loci)
        for kind in dict.fromkeys(kinds):
            sel = np.array([k == kind for k in kinds])
            ax.plot(loci[sel, 1], loci[sel, 0], "o", color=KIND_COLORS.get(kind, "red"), ms=2.0,
                    label=kind_label(scan, kinds, kind))
        if len(loci):
            ax.legend(loc="upper right", fontsize=8, framealpha=0.8)
        ax.set_xlabel(f"{names[1]} (rad or m)")
        ax.set_ylabel(f"{names[0]} (rad or m)")
        ax.set_xlim(extent[0], extent[1])
        ax.set_ylim(extent[2], extent[3])
    else:
        ax.plot(vals[0], w, color="C0", label="manipulability")
        kinds = scan.get("kinds") or ["singular"] * len(loci)
        seen = set()
        for x, kind in zip(loci[:, 0] if len(loci) else [], kinds):
            ax.axvline(x, color=KIND_COLORS.get(kind, "red"), lw=1.0,
                       label=None if kind in seen else kind_label(scan, kinds, kind))
            seen.add(kind)
        ax.set_xlabel(f"{names[0]} (rad or m)")
        ax.set_ylabel("manipulability sqrt(det(J J^T))")
        ax.legend(fontsize=8)
        ax.grid(alpha=0.3)
    ax.set_title(title or f"{robot.name}: manipulability and singular loci")
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def _dedupe(loci, scale):
    """Locus points closer than scale * 1e-6 are one."""
    out = []
    for p in np.asarray(loci):
        if not any(np.max(np.abs(p - o)) < 1e-6 * scale for o in out):
            out.append(p)
    return np.array(out).reshape(-1, np.asarray(loci).shape[1] if np.asarray(loci).ndim == 2 else 1)


def run(args) -> int:
    robot = load_robot(args.robot)
    q = read_q(robot, args, DEFAULT_Q_DEG)
    axes = parse_axes(args.axes)
    out = {"robot": robot.name, "q": q, "axes": axes}
    if args.joints:
        if len(args.joints) > 2:
            raise ValueError("--joints takes one or two joints")
        js = [_joint(robot, s) for s in args.joints]
        if args.ranges is not None and len(args.ranges) != len(js):
            raise ValueError(f"give one --range per scanned joint ({len(js)})")
        bar = ProgressBar(f"scanning {', '.join(robot.joint_names[j] for j in js)}", enabled=not args.no_progress)
        # argparse gives [lo, hi] lists; the scan takes (lo, hi) pairs
        ranges = [tuple(r) for r in args.ranges] if args.ranges is not None else None
        scan = robot.manipulability_scan(q, js, grid=args.grid, ranges=ranges, frame=args.frame, axes=axes, progress=bar)
        loci = _dedupe(scan["loci"], 1.0) if len(scan["loci"]) else np.zeros((0, len(js)))
        scan["loci"] = loci
        scan["kinds"] = locus_kinds(robot, q, scan, args.frame, axes)
        out["scan"] = scan
        if args.out:
            plot_scan(robot, scan, args.out)
            out["out"] = args.out
        if args.json:
            print(dump_json(out))
            return 0
        w = np.asarray(scan["manipulability"])
        print(f"{robot.name}: manipulability over {' x '.join(str(len(v)) for v in scan['values'])} grid of "
              f"{', '.join(scan['joints'])} (others at q = {fmt_vector(q)})")
        print(f"  min {w.min():.4g}, max {w.max():.4g}")
        print(f"  {len(loci)} singular configurations found on the grid lines")
        counts = {k: scan["kinds"].count(k) for k in dict.fromkeys(scan["kinds"])}
        if counts:
            print("  kinds: " + ", ".join(f"{k} {n}" for k, n in counts.items()))
        for p, kind in list(zip(loci, scan["kinds"]))[:20]:
            print("   ", ", ".join(f"{n} = {x:.6f}" for n, x in zip(scan["joints"], p)), f"({kind})")
        if len(loci) > 20:
            print(f"    ... ({len(loci) - 20} more; --json lists all)")
        if args.out:
            print(f"  heat map written to {args.out}")
        return 0
    if args.search:
        res = robot.find_singularity(q, frame=args.frame, axes=axes, tol=args.tol)
        rep = res["report"]
        out["search"] = {"q": res["q"], "sigma_min": res["sigma_min"], "iterations": res["iterations"],
                         "converged": res["converged"]}
        out["report"] = rep.to_dict()
        if args.json:
            print(dump_json(out))
            return 0
        state = "found" if res["converged"] else "NOT found (a local minimum of sigma_min)"
        print(f"singular configuration {state} after {res['iterations']} iterations from q = {fmt_vector(q)}:")
        print(f"  q = {fmt_vector(res['q'], 6)}  (sigma_min = {res['sigma_min']:.3e})")
        print(rep)
        return 0
    rep = robot.singularity(q, frame=args.frame, axes=axes, tol=args.tol)
    out["report"] = rep.to_dict()
    if args.json:
        print(dump_json(out))
        return 0
    print(f"q = {fmt_vector(q)}")
    print(rep)
    return 0


def report_section(robot, q, args):
    """The velocity-kinematics section of `denavit report`: J(q) (world reference: tool-origin
    velocity and angular velocity in world axes), its singular values, rank and the diagnosis."""
    j = robot.jacobian(q)
    rep = robot.singularity(q)
    lines = [
        "J(q), world reference, rows [vx vy vz wx wy wz], columns q1..q%d:" % robot.dof,
        fmt_matrix(j),
        "",
        f"singular values: {fmt_vector(rep.singular_values)}",
        f"rank {rep.rank} of {rep.generic_rank} (tol {rep.tol:.1e} = 1e-8 * sigma_max of the unit-free J), "
        f"manipulability {rep.manipulability:.4g}, condition number {rep.condition_number:.4g}",
        "diagnosis: " + (f"SINGULAR ({' + '.join(rep.kinds)})" if rep.is_singular else "not singular"),
    ]
    for c in rep.causes:
        lines.append(f"  cause: {c}")
    for n in rep.notes:
        lines.append(f"  why: {n}")
    for d in rep.lost_descriptions:
        lines.append(f"  cannot move: {d}")
    for m in rep.self_motions.T:
        lines.append(f"  self-motion: qdot = {fmt_vector(m, 3)}")
    data = {"jacobian": j, **rep.to_dict()}
    return "Velocity kinematics", "\n".join(lines), data
