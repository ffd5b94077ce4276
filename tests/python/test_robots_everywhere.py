"""Every dynamics and singularity feature on every kind of robot a user brings.

One parametrized sweep over real URDFs from example-robot-data (UR5, UR10, the Panda with its
two prismatic fingers, the Kinova arm, the Solo12 tree, the Talos tree, the double pendulum), the
built-ins (Puma 560, Stanford with its prismatic joint, UR5, planar 2R, Cartesian), a modified-DH
arm with a prismatic joint and a 7-joint standard-DH arm. Each feature is checked against an
identity that does not use the code under test: tau = ID - J^T w, ABA(RNEA(a)) = a with friction,
Y pi = tau, derivatives = central differences, Pinocchio's rnea, numpy's SVD and pinv.
"""

from __future__ import annotations

import functools
import pickle
import xml.etree.ElementTree as ET

import numpy as np
import pytest

import denavit as dv
from conftest import erd_urdf, pin_q
from denavit import DHLink, Robot


def _modified_dh_prismatic() -> Robot:
    links = [
        DHLink(d=0.3, limits=(-3, 3), mass=2.0, com=[0, 0, -0.1], inertia=[0.02, 0.02, 0.01]),
        DHLink(a=0.1, alpha=-np.pi / 2, limits=(-2, 2), mass=1.5, com=[0.2, 0, 0], inertia=[0.01, 0.03, 0.03]),
        DHLink(a=0.4, limits=(-2, 2), mass=1.0, com=[0.15, 0, 0.01], inertia=[0.005, 0.01, 0.01]),
        DHLink(a=0.05, alpha=-np.pi / 2, d=0.1, joint="prismatic", limits=(0.0, 0.4), mass=0.8,
               com=[0, 0, -0.1], inertia=[0.01, 0.01, 0.002]),
        DHLink(alpha=np.pi / 2, limits=(-3, 3), mass=0.3, com=[0, 0.02, 0], inertia=[0.001, 0.001, 0.001]),
    ]
    return Robot.from_dh(links, convention="modified", name="mdh_prismatic")


def _dh7() -> Robot:
    alpha = [-np.pi / 2, np.pi / 2, -np.pi / 2, np.pi / 2, -np.pi / 2, np.pi / 2, 0.0]
    d = [0.34, 0.0, 0.4, 0.0, 0.4, 0.0, 0.126]
    links = [
        DHLink(alpha=alpha[i], d=d[i], limits=(-2.9, 2.9), mass=3.0 - 0.3 * i, com=[0.0, 0.01 * i, -0.05],
               inertia=[0.02, 0.02, 0.01])
        for i in range(7)
    ]
    return Robot.from_dh(links, name="dh7")


_ERD = ["ur5", "ur10", "panda", "kinova", "solo12", "talos", "double_pendulum"]
_BUILTIN = ["puma560", "stanford", "ur5", "planar_2r", "cartesian"]
ROBOTS = [f"urdf:{n}" for n in _ERD] + [f"builtin:{n}" for n in _BUILTIN] + ["mdh_prismatic", "dh7"]


@functools.lru_cache(maxsize=None)
def _urdf_path(name: str) -> str:
    return erd_urdf(name)


def make(key: str) -> Robot:
    """A fresh robot (setters mutate it) by key."""
    kind, _, name = key.partition(":")
    if kind == "urdf":
        return Robot.from_urdf(_urdf_path(name))
    if kind == "builtin":
        return Robot.builtin(name)
    return {"mdh_prismatic": _modified_dh_prismatic, "dh7": _dh7}[key]()


def state(robot: Robot, seed: int = 0):
    """A configuration inside the limits (away from them) and random v, a."""
    rng = np.random.default_rng(seed)
    lo = np.where(np.isfinite(robot.lower_limits), robot.lower_limits, -np.pi)
    hi = np.where(np.isfinite(robot.upper_limits), robot.upper_limits, np.pi)
    n = robot.dof
    return lo + (hi - lo) * rng.uniform(0.2, 0.8, n), rng.normal(size=n), rng.normal(size=n)


