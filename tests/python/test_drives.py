"""`denavit drives`: the drive comparison table, JSON and plot."""

import json
import math

import numpy as np
import pytest

import denavit as dv
from denavit import cli
from denavit.commands import drives


def run_cli(capsys, *argv):
    assert cli.main(["drives", *argv]) == 0
    return capsys.readouterr().out


def test_json_numbers(capsys):
    data = json.loads(run_cli(capsys, "--json", "--samples", "201"))
    assert [d["drive"] for d in data["drives"]] == ["direct", "remote", "parallelogram"]
    ref = dv.compare_drives(samples=201)
    for d, r in zip(data["drives"], ref):
        np.testing.assert_allclose(d["peak"], r["peak"], rtol=1e-12)
        # RMS recomputed here by the trapezoidal rule
        tau = r["tau"]
        rms = np.sqrt(np.trapezoid(tau**2, r["t"], axis=0) / (r["t"][-1] - r["t"][0]))
        np.testing.assert_allclose(d["rms"], rms, rtol=1e-12)
        np.testing.assert_allclose(d["peak"], np.abs(tau).max(axis=0))
    direct, remote, para = data["drives"]
    assert direct["coupling"]["has_coriolis"] and not remote["coupling"]["has_coriolis"]
    assert para["coupling"]["decoupled"] and max(para["interaction_peak"]) < 1e-9
    assert abs(para["coupling"]["decoupling_condition"]) < 1e-15
    # the same two links moved the same way: remote motor 2 = direct (elbow) motor 2
    assert remote["peak"][1] == pytest.approx(direct["peak"][1], rel=1e-12)
    if data["robot_check"] is not None:
        assert data["robot_check"] < 1e-9


def test_table_and_plot(capsys, tmp_path):
    png = tmp_path / "drives.png"
    out = run_cli(capsys, "--plot", str(png))
    assert "peak N m" in out and "parallelogram" in out and "decoupled" in out
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png.stat().st_size > 10_000


def test_motion_matches_rust_default():
    a, b = drives.motion(1.0), dv._core.drives_default_motion()
    t = np.linspace(0, 1, 11)
    for x, y in zip(a.evaluate(t), b.evaluate(t)):
        np.testing.assert_allclose(x, y, atol=1e-12)
    q, v, _ = a.evaluate([0.0, 1.0])
    np.testing.assert_allclose(q, [[-math.pi / 4, -math.pi / 2], [math.pi / 2, 0.0]], atol=1e-14)
    np.testing.assert_allclose(v, 0.0, atol=1e-12)


def test_bad_duration(capsys):
    assert cli.main(["drives", "--duration", "0"]) == 1
