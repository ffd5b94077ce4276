"""The bad-input catalogue: every case names the exact exception class and a piece of the message
that says what is wrong. URDF and DH fixtures live in tests/data/urdf/{bad,odd} and
tests/data/dh/bad; the rest are built here.

Also: accepted odd inputs (documented acceptances), array layouts that must give the same
answers, and a subprocess test that nasty calls never take the interpreter down.
"""

from __future__ import annotations

import os
import pickle
import subprocess
import sys
import textwrap

import numpy as np
import pytest

import denavit as dv
from large_urdf import chain_urdf

DATA = os.path.join(os.path.dirname(__file__), "..", "data")
BAD_URDF = os.path.join(DATA, "urdf", "bad")
ODD_URDF = os.path.join(DATA, "urdf", "odd")
BAD_DH = os.path.join(DATA, "dh", "bad")


# ---------------------------------------------------------------------------------------------
# URDF: refused, with the class and a message naming the element / problem
# ---------------------------------------------------------------------------------------------
URDF_CASES = [
    ("malformed_xml", dv.UrdfError, "document"),
    ("not_xml", dv.UrdfError, "document"),
    ("no_links", dv.UrdfError, "has no links"),
    ("missing_parent_link", dv.UrdfError, "parent link 'ghost' does not exist"),
    ("missing_child_link", dv.UrdfError, "child link 'ghost' does not exist"),
    ("duplicate_link", dv.UrdfError, "link 'base': is defined twice"),
    ("duplicate_joint", dv.UrdfError, "joint 'j1': is defined twice"),
    ("cycle", dv.UrdfError, "cycle"),
    ("two_parents", dv.UrdfError, "link 'l2' is already the child of joint 'j1'"),
    ("two_roots", dv.UrdfError, "2 root links (base, other)"),
    ("self_parent", dv.UrdfError, "link 'base' is both its parent and its child"),
    ("floating_joint", dv.UnsupportedJointError, "joint 'free' has unsupported type 'floating'"),
    ("planar_joint", dv.UnsupportedJointError, "joint 'slide' has unsupported type 'planar'"),
    ("spherical_joint", dv.UnsupportedJointError, "joint 'ball' has unsupported type 'spherical'"),
    ("unknown_joint_type", dv.UrdfError, "unknown variant `banana`"),
    ("negative_mass", dv.UrdfError, "link 'l1' <inertial>: invalid inertia of link 'l1': mass -1 is negative"),
    ("nan_mass", dv.UrdfError, "link 'l1' <inertial>: mass has a non-finite number"),
    ("huge_mass", dv.UrdfError, "link 'l1' <inertial>: mass has a huge number (1e300"),
    ("nan_inertia", dv.UrdfError, "link 'l1' <inertial>: inertia has a non-finite number"),
    ("nan_origin", dv.UrdfError, "joint 'j1': origin xyz has a non-finite number (NaN)"),
    ("inf_origin", dv.UrdfError, "joint 'j1': origin xyz has a non-finite number (inf)"),
    ("huge_origin", dv.UrdfError, "joint 'j1': origin xyz has a huge number (1e300"),
    ("nan_rpy", dv.UrdfError, "joint 'j1': origin rpy has a non-finite number"),
    ("nan_inertial_origin", dv.UrdfError, "link 'l1' <inertial>: origin xyz has a non-finite"),
    ("zero_axis", dv.UrdfError, "joint 'j1': axis [0.0, 0.0, 0.0] is not a direction"),
    ("nan_axis", dv.UrdfError, "joint 'j1': axis [NaN, 0.0, 1.0] is not a direction"),
    ("reversed_limits", dv.UrdfError, "joint 'j1': limit lower 1 exceeds upper -1"),
    ("nan_limit", dv.UrdfError, "joint 'j1': limit lower NaN"),
    ("negative_velocity", dv.UrdfError, "joint 'j1': limit velocity -2 must be a non-negative number"),
    ("nan_effort", dv.UrdfError, "joint 'j1': limit effort NaN"),
    ("mimic_missing", dv.UrdfError, "joint 'j1' <mimic>: names joint 'ghost', which does not exist"),
    ("mimic_self", dv.UrdfError, "joint 'j1' <mimic>: a joint cannot mimic itself"),
    ("mimic_cycle", dv.UrdfError, "<mimic>: mimic relations form a cycle"),
    ("mimic_nan_multiplier", dv.UrdfError, "joint 'j2' <mimic>: multiplier NaN"),
    ("deep_nesting", dv.UrdfError, "nested more than 128 deep"),
    ("joint_without_parent", dv.UrdfError, "missing field `parent`"),
    ("link_without_name", dv.UrdfError, "link #1: <link>: the required attribute 'name' is missing (line 3)"),
    ("not_psd_body", dv.UrdfError, "body moved by joint 'j1'"),
]


