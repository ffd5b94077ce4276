"""Closed-form IK per target from Python, side by side in one run: denavit's Robot.ik_all (the
UR5 URDF from example-robot-data, geometry detected from the model) against the `ik-geo` PyPI
package (Elias and Wen's IK-Geo, Rust core) given the same UR5's axes by hand (its
`three_parallel_two_intersecting` family) and its hard-coded `ur5()`. Also times denavit's
general-6R solver (solver "general_6r": every solution from a 24 x 24 eigenproblem) on
tests/data/dh/general_6r.toml and ik-geo's general-6R 2-D search on the same arm.

Not a test: run `python benches/ik_geo_compare.py [rounds]` with `pip install ik-geo` in the
venv. Reports ratios (denavit / ik-geo) per round, the rounds interleaved in one process so that
machine load hits both sides alike, and their median; the goal is <= 1.0 on the UR5 URDF. The
UR5 from denavit's built-in DH table is timed too. Both libraries solve one target per call
(`ik_all` takes one pose and rejects a stack; ik-geo's `get_ik` likewise), so there is no batched
path to compare. OpenBLAS threads are pinned to one (numpy's idle BLAS threads otherwise spin
on the other core of a small machine while either side is timed)."""

from __future__ import annotations

import os
import sys
import sysconfig
import time

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import numpy as np  # noqa: E402

import denavit

try:
    import ik_geo
except ImportError:  # pragma: no cover
    raise SystemExit("pip install ik-geo to run this benchmark")

ROOT = os.path.join(sysconfig.get_paths()["purelib"], "cmeel.prefix", "share", "example-robot-data", "robots")
UR5 = os.path.join(ROOT, "ur_description", "urdf", "ur5_robot.urdf")


def axes_and_points(robot, frame):
    """IK-Geo's (h, p) of a serial chain: unit axes h (6, 3) and the displacements p (7, 3)
    between successive joint origins (base to joint 1, ..., joint 6 to the frame) at q = 0."""
    poses = np.asarray(robot.joint_poses(np.zeros(robot.dof)))
    h = np.array([poses[i, :3, :3] @ robot.joint_axes[i] for i in range(6)])
    origins = [np.zeros(3)] + [poses[i, :3, 3] for i in range(6)] + [robot.fk(np.zeros(6), frame=frame)[:3, 3]]
    p = np.array([origins[i + 1] - origins[i] for i in range(7)])
    tool_rot = robot.fk(np.zeros(6), frame=frame)[:3, :3]
    return h, p, tool_rot


def best_of(fn, targets, repeat=7):
    best = float("inf")
    for _ in range(repeat):
        t0 = time.perf_counter()
        for t in targets:
            fn(t)
        best = min(best, (time.perf_counter() - t0) / len(targets))
    return best


