#!/usr/bin/env python3
"""A manipulability (or gravity-torque) map over millions of configurations on a Dask cluster.

Each Dask block is one batched denavit call (GIL released, split over the worker's threads with
one workspace per task), so the cluster scales the same code from a laptop to many machines:

    python examples/dask_map.py                                   # 2,000,000 UR5 configurations
    python examples/dask_map.py --n 20000 --chunk 5000 --workers 1   # small
    python examples/dask_map.py --robot puma560 --quantity torque
    python examples/dask_map.py --scheduler tcp://host:8786       # an existing cluster

`--quantity manipulability` maps Yoshikawa's sqrt(det(J J^T)) of the end-effector Jacobian
(one number per configuration); `--quantity torque` the gravity torques g(q) (dof numbers per
configuration). Configurations are uniform within the joint limits (+-pi, +-1 m where unlimited),
reproducible from `--seed`. The robot travels to the workers by pickle; the per-block function
lives in the installed package (`denavit.batch`), so workers need denavit installed, nothing else.
"""

from __future__ import annotations

import argparse
import sys
import time

import numpy as np


def load_robot(name: str, urdf: str | None = None):
    import denavit

    if urdf:
        return denavit.Robot.from_urdf(urdf)
    return denavit.Robot.builtin(name)


def configurations(robot, n: int, chunk: int, seed: int):
    """A lazy (n, dof) Dask array of uniform configurations inside the limits."""
    import dask.array as da
    from denavit.batch import sampling_limits

    lo, hi = sampling_limits(robot)
    u = da.random.default_rng(seed).random((n, robot.dof), chunks=(chunk, robot.dof))
    return lo + u * (hi - lo)


def compute_map(robot, q, quantity: str):
    """`q` (a Dask array (N, dof)) -> a Dask array (N,) or (N, dof), one batched call per block
    (`denavit.batch.map_blocks`: the workers import denavit, the robot travels by pickle)."""
    from denavit.batch import map_blocks

    return map_blocks(robot, "manipulability" if quantity == "manipulability" else "gravity_torques", q)


def main(argv: list[str] | None = None) -> dict:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--robot", default="ur5", help="a built-in robot name (default ur5)")
    ap.add_argument("--urdf", help="a URDF file instead of a built-in robot")
    ap.add_argument("--quantity", choices=["manipulability", "torque"], default="manipulability")
    ap.add_argument("--n", type=int, default=2_000_000, help="number of configurations")
    ap.add_argument("--chunk", type=int, default=100_000, help="rows per Dask block")
    ap.add_argument("--workers", type=int, default=2, help="local worker processes")
    ap.add_argument("--threads", type=int, default=1, help="threads per local worker")
    ap.add_argument("--scheduler", help="address of an existing scheduler (skips the local cluster)")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--save", help="write the map to this .npy file")
    a = ap.parse_args(argv)

    from dask.distributed import Client, LocalCluster

    robot = load_robot(a.robot, a.urdf)
    cluster = None
    if a.scheduler:
        client = Client(a.scheduler)
    else:
        cluster = LocalCluster(n_workers=a.workers, threads_per_worker=a.threads, processes=True, dashboard_address=None)
        client = Client(cluster)
    try:
        q = configurations(robot, a.n, a.chunk, a.seed)
        t = time.perf_counter()
        result = compute_map(robot, q, a.quantity).compute()
        dt = time.perf_counter() - t
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
    summary = {
        "robot": robot.name,
        "quantity": a.quantity,
        "n": a.n,
        "seconds": dt,
        "rows_per_second": a.n / dt if dt > 0 else float("inf"),
        "min": float(np.min(result)),
        "mean": float(np.mean(result)),
        "max": float(np.max(result)),
    }
    if a.quantity == "manipulability":
        summary["fraction_below_1e-3_of_max"] = float(np.mean(result < 1e-3 * result.max()))
    if a.save:
        np.save(a.save, result)
    for k, v in summary.items():
        print(f"{k}: {v}")
    summary["result"] = result
    return summary


if __name__ == "__main__":
    main(sys.argv[1:])
