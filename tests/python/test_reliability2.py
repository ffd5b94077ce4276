"""Reliability, second round: memory limits, fork, Ctrl-C, quadratic paths, untrusted bytes,
exports over hostile names, atomic CLI writes, clear messages.

Probes that could take the interpreter down (an abort, a hang) run in a fresh interpreter with an
address-space limit and a timeout, so a failure is a failed test, not a dead test run.
"""

from __future__ import annotations

import multiprocessing as mp
import os
import signal
import subprocess
import sys
import textwrap
import time

import numpy as np
import pytest

import denavit as dv
from large_urdf import chain_urdf

LINUX = sys.platform.startswith("linux")


def run_limited(code: str, limit_gb: float = 3.0, timeout: float = 120.0) -> subprocess.CompletedProcess:
    """Run `code` in a fresh interpreter under RLIMIT_AS; it prints its verdict on the last line."""
    prelude = textwrap.dedent(
        f"""
        import resource, sys
        import numpy as np
        import denavit as dv
        lim = int({limit_gb} * (1 << 30))
        resource.setrlimit(resource.RLIMIT_AS, (lim, lim))
        """
    )
    body = "try:\n" + textwrap.indent(textwrap.dedent(code), "    ") + (
        "\n    print('NO ERROR')\n"
        "except MemoryError as e:\n    print('MemoryError:', str(e)[:300])\n"
        "except Exception as e:\n    print(type(e).__name__ + ':', str(e)[:300])\n"
    )
    env = dict(os.environ, RAYON_NUM_THREADS="2")
    return subprocess.run([sys.executable, "-c", prelude + body], capture_output=True, text=True,
                          timeout=timeout, env=env)


# ---------------------------------------------------------------------------------------------
# Aborts: every input-sized allocation is fallible and surfaces as MemoryError
# ---------------------------------------------------------------------------------------------
DH_12000 = """
links = [dv.DHLink(a=0.1, joint="revolute", mass=1.0, com=[0.05, 0, 0], inertia=[0.01, 0.01, 0.01])
         for _ in range(12000)]
r = dv.Robot.from_dh(links)
assert r.fk(np.zeros(12000)).shape == (4, 4)   # kinematics needs no n x n buffers
r.mass_matrix(np.zeros(12000))                  # 1.1 GB per n x n matrix: refused under 1.5 GB
"""

MEMORY_CASES = [
    ("from_dh 12000 links", DH_12000, 1.5, "12000 x 12000"),
    pytest.param(
        "singularity 10^6 rows",
        "r = dv.models.puma560()\nr.singularity(np.broadcast_to(np.zeros(6), (10**6, 6)))", 0.6, "",
        # The release wheel (fat LTO) used to abort here: LLVM elided check_headroom's unused
        # probe allocation, so the per-block check always passed until a small Rust allocation
        # failed. The probe's pointer now escapes (black_box) and the wheel raises MemoryError.
        id="singularity 10^6 rows",
    ),
    ("ik 10^8 broadcast targets",
     "r = dv.models.puma560()\nr.ik(np.broadcast_to(r.fk(np.zeros(6)), (10**8, 4, 4)))", 3.0, "elements"),
    ("PlanarElbow batch 10^8 rows",
     "e = dv.PlanarElbow('direct')\ne.mass_matrix(np.broadcast_to(np.zeros(2), (10**8, 2)))", 2.0, "bytes"),
    ("JointTrajectory.evaluate 5e7 times",
     "tr = dv.JointTrajectory.cubic([0.0] * 6, [1.0] * 6, 0.0, 1.0)\ntr.evaluate(np.zeros(5 * 10**7))", 3.0,
     "bytes"),
    ("simulate recording 1e8 steps",
     "dv.simulate(dv.PlanarElbow('direct'), [0.1, 0.2], [0, 0], t1=1e4, dt=1e-4, method='rk4')", 1.0,
     "simulation record"),
    ("numpy output too large for the limit",
     "r = dv.models.puma560()\nr.jacobian(np.broadcast_to(np.zeros(6), (10**8, 6)))", 2.5, ""),
]


@pytest.mark.skipif(not LINUX, reason="RLIMIT_AS is Linux-specific")
@pytest.mark.parametrize("label, code, limit_gb, needle", MEMORY_CASES,
                         ids=[getattr(c, "id", None) or c[0] for c in MEMORY_CASES])
