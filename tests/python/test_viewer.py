"""denavit.viewer: the scene and its states against the core, the server's endpoints, the URDF
visuals, the CLI, and the page in a real headless Chromium (software WebGL): the robot is drawn
where the camera should see it, the picture changes with display(q), and the page loads nothing
from the network.

Chromium tests skip when no chromium is installed, except under CI (``CI`` set), where .ci/run
installs Debian's chromium and a missing browser is a failure."""

from __future__ import annotations

import io
import json
import os
import re
import subprocess
import sys
import threading
import time
import urllib.error
import urllib.request

import numpy as np
import pytest

import denavit as dv
from chromium_cdp import Chromium, chromium_path
from conftest import erd_urdf
from denavit import cli
from denavit.viewer import SceneBuilder, Viewer, save_html, slider_limits
from denavit.viewer.urdf_visuals import origin_matrix, read_visuals, resolve_mesh

Q_PUMA = np.radians([20.0, 45.0, -80.0, 30.0, 40.0, 10.0])
Q_UR5 = np.array([0.5, -1.0, 1.2, -0.5, 1.0, 0.3])


# --- the scene and the states ------------------------------------------------------------------

def test_state_equals_the_core():
    robot = dv.models.by_name("puma560")
    s = SceneBuilder(robot).state(Q_PUMA)
    np.testing.assert_allclose(np.reshape(s["ee"], (4, 4)), robot.fk(Q_PUMA), atol=1e-12)
    np.testing.assert_allclose(np.reshape(s["frames"], (-1, 4, 4)), robot.fk_frames(Q_PUMA), atol=1e-12)
    np.testing.assert_allclose(np.reshape(s["joints"], (-1, 4, 4)), robot.joint_poses(Q_PUMA), atol=1e-12)
    assert s["manipulability"] == pytest.approx(robot.manipulability(Q_PUMA), rel=1e-12)
    rep = robot.singularity(Q_PUMA)
    assert s["singular"] == rep.is_singular is False
    np.testing.assert_allclose(s["singular_values"], rep.singular_values)
    # The ellipsoid: semi-axes sigma_i u_i of J_v; J_v J_v^T = sum sigma_i^2 u_i u_i^T.
    Jv = robot.jacobian(Q_PUMA)[:3]
    U = np.array(s["ellipsoid"]["axes"]).T
    r = np.array(s["ellipsoid"]["radii"])
    np.testing.assert_allclose(U @ np.diag(r**2) @ U.T, Jv @ Jv.T, atol=1e-12)


def test_rpy_readout_rebuilds_the_rotation():
    robot = dv.models.by_name("puma560")
    s = SceneBuilder(robot).state(Q_PUMA)
    # The readout's roll-pitch-yaw, put back through a URDF origin, is the tool's rotation.
    T = origin_matrix(_origin(s["ee_position"], s["ee_rpy"]))
    np.testing.assert_allclose(T, robot.fk(Q_PUMA), atol=1e-12)


def _origin(xyz, rpy):
    import xml.etree.ElementTree as ET

    return ET.fromstring(f'<origin xyz="{" ".join(map(repr, xyz))}" rpy="{" ".join(map(repr, rpy))}"/>')


def test_singular_state_has_causes_and_lost_directions():
    robot = dv.models.by_name("puma560")
    q = Q_PUMA.copy()
    q[4] = 0.0  # q5 = 0 aligns the axes of joints 4 and 6: a wrist singularity
    s = SceneBuilder(robot).state(q)
    rep = robot.singularity(q)
    assert s["singular"] and s["kind"] == rep.kind == "wrist"
    assert len(s["lost_directions"]) == len(rep.lost_descriptions) == 1
    lost = np.array(s["lost_directions"][0])
    # A lost direction is one the tool cannot move in: orthogonal to every column of J.
    np.testing.assert_allclose(lost @ robot.jacobian(q), 0.0, atol=1e-9)
    causes = getattr(rep, "causes", None)
    expected = [str(c) for c in causes] if causes else list(rep.notes) + list(rep.lost_descriptions)
    assert s["causes"] == expected and s["causes"]


