"""Robot.ik_all solved from the geometry on real URDFs (example-robot-data's UR5, UR10, UR3,
Kinova j2s6s200, Panda with joint 7 locked) and a KUKA iiwa built from its published DH: every
solution reproduces the target (Pinocchio's FK for the URDFs), the generating q is among them,
and a dense numeric multistart (denavit's numeric ik from hundreds of random starts) finds no
solution ik_all missed."""

from __future__ import annotations

import json
import os

import numpy as np
import pytest

import denavit
from denavit import models
from conftest import erd_urdf, pin_q


def pose_error(a, b):
    r = a[:3, :3].T @ b[:3, :3]
    v = np.array([r[2, 1] - r[1, 2], r[0, 2] - r[2, 0], r[1, 0] - r[0, 1]])
    return np.linalg.norm(a[:3, 3] - b[:3, 3]), np.arcsin(min(1.0, 0.5 * np.linalg.norm(v)))


def wrapped(a, b, revolute):
    d = a - b
    d = np.where(revolute, np.angle(np.exp(1j * d)), d)
    return np.max(np.abs(d), axis=-1)


def check(robot, frame=None, locked=None, targets=4, starts=200, seed=0, chain=None, pin_model=None, solver=None):
    rng = np.random.default_rng(seed)
    rev = np.array([t == "revolute" for t in robot.joint_types])
    lo = np.maximum(robot.lower_limits, -np.pi)
    hi = np.minimum(robot.upper_limits, np.pi)
    chain = np.arange(robot.dof) if chain is None else np.asarray(chain)
    counts = []
    for _ in range(targets):
        q0 = np.zeros(robot.dof)
        q0[chain] = rng.uniform(lo[chain], hi[chain])
        for k, v in (locked or {}).items():
            q0[robot.joint_names.index(k) if isinstance(k, str) else k] = v
        t = robot.fk(q0, frame=frame)
        sol = robot.ik_all(t, frame=frame, locked=locked)
        assert sol.status == "ok", (sol, q0)
        if solver:
            assert sol.solver == solver
        assert sol.solutions.shape[1] == robot.dof
        for s in sol.solutions:
            e = pose_error(robot.fk(s, frame=frame), t)
            assert e[0] < 1e-9 and e[1] < 1e-9, e
            if pin_model is not None:
                import pinocchio as pin

                pm, pd = pin_model
                pin.framesForwardKinematics(pm, pd, pin_q(pm, robot.joint_names, s))
                e = pose_error(pd.oMf[pm.getFrameId(frame)].homogeneous, t)
                assert e[0] < 1e-9 and e[1] < 1e-9, e
        assert np.min(wrapped(sol.solutions, q0, rev)) < 1e-7, (q0, sol.solutions)
        inside = np.all((sol.solutions >= robot.lower_limits) & (sol.solutions <= robot.upper_limits), axis=1)
        assert np.array_equal(inside, sol.within_limits)
        if starts and not locked:
            q_starts = rng.uniform(-np.pi, np.pi, (starts, robot.dof))
            res = robot.ik(np.repeat(t[None], starts, axis=0), q0=q_starts, frame=frame, restarts=0,
                           respect_limits=False, tol=1e-11)
            found = res.q[res.success]
            assert len(found) > starts // 4
            for qn in found:
                assert np.min(wrapped(sol.solutions, qn, rev)) < 1e-5, ("missed", qn, sol.solutions)
        elif starts:
            # the locked joints stay put: Newton on the chain joints alone, every start at once
            found = multistart_on_chain(robot, t, frame, q0, chain, starts, rng)
            assert len(found) > starts // 4
            for qn in found:
                assert np.min(wrapped(sol.solutions, qn, rev)) < 1e-5, ("missed", qn, sol.solutions)
        counts.append(len(sol))
    return counts


def rotvec(r):
    """(N, 3) rotation vectors of (N, 3, 3) rotations (angles below pi)."""
    v = 0.5 * np.stack([r[:, 2, 1] - r[:, 1, 2], r[:, 0, 2] - r[:, 2, 0], r[:, 1, 0] - r[:, 0, 1]], axis=1)
    s = np.linalg.norm(v, axis=1)
    c = 0.5 * (np.trace(r, axis1=1, axis2=2) - 1.0)
    ang = np.arctan2(s, c)
    return v * np.where(s > 1e-15, ang / np.maximum(s, 1e-300), 1.0)[:, None]


