"""Type stubs for the compiled core ``denavit._core``.

Shapes: ``dof`` = number of joints; functions taking ``q`` accept ``(dof,)`` or ``(N, dof)``
(any array-like convertible to float64) and return an extra leading ``N`` axis when batched.
"""

from os import PathLike
from typing import Any, Callable, Iterable, Optional, Sequence, Union, final

import numpy as np
import numpy.typing as npt

ArrayLike = npt.ArrayLike
FloatArray = npt.NDArray[np.float64]


__version__: str
BUILTIN_NAMES: list[str]
#: Default relative rank tolerance of ``Robot.singularity``: sigma <= 1e-8 * sigma_max is zero.
#: Near a simple singularity sigma_min grows linearly with the distance, so this flags
#: configurations within ~1e-8 rad of the singular set; it is far above double-precision
#: round-off (~1e-15), so exactly singular poses (sin(pi) = 1.2e-16) are always caught.
DEFAULT_RELATIVE_TOL: float

class DenavitError(ValueError):
    """Base of every denavit error (a ValueError)."""

class DimensionError(DenavitError):
    """An input has the wrong shape or size."""

class NonFiniteError(DenavitError):
    """An input contains NaN or infinity."""

class DTypeError(DenavitError):
    """An input's dtype cannot be converted to float64 (complex, object, str)."""

class UrdfError(DenavitError):
    """A URDF document cannot be turned into a model."""

class UnsupportedJointError(UrdfError):
    """A joint type denavit does not model (floating, planar, ...)."""

class DHTableError(DenavitError):
    """A DH table (in code or in a file) is not valid."""

class InvalidParameterError(DenavitError):
    """A parameter outside its valid range."""

class NotPositiveDefiniteError(DenavitError):
    """A matrix that must be positive definite is not."""

class NotConvergedError(DenavitError):
    """An iterative method stopped before meeting its tolerance."""

class NumericalError(DenavitError):
    """A computation produced a non-finite result."""

class UnknownNameError(DenavitError, KeyError):
    """A frame or joint name the model does not have."""

class DenavitIOError(DenavitError, OSError):
    """A file could not be read or written."""

@final
class DHLink:
    """One row of a DH table with its joint, limits and inertia. Angles in radians, lengths in m.

    ``inertia`` is about the centre of mass in link-frame axes: (3, 3), or (6,)
    ``[ixx, iyy, izz, ixy, ixz, iyz]``, or (3,) diagonal. ``com`` is in link frame i.
    """
    # BEGIN GENERATED robot:DHLink: from src/python/robot.rs by `python tests/python/test_stubs.py --write`
    @property
    def a(self) -> float: ...
    @property
    def alpha(self) -> float: ...
    @property
    def d(self) -> float: ...
    @property
    def theta(self) -> float: ...
    @property
    def joint(self) -> str: ...
    @property
    def limits(self) -> Optional[tuple[float, float]]: ...
    @property
    def mass(self) -> float: ...
    @property
    def name(self) -> Optional[str]: ...
    @property
    def motor_inertia(self) -> float:
        """Rotor inertia Jm, motor side (the Robotics Toolbox's Jm), kg m^2."""
    @property
    def gear_ratio(self) -> float:
        """Gear ratio G (the Toolbox's G; may be negative)."""
    @property
    def viscous_friction(self) -> float:
        """Viscous friction B, motor side, N m s/rad."""
    @property
    def coulomb_friction(self) -> tuple[float, float]:
        """Coulomb friction (Tc+, Tc-), motor side, N m (a number c was stored as (c, -c))."""
    # END GENERATED robot:DHLink

    def __new__(
        cls,
        a: float = 0.0,
        alpha: float = 0.0,
        d: float = 0.0,
        theta: float = 0.0,
        joint: str = "revolute",
        limits: Optional[tuple[float, float]] = None,
        mass: float = 0.0,
        com: Optional[ArrayLike] = None,
        inertia: Optional[ArrayLike] = None,
        name: Optional[str] = None,
        velocity_limit: Optional[float] = None,
        effort_limit: Optional[float] = None,
        motor_inertia: float = 0.0,
        gear_ratio: float = 1.0,
        viscous_friction: float = 0.0,
        coulomb_friction: Union[float, tuple[float, float], None] = None,
    ) -> DHLink: ...
    @property
    def com(self) -> FloatArray: ...
    @property
    def inertia(self) -> FloatArray: ...
    @staticmethod
    def from_toolbox(
        a: float = 0.0,
        alpha: float = 0.0,
        d: float = 0.0,
        offset: float = 0.0,
        theta: float = 0.0,
        sigma: int = 0,
        qlim: Optional[ArrayLike] = None,
        m: Optional[float] = None,
        r: Optional[ArrayLike] = None,
        I: Optional[ArrayLike] = None,
        name: Optional[str] = None,
        flip: bool = False,
        **motor: Any,
    ) -> DHLink:
        """A DHLink from the Robotics Toolbox's parameter names: revolute (``sigma=0``) gives
        ``theta = offset``, ``d = d``; prismatic (``sigma=1``) ``theta = theta``, ``d = offset``;
        ``qlim`` -> ``limits``, ``m``/``r``/``I`` -> ``mass``/``com``/``inertia``, with ``I=(6,)``
        in the Toolbox's order ``[Ixx, Iyy, Izz, Ixy, Iyz, Ixz]`` (denavit's ``inertia=(6,)`` is
        ``[ixx, iyy, izz, ixy, ixz, iyz]``). Motor parameters (``Jm``, ``G``, ``B``, ``Tc``) are
        forwarded only where ``DHLink`` takes them. Defined in ``denavit/interop.py``."""

