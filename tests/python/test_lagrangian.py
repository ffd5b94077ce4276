"""Lagrangian systems: the planar elbow drives, user systems (callables and sympy), coupling and
simulation. Closed forms are derived here from the geometry with sympy, not copied."""

import math

import numpy as np
import pytest
import sympy as sp

import denavit as dv

G = 9.81
rng = np.random.default_rng(7)
QS = rng.uniform(-np.pi, np.pi, size=(6, 2))


def geometry_D_V(drive, m, l, lc, I):
    """D(q), V(q) from centre-of-mass positions and link angular rates (sympy, in the test)."""
    q1, q2 = sp.symbols("q1 q2")
    q = [q1, q2]
    u = lambda a: sp.Matrix([sp.cos(a), sp.sin(a)])  # noqa: E731
    if drive == "direct":
        coms = [lc[0] * u(q1), l[0] * u(q1) + lc[1] * u(q1 + q2)]
        w = [[1, 0], [1, 1]]
    elif drive == "remote":
        coms = [lc[0] * u(q1), l[0] * u(q1) + lc[1] * u(q2)]
        w = [[1, 0], [0, 1]]
    else:
        A, B = l[0] * u(q1), l[1] * u(q2)
        coms = [lc[0] * u(q1), lc[1] * u(q2), B + lc[2] * u(q1), A + lc[3] * u(q2 + sp.pi)]
        w = [[1, 0], [0, 1], [1, 0], [0, 1]]
    D = sp.zeros(2, 2)
    V = 0
    for mi, Ii, r, wi in zip(m, I, coms, w):
        J = r.jacobian(q)
        wv = sp.Matrix([wi])
        D += mi * J.T * J + Ii * wv.T * wv
        V += mi * G * r[1]
    return D.applyfunc(sp.simplify), sp.simplify(V), q


PARAMS = {
    "direct": ([1.3, 0.8], [0.9, 0.7], [0.4, 0.3], [0.05, 0.03]),
    "remote": ([1.3, 0.8], [0.9, 0.7], [0.4, 0.3], [0.05, 0.03]),
    "parallelogram": ([1.3, 0.4, 0.6, 0.9], [0.9, 0.3, 0.9, 0.8], [0.4, 0.15, 0.45, 0.2], [0.05, 0.01, 0.04, 0.06]),
}


@pytest.mark.parametrize("drive", ["direct", "remote", "parallelogram"])
def test_builtin_matches_geometry(drive):
    m, l, lc, I = PARAMS[drive]
    arm = dv.models.planar_elbow(drive, m, l, lc, I)
    D, V, q = geometry_D_V(drive, m, l, lc, I)
    dD = [D.diff(qi) for qi in q]
    fD = sp.lambdify(q, D)
    fc = sp.lambdify(q, [[[(dD[i][k, j] + dD[j][k, i] - dD[k][i, j]) / 2 for k in range(2)] for j in range(2)] for i in range(2)])
    fphi = sp.lambdify(q, [sp.diff(V, qk) for qk in q])
    fV = sp.lambdify(q, V)
    for x in QS:
        np.testing.assert_allclose(arm.mass_matrix(x), np.array(fD(*x), dtype=float), atol=1e-13)
        np.testing.assert_allclose(arm.christoffel(x), np.array(fc(*x), dtype=float), atol=1e-13)
        np.testing.assert_allclose(arm.gravity_torques(x), np.array(fphi(*x), dtype=float), atol=1e-12)
        assert arm.potential_energy(x) == pytest.approx(float(fV(*x)), abs=1e-12)
    # batched calls equal row-by-row calls
    np.testing.assert_allclose(arm.christoffel(QS), np.array([arm.christoffel(x) for x in QS]))
    np.testing.assert_allclose(arm.kinetic_energy(QS, QS[::-1]), [arm.kinetic_energy(a, b) for a, b in zip(QS, QS[::-1])])


