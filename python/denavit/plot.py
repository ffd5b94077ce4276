"""Pictures of robots (needs matplotlib: ``pip install denavit[plot]``).

* :func:`plot_arm` draws the arm at ``q``: links as lines between joint and frame origins, joints
  as markers with a short stroke along their axis, frames as red/green/blue (x/y/z) triads; in
  3D, or in its plane for planar arms (all joint axes parallel and the arm in one plane).
* :func:`plot_manipulability` adds the velocity (or force) manipulability ellipsoid of the
  end effector: the image of the unit ball of joint speeds under ``J_v`` (principal axes
  ``sqrt(eig(J_v J_v^T))``); the force ellipsoid has the inverse axes.
* :func:`singularity_map` / :func:`plot_singularity_map` scan two joints over a grid and map a
  measure of the Jacobian (Yoshikawa's manipulability, the smallest singular value or the inverse
  condition number); singular configurations are the zero set, drawn as a contour.
* :func:`torque_profile` / :func:`plot_torques` turn any trajectory into joint torques by inverse
  dynamics and draw them per joint, overlaying several profiles (for example drive arrangements)
  and the effort limits.

Every function takes ``ax`` (draw into existing axes) and ``out`` (save a PNG or any format
matplotlib knows) and returns the axes (or figure). Conventions as everywhere in denavit: SI,
radians, Jacobian rows ``[linear; angular]`` in world axes at the frame origin.
"""

from __future__ import annotations

from typing import Any, Callable, Mapping, Optional, Sequence, Union

import numpy as np

try:
    import matplotlib
    import matplotlib.pyplot as plt
except ImportError as e:  # pragma: no cover - only without matplotlib
    raise ImportError("denavit.plot needs matplotlib: pip install 'denavit[plot]' (or pip install matplotlib)") from e

__all__ = [
    "plot_arm",
    "plot_manipulability",
    "manipulability_ellipsoid",
    "singularity_map",
    "plot_singularity_map",
    "torque_profile",
    "plot_torques",
    "jacobian",
    "plane_of",
]

ProgressArg = Union[None, bool, Callable[[int, int], None]]


# ---- helpers ------------------------------------------------------------------------------------


def jacobian(robot, q, frame: Optional[str] = None) -> np.ndarray:
    """Geometric Jacobian (6, dof) (or (N, 6, dof)) of ``frame`` in world axes at the frame
    origin: ``robot.jacobian`` when the build has it, else central differences of FK (1e-9)."""
    if hasattr(robot, "jacobian"):
        return np.asarray(robot.jacobian(q, frame=frame))
    q = np.asarray(q, float)
    if q.ndim == 2:
        return np.stack([jacobian(robot, qi, frame) for qi in q])
    h = 1e-6
    n = robot.dof
    t0 = robot.fk(q, frame=frame)
    qs = np.concatenate([q + h * np.eye(n), q - h * np.eye(n)])
    ts = robot.fk(qs, frame=frame)
    tp, tm = ts[:n], ts[n:]
    j = np.zeros((6, n))
    j[:3] = ((tp[:, :3, 3] - tm[:, :3, 3]) / (2 * h)).T
    w = np.einsum("kij,jl->kil", (tp[:, :3, :3] - tm[:, :3, :3]) / (2 * h), t0[:3, :3].T)
    j[3:] = np.stack([w[:, 2, 1], w[:, 0, 2], w[:, 1, 0]])
    return j


def _world_axes(robot, q) -> tuple[np.ndarray, np.ndarray]:
    """Joint origins (dof, 3) and unit axes (dof, 3) in world coordinates at q."""
    poses = robot.joint_poses(q)
    axes = np.einsum("kij,kj->ki", poses[:, :3, :3], robot.joint_axes)
    return poses[:, :3, 3], axes


