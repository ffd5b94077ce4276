"""Pickling, concurrency, determinism and property tests (hypothesis) on random robots.

Random robots are DH chains and branching URDF trees built here; identities are checked against
each other and against finite differences, never against the library's own closed forms.
"""

from __future__ import annotations

import copy
import pickle
import threading

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import denavit as dv

SETTINGS = settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])


@st.composite
def dh_robots(draw):
    n = draw(st.integers(1, 6))
    f = st.floats(-1.0, 1.0, allow_nan=False)
    ang = st.floats(-np.pi, np.pi, allow_nan=False)
    links = []
    for i in range(n):
        joint = draw(st.sampled_from(["revolute", "revolute", "prismatic"]))
        m = draw(st.floats(0.1, 5.0))
        ixx, iyy = draw(st.floats(0.01, 1.0)), draw(st.floats(0.01, 1.0))
        izz = draw(st.floats(abs(ixx - iyy) + 1e-3, ixx + iyy))
        links.append(
            dv.DHLink(a=draw(f), alpha=draw(ang), d=draw(f), theta=draw(ang), joint=joint, mass=m,
                      com=[draw(f) * 0.2, draw(f) * 0.2, draw(f) * 0.2], inertia=[ixx, iyy, izz],
                      limits=(-2.0, 2.0) if draw(st.booleans()) else None)
        )
    conv = draw(st.sampled_from(["standard", "modified"]))
    return dv.Robot.from_dh(links, convention=conv)


@st.composite
def tree_robots(draw):
    """A random branching URDF tree with revolute/prismatic/continuous/fixed joints."""
    n = draw(st.integers(2, 7))
    parts = ['<robot name="tree">', '<link name="l0"/>']
    for i in range(1, n + 1):
        p = draw(st.integers(0, i - 1))
        kind = draw(st.sampled_from(["revolute", "continuous", "prismatic", "fixed"]))
        xyz = " ".join(str(draw(st.floats(-0.5, 0.5))) for _ in range(3))
        rpy = " ".join(str(draw(st.floats(-3, 3))) for _ in range(3))
        axis = " ".join(str(draw(st.floats(-1, 1))) for _ in range(2)) + " 1"
        m = draw(st.floats(0.1, 3.0))
        parts.append(
            f'<link name="l{i}"><inertial><origin xyz="0.1 0 0"/><mass value="{m}"/>'
            f'<inertia ixx="0.1" iyy="0.1" izz="0.1" ixy="0" ixz="0" iyz="0"/></inertial></link>'
        )
        parts.append(
            f'<joint name="j{i}" type="{kind}"><parent link="l{p}"/><child link="l{i}"/>'
            f'<origin xyz="{xyz}" rpy="{rpy}"/><axis xyz="{axis}"/>'
            f'<limit lower="-2" upper="2" effort="10" velocity="3"/></joint>'
        )
    parts.append("</robot>")
    return dv.Robot.from_urdf_string("\n".join(parts))


robots = st.one_of(dh_robots(), tree_robots())


def configs(robot, n, seed):
    rng = np.random.default_rng(seed)
    return rng.uniform(-1.5, 1.5, (n, robot.dof))


# ---------------------------------------------------------------------------------------------
# Pickling
# ---------------------------------------------------------------------------------------------
@SETTINGS
@given(robot=robots, seed=st.integers(0, 2**31))
def test_pickle_round_trip_is_exact(robot, seed):
    if robot.dof == 0:
        return
    robot.gravity = [0.1, -0.2, -9.7]
    for protocol in range(pickle.HIGHEST_PROTOCOL + 1):
        back = pickle.loads(pickle.dumps(robot, protocol=protocol))
        assert back.to_bytes() == robot.to_bytes()
        assert back.joint_names == robot.joint_names and back.frame_names == robot.frame_names
        assert np.array_equal(back.gravity, robot.gravity)
        assert np.array_equal(back.lower_limits, robot.lower_limits)  # +-inf survive
        q = configs(robot, 3, seed)
        assert np.array_equal(back.fk(q), robot.fk(q))
        assert np.array_equal(back.mass_matrix(q), robot.mass_matrix(q))
    assert copy.deepcopy(robot).to_bytes() == robot.to_bytes()
    assert copy.copy(robot).to_bytes() == robot.to_bytes()