def test_coupling_contract_and_results():
    direct = dv.models.planar_elbow("direct").coupling()
    remote = dv.models.planar_elbow("remote").coupling()
    para = dv.models.planar_elbow("parallelogram").coupling()
    for c in (direct, remote, para):
        for name in ("has_coriolis", "has_centrifugal", "inertia_diagonal", "inertia_constant", "gravity_coupled", "decoupled"):
            assert isinstance(getattr(c, name), bool)
        assert isinstance(c.nonzero_christoffel, list) and c.tol == 1e-9
        assert "decoupled" in str(c)
    assert direct.has_coriolis and direct.has_centrifugal and not direct.decoupled
    assert sorted(direct.nonzero_christoffel) == [(0, 0, 1), (0, 1, 0), (1, 0, 0), (1, 1, 0)]
    assert direct.decoupling_condition is None
    assert not remote.has_coriolis and remote.has_centrifugal
    assert sorted(remote.nonzero_christoffel) == [(0, 0, 1), (1, 1, 0)]
    assert para.decoupled and not para.has_coriolis and not para.has_centrifugal
    assert para.inertia_diagonal and para.inertia_constant and not para.gravity_coupled
    assert para.nonzero_christoffel == [] and abs(para.decoupling_condition) < 1e-15
    assert para.to_dict()["decoupled"] is True


@pytest.mark.parametrize("m4", [0.5, 0.999, 1.0, 1.2])
def test_parallelogram_decoupled_iff_condition(m4):
    base = dv.models.planar_elbow("parallelogram")
    m = list(base.m)
    m[3] = m4
    arm = dv.models.planar_elbow("parallelogram", m, base.l, base.lc, base.I)
    value = m[2] * base.l[1] * base.lc[2] - m[3] * base.l[0] * base.lc[3]
    c = arm.coupling()
    assert c.decoupling_condition == pytest.approx(value, abs=1e-15)
    assert c.decoupled == (abs(value) < 1e-12)
    assert c.inertia_diagonal == c.decoupled and c.has_centrifugal == (not c.decoupled)
    assert not c.has_coriolis
    for name, v in arm.balancing_parameters().items():
        kw = {"m": list(m), "lc": list(base.lc)}
        key, i = {"m3": ("m", 2), "m4": ("m", 3), "lc3": ("lc", 2), "lc4": ("lc", 3)}[name]
        kw[key][i] = v
        fixed = dv.models.planar_elbow("parallelogram", kw["m"], base.l, kw["lc"], base.I)
        assert fixed.coupling().decoupled, (name, v)


# --- a user system typed in from the direct-drive D and V (relative angles) ---

M, L = (1.3, 0.8), (0.9, 0.7)
LC = (L[0] / 2, L[1] / 2)
II = (M[0] * L[0] ** 2 / 12, M[1] * L[1] ** 2 / 12)


def direct_D(q):
    c2 = math.cos(q[1])
    d22 = M[1] * LC[1] ** 2 + II[1]
    d12 = d22 + M[1] * L[0] * LC[1] * c2
    d11 = M[0] * LC[0] ** 2 + II[0] + M[1] * (L[0] ** 2 + LC[1] ** 2 + 2 * L[0] * LC[1] * c2) + II[1]
    return [[d11, d12], [d12, d22]]


def direct_V(q):
    return G * (M[0] * LC[0] * math.sin(q[0]) + M[1] * (L[0] * math.sin(q[0]) + LC[1] * math.sin(q[0] + q[1])))