def test_slider_limits():
    robot = dv.Robot.from_urdf(erd_urdf("ur5"))  # continuous-range joints: +-2 pi limits
    np.testing.assert_allclose(np.array(slider_limits(robot)), np.c_[robot.lower_limits, robot.upper_limits])
    pendulum = dv.Robot.from_urdf(erd_urdf("double_pendulum_continuous"))
    assert all(np.isinf(pendulum.lower_limits))
    assert slider_limits(pendulum) == [(-np.pi, np.pi)] * pendulum.dof


def test_capsules_run_joint_to_joint():
    robot = dv.models.by_name("puma560")
    seg = np.reshape(SceneBuilder(robot).state(Q_PUMA)["segments"], (-1, 2, 3))
    P = robot.joint_poses(Q_PUMA)[:, :3, 3]
    assert len(seg) == robot.dof + 1
    for i, p in enumerate(robot.parents):
        np.testing.assert_allclose(seg[i, 1], P[i])
        np.testing.assert_allclose(seg[i, 0], robot.base[:3, 3] if p < 0 else P[p])
    np.testing.assert_allclose(seg[-1], [P[5], robot.fk(Q_PUMA)[:3, 3]])


# --- URDF visuals ------------------------------------------------------------------------------

def test_ur5_meshes_found_and_attached():
    path = erd_urdf("ur5")
    robot = dv.Robot.from_urdf(path)
    v = read_visuals(path, robot.frame_names)
    assert v.warnings == []
    links = ["base_link", "shoulder_link", "upper_arm_link", "forearm_link", "wrist_1_link", "wrist_2_link", "wrist_3_link"]
    assert [x.frame for x in v.visuals] == links
    for x in v.visuals:
        assert x.geometry["format"] == "dae" and os.path.isfile(x.geometry["path"])
        assert x.geometry["path"].endswith(f"meshes/ur5/visual/{os.path.basename(x.geometry['path'])}")


URDF_TEMPLATE = """<robot name="toy">
  <material name="red"><color rgba="1 0 0 1"/></material>
  <link name="base"><visual><origin xyz="0 0 0.05"/><geometry><box size="0.2 0.2 0.1"/></geometry>
    <material name="red"/></visual></link>
  <joint name="j1" type="revolute"><parent link="base"/><child link="arm"/>
    <origin xyz="0 0 0.1"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <link name="arm">
    <inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>
    <visual><origin xyz="0.2 0 0" rpy="0 1.5707963 0"/><geometry><cylinder radius="0.03" length="0.4"/></geometry></visual>
    <visual><geometry><mesh filename="{mesh}" scale="0.001 0.001 0.001"/></geometry></visual>
    <visual><geometry><mesh filename="package://nowhere_pkg/missing.stl"/></geometry></visual>
    <visual><geometry><mesh filename="model.ply"/></geometry></visual>
  </link>
  <joint name="tool_joint" type="fixed"><parent link="arm"/><child link="tool"/>
    <origin xyz="0.4 0 0" rpy="0.3 -0.2 0.1"/></joint>
  <link name="tool"><visual><geometry><sphere radius="0.02"/></geometry></visual></link>
</robot>"""

STL_ASCII = """solid t
facet normal 0 0 1
outer loop
vertex 0 0 0
vertex 100 0 0
vertex 0 100 0
endloop
endfacet
endsolid t
"""


def _toy(tmp_path, mesh_name):
    pkg = tmp_path / "ws" / "toy_pkg"
    (pkg / "meshes").mkdir(parents=True)
    (pkg / "meshes" / "tri.stl").write_text(STL_ASCII)
    (pkg / "urdf").mkdir()
    urdf = pkg / "urdf" / "toy.urdf"
    urdf.write_text(URDF_TEMPLATE.replace("{mesh}", mesh_name))
    return urdf, pkg / "meshes" / "tri.stl"