@final
class SingularityReport:
    """The singularity report of one configuration (``Robot.singularity``). Sizes: ``rows``
    selected task rows, ``k = min(rows, dof)``."""
    # BEGIN GENERATED jacobian:SingularityReport: from src/python/jacobian.rs by `python tests/python/test_stubs.py --write`
    @property
    def lost_descriptions(self) -> list[str]:
        """Plain words per lost direction, e.g. "translation along [0.00, 0.71, 0.71]"."""
    @property
    def kind(self) -> str:
        """"wrist", "elbow", "shoulder" (6-joint arms on all rows, from the causes),
        "translational", "rotational", "mixed" (otherwise), or "none" when not singular."""
    @property
    def kinds(self) -> list[str]:
        """Every kind that applies, primary first (empty when not singular)."""
    @property
    def notes(self) -> list[str]:
        """Plain-words explanations of a wrist / elbow / shoulder kind (aligned axes, the
        direction the wrist centre cannot move)."""
    @property
    def rows(self) -> list[int]:
        """The selected task rows (0-2 linear, 3-5 angular)."""
    # END GENERATED jacobian:SingularityReport
    @property
    def singular_values(self) -> FloatArray:
        """(k,) singular values of the selected rows of the world Jacobian, descending."""
    @property
    def rank(self) -> int:
        """Number of singular values of the unit-free Jacobian above ``tol``."""
    @property
    def tol(self) -> float:
        """The absolute rank tolerance used."""
    @property
    def is_singular(self) -> bool:
        """rank < generic_rank."""
    @property
    def manipulability(self) -> float:
        """Yoshikawa manipulability (product of the singular values)."""
    @property
    def condition_number(self) -> float:
        """sigma_max / sigma_min; inf at an exact singularity."""
    @property
    def lost_directions(self) -> FloatArray:
        """(rows, generic_rank - rank) unit task directions the singularity removes (produced at
        generic nearby configurations, not here)."""
    @property
    def self_motions(self) -> FloatArray:
        """(dof, dof - rank) orthonormal joint velocities that do not move the frame."""
    @property
    def jacobian(self) -> FloatArray:
        """(rows, dof) the analysed rows of the world Jacobian."""
    @property
    def frame(self) -> str:
        """The analysed frame."""
    @property
    def spherical_wrist(self) -> Optional[dict[str, Any]]:
        """{"arm": [3 joint names], "wrist": [3 joint names], "centre": (3,)} or None."""
    def to_dict(self) -> dict[str, Any]:
        """The report as plain Python values (for JSON)."""
    @property
    def generic_rank(self) -> int:
        """The rank of the selected rows at generic configurations; is_singular is rank < it."""
    @property
    def characteristic_length(self) -> float:
        """L (m): the verdict divides the linear rows by it (1 when ``tol`` was given)."""
    @property
    def unit_free_singular_values(self) -> FloatArray:
        """(k,) singular values of the unit-free Jacobian (those ``rank`` counts)."""
    @property
    def structural_directions(self) -> FloatArray:
        """(rows, rows - generic_rank) task directions these rows never produce."""
    @property
    def causes(self) -> list[SingularityCause]:
        """The geometric causes of the singularity (empty when not singular)."""
    @property
    def self_motion_dimension(self) -> int:
        """dof - rank: the number of independent self-motions here."""

@final
class SingularityCause:
    """A geometric cause: a minimal set of joints whose Jacobian columns are dependent here and
    the relation of their axes. ``str()`` counts joints from 1."""
    # BEGIN GENERATED singularity:SingularityCause: from src/python/singularity.rs by `python tests/python/test_stubs.py --write`
    @property
    def relation(self) -> str:
        """"collinear", "parallel", "coplanar", "concurrent", "point_on_axis", "point_in_plane"
        or "dependent"."""
    # END GENERATED singularity:SingularityCause
    @property
    def joints(self) -> tuple[int, ...]:
        """The joints of the dependent set, 0-based, increasing."""
    @property
    def joint_names(self) -> list[str]:
        """Their names."""
    @property
    def point_joints(self) -> tuple[int, ...]:
        """Point relations: the joints whose axes meet in the point (empty: the frame origin)."""
    @property
    def axes(self) -> tuple[int, ...]:
        """Point relations: the axis the point lies on, or the two axes spanning the plane."""
    @property
    def point(self) -> Optional[FloatArray]:
        """(3,) the point of a point relation or where concurrent axes meet, or None."""

