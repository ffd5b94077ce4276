#!/usr/bin/env python3
"""Benchmark: building very large models (issue #19: "no quadratic paths in loading").

Times `Robot.from_urdf_string` on a URDF chain of n links (the one test_reliability2.py uses)
and `Robot.from_dh` on n DH links, for two sizes, `--rounds` times alternated; reports the best
time of each (other processes on a shared machine only ever add time) and the ratio big/small,
which is big/small = 5 for linear work with the default sizes (25 for quadratic work).

    python benches/large_models.py                  # 20,000 and 100,000 links
    python benches/large_models.py --sizes 5000 20000 --rounds 5
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import denavit as dv

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests" / "python"))
from large_urdf import chain_urdf  # noqa: E402  (the generator the reliability test uses)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", type=int, nargs=2, default=[20_000, 100_000], metavar=("SMALL", "BIG"))
    ap.add_argument("--rounds", type=int, default=3)
    args = ap.parse_args()
    inputs = {n: (chain_urdf(n), [dv.DHLink(a=0.01, alpha=0.3, joint="revolute") for _ in range(n)])
              for n in args.sizes}
    best: dict[tuple[str, int], float] = {}
    for _ in range(args.rounds):
        for n, (xml, links) in inputs.items():
            for what, build in (("from_urdf_string", lambda: dv.Robot.from_urdf_string(xml)),
                                ("from_dh", lambda: dv.Robot.from_dh(links))):
                t0 = time.perf_counter()
                r = build()
                t = time.perf_counter() - t0
                assert r.dof == n
                best[what, n] = min(best.get((what, n), float("inf")), t)
    small, big = args.sizes
    print(f"| builder | {small} links (s) | {big} links (s) | ratio (linear: {big / small:g}) |")
    print("|---|---|---|---|")
    for what in ("from_urdf_string", "from_dh"):
        a, b = best[what, small], best[what, big]
        print(f"| {what} | {a:.3f} | {b:.3f} | {b / a:.2f} |")
    print(f"\nURDF text: {len(inputs[big][0]) / 1e6:.1f} MB for {big} links")


if __name__ == "__main__":
    main()
