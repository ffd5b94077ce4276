"""Models to and from Pinocchio and the Robotics Toolbox (``denavit/interop.py``).

References: Pinocchio's own ``rnea``, ``crba`` and ``framesForwardKinematics`` on the converted
model (and on Pinocchio's own URDF reading), the Toolbox's ``fkine``, ``jacob0``, ``rne``,
``inertia`` and ``gravload`` on its own ``DHRobot``."""

from __future__ import annotations

import sys

import numpy as np
import pytest

import denavit as dv
from conftest import erd_urdf, pin_q

pin = pytest.importorskip("pinocchio")

RNG = np.random.default_rng(7)


def modified_arm():
    """A modified-DH arm with a prismatic joint, products of inertia, offsets, base and tool."""
    links = [
        dv.DHLink(a=0.0, alpha=0.0, d=0.3, theta=0.1, mass=3.0, com=[0.01, 0.02, -0.1],
                  inertia=[[0.05, 0.003, -0.002], [0.003, 0.04, 0.001], [-0.002, 0.001, 0.03]],
                  limits=(-2.5, 2.5)),
        dv.DHLink(a=0.05, alpha=-np.pi / 2, d=0.0, theta=-0.2, mass=2.0, com=[0.2, 0.0, 0.01],
                  inertia=[0.02, 0.05, 0.04, 0.001, -0.002, 0.003]),
        dv.DHLink(a=0.4, alpha=0.3, d=0.15005, theta=0.4, joint="prismatic", mass=1.5,
                  com=[0.0, 0.03, 0.1], inertia=[0.01, 0.01, 0.005], limits=(0.0, 0.5)),
        dv.DHLink(a=0.0, alpha=np.pi / 2, d=0.1, mass=0.7, com=[0.0, 0.0, 0.05],
                  inertia=[0.002, 0.002, 0.001, 0.0001, 0.0, -0.0002]),
    ]
    base = np.eye(4)
    base[:3, 3] = [0.1, -0.2, 0.3]
    c, s = np.cos(0.7), np.sin(0.7)
    base[:3, :3] = [[c, -s, 0], [s, c, 0], [0, 0, 1]]
    tool = np.eye(4)
    tool[:3, 3] = [0.0, 0.0, 0.12]
    return dv.Robot.from_dh(links, convention="modified", base=base, tool=tool, name="mdh_arm")


DH_ROBOTS = {"puma560": dv.models.puma560, "stanford": dv.models.stanford, "mdh_arm": modified_arm}
URDF_ROBOTS = ["ur5", "panda", "solo12", "talos"]


def samples(robot, n=4):
    lo = np.where(np.isfinite(robot.lower_limits), robot.lower_limits, -np.pi)
    hi = np.where(np.isfinite(robot.upper_limits), robot.upper_limits, np.pi)
    return [(RNG.uniform(lo, hi), RNG.normal(size=robot.dof), RNG.normal(size=robot.dof)) for _ in range(n)]


def assert_same_as_pinocchio(robot, model, tol=1e-12):
    """Pinocchio's rnea, crba and frame poses on ``model`` equal denavit's on ``robot``, joints and
    frames matched by name (q is the same vector when the orders agree)."""
    data = model.createData()
    names = list(model.names)[1:]
    perm = [names.index(n) for n in robot.joint_names]  # denavit joint i is Pinocchio joint perm[i] + 1
    for q, v, a in samples(robot):
        qp, vp, ap = (pin_q(model, robot.joint_names, q),) + tuple(np.zeros(model.nv) for _ in range(2))
        for i, name in enumerate(robot.joint_names):
            iv = model.joints[model.getJointId(name)].idx_v
            vp[iv], ap[iv] = v[i], a[i]
        idx = [model.joints[model.getJointId(n)].idx_v for n in robot.joint_names]
        tau = pin.rnea(model, data, qp, vp, ap)[idx]
        scale = 1.0 + np.abs(tau).max()
        np.testing.assert_allclose(robot.inverse_dynamics(q, v, a), tau, atol=tol * scale, rtol=0)
        M = pin.crba(model, data, qp)[np.ix_(idx, idx)]
        np.testing.assert_allclose(robot.mass_matrix(q), M, atol=tol * (1 + np.abs(M).max()), rtol=0)
        pin.framesForwardKinematics(model, data, qp)
        poses = robot.fk_all(q)
        for name, T in poses.items():
            fid = model.getFrameId(name)
            assert fid < len(model.frames), name
            np.testing.assert_allclose(T, data.oMf[fid].homogeneous, atol=1e-12, rtol=0, err_msg=name)
    assert perm is not None


