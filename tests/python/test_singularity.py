"""Singularity reports through Python: the attribute contract, the known singular families
(derived here from geometry, not from the Jacobian), search, scans, and no NaN near them."""

from __future__ import annotations

import numpy as np
import pytest

import denavit as dv

ATTRS = ["singular_values", "rank", "tol", "is_singular", "manipulability", "condition_number",
         "lost_directions", "self_motions", "kind"]


def test_attribute_contract_and_str():
    r = dv.models.puma560().singularity([0.2, 0.4, -0.3, 0.5, 0.0, 0.7])
    for a in ATTRS:
        assert hasattr(r, a), a
    assert isinstance(r.singular_values, np.ndarray) and r.singular_values.shape == (6,)
    assert np.all(np.diff(r.singular_values) <= 0)
    assert r.rank == 5 and r.is_singular and r.kind == "wrist"
    assert r.lost_directions.shape == (6, 1) and r.self_motions.shape == (6, 1)
    # the default tolerance is relative to the unit-free singular values (linear rows over L)
    assert r.tol == pytest.approx(dv._core.DEFAULT_RELATIVE_TOL * r.unit_free_singular_values[0])
    s = str(r)
    assert "SINGULAR (wrist)" in s and "rank 5 of 6" in s and "cannot move" in s and "self-motion" in s
    assert "wrist" in repr(r)
    d = r.to_dict()
    assert d["kind"] == "wrist" and d["rank"] == 5
    # sigma_min is zero up to round-off at this exact singularity: an infinite condition number
    # (None in JSON) or one at the round-off level, depending on how the Jacobian was summed
    assert d["condition_number"] is None or d["condition_number"] > 1e14


def test_notes_arm_families():
    arm = dv.models.elbow_spherical_wrist()
    assert arm.singularity([0.3, 0.7, -1.1, 0.4, 0.0, -0.6]).kind == "wrist"
    for q3 in (0.0, np.pi):
        r = arm.singularity([0.3, 0.5, q3, 0.4, 0.9, -0.6])
        assert (r.kind, r.rank) == ("elbow", 5)
    # Wrist centre on axis 1: with q3 = pi/2, a2 cos q2 - a3 sin q2 = 0.
    a2, a3 = arm.dh_links()[1].a, arm.dh_links()[2].a
    q = [0.3, np.arctan2(a2, a3), np.pi / 2, 0.4, 0.9, -0.6]
    r = arm.singularity(q)
    assert (r.kind, r.rank) == ("shoulder", 5), str(r)
    w = r.spherical_wrist["centre"]
    assert np.hypot(w[0], w[1]) < 1e-12
    assert not arm.singularity([0.3, 0.5, 0.8, 0.4, 0.9, -0.6]).is_singular


@pytest.mark.parametrize("q2", [0.0, np.pi])
def test_planar_2r_radial_direction(q2):
    arm = dv.models.planar_2r()
    q1 = 0.7
    for axes in ([0, 1], "position"):
        r = arm.singularity([q1, q2], axes=axes)
        assert r.is_singular and r.rank == 1 and r.kind == "translational"
        u = r.lost_directions[:, 0]
        np.testing.assert_allclose(abs(u[0] * np.sin(q1) - u[1] * np.cos(q1)), 0, atol=1e-9)
        assert r.lost_directions.shape[1] == 1
    assert not arm.singularity([q1, q2]).is_singular  # all six rows: rank 2 = dof


def test_ppp_never_singular_in_position():
    rng = np.random.default_rng(2)
    arm = dv.models.cartesian()
    qs = rng.uniform(0, 1, (30, 3))
    for q in qs:
        r = arm.singularity(q, axes="position")
        assert not r.is_singular and r.rank == 3 and r.kind == "none"
    np.testing.assert_allclose(arm.manipulability(qs, axes="position"), 1.0, atol=1e-12)


def test_no_nan_near_singularities():
    arm = dv.models.puma560()
    for e in [0.0, 1e-300, 1e-16, 1e-12, 1e-8, 1e-4]:
        r = arm.singularity([0.2, 0.4, -0.3, 0.5, e, 0.7])
        for a in ["singular_values", "lost_directions", "self_motions"]:
            assert np.all(np.isfinite(getattr(r, a)))
        assert not np.isnan(r.condition_number) and np.isfinite(r.manipulability)
    assert np.all(np.isfinite(arm.manipulability(np.zeros((4, 6)))))