def sympy_direct():
    q1, q2 = sp.symbols("q1 q2")
    m1, m2, l1, l2, lc1, lc2, I1, I2, g = sp.symbols("m1 m2 l1 l2 lc1 lc2 I1 I2 g")
    D = sp.Matrix(
        [
            [m1 * lc1**2 + I1 + m2 * (l1**2 + lc2**2 + 2 * l1 * lc2 * sp.cos(q2)) + I2, m2 * (lc2**2 + l1 * lc2 * sp.cos(q2)) + I2],
            [m2 * (lc2**2 + l1 * lc2 * sp.cos(q2)) + I2, m2 * lc2**2 + I2],
        ]
    )
    V = g * (m1 * lc1 * sp.sin(q1) + m2 * (l1 * sp.sin(q1) + lc2 * sp.sin(q1 + q2)))
    params = {m1: M[0], m2: M[1], l1: L[0], l2: L[1], lc1: LC[0], lc2: LC[1], I1: II[0], I2: II[1], g: G}
    return D, V, [q1, q2], params


def user_systems():
    D, V, q, params = sympy_direct()
    return [
        dv.LagrangianSystem(mass_matrix=direct_D, potential=direct_V, dof=2),
        dv.LagrangianSystem.from_sympy(D, V, q, params=params),
    ]


def references():
    refs = [dv.models.planar_elbow("direct", M, L, LC, II)]
    robot = dv.models.planar_2r(L[0], L[1], M[0], M[1])
    if hasattr(robot, "inverse_dynamics"):
        refs.append(robot)
    return refs


@pytest.mark.parametrize("sys_index", [0, 1])
def test_user_system_equals_builtin_and_robot(sys_index):
    sys = user_systems()[sys_index]
    v, a = rng.normal(size=(6, 2)), rng.normal(size=(6, 2))
    tol = 1e-9 if sys_index == 0 else 1e-12  # 6th-order differences vs exact sympy
    for ref in references():
        for x, vv, aa in zip(QS, v, a):
            np.testing.assert_allclose(sys.mass_matrix(x), ref.mass_matrix(x), atol=1e-12)
            np.testing.assert_allclose(sys.christoffel(x), ref.christoffel(x), atol=tol)
            np.testing.assert_allclose(sys.coriolis_matrix(x, vv), ref.coriolis_matrix(x, vv), atol=tol)
            np.testing.assert_allclose(sys.gravity_torques(x), ref.gravity_torques(x), atol=tol * 10)
            tau = sys.inverse_dynamics(x, vv, aa)
            np.testing.assert_allclose(tau, ref.inverse_dynamics(x, vv, aa), atol=tol * 10)
            np.testing.assert_allclose(sys.forward_dynamics(x, vv, tau), aa, atol=tol * 100)
            assert sys.kinetic_energy(x, vv) == pytest.approx(ref.kinetic_energy(x, vv), abs=1e-12)
        # potential energies agree up to the zero level (the same here: V = 0 at y = 0)
        assert sys.potential_energy(QS[0]) - sys.potential_energy(QS[1]) == pytest.approx(
            ref.potential_energy(QS[0]) - ref.potential_energy(QS[1]), abs=1e-10
        )
    # batched
    np.testing.assert_allclose(sys.gravity_torques(QS), np.array([sys.gravity_torques(x) for x in QS]))


def test_user_system_coupling_matches_builtin():
    ref = dv.models.planar_elbow("direct", M, L, LC, II).coupling()
    for sys in user_systems():
        c = sys.coupling(tol=1e-8)
        assert sorted(c.nonzero_christoffel) == sorted(ref.nonzero_christoffel)
        assert (c.has_coriolis, c.has_centrifugal, c.inertia_diagonal, c.gravity_coupled, c.decoupled) == (
            ref.has_coriolis,
            ref.has_centrifugal,
            ref.inertia_diagonal,
            ref.gravity_coupled,
            ref.decoupled,
        )