@final
class Robot:
    """A robot: an immutable model plus a pool of workspaces. Thread-safe.

    The array-valued kinematics and dynamics methods take ``out=``: a float64, C-contiguous,
    writeable array of exactly the result's shape that receives the result (and is returned),
    as numpy's ``out=``; it must not share memory with the inputs. Reusing one buffer saves
    the allocation of a new array per call."""

    @staticmethod
    def from_dh(
        links: Sequence[DHLink],
        convention: str = "standard",
        base: Optional[Any] = None,
        tool: Optional[Any] = None,
        name: Optional[str] = None,
    ) -> Robot:
        """A robot from DH rows; ``convention`` is "standard" or "modified"; base/tool are 4x4."""
    @staticmethod
    def from_dh_file(path: Union[str, PathLike[str]]) -> Robot:
        """A robot from a DH table file (TOML, or JSON by extension)."""
    @staticmethod
    def from_urdf(path: Union[str, PathLike[str]], strict: bool = False, friction: bool = False) -> Robot:
        """A robot from a URDF file; ``strict`` refuses physically inconsistent inertias;
        ``friction`` loads ``<dynamics damping friction>`` as viscous and symmetric Coulomb
        friction (default off, as Pinocchio)."""
    @staticmethod
    def from_urdf_string(xml: str, strict: bool = False, friction: bool = False) -> Robot:
        """A robot from URDF text."""
    @staticmethod
    def builtin(name: str) -> Robot:
        """A built-in robot by name (see ``BUILTIN_NAMES``)."""
    # BEGIN GENERATED robot:Robot: from src/python/robot.rs by `python tests/python/test_stubs.py --write`
    @property
    def dof(self) -> int:
        """Number of degrees of freedom (length of q)."""
    @property
    def name(self) -> str:
        """The robot's name."""
    @property
    def joint_names(self) -> list[str]:
        """Joint names in configuration order (`q[i]` moves `joint_names[i]`)."""
    @property
    def joint_types(self) -> list[str]:
        """Joint types ("revolute" / "prismatic"), in configuration order."""
    @property
    def frame_names(self) -> list[str]:
        """Frame names (fk_all's keys)."""
    @property
    def parents(self) -> list[int]:
        """Parent joint index of every joint (-1 for the world)."""
    @property
    def end_effector(self) -> str:
        """The default end-effector frame (settable)."""
    @end_effector.setter
    def end_effector(self, name: str) -> None: ...
    @property
    def gravity(self) -> FloatArray:
        """Gravity in world axes, m/s^2 (settable; default [0, 0, -9.81])."""
    @gravity.setter
    def gravity(self, g: ArrayLike) -> None: ...
    @property
    def lower_limits(self) -> FloatArray:
        """Lower position limits (dof,), -inf where unlimited."""
    @property
    def upper_limits(self) -> FloatArray:
        """Upper position limits (dof,), +inf where unlimited."""
    @property
    def velocity_limits(self) -> FloatArray:
        """Velocity limits (dof,), +inf where unknown."""
    @property
    def effort_limits(self) -> FloatArray:
        """Effort limits (dof,), +inf where unknown."""
    @property
    def mimic_joints(self) -> list[tuple[str, str, float, float]]:
        """Mimic relations read from a URDF, as (joint, mimicked, multiplier, offset); the joints are
        independent coordinates in q."""
    @property
    def total_mass(self) -> float:
        """Total mass of the moving links, kg."""
    @property
    def warnings(self) -> list[str]:
        """What the loader accepted but found suspicious (physically inconsistent inertias, ...)."""
    @property
    def dh_convention(self) -> Optional[str]:
        """The DH convention of a DH robot, "standard" or "modified"; None otherwise."""
    @property
    def base(self) -> FloatArray:
        """The base transform of a DH robot (4, 4); identity for URDF robots."""
    @property
    def tool(self) -> FloatArray:
        """The tool transform of a DH robot (4, 4); identity for URDF robots."""
    # END GENERATED robot:Robot
    # BEGIN GENERATED actuators:Robot: from src/python/actuators.rs by `python tests/python/test_stubs.py --write`
    @property
    def armature(self) -> FloatArray:
        """Armature (dof,): the rotor inertia reflected through the gearbox, `Jm G^2`, link side,
        added to the diagonal of the mass matrix (settable)."""
    @armature.setter
    def armature(self, value: ArrayLike) -> None: ...
    @property
    def viscous_friction(self) -> FloatArray:
        """Viscous friction (dof,), link side `B G^2`: inverse dynamics adds `viscous * v`
        (settable)."""
    @viscous_friction.setter
    def viscous_friction(self, value: ArrayLike) -> None: ...
    @property
    def coulomb_friction(self) -> FloatArray:
        """Coulomb friction (dof, 2), link side `|G| (Tc+, Tc-)`: inverse dynamics adds column 0
        when `v > 0`, column 1 (<= 0) when `v < 0`, nothing at `v = 0` (settable; a (dof,)
        array `c` means `[c, -c]`)."""
    @coulomb_friction.setter
    def coulomb_friction(self, value: ArrayLike) -> None: ...
    @property
    def has_actuators(self) -> bool:
        """Whether any joint has armature or friction."""
    # END GENERATED actuators:Robot
    def dh_table(self) -> Optional[list[dict[str, Any]]]:
        """The DH rows as dicts (a, alpha, d, theta, joint, name, mass), None for URDF robots."""
    def dh_links(self) -> Optional[list[DHLink]]: ...
    def dh_a_matrices(self, q: ArrayLike) -> FloatArray:
        """Every A_i(q_i), shape (dof, 4, 4)."""
    def coupling(self, samples: int = 32, tol: float = 1e-9, seed: int = 0) -> Coupling:
        """Which terms of D qdd + C qd + g couple the joints (sampled within the joint limits,
        relative tolerance tol): has_coriolis, has_centrifugal, inertia_diagonal, ..."""
    # BEGIN GENERATED robot: from src/python/robot.rs by `python tests/python/test_stubs.py --write`
    def fk(self, q: ArrayLike, frame: Optional[str] = None, *, out: Optional[FloatArray] = None) -> FloatArray:
        """World pose (4, 4) of `frame` (default: the end effector); q of shape (N, dof) gives (N, 4, 4)."""
    def fk_all(self, q: ArrayLike) -> dict[str, FloatArray]:
        """World pose of every frame: dict frame name -> (4, 4), or (N, 4, 4) for q of shape (N, dof)."""
    def fk_frames(self, q: ArrayLike, *, out: Optional[FloatArray] = None) -> FloatArray:
        """World poses of all frames as one array (nframes, 4, 4) in `frame_names` order, or
        (N, nframes, 4, 4) for q of shape (N, dof): `fk_all` without the dict (the fast path,
        like reading Pinocchio's `data.oMf` after `framesForwardKinematics`)."""
    # END GENERATED robot
    # BEGIN GENERATED export:Robot: from src/python/export.rs by `python tests/python/test_stubs.py --write`
    @property
    def frame_parents(self) -> list[int]:
        """The joint whose body carries each frame (index into `joint_names`), -1 for frames fixed
        to the world; in `frame_names` order."""
    @property
    def joint_axes(self) -> FloatArray:
        """Joint axes (dof, 3): unit vectors in each joint's own frame (DH joints: z)."""
    # END GENERATED export:Robot
    def symbolic(self, numeric: bool = False, symbols: Iterable[str] = ..., frame: Optional[str] = None) -> Any:
        """Symbolic A_i, T_0^i and J(q) in the notes' shorthand (a ``denavit.symbolic.SymbolicRobot``;
        needs sympy). Defined in Python (``denavit/__init__.py``), attached to this class."""
    # BEGIN GENERATED interop: from src/python/interop.rs by `python tests/python/test_stubs.py --write`
    def to_parts(self) -> dict[str, Any]:
        """The model as plain values: a dict whose keys are `from_parts`' arguments.

        Joints (n, in `q` order): `joint_names`, `joint_types`, `joint_axes` (n, 3) in the joint
        frame, `parents` (-1: world), `joint_placements` (n, 4, 4) `parent_from_joint` at q = 0,
        `masses` (n,), `coms` (n, 3) and `inertias` (n, 3, 3) about the centre of mass, both in the
        joint frame (welded links merged), limits (n,) each (+-inf when none). Frames:
        `frame_names`, `frame_parents` (-1: world), `frame_placements` (nframes, 4, 4)
        `joint_from_frame`, `frame_kinds` ("base", "link", "tool"). Also `name`, `end_effector`,
        `gravity` (3,), `mimics` [(joint, mimicked, multiplier, offset)], `warnings`, and the
        actuator terms `armature` (n,), `viscous_friction` (n,), `coulomb_friction` (n, 2)."""
    @staticmethod
    def from_parts(*, name: str, joint_names: Sequence[str], joint_types: Sequence[str], joint_axes: ArrayLike, parents: Sequence[int], joint_placements: ArrayLike, masses: ArrayLike, coms: ArrayLike, inertias: ArrayLike, lower_limits: ArrayLike, upper_limits: ArrayLike, velocity_limits: ArrayLike, effort_limits: ArrayLike, frame_names: Sequence[str], frame_parents: Sequence[int], frame_placements: ArrayLike, frame_kinds: Sequence[str], end_effector: Optional[str] = None, gravity: Optional[ArrayLike] = None, mimics: Sequence[tuple[str, str, float, float]] = ..., warnings: Sequence[str] = ..., armature: Optional[ArrayLike] = None, viscous_friction: Optional[ArrayLike] = None, coulomb_friction: Optional[ArrayLike] = None) -> Robot:
        """A robot from plain values (the keys of `to_parts`); every number is kept exactly.

        Joints must come parents first (`parents[i] < i`); axes are normalised; placements must
        be rigid transforms (to 1e-9); inertias are checked as for a URDF (finite, symmetric,
        non-negative mass; physically inconsistent ones are accepted with a note in `warnings`).
        `armature`, `viscous_friction`, `coulomb_friction`: as the properties of that name
        (default zero)."""
    # END GENERATED interop
    def to_pinocchio(self) -> Any:
        """The robot as a ``pinocchio.Model`` (same joints in the same order, placements,
        inertias, limits, gravity, every frame; needs ``pin``). Defined in
        ``denavit/interop.py``."""
    @staticmethod
    def from_pinocchio(model: Any, end_effector: Optional[str] = None, name: Optional[str] = None) -> Robot:
        """A robot from a ``pinocchio.Model`` (revolute and prismatic joints, aligned or not,
        unbounded revolute joints as one angle; other joints raise UnsupportedJointError
        naming the joint). Defined in ``denavit/interop.py``."""
    @staticmethod
    def from_toolbox(rtb_robot: Any, name: Optional[str] = None) -> Robot:
        """A robot from a Robotics Toolbox ``DHRobot`` (standard or modified DH): links, offsets,
        qlim, m, r, I, base, tool, gravity. Defined in ``denavit/interop.py``."""
    # BEGIN GENERATED pickle: from src/python/pickle.rs by `python tests/python/test_stubs.py --write`
    def to_bytes(self) -> bytes:
        """The robot as bytes: a versioned, lossless encoding of the model (every number bit for
        bit, +-inf limits, gravity and end effector as set). What pickle stores."""
    @staticmethod
    def from_bytes(data: bytes) -> Robot:
        """A robot from ``to_bytes()`` output; corrupt or foreign bytes raise InvalidParameterError."""
    def __reduce__(self) -> tuple[Any, tuple[bytes]]: ...
    # END GENERATED pickle
    # BEGIN GENERATED export: from src/python/export.rs by `python tests/python/test_stubs.py --write`
    def to_urdf(self, path: Union[str, PathLike[str], None] = None) -> str:
        """The robot as URDF text; also written to `path` when given.

        Moving links' frames are their joint frames and carry the inertias; every other frame
        (DH link frames, tool, welded URDF links) is a massless link on a fixed joint. Reading
        the text back (`Robot.from_urdf_string`, Pinocchio, MuJoCo) gives the same kinematics and
        dynamics to ~1e-15. Gravity and the DH table are recorded in comments only."""
    def joint_poses(self, q: ArrayLike) -> FloatArray:
        """World pose (4, 4) of every joint frame at `q`, shape (dof, 4, 4), or (N, dof, 4, 4) for q
        of shape (N, dof). Joint `i` moves about / along its axis at the origin of its frame."""
    # END GENERATED export
    # --- dynamics (D(q) qddot + C(q, qdot) qdot + g(q) = tau); (N, dof) batches broadcast ---
    # BEGIN GENERATED dynamics: from src/python/dynamics.rs by `python tests/python/test_stubs.py --write`
    def inverse_dynamics(self, q: ArrayLike, v: ArrayLike, a: ArrayLike, f_ext: Optional[ArrayLike] = None, *, wrenches: Optional[dict[str, ArrayLike]] = None, wrench_reference: str = "world", out: Optional[FloatArray] = None) -> FloatArray:
        """Inverse dynamics by the recursive Newton-Euler algorithm:
        `tau = D(q) a + C(q, v) v + g(q) + tau_act(v, a) - sum_i J_i^T f_ext_i - sum_k J_k^T w_k`,
        shape (dof,) or (N, dof). `tau_act = armature a + viscous v + Coulomb(sign v)` (zero
        unless the robot has actuators). `f_ext` (optional) is one wrench `[force; moment]` per
        joint body, in that joint's frame (moment about the joint origin, as Pinocchio's
        `fext`), shape (dof, 6) or (N, dof, 6). `wrenches` (optional) is `{frame name: w}`, `w`
        = `[force; moment about the frame's origin]` (6,) or (N, 6) that the environment applies
        on the robot, in world axes (`wrench_reference="world"`), the frame's own axes
        (`"local"`) or world axes about the world origin (`"spatial"`), `J_k` the frame Jacobian
        in the same reference. Both may be given; they add."""
    def mass_matrix(self, q: ArrayLike, *, out: Optional[FloatArray] = None) -> FloatArray:
        """Joint-space mass matrix `D(q) + diag(armature)` by the composite rigid-body algorithm,
        (dof, dof) or (N, dof, dof); symmetric, both triangles filled."""
    def forward_dynamics(self, q: ArrayLike, v: ArrayLike, tau: ArrayLike, f_ext: Optional[ArrayLike] = None, *, wrenches: Optional[dict[str, ArrayLike]] = None, wrench_reference: str = "world", out: Optional[FloatArray] = None) -> FloatArray:
        """Forward dynamics by the articulated-body algorithm:
        `qddot = (D + diag(armature))^-1 (tau - C v - g - F(v) + sum_i J_i^T f_ext_i +
        sum_k J_k^T w_k)`, (dof,) or (N, dof): the exact inverse of `inverse_dynamics`. Raises
        NotPositiveDefiniteError when D(q) is singular (a massless chain). `f_ext`, `wrenches`,
        `wrench_reference` as in `inverse_dynamics`."""
    def nonlinear_effects(self, q: ArrayLike, v: ArrayLike, *, out: Optional[FloatArray] = None) -> FloatArray:
        """Nonlinear effects `C(q, v) v + g(q) + F(v)` (friction included: RNEA with zero
        acceleration), (dof,) or (N, dof)."""
    def gravity_torques(self, q: ArrayLike, *, out: Optional[FloatArray] = None) -> FloatArray:
        """Generalised gravity `g(q) = dV/dq` (the torques that hold the robot still), (dof,) or
        (N, dof)."""
    def coriolis_matrix(self, q: ArrayLike, v: ArrayLike, *, out: Optional[FloatArray] = None) -> FloatArray:
        """The Christoffel-consistent Coriolis matrix `C(q, v)`, `C[k, j] = sum_i c[i, j, k] v[i]`,
        so that `Ddot - 2 C` is skew-symmetric; (dof, dof) or (N, dof, dof)."""
    def christoffel(self, q: ArrayLike, *, out: Optional[FloatArray] = None) -> FloatArray:
        """Christoffel symbols of the first kind, `c[i, j, k] = c_ijk =
        1/2 (dD[k, j]/dq_i + dD[k, i]/dq_j - dD[i, j]/dq_k)` (0-based, the notes' index order),
        from the analytic derivative of the CRBA (no differencing); (dof, dof, dof) or
        (N, dof, dof, dof)."""
    def kinetic_energy(self, q: ArrayLike, v: ArrayLike) -> Any:
        """Kinetic energy `1/2 v^T (D(q) + diag(armature)) v` (the rotors included, as
        `mass_matrix`), J: a float, or (N,) for batches."""
    def potential_energy(self, q: ArrayLike) -> Any:
        """Potential energy `V(q) = -sum_i m_i g . c_i` (world centres of mass; zero at z = 0 for
        the default gravity), J: a float, or (N,) for batches."""
    def center_of_mass(self, q: ArrayLike, *, out: Optional[FloatArray] = None) -> FloatArray:
        """Centre of mass of the moving links in the world frame, m: (3,) or (N, 3). Links welded
        to the world are not included. Raises NumericalError for a robot without mass."""
    # END GENERATED dynamics
    # BEGIN GENERATED derivatives: from src/python/derivatives.rs by `python tests/python/test_stubs.py --write`
    def inverse_dynamics_derivatives(self, q: ArrayLike, v: ArrayLike, a: ArrayLike) -> tuple[FloatArray, FloatArray, FloatArray]:
        """Analytic (dtau_dq, dtau_dv, dtau_da) of inverse dynamics (gravity included, as
        Pinocchio's computeRNEADerivatives); each (dof, dof) or (N, dof, dof); dtau_da = D(q)."""
    def forward_dynamics_derivatives(self, q: ArrayLike, v: ArrayLike, tau: ArrayLike) -> tuple[FloatArray, FloatArray, FloatArray]:
        """Analytic (dqdd_dq, dqdd_dv, dqdd_dtau) of forward dynamics (as Pinocchio's
        computeABADerivatives); each (dof, dof) or (N, dof, dof); dqdd_dtau = D(q)^-1."""
    def inertial_parameters(self) -> FloatArray:
        """(10 dof,) pi: per moving body (joint order) m, m c (3), and the rotational inertia
        about the joint frame's origin in its axes as xx, xy, yy, xz, yz, zz."""
    def regressor(self, q: ArrayLike, v: ArrayLike, a: ArrayLike, *, out: Optional[FloatArray] = None) -> FloatArray:
        """Joint-torque regressor Y with Y @ inertial_parameters() = inverse_dynamics(q, v, a)
        minus the actuator terms (armature * a + friction; the rigid-body part);
        (dof, 10 dof) or (N, dof, 10 dof)."""
    def identify(self, q: ArrayLike, v: ArrayLike, a: ArrayLike, tau: ArrayLike, *, rank_tolerance: float = 1e-8) -> Identification:
        """Base inertial parameters from samples (rows of (N, dof) q, v, a, tau), the robot's own
        actuator terms (armature, friction: known, not identified) subtracted from tau first, by least
        squares on the stacked regressor (QR with column pivoting; columns with |R_kk| <=
        rank_tolerance |R_00| are dependent)."""
    # END GENERATED derivatives

    # --- velocity kinematics and singularities ([v; w] = J(q) qdot) ---
    # BEGIN GENERATED jacobian: from src/python/jacobian.rs by `python tests/python/test_stubs.py --write`
    def jacobian(self, q: ArrayLike, frame: Optional[str] = None, reference: str = "world", *, out: Optional[FloatArray] = None) -> FloatArray:
        """Geometric Jacobian (6, dof) of `frame` (default: the end effector), rows [linear; angular],
        in `reference`: "world" (frame-origin velocity and angular velocity in world axes; the
        notes' J, Pinocchio LOCAL_WORLD_ALIGNED), "local" (the same in the frame's axes,
        Pinocchio LOCAL) or "spatial" (velocity of the point at the world origin, Pinocchio
        WORLD). q of shape (N, dof) gives (N, 6, dof)."""
    def jacobian_dot(self, q: ArrayLike, qdot: ArrayLike, frame: Optional[str] = None, reference: str = "world", *, out: Optional[FloatArray] = None) -> FloatArray:
        """Time derivative of the Jacobian, dJ/dt (6, dof), at (q, qdot), same references as
        `jacobian`; batched over (N, dof)."""
    def analytic_jacobian(self, q: ArrayLike, frame: Optional[str] = None, representation: str = "rpy", *, out: Optional[FloatArray] = None) -> FloatArray:
        """Analytic Jacobian (6, dof): rows d/dt of the frame origin (world) and of the orientation
        angles of `representation` ("rpy": R = Rz(y) Ry(p) Rx(r), angles [r, p, y]; "zyz":
        R = Rz(a) Ry(b) Rz(c)). Raises NumericalError at a representation singularity (pitch =
        +-pi/2 for rpy, b = 0 or pi for zyz). Batched over (N, dof)."""
    def manipulability(self, q: ArrayLike, frame: Optional[str] = None, axes: Union[str, Sequence[int], None] = None, method: str = "yoshikawa") -> Any:
        """Manipulability of the `axes` rows ("all", "position", "orientation" or a list of rows)
        of the world Jacobian by `method` (the Robotics Toolbox's definitions): "yoshikawa"
        sqrt(det(J J^T)) (the product of the singular values; sqrt(det(J^T J)) when there are
        fewer joints than rows, where the Toolbox gives 0), "invcondition" sigma_min / sigma_max, "minsingular" sigma_min,
        "asada" lambda_min / lambda_max of (J^+T M J^+) on the rows; a float, or (N,) for q
        (N, dof)."""
    def singularity(self, q: ArrayLike, frame: Optional[str] = None, axes: Union[str, Sequence[int], None] = None, tol: Optional[float] = None) -> Any:
        """Singularity report at a configuration q (dof,): singular values (descending), rank
        with the tolerance used (default 1e-8 * sigma_max), is_singular, manipulability,
        condition number, lost directions, self-motions and the kind. `axes` selects task rows:
        "all", "position", "orientation" or a list of row indices (0-2 linear, 3-5 angular).
        For q (N, dof): a list of N reports, computed in parallel with the GIL released."""
    def find_singularity(self, q: ArrayLike, frame: Optional[str] = None, axes: Union[str, Sequence[int], None] = None, tol: Optional[float] = None, max_iterations: int = 200, max_step: float = 0.3) -> dict[str, Any]:
        """Singularity search from q: a nearby configuration within the joint limits minimising
        the smallest singular value of the `axes` rows. Returns a dict with `q`, `sigma_min`,
        `iterations`, `converged` (singular by the report's tolerance) and `report`."""
    def manipulability_scan(self, q: ArrayLike, joints: Sequence[Union[int, str]], grid: int = 50, ranges: Optional[Sequence[tuple[float, float]]] = None, frame: Optional[str] = None, axes: Union[str, Sequence[int], None] = None, progress: Optional[Any] = None) -> dict[str, Any]:
        """Manipulability scan over a grid of one or two joints (names or indices), the others
        fixed at q. `ranges` [(lo, hi), ...] defaults to the joint limits ([-pi, pi] or [-1, 1] m
        where unlimited). `progress(done, total)` is called after each grid row (GIL held; the
        scan itself runs without it); an exception it raises stops the scan and propagates, as
        does Ctrl-C. Returns a dict:
        `joints` (names), `values` (list of (grid,) arrays), `manipulability` and
        `inverse_condition` ((grid,) or (grid, grid), first joint along axis 0), `loci`
        ((L, njoints) singular configurations found on the grid lines)."""
    # END GENERATED jacobian
    # BEGIN GENERATED singularity: from src/python/singularity.rs by `python tests/python/test_stubs.py --write`
    def operational_space_inertia(self, q: ArrayLike, frame: Optional[str] = None) -> FloatArray:
        """Operational-space inertia (J M^-1 J^T)^-1, (6, 6) world axes at the frame origin, rows
        [linear; angular]; the pseudo-inverse (eigenvalues below 1e-10 of the largest dropped)
        at singularities. q of shape (N, dof) gives (N, 6, 6)."""
    # END GENERATED singularity

    # --- inverse kinematics ---
    # BEGIN GENERATED ik: from src/python/ik.rs by `python tests/python/test_stubs.py --write`
    def ik(self, target: Any, q0: Optional[ArrayLike] = None, frame: Optional[str] = None, axes: Union[str, Sequence[int], None] = None, progress: Optional[Callable[[int, int], Any]] = None, *, max_iterations: int = 100, restarts: int = 50, seed: int = 0, position_tolerance: float = 1e-10, orientation_tolerance: float = 1e-10, tol: Optional[float] = None, respect_limits: bool = True, initial_damping: float = 1e-3, unreachable_residual: float = 1e-6) -> IkResult:
        """Numeric inverse kinematics (Levenberg-Marquardt with adaptive damping, joint limits and
        seeded random restarts). `target`: a (4, 4) pose, an object with a 4x4 `.A`
        (spatialmath SE3), a (3,) position with `axes="position"`, or a stack (N, 4, 4) / (N, 3)
        solved in parallel with the GIL released. `q0`: (dof,) or (N, dof) starts; None starts at
        random. `progress(done, total)`: for a stack, called on the calling thread (GIL held)
        after each chunk of targets (10 to 100 reports for N >= 10), counts increasing to N; an
        exception it raises stops the solve and propagates (as does Ctrl-C). Options (keywords):
        max_iterations=100,
        restarts=50, seed=0, position_tolerance=1e-10, orientation_tolerance=1e-10 (or tol=...),
        respect_limits=True, initial_damping=1e-3, unreachable_residual=1e-6."""
    def ik_all(self, target: Any, frame: Optional[str] = None, locked: Optional[dict[Union[str, int], float]] = None, q_rest: Optional[ArrayLike] = None) -> IkSolutions:
        """Every closed-form IK solution of `frame` (default: the end effector) for `target`: a (4, 4)
        pose (or an object with `.A`), or a (3,) position for PPP and planar 2R arms. Six-joint
        chains are solved from their geometry, the joint axes as lines in space, whatever the model
        was loaded from (standard or modified DH, URDF): a spherical wrist at either end
        (solver "spherical_wrist", revolute or prismatic third joint), three parallel axes
        ("three_parallel", the UR family), or any other six revolute joints by the general-6R
        eigenproblem (every real solution, at most 16; solver "two_intersecting" or "two_parallel"
        when two successive axes meet or are parallel, else "general_6r"). `locked={name or index:
        value}` fixes chain joints until six remain; joints off the chain take `q_rest` (default
        zeros). PPP and planar 2R models keep their DH closed forms ("cartesian", "planar_2r").
        Returns `IkSolutions` (`solutions` (k, dof), `within_limits`, `status` "ok" / "singular"
        / "unreachable", `solver`, `free`). InvalidParameterError when no closed form applies,
        naming the geometry, or naming the joints to lock."""
    # END GENERATED ik


