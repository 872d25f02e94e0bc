"""kpverify.sweep and ``kpverify sweep``: the same sweep.json serially, on the fork pool and on dask.

A 2 x 2 x 2 grid with a short period budget; the dask run uses one LocalCluster on 127.0.0.1
with 2 worker processes (skipped when dask.distributed is not installed).
"""

from __future__ import annotations

import json
import math
import subprocess
import sys

import numpy as np
import pytest

from kpverify import MSMAModel
from kpverify.cli import main
from kpverify.errors import ParameterError, ParameterTypeError
from kpverify.executors import make_executor
from kpverify.figures import fig5_case
from kpverify.signals import Sine
from kpverify.sweep import (SweepGrid, SweepResult, parse_grid_spec, render_heatmap, run_sweep, strip_timing,
                            sweep_markdown, sweep_signal, write_sweep)

GRID = SweepGrid([0.5, 1.0], [10.0, 50.0], [0.5, 1.0])
KW = dict(periods=5, max_periods=10)
FILES = ("sweep.json", "sweep.csv", "sweep.md", "sweep.png")


def _json_text(path):
    text = (path / "sweep.json").read_text()
    return text[: text.index('\n  "timing"')]  # timing is the last key


@pytest.fixture(scope="module")
def serial(tmp_path_factory):
    res = run_sweep(GRID, **KW)
    out = tmp_path_factory.mktemp("sweep_serial")
    write_sweep(res, out)
    return res, out


@pytest.fixture(scope="module")
def forked(tmp_path_factory):
    with make_executor(2, kind="processes") as ex:
        res = run_sweep(GRID, executor=ex, **KW)
    out = tmp_path_factory.mktemp("sweep_forked")
    write_sweep(res, out)
    return res, out


