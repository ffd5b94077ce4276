"""Singularity causes and kinds on URDF robots (UR5, UR10, Panda), the unit-free verdict on
scaled URDFs, and the dynamic measures against their definitions computed with numpy from
Pinocchio's J and M. Singular configurations are derived from the joint axes as lines."""

from __future__ import annotations

import re

import numpy as np
import pytest

import denavit as dv
from conftest import erd_urdf, pin_q


def lines(robot, q):
    """(points, unit directions) of the joint axes in world coordinates."""
    poses = robot.joint_poses(q)
    z = np.einsum("nij,nj->ni", poses[:, :3, :3], robot.joint_axes)
    return poses[:, :3, 3], z / np.linalg.norm(z, axis=1)[:, None]


def meet(o, z, a, b):
    """The point where axes a and b meet."""
    w = o[a] - o[b]
    c = z[a] @ z[b]
    d, e = z[a] @ w, z[b] @ w
    s = (c * e - d) / (1 - c * c)
    t = (e - c * d) / (1 - c * c)
    pa, pb = o[a] + s * z[a], o[b] + t * z[b]
    assert np.linalg.norm(pa - pb) < 1e-9
    return pa


def root(f, lo, hi, n=400):
    xs = np.linspace(lo, hi, n)
    fs = [f(x) for x in xs]
    for k in range(n - 1):
        if np.sign(fs[k]) != np.sign(fs[k + 1]):
            a, b = xs[k], xs[k + 1]
            for _ in range(100):
                m = 0.5 * (a + b)
                if np.sign(f(a)) == np.sign(f(m)):
                    a = m
                else:
                    b = m
            return 0.5 * (a + b)
    raise AssertionError("no root")


def cause(rep, joints, relation):
    for c in rep.causes:
        if c.joints == tuple(joints) and c.relation == relation:
            return c
    raise AssertionError(f"no {relation} cause on {joints}: {rep}")


def ur_families(robot):
    """Wrist, elbow and shoulder of a UR arm (any joint zero): checks kind and causes."""
    base = np.array([0.3, -1.0, 1.2, 0.4, 0.9, 0.5])
    q = base.copy()
    q[4] = 0.0
    for x in (0.0, np.pi):
        q[4] = x
        zz = lines(robot, q)[1]
        if np.linalg.norm(np.cross(zz[5], zz[1])) < 1e-9:
            break
    else:
        raise AssertionError("no q5 aligning axes 2 and 6")
    r = robot.singularity(q)
    assert (r.is_singular, r.rank, r.generic_rank, r.kind) == (True, 5, 6, "wrist"), str(r)
    c = cause(r, [1, 2, 3, 5], "parallel")
    assert str(c) == "the axes of joints 2, 3, 4 and 6 are parallel"
    # Elbow: the parallel axes 2, 3, 4 in one plane: (o3 - o2) x (o4 - o2) . z2 = 0.
    def elbow(x):
        qq = base.copy()
        qq[2] = x
        o, z = lines(robot, qq)
        return np.cross(o[2] - o[1], o[3] - o[1]) @ z[1]
    q3 = root(elbow, -0.5, 0.5)
    qq = base.copy()
    qq[2] = q3
    r = robot.singularity(qq)
    assert (r.is_singular, r.kind) == (True, "elbow"), str(r)
    cause(r, [1, 2, 3], "coplanar")
    # Shoulder: the point where axes 5 and 6 meet in the plane of axes 1 and 2.
    def shoulder(x):
        qq = base.copy()
        qq[1] = x
        o, z = lines(robot, qq)
        return (meet(o, z, 4, 5) - meet(o, z, 0, 1)) @ np.cross(z[0], z[1])
    q2 = root(shoulder, -np.pi, 0.0)
    qq = base.copy()
    qq[1] = q2
    r = robot.singularity(qq)
    assert (r.is_singular, r.kind) == (True, "shoulder"), str(r)
    c = cause(r, range(6), "point_in_plane")
    assert (c.point_joints, c.axes) == ((4, 5), (0, 1))
    assert "cause: the point where the axes of joints 5 and 6 meet" in str(r)
    return q, qq


@pytest.mark.parametrize("name", ["ur5", "ur10"])
def test_ur_urdf_families(name):
    ur_families(dv.Robot.from_urdf(erd_urdf(name)))


def test_ur5_builtin_families():
    ur_families(dv.models.ur5())


