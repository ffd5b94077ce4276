"""Wrenches at named frames in ``inverse_dynamics`` / ``forward_dynamics``: the identity
``tau = ID(q, v, a) - J_frame^T w`` with the matching Jacobian reference on URDF and DH robots,
Pinocchio's ``rnea`` / ``aba`` with ``fext`` (the frame wrench moved into the joint frame here,
with Pinocchio's own SE3 actions), batches, and the errors."""

from __future__ import annotations

import numpy as np
import pytest

import denavit as dv
from conftest import erd_urdf, pin_q


def assert_rel(ours, expect, tol=1e-11, what=""):
    ours, expect = np.asarray(ours, float), np.asarray(expect, float)
    assert ours.shape == expect.shape, what
    scale = max(np.abs(expect).max(), 1e-300)
    err = np.abs(ours - expect).max()
    assert err <= tol * scale, f"{what}: error {err:.3e} vs scale {scale:.3e}"


def robots():
    yield "puma560_motors", dv.models.puma560(motors=True), ["tool", "link3"]
    yield "stanford", dv.models.stanford(), ["tool", "link2"]
    for name, frames in (("ur5", ["tool0", "forearm_link"]), ("panda", ["panda_hand", "panda_link4"])):
        yield name, dv.Robot.from_urdf(erd_urdf(name)), frames


@pytest.mark.parametrize("reference", ["world", "local"])
def test_wrench_identity_on_urdf_and_dh_robots(reference):
    rng = np.random.default_rng(7)
    for name, robot, frames in robots():
        n = robot.dof
        q, v, a = rng.uniform(-1.2, 1.2, (3, n))
        base = robot.inverse_dynamics(q, v, a)
        ws = {f: rng.uniform(-20, 20, 6) for f in frames}
        expect = base - sum(robot.jacobian(q, f, reference).T @ w for f, w in ws.items())
        tau = robot.inverse_dynamics(q, v, a, wrenches=ws, wrench_reference=reference)
        assert_rel(tau, expect, what=f"{name} {reference}")
        # forward dynamics inverts it
        back = robot.forward_dynamics(q, v, tau, wrenches=ws, wrench_reference=reference)
        assert_rel(back, a, tol=1e-9, what=f"{name} fd")


def test_spatial_reference_pairs_with_the_spatial_jacobian():
    robot = dv.models.puma560()
    q, v, a = np.full(6, 0.4), np.full(6, -0.2), np.full(6, 0.1)
    w = np.array([1.0, -2.0, 3.0, 0.5, 0.2, -0.4])
    tau = robot.inverse_dynamics(q, v, a, wrenches={"tool": w}, wrench_reference="spatial")
    assert_rel(tau, robot.inverse_dynamics(q, v, a) - robot.jacobian(q, "tool", "spatial").T @ w)


def test_frame_wrenches_match_pinocchio_fext():
    pin = pytest.importorskip("pinocchio")
    rng = np.random.default_rng(11)
    for name, frame in (("ur5", "tool0"), ("panda", "panda_hand"), ("panda", "panda_link5")):
        path = erd_urdf(name)
        robot, model = dv.Robot.from_urdf(path), pin.buildModelFromUrdf(path)
        data = model.createData()
        iv = np.array([model.joints[model.getJointId(j)].idx_v for j in robot.joint_names])
        q, v, a = rng.uniform(-1, 1, (3, robot.dof))
        qp, vp, ap = pin_q(model, robot.joint_names, q), np.zeros(model.nv), np.zeros(model.nv)
        vp[iv], ap[iv] = v, a
        pin.framesForwardKinematics(model, data, qp)
        fid = model.getFrameId(frame)
        jid = model.frames[fid].parentJoint
        oMi, oMf = data.oMi[jid], data.oMf[fid]
        w = rng.uniform(-30, 30, 6)
        for reference in ("world", "local"):
            if reference == "world":  # at the frame origin, world axes
                at = pin.SE3(np.eye(3), oMf.translation)
            else:
                at = oMf
            f_joint = (oMi.inverse() * at).act(pin.Force(w[:3], w[3:]))
            fext = [pin.Force.Zero() for _ in range(model.njoints)]
            fext[jid] = f_joint
            expect = pin.rnea(model, data, qp, vp, ap, fext)[iv]
            tau = robot.inverse_dynamics(q, v, a, wrenches={frame: w}, wrench_reference=reference)
            assert_rel(tau, expect, tol=1e-10, what=f"{name} {frame} {reference} rnea")
            tp = np.zeros(model.nv)
            tp[iv] = tau
            expect_a = pin.aba(model, data, qp, vp, tp, fext)[iv]
            got = robot.forward_dynamics(q, v, tau, wrenches={frame: w}, wrench_reference=reference)
            assert_rel(got, expect_a, tol=1e-9, what=f"{name} {frame} {reference} aba")


def test_wrenches_and_f_ext_add():
    robot = dv.models.ur5()
    rng = np.random.default_rng(2)
    q, v, a = rng.uniform(-1, 1, (3, 6))
    f = rng.uniform(-5, 5, (6, 6))
    w = rng.uniform(-5, 5, 6)
    both = robot.inverse_dynamics(q, v, a, f, wrenches={"tool": w})
    expect = robot.inverse_dynamics(q, v, a, f) - robot.jacobian(q, "tool").T @ w
    assert_rel(both, expect)
    assert_rel(robot.forward_dynamics(q, v, both, f, wrenches={"tool": w}), a, tol=1e-9)


