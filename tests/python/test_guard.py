"""No Rust panic reaches Python (issue 8): every callable of ``denavit._core`` runs inside
``guard``, which turns a panic into ``DenavitError`` instead of ``pyo3_runtime.PanicException``
(a ``BaseException``, which ``except Exception`` would not catch).

Two checks over every function, method, property, constructor and dunder the compiled module
defines (enumerated, so a new entry point is covered without editing this file):

- coverage: with a panic injected into the next ``guard`` (``_core._panic_next_guard()``), a call
  must raise ``DenavitError("internal error ...")``; a call that does not enter ``guard`` first
  returns normally or fails otherwise. (``tests/python_guard.rs`` checks the same in the source.)
- garbage: each argument replaced in turn by None, a string, NaN, an empty or wrongly shaped
  array, a complex number, a negative or huge number, ...; whatever happens must be an ordinary
  ``Exception`` (ValueError / TypeError / KeyError / OSError / MemoryError), never a panic.
"""

from __future__ import annotations

import inspect
import warnings

import numpy as np
import pytest

import denavit as dv
from denavit import _core

#: Fields pyo3 reads itself (``#[pyo3(get)]``): no code of ours runs, nothing to guard.
GENERATED_GETTERS = {("IkSolutions", "solver"), ("IkSolutions", "free"), ("IkSolutions", "detail"),
                     ("IkSolutions", "status")} | {("IkFree", f) for f in ("kind", "joints", "direction", "combination",
                                                                              "value", "text")} | {
    ("SingularityReport", f) for f in ("rank", "tol", "is_singular", "manipulability", "condition_number", "frame",
                                       "generic_rank", "characteristic_length")}


def _robot():
    return dv.models.by_name("puma560")


def _instances():
    """One instance of every ``_core`` class (built before any panic is armed)."""
    robot = _robot()
    q = np.full(robot.dof, 0.3)
    arm = _core.PlanarElbow("direct")
    traj = _core.JointTrajectory.cubic([0.0, 0.0], [1.0, 1.0], 0.0, 1.0)
    return {
        "Robot": robot,
        "DHLink": _core.DHLink(a=0.1),
        "SingularityReport": robot.singularity(q),
        "SingularityCause": robot.singularity([0.3, 0.3, 0.3, 0.3, 0.0, 0.3]).causes[0],
        "PlanarElbow": arm,
        "Coupling": arm.coupling(samples=4),
        "JointTrajectory": traj,
        "SimulationResult": _core.simulate(arm, [0.0, 0.0], [0.0, 0.0], 0.01, method="rk4", dt=0.005),
        "IkResult": robot.ik(robot.fk(q), restarts=0),
        "IkSolutions": robot.ik_all(robot.fk(q)),
        "Identification": _identification(robot),
        "IkFree": robot.ik_all(robot.fk(np.array([0.3, 0.3, 0.3, 0.3, 0.0, 0.3]))).free,
    }


def _identification(robot):
    rows = np.random.default_rng(0).uniform(-1, 1, (3, 4, robot.dof))
    return robot.identify(*rows, robot.inverse_dynamics(*rows[:3]))


#: A value of the right Python type for each parameter name (what the parameter is for does
#: not matter while a panic is armed: only pyo3's argument extraction runs before ``guard``).
def _arg(cls: str, name: str, robot, arm):
    dof = 2 if cls in ("PlanarElbow", "JointTrajectory") else robot.dof
    if name in ("q", "v", "a", "tau", "qdot", "q0", "q1", "v0", "v1", "a0", "a1", "theta", "theta_dot",
                "theta_ddot", "t"):
        return np.zeros(dof)
    table = {
        "target": np.eye(4), "joints": [0], "data": robot.to_bytes(), "path": "nonexistent.urdf",
        "xml": robot.to_urdf(), "name": "puma560", "links": [_core.DHLink(a=0.1)], "drive": "direct",
        "dof": 2, "samples": 4, "system": arm, "mass_matrix": [np.eye(2)], "christoffel": [np.zeros((2, 2, 2))],
        "gravity": [np.zeros(2)], "gravity_jacobian": [np.zeros((2, 2))], "armed": False,
    }
    return table.get(name, 0.5)


