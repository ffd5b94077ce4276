"""The Dask example runs small on a local cluster and matches direct batched calls."""

import importlib.util
import pathlib

import numpy as np
import pytest

pytest.importorskip("dask.distributed")

import denavit  # noqa: E402

EXAMPLE = pathlib.Path(__file__).resolve().parents[2] / "examples" / "dask_map.py"


def _example():
    spec = importlib.util.spec_from_file_location("dask_map", EXAMPLE)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


@pytest.mark.parametrize("quantity", ["manipulability", "torque"])
def test_dask_map_matches_direct_batched_calls(quantity):
    ex = _example()
    out = ex.main(["--robot", "ur5", "--quantity", quantity, "--n", "3000", "--chunk", "1000", "--workers", "1"])
    robot = denavit.Robot.builtin("ur5")
    q = ex.configurations(robot, 3000, 1000, 0).compute()
    direct = robot.manipulability(q) if quantity == "manipulability" else robot.gravity_torques(q)
    assert out["result"].shape == direct.shape
    np.testing.assert_allclose(out["result"], direct, rtol=0, atol=1e-12)
    # the map is not trivially constant
    assert np.ptp(out["result"]) > 0


def test_blocks_run_without_a_cluster_on_an_empty_block():
    ex = _example()
    robot = denavit.Robot.builtin("ur5")
    assert ex._block(np.zeros((0, 6)), ex.portable(robot), "torque").shape == (0, 6)
