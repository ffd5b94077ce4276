"""The Python model API: DHLink, Robot.from_dh / from_dh_file / from_urdf, built-in robots,
properties, and the CLI's main job."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import numpy as np
import pytest

import denavit as dv

DATA = os.path.join(os.path.dirname(__file__), "..", "data")


def test_dhlink_fields_and_repr():
    link = dv.DHLink(a=0.5, alpha=np.pi / 2, d=0.1, theta=0.2, joint="prismatic", limits=(0.0, 1.0), mass=2.0, com=(0, 0, 0.1), inertia=np.diag([1.0, 2.0, 3.0]))
    assert (link.a, link.d, link.joint, link.limits, link.mass) == (0.5, 0.1, "prismatic", (0.0, 1.0), 2.0)
    np.testing.assert_array_equal(link.inertia, np.diag([1.0, 2.0, 3.0]))
    assert "prismatic" in repr(link)
    with pytest.raises(dv.InvalidParameterError, match="spherical"):
        dv.DHLink(joint="spherical")
    with pytest.raises(dv.DimensionError, match="inertia"):
        dv.DHLink(inertia=np.zeros((2, 2)))
    with pytest.raises(dv.NonFiniteError):
        dv.DHLink(a=float("nan"))


def test_from_dh_with_base_tool_and_names():
    base = np.eye(4)
    base[:3, 3] = [0.0, 0.0, 0.5]
    tool = np.eye(4)
    tool[:3, 3] = [0.0, 0.0, 0.1]
    links = [dv.DHLink(a=1.0), dv.DHLink(a=1.0, name="elbow")]
    r = dv.Robot.from_dh(links, base=base, tool=tool, name="arm")
    assert r.name == "arm" and r.dof == 2 and r.joint_names == ["joint1", "elbow"]
    assert r.frame_names == ["base", "link1", "link2", "tool"]
    np.testing.assert_allclose(r.fk([0, 0])[:3, 3], [2.0, 0.0, 0.6])
    np.testing.assert_allclose(r.fk([np.pi / 2, 0], frame="link2")[:3, 3], [0.0, 2.0, 0.5], atol=1e-15)
    np.testing.assert_array_equal(r.base, base)
    assert "standard DH" in repr(r) and "joint" in repr(r)
    with pytest.raises(dv.InvalidParameterError, match="rigid"):
        dv.Robot.from_dh(links, base=np.ones((4, 4)))
    with pytest.raises(dv.DHTableError, match="convention"):
        dv.Robot.from_dh(links, convention="sideways")
    with pytest.raises(dv.DHTableError, match="no links"):
        dv.Robot.from_dh([])


def test_dh_files_toml_and_json():
    t = dv.Robot.from_dh_file(os.path.join(DATA, "dh", "puma_like.toml"))
    j = dv.Robot.from_dh_file(os.path.join(DATA, "dh", "puma_like.json"))
    assert t.name == j.name == "puma_like"
    q = [0.3, -0.2, 0.5]
    np.testing.assert_allclose(t.fk(q), j.fk(q), atol=1e-15)
    np.testing.assert_allclose(t.upper_limits[0], np.radians(160))
    assert t.total_mass == pytest.approx(17.4)


def test_builtin_robots():
    for name in dv.models.NAMES:
        r = dv.models.by_name(name)
        assert r.end_effector == "tool" and r.dof == len(r.joint_names)
    assert dv.models.stanford().joint_types[2] == "prismatic"
    assert dv.models.puma560().warnings  # link 1: rotor inertia without mass, as published
    assert dv.models.ur5().total_mass == pytest.approx(3.7 + 8.393 + 2.275 + 1.219 + 1.219 + 0.1879)
    with pytest.raises(dv.InvalidParameterError, match="not built in"):
        dv.Robot.builtin("r2d2")
    # Fully stretched UR5 at q = 0 reaches a2 + a3 along -x (UR's DH).
    np.testing.assert_allclose(dv.models.ur5().fk(np.zeros(6))[:3, 3], [-0.81725, -0.19145, -0.005491], atol=1e-12)


def test_urdf_string_and_mimic():
    with open(os.path.join(DATA, "urdf", "branching.urdf")) as f:
        xml = f.read()
    r = dv.Robot.from_urdf_string(xml)
    assert r.dof == 5 and r.parents == [-1, 0, 1, 0, 3]
    assert r.mimic_joints == [("left_elbow", "left_shoulder", 0.5, 0.1)]
    assert "sensor" in r.frame_names


def run_cli(*args):
    return subprocess.run([sys.executable, "-m", "denavit.cli", *args], capture_output=True, text=True, timeout=120)


def test_cli_report_default_robot():
    out = run_cli("report")
    assert out.returncode == 0, out.stderr
    assert "elbow_spherical_wrist" in out.stdout and "A_6(q6" in out.stdout and "T_0^6" in out.stdout
    out = run_cli("report", "ur5", "--json")
    data = json.loads(out.stdout)
    assert data["kinematics"]["dof"] == 6
    q = np.radians([30, 45, -60, 20, 40, 10])
    np.testing.assert_allclose(np.array(json.loads(run_cli("report", "--json").stdout)["kinematics"]["end_effector_pose"]), dv.models.elbow_spherical_wrist().fk(q), atol=1e-12)


def test_cli_errors_are_clean():
    out = run_cli("report", "r2d2")
    assert out.returncode == 1 and "neither a built-in robot" in out.stderr and "Traceback" not in out.stderr
    out = run_cli("report", "puma560", "--q", "1", "2")
    assert out.returncode == 1 and "needs 6 values" in out.stderr