def test_equations_printed_in_the_notes_form():
    D, V, q, params = sympy_direct()
    sys = dv.LagrangianSystem.from_sympy(D, V, q, params=params)
    text = sys.equations()
    first, second = text.split("tau_2")
    # equation 1 has c_121 q1' q2' + c_211 q2' q1' + c_221 q2'^2, equation 2 only c_112 q1'^2
    for piece in ("tau_1 = d_11 q1'' + d_12 q2''", "c_121 q1' q2'", "c_211 q2' q1'", "c_221 q2'^2", "phi_1"):
        assert piece in first, text
    assert "c_111" not in text and "c_222" not in text and "c_122" not in text
    assert "c_112 q1'^2" in second and "phi_2" in second
    latex = sys.equations_latex()
    assert latex.startswith("\\begin{aligned}") and "\\tau_{1}" in latex and "\\dot{q_{1}}" in latex
    # the remote drive typed in symbolically has no Coriolis term
    q1, q2 = sp.symbols("q1 q2")
    a, b, c = sp.Rational(3, 2), sp.Rational(2, 5), sp.Rational(1, 3)
    remote = dv.LagrangianSystem.from_sympy(sp.Matrix([[a, b * sp.cos(q2 - q1)], [b * sp.cos(q2 - q1), c]]), 9 * sp.sin(q1) + sp.sin(q2), [q1, q2])
    t = remote.equations()
    assert "c_121" not in t and "c_211" not in t and "c_221 q2'^2" in t and "c_112 q1'^2" in t
    with pytest.raises(dv.InvalidParameterError):
        dv.LagrangianSystem.from_sympy(D, V, q)  # free symbols without params
    with pytest.raises(dv.InvalidParameterError):
        dv.LagrangianSystem(direct_D, direct_V, dof=2).equations()


def test_holding_torque_is_gravity():
    for drive in ("direct", "remote", "parallelogram"):
        arm = dv.models.planar_elbow(drive)
        q0 = np.array([0.4, -0.8])
        g = arm.gravity_torques(q0)
        np.testing.assert_allclose(arm.inverse_dynamics(q0, [0, 0], [0, 0]), g, atol=1e-14)
        out = dv.simulate(arm, q0, [0, 0], 1.0, torque=lambda t, q, v: g, method="rk4", dt=1e-2)
        assert np.abs(out.q - q0).max() < 1e-12
    sys = user_systems()[0]
    g = sys.gravity_torques(q0)
    out = dv.simulate(sys, q0, [0, 0], 0.5, torque=lambda t, q, v: g, method="rk4", dt=5e-2)
    assert np.abs(out.q - q0).max() < 1e-10


@pytest.mark.parametrize("method", ["rk4", "dopri5"])
def test_energy_conserved_without_torque(method):
    """Stated tolerance: |E - E0| <= 1e-7 max|V| (rk4 dt = 1e-3; dopri5 rtol = 1e-10)."""
    for system in (dv.models.planar_elbow("direct"), dv.models.planar_elbow("parallelogram"), user_systems()[1]):
        kw = dict(method=method, dt=1e-3, rtol=1e-10, atol=1e-12)
        if isinstance(system, dv.LagrangianSystem):
            kw["dt"] = 2e-3  # a Python system is slower: integrate 1 s at 2e-3
        out = dv.simulate(system, [0.2, 1.1], [1.5, -2.0], 1.0 if isinstance(system, dv.LagrangianSystem) else 3.0, **kw)
        scale = max(1.0, np.abs([system.potential_energy(x) for x in out.q]).max())
        drift = np.abs(out.energy - out.energy[0]).max()
        assert drift <= 1e-7 * scale, (system, drift)
        assert out.t[0] == 0.0 and out.q.shape == (len(out), 2)


def test_computed_torque_tracks():
    arm = dv.models.planar_elbow("remote")
    motion = dv.JointTrajectory.quintic([0.0, 0.0], [1.0, -0.6], 0.0, 1.0)
    ctrl = dv.ComputedTorque(arm, motion, kp=100.0, kd=20.0)
    out = dv.simulate(arm, [0.0, 0.0], [0.0, 0.0], 1.5, torque=ctrl, method="rk4", dt=2e-3)
    qr, _, _ = motion.evaluate(out.t)
    assert np.abs(out.q - qr).max() < 1e-8
    # started off the path, the error decays like e'' + 20 e' + 100 e = 0
    out = dv.simulate(arm, [0.1, 0.0], [0.0, 0.0], 1.5, torque=ctrl, method="dopri5")
    qr, _, _ = motion.evaluate(out.t)
    err = np.abs(out.q - qr).max(axis=1)
    assert err[0] == pytest.approx(0.1) and err[-1] < 1e-3