def test_axes_and_tol_options():
    arm = dv.models.planar_2r()
    assert arm.singularity([0, 1e-3], axes=[0, 1], tol=1e-2).is_singular
    assert not arm.singularity([0, 1e-3], axes=[0, 1]).is_singular
    with pytest.raises(dv.InvalidParameterError):
        arm.singularity([0, 0], axes=[0, 9])
    with pytest.raises(dv.InvalidParameterError):
        arm.singularity([0, 0], axes="diagonal")
    with pytest.raises(dv.InvalidParameterError):
        arm.singularity([0, 0], tol=-1.0)


def test_search_and_scan():
    arm = dv.models.planar_2r()
    res = arm.find_singularity([0.3, 0.5], axes="position")
    assert res["converged"] and abs(res["q"][1]) < 1e-8 and res["report"].kind == "translational"
    calls = []
    sc = arm.manipulability_scan([0.0, 0.0], ["joint1", "joint2"], grid=12, axes=[0, 1],
                                 ranges=[(-1, 1), (-3, 3)], progress=lambda a, n: calls.append((a, n)))
    assert sc["manipulability"].shape == (12, 12) and calls[-1] == (12, 12)
    loci = sc["loci"]
    assert loci.shape[1] == 2 and len(loci) >= 12
    np.testing.assert_allclose(loci[:, 1], 0.0, atol=1e-8)  # q2 = 0 is the only singular line in range
    one = arm.manipulability_scan([0.0, 0.0], [1], grid=30, axes=[0, 1])
    assert one["manipulability"].shape == (30,) and one["loci"].shape[1] == 1
    np.testing.assert_allclose(one["manipulability"], np.abs(np.sin(one["values"][0])), atol=1e-12)


def run_cli(*args):
    import subprocess
    import sys

    return subprocess.run([sys.executable, "-m", "denavit.cli", *args], capture_output=True, text=True, timeout=120)


def test_cli_scan_writes_a_heat_map_with_progress(tmp_path):
    import json

    out = tmp_path / "map.png"
    r = run_cli("singularities", "puma560", "--joints", "3", "5", "--grid", "15", "--out", str(out))
    assert r.returncode == 0, r.stderr
    assert out.exists() and out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert "15/15" in r.stderr and "#" in r.stderr  # progress bar on stderr
    assert "wrist" in r.stdout and "elbow" in r.stdout
    r = run_cli("singularities", "planar_2r", "--joints", "2", "--axes", "0,1", "--grid", "20", "--json", "--no-progress")
    d = json.loads(r.stdout)
    assert sorted(round(x[0], 6) for x in d["scan"]["loci"]) == [round(-np.pi, 6), 0.0, round(np.pi, 6)]
    assert set(d["scan"]["kinds"]) == {"translational"}
    assert "#" not in r.stderr  # --no-progress


def test_cli_report_and_search():
    import json

    r = run_cli("singularities", "puma560", "--q", "0", "45", "-90", "0", "0", "0", "--deg")
    assert r.returncode == 0 and "SINGULAR (wrist)" in r.stdout
    d = json.loads(run_cli("singularities", "elbow_spherical_wrist", "--search", "--json").stdout)
    assert d["search"]["converged"] and d["report"]["is_singular"]
    rep = json.loads(run_cli("report", "--json").stdout)
    v = rep["velocity kinematics"]
    assert v["rank"] == 6 and v["kind"] == "none" and np.array(v["jacobian"]).shape == (6, 6)
    text = run_cli("report").stdout
    assert "Velocity kinematics" in text and "singular values" in text and "diagnosis: not singular" in text
    bad = run_cli("singularities", "puma560", "--joints", "9")
    assert bad.returncode != 0 and "1..6" in bad.stderr


def test_tree_report_uses_the_large_svd_consistently():
    from conftest import erd_urdf

    robot = dv.Robot.from_urdf(erd_urdf("talos"))
    assert robot.dof >= 12  # a wide 6 x dof Jacobian: the faer path
    rng = np.random.default_rng(8)
    lo = np.where(np.isfinite(robot.lower_limits), robot.lower_limits, -np.pi)
    hi = np.where(np.isfinite(robot.upper_limits), robot.upper_limits, np.pi)
    q = rng.uniform(lo, hi)
    frame = robot.frame_names[-1]
    r = robot.singularity(q, frame=frame)
    j = robot.jacobian(q, frame=frame)
    np.testing.assert_allclose(r.singular_values, np.linalg.svd(j, compute_uv=False), atol=1e-12)
    assert r.rank == np.linalg.matrix_rank(j, tol=r.tol)
    assert r.self_motions.shape == (robot.dof, robot.dof - r.rank)
    np.testing.assert_allclose(j @ r.self_motions, 0, atol=1e-12)
    np.testing.assert_allclose(r.self_motions.T @ r.self_motions, np.eye(robot.dof - r.rank), atol=1e-12)
