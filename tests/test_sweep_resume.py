"""Nothing lost in a sweep: an interrupted ``kpverify sweep`` keeps every finished point in
``sweep.partial.json``; ``kpverify sweep --resume DIR`` computes only the rest and writes the
sweep.json (timing aside) an uninterrupted sweep writes."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time

import pytest

from kpverify.cli import main
from kpverify.sweep import SweepGrid, check_settings, run_sweep, strip_timing, sweep_json
from kpverify.sweep.checkpoint import CHECKPOINT_NAME, SweepCheckpoint, load_checkpoint

GRID = ["--hz", "0.5:10:4:log", "--K", "1,10,100", "--A", "0.5,1", "--max-periods", "40"]  # a few seconds


def _doc(path):
    return strip_timing(json.loads(path.read_text()))


@pytest.fixture(scope="module")
def full(tmp_path_factory):
    out = tmp_path_factory.mktemp("full")
    assert main(["sweep", *GRID, "--out", str(out)]) == 0
    return out


def test_interrupted_run_resumes_to_the_same_result(tmp_path):
    grid = SweepGrid([0.5, 2.0, 8.0], [1.0, 10.0], [1.0])
    settings = check_settings(max_periods=10)
    ref = run_sweep(grid, max_periods=10)
    ckpt = SweepCheckpoint(tmp_path, grid, settings, interval=1e9)
    seen = []

    def on_task(records):
        ckpt.add(records)
        seen.append(len(records))
        if len(seen) == 2:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        run_sweep(grid, max_periods=10, on_task=on_task)
    ckpt.write()
    g2, s2, done = load_checkpoint(tmp_path)
    assert g2 == grid and s2 == settings and 0 < len(done) < grid.size
    counted = []
    resumed = run_sweep(g2, max_periods=s2["max_periods"], completed=done, on_task=lambda r: counted.append(len(r)))
    assert sum(counted) == grid.size - len(done)  # only the missing points were computed
    a, b = json.loads(sweep_json(resumed)), json.loads(sweep_json(ref))
    assert strip_timing(a) == strip_timing(b)


@pytest.mark.slow
def test_sigint_to_a_real_sweep_then_resume(tmp_path, full):
    out = tmp_path / "run"
    env = dict(os.environ, PYTHONUNBUFFERED="1")
    proc = subprocess.Popen([sys.executable, "-m", "kpverify.cli", "sweep", *GRID, "--out", str(out)],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env)
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline:
        line = proc.stderr.readline()
        if "points]" in line or not line:  # the first progress line: some tasks are done
            break
    assert proc.poll() is None, "the sweep ended before it could be interrupted"
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130, err
    last = err.strip().splitlines()[-1]
    assert last.startswith("kpverify sweep: interrupted;") and f"--resume {out}" in last and "Traceback" not in err
    assert (out / CHECKPOINT_NAME).is_file() and not (out / "sweep.json").exists()
    _, _, done = load_checkpoint(out)
    assert done

    assert main(["sweep", "--resume", str(out)]) == 0
    assert not (out / CHECKPOINT_NAME).exists()
    assert _doc(out / "sweep.json") == _doc(full / "sweep.json")
    assert (out / "sweep.csv").read_bytes() == (full / "sweep.csv").read_bytes()


@pytest.mark.parametrize("setup, extra, expected", [
    ("none", [], "no such folder"),
    ("empty", [], "nothing to resume"),
    ("bad", [], "valid JSON"),
    ("other", [], "schema 'kpverify.sweep-checkpoint'"),
    ("version 1", [], "schema version 2"),  # the former point records (last-two-periods test) are not mixed in
    ("ok", ["--hz", "1"], "--hz"),
    ("ok", ["--max-periods", "3"], "--max-periods"),
])
def test_resume_errors_are_one_line(tmp_path, capsys, setup, extra, expected):
    d = tmp_path / "d"
    if setup != "none":
        d.mkdir()
    if setup == "bad":
        (d / CHECKPOINT_NAME).write_text("{nope")
    elif setup == "other":
        (d / CHECKPOINT_NAME).write_text(json.dumps({"schema": "x"}))
    elif setup in ("ok", "version 1"):
        path = SweepCheckpoint(d, SweepGrid([1.0], [10.0], [1.0]), check_settings()).write()
        if setup == "version 1":
            path.write_text(path.read_text().replace('"schema_version": 2', '"schema_version": 1'))
    rc = main(["sweep", "--resume", str(d), *extra])
    err = capsys.readouterr().err
    assert rc == 2 and err.count("\n") == 1 and err.startswith("kpverify sweep: error: --resume") and expected in err


def test_a_grid_or_resume_is_required(capsys):
    assert main(["sweep", "--K", "1", "--A", "1"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("kpverify sweep: error: --hz") and "--resume" in err
