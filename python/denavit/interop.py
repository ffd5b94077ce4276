"""Models to and from Pinocchio and the Robotics Toolbox for Python.

Attached to the classes by ``denavit/__init__.py``: ``Robot.to_pinocchio()``,
``Robot.from_pinocchio(model)``, ``Robot.from_toolbox(dh_robot)`` and
``DHLink.from_toolbox(a=, alpha=, d=, offset=, m=, r=, I=, ...)``. Pinocchio and the Toolbox
are optional: each is imported inside the function that needs it.

Every number crosses unchanged: the converters read and write the model's own arrays
(``Robot.to_parts`` / ``Robot.from_parts``), never text or re-derived transforms.

Inertia 6-vectors (the trap): denavit's ``inertia=(6,)`` is ``[ixx, iyy, izz, ixy, ixz, iyz]``,
the Toolbox's ``I=(6,)`` is ``[Ixx, Iyy, Izz, Ixy, Iyz, Ixz]`` (the last two swapped); see
:func:`toolbox_inertia_matrix` and :func:`denavit_inertia_matrix`.
"""

from __future__ import annotations

from typing import Any, Optional

import numpy as np

from . import _core

__all__ = [
    "to_pinocchio",
    "from_pinocchio",
    "from_toolbox",
    "dhlink_from_toolbox",
    "toolbox_inertia_matrix",
    "denavit_inertia_matrix",
]


def _import(module: str, package: str):
    import importlib

    try:
        return importlib.import_module(module)
    except ImportError as e:
        raise ImportError(
            f"this conversion needs the optional package '{package}' (pip install {package}): {e}"
        ) from e


# --- inertia orders ------------------------------------------------------------------------

def toolbox_inertia_matrix(I: Any) -> np.ndarray:  # noqa: E741 (the Toolbox's name)
    """The 3x3 inertia from the Toolbox's ``I``: a (3, 3) matrix, (3,) ``[Ixx, Iyy, Izz]`` or
    (6,) ``[Ixx, Iyy, Izz, Ixy, Iyz, Ixz]`` (the Toolbox's order: ``Link.I``'s setter)."""
    a = np.asarray(I, dtype=float)
    if a.shape == (3, 3):
        return a.copy()
    if a.shape == (3,):
        return np.diag(a)
    if a.shape == (6,):
        xx, yy, zz, xy, yz, xz = a
        return np.array([[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]])
    raise _core.DimensionError(
        f"I: expected (3, 3), (3,) or (6,) [Ixx, Iyy, Izz, Ixy, Iyz, Ixz], got shape {a.shape}"
    )


def denavit_inertia_matrix(inertia: Any) -> np.ndarray:
    """The 3x3 inertia from denavit's ``inertia=``: (3, 3), (3,) diagonal or (6,)
    ``[ixx, iyy, izz, ixy, ixz, iyz]`` (denavit's order, as a URDF ``<inertia>`` lists them)."""
    a = np.asarray(inertia, dtype=float)
    if a.shape == (3, 3):
        return a.copy()
    if a.shape == (3,):
        return np.diag(a)
    if a.shape == (6,):
        xx, yy, zz, xy, xz, yz = a
        return np.array([[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]])
    raise _core.DimensionError(
        f"inertia: expected (3, 3), (3,) or (6,) [ixx, iyy, izz, ixy, ixz, iyz], got shape {a.shape}"
    )


# --- Pinocchio -----------------------------------------------------------------------------

_AXES = {"X": (1.0, 0.0, 0.0), "Y": (0.0, 1.0, 0.0), "Z": (0.0, 0.0, 1.0)}