def test_spherical_wrist_families_in_python():
    for robot, q in [(dv.models.puma560(), [0.2, 0.4, -0.3, 0.5, 0.0, 0.7]),
                     (dv.models.stanford(), [0.2, 0.4, 0.5, 0.5, 0.0, 0.7]),
                     (dv.models.elbow_spherical_wrist(), [0.3, 0.7, -1.1, 0.4, 0.0, -0.6])]:
        r = robot.singularity(q)
        assert r.kind == "wrist"
        c = cause(r, [3, 5], "collinear")
        assert str(c) == "the axes of joints 4 and 6 are collinear"
        assert c.joint_names == [robot.joint_names[3], robot.joint_names[5]]
        assert r.to_dict()["causes"][0]["relation"] == "collinear"


@pytest.mark.parametrize("name", ["ur5", "ur10", "panda"])
def test_random_configurations_have_no_cause(name):
    robot = dv.Robot.from_urdf(erd_urdf(name))
    rng = np.random.default_rng(5)
    lo, hi = np.maximum(robot.lower_limits, -np.pi), np.minimum(robot.upper_limits, np.pi)
    for q in rng.uniform(lo, hi, (20, robot.dof)):
        r = robot.singularity(q)
        assert not r.is_singular and r.kind == "none" and r.causes == [], str(r)


def scaled_urdf(path, s):
    """The URDF with every joint origin's xyz (and prismatic limits: none here) scaled by s."""
    text = open(path).read()

    def origin(m):
        xyz = [float(x) * s for x in m.group(2).split()]
        return f'{m.group(1)}"{" ".join(repr(x) for x in xyz)}"'

    return re.sub(r'(<origin[^>]*?xyz=)"([^"]*)"', origin, text)


@pytest.mark.parametrize("name", ["ur5", "ur10"])
def test_scaled_urdf_gives_the_same_verdict(name):
    path = erd_urdf(name)
    robots = [dv.Robot.from_urdf_string(scaled_urdf(path, s)) for s in (1e-3, 1.0, 1e3)]
    wrist, shoulder = ur_families(robots[1])
    for q in [wrist, shoulder]:
        for dq in (0.0, 1e-7, 0.7):
            qq = np.array(q, dtype=float)
            qq[4 if q is wrist else 1] += dq
            v = [(r.rank, r.is_singular, r.kind, [(c.joints, c.relation) for c in r.causes])
                 for r in (rb.singularity(qq) for rb in robots)]
            assert v[0] == v[1] == v[2], (q, dq, v)
            if dq != 1e-7:
                assert v[1][1] == (dq == 0.0)
    lengths = [r.singularity(wrist).characteristic_length for r in robots]
    np.testing.assert_allclose(lengths, np.array([1e-3, 1.0, 1e3]) * lengths[1], rtol=1e-12)


def test_panda_search_finds_explained_singularities():
    robot = dv.Robot.from_urdf(erd_urdf("panda"))
    found = 0
    for q0 in ([0.1, 0.05, 0.2, -1.5, 0.3, 1.8, 0.4], [0.2, 0.4, -0.1, -2.0, 0.1, 0.05, 0.3]):
        res = robot.find_singularity(q0 + [0.01, 0.01], frame="panda_hand")  # fingers last
        r = res["report"]
        if res["converged"]:
            found += 1
            assert r.rank < 6 and r.generic_rank == 6 and r.causes, str(r)
            assert r.self_motion_dimension == robot.dof - r.rank
            assert "self-motion dimension" in str(r)
    assert found >= 1


def pin_jm(path, robot, q, frame):
    pin = pytest.importorskip("pinocchio")
    model = pin.buildModelFromUrdf(path)
    data = model.createData()
    qp = pin_q(model, robot.joint_names, q)
    cols = [model.joints[model.getJointId(n)].idx_v for n in robot.joint_names]
    pin.computeJointJacobians(model, data, qp)
    pin.updateFramePlacements(model, data)
    fid = model.getFrameId(frame)
    j = pin.getFrameJacobian(model, data, fid, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)[:, cols]
    m = pin.crba(model, data, qp)
    m = np.triu(m) + np.triu(m, 1).T
    return j, m[np.ix_(cols, cols)]


