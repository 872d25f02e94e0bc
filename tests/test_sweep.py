"""kpverify.sweep and ``kpverify sweep``: the same sweep.json serially, on the fork pool and on dask.

A 2 x 2 x 2 grid with a short period budget (5 of its points settle, 3 do not); the dask run uses
one LocalCluster on 127.0.0.1 with 2 worker processes (skipped when dask.distributed is not installed).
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
from kpverify.dynamics import steady_state
from kpverify.errors import ParameterError, ParameterTypeError
from kpverify.executors import make_executor
from kpverify.figures import fig5_case
from kpverify.signals import Sine
from kpverify.sweep import (POINT_FIELDS, SweepGrid, SweepResult, check_settings, heatmap_figure, parse_grid_spec,
                            render_heatmap, run_sweep, strip_timing, sweep_markdown, sweep_point, sweep_signal,
                            write_sweep)
from kpverify.sweep.heatmap import UNSETTLED_COLOUR

GRID = SweepGrid([0.5, 1.0], [10.0, 50.0], [0.5, 1.0])
KW = dict(max_periods=10)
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
    assert res.max_abs_e.shape == (2, 2, 2) and np.array_equal(np.isfinite(res.max_abs_e), res.settled)
    assert 0 < res.settled.sum() < GRID.size  # both kinds of point are exercised
    for p in res.points:
        assert list(p) == list(POINT_FIELDS) and p["error"] is None
        if p["settled"]:  # a verified orbit: its residual within its tolerance, max|e| with a small rigorous error
            assert p["order"] >= 1 and 0 <= p["periods"] < 10 and p["residual"] <= p["tol"]
            assert 0 < p["max_abs_e"] <= 2.1 and 0 < p["max_abs_e_error"] < 1e-6 and p["reason"] is None
        else:  # no orbit within the budget: no value
            assert p["max_abs_e"] is None and p["periods"] == 10 and p["tol"] is None and "period budget" in p["reason"]
    assert res.timing["tasks"] >= 4  # >= 4 tasks per worker
    for name in FILES:
        assert (out / name).stat().st_size > 0
    assert not any(p.name.startswith(".") for p in out.iterdir())  # atomic writes leave no temporaries
    doc = json.loads((out / "sweep.json").read_text())
    assert list(doc)[-1] == "timing" and doc["grid"]["shape"] == [2, 2, 2]
    assert [p["index"] for p in doc["points"]] == [[i, j, k] for i in range(2) for j in range(2) for k in range(2)]
    assert doc["summary"]["points"] == 8 and doc["settings"] == {"max_periods": 10, "m_max": 4}
    assert doc["schema_version"] == 2 and "dynamics.steady_state" in doc["steady_state"]
    csv_lines = (out / "sweep.csv").read_text().splitlines()
    assert csv_lines[0] == ",".join(("i_hz", "i_K", "i_A") + POINT_FIELDS) and len(csv_lines) == 9
    flat = int(np.flatnonzero(res.settled.ravel())[0])
    assert float(csv_lines[1 + flat].split(",")[7]) == res.points[flat]["max_abs_e"]  # repr: the exact float
    md = (out / "sweep.md").read_text()
    assert "ILLUSTRATIVE" in md and "### A = 0.5" in md and "### A = 1" in md and "Largest values" in md
    assert (out / "sweep.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def _same_orbit(p, ref):
    """A sweep point and a figures case (or dynamics.steady_state's Orbit.to_dict) agree bit for bit."""
    assert p["settled"] == ref.get("settled", ref.get("established"))
    assert p["periods"] == ref["periods"] and p["residual"] == ref["residual"]
    if p["settled"]:
        assert p["max_abs_e"] == ref["max_abs_e"] and p["order"] == ref["order"] and p["tol"] == ref["tol"]
        assert p["max_abs_e_error"] == ref.get("max_abs_e_error", ref.get("error"))
    else:
        assert p["max_abs_e"] is None and math.isnan(ref["max_abs_e"])


def test_a_point_is_dynamics_steady_state_and_a_equal_1_point_is_fig5_case(serial):
    """One steady-state computation: the sweep's point is the Fig. 5 claims' and the figures' orbit."""
    res, _ = serial
    op = MSMAModel()
    assert sweep_signal(1.0, 1.0).to_dict() == Sine.paper_fig5(1.0).to_dict()
    for p in res.points:
        _same_orbit(p, steady_state(op, sweep_signal(p["hz"], p["A"]), p["K"], 0.0, None, 10).to_dict())
        if p["A"] == 1.0 and p["hz"] == 1.0:
            _same_orbit(p, fig5_case(op, p["hz"], p["K"], **KW))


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


@pytest.mark.slow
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
    for p in doc["points"]:
        _same_orbit(p, fig5_case(MSMAModel(), 1.0, p["K"], max_periods=10))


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
    "max periods 0": (["--max-periods", "0"], "--max-periods"),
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


@pytest.mark.slow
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

    import kpverify.executors.dask_cluster as ex_mod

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
    assert ei.value.parameter == "K"
    with pytest.raises(ParameterTypeError) as ei:
        SweepGrid([[1.0]], [1.0], [1.0])
    assert ei.value.parameter == "hz"
    with pytest.raises(ParameterError) as ei:
        SweepGrid([1.0], [1.0], [math.inf])
    assert ei.value.parameter == "A"


def _fake_result(nA=8, hz=5, K=4, uns_every=7, failed=(3,)):
    """A result of made-up points: every ``uns_every``-th one not settled, those in ``failed`` failed."""
    g = SweepGrid(np.geomspace(0.1, 10, hz), np.geomspace(1, 100, K), np.linspace(0.25, 2.0, nA))
    pts = []
    for flat in range(g.size):
        f, k, A = g.point(flat)
        v = A * f / math.hypot(f, k / 10)
        ok = (flat + 1) % uns_every != 0
        pts.append({"hz": f, "K": k, "A": A, "omega": 2 * math.pi * f, "max_abs_e": v if ok else None,
                    "max_abs_e_error": 1e-10 if ok else None, "settled": ok, "order": 1 if ok else None,
                    "periods": 5 if ok else 50, "residual": 1e-13 if ok else 1e-3, "tol": 1e-11 if ok else None,
                    "reason": None if ok else "no periodic orbit reached within the period budget", "error": None})
    for i in failed:
        pts[i].update(max_abs_e=None, max_abs_e_error=None, settled=False, order=None, residual=None, tol=None,
                      reason=None, error="ValueError: boom")
    return SweepResult(g, check_settings(max_periods=50), pts, {})


def test_many_a_values_evenly_spaced_panels_and_tables():
    res = _fake_result(8)
    png = render_heatmap(res)
    assert png[:8] == b"\x89PNG\r\n\x1a\n" and len(png) > 10_000
    md = sweep_markdown(res)
    assert md.count("### A = ") == 6 and "6 of 8 A values" in md
    assert "### A = 0.25" in md and "### A = 2" in md  # the ends are shown
    assert "## Failures" in md and "ValueError: boom" in md and "## Not settled" in md
    assert "n.s." in md  # an unsettled cell of a per-A table
    s = res.summary()
    assert s["failed"] == 1 and s["settled"] + s["unsettled"] == res.grid.size - 1
    assert s["orders"] == {"1": s["settled"]}


def _red_pixels(png: bytes) -> int:
    import io

    from matplotlib.colors import to_rgb
    from matplotlib.image import imread

    img = imread(io.BytesIO(png), format="png")[:, :, :3]
    return int(np.sum(np.all(np.abs(img - np.asarray(to_rgb(UNSETTLED_COLOUR))) < 0.02, axis=-1)))


def test_unsettled_cells_are_drawn_on_a_dense_grid():
    """A 40 x 25 grid (more than the 900 cells above which the former markers were dropped): red cells."""
    dense = _fake_result(nA=2, hz=40, K=25, uns_every=9, failed=())
    assert (~dense.settled).sum() > 100
    assert _red_pixels(render_heatmap(dense)) > 2000
    assert _red_pixels(render_heatmap(_fake_result(nA=2, hz=40, K=25, uns_every=10 ** 9, failed=()))) == 0


@pytest.mark.parametrize("nA", [1, 2, 8])
def test_heatmap_labels_lie_inside_the_figure(nA):
    """Tick labels, axis labels, the colour bar's label and the title are not clipped, for 1, 2 and 6 panels."""
    fig = heatmap_figure(_fake_result(nA=nA))
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    W, H = fig.bbox.width, fig.bbox.height
    texts = [fig._suptitle]
    for ax in fig.axes:
        texts += [ax.yaxis.label, ax.xaxis.label, ax.title] + ax.get_yticklabels() + ax.get_xticklabels()
    for t in texts:
        if not t.get_text():
            continue
        bb = t.get_window_extent(renderer)
        assert bb.x0 >= 0 and bb.y0 >= 0 and bb.x1 <= W and bb.y1 <= H, (t.get_text(), bb, W, H)


def test_a_failing_point_is_recorded_and_the_others_go_on(monkeypatch):
    import kpverify.sweep.point as sw

    real = sw.sweep_point

    def flaky(hz, K, A, settings, op=None):
        if K == 50.0:
            raise RuntimeError("solver exploded\ndetails")
        return real(hz, K, A, settings, op)

    monkeypatch.setattr(sw, "sweep_point", flaky)
    res = run_sweep(SweepGrid([1.0], [10.0, 50.0], [1.0]), **KW)
    assert res.points[0]["error"] is None and res.points[0]["periods"] == 10
    assert res.points[1]["error"] == "RuntimeError: solver exploded" and res.points[1]["max_abs_e"] is None
    assert res.summary()["failed"] == 1


def test_settings_are_the_period_budget():
    assert check_settings(max_periods=10) == {"max_periods": 10, "m_max": 4}
    assert sweep_point(1.0, 50.0, 1.0, check_settings(max_periods=10))["settled"]
    with pytest.raises(ParameterError) as ei:
        check_settings(max_periods=0)
    assert ei.value.parameter == "max_periods"