def _callables():
    """(id, owner class name or None, attribute name, kind) for everything ``_core`` defines."""
    out = []
    for cname, obj in sorted(vars(_core).items()):
        if isinstance(obj, type):
            if issubclass(obj, BaseException):
                continue
            for name, attr in sorted(vars(obj).items()):
                if name in ("__doc__", "__module__") or not hasattr(attr, "__get__") and not callable(attr):
                    continue
                kind = type(attr).__name__
                if kind == "member_descriptor" or (cname, name) in GENERATED_GETTERS:
                    continue  # pyo3-generated field access
                out.append((f"{cname}.{name}", cname, name, kind))
        elif callable(obj) and type(obj).__name__ == "builtin_function_or_method":
            if cname != "_panic_next_guard":
                out.append((cname, None, cname, "function"))
    return out


CALLABLES = _callables()


@pytest.fixture(scope="module")
def objs():
    return _instances()


def _call(objs, cls, name, kind, args=None):
    """Make the call; ``args`` maps parameter names to values (defaults from ``_arg``)."""
    robot, arm = objs["Robot"], objs["PlanarElbow"]
    if cls is None:
        f, owner = getattr(_core, name), None
    else:
        owner = objs[cls]
        if kind == "getset_descriptor":
            return getattr(owner, name)
        if name == "__new__":
            return {"DHLink": lambda: _core.DHLink(a=0.1), "PlanarElbow": lambda: _core.PlanarElbow("direct")}[cls]()
        if name == "__repr__":
            return repr(owner)
        if name == "__str__":
            return str(owner)
        if name == "__len__":
            return len(owner)
        f = getattr(owner, name)
    sig = inspect.signature(f)
    kwargs = {}
    for p in sig.parameters.values():
        if p.kind in (p.VAR_KEYWORD, p.VAR_POSITIONAL):
            continue
        if args is not None and p.name in args:
            kwargs[p.name] = args[p.name]
        elif p.default is p.empty:
            kwargs[p.name] = _arg(cls or "", p.name, robot, arm)
    return f(**kwargs)


def test_enumeration_finds_the_whole_api():
    names = {c[0] for c in CALLABLES}
    assert len(CALLABLES) > 150
    for expected in ("Robot.ik", "Robot.fk", "Robot.mass_matrix", "Robot.dof", "Robot.__repr__", "DHLink.__new__",
                     "SingularityReport.kind", "Coupling.to_dict", "simulate", "model_ur5", "_robot_from_bytes",
                     "IkResult.__repr__", "IkSolutions.__len__", "SimulationResult.__len__"):
        assert expected in names


def test_the_panic_hook_is_caught_as_denavit_error():
    _core._panic_next_guard()
    with pytest.raises(dv.DenavitError, match="internal error.*_panic_next_guard"):
        _core.model_ur5()
    _core.model_ur5()  # one-shot: the next call is normal


@pytest.mark.parametrize("cid,cls,name,kind", CALLABLES, ids=[c[0] for c in CALLABLES])
def test_every_entry_point_runs_inside_guard(objs, cid, cls, name, kind):
    _core._panic_next_guard()
    try:
        with pytest.raises(dv.DenavitError, match="internal error"):
            _call(objs, cls, name, kind)
    finally:
        # an entry point outside guard leaves the panic armed: disarm it (that raises it here)
        try:
            _core._panic_next_guard(False)
        except dv.DenavitError:
            pytest.fail(f"{cid} does not run inside guard")


GARBAGE = [None, "x", float("nan"), float("inf"), -1, 10**12, 1e300, 1j, [], [[]], np.zeros(0), np.zeros((0, 3)),
           np.zeros((2, 2, 2, 2)), np.array(["a"]), np.array([object()]), {"a": 1}, object()]


def _is_panic(e: BaseException) -> bool:
    return type(e).__name__ == "PanicException" or not isinstance(e, Exception)


@pytest.mark.parametrize("cid,cls,name,kind", CALLABLES, ids=[c[0] for c in CALLABLES])
def test_garbage_arguments_never_panic(objs, cid, cls, name, kind, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)  # a garbage path such as "x" is a file name to write
    if kind == "getset_descriptor" or name in ("__repr__", "__str__", "__len__", "__new__"):
        params = []
    else:
        f = getattr(_core, name) if cls is None else getattr(objs[cls], name)
        params = [p.name for p in inspect.signature(f).parameters.values() if p.kind not in (p.VAR_KEYWORD, p.VAR_POSITIONAL)]
    cases = [{}] + [{p: g} for p in params for g in GARBAGE]
    for args in cases:
        t1 = args.get("t1")
        if name == "simulate" and isinstance(t1, (int, float)) and abs(t1) > 1e6:
            continue  # a valid, very long simulation: not garbage
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                _call(objs, cls, name, kind, args)
        except BaseException as e:  # noqa: B036 - the point is to see what escapes
            assert not _is_panic(e), f"{cid}({args}) raised {type(e).__module__}.{type(e).__name__}: {e}"
            if isinstance(e, OverflowError):  # only where issue 19's integer fix has not reached
                assert any((cls, name, p) in INT_KNOWN_OVERFLOW for p in args), f"{cid}({args}) raised OverflowError: {e}"
            assert isinstance(e, (ValueError, TypeError, KeyError, OSError, MemoryError, OverflowError)), (
                f"{cid}({args}) raised {type(e).__name__}: {e}")


