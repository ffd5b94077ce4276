"""The ``<visual>`` elements of a URDF file, read with ``xml.etree`` for the viewer.

The Rust loader keeps kinematics and inertia only, so the geometry to draw is read here from the
file the robot was loaded from. Each visual is attached to a denavit frame (a URDF link name);
a link that is not a frame (merged by a fixed joint) is placed through the chain of fixed-joint
origins up to the nearest link that is. Mesh files are resolved from ``package://``, ``file://``,
relative and absolute names (see :func:`resolve_mesh`).

What does not live here: drawing (``viewer/static/viewer.js``), the server (``server.py``).
"""

from __future__ import annotations

import os
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field

import numpy as np

#: Mesh formats the page can draw (three.js loaders shipped in ``static/``).
MESH_FORMATS = ("stl", "obj", "dae")


@dataclass
class Visual:
    """One drawable piece: a mesh file or a primitive, fixed in frame ``frame``.

    ``frame_from_visual`` (4, 4) places the geometry in the frame; ``geometry`` is one of
    ``{"type": "mesh", "path": str, "format": "stl"|"obj"|"dae", "scale": [3]}``,
    ``{"type": "box", "size": [3]}``, ``{"type": "cylinder", "radius", "length"}`` (axis z, as in
    URDF), ``{"type": "sphere", "radius"}``; ``color`` RGBA in 0..1 or None (the mesh's own)."""

    frame: str
    frame_from_visual: np.ndarray
    geometry: dict
    color: list[float] | None = None
    link: str = ""


@dataclass
class UrdfVisuals:
    """All visuals of a URDF and what could not be used (``warnings``, plain sentences)."""

    visuals: list[Visual] = field(default_factory=list)
    warnings: list[str] = field(default_factory=list)


