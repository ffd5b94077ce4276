"""Benchmark (not a test): numeric IK success rate and time per solve, denavit vs the Robotics
Toolbox for Python's ``ik_LM`` (its C++ Levenberg-Marquardt), side by side on the same robots.

Targets are reachable by construction: forward kinematics of random configurations drawn
uniformly inside the joint limits; every solve starts from a random configuration inside the
limits (the same start for both solvers). Success is counted by the pose error measured here
with denavit's forward kinematics (which is first checked to agree with the Toolbox's on the same
model): position error <= 1e-9 m AND rotation angle <= 1e-9 rad AND the answer inside the joint
limits. A solver's own success flag is reported alongside but never counted.

Robots: UR5 (``denavit.models.ur5()``; the Toolbox gets a DHRobot built from the same DH table),
Puma 560 (likewise), the Franka Panda (7 arm joints, fingers welded; example-robot-data URDF) and
the KUKA LBR iiwa 14 (the URDF in the Toolbox's ``rtbdata``, as example-robot-data 6.0 has none);
both libraries load the same file.

Usage: ``python benches/ik_compare.py [N]`` (default N = 2000 targets per robot). Build denavit
with ``maturin develop --release`` first; time per solve is wall time of one Python call per
target, single-threaded, for both libraries; denavit's batched (parallel) throughput is shown too.
"""

from __future__ import annotations

import os
import re
import sys
import sysconfig
import tempfile
import time
import warnings

import numpy as np

import denavit

N = int(sys.argv[1]) if len(sys.argv) > 1 else 2000
TOL = 1e-9
ERD = os.path.join(sysconfig.get_paths()["purelib"], "cmeel.prefix", "share", "example-robot-data", "robots")

try:
    import roboticstoolbox as rtb

    RTB_ERROR = None
except Exception as e:  # pragma: no cover - reported in the output
    rtb = None
    RTB_ERROR = f"{type(e).__name__}: {e}"


def pose_error(a, b):
    r = a[:3, :3].T @ b[:3, :3]
    v = np.array([r[2, 1] - r[1, 2], r[0, 2] - r[2, 0], r[1, 0] - r[0, 1]])
    return np.linalg.norm(a[:3, 3] - b[:3, 3]), np.arctan2(0.5 * np.linalg.norm(v), 0.5 * (np.trace(r) - 1.0))


def plain_urdf(path: str) -> str:
    """The URDF with finger joints made fixed and visual/collision elements dropped (the Toolbox
    resolves mesh packages through xacro and fails on ones it cannot find), as a temporary file
    that both libraries load."""
    xml = open(path).read()
    xml = re.sub(r'(<joint\s+name="[^"]*finger[^"]*"\s+type=)"prismatic"', r'\1"fixed"', xml)
    xml = re.sub(r"<visual[\s>].*?</visual>|<collision[\s>].*?</collision>", "", xml, flags=re.S)
    f = tempfile.NamedTemporaryFile("w", suffix=".urdf", delete=False)
    f.write(xml)
    f.close()
    return f.name


def rtb_from_dh(robot: denavit.Robot):
    lo, hi = robot.lower_limits, robot.upper_limits
    links = [
        rtb.RevoluteDH(a=row["a"], alpha=row["alpha"], d=row["d"], offset=row["theta"], qlim=[lo[i], hi[i]])
        for i, row in enumerate(robot.dh_table())
    ]
    return rtb.DHRobot(links, name=robot.name)


def robots():
    out = []
    ur5 = denavit.models.ur5()
    out.append(("UR5", ur5, None, lambda: (rtb_from_dh(ur5), None)))
    puma = denavit.models.puma560()
    out.append(("Puma 560", puma, None, lambda: (rtb_from_dh(puma), None)))
    panda_path = plain_urdf(os.path.join(ERD, "panda_description/urdf/panda.urdf"))
    panda = denavit.Robot.from_urdf(panda_path)
    out.append(("Panda (7)", panda, "panda_link8", lambda: (rtb.Robot.URDF(panda_path), "panda_link8")))
    # example-robot-data 6.0 has no iiwa; the Toolbox's own data package (rtbdata) ships a plain
    # URDF of the LBR iiwa 14 R820.
    try:
        import rtbdata

        iiwa_path = plain_urdf(
            os.path.join(os.path.dirname(rtbdata.__file__), "xacro/kuka_description/kuka_lbr_iiwa/urdf/lbr_iiwa_14_r820.urdf")
        )
        iiwa = denavit.Robot.from_urdf(iiwa_path)
        out.append(("KUKA iiwa", iiwa, "tool0", lambda: (rtb.Robot.URDF(iiwa_path), "tool0")))
    except Exception as e:  # pragma: no cover - reported in the output
        print(f"KUKA iiwa skipped: no URDF ({type(e).__name__}: {e})")
    return out