def test_input_sized_allocations_raise_memory_error_under_an_address_space_limit(label, code, limit_gb, needle):
    p = run_limited(code, limit_gb=limit_gb)
    assert p.returncode == 0, f"{label}: died with {p.returncode} (signal?)\n{p.stderr[-2000:]}"
    last = p.stdout.strip().splitlines()[-1] if p.stdout.strip() else ""
    assert last.startswith("MemoryError:"), f"{label}: {last!r}\n{p.stderr[-1000:]}"
    assert "PyObject pointer is null" not in last and "internal error" not in last
    assert needle in last


# ---------------------------------------------------------------------------------------------
# Hangs: batches survive fork; Ctrl-C stops long computations
# ---------------------------------------------------------------------------------------------
def _batched_fk_sum(_=None) -> float:
    r = dv.models.puma560()
    q = np.linspace(-1, 1, 6 * 5000).reshape(5000, 6)
    return float(r.fk(q)[:, :3, 3].sum())


@pytest.mark.skipif(not hasattr(os, "fork"), reason="needs os.fork")
def test_batched_call_in_a_forked_child_after_a_batched_call_in_the_parent():
    code = textwrap.dedent(
        """
        import os, sys
        import numpy as np
        import denavit as dv
        r = dv.models.puma560()
        q = np.linspace(-1, 1, 6 * 5000).reshape(5000, 6)
        want = r.fk(q)                      # builds the parent's pool
        pid = os.fork()
        if pid == 0:
            ok = np.array_equal(r.fk(q), want) and np.array_equal(r.fk(q), want)
            os._exit(0 if ok else 3)
        _, status = os.waitpid(pid, 0)
        print("child", os.waitstatus_to_exitcode(status))
        """
    )
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert p.returncode == 0, p.stderr
    assert p.stdout.strip() == "child 0"


@pytest.mark.parametrize("method", [m for m in ("fork", "spawn", "forkserver") if m in mp.get_all_start_methods()])
def test_batched_calls_in_multiprocessing_pools(method):
    want = _batched_fk_sum()  # the parent has used its pool before the workers start
    ctx = mp.get_context(method)
    with ctx.Pool(2) as pool:
        got = pool.map_async(_batched_fk_sum, range(4)).get(timeout=120)
    assert got == [want] * 4


def _raise_keyboard_interrupt(*_):
    raise KeyboardInterrupt


@pytest.fixture
def alarm():
    """`alarm(seconds)`: a SIGALRM then that raises KeyboardInterrupt, as Ctrl-C would. (A signal
    from the kernel, like a terminal's: a Python thread calling os.kill would itself wait for the
    GIL that a computation holding it never gives up.)"""
    old = signal.signal(signal.SIGALRM, _raise_keyboard_interrupt)
    yield lambda seconds: signal.setitimer(signal.ITIMER_REAL, seconds)
    signal.setitimer(signal.ITIMER_REAL, 0)
    signal.signal(signal.SIGALRM, old)


LONG_CALLS = [
    # the base origin: inside the reach bound, not reachable, so every restart runs (~40 us each)
    ("ik with many restarts", lambda: dv.models.puma560().ik(np.eye(4), restarts=10**7)),
    ("simulate without a callback",
     lambda: dv.simulate(dv.PlanarElbow("direct"), [0.1, 0.2], [0, 0], t1=1e5, dt=1e-3, method="rk4")),
    ("one long batched christoffel",
     lambda: dv.models.puma560().christoffel(np.zeros((10**6, 6)))),
]


@pytest.mark.skipif(not hasattr(signal, "setitimer"), reason="POSIX timers")
@pytest.mark.parametrize("label, call", LONG_CALLS, ids=[c[0] for c in LONG_CALLS])
def test_ctrl_c_stops_long_computations_within_a_bound(label, call, alarm):
    t0 = time.perf_counter()
    alarm(0.3)
    with pytest.raises(KeyboardInterrupt):
        call()
    took = time.perf_counter() - t0
    assert took < 2.0, f"{label}: KeyboardInterrupt after {took:.2f} s"
    # and the next call works normally
    assert dv.models.puma560().fk(np.zeros((3, 6))).shape == (3, 4, 4)