@pytest.mark.parametrize("mesh_name", ["package://toy_pkg/meshes/tri.stl", "../meshes/tri.stl", "ABSOLUTE"])
def test_toy_visuals(tmp_path, mesh_name):
    stl = tmp_path / "ws" / "toy_pkg" / "meshes" / "tri.stl"
    urdf, stl = _toy(tmp_path, f"file://{stl}" if mesh_name == "ABSOLUTE" else mesh_name)
    robot = dv.Robot.from_urdf(urdf)
    v = read_visuals(str(urdf), robot.frame_names)
    kinds = [(x.link, x.geometry["type"]) for x in v.visuals]
    assert kinds == [("base", "box"), ("arm", "cylinder"), ("arm", "mesh"), ("tool", "sphere")]
    assert v.visuals[0].color == [1.0, 0.0, 0.0, 1.0]  # the named material
    mesh = v.visuals[2].geometry
    assert os.path.samefile(mesh["path"], stl) and mesh["scale"] == [0.001] * 3 and mesh["format"] == "stl"
    assert any("nowhere_pkg/missing.stl" in w and "not found" in w for w in v.warnings)
    assert any("model.ply" in w and "not STL, OBJ, DAE" in w for w in v.warnings)
    # Each visual is placed in its frame: the URDF origin, checked against the core's poses of
    # the frames (a fixed-joint origin with rpy, read by the Rust loader).
    np.testing.assert_allclose(v.visuals[0].frame_from_visual[:3, 3], [0, 0, 0.05])
    T = robot.fk_all(np.zeros(1))
    tool_frame = v.visuals[3]
    if tool_frame.frame == "tool":
        np.testing.assert_allclose(T["arm"] @ origin_matrix(_origin([0.4, 0, 0], [0.3, -0.2, 0.1])), T["tool"], atol=1e-12)


def test_package_path_from_environment(tmp_path, monkeypatch):
    urdf, stl = _toy(tmp_path, "package://toy_pkg/meshes/tri.stl")
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    (elsewhere / "toy.urdf").write_text(urdf.read_text())
    assert resolve_mesh("package://toy_pkg/meshes/tri.stl", str(elsewhere)) is None
    monkeypatch.setenv("ROS_PACKAGE_PATH", str(tmp_path / "ws"))
    assert os.path.samefile(resolve_mesh("package://toy_pkg/meshes/tri.stl", str(elsewhere)), stl)


# --- the server --------------------------------------------------------------------------------

def _get(url, host=None):
    req = urllib.request.Request(url, headers={"Host": host} if host else {})
    with urllib.request.urlopen(req, timeout=30) as r:
        return r.status, r.read()


def _post(url, body, ctype="application/json"):
    req = urllib.request.Request(url, data=json.dumps(body).encode(), method="POST", headers={"Content-Type": ctype})
    try:
        with urllib.request.urlopen(req, timeout=30) as r:
            return r.status, json.loads(r.read())
    except urllib.error.HTTPError as e:
        return e.code, json.loads(e.read())


