"""Interoperability: poses given as spatialmath-style SE3 objects (``.A``), Pinocchio SE3
(``.homogeneous``), numpy matrices and nested lists are the same pose; the names in
docs/conventions.md exist in denavit and in Pinocchio."""

from __future__ import annotations

import collections
import os
import re

import numpy as np
import pytest

import denavit as dv

DOCS = os.path.join(os.path.dirname(__file__), "..", "..", "docs", "conventions.md")


class FakeSE3(collections.UserList):
    """What spatialmath's SE3 looks like from outside: a list of 4x4 arrays with ``.A`` (one
    array for one pose, a list for several) and ``.shape == (4, 4)``."""

    def __init__(self, *mats):
        super().__init__([np.asarray(m, float) for m in mats])

    @property
    def A(self):  # noqa: N802
        return self.data[0] if len(self.data) == 1 else list(self.data)

    @property
    def shape(self):
        return (4, 4)


def pose(rpy=(0.1, -0.4, 0.7), xyz=(0.3, -0.2, 0.5)):
    r, p, y = rpy
    rx = np.array([[1, 0, 0], [0, np.cos(r), -np.sin(r)], [0, np.sin(r), np.cos(r)]])
    ry = np.array([[np.cos(p), 0, np.sin(p)], [0, 1, 0], [-np.sin(p), 0, np.cos(p)]])
    rz = np.array([[np.cos(y), -np.sin(y), 0], [np.sin(y), np.cos(y), 0], [0, 0, 1]])
    t = np.eye(4)
    t[:3, :3] = rz @ ry @ rx
    t[:3, 3] = xyz
    return t


LINKS = [dv.DHLink(a=0.3, alpha=np.pi / 2, d=0.2), dv.DHLink(a=0.4)]


def base_of(obj):
    return dv.Robot.from_dh(LINKS, base=obj, tool=obj).base


@pytest.mark.parametrize("kind", ["array", "list", "matrix", "fake_se3"])
def test_base_and_tool_accept_every_pose_type(kind):
    t = pose()
    obj = {"array": t, "list": t.tolist(), "matrix": np.asmatrix(t), "fake_se3": FakeSE3(t)}[kind]
    robot = dv.Robot.from_dh(LINKS, base=obj, tool=obj)
    np.testing.assert_array_equal(robot.base, t)
    np.testing.assert_array_equal(robot.tool, t)


def test_pinocchio_se3_is_a_pose():
    pin = pytest.importorskip("pinocchio")
    t = pose()
    m = pin.SE3(t[:3, :3], t[:3, 3])
    np.testing.assert_allclose(base_of(m), t, atol=1e-15)


def test_real_spatialmath_se3_if_installed():
    sm = pytest.importorskip("spatialmath")
    t = pose()
    np.testing.assert_allclose(base_of(sm.SE3(t, check=False)), t, atol=1e-15)


def test_a_pose_that_is_not_rigid_is_refused():
    t = pose()
    t[0, 0] += 0.1
    with pytest.raises(dv.InvalidParameterError):
        base_of(FakeSE3(t))
    with pytest.raises(dv.DimensionError):
        base_of(FakeSE3(t, t))  # two poses where one is taken


def test_ik_targets_accept_se3_objects():
    robot = dv.models.by_name("ur5")
    if not hasattr(robot, "ik"):
        pytest.skip("this build has no Robot.ik")
    q = np.array([0.3, -1.0, 1.2, -0.4, 0.9, 0.2])
    t = robot.fk(q)
    a = robot.ik(t, q0=q + 0.05)
    b = robot.ik(FakeSE3(t), q0=q + 0.05)
    np.testing.assert_allclose(robot.fk(b.q), t, atol=1e-9)
    np.testing.assert_allclose(a.q, b.q, atol=1e-12)
    qs = np.stack([q, q + 0.1])
    many = robot.ik(FakeSE3(*robot.fk(qs)), q0=qs + 0.02)
    np.testing.assert_allclose(robot.fk(many.q), robot.fk(qs), atol=1e-9)


def _table_cells(col):
    text = open(DOCS).read()
    rows = [line for line in text.splitlines() if line.startswith("| ") and not line.startswith("|---")]
    return [r.split("|")[col] for r in rows[1:]]


def test_docs_denavit_names_exist():
    robot = dv.models.by_name("ur5")
    names = set()
    for cell in _table_cells(2):
        names |= set(re.findall(r"robot\.([a-z_]+)", cell))
    assert len(names) > 20
    missing = sorted(n for n in names if not hasattr(robot, n))
    assert not missing, f"docs/conventions.md names Robot attributes that do not exist: {missing}"
    for cell in _table_cells(2):
        for path in re.findall(r"dv\.([A-Za-z_][A-Za-z0-9_.]*[A-Za-z0-9_])", cell):
            obj = dv
            for part in path.split("."):
                obj = getattr(obj, part)


def test_docs_pinocchio_names_exist():
    pin = pytest.importorskip("pinocchio")
    names = set()
    for cell in _table_cells(3):
        names |= set(re.findall(r"pin\.([A-Za-z_]+)", cell))
    assert len(names) > 10
    assert not [n for n in names if not hasattr(pin, n)]