@pytest.mark.parametrize("name,exc,message", URDF_CASES, ids=[c[0] for c in URDF_CASES])
def test_bad_urdf_file(name, exc, message):
    path = os.path.join(BAD_URDF, name + ".urdf")
    with pytest.raises(exc) as info:
        dv.Robot.from_urdf(path)
    assert type(info.value) is exc
    assert message in str(info.value)
    # The same text through from_urdf_string gives the same error.
    with open(path) as f:
        text = f.read()
    with pytest.raises(exc) as info2:
        dv.Robot.from_urdf_string(text)
    assert str(info2.value) == str(info.value)


def test_missing_urdf_file_is_an_io_error():
    with pytest.raises(dv.DenavitIOError) as info:
        dv.Robot.from_urdf(os.path.join(BAD_URDF, "does_not_exist.urdf"))
    assert isinstance(info.value, OSError) and isinstance(info.value, dv.DenavitError)
    assert "does_not_exist.urdf" in str(info.value)


def test_urdf_errors_are_value_errors():
    for _, exc, _ in URDF_CASES:
        assert issubclass(exc, dv.DenavitError) and issubclass(exc, ValueError)


# ---------------------------------------------------------------------------------------------
# URDF: accepted (documented acceptances); some with a note in Robot.warnings
# ---------------------------------------------------------------------------------------------
WARNED = [
    ("zero_mass_with_inertia", "zero mass with non-zero rotational inertia"),
    ("not_psd_inertia", "not positive semi-definite"),
    ("triangle_inequality", "break the triangle inequality"),
]


@pytest.mark.parametrize("name,note", WARNED, ids=[w[0] for w in WARNED])
def test_inconsistent_link_inertia_is_a_warning_or_a_strict_error(name, note):
    path = os.path.join(ODD_URDF, name + ".urdf")
    robot = dv.Robot.from_urdf(path)
    assert robot.dof == 1
    assert any(note in w and "link 'l1'" in w for w in robot.warnings), robot.warnings
    with pytest.raises(dv.UrdfError) as info:
        dv.Robot.from_urdf(path, strict=True)
    assert note in str(info.value) and "link 'l1'" in str(info.value)


def test_mimic_on_fixed_joint_is_ignored_with_a_note():
    robot = dv.Robot.from_urdf(os.path.join(ODD_URDF, "mimic_on_fixed.urdf"))
    assert robot.dof == 1 and robot.mimic_joints == []
    assert any("joint 'f' <mimic>" in w and "ignored" in w for w in robot.warnings)


def test_zero_dof_robots_load_and_evaluate():
    for name in ["single_link", "only_fixed"]:
        robot = dv.Robot.from_urdf(os.path.join(ODD_URDF, name + ".urdf"))
        assert robot.dof == 0 and robot.warnings == []
        assert np.array_equal(robot.fk([]), np.eye(4)) or name == "only_fixed"
        assert robot.fk(np.zeros((3, 0))).shape == (3, 4, 4)
        assert robot.fk(np.zeros((0, 0))).shape == (0, 4, 4)


def test_unknown_elements_meshes_and_transmissions_are_ignored():
    robot = dv.Robot.from_urdf(os.path.join(ODD_URDF, "unknown_elements.urdf"))
    assert robot.joint_names == ["j1"]
    # Only the axis note: the unknown elements pass without a word.
    assert len(robot.warnings) == 1 and "axis [1.0, 1.0, 0.0] is not a unit vector" in robot.warnings[0]
    # The axis [1, 1, 0] is normalised: a quarter turn maps x to (x+y)/2 + z/sqrt(2) ...
    t = robot.fk([np.pi], frame="l1")
    assert np.allclose(t[:3, :3], [[0, 1, 0], [1, 0, 0], [0, 0, -1]], atol=1e-12)


def test_huge_limits_are_accepted_as_written():
    robot = dv.Robot.from_urdf(os.path.join(ODD_URDF, "huge_limits.urdf"))
    assert robot.lower_limits[0] == -1e300 and robot.upper_limits[0] == 1e300