def test_serial_sweep_points_in_grid_order(serial):
    res, out = serial
    assert [tuple(p[k] for k in ("hz", "K", "A")) for p in res.points] == [
        (h, k, a) for h in GRID.hz for k in GRID.K for a in GRID.A]
    assert res.max_abs_e.shape == (2, 2, 2) and np.all(np.isfinite(res.max_abs_e))
    assert all(p["error"] is None and p["periods"] >= 5 and p["error_estimate"] < 1e-6 for p in res.points)
    assert res.timing["tasks"] >= 4  # >= 4 tasks per worker
    for name in FILES:
        assert (out / name).stat().st_size > 0
    assert not any(p.name.startswith(".") for p in out.iterdir())  # atomic writes leave no temporaries
    doc = json.loads((out / "sweep.json").read_text())
    assert list(doc)[-1] == "timing" and doc["grid"]["shape"] == [2, 2, 2]
    assert [p["index"] for p in doc["points"]] == [[i, j, k] for i in range(2) for j in range(2) for k in range(2)]
    assert doc["summary"]["points"] == 8
    csv_lines = (out / "sweep.csv").read_text().splitlines()
    assert csv_lines[0].startswith("i_hz,i_K,i_A,hz,K,A,omega,max_abs_e,settled") and len(csv_lines) == 9
    assert float(csv_lines[1].split(",")[7]) == res.points[0]["max_abs_e"]  # repr: the exact float
    md = (out / "sweep.md").read_text()
    assert "ILLUSTRATIVE" in md and "### A = 0.5" in md and "### A = 1" in md and "Largest values" in md
    assert (out / "sweep.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_a_equal_1_point_is_fig5_case(serial):
    res, _ = serial
    op = MSMAModel()
    assert sweep_signal(1.0, 1.0).to_dict() == Sine.paper_fig5(1.0).to_dict()
    for flat, p in enumerate(res.points):
        if p["A"] != 1.0 or p["hz"] != 1.0:
            continue
        ref = fig5_case(op, p["hz"], p["K"], **KW)
        assert p["max_abs_e"] == ref["max_abs_e"]  # bit for bit
        assert p["periods"] == ref["periods"] and p["settled"] == ref["settled"]
        assert p["error_estimate"] == ref["error_estimate_sum"]


def test_fork_pool_gives_identical_sweep_json(serial, forked):
    assert forked[0].timing["kind"] == "processes"
    assert _json_text(forked[1]) == _json_text(serial[1])
    assert (forked[1] / "sweep.csv").read_bytes() == (serial[1] / "sweep.csv").read_bytes()


@pytest.fixture(scope="module")
def dask_executor():
    """One LocalCluster for the module (2 worker processes on loopback)."""
    pytest.importorskip("distributed")
    with make_executor(2, kind="dask") as ex:
        yield ex


def test_dask_local_cluster_gives_identical_sweep_json(serial, dask_executor, tmp_path):
    ex = dask_executor
    assert ex.cluster.scheduler_address.startswith("tcp://127.0.0.1:") and len(ex.processes()) == 2
    res = run_sweep(GRID, executor=ex, chunk=1, **KW)  # 8 tasks on 2 workers
    assert res.timing["kind"] == "dask" and res.timing["tasks"] == 8
    write_sweep(res, tmp_path)
    assert _json_text(tmp_path) == _json_text(serial[1])
    a = strip_timing(json.loads((tmp_path / "sweep.json").read_text()))
    b = strip_timing(json.loads((serial[1] / "sweep.json").read_text()))
    assert a == b


def test_cli_writes_the_four_files(tmp_path, capsys):
    out = tmp_path / "sw"
    rc = main(["sweep", "--hz", "1", "--K", "10,50", "--A", "1", "--out", str(out), "--max-periods", "10"])
    cap = capsys.readouterr()
    assert rc == 0, cap.err
    for name in FILES:
        assert (out / name).is_file() and f"wrote {out / name}" in cap.out
    assert "2 points" in cap.out and "largest steady-state max|e|" in cap.out
    assert "[2/2 points]" in cap.err  # progress on stderr
    doc = json.loads((out / "sweep.json").read_text())
    ref = fig5_case(MSMAModel(), 1.0, 10.0, max_periods=10)
    assert doc["points"][0]["max_abs_e"] == ref["max_abs_e"]


BAD = {
    "hz two fields": (["--hz", "0.1:10"], "--hz"),
    "hz non-integer num": (["--hz", "0.1:10:x"], "--hz"),
    "hz bad spacing": (["--hz", "0.1:10:3:cubic"], "--hz"),
    "hz decreasing": (["--hz", "2,1"], "--hz"),
    "hz nan": (["--hz", "nan"], "--hz"),
    "hz words": (["--hz", "fast"], "--hz"),
    "K negative": (["--K", "-1,2"], "--K"),
    "K log through zero": (["--K", "0:10:5:log"], "--K"),
    "A zero": (["--A", "0"], "--A"),
    "A empty": (["--A", ""], "--A"),
    "periods 1": (["--periods", "1"], "--periods"),
    "max periods below periods": (["--max-periods", "3"], "--max-periods"),
    "workers 0": (["--workers", "0"], "--workers"),
}
GOOD = {"--hz": "1", "--K": "10", "--A": "1"}


def _argv(extra, tmp_path):
    opts = dict(GOOD)
    rest = []
    for i in range(0, len(extra), 2):
        if extra[i] in opts:
            opts[extra[i]] = extra[i + 1]
        else:
            rest += extra[i:i + 2]
    argv = ["sweep", "--out", str(tmp_path / "never")]
    for k, v in opts.items():
        argv += [k, v]
    return argv + rest


def _one_line(rc, err, option):
    assert rc == 2, err
    assert "Traceback" not in err
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith("kpverify sweep") and "error" in lines[0] and option in lines[0], lines[0]


@pytest.mark.parametrize("name", list(BAD))
def test_bad_specs_exit_2_one_line(name, tmp_path, capsys):
    extra, option = BAD[name]
    rc = main(_argv(extra, tmp_path))
    _one_line(rc, capsys.readouterr().err, option)
    assert not (tmp_path / "never").exists()  # nothing ran


def test_missing_option_and_subprocess_exit_2(tmp_path):
    proc = subprocess.run([sys.executable, "-m", "kpverify", "sweep", "--hz", "1:2:3:cubic", "--K", "1", "--A", "1",
                           "--out", str(tmp_path / "x")], capture_output=True, text=True, timeout=120)
    _one_line(proc.returncode, proc.stderr, "--hz")
    proc = subprocess.run([sys.executable, "-m", "kpverify", "sweep", "--hz", "1", "--K", "1"], capture_output=True,
                          text=True, timeout=120, cwd=tmp_path)
    assert proc.returncode == 2 and "--A" in proc.stderr and "Traceback" not in proc.stderr


def test_unreachable_scheduler_exit_2(tmp_path, capsys, monkeypatch):
    pytest.importorskip("distributed")
    import socket

    import kpverify.executors as ex_mod

    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    monkeypatch.setattr(ex_mod, "CONNECT_TIMEOUT_S", 1.0)
    rc = main(_argv(["--scheduler", f"tcp://127.0.0.1:{port}"], tmp_path))
    err = capsys.readouterr().err
    assert rc == 2 and "--scheduler" in err and "reachable dask scheduler" in err and "Traceback" not in err


def test_grid_specs():
    assert parse_grid_spec("--hz", "0.1:10:3:log").tolist() == [0.1, 1.0, 10.0]  # geomspace: exact ends
    assert parse_grid_spec("--hz", "1:2:3").tolist() == [1.0, 1.5, 2.0]
    assert parse_grid_spec("--hz", "1:2:3:lin").tolist() == [1.0, 1.5, 2.0]
    assert parse_grid_spec("--K", "0.5, 1,2").tolist() == [0.5, 1.0, 2.0]
    assert parse_grid_spec("--A", "1.5").tolist() == [1.5]
    g = SweepGrid(1.0, [10, 50], np.array([1.0]))
    assert g.shape == (1, 2, 1) and g.point(1) == (1.0, 50.0, 1.0) and g.index(1) == (0, 1, 0)
    with pytest.raises(ParameterError) as ei:
        SweepGrid([1.0], [1.0, 1.0], [1.0])
    assert ei.value.parameter == "--K"
    with pytest.raises(ParameterTypeError) as ei:
        SweepGrid([[1.0]], [1.0], [1.0])
    assert ei.value.parameter == "--hz"
    with pytest.raises(ParameterError) as ei:
        SweepGrid([1.0], [1.0], [math.inf])
    assert ei.value.parameter == "--A"


def _fake_result(nA=8):
    g = SweepGrid(np.geomspace(0.1, 10, 5), np.geomspace(1, 100, 4), np.linspace(0.25, 2.0, nA))
    pts = []
    for flat in range(g.size):
        hz, K, A = g.point(flat)
        v = A * hz / math.hypot(hz, K / 10)
        pts.append({"hz": hz, "K": K, "A": A, "omega": 2 * math.pi * hz, "max_abs_e": v, "settled": flat % 7 != 0,
                    "periods": 5, "error_estimate": 1e-10, "d_max_abs_e": 0.0, "d_w_sup": 0.0, "d_u_period": 0.0,
                    "error": None if flat != 3 else "ValueError: boom"})
    pts[3].update(max_abs_e=None, settled=False, error_estimate=None)
    from kpverify.sweep import check_settings

    return SweepResult(g, check_settings(), pts, {})


def test_many_a_values_evenly_spaced_panels_and_tables():
    res = _fake_result(8)
    png = render_heatmap(res)
    assert png[:8] == b"\x89PNG\r\n\x1a\n" and len(png) > 10_000
    md = sweep_markdown(res)
    assert md.count("### A = ") == 6 and "6 of 8 A values" in md
    assert "### A = 0.25" in md and "### A = 2" in md  # the ends are shown
    assert "## Failures" in md and "ValueError: boom" in md and "## Not settled" in md


def test_a_failing_point_is_recorded_and_the_others_go_on(monkeypatch):
    import kpverify.sweep as sw

    real = sw.sweep_point

    def flaky(hz, K, A, settings, op=None):
        if K == 50.0:
            raise RuntimeError("solver exploded\ndetails")
        return real(hz, K, A, settings, op)

    monkeypatch.setattr(sw, "sweep_point", flaky)
    res = run_sweep(SweepGrid([1.0], [10.0, 50.0], [1.0]), **KW)
    assert res.points[0]["error"] is None and math.isfinite(res.points[0]["max_abs_e"])
    assert res.points[1]["error"] == "RuntimeError: solver exploded" and res.points[1]["max_abs_e"] is None
    assert res.summary()["failed"] == 1