def plane_of(robot, q=None, tol: float = 1e-9) -> Optional[np.ndarray]:
    """For a planar arm, a (3, 3) basis ``[e1, e2, normal]`` of its plane of motion (every
    joint axis along ``normal`` for revolute joints, in the plane for prismatic ones, and every
    frame origin in one plane); None otherwise."""
    q = np.zeros(robot.dof) if q is None else np.asarray(q, float)
    origins, axes = _world_axes(robot, q)
    rev = np.array([t == "revolute" for t in robot.joint_types])
    if not rev.any():
        return None
    normal = axes[rev][0]
    if np.abs(np.cross(axes[rev], normal)).max() > tol or (len(axes[~rev]) and np.abs(axes[~rev] @ normal).max() > tol):
        return None
    pts = np.concatenate([origins, np.array([t[:3, 3] for t in robot.fk_all(q).values()])])
    if np.ptp(pts @ normal) > tol * (1 + np.abs(pts).max()):
        return None
    # A readable in-plane basis: the world axes closest to the plane.
    world = np.eye(3)
    order = np.argsort(np.abs(world @ normal))
    e1 = world[order[0]] - (world[order[0]] @ normal) * normal
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(normal, e1)
    if np.dot(e2, world[order[1]]) < 0:
        e2 = -e2
        normal = -normal
    return np.stack([e1, e2, normal])


def _save(fig, out):
    if out is not None:
        fig.savefig(out, dpi=120, bbox_inches="tight")


def _axes_for(ax, planar: bool):
    if ax is not None:
        return ax.figure, ax
    fig = plt.figure(figsize=(6.4, 5.6))
    ax = fig.add_subplot(111) if planar else fig.add_subplot(111, projection="3d")
    return fig, ax


def _set_equal_3d(ax, pts: np.ndarray) -> None:
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    c, r = 0.5 * (lo + hi), 0.5 * max((hi - lo).max(), 1e-3) * 1.1
    ax.set_xlim(c[0] - r, c[0] + r)
    ax.set_ylim(c[1] - r, c[1] + r)
    ax.set_zlim(c[2] - r, c[2] + r)
    ax.set_box_aspect((1, 1, 1))


# ---- the arm ------------------------------------------------------------------------------------