def assert_parts_equal(a, b, exact=True):
    pa, pb = a.to_parts(), b.to_parts()
    for key in pa:
        if key in ("warnings", "mimics"):
            continue
        x, y = pa[key], pb[key]
        if isinstance(x, np.ndarray):
            if exact and key != "inertias":
                assert np.array_equal(x, y), key
            else:
                np.testing.assert_allclose(x, y, atol=1e-15, rtol=0, err_msg=key)
        else:
            assert x == y, key


@pytest.mark.parametrize("name", sorted(DH_ROBOTS))
def test_dh_robot_to_pinocchio_and_back(name):
    robot = DH_ROBOTS[name]()
    model = robot.to_pinocchio()
    assert model.nq == model.nv == robot.dof
    assert list(model.names)[1:] == robot.joint_names
    np.testing.assert_array_equal(model.lowerPositionLimit, robot.lower_limits)
    np.testing.assert_array_equal(model.upperPositionLimit, robot.upper_limits)
    np.testing.assert_array_equal(model.gravity.linear, robot.gravity)
    assert_same_as_pinocchio(robot, model)
    back = dv.Robot.from_pinocchio(model)
    assert back.end_effector == robot.end_effector
    assert_parts_equal(robot, back)
    q, v, a = samples(robot, 1)[0]
    assert np.array_equal(back.inverse_dynamics(q, v, a), robot.inverse_dynamics(q, v, a))
    assert np.array_equal(back.mass_matrix(q), robot.mass_matrix(q))
    assert np.array_equal(back.fk_frames(q), robot.fk_frames(q))


@pytest.mark.parametrize("name", URDF_ROBOTS)
def test_urdf_robot_to_pinocchio_and_back(name):
    robot = dv.Robot.from_urdf(erd_urdf(name))
    model = robot.to_pinocchio()
    assert list(model.names)[1:] == robot.joint_names  # same order, even for trees
    assert_same_as_pinocchio(robot, model)
    back = dv.Robot.from_pinocchio(model)
    assert_parts_equal(robot, back)
    for q, v, a in samples(robot, 2):
        np.testing.assert_allclose(back.inverse_dynamics(q, v, a), robot.inverse_dynamics(q, v, a), atol=1e-12)
        np.testing.assert_allclose(back.mass_matrix(q), robot.mass_matrix(q), atol=1e-13)
        np.testing.assert_array_equal(back.fk_frames(q), robot.fk_frames(q))


@pytest.mark.parametrize("name", URDF_ROBOTS + ["double_pendulum_continuous"])
def test_from_pinocchio_of_pinocchios_own_urdf_model(name):
    """Pinocchio's reading of the URDF, converted, equals denavit's reading (joints by name:
    Pinocchio orders siblings alphabetically; continuous joints become one angle)."""
    path = erd_urdf(name)
    model = pin.buildModelFromUrdf(path)
    robot = dv.Robot.from_pinocchio(model)
    assert robot.joint_names == list(model.names)[1:]
    assert_same_as_pinocchio(robot, model, tol=1e-11)
    mine = dv.Robot.from_urdf(path)
    assert sorted(mine.joint_names) == sorted(robot.joint_names)
    assert set(mine.frame_names) == set(robot.frame_names)
    q = RNG.uniform(-1, 1, robot.dof)
    q_mine = np.array([q[robot.joint_names.index(n)] for n in mine.joint_names])
    got, want = robot.fk_all(q), mine.fk_all(q_mine)
    for frame in mine.frame_names:
        np.testing.assert_allclose(got[frame], want[frame], atol=1e-12, err_msg=frame)


