#!/usr/bin/env python3
"""Side-by-side benchmark: denavit against Pinocchio (the `pin` wheel), same models, same inputs.

Run from the repository root, in a venv with `pin`, `example-robot-data` and a release build of
denavit (`maturin develop --release`). The C++ side needs Eigen's headers, which the pin wheel
does not ship: found in $EIGEN_INCLUDE, the wheel's prefix or /usr/include/eigen3, else the
`cmeel-eigen` wheel is installed once under target/compare/cmeel-eigen (`pip install --no-deps
--target`, no environment touched; set EIGEN_INCLUDE to skip it):

    python benches/compare.py                 # everything, markdown table on stdout
    python benches/compare.py --robots ur5 --skip-python --skip-batch
    python benches/compare.py --readme        # also rewrite the table in README.md

What it does, in one run:
1. `cargo bench --bench native -- --dump target/compare` writes each robot's model and 64
   configurations as text and times denavit natively (median ns per call).
2. builds `benches/pinocchio_cpp/bench.cpp` against the wheel's headers and libpinocchio
   (no -march=native, to match the wheel's ABI) and times Pinocchio's C++ on the dumped model,
   which has the same joints, order, inertias and frames; check vectors at configuration 0
   confirm both compute the same values.
3. times single calls from Python: `denavit.Robot` against `pinocchio` bindings.
4. times the batch path: denavit batched `fk` / `inverse_dynamics` over N rows against
   `pin.rneaInParallel(2, pin.ModelPool(model, 2), ...)`.
Native runs are pinned to one core (`taskset -c 1`) and alternated `--rounds` times; the best
median per operation counts (other processes on a shared machine only ever add time).
The table reports ratios denavit / Pinocchio (below 1 means denavit is faster).
"""

from __future__ import annotations

import argparse
import datetime
import hashlib
import json
import os
import platform
import re
import resource
import shutil
import subprocess
import sys
import time
from pathlib import Path

# Pinocchio's batch API runs on OpenMP, whose idle threads spin for a while after each parallel
# region (libgomp's default) and would take a core from whatever is timed next: let them sleep.
os.environ.setdefault("OMP_WAIT_POLICY", "PASSIVE")

ROOT = Path(__file__).resolve().parent.parent
OUT = ROOT / "target" / "compare"
ROBOTS = ["ur5", "panda7", "panda9", "talos", "puma560"]
OPS = ["fk_all", "jacobian", "rnea", "crba", "aba", "coriolis", "christoffel", "rnea_derivatives", "aba_derivatives",
       "regressor"]
OP_TITLES = {
    "fk_all": "FK, all frames",
    "jacobian": "end-effector Jacobian",
    "rnea": "RNEA",
    "crba": "CRBA",
    "aba": "ABA",
    "coriolis": "Coriolis matrix",
    "christoffel": "Christoffel symbols",
    "rnea_derivatives": "RNEA derivatives",
    "aba_derivatives": "ABA derivatives",
    "regressor": "joint-torque regressor",
}
ROBOT_TITLES = {
    "ur5": "UR5 (6)",
    "panda7": "Panda, 7 arm joints",
    "panda9": "Panda, 9 joints",
    "talos": "Talos reduced tree ({dof})",
    "puma560": "Puma 560 (DH, 6)",
}
NATIVE_GOAL = 0.8
#: Per-operation native goals (issue #18); operations not listed keep NATIVE_GOAL.
NATIVE_OP_GOALS = {"fk_all": 0.45, "jacobian": 0.5, "rnea": 0.35, "crba": 0.7, "aba": 0.45}


def native_goal(op: str) -> float:
    return NATIVE_OP_GOALS.get(op, NATIVE_GOAL)


#: Robots whose RNEA is compared with its operation-count floor: 6-joint arms, every joint
#: revolute about a coordinate axis of its frame (UR5: y and z; Puma 560's DH frames: z).
FLOOR_ROBOTS = ["ur5", "puma560"]


def rnea_flops(n: int) -> tuple[int, int]:
    """(multiplications, additions) of denavit's RNEA (`src/algorithm/rnea.rs`) on a chain of
    `n` revolute joints about coordinate axes, counted term by term from the code (a subtraction
    or negated product counts as one operation, the `n` sincos calls are not counted: glibc's
    costs about 130 instructions, outside any flop table). Per joint, with `X = (R, p)` the joint
    transform and the inertia held as (m, c, Ic):

    | step                                              | mul | add |
    |---|---:|---:|
    | `X = placement * joint(q)`: two rotation columns mixed by (c, s), sign * s | 13 | 6 |
    | `v = X^-1 v_parent + S qd` (`R^T (v - p x w)`, `R^T w`; one entry)  | 25 | 19 |
    | `a = X^-1 a_parent + S qdd + v x S qd` (4 products of the cross)     | 30 | 25 |
    | `f = I a + v x* (I v)` (two `I v` of 24 + 18, the cross 18 + 12, sum 6) | 66 | 54 |
    | `tau = S^T f + armature qdd + friction(qd)`                          | 3 | 3 |
    | `f_parent += X f` (`R f`, `R n + p x (R f)`, the sum)                | 24 | 24 |
    | per joint                                                            | 161 | 131 |

    The root has no parent velocity (saves 24 + 18), its parent acceleration is `R^T (-g)` (9 + 6
    instead of 24 + 18) and it hands no force on (24 + 24): 161 n - 63 multiplications and
    131 n - 54 additions, 1635 operations for n = 6 (the joint transforms' 13 + 6 per joint are
    the only kinematics the RNEA needs: it runs in local frames and forms no world poses)."""
    return 161 * n - 63, 131 * n - 54


