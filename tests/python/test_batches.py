"""Batched calls: empty batches give correctly shaped empty results (issue 8), batched
``singularity`` gives one report per row, and batched ``ik`` reports progress (issue 9) without
changing its results.
"""

from __future__ import annotations

import json

import numpy as np
import pytest

import denavit as dv
from denavit import _core


@pytest.fixture(scope="module")
def puma():
    return dv.models.by_name("puma560")


def _q(robot, n, seed=0):
    rng = np.random.default_rng(seed)
    lo = np.where(np.isfinite(robot.lower_limits), robot.lower_limits, -np.pi)
    hi = np.where(np.isfinite(robot.upper_limits), robot.upper_limits, np.pi)
    return lo + (hi - lo) * (0.2 + 0.6 * rng.random((n, robot.dof)))


#: Every Robot call that takes (N, dof) rows: name -> the call on a batch ``Q`` (N, dof).
ROBOT_BATCHED = {
    "fk": lambda r, Q: r.fk(Q),
    "fk(frame)": lambda r, Q: r.fk(Q, frame=r.frame_names[2]),
    "fk_all": lambda r, Q: r.fk_all(Q),
    "joint_poses": lambda r, Q: r.joint_poses(Q),
    "jacobian": lambda r, Q: r.jacobian(Q),
    "jacobian(local)": lambda r, Q: r.jacobian(Q, reference="local"),
    "jacobian_dot": lambda r, Q: r.jacobian_dot(Q, Q),
    "analytic_jacobian": lambda r, Q: r.analytic_jacobian(Q),
    "manipulability": lambda r, Q: r.manipulability(Q),
    "singularity": lambda r, Q: r.singularity(Q),
    "inverse_dynamics": lambda r, Q: r.inverse_dynamics(Q, Q, Q),
    "inverse_dynamics(f_ext)": lambda r, Q: r.inverse_dynamics(Q, Q, Q, np.zeros((len(Q), r.dof, 6))),
    "inverse_dynamics(broadcast)": lambda r, Q: r.inverse_dynamics(Q, np.zeros(r.dof), np.zeros(r.dof)),
    "forward_dynamics": lambda r, Q: r.forward_dynamics(Q, Q, Q),
    "forward_dynamics(f_ext)": lambda r, Q: r.forward_dynamics(Q, Q, Q, np.zeros((len(Q), r.dof, 6))),
    "mass_matrix": lambda r, Q: r.mass_matrix(Q),
    "nonlinear_effects": lambda r, Q: r.nonlinear_effects(Q, Q),
    "gravity_torques": lambda r, Q: r.gravity_torques(Q),
    "coriolis_matrix": lambda r, Q: r.coriolis_matrix(Q, Q),
    "christoffel": lambda r, Q: r.christoffel(Q),
    "kinetic_energy": lambda r, Q: r.kinetic_energy(Q, Q),
    "potential_energy": lambda r, Q: r.potential_energy(Q),
    "center_of_mass": lambda r, Q: r.center_of_mass(Q),
    "ik": lambda r, Q: r.ik(r.fk(Q), restarts=2),
    "ik(q0)": lambda r, Q: r.ik(r.fk(Q), q0=Q, restarts=0),
    "ik(position)": lambda r, Q: r.ik(r.fk(Q)[:, :3, 3], axes="position", restarts=2),
}

ARM = _core.PlanarElbow("remote")
#: The same for the planar elbow systems ((N, 2) rows).
ELBOW_BATCHED = {
    "mass_matrix": lambda Q: ARM.mass_matrix(Q),
    "christoffel": lambda Q: ARM.christoffel(Q),
    "coriolis_matrix": lambda Q: ARM.coriolis_matrix(Q, Q),
    "gravity_torques": lambda Q: ARM.gravity_torques(Q),
    "potential_hessian": lambda Q: ARM.potential_hessian(Q),
    "inverse_dynamics": lambda Q: ARM.inverse_dynamics(Q, Q, Q),
    "forward_dynamics": lambda Q: ARM.forward_dynamics(Q, Q, Q),
    "kinetic_energy": lambda Q: ARM.kinetic_energy(Q, Q),
    "potential_energy": lambda Q: ARM.potential_energy(Q),
    "trajectory.evaluate": lambda Q: _core.JointTrajectory.quintic([0, 0], [1, 2], 0, 1).evaluate(Q[:, 0]),
}


