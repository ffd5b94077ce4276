"""The typed stub python/denavit/_core.pyi matches the compiled module (mypy's stubtest), and
the package is marked typed (py.typed). Skipped where mypy is not installed."""

from __future__ import annotations

import os
import subprocess
import sys

import pytest

ROOT = os.path.join(os.path.dirname(__file__), "..", "..")


def test_py_typed_marker_ships():
    import denavit

    assert os.path.exists(os.path.join(os.path.dirname(denavit.__file__), "py.typed"))
    assert os.path.exists(os.path.join(os.path.dirname(denavit.__file__), "_core.pyi"))


def test_stubtest_agrees_with_the_compiled_module():
    pytest.importorskip("mypy")
    r = subprocess.run(["bash", os.path.join(ROOT, "tests", "python", "run_stubtest.sh")], capture_output=True, text=True)
    assert r.returncode == 0, r.stdout[-4000:] + r.stderr[-2000:]


def test_typical_user_code_type_checks(tmp_path):
    pytest.importorskip("mypy")
    src = tmp_path / "user.py"
    src.write_text(
        "import numpy as np\n"
        "import denavit as dv\n"
        "robot: dv.Robot = dv.models.by_name('ur5')\n"
        "T = robot.fk(np.zeros(robot.dof))\n"
        "names: list[str] = robot.joint_names\n"
        "xml: str = robot.to_urdf()\n"
        "link = dv.DHLink(a=0.3, alpha=np.pi / 2)\n"
        "arm = dv.Robot.from_dh([link], convention='standard')\n"
    )
    r = subprocess.run([sys.executable, "-m", "mypy", "--ignore-missing-imports", "--follow-imports=silent", str(src)],
                       capture_output=True, text=True, cwd=tmp_path)
    assert r.returncode == 0, r.stdout + r.stderr


# --- the generated sections of _core.pyi --------------------------------------------------------
# Methods declared with `robot_methods!` (src/python/declare.rs) carry their stub signature and
# docstring; `_core.__stub_entries__()` lists them and the stub holds them between markers.
# `python tests/python/test_stubs.py --write` rewrites those sections from the compiled module.

STUB = os.path.join(ROOT, "python", "denavit", "_core.pyi")


def _begin(section: str) -> str:
    # a section is a binding file (`dynamics`), or `file:Class` for another class's properties
    file = section.split(":")[0]
    return f"    # BEGIN GENERATED {section}: from src/python/{file}.rs by `python tests/python/test_stubs.py --write`\n"


def _end(section: str) -> str:
    return f"    # END GENERATED {section}\n"


def render_sections() -> dict[str, str]:
    """The text of each generated section (markers included), from the compiled module."""
    from denavit import _core

    sections: dict[str, list[str]] = {}
    for cls, section, decorators, name, signature, doc in _core.__stub_entries__():
        assert section.split(":")[1:] in ([], [cls]), (cls, section)
        text = "".join(f"    {d}\n" for d in decorators.splitlines())
        lines = [l[1:] if l.startswith(" ") else l for l in doc.splitlines()]
        while lines and not lines[-1].strip():
            lines.pop()
        if lines:
            body = "\n".join(("        " + l) if l.strip() else "" for l in lines)
            text += f"    def {name}{signature}:\n        \"\"\"{body[8:]}\"\"\"\n"
        else:
            text += f"    def {name}{signature}: ...\n"
        sections.setdefault(section, []).append(text)
    return {s: _begin(s) + "".join(parts) + _end(s) for s, parts in sections.items()}


def _split(stub: str, section: str) -> tuple[int, int]:
    a = stub.index(_begin(section))
    b = stub.index(_end(section), a) + len(_end(section))
    return a, b


def test_generated_sections_are_current():
    """Every declared method is in the committed stub, exactly as the module describes it."""
    stub = open(STUB).read()
    for section, text in render_sections().items():
        assert _begin(section) in stub, f"_core.pyi lacks the generated section {section!r}: run `python tests/python/test_stubs.py --write`"
        a, b = _split(stub, section)
        assert stub[a:b] == text, f"_core.pyi section {section!r} is stale: run `python tests/python/test_stubs.py --write`"


def test_generated_methods_are_declared_once():
    """A declared method appears in the stub only in its generated section (no stale copy)."""
    import re

    from denavit import _core

    stub = open(STUB).read()
    entries = _core.__stub_entries__()
    for cls, _, _, name, _, _ in entries:
        body = stub[stub.index(f"\nclass {cls}:") + 1:]
        body = body[: re.search(r"\n(@final\n)?class ", body).start()] if re.search(r"\n(@final\n)?class ", body) else body
        # a property with a setter has two entries (getter, `@name.setter`), each one `def`
        declared = sum(1 for e in entries if (e[0], e[3]) == (cls, name))
        assert len(re.findall(rf"\n    def {name}\(", body)) == declared, (cls, name)


def test_builtin_robots_come_from_one_table():
    """denavit.models has one function per entry of the Rust table, each giving that robot."""
    import denavit as dv
    from denavit import models

    assert list(models.NAMES) == list(dv.BUILTIN_NAMES)
    for name in models.NAMES:
        assert name in models.__all__
        a, b = getattr(models, name)(), dv.Robot.builtin(name)
        assert (a.name, a.dof, a.joint_names) == (b.name, b.dof, b.joint_names), name


def write_sections() -> None:
    stub = open(STUB).read()
    for section, text in render_sections().items():
        a, b = _split(stub, section)
        stub = stub[:a] + text + stub[b:]
    open(STUB, "w").write(stub)


if __name__ == "__main__":
    if sys.argv[1:] == ["--write"]:
        write_sections()
    else:
        print(__doc__)