def multistart_on_chain(robot, t, frame, q_fixed, chain, starts, rng, iterations=80):
    """Damped Newton from `starts` random starts moving only the `chain` joints (the others at
    `q_fixed`), with the world-axes Jacobian's chain columns: the configurations that reach `t` to
    1e-11. Independent of ik_all (and of the numeric ik, which would move the locked joints)."""
    chain = np.asarray(chain)
    q = np.repeat(q_fixed[None], starts, axis=0)
    q[:, chain] = rng.uniform(-np.pi, np.pi, (starts, len(chain)))
    for _ in range(iterations):
        x = robot.fk(q, frame=frame)
        e = np.concatenate([t[:3, 3] - x[:, :3, 3], rotvec(t[:3, :3] @ np.transpose(x[:, :3, :3], (0, 2, 1)))], axis=1)
        j = robot.jacobian(q, frame=frame)[:, :, chain]
        lam = 1e-6
        jt = np.transpose(j, (0, 2, 1))
        dq = np.linalg.solve(jt @ j + lam * np.eye(len(chain)), (jt @ e[:, :, None]))[:, :, 0]
        step = np.max(np.abs(dq), axis=1, keepdims=True)
        q[:, chain] += dq * np.minimum(1.0, 0.5 / np.maximum(step, 1e-300))
    x = robot.fk(q, frame=frame)
    ok = (np.linalg.norm(x[:, :3, 3] - t[:3, 3], axis=1) < 1e-11) & (np.abs(rotvec(
        t[:3, :3] @ np.transpose(x[:, :3, :3], (0, 2, 1)))).max(axis=1) < 1e-11)
    return q[ok]


def pin_of(path):
    pin = pytest.importorskip("pinocchio")
    pm = pin.buildModelFromUrdf(path)
    return pm, pm.createData()


@pytest.mark.parametrize("name", ["ur5", "ur10"])
def test_ur_urdf_three_parallel(name):
    path = erd_urdf(name)
    robot = denavit.Robot.from_urdf(path)
    counts = check(robot, frame="tool0", pin_model=pin_of(path), solver="three_parallel")
    assert max(counts) == 8


def test_ur3_urdf():
    path = erd_urdf("ur_description/urdf/ur3_robot.urdf")
    robot = denavit.Robot.from_urdf(path)
    assert max(check(robot, frame="tool0", pin_model=pin_of(path), solver="three_parallel")) == 8


def test_kinova_urdf_spherical_wrist():
    path = erd_urdf("kinova")
    robot = denavit.Robot.from_urdf(path)
    frame = "j2s6s200_end_effector"
    assert max(check(robot, frame=frame, pin_model=pin_of(path), solver="spherical_wrist")) == 8


def test_panda_joint7_locked_fingers_from_q_rest():
    path = erd_urdf("panda")
    robot = denavit.Robot.from_urdf(path)
    frame = "panda_hand_tcp"
    with pytest.raises(denavit.InvalidParameterError, match="panda_joint7"):
        robot.ik_all(robot.fk(np.zeros(robot.dof), frame=frame), frame=frame)
    check(robot, frame=frame, locked={"panda_joint7": 0.4}, chain=range(6), pin_model=pin_of(path))
    # fingers off the chain keep q_rest; the locked joint keeps its value
    q_rest = np.zeros(robot.dof)
    q_rest[7:] = [0.02, 0.03]
    q = np.array([0.3, -0.5, 0.2, -2.0, 0.3, 1.5, -0.6, 0.02, 0.03])
    sol = robot.ik_all(robot.fk(q, frame=frame), frame=frame, locked={6: -0.6}, q_rest=q_rest)
    assert sol.status == "ok" and len(sol) >= 2
    assert np.allclose(sol.solutions[:, 6], -0.6) and np.allclose(sol.solutions[:, 7:], [0.02, 0.03])
    # a locked index out of range, of any size, is a ValueError naming the range (never
    # pyo3's OverflowError)
    t = robot.fk(q, frame=frame)
    for bad in (-1, 9, 10**30, -10**30):
        with pytest.raises(denavit.InvalidParameterError, match=r"locked: joint index.*0\.\.=8"):
            robot.ik_all(t, frame=frame, locked={bad: 0.0})


def iiwa():
    # KUKA LBR iiwa 14 R820, standard DH (the Robotics Toolbox's LBR model): d1 = 0.36, d3 = 0.42,
    # d5 = 0.4, d7 = 0.126, alternating twists +-90 deg
    d = [0.36, 0.0, 0.42, 0.0, 0.4, 0.0, 0.126]
    alpha = [-np.pi / 2, np.pi / 2, np.pi / 2, -np.pi / 2, -np.pi / 2, np.pi / 2, 0.0]
    links = [denavit.DHLink(a=0.0, alpha=alpha[i], d=d[i], limits=(-2.96, 2.96)) for i in range(7)]
    return denavit.Robot.from_dh(links, name="iiwa")