def test_trajectory_api():
    tr = dv.JointTrajectory.cubic([0.0, 1.0], [1.0, 0.0], 0.0, 2.0)
    q, v, a = tr.evaluate(1.0)
    np.testing.assert_allclose(q, [0.5, 0.5])
    np.testing.assert_allclose(v, [0.75, -0.75])  # 3 h / (2 T) at the middle of a cubic
    q, v, a = tr.evaluate([0.0, 2.0, 3.0])
    assert q.shape == (3, 2) and np.allclose(q[2], [1.0, 0.0]) and np.allclose(v[0], 0)
    assert tr.coefficients.shape == (2, 6)
    with pytest.raises(dv.InvalidParameterError):
        dv.JointTrajectory.quintic([0.0], [1.0], 1.0, 0.5)


def test_bad_inputs():
    arm = dv.models.planar_elbow("direct")
    with pytest.raises(dv.DimensionError):
        arm.mass_matrix([0.0, 0.0, 0.0])
    with pytest.raises(dv.NonFiniteError):
        arm.gravity_torques([np.nan, 0.0])
    with pytest.raises(dv.DimensionError):
        dv.models.planar_elbow("parallelogram", [1, 1], [1, 1], [0.5, 0.5], [0.1, 0.1])
    with pytest.raises(dv.InvalidParameterError):
        dv.models.planar_elbow("sideways")
    with pytest.raises(dv.InvalidParameterError):
        dv.models.planar_elbow("direct", m=[1, 1])
    with pytest.raises(dv.InvalidParameterError):
        dv.simulate(arm, [0, 0], [0, 0], 1.0, method="euler")
    with pytest.raises(ZeroDivisionError):
        dv.simulate(arm, [0, 0], [0, 0], 1.0, torque=lambda t, q, v: 1 / 0)
    with pytest.raises(dv.NonFiniteError):
        dv.simulate(arm, [0, 0], [0, 0], 1.0, torque=lambda t, q, v: [np.nan, 0.0], method="rk4")
    sys = dv.LagrangianSystem(lambda q: np.eye(3), lambda q: 0.0, dof=2)
    with pytest.raises(dv.DimensionError):
        sys.mass_matrix([0, 0])
    singular = dv.LagrangianSystem(lambda q: np.zeros((2, 2)), lambda q: 0.0, dof=2)
    with pytest.raises(dv.NotPositiveDefiniteError):
        singular.forward_dynamics([0, 0], [0, 0], [0, 0])


def test_robot_coupling_and_simulation():
    robot = dv.models.planar_2r(L[0], L[1], M[0], M[1])
    arm = dv.models.planar_elbow("direct", M, L, LC, II)
    c, ref = robot.coupling(), arm.coupling()
    assert sorted(c.nonzero_christoffel) == sorted(ref.nonzero_christoffel)
    for name in ("has_coriolis", "has_centrifugal", "inertia_diagonal", "inertia_constant", "gravity_coupled", "decoupled"):
        assert getattr(c, name) == getattr(ref, name), name
    assert c.decoupling_condition is None
    q0, v0 = [0.2, 1.1], [1.5, -2.0]
    a = dv.simulate(robot, q0, v0, 1.0, method="rk4", dt=1e-3)
    b = dv.simulate(arm, q0, v0, 1.0, method="rk4", dt=1e-3)
    np.testing.assert_allclose(a.q, b.q, atol=1e-9)
    np.testing.assert_allclose(a.energy, b.energy, atol=1e-9)
    assert np.abs(a.energy - a.energy[0]).max() < 1e-6
    g = arm.gravity_torques(q0)
    held = dv.simulate(robot, q0, [0, 0], 1.0, torque=lambda t, q, v: g, method="rk4", dt=1e-2)
    assert np.abs(held.q - q0).max() < 1e-12
    # the Cartesian PPP arm: constant diagonal D, constant gravity, fully decoupled
    ppp = dv.models.cartesian().coupling(samples=8)
    assert ppp.decoupled and ppp.inertia_constant and not ppp.has_coriolis and ppp.nonzero_christoffel == []
    # the Puma 560: everything couples
    puma = dv.models.puma560().coupling(samples=4)
    assert puma.has_coriolis and puma.has_centrifugal and puma.gravity_coupled and not puma.decoupled


