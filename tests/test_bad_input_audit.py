"""Issue #13, the audit findings: nothing can fail after the first write of a report (a bad --scheduler
never replaces a complete report), and ``--resume`` validates what it reads before it trusts it
(verdicts, counts, the counterexample files and their SHA-256) and runs a claim again on doubt.

One real quick audit of two fast refuted claims (~10 s) is shared by the module.
"""

from __future__ import annotations

import hashlib
import json
import shutil

import pytest

from kpverify.audit import load_resume, run_audit
from kpverify.claims import get_claims
from kpverify.cli import main
from kpverify.errors import ParameterError

KEYS = ["constant-input-limit.as-stated", "boundedness.as-stated"]


@pytest.fixture(scope="module")
def complete(tmp_path_factory):
    out = tmp_path_factory.mktemp("complete")
    run_audit(get_claims(KEYS), profile="quick", seed=0, out=out)
    return out


def _copy(complete, tmp_path):
    dst = tmp_path / "audit"
    shutil.copytree(complete, dst)
    return dst


def _snapshot(folder):
    return {p.name: p.read_bytes() for p in (folder / "audit.json", folder / "audit.md")}


def test_the_report_records_the_sha256_of_each_counterexample(complete):
    doc = json.loads((complete / "audit.json").read_text())
    for e in doc["claims"]:
        assert e["verdict"] == "refuted"
        digest = hashlib.sha256((complete / e["files"]["json"]).read_bytes()).hexdigest()
        assert e["counterexample_sha256"] == digest


def test_an_unreachable_scheduler_leaves_a_complete_report_alone(complete, tmp_path, capsys):
    out = _copy(complete, tmp_path)
    before = _snapshot(out)
    capsys.readouterr()
    rc = main(["audit", "--profile", "quick", "--claims", *KEYS, "--scheduler", "tcp://127.0.0.1:1", "--out", str(out)])
    err = capsys.readouterr().err.strip().splitlines()
    assert rc == 2 and len(err) == 1 and err[0].startswith("kpverify audit: error: --scheduler: "), err
    assert _snapshot(out) == before
    with pytest.raises(ParameterError, match=r"^scheduler: "):
        run_audit(get_claims(KEYS), profile="quick", out=out, scheduler="tcp://127.0.0.1:1")
    assert _snapshot(out) == before


def test_a_run_that_fails_to_start_after_the_checks_puts_the_complete_report_back(complete, tmp_path, monkeypatch):
    """Even past the up-front checks (a scheduler that went away meanwhile), a run no claim of which
    finished does not leave a partial report in place of a complete one."""
    import kpverify.audit.campaign as campaign

    out = _copy(complete, tmp_path)
    before = _snapshot(out)
    monkeypatch.setattr(campaign, "check_executor", lambda *a: None)  # the scheduler is found dead only later
    with pytest.raises(ParameterError, match=r"^scheduler: "):
        run_audit(get_claims(KEYS), profile="quick", out=out, scheduler="tcp://127.0.0.1:1")
    assert _snapshot(out) == before


def _partial(complete, tmp_path, tamper):
    """A copy of the complete audit with its second claim marked unfinished and ``tamper(first_entry, folder)``."""
    out = _copy(complete, tmp_path)
    doc = json.loads((out / "audit.json").read_text())
    first, second = doc["claims"]
    doc["claims"][1] = {k: second[k] for k in ("id", "variant", "key", "seed", "paper_ref")} | {"verdict": "unfinished"}
    doc["status"] = "partial"
    doc["summary"] = {"holds": 0, "refuted": 1, "inconclusive": 0, "unfinished": 1}
    tamper(first, out)
    (out / "audit.json").write_text(json.dumps(doc))
    return out


def _set(key, value):
    def tamper(e, out):
        e[key] = value
    return tamper


def _rewrite_counterexample(e, out):
    p = out / e["files"]["json"]
    doc = json.loads(p.read_text())
    doc["evaluation"]["lhs"] = 1e9  # a result nobody computed
    p.write_text(json.dumps(doc))


def _drop(key):
    def tamper(e, out):
        e.pop(key)
    return tamper


@pytest.mark.parametrize("tamper, why", [
    (_set("verdict", "bogus"), "verdict 'bogus'"),
    (_set("cases", -3), "counts"),
    (_set("decided", 10**6), "exceed"),
    (_set("cases", "12"), "counts"),
    (_rewrite_counterexample, "SHA-256"),
    (_drop("counterexample_sha256"), "SHA-256"),
    (_set("files", {}), "refuted but names no counterexample"),
])
def test_resume_validates_a_finished_entry(complete, tmp_path, tamper, why):
    out = _partial(complete, tmp_path, tamper)
    state = load_resume(out, version=__import__("kpverify").__version__)
    assert KEYS[0] not in state.finished
    assert any(KEYS[0] in w and why in w for w in state.warnings), state.warnings


def test_resume_reruns_a_doubtful_claim_into_a_valid_report(complete, tmp_path, capsys):
    out = _partial(complete, tmp_path, _set("verdict", "bogus"))
    capsys.readouterr()
    assert main(["audit", "--resume", str(out)]) == 0
    err = capsys.readouterr().err
    assert f"{KEYS[0]}: run again" in err and "Traceback" not in err
    doc = json.loads((out / "audit.json").read_text())
    assert doc["status"] == "complete"
    assert [e["verdict"] for e in doc["claims"]] == ["refuted", "refuted"]
    assert sum(doc["summary"].values()) == len(KEYS) and doc["summary"]["refuted"] == 2
    assert "bogus" not in (out / "audit.md").read_text()


def test_resume_trusts_an_intact_entry(complete, tmp_path):
    out = _partial(complete, tmp_path, lambda e, out: None)
    state = load_resume(out, version=__import__("kpverify").__version__)
    assert list(state.finished) == [KEYS[0]]
    assert not any("run again" in w for w in state.warnings)
