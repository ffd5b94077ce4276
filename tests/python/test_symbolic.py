"""Symbolic derivations: the printed T_0^3 of the notes' 6-DOF arm equals the closed form derived
by hand here (not copied from the notes, see ERRATA.md); the symbolic poses and Jacobians
evaluate to denavit's numeric FK and Jacobian (or to finite differences of FK)."""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest

import denavit as dv

sp = pytest.importorskip("sympy")
from denavit import symbolic  # noqa: E402


def fd_jacobian(robot, q, frame, h=1e-6):
    """Central differences of FK: Jv = dp/dq, Jw from dR/dq R^T (world axes)."""
    q = np.asarray(q, float)
    n = robot.dof
    j = np.zeros((6, n))
    for k in range(n):
        e = np.zeros(n)
        e[k] = h
        tp, tm = robot.fk(q + e, frame=frame), robot.fk(q - e, frame=frame)
        j[:3, k] = (tp[:3, 3] - tm[:3, 3]) / (2 * h)
        w = (tp[:3, :3] - tm[:3, :3]) / (2 * h) @ robot.fk(q, frame=frame)[:3, :3].T
        j[3:, k] = [w[2, 1], w[0, 2], w[1, 0]]
    return j


def numeric_jacobian(robot, q, frame):
    if hasattr(robot, "jacobian"):
        return robot.jacobian(q, frame=frame), 1e-12
    return fd_jacobian(robot, q, frame), 1e-7


def test_notes_arm_T03_equals_hand_derivation():
    robot = dv.models.elbow_spherical_wrist(0.4, 0.4, 0.35, 0.1)
    sk = robot.symbolic()
    c1, s1, c2, s2, c23, s23, a2, a3, d1 = sp.symbols("c1 s1 c2 s2 c23 s23 a2 a3 d1", real=True)
    # A_1 (alpha = +90 deg) times the planar product A_2 A_3, multiplied out by hand:
    #   A_2 A_3 = [[c23, -s23, 0, a2 c2 + a3 c23], [s23, c23, 0, a2 s2 + a3 s23], [0, 0, 1, 0]]
    #   A_1 = [[c1, 0, s1, 0], [s1, 0, -c1, 0], [0, 1, 0, d1]]
    expected = sp.Matrix(
        [
            [c1 * c23, -c1 * s23, s1, c1 * (a2 * c2 + a3 * c23)],
            [s1 * c23, -s1 * s23, -c1, s1 * (a2 * c2 + a3 * c23)],
            [s23, c23, 0, d1 + a2 * s2 + a3 * s23],
            [0, 0, 0, 1],
        ]
    )
    got = sk.shorthand(sk.T(3))
    assert sp.simplify(got - expected) == sp.zeros(4, 4)
    text = sk.text("T3")
    for piece in ["c1*c23", "-c1*s23", "c1*(a2*c2 + a3*c23)", "s1*(a2*c2 + a3*c23)", "a2*s2 + a3*s23 + d1"]:
        assert piece in text, (piece, text)
    tex = sk.latex("T3")
    assert r"c_{1} c_{23}" in tex and r"a_{2} c_{2}" in tex and tex.startswith("T_0^{3} =")
    # The shorthand is only a way of printing: the full expressions are the robot's numbers.
    rng = np.random.default_rng(0)
    for q in rng.uniform(-3, 3, size=(5, 6)):
        np.testing.assert_allclose(sk.evaluate(sk.T(3), q), robot.fk(q, frame="link3"), atol=1e-14)


def test_notes_arm_A_matrices_and_parameters():
    sk = dv.models.elbow_spherical_wrist(0.4, 0.4, 0.35, 0.1).symbolic()
    c5, s5 = sp.symbols("c5 s5", real=True)
    # alpha_5 = +90 deg (the library's choice, see ERRATA): A_5 = [[c5, 0, s5, 0], [s5, 0, -c5, 0], [0, 1, 0, 0]].
    assert sk.shorthand(sk.A[4]) == sp.Matrix([[c5, 0, s5, 0], [s5, 0, -c5, 0], [0, 1, 0, 0], [0, 0, 0, 1]])
    assert {str(k): v for k, v in sk.parameters.items()} == {"d1": 0.4, "a2": 0.4, "a3": 0.35, "d6": 0.1}
    numeric = dv.models.elbow_spherical_wrist(0.4, 0.4, 0.35, 0.1).symbolic(numeric=True)
    assert numeric.parameters == {}
    assert "0.4*s2 + 0.35*s23 + 0.4" in numeric.text("T3")


def test_notes_arm_wrist_frame_jacobian_evaluates_to_the_numeric_one():
    robot = dv.models.elbow_spherical_wrist(0.4, 0.4, 0.35, 0.1)
    sk = robot.symbolic()
    jf = sk.jacobian_function("link3")
    assert sk.jacobian("link3")[:, 3:] == sp.zeros(6, 3)  # the wrist does not move link 3
    for q in np.random.default_rng(1).uniform(-3, 3, size=(5, 6)):
        ref, tol = numeric_jacobian(robot, q, "link3")
        np.testing.assert_allclose(jf(q), ref, atol=tol)


def four_dof(convention):
    links = [
        dv.DHLink(a=0.1, alpha=np.pi / 2, d=0.3),
        dv.DHLink(a=0.5, alpha=0.0, theta=np.pi / 6),
        dv.DHLink(joint="prismatic", alpha=-np.pi / 2, theta=np.pi / 2, d=0.05),
        dv.DHLink(a=0.0, alpha=np.pi / 2, d=0.1),
    ]
    base = np.eye(4)
    base[:3, 3] = [0.2, -0.1, 0.5]
    tool = np.eye(4)
    tool[:3, 3] = [0.0, 0.0, 0.08]
    return dv.Robot.from_dh(links, convention=convention, base=base, tool=tool, name=f"rrpr_{convention}")


@pytest.mark.parametrize("convention", ["standard", "modified"])
def test_full_jacobian_with_prismatic_base_and_tool(convention):
    robot = four_dof(convention)
    sk = robot.symbolic()
    assert {str(s) for s in sk.parameters} == ({"a1", "a2", "d1", "d3", "d4"} if convention == "standard" else {"a0", "a1", "d1", "d3", "d4"})
    fk = sk.fk_function()
    jf = sk.jacobian_function()
    for q in np.random.default_rng(2).uniform(-2, 2, size=(5, 4)):
        np.testing.assert_allclose(fk(q), robot.fk(q), atol=1e-14)
        ref, tol = numeric_jacobian(robot, q, None)
        np.testing.assert_allclose(jf(q), ref, atol=tol)


def test_not_a_dh_robot_is_refused():
    xml = """<robot name="r"><link name="a"/><link name="b"/>
      <joint name="j" type="continuous"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/></joint></robot>"""
    with pytest.raises(dv.InvalidParameterError, match="DH"):
        dv.Robot.from_urdf_string(xml).symbolic()
    with pytest.raises(ValueError, match="symbols"):
        dv.models.cartesian().symbolic(symbols=("length",))


def test_cli_symbolic_and_report_section():
    r = subprocess.run([sys.executable, "-m", "denavit.cli", "symbolic", "cartesian", "--json", "--parts", "T3", "J"], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    data = json.loads(r.stdout)
    # The notes' PPP arm: x = d3, y = d2, z = d1 (here q3, q2, q1).
    assert [row[3] for row in data["T_0^3"][:3]] == ["q3", "q2", "q1"]
    r = subprocess.run([sys.executable, "-m", "denavit.cli", "report", "planar_2r", "--symbolic"], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert "c12" in r.stdout and "check: the symbolic end-effector pose" in r.stdout