@pytest.mark.skipif(os.name != "posix", reason="POSIX signals")
def test_sigint_from_outside_stops_a_long_ik():
    code = "import numpy as np, denavit as dv\nprint('ready', flush=True)\ndv.models.puma560().ik(np.eye(4), restarts=10**7)"
    p = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    assert p.stdout.readline().strip() == "ready"
    time.sleep(0.5)
    t0 = time.perf_counter()
    p.send_signal(signal.SIGINT)
    _, err = p.communicate(timeout=30)
    assert time.perf_counter() - t0 < 2.0
    assert "KeyboardInterrupt" in err


@pytest.mark.skipif(not hasattr(os, "mkfifo"), reason="needs FIFOs")
def test_from_urdf_refuses_a_fifo_instead_of_blocking(tmp_path):
    fifo = tmp_path / "robot.urdf"
    os.mkfifo(fifo)
    t0 = time.perf_counter()
    with pytest.raises(dv.DenavitIOError, match="not a regular file"):
        dv.Robot.from_urdf(str(fifo))
    assert time.perf_counter() - t0 < 1.0
    with pytest.raises(dv.DenavitIOError, match="directory"):
        dv.Robot.from_urdf(str(tmp_path))


def test_no_quadratic_path_in_model_construction_or_name_errors():
    # 20,000 and 100,000 links: linear work grows 5x; the quadratic paths grew 25x (a minute)
    xml_small, xml = chain_urdf(20_000), chain_urdf(100_000)
    t0 = time.perf_counter()
    dv.Robot.from_urdf_string(xml_small)
    t_small = time.perf_counter() - t0
    t0 = time.perf_counter()
    r = dv.Robot.from_urdf_string(xml)
    t_big = time.perf_counter() - t0
    assert r.dof == 100_000
    assert t_big < 12 * t_small + 1.0, (t_small, t_big)
    # a long unknown name errors at once, with a bounded message
    t0 = time.perf_counter()
    with pytest.raises(dv.UnknownNameError) as info:
        r.fk(np.zeros(r.dof), frame="x" * 200_000)
    assert time.perf_counter() - t0 < 2.0
    # and a short one still gets suggestions among 100,000 names, quickly
    t0 = time.perf_counter()
    with pytest.raises(dv.UnknownNameError, match="did you mean"):
        r.fk(np.zeros(r.dof), frame="l9999x")
    assert time.perf_counter() - t0 < 2.0
    del info


def test_many_root_links_give_a_bounded_message():
    links = "".join(f'<link name="root{i}"/>' for i in range(100_000))
    with pytest.raises(dv.UrdfError) as info:
        dv.Robot.from_urdf_string(f'<robot name="forest">{links}</robot>')
    msg = str(info.value)
    assert "100000 root links" in msg and "and 99995 more" in msg
    assert len(msg) < 500


# ---------------------------------------------------------------------------------------------
# Lies: exports that cannot be subverted, untrusted bytes, validated inputs
# ---------------------------------------------------------------------------------------------
HOSTILE = ["x--->", "a---b", "-", "--", 'q"uote', "ap'os", "<tag>", "a&b", "&amp;", "]]>", "<!--", "-->",
           "ünïcødé ✓", "tab\there", "new\nline", "cr\rhere", " lead and trail ", "名前"]


@pytest.mark.parametrize("name", HOSTILE)
def test_to_urdf_round_trip_over_hostile_names(name):
    links = [dv.DHLink(a=0.3, alpha=0.2, d=0.1, joint="revolute", mass=1.0, com=[0.1, 0, 0], inertia=[0.1, 0.2, 0.25],
                       limits=(-1.0, 1.5), name=name),
             dv.DHLink(a=0.2, joint="prismatic", mass=0.5, limits=(0.0, 0.3), name=name + "_2")]
    r = dv.Robot.from_dh(links, name=name)
    back = dv.Robot.from_urdf_string(r.to_urdf())
    assert back.name == r.name
    assert back.joint_names == r.joint_names
    assert back.joint_types == r.joint_types
    np.testing.assert_array_equal(back.lower_limits, r.lower_limits)
    np.testing.assert_array_equal(back.upper_limits, r.upper_limits)
    q = np.array([0.3, 0.1])
    np.testing.assert_allclose(back.fk(q), r.fk(q), atol=1e-12)
    np.testing.assert_allclose(back.mass_matrix(q), r.mass_matrix(q), atol=1e-12)