def main():
    rng = np.random.default_rng(0)
    robot = denavit.Robot.from_urdf(UR5)
    frame = "tool0"
    h, p, tool_rot = axes_and_points(robot, frame)
    geo = ik_geo.Robot.three_parallel_two_intersecting(h.tolist(), p.tolist())
    qs = rng.uniform(-np.pi, np.pi, (300, 6))
    targets = [robot.fk(q, frame=frame) for q in qs]
    # ik-geo's end frame keeps the base orientation at q = 0: R_ikgeo = R_target R_tool(0)^T,
    # and its Python binding reads a numpy (3, 3) transposed (as its forward_kinematics returns it)
    geo_targets = [(np.ascontiguousarray((t[:3, :3] @ tool_rot.T).T), t[:3, 3].copy()) for t in targets]

    # agreement first: the same solution counts and ik-geo's exact solutions all in denavit's set
    agree = 0
    for t, (r, x) in zip(targets[:50], geo_targets[:50]):
        ours = robot.ik_all(t, frame=frame).solutions
        theirs = [np.array(q) for q, ls in geo.get_ik(r, x) if not ls]
        ok = all(np.min(np.max(np.abs(np.angle(np.exp(1j * (ours - q)))), axis=1)) < 1e-6 for q in theirs)
        agree += ok and len(theirs) == len(ours)
    print(f"UR5 URDF: {agree} of 50 targets with the same solution set in denavit and ik-geo")

    dh = denavit.models.ur5()
    dh_targets = [dh.fk(q) for q in qs]
    assert dh.ik_all(dh_targets[0]).solver == robot.ik_all(targets[0], frame=frame).solver == "three_parallel"
    hard = ik_geo.Robot.ur5()
    rounds = int(sys.argv[1]) if len(sys.argv) > 1 else 5
    rows = []
    for k in range(rounds):
        t_dv = best_of(lambda t: robot.ik_all(t, frame=frame), targets, repeat=3)
        t_geo = best_of(lambda rt: geo.get_ik(rt[0], rt[1]), geo_targets, repeat=3)
        t_dh = best_of(lambda t: dh.ik_all(t), dh_targets, repeat=3)
        t_hard = best_of(lambda rt: hard.get_ik(rt[0], rt[1]), geo_targets, repeat=3)
        rows.append((t_dv, t_dh, t_geo, t_hard))
        print(f"round {k + 1}: denavit URDF {t_dv * 1e6:6.2f} us, DH {t_dh * 1e6:6.2f} us; ik-geo (h, p) "
              f"{t_geo * 1e6:6.2f} us, ur5() {t_hard * 1e6:6.2f} us;  URDF / (h, p) {t_dv / t_geo:.2f}x, "
              f"DH / (h, p) {t_dh / t_geo:.2f}x, URDF / ur5() {t_dv / t_hard:.2f}x")
    r = np.array(rows)
    med = np.median(r, axis=0)
    ratio = np.median(r[:, 0] / r[:, 2])
    print(f"median over {rounds} rounds (per target from Python, 300 targets, best of 3 each):")
    print(f"denavit ik_all (UR5 URDF, family detected)      {med[0] * 1e6:8.2f} us/target")
    print(f"denavit ik_all (UR5 built-in DH)                {med[1] * 1e6:8.2f} us/target")
    print(f"ik-geo three_parallel_two_intersecting (h, p)   {med[2] * 1e6:8.2f} us/target")
    print(f"ik-geo Robot.ur5() (hard-coded)                 {med[3] * 1e6:8.2f} us/target")
    print(f"ratio denavit URDF / ik-geo (h, p): median {ratio:.2f}x (rounds {np.min(r[:, 0] / r[:, 2]):.2f}-"
          f"{np.max(r[:, 0] / r[:, 2]):.2f}); DH / (h, p) {np.median(r[:, 1] / r[:, 2]):.2f}x; "
          f"URDF / ur5() {np.median(r[:, 0] / r[:, 3]):.2f}x")

    # a general 6R: denavit's eigenvalue solver; ik-geo's 2-D search
    here = os.path.dirname(os.path.abspath(__file__))
    g = denavit.Robot.from_dh_file(os.path.join(here, "..", "tests", "data", "dh", "general_6r.toml"))
    gf = g.frame_names[-1]
    gh, gp, grot = axes_and_points(g, gf)
    gen = ik_geo.Robot.gen_six_dof(gh.tolist(), gp.tolist())
    gt = [g.fk(q, frame=gf) for q in qs[:100]]
    counts = [len(g.ik_all(t, frame=gf)) for t in gt]
    assert g.ik_all(gt[0], frame=gf).solver == "general_6r"
    t_dvg = best_of(lambda t: g.ik_all(t, frame=gf), gt, repeat=5)
    t_gen = best_of(lambda t: gen.get_ik(np.ascontiguousarray((t[:3, :3] @ grot.T).T), t[:3, 3]), gt[:3], repeat=1)
    n_gen = [sum(1 for _, ls in gen.get_ik(np.ascontiguousarray((t[:3, :3] @ grot.T).T), t[:3, 3]) if not ls)
             for t in gt[:3]]
    print(f"denavit ik_all general_6r (eigenproblem)        {t_dvg * 1e6:8.2f} us/target "
          f"(solutions per target: min {min(counts)}, max {max(counts)}, mean {np.mean(counts):.1f})")
    print(f"ik-geo gen_six_dof (2-D search) on it           {t_gen * 1e6:8.2f} us/target "
          f"(exact solutions on 3 targets: {n_gen}; denavit: {counts[:3]})")
    print(f"ratio denavit / ik-geo on the general 6R: {t_dvg / t_gen:.4f}x")

if __name__ == "__main__":
    main()
