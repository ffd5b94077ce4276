"""The viewer's HTML: the live page (scripts from ``/static/``) and the self-contained static one
(scripts, scene, states and meshes inlined; meshes as base64)."""

from __future__ import annotations

import base64
import html
import json
import os

STATIC_DIR = os.path.join(os.path.dirname(os.path.abspath(__file__)), "static")
#: three.js r111 and its loaders (vendored, MIT, see static/THREE_LICENSE), then the page's code.
SCRIPTS = ("three.min.js", "OrbitControls.js", "STLLoader.js", "OBJLoader.js", "ColladaLoader.js", "viewer.js")
#: Every file the server may hand out from static/.
STATIC_FILES = frozenset(SCRIPTS + ("viewer.css",))


def _template() -> str:
    with open(os.path.join(STATIC_DIR, "viewer.html"), encoding="utf-8") as f:
        return f.read()


def _read(name: str) -> str:
    with open(os.path.join(STATIC_DIR, name), encoding="utf-8") as f:
        return f.read()


def _inline_js(text: str) -> str:
    # "</script" would end the element early; "<\/" is the same string to JavaScript.
    return text.replace("</script", "<\\/script").replace("<!--", "<\\!--")


def live_page(title: str) -> str:
    head = '<link rel="stylesheet" href="static/viewer.css">'
    scripts = "\n".join(f'<script src="static/{s}"></script>' for s in SCRIPTS)
    return _template().replace("{{title}}", html.escape(title)).replace("{{head}}", head).replace("{{scripts}}", scripts)


def static_page(scene: dict, message: dict, meshes: list[bytes]) -> str:
    data = {"scene": scene, "message": message, "meshes": [base64.b64encode(m).decode("ascii") for m in meshes]}
    head = f"<style>\n{_read('viewer.css')}\n</style>"
    blobs = [f"<script>window.DENAVIT_STATIC = {_inline_js(json.dumps(data))};</script>"]
    blobs += [f"<script>\n{_inline_js(_read(s))}\n</script>" for s in SCRIPTS]
    return (_template().replace("{{title}}", html.escape(scene["name"])).replace("{{head}}", head)
            .replace("{{scripts}}", "\n".join(blobs)))