def test_server_endpoints():
    path = erd_urdf("ur5")
    robot = dv.Robot.from_urdf(path)
    with Viewer(robot, open_browser=False, urdf=path) as v:
        assert v._httpd.server_address[0] == "127.0.0.1"
        assert v.url == f"http://127.0.0.1:{v.port}/"
        code, page = _get(v.url)
        assert code == 200 and b"static/three.min.js" in page
        scene = json.loads(_get(v.url + "api/scene")[1])
        assert [j["name"] for j in scene["joints"]] == robot.joint_names and len(scene["visuals"]) == 7
        # The mesh endpoint hands out exactly the scene's files.
        mesh = scene["visuals"][0]["geometry"]
        with open(v.builder.meshes[mesh["mesh"]], "rb") as f:
            assert _get(v.url + mesh["url"].lstrip("/"))[1] == f.read()
        for bad in ("mesh/99", "mesh/x", "static/../server.py", "static/viewer.html", "nothing"):
            with pytest.raises(urllib.error.HTTPError) as e:
                _get(v.url + bad)
            assert e.value.code == 404
        # A slider move: the readouts at q, computed by the core.
        code, m = _post(v.url + "api/q", {"q": Q_UR5.tolist()})
        assert code == 200 and m["version"] == v.version == 1
        s = m["state"]
        np.testing.assert_allclose(np.reshape(s["ee"], (4, 4)), robot.fk(Q_UR5), atol=1e-12)
        assert s["manipulability"] == pytest.approx(robot.manipulability(Q_UR5), rel=1e-12)
        np.testing.assert_allclose(v.q, Q_UR5)
        assert json.loads(_get(v.url + "api/state?after=0")[1]) == m
        # Bad input answers 400 with the core's message; other origins and non-JSON are refused.
        code, m = _post(v.url + "api/q", {"q": [0.0, 1.0]})
        assert code == 400 and "6" in m["error"] and "2" in m["error"]
        code, m = _post(v.url + "api/q", {"q": [0, 0, 0, 0, 0, float("nan")]})
        assert code == 400
        assert _post(v.url + "api/q", {"q": Q_UR5.tolist()}, ctype="text/plain")[0] == 415
        with pytest.raises(urllib.error.HTTPError) as e:
            _get(v.url + "api/scene", host="evil.example:80")
        assert e.value.code == 403
        assert v.version == 1


def test_long_poll_returns_on_display():
    robot = dv.models.by_name("puma560")
    with Viewer(robot, open_browser=False) as v:
        assert json.loads(_get(v.url + "api/state?after=-1")[1])["version"] == 0
        got = {}
        t = threading.Thread(target=lambda: got.update(json.loads(_get(v.url + "api/state?after=0")[1])))
        start = time.monotonic()
        t.start()
        time.sleep(0.3)
        assert t.is_alive()  # held back: nothing newer yet
        v.display(Q_PUMA)
        t.join(10)
        assert time.monotonic() - start < 5 and got["version"] == 1
        np.testing.assert_allclose(got["state"]["q"], Q_PUMA)
        # A trajectory: one state per row, played at the rate.
        Q = np.linspace(np.zeros(6), Q_PUMA, 5)
        v.display(Q, rate=10)
        m = json.loads(_get(v.url + "api/state?after=1")[1])
        assert m["rate"] == 10 and len(m["trajectory"]) == 5
        np.testing.assert_allclose(np.reshape(m["trajectory"][2]["ee"], (4, 4)), robot.fk(Q[2]), atol=1e-12)
        np.testing.assert_allclose(v.q, Q[-1])
        with pytest.raises(ValueError, match="rate"):
            v.display(Q, rate=0)
        with pytest.raises(dv.DimensionError):
            v.display(np.zeros(4))
    with pytest.raises(OSError):
        _get(v.url + "api/scene")  # closed


# --- the static page and the CLI ---------------------------------------------------------------

NETWORK_REF = re.compile(r"""(?:src|href|action)\s*=\s*["']?\s*(?:https?:)?//|url\(\s*["']?\s*(?:https?:)?//|"""
                         r"""(?:fetch|import|importScripts)\s*\(\s*["'](?:https?:)?//|@import""", re.I)


def test_static_files_ship_with_the_package():
    from denavit.viewer.page import SCRIPTS, STATIC_DIR, STATIC_FILES

    for name in sorted(STATIC_FILES | {"viewer.html", "THREE_LICENSE"}):
        assert os.path.isfile(os.path.join(STATIC_DIR, name)), name
    assert SCRIPTS[0] == "three.min.js" and 'REVISION="111"' in open(os.path.join(STATIC_DIR, "three.min.js")).read()