def cpu_ghz() -> float | None:
    """The clock /proc/cpuinfo reports (under a hypervisor the nominal one), in GHz."""
    try:
        for ln in Path("/proc/cpuinfo").read_text().splitlines():
            if ln.startswith("cpu MHz"):
                return float(ln.split(":", 1)[1]) / 1000.0
    except (OSError, ValueError):
        pass
    return None


def floor_rows(native: dict) -> list[str]:
    """The RNEA of each 6-joint arm against its operation-count floor: the flops of
    `rnea_flops` issued at two multiplications and two additions per cycle (an x86-64 core's two
    FP multiply and two FP add pipes, scalar code as built for baseline x86-64), so
    `max(mul, add) / 2` cycles; and at twice that rate (every operation in a 2-wide SSE2 pair)."""
    ghz = cpu_ghz()
    rows = []
    for robot in FLOOR_ROBOTS:
        r = native.get(robot)
        ns = r and r["ops"].get("rnea", {}).get("ns")
        if not ns or not ghz or r["dof"] != 6:
            continue
        mul, add = rnea_flops(r["dof"])
        scalar = max(mul, add) / 2 / ghz
        packed = scalar / 2
        title = ROBOT_TITLES.get(robot, robot).format(dof=r["dof"])
        rows.append(
            f"| {title} | {mul} + {add} | {scalar:.0f} | {packed:.0f} | {ns:.0f} | {ns / scalar:.2f} | "
            f"{'yes' if ns <= 3 * scalar else '**no**'} | {ns / packed:.2f} | {'yes' if ns <= 3 * packed else '**no**'} |"
        )
    if not rows:
        return []
    return [
        "",
        f"RNEA against its operation-count floor (native, the same run; clock {ghz:.2f} GHz as "
        "/proc/cpuinfo reports it). Floor = the multiplications and additions of denavit's RNEA on "
        "a chain of revolute joints about coordinate axes (161 n - 63 and 131 n - 54, counted term by "
        "term in `rnea_flops` of benches/compare.py; sincos not counted) issued at 2 multiplications + "
        "2 additions per cycle (scalar), or twice that (every operation paired in 2-wide SSE2).",
        "",
        "| robot | mul + add | floor, scalar (ns) | floor, 2-wide (ns) | denavit (ns) | / scalar floor | within 3x | / 2-wide floor | within 3x |",
        "|---|---:|---:|---:|---:|---:|:-:|---:|:-:|",
        *rows,
        "",
        "What separates the RNEA from its floor (printed whether or not a goal is missed): " + FLOOR_GAP,
    ]
PYTHON_GOAL = 0.6
#: Operations whose Python goal differs from PYTHON_GOAL (issue #15: the derivatives, 0.8x per call).
PYTHON_OP_GOALS = {"rnea_derivatives": 0.8, "aba_derivatives": 0.8}


def py_goal(op: str) -> float:
    return PYTHON_OP_GOALS.get(op, PYTHON_GOAL)
BATCH_GOAL = 0.4  # issue 18: batched RNEA and FK per configuration <= 0.4 x Pinocchio's rneaInParallel
#: Where the RNEA's time goes beyond the operation-count floor (callgrind, UR5).
FLOOR_GAP = (
    "the UR5 call executes 2680 instructions (was 3982 before the AVX2 passes on [x, y, z, 0] "
    "registers with a chain's v, a and f carried in registers; no FMA, so bit for bit the portable "
    "kernel; with FMA 2519). Against the scalar floor that is below 2x. Against the 2-wide floor "
    "the rest is: a lane of four idle in every vector operation; the shuffles of that layout "
    "(3 permutes per cross product, 3 broadcasts per rotation, one 3x3 transpose per joint: about "
    "400 instructions); about 650 integer and branch instructions (joint-kind dispatch, parent "
    "tests, bounds checks, the kinematics' lane loop); sin_cos4 (about 250, not counted in the "
    "floor) and the scalar joint transforms of the local kinematics. Fusing the kinematics into "
    "the forward pass (sin_cos4 inside the loop, transforms in registers) measured the same time "
    "with 6 % more instructions (register spills)."
)
#: Why a native row misses its goal, where we know (ARCHITECTURE.md, Performance, has the detail).
NATIVE_NOTES = {
    "fk_all": "placement shapes are found when the model is made (identity, rotation about x/y/z, "
    "zero translation): a joint on an identity placement mixes two columns of its parent's "
    "rotation (12 mul), a frame on its joint is a copy and other frames skip their exact zeros; "
    "what is left (callgrind, Puma 560: 1736 instructions per call) is sin/cos of every joint "
    "(sin_cos4, about 175 instructions per group of four joints: a fifth of the call), the dense "
    "world product of a joint on a rotated placement (27 + 9 mul, 18 + 9 add: about 60 "
    "instructions, 2-wide), and 24 stores per joint (parent_from_joint and world_from_joint, "
    "as Pinocchio's liMi and oMi); Pinocchio pays the same dense products and a full product per "
    "frame",
    "jacobian": "the kinematics along the support (sincos again about a third: 786 of 2440 "
    "instructions on UR5) and one cross product per column",
    "rnea": "see the floor table and what follows it",
    "aba": "the backward pass (6x6 articulated inertias moved by act_inertia_blocks, rank-1 "
    "updates) is most of the call; first and last passes on AVX2 registers like the RNEA's "
    "executed 6 % fewer instructions but measured 3-10 % slower (reverted)",
    "crba": "denavit now executes fewer instructions than Pinocchio's crba LOCAL (callgrind on UR5: "
    "4049 against 5658 measured in the second pass) at a lower IPC; tried without gain: fusing the "
    "kinematics and inertia loops, full 3x3 products, a polynomial sincos, a local-frame composite "
    "scheme (8-15 % slower)",
    "regressor": "each body's 10 columns in world axes in closed form (about 250 flops per body) and "
    "42 multiply-adds per (joint, ancestor) pair; the zero fill of the dense n x 10n output (a "
    "memset, as Pinocchio's setZero) is about 16 % of a Talos call (perf)",
    "christoffel": "the two n^3 outputs (dD/dq and the symbols) are zeroed every call (a memset of "
    "2 x 256 KB on Talos, about a third of the call), where Pinocchio writes only the entries on "
    "a common support into tensors zeroed once; the non-zero entries are visited only for joints "
    "on one root path",
}


