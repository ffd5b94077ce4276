"""The live viewer: a stdlib HTTP server on 127.0.0.1 serving the page, and ``Viewer``.

Endpoints (JSON unless said):

- ``GET /`` the page; ``GET /static/NAME`` its scripts (vendored three.js, ``viewer.js``).
- ``GET /api/scene`` the scene (:meth:`SceneBuilder.scene`).
- ``GET /api/state?after=V`` the current ``{"version", "state"}`` or ``{"version",
  "trajectory", "rate"}``, held back (long poll, up to ``POLL_SECONDS``) until the version
  exceeds V.
- ``POST /api/q`` with ``{"q": [...]}`` (Content-Type application/json): the state at q, made
  current (the slider path). Bad q answers 400 with the core's message.
- ``GET /mesh/I`` mesh file I of the scene (only those; no other file is reachable).

Only Host headers naming 127.0.0.1 or localhost are served (DNS rebinding), and a POST must
be JSON (a cross-site form cannot send it without a CORS preflight, which is never granted).
"""

from __future__ import annotations

import json
import os
import threading
import time
import webbrowser
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from urllib.parse import parse_qs, urlparse

import numpy as np

from .page import STATIC_DIR, STATIC_FILES, live_page, static_page
from .scene import SceneBuilder, default_q

#: Longest a ``/api/state`` request waits for a newer version (s).
POLL_SECONDS = 20.0

_TYPES = {".js": "text/javascript; charset=utf-8", ".html": "text/html; charset=utf-8",
          ".css": "text/css; charset=utf-8"}


class _Handler(BaseHTTPRequestHandler):
    server: "_Server"
    protocol_version = "HTTP/1.1"

    def log_message(self, format, *args):  # noqa: A002 (the base class's name)
        pass

    def _send(self, code: int, body: bytes, ctype: str = "application/json") -> None:
        self.send_response(code)
        self.send_header("Content-Type", ctype)
        self.send_header("Content-Length", str(len(body)))
        self.send_header("Cache-Control", "no-store")
        self.end_headers()
        self.wfile.write(body)

    def _json(self, code: int, obj) -> None:
        self._send(code, json.dumps(obj).encode())

    def _host_ok(self) -> bool:
        host = (self.headers.get("Host") or "").rsplit(":", 1)[0].strip("[]")
        if host in ("127.0.0.1", "localhost"):
            return True
        self._json(403, {"error": f"host '{host}' refused: the viewer serves 127.0.0.1 only"})
        return False

    def do_GET(self):  # noqa: N802 (http.server's name)
        if not self._host_ok():
            return
        viewer = self.server.viewer
        url = urlparse(self.path)
        path = url.path
        if path in ("/", "/index.html"):
            self._send(200, live_page(viewer.builder.robot.name).encode(), _TYPES[".html"])
        elif path.startswith("/static/") and path[len("/static/"):] in STATIC_FILES:
            name = path[len("/static/"):]
            with open(os.path.join(STATIC_DIR, name), "rb") as f:
                self._send(200, f.read(), _TYPES.get(os.path.splitext(name)[1], "application/octet-stream"))
        elif path == "/api/scene":
            self._json(200, viewer._scene)
        elif path == "/api/state":
            try:
                after = int(parse_qs(url.query).get("after", ["-1"])[0])
            except ValueError:
                self._json(400, {"error": "after must be an integer version"})
                return
            self._json(200, viewer._wait_newer(after, POLL_SECONDS))
        elif path.startswith("/mesh/"):
            try:
                mesh = viewer.builder.meshes[int(path[len("/mesh/"):])]
            except (ValueError, IndexError):
                self._json(404, {"error": f"no mesh {path}"})
                return
            with open(mesh, "rb") as f:
                self._send(200, f.read(), "application/octet-stream")
        else:
            self._json(404, {"error": f"no such path {path}"})

    def do_POST(self):  # noqa: N802
        if not self._host_ok():
            return
        if urlparse(self.path).path != "/api/q":
            self._json(404, {"error": f"no such path {self.path}"})
            return
        if not (self.headers.get("Content-Type") or "").startswith("application/json"):
            self._json(415, {"error": "POST /api/q takes application/json"})
            return
        try:
            n = int(self.headers.get("Content-Length") or 0)
            body = json.loads(self.rfile.read(n) or b"null")
            q = body["q"]
            self._json(200, self.server.viewer._set_q(q))
        except (ValueError, KeyError, TypeError) as e:  # DenavitError derives from ValueError
            self._json(400, {"error": f"{type(e).__name__}: {e}"})


class _Server(ThreadingHTTPServer):
    daemon_threads = True
    allow_reuse_address = True
    viewer: "Viewer"

    def handle_error(self, request, client_address):
        import sys

        if isinstance(sys.exc_info()[1], ConnectionError):  # the page went away mid-answer
            return
        super().handle_error(request, client_address)