@final
class IkResult:
    """Result of ``Robot.ik``: scalars for one target, arrays (and a list of statuses) for N."""
    @property
    def q(self) -> FloatArray:
        """The solution, or the best pose found: (dof,) or (N, dof)."""
    @property
    def success(self) -> Any:
        """True when converged within both tolerances: bool, or (N,) bool array."""
    @property
    def status(self) -> Any:
        """"converged", "not_converged", "unreachable" or "singular" (a list of N for a batch)."""
    @property
    def iterations(self) -> Any:
        """Iterations over all attempts: int, or (N,) int array."""
    @property
    def attempts(self) -> Any:
        """Attempts made (1 + restarts used): int, or (N,) int array."""
    @property
    def position_error(self) -> Any:
        """|p* - p(q)| in m: float, or (N,) array."""
    @property
    def orientation_error(self) -> Any:
        """Rotation angle of R* R(q)^T in rad: float, or (N,) array."""
    @property
    def detail(self) -> Any:
        """Why the target was not reached, "" when converged (a list of N for a batch): "outside
        the workspace: ..." (beyond the reach bound, or no solution even without joint limits,
        which are then tried), "only outside the joint limits: ..." (a solve without them
        converges; the offending joints named), "on the workspace boundary", "not converged".
        Revolute joints without limits come back wrapped into (-pi, pi]."""