def test_unaligned_axes_both_ways():
    model = pin.Model()
    r_axis = np.array([0.3, -0.4, 0.5]) / np.linalg.norm([0.3, -0.4, 0.5])
    p_axis = np.array([0.0, 0.6, 0.8])
    j1 = model.addJoint(0, pin.JointModelRevoluteUnaligned(r_axis), pin.SE3(pin.rpy.rpyToMatrix(0.1, 0.2, 0.3), np.array([0.1, 0, 0.2])), "hinge")
    model.inertias[j1] = pin.Inertia(2.0, np.array([0.1, 0.2, 0.3]), np.diag([0.1, 0.2, 0.25]))
    j2 = model.addJoint(j1, pin.JointModelPrismaticUnaligned(p_axis), pin.SE3(np.eye(3), np.array([0.5, 0, 0])), "slider")
    model.inertias[j2] = pin.Inertia(1.0, np.array([0.0, 0.1, 0.0]), np.diag([0.01, 0.02, 0.03]))
    j3 = model.addJoint(j2, pin.JointModelRUBZ(), pin.SE3(np.eye(3), np.array([0, 0, 0.3])), "wheel")
    model.inertias[j3] = pin.Inertia(0.5, np.zeros(3), np.diag([0.01, 0.01, 0.02]))
    model.addFrame(pin.Frame("tip", j3, 0, pin.SE3(np.eye(3), np.array([0.2, 0, 0])), pin.FrameType.OP_FRAME))
    robot = dv.Robot.from_pinocchio(model)
    assert robot.joint_types == ["revolute", "prismatic", "revolute"]
    np.testing.assert_allclose(robot.joint_axes, [r_axis, p_axis, [0, 0, 1]], atol=1e-15)
    assert robot.end_effector == "tip"
    assert np.isinf(robot.upper_limits[2])
    assert_same_as_pinocchio(robot, model)
    again = robot.to_pinocchio()
    assert [j.shortname() for j in again.joints][1:] == [
        "JointModelRevoluteUnaligned", "JointModelPrismaticUnaligned", "JointModelRZ"]
    assert_same_as_pinocchio(robot, again)


@pytest.mark.parametrize("joint", ["free", "spherical"])
def test_from_pinocchio_refuses_other_joints_naming_them(joint):
    if joint == "free":
        model = pin.buildModelFromUrdf(erd_urdf("solo12"), pin.JointModelFreeFlyer())
        culprit = "root_joint"
    else:
        model = pin.Model()
        j = model.addJoint(0, pin.JointModelRZ(), pin.SE3.Identity(), "yaw")
        model.addJoint(j, pin.JointModelSpherical(), pin.SE3.Identity(), "ball")
        culprit = "ball"
    with pytest.raises(dv.UnsupportedJointError, match=f"joint '{culprit}'"):
        dv.Robot.from_pinocchio(model)


def test_pinocchio_missing_gives_a_clear_import_error(monkeypatch):
    monkeypatch.setitem(sys.modules, "pinocchio", None)
    with pytest.raises(ImportError, match="optional package 'pin'"):
        dv.models.puma560().to_pinocchio()


def test_from_parts_round_trip_and_checks():
    robot = modified_arm()
    parts = robot.to_parts()
    assert_parts_equal(robot, dv.Robot.from_parts(**parts))
    bad = dict(parts, parents=[0, 0, 1, 2])
    with pytest.raises(dv.InvalidParameterError, match="parent of joint"):
        dv.Robot.from_parts(**bad)


# --- inertia orders and DHLink.from_toolbox (no Toolbox needed) ----------------------------

def test_inertia_orders_side_by_side():
    six = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0]
    # denavit: [ixx, iyy, izz, ixy, ixz, iyz]
    np.testing.assert_array_equal(dv.DHLink(inertia=six).inertia, [[1, 4, 5], [4, 2, 6], [5, 6, 3]])
    # Toolbox: [Ixx, Iyy, Izz, Ixy, Iyz, Ixz]
    np.testing.assert_array_equal(dv.DHLink.from_toolbox(I=six).inertia, [[1, 4, 6], [4, 2, 5], [6, 5, 3]])
    from denavit.interop import denavit_inertia_matrix, toolbox_inertia_matrix

    M = np.array([[1.0, 0.1, 0.2], [0.1, 2.0, 0.3], [0.2, 0.3, 3.0]])
    np.testing.assert_array_equal(toolbox_inertia_matrix([1, 2, 3, 0.1, 0.3, 0.2]), M)
    np.testing.assert_array_equal(denavit_inertia_matrix([1, 2, 3, 0.1, 0.2, 0.3]), M)
    np.testing.assert_array_equal(dv.DHLink.from_toolbox(I=M).inertia, M)


def test_dhlink_from_toolbox_names():
    rev = dv.DHLink.from_toolbox(a=0.2, alpha=0.3, d=0.1, offset=0.4, qlim=[-1, 2], m=2.0, r=[1, 2, 3])
    assert (rev.a, rev.alpha, rev.d, rev.theta, rev.joint) == (0.2, 0.3, 0.1, 0.4, "revolute")
    assert rev.limits == (-1.0, 2.0) and rev.mass == 2.0
    np.testing.assert_array_equal(rev.com, [1, 2, 3])
    # Prismatic: the Toolbox ignores d and adds offset to q along z.
    pri = dv.DHLink.from_toolbox(a=0.2, alpha=0.3, d=9.0, theta=0.5, offset=0.25, sigma=1)
    assert (pri.d, pri.theta, pri.joint) == (0.25, 0.5, "prismatic")
    with pytest.raises(dv.InvalidParameterError, match="flip"):
        dv.DHLink.from_toolbox(flip=True)
    with pytest.raises(TypeError, match="unexpected"):
        dv.DHLink.from_toolbox(alhpa=0.3)


