"""Plots: the numbers behind the pictures against closed forms (planar 2R manipulability
l1 l2 |sin q2|, its ellipse from the hand-derived Jacobian, gravity torques of a held pose),
progress callbacks, and PNGs that are written and not blank."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest

import denavit as dv

matplotlib = pytest.importorskip("matplotlib")
matplotlib.use("Agg")
from denavit import plot  # noqa: E402


def not_blank(path):
    img = matplotlib.image.imread(str(path))
    assert img.shape[0] > 100 and img.shape[1] > 100
    assert img[..., :3].std() > 0.02, "the picture is blank"


def test_plane_detection():
    assert plot.plane_of(dv.models.planar_2r(1, 1, 1, 1), [0.3, 0.4]) is not None
    b = plot.plane_of(dv.models.planar_2r(1, 1, 1, 1))
    np.testing.assert_allclose(np.abs(b[2]), [0, 0, 1])
    assert plot.plane_of(dv.models.by_name("elbow_spherical_wrist"), np.full(6, 0.3)) is None
    assert plot.plane_of(dv.models.cartesian()) is None


def test_singularity_map_of_planar_2r_is_l1_l2_abs_sin_q2():
    l1, l2 = 0.8, 0.5
    robot = dv.models.planar_2r(l1, l2, 1.0, 1.0)
    calls = []
    xs, ys, v = plot.singularity_map(robot, (0, 1), n=25, progress=lambda k, n: calls.append((k, n)))
    assert calls == [(k, 25) for k in range(1, 26)]
    expect = l1 * l2 * np.abs(np.sin(ys))[:, None] * np.ones_like(xs)[None, :]
    np.testing.assert_allclose(v, expect, atol=1e-8)
    _, _, vmin = plot.singularity_map(robot, (0, 1), n=9, measure="min_singular")
    assert vmin[4].max() < 1e-8  # q2 = 0 in the middle row: stretched out, singular


def test_ellipse_of_planar_2r_from_hand_jacobian():
    l1, l2 = 1.0, 0.7
    robot = dv.models.planar_2r(l1, l2, 1.0, 1.0)
    q1, q2 = 0.4, 1.1
    # Jv rows x, y of the 2R tip: [[-l1 s1 - l2 s12, -l2 s12], [l1 c1 + l2 c12, l2 c12]].
    s1, c1, s12, c12 = np.sin(q1), np.cos(q1), np.sin(q1 + q2), np.cos(q1 + q2)
    j = np.array([[-l1 * s1 - l2 * s12, -l2 * s12], [l1 * c1 + l2 * c12, l2 * c12]])
    expect = np.sqrt(np.linalg.eigvalsh(j @ j.T))
    centre, radii, axes = plot.manipulability_ellipsoid(robot, [q1, q2])
    np.testing.assert_allclose(centre, [l1 * c1 + l2 * c12, l1 * s1 + l2 * s12, 0], atol=1e-12)
    np.testing.assert_allclose(np.sort(radii)[1:], np.sort(expect), atol=1e-8)
    assert np.sort(radii)[0] < 1e-8  # no speed along z
    np.testing.assert_allclose(np.prod(np.sort(radii)[1:]), l1 * l2 * abs(np.sin(q2)), atol=1e-8)


def test_torque_profile_of_a_held_pose_is_gravity_and_differentiation_works():
    robot = dv.models.by_name("elbow_spherical_wrist")
    t = np.linspace(0, 1, 11)
    q = np.tile(np.full(6, 0.3), (11, 1))
    np.testing.assert_allclose(plot.torque_profile(robot, t, q), np.tile(robot.gravity_torques(q[0]), (11, 1)), atol=1e-12)
    t = np.linspace(0, 1, 401)
    q = 0.5 * np.sin(2 * t)[:, None] * np.ones(6)
    qd = np.cos(2 * t)[:, None] * np.ones(6)
    qdd = -2 * np.sin(2 * t)[:, None] * np.ones(6)
    exact = robot.inverse_dynamics(q, qd, qdd)
    np.testing.assert_allclose(plot.torque_profile(robot, t, q), exact, atol=1e-3 * np.abs(exact).max())
    with pytest.raises(ValueError):
        plot.torque_profile(robot, t, q[:, :3])


def test_pictures_are_written(tmp_path):
    arm = dv.models.by_name("elbow_spherical_wrist")
    q = np.radians([30, 45, -60, 20, 40, 10])
    plot.plot_arm(arm, q, out=tmp_path / "arm.png")
    plot.plot_manipulability(arm, q, out=tmp_path / "ell.png")
    planar = dv.models.planar_2r(1, 1, 1, 1)
    ax = plot.plot_arm(planar, [0.3, 1.0], out=tmp_path / "planar.png")
    assert ax.name != "3d"
    plot.plot_manipulability(planar, [0.3, 1.0], out=tmp_path / "ellipse.png")
    plot.plot_singularity_map(planar, (0, 1), n=21, out=tmp_path / "map.png")
    t = np.linspace(0, 1, 50)
    tau = plot.torque_profile(planar, t, np.stack([t, t**2], axis=1))
    plot.plot_torques(t, {"a": tau, "b": 2 * tau}, names=planar.joint_names, limits=[5.0, np.inf], out=tmp_path / "tau.png")
    urdf = dv.Robot.from_urdf_string(dv.models.ur5().to_urdf())
    plot.plot_arm(urdf, np.full(6, 0.4), out=tmp_path / "ur5_urdf.png")
    for name in ["arm", "ell", "planar", "ellipse", "map", "tau", "ur5_urdf"]:
        not_blank(tmp_path / f"{name}.png")
    with pytest.raises(ValueError, match="planar"):
        plot.plot_arm(arm, q, planar=True)


def test_cli_plot(tmp_path):
    for extra in ([], ["--ellipsoid"], ["--map", "1", "2", "--n", "15"]):
        out = tmp_path / f"p{len(extra)}.png"
        r = subprocess.run([sys.executable, "-m", "denavit.cli", "plot", "planar_2r", "--q", "0.2", "0.9", "--out", str(out), *extra],
                           capture_output=True, text=True)
        assert r.returncode == 0, r.stderr
        not_blank(out)
