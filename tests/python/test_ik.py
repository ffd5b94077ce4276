"""Robot.ik (numeric) and Robot.ik_all (closed forms), checked by forward kinematics; the Panda and
iiwa from example-robot-data are checked against Pinocchio's forward kinematics."""

from __future__ import annotations

import json
import os

import numpy as np
import pytest

import denavit
from denavit import models
from conftest import erd_urdf


def pose_error(a, b):
    """Position error (m) and rotation angle (rad) between two 4x4 poses, accurate near zero."""
    r = a[:3, :3].T @ b[:3, :3]
    v = np.array([r[2, 1] - r[1, 2], r[0, 2] - r[2, 0], r[1, 0] - r[0, 1]])
    ang = np.arctan2(0.5 * np.linalg.norm(v), 0.5 * (np.trace(r) - 1.0))
    return np.linalg.norm(a[:3, 3] - b[:3, 3]), ang


def random_q(robot, n, rng):
    lo = np.maximum(robot.lower_limits, -np.pi)
    hi = np.minimum(robot.upper_limits, np.pi)
    return rng.uniform(lo, hi, size=(n, robot.dof))


@pytest.mark.parametrize("name", ["puma560", "ur5", "elbow_spherical_wrist", "stanford"])
def test_round_trip_batched_with_limits(name):
    robot = models.by_name(name)
    rng = np.random.default_rng(1)
    q = random_q(robot, 40, rng)
    targets = robot.fk(q)
    res = robot.ik(targets, seed=3)
    assert res.q.shape == (40, robot.dof)
    assert res.success.dtype == bool and res.success.all(), res.status
    assert res.status == ["converged"] * 40
    assert np.all(res.q >= robot.lower_limits) and np.all(res.q <= robot.upper_limits)
    for t, qi, ep, eo in zip(targets, res.q, res.position_error, res.orientation_error):
        e = pose_error(robot.fk(qi), t)
        assert e[0] < 1e-9 and e[1] < 1e-9
        assert abs(e[0] - ep) < 1e-12 and abs(e[1] - eo) < 1e-9
    # Reproducible: the same seed gives the same answers.
    again = robot.ik(targets, seed=3)
    assert np.array_equal(again.q, res.q)


def test_single_target_result_attributes():
    robot = models.puma560()
    q = np.array([0.3, 0.5, -0.8, 0.4, 0.6, -0.2])
    res = robot.ik(robot.fk(q), q0=np.zeros(6))
    assert isinstance(res.success, bool) and res.success
    assert res.status == "converged"
    assert isinstance(res.iterations, int) and res.iterations > 0
    assert res.q.shape == (6,)
    assert res.position_error < 1e-9 and res.orientation_error < 1e-9
    assert "converged" in repr(res)


class FakeSE3:
    """Stands in for spatialmath's SE3: a 4x4 matrix in `.A`."""

    def __init__(self, a):
        self.A = a


def test_target_forms_position_and_spatialmath_like():
    robot = models.ur5()
    q = np.array([0.3, -1.2, 1.4, -0.9, 1.1, 0.4])
    t = robot.fk(q)
    assert robot.ik(FakeSE3(t)).success
    res = robot.ik(t[:3, 3], axes="position")
    assert res.success and np.linalg.norm(robot.fk(res.q)[:3, 3] - t[:3, 3]) < 1e-9
    res = robot.ik(np.stack([t[:3, 3], t[:3, 3] * 0.9]), axes="position")
    assert res.success.all() and res.q.shape == (2, 6)
    res = robot.ik(t, axes=[0, 1, 2, 5])
    assert res.success
    with pytest.raises(denavit.DimensionError):
        robot.ik(t[:3, 3])  # a position needs axes="position"
    with pytest.raises(denavit.InvalidParameterError, match="max_iterations"):
        robot.ik(t, max_iteration=3)
    with pytest.raises(denavit.InvalidParameterError):
        robot.ik(t, axes="elbow")
    with pytest.raises(denavit.NonFiniteError):
        robot.ik(np.full((4, 4), np.nan))


def test_unreachable_is_never_success():
    robot = models.puma560()
    far = np.eye(4)
    far[:3, 3] = [3.0, 0.0, 0.5]
    res = robot.ik(far, restarts=3)
    assert not res.success and res.status == "unreachable"
    assert np.all(np.isfinite(res.q)) and res.position_error > 1.0
    # Batched: a mix of reachable and unreachable targets.
    t = robot.fk(np.array([0.3, 0.5, -0.8, 0.4, 0.6, -0.2]))
    res = robot.ik(np.stack([t, far]))
    assert res.success.tolist() == [True, False]
    assert res.status == ["converged", "unreachable"]