def main() -> None:
    warnings.simplefilter("ignore", DeprecationWarning)
    print(f"denavit {denavit.__version__}; N = {N} targets per robot; success = pose error <= {TOL:g} m and <= {TOL:g} rad, inside the limits")
    if rtb is None:
        print(f"roboticstoolbox-python could not be imported ({RTB_ERROR}); only denavit is measured")
    else:
        print(f"roboticstoolbox-python {rtb.__version__}: ik_LM (C++), method 'chan', ilimit 30, slimit 100")
    rows = []
    for label, robot, frame, make_rtb in robots():
        rng = np.random.default_rng(2024)
        lo, hi = robot.lower_limits, robot.upper_limits
        lo_s, hi_s = np.maximum(lo, -2 * np.pi), np.minimum(hi, 2 * np.pi)
        q_true = rng.uniform(lo_s, hi_s, size=(N, robot.dof))
        q0 = rng.uniform(lo_s, hi_s, size=(N, robot.dof))
        targets = robot.fk(q_true, frame=frame)

        def score(qs):
            ok = 0
            for t, q in zip(targets, qs):
                if q is None or not np.all(np.isfinite(q)):
                    continue
                if np.any(q < lo - 1e-12) or np.any(q > hi + 1e-12):
                    continue
                ep, eo = pose_error(robot.fk(q, frame=frame), t)
                ok += ep <= TOL and eo <= TOL
            return ok

        # denavit, one call per target (single-threaded), then one batched call.
        t0 = time.perf_counter()
        dq = []
        dflag = 0
        for t, s in zip(targets, q0):
            r = robot.ik(t, q0=s, frame=frame)
            dq.append(r.q)
            dflag += r.success
        dt = (time.perf_counter() - t0) / N
        t0 = time.perf_counter()
        batch = robot.ik(targets, q0=q0, frame=frame)
        dt_batch = (time.perf_counter() - t0) / N
        d_ok = score(dq)
        row = {"robot": label, "dof": robot.dof, "d_ok": d_ok, "d_flag": dflag, "d_us": dt * 1e6, "d_batch_us": dt_batch * 1e6, "d_batch_ok": score(batch.q)}

        if rtb is not None:
            try:
                rr, end = make_rtb()
                # The two models must agree before their answers are compared.
                qa = q_true[:20]
                ta = rr.fkine(qa, end=end).A if end else rr.fkine(qa).A
                ta = np.asarray(ta).reshape(-1, 4, 4)
                mismatch = max(np.abs(a - b).max() for a, b in zip(ta, targets[:20]))
                row["fk_mismatch"] = mismatch
                for name, tol in (("rtb_def", 1e-6), ("rtb_tight", 1e-12)):
                    t0 = time.perf_counter()
                    rq = []
                    flag = 0
                    for t, s in zip(targets, q0):
                        sol = rr.ik_LM(t, end=end, q0=s, tol=tol) if end else rr.ik_LM(t, q0=s, tol=tol)
                        rq.append(np.asarray(sol.q, dtype=float))
                        flag += bool(sol.success)
                    row[name + "_us"] = (time.perf_counter() - t0) / N * 1e6
                    row[name + "_ok"] = score(rq)
                    row[name + "_flag"] = flag
            except Exception as e:  # pragma: no cover - reported in the output
                row["rtb_error"] = f"{type(e).__name__}: {e}"
        rows.append(row)
        print_row(row)

    print()
    print("| robot | dof | denavit success @1e-9 | denavit us/solve | Toolbox ik_LM tol=1e-6 success @1e-9 (own flag) | us/solve | ik_LM tol=1e-12 success @1e-9 (own flag) | us/solve | speed-up vs tol=1e-12 | denavit batched us/solve (all cores) |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        pct = lambda k: f"{100.0 * r[k] / N:.2f}%"
        if "rtb_def_ok" in r:
            rtb_cols = (
                f"{pct('rtb_def_ok')} ({100.0 * r['rtb_def_flag'] / N:.1f}%) | {r['rtb_def_us']:.0f} | "
                f"{pct('rtb_tight_ok')} ({100.0 * r['rtb_tight_flag'] / N:.1f}%) | {r['rtb_tight_us']:.0f} | {r['rtb_tight_us'] / r['d_us']:.2f}x"
            )
        else:
            rtb_cols = f"n/a ({r.get('rtb_error', RTB_ERROR)}) | | | | "
        print(f"| {r['robot']} | {r['dof']} | {pct('d_ok')} | {r['d_us']:.0f} | {rtb_cols} | {r['d_batch_us']:.1f} ({pct('d_batch_ok')}) |")


def print_row(r):
    s = f"{r['robot']:10s} denavit {r['d_ok']}/{N} ({r['d_us']:.0f} us/solve; batched {r['d_batch_us']:.1f} us, {r['d_batch_ok']}/{N})"
    if "rtb_def_ok" in r:
        s += (
            f" | ik_LM tol 1e-6: {r['rtb_def_ok']}/{N} ({r['rtb_def_flag']} flagged, {r['rtb_def_us']:.0f} us)"
            f" | ik_LM tol 1e-12: {r['rtb_tight_ok']}/{N} ({r['rtb_tight_flag']} flagged, {r['rtb_tight_us']:.0f} us)"
            f" | FK mismatch {r['fk_mismatch']:.1e}"
        )
    elif "rtb_error" in r:
        s += f" | Toolbox failed: {r['rtb_error']}"
    print(s, flush=True)


if __name__ == "__main__":
    main()