def plot_arm(
    robot,
    q,
    ax=None,
    frames: Union[bool, str, Sequence[str]] = True,
    frame_scale: Optional[float] = None,
    planar: Optional[bool] = None,
    color: str = "0.25",
    label: Optional[str] = None,
    title: Optional[str] = None,
    out: Optional[str] = None,
):
    """Draw ``robot`` at ``q``. ``frames``: True (base, DH link frames and the end effector; only
    base and end effector when there are more than 12 frames), "all", False, or a list of frame
    names. ``planar``: None decides (:func:`plane_of`), True forces the plane view, False 3D.
    Returns the axes."""
    q = np.asarray(q, float)
    basis = plane_of(robot, q) if planar in (None, True) else None
    if planar is True and basis is None:
        raise ValueError(f"plot_arm: {robot.name} is not planar at this q")
    is_planar = basis is not None
    fig, ax = _axes_for(ax, is_planar)
    poses = robot.fk_all(q)
    names = robot.frame_names
    parents = robot.frame_parents
    origins, axes = _world_axes(robot, q)
    world_frames = [n for n, p in zip(names, parents) if p < 0]
    root = poses[world_frames[0]][:3, 3] if world_frames else np.zeros(3)

    segments = []
    for i, p in enumerate(robot.parents):
        segments.append((origins[p] if p >= 0 else root, origins[i]))
    for n, p in zip(names, parents):
        if p >= 0:
            segments.append((origins[p], poses[n][:3, 3]))
    pts = np.concatenate([np.array([a for a, _ in segments] + [b for _, b in segments] + [root]).reshape(-1, 3), origins])
    reach = max(np.ptp(pts, axis=0).max(), 1e-3)
    s = frame_scale if frame_scale is not None else 0.12 * reach

    proj = (lambda x: np.asarray(x) @ basis[:2].T) if is_planar else (lambda x: np.asarray(x))

    def line(a, b, **kw):
        a, b = proj(a), proj(b)
        ax.plot(*[[a[k], b[k]] for k in range(len(a))], **kw)

    first = True
    for a, b in segments:
        if np.linalg.norm(b - a) > 1e-12:
            line(a, b, color=color, lw=3.5, solid_capstyle="round", label=label if first else None, zorder=2)
            first = False
    for i, (o, z) in enumerate(zip(origins, axes)):
        rev = robot.joint_types[i] == "revolute"
        po = proj(o)
        style = dict(s=60 if rev else 50, marker="o" if rev else "s", color="tab:orange", edgecolor="k", zorder=4)
        if not is_planar:
            style["depthshade"] = False
        ax.scatter(*po, **style)
        if not is_planar or not rev:
            line(o - 0.35 * s * z, o + 0.35 * s * z, color="tab:orange", lw=2, zorder=3)

    if frames is True:
        show = names if len(names) <= 12 else [n for n in (world_frames[:1] + [robot.end_effector]) if n in poses]
    elif frames == "all":
        show = names
    elif frames:
        show = list(frames)
    else:
        show = []
    for n in show:
        t = poses[n]
        for k, c in enumerate(("r", "g", "b")):
            line(t[:3, 3], t[:3, 3] + s * t[:3, k], color=c, lw=1.5, zorder=5)
        if n in (robot.end_effector,) or n in world_frames[:1]:
            p = proj(t[:3, 3] + 0.15 * s)
            ax.text(*p, n, fontsize=8)

    if is_planar:
        ax.set_aspect("equal", adjustable="datalim")
        lbl = "xyz"
        ax.set_xlabel(_axis_name(basis[0], lbl))
        ax.set_ylabel(_axis_name(basis[1], lbl))
        ax.grid(True, alpha=0.3)
    else:
        ax.set_xlabel("x (m)")
        ax.set_ylabel("y (m)")
        ax.set_zlabel("z (m)")
        tips = np.concatenate([pts, np.array([poses[n][:3, 3] for n in show]).reshape(-1, 3)])
        _set_equal_3d(ax, tips)
    ax.set_title(title if title is not None else f"{robot.name} at q = {np.array2string(q, precision=2, suppress_small=True)}", fontsize=9)
    _save(fig, out)
    return ax


def _axis_name(e, lbl="xyz") -> str:
    k = int(np.argmax(np.abs(e)))
    if abs(abs(e[k]) - 1) < 1e-9:
        return ("-" if e[k] < 0 else "") + lbl[k] + " (m)"
    return "in-plane (m)"


# ---- manipulability -----------------------------------------------------------------------------


def manipulability_ellipsoid(robot, q, frame: Optional[str] = None, kind: str = "velocity"):
    """(centre (3,), radii (3,), axes (3, 3) as columns) of the end-effector ellipsoid:
    velocity: ``{J_v qdot : |qdot| <= 1}``, radii ``sqrt(eig(J_v J_v^T))``; force: radii
    ``1 / sqrt(eig)`` (inf where singular)."""
    if kind not in ("velocity", "force"):
        raise ValueError("kind must be 'velocity' or 'force'")
    j = jacobian(robot, q, frame)[:3]
    w, v = np.linalg.eigh(j @ j.T)
    w = np.clip(w, 0.0, None)
    radii = np.sqrt(w) if kind == "velocity" else np.where(w > 1e-15, 1 / np.sqrt(np.maximum(w, 1e-300)), np.inf)
    return robot.fk(q, frame=frame)[:3, 3], radii, v


