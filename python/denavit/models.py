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


def puma560(motors: bool = False) -> Robot:
    """Puma 560, standard DH (Corke) with Armstrong-Khatib-Burdick inertial parameters.

    ``motors=False`` (default): the rigid links only. ``motors=True``: with the motor inertias
    ``Jm``, gear ratios ``G``, viscous ``B`` and Coulomb ``Tc`` friction of the Robotics
    Toolbox's ``mdl_puma560`` / ``models.DH.Puma560`` (Corke and Armstrong-Helouvry, ICRA 1994),
    on the joints as ``armature = Jm G^2``, ``viscous_friction = B G^2``,
    ``coulomb_friction = |G| (Tc+, Tc-)``.
    """
    return _core.model_puma560(motors)


def stanford() -> Robot:
    """The Stanford arm (Corke's mdl_stanford; dynamics from Paul 1981)."""
    return _core.model_stanford()


def ur5() -> Robot:
    """Universal Robots UR5: UR's published DH, masses and centres of mass; cylinder inertias."""
    return _core.model_ur5()


def planar_2r(l1: float = 1.0, l2: float = 1.0, m1: float = 1.0, m2: float = 1.0) -> Robot:
    """A planar elbow arm of two uniform rods in the x-y plane; gravity along -y."""
    return _core.model_planar_2r(l1, l2, m1, m2)


def planar_elbow(drive: str = "direct", m=None, l=None, lc=None, I=None, g: float = 9.81) -> _core.PlanarElbow:
    """The planar elbow arm of the notes (sections 7, 8) in a vertical plane (x horizontal, y up,
    gravity ``g`` along -y), as a Lagrangian system with two coordinates:

    * ``"direct"``: motor 2 at the elbow; ``q1`` absolute, ``q2`` relative to link 1. Two links.
    * ``"remote"``: motor 2 at the base drives link 2 (chain/belt); ``q1``, ``q2`` absolute.
    * ``"parallelogram"``: the five-bar linkage of Spong's *Robot Modeling and Control*: link 1
      (upper arm) and link 2 (crank) both turn about the base by the absolute angles ``q1``,
      ``q2``; link 3 (coupler, length ``l3 = l1``) stays parallel to link 1, link 4 (forearm,
      pivoting at the elbow, its tool side pointing along ``q2 + pi``) parallel to link 2.
      Decoupled exactly when ``m3 l2 lc3 = m4 l1 lc4``.

    Per link (length 2, or 4 for the parallelogram): masses ``m`` (kg), lengths ``l`` (m),
    centre-of-mass distances ``lc`` from the link's proximal joint (m; ``lc4`` from the elbow
    toward the tool, ``lc3`` from the crank end), inertias ``I`` about the centre of mass (kg m^2).
    Give all four or none (``None``: the documented default arm, see ``PlanarElbow``; for
    example direct/remote: ``m = [2, 1]``, ``l = [1, 1]``, uniform rods). Angles from +x,
    counter-clockwise; the derivation of D(q) and V(q) is in the Rust docs
    (``denavit::lagrangian::planar_elbow``)::

        direct: q2 from link 1's line          remote / parallelogram: q2 from +x
              o tool                                  o tool
              |   . (link 1 extended)                 |
              | q2                                    | q2
        elbow o                                 elbow o - - - (+x)
             / q1                                    / q1
        ====o - - -> x                          ====o - - -> x
    """
    return _core.PlanarElbow(drive, m, l, lc, I, g)


def by_name(name: str) -> Robot:
    """A built-in robot by name (one of ``NAMES``), with default parameters."""
    return Robot.builtin(name)


# one function per built-in robot, named as in the Rust table (denavit::models::BUILTINS)
__all__ = ["NAMES", *NAMES, "planar_elbow", "by_name"]


def _default(name: str):
    def build() -> Robot:
        return Robot.builtin(name)

    build.__name__ = build.__qualname__ = name
    build.__doc__ = f"The built-in robot {name!r} with default parameters (``Robot.builtin({name!r})``)."
    return build


# a robot added to the Rust table without a function above (one with parameters) still gets one
for _name in NAMES:
    if not callable(globals().get(_name)):
        globals()[_name] = _default(_name)
del _name
