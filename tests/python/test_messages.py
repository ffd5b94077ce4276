"""Messages that name the culprit (issue 16, item 4): URDF errors name the link or joint, the
element, the attribute and the text; a non-unit axis is a warning; ``dv.BUILTIN_NAMES``;
numeric ``ik`` wraps unlimited angles and says why a target was missed; reprs round-trip."""

from __future__ import annotations

import re

import numpy as np
import pytest

import denavit as dv

ARM = """<robot name="arm">
  <link name="base"/>
  <link name="forearm">
    <inertial>
      <origin xyz="0 0 0.1" rpy="0 0 0"/>
      <mass value="{mass}"/>
      <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/>
    </inertial>
  </link>
  <joint name="elbow" type="revolute">
    <parent link="base"/><child link="forearm"/>
    <origin xyz="{xyz}" rpy="0 0 0"/>
    <axis xyz="{axis}"/>
    <limit lower="-1" upper="1" effort="10" velocity="1"/>
  </joint>
</robot>"""


def arm(mass="3.7", xyz="0 0 0.5", axis="0 0 1"):
    return ARM.format(mass=mass, xyz=xyz, axis=axis)


def test_urdf_bad_number_names_link_element_attribute_and_text():
    with pytest.raises(dv.UrdfError) as e:
        dv.Robot.from_urdf_string(arm(mass="np.float64(3.7)"))
    assert "link 'forearm': <inertial><mass value=\"np.float64(3.7)\">: not a number (line 6)" in str(e.value)


def test_urdf_bad_vector_names_the_joint_even_where_urdf_rs_would_drop_the_token():
    # urdf-rs reads "0 x 0 0.5" as [0, 0, 0.5], silently; it is refused, naming the token.
    for xyz in ["0 x 0 0.5", "0 0 np.float64(0.5)", "0 0"]:
        with pytest.raises(dv.UrdfError, match=r"joint 'elbow': <origin xyz=\"" + re.escape(xyz) + r"\">"):
            dv.Robot.from_urdf_string(arm(xyz=xyz))


def test_non_unit_axis_is_normalised_with_a_warning():
    robot = dv.Robot.from_urdf_string(arm(axis="0 0 2"))
    assert robot.warnings == [
        "joint 'elbow': axis [0.0, 0.0, 2.0] is not a unit vector (norm 2); normalised to [0.0, 0.0, 1.0]"
    ]
    np.testing.assert_array_equal(robot.joint_axes[0], [0, 0, 1])
    assert dv.Robot.from_urdf_string(arm()).warnings == []


def test_builtin_names_exported():
    assert "BUILTIN_NAMES" in dv.__all__
    assert dv.BUILTIN_NAMES == dv._core.BUILTIN_NAMES
    for name in dv.BUILTIN_NAMES:
        assert dv.Robot.builtin(name).dof > 0


def test_ik_wraps_unlimited_revolute_angles():
    robot = dv.models.planar_2r()
    assert np.all(np.isinf(robot.lower_limits))
    target = robot.fk([0.8, -0.5])
    # Starting near 2 pi + the answer, the solver converges to angles above pi ...
    res = robot.ik(target, q0=[0.8 + 2 * np.pi, -0.5 + 2 * np.pi], axes=[0, 1])
    assert res.success and res.detail == ""
    # ... which come back in (-pi, pi], the same pose.
    assert np.all((res.q > -np.pi) & (res.q <= np.pi)), res.q
    np.testing.assert_allclose(res.q, [0.8, -0.5], atol=1e-9)
    batch = robot.ik(np.stack([target, target]), q0=[7.0, 7.0], axes=[0, 1])
    assert np.all((batch.q > -np.pi) & (batch.q <= np.pi))
    np.testing.assert_allclose(robot.fk(batch.q)[:, :2, 3], [target[:2, 3]] * 2, atol=1e-9)


def limited_2r(lo=-0.5, hi=0.5, l2=1.0):
    return dv.Robot.from_dh([dv.DHLink(a=1.0, limits=(lo, hi)), dv.DHLink(a=l2, limits=(lo, hi))])


def test_ik_detail_outside_the_workspace_beyond_reach():
    robot = limited_2r()
    far = np.eye(4)
    far[:3, 3] = [3.0, 0.0, 0.0]
    res = robot.ik(far)
    assert not res.success
    assert res.detail.startswith("outside the workspace:") and "reach bound 2.000000 m" in res.detail, res.detail


def test_ik_detail_only_outside_the_joint_limits():
    robot = limited_2r()
    target = dv.models.planar_2r().fk([1.2, 0.3])  # joint 1 beyond its limit 0.5
    res = robot.ik(target, axes=[0, 1], restarts=5)
    assert not res.success
    assert res.detail.startswith("only outside the joint limits:"), res.detail
    assert "joint 'joint1'" in res.detail
    assert dv.models.planar_2r().ik(target, axes=[0, 1]).detail == ""


def test_ik_detail_outside_the_workspace_even_without_limits():
    # Inside the reach bound (1.3 m) but in the hole of radius 0.7 m no pose reaches.
    robot = limited_2r(lo=-3.0, hi=3.0, l2=0.3)
    target = np.eye(4)
    target[:3, 3] = [0.2, 0.0, 0.0]
    res = robot.ik(target, axes=[0, 1], restarts=5)
    assert res.status == "unreachable"
    assert res.detail.startswith("outside the workspace: no solution even without joint limits"), res.detail
    batch = robot.ik(np.stack([target, robot.fk([0.1, 0.2])]), axes=[0, 1], restarts=5)
    assert batch.detail[0] == res.detail and batch.detail[1] == ""


def test_reprs_round_trip():
    link = dv.DHLink(a=0.1 + 0.2, alpha=np.pi / 3, d=0.15005, theta=-1e-7)
    back = eval(repr(link), {"DHLink": dv.DHLink})  # noqa: S307 (our own repr)
    assert (back.a, back.alpha, back.d, back.theta) == (link.a, link.alpha, link.d, link.theta)
    robot = dv.Robot.from_dh([link, dv.DHLink(a=0.4318, d=0.15005)])
    text = repr(robot)
    assert "0.15005" in text and "0.15005000" not in text
    rows = text.splitlines()[2:]
    for row, (a, alpha, d, theta) in zip(rows, [(link.a, link.alpha, link.d, link.theta), (0.4318, 0.0, 0.15005, 0.0)]):
        cells = row.split()
        assert [float(cells[1]), float(cells[2])] == [a, alpha]
        numbers = [float(c) for c in cells[1:] if re.fullmatch(r"-?[0-9.e+-]+", c)]
        assert numbers[:4] == [a, alpha, d, theta], row