def cmeel_prefix() -> Path:
    import pinocchio

    p = Path(pinocchio.__file__).resolve()
    for parent in p.parents:
        if parent.name == "cmeel.prefix":
            return parent
    raise SystemExit("cannot find the cmeel prefix of the pin wheel")


def robots_dir() -> Path:
    return cmeel_prefix() / "share" / "example-robot-data" / "robots"


def pin_cmd(cmd: list[str]) -> list[str]:
    if shutil.which("taskset") and (os.cpu_count() or 1) > 1:
        return ["taskset", "-c", "1", *cmd]
    return cmd


#: The Eigen release Pinocchio's wheels are built against (eigenpy's build requirement).
EIGEN_WHEEL = "cmeel-eigen==3.4.1"


def eigen_include(p: Path) -> Path:
    """A directory holding `Eigen/Core`: $EIGEN_INCLUDE, the pin wheel's own prefix, or the
    `cmeel-eigen` wheel installed once under target/compare/cmeel-eigen (`pip install --no-deps
    --target`, touching no environment). The pin wheel ships no Eigen headers, and
    `benches/pinocchio_cpp` needs them."""
    env = os.environ.get("EIGEN_INCLUDE")
    local = OUT / "cmeel-eigen" / "cmeel.prefix" / "include" / "eigen3"
    for d in [Path(env)] if env else [p / "include" / "eigen3", local, Path("/usr/include/eigen3")]:
        if (d / "Eigen" / "Core").exists():
            return d
    if env:
        raise SystemExit(f"EIGEN_INCLUDE={env} holds no Eigen/Core")
    print(f"installing {EIGEN_WHEEL} under {local.parents[2].relative_to(ROOT)} (Eigen headers for the C++ bench)",
          file=sys.stderr)
    subprocess.run([sys.executable, "-m", "pip", "install", "--quiet", "--no-deps", "--target",
                    str(local.parents[2]), EIGEN_WHEEL], check=True)
    if not (local / "Eigen" / "Core").exists():
        raise SystemExit(f"{EIGEN_WHEEL} did not provide {local / 'Eigen' / 'Core'}")
    return local


def build_cpp() -> Path:
    """Compile the Pinocchio C++ bench (skipped when source and command are unchanged)."""
    src = ROOT / "benches" / "pinocchio_cpp" / "bench.cpp"
    exe = OUT / "pin_bench"
    stamp = OUT / "pin_bench.stamp"
    OUT.mkdir(parents=True, exist_ok=True)
    p = cmeel_prefix()
    eigen = eigen_include(p)
    defs = [
        "PINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION",
        "BOOST_MPL_LIMIT_LIST_SIZE=30",
        "BOOST_MPL_LIMIT_VECTOR_SIZE=30",
        "BOOST_MPL_CFG_NO_PREPROCESSED_HEADERS",
        "BOOST_FUSION_INVOKE_MAX_ARITY=12",
    ]
    cmd = [
        os.environ.get("CXX", "g++"), "-std=c++17", "-O3", "-DNDEBUG",
        *[f"-D{d}" for d in defs],
        f"-I{p / 'include'}", f"-I{eigen}",
        str(src), "-o", str(exe),
        f"-L{p / 'lib'}", "-lpinocchio_default", "-lboost_serialization", f"-Wl,-rpath,{p / 'lib'}",
    ]
    key = hashlib.sha256(src.read_bytes() + " ".join(cmd).encode()).hexdigest()
    if exe.exists() and stamp.exists() and stamp.read_text() == key:
        return exe
    print("building", exe.relative_to(ROOT), "(a few minutes)", file=sys.stderr)
    subprocess.run(cmd, check=True)
    stamp.write_text(key)
    return exe


def native_exe(profile: str | None = None) -> Path:
    """Build `benches/native.rs` (bench profile, or `profile`) and return its executable."""
    r = subprocess.run(
        ["cargo", "bench", "--bench", "native", "--no-run", "--message-format=json",
         *(["--profile", profile] if profile else [])],
        cwd=ROOT, check=True, capture_output=True, text=True,
    )
    for line in r.stdout.splitlines():
        msg = json.loads(line)
        if msg.get("reason") == "compiler-artifact" and msg.get("target", {}).get("name") == "native" and msg.get("executable"):
            return Path(msg["executable"])
    raise SystemExit("cannot find the native bench executable")


