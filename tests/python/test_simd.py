"""Batched ``inverse_dynamics`` and ``fk`` run several configurations per vector (the lane
kernels of ``algorithm::simd``, issue 18): every batched row equals the single call on that row
(to 1e-14 relative; the single call is the scalar kernel), for ragged N, broadcast inputs,
``out=``, every joint kind (URDF robots, a DH robot with motors and friction), and a NaN row or
an overflowing pose gives the same error with the lane path on as with it off
(``DENAVIT_SIMD=0``, read at each call)."""

from __future__ import annotations

import os

import numpy as np
import pytest

import denavit as dv
from conftest import erd_urdf


def _robots():
    yield "puma560(motors)", dv.models.puma560(motors=True)
    yield "ur5", dv.models.by_name("ur5")
    for name in ["panda", "talos", "solo12"]:
        try:
            yield name, dv.Robot.from_urdf(erd_urdf(name))
        except pytest.skip.Exception:
            continue


ROBOTS = dict(_robots())


@pytest.fixture
def simd_off():
    """Run with the lane path off (the one-configuration-per-call batch), then restore."""
    old = os.environ.get("DENAVIT_SIMD")
    os.environ["DENAVIT_SIMD"] = "0"
    yield
    if old is None:
        os.environ.pop("DENAVIT_SIMD", None)
    else:
        os.environ["DENAVIT_SIMD"] = old


def _close(got, want):
    scale = max(1.0, float(np.abs(want).max()))
    assert np.abs(got - want).max() <= 1e-14 * scale


@pytest.mark.parametrize("name", list(ROBOTS))
@pytest.mark.parametrize("n", [1, 3, 5, 17, 300])
def test_batched_rows_equal_single_calls(name, n):
    r = ROBOTS[name]
    rng = np.random.default_rng(n)
    Q, V, A = (rng.uniform(-s, s, (n, r.dof)) for s in (3.0, 2.0, 5.0))
    tau = r.inverse_dynamics(Q, V, A)
    assert tau.shape == (n, r.dof)
    _close(tau, np.array([r.inverse_dynamics(Q[k], V[k], A[k]) for k in range(n)]))
    T = r.fk(Q)
    assert T.shape == (n, 4, 4)
    _close(T, np.array([r.fk(Q[k]) for k in range(n)]))
    f = r.frame_names[len(r.frame_names) // 2]
    _close(r.fk(Q, frame=f), np.array([r.fk(Q[k], frame=f) for k in range(n)]))
    # broadcast: one shared v and a
    tb = r.inverse_dynamics(Q, V[0], A[0])
    _close(tb, np.array([r.inverse_dynamics(Q[k], V[0], A[0]) for k in range(n)]))
    # out= is written and returned
    out = np.empty((n, r.dof))
    assert r.inverse_dynamics(Q, V, A, out=out) is out
    _close(out, tau)
    out4 = np.empty((n, 4, 4))
    assert r.fk(Q, out=out4) is out4
    _close(out4, T)


def test_lane_path_on_and_off_agree(simd_off):
    r = ROBOTS["puma560(motors)"]
    rng = np.random.default_rng(3)
    Q, V, A = (rng.uniform(-2, 2, (37, r.dof)) for _ in range(3))
    scalar = r.inverse_dynamics(Q, V, A), r.fk(Q)
    del os.environ["DENAVIT_SIMD"]
    lanes = r.inverse_dynamics(Q, V, A), r.fk(Q)
    for a, b in zip(lanes, scalar):
        _close(a, b)


def _err(f):
    with pytest.raises(ValueError) as e:
        f()
    return type(e.value), str(e.value)


def test_failing_rows_give_the_same_error_with_lanes_on_and_off(simd_off):
    r = ROBOTS["puma560(motors)"]
    Q = np.full((11, r.dof), 0.3)
    Q[6, 2] = np.nan
    V = np.zeros((11, r.dof))
    off = [_err(lambda: r.inverse_dynamics(Q, V, V)), _err(lambda: r.fk(Q))]
    del os.environ["DENAVIT_SIMD"]
    on = [_err(lambda: r.inverse_dynamics(Q, V, V)), _err(lambda: r.fk(Q))]
    assert on == off
    # a finite q whose pose overflows (two prismatic joints at 1e308)
    b = dv.Robot.from_dh([dv.DHLink(joint="prismatic"), dv.DHLink(joint="prismatic")])
    Qb = np.full((9, b.dof), 0.2)
    Qb[5] = 1e308
    os.environ["DENAVIT_SIMD"] = "0"
    off = _err(lambda: b.fk(Qb))
    del os.environ["DENAVIT_SIMD"]
    assert _err(lambda: b.fk(Qb)) == off
    assert "row 5" in off[1]
