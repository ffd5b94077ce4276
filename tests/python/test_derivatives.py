"""Derivatives of the dynamics, the joint-torque regressor and identification (``Robot``'s
``inverse_dynamics_derivatives``, ``forward_dynamics_derivatives``, ``inertial_parameters``,
``regressor``, ``identify``) against Pinocchio (``computeRNEADerivatives``,
``computeABADerivatives``, ``computeJointTorqueRegressor``, ``Inertia.toDynamicParameters``) on
example-robot-data URDFs, against central differences on DH robots, and against the inverse
dynamics itself (Y pi = tau, identification predicting fresh states)."""

from __future__ import annotations

import numpy as np
import pytest

import denavit as dv
from test_dynamics import PinPair, assert_rel, random_state
from conftest import erd_urdf

pin = pytest.importorskip("pinocchio")

ROBOTS = ["ur5", "panda", "solo12", "talos", "kinova"]


def pair_for(name):
    path = erd_urdf(name)
    return PinPair(dv.Robot.from_urdf(path), pin.buildModelFromUrdf(path))


@pytest.mark.parametrize("name", ROBOTS)
def test_derivatives_match_pinocchio(name):
    pair = pair_for(name)
    robot, model, data = pair.robot, pair.model, pair.data
    rng = np.random.default_rng(ROBOTS.index(name))
    for _ in range(3):
        q, v, a = random_state(robot, rng)
        qp, vp, ap = pair.q(q), pair.v(v), pair.v(a)
        dq, dv_, da = robot.inverse_dynamics_derivatives(q, v, a)
        pq, pv, pa = pin.computeRNEADerivatives(model, data, qp, vp, ap)
        pa = np.triu(pa) + np.triu(pa, 1).T
        # Pinocchio's dq is with respect to its tangent space, the same as q for 1-dof joints
        assert_rel(dq, pair.mat(pq), what="dtau_dq")
        assert_rel(dv_, pair.mat(pv), what="dtau_dv")
        assert_rel(da, pair.mat(pa), what="dtau_da")
        tau = robot.inverse_dynamics(q, v, a) + rng.uniform(-5, 5, robot.dof)
        fq, fv, ft = robot.forward_dynamics_derivatives(q, v, tau)
        gq, gv, gt = pin.computeABADerivatives(model, data, qp, vp, pair.v(tau))
        gt = np.triu(gt) + np.triu(gt, 1).T
        assert_rel(fq, pair.mat(gq), what="dqdd_dq")
        assert_rel(fv, pair.mat(gv), what="dqdd_dv")
        assert_rel(ft, pair.mat(gt), what="dqdd_dtau")


def test_derivatives_are_batched():
    robot = dv.Robot.builtin("ur5")
    rng = np.random.default_rng(0)
    Q, V, A = (rng.uniform(-2, 2, (4, 6)) for _ in range(3))
    batch = robot.inverse_dynamics_derivatives(Q, V, A)
    fbatch = robot.forward_dynamics_derivatives(Q, V, A)
    for k in range(3):
        assert batch[k].shape == (4, 6, 6) and fbatch[k].shape == (4, 6, 6)
    for r in range(4):
        single = robot.inverse_dynamics_derivatives(Q[r], V[r], A[r])
        fsingle = robot.forward_dynamics_derivatives(Q[r], V[r], A[r])
        for k in range(3):
            np.testing.assert_array_equal(batch[k][r], single[k])
            np.testing.assert_array_equal(fbatch[k][r], fsingle[k])
    # one shared v, a broadcast against batched q
    b2 = robot.inverse_dynamics_derivatives(Q, V[0], A[0])
    np.testing.assert_array_equal(b2[1][2], robot.inverse_dynamics_derivatives(Q[2], V[0], A[0])[1])
    assert robot.regressor(Q, V, A).shape == (4, 6, 60)


def test_derivative_outputs_are_separate_arrays_and_inputs_are_checked():
    robot = dv.Robot.builtin("puma560")
    rng = np.random.default_rng(1)
    Q, V, A = (rng.uniform(-2, 2, (3, 6)) for _ in range(3))
    for f in (robot.inverse_dynamics_derivatives, robot.forward_dynamics_derivatives):
        for args, shape in (((Q[0], V[0], A[0]), (6, 6)), ((Q, V, A), (3, 6, 6))):
            out = f(*args)
            assert isinstance(out, tuple) and len(out) == 3
            for x in out:
                # each its own C-contiguous, writeable array (not a view into a shared block)
                assert x.shape == shape and x.flags["C_CONTIGUOUS"] and x.flags["OWNDATA"]
                assert x.flags["WRITEABLE"]
            assert not np.shares_memory(out[0], out[1]) and not np.shares_memory(out[1], out[2])
        # lists are read too, and give the same numbers
        np.testing.assert_array_equal(f(list(Q[0]), list(V[0]), list(A[0]))[1], f(Q[0], V[0], A[0])[1])
        with pytest.raises(dv.DimensionError, match=r"\(6,\) or \(N, 6\)"):
            f(Q[0][:5], V[0], A[0])
        with pytest.raises(dv.DimensionError, match="disagree on N"):
            f(Q, V[:2], A)
        with pytest.raises(ValueError):
            f(Q[0], V[0] * np.nan, A[0])