def to_pinocchio(self: "_core.Robot"):
    """The robot as a ``pinocchio.Model``: the same joints in the same order (Pinocchio joint
    ``i + 1`` is ``robot.joint_names[i]``, ``q`` is the same vector), joint placements, inertias
    (mass, centre of mass and inertia about it, in the joint frame), position, velocity and
    effort limits (+-inf stays +-inf), gravity, and every frame (``robot.frame_names``, as
    ``BODY`` frames; tool frames as ``OP_FRAME``), each on its joint with its placement.

    Axes along +x, +y, +z become ``JointModelRX/RY/RZ`` (``PX/PY/PZ``), any other axis
    ``JointModelRevoluteUnaligned`` (``PrismaticUnaligned``). Unlimited revolute joints stay
    one-angle joints (not Pinocchio's ``(cos, sin)`` continuous joints), so ``q`` maps 1:1.
    Every joint also gets its ``JOINT`` frame (as Pinocchio's URDF parser adds). Not carried:
    the DH table (Pinocchio has none), mimic relations, asymmetric Coulomb friction (symmetric
    friction goes to ``model.friction``, viscous to ``model.damping``, both ignored by Pinocchio's
    algorithms; ``armature`` to ``model.armature``, which they add as denavit does), the inertia of links welded to the world
    (it takes no part in the dynamics), and the default end effector (a Pinocchio model has none; ``from_pinocchio`` picks the same one
    back for serial arms)."""
    pin = _import("pinocchio", "pin")
    p = self.to_parts()
    model = pin.Model()
    model.name = p["name"]
    n = len(p["joint_names"])
    joint_frame = [0]  # Pinocchio frame id of each joint's JOINT frame; 0 is the universe
    for i in range(n):
        axis = p["joint_axes"][i]
        revolute = p["joint_types"][i] == "revolute"
        letter = next((k for k, v in _AXES.items() if tuple(axis) == v), None)
        if letter is not None:
            jm = getattr(pin, ("JointModelR" if revolute else "JointModelP") + letter)()
        elif revolute:
            jm = pin.JointModelRevoluteUnaligned(np.array(axis))
        else:
            jm = pin.JointModelPrismaticUnaligned(np.array(axis))
        placement = pin.SE3(p["joint_placements"][i])
        one = lambda key: np.array([p[key][i]])  # noqa: E731
        jid = model.addJoint(
            p["parents"][i] + 1,
            jm,
            placement,
            p["joint_names"][i],
            one("effort_limits"),
            one("velocity_limits"),
            one("lower_limits"),
            one("upper_limits"),
        )
        # The JOINT frame Pinocchio's URDF parser adds for every joint (the parent of its frames).
        model.addJointFrame(jid, joint_frame[p["parents"][i] + 1])
        joint_frame.append(len(model.frames) - 1)
        # Assigned last, not appended: adding a frame (even massless) sums inertias, and that sum
        # with an empty body can move the centre of mass by an ulp.
        model.inertias[jid] = pin.Inertia(float(p["masses"][i]), np.array(p["coms"][i]), np.array(p["inertias"][i]))
    for k, name in enumerate(p["frame_names"]):
        kind = pin.FrameType.OP_FRAME if p["frame_kinds"][k] == "tool" else pin.FrameType.BODY
        parent = p["frame_parents"][k] + 1
        frame = pin.Frame(name, parent, joint_frame[parent], pin.SE3(p["frame_placements"][k]), kind)
        model.addFrame(frame, False)
    model.gravity = pin.Motion(np.array(p["gravity"]), np.zeros(3))
    # Actuator terms, link side (one velocity per joint, so index i is Pinocchio's idx_v). Pinocchio's
    # rnea, crba and aba add the armature as denavit does; its damping and friction are data only
    # (its algorithms ignore them), written so that they travel; asymmetric Coulomb friction has
    # no Pinocchio field and is not written.
    model.armature = np.array(self.armature, dtype=float)
    model.damping = np.array(self.viscous_friction, dtype=float)
    coulomb = np.asarray(self.coulomb_friction, dtype=float)
    if np.array_equal(coulomb[:, 0], -coulomb[:, 1]):
        model.friction = coulomb[:, 0].copy()
    return model


def _pin_joint(pin, j, name: str):
    """(joint type, axis, continuous) of a Pinocchio joint model, or an error naming it."""
    short = j.shortname()
    simple = {
        "JointModelRX": ("revolute", "X", False),
        "JointModelRY": ("revolute", "Y", False),
        "JointModelRZ": ("revolute", "Z", False),
        "JointModelPX": ("prismatic", "X", False),
        "JointModelPY": ("prismatic", "Y", False),
        "JointModelPZ": ("prismatic", "Z", False),
        "JointModelRUBX": ("revolute", "X", True),
        "JointModelRUBY": ("revolute", "Y", True),
        "JointModelRUBZ": ("revolute", "Z", True),
    }
    if short in simple:
        t, letter, cont = simple[short]
        return t, np.array(_AXES[letter]), cont
    unaligned = {
        "JointModelRevoluteUnaligned": ("revolute", False),
        "JointModelRevoluteUnboundedUnaligned": ("revolute", True),
        "JointModelPrismaticUnaligned": ("prismatic", False),
    }
    if short in unaligned:
        t, cont = unaligned[short]
        return t, np.array(j.extract().axis, dtype=float), cont
    hint = ""
    if short == "JointModelFreeFlyer":
        hint = "; for a floating-base robot convert the model built without a root joint (pin.buildModelFromUrdf(path))"
    raise _core.UnsupportedJointError(
        f"joint '{name}' is a Pinocchio {short} (nq={j.nq}, nv={j.nv}); denavit models revolute and "
        f"prismatic joints only (JointModelR*/P*, RUB* and their Unaligned forms){hint}"
    )


