"""Large batches: `denavit.batch.map_chunked` (progress, same result as one call) and
`denavit.batch.map_blocks` on Dask, including the examples/dask_map.py example on a small local
`dask.distributed` cluster of worker processes."""

import importlib.util
import pathlib

import numpy as np
import pytest

import denavit as dv
from denavit.batch import ProgressBar, map_chunked

EXAMPLE = pathlib.Path(__file__).resolve().parents[2] / "examples" / "dask_map.py"


def _rows(n, dof, seed=0):
    return np.random.default_rng(seed).uniform(-2.0, 2.0, (n, dof))


@pytest.mark.parametrize("method,extra", [("gravity_torques", 0), ("inverse_dynamics", 2), ("jacobian", 0),
                                          ("manipulability", 0), ("fk", 0)])
def test_map_chunked_equals_one_batched_call(method, extra):
    r = dv.Robot.builtin("puma560")
    q = _rows(1003, r.dof)
    args = [q] + [_rows(1003, r.dof, seed=k + 1) for k in range(extra)]
    seen = []
    out = map_chunked(r, method, *args, chunk=200, progress=lambda d, t: seen.append((d, t)))
    np.testing.assert_array_equal(out, getattr(r, method)(*args))
    assert seen[0] == (0, 1003) and seen[-1] == (1003, 1003)
    assert [d for d, _ in seen] == sorted(d for d, _ in seen) and len(seen) == 1 + 6


def test_map_chunked_progress_bar_and_errors(capsys):
    r = dv.Robot.builtin("ur5")
    map_chunked(r, "gravity_torques", _rows(10, 6), chunk=4, progress=True)
    err = capsys.readouterr().err
    assert "10/10" in err and "4/10" in err
    with pytest.raises(dv.DimensionError, match="N = 10"):
        map_chunked(r, "inverse_dynamics", _rows(10, 6), _rows(9, 6), _rows(10, 6))
    with pytest.raises(dv.DimensionError, match="chunk"):
        map_chunked(r, "fk", _rows(10, 6), chunk=0)
    with pytest.raises(ValueError, match="no batched method 'nope'"):
        map_chunked(r, "nope", _rows(10, 6))
    with pytest.raises(TypeError, match="progress"):
        map_chunked(r, "fk", _rows(10, 6), progress="yes")

    class Stop(Exception):
        pass

    def stop(done, total):
        if done > 0:
            raise Stop

    with pytest.raises(Stop):
        map_chunked(r, "fk", _rows(10, 6), chunk=4, progress=stop)
    # empty batches give empty results of the right shape
    assert map_chunked(r, "jacobian", np.zeros((0, 6))).shape == (0, 6, 6)


def test_progress_bar_text():
    import io

    s = io.StringIO()
    bar = ProgressBar("ik", width=10, stream=s)
    bar(5, 10)
    bar(10, 10)
    assert s.getvalue().endswith("[##########] 10/10\n") and "[#####.....] 5/10" in s.getvalue()


def test_map_blocks_threads_scheduler_matches_direct_calls():
    da = pytest.importorskip("dask.array")
    from denavit.batch import map_blocks

    r = dv.Robot.builtin("ur5")
    q = _rows(2500, 6)
    Q = da.from_array(q, chunks=(700, 6))
    for method, extra in [("manipulability", 0), ("gravity_torques", 0), ("jacobian", 0), ("inverse_dynamics", 2)]:
        args = [_rows(2500, 6, seed=k + 5) for k in range(extra)]
        x = map_blocks(r, method, Q, *[da.from_array(a, chunks=(500, 6)) for a in args])
        got = x.compute(scheduler="threads")
        np.testing.assert_array_equal(got, getattr(r, method)(q, *args))
        assert x.shape == got.shape


def _example():
    spec = importlib.util.spec_from_file_location("dask_map", EXAMPLE)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