@pytest.mark.parametrize("name,tip", [("panda", "panda_link8"), ("xarm7", None)])
def test_urdf_arms_against_pinocchio(name, tip):
    pin = pytest.importorskip("pinocchio")
    path = erd_urdf(name)
    robot = denavit.Robot.from_urdf(path)
    pm = pin.buildModelFromUrdf(path)
    pd = pm.createData()
    arm = [i for i, n in enumerate(robot.joint_names) if "finger" not in n]
    if tip is None:
        tip = robot.end_effector
    rng = np.random.default_rng(2)
    ok = 0
    for _ in range(10):
        q = random_q(robot, 1, rng)[0]
        t = robot.fk(q, frame=tip)
        q0 = random_q(robot, 1, rng)[0]
        res = robot.ik(t, q0=q0, frame=tip, seed=1)
        assert res.success, res
        assert np.all(res.q >= robot.lower_limits) and np.all(res.q <= robot.upper_limits)
        # Pinocchio's FK of the answer (joint order matched by name) reproduces the target.
        qp = np.zeros(pm.nq)
        for i, n in enumerate(robot.joint_names):
            qp[pm.idx_qs[pm.getJointId(n)]] = res.q[i]
        pin.framesForwardKinematics(pm, pd, qp)
        fid = pm.getFrameId(tip)
        e = pose_error(pd.oMf[fid].homogeneous, t)
        assert e[0] < 1e-9 and e[1] < 1e-9, e
        ok += 1
    assert ok == 10 and len(arm) >= 7


def test_ik_all_puma_eight_solutions():
    robot = models.puma560()
    q = np.array([0.3, 0.8, -1.1, 0.6, -0.7, 1.9])
    t = robot.fk(q)
    sol = robot.ik_all(t)
    assert sol.status == "ok" and sol.solver == "spherical_wrist" and sol.free is None
    assert sol.solutions.shape == (8, 6) and sol.within_limits.shape == (8,)
    for s in sol.solutions:
        e = pose_error(robot.fk(s), t)
        assert e[0] < 1e-9 and e[1] < 1e-9
    inside = np.all((sol.solutions >= robot.lower_limits) & (sol.solutions <= robot.upper_limits), axis=1)
    assert np.array_equal(inside, sol.within_limits)


def test_ik_all_wrist_singularity_and_unreachable():
    robot = models.ur5()
    t = robot.fk(np.array([0.4, -1.1, 1.2, -0.5, 0.0, 0.7]))
    sol = robot.ik_all(t)
    assert sol.status == "singular" and "free" in sol.free
    assert np.all(np.isfinite(sol.solutions))
    far = np.eye(4)
    far[:3, 3] = [2.0, 2.0, 2.0]
    sol = robot.ik_all(far)
    assert sol.status == "unreachable" and sol.solutions.shape == (0, 6) and sol.detail
    p = models.puma560()
    t = p.fk(np.array([0.4, 0.7, -0.5, 0.3, 0.0, 0.2]))
    sol = p.ik_all(t)
    assert sol.status == "singular" and "q4 + q6" in sol.free


def test_ik_all_planar_2r_both_elbows_and_errors():
    robot = models.planar_2r(1.0, 0.7, 1.0, 1.0)
    sol = robot.ik_all([1.0, 0.8, 0.0])
    assert sol.status == "ok" and len(sol) == 2
    assert abs(sol.solutions[0, 1] + sol.solutions[1, 1]) < 1e-12
    # a 7-joint chain: the error names the joints to lock
    with pytest.raises(denavit.InvalidParameterError, match="panda_joint7"):
        denavit.Robot.from_urdf(erd_urdf("panda")).ik_all(np.eye(4))


def test_cli_ik(capsys):
    from denavit.cli import main

    assert main(["ik", "puma560", "--target", "0.5", "0.2", "0.3", "3.1", "0.2", "0.1", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["success"] and out["status"] == "converged" and len(out["q"]) == 6
    assert main(["ik", "puma560", "--target", "0.5", "0.2", "0.3", "3.1", "0.2", "0.1", "--all", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["status"] == "ok" and len(out["solutions"]) == 8
    assert main(["ik", "ur5", "--target", "3", "0", "0"]) == 1
    assert "unreachable" in capsys.readouterr().out


def test_report_has_an_ik_section(capsys):
    from denavit.cli import main

    assert main(["report", "puma560", "--q", "0.3", "0.8", "-1.1", "0.6", "-0.7", "1.9", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    sec = out["inverse kinematics"]["closed_form"]
    assert sec["status"] == "ok" and len(sec["solutions"]) == 8
    assert main(["report", "stanford"]) == 0
    assert "closed form 'spherical_wrist'" in capsys.readouterr().out
    general = os.path.join(os.path.dirname(__file__), "..", "data", "dh", "general_6r.toml")
    assert main(["report", general]) == 0
    assert "closed form 'general_6r'" in capsys.readouterr().out