def plot_manipulability(robot, q, ax=None, frame: Optional[str] = None, kind: str = "velocity", scale: float = 1.0,
                        arm: bool = True, planar: Optional[bool] = None, out: Optional[str] = None, color: str = "tab:blue"):
    """The arm (unless ``arm=False``) with its manipulability ellipsoid at the end effector,
    radii times ``scale`` (m per rad/s for velocity). Planar arms get the ellipse in their plane.
    The title gives Yoshikawa's measure ``w = sqrt(det(J_v J_v^T))`` over the non-zero axes."""
    q = np.asarray(q, float)
    basis = plane_of(robot, q) if planar in (None, True) else None
    if arm:
        ax = plot_arm(robot, q, ax=ax, planar=basis is not None, frames=[robot.end_effector] if frame is None else [frame])
    else:
        fig, ax = _axes_for(ax, basis is not None)
    c, radii, v = manipulability_ellipsoid(robot, q, frame, kind)
    r = np.where(np.isfinite(radii), radii, 0.0) * scale
    nz = radii[np.isfinite(radii) & (radii > 1e-12)]
    w = float(np.prod(nz)) if len(nz) else 0.0
    if basis is not None:
        jp = basis[:2] @ jacobian(robot, q, frame)[:3]
        w2, v2 = np.linalg.eigh(jp @ jp.T)
        r2 = (np.sqrt(np.clip(w2, 0, None)) if kind == "velocity" else 1 / np.sqrt(np.maximum(w2, 1e-300))) * scale
        t = np.linspace(0, 2 * np.pi, 200)
        pts = (v2 @ np.stack([r2[0] * np.cos(t), r2[1] * np.sin(t)])).T + basis[:2] @ c
        ax.fill(pts[:, 0], pts[:, 1], color=color, alpha=0.25, zorder=1)
        ax.plot(pts[:, 0], pts[:, 1], color=color, lw=1.2, zorder=1)
        w = float(np.prod(r2 / scale)) if kind == "velocity" else w
    else:
        u, s_ = np.meshgrid(np.linspace(0, 2 * np.pi, 40), np.linspace(0, np.pi, 20))
        sph = np.stack([np.cos(u) * np.sin(s_), np.sin(u) * np.sin(s_), np.cos(s_)])
        e = np.einsum("ij,jkl->ikl", v * r, sph) + c[:, None, None]
        ax.plot_surface(e[0], e[1], e[2], color=color, alpha=0.25, linewidth=0)
        ax.plot_wireframe(e[0], e[1], e[2], color=color, alpha=0.3, linewidth=0.4, rstride=4, cstride=4)
        pts = e.reshape(3, -1).T
        lo, hi = np.array([ax.get_xlim(), ax.get_ylim(), ax.get_zlim()]).T
        _set_equal_3d(ax, np.concatenate([pts, lo[None], hi[None]]))
    ax.set_title(f"{robot.name}: {kind} manipulability ellipsoid (x{scale:g}), w = {w:.4g}", fontsize=9)
    _save(ax.figure, out)
    return ax


# ---- singularity map ----------------------------------------------------------------------------

MEASURES = ("manipulability", "min_singular", "inverse_condition")


def _rows(robot, rows: str) -> slice:
    if rows == "auto":
        rows = "all" if robot.dof >= 6 else "linear"
    return {"linear": slice(0, 3), "angular": slice(3, 6), "all": slice(0, 6)}[rows]