def test_a_2000_link_chain_loads():
    robot = dv.Robot.from_urdf_string(
        chain_urdf(2000, axes=("1 0 0", "0 1 0", "0 0 1"), inertia="0.01", limit="3")
    )
    assert robot.dof == 2000
    t = robot.fk(np.zeros(2000), frame="l2000")
    assert np.allclose(t[:3, 3], [0, 0, 20.0])


# ---------------------------------------------------------------------------------------------
# DH tables: files, DHLink and from_dh
# ---------------------------------------------------------------------------------------------
DH_FILE_CASES = [
    ("syntax.toml", dv.DHTableError, "TOML parse error"),
    ("syntax.json", dv.DHTableError, "JSON: trailing comma"),
    ("no_angle_unit.toml", dv.DHTableError, "angle_unit is required"),
    ("bad_angle_unit.toml", dv.DHTableError, "angle_unit 'grad'"),
    ("misspelt_key.toml", dv.DHTableError, "unknown field `alpah`"),
    ("no_links.toml", dv.DHTableError, "no [[link]] rows"),
    ("bad_joint.toml", dv.DHTableError, "link 1: joint 'ball'"),
    ("inertia_count.toml", dv.DHTableError, "link 1: inertia needs 6"),
    ("nan_a.toml", dv.DHTableError, "link 1: a = NaN is not finite"),
    ("huge_d.toml", dv.DHTableError, "link 1: d = 1e300 is huge"),
    ("negative_velocity.toml", dv.DHTableError, "link 1: velocity_limit = -1 must be positive"),
    ("bad_convention.toml", dv.DHTableError, "unknown convention 'sideways'"),
    ("missing_field.json", dv.DHTableError, "missing field `theta`"),
    ("wrong_type.json", dv.DHTableError, 'invalid type: string "long"'),
    ("nan_base.toml", dv.DHTableError, "base transform has a non-finite"),
    ("negative_mass.json", dv.InvalidParameterError, "inertia of link 1: mass -2 is negative"),
    ("reversed_limits.toml", dv.InvalidParameterError, "limits of joint 'joint1'"),
    ("not_psd.toml", dv.InvalidParameterError, "body moved by joint 'joint1'"),
]


@pytest.mark.parametrize("name,exc,message", DH_FILE_CASES, ids=[c[0] for c in DH_FILE_CASES])
def test_bad_dh_file(name, exc, message):
    with pytest.raises(exc) as info:
        dv.Robot.from_dh_file(os.path.join(BAD_DH, name))
    assert type(info.value) is exc
    assert message in str(info.value)


def test_missing_dh_file_is_an_io_error():
    with pytest.raises(dv.DenavitIOError) as info:
        dv.Robot.from_dh_file(os.path.join(BAD_DH, "nope.toml"))
    assert isinstance(info.value, OSError) and "nope.toml" in str(info.value)


DHLINK_CASES = [
    ("nan_a", dict(a=float("nan")), dv.NonFiniteError, "a = NaN is not finite"),
    ("inf_d", dict(d=float("inf")), dv.NonFiniteError, "d = inf is not finite"),
    ("bad_joint", dict(joint="ball"), dv.InvalidParameterError, "joint 'ball' is not"),
    ("com_shape", dict(com=[0, 0]), dv.DimensionError, "com: expected shape (3,)"),
    ("inertia_shape", dict(inertia=np.eye(2)), dv.DimensionError, "inertia: expected (3, 3)"),
    ("inertia_nan", dict(inertia=[np.nan, 1, 1]), dv.NonFiniteError, "inertia"),
    ("com_complex", dict(com=np.zeros(3, complex)), dv.DTypeError, "complex128"),
]


@pytest.mark.parametrize("name,kwargs,exc,message", DHLINK_CASES, ids=[c[0] for c in DHLINK_CASES])
def test_bad_dhlink(name, kwargs, exc, message):
    with pytest.raises(exc) as info:
        dv.DHLink(**kwargs)
    assert type(info.value) is exc
    assert message in str(info.value)