def test_iiwa_joint3_locked():
    robot = iiwa()
    with pytest.raises(denavit.InvalidParameterError, match="lock 1"):
        robot.ik_all(robot.fk(np.zeros(7)))
    counts = check(robot, locked={2: 0.3}, chain=[0, 1, 3, 4, 5, 6], solver="spherical_wrist")
    assert max(counts) >= 4
    # the same arm from its URDF export
    u = denavit.Robot.from_urdf_string(robot.to_urdf())
    q = np.array([0.3, -0.7, 0.3, 1.1, 0.4, -0.9, 0.5])
    a = robot.ik_all(robot.fk(q), locked={2: 0.3})
    b = u.ik_all(u.fk(q), locked={u.joint_names[2]: 0.3})
    rev = np.ones(7, bool)
    assert len(a) == len(b) and all(np.min(wrapped(b.solutions, s, rev)) < 1e-8 for s in a.solutions)


def test_builtin_arms_dh_and_urdf_same_set():
    for robot in [models.puma560(), models.ur5(), models.stanford(), models.elbow_spherical_wrist()]:
        u = denavit.Robot.from_urdf_string(robot.to_urdf())
        rev = np.array([t == "revolute" for t in robot.joint_types])
        for q in np.random.default_rng(3).uniform(-1.2, 1.2, (3, 6)):
            if not rev[2]:
                q[2] = 0.6
            a = robot.ik_all(robot.fk(q))
            b = u.ik_all(u.fk(q))
            assert a.status == b.status == "ok" and len(a) == len(b)
            for s in a.solutions:
                assert np.min(wrapped(b.solutions, s, rev)) < 1e-8


def test_singular_targets_report_the_free_combination():
    path = erd_urdf("ur5")
    robot = denavit.Robot.from_urdf(path)
    t = robot.fk(np.array([0.4, -1.1, 1.2, -0.5, 0.0, 0.7]), frame="tool0")
    sol = robot.ik_all(t, frame="tool0")
    assert sol.status == "singular" and sol.free.kind == "wrist"
    assert 5 in sol.free.joints and 0 not in sol.free.joints and 4 not in sol.free.joints
    assert sol.free.direction.shape == (6,) and "free" in sol.free
    d = sol.free.to_dict()
    json.dumps(d)
    # the notes' arm at q5 = 0: only q4 + q6 (or q4 - q6) is determined
    p = models.elbow_spherical_wrist()
    sol = p.ik_all(p.fk(np.array([0.4, 0.7, -0.5, 0.3, 0.0, 0.2])))
    assert sol.status == "singular" and sol.free.joints == [3, 5]
    assert sol.free.combination in ("q4 + q6", "q4 - q6") and sol.free.value is not None
    # unreachable
    far = np.eye(4)
    far[:3, 3] = [3.0, 0.0, 0.5]
    sol = robot.ik_all(far, frame="tool0")
    assert sol.status == "unreachable" and sol.solutions.shape == (0, 6) and sol.detail


def test_shoulder_and_elbow_singular_targets_spherical_wrist():
    """The notes' arm (no shoulder offset): the wrist centre on joint 1's axis frees q1 (a family
    with q1 and the wrist moving together), a stretched elbow makes two branches meet (singular,
    no family); the same from its URDF export."""
    for robot in [models.elbow_spherical_wrist(), None]:
        if robot is None:
            robot = denavit.Robot.from_urdf_string(models.elbow_spherical_wrist().to_urdf())
        a2, a3, q3 = 0.4, 0.35, 1.0
        # wrist centre (frame 3's origin) at horizontal distance a2 c2 + a3 c23 = 0 from axis 1
        q2 = np.arctan2(a2 + a3 * np.cos(q3), a3 * np.sin(q3))
        q = np.array([0.3, q2, q3, 0.4, 0.8, -0.2])
        wc = robot.joint_poses(q)[3][:3, 3]
        assert np.hypot(wc[0], wc[1]) < 1e-12, wc
        t = robot.fk(q)
        sol = robot.ik_all(t)
        assert sol.status == "singular" and sol.free is not None and sol.free.kind == "shoulder", sol
        assert 0 in sol.free.joints and sol.free.direction.shape == (6,)
        # the family is real: moving along it (to first order, then Newton-free check of the
        # tangent) keeps the pose to second order
        s0 = sol.solutions[0]
        for h in (1e-4, -1e-4):
            e = pose_error(robot.fk(s0 + h * sol.free.direction), t)
            assert e[0] < 1e-6 and e[1] < 1e-6, e
        for s in sol.solutions:
            e = pose_error(robot.fk(s), t)
            assert e[0] < 1e-9 and e[1] < 1e-9
        # the elbow stretched (q3 = 0): the elbow-up and elbow-down branches meet
        q = np.array([0.3, 0.5, 0.0, 0.4, 0.8, -0.2])
        t = robot.fk(q)
        sol = robot.ik_all(t)
        assert sol.status == "singular" and sol.free is None and sol.detail, sol
        rev = np.ones(6, bool)
        assert np.min(wrapped(sol.solutions, q, rev)) < 1e-7
        assert np.sum(np.abs(np.angle(np.exp(1j * sol.solutions[:, 2]))) < 1e-6) >= 1


