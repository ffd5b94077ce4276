"""A 3-D view of a robot in the browser: live (``Viewer``, ``denavit view``) or one static page
(``save_html``, ``denavit view --html``).

The page is three.js r111 (vendored under ``static/``, MIT; no network) fed by a stdlib HTTP
server on 127.0.0.1; every pose and readout is computed by the Rust core. See ``server.py`` for
the endpoints, ``scene.py`` for what is drawn, ``urdf_visuals.py`` for the URDF's meshes.
"""

from .scene import SceneBuilder, slider_limits
from .server import Viewer, save_html

__all__ = ["Viewer", "save_html", "SceneBuilder", "slider_limits"]