def test_pickle_keeps_settings_names_and_dh():
    r = dv.models.puma560()
    r.end_effector = "link4"
    back = pickle.loads(pickle.dumps(r))
    assert back.end_effector == "link4" and back.name == "puma560"
    assert back.dh_convention == "standard" and back.dh_table() == r.dh_table()
    assert np.isinf(dv.models.ur5().velocity_limits).sum() == np.isinf(pickle.loads(pickle.dumps(dv.models.ur5())).velocity_limits).sum()


@pytest.mark.parametrize(
    "data,message",
    [
        (b"", "missing the DNVT header"),
        (b"PK\x03\x04", "missing the DNVT header"),
        (b"DNVT", "truncated"),
        (b"DNVT\x63", "format version 99"),
    ],
)
def test_corrupt_robot_bytes_are_refused(data, message):
    with pytest.raises(dv.InvalidParameterError) as info:
        dv.Robot.from_bytes(data)
    assert message in str(info.value)


def test_mutated_robot_bytes_never_crash():
    good = dv.models.puma560().to_bytes()
    rng = np.random.default_rng(0)
    for _ in range(300):
        b = bytearray(good)
        for _ in range(rng.integers(1, 8)):
            b[rng.integers(5, len(b))] = rng.integers(0, 256)
        cut = rng.integers(5, len(b) + 1)
        try:
            r = dv.Robot.from_bytes(bytes(b[:cut]))
        except dv.InvalidParameterError:
            continue
        # Whatever decodes is a valid model: FK runs or refuses cleanly.
        try:
            r.fk(np.zeros(r.dof))
        except dv.DenavitError:
            pass


# ---------------------------------------------------------------------------------------------
# Property tests: FK, Jacobian, dynamics identities
# ---------------------------------------------------------------------------------------------
@SETTINGS
@given(robot=robots, seed=st.integers(0, 2**31))
def test_batched_equals_single_and_jacobian_matches_finite_differences(robot, seed):
    if robot.dof == 0:
        return
    q = configs(robot, 4, seed)
    batch = robot.fk(q)
    for k in range(len(q)):
        assert np.array_equal(robot.fk(q[k]), batch[k])
    # Linear rows of the world Jacobian: central differences of the frame origin.
    h = 1e-6
    J = robot.jacobian(q[0])
    for i in range(robot.dof):
        dq = np.zeros(robot.dof)
        dq[i] = h
        dp = (robot.fk(q[0] + dq)[:3, 3] - robot.fk(q[0] - dq)[:3, 3]) / (2 * h)
        assert np.allclose(J[:3, i], dp, atol=1e-6), (i, J[:3, i], dp)


@SETTINGS
@given(robot=robots, seed=st.integers(0, 2**31))
def test_dynamics_identities(robot, seed):
    if robot.dof == 0:
        return
    rng = np.random.default_rng(seed)
    q, v, a = (rng.uniform(-1, 1, robot.dof) for _ in range(3))
    tau = robot.inverse_dynamics(q, v, a)
    D = robot.mass_matrix(q)
    C = robot.coriolis_matrix(q, v)
    g = robot.gravity_torques(q)
    scale = 1 + np.abs(tau).max()
    assert np.allclose(tau, D @ a + C @ v + g, atol=1e-9 * scale)
    assert np.allclose(D, D.T, atol=1e-12 * (1 + np.abs(D).max()))
    assert np.all(np.linalg.eigvalsh(D) > 0)
    assert np.allclose(robot.forward_dynamics(q, v, tau), a, atol=1e-7 * (1 + np.abs(a).max()))


# ---------------------------------------------------------------------------------------------
# Numerical robustness near singularities
# ---------------------------------------------------------------------------------------------
def test_results_stay_finite_at_and_near_singular_configurations():
    r = dv.models.puma560()
    for eps in [0.0, 1e-12, 1e-8, 1e-4]:
        q = np.array([0.0, 0.3, -0.2, 0.0, eps, 0.0])  # wrist singular at q5 = 0
        J = r.jacobian(q)
        assert np.all(np.isfinite(J))
        rep = r.singularity(q)
        assert np.all(np.isfinite(rep.singular_values))
        if eps == 0.0:
            assert rep.is_singular and "wrist" in rep.kind
        assert np.isfinite(r.manipulability(q))
        assert np.all(np.isfinite(r.mass_matrix(q)))
        assert np.all(np.isfinite(r.forward_dynamics(q, np.ones(6), np.zeros(6))))


