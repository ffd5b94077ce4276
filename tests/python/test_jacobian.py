"""Jacobians: against Pinocchio's frame Jacobians (LOCAL, WORLD, LOCAL_WORLD_ALIGNED) on real URDF
robots (frames matched by name, columns by joint name, 1e-9), against central differences of fk,
dJ/dt against differences of J, analytic Jacobians, batching and errors."""

from __future__ import annotations

import numpy as np
import pytest

import denavit as dv
from conftest import erd_urdf, pin_q

pin = pytest.importorskip("pinocchio")


def pin_v(model, robot: dv.Robot, v: np.ndarray) -> np.ndarray:
    vp = np.zeros(model.nv)
    for i, name in enumerate(robot.joint_names):
        vp[model.joints[model.getJointId(name)].idx_v] = v[i]
    return vp


def columns(model, robot: dv.Robot) -> list[int]:
    """Pinocchio's velocity index of each of our joints."""
    return [model.joints[model.getJointId(n)].idx_v for n in robot.joint_names]


def random_q(robot: dv.Robot, rng):
    lo = np.where(np.isfinite(robot.lower_limits), robot.lower_limits, -np.pi)
    hi = np.where(np.isfinite(robot.upper_limits), robot.upper_limits, np.pi)
    return rng.uniform(lo, hi)


REFS = {"local": "LOCAL", "spatial": "WORLD", "world": "LOCAL_WORLD_ALIGNED"}


