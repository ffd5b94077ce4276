"""What the viewer page draws, as JSON-ready dicts: the scene (once) and a state per q.

The scene: joints (names, types, limits), the frames, the visuals (URDF meshes and primitives
fixed in frames) or, where the robot has none, capsules from joint to joint, and the camera.
A state: every pose the page needs at q plus the readouts, all computed by the Rust core
(``fk_frames``, ``joint_poses``, ``fk``, ``jacobian``, ``singularity``); numpy only factors the
linear rows of J for the ellipsoid and writes roll-pitch-yaw for display.

What does not live here: HTTP (``server.py``), drawing (``static/viewer.js``).
"""

from __future__ import annotations

import math

import numpy as np

from .urdf_visuals import read_visuals

#: Half-range of a slider for a revolute joint without limits (rad), and for a prismatic one (m).
UNLIMITED_REVOLUTE = math.pi
UNLIMITED_PRISMATIC = 1.0


def slider_limits(robot) -> list[tuple[float, float]]:
    """(lo, hi) per joint: its limits, or +-pi (revolute) / +-1 m (prismatic) where unlimited."""
    out = []
    for t, lo, hi in zip(robot.joint_types, robot.lower_limits, robot.upper_limits):
        half = UNLIMITED_PRISMATIC if t == "prismatic" else UNLIMITED_REVOLUTE
        lo = float(lo) if math.isfinite(lo) else -half
        hi = float(hi) if math.isfinite(hi) else half
        out.append((lo, hi))
    return out


def default_q(robot) -> np.ndarray:
    """Zero, moved into the limits where zero lies outside them."""
    lim = np.array(slider_limits(robot))
    return np.clip(np.zeros(robot.dof), lim[:, 0], lim[:, 1])


def _flat(T) -> list[float]:
    return [float(x) for x in np.asarray(T, float).reshape(-1)]


def rpy(R) -> list[float]:
    """Roll, pitch, yaw (rad) with R = Rz(yaw) Ry(pitch) Rx(roll), as URDF writes them."""
    pitch = math.atan2(-R[2, 0], math.hypot(R[0, 0], R[1, 0]))
    if abs(math.cos(pitch)) < 1e-9:  # gimbal lock: put it all in yaw
        return [0.0, pitch, math.atan2(-R[0, 1], R[1, 1])]
    return [math.atan2(R[2, 1], R[2, 2]), pitch, math.atan2(R[1, 0], R[0, 0])]