def central(f, x, h=1e-5):
    cols = []
    for k in range(len(x)):
        e = np.zeros(len(x))
        e[k] = h
        cols.append((f(x + e) - f(x - e)) / (2 * h))
    return np.stack(cols, axis=1)


@pytest.mark.parametrize(
    "robot",
    [dv.models.puma560(), dv.models.stanford(), dv.models.puma560(motors=True)],
    ids=["puma560", "stanford", "puma560_motors"],
)
def test_derivatives_match_central_differences_on_dh_robots(robot):
    """Also with the Toolbox's motors (armature, viscous and Coulomb friction; qdot away from 0)."""
    rng = np.random.default_rng(5)
    q, v, a = random_state(robot, rng)
    q = np.clip(q, robot.lower_limits + 0.01, robot.upper_limits - 0.01)
    dq, dv_, da = robot.inverse_dynamics_derivatives(q, v, a)
    assert_rel(dq, central(lambda x: robot.inverse_dynamics(x, v, a), q), tol=1e-7)
    assert_rel(dv_, central(lambda x: robot.inverse_dynamics(q, x, a), v), tol=1e-7)
    assert_rel(da, robot.mass_matrix(q), tol=1e-12)
    tau = robot.inverse_dynamics(q, v, a)
    fq, fv, ft = robot.forward_dynamics_derivatives(q, v, tau)
    assert_rel(fq, central(lambda x: robot.forward_dynamics(x, v, tau), q), tol=1e-6)
    assert_rel(fv, central(lambda x: robot.forward_dynamics(q, x, tau), v), tol=1e-6)
    assert_rel(ft, np.linalg.inv(robot.mass_matrix(q)), tol=1e-10)


@pytest.mark.parametrize("name", ["ur5", "panda", "solo12"])
def test_regressor_matches_pinocchio(name):
    pair = pair_for(name)
    robot, model, data = pair.robot, pair.model, pair.data
    # pi in joint order: Pinocchio's dynamic parameters of each joint's (merged) inertia
    expect = np.concatenate([model.inertias[model.getJointId(n)].toDynamicParameters() for n in robot.joint_names])
    assert_rel(robot.inertial_parameters(), expect, tol=1e-12, what="pi")
    cols = np.concatenate([np.arange(10 * (model.getJointId(n) - 1), 10 * model.getJointId(n)) for n in robot.joint_names])
    rng = np.random.default_rng(1)
    for _ in range(3):
        q, v, a = random_state(robot, rng)
        y = robot.regressor(q, v, a)
        assert y.shape == (robot.dof, 10 * robot.dof)
        yp = pin.computeJointTorqueRegressor(model, data, pair.q(q), pair.v(v), pair.v(a))
        assert_rel(y, np.asarray(yp)[pair.iv][:, cols], what="Y")
        assert_rel(y @ robot.inertial_parameters(), robot.inverse_dynamics(q, v, a), tol=1e-12, what="Y pi")


def test_identification_predicts_fresh_states():
    robot = dv.Robot.builtin("ur5")
    rng = np.random.default_rng(2)
    n, N = robot.dof, 80
    Q, V, A = rng.uniform(-np.pi, np.pi, (N, n)), rng.uniform(-2, 2, (N, n)), rng.uniform(-4, 4, (N, n))
    tau = robot.inverse_dynamics(Q, V, A)
    ident = robot.identify(Q, V, A, tau)
    assert ident.residual < 1e-9 and ident.samples == N
    nb = len(ident.base_parameters)
    assert 0 < nb < 10 * n and ident.base_map.shape == (nb, 10 * n)
    np.testing.assert_allclose(ident.base_parameters, ident.base_map @ robot.inertial_parameters(), rtol=1e-7, atol=1e-9)
    Qf, Vf, Af = rng.uniform(-np.pi, np.pi, (20, n)), rng.uniform(-2, 2, (20, n)), rng.uniform(-4, 4, (20, n))
    truth = robot.inverse_dynamics(Qf, Vf, Af)
    assert_rel(ident.predict(Qf, Vf, Af), truth, tol=1e-8, what="predict")
    assert_rel(robot.regressor(Qf, Vf, Af) @ ident.parameters, truth, tol=1e-8, what="parameters")
    y = robot.regressor(Qf[0], Vf[0], Af[0])
    assert_rel(y[:, ident.base_indices] @ ident.base_map, y, tol=1e-8, what="Y = Y_b E")
    assert np.isfinite(ident.condition_number) and ident.condition_number >= 1
    assert "Identification(" in repr(ident)


def test_identification_checks_its_inputs():
    robot = dv.Robot.builtin("ur5")
    z = np.zeros((5, 6))
    with pytest.raises(ValueError):
        robot.identify(z, z, z, np.zeros((4, 6)))
    with pytest.raises(ValueError):
        robot.identify(z, z, z, z, rank_tolerance=-1.0)
    with pytest.raises(dv.NonFiniteError):
        robot.identify(z, z, z, np.full((5, 6), np.nan))
    with pytest.raises(dv.NotPositiveDefiniteError):
        dv.models.planar_2r(1.0, 1.0, 0.0, 0.0).forward_dynamics_derivatives([0, 0], [0, 0], [0, 0])