def last_native_exe(profile: str | None = None) -> Path:
    target = Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target"))
    exes = [p for p in (target / (profile or "release") / "deps").glob("native-*") if p.suffix == "" and os.access(p, os.X_OK)]
    if not exes:
        raise SystemExit("no native bench built yet: run without --no-build")
    return max(exes, key=lambda p: p.stat().st_mtime)


def run_json(cmd: list[str], env: dict | None = None) -> dict:
    r = subprocess.run(cmd, check=True, capture_output=True, text=True, env=env)
    return json.loads(r.stdout.strip().splitlines()[-1])


def best_of(runs: list[dict]) -> dict:
    """Per robot and op, the smallest median over the rounds."""
    out = json.loads(json.dumps(runs[0]))
    for run in runs[1:]:
        for robot, rr in run.items():
            for op, v in rr["ops"].items():
                cur = out[robot]["ops"][op]
                cur["ns"] = min(cur["ns"], v["ns"])
    return out


def close(a: list[float], b: list[float], tol: float = 1e-6) -> bool:
    if len(a) != len(b):
        return False
    scale = max([1.0] + [abs(x) for x in b])
    return all(abs(x - y) <= tol * scale for x, y in zip(a, b))


# --- models for Python --------------------------------------------------------------------------


def read_conf(path: Path):
    import numpy as np

    lines = path.read_text().splitlines()
    n = int(lines[0].split()[3])
    rows = np.array([[float(x) for x in ln.split()] for ln in lines[1:]])
    return rows[:, :n].copy(), rows[:, n:2 * n].copy(), rows[:, 2 * n:].copy()


def pin_model_from_dump(path: Path):
    """The same construction as benches/pinocchio_cpp/bench.cpp, through the Python bindings."""
    import numpy as np
    import pinocchio as pin

    model = pin.Model()
    frames = []
    names = []
    ee = 0
    for ln in path.read_text().splitlines():
        t = ln.split()
        if t[0] == "name":
            model.name = t[1]
        elif t[0] == "gravity":
            model.gravity = pin.Motion(np.array([float(x) for x in t[1:4]]), np.zeros(3))
        elif t[0] == "joint":
            name, kind, parent = t[1], t[2], int(t[3])
            x = [float(v) for v in t[4:]]
            axis, rot, p = np.array(x[0:3]), np.array(x[3:12]).reshape(3, 3), np.array(x[12:15])
            mass, com = x[15], np.array(x[16:19])
            ixx, ixy, ixz, iyy, iyz, izz = x[19:25]
            ic = np.array([[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]])
            unit = [k for k in range(3) if np.array_equal(axis, np.eye(3)[k])]
            if kind == "R":
                jm = [pin.JointModelRX, pin.JointModelRY, pin.JointModelRZ][unit[0]]() if unit else pin.JointModelRevoluteUnaligned(axis)
            else:
                jm = [pin.JointModelPX, pin.JointModelPY, pin.JointModelPZ][unit[0]]() if unit else pin.JointModelPrismaticUnaligned(axis)
            jid = model.addJoint(parent + 1, jm, pin.SE3(rot, p), name)
            model.appendBodyToJoint(jid, pin.Inertia(mass, com, ic), pin.SE3.Identity())
        elif t[0] == "frame":
            x = [float(v) for v in t[3:]]
            pl = pin.SE3(np.array(x[0:9]).reshape(3, 3), np.array(x[9:12]))
            frames.append(model.addFrame(pin.Frame(t[1], int(t[2]) + 1, pl, pin.FrameType.OP_FRAME)))
            names.append(t[1])
        elif t[0] == "ee":
            ee = frames[int(t[1])]
            model_ee_name = names[int(t[1])]
    pin_model_from_dump.ee_name = model_ee_name
    return model, ee


def denavit_robot(name: str):
    import denavit

    if name == "puma560":
        return denavit.Robot.builtin("puma560")
    rd = robots_dir()
    rel = {
        "ur5": "ur_description/urdf/ur5_robot.urdf",
        "panda7": "panda_description/urdf/panda.urdf",
        "panda9": "panda_description/urdf/panda.urdf",
        "talos": "talos_data/robots/talos_reduced.urdf",
    }[name]
    xml = (rd / rel).read_text()
    if name == "panda7":  # the same edit as benches/common/mod.rs
        for j in ("panda_finger_joint1", "panda_finger_joint2"):
            xml = xml.replace(f'name="{j}" type="prismatic"', f'name="{j}" type="fixed"')
    return denavit.Robot.from_urdf_string(xml)


def first_attr(obj, names):
    for n in names:
        if hasattr(obj, n):
            return getattr(obj, n)
    return None