def singularity_map(
    robot,
    joints: Sequence[int] = (0, 1),
    q0=None,
    n: int = 101,
    ranges: Optional[Sequence[Sequence[float]]] = None,
    measure: str = "manipulability",
    rows: str = "auto",
    frame: Optional[str] = None,
    progress: ProgressArg = None,
):
    """Scan joints ``joints = (i, j)`` (0-based) over an ``n x n`` grid (default ranges: their
    limits, or [-pi, pi]) with the other joints at ``q0`` (default 0), and evaluate ``measure``
    of the Jacobian rows ``rows`` ("linear", "angular", "all"; "auto" = all for 6+ joints,
    linear otherwise) from the singular values s_1 >= ... >= s_k (k = min(rows, dof)):
    "manipulability" = s_1 ... s_k (Yoshikawa's sqrt(det J J^T) for a wide J), "min_singular" =
    s_k, "inverse_condition" = s_k / s_1. Returns (xs (n,), ys (n,), values (n, n) indexed
    [y, x]). ``progress``: True for a bar on stderr, or a callback ``f(done, total)``."""
    if measure not in MEASURES:
        raise ValueError(f"measure must be one of {MEASURES}")
    i, j = (int(k) for k in joints)
    if i == j or not (0 <= i < robot.dof and 0 <= j < robot.dof):
        raise ValueError(f"joints must be two different indices in 0..{robot.dof - 1}")
    q0 = np.zeros(robot.dof) if q0 is None else np.asarray(q0, float).copy()
    lim = []
    for k, r in zip((i, j), ranges or (None, None)):
        if r is not None:
            lim.append(tuple(r))
        else:
            lo, hi = robot.lower_limits[k], robot.upper_limits[k]
            lim.append((lo, hi) if np.isfinite(lo) and np.isfinite(hi) else (-np.pi, np.pi))
    xs, ys = np.linspace(*lim[0], n), np.linspace(*lim[1], n)
    sl = _rows(robot, rows)
    from .batch import progress_callback

    report = progress_callback(progress, "singularity map")
    values = np.empty((n, n))
    for row, y in enumerate(ys):
        qs = np.tile(q0, (n, 1))
        qs[:, i] = xs
        qs[:, j] = y
        s = np.linalg.svd(jacobian(robot, qs, frame)[:, sl, :], compute_uv=False)
        if measure == "manipulability":
            values[row] = np.prod(s, axis=1)
        elif measure == "min_singular":
            values[row] = s[:, -1]
        else:
            values[row] = s[:, -1] / np.maximum(s[:, 0], 1e-300)
        if report:
            report(row + 1, n)
    return xs, ys, values


def singular_set_causes(robot, joints, xs, ys, v, q0=None, frame=None, axes="all", samples: int = 8) -> list[str]:
    """Legend texts for a singularity map: the kind and causes of the singular configurations
    that :meth:`Robot.find_singularity` reaches from up to ``samples`` grid points in the
    near-singular set (below 1% of the largest value), distinct texts in order."""
    i, j = joints
    rows, cols = np.nonzero(v < 0.01 * v.max())
    if len(rows) == 0:
        return []
    pick = np.unique(np.linspace(0, len(rows) - 1, min(samples, len(rows))).astype(int))
    out: list[str] = []
    for k in pick:
        q = np.zeros(robot.dof) if q0 is None else np.asarray(q0, float).copy()
        q[i], q[j] = xs[cols[k]], ys[rows[k]]
        res = robot.find_singularity(q, frame=frame, axes=axes)
        r = res["report"]
        if res["converged"] and r.causes:
            text = f"{r.kind}: " + "; ".join(str(c) for c in r.causes)
            if text not in out:
                out.append(text)
    return out