def test_static_page_is_self_contained(tmp_path):
    path = erd_urdf("ur5")
    robot = dv.Robot.from_urdf(path)
    out = save_html(robot, tmp_path / "ur5.html", Q_UR5, urdf=path)
    html = open(out, encoding="utf-8").read()
    assert NETWORK_REF.search(html) is None
    assert "<script src" not in html and "<link" not in html
    data = json.loads(re.search(r"window.DENAVIT_STATIC = (.*?);</script>", html, re.S).group(1))
    assert len(data["meshes"]) == 7 and data["scene"]["visuals"][0]["geometry"]["url"] is None
    np.testing.assert_allclose(np.reshape(data["message"]["state"]["ee"], (4, 4)), robot.fk(Q_UR5), atol=1e-12)
    # The live page's own code names no other host either.
    with Viewer(robot, open_browser=False, urdf=path) as v:
        assert NETWORK_REF.search(_get(v.url)[1].decode()) is None
        assert NETWORK_REF.search(_get(v.url + "static/viewer.js")[1].decode()) is None


def test_cli_html(tmp_path, capsys):
    out = tmp_path / "puma.html"
    assert cli.main(["view", "puma560", "--q", "20", "45", "-80", "30", "40", "10", "--deg", "--html", str(out)]) == 0
    data = json.loads(re.search(r"window.DENAVIT_STATIC = (.*?);</script>", out.read_text(), re.S).group(1))
    np.testing.assert_allclose(data["message"]["state"]["q"], Q_PUMA)
    traj = tmp_path / "q.txt"
    np.savetxt(traj, np.degrees(np.linspace(np.zeros(6), Q_PUMA, 4)))
    assert cli.main(["view", "puma560", "--trajectory", str(traj), "--deg", "--rate", "5", "--html", str(out)]) == 0
    data = json.loads(re.search(r"window.DENAVIT_STATIC = (.*?);</script>", out.read_text(), re.S).group(1))
    assert len(data["message"]["trajectory"]) == 4 and data["message"]["rate"] == 5
    np.testing.assert_allclose(data["message"]["trajectory"][-1]["q"], Q_PUMA)
    np.savetxt(traj, np.zeros((3, 4)))
    assert cli.main(["view", "puma560", "--trajectory", str(traj), "--html", str(out)]) == 1
    assert "6 joint values" in capsys.readouterr().err


def test_cli_live_serves():
    p = subprocess.Popen([sys.executable, "-m", "denavit.cli", "view", "puma560", "--no-browser"],
                         stdout=subprocess.PIPE, text=True)
    try:
        line = p.stdout.readline()
        url = re.search(r"http://127\.0\.0\.1:\d+/", line).group(0)
        scene = json.loads(_get(url + "api/scene")[1])
        assert scene["name"] == "puma560" and scene["dof"] == 6
    finally:
        p.terminate()
        p.wait(10)


# --- in a real browser -------------------------------------------------------------------------

@pytest.fixture(scope="module")
def browser():
    if chromium_path() is None:
        if os.environ.get("CI"):
            pytest.fail("chromium is not installed (.ci/run installs Debian's chromium)")
        pytest.skip("chromium not installed")
    with Chromium(1000, 700) as c:
        yield c


VIEW_WIDTH = 680  # the 3-D view; the panel is on the right (viewer.css)


def _image(png: bytes) -> np.ndarray:
    from PIL import Image

    return np.asarray(Image.open(io.BytesIO(png)).convert("RGB"), dtype=np.int16)


def _shot(c, name, tmp_path):
    png = c.screenshot()
    (tmp_path / f"{name}.png").write_bytes(png)
    return _image(png)


ROBOT_LAYERS = ["show-meshes", "show-skeleton", "show-ellipsoid", "show-lost"]