def test_to_urdf_names_xml_cannot_hold_are_refused_clearly():
    r = dv.Robot.from_dh([dv.DHLink(a=0.3, name="bell\x07")])
    with pytest.raises(dv.InvalidParameterError, match="control character U\\+0007"):
        r.to_urdf()
    # an empty robot name is written and read back
    r = dv.Robot.from_dh([dv.DHLink(a=0.3)], name="")
    assert dv.Robot.from_urdf_string(r.to_urdf()).dof == 1


def test_locked_joint_is_refused_by_to_urdf_not_exported_unlimited():
    r = dv.Robot.from_dh([dv.DHLink(a=0.3, limits=(0.0, 0.0)), dv.DHLink(a=0.2)])
    with pytest.raises(dv.InvalidParameterError, match="locked joint"):
        r.to_urdf()
    # locked elsewhere than zero reads back locked
    r = dv.Robot.from_dh([dv.DHLink(a=0.3, limits=(0.5, 0.5))])
    back = dv.Robot.from_urdf_string(r.to_urdf())
    assert (back.lower_limits[0], back.upper_limits[0]) == (0.5, 0.5)


@pytest.mark.parametrize("limits", [(np.inf, np.inf), (-np.inf, -np.inf)])
def test_empty_joint_ranges_are_refused(limits):
    with pytest.raises(dv.DenavitError, match="holds no value"):
        dv.Robot.from_dh([dv.DHLink(a=0.3, limits=limits)])


