"""Rigid-body dynamics of ``Robot``: against Pinocchio on example-robot-data URDFs (serial and
branching) and on DH robots rebuilt joint by joint as Pinocchio models here, against the planar
2R arm's closed form derived here with sympy, and against the physical identities."""

from __future__ import annotations

import json

import numpy as np
import pytest

import denavit as dv
from conftest import erd_urdf, pin_q

pin = pytest.importorskip("pinocchio")

URDF_ROBOTS = ["ur5", "panda", "talos", "solo12", "romeo", "baxter", "tiago", "kinova", "xarm7", "z1", "double_pendulum_continuous", "allegro"]


def assert_rel(ours, expect, tol=1e-9, what=""):
    """max |ours - expect| <= tol * max |expect| (relative to the quantity's size)."""
    ours, expect = np.asarray(ours, float), np.asarray(expect, float)
    assert ours.shape == expect.shape, what
    scale = max(np.abs(expect).max(), 1e-300)
    err = np.abs(ours - expect).max()
    assert err <= tol * scale, f"{what}: error {err:.3e} vs scale {scale:.3e}"


class PinPair:
    """A denavit robot and the matching Pinocchio model; converts q/v/matrices by joint name
    (Pinocchio's continuous joints are (cos, sin))."""

    def __init__(self, robot: dv.Robot, model):
        self.robot, self.model, self.data = robot, model, model.createData()
        self.iv = np.array([model.joints[model.getJointId(n)].idx_v for n in robot.joint_names])
        assert model.nv == robot.dof and sorted(self.iv) == list(range(robot.dof))

    def q(self, q):
        return pin_q(self.model, self.robot.joint_names, q)

    def v(self, v):
        out = np.zeros(self.model.nv)
        out[self.iv] = v
        return out

    def vec(self, x):  # Pinocchio joint-space vector -> denavit order
        return np.asarray(x)[self.iv]

    def mat(self, m):
        return np.asarray(m)[np.ix_(self.iv, self.iv)]


def random_state(robot, rng):
    lo = np.where(np.isfinite(robot.lower_limits), robot.lower_limits, -np.pi)
    hi = np.where(np.isfinite(robot.upper_limits), robot.upper_limits, np.pi)
    n = robot.dof
    return rng.uniform(lo, hi), rng.uniform(-1.5, 1.5, n), rng.uniform(-3, 3, n)


def compare_with_pinocchio(pair: PinPair, rng, trials=3):
    robot, model, data = pair.robot, pair.model, pair.data
    for _ in range(trials):
        q, v, a = random_state(robot, rng)
        qp, vp, ap = pair.q(q), pair.v(v), pair.v(a)
        assert_rel(robot.inverse_dynamics(q, v, a), pair.vec(pin.rnea(model, data, qp, vp, ap)), what="rnea")
        m = pin.crba(model, data, qp)
        m = np.triu(m) + np.triu(m, 1).T
        assert_rel(robot.mass_matrix(q), pair.mat(m), what="crba")
        tau = robot.inverse_dynamics(q, v, a) + rng.uniform(-5, 5, robot.dof)
        assert_rel(robot.forward_dynamics(q, v, tau), pair.vec(pin.aba(model, data, qp, vp, pair.v(tau))), what="aba")
        assert_rel(robot.coriolis_matrix(q, v), pair.mat(pin.computeCoriolisMatrix(model, data, qp, vp)), what="C")
        assert_rel(robot.gravity_torques(q), pair.vec(pin.computeGeneralizedGravity(model, data, qp)), what="g")
        assert_rel(robot.nonlinear_effects(q, v), pair.vec(pin.nonLinearEffects(model, data, qp, vp)), what="nle")
        assert_rel(robot.kinetic_energy(q, v), pin.computeKineticEnergy(model, data, qp, vp), what="T")
        assert_rel(robot.potential_energy(q), pin.computePotentialEnergy(model, data, qp), what="V")
        assert_rel(robot.center_of_mass(q), pin.centerOfMass(model, data, qp), what="com")


