"""Nothing lost: a real ``kpverify audit`` interrupted (SIGINT) or killed (SIGKILL) mid-run leaves a valid
partial report, and ``kpverify audit --resume DIR`` finishes it into the report an uninterrupted run writes.

The runs are real subprocesses of the CLI on eight fast claims of the quick profile (three are refuted,
so counterexample files are written before the interruption).
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from jsondiff import json_diff
from kpverify.audit import AUDIT_SCHEMA_VERSION, strip_timing
from kpverify.cli import main

#: real audit runs (subprocesses, fork pool, dask): the slow subset
pytestmark = pytest.mark.slow

CLAIM_KEYS = [
    "constant-input-limit.as-stated", "convergent-input-limit.as-stated", "lipschitz-estimate.as-stated",
    "operator-lipschitz.as-stated", "constant-input-limit.repaired", "periodic-existence.repaired",
    "convergent-input-proof-interval.as-stated", "fig4-error-converges-to-zero.numerical-section",
]
SEED = "7"


def _cmd(*args):
    return [sys.executable, "-m", "kpverify.cli", "audit", *args]


def _audit_args(out):
    return ["--profile", "quick", "--seed", SEED, "--claims", *CLAIM_KEYS, "--out", str(out)]


def _env():
    env = dict(os.environ)
    env["PYTHONUNBUFFERED"] = "1"
    return env


def _read(out: Path) -> dict:
    return json.loads((out / "audit.json").read_text())


def _finished(out: Path) -> int:
    try:
        doc = _read(out)
    except FileNotFoundError:
        return -1  # not written yet; a half-written file would fail json.loads here: writes are atomic
    return sum(1 for c in doc["claims"] if c["verdict"] != "unfinished")


def _interrupt_after_first_claim(out: Path, sig) -> subprocess.CompletedProcess:
    proc = subprocess.Popen(_cmd(*_audit_args(out)), stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            env=_env())
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and proc.poll() is None:
        n = _finished(out)
        if n >= 2:
            break
        time.sleep(0.02)
    assert proc.poll() is None, f"the audit ended before it could be interrupted: {proc.communicate()}"
    proc.send_signal(sig)
    stdout, stderr = proc.communicate(timeout=60)
    return subprocess.CompletedProcess(proc.args, proc.returncode, stdout, stderr)


@pytest.fixture(scope="module")
def uninterrupted(tmp_path_factory):
    out = tmp_path_factory.mktemp("full")
    rc = main(["audit", *_audit_args(out)])
    assert rc == 0
    return out


def _check_partial(out: Path) -> dict:
    doc = _read(out)
    assert doc["schema_version"] == AUDIT_SCHEMA_VERSION
    assert doc["status"] == "partial"
    verdicts = [c["verdict"] for c in doc["claims"]]
    assert [c["key"] for c in doc["claims"]] == CLAIM_KEYS  # every claim is listed, finished or not
    assert "unfinished" in verdicts and len(verdicts) - verdicts.count("unfinished") >= 2
    assert doc["summary"]["unfinished"] == verdicts.count("unfinished")
    for c in doc["claims"]:  # every counterexample found so far is on disk
        for rel in (c.get("files") or {}).values():
            assert (out / rel).is_file(), rel
    md = (out / "audit.md").read_text()
    assert "Partial report" in md and "kpverify audit --resume" in md
    return doc


def _check_resumed_equals(out: Path, full: Path):
    doc, ref = _read(out), _read(full)
    assert doc["status"] == "complete" and doc["run"]["resumed"] is True
    assert strip_timing(doc) == strip_timing(ref), json_diff(strip_timing(doc), strip_timing(ref))[:5]
    for f in sorted((full / "counterexamples").glob("*.json")):
        assert (out / "counterexamples" / f.name).read_bytes() == f.read_bytes(), f.name


def test_sigint_leaves_a_partial_report_and_resume_completes_it(tmp_path, uninterrupted):
    out = tmp_path / "run"
    res = _interrupt_after_first_claim(out, signal.SIGINT)
    assert res.returncode == 130, res.stderr
    last = res.stderr.strip().splitlines()[-1]
    assert last.startswith("kpverify audit: interrupted;") and f"--resume {out}" in last
    assert "Traceback" not in res.stderr
    doc = _check_partial(out)
    assert doc["run"]["interrupted"].startswith("interrupted")
    before = {c["key"]: c for c in doc["claims"] if c["verdict"] != "unfinished"}

    res2 = subprocess.run(_cmd("--resume", str(out)), capture_output=True, text=True, env=_env(), timeout=300)
    assert res2.returncode == 0, res2.stderr
    assert f"{len(CLAIM_KEYS) - len(before)} of {len(CLAIM_KEYS)} claims to run (resuming)" in res2.stderr
    _check_resumed_equals(out, uninterrupted)
    after = {c["key"]: c for c in _read(out)["claims"]}
    for key, entry in before.items():  # finished claims were kept, not run again
        assert after[key]["timing"] == entry["timing"]


def test_sigkill_crash_leaves_a_valid_report_and_resume_completes_it(tmp_path, uninterrupted):
    out = tmp_path / "run"
    res = _interrupt_after_first_claim(out, signal.SIGKILL)
    assert res.returncode == -signal.SIGKILL
    _check_partial(out)  # written after the last finished claim, before the kill
    assert main(["audit", "--resume", str(out)]) == 0
    _check_resumed_equals(out, uninterrupted)


def test_resume_of_a_complete_audit_runs_nothing(tmp_path, uninterrupted, capsys):
    import shutil

    out = tmp_path / "copy"
    shutil.copytree(uninterrupted, out)
    assert main(["audit", "--resume", str(out)]) == 0
    assert f"0 of {len(CLAIM_KEYS)} claims to run (resuming)" in capsys.readouterr().err
    assert strip_timing(_read(out)) == strip_timing(_read(uninterrupted))


def test_resume_reruns_a_claim_whose_counterexample_file_is_gone(tmp_path, uninterrupted, capsys):
    import shutil

    out = tmp_path / "copy"
    shutil.copytree(uninterrupted, out)
    (out / "counterexamples" / "constant-input-limit.as-stated.json").unlink()
    assert main(["audit", "--resume", str(out)]) == 0
    assert f"1 of {len(CLAIM_KEYS)} claims to run (resuming)" in capsys.readouterr().err
    _check_resumed_equals(out, uninterrupted)


@pytest.mark.parametrize("setup, argv_extra, expected", [
    ("none", [], "no such folder"),
    ("empty", [], "no audit.json"),
    ("bad-json", [], "valid JSON"),
    ("other-schema", [], "schema 'kpverify.audit'"),
    ("old-version", [], "schema version"),
    ("ok", ["--profile", "quick"], "--profile"),
    ("ok", ["--seed", "3"], "--seed"),
])
def test_resume_errors_are_one_line(tmp_path, uninterrupted, capsys, setup, argv_extra, expected):
    import shutil

    d = tmp_path / "d"
    if setup != "none":
        d.mkdir()
    if setup == "bad-json":
        (d / "audit.json").write_text("{not json")
    elif setup == "other-schema":
        (d / "audit.json").write_text(json.dumps({"schema": "something.else"}))
    elif setup == "old-version":
        doc = _read(uninterrupted)
        doc["schema_version"] = 1
        (d / "audit.json").write_text(json.dumps(doc))
    elif setup == "ok":
        shutil.rmtree(d)
        shutil.copytree(uninterrupted, d)
    rc = main(["audit", "--resume", str(d), *argv_extra])
    err = capsys.readouterr().err
    assert rc == 2
    assert err.count("\n") == 1 and err.startswith("kpverify audit: error: --resume") and expected in err

