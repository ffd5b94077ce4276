"""Built-in robots. Each function's docstring gives the source of its numbers; the Rust docs
(``denavit::models``) carry the full tables."""

from __future__ import annotations

from . import _core
from ._core import Robot

NAMES = tuple(_core.BUILTIN_NAMES)


def cartesian() -> Robot:
    """The course notes' PPP arm (example 5): x = d3, y = d2, z = d1; limits 0..1 m, 1 kg per carriage."""
    return _core.model_cartesian()


def elbow_spherical_wrist(d1: float = 0.4, a2: float = 0.4, a3: float = 0.35, d6: float = 0.1) -> Robot:
    """The notes' 6-DOF elbow arm with a spherical wrist (example 6), standard DH with
    alpha = [90, 0, 0, -90, 90, 0] deg; ``a2``, ``a3`` are the notes' "d2", "d3" (DH ``a``)."""
    return _core.model_elbow_spherical_wrist(d1, a2, a3, d6)


def puma560() -> Robot:
    """Puma 560, standard DH (Corke) with Armstrong-Khatib-Burdick inertial parameters, no motor inertia."""
    return _core.model_puma560()


def stanford() -> Robot:
    """The Stanford arm (Corke's mdl_stanford; dynamics from Paul 1981)."""
    return _core.model_stanford()


def ur5() -> Robot:
    """Universal Robots UR5: UR's published DH, masses and centres of mass; cylinder inertias."""
    return _core.model_ur5()


def planar_2r(l1: float = 1.0, l2: float = 1.0, m1: float = 1.0, m2: float = 1.0) -> Robot:
    """A planar elbow arm of two uniform rods in the x-y plane; gravity along -y."""
    return _core.model_planar_2r(l1, l2, m1, m2)


def by_name(name: str) -> Robot:
    """A built-in robot by name (one of ``NAMES``), with default parameters."""
    return Robot.builtin(name)


__all__ = ["NAMES", "cartesian", "elbow_spherical_wrist", "puma560", "stanford", "ur5", "planar_2r", "by_name"]