def origin_matrix(el) -> np.ndarray:
    """4x4 of a URDF ``<origin xyz rpy>`` (R = Rz(yaw) Ry(pitch) Rx(roll)); identity if absent."""
    T = np.eye(4)
    if el is None:
        return T
    xyz = _floats(el.get("xyz", "0 0 0"), 3, "origin xyz")
    r, p, y = _floats(el.get("rpy", "0 0 0"), 3, "origin rpy")
    cr, sr, cp, sp, cy, sy = np.cos(r), np.sin(r), np.cos(p), np.sin(p), np.cos(y), np.sin(y)
    T[:3, :3] = [
        [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
        [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
        [-sp, cp * sr, cp * cr],
    ]
    T[:3, 3] = xyz
    return T


def _floats(text: str, n: int, what: str) -> list[float]:
    vals = [float(v) for v in text.split()]
    if len(vals) != n:
        raise ValueError(f"URDF {what} needs {n} numbers, got '{text}'")
    return vals


def package_roots(urdf_dir: str) -> list[str]:
    """Folders searched for ``package://NAME/...``: ROS_PACKAGE_PATH entries, AMENT_PREFIX_PATH
    and CMAKE_PREFIX_PATH ``share`` folders, then the URDF's folder and its ancestors."""
    roots: list[str] = []
    for var in ("ROS_PACKAGE_PATH",):
        roots += [p for p in os.environ.get(var, "").split(os.pathsep) if p]
    for var in ("AMENT_PREFIX_PATH", "CMAKE_PREFIX_PATH"):
        roots += [os.path.join(p, "share") for p in os.environ.get(var, "").split(os.pathsep) if p]
    d = os.path.abspath(urdf_dir)
    while True:
        roots.append(d)
        parent = os.path.dirname(d)
        if parent == d:
            break
        d = parent
    return roots


def resolve_mesh(filename: str, urdf_dir: str) -> str | None:
    """The file a URDF mesh name refers to, or None when it cannot be found.

    ``package://NAME/REST``: a folder called NAME (or holding a package.xml naming NAME) under a
    root of :func:`package_roots`, or the root itself when it is called NAME; then REST relative
    to each root (for packages whose folder has another name). ``file://ABS``, absolute and
    relative names (to the URDF's folder) as they are."""
    if filename.startswith("package://"):
        rest = filename[len("package://"):]
        name, _, rel = rest.partition("/")
        roots = package_roots(urdf_dir)
        for root in roots:
            for cand in (os.path.join(root, name), root):
                if os.path.basename(os.path.normpath(cand)) == name or _package_xml_names(cand, name):
                    path = os.path.join(cand, rel)
                    if os.path.isfile(path):
                        return path
        for root in roots:
            path = os.path.join(root, rel)
            if os.path.isfile(path):
                return path
        return None
    if filename.startswith("file://"):
        filename = filename[len("file://"):]
    path = filename if os.path.isabs(filename) else os.path.join(urdf_dir, filename)
    return path if os.path.isfile(path) else None


def _package_xml_names(folder: str, name: str) -> bool:
    px = os.path.join(folder, "package.xml")
    if not os.path.isfile(px):
        return False
    try:
        el = ET.parse(px).getroot().find("name")
    except ET.ParseError:
        return False
    return el is not None and (el.text or "").strip() == name


def read_visuals(urdf_path: str, frame_names: list[str]) -> UrdfVisuals:
    """The visuals of the URDF at ``urdf_path``, each attached to one of ``frame_names``."""
    root = ET.parse(urdf_path).getroot()
    urdf_dir = os.path.dirname(os.path.abspath(urdf_path))
    out = UrdfVisuals()
    frames = set(frame_names)
    materials = {m.get("name"): _rgba(m) for m in root.findall("material") if m.get("name")}
    # child link -> (parent link, parent_from_child at zero, joint type)
    parent_of = {}
    for j in root.findall("joint"):
        p, c = j.find("parent"), j.find("child")
        if p is None or c is None:
            continue
        parent_of[c.get("link")] = (p.get("link"), origin_matrix(j.find("origin")), j.get("type", ""), j.get("name"))

    def place(link: str):
        """(frame, frame_from_link) through fixed joints, or None."""
        T = np.eye(4)
        seen = set()
        while link not in frames:
            if link in seen or link not in parent_of:
                return None
            seen.add(link)
            parent, parent_from_child, jtype, _ = parent_of[link]
            if jtype != "fixed":
                return None
            T = parent_from_child @ T
            link = parent
        return link, T

    for link in root.findall("link"):
        name = link.get("name", "")
        visuals = link.findall("visual")
        if not visuals:
            continue
        placed = place(name)
        if placed is None:
            out.warnings.append(f"link '{name}': not a frame of the robot and not fixed to one; its visuals are not drawn")
            continue
        frame, frame_from_link = placed
        for v in visuals:
            geom_el = v.find("geometry")
            if geom_el is None or len(geom_el) == 0:
                continue
            try:
                geometry = _geometry(geom_el[0], urdf_dir, name, out.warnings)
                T = frame_from_link @ origin_matrix(v.find("origin"))
            except ValueError as e:
                out.warnings.append(f"link '{name}': {e}; visual not drawn")
                continue
            if geometry is None:
                continue
            mat = v.find("material")
            color = None
            if mat is not None:
                color = _rgba(mat)
                if color is None:
                    color = materials.get(mat.get("name"))
            out.visuals.append(Visual(frame=frame, frame_from_visual=T, geometry=geometry, color=color, link=name))
    return out


def _rgba(mat) -> list[float] | None:
    c = mat.find("color")
    if c is None or c.get("rgba") is None:
        return None
    try:
        return _floats(c.get("rgba"), 4, "color rgba")
    except ValueError:
        return None


def _geometry(g, urdf_dir: str, link: str, warnings: list[str]) -> dict | None:
    if g.tag == "mesh":
        filename = g.get("filename", "")
        fmt = filename.rsplit(".", 1)[-1].lower() if "." in filename else ""
        if fmt not in MESH_FORMATS:
            warnings.append(f"link '{link}': mesh '{filename}' is not {', '.join(MESH_FORMATS).upper()}; not drawn")
            return None
        path = resolve_mesh(filename, urdf_dir)
        if path is None:
            warnings.append(f"link '{link}': mesh '{filename}' not found (searched ROS_PACKAGE_PATH and the URDF's folders)")
            return None
        scale = _floats(g.get("scale", "1 1 1"), 3, "mesh scale")
        return {"type": "mesh", "path": path, "format": fmt, "scale": scale}
    if g.tag == "box":
        return {"type": "box", "size": _floats(g.get("size", ""), 3, "box size")}
    if g.tag == "cylinder":
        return {"type": "cylinder", "radius": float(g.get("radius", "0")), "length": float(g.get("length", "0"))}
    if g.tag == "sphere":
        return {"type": "sphere", "radius": float(g.get("radius", "0"))}
    warnings.append(f"link '{link}': geometry <{g.tag}> is not drawn")
    return None