FROM_DH_CASES = [
    ("no_links", dict(links=[]), dv.DHTableError, "no links"),
    ("convention", dict(convention="sideways"), dv.DHTableError, "unknown convention 'sideways'"),
    ("base_not_rigid", dict(base=2 * np.eye(4)), dv.InvalidParameterError, "base is not a rigid transform"),
    ("tool_shape", dict(tool=np.eye(3)), dv.DimensionError, "tool: expected shape (4, 4)"),
    ("nan_limits", dict(links=[dv.DHLink(a=1, limits=(np.nan, 1))]), dv.InvalidParameterError, "limits of joint 'joint1'"),
    ("reversed_limits", dict(links=[dv.DHLink(a=1, limits=(1, -1))]), dv.InvalidParameterError, "lower 1, upper -1"),
    ("nan_velocity", dict(links=[dv.DHLink(a=1, velocity_limit=float("nan"))]), dv.DHTableError, "velocity_limit = NaN"),
    ("zero_effort", dict(links=[dv.DHLink(a=1, effort_limit=0.0)]), dv.DHTableError, "effort_limit = 0 must be positive"),
    ("negative_mass", dict(links=[dv.DHLink(a=1, mass=-1)]), dv.InvalidParameterError, "mass -1 is negative"),
    ("huge_a", dict(links=[dv.DHLink(a=1e12)]), dv.DHTableError, "a = 1e12 is huge"),
    ("duplicate_names", dict(links=[dv.DHLink(name="j"), dv.DHLink(name="j")]), dv.InvalidParameterError, "duplicate joint 'j'"),
]


@pytest.mark.parametrize("name,kwargs,exc,message", FROM_DH_CASES, ids=[c[0] for c in FROM_DH_CASES])
def test_bad_from_dh(name, kwargs, exc, message):
    kwargs = dict(kwargs)
    links = kwargs.pop("links", [dv.DHLink(a=1), dv.DHLink(a=1)])
    with pytest.raises(exc) as info:
        dv.Robot.from_dh(links, **kwargs)
    assert type(info.value) is exc
    assert message in str(info.value)


def test_dh_rotor_inertia_without_mass_is_a_warning():
    robot = dv.Robot.from_dh([dv.DHLink(a=1, mass=0.0, inertia=[0, 0, 0.35])])
    assert any("link 1" in w and "zero mass" in w for w in robot.warnings)


# ---------------------------------------------------------------------------------------------
# Arrays: shapes, dtypes, finiteness, names
# ---------------------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def puma():
    return dv.models.puma560()


ARRAY_CASES = [
    ("short", [0.0] * 5, dv.DimensionError, "q: expected shape (6,) or (N, 6), got (5,)"),
    ("long", [0.0] * 7, dv.DimensionError, "got (7,)"),
    ("scalar", 0.5, dv.DimensionError, "got ()"),
    ("three_d", np.zeros((2, 2, 6)), dv.DimensionError, "got (2, 2, 6)"),
    ("empty_wrong_width", np.zeros((0, 5)), dv.DimensionError, "got (0, 5)"),
    ("transposed", np.zeros((6, 3)), dv.DimensionError, "got (6, 3)"),
    ("complex", np.zeros(6, complex), dv.DTypeError, "dtype complex128"),
    ("object", np.array([None] * 6), dv.DTypeError, "dtype object"),
    ("strings", ["a"] * 6, dv.DTypeError, "dtype <U1"),
    ("string", "abcdef", dv.DTypeError, "dtype <U6"),
    ("none", None, dv.DTypeError, "dtype object"),
    ("ragged", [[0.0] * 6, [0.0] * 5], dv.DTypeError, "cannot be read as an array of numbers"),
    ("big_int", [10**400] + [0] * 5, dv.DTypeError, "dtype object"),
    ("datetime", np.array(["2020-01-01"] * 6, dtype="datetime64[D]"), dv.DTypeError, "datetime64"),
    ("nan", [0, 0, np.nan, 0, 0, 0], dv.NonFiniteError, "q[2] is not finite (NaN)"),
    ("inf", [0, 0, 0, 0, 0, np.inf], dv.NonFiniteError, "q[5] is not finite (inf)"),
    ("neg_inf_in_batch", np.where(np.arange(18).reshape(3, 6) == 9, -np.inf, 0.0), dv.NonFiniteError, "q[1, 3] is not finite (-inf)"),
    ("nan_float32", np.array([0, np.nan, 0, 0, 0, 0], np.float32), dv.NonFiniteError, "q[1]"),
]


@pytest.mark.parametrize("name,q,exc,message", ARRAY_CASES, ids=[c[0] for c in ARRAY_CASES])
def test_bad_q(puma, name, q, exc, message):
    for call in (lambda: puma.fk(q), lambda: puma.fk_all(q)):
        with pytest.raises(exc) as info:
            call()
        assert type(info.value) is exc
        assert message in str(info.value)