def test_batched_wrenches_broadcast():
    robot = dv.models.puma560(motors=True)
    rng = np.random.default_rng(4)
    q, v, a = rng.uniform(-1, 1, (3, 5, 6))
    w_batched, w_one = rng.uniform(-9, 9, (5, 6)), rng.uniform(-9, 9, 6)
    ws = {"tool": w_batched, "link2": w_one}
    tau = robot.inverse_dynamics(q, v, a, wrenches=ws)
    assert tau.shape == (5, 6)
    for k in range(5):
        row = robot.inverse_dynamics(q[k], v[k], a[k], wrenches={"tool": w_batched[k], "link2": w_one})
        np.testing.assert_array_equal(tau[k], row)
    # batched wrenches with an unbatched state give a batch too
    t2 = robot.inverse_dynamics(q[0], v[0], a[0], wrenches={"tool": w_batched})
    assert t2.shape == (5, 6)
    qdd = robot.forward_dynamics(q, v, tau, wrenches=ws, wrench_reference="world")
    assert_rel(qdd, a, tol=1e-9)
    assert robot.inverse_dynamics(q, v, a, wrenches={}).shape == (5, 6)


def test_wrench_on_a_world_fixed_frame_does_nothing():
    robot = dv.models.puma560()
    q, v, a = np.full(6, 0.1), np.zeros(6), np.zeros(6)
    np.testing.assert_array_equal(
        robot.inverse_dynamics(q, v, a, wrenches={"base": np.ones(6)}), robot.inverse_dynamics(q, v, a)
    )


def test_wrench_errors():
    robot = dv.models.puma560()
    q = np.zeros(6)
    with pytest.raises(dv.UnknownNameError, match="tool"):
        robot.inverse_dynamics(q, q, q, wrenches={"tol": np.zeros(6)})
    with pytest.raises(dv.DimensionError, match=r"\(6,\)"):
        robot.inverse_dynamics(q, q, q, wrenches={"tool": np.zeros(3)})
    with pytest.raises(dv.DimensionError, match="disagree"):
        robot.inverse_dynamics(q, q, q, wrenches={"tool": np.zeros((2, 6)), "link2": np.zeros((3, 6))})
    with pytest.raises(dv.DimensionError):
        robot.inverse_dynamics(np.zeros((4, 6)), q, q, wrenches={"tool": np.zeros((3, 6))})
    with pytest.raises(dv.NonFiniteError):
        robot.forward_dynamics(q, q, q, wrenches={"tool": [0, 0, np.nan, 0, 0, 0]})
    with pytest.raises(dv.InvalidParameterError, match="wrench_reference"):
        robot.inverse_dynamics(q, q, q, wrenches={"tool": np.zeros(6)}, wrench_reference="tool")
    with pytest.raises(TypeError, match="dict"):
        robot.inverse_dynamics(q, q, q, wrenches=[np.zeros(6)])
    with pytest.raises(TypeError, match="frame names"):
        robot.inverse_dynamics(q, q, q, wrenches={3: np.zeros(6)})


def test_toolbox_fext_is_minus_our_local_wrench():
    rtb = pytest.importorskip("roboticstoolbox")
    p, r = rtb.models.DH.Puma560(), dv.models.puma560(motors=True)
    q, v, a = np.array([0.1, 0.2, -0.3, 0.4, 0.5, 0.6]), np.array([0.5, -0.3, 0.2, -0.7, 0.1, -0.4]), np.array([0.3, 0.1, -0.2, 0.5, -0.4, 0.2])
    W = np.array([1.0, -2.0, 3.0, 0.5, 0.2, -0.4])
    ours = r.inverse_dynamics(q, v, a, wrenches={"tool": -W}, wrench_reference="local")
    assert_rel(ours, p.rne(q, v, a, fext=W), tol=1e-13)


def skew(x):
    return np.array([[0, -x[2], x[1]], [x[2], 0, -x[0]], [-x[1], x[0], 0]])


def test_modern_robotics_ftip_maps_onto_our_wrench():
    """Modern Robotics' InverseDynamics on the UR5 DH model rebuilt here in its own terms (link
    frames {i} = DH frames, G_i about their origins in [w; v] order, space screw axes), then
    Ftip = [m; f] exerted by the robot in {n+1} against wrenches={"tool": -[f; m]} local."""
    mr = pytest.importorskip("modern_robotics")
    robot = dv.models.ur5()
    n = robot.dof
    home = robot.fk_all(np.zeros(n))
    frames = [home["base"]] + [home[f"link{i + 1}"] for i in range(n)] + [home["tool"]]
    mlist = [np.linalg.inv(frames[i]) @ frames[i + 1] for i in range(n + 1)]
    glist, slist = [], []
    for i, link in enumerate(robot.dh_links()):
        m, c, ic = link.mass, np.asarray(link.com), np.asarray(link.inertia)
        io = ic + m * (c @ c * np.eye(3) - np.outer(c, c))
        glist.append(np.block([[io, m * skew(c)], [m * skew(c).T, m * np.eye(3)]]))
        w, p = frames[i][:3, 2], frames[i][:3, 3]  # joint i turns about z_{i-1}
        slist.append(np.r_[w, -np.cross(w, p)])
    slist = np.array(slist).T
    rng = np.random.default_rng(9)
    q, v, a = rng.uniform(-1, 1, (3, n))
    g = robot.gravity
    assert_rel(mr.InverseDynamics(q, v, a, g, np.zeros(6), mlist, glist, slist), robot.inverse_dynamics(q, v, a), what="rigid")
    ftip = rng.uniform(-10, 10, 6)
    expect = mr.InverseDynamics(q, v, a, g, ftip, mlist, glist, slist)
    ours = robot.inverse_dynamics(q, v, a, wrenches={"tool": -np.r_[ftip[3:], ftip[:3]]}, wrench_reference="local")
    assert_rel(ours, expect, what="Ftip")
