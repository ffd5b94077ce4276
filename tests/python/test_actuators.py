"""Motors and friction (armature, viscous and Coulomb friction): the Robotics Toolbox's Puma 560
with Jm, G, B, Tc (its own ``rne``, ``inertia``, ``accel`` when it is installed, and its
documented formulas written out here otherwise), Pinocchio with ``model.armature``, URDF
``<dynamics damping friction>``, and the identities forward(inverse(a)) == a."""

from __future__ import annotations

import pickle
import xml.etree.ElementTree as ET

import numpy as np
import pytest

import denavit as dv
from conftest import erd_urdf, pin_q

# The Toolbox's published Puma 560 motor data (models/DH/Puma560.py, mdl_puma560; Corke and
# Armstrong-Helouvry 1994), motor side, written out again here.
JM = np.array([200e-6, 200e-6, 200e-6, 33e-6, 33e-6, 33e-6])
G = np.array([-62.6111, 107.815, -53.7063, 76.0364, 71.923, 76.686])
B = np.array([1.48e-3, 0.817e-3, 1.38e-3, 71.2e-6, 82.6e-6, 36.7e-6])
TC = np.array([[0.395, -0.435], [0.126, -0.071], [0.132, -0.105], [11.2e-3, -16.9e-3], [9.26e-3, -14.5e-3], [3.96e-3, -10.5e-3]])

STATES = [
    (np.array([0.1, 0.2, -0.3, 0.4, 0.5, 0.6]), np.array([0.5, -0.3, 0.2, -0.7, 0.1, -0.4]), np.array([0.3, 0.1, -0.2, 0.5, -0.4, 0.2])),
    (np.array([0.0, np.pi / 4, -np.pi, 0.0, np.pi / 4, 0.0]), np.array([-1.0, 2.0, 0.0, 0.5, -0.5, 3.0]), np.array([1.0, -1.0, 2.0, 0.0, 0.3, -0.2])),
    (np.zeros(6), np.zeros(6), np.ones(6)),
]


def assert_rel(ours, expect, tol=1e-12, what=""):
    ours, expect = np.asarray(ours, float), np.asarray(expect, float)
    assert ours.shape == expect.shape, what
    scale = max(np.abs(expect).max(), 1e-300)
    err = np.abs(ours - expect).max()
    assert err <= tol * scale, f"{what}: error {err:.3e} vs scale {scale:.3e}"


def toolbox_friction(v):
    """The Toolbox's ``Link.friction`` with the sign turned into the torque the motor must add:
    ``B G^2 v + |G| (Tc+ if v > 0, Tc- if v < 0, 0 at v = 0)``."""
    coulomb = np.where(v > 0, TC[:, 0], np.where(v < 0, TC[:, 1], 0.0))
    return B * G**2 * v + np.abs(G) * coulomb


def test_puma_motor_parameters_on_the_link_side():
    r = dv.models.puma560(motors=True)
    np.testing.assert_allclose(r.armature, JM * G**2, rtol=1e-15)
    np.testing.assert_allclose(r.viscous_friction, B * G**2, rtol=1e-15)
    np.testing.assert_allclose(r.coulomb_friction, np.abs(G)[:, None] * TC, rtol=1e-15)
    assert r.has_actuators and not dv.models.puma560().has_actuators
    links = r.dh_links()
    assert [l.gear_ratio for l in links] == list(G)
    assert links[0].coulomb_friction == (0.395, -0.435)


@pytest.mark.parametrize("k", range(len(STATES)))
def test_puma_with_motors_against_the_toolbox_formulas(k):
    """rne = rigid + Jm G^2 qdd + friction; inertia = rigid + diag(Jm G^2); accel inverts rne."""
    q, v, a = STATES[k]
    rigid, r = dv.models.puma560(), dv.models.puma560(motors=True)
    expect_tau = rigid.inverse_dynamics(q, v, a) + JM * G**2 * a + toolbox_friction(v)
    assert_rel(r.inverse_dynamics(q, v, a), expect_tau, what="rne")
    m = rigid.mass_matrix(q) + np.diag(JM * G**2)
    assert_rel(r.mass_matrix(q), m, what="inertia")
    tau = np.array([1.0, 2.0, 3.0, 0.1, 0.2, 0.3])
    h = rigid.nonlinear_effects(q, v) + toolbox_friction(v)
    assert_rel(r.forward_dynamics(q, v, tau), np.linalg.solve(m, tau - h), tol=1e-11, what="accel")
    assert_rel(r.nonlinear_effects(q, v), h, what="nle")
    # the rigid-body quantities stay rigid
    assert_rel(r.gravity_torques(q), rigid.gravity_torques(q), what="g")
    assert_rel(r.coriolis_matrix(q, v), rigid.coriolis_matrix(q, v), what="C")
    assert_rel(r.christoffel(q), rigid.christoffel(q), what="christoffel")


