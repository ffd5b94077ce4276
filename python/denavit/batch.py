"""Very large batches: chunked calls with progress, and Dask arrays over a cluster.

Every batched `Robot` method (``fk``, ``jacobian``, ``manipulability``, ``inverse_dynamics``,
``mass_matrix``, ``forward_dynamics``, ``gravity_torques``, ...) already takes ``(N, dof)`` rows,
releases the GIL and splits the rows over all cores. This module adds two things on top:

- :func:`map_chunked` runs such a method over ``N`` rows in chunks, writing into one
  preallocated output and reporting progress (a callback ``progress(done, total)``, or
  ``progress=True`` for a bar on stderr) between chunks. Memory stays at the inputs, the output
  and the per-thread workspaces: nothing per chunk is kept.
- :func:`map_blocks` maps such a method over Dask arrays (``dask.array``), one batched call per
  block, so the same code runs on a ``dask.distributed`` cluster of many machines. The robot
  travels to the workers by pickle (it round-trips exactly).

>>> import numpy as np, denavit as dv
>>> from denavit.batch import map_chunked
>>> robot = dv.Robot.builtin("ur5")
>>> q = np.zeros((1000, 6))
>>> map_chunked(robot, "gravity_torques", q, chunk=250).shape
(1000, 6)
"""

from __future__ import annotations

import sys
from typing import Any, Callable, Optional, Union

import numpy as np

__all__ = ["ProgressBar", "progress_callback", "sampling_limits", "map_chunked", "map_blocks", "item_shape"]

Progress = Union[bool, None, Callable[[int, int], Any]]


class ProgressBar:
    """A one-line text progress bar on stderr, callable as ``bar(done, total)``: the
    ``progress`` callback of the core's long calls (``Robot.manipulability_scan``, batched
    ``Robot.ik``, :func:`map_chunked`) and of the CLI."""

    def __init__(self, label: str = "", enabled: bool = True, width: int = 40, stream=None):
        self.label, self.enabled, self.width = label, enabled, width
        self.stream = stream

    def __call__(self, done: int, total: int) -> None:
        if not self.enabled:
            return
        out = self.stream if self.stream is not None else sys.stderr
        k = int(self.width * done / max(total, 1))
        out.write(f"\r{self.label} [{'#' * k}{'.' * (self.width - k)}] {done}/{total}")
        if done >= total:
            out.write("\n")
        out.flush()


def progress_callback(progress: Progress, label: str) -> Optional[Callable[[int, int], Any]]:
    """The callback for a ``progress`` argument: None/False -> None, True -> a
    :class:`ProgressBar` labelled ``label``, a callable -> itself (anything else: TypeError)."""
    if progress is True:
        return ProgressBar(label)
    if progress is None or progress is False:
        return None
    if not callable(progress):
        raise TypeError(f"progress: expected a callable (done, total), True or None, got {type(progress).__name__}")
    return progress


def sampling_limits(robot) -> tuple[np.ndarray, np.ndarray]:
    """Lower and upper bounds for sampling configurations uniformly: the joint limits where
    finite, else +-pi (revolute) or +-1 m (prismatic)."""
    lo = np.array(robot.lower_limits, dtype=float)
    hi = np.array(robot.upper_limits, dtype=float)
    span = np.where(np.array([t == "prismatic" for t in robot.joint_types]), 1.0, np.pi)
    bad = ~np.isfinite(lo) | ~np.isfinite(hi) | (hi <= lo)
    lo[bad], hi[bad] = -span[bad], span[bad]
    return lo, hi


def _method(robot, method: str):
    f = getattr(robot, method, None)
    if f is None or not callable(f):
        raise ValueError(f"method: Robot has no batched method '{method}'")
    return f


def item_shape(robot, method: str, *args, **kwargs) -> tuple:
    """The shape of one row's result of ``robot.<method>``, from one call on the first rows of
    ``args`` (each an ``(N, k)`` array-like with N >= 1)."""
    f = _method(robot, method)
    sample = [np.asarray(a[:1], dtype=float) for a in args]
    return tuple(np.shape(f(*sample, **kwargs))[1:])