def _unbounded(x: float) -> float:
    """Pinocchio's "no limit" (+-DBL_MAX, what ``addJoint`` without bounds sets) as +-inf."""
    x = float(x)
    return float(np.copysign(np.inf, x)) if abs(x) >= np.finfo(float).max else x


def from_pinocchio(model, end_effector: Optional[str] = None, name: Optional[str] = None) -> "_core.Robot":
    """A robot from a ``pinocchio.Model``: its joints in Pinocchio's order (``q`` is Pinocchio's
    for every joint except continuous ones), placements, inertias, limits, gravity and frames.

    Accepted joints: ``JointModelRX/RY/RZ``, ``PX/PY/PZ``, ``RevoluteUnaligned``,
    ``PrismaticUnaligned`` and the unbounded revolute joints ``RUBX/RUBY/RUBZ`` /
    ``RevoluteUnboundedUnaligned`` (Pinocchio's ``(cos, sin)`` pair becomes one unlimited angle).
    Anything else (free-flyer, spherical, planar, mimic, composite, ...) is refused with
    ``UnsupportedJointError`` naming the joint. Frames: every ``BODY``, ``OP_FRAME`` and
    ``SENSOR`` frame (a URDF model's links and added frames; ``JOINT`` and ``FIXED_JOINT``
    frames are Pinocchio's bookkeeping and are left out); ``OP_FRAME`` frames become tool frames,
    the first frame on the universe the base. ``end_effector`` defaults to denavit's rule (the
    last frame on the deepest joint). ``model.armature`` becomes ``robot.armature`` (both add it to
    the mass matrix diagonal). Joint friction and damping, which Pinocchio's algorithms ignore,
    are not applied (as ``from_urdf`` by default): non-zero values are dropped with a note in
    ``robot.warnings``. Limits of +-DBL_MAX (Pinocchio's "none") become +-inf."""
    pin = _import("pinocchio", "pin")
    if not isinstance(model, pin.Model):
        raise TypeError(f"from_pinocchio needs a pinocchio.Model, got {type(model).__name__}")
    joint_names, joint_types, axes, parents, placements = [], [], [], [], []
    masses, coms, inertias, lower, upper, vel, eff = [], [], [], [], [], [], []
    warnings, armature = [], []
    for jid in range(1, model.njoints):
        j = model.joints[jid]
        jname = model.names[jid]
        t, axis, continuous = _pin_joint(pin, j, jname)
        joint_names.append(jname)
        joint_types.append(t)
        axes.append(axis)
        parents.append(model.parents[jid] - 1)
        placements.append(model.jointPlacements[jid].homogeneous)
        inertia = model.inertias[jid]
        masses.append(inertia.mass)
        coms.append(np.array(inertia.lever))
        inertias.append(np.array(inertia.inertia))
        iq, iv = j.idx_q, j.idx_v
        if continuous:
            lower.append(-np.inf)
            upper.append(np.inf)
        else:
            lower.append(_unbounded(model.lowerPositionLimit[iq]))
            upper.append(_unbounded(model.upperPositionLimit[iq]))
        vel.append(_unbounded(model.velocityLimit[iv]))
        eff.append(_unbounded(model.effortLimit[iv]))
        armature.append(float(model.armature[iv]))
        for what in ("friction", "damping"):
            values = getattr(model, what, None)
            if values is not None and len(values) > iv and values[iv] != 0.0:
                warnings.append(f"joint '{jname}': Pinocchio {what} {values[iv]} dropped")
    frame_names, frame_parents, frame_placements, frame_kinds = [], [], [], []
    keep = {pin.FrameType.BODY: "link", pin.FrameType.OP_FRAME: "tool", pin.FrameType.SENSOR: "link"}
    have_base = False
    for f in model.frames:
        if f.type not in keep:
            continue
        if f.name in frame_names:
            raise _core.InvalidParameterError(
                f"frame '{f.name}': Pinocchio has two {f.type} / body frames of this name; denavit needs unique frame names"
            )
        kind = keep[f.type]
        if f.parentJoint == 0 and kind == "link" and not have_base:
            kind, have_base = "base", True
        frame_names.append(f.name)
        frame_parents.append(f.parentJoint - 1)
        frame_placements.append(f.placement.homogeneous)
        frame_kinds.append(kind)
    n = len(joint_names)
    nf = len(frame_names)
    robot = _core.Robot.from_parts(
        name=name if name is not None else (model.name or "pinocchio_model"),
        joint_names=joint_names,
        joint_types=joint_types,
        joint_axes=np.array(axes, dtype=float).reshape(n, 3),
        parents=parents,
        joint_placements=np.array(placements, dtype=float).reshape(n, 4, 4),
        masses=np.array(masses, dtype=float),
        coms=np.array(coms, dtype=float).reshape(n, 3),
        inertias=np.array(inertias, dtype=float).reshape(n, 3, 3),
        lower_limits=np.array(lower, dtype=float),
        upper_limits=np.array(upper, dtype=float),
        velocity_limits=np.array(vel, dtype=float),
        effort_limits=np.array(eff, dtype=float),
        frame_names=frame_names,
        frame_parents=frame_parents,
        frame_placements=np.array(frame_placements, dtype=float).reshape(nf, 4, 4),
        frame_kinds=frame_kinds,
        end_effector=end_effector,
        gravity=np.array(model.gravity.linear, dtype=float),
        warnings=warnings,
    )
    if any(armature):
        robot.armature = np.array(armature, dtype=float)
    return robot