# --- the Toolbox itself --------------------------------------------------------------------

def _toolbox_cases():
    rtb = pytest.importorskip("roboticstoolbox")
    puma = rtb.models.DH.Puma560()
    puma = puma.nofriction(coulomb=True, viscous=True)
    for link in puma.links:
        link.Jm = 0.0
    links = [
        rtb.RevoluteMDH(d=0.3, a=0.0, alpha=0.0, offset=0.1, qlim=[-2, 2], m=3.0, r=[0.01, 0.02, -0.1],
                        I=[0.05, 0.04, 0.03, 0.003, 0.001, -0.002], Jm=0, G=1, B=0, Tc=[0, 0]),
        rtb.RevoluteMDH(d=0.0, a=0.05, alpha=-np.pi / 2, offset=-0.2, m=2.0, r=[0.2, 0.0, 0.01],
                        I=[0.02, 0.05, 0.04, 0.001, 0.003, -0.002], Jm=0, G=1, B=0, Tc=[0, 0]),
        rtb.PrismaticMDH(theta=0.4, a=0.4, alpha=0.3, offset=0.15005, qlim=[0, 0.5], m=1.5, r=[0, 0.03, 0.1],
                         I=[0.01, 0.01, 0.005, 0, 0, 0], Jm=0, G=1, B=0, Tc=[0, 0]),
        rtb.RevoluteMDH(d=0.1, a=0.0, alpha=np.pi / 2, m=0.7, r=[0, 0, 0.05],
                        I=[0.002, 0.002, 0.001, 0.0001, -0.0002, 0.0], Jm=0, G=1, B=0, Tc=[0, 0]),
    ]
    sm = pytest.importorskip("spatialmath")
    mdh = rtb.DHRobot(links, name="mdh_arm", base=sm.SE3(0.1, -0.2, 0.3) * sm.SE3.Rz(0.7), tool=sm.SE3(0, 0, 0.12))
    std = rtb.DHRobot([
        rtb.RevoluteDH(d=0.2, a=0.1, alpha=np.pi / 2, offset=0.3, m=1.0, r=[0.05, 0, 0], I=[0.1, 0.2, 0.3, 0.01, 0.02, 0.03]),
        rtb.PrismaticDH(theta=0.2, a=0.0, alpha=-np.pi / 2, offset=0.1, qlim=[0, 1], m=2.0, r=[0, 0.1, 0.2], I=[0.2, 0.1, 0.3, -0.01, 0.0, 0.04]),
        rtb.RevoluteDH(d=0.0, a=0.3, alpha=0.0, m=0.5, r=[0.1, 0, 0], I=[0.01, 0.02, 0.02, 0, 0.005, 0]),
    ], name="std_rpr")
    return {"puma560": puma, "mdh_arm": mdh, "std_rpr": std}


@pytest.mark.parametrize("case", ["puma560", "mdh_arm", "std_rpr"])
def test_from_toolbox_matches_the_toolbox(case):
    tb = _toolbox_cases()[case]
    robot = dv.Robot.from_toolbox(tb)
    assert robot.dof == tb.n
    assert robot.dh_convention == ("modified" if tb.mdh else "standard")
    np.testing.assert_array_equal(robot.gravity, tb.gravity)
    for _ in range(4):
        q = RNG.uniform(-1, 1, tb.n)
        q = np.clip(q, robot.lower_limits, robot.upper_limits)
        qd, qdd = RNG.normal(size=tb.n), RNG.normal(size=tb.n)
        np.testing.assert_allclose(robot.fk(q), tb.fkine(q).A, atol=1e-12)
        np.testing.assert_allclose(robot.jacobian(q), tb.jacob0(q), atol=1e-12)
        np.testing.assert_allclose(robot.inverse_dynamics(q, qd, qdd), tb.rne(q, qd, qdd), atol=1e-12)
        np.testing.assert_allclose(robot.mass_matrix(q), tb.inertia(q), atol=1e-12)
        np.testing.assert_allclose(robot.gravity_torques(q), tb.gravload(q), atol=1e-12)


def test_from_toolbox_refuses_non_dh_robots():
    with pytest.raises(dv.InvalidParameterError, match="not a Toolbox DHRobot"):
        dv.Robot.from_toolbox(object())