def test_puma_with_motors_against_the_toolbox_itself():
    rtb = pytest.importorskip("roboticstoolbox")
    p = rtb.models.DH.Puma560()
    r = dv.models.puma560(motors=True)
    for q, v, a in STATES:
        assert_rel(r.inverse_dynamics(q, v, a), p.rne(q, v, a), tol=1e-12, what="rne")
        assert_rel(r.mass_matrix(q), p.inertia(q), tol=1e-12, what="inertia")
        tau = np.array([1.0, 2.0, 3.0, 0.1, 0.2, 0.3])
        assert_rel(r.forward_dynamics(q, v, tau), p.accel(q, v, tau), tol=1e-11, what="accel")
        assert_rel(r.gravity_torques(q), p.gravload(q), tol=1e-12, what="gravload")
    # a Toolbox robot's links carried over as DHLinks give the same robot
    links = [
        dv.DHLink(a=l.a, alpha=l.alpha, d=l.d, theta=l.offset, mass=l.m, com=l.r, inertia=l.I,
                  motor_inertia=l.Jm, gear_ratio=l.G, viscous_friction=l.B, coulomb_friction=tuple(l.Tc))
        for l in p.links
    ]
    mine = dv.Robot.from_dh(links)
    q, v, a = STATES[0]
    assert_rel(mine.inverse_dynamics(q, v, a), p.rne(q, v, a), tol=1e-12, what="from_dh rne")


def test_dhlink_motor_side_conversions():
    links = [
        dv.DHLink(a=1.0, mass=1.0, com=[-0.5, 0, 0], motor_inertia=2e-4, gear_ratio=-50.0, viscous_friction=1e-3, coulomb_friction=0.2),
        dv.DHLink(a=1.0, mass=1.0, com=[-0.5, 0, 0], motor_inertia=1e-4, gear_ratio=20.0, viscous_friction=2e-3, coulomb_friction=(0.3, -0.1)),
    ]
    r = dv.Robot.from_dh(links)
    np.testing.assert_allclose(r.armature, [2e-4 * 2500, 1e-4 * 400])
    np.testing.assert_allclose(r.viscous_friction, [1e-3 * 2500, 2e-3 * 400])
    np.testing.assert_allclose(r.coulomb_friction, [[50 * 0.2, -50 * 0.2], [20 * 0.3, -20 * 0.1]])
    assert links[0].coulomb_friction == (0.2, -0.2)
    with pytest.raises(dv.DHTableError, match="Tc"):
        dv.Robot.from_dh([dv.DHLink(a=1.0, mass=1.0, coulomb_friction=(0.3, 0.1))])
    with pytest.raises(dv.DHTableError, match="Jm"):
        dv.Robot.from_dh([dv.DHLink(a=1.0, mass=1.0, motor_inertia=-1.0)])
    with pytest.raises(dv.DimensionError):
        dv.DHLink(coulomb_friction=(1.0, -1.0, 0.0))
    with pytest.raises(dv.NonFiniteError):
        dv.DHLink(gear_ratio=float("nan"))


def test_forward_inverts_inverse_with_friction_and_batches():
    r = dv.models.puma560(motors=True)
    rng = np.random.default_rng(3)
    q, v, a = rng.uniform(-2, 2, (3, 16, 6))
    v[0, 2] = 0.0  # Coulomb is zero at v = 0: still exact
    tau = r.inverse_dynamics(q, v, a)
    assert_rel(r.forward_dynamics(q, v, tau), a, tol=1e-10, what="fd(id(a))")
    for k in (0, 7):
        np.testing.assert_array_equal(tau[k], r.inverse_dynamics(q[k], v[k], a[k]))
    m = r.mass_matrix(q)
    assert_rel(m[5], r.mass_matrix(q[5]), what="batched M")


