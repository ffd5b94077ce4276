"""URDF export: DH and URDF robots -> URDF -> denavit give the same FK (every frame of the
original); Pinocchio reading the exported file agrees on FK (frames by name) and on dynamics
(mass matrix and gravity torques) with a closed form written out here for DH chains
(Spong's D(q) = sum m_i Jv_i^T Jv_i + Jw_i^T R_i I_i R_i^T Jw_i) and with Pinocchio on the original
URDF; denavit's own dynamics (when present) agree with both."""

from __future__ import annotations

import os
import subprocess
import sys

import numpy as np
import pytest

import denavit as dv
from conftest import erd_urdf, pin_q

DH_ROBOTS = ["cartesian", "elbow_spherical_wrist", "puma560", "stanford", "ur5", "planar_2r"]
URDF_ROBOTS = ["ur5", "panda", "kinova", "double_pendulum_continuous", "talos", "romeo", "baxter", "tiago"]


def random_q(robot: dv.Robot, rng, n=None):
    lo = np.where(np.isfinite(robot.lower_limits), robot.lower_limits, -np.pi)
    hi = np.where(np.isfinite(robot.upper_limits), robot.upper_limits, np.pi)
    return rng.uniform(lo, hi, size=(robot.dof,) if n is None else (n, robot.dof))


def assert_same_fk(a: dv.Robot, b: dv.Robot, qs, atol=1e-12):
    assert a.joint_names == b.joint_names
    fa, fb = a.fk_all(qs), b.fk_all(qs)
    missing = set(fa) - set(fb)
    assert not missing, missing
    for name, t in fa.items():
        np.testing.assert_allclose(fb[name], t, atol=atol, rtol=0, err_msg=name)


@pytest.mark.parametrize("name", DH_ROBOTS)
def test_dh_round_trip_same_fk_every_frame(name, tmp_path):
    robot = dv.models.by_name(name)
    path = tmp_path / f"{name}.urdf"
    xml = robot.to_urdf(str(path))
    assert path.read_text() == xml
    back = dv.Robot.from_urdf(str(path))
    assert back.end_effector == robot.end_effector
    np.testing.assert_array_equal(back.lower_limits, robot.lower_limits)
    np.testing.assert_array_equal(back.upper_limits, robot.upper_limits)
    assert back.total_mass == pytest.approx(robot.total_mass, abs=1e-12)
    assert_same_fk(robot, back, random_q(robot, np.random.default_rng(1), 25))


@pytest.mark.parametrize("name", URDF_ROBOTS)
def test_urdf_round_trip_same_fk_and_names(name):
    robot = dv.Robot.from_urdf(erd_urdf(name))
    back = dv.Robot.from_urdf_string(robot.to_urdf())
    assert sorted(back.frame_names) == sorted(robot.frame_names)  # link names survive, nothing invented
    assert back.end_effector == robot.end_effector
    assert sorted(back.mimic_joints) == sorted(robot.mimic_joints)
    assert_same_fk(robot, back, random_q(robot, np.random.default_rng(2), 10))


def test_to_urdf_bad_path_is_an_os_error(tmp_path):
    with pytest.raises(OSError):
        dv.models.by_name("ur5").to_urdf(str(tmp_path / "no" / "such" / "dir" / "x.urdf"))