def test_broadcast_views_too_large_raise_memory_error_not_abort(puma):
    huge = np.broadcast_to(np.zeros(6), (10**12, 6))
    with pytest.raises(MemoryError) as info:
        puma.fk(huge)
    assert "split the batch" in str(info.value)


NAME_CASES = [
    ("fk frame", lambda r: r.fk(np.zeros(6), frame="lnk3"), "unknown frame 'lnk3' (did you mean: link3"),
    ("end effector", lambda r: setattr(r, "end_effector", "tol"), "unknown frame 'tol' (did you mean: tool"),
    ("no match", lambda r: r.fk(np.zeros(6), frame="zzzzzzzzzz"), "unknown frame 'zzzzzzzzzz'"),
]


@pytest.mark.parametrize("name,call,message", NAME_CASES, ids=[c[0] for c in NAME_CASES])
def test_unknown_names_list_close_matches(puma, name, call, message):
    with pytest.raises(dv.UnknownNameError) as info:
        call(puma)
    assert isinstance(info.value, KeyError) and isinstance(info.value, dv.DenavitError)
    assert message in str(info.value)


OTHER_CASES = [
    ("gravity shape", lambda r: setattr(r, "gravity", [0, 0]), dv.DimensionError, "gravity: expected shape (3,)"),
    ("gravity nan", lambda r: setattr(r, "gravity", [0, 0, np.nan]), dv.NonFiniteError, "gravity[2] is not finite"),
    ("gravity complex", lambda r: setattr(r, "gravity", [0j, 0, 1]), dv.DTypeError, "complex"),
    ("builtin", lambda r: dv.Robot.builtin("puma561"), dv.InvalidParameterError, "'puma561' is not built in"),
    # found by test_guard.py's garbage arguments: 10^12 samples used to abort the process
    ("coupling samples", lambda r: r.coupling(samples=10**12), dv.InvalidParameterError,
     "samples: 1000000000000 is not in 1..=1000000"),
    ("drive samples", lambda r: dv._core.compare_drives(samples=10**12), dv.InvalidParameterError,
     "samples: 1000000000000 is not in 2..=1000000"),
    ("coupling points", lambda r: dv._core.coupling_points(10**9, samples=10**6), dv.InvalidParameterError,
     "1000000 points of 1000000000 coordinates"),
    ("simulate non-system", lambda r: dv._core.simulate("arm", [0], [0], 1.0), TypeError,
     "system: a PlanarElbow, a Robot or an object with dof"),
    ("ik bad target row", lambda r: r.ik(np.stack([np.eye(4), np.diag([2.0, 2.0, 2.0, 1.0])])), dv.InvalidParameterError,
     "row 1: target: the rotation block is not a rotation matrix"),
    ("ik progress", lambda r: r.ik(np.stack([np.eye(4)]), progress="bar"), dv.InvalidParameterError,
     "progress must be a callable"),
    ("singularity row", lambda r: r.singularity(np.stack([np.zeros(6), np.full(6, np.inf)])), dv.NonFiniteError,
     "q[1, 0] is not finite"),
]


@pytest.mark.parametrize("name,call,exc,message", OTHER_CASES, ids=[c[0] for c in OTHER_CASES])
def test_other_bad_inputs(puma, name, call, exc, message):
    with pytest.raises(exc) as info:
        call(puma)
    assert type(info.value) is exc
    assert message in str(info.value)


def test_dh_only_calls_on_urdf_robot():
    robot = dv.Robot.from_urdf(os.path.join(ODD_URDF, "unknown_elements.urdf"))
    with pytest.raises(dv.InvalidParameterError) as info:
        robot.dh_a_matrices([0.0])
    assert "not built from a DH table" in str(info.value)