@final
class Identification:
    """Result of ``Robot.identify``."""
    # BEGIN GENERATED derivatives:Identification: from src/python/derivatives.rs by `python tests/python/test_stubs.py --write`
    @property
    def residual(self) -> float:
        """Root mean square of Y_b beta - tau over all samples and joints (N m)."""
    @property
    def condition_number(self) -> float:
        """Condition number of the stacked Y_b."""
    @property
    def samples(self) -> int:
        """Number of samples used."""
    # END GENERATED derivatives:Identification
    @property
    def base_parameters(self) -> FloatArray:
        """(r,) estimated base parameters beta = E pi."""
    @property
    def base_indices(self) -> npt.NDArray[np.uintp]:
        """(r,) independent columns of the regressor (entries of pi), ascending."""
    @property
    def base_map(self) -> FloatArray:
        """(r, 10 dof) E, with Y = Y[:, base_indices] @ E for every motion."""
    @property
    def parameters(self) -> FloatArray:
        """(10 dof,) pi reproducing the identified torques (beta at base_indices, zero elsewhere)."""
    def predict(self, q: ArrayLike, v: ArrayLike, a: ArrayLike) -> FloatArray:
        """Y_b(q, v, a) beta + the robot's actuator terms (armature a + friction): (dof,) or (N, dof)."""