def test_cli_export_urdf(tmp_path):
    out = tmp_path / "stanford.urdf"
    r = subprocess.run([sys.executable, "-m", "denavit.cli", "export-urdf", "stanford", "-o", str(out)], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    back = dv.Robot.from_urdf(str(out))
    assert back.joint_types == ["revolute", "revolute", "prismatic", "revolute", "revolute", "revolute"]
    r = subprocess.run([sys.executable, "-m", "denavit.cli", "export-urdf", "planar_2r"], capture_output=True, text=True)
    assert r.returncode == 0 and r.stdout.startswith("<?xml") and 'type="continuous"' in r.stdout
    r = subprocess.run([sys.executable, "-m", "denavit.cli", "export-urdf", "--help"], capture_output=True, text=True)
    assert "joint frame" in r.stdout


# ---- closed-form dynamics of a standard-DH chain (the reference for Pinocchio) --------------------


def dh_dynamics_reference(robot: dv.Robot, q):
    """(D(q), g(q)) of a standard-DH serial chain from Jacobians built from FK of the DH frames:
    joint k moves about/along z_{k-1}; D = sum m Jv^T Jv + Jw^T R I R^T Jw; g = -sum m Jv^T g0."""
    links = robot.dh_links()
    n = robot.dof
    frames = robot.fk_all(q)
    t_prev = [robot.base] + [frames[f"link{i}"] for i in range(1, n)]
    z = [t[:3, 2] for t in t_prev]
    o = [t[:3, 3] for t in t_prev]
    d_mat = np.zeros((n, n))
    g = np.zeros(n)
    for i, link in enumerate(links):
        t = frames[f"link{i + 1}"]
        r = t[:3, :3]
        pc = r @ link.com + t[:3, 3]
        jv = np.zeros((3, n))
        jw = np.zeros((3, n))
        for k in range(i + 1):
            if robot.joint_types[k] == "revolute":
                jv[:, k] = np.cross(z[k], pc - o[k])
                jw[:, k] = z[k]
            else:
                jv[:, k] = z[k]
        d_mat += link.mass * jv.T @ jv + jw.T @ r @ link.inertia @ r.T @ jw
        g -= link.mass * jv.T @ robot.gravity
    return d_mat, g


# ---- Pinocchio ----------------------------------------------------------------------------------


def pin_model(pin, path, gravity):
    model = pin.buildModelFromUrdf(str(path))
    model.gravity.linear = np.asarray(gravity, float)
    return model


def pin_dynamics(pin, model, names, q):
    """(M, g) in denavit's joint order."""
    data = model.createData()
    qp = pin_q(model, names, q)
    m = pin.crba(model, data, qp)
    m = np.triu(m) + np.triu(m, 1).T
    g = pin.rnea(model, data, qp, np.zeros(model.nv), np.zeros(model.nv))
    idx = [model.joints[model.getJointId(n)].idx_v for n in names]
    return m[np.ix_(idx, idx)], g[idx]


@pytest.mark.parametrize("name", DH_ROBOTS)
def test_pinocchio_reads_exported_dh_robot(name, tmp_path):
    pin = pytest.importorskip("pinocchio")
    robot = dv.models.by_name(name)
    path = tmp_path / f"{name}.urdf"
    robot.to_urdf(str(path))
    model = pin_model(pin, path, robot.gravity)
    data = model.createData()
    assert sorted(model.names[1:]) == sorted(robot.joint_names)
    rng = np.random.default_rng(3)
    for q in random_q(robot, rng, 5):
        pin.forwardKinematics(model, data, pin_q(model, robot.joint_names, q))
        pin.updateFramePlacements(model, data)
        ours = robot.fk_all(q)
        for fname, t in ours.items():
            np.testing.assert_allclose(data.oMf[model.getFrameId(fname)].homogeneous, t, atol=1e-12, err_msg=fname)
        m_ref, g_ref = dh_dynamics_reference(robot, q)
        m_pin, g_pin = pin_dynamics(pin, model, robot.joint_names, q)
        scale = 1.0 + np.abs(m_ref).max()
        np.testing.assert_allclose(m_pin, m_ref, atol=1e-12 * scale, rtol=0)
        np.testing.assert_allclose(g_pin, g_ref, atol=1e-11 * (1.0 + np.abs(g_ref).max()), rtol=0)
        if hasattr(robot, "mass_matrix"):
            np.testing.assert_allclose(robot.mass_matrix(q), m_pin, atol=1e-12 * scale, rtol=0)


@pytest.mark.parametrize("name", ["ur5", "panda", "talos", "romeo"])
def test_pinocchio_exported_urdf_has_the_original_dynamics(name, tmp_path):
    pin = pytest.importorskip("pinocchio")
    src = erd_urdf(name)
    robot = dv.Robot.from_urdf(src)
    path = tmp_path / "out.urdf"
    robot.to_urdf(str(path))
    original = pin_model(pin, src, robot.gravity)
    exported = pin_model(pin, path, robot.gravity)
    assert exported.nv == original.nv == robot.dof
    rng = np.random.default_rng(4)
    for q in random_q(robot, rng, 3):
        m0, g0 = pin_dynamics(pin, original, robot.joint_names, q)
        m1, g1 = pin_dynamics(pin, exported, robot.joint_names, q)
        np.testing.assert_allclose(m1, m0, atol=1e-12 * (1 + np.abs(m0).max()), rtol=0)
        np.testing.assert_allclose(g1, g0, atol=1e-12 * (1 + np.abs(g0).max()), rtol=0)


@pytest.mark.parametrize("name", ["cartesian", "elbow_spherical_wrist", "stanford", "ur5"])
def test_mujoco_reads_exported_urdf_with_the_same_dynamics(name, tmp_path):
    """MuJoCo's URDF importer (fixed links fused): same joints in the same order, and its mass
    matrix and gravity bias equal the closed form. (MuJoCo refuses the Puma 560's massless rotor
    link and planar_2r's thin rods, whose axial moment is 0: it wants positive eigenvalues.)"""
    mujoco = pytest.importorskip("mujoco")
    robot = dv.models.by_name(name)
    path = tmp_path / "arm.urdf"
    robot.to_urdf(str(path))
    model = mujoco.MjModel.from_xml_path(os.fspath(path))
    model.opt.gravity[:] = robot.gravity
    names = [mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_JOINT, j) for j in range(model.njnt)]
    assert names == robot.joint_names
    data = mujoco.MjData(model)
    for q in random_q(robot, np.random.default_rng(5), 3):
        data.qpos[:] = q
        mujoco.mj_forward(model, data)
        m = np.zeros((model.nv, model.nv))
        mujoco.mj_fullM(model, data, m)
        m_ref, g_ref = dh_dynamics_reference(robot, q)
        np.testing.assert_allclose(m, m_ref, atol=1e-12 * (1 + np.abs(m_ref).max()), rtol=0)
        np.testing.assert_allclose(data.qfrc_bias, g_ref, atol=1e-12 * (1 + np.abs(g_ref).max()), rtol=0)