def with_actuators(robot: Robot) -> Robot:
    n = robot.dof
    robot.armature = np.linspace(0.01, 0.1, n)
    robot.viscous_friction = np.linspace(0.1, 0.5, n)
    robot.coulomb_friction = np.column_stack([np.linspace(0.2, 0.3, n), -np.linspace(0.1, 0.4, n)])
    return robot


def close(x, ref, rel):
    scale = max(1.0, float(np.abs(ref).max()))
    assert np.abs(np.asarray(x) - ref).max() <= rel * scale


def central(f, x, h=1e-6):
    cols = [(f(x + h * e) - f(x - h * e)) / (2 * h) for e in np.eye(len(x))]
    return np.array(cols).T


def scaled(robot: Robot, k: float) -> Robot:
    """The same robot with every length times k (masses kept): its Jacobian's linear rows scale
    by k, so a unit-free verdict must not change."""
    p = robot.to_parts()
    jp = np.array(p["joint_placements"])
    jp[:, :3, 3] *= k
    fp = np.array(p["frame_placements"])
    fp[:, :3, 3] *= k
    prismatic = np.array([t == "prismatic" for t in p["joint_types"]])
    lo, hi = np.array(p["lower_limits"]), np.array(p["upper_limits"])
    p.update(
        joint_placements=jp, frame_placements=fp, coms=np.array(p["coms"]) * k,
        inertias=np.array(p["inertias"]) * k * k,
        lower_limits=np.where(prismatic, lo * k, lo), upper_limits=np.where(prismatic, hi * k, hi),
    )
    return Robot.from_parts(**p)


# --- singularities and measures -------------------------------------------------------------


@pytest.mark.parametrize("key", ROBOTS)
def test_singularity_is_unit_free(key):
    robot = make(key)
    q, _, _ = state(robot)
    q_wrist = q.copy()
    if robot.dof >= 5:
        q_wrist[4] = 0.0  # a wrist singularity on the 6R arms
    prismatic = np.array([t == "prismatic" for t in robot.joint_types])
    big = scaled(robot, 1e3)
    for qq in (q, q_wrist):
        a = robot.singularity(qq)
        b = big.singularity(np.where(prismatic, qq * 1e3, qq))
        assert (a.is_singular, a.kind, a.rank, a.generic_rank) == (b.is_singular, b.kind, b.rank, b.generic_rank)
        assert [(c.relation, c.joints) for c in a.causes] == [(c.relation, c.joints) for c in b.causes]
        np.testing.assert_allclose(a.unit_free_singular_values, b.unit_free_singular_values, rtol=1e-6, atol=1e-9)
        assert a.structural_directions.shape == (6, 6 - a.generic_rank)
        for c in a.causes:
            assert c.joint_names == [robot.joint_names[j] for j in c.joints]
    reports = robot.singularity(np.stack([q, q_wrist]))
    assert [r.kind for r in reports] == [robot.singularity(q).kind, robot.singularity(q_wrist).kind]