def _robot_pixels(c, tmp_path, name):
    """A screenshot, and the mask of view pixels that change when the robot's layers are hidden
    (grid, world axes and background stay); the layers are shown again afterwards."""
    full = _shot(c, name, tmp_path)
    hidden = c.eval(f"""{json.dumps(ROBOT_LAYERS)}.filter(id => {{
        const b = document.getElementById(id); if (!b.checked) return false;
        b.checked = false; b.dispatchEvent(new Event('change')); return true; }})""")
    empty = _shot(c, name + "_empty", tmp_path)
    c.eval(f"""{json.dumps(hidden)}.forEach(id => {{ const b = document.getElementById(id);
        b.checked = true; b.dispatchEvent(new Event('change')); }})""")
    mask = np.abs(full - empty).sum(axis=2) > 30
    mask[:, VIEW_WIDTH:] = False
    return full, mask


def _assert_drawn_at(c, mask, points, min_fraction=0.01):
    h, w = mask.shape
    assert mask.sum() > min_fraction * h * VIEW_WIDTH, f"robot covers only {mask.sum()} pixels"
    ys, xs = np.nonzero(mask)
    for p in points:
        px, py = c.eval(f"window.denavit.project({json.dumps([float(x) for x in p])})")
        # Each named point of the robot lies in (or right next to) the drawn region.
        near = (np.abs(xs - px) < 25) & (np.abs(ys - py) < 25)
        assert near.any(), f"nothing drawn near {p} (pixel {px:.0f}, {py:.0f})"


def _assert_local(c, url):
    for u in c.requests:
        assert u.startswith(url) or u.startswith("data:") or u.startswith("blob:"), f"the page loaded {u}"


def test_static_page_in_chromium(browser, tmp_path):
    robot = dv.models.by_name("puma560")
    out = save_html(robot, tmp_path / "puma.html", Q_PUMA)
    browser.requests.clear()
    browser.open(f"file://{out}")
    browser.wait("window.denavit && window.denavit.shown === 1 && window.denavit.pending === 0")
    full, mask = _robot_pixels(browser, tmp_path, "static")
    _assert_drawn_at(browser, mask, [robot.fk(Q_PUMA)[:3, 3], robot.joint_poses(Q_PUMA)[3][:3, 3]])
    assert browser.eval("window.denavit.errors") == []
    assert browser.eval("document.getElementById('verdict').textContent") == "not singular"
    _assert_local(browser, f"file://{out}")


OBJ_TETRA = "v 0 0 0\nv 0.1 0 0\nv 0 0.1 0\nv 0 0 0.1\nf 1 2 3\nf 1 2 4\nf 1 3 4\nf 2 3 4\n"


def test_stl_obj_and_primitives_in_chromium(browser, tmp_path):
    urdf, stl = _toy(tmp_path, "../meshes/tri.stl")
    (stl.parent / "tetra.obj").write_text(OBJ_TETRA)
    text = urdf.read_text().replace("package://nowhere_pkg/missing.stl", "../meshes/tetra.obj")
    urdf.write_text(text.replace('<mesh filename="model.ply"/>', '<box size="0.05 0.05 0.05"/>'))
    robot = dv.Robot.from_urdf(urdf)
    out = save_html(robot, tmp_path / "toy.html", [0.5], urdf=urdf)
    browser.open(f"file://{out}")
    browser.wait("window.denavit && window.denavit.shown === 1 && window.denavit.pending === 0")
    assert browser.eval("window.denavit.meshes") == 2 and browser.eval("window.denavit.errors") == []
    full, mask = _robot_pixels(browser, tmp_path, "toy")
    T = robot.fk_all([0.5])
    _assert_drawn_at(browser, mask, [T["base"][:3, 3], T["arm"][:3, 3] + T["arm"][:3, 0] * 0.2], min_fraction=0.002)
    # Frames and joint axes on request: the picture gains them.
    for box in ("show-frames", "show-axes"):
        browser.eval(f"(() => {{ const b = document.getElementById('{box}'); b.checked = true; b.dispatchEvent(new Event('change')); }})()")
    more = _shot(browser, "toy_frames_axes", tmp_path)
    assert (np.abs(more - full)[:, :VIEW_WIDTH].sum(axis=2) > 30).sum() > 200