# ---------------------------------------------------------------------------------------------
# Arrays that must be accepted, with the same answers as a plain float64 C array
# ---------------------------------------------------------------------------------------------
def test_layouts_and_dtypes_give_identical_results(puma):
    rng = np.random.default_rng(3)
    q = rng.uniform(-3, 3, (7, 6))
    ref = puma.fk(q)
    assert ref.shape == (7, 4, 4)
    variants = {
        "fortran": np.asfortranarray(q),
        "strided rows": np.repeat(q, 2, axis=0)[::2],
        "strided cols": np.repeat(q, 2, axis=1)[:, ::2],
        "reversed": q[::-1][::-1],
        "big endian": q.astype(">f8"),
        "list": q.tolist(),
        "tuple": tuple(map(tuple, q)),
        "readonly": np.frombuffer(q.tobytes(), dtype=np.float64).reshape(7, 6),
        # C-contiguous but not 8-byte aligned: must be copied, not read in place
        "misaligned": np.frombuffer(b"\0" + q.tobytes(), dtype=np.float64, offset=1).reshape(7, 6),
        "0-stride broadcast": np.broadcast_to(q[None, 0], (7, 6)),
    }
    assert not variants["misaligned"].flags.aligned
    ref_b = puma.fk(np.broadcast_to(q[0], (7, 6)).copy())
    for name, v in variants.items():
        want = ref_b if name == "0-stride broadcast" else ref
        assert np.array_equal(puma.fk(v), want), name
        # dynamics read three inputs in place (or copied): same answers for every layout
        assert np.array_equal(puma.inverse_dynamics(v, v, v), puma.inverse_dynamics(*(np.array(v, dtype=float),) * 3)), name
    qi = rng.integers(-3, 3, (4, 6))
    assert np.array_equal(puma.fk(qi), puma.fk(qi.astype(float)))
    assert np.array_equal(puma.fk(qi.astype(np.int8)), puma.fk(qi.astype(float)))
    q32 = q.astype(np.float32)
    assert np.array_equal(puma.fk(q32), puma.fk(q32.astype(np.float64)))
    # A single row of a Fortran array (non-contiguous 1-D view).
    assert np.array_equal(puma.fk(np.asfortranarray(q)[2]), ref[2])


def test_single_row_layouts_give_identical_results(puma):
    # single calls read an aligned, native float64 row in place (the fast path); every other
    # 1-D layout and dtype goes through the general conversion and must give the same numbers
    q = np.random.default_rng(4).uniform(-3, 3, 6)

    class Sub(np.ndarray):
        pass

    variants = {
        "big endian": q.astype(">f8"),
        "little endian spelled out": q.astype("<f8"),
        "strided": np.repeat(q, 2)[::2],
        "readonly": np.frombuffer(q.tobytes(), dtype=np.float64),
        "misaligned": np.frombuffer(b"\0" + q.tobytes(), dtype=np.float64, offset=1),
        "float32": q.astype(np.float32).astype(np.float64),
        "list": q.tolist(),
        "subclass": q.view(Sub),
    }
    assert not variants["misaligned"].flags.aligned
    calls = {
        "fk_frames": lambda x: puma.fk_frames(x),
        "jacobian": lambda x: puma.jacobian(x),
        "mass_matrix": lambda x: puma.mass_matrix(x),
        "inverse_dynamics": lambda x: puma.inverse_dynamics(x, x, x),
        "forward_dynamics": lambda x: puma.forward_dynamics(x, x, x),
    }
    for cname, call in calls.items():
        ref = call(q)
        for name, v in variants.items():
            want = call(np.array(v, dtype=float)) if name == "float32" else ref
            assert np.array_equal(call(v), want), (cname, name)
    # non-finite values in a single row are still named, whatever the layout
    for bad in (np.array([0, 0, np.nan, 0, 0, 0.0]), np.array([0, 0, 0, np.inf, 0, 0.0]).astype(">f8")):
        with pytest.raises(dv.NonFiniteError, match=r"q\[\d\] is not finite"):
            puma.inverse_dynamics(bad, np.zeros(6), np.zeros(6))
        with pytest.raises(dv.NonFiniteError):
            puma.mass_matrix(bad)


def test_empty_batches_give_empty_results_of_the_right_shape(puma):
    assert puma.fk(np.zeros((0, 6))).shape == (0, 4, 4)
    assert puma.fk(np.zeros((0, 6)), frame="link3").shape == (0, 4, 4)
    all_frames = puma.fk_all(np.zeros((0, 6)))
    assert set(all_frames) == set(puma.frame_names)
    assert all(v.shape == (0, 4, 4) for v in all_frames.values())
    assert puma.fk([]).shape if puma.dof == 0 else True