@pytest.mark.parametrize("name", ["ur5", "panda", "talos", "romeo"])
def test_frame_jacobians_match_pinocchio(name):
    path = erd_urdf(name)
    robot = dv.Robot.from_urdf(path)
    model = pin.buildModelFromUrdf(path)
    data = model.createData()
    cols = columns(model, robot)
    frames = [f.name for f in model.frames if f.type == pin.FrameType.BODY and f.name in robot.frame_names]
    if len(frames) > 25:  # talos/romeo: a spread of frames over the tree
        frames = frames[:: len(frames) // 25 + 1] + frames[-3:]
    rng = np.random.default_rng(3)
    for _ in range(3):
        q = random_q(robot, rng)
        qp = pin_q(model, robot.joint_names, q)
        pin.computeJointJacobians(model, data, qp)
        pin.updateFramePlacements(model, data)
        for fname in frames:
            fid = model.getFrameId(fname, pin.FrameType.BODY)
            for ref, pref in REFS.items():
                expect = pin.getFrameJacobian(model, data, fid, getattr(pin.ReferenceFrame, pref))[:, cols]
                ours = robot.jacobian(q, frame=fname, reference=ref)
                np.testing.assert_allclose(ours, expect, atol=1e-9, err_msg=f"{name}:{fname}:{ref}")


@pytest.mark.parametrize("name", ["ur5", "panda"])
def test_jacobian_dot_matches_pinocchio(name):
    path = erd_urdf(name)
    robot = dv.Robot.from_urdf(path)
    model = pin.buildModelFromUrdf(path)
    data = model.createData()
    cols = columns(model, robot)
    rng = np.random.default_rng(4)
    fname = robot.frame_names[-1]
    fid = model.getFrameId(fname)
    for _ in range(3):
        q = random_q(robot, rng)
        v = rng.uniform(-1, 1, robot.dof)
        pin.computeJointJacobiansTimeVariation(model, data, pin_q(model, robot.joint_names, q), pin_v(model, robot, v))
        pin.updateFramePlacements(model, data)
        for ref, pref in REFS.items():
            expect = pin.getFrameJacobianTimeVariation(model, data, fid, getattr(pin.ReferenceFrame, pref))[:, cols]
            np.testing.assert_allclose(robot.jacobian_dot(q, v, frame=fname, reference=ref), expect, atol=1e-9)


def fd_world(robot, q, frame, h=1e-6):
    j = np.zeros((6, robot.dof))
    for k in range(robot.dof):
        e = np.zeros(robot.dof)
        e[k] = h
        tp, tm = robot.fk(q + e, frame), robot.fk(q - e, frame)
        dt = (tp - tm) / (2 * h)
        w = dt[:3, :3] @ robot.fk(q, frame)[:3, :3].T
        j[:3, k] = dt[:3, 3]
        j[3:, k] = 0.5 * np.array([w[2, 1] - w[1, 2], w[0, 2] - w[2, 0], w[1, 0] - w[0, 1]])
    return j


@pytest.mark.parametrize("make", [dv.models.puma560, dv.models.stanford, dv.models.cartesian, dv.models.elbow_spherical_wrist])
def test_dh_jacobians_match_finite_differences(make):
    robot = make()
    rng = np.random.default_rng(5)
    for _ in range(3):
        q = random_q(robot, rng)
        jw = robot.jacobian(q)
        np.testing.assert_allclose(jw, fd_world(robot, q, None), atol=1e-7)
        # local = world re-expressed in tool axes; spatial linear = v - w x p.
        t = robot.fk(q)
        r, p = t[:3, :3], t[:3, 3]
        jl = robot.jacobian(q, reference="local")
        np.testing.assert_allclose(jl[:3], r.T @ jw[:3], atol=1e-12)
        np.testing.assert_allclose(jl[3:], r.T @ jw[3:], atol=1e-12)
        js = robot.jacobian(q, reference="spatial")
        np.testing.assert_allclose(js[:3], jw[:3] - np.cross(jw[3:].T, p).T, atol=1e-12)


def test_jacobian_dot_matches_differences_of_j():
    robot = dv.models.ur5()
    rng = np.random.default_rng(6)
    q, v = random_q(robot, rng), rng.uniform(-1, 1, 6)
    h = 1e-6
    for ref in REFS:
        fd = (robot.jacobian(q + h * v, reference=ref) - robot.jacobian(q - h * v, reference=ref)) / (2 * h)
        np.testing.assert_allclose(robot.jacobian_dot(q, v, reference=ref), fd, atol=1e-7)


def test_batched_jacobians_equal_single_calls():
    robot = dv.models.puma560()
    rng = np.random.default_rng(7)
    qs = np.array([random_q(robot, rng) for _ in range(9)])
    vs = rng.uniform(-1, 1, (9, 6))
    jb = robot.jacobian(qs, reference="local")
    assert jb.shape == (9, 6, 6)
    db = robot.jacobian_dot(qs, vs)
    ab = robot.analytic_jacobian(qs, representation="zyz")
    mb = robot.manipulability(qs)
    assert mb.shape == (9,)
    for i in range(9):
        np.testing.assert_array_equal(jb[i], robot.jacobian(qs[i], reference="local"))
        np.testing.assert_array_equal(db[i], robot.jacobian_dot(qs[i], vs[i]))
        np.testing.assert_array_equal(ab[i], robot.analytic_jacobian(qs[i], representation="zyz"))
        assert mb[i] == robot.manipulability(qs[i])
        assert isinstance(robot.manipulability(qs[i]), float)


def rpy(r):
    return np.array([np.arctan2(r[2, 1], r[2, 2]), np.arcsin(-r[2, 0]), np.arctan2(r[1, 0], r[0, 0])])


def test_analytic_rpy_matches_differences_of_the_angles():
    robot = dv.models.ur5()
    q = np.array([0.3, -0.9, 1.2, 0.4, 0.7, -0.2])
    ja = robot.analytic_jacobian(q, representation="rpy")
    h = 1e-6
    for k in range(6):
        e = np.zeros(6)
        e[k] = h
        d = (rpy(robot.fk(q + e)[:3, :3]) - rpy(robot.fk(q - e)[:3, :3])) / (2 * h)
        np.testing.assert_allclose(ja[3:, k], d, atol=1e-7)
        np.testing.assert_allclose(ja[:3, k], robot.jacobian(q)[:3, k], atol=1e-15)


def test_representation_singularity_is_an_error():
    with pytest.raises(dv.NumericalError, match="gimbal"):
        dv.models.cartesian().analytic_jacobian([0.1, 0.2, 0.3], representation="rpy")
    with pytest.raises(dv.InvalidParameterError):
        dv.models.ur5().analytic_jacobian(np.zeros(6), representation="xyzw")


def test_bad_inputs():
    robot = dv.models.puma560()
    with pytest.raises(dv.DimensionError):
        robot.jacobian(np.zeros(5))
    with pytest.raises(dv.NonFiniteError):
        robot.jacobian([0, 0, np.nan, 0, 0, 0])
    with pytest.raises(dv.InvalidParameterError):
        robot.jacobian(np.zeros(6), reference="body-fixed-ish")
    with pytest.raises(dv.UnknownNameError):
        robot.jacobian(np.zeros(6), frame="tol")
    with pytest.raises(dv.DimensionError):
        robot.jacobian_dot(np.zeros((3, 6)), np.zeros((4, 6)))


@pytest.mark.parametrize("name", ["ur5", "panda"])
def test_urdf_jacobians_match_finite_differences(name):
    robot = dv.Robot.from_urdf(erd_urdf(name))
    rng = np.random.default_rng(9)
    q = random_q(robot, rng)
    for frame in robot.frame_names[-3:]:
        np.testing.assert_allclose(robot.jacobian(q, frame=frame), fd_world(robot, q, frame), atol=1e-7)