@pytest.mark.parametrize("name", URDF_ROBOTS)
def test_urdf_dynamics_match_pinocchio(name):
    path = erd_urdf(name)
    pair = PinPair(dv.Robot.from_urdf(path), pin.buildModelFromUrdf(path))
    compare_with_pinocchio(pair, np.random.default_rng(URDF_ROBOTS.index(name)), trials=3)


def test_urdf_external_wrenches_match_pinocchio():
    path = erd_urdf("talos")
    robot = dv.Robot.from_urdf(path)
    pair = PinPair(robot, pin.buildModelFromUrdf(path))
    rng = np.random.default_rng(3)
    q, v, a = random_state(robot, rng)
    f = rng.uniform(-10, 10, (robot.dof, 6))
    fext = [pin.Force.Zero() for _ in range(pair.model.njoints)]
    for i, name in enumerate(robot.joint_names):
        fext[pair.model.getJointId(name)] = pin.Force(f[i, :3], f[i, 3:])
    qp, vp = pair.q(q), pair.v(v)
    tau = robot.inverse_dynamics(q, v, a, f_ext=f)
    assert_rel(tau, pair.vec(pin.rnea(pair.model, pair.data, qp, vp, pair.v(a), fext)), what="rnea fext")
    assert_rel(robot.forward_dynamics(q, v, tau, f_ext=f), a, tol=1e-8, what="aba fext")
    expect = pair.vec(pin.aba(pair.model, pair.data, qp, vp, pair.v(tau), fext))
    assert_rel(robot.forward_dynamics(q, v, tau, f_ext=f), expect, what="aba fext vs pin")


# --- DH robots rebuilt as Pinocchio models -----------------------------------------------------


def rot_x(t):
    c, s = np.cos(t), np.sin(t)
    return np.array([[1, 0, 0, 0], [0, c, -s, 0], [0, s, c, 0], [0, 0, 0, 1.0]])


def rot_z(t):
    c, s = np.cos(t), np.sin(t)
    return np.array([[c, -s, 0, 0], [s, c, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1.0]])


def trans(x, y, z):
    t = np.eye(4)
    t[:3, 3] = [x, y, z]
    return t


def pin_model_from_dh(robot: dv.Robot):
    """The DH robot as a Pinocchio chain: joint i sits at DH frame i-1 (standard) or at
    frame_{i-1} Rx(alpha) Tx(a) (modified) and turns/slides along its z, because
    Rz(theta + q) = Rz(q) Rz(theta) and Tz(d + q) = Tz(q) Tz(d) commute with the constant
    rest of A_i; link i's inertia (given in link frame i) hangs off the joint at the rest."""
    model = pin.Model()
    model.gravity.linear = np.asarray(robot.gravity)
    modified = robot.dh_convention == "modified"
    parent, prev = 0, robot.base  # prev: link frame i-1 in the parent joint's frame
    posts = []
    for name, link in zip(robot.joint_names, robot.dh_links()):
        if modified:
            pre, post = rot_x(link.alpha) @ trans(link.a, 0, 0), rot_z(link.theta) @ trans(0, 0, link.d)
        else:
            pre, post = np.eye(4), rot_z(link.theta) @ trans(0, 0, link.d) @ trans(link.a, 0, 0) @ rot_x(link.alpha)
        place = prev @ pre
        jm = pin.JointModelRZ() if link.joint == "revolute" else pin.JointModelPZ()
        jid = model.addJoint(parent, jm, pin.SE3(place[:3, :3], place[:3, 3]), name)
        inertia = pin.Inertia(link.mass, np.asarray(link.com), np.asarray(link.inertia))
        model.appendBodyToJoint(jid, inertia, pin.SE3(post[:3, :3], post[:3, 3]))
        parent, prev = jid, post
        posts.append(post)
    return model, posts