def test_model_bytes_have_a_checksum_every_single_bit_flip_is_refused():
    data = dv.models.puma560().to_bytes()
    assert data[:4] == b"DNVT" and data[4] == 3
    rng = np.random.default_rng(0)
    for bit in rng.choice(len(data) * 8, size=300, replace=False):
        bad = bytearray(data)
        bad[bit // 8] ^= 1 << (bit % 8)
        with pytest.raises(dv.InvalidParameterError):
            dv.Robot.from_bytes(bytes(bad))
    # bytes of the old format (version 1, no checksum) are refused by name
    with pytest.raises(dv.InvalidParameterError, match="format version 1"):
        dv.Robot.from_bytes(b"DNVT\x01" + data[9:])


def test_ik_target_last_row_must_be_0001():
    r = dv.models.puma560()
    T = r.fk(np.array([0.1, -0.4, 0.3, 0.2, 0.5, -0.1]))
    bad = T.copy()
    bad[3] = [0.1, 0.0, 0.0, 1.0]
    with pytest.raises(dv.InvalidParameterError, match=r"last row .* \[0, 0, 0, 1\]"):
        r.ik(bad)
    with pytest.raises(dv.InvalidParameterError, match=r"row 1: target: the last row"):
        r.ik(np.stack([T, bad]))


# ---------------------------------------------------------------------------------------------
# Lost data: atomic writes, never over an input; unclear: CLI errors without tracebacks
# ---------------------------------------------------------------------------------------------
def _cli(*args, cwd=None):
    return subprocess.run([sys.executable, "-m", "denavit.cli", *args], capture_output=True, text=True,
                          timeout=120, cwd=cwd)


def test_cli_batch_never_writes_over_an_input(tmp_path):
    q = tmp_path / "q.npy"
    np.save(q, np.zeros((3, 6)))
    before = q.read_bytes()
    p = _cli("batch", "puma560", "fk", "--q-file", str(q), "-o", str(q), "--no-progress")
    assert p.returncode == 1 and "Traceback" not in p.stderr
    assert "input" in p.stderr
    assert q.read_bytes() == before
    # --save-inputs would write out_q.npy: refused when that is the input file
    q2 = tmp_path / "out_q.npy"
    np.save(q2, np.ones((2, 6)))
    before = q2.read_bytes()
    p = _cli("batch", "puma560", "fk", "--q-file", str(q2), "-o", str(tmp_path / "out.npy"), "--save-inputs",
             "--no-progress")
    assert p.returncode == 1 and "Traceback" not in p.stderr
    assert q2.read_bytes() == before
    assert not (tmp_path / "out.npy").exists()


def test_cli_batch_writes_atomically(tmp_path):
    out = tmp_path / "out.npy"
    np.save(out, np.arange(3.0))
    p = _cli("batch", "puma560", "fk", "--random", "5", "-o", str(out), "--no-progress")
    assert p.returncode == 0, p.stderr
    assert np.load(out).shape == (5, 4, 4)
    assert sorted(os.listdir(tmp_path)) == ["out.npy"]  # no temporary left behind


@pytest.mark.parametrize("args", [
    ["singularities", "puma560", "--joints", "2", "3", "--grid", "-5"],
    ["batch", "puma560", "fk", "--random", "5", "--seed", "-1", "-o", "x.npy"],
    ["batch", "puma560", "fk", "--random", "-3", "-o", "x.npy"],
    ["ik", "puma560", "--seed", "-1"],
])
def test_cli_user_errors_never_print_a_traceback(args, tmp_path):
    p = _cli(*args, cwd=tmp_path)
    assert p.returncode != 0
    assert "Traceback" not in p.stderr, p.stderr


def test_to_urdf_path_is_written_atomically(tmp_path):
    out = tmp_path / "r.urdf"
    out.write_text("old")
    xml = dv.models.ur5().to_urdf(str(out))
    assert out.read_text() == xml
    assert sorted(os.listdir(tmp_path)) == ["r.urdf"]



def test_finite_inputs_whose_result_overflows_raise_numerical_error():
    r = dv.models.puma560()
    q, big = np.zeros(6), np.full(6, 1e200)
    with pytest.raises(dv.NumericalError, match="NaN|overflowed"):
        r.inverse_dynamics(q, big, np.zeros(6))            # v^2 overflows
    with pytest.raises(dv.NumericalError, match="row 1, element"):
        r.inverse_dynamics(np.zeros((2, 6)), np.stack([np.zeros(6), big]), np.zeros((2, 6)))
    # the same call within range is fine
    assert np.isfinite(r.inverse_dynamics(q, np.ones(6), np.zeros(6))).all()


@pytest.mark.parametrize("D, message", [
    (lambda q: np.array([[2.0, 0.5], [0.0, 1.0]]), "not symmetric"),
    (lambda q: np.array([[2.0, 0.1j], [0.1j, 1.0]]), "complex"),
])
def test_lagrangian_system_refuses_non_symmetric_or_complex_mass_matrices(D, message):
    s = dv.LagrangianSystem(mass_matrix=D, potential=lambda q: 0.0, dof=2)
    with pytest.raises(dv.InvalidParameterError, match=message):
        s.forward_dynamics([0.1, 0.2], [0.0, 0.0], [1.0, 0.0])
    # a complex dtype with zero imaginary parts is real numbers: accepted
    ok = dv.LagrangianSystem(mass_matrix=lambda q: np.array([[2.0, 0.5], [0.5, 1.0]], dtype=complex),
                             potential=lambda q: 0.0, dof=2)
    np.testing.assert_allclose(ok.mass_matrix([0.1, 0.2]), [[2.0, 0.5], [0.5, 1.0]])


def test_cli_documented_range_option_works(tmp_path):
    import json

    p = _cli("singularities", "puma560", "--joints", "2", "3", "--grid", "5", "--range", "-1", "1", "--range", "-2", "2",
             "--json", "--no-progress", cwd=tmp_path)
    assert p.returncode == 0, p.stderr
    values = json.loads(p.stdout)["scan"]["values"]
    np.testing.assert_allclose(values[0], np.linspace(-1, 1, 5))
    np.testing.assert_allclose(values[1], np.linspace(-2, 2, 5))


def test_chunked_and_dask_block_errors_name_the_global_row():
    from denavit.batch import map_blocks, map_chunked

    r = dv.models.puma560()
    q = np.zeros((10, 6))
    v = np.zeros((10, 6))
    v[7] = 1e200  # row 7 of the whole input overflows
    with pytest.raises(dv.NumericalError, match=r"row 7\b"):
        map_chunked(r, "inverse_dynamics", q, v, np.zeros((10, 6)), chunk=3)
    da = pytest.importorskip("dask.array")
    lazy = map_blocks(r, "inverse_dynamics", da.from_array(q, chunks=(3, 6)), da.from_array(v, chunks=(3, 6)),
                      da.from_array(np.zeros((10, 6)), chunks=(3, 6)))
    with pytest.raises(dv.NumericalError, match=r"row 7\b"):
        lazy.compute(scheduler="synchronous")


def test_messages_hold_no_internal_numbers():
    r = dv.models.puma560()
    with pytest.raises(dv.InvalidParameterError) as info:
        r.singularity(np.zeros(6), axes=[-1])
    assert "18446744073709551615" not in str(info.value) and "row -1" in str(info.value)


def test_unknown_name_messages_are_bounded():
    r = dv.models.puma560()
    with pytest.raises(dv.UnknownNameError) as info:
        r.fk(np.zeros(6), frame="x" * 200_000)
    assert "(200000 characters)" in str(info.value) and len(str(info.value)) < 300


def test_ik_all_of_fk_at_a_stretched_elbow_is_never_unreachable():
    """The issue's probe: ik_all(fk(q)) said "unreachable" at some fully stretched elbows. The
    Puma's elbow is stretched at q3 = pi/2 + atan2(a3, d4) (the forearm from joint 3 to the wrist
    centre, (a3, d4) in frame 3, in line with the upper arm; derived from the DH table, and
    confirmed here by the singularity report); targets there and 1e-13 / 1e-10 away must be
    solved, with the generating configuration among the solutions."""
    puma = dv.models.puma560()
    t = puma.dh_table()
    q3 = np.pi / 2 + np.arctan2(t[2]["a"], t[3]["d"])
    assert puma.singularity([0.1, 0.2, q3, 0.3, 0.4, 0.5]).kind == "elbow"
    rng = np.random.default_rng(7)
    for k in range(60):
        q = rng.uniform(-1.5, 1.5, 6)
        q[2] = q3 + [0.0, 1e-13, -1e-13, 1e-10, -1e-10][k % 5]
        q[4] = rng.uniform(0.3, 1.2)  # away from the wrist singularity
        sols = puma.ik_all(puma.fk(q))
        assert sols.status in ("ok", "singular"), (q, sols.status)
        for s in sols.solutions:
            np.testing.assert_allclose(puma.fk(s), puma.fk(q), atol=1e-9)
        d = np.abs(np.angle(np.exp(1j * (sols.solutions - q)))).max(axis=1)
        assert d.min() < 1e-6, (q, d.min())


# ---------------------------------------------------------------------------------------------
# Round three: DTD internal subsets, Ctrl-C inside one IK attempt and inside an input copy
# ---------------------------------------------------------------------------------------------
DTD_ARM = """<?xml version="1.0"?>
<!DOCTYPE robot [
  <!ENTITY l "0.5">
  <!ENTITY up "0 0 &l;">
  <!ENTITY inertia '<inertia ixx="0.1" iyy="0.1" izz="0.1" ixy="0" ixz="0" iyz="0"/>'>
]>
<robot name="arm &amp; co">
  <link name="base"/>
  <link name="upper"><inertial><origin xyz="0 0 &l;"/><mass value="2"/>&inertia;</inertial></link>
  <joint name="shoulder" type="revolute"><parent link="base"/><child link="upper"/>
    <origin xyz="&up;"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
</robot>"""


def test_a_urdf_with_an_internal_dtd_subset_loads():
    r = dv.Robot.from_urdf_string(DTD_ARM)
    plain = (DTD_ARM.split("]>", 1)[1].replace("&up;", "0 0 0.5").replace("&l;", "0.5")
             .replace("&inertia;", '<inertia ixx="0.1" iyy="0.1" izz="0.1" ixy="0" ixz="0" iyz="0"/>'))
    want = dv.Robot.from_urdf_string(plain)
    assert r.name == want.name == "arm & co"
    q = np.array([0.4])
    np.testing.assert_array_equal(r.fk(q), want.fk(q))
    np.testing.assert_array_equal(r.mass_matrix(q), want.mass_matrix(q))
    # the shoulder is 0.5 m up, the centre of mass 0.5 m further: M = I_yy + m r^2
    assert r.fk(np.zeros(1))[2, 3] == 0.5
    np.testing.assert_allclose(r.mass_matrix(q), [[0.1 + 2 * 0.5**2]], rtol=1e-14)


@pytest.mark.parametrize("subset, needle", [
    ('<!ENTITY x SYSTEM "file:///etc/passwd">', "external entities are never read"),
    ('<!ENTITY % p "a">', "parameter entities"),
    ('<!ENTITY x "&x;">', "refers to itself"),
    ('<!ATTLIST link name CDATA "a">', "attribute defaults"),
    ("", "the entity '&x;' is not declared"),
])
def test_dtd_constructs_that_cannot_be_supported_are_named(subset, needle):
    with pytest.raises(dv.UrdfError, match="<!DOCTYPE>") as info:
        dv.Robot.from_urdf_string(f'<!DOCTYPE robot [{subset}]><robot name="r"><link name="&x;"/></robot>')
    assert needle in str(info.value)


@pytest.mark.skipif(not LINUX, reason="RLIMIT_AS is Linux-specific")
def test_billion_laughs_is_refused_quickly_without_memory_blow_up():
    code = """
    import time
    s = '<!ENTITY lol0 "lol">' + ''.join('<!ENTITY lol%d "%s">' % (i, ('&lol%d;' % (i - 1)) * 10) for i in range(1, 10))
    t0 = time.perf_counter()
    try:
        dv.Robot.from_urdf_string('<!DOCTYPE robot [' + s + ']><robot name="&lol9;"><link name="a">&lol9;</link></robot>')
    finally:
        print('took', time.perf_counter() - t0)
    """
    p = run_limited(code, limit_gb=1.0, timeout=60)
    assert p.returncode == 0, p.stderr[-2000:]
    lines = p.stdout.strip().splitlines()
    assert lines[-1].startswith("UrdfError:") and "entity bomb" in lines[-1], lines
    assert float(lines[-2].split()[1]) < 2.0, lines  # 3 GB if expanded; refused at 1 MiB


def _sigint_after(code: str, delay: float) -> tuple[float, str]:
    """Run `code` (which prints 'ready' right before its long call) in a fresh interpreter, send
    SIGINT `delay` s after 'ready'; return how long the process took to stop, and its stderr."""
    p = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                         env=dict(os.environ, RAYON_NUM_THREADS="2"))
    assert p.stdout.readline().strip() == "ready"
    time.sleep(delay)
    t0 = time.perf_counter()
    p.send_signal(signal.SIGINT)
    _, err = p.communicate(timeout=60)
    return time.perf_counter() - t0, err