@pytest.mark.parametrize("name", ["ur5", "panda"])
def test_dynamic_measures_against_their_definitions(name):
    path = erd_urdf(name)
    robot = dv.Robot.from_urdf(path)
    rng = np.random.default_rng(8)
    lo, hi = np.maximum(robot.lower_limits, -np.pi), np.minimum(robot.upper_limits, np.pi)
    qs = rng.uniform(lo, hi, (4, robot.dof))
    frame = robot.end_effector
    for q in qs:
        j, m = pin_jm(path, robot, q, frame)
        for axes, rows in (("all", slice(0, 6)), ("position", slice(0, 3)), ([0, 1, 5], [0, 1, 5])):
            ja = j[rows]
            s = np.linalg.svd(ja, compute_uv=False)
            np.testing.assert_allclose(robot.manipulability(q, axes=axes), np.sqrt(np.linalg.det(ja @ ja.T)),
                                       rtol=1e-9)
            np.testing.assert_allclose(robot.manipulability(q, axes=axes, method="invcondition"), s[-1] / s[0],
                                       rtol=1e-9)
            np.testing.assert_allclose(robot.manipulability(q, axes=axes, method="minsingular"), s[-1], rtol=1e-9)
            ji = np.linalg.pinv(j)
            mx = (ji.T @ m @ ji)[np.ix_(np.arange(6)[rows], np.arange(6)[rows])]
            e = np.linalg.eigvalsh(mx)
            np.testing.assert_allclose(robot.manipulability(q, axes=axes, method="asada"), e.min() / e.max(),
                                       rtol=1e-7)
        lam = np.linalg.inv(j @ np.linalg.solve(m, j.T))
        np.testing.assert_allclose(robot.operational_space_inertia(q), lam, rtol=1e-7,
                                   atol=1e-9 * np.abs(lam).max())
    # batched like the rest
    w = robot.manipulability(qs, method="asada")
    assert w.shape == (4,)
    np.testing.assert_allclose(w, [robot.manipulability(q, method="asada") for q in qs])
    assert robot.operational_space_inertia(qs).shape == (4, 6, 6)
    with pytest.raises(ValueError, match="method"):
        robot.manipulability(qs[0], method="nope")


def test_dynamic_measures_at_a_singularity():
    robot = dv.models.puma560()
    q = [0.2, 0.4, -0.3, 0.5, 0.0, 0.7]
    assert robot.manipulability(q, method="asada") == 0.0  # rank J < 6, as the Toolbox
    assert robot.manipulability(q, method="minsingular") < 1e-12
    lam = robot.operational_space_inertia(q)
    assert np.all(np.isfinite(lam))
    # the pseudo-inverse of A = J M^-1 J^T: A Lambda A = A
    j, m = robot.jacobian(q), robot.mass_matrix(q)
    a = j @ np.linalg.solve(m, j.T)
    np.testing.assert_allclose(a @ lam @ a, a, atol=1e-8 * np.abs(a).max())


def test_against_the_toolbox_where_installed():
    rtb = pytest.importorskip("roboticstoolbox")
    puma = rtb.models.DH.Puma560()
    robot = dv.models.puma560()
    q = np.array([0.2, 0.4, -0.3, 0.5, 0.9, 0.7])
    for method in ("yoshikawa", "invcondition", "minsingular"):
        np.testing.assert_allclose(robot.manipulability(q, method=method),
                                   puma.manipulability(q, method=method), rtol=1e-6)
    # asada: the Toolbox's Puma without motor inertia has our mass matrix; compared with J given
    # (the Toolbox's call without J, which goes through its ETS, returned 1.08e-6 instead of
    # 1.99e-6 at this q with Toolbox 1.5.0; its definition applied to its own jacob0 agrees)
    bare = puma.nofriction()
    for link in bare.links:
        link.Jm = 0.0
    np.testing.assert_allclose(bare.inertia(q), robot.mass_matrix(q), atol=1e-12)
    np.testing.assert_allclose(robot.manipulability(q, method="asada"),
                               bare.manipulability(q, J=bare.jacob0(q), method="asada"), rtol=1e-6)


def test_singularity_map_legend_and_cli_show_causes(tmp_path):
    plot = pytest.importorskip("denavit.plot")
    ax = plot.plot_singularity_map(dv.models.planar_2r(), (0, 1), n=21, out=str(tmp_path / "map.png"))
    texts = [t.get_text() for t in ax.get_legend().get_texts()]
    assert "translational: the frame origin lies in the plane of the axes of joints 1 and 2" in texts, texts
    from denavit.commands import singularities

    robot = dv.models.puma560()
    q = [0.2, 0.4, -0.3, 0.5, 0.3, 0.7]
    scan = robot.manipulability_scan(q, joints=[4], grid=21)
    kinds = singularities.locus_kinds(robot, q, scan)
    assert "wrist" in kinds
    assert singularities.kind_label(scan, kinds, "wrist") == "wrist singularity: the axes of joints 4 and 6 are collinear"