def modified_dh_arm() -> dv.Robot:
    """A 5-DOF modified-DH arm with a prismatic joint, offsets and full inertia tensors."""
    def tensor(a, b, c, r):
        d = np.diag([a, b, c]).astype(float)
        return r @ d @ r.T

    r = rot_z(0.3)[:3, :3] @ rot_x(0.7)[:3, :3]
    links = [
        dv.DHLink(a=0.0, alpha=0.0, d=0.3, theta=0.1, mass=3.0, com=[0.0, 0.05, -0.1], inertia=tensor(0.03, 0.04, 0.05, r)),
        dv.DHLink(a=0.05, alpha=-np.pi / 2, d=0.0, theta=-0.4, mass=2.5, com=[0.2, 0.0, 0.02], inertia=tensor(0.02, 0.06, 0.07, r.T)),
        dv.DHLink(a=0.4, alpha=0.0, d=0.1, theta=0.0, joint="prismatic", limits=(0.0, 0.5), mass=1.5, com=[0.0, 0.0, -0.2], inertia=tensor(0.01, 0.01, 0.015, r)),
        dv.DHLink(a=0.0, alpha=np.pi / 2, d=0.25, theta=0.2, mass=0.8, com=[0.01, -0.02, 0.03], inertia=[0.004, 0.005, 0.006]),
        dv.DHLink(a=0.02, alpha=-np.pi / 3, d=0.0, theta=0.0, mass=0.4, com=[0.0, 0.0, 0.05], inertia=[0.001, 0.001, 0.0015, 1e-4, 0, 0]),
    ]
    return dv.Robot.from_dh(links, convention="modified", name="mdh5")


@pytest.mark.parametrize("make", [dv.models.puma560, dv.models.stanford, modified_dh_arm, dv.models.ur5])
def test_dh_robots_match_independent_pinocchio_model(make):
    robot = make()
    model, posts = pin_model_from_dh(robot)
    pair = PinPair(robot, model)
    # The rebuilt chain has the same kinematics (a check on the rebuild itself).
    q = np.linspace(0.1, 0.6, robot.dof)
    pin.forwardKinematics(pair.model, pair.data, pair.q(q))
    frames = robot.fk_all(q)
    for i, post in enumerate(posts):
        np.testing.assert_allclose(pair.data.oMi[i + 1].homogeneous @ post, frames[f"link{i + 1}"], atol=1e-12)
    compare_with_pinocchio(pair, np.random.default_rng(7), trials=3)


# --- Planar 2R: closed form derived here ---------------------------------------------------------


@pytest.fixture(scope="module")
def planar_closed_form():
    """D, c_ijk and phi_k of the planar 2R arm with uniform rods, gravity along -y, derived from
    the centre-of-mass kinematics with sympy (T = sum 1/2 m |p_c'|^2 + 1/2 I w^2, V = sum m g y_c)."""
    sp = pytest.importorskip("sympy")
    q1, q2, l1, l2, m1, m2, g = sp.symbols("q1 q2 l1 l2 m1 m2 g", real=True)
    q = [q1, q2]
    pc1 = sp.Matrix([l1 / 2 * sp.cos(q1), l1 / 2 * sp.sin(q1)])
    pc2 = sp.Matrix([l1 * sp.cos(q1) + l2 / 2 * sp.cos(q1 + q2), l1 * sp.sin(q1) + l2 / 2 * sp.sin(q1 + q2)])
    j1, j2 = pc1.jacobian(q), pc2.jacobian(q)
    jw1, jw2 = sp.Matrix([[1, 0]]), sp.Matrix([[1, 1]])
    d = m1 * j1.T * j1 + m2 * j2.T * j2 + m1 * l1**2 / 12 * jw1.T * jw1 + m2 * l2**2 / 12 * jw2.T * jw2
    d = sp.simplify(d)
    c = [[[sp.simplify((sp.diff(d[k, j], q[i]) + sp.diff(d[k, i], q[j]) - sp.diff(d[i, j], q[k])) / 2) for k in range(2)] for j in range(2)] for i in range(2)]
    v = m1 * g * pc1[1] + m2 * g * pc2[1]
    phi = [sp.diff(v, qi) for qi in q]
    args = (q1, q2, l1, l2, m1, m2, g)
    return sp.lambdify(args, d, "numpy"), sp.lambdify(args, c, "numpy"), sp.lambdify(args, phi, "numpy"), sp.lambdify(args, v, "numpy")


