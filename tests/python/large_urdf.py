"""Large URDF texts for the loading and scaling checks, shared by tests/python/test_errors.py,
tests/python/test_reliability2.py and benches/large_models.py (which puts this folder on
``sys.path``)."""

from __future__ import annotations

from collections.abc import Sequence


def chain_urdf(n: int, *, axes: Sequence[str] = ("0 0 1",), inertia: str = "0.1", limit: str = "1") -> str:
    """A URDF chain of ``n`` revolute joints ``j1..jn``, 1 cm apart along z, between links
    ``l0..ln`` of unit mass and diagonal inertia ``inertia``; joint ``i`` turns about
    ``axes[i % len(axes)]`` within ``[-limit, limit]``."""
    parts = ['<robot name="chain">', '<link name="l0"/>']
    for i in range(1, n + 1):
        parts.append(f'<link name="l{i}"><inertial><mass value="1"/><inertia ixx="{inertia}" iyy="{inertia}" '
                     f'izz="{inertia}" ixy="0" ixz="0" iyz="0"/></inertial></link>')
        parts.append(f'<joint name="j{i}" type="revolute"><parent link="l{i - 1}"/><child link="l{i}"/>'
                     f'<origin xyz="0 0 0.01"/><axis xyz="{axes[i % len(axes)]}"/>'
                     f'<limit lower="-{limit}" upper="{limit}" effort="1" velocity="1"/></joint>')
    parts.append("</robot>")
    return "".join(parts)