@pytest.mark.parametrize("name", ["puma560", "ur5"])
def test_difference_scheme_accuracy_on_real_robots(name):
    """The stated accuracy of the callable route (~1e-13 relative): a LagrangianSystem made from a
    Robot's own D(q) and V(q) reproduces its analytic Christoffel symbols and g(q) to 1e-12."""
    robot = dv.models.by_name(name)
    sys = dv.LagrangianSystem(mass_matrix=robot.mass_matrix, potential=robot.potential_energy, dof=robot.dof)
    for q in np.random.default_rng(3).uniform(-2, 2, size=(3, robot.dof)):
        scale_d = np.abs(robot.mass_matrix(q)).max()
        scale_v = max(abs(robot.potential_energy(q)), np.abs(robot.gravity_torques(q)).max())
        assert np.abs(sys.christoffel(q) - robot.christoffel(q)).max() < 1e-12 * scale_d
        assert np.abs(sys.gravity_torques(q) - robot.gravity_torques(q)).max() < 1e-12 * scale_v


def test_computed_torque_on_a_robot():
    robot = dv.models.planar_2r(L[0], L[1], M[0], M[1])
    motion = dv.JointTrajectory.quintic([0.0, 0.0], [1.0, -0.6], 0.0, 1.0)
    out = dv.simulate(robot, [0.0, 0.0], [0.0, 0.0], 1.2, torque=dv.ComputedTorque(robot, motion), method="rk4", dt=2e-3)
    qr, _, _ = motion.evaluate(out.t)
    assert np.abs(out.q - qr).max() < 1e-8


from hypothesis import given, settings, strategies as st  # noqa: E402

pos = st.floats(min_value=0.1, max_value=3.0)


@settings(max_examples=25, deadline=None)
@given(m=st.lists(pos, min_size=4, max_size=4), l12=st.lists(pos, min_size=2, max_size=2), frac=st.lists(st.floats(0.1, 0.9), min_size=4, max_size=4), off=st.floats(1e-3, 1.0))
def test_random_arms_remote_never_coriolis_parallelogram_iff(m, l12, frac, off):
    l = [l12[0], l12[1], l12[0], 1.0]
    lc = [f * li for f, li in zip(frac, l)]
    inertia = [mi * li**2 / 12 for mi, li in zip(m, l)]
    remote = dv.models.planar_elbow("remote", m[:2], l[:2], lc[:2], inertia[:2]).coupling(samples=8)
    assert not remote.has_coriolis and remote.has_centrifugal
    # m4 that balances the linkage exactly, then off by a relative amount `off`
    m4 = m[2] * l[1] * lc[2] / (l[0] * lc[3])
    for scale, decoupled in ((1.0, True), (1.0 + off, False)):
        mm = [m[0], m[1], m[2], m4 * scale]
        c = dv.models.planar_elbow("parallelogram", mm, l, lc, inertia).coupling(samples=8)
        assert c.decoupled == decoupled, (mm, c.decoupling_condition)
        assert not c.has_coriolis