class Viewer:
    """A live 3-D view of ``robot`` in the browser, served from 127.0.0.1.

    ``Viewer(robot, open_browser=True, urdf=None, port=0, q=None)``: ``urdf`` is the URDF file the
    robot came from (its meshes are drawn; without it links are capsules from joint to joint);
    ``port`` 0 picks a free one. ``url`` is the page; ``display(q)`` shows a configuration,
    ``display(Q, rate=30)`` plays a (T, dof) trajectory at ``rate`` frames per second (in a
    loop, with a pause button; a slider move stops it);
    ``q`` is the configuration shown (also after slider moves); ``close()`` stops the server
    (also on leaving a ``with`` block). ``save_html(path, q)`` writes a self-contained page."""

    def __init__(self, robot, open_browser: bool = True, urdf=None, port: int = 0, q=None):
        self.builder = SceneBuilder(robot, None if urdf is None else os.fspath(urdf))
        self._scene = self.builder.scene(mesh_url=lambda i: f"/mesh/{i}")
        self._cond = threading.Condition()
        self._version = 0
        self._message = {"version": 0, "state": self.builder.state(default_q(robot) if q is None else q)}
        self._closed = False
        self._httpd = _Server(("127.0.0.1", port), _Handler)
        self._httpd.viewer = self
        self._thread = threading.Thread(target=self._httpd.serve_forever, name="denavit-viewer", daemon=True)
        self._thread.start()
        if open_browser:
            webbrowser.open(self.url)

    @property
    def url(self) -> str:
        """The page, http://127.0.0.1:PORT/."""
        return f"http://127.0.0.1:{self._httpd.server_address[1]}/"

    @property
    def port(self) -> int:
        return int(self._httpd.server_address[1])

    @property
    def warnings(self) -> list[str]:
        """What of the URDF's visuals could not be drawn, and why."""
        return list(self.builder.warnings)

    @property
    def q(self) -> np.ndarray:
        """The configuration shown (the last frame of a trajectory)."""
        with self._cond:
            m = self._message
        return np.array(m["state"]["q"] if "state" in m else m["trajectory"][-1]["q"])

    @property
    def version(self) -> int:
        """Increases with every display() and slider move."""
        return self._version

    def _publish(self, message: dict) -> dict:
        with self._cond:
            self._version += 1
            message["version"] = self._version
            self._message = message
            self._cond.notify_all()
        return message

    def _wait_newer(self, after: int, timeout: float) -> dict:
        end = time.monotonic() + timeout
        with self._cond:
            while self._version <= after and not self._closed:
                left = end - time.monotonic()
                if left <= 0:
                    break
                self._cond.wait(min(left, 1.0))
            return self._message

    def _set_q(self, q) -> dict:
        return self._publish({"state": self.builder.state(q)})

    def display(self, q, rate: float = 30.0) -> None:
        """Show q (dof,), or play the trajectory Q (T, dof) at ``rate`` frames per second (the
        page loops it). Returns at once; every state is computed here, before the push."""
        Q = np.asarray(q, dtype=float)
        if Q.ndim == 2:
            if not (rate > 0 and np.isfinite(rate)):
                raise ValueError(f"rate must be a positive number of frames per second, got {rate}")
            if Q.shape[0] == 0:
                raise ValueError("the trajectory has no frames (shape (0, dof))")
            states = [self.builder.state(qi) for qi in Q]
            self._publish({"trajectory": states, "rate": float(rate)})
        else:
            self._publish({"state": self.builder.state(Q)})

    def save_html(self, path, q=None, rate: float = 30.0) -> str:
        """Write one self-contained HTML file (scripts and meshes inlined) of the robot at q, or
        of a (T, dof) trajectory as an animation; q None: the configuration shown now."""
        return save_html(self.builder.robot, path, self.q if q is None else q, urdf=self.builder.urdf, rate=rate)

    def close(self) -> None:
        """Stop the server (waiting page requests are answered first)."""
        if self._closed:
            return
        with self._cond:
            self._closed = True
            self._cond.notify_all()
        self._httpd.shutdown()
        self._httpd.server_close()
        self._thread.join(timeout=5)

    def __enter__(self) -> "Viewer":
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def __del__(self):
        try:
            self.close()
        except Exception:  # noqa: BLE001 (interpreter shutdown)
            pass


def save_html(robot, path, q=None, urdf=None, rate: float = 30.0) -> str:
    """Write the self-contained page of ``robot`` at q (dof,), or a (T, dof) trajectory played at
    ``rate`` frames per second; ``urdf`` for meshes as in :class:`Viewer`. Returns the path."""
    builder = SceneBuilder(robot, None if urdf is None else os.fspath(urdf))
    scene = builder.scene()
    Q = np.asarray(default_q(robot) if q is None else q, dtype=float)
    if Q.ndim == 2:
        if Q.shape[0] == 0:
            raise ValueError("the trajectory has no frames (shape (0, dof))")
        if not (rate > 0 and np.isfinite(rate)):
            raise ValueError(f"rate must be a positive number of frames per second, got {rate}")
        message = {"version": 1, "trajectory": [builder.state(qi) for qi in Q], "rate": float(rate)}
    else:
        message = {"version": 1, "state": builder.state(Q)}
    meshes = []
    for m in builder.meshes:
        with open(m, "rb") as f:
            meshes.append(f.read())
    html = static_page(scene, message, meshes)
    path = os.fspath(path)
    with open(path, "w", encoding="utf-8") as f:
        f.write(html)
    return path