def test_setters_are_copy_on_write_checked_and_pickled():
    r = dv.models.ur5()
    q, v, a = np.full(6, 0.3), np.array([1.0, -1.0, 0.5, 0.0, -0.2, 0.1]), np.ones(6)
    before = r.inverse_dynamics(q, v, a)
    arm, visc = np.linspace(0.1, 0.6, 6), np.linspace(1.0, 2.0, 6)
    coul = np.column_stack([np.linspace(0.5, 1.0, 6), -np.linspace(0.2, 0.7, 6)])
    r.armature, r.viscous_friction, r.coulomb_friction = arm, visc, coul
    sign = np.where(v > 0, coul[:, 0], np.where(v < 0, coul[:, 1], 0.0))
    assert_rel(r.inverse_dynamics(q, v, a), before + arm * a + visc * v + sign, what="set")
    back = pickle.loads(pickle.dumps(r))
    np.testing.assert_array_equal(back.armature, arm)
    np.testing.assert_array_equal(back.coulomb_friction, coul)
    np.testing.assert_array_equal(back.inverse_dynamics(q, v, a), r.inverse_dynamics(q, v, a))
    r.coulomb_friction = np.full(6, 0.25)  # (dof,) means symmetric
    np.testing.assert_array_equal(r.coulomb_friction[:, 1], -0.25)
    with pytest.raises(dv.InvalidParameterError, match="armature"):
        r.armature = -arm
    with pytest.raises(dv.InvalidParameterError, match="tau_plus"):
        r.coulomb_friction = -coul
    with pytest.raises(dv.DimensionError):
        r.viscous_friction = np.ones(5)
    with pytest.raises(dv.NonFiniteError):
        r.viscous_friction = np.full(6, np.inf)
    np.testing.assert_array_equal(r.armature, arm)  # refused settings change nothing


def test_settings_reach_the_single_call_path_at_once():
    """Single calls keep a copy of the model next to their workspace (one lock per call, see
    `PyRobot::try_single`): a setter must reach that copy before the next call, on the fast
    path (aligned float64 rows) and the general one (lists) alike."""
    r = dv.Robot.builtin("puma560")
    q = np.linspace(0.1, 0.6, 6)
    m0, g0 = r.mass_matrix(q), r.gravity_torques(q)
    a0, delta = np.array(r.armature), np.linspace(0.1, 0.6, 6)
    r.armature = a0 + delta
    np.testing.assert_allclose(r.mass_matrix(q), m0 + np.diag(delta), rtol=0, atol=1e-12)
    np.testing.assert_array_equal(r.mass_matrix(list(q)), r.mass_matrix(q))
    r.gravity = [0.0, 0.0, 0.0]
    assert not r.gravity_torques(q).any()
    r.gravity = [0.0, 0.0, -2 * 9.81]
    np.testing.assert_allclose(r.gravity_torques(q), 2 * g0, rtol=1e-13, atol=1e-13)
    np.testing.assert_array_equal(r.gravity_torques(list(q)), r.gravity_torques(q))


def test_single_calls_from_threads_see_one_model_or_the_other():
    """Threads calling while another one changes a setting each get a result of the old or of
    the new model, never a mixture (the model copy and the workspace share one lock)."""
    import threading

    r = dv.Robot.builtin("puma560")
    q = np.linspace(-0.4, 0.4, 6)
    arms = [np.array(r.armature), np.array(r.armature) + 1.0]
    want = []
    for a in arms:
        r.armature = a
        want.append(r.mass_matrix(q))
    bad, stop = [], threading.Event()

    def worker():
        while not stop.is_set():
            m = r.mass_matrix(q)
            if not (np.array_equal(m, want[0]) or np.array_equal(m, want[1])):
                bad.append(m)

    threads = [threading.Thread(target=worker) for _ in range(3)]
    for t in threads:
        t.start()
    for k in range(400):
        r.armature = arms[k % 2]
    stop.set()
    for t in threads:
        t.join()
    assert not bad