@final
class IkSolutions:
    """Result of ``Robot.ik_all``: every closed-form solution."""
    @property
    def solutions(self) -> FloatArray:
        """(k, dof) solutions; k = 0 when unreachable; one representative per branch at a family."""
    @property
    def within_limits(self) -> npt.NDArray[np.bool_]:
        """(k,) whether each solution is inside every joint limit."""
    @property
    def status(self) -> str:
        """"ok", "singular" or "unreachable"."""
    @property
    def free(self) -> Optional[IkFree]:
        """For a family of solutions (e.g. a wrist singularity) the ``IkFree`` record: which
        joints move, the family's tangent, the fixed combination (q4 + q6 or q4 - q6); None
        otherwise. ``"q4 + q6" in free`` and ``str(free)`` read its sentence."""
    @property
    def detail(self) -> str:
        """The singularity, or why the target is unreachable; "" when ok."""
    @property
    def solver(self) -> str:
        """"spherical_wrist", "three_parallel", "two_intersecting", "two_parallel", "general_6r",
        "cartesian" or "planar_2r"."""
    def __len__(self) -> int: ...

@final
class IkFree:
    """A one-parameter family of IK solutions at a singular target, as data."""
    @property
    def kind(self) -> str:
        """"wrist" or "shoulder" ("" for the PPP / planar 2R closed forms)."""
    @property
    def joints(self) -> list[int]:
        """Joint indices (0-based, into q) that move along the family."""
    @property
    def direction(self) -> FloatArray:
        """(dof,) unit tangent of the family at the first solution on it."""
    @property
    def combination(self) -> str:
        """The combination that stays fixed ("q4 + q6"), or the free joint ("q6")."""
    @property
    def value(self) -> Optional[float]:
        """The value of ``combination`` on that solution (rad, mod 2 pi), or None."""
    @property
    def text(self) -> str:
        """The same in a sentence."""
    def __contains__(self, key: object, /) -> bool: ...
    def to_dict(self) -> dict[str, Any]:
        """The record as a JSON-ready dict."""