def time_py_interleaved(fs: list, k: int, number: int = 2000, repeat: int = 15) -> list:
    """Median ns per call of each f(i), timed in alternating loops (f0, f1, ..., f0, f1, ...)
    so that a slow phase of a shared machine falls on every candidate alike."""
    for f in fs:
        for i in range(200):
            f(i % k)
    samples = [[] for _ in fs]
    for _ in range(repeat):
        for f, s in zip(fs, samples):
            t = time.perf_counter_ns()
            for i in range(number):
                f(i % k)
            s.append((time.perf_counter_ns() - t) / number)
    return [sorted(s)[len(s) // 2] for s in samples]


def python_rows(name: str) -> dict:
    """ns per single call from Python, denavit and pinocchio, per op (None where missing)."""
    import numpy as np
    import pinocchio as pin

    Q, V, A = read_conf(OUT / f"{name}.conf")
    k = len(Q)
    Ql, Vl, Al = list(Q), list(V), list(A)
    model, ee = pin_model_from_dump(OUT / f"{name}.model")
    data = model.createData()
    robot = denavit_robot(name)
    robot.end_effector = pin_model_from_dump.ee_name  # the benchmarked frame (see benches/common)
    # each function bound once (as denavit's bound methods are below), so neither side pays a
    # module-attribute lookup per call
    pin_calls = {
        "fk_all": lambda i, f=pin.framesForwardKinematics: f(model, data, Ql[i]),
        "jacobian": lambda i, f=pin.computeFrameJacobian, lwa=pin.LOCAL_WORLD_ALIGNED: f(model, data, Ql[i], ee, lwa),
        "rnea": lambda i, f=pin.rnea: f(model, data, Ql[i], Vl[i], Al[i]),
        "crba": lambda i, f=pin.crba: f(model, data, Ql[i]),
        "aba": lambda i, f=pin.aba: f(model, data, Ql[i], Vl[i], Al[i]),
        "coriolis": lambda i, f=pin.computeCoriolisMatrix: f(model, data, Ql[i], Vl[i]),
        "christoffel": None,  # no Python binding of ComputeRNEASecondOrderDerivatives in pin 4.1
        "rnea_derivatives": lambda i, f=pin.computeRNEADerivatives: f(model, data, Ql[i], Vl[i], Al[i]),
        "aba_derivatives": lambda i, f=pin.computeABADerivatives: f(model, data, Ql[i], Vl[i], Al[i]),
        "regressor": lambda i, f=pin.computeJointTorqueRegressor: f(model, data, Ql[i], Vl[i], Al[i]),
    }
    den = {
        "fk_all": first_attr(robot, ["fk_frames", "fk_all"]),
        "jacobian": first_attr(robot, ["jacobian", "frame_jacobian"]),
        "rnea": first_attr(robot, ["inverse_dynamics", "rnea"]),
        "crba": first_attr(robot, ["mass_matrix", "crba"]),
        "aba": first_attr(robot, ["forward_dynamics", "aba"]),
        "coriolis": first_attr(robot, ["coriolis_matrix", "coriolis"]),
        "christoffel": first_attr(robot, ["christoffel_symbols", "christoffel"]),
        "rnea_derivatives": first_attr(robot, ["inverse_dynamics_derivatives"]),
        "aba_derivatives": first_attr(robot, ["forward_dynamics_derivatives"]),
        "regressor": first_attr(robot, ["regressor"]),
    }
    # the joint-space arguments of each call: (q,), (q, v) or (q, v, a)
    arity = {"fk_all": 1, "jacobian": 1, "rnea": 3, "crba": 1, "aba": 3, "coriolis": 2,
             "christoffel": 1, "rnea_derivatives": 3, "aba_derivatives": 3, "regressor": 3}

    def direct(dc, n, buf=None):
        """A loop body that calls dc the way the Pinocchio bodies above call Pinocchio: direct
        positional arguments (and a literal `out=` keyword), never `dc(*args, **kw)`, whose
        tuple and keyword-dict unpacking costs about 300 ns per call on its own."""
        if buf is None:
            return [lambda i: dc(Ql[i]), lambda i: dc(Ql[i], Vl[i]),
                    lambda i: dc(Ql[i], Vl[i], Al[i])][n - 1]
        return [lambda i: dc(Ql[i], out=buf), lambda i: dc(Ql[i], Vl[i], out=buf),
                lambda i: dc(Ql[i], Vl[i], Al[i], out=buf)][n - 1]
    out = {}
    for op in OPS:
        pc, dc = pin_calls[op], den[op]
        # the calls of one operation are timed interleaved (Pinocchio, denavit, denavit out=)
        fs, slots = [], []
        if pc:
            fs.append(pc)
            slots.append("pinocchio")
        if dc is not None:
            try:
                call = direct(dc, arity[op])
                res = call(0)
                fs.append(call)
                slots.append("denavit")
                # the same call writing into a preallocated array (as Pinocchio writes into data);
                # tuple-valued calls (the derivatives) have no out=
                if isinstance(res, np.ndarray):
                    call = direct(dc, arity[op], np.empty_like(res))
                    call(0)
                    fs.append(call)
                    slots.append("denavit_out")
            except Exception as e:  # an op whose signature differs is reported, not fatal
                print(f"python {name} {op}: {e}", file=sys.stderr)
        row = {"denavit": None, "denavit_out": None, "pinocchio": None}
        row.update(zip(slots, time_py_interleaved(fs, k)))
        out[op] = row
    return out


def batch_one_thread(name: str, n: int) -> float | None:
    """The same batched inverse_dynamics with rayon on one thread (a child process: rayon's pool
    size is fixed at its first use), ns per row."""
    env = dict(os.environ, RAYON_NUM_THREADS="1")
    cmd = [sys.executable, str(Path(__file__).resolve()), "--batch-child", name, "--batch-n", str(n)]
    try:
        r = subprocess.run(cmd, env=env, check=True, capture_output=True, text=True)
        return json.loads(r.stdout.strip().splitlines()[-1])["denavit_rnea"]
    except (subprocess.CalledProcessError, ValueError, KeyError, IndexError) as e:
        print(f"one-thread batch for {name} failed: {e}", file=sys.stderr)
        return None


def batch_rows(name: str, n: int) -> dict:
    """Batch path: wall time per configuration for N rows, plus peak-memory growth."""
    import numpy as np
    import pinocchio as pin

    Q0, V0, A0 = read_conf(OUT / f"{name}.conf")
    reps = -(-n // len(Q0))
    Q = np.ascontiguousarray(np.tile(Q0, (reps, 1))[:n])
    V = np.ascontiguousarray(np.tile(V0, (reps, 1))[:n])
    A = np.ascontiguousarray(np.tile(A0, (reps, 1))[:n])
    model, _ = pin_model_from_dump(OUT / f"{name}.model")
    robot = denavit_robot(name)
    out = {}

    def best(f, r=7):
        ts = []
        for _ in range(r):
            t = time.perf_counter()
            f()
            ts.append(time.perf_counter() - t)
        return min(ts) * 1e9 / n

    pool = pin.ModelPool(model, 2)
    QT, VT, AT = np.asfortranarray(Q.T), np.asfortranarray(V.T), np.asfortranarray(A.T)
    TAU = np.zeros((model.nv, n), order="F")
    out["pin_rnea_parallel2"] = best(lambda: pin.rneaInParallel(2, pool, QT, VT, AT, TAU))
    rss0 = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    idyn = first_attr(robot, ["inverse_dynamics", "rnea"])
    if idyn is not None:
        tau = idyn(Q, V, A)
        err = float(np.abs(tau - TAU.T).max())
        out["rnea_max_abs_diff"] = err
        c0, w0 = time.process_time(), time.perf_counter()
        out["denavit_rnea"] = best(lambda: idyn(Q, V, A))
        out["cpu_per_wall"] = (time.process_time() - c0) / (time.perf_counter() - w0)
        out["outputs_mb"] = tau.nbytes / 2**20
    out["denavit_fk"] = best(lambda: robot.fk(Q))
    # The lane kernels (several configurations per vector) against the one-configuration-per-call
    # batch they replace (DENAVIT_SIMD=0, read at each call), interleaved round by round with
    # rneaInParallel so that the machine's load hits all three alike.
    if idyn is not None:
        prev = os.environ.get("DENAVIT_SIMD")
        keys = ["pin", "rnea_simd", "rnea_scalar", "fk_simd", "fk_scalar"]
        rounds = {k: [] for k in keys}
        for _ in range(5):
            for k in keys:
                if k.endswith("scalar"):
                    os.environ["DENAVIT_SIMD"] = "0"
                elif prev is None:
                    os.environ.pop("DENAVIT_SIMD", None)
                else:
                    os.environ["DENAVIT_SIMD"] = prev
                if k == "pin":
                    f = lambda: pin.rneaInParallel(2, pool, QT, VT, AT, TAU)
                elif k.startswith("rnea"):
                    f = lambda: idyn(Q, V, A)
                else:
                    f = lambda: robot.fk(Q)
                rounds[k].append(best(f, r=3))
        if prev is None:
            os.environ.pop("DENAVIT_SIMD", None)
        else:
            os.environ["DENAVIT_SIMD"] = prev
        out["side_by_side"] = {k: min(v) for k, v in rounds.items()}
        out["side_by_side_rounds"] = rounds
    rss1 = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    out["peak_rss_growth_mb"] = (rss1 - rss0) / 1024
    out["inputs_mb"] = 3 * Q.nbytes / 2**20
    return out


# --- table --------------------------------------------------------------------------------------


def best_python(pr: dict):
    """The faster of denavit's two Python timings (new array, `out=`), or None."""
    ts = [x for x in (pr.get("denavit"), pr.get("denavit_out")) if x is not None]
    return min(ts) if ts else None


def ratio(a, b):
    return None if a is None or b is None or b == 0 else a / b


def fmt(r, goal):
    if r is None:
        return "n/a", ""
    return f"{r:.2f}", ("yes" if r <= goal else "**no**")


def machine() -> str:
    cpu = "unknown CPU"
    try:
        for ln in Path("/proc/cpuinfo").read_text().splitlines():
            if ln.startswith("model name"):
                cpu = ln.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    return f"{cpu}, nproc = {os.cpu_count()}, {platform.system()} {platform.machine()}"


def table(native: dict, pinc: dict, py: dict, batch: dict, mism: list[str]) -> str:
    lines = [
        f"Measured {datetime.datetime.now(datetime.timezone.utc):%Y-%m-%d %H:%M} UTC on {machine()}; "
        "native rows pinned to one core. Ratio = denavit time / Pinocchio time (lower is better; "
        f"goals: native FK <= {NATIVE_OP_GOALS['fk_all']}, Jacobian <= {NATIVE_OP_GOALS['jacobian']}, "
        f"RNEA <= {NATIVE_OP_GOALS['rnea']}, CRBA <= {NATIVE_OP_GOALS['crba']}, ABA <= {NATIVE_OP_GOALS['aba']}, "
        f"other native rows <= {NATIVE_GOAL}, Python <= {PYTHON_GOAL}, derivatives from Python <= "
        f"{PYTHON_OP_GOALS['rnea_derivatives']}).",
        "",
        "| robot | operation | native ratio (vs Pinocchio C++) | goal met | Python ratio (vs Pinocchio Python) | with `out=` | goal met |",
        "|---|---|---:|:-:|---:|---:|:-:|",
    ]
    for robot in native:
        dof = native[robot]["dof"]
        title = ROBOT_TITLES.get(robot, robot).format(dof=dof)
        for op in OPS:
            n_ns = native[robot]["ops"].get(op, {}).get("ns")
            p_ns = pinc.get(robot, {}).get("ops", {}).get(op, {}).get("ns")
            rn, gn = fmt(ratio(n_ns, p_ns), native_goal(op))
            pr = py.get(robot, {}).get(op, {})
            rp, _ = fmt(ratio(pr.get("denavit"), pr.get("pinocchio")), PYTHON_GOAL)
            ro, _ = fmt(ratio(pr.get("denavit_out"), pr.get("pinocchio")), PYTHON_GOAL)
            _, gp = fmt(ratio(best_python(pr), pr.get("pinocchio")), py_goal(op))
            lines.append(f"| {title} | {OP_TITLES[op]} | {rn} | {gn} | {rp} | {ro} | {gp} |")
    misses = []
    for robot in native:
        title = ROBOT_TITLES.get(robot, robot).format(dof=native[robot]["dof"])
        for op in OPS:
            n_ns = native[robot]["ops"].get(op, {}).get("ns")
            p_ns = pinc.get(robot, {}).get("ops", {}).get(op, {}).get("ns")
            pr = py.get(robot, {}).get(op, {})
            best = best_python(pr)
            r_py = ratio(best, pr.get("pinocchio"))
            goal = py_goal(op)
            if r_py is not None and r_py > goal and n_ns and p_ns:
                # what a call costs beyond the computation itself, for both libraries
                d_over, p_over = best - n_ns, pr["pinocchio"] - p_ns
                need = goal * pr["pinocchio"] - d_over
                misses.append(
                    f"- {title}, {OP_TITLES[op]} from Python: denavit's binding costs {d_over:.0f} ns per call "
                    f"beyond the native {n_ns:.0f} ns (Pinocchio's {p_over:.0f} ns beyond {p_ns:.0f}); "
                    + (f"{goal}x would need the native call under {need:.0f} ns"
                       if need > 0 else f"{goal}x is below denavit's binding cost alone")
                    + (" (and Pinocchio's call returns nothing: its poses stay in data.oMf, while "
                       "fk_frames returns a new (nframes, 4, 4) array or fills `out=`)" if op == "fk_all" else "")
                    + "."
                )
    native_misses = []
    for op in OPS:  # one line per operation, listing the robots where it misses
        where = []
        for robot in native:
            title = ROBOT_TITLES.get(robot, robot).format(dof=native[robot]["dof"])
            r_n = ratio(native[robot]["ops"].get(op, {}).get("ns"), pinc.get(robot, {}).get("ops", {}).get(op, {}).get("ns"))
            if r_n is not None and r_n > native_goal(op):
                where.append(f"{title} {r_n:.2f}")
        if where:
            native_misses.append(f"- {OP_TITLES[op]}, native ({', '.join(where)}): " + NATIVE_NOTES.get(op, "not analysed yet") + ".")
    misses = native_misses + misses
    lines += floor_rows(native)
    if misses:
        lines += ["", "What stands in the way, per row that misses its goal (from the same run):", ""] + misses
    if batch:
        lines += [
            "",
            "Batches from Python (N rows, 2 threads): time per row relative to "
            "`pin.rneaInParallel(2, pin.ModelPool(model, 2), ...)` (goal <= 0.8), and throughput "
            "relative to the single-core native rate (goal >= 1.6).",
            "",
            "| robot | N | batched inverse_dynamics / rneaInParallel | goal met | speed-up over 1-core native RNEA | goal met | speed-up over the same batch on 1 thread | CPU time / wall time | batched fk / rneaInParallel | peak RSS growth / inputs + outputs |",
            "|---|---:|---:|:-:|---:|:-:|---:|---:|---:|---:|",
        ]
        notes = []
        for robot, b in batch.items():
            d = b.get("denavit_rnea")
            rb, gb = fmt(ratio(d, b["pin_rnea_parallel2"]), BATCH_GOAL)
            single = native.get(robot, {}).get("ops", {}).get("rnea", {}).get("ns")
            sp = None if d is None or single is None else single / d
            sps = "n/a" if sp is None else f"{sp:.2f}"
            gs = "" if sp is None else ("yes" if sp >= 1.6 else "**no**")
            t1 = b.get("denavit_rnea_1thread")
            s1 = "n/a" if t1 is None or d is None else f"{t1 / d:.2f}"
            cpu = b.get("cpu_per_wall")
            cpus = "n/a" if cpu is None else f"{cpu:.2f}"
            rf = ratio(b.get("denavit_fk"), b["pin_rnea_parallel2"])
            mem = f"{b['peak_rss_growth_mb']:.0f} / {b['inputs_mb'] + b.get('outputs_mb', 0):.0f} MB"
            lines.append(f"| {robot} | {b['n']} | {rb} | {gb} | {sps} | {gs} | {s1} | {cpus} | {'n/a' if rf is None else f'{rf:.2f}'} | {mem} |")
        for robot, b in batch.items():
            d, t1 = b.get("denavit_rnea"), b.get("denavit_rnea_1thread")
            single = native.get(robot, {}).get("ops", {}).get("rnea", {}).get("ns")
            if d and t1 and single and single / d < 1.6:
                notes.append(
                    f"- {robot}: the batch scales {t1 / d:.2f}x from one thread to two, but one row of a "
                    f"batch on one thread costs {t1:.0f} ns against {single:.0f} ns for the native call "
                    f"timed alone (hot caches, the same 64 configurations, best of rounds), so two cores "
                    f"give {single / d:.2f}x the single-call rate. Of that per-row gap, about 20 ns on UR5 "
                    f"is the rows' trip through memory (a 1,024-row batch, which stays in cache, was "
                    f"measured separately at 411 ns a row on one thread against 432 ns for 100,000 rows); "
                    f"the rest is not analysed yet."
                )
        if notes:
            lines += ["", "What stands in the way of the 1.6x:", ""] + notes
        lines += [
            "",
            "Batches, side by side (issue 18: per configuration <= 0.4 of `rneaInParallel`, 2 threads; "
            "5 interleaved rounds, best of each): SIMD = several configurations per vector "
            "(`algorithm::simd`), scalar = one configuration per call (`DENAVIT_SIMD=0`).",
            "",
            "| robot | N | rneaInParallel ns/row | RNEA SIMD / pin | RNEA scalar / pin | goal met | FK SIMD / pin | FK scalar / pin | goal met | SIMD speed-up RNEA | SIMD speed-up FK |",
            "|---|---:|---:|---:|---:|:-:|---:|---:|:-:|---:|---:|",
        ]
        for robot, b in batch.items():
            s = b.get("side_by_side")
            if not s:
                continue
            p = s["pin"]
            rs, gr = fmt(ratio(s["rnea_simd"], p), BATCH_GOAL)
            fs, gf = fmt(ratio(s["fk_simd"], p), BATCH_GOAL)
            lines.append(
                f"| {robot} | {b['n']} | {p:.0f} | {rs} | {s['rnea_scalar'] / p:.2f} | {gr} | {fs} | "
                f"{s['fk_scalar'] / p:.2f} | {gf} | {s['rnea_scalar'] / s['rnea_simd']:.2f} | "
                f"{s['fk_scalar'] / s['fk_simd']:.2f} |"
            )
    if mism:
        lines += ["", "Check vectors that disagree (denavit vs Pinocchio at configuration 0): " + ", ".join(mism)]
    return "\n".join(lines)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--robots", default=",".join(ROBOTS))
    ap.add_argument("--rounds", type=int, default=3, help="alternating native rounds (best median counts)")
    ap.add_argument("--batch-n", type=int, default=100_000)
    ap.add_argument("--batch-robots", default="ur5,panda9")
    ap.add_argument("--no-build", action="store_true", help="use the last built native bench as it is")
    ap.add_argument("--cargo-profile", help="build the native bench with this cargo profile (e.g. `quick`, "
                    "thin LTO, for iterating) instead of `bench` (fat LTO, as shipped)")
    ap.add_argument("--skip-python", action="store_true")
    ap.add_argument("--skip-batch", action="store_true")
    ap.add_argument("--readme", action="store_true", help="rewrite the table between the markers in README.md")
    ap.add_argument("--json", type=Path, default=OUT / "results.json")
    ap.add_argument("--batch-child", help=argparse.SUPPRESS)  # internal: one batch run, JSON out
    a = ap.parse_args()
    if a.batch_child:
        print(json.dumps(batch_rows(a.batch_child, a.batch_n)))
        return
    robots = a.robots.split(",")
    env = dict(os.environ, DENAVIT_ROBOTS=str(robots_dir()))
    cpp = build_cpp()
    nat = last_native_exe(a.cargo_profile) if a.no_build else native_exe(a.cargo_profile)
    # the first native run also dumps the models and configurations for the C++ side
    native_runs = [run_json(pin_cmd([str(nat), "--dump", str(OUT), "--robots", a.robots]), env)]
    present = [r for r in robots if r in native_runs[0]]
    pin_runs = []
    for k in range(a.rounds):
        pin_runs.append(run_json(pin_cmd([str(cpp), str(OUT), *present])))
        if k + 1 < a.rounds:
            native_runs.append(run_json(pin_cmd([str(nat), "--robots", a.robots]), env))
    native, pinc = best_of(native_runs), best_of(pin_runs)
    mism = []
    for r in present:
        for op, v in native[r]["ops"].items():
            pv = pinc[r]["ops"].get(op)
            if pv is not None and not close(v["check"], pv["check"]):
                mism.append(f"{r}/{op}")
    py = {} if a.skip_python else {r: python_rows(r) for r in present}
    batch = {}
    if not a.skip_batch:
        for r in a.batch_robots.split(","):
            if r in present:
                batch[r] = dict(batch_rows(r, a.batch_n), n=a.batch_n)
                batch[r]["denavit_rnea_1thread"] = batch_one_thread(r, a.batch_n)
    t = table(native, pinc, py, batch, mism)
    print(t)
    a.json.parent.mkdir(parents=True, exist_ok=True)
    a.json.write_text(json.dumps({"native": native, "pinocchio_cpp": pinc, "python": py, "batch": batch, "mismatch": mism}, indent=1))
    if a.readme:
        readme = ROOT / "README.md"
        s = readme.read_text()
        begin, end = "<!-- compare-table-begin -->", "<!-- compare-table-end -->"
        if begin in s and end in s:
            s = re.sub(re.escape(begin) + ".*?" + re.escape(end), lambda _: f"{begin}\n{t}\n{end}", s, flags=re.S)
            readme.write_text(s)


if __name__ == "__main__":
    main()