def test_armature_matches_pinocchio():
    pin = pytest.importorskip("pinocchio")
    for name in ("ur5", "panda"):
        path = erd_urdf(name)
        robot, model = dv.Robot.from_urdf(path), pin.buildModelFromUrdf(path)
        iv = np.array([model.joints[model.getJointId(n)].idx_v for n in robot.joint_names])
        arm = np.linspace(0.05, 0.5, robot.dof)
        robot.armature = arm
        pa = np.zeros(model.nv)
        pa[iv] = arm
        model.armature = pa
        data = model.createData()
        rng = np.random.default_rng(5)
        for _ in range(3):
            q, v, a = rng.uniform(-1.5, 1.5, (3, robot.dof))
            qp = pin_q(model, robot.joint_names, q)
            vp, ap = np.zeros(model.nv), np.zeros(model.nv)
            vp[iv], ap[iv] = v, a
            m = pin.crba(model, data, qp)
            m = np.triu(m) + np.triu(m, 1).T
            assert_rel(robot.mass_matrix(q), m[np.ix_(iv, iv)], tol=1e-12, what=f"{name} crba")
            tau = pin.rnea(model, data, qp, vp, ap)
            assert_rel(robot.inverse_dynamics(q, v, a), tau[iv], tol=1e-12, what=f"{name} rnea")
            t = rng.uniform(-5, 5, robot.dof)
            tp = np.zeros(model.nv)
            tp[iv] = t
            assert_rel(robot.forward_dynamics(q, v, t), pin.aba(model, data, qp, vp, tp)[iv], tol=1e-10, what=f"{name} aba")


def urdf_dynamics(path):
    """Each joint's (damping, friction) read from the URDF text here."""
    out = {}
    for j in ET.parse(path).getroot().iter("joint"):
        d = j.find("dynamics")
        if d is not None:
            out[j.get("name")] = (float(d.get("damping", 0)), float(d.get("friction", 0)))
    return out


@pytest.mark.parametrize("name", ["panda", "z1", "talos"])
def test_urdf_dynamics_loaded_when_asked(name):
    path = erd_urdf(name)
    plain, fr = dv.Robot.from_urdf(path), dv.Robot.from_urdf(path, friction=True)
    assert not plain.has_actuators
    table = urdf_dynamics(path)
    damping = np.array([table.get(n, (0.0, 0.0))[0] for n in fr.joint_names])
    friction = np.array([table.get(n, (0.0, 0.0))[1] for n in fr.joint_names])
    assert np.any(damping > 0) or np.any(friction > 0)
    np.testing.assert_array_equal(fr.viscous_friction, damping)
    np.testing.assert_array_equal(fr.coulomb_friction, np.column_stack([friction, -friction]))
    np.testing.assert_array_equal(fr.armature, 0.0)
    rng = np.random.default_rng(1)
    q, v, a = rng.uniform(-1, 1, (3, fr.dof))
    v[0] = 0.0
    expect = plain.inverse_dynamics(q, v, a) + damping * v + friction * np.sign(v)
    assert_rel(fr.inverse_dynamics(q, v, a), expect, what="ID with <dynamics>")
    np.testing.assert_array_equal(fr.mass_matrix(q), plain.mass_matrix(q))
    # to_urdf writes what the robot carries and reads back
    back = dv.Robot.from_urdf_string(fr.to_urdf(), friction=True)
    np.testing.assert_array_equal(back.viscous_friction, fr.viscous_friction)
    np.testing.assert_array_equal(back.coulomb_friction, fr.coulomb_friction)
    assert_rel(back.inverse_dynamics(q, v, a), fr.inverse_dynamics(q, v, a), tol=1e-12, what="round trip")


def test_urdf_export_of_motors():
    r = dv.models.puma560(motors=True)
    text = r.to_urdf()
    # viscous friction goes to <dynamics damping>, the asymmetric Coulomb pairs and the armature
    # (no URDF element) to a comment
    assert text.count("<dynamics damping=") == 6
    assert text.count("armature") >= 6
    back = dv.Robot.from_urdf_string(text, friction=True)
    np.testing.assert_allclose(back.viscous_friction, r.viscous_friction, rtol=1e-15)
    np.testing.assert_array_equal(back.armature, 0.0)
    np.testing.assert_array_equal(back.coulomb_friction, 0.0)
    plain = dv.models.puma560().to_urdf()
    assert "<dynamics" not in plain


def test_bad_urdf_dynamics_is_refused():
    xml = """<robot name="r"><link name="a"/><link name="b"><inertial><mass value="1"/>
    <inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial></link>
    <joint name="j" type="continuous"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/>
    <dynamics damping="-1" friction="0"/></joint></robot>"""
    assert dv.Robot.from_urdf_string(xml).dof == 1  # ignored unless asked
    with pytest.raises(dv.UrdfError, match="dynamics"):
        dv.Robot.from_urdf_string(xml, friction=True)