def test_static_trajectory_plays(browser, tmp_path):
    robot = dv.models.by_name("puma560")
    Q = np.array([np.zeros(6), Q_PUMA + [1.5, 0, 0, 0, 0, 0]])
    out = save_html(robot, tmp_path / "traj.html", Q, rate=4)
    browser.open(f"file://{out}")
    browser.wait("window.denavit && window.denavit.shown === 1 && window.denavit.pending === 0")
    # It plays: the frame advances; paused on each frame, the pictures differ.
    toggle = "document.getElementById('play-button').click(); window.denavit.frame"
    f0 = browser.wait("window.denavit.frame !== undefined && String(window.denavit.frame)")
    browser.wait(f"window.denavit.frame !== {f0}", timeout=10)
    fa = browser.eval(toggle)
    a = _shot(browser, "traj_a", tmp_path)
    browser.eval(toggle)
    browser.wait(f"window.denavit.frame !== {fa}", timeout=10)
    fb = browser.eval(toggle)
    b = _shot(browser, "traj_b", tmp_path)
    assert {fa, fb} == {0, 1}
    changed = np.abs(a[:, :VIEW_WIDTH] - b[:, :VIEW_WIDTH]).sum(axis=2) > 30
    assert changed.sum() > 2000


def test_live_viewer_in_chromium(browser, tmp_path):
    path = erd_urdf("ur5")
    robot = dv.Robot.from_urdf(path)
    with Viewer(robot, open_browser=False, urdf=path) as v:
        browser.requests.clear()
        browser.open(v.url)
        browser.wait("window.denavit && window.denavit.shown === 0 && window.denavit.pending === 0")
        assert browser.eval("window.denavit.meshes") == 7
        before, mask0 = _robot_pixels(browser, tmp_path, "live_before")
        q0 = v.q
        _assert_drawn_at(browser, mask0, [robot.fk(q0)[:3, 3], robot.fk(q0, "forearm_link")[:3, 3]])
        verdict = "document.getElementById('verdict').textContent"
        assert robot.singularity(q0).is_singular and browser.eval(verdict) == f"singular: {robot.singularity(q0).kind}"
        v.display(Q_UR5)
        browser.wait(f"window.denavit.shown === {v.version}")
        after, mask1 = _robot_pixels(browser, tmp_path, "live_after")
        _assert_drawn_at(browser, mask1, [robot.fk(Q_UR5)[:3, 3], robot.fk(Q_UR5, "forearm_link")[:3, 3]])
        changed = np.abs(before[:, :VIEW_WIDTH] - after[:, :VIEW_WIDTH]).sum(axis=2) > 30
        assert changed.sum() > 0.01 * changed.size
        # The page shows the core's readouts for the new q.
        text = browser.eval("document.getElementById('readouts').textContent")
        assert f"{robot.manipulability(Q_UR5):.5f}" in text
        assert not robot.singularity(Q_UR5).is_singular and browser.eval(verdict) == "not singular"
        # A slider move goes through the server: the page POSTs q, the core answers.
        browser.eval("""(() => { const s = document.getElementById('q1'); s.value = -0.3;
            s.dispatchEvent(new Event('input')); })()""")
        browser.wait("Math.abs(window.denavit.q[1] + 0.3) < 1e-9")
        assert v.version == 2 and v.q[1] == pytest.approx(-0.3, abs=1e-9) and v.q[0] == pytest.approx(Q_UR5[0], abs=1e-12)
        assert browser.eval("window.denavit.errors") == []
        _assert_local(browser, v.url)
        assert any(u.startswith(v.url + "mesh/") for u in browser.requests)