# --- Robotics Toolbox ----------------------------------------------------------------------

#: denavit ``DHLink`` keyword -> Toolbox link attribute, for the motor parameters. Forwarded
#: only when this build's ``DHLink`` takes the keyword (see :func:`dhlink_from_toolbox`).
_MOTOR_KEYWORDS = {"motor_inertia": "Jm", "gear_ratio": "G", "viscous_friction": "B", "coulomb_friction": "Tc"}


def _dhlink_keywords() -> str:
    return getattr(_core.DHLink, "__text_signature__", None) or ""


def dhlink_from_toolbox(
    a: float = 0.0,
    alpha: float = 0.0,
    d: float = 0.0,
    offset: float = 0.0,
    theta: float = 0.0,
    sigma: int = 0,
    qlim: Any = None,
    m: Optional[float] = None,
    r: Any = None,
    I: Any = None,  # noqa: E741 (the Toolbox's name)
    name: Optional[str] = None,
    flip: bool = False,
    **motor: Any,
) -> "_core.DHLink":
    """A ``DHLink`` from the Toolbox's parameter names (``RevoluteDH``/``PrismaticDH``/
    ``...MDH`` and ``DHLink(d, alpha, theta, a, sigma, offset, qlim, m, r, I, ...)``).

    The Toolbox computes ``theta = q + offset`` for a revolute joint (its ``theta`` is ignored)
    and ``d = q + offset`` for a prismatic one (its ``d`` is ignored), so: revolute (``sigma=0``)
    gives denavit ``theta = offset``, ``d = d``; prismatic (``sigma=1``) gives ``theta = theta``,
    ``d = offset``. ``qlim=[lower, upper]`` becomes ``limits``; ``m``, ``r`` (centre of mass in
    link frame i) and ``I`` (about the centre of mass) become ``mass``, ``com``, ``inertia``.
    ``I`` in the Toolbox's order: (6,) ``[Ixx, Iyy, Izz, Ixy, Iyz, Ixz]`` (denavit's own
    ``inertia=(6,)`` is ``[ixx, iyy, izz, ixy, ixz, iyz]``), (3,) diagonal or (3, 3).
    The DH convention (the Toolbox's ``mdh``) belongs to the robot: pass
    ``convention="modified"`` to ``Robot.from_dh`` for ``RevoluteMDH``/``PrismaticMDH`` links.
    ``flip=True`` (joint turning the other way) has no DH-row equivalent and is refused.

    Motor parameters (``Jm``, ``G``, ``B``, ``Tc``) are forwarded to ``DHLink`` as
    ``motor_inertia``, ``gear_ratio``, ``viscous_friction``, ``coulomb_friction`` when this build's
    ``DHLink`` takes those keywords; otherwise they are ignored (denavit then models rigid links
    only, and ``rne``/``inertia`` of a Toolbox model with motors differ by ``G^2 Jm`` on the
    diagonal and the friction torques)."""
    if flip:
        raise _core.InvalidParameterError(
            f"link{' ' + repr(name) if name else ''}: flip=True (q enters as -q) has no DH-row equivalent in denavit"
        )
    if sigma not in (0, 1, False, True):
        raise _core.InvalidParameterError(f"sigma = {sigma!r}: 0 is revolute, 1 prismatic")
    prismatic = bool(sigma)
    kw: dict[str, Any] = dict(
        a=float(a),
        alpha=float(alpha),
        d=float(offset) if prismatic else float(d),
        theta=float(theta) if prismatic else float(offset),
        joint="prismatic" if prismatic else "revolute",
        name=name or None,
    )
    if qlim is not None:
        lo, hi = (float(x) for x in np.asarray(qlim, dtype=float).reshape(2))
        kw["limits"] = (lo, hi)
    if m is not None:
        kw["mass"] = float(m)
    if r is not None:
        kw["com"] = np.asarray(r, dtype=float).reshape(3)
    if I is not None:
        kw["inertia"] = toolbox_inertia_matrix(I)
    accepted = _dhlink_keywords()
    for ours, theirs in _MOTOR_KEYWORDS.items():
        value = motor.pop(theirs, motor.pop(ours, None))
        if value is not None and f"{ours}=" in accepted:
            kw[ours] = value
    unknown = set(motor) - {"Jm", "G", "B", "Tc"}
    if unknown:
        raise TypeError(f"DHLink.from_toolbox() got unexpected keyword arguments {sorted(unknown)}")
    return _core.DHLink(**kw)


