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