@pytest.mark.parametrize("key", ROBOTS)
def test_manipulability_methods_and_osi(key):
    robot = make(key)
    q, _, _ = state(robot)
    J, M = robot.jacobian(q), robot.mass_matrix(q)
    s = np.linalg.svd(J, compute_uv=False)[: min(6, robot.dof)]
    np.testing.assert_allclose(robot.manipulability(q, method="yoshikawa"), np.prod(s), rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(robot.manipulability(q, method="minsingular"), s[-1], rtol=1e-7, atol=1e-12)
    np.testing.assert_allclose(robot.manipulability(q, method="invcondition"), s[-1] / s[0], rtol=1e-7, atol=1e-12)
    lam = np.linalg.pinv(J @ np.linalg.solve(M, J.T), rcond=1e-10)
    close(robot.operational_space_inertia(q), lam, 1e-7)
    if np.linalg.matrix_rank(J) == 6:
        Jp = np.linalg.pinv(J)
        e = np.linalg.eigvalsh(Jp.T @ M @ Jp)
        np.testing.assert_allclose(robot.manipulability(q, method="asada"), e[0] / e[-1], rtol=1e-6)
    else:
        assert robot.manipulability(q, method="asada") == 0.0
    batch = robot.manipulability(np.stack([q, q]), axes="position", method="invcondition")
    assert batch.shape == (2,)
    with pytest.raises(ValueError, match="bogus"):
        robot.manipulability(q, method="bogus")


# --- wrenches at frames -----------------------------------------------------------------------


@pytest.mark.parametrize("key", ROBOTS)
def test_wrenches_at_frames(key):
    robot = with_actuators(make(key))
    q, v, a = state(robot)
    tau0 = robot.inverse_dynamics(q, v, a)
    rng = np.random.default_rng(1)
    for frame in (robot.end_effector, robot.frame_names[len(robot.frame_names) // 2]):
        w = rng.normal(size=6)
        for reference in ("world", "local", "spatial"):
            tau = robot.inverse_dynamics(q, v, a, wrenches={frame: w}, wrench_reference=reference)
            J = robot.jacobian(q, frame=frame, reference=reference)
            close(tau, tau0 - J.T @ w, 1e-10)
            qdd = robot.forward_dynamics(q, v, tau, wrenches={frame: w}, wrench_reference=reference)
            close(qdd, a, 1e-7)
    both = robot.inverse_dynamics(np.stack([q, q]), np.stack([v, v]), np.stack([a, a]), wrenches={frame: w})
    close(both, np.stack([robot.inverse_dynamics(q, v, a, wrenches={frame: w})] * 2), 1e-14)
    with pytest.raises(ValueError, match="no_such_frame"):
        robot.inverse_dynamics(q, v, a, wrenches={"no_such_frame": np.zeros(6)})
    with pytest.raises(ValueError):
        robot.inverse_dynamics(q, v, a, wrenches={frame: np.zeros(5)})
    with pytest.raises(ValueError):
        robot.forward_dynamics(q, v, tau0, wrenches={frame: np.full(6, np.nan)})
    with pytest.raises(ValueError):
        robot.inverse_dynamics(q, v, a, wrenches={frame: np.zeros(6)}, wrench_reference="bogus")


# --- actuators and friction -----------------------------------------------------------------


@pytest.mark.parametrize("key", ROBOTS)
def test_actuators_friction_pickle_urdf(key):
    rigid = make(key)
    robot = with_actuators(make(key))
    n = robot.dof
    q, v, a = state(robot)
    tau = robot.inverse_dynamics(q, v, a)
    c = robot.coulomb_friction
    expected = rigid.inverse_dynamics(q, v, a) + robot.armature * a + robot.viscous_friction * v
    expected += np.where(v > 0, c[:, 0], np.where(v < 0, c[:, 1], 0.0))
    close(tau, expected, 1e-12)
    close(robot.forward_dynamics(q, v, tau), a, 1e-8)
    close(robot.mass_matrix(q), rigid.mass_matrix(q) + np.diag(robot.armature), 1e-14)
    np.testing.assert_allclose(robot.kinetic_energy(q, v), 0.5 * v @ robot.mass_matrix(q) @ v, rtol=1e-12)
    back = pickle.loads(pickle.dumps(robot))
    assert np.array_equal(back.armature, robot.armature)
    assert np.array_equal(back.viscous_friction, robot.viscous_friction)
    assert np.array_equal(back.coulomb_friction, robot.coulomb_friction)
    assert np.array_equal(back.inverse_dynamics(q, v, a), tau)
    parts = Robot.from_parts(**robot.to_parts())
    assert np.array_equal(parts.armature, robot.armature)
    assert np.array_equal(parts.viscous_friction, robot.viscous_friction)
    assert np.array_equal(parts.coulomb_friction, robot.coulomb_friction)
    assert np.array_equal(parts.inverse_dynamics(q, v, a), tau)
    # to_urdf writes <dynamics damping friction>; friction=True reads it back (symmetric Coulomb)
    symmetric = make(key)
    symmetric.viscous_friction = np.linspace(0.1, 0.5, n)
    symmetric.coulomb_friction = np.linspace(0.2, 0.3, n)
    again = Robot.from_urdf_string(symmetric.to_urdf(), friction=True)
    again.gravity = symmetric.gravity  # URDF has no gravity (planar_2r's is in its plane)
    np.testing.assert_allclose(again.viscous_friction, symmetric.viscous_friction, rtol=1e-14)
    np.testing.assert_allclose(again.coulomb_friction, symmetric.coulomb_friction, rtol=1e-14)
    close(again.inverse_dynamics(q, v, a), symmetric.inverse_dynamics(q, v, a), 1e-10)
    for setter in ("armature", "viscous_friction", "coulomb_friction"):
        for bad in (np.zeros(n + 1), np.full(n, np.nan)):
            with pytest.raises(ValueError):
                setattr(make(key), setter, bad)


@pytest.mark.parametrize("key", ["builtin:puma560", "mdh_prismatic", "urdf:double_pendulum"])
def test_energy_is_conserved_with_armature(key):
    # no friction, no torque: T + V (rotors included) is constant along the motion
    robot = make(key)
    robot.armature = np.linspace(0.5, 1.0, robot.dof)
    q, _, _ = state(robot)
    run = dv.simulate(robot, q, np.zeros(robot.dof), 0.5)
    assert np.ptp(run.energy) <= 1e-6 * max(1.0, np.abs(run.energy).max())


def test_urdf_dynamics_tags_load_with_friction_true():
    path = _urdf_path("panda")
    damping = {
        j.get("name"): float(j.find("dynamics").get("damping", 0.0))
        for j in ET.parse(path).getroot().iter("joint")
        if j.find("dynamics") is not None
    }
    robot = Robot.from_urdf(path, friction=True)
    assert not Robot.from_urdf(path).has_actuators
    for i, name in enumerate(robot.joint_names):
        assert robot.viscous_friction[i] == damping.get(name, 0.0)
    assert robot.has_actuators


# --- derivatives, regressor, identification ---------------------------------------------------


@pytest.mark.parametrize("key", ROBOTS)
def test_derivatives_match_central_differences(key):
    robot = with_actuators(make(key))
    q, v, a = state(robot)
    dq, dv_, da = robot.inverse_dynamics_derivatives(q, v, a)
    close(dq, central(lambda x: robot.inverse_dynamics(x, v, a), q), 1e-6)
    close(dv_, central(lambda x: robot.inverse_dynamics(q, x, a), v), 1e-6)
    close(da, robot.mass_matrix(q), 1e-12)
    tau = robot.inverse_dynamics(q, v, a)
    fq, fv, ft = robot.forward_dynamics_derivatives(q, v, tau)
    scale = max(1.0, np.abs(fq).max())
    assert np.abs(fq - central(lambda x: robot.forward_dynamics(x, v, tau), q)).max() <= 1e-5 * scale
    assert np.abs(fv - central(lambda x: robot.forward_dynamics(q, x, tau), v)).max() <= 1e-5 * scale
    close(ft, np.linalg.inv(robot.mass_matrix(q)), 1e-8)
    batched = robot.inverse_dynamics_derivatives(np.stack([q, q]), np.stack([v, v]), np.stack([a, a]))
    assert batched[0].shape == (2, robot.dof, robot.dof)
    with pytest.raises(ValueError):
        robot.inverse_dynamics_derivatives(q, v[:-1], a)


@pytest.mark.parametrize("key", ROBOTS)
def test_regressor_and_identification(key):
    rigid = make(key)
    robot = with_actuators(make(key))
    n = robot.dof
    q, v, a = state(robot)
    Y = robot.regressor(q, v, a)
    assert Y.shape == (n, 10 * n)
    # Y pi is the rigid-body part: the actuator terms are not in the regressor
    close(Y @ robot.inertial_parameters(), rigid.inverse_dynamics(q, v, a), 1e-10)
    rng = np.random.default_rng(2)
    N = max(20, 3 * n)
    Q = np.array([state(robot, seed)[0] for seed in range(N)])
    V, A = rng.normal(size=(N, n)), rng.normal(size=(N, n))
    for model in (rigid, robot):
        T = model.inverse_dynamics(Q, V, A)
        fit = model.identify(Q, V, A, T)
        assert fit.residual <= 1e-8 * max(1.0, np.abs(T).max())
        Qf = np.array([state(robot, 1000 + seed)[0] for seed in range(5)])
        Vf, Af = rng.normal(size=(5, n)), rng.normal(size=(5, n))
        close(fit.predict(Qf, Vf, Af), model.inverse_dynamics(Qf, Vf, Af), 1e-7)


# --- Pinocchio ----------------------------------------------------------------------------------


@pytest.mark.parametrize("key", ROBOTS)
def test_pinocchio_round_trip_with_armature(key):
    pin = pytest.importorskip("pinocchio")
    robot = make(key)
    robot.armature = np.linspace(0.01, 0.1, robot.dof)
    q, v, a = state(robot)
    model = robot.to_pinocchio()
    data = model.createData()
    idx = [model.joints[model.getJointId(name)].idx_v for name in robot.joint_names]
    vp, ap = np.zeros(model.nv), np.zeros(model.nv)
    vp[idx], ap[idx] = v, a
    tau_pin = pin.rnea(model, data, pin_q(model, robot.joint_names, q), vp, ap)[idx]
    close(robot.inverse_dynamics(q, v, a), tau_pin, 1e-9)
    back = Robot.from_pinocchio(model)
    np.testing.assert_array_equal(back.armature, robot.armature)
    close(back.inverse_dynamics(q, v, a), robot.inverse_dynamics(q, v, a), 1e-12)


# --- command line ---------------------------------------------------------------------------


@pytest.mark.parametrize("robot", ["urdf:solo12", "urdf:double_pendulum", "builtin:stanford", "builtin:cartesian"])
def test_cli_report_and_view(robot, tmp_path, capsys):
    from denavit.cli import main

    kind, _, name = robot.partition(":")
    arg = _urdf_path(name) if kind == "urdf" else name
    assert main(["report", arg]) == 0
    out = capsys.readouterr().out
    assert f"Robot: {make(robot).name}" in out and "singular values:" in out
    page = tmp_path / "v.html"
    assert main(["view", arg, "--html", str(page)]) == 0
    assert page.stat().st_size > 1000


def test_builtin_names_covered():
    assert set(_BUILTIN) <= set(dv.BUILTIN_NAMES)


def test_generic_rank_is_the_largest_rank_anywhere():
    # The first-order samples J~ + 1e-3 dJ~ grow a second-order singular value (~1e-6) where a
    # null vector turns with q; it read as rank 5 (and a false "mixed" singularity) here.
    robot = make("mdh_prismatic")  # joints 2..5 are always dependent: rank 4 at every q
    rng = np.random.default_rng(0)
    ranks = [np.linalg.matrix_rank(robot.jacobian(rng.uniform(robot.lower_limits, robot.upper_limits)), tol=1e-9)
             for _ in range(50)]
    assert max(ranks) == 4
    q = np.array([0.49306207, -0.55251189, 0.12347278, 0.0, 1.12777286])
    assert robot.singularity(q).generic_rank == 4
