"""Batches: every call takes (N, dof) and returns (N, ...), in parallel with the GIL released."""
import os
import time

import numpy as np

import denavit as dv

ur5 = dv.models.ur5()
qs = np.random.default_rng(1).uniform(-np.pi, np.pi, size=(int(os.environ.get("DENAVIT_EXAMPLE_N", 100_000)), 6))
for name, f in [("fk", lambda: ur5.fk(qs)), ("jacobian", lambda: ur5.jacobian(qs)),
                ("inverse_dynamics", lambda: ur5.inverse_dynamics(qs, qs, qs)), ("mass_matrix", lambda: ur5.mass_matrix(qs))]:
    t0 = time.perf_counter()
    out = f()
    dt = time.perf_counter() - t0
    print(f"{name:>17}: {out.shape} in {dt * 1e3:.1f} ms ({dt / len(qs) * 1e9:.0f} ns per row)")