def from_toolbox(rtb_robot: Any, name: Optional[str] = None) -> "_core.Robot":
    """A robot from a live Robotics Toolbox ``DHRobot`` (standard or modified DH): every link
    through :func:`dhlink_from_toolbox` (``a``, ``alpha``, ``d``, ``theta``, ``offset``,
    ``sigma``, ``qlim``, ``m``, ``r``, ``I``, ``name``), the robot's ``base`` and ``tool``
    (``SE3``), its ``gravity`` (the same convention as denavit's in Toolbox 1.x: the
    acceleration, ``[0, 0, -9.81]`` by default) and its name. The result has the Toolbox's
    ``fkine``, ``jacob0`` and, for links without motor parameters, its ``rne``, ``inertia`` and
    ``gravload``. Motor parameters: see :func:`dhlink_from_toolbox`. Toolbox ``Robot`` models
    built from URDF or ETS are refused (load their URDF with ``Robot.from_urdf``)."""
    links = getattr(rtb_robot, "links", None)
    mdh = getattr(rtb_robot, "mdh", None)
    if links is None or mdh is None or not all(hasattr(lk, "sigma") and hasattr(lk, "offset") for lk in links):
        raise _core.InvalidParameterError(
            f"{type(rtb_robot).__name__} is not a Toolbox DHRobot (links with sigma/offset and a robot "
            "with mdh); a URDF/ETS Toolbox Robot is read with denavit.Robot.from_urdf on its URDF file"
        )
    rows = []
    for k, lk in enumerate(links):
        if getattr(lk, "isflip", False):
            raise _core.InvalidParameterError(
                f"link {k + 1} ('{lk.name}'): flip=True (q enters as -q) has no DH-row equivalent in denavit"
            )
        motor = {t: getattr(lk, t) for t in ("Jm", "G", "B", "Tc") if hasattr(lk, t)}
        rows.append(
            dhlink_from_toolbox(
                a=lk.a, alpha=lk.alpha, d=lk.d, offset=lk.offset, theta=lk.theta, sigma=int(lk.sigma),
                qlim=lk.qlim, m=lk.m, r=lk.r, I=lk.I, name=lk.name or None, **motor,
            )
        )
    robot = _core.Robot.from_dh(
        rows,
        convention="modified" if mdh else "standard",
        base=np.asarray(rtb_robot.base.A, dtype=float),
        tool=np.asarray(rtb_robot.tool.A, dtype=float),
        name=name if name is not None else (rtb_robot.name or "toolbox_robot"),
    )
    robot.gravity = np.asarray(rtb_robot.gravity, dtype=float).reshape(3)
    return robot