# --- integers out of range (issue 19) -------------------------------------------------------------
# Every integer parameter (found by its int default) given -1 and 10**30, and the integer options
# and integer lists found by name: an out-of-range integer is a DenavitError (a ValueError) that
# names the parameter, never pyo3's OverflowError.

def _int_parameters():
    out = []
    for cname, obj in sorted(vars(_core).items()):
        if isinstance(obj, type) and issubclass(obj, BaseException):
            continue
        items = sorted(vars(obj).items()) if isinstance(obj, type) else [(cname, obj)]
        for name, attr in items:
            if not callable(attr) and not isinstance(attr, (staticmethod, classmethod)):
                continue
            try:
                sig = inspect.signature(getattr(obj, name) if isinstance(obj, type) else attr)
            except (TypeError, ValueError):
                continue
            for p in sig.parameters.values():
                if type(p.default) is int:
                    out.append((cname if isinstance(obj, type) else None, name, p.name))
    return out


#: Integer parameters that still raise pyo3's OverflowError (none: every binding takes
#: `args::Int`); strict xfail, so an entry added here must really fail.
INT_KNOWN_OVERFLOW: set = set()

INT_PARAMETERS = _int_parameters()


def _int_case(objs, cls, name, param, value):
    if cls == "Robot" and name == "ik":
        robot = objs["Robot"]
        return lambda: robot.ik(robot.fk(np.full(robot.dof, 0.3)), **{param: value})
    return lambda: _call(objs, cls, name, "method", {param: value})


def _assert_out_of_range(call, param, value):
    try:
        call()
    except BaseException as e:  # noqa: B036 - the point is to see what escapes
        assert not isinstance(e, OverflowError), f"{param}={value}: OverflowError: {e}"
        assert isinstance(e, dv.DenavitError), f"{param}={value}: {type(e).__name__}: {e}"
        assert param.split("[")[0] in str(e), f"{param}={value}: the message does not name it: {e}"
        # DHLink.from_toolbox (python/denavit/interop.py) lists the accepted values instead
        assert "range" in str(e) or "0 is revolute, 1 prismatic" in str(e), f"{param}={value}: no range given: {e}"
    else:
        assert value == -1, f"{param}={value} was accepted"


@pytest.mark.parametrize(
    "cls,name,param",
    [pytest.param(*c, marks=pytest.mark.xfail(strict=True, reason="owned elsewhere; OverflowError"))
     if c in INT_KNOWN_OVERFLOW else c for c in INT_PARAMETERS]
    + [("Robot", "ik", p) for p in ("restarts", "seed", "max_iterations")],
    ids=[f"{c[0]}.{c[1]}.{c[2]}" for c in INT_PARAMETERS] + [f"Robot.ik.{p}" for p in ("restarts", "seed", "max_iterations")])
@pytest.mark.parametrize("value", [-1, 10**30])
def test_integers_out_of_range_are_value_errors(objs, cls, name, param, value, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    _assert_out_of_range(_int_case(objs, cls, name, param, value), param, value)


def test_integer_parameters_are_found():
    found = {(c, n, p) for c, n, p in INT_PARAMETERS}
    assert {("Robot", "find_singularity", "max_iterations"), ("Robot", "manipulability_scan", "grid")} <= found


@pytest.mark.parametrize("value", [-1, 10**30, -(10**30)])
def test_integer_lists_out_of_range_are_value_errors(objs, value):
    robot = objs["Robot"]
    q = np.full(robot.dof, 0.3)
    with pytest.raises(dv.DenavitError, match="joints.*range"):
        robot.manipulability_scan(q, [value], grid=3)
    parts = robot.to_parts()
    parts["parents"] = [value] + list(parts["parents"][1:])
    if value == -1:
        dv.Robot.from_parts(**parts)  # -1: the world, valid
    else:
        with pytest.raises(dv.DenavitError, match=r"parents\[0\].*range"):
            dv.Robot.from_parts(**parts)