def model_cartesian() -> Robot: ...
def model_elbow_spherical_wrist(d1: float, a2: float, a3: float, d6: float) -> Robot: ...
def model_puma560(motors: bool = False) -> Robot: ...
def model_stanford() -> Robot: ...
def model_ur5() -> Robot: ...
def model_planar_2r(l1: float, l2: float, m1: float, m2: float) -> Robot: ...
def _robot_from_bytes(data: bytes) -> Robot:
    """Unpickle a Robot (the callable Robot.__reduce__ names)."""
def __stub_entries__() -> list[tuple[str, str, str, str, str, str]]:
    """The generated entries of this stub, one (class, section, decorators, name, signature,
    doc) per method declared with ``robot_methods!`` (tests/python/test_stubs.py checks them)."""
def _panic_next_guard(armed: bool = True) -> None:
    """Test hook: the next call into the compiled core on this thread panics inside its guard
    (so it raises DenavitError "internal error"); tests prove every entry point is guarded."""


# --- Lagrangian systems, planar elbow drives, coupling, simulation (src/python/lagrangian/) ---

@final
class PlanarElbow:
    """A planar elbow arm (vertical plane, gravity along -y) in one drive arrangement:
    ``"direct"`` (relative angles), ``"remote"`` (absolute angles, link 2 driven from the base) or
    ``"parallelogram"`` (five-bar linkage, absolute angles of the two driven links). ``m``, ``l``,
    ``lc``, ``I`` have 2 entries (4 for the parallelogram); all None gives the default arm."""
    # BEGIN GENERATED lagrangian/planar_elbow:PlanarElbow: from src/python/lagrangian/planar_elbow.rs by `python tests/python/test_stubs.py --write`
    @property
    def drive(self) -> str:
        """The drive: ``"direct"``, ``"remote"`` or ``"parallelogram"``."""
    @property
    def dof(self) -> int:
        """Number of coordinates (2)."""
    @property
    def m(self) -> list[float]:
        """Link masses (kg)."""
    @property
    def l(self) -> list[float]:
        """Link lengths (m)."""
    @property
    def lc(self) -> list[float]:
        """Centre-of-mass distances from each link's proximal joint (m)."""
    @property
    def g(self) -> float:
        """Gravity magnitude (m/s^2, along -y)."""
    @property
    def decoupling_condition(self) -> Optional[float]:
        """Parallelogram: m3 l2 lc3 - m4 l1 lc4 (kg m^2, zero = decoupled); else None."""
    # END GENERATED lagrangian/planar_elbow:PlanarElbow
    def __new__(
        cls,
        drive: str,
        m: Optional[ArrayLike] = None,
        l: Optional[ArrayLike] = None,
        lc: Optional[ArrayLike] = None,
        I: Optional[ArrayLike] = None,
        g: float = 9.81,
    ) -> PlanarElbow: ...
    @property
    def I(self) -> list[float]: ...
    def balancing_parameters(self) -> dict[str, float]:
        """Parallelogram: single parameter values that make the condition hold."""
    def mass_matrix(self, q: ArrayLike) -> FloatArray:
        """D(q), (2, 2) or (N, 2, 2)."""
    def christoffel(self, q: ArrayLike) -> FloatArray:
        """c[i, j, k] = c_ijk (exact, dual numbers), (2, 2, 2) or (N, 2, 2, 2)."""
    def coriolis_matrix(self, q: ArrayLike, v: ArrayLike) -> FloatArray:
        """C(q, v), C[k, j] = sum_i c_ijk v_i."""
    def gravity_torques(self, q: ArrayLike) -> FloatArray:
        """g(q) = dV/dq."""
    def potential_hessian(self, q: ArrayLike) -> FloatArray:
        """H[k, j] = d phi_k / d q_j."""
    def inverse_dynamics(self, q: ArrayLike, v: ArrayLike, a: ArrayLike) -> FloatArray:
        """D a + C v + g."""
    def forward_dynamics(self, q: ArrayLike, v: ArrayLike, tau: ArrayLike) -> FloatArray:
        """D^-1 (tau - C v - g)."""
    def kinetic_energy(self, q: ArrayLike, v: ArrayLike) -> Union[float, FloatArray]:
        """1/2 v^T D v (J)."""
    def potential_energy(self, q: ArrayLike) -> Union[float, FloatArray]:
        """V(q) (J), zero at the base height."""
    def coupling(self, samples: int = 32, tol: float = 1e-9, seed: int = 0) -> Coupling:
        """Sampled coupling analysis (relative tolerance tol)."""
    def joint_from_link_angles(
        self, theta: ArrayLike, theta_dot: ArrayLike, theta_ddot: ArrayLike
    ) -> tuple[list[float], list[float], list[float]]:
        """(q, qd, qdd) of this drive for absolute link angles (upper arm, forearm)."""
    def elbow_and_tool(self, q: ArrayLike) -> tuple[tuple[float, float], tuple[float, float]]:
        """Elbow and tool positions (m)."""