def test_near_singular_mass_matrix_is_finite_or_refused():
    for m in [1e-3, 1e-9, 1e-15, 0.0]:
        links = [dv.DHLink(a=1, mass=1.0), dv.DHLink(a=1, mass=m, com=[-0.5, 0, 0])]
        r = dv.Robot.from_dh(links)
        try:
            ddq = r.forward_dynamics([0.0, 0.3], [0.0, 0.0], [1.0, 0.0])
        except dv.NotPositiveDefiniteError as e:
            assert "mass matrix" in str(e).lower() or "positive definite" in str(e)
            continue
        assert np.all(np.isfinite(ddq))


def test_ik_unreachable_target_says_so():
    r = dv.models.puma560()
    target = np.eye(4)
    target[:3, 3] = [10.0, 0.0, 0.0]
    res = r.ik(target, restarts=2, max_iterations=30)
    assert not res.success and "unreachable" in str(res.status)
    assert np.all(np.isfinite(res.q))


# ---------------------------------------------------------------------------------------------
# Concurrency and determinism
# ---------------------------------------------------------------------------------------------
def test_threads_sharing_one_robot_get_correct_results():
    r = dv.models.puma560()
    qs = configs(r, 64, 7)
    expected = {
        "fk": [r.fk(q) for q in qs],
        "jac": [r.jacobian(q) for q in qs],
        "rnea": [r.inverse_dynamics(q, q, q) for q in qs],
        "aba": [r.forward_dynamics(q, q, q) for q in qs],
    }
    batch = r.fk(qs)
    errors = []

    def work(tid):
        try:
            for rep in range(5):
                for k in np.random.default_rng(tid * 100 + rep).permutation(len(qs)):
                    q = qs[k]
                    assert np.array_equal(r.fk(q), expected["fk"][k])
                    assert np.array_equal(r.jacobian(q), expected["jac"][k])
                    assert np.array_equal(r.inverse_dynamics(q, q, q), expected["rnea"][k])
                    assert np.array_equal(r.forward_dynamics(q, q, q), expected["aba"][k])
                assert np.array_equal(r.fk(qs), batch)
        except Exception as e:  # pragma: no cover - reported below
            errors.append(e)

    threads = [threading.Thread(target=work, args=(t,)) for t in range(8)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert not errors, errors


def test_setting_gravity_while_other_threads_compute_is_safe():
    r = dv.models.ur5()
    q = configs(r, 200, 1)
    g_values = [np.array([0, 0, -9.81]), np.array([0, 0, -1.62])]
    allowed = [None, None]
    for k, g in enumerate(g_values):
        r.gravity = g
        allowed[k] = r.gravity_torques(q)
    errors = []

    def reader():
        try:
            for _ in range(20):
                out = r.gravity_torques(q)
                # Each batch sees one model: all rows from the same gravity.
                assert any(np.array_equal(out, a) for a in allowed)
        except Exception as e:  # pragma: no cover
            errors.append(e)

    def writer():
        for k in range(40):
            r.gravity = g_values[k % 2]

    ts = [threading.Thread(target=reader) for _ in range(4)] + [threading.Thread(target=writer)]
    for t in ts:
        t.start()
    for t in ts:
        t.join()
    assert not errors, errors


@pytest.mark.parametrize("robot_name", ["puma560", "ur5", "stanford"])
def test_batched_calls_are_bitwise_deterministic(robot_name):
    r = dv.models.by_name(robot_name)
    q = configs(r, 1500, 11)  # several rayon chunks
    calls = [
        lambda: r.fk(q),
        lambda: r.jacobian(q),
        lambda: r.inverse_dynamics(q, q, q),
        lambda: r.mass_matrix(q),
        lambda: r.forward_dynamics(q, q, q),
        lambda: r.christoffel(q[:50]),
    ]
    for call in calls:
        first = call()
        for _ in range(2):
            assert np.array_equal(call(), first)
        assert first.tobytes() == call().tobytes()
