"""`out=` on the array-valued kinematics and dynamics methods: the result lands in the caller's
array (returned, as numpy's `out=`), equal bit for bit to the freshly allocated result, for single
and batched calls; every unusable `out` is refused with an error that names the problem."""

import numpy as np
import pytest

import denavit as dv

CASES = [  # method, number of (dof,) inputs, extra keyword arguments
    ("fk", 1, {}),
    ("fk_frames", 1, {}),
    ("jacobian", 1, {"reference": "local"}),
    ("jacobian_dot", 2, {}),
    ("analytic_jacobian", 1, {}),
    ("inverse_dynamics", 3, {}),
    ("mass_matrix", 1, {}),
    ("forward_dynamics", 3, {}),
    ("nonlinear_effects", 2, {}),
    ("gravity_torques", 1, {}),
    ("coriolis_matrix", 2, {}),
    ("christoffel", 1, {}),
    ("center_of_mass", 1, {}),
]


@pytest.fixture(scope="module")
def puma():
    return dv.models.puma560()


@pytest.mark.parametrize("method,k,kw", CASES, ids=[c[0] for c in CASES])
@pytest.mark.parametrize("batch", [None, 5])
def test_out_receives_the_same_result(puma, method, k, kw, batch):
    rng = np.random.default_rng(7)
    shape = (puma.dof,) if batch is None else (batch, puma.dof)
    args = [rng.uniform(-1.5, 1.5, shape) for _ in range(k)]
    f = getattr(puma, method)
    want = f(*args, **kw)
    out = np.full(want.shape, np.nan)
    got = f(*args, **kw, out=out)
    assert got is out
    assert np.array_equal(out, want)
    # reusing the buffer overwrites it completely
    args2 = [a * 0.5 for a in args]
    f(*args2, **kw, out=out)
    assert np.array_equal(out, f(*args2, **kw))


def test_unusable_out_arrays_are_refused_by_name(puma):
    q = np.linspace(-1, 1, 6)
    Q = np.tile(q, (4, 1))
    ro = np.empty(6)
    ro.flags.writeable = False
    cases = [
        (dict(out=np.empty(5)), dv.DimensionError, r"out: expected shape \(6,\), got \(5,\)"),
        (dict(out=np.empty((1, 6))), dv.DimensionError, r"expected shape \(6,\)"),
        (dict(out=np.empty(6, dtype=np.float32)), dv.DTypeError, "dtype float32"),
        (dict(out=np.empty(6, dtype=">f8")), dv.DTypeError, "native byte order"),
        (dict(out=[0.0] * 6), dv.DTypeError, "got list"),
        (dict(out=np.empty(12)[::2]), dv.DimensionError, "C-contiguous"),
        (dict(out=ro), dv.DimensionError, "read-only"),
    ]
    for kw, exc, msg in cases:
        with pytest.raises(exc, match=msg):
            puma.gravity_torques(q, **kw)
    # sharing memory with an input would make the result depend on the write order
    with pytest.raises(dv.DimensionError, match="shares memory with an input"):
        puma.gravity_torques(Q, out=Q)
    with pytest.raises(dv.DimensionError, match="shares memory with an input"):
        puma.inverse_dynamics(q, Q[1], Q[2], out=Q[1])
    with pytest.raises(dv.DimensionError, match=r"expected shape \(4, 6, 6\)"):
        puma.mass_matrix(Q, out=np.empty((6, 6)))
    # None means "allocate", like omitting it
    assert np.array_equal(puma.gravity_torques(q, out=None), puma.gravity_torques(q))
    # an error leaves no NaN silently: the call raises, the buffer is the caller's to discard
    with pytest.raises(dv.NonFiniteError):
        puma.gravity_torques(np.full(6, np.nan), out=np.empty(6))


def test_out_of_an_empty_batch(puma):
    out = np.empty((0, 6, 6))
    assert puma.jacobian(np.zeros((0, 6)), out=out) is out