class SceneBuilder:
    """The scene of one robot and its state at any q (see the module doc).

    ``urdf``: the URDF file the robot was loaded from, for its meshes; None draws capsules."""

    def __init__(self, robot, urdf: str | None = None):
        self.robot = robot
        self.urdf = urdf
        self.frame_names = list(robot.frame_names)
        self.warnings: list[str] = []
        self.visuals = []
        if urdf is not None:
            v = read_visuals(urdf, self.frame_names)
            self.visuals, self.warnings = v.visuals, v.warnings
        self.meshes: list[str] = []  # mesh files, served as /mesh/<index>
        self.limits = slider_limits(robot)
        q0 = default_q(robot)
        base = np.asarray(robot.base)[:3, 3]
        seg = np.reshape(self._segments(q0), (-1, 2, 3))
        # Reach: the length of the chain from the base to the end effector (no pose reaches
        # farther), or the farthest frame at q0 if that is more (trees, offsets).
        ee_joint = robot.frame_parents[self.frame_names.index(robot.end_effector)]
        chain = [len(seg) - 1]
        j = ee_joint
        while j >= 0:
            chain.append(j)
            j = robot.parents[j]
        chain_length = float(sum(np.linalg.norm(seg[i, 1] - seg[i, 0]) for i in chain))
        P = np.asarray(robot.fk_frames(q0))[:, :3, 3]
        far = float(np.max(np.linalg.norm(P - base, axis=1)))
        self.reach = max(chain_length, far, 0.1)
        self.center = base + [0.0, 0.0, 0.25 * self.reach]
        J = np.asarray(robot.jacobian(q0))[:3]
        smax = float(np.linalg.svd(J, compute_uv=False)[0]) if J.size else 0.0
        # Ellipsoid semi-axes are sigma_i * scale (m per m/s per unit joint rate): a quarter of
        # the reach at the start pose, then fixed, so the ellipsoid's growing and shrinking shows.
        self.ellipsoid_scale = 0.25 * self.reach / smax if smax > 1e-9 else 1.0

    def _segments(self, q) -> list[float]:
        """Capsule axes (x0, y0, z0, x1, y1, z1) from each joint's parent joint (or the base) to
        the joint, and from the end effector's joint to the end effector."""
        r = self.robot
        Jp = np.asarray(r.joint_poses(q))[:, :3, 3]
        base = np.asarray(r.base)[:3, 3]
        out: list[float] = []
        for i, p in enumerate(r.parents):
            a = base if p < 0 else Jp[p]
            out += [*map(float, a), *map(float, Jp[i])]
        ee = r.frame_names.index(r.end_effector)
        carrier = r.frame_parents[ee]
        a = base if carrier < 0 else Jp[carrier]
        out += [*map(float, a), *map(float, np.asarray(r.fk(q))[:3, 3])]
        return out

    def scene(self, mesh_url=None) -> dict:
        """The scene description. ``mesh_url(index)`` names mesh ``index`` for the page."""
        r = self.robot
        visuals = []
        for v in self.visuals:
            g = dict(v.geometry)
            if g["type"] == "mesh":
                if g["path"] not in self.meshes:
                    self.meshes.append(g["path"])
                i = self.meshes.index(g["path"])
                g = {"type": "mesh", "mesh": i, "format": g["format"], "scale": g["scale"],
                     "url": mesh_url(i) if mesh_url else None}
            visuals.append({"frame": self.frame_names.index(v.frame), "T": _flat(v.frame_from_visual),
                            "geometry": g, "color": v.color, "link": v.link})
        return {
            "name": r.name,
            "dof": r.dof,
            "joints": [{"name": n, "type": t, "lo": lo, "hi": hi}
                       for n, t, (lo, hi) in zip(r.joint_names, r.joint_types, self.limits)],
            "frames": self.frame_names,
            "end_effector": r.end_effector,
            "visuals": visuals,
            "axes_local": [[float(x) for x in a] for a in np.asarray(r.joint_axes)],
            "reach": self.reach,
            "center": [float(x) for x in self.center],
            "ellipsoid_scale": self.ellipsoid_scale,
            "warnings": self.warnings,
        }

    def state(self, q) -> dict:
        """Poses and readouts at q (see the module doc); q is checked by the Rust core."""
        r = self.robot
        q = np.asarray(q, dtype=float)
        ee = np.asarray(r.fk(q))
        rep = r.singularity(q)
        J = np.asarray(r.jacobian(q))
        # Velocity ellipsoid of the tool point: {J_v qdot : |qdot| <= 1} has semi-axes sigma_i
        # along the left singular vectors u_i of the linear rows J_v.
        U, s, _ = np.linalg.svd(J[:3])
        radii = np.zeros(3)
        radii[: len(s)] = s
        lost = []
        D = np.asarray(rep.lost_directions)
        rows = list(rep.rows)
        for k in range(D.shape[1] if D.ndim == 2 else 0):
            twist = np.zeros(6)
            twist[rows] = D[:, k]
            lost.append([float(x) for x in twist])
        causes = getattr(rep, "causes", None)
        if causes:
            cause_lines = [str(c) for c in causes]
        else:
            cause_lines = list(rep.notes) + list(rep.lost_descriptions)
        return {
            "q": [float(x) for x in q],
            "frames": [_flat(T) for T in np.asarray(r.fk_frames(q))],
            "joints": [_flat(T) for T in np.asarray(r.joint_poses(q))],
            "segments": self._segments(q),
            "ee": _flat(ee),
            "ee_position": [float(x) for x in ee[:3, 3]],
            "ee_rpy": rpy(ee[:3, :3]),
            "manipulability": float(r.manipulability(q)),
            "condition_number": _num(rep.condition_number),
            "singular_values": [float(x) for x in rep.singular_values],
            "rank": int(rep.rank),
            "singular": bool(rep.is_singular),
            "kind": rep.kind,
            "causes": cause_lines,
            "lost_directions": lost,
            "ellipsoid": {"axes": [[float(x) for x in U[:, i]] for i in range(3)],
                          "radii": [float(x) for x in radii]},
        }


def _num(x) -> float | str:
    x = float(x)
    return x if math.isfinite(x) else "inf"