# ---------------------------------------------------------------------------------------------
# Numerics: no NaN or infinity leaves silently
# ---------------------------------------------------------------------------------------------
def test_overflowing_prismatic_chain_is_a_numerical_error():
    r = dv.Robot.from_dh([dv.DHLink(joint="prismatic"), dv.DHLink(joint="prismatic")])
    with pytest.raises(dv.NumericalError) as info:
        r.fk([1e308, 1e308])
    assert "forward kinematics" in str(info.value) and "overflowed" in str(info.value)
    with pytest.raises(dv.NumericalError) as info:
        r.fk([[0, 0], [1e308, 1e308]])
    assert "row 1" in str(info.value)
    # all frames at once (the translation-only check of fk_frames), single, batched, and out=
    for call in (lambda q: r.fk_frames(q), lambda q: r.fk_all(q),
                 lambda q: r.fk_frames(q, out=np.empty((len(r.frame_names), 4, 4)))):
        with pytest.raises(dv.NumericalError) as info:
            call([1e308, 1e308])
        assert "forward kinematics" in str(info.value) and "overflowed" in str(info.value)
    with pytest.raises(dv.NumericalError) as info:
        r.fk_frames([[0, 0], [1e308, 1e308]])
    assert "row 1" in str(info.value)
    # huge but finite translations that do not overflow are not refused
    assert np.isfinite(r.fk_frames([1e307, 1e307])).all()


def test_huge_revolute_angles_stay_finite(puma):
    t = puma.fk([1e300, -1e300, 1e200, 1e100, 1e50, 1e20])
    assert np.all(np.isfinite(t))
    assert np.allclose(t[:3, :3] @ t[:3, :3].T, np.eye(3), atol=1e-9)


# ---------------------------------------------------------------------------------------------
# Exceptions themselves: importable, picklable (multiprocessing), in one tree
# ---------------------------------------------------------------------------------------------
ALL_ERRORS = [
    dv.DimensionError, dv.NonFiniteError, dv.DTypeError, dv.UrdfError, dv.UnsupportedJointError,
    dv.DHTableError, dv.InvalidParameterError, dv.NotPositiveDefiniteError, dv.NotConvergedError,
    dv.NumericalError, dv.UnknownNameError, dv.DenavitIOError,
]


@pytest.mark.parametrize("exc", ALL_ERRORS, ids=[e.__name__ for e in ALL_ERRORS])
def test_exceptions_form_one_picklable_tree(exc):
    assert issubclass(exc, dv.DenavitError) and issubclass(dv.DenavitError, ValueError)
    assert exc.__module__ == "denavit" and getattr(dv, exc.__name__) is exc
    e = pickle.loads(pickle.dumps(exc("message")))
    assert type(e) is exc and str(e) in ("message", "'message'")
    # unpicklers that rebuild with cls.__new__(cls, *args) (tblib, which dask.distributed
    # installs to send worker errors back) must work too: multiple bases must not break __new__
    e = exc.__new__(exc, "message")
    e.__init__("message")
    assert type(e) is exc and str(e) in ("message", "'message'")


# ---------------------------------------------------------------------------------------------
# Nothing a Python caller does can take the interpreter down
# ---------------------------------------------------------------------------------------------
NASTY = textwrap.dedent(
    r"""
    import numpy as np, denavit as dv
    r = dv.models.puma560()
    calls = [
        lambda: r.fk(np.broadcast_to(np.zeros(6), (10**12, 6))),
        lambda: r.fk_all(np.broadcast_to(np.zeros(6), (10**10, 6))),
        lambda: dv.Robot.from_urdf_string('<robot name="a"><link name="b">' + '<visual>' * 200000 + '</visual>' * 200000 + '</link></robot>'),
        lambda: dv.Robot.from_urdf_string('<robot name="a">' + '<link name="b"><!--' * 10000),
        lambda: dv.Robot.from_urdf_string('\x00\xff' * 1000),
        lambda: dv.Robot.from_urdf_string(''),
        lambda: dv.Robot.from_dh([dv.DHLink(joint="prismatic")] * 2).fk([1e308, 1e308]),
        lambda: r.fk(np.lib.stride_tricks.as_strided(np.zeros(6), shape=(3, 6), strides=(0, 8))),
        lambda: r.fk(np.zeros((2**20, 6))[::2**19]),
    ]
    for c in calls:
        try:
            c()
        except (dv.DenavitError, MemoryError):
            pass
    print("survived")
    """
)


def test_nasty_calls_never_crash_the_interpreter():
    out = subprocess.run([sys.executable, "-c", NASTY], capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, out.stderr[-2000:]
    assert "survived" in out.stdout
    assert "panicked" not in out.stderr