def test_planar_2r_matches_sympy_closed_form(planar_closed_form):
    d_f, c_f, phi_f, v_f = planar_closed_form
    l1, l2, m1, m2, g = 0.8, 0.6, 2.0, 1.2, 9.81
    robot = dv.models.planar_2r(l1, l2, m1, m2)
    np.testing.assert_allclose(robot.gravity, [0.0, -g, 0.0])
    rng = np.random.default_rng(5)
    for _ in range(10):
        q = rng.uniform(-3, 3, 2)
        v = rng.uniform(-2, 2, 2)
        args = (q[0], q[1], l1, l2, m1, m2, g)
        np.testing.assert_allclose(robot.mass_matrix(q), np.array(d_f(*args), float), atol=1e-12)
        c = np.array(c_f(*args), float)
        np.testing.assert_allclose(robot.christoffel(q), c, atol=1e-12)
        np.testing.assert_allclose(robot.gravity_torques(q), np.array(phi_f(*args), float), atol=1e-12)
        np.testing.assert_allclose(robot.potential_energy(q), v_f(*args), atol=1e-12)
        np.testing.assert_allclose(robot.coriolis_matrix(q, v), np.einsum("ijk,i->kj", c, v), atol=1e-12)


# --- Identities, batching, errors -----------------------------------------------------------------


@pytest.mark.parametrize("make", [dv.models.puma560, lambda: dv.Robot.from_urdf(erd_urdf("solo12"))])
def test_identities(make):
    robot = make()
    rng = np.random.default_rng(2)
    q, v, a = random_state(robot, rng)
    d = robot.mass_matrix(q)
    c = robot.coriolis_matrix(q, v)
    g = robot.gravity_torques(q)
    assert_rel(robot.inverse_dynamics(q, v, a), d @ a + c @ v + g, 1e-10, "rnea = D a + C v + g")
    assert_rel(robot.forward_dynamics(q, v, robot.inverse_dynamics(q, v, a)), a, 1e-8, "aba(rnea) = a")
    np.testing.assert_array_equal(d, d.T)
    assert np.linalg.eigvalsh(d).min() > 0
    h = 1e-5
    ddot = (robot.mass_matrix(q + h * v) - robot.mass_matrix(q - h * v)) / (2 * h)
    assert_rel(c + c.T, ddot, 1e-7, "Ddot = C + C^T")
    chris = robot.christoffel(q)
    np.testing.assert_array_equal(chris, chris.transpose(1, 0, 2))
    dd = np.array([(robot.mass_matrix(q + h * e) - robot.mass_matrix(q - h * e)) / (2 * h) for e in np.eye(robot.dof)])
    fd = 0.5 * (np.einsum("ikj->ijk", dd) + np.einsum("jki->ijk", dd) - np.einsum("kij->ijk", dd))
    assert_rel(chris, fd, 1e-7, "Christoffel vs FD")
    assert_rel(np.einsum("ijk,i->kj", chris, v), c, 1e-11, "C from Christoffel")
    dv_dq = np.array([(robot.potential_energy(q + h * e) - robot.potential_energy(q - h * e)) / (2 * h) for e in np.eye(robot.dof)])
    assert_rel(g, dv_dq, 1e-7, "g = dV/dq")
    assert_rel(robot.kinetic_energy(q, v), 0.5 * v @ d @ v, 1e-12, "T = 1/2 v D v")


def test_batched_and_broadcast_calls_equal_single_calls():
    robot = dv.models.stanford()
    rng = np.random.default_rng(9)
    n = 7
    qs = np.column_stack([rng.uniform(-1, 1, (n, 2)), rng.uniform(0.4, 1.0, n), rng.uniform(-1, 1, (n, 3))])
    v = rng.uniform(-1, 1, 6)  # broadcast against the batch
    a = rng.uniform(-1, 1, (n, 6))
    tau = robot.inverse_dynamics(qs, v, a)
    assert tau.shape == (n, 6)
    assert robot.mass_matrix(qs).shape == (n, 6, 6)
    assert robot.christoffel(qs).shape == (n, 6, 6, 6)
    assert robot.kinetic_energy(qs, v).shape == (n,)
    assert robot.center_of_mass(qs).shape == (n, 3)
    assert isinstance(robot.kinetic_energy(qs[0], v), float)
    assert isinstance(robot.potential_energy(qs[0]), float)
    for k in range(n):
        np.testing.assert_array_equal(tau[k], robot.inverse_dynamics(qs[k], v, a[k]))
        np.testing.assert_array_equal(robot.coriolis_matrix(qs, v)[k], robot.coriolis_matrix(qs[k], v))
        np.testing.assert_array_equal(robot.gravity_torques(qs)[k], robot.gravity_torques(qs[k]))
        np.testing.assert_array_equal(robot.nonlinear_effects(qs, v)[k], robot.nonlinear_effects(qs[k], v))
        np.testing.assert_allclose(robot.forward_dynamics(qs, v, tau)[k], a[k], atol=1e-9)
        assert robot.potential_energy(qs)[k] == robot.potential_energy(qs[k])
    f = rng.uniform(-1, 1, (n, 6, 6))
    tf = robot.inverse_dynamics(qs, v, a, f_ext=f)
    np.testing.assert_array_equal(tf[2], robot.inverse_dynamics(qs[2], v, a[2], f_ext=f[2]))


