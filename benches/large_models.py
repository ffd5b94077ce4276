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
import time

import denavit as dv


def chain_urdf(n: int) -> str:
    parts = ['<robot name="chain">', '<link name="l0"/>']
    for i in range(1, n + 1):
        parts.append(f'<link name="l{i}"><inertial><mass value="1"/><inertia ixx="0.1" iyy="0.1" izz="0.1" '
                     f'ixy="0" ixz="0" iyz="0"/></inertial></link>')
        parts.append(f'<joint name="j{i}" type="revolute"><parent link="l{i - 1}"/><child link="l{i}"/>'
                     f'<origin xyz="0 0 0.01"/><axis xyz="0 0 1"/>'
                     f'<limit lower="-1" upper="1" effort="1" velocity="1"/></joint>')
    parts.append("</robot>")
    return "".join(parts)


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
