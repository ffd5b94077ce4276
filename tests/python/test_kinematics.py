"""Forward kinematics: URDF robots against Pinocchio (every link frame, 1e-10), DH robots against
explicit products of A_i written out here, the notes' PPP arm, batching and input handling."""

from __future__ import annotations

import numpy as np
import pytest

import denavit as dv
from conftest import erd_urdf, pin_q

pin = pytest.importorskip("pinocchio")

URDF_ROBOTS = ["ur5", "panda", "xarm7", "kinova", "z1", "double_pendulum_continuous", "talos", "romeo", "solo12", "baxter", "tiago"]


def random_q(robot: dv.Robot, rng, n=None):
    lo = np.where(np.isfinite(robot.lower_limits), robot.lower_limits, -np.pi)
    hi = np.where(np.isfinite(robot.upper_limits), robot.upper_limits, np.pi)
    shape = (robot.dof,) if n is None else (n, robot.dof)
    return rng.uniform(lo, hi, size=shape)


@pytest.mark.parametrize("name", URDF_ROBOTS)
def test_urdf_fk_matches_pinocchio_every_link(name):
    path = erd_urdf(name)
    robot = dv.Robot.from_urdf(path)
    model = pin.buildModelFromUrdf(path)
    data = model.createData()
    # Same degrees of freedom: Pinocchio's joints (minus the universe) are ours, by name.
    pin_names = [n for n in model.names[1:]]
    assert sorted(pin_names) == sorted(robot.joint_names)
    rng = np.random.default_rng(11)
    link_frames = [f.name for f in model.frames if f.type == pin.FrameType.BODY]
    assert set(link_frames) <= set(robot.frame_names)
    for _ in range(5):
        q = random_q(robot, rng)
        pin.forwardKinematics(model, data, pin_q(model, robot.joint_names, q))
        pin.updateFramePlacements(model, data)
        ours = robot.fk_all(q)
        # fk_frames: the same poses from its own kernel (straight into the array), and `out=`
        frames = robot.fk_frames(q)
        out = np.full_like(frames, np.nan)
        assert robot.fk_frames(q, out=out) is out
        np.testing.assert_array_equal(out, frames)
        for fname in link_frames:
            expect = data.oMf[model.getFrameId(fname, pin.FrameType.BODY)].homogeneous
            np.testing.assert_allclose(ours[fname], expect, atol=1e-10, err_msg=f"{name}:{fname}")
            k = robot.frame_names.index(fname)
            np.testing.assert_allclose(frames[k], expect, atol=1e-10, err_msg=f"{name}:{fname}")


def test_urdf_batch_equals_single_calls():
    robot = dv.Robot.from_urdf(erd_urdf("panda"))
    rng = np.random.default_rng(2)
    qs = random_q(robot, rng, 700)  # more rows than one batch chunk
    batch = robot.fk(qs, frame="panda_hand")
    assert batch.shape == (700, 4, 4)
    for k in [0, 255, 256, 699]:
        np.testing.assert_array_equal(batch[k], robot.fk(qs[k], frame="panda_hand"))
    allb = robot.fk_all(qs[:3])
    assert allb["panda_link7"].shape == (3, 4, 4)
    np.testing.assert_array_equal(allb["panda_link7"][1], robot.fk(qs[1], frame="panda_link7"))


def a_std(a, alpha, d, theta):
    ct, st, ca, sa = np.cos(theta), np.sin(theta), np.cos(alpha), np.sin(alpha)
    return np.array([[ct, -st * ca, st * sa, a * ct], [st, ct * ca, -ct * sa, a * st], [0, sa, ca, d], [0, 0, 0, 1.0]])


def a_mod(a, alpha, d, theta):
    ct, st, ca, sa = np.cos(theta), np.sin(theta), np.cos(alpha), np.sin(alpha)
    return np.array([[ct, -st, 0, a], [st * ca, ct * ca, -sa, -sa * d], [st * sa, ct * sa, ca, ca * d], [0, 0, 0, 1.0]])


@pytest.mark.parametrize("convention", ["standard", "modified"])
def test_random_dh_against_explicit_product(convention):
    rng = np.random.default_rng(5 if convention == "standard" else 6)
    for _ in range(20):
        n = int(rng.integers(1, 8))
        rows = rng.uniform(-1, 1, size=(n, 4)) * [1, 3, 1, 3]
        kinds = rng.choice(["revolute", "prismatic"], size=n)
        links = [dv.DHLink(a=r[0], alpha=r[1], d=r[2], theta=r[3], joint=k) for r, k in zip(rows, kinds)]
        base = np.eye(4)
        base[:3, 3] = rng.uniform(-1, 1, 3)
        robot = dv.Robot.from_dh(links, convention=convention, base=base)
        q = rng.uniform(-2, 2, n)
        t = base.copy()
        fn = a_std if convention == "standard" else a_mod
        all_frames = robot.fk_all(q)
        for i, (r, k) in enumerate(zip(rows, kinds)):
            th, d = (r[3] + q[i], r[2]) if k == "revolute" else (r[3], r[2] + q[i])
            t = t @ fn(r[0], r[1], d, th)
            np.testing.assert_allclose(all_frames[f"link{i + 1}"], t, atol=1e-12)
        np.testing.assert_allclose(robot.fk(q), t, atol=1e-12)  # tool = identity: link n
        np.testing.assert_allclose(robot.dh_a_matrices(q)[0], np.linalg.inv(base) @ all_frames["link1"], atol=1e-12)