@pytest.mark.parametrize("quantity", ["manipulability", "torque"])
def test_dask_example_on_a_local_cluster(quantity):
    pytest.importorskip("dask.distributed")
    ex = _example()
    out = ex.main(["--robot", "ur5", "--quantity", quantity, "--n", "3000", "--chunk", "1000", "--workers", "2"])
    robot = dv.Robot.builtin("ur5")
    q = ex.configurations(robot, 3000, 1000, 0).compute()
    direct = robot.manipulability(q) if quantity == "manipulability" else robot.gravity_torques(q)
    assert out["result"].shape == direct.shape
    np.testing.assert_array_equal(out["result"], direct)
    assert np.ptp(out["result"]) > 0  # the map is not constant


# --- the CLI: denavit batch -----------------------------------------------------------------


def _cli(argv):
    from denavit.cli import main

    return main(["batch", *argv])


def test_cli_batch_random_rows_equal_the_api(tmp_path, capsys):
    out = tmp_path / "id.npy"
    assert _cli(["puma560", "inverse-dynamics", "--random", "300", "--seed", "4", "--chunk", "100",
                 "--save-inputs", "-o", str(out)]) == 0
    err = capsys.readouterr().err
    assert "300/300" in err and "wrote" in err  # progress bar, then the summary
    q, v, a = (np.load(tmp_path / f"id_{k}.npy") for k in "qva")
    puma = dv.models.puma560()
    lo, hi = puma.lower_limits, puma.upper_limits
    assert q.shape == (300, 6) and np.all(q >= lo) and np.all(q <= hi) and np.ptp(q) > 1
    np.testing.assert_array_equal(np.load(out), puma.inverse_dynamics(q, v, a))
    # the same seed gives the same rows
    assert _cli(["puma560", "inverse-dynamics", "--random", "300", "--seed", "4", "--no-progress",
                 "-o", str(tmp_path / "again.npy")]) == 0
    np.testing.assert_array_equal(np.load(tmp_path / "again.npy"), np.load(out))


def test_cli_batch_from_files_and_json(tmp_path, capsys):
    ur5 = dv.Robot.builtin("ur5")
    q = _rows(50, 6, seed=9)
    np.savetxt(tmp_path / "q.txt", q)
    np.save(tmp_path / "q.npy", q)
    for src in ("q.txt", "q.npy"):
        assert _cli(["ur5", "manipulability", "--q-file", str(tmp_path / src), "--no-progress", "--json",
                     "-o", str(tmp_path / "m.npy")]) == 0
        summary = __import__("json").loads(capsys.readouterr().out)
        assert summary["shape"] == [50] and summary["rows"] == 50
        np.testing.assert_allclose(np.load(tmp_path / "m.npy"), ur5.manipulability(q), rtol=1e-15, atol=0)
    assert _cli(["ur5", "fk-frames", "--q-file", str(tmp_path / "q.npy"), "--no-progress",
                 "-o", str(tmp_path / "f.npy")]) == 0
    np.testing.assert_array_equal(np.load(tmp_path / "f.npy"), ur5.fk_frames(q))


def test_cli_batch_errors_name_the_problem(tmp_path, capsys):
    np.save(tmp_path / "q5.npy", np.zeros((3, 5)))
    assert _cli(["ur5", "gravity", "--q-file", str(tmp_path / "q5.npy"), "-o", str(tmp_path / "g.npy")]) == 1
    assert "expected shape (N, 6), got (3, 5)" in capsys.readouterr().err
    np.save(tmp_path / "q.npy", np.zeros((3, 6)))
    assert _cli(["ur5", "coriolis", "--q-file", str(tmp_path / "q.npy"), "-o", str(tmp_path / "c.npy")]) == 1
    assert "needs --v-file" in capsys.readouterr().err
    np.save(tmp_path / "v.npy", np.zeros((4, 6)))
    assert _cli(["ur5", "coriolis", "--q-file", str(tmp_path / "q.npy"), "--v-file", str(tmp_path / "v.npy"),
                 "-o", str(tmp_path / "c.npy")]) == 1
    assert "4 rows for 3 configurations" in capsys.readouterr().err