def plot_singularity_map(robot, joints: Sequence[int] = (0, 1), ax=None, out: Optional[str] = None, degrees: bool = True,
                         **kwargs):
    """Draw :func:`singularity_map` (same keyword arguments) as a colour map with the
    near-singular set (below 1% of the largest value) outlined. Returns the axes."""
    xs, ys, v = singularity_map(robot, joints, **kwargs)
    if ax is None:
        fig, ax = plt.subplots(figsize=(6.4, 5.2))
    conv = np.degrees if degrees else (lambda x: x)
    unit = "deg" if degrees else "rad"
    i, j = joints
    kinds = robot.joint_types
    xu = unit if kinds[i] == "revolute" else "m"
    yu = unit if kinds[j] == "revolute" else "m"
    X = conv(xs) if kinds[i] == "revolute" else xs
    Y = conv(ys) if kinds[j] == "revolute" else ys
    m = ax.pcolormesh(X, Y, v, shading="auto", cmap="viridis")
    ax.figure.colorbar(m, ax=ax, label=kwargs.get("measure", "manipulability"))
    if v.max() > 0:
        ax.contour(X, Y, v, levels=[0.01 * v.max()], colors="r", linewidths=1.2)
        sl = _rows(robot, kwargs.get("rows", "auto"))
        axes = {0: "position", 3: "orientation"}[sl.start] if sl.stop - sl.start == 3 else "all"
        labels = singular_set_causes(robot, joints, xs, ys, v, kwargs.get("q0"), kwargs.get("frame"), axes)
        if labels:
            from matplotlib.lines import Line2D

            handles = [Line2D([], [], color="r", lw=1.2, label=t) for t in labels]
            ax.legend(handles=handles, loc="upper right", fontsize=7, framealpha=0.8)
    ax.set_xlabel(f"q{i + 1} {robot.joint_names[i]} ({xu})")
    ax.set_ylabel(f"q{j + 1} {robot.joint_names[j]} ({yu})")
    ax.set_title(f"{robot.name}: singularity map (red: < 1% of max)", fontsize=9)
    _save(ax.figure, out)
    return ax


# ---- torques ------------------------------------------------------------------------------------


def torque_profile(robot, t, q, qd=None, qdd=None) -> np.ndarray:
    """Joint torques (N, dof) along a trajectory sampled at times ``t`` (N,) with positions ``q``
    (N, dof), by inverse dynamics ``tau = D(q) qdd + C(q, qd) qd + g(q)`` (batched). Missing
    velocities and accelerations are differentiated from ``q`` (second-order finite differences,
    ``numpy.gradient``)."""
    t = np.asarray(t, float)
    q = np.asarray(q, float)
    if q.ndim != 2 or q.shape != (len(t), robot.dof):
        raise ValueError(f"q: expected shape ({len(t)}, {robot.dof}), got {q.shape}")
    qd = np.gradient(q, t, axis=0, edge_order=2) if qd is None else np.asarray(qd, float)
    qdd = np.gradient(qd, t, axis=0, edge_order=2) if qdd is None else np.asarray(qdd, float)
    return np.asarray(robot.inverse_dynamics(q, qd, qdd))


def plot_torques(
    t,
    tau: Union[np.ndarray, Mapping[str, np.ndarray]],
    names: Optional[Sequence[str]] = None,
    limits=None,
    title: Optional[str] = None,
    out: Optional[str] = None,
    units: Optional[Sequence[str]] = None,
):
    """Torque profiles against time, one panel per joint. ``tau`` is (N, dof) or a dict label ->
    (N, dof) to overlay several (drive arrangements, controllers). ``limits`` (dof,) draws +-limit
    where finite (``robot.effort_limits``). Returns the figure."""
    profiles = dict(tau) if isinstance(tau, Mapping) else {None: tau}
    profiles = {k: np.asarray(v, float) for k, v in profiles.items()}
    dof = next(iter(profiles.values())).shape[1]
    names = list(names) if names is not None else [f"joint {k + 1}" for k in range(dof)]
    fig, axes = plt.subplots(dof, 1, figsize=(7, 1.9 * dof + 0.6), sharex=True, squeeze=False)
    t = np.asarray(t, float)
    for k in range(dof):
        ax = axes[k, 0]
        for label, v in profiles.items():
            ax.plot(t, v[:, k], lw=1.4, label=label)
        if limits is not None and np.isfinite(limits[k]):
            for sgn in (1, -1):
                ax.axhline(sgn * limits[k], color="r", ls="--", lw=0.8)
        ax.set_ylabel(f"{names[k]}\n({units[k] if units else 'N m'})", fontsize=8)
        ax.grid(True, alpha=0.3)
    if any(label is not None for label in profiles):
        axes[0, 0].legend(fontsize=8, loc="best")
    axes[-1, 0].set_xlabel("t (s)")
    fig.suptitle(title or "joint torques", fontsize=10)
    fig.tight_layout()
    _save(fig, out)
    return fig