def _shapes(out):
    """The shape of each array in a result (arrays, dicts of arrays, lists, IkResult)."""
    if isinstance(out, dict):
        return {k: _shapes(v) for k, v in out.items()}
    if isinstance(out, tuple):
        return tuple(_shapes(v) for v in out)
    if isinstance(out, list):
        return ("list", len(out))
    if isinstance(out, dv.IkResult):
        return {k: _shapes(getattr(out, k)) for k in ("q", "success", "status", "iterations", "attempts",
                                                      "position_error", "orientation_error")}
    return np.shape(out)


def _empty_like(shapes):
    """What ``_shapes`` gives for the same call on zero rows: the leading N becomes 0."""
    if isinstance(shapes, dict):
        return {k: _empty_like(v) for k, v in shapes.items()}
    if isinstance(shapes, tuple) and shapes and shapes[0] == "list":
        return ("list", 0)
    if isinstance(shapes, tuple) and shapes and isinstance(shapes[0], tuple):
        return tuple(_empty_like(v) for v in shapes)
    return (0,) + tuple(shapes[1:])


@pytest.mark.parametrize("name", ROBOT_BATCHED)
@pytest.mark.parametrize("robot_name", ["puma560", "ur5"])
def test_empty_batch_gives_empty_results_of_the_batch_shape(name, robot_name):
    robot = dv.models.by_name(robot_name)
    call = ROBOT_BATCHED[name]
    two = _shapes(call(robot, _q(robot, 2)))
    empty = _shapes(call(robot, np.zeros((0, robot.dof))))
    assert empty == _empty_like(two), (two, empty)


def test_empty_batch_results_are_arrays_of_the_right_dtype(puma):
    r = puma.ik(np.zeros((0, 4, 4)))
    assert r.q.shape == (0, 6) and r.q.dtype == np.float64
    assert r.success.dtype == bool and r.iterations.dtype == np.int64 and r.status == []
    assert "N=0" in repr(r)
    assert puma.singularity(np.zeros((0, 6))) == []
    assert puma.mass_matrix(np.zeros((0, 6))).dtype == np.float64


@pytest.mark.parametrize("name", ELBOW_BATCHED)
def test_empty_batch_planar_elbow(name):
    call = ELBOW_BATCHED[name]
    two = _shapes(call(np.full((2, 2), 0.4)))
    assert _shapes(call(np.zeros((0, 2)))) == _empty_like(two)


def test_batched_singularity_gives_the_report_of_each_row(puma):
    Q = _q(puma, 5)
    Q[2, 4] = 0.0  # q5 = 0: the wrist singularity
    reports = puma.singularity(Q)
    assert isinstance(reports, list) and len(reports) == 5
    for q, rep in zip(Q, reports):
        one = puma.singularity(q)
        assert isinstance(rep, dv.SingularityReport)
        assert np.array_equal(rep.singular_values, one.singular_values)
        assert rep.kind == one.kind and rep.rank == one.rank
    assert reports[2].is_singular and reports[2].kind == "wrist"
    assert not reports[0].is_singular
    # options apply to every row; a bad row is named
    assert [r.rows for r in puma.singularity(Q, axes="position")] == [[0, 1, 2]] * 5
    bad = Q.copy()
    bad[3, 1] = np.nan
    with pytest.raises(dv.NonFiniteError, match=r"q\[3, 1\]"):
        puma.singularity(bad)


# ---------------------------------------------------------------------------------------------
# progress for IK over many targets
# ---------------------------------------------------------------------------------------------
N_TARGETS = 120


@pytest.fixture(scope="module")
def targets(puma):
    return puma.fk(_q(puma, N_TARGETS, seed=3))


def test_ik_progress_counts_rise_to_the_total(puma, targets):
    calls = []
    res = puma.ik(targets, restarts=3, progress=lambda done, total: calls.append((done, total)))
    assert 10 <= len(calls) <= 100  # throttled, whatever the number of cores
    assert all(total == N_TARGETS for _, total in calls)
    done = [d for d, _ in calls]
    assert done == sorted(set(done)) and done[0] > 0 and done[-1] == N_TARGETS
    assert res.q.shape == (N_TARGETS, 6) and res.success.mean() > 0.9