@final
class Coupling:
    """Result of a coupling analysis (indices 0-based; str() gives a summary)."""
    # BEGIN GENERATED lagrangian/coupling:Coupling: from src/python/lagrangian/coupling.rs by `python tests/python/test_stubs.py --write`
    @property
    def has_coriolis(self) -> bool:
        """Some equation has a Coriolis term c_ijk qd_i qd_j with i != j."""
    @property
    def has_centrifugal(self) -> bool:
        """Some equation has a centrifugal term c_iik qd_i^2."""
    @property
    def inertia_diagonal(self) -> bool:
        """D(q) is diagonal at every sample."""
    @property
    def inertia_constant(self) -> bool:
        """D does not depend on q."""
    @property
    def gravity_coupled(self) -> bool:
        """Some phi_k depends on another joint's coordinate."""
    @property
    def decoupled(self) -> bool:
        """Each equation involves only its own joint."""
    @property
    def nonzero_christoffel(self) -> list[tuple[int, int, int]]:
        """(i, j, k) of every c_ijk that is not identically zero."""
    @property
    def tol(self) -> float:
        """The relative tolerance used."""
    @property
    def samples(self) -> int:
        """Number of sampled configurations."""
    @property
    def decoupling_condition(self) -> Optional[float]:
        """Parallelogram only: m3 l2 lc3 - m4 l1 lc4 (kg m^2); None otherwise."""
    @property
    def coriolis_in_equation(self) -> list[bool]:
        """Per equation k: a Coriolis term is present."""
    @property
    def centrifugal_in_equation(self) -> list[bool]:
        """Per equation k: a centrifugal term is present."""
    @property
    def inertia_coupling(self) -> list[tuple[int, int]]:
        """(k, j), k < j, of off-diagonal inertia entries that are not identically zero."""
    @property
    def gravity_coupling(self) -> list[tuple[int, int]]:
        """(k, j), k != j, where phi_k depends on q_j."""
    @property
    def dof(self) -> int:
        """Number of coordinates."""
    # END GENERATED lagrangian/coupling:Coupling
    @property
    def balancing(self) -> dict[str, float]: ...
    @property
    def max_abs_christoffel(self) -> FloatArray: ...
    def to_dict(self) -> dict[str, Any]: ...

@final
class JointTrajectory:
    """Cubic or quintic joint-space polynomial from t0 to tf (holds its end values outside)."""
    # BEGIN GENERATED lagrangian/trajectory:JointTrajectory: from src/python/lagrangian/trajectory.rs by `python tests/python/test_stubs.py --write`
    @property
    def t0(self) -> float:
        """Start time."""
    @property
    def tf(self) -> float:
        """End time."""
    @property
    def dof(self) -> int:
        """Number of joints."""
    # END GENERATED lagrangian/trajectory:JointTrajectory
    @staticmethod
    def cubic(
        q0: ArrayLike, q1: ArrayLike, t0: float, tf: float, v0: Optional[ArrayLike] = None, v1: Optional[ArrayLike] = None
    ) -> JointTrajectory: ...
    @staticmethod
    def quintic(
        q0: ArrayLike,
        q1: ArrayLike,
        t0: float,
        tf: float,
        v0: Optional[ArrayLike] = None,
        v1: Optional[ArrayLike] = None,
        a0: Optional[ArrayLike] = None,
        a1: Optional[ArrayLike] = None,
    ) -> JointTrajectory: ...
    def evaluate(self, t: ArrayLike) -> tuple[FloatArray, FloatArray, FloatArray]:
        """(q, qd, qdd): (n,) each for scalar t, (N, n) for N times."""
    @property
    def coefficients(self) -> FloatArray:
        """(n, 6), in s = t - t0, lowest degree first."""

@final
class SimulationResult:
    """t (S,), q, v, tau (S, n), energy K + V (S,)."""
    # BEGIN GENERATED lagrangian/simulation_result:SimulationResult: from src/python/lagrangian/simulation_result.rs by `python tests/python/test_stubs.py --write`
    @property
    def evaluations(self) -> int:
        """Forward-dynamics evaluations."""
    @property
    def rejected(self) -> int:
        """Rejected steps (adaptive method)."""
    @property
    def method(self) -> str:
        """``"rk4"`` or ``"dopri5"``."""
    # END GENERATED lagrangian/simulation_result:SimulationResult
    @property
    def t(self) -> FloatArray: ...
    @property
    def q(self) -> FloatArray: ...
    @property
    def v(self) -> FloatArray: ...
    @property
    def tau(self) -> FloatArray: ...
    @property
    def energy(self) -> FloatArray: ...
    def __len__(self) -> int: ...

def simulate(
    system: Any,
    q0: ArrayLike,
    v0: ArrayLike,
    t1: float,
    torque: Optional[Any] = None,
    method: str = "dopri5",
    dt: float = 1e-3,
    t0: float = 0.0,
    rtol: float = 1e-9,
    atol: float = 1e-12,
    h_max: Optional[float] = None,
    max_steps: int = 1000000,
) -> SimulationResult:
    """Integrate the forward dynamics of a PlanarElbow, Robot or any object with dof,
    forward_dynamics, inverse_dynamics, kinetic_energy, potential_energy, under torque(t, q, v)
    (None: zero), with "rk4" (fixed step dt) or "dopri5" (adaptive Dormand-Prince 5(4))."""

def compare_drives(
    arms: Optional[Sequence[PlanarElbow]] = None, motion: Optional[JointTrajectory] = None, samples: int = 501
) -> list[dict[str, Any]]:
    """Torques of each arm for the same link motion: dicts with drive, t, q, tau, peak, rms,
    interaction_peak."""

def drives_default_motion() -> JointTrajectory:
    """The drive comparison's default motion (link angles, quintic over 1 s)."""

def coupling_points(dof: int, samples: int = 32, seed: int = 0, low: float = ..., high: float = ...) -> FloatArray:
    """The coupling analysis's sampled configurations, (samples, dof)."""

def coupling_from_samples(
    mass_matrix: ArrayLike, christoffel: ArrayLike, gravity: ArrayLike, gravity_jacobian: ArrayLike, tol: float = 1e-9
) -> Coupling:
    """Coupling analysis of sampled D (S, n, n), c (S, n, n, n), phi (S, n), dphi/dq (S, n, n)."""