def test_ppp_arm_notes_example_5():
    robot = dv.models.cartesian()
    for d1, d2, d3 in [(0.1, 0.2, 0.3), (0.9, 0.0, 0.5), (0.5, 0.5, 0.5)]:
        expect = np.array([[0, 0, 1, d3], [0, -1, 0, d2], [1, 0, 0, d1], [0, 0, 0, 1.0]])
        np.testing.assert_allclose(robot.fk([d1, d2, d3]), expect, atol=1e-12)


def test_notes_elbow_arm_t03_closed_form():
    # Derived by hand from A1 A2 A3 (standard DH, alpha1 = 90 deg): see tests/kinematics.rs.
    d1, a2, a3 = 0.5, 0.45, 0.3
    robot = dv.models.elbow_spherical_wrist(d1=d1, a2=a2, a3=a3, d6=0.1)
    rng = np.random.default_rng(9)
    for q in rng.uniform(-3, 3, size=(20, 6)):
        c1, s1, c2, s2 = np.cos(q[0]), np.sin(q[0]), np.cos(q[1]), np.sin(q[1])
        c23, s23 = np.cos(q[1] + q[2]), np.sin(q[1] + q[2])
        r = a2 * c2 + a3 * c23
        expect = np.array([[c1 * c23, -c1 * s23, s1, c1 * r], [s1 * c23, -s1 * s23, -c1, s1 * r], [s23, c23, 0, d1 + a2 * s2 + a3 * s23], [0, 0, 0, 1]])
        np.testing.assert_allclose(robot.fk(q, frame="link3"), expect, atol=1e-12)


def test_inputs_any_array_like():
    robot = dv.models.ur5()
    q = np.linspace(-1, 1, 6)
    ref = robot.fk(q)
    np.testing.assert_array_equal(robot.fk(list(q)), ref)
    np.testing.assert_array_equal(robot.fk(tuple(q)), ref)
    np.testing.assert_array_equal(robot.fk(q.astype(np.float32).astype(np.float64)), robot.fk(q.astype(np.float32)))
    np.testing.assert_array_equal(robot.fk(np.zeros(6, dtype=int)), robot.fk(np.zeros(6)))
    qs = np.asfortranarray(np.stack([q, -q, 0.5 * q]))
    out = robot.fk(qs)
    np.testing.assert_array_equal(out[1], robot.fk(-q))
    strided = np.stack([q, q * 0, -q, q * 0]).T.copy().T[::2]  # non-contiguous view
    np.testing.assert_array_equal(robot.fk(strided)[1], robot.fk(-q))
    assert robot.fk(np.zeros((0, 6))).shape == (0, 4, 4)


def test_bad_inputs_raise_named_errors():
    robot = dv.models.puma560()
    with pytest.raises(dv.DimensionError, match=r"expected shape \(6,\)"):
        robot.fk([0.0] * 5)
    with pytest.raises(dv.NonFiniteError, match=r"q\[2\]"):
        robot.fk([0, 0, np.nan, 0, 0, 0])
    with pytest.raises(dv.NonFiniteError, match=r"q\[1, 0\]"):
        robot.fk(np.array([[0.0] * 6, [np.inf] + [0.0] * 5]))
    with pytest.raises(dv.UnknownNameError, match="link2"):
        robot.fk([0.0] * 6, frame="lnk2")
    with pytest.raises(KeyError):
        robot.fk([0.0] * 6, frame="nope")
    with pytest.raises(dv.DTypeError, match="complex"):
        robot.fk(np.zeros(6, dtype=complex))
    with pytest.raises(dv.UrdfError, match="document"):
        dv.Robot.from_urdf_string("<robot name='x'><link name='a'></robot>")
    with pytest.raises(dv.UnsupportedJointError, match="floating"):
        dv.Robot.from_urdf_string(
            "<robot name='x'><link name='a'/><link name='b'/>"
            "<joint name='j' type='floating'><parent link='a'/><child link='b'/></joint></robot>"
        )
    with pytest.raises(dv.DenavitIOError):
        dv.Robot.from_urdf("/nonexistent/robot.urdf")
    for cls in [dv.DimensionError, dv.NonFiniteError, dv.UnknownNameError, dv.UrdfError, dv.DTypeError]:
        assert issubclass(cls, dv.DenavitError) and issubclass(cls, ValueError)


def test_gravity_settable_and_joint_order():
    robot = dv.models.puma560()
    np.testing.assert_array_equal(robot.gravity, [0, 0, -9.81])
    robot.gravity = [0.0, 0.0, -1.62]
    np.testing.assert_array_equal(robot.gravity, [0, 0, -1.62])
    with pytest.raises(dv.DimensionError):
        robot.gravity = [0, 0]
    assert robot.joint_names == [f"joint{i}" for i in range(1, 7)]
    assert dv.models.ur5().joint_names[0] == "shoulder_pan"
    np.testing.assert_array_equal(dv.models.planar_2r().gravity, [0, -9.81, 0])
    assert robot.end_effector == "tool"
    robot.end_effector = "link3"
    np.testing.assert_array_equal(robot.fk(np.zeros(6)), robot.fk(np.zeros(6), frame="link3"))