def test_ik_progress_does_not_change_the_results(puma, targets):
    a = puma.ik(targets, restarts=3)
    b = puma.ik(targets, restarts=3, progress=lambda d, t: None)
    assert np.array_equal(a.q, b.q) and a.status == b.status
    assert np.array_equal(a.iterations, b.iterations) and np.array_equal(a.position_error, b.position_error)
    # per-target starts are sliced with their targets
    q0 = _q(puma, N_TARGETS, seed=9)
    c = puma.ik(targets, q0=q0, restarts=0)
    d = puma.ik(targets, q0=q0, restarts=0, progress=lambda d, t: None)
    assert np.array_equal(c.q, d.q)
    # and row k of a batch is what the same target gets at index k of any batch size
    e = puma.ik(targets[:7], restarts=3)
    assert np.array_equal(e.q, a.q[:7])


def test_ik_progress_exception_aborts_and_propagates(puma, targets):
    calls = []

    def cb(done, total):
        calls.append(done)
        if len(calls) == 2:
            raise KeyboardInterrupt("stop")

    with pytest.raises(KeyboardInterrupt, match="stop"):
        puma.ik(targets, restarts=3, progress=cb)
    assert len(calls) == 2  # nothing more was solved or reported after the exception

    with pytest.raises(ZeroDivisionError):
        puma.ik(targets[:3], progress=lambda d, t: 1 / 0)


def test_ik_progress_edge_cases(puma, targets):
    calls = []
    puma.ik(np.zeros((0, 4, 4)), progress=lambda d, t: calls.append((d, t)))
    assert calls == [(0, 0)]
    calls.clear()
    puma.ik(targets[:1], progress=lambda d, t: calls.append((d, t)))  # a stack of one
    assert calls == [(1, 1)]
    calls.clear()
    puma.ik(targets[0], progress=lambda d, t: calls.append((d, t)))  # one target: nothing to report
    assert calls == []
    puma.ik(targets[:2], progress=None)
    with pytest.raises(dv.InvalidParameterError, match="progress must be a callable"):
        puma.ik(targets[:2], progress=3)
    # inputs are checked before any work: a bad last target is refused with its row, no callback
    bad = targets.copy()
    bad[-1, :3, :3] *= 2.0
    calls.clear()
    with pytest.raises(dv.InvalidParameterError, match=f"row {N_TARGETS - 1}"):
        puma.ik(bad, progress=lambda d, t: calls.append(d))
    assert calls == []


def test_cli_ik_many_targets_with_progress(tmp_path, capsys, puma):
    from denavit.cli import main

    q = _q(puma, 6, seed=5)
    poses = puma.fk(q)
    rpy = np.stack([np.arctan2(poses[:, 2, 1], poses[:, 2, 2]), -np.arcsin(poses[:, 2, 0]),
                    np.arctan2(poses[:, 1, 0], poses[:, 0, 0])], axis=1)
    text = tmp_path / "targets.txt"
    text.write_text("# x y z roll pitch yaw\n" + "\n".join(", ".join(f"{v:.17g}" for v in np.r_[p[:3, 3], a])
                                                          for p, a in zip(poses, rpy)) + "\n")
    assert main(["ik", "puma560", "--targets", str(text), "--json"]) == 0
    captured = capsys.readouterr()
    out = json.loads(captured.out)
    assert out["targets"] == 6 and out["converged"] == 6 and len(out["results"]) == 6
    assert "ik: 6 targets [" in captured.err and "6/6" in captured.err
    for r, p in zip(out["results"], poses):
        assert np.allclose(puma.fk(np.array(r["q"])), p, atol=1e-8)

    npy = tmp_path / "positions.npy"
    np.save(npy, poses[:, :3, 3])
    assert main(["ik", "puma560", "--targets", str(npy), "--no-progress"]) == 0
    captured = capsys.readouterr()
    assert "6 of 6 targets converged" in captured.out and captured.err == ""

    bad = tmp_path / "bad.txt"
    bad.write_text("0.1 0.2 0.3\n0.1 0.2\n")
    assert main(["ik", "puma560", "--targets", str(bad)]) != 0
    assert "every line needs the same number of values (3 or 6)" in capsys.readouterr().err


def test_scan_progress_exception_aborts_and_propagates(puma):
    calls = []

    def cb(done, total):
        calls.append((done, total))
        if done == 3:
            raise RuntimeError("enough")

    with pytest.raises(RuntimeError, match="enough"):
        puma.manipulability_scan(np.zeros(6), [1, 2], grid=20, progress=cb)
    assert calls == [(1, 20), (2, 20), (3, 20)]  # the scan stopped at the exception
    calls.clear()
    scan = puma.manipulability_scan(np.zeros(6), [1, 2], grid=20, progress=lambda d, t: calls.append((d, t)))
    assert calls == [(k, 20) for k in range(1, 21)] and scan["manipulability"].shape == (20, 20)