def test_bad_inputs_raise_named_errors():
    robot = dv.models.ur5()
    z = np.zeros(6)
    with pytest.raises(dv.DimensionError):
        robot.inverse_dynamics(np.zeros(5), z, z)
    with pytest.raises(dv.DimensionError):
        robot.inverse_dynamics(np.zeros((3, 6)), np.zeros((4, 6)), z)
    with pytest.raises(dv.NonFiniteError):
        robot.forward_dynamics(z, [0, 0, np.nan, 0, 0, 0], z)
    with pytest.raises(dv.DimensionError):
        robot.inverse_dynamics(z, z, z, f_ext=np.zeros((6, 3)))
    with pytest.raises(dv.NonFiniteError):
        robot.inverse_dynamics(z, z, z, f_ext=np.full((6, 6), np.inf))
    with pytest.raises(dv.DTypeError):
        robot.mass_matrix(np.zeros(6, dtype=complex))
    massless = dv.models.planar_2r(1.0, 1.0, 1.0, 0.0)
    with pytest.raises(dv.NotPositiveDefiniteError):
        massless.forward_dynamics([0.1, 0.2], [0, 0], [1.0, 0.0])
    with pytest.raises(dv.NumericalError):
        dv.models.planar_2r(1.0, 1.0, 0.0, 0.0).center_of_mass([0.0, 0.0])


def test_gravity_setting_changes_dynamics():
    robot = dv.models.planar_2r()
    q = np.array([0.3, -0.2])
    g0 = robot.gravity_torques(q)
    robot.gravity = [0.0, -2 * 9.81, 0.0]
    np.testing.assert_allclose(robot.gravity_torques(q), 2 * g0, rtol=1e-14)
    robot.gravity = [0.0, 0.0, -9.81]  # perpendicular to the plane of motion
    np.testing.assert_allclose(robot.gravity_torques(q), 0.0, atol=1e-14)


def test_cli_dynamics_and_report(capsys):
    from denavit.cli import main

    assert main(["dynamics", "puma560", "--q", "0", "0.5", "-0.3", "0", "0.2", "0", "--qd", "1", "0", "0", "0", "0", "0", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    robot = dv.models.puma560()
    q = np.array([0, 0.5, -0.3, 0, 0.2, 0])
    qd = np.array([1.0, 0, 0, 0, 0, 0])
    np.testing.assert_allclose(out["D"], robot.mass_matrix(q), rtol=1e-12)
    np.testing.assert_allclose(out["C"], robot.coriolis_matrix(q, qd), rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(out["g"], robot.gravity_torques(q), rtol=1e-12)
    np.testing.assert_allclose(out["tau"], robot.inverse_dynamics(q, qd, np.zeros(6)), rtol=1e-12, atol=1e-15)
    assert main(["dynamics", "planar_2r", "--q", "30", "45", "--deg"]) == 0
    text = capsys.readouterr().out
    assert "D(q)" in text and "C(q, qdot)" in text and "g(q)" in text and "tau" in text
    assert main(["report", "ur5", "--json"]) == 0
    rep = json.loads(capsys.readouterr().out)
    assert "dynamics" in rep
    assert np.array(rep["dynamics"]["D"]).shape == (6, 6)