@pytest.mark.skipif(os.name != "posix", reason="POSIX signals")
def test_sigint_stops_one_long_ik_attempt():
    # one attempt (no restarts) of a 150-joint chain towards a target ten times beyond its
    # reach: about 18,000 iterations, 25 s uninterrupted, all inside one attempt and its polish
    code = textwrap.dedent("""
        import numpy as np, denavit as dv
        r = dv.Robot.from_dh([dv.DHLink(a=0.05, alpha=0.7, d=0.02, joint="revolute") for _ in range(150)])
        T = r.fk(np.linspace(-1, 1, 150)); T[:3, 3] *= 10
        print('ready', flush=True)
        r.ik(T, restarts=0, max_iterations=10**9, tol=1e-300, q0=np.zeros(150))
        print('returned', flush=True)
    """)
    took, err = _sigint_after(code, 1.0)
    assert "KeyboardInterrupt" in err, err[-2000:]
    assert took < 2.0, took


@pytest.mark.skipif(os.name != "posix", reason="POSIX signals")
def test_sigint_stops_the_copy_of_a_huge_strided_input():
    # a broadcast (10^8, 6) view: its row-major copy is 4.8 GB, seconds of work
    code = textwrap.dedent("""
        import numpy as np, denavit as dv
        r = dv.models.puma560()
        q = np.broadcast_to(np.zeros(6), (10**8, 6))
        print('ready', flush=True)
        r.potential_energy(q)
        print('returned', flush=True)
    """)
    took, err = _sigint_after(code, 0.3)
    assert "KeyboardInterrupt" in err, err[-2000:]
    assert took < 1.0, took