def map_chunked(robot, method: str, *arrays, chunk: int = 65536, progress: Progress = None, **kwargs) -> np.ndarray:
    """``robot.<method>(*arrays, **kwargs)`` over ``N`` rows, ``chunk`` rows per call, with
    progress after each chunk. ``arrays`` are ``(N, k)`` array-likes with the same N (q; q and v;
    q, v and a; ...). Returns the same array the single batched call would (bit for bit: every
    row is computed independently). ``progress``: a callable ``progress(done, total)`` called
    with the number of rows done (0 first, N last), ``True`` for a bar on stderr, or None. An
    exception raised by the callback stops the work and propagates."""
    from . import DimensionError

    if not arrays:
        raise DimensionError("map_chunked: give at least one (N, k) input (q)")
    if not isinstance(chunk, (int, np.integer)) or chunk < 1:
        raise DimensionError(f"chunk: expected a positive number of rows, got {chunk!r}")
    arrays = tuple(np.asarray(a) for a in arrays)
    n = arrays[0].shape[0] if arrays[0].ndim >= 1 else 0
    for k, a in enumerate(arrays):
        if a.ndim != 2 or a.shape[0] != n:
            raise DimensionError(f"input {k}: expected shape (N, k) with N = {n}, got {a.shape}")
    f = _method(robot, method)
    cb = progress_callback(progress, method)
    if cb is not None:
        cb(0, n)
    if n == 0:
        return np.asarray(f(*arrays, **kwargs))
    out = None
    for s in range(0, n, chunk):
        e = min(n, s + chunk)
        r = _global_rows(lambda: np.asarray(f(*(a[s:e] for a in arrays), **kwargs)), s)
        if out is None:
            out = np.empty((n,) + r.shape[1:], dtype=r.dtype)
        out[s:e] = r
        if cb is not None:
            cb(e, n)
    return out


def _global_rows(call, offset: int):
    """``call()``, with the row indices in a denavit error's message shifted by ``offset`` (the
    first row of the chunk or block), so the message names the row of the whole input."""
    import re

    from . import DenavitError

    try:
        return call()
    except DenavitError as e:
        if offset == 0 or not e.args or not isinstance(e.args[0], str):
            raise
        msg = re.sub(r"\brow (\d+)", lambda m: f"row {int(m.group(1)) + offset}", e.args[0])
        try:
            shifted = type(e)(msg)
        except Exception:  # an exception type that cannot be rebuilt from a message
            raise e from None
        raise shifted.with_traceback(e.__traceback__) from None


def _block(*blocks, robot, method, item, kwargs, block_info=None):
    f = getattr(robot, method)
    n = blocks[0].shape[0]
    if n == 0:
        return np.zeros((0,) + tuple(item))
    offset = 0
    if block_info and 0 in block_info:
        offset = int(block_info[0]["array-location"][0][0])
    args = [np.ascontiguousarray(b, dtype=np.float64) for b in blocks]
    return _global_rows(lambda: np.asarray(f(*args, **kwargs)), offset)


def map_blocks(robot, method: str, q, *more, **kwargs):
    """A Dask array of ``robot.<method>(q, *more, **kwargs)``: one batched denavit call per
    block of rows. ``q`` and ``more`` are Dask arrays (or array-likes, converted with ``q``'s row
    chunks) of shape ``(N, k)``, chunked along rows only (the column axis is rechunked to one
    block). The result has shape ``(N, *item)`` with ``item`` the shape of one row's result, found
    by one local call on the first row. Compute it with any Dask scheduler, e.g. a
    ``dask.distributed.Client``."""
    import dask.array as da

    from . import DimensionError

    q = da.asarray(q)
    if q.ndim != 2:
        raise DimensionError(f"q: expected a (N, dof) array, got {q.ndim} dimensions")
    q = q.rechunk({1: -1})
    arrays = [q]
    for k, a in enumerate(more):
        a = da.asarray(a)
        if a.ndim != 2 or a.shape[0] != q.shape[0]:
            raise DimensionError(f"input {k + 1}: expected shape ({q.shape[0]}, k), got {a.shape}")
        arrays.append(a.rechunk((q.chunks[0], -1)))
    if q.shape[0] == 0:
        raise DimensionError("q: an empty Dask array has no row to infer the result shape from")
    first = [np.asarray(a[:1].compute(), dtype=float) for a in arrays]
    item = item_shape(robot, method, *first, **kwargs)
    chunks = (q.chunks[0],) + tuple((s,) for s in item)
    extra: dict = {}
    if len(item) == 0:
        extra["drop_axis"] = 1
    elif len(item) > 1:
        extra["new_axis"] = list(range(2, 1 + len(item)))
    return da.map_blocks(
        _block, *arrays, robot=robot, method=method, item=item, kwargs=kwargs, dtype=float, chunks=chunks, **extra
    )