def test_cli_ik_all_on_urdf(capsys):
    from denavit.cli import main

    path = erd_urdf("ur5")
    assert main(["ik", path, "--target", "0.4", "0.2", "0.3", "3.1", "0.2", "0.1", "--all", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["solver"] == "three_parallel" and out["status"] == "ok" and len(out["solutions"]) == 8


GENERAL = os.path.join(os.path.dirname(__file__), "..", "data", "dh", "general_6r.toml")


def general_rows(seed):
    rng = np.random.default_rng(seed)
    return [(rng.uniform(0.1, 0.5), rng.choice([-1, 1]) * rng.uniform(0.3, 2.8), rng.uniform(-0.3, 0.3),
             rng.uniform(-1, 1)) for _ in range(6)]


def std_and_modified(rows):
    """The same arm as standard DH and as modified DH (a_{i-1}, alpha_{i-1} moved one row down,
    the last link's Tx(a6) Rx(alpha6) as the tool)."""
    std = denavit.Robot.from_dh([denavit.DHLink(a=a, alpha=al, d=d, theta=th, limits=(-2 * np.pi, 2 * np.pi))
                                 for a, al, d, th in rows])
    prev = [(0.0, 0.0)] + [(a, al) for a, al, _, _ in rows[:5]]
    mod_links = [denavit.DHLink(a=pa, alpha=pal, d=d, theta=th, limits=(-2 * np.pi, 2 * np.pi))
                 for (pa, pal), (_, _, d, th) in zip(prev, rows)]
    a6, al6 = rows[5][0], rows[5][1]
    tool = np.eye(4)
    tool[:3, :3] = [[1, 0, 0], [0, np.cos(al6), -np.sin(al6)], [0, np.sin(al6), np.cos(al6)]]
    tool[0, 3] = a6
    mod = denavit.Robot.from_dh(mod_links, convention="modified", tool=tool)
    return std, mod


def test_general_6r_every_solution_dh_file_and_urdf():
    robot = denavit.Robot.from_dh_file(GENERAL)
    counts = check(robot, targets=4, starts=300, seed=5, solver="general_6r")
    assert all(c % 2 == 0 and 2 <= c <= 16 for c in counts), counts
    u = denavit.Robot.from_urdf_string(robot.to_urdf())
    counts_u = check(u, targets=2, starts=200, seed=6, solver="general_6r")
    assert all(c % 2 == 0 for c in counts_u)


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_general_6r_random_arms_standard_modified_urdf_same_set(seed):
    std, mod = std_and_modified(general_rows(seed))
    u = denavit.Robot.from_urdf_string(std.to_urdf())
    rev = np.ones(6, bool)
    q = np.random.default_rng(seed).uniform(-np.pi, np.pi, 6)
    assert np.allclose(std.fk(q), mod.fk(q), atol=1e-12)
    check(std, targets=2, starts=250, seed=seed, solver="general_6r")
    t = std.fk(q)
    a, b, c = std.ik_all(t), mod.ik_all(t), u.ik_all(u.fk(q))
    assert a.solver == b.solver == c.solver == "general_6r"
    assert len(a) == len(b) == len(c) and len(a) % 2 == 0
    for s in a.solutions:
        assert np.min(wrapped(b.solutions, s, rev)) < 1e-8 and np.min(wrapped(c.solutions, s, rev)) < 1e-8


def test_other_geometries_refused_naming_them(tmp_path, capsys):
    # the general 6R with joint 2 prismatic: no family, not six revolute joints
    text = open(GENERAL).read().split("[[link]]")
    text[2] = '\njoint = "prismatic"\nlimits = [-0.5, 0.5]' + text[2]
    path = tmp_path / "rprrrr.toml"
    path.write_text("[[link]]".join(text))
    robot = denavit.Robot.from_dh_file(str(path))
    assert robot.joint_types[1] == "prismatic"
    with pytest.raises(denavit.InvalidParameterError, match="RPRRRR"):
        robot.ik_all(robot.fk(np.full(6, 0.2)))
    # the report falls back to the numeric round trip
    from denavit.cli import main

    assert main(["report", str(path)]) == 0
    assert "numeric IK of FK(q)" in capsys.readouterr().out


PUMA = [(0.0, np.pi / 2, 0.0, 0.0), (0.4318, 0.0, 0.0, 0.0), (0.0203, -np.pi / 2, 0.15005, 0.0),
        (0.0, np.pi / 2, 0.4318, 0.0), (0.0, -np.pi / 2, 0.0, 0.0), (0.0, 0.0, 0.0, 0.0)]
KR5 = [(0.18, -np.pi / 2, 0.4, 0.0), (0.6, np.pi, 0.0, 0.0), (0.12, np.pi / 2, 0.0, 0.0),
       (0.0, np.pi / 2, -0.62, 0.0), (0.0, -np.pi / 2, 0.0, 0.0), (0.0, np.pi, -0.115, 0.0)]
UR5 = [(0.0, np.pi / 2, 0.089159, 0.0), (-0.425, 0.0, 0.0, 0.0), (-0.39225, 0.0, 0.0, 0.0),
       (0.0, np.pi / 2, 0.10915, 0.0), (0.0, -np.pi / 2, 0.09465, 0.0), (0.0, 0.0, 0.0823, 0.0)]


@pytest.mark.parametrize("rows,solver", [(PUMA, "spherical_wrist"), (KR5, "spherical_wrist"),
                                         (UR5, "three_parallel")])
def test_same_set_standard_modified_urdf(rows, solver):
    """Puma 560, KR5 (alpha_2 = pi) and UR5 as standard DH, as the equivalent modified DH and as
    the URDF export: the same solutions for the same pose, each reproducing it."""
    std, mod = std_and_modified(rows)
    u = denavit.Robot.from_urdf_string(std.to_urdf())
    rev = np.ones(6, bool)
    for q in np.random.default_rng(11).uniform(-np.pi, np.pi, (4, 6)):
        t = std.fk(q)
        assert np.allclose(mod.fk(q), t, atol=1e-12) and np.allclose(u.fk(q), t, atol=1e-12)
        a, b, c = std.ik_all(t), mod.ik_all(t), u.ik_all(t)
        assert a.solver == b.solver == c.solver == solver
        assert a.status == b.status == c.status == "ok"
        assert len(a) == len(b) == len(c) >= 4
        assert np.min(wrapped(a.solutions, q, rev)) < 1e-7
        for s in a.solutions:
            assert np.min(wrapped(b.solutions, s, rev)) < 1e-8 and np.min(wrapped(c.solutions, s, rev)) < 1e-8
            e = pose_error(std.fk(s), t)
            assert e[0] < 1e-9 and e[1] < 1e-9


def test_solver_names_the_structure_of_a_chain_without_a_family():
    """A random 6R with axes 5 and 6 meeting (a_5 = 0, a wrist that is not spherical) is solved by
    the general elimination and reported as "two_intersecting"; with axes 1 and 2 parallel,
    "two_parallel"; every solution checked and a multistart finds nothing missed."""
    rows = general_rows(21)
    rows[4] = (0.0,) + tuple(rows[4][1:])
    std, mod = std_and_modified(rows)
    counts = check(std, targets=2, starts=250, seed=21, solver="two_intersecting")
    assert all(c % 2 == 0 for c in counts)
    q = np.random.default_rng(21).uniform(-np.pi, np.pi, 6)
    assert mod.ik_all(mod.fk(q)).solver == "two_intersecting"
    rows = general_rows(22)
    rows[0] = (rows[0][0], 0.0) + tuple(rows[0][2:])
    std, _ = std_and_modified(rows)
    check(std, targets=2, starts=250, seed=22, solver="two_parallel")
    # the Kinova j2s6s200's wrist is spherical (the "s6s": six joints, spherical wrist)
    robot = denavit.Robot.from_urdf(erd_urdf("kinova"))
    t = robot.fk(np.full(robot.dof, 0.3), frame="j2s6s200_end_effector")
    assert robot.ik_all(t, frame="j2s6s200_end_effector").solver == "spherical_wrist"
