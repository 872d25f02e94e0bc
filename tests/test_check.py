"""``kpverify audit --check DIR`` (kpverify.audit.check) and audit.json's ``environment``.

A tiny audit of two fast claims (one refuted, so there are counterexample files) is checked as
written (identical), and copies of it with one thing changed each are compared (each change is one
listed difference; timings, run settings, work units and traceback paths are not differences).
"""

from __future__ import annotations

import contextlib
import io
import json
import shutil
import subprocess
import sys
import tempfile
from importlib import metadata
from pathlib import Path

import pytest

from kpverify import engine
from kpverify.audit import run_audit, strip_timing
from kpverify.audit.check import compare_reports, read_checked
from kpverify.audit.environment import FILE_PACKAGES, RESULT_PACKAGES, describe, differences, environment
from kpverify.claims import get_claims
from kpverify.cli import main
from kpverify.errors import ParameterError

KEYS = ["constant-input-limit.as-stated", "operator-lipschitz.as-stated"]
CX = "counterexamples/constant-input-limit.as-stated"


@pytest.fixture(scope="module")
def tiny():
    with pytest.MonkeyPatch.context() as mp:
        mp.setitem(engine.PROFILES, "tiny", {"max_examples": 4, "time_budget": None})
        yield "tiny"


@pytest.fixture(scope="module")
def audit(tiny, tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("checked")
    run_audit(get_claims(KEYS), profile=tiny, seed=5, out=out)
    return out


def _copy(audit: Path, tmp_path: Path, change=None, name: str = "copy") -> Path:
    d = tmp_path / name
    shutil.copytree(audit, d)
    if change is not None:
        doc = json.loads((d / "audit.json").read_text())
        change(doc, d)
        (d / "audit.json").write_text(json.dumps(doc))
    return d


def _claim(doc, key):
    return next(c for c in doc["claims"] if c["key"] == key)


def _cli(argv):
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        rc = main(argv)
    return rc, out.getvalue(), err.getvalue()


# --------------------------------------------------------------------------- the environment


def test_audit_json_records_the_environment(audit):
    doc = json.loads((audit / "audit.json").read_text())
    env = doc["environment"]
    assert set(env) == {*RESULT_PACKAGES, *FILE_PACKAGES, "platform"}
    assert env["python"] == ".".join(map(str, sys.version_info[:3]))
    for name in ("kpverify", "hypothesis", "numpy", "scipy", "matplotlib", "rerun-sdk"):
        assert env[name] == metadata.version(name), name
    assert env == environment()
    assert "environment" not in strip_timing(doc)  # not a result: the check lists it apart
    assert f"hypothesis {env['hypothesis']}" in describe(env) and describe(None) == "not recorded"
    assert f"Software: {describe(env)} (`environment` in audit.json" in (audit / "audit.md").read_text()


def test_environment_differences():
    a = {"python": "3.11.7", "numpy": "2.4.6", "scipy": "1.17.1"}
    b = {"python": "3.11.7", "numpy": "2.0.0", "scipy": "1.17.1", "hypothesis": "6.173.3"}
    assert differences(a, b) == ["numpy 2.4.6 -> 2.0.0", "hypothesis unrecorded -> 6.173.3"]
    assert differences(a, b, ["scipy"]) == [] and differences(None, {"numpy": None}) == []


def test_resume_refuses_other_result_versions_and_warns_for_file_versions(audit, tmp_path):
    def other(name):
        return lambda doc, d: doc["environment"].update({name: "0.0.1"})

    d = _copy(audit, tmp_path, other("hypothesis"))
    rc, _, err = _cli(["audit", "--resume", str(d)])
    assert rc == 2 and err.count("\n") == 1, err
    assert err.startswith("kpverify audit: error: --resume") and "hypothesis 0.0.1 -> " in err
    shutil.rmtree(d)
    d = _copy(audit, tmp_path, other("matplotlib"))
    rc, _, err = _cli(["audit", "--resume", str(d)])  # nothing to run: all claims are finished
    assert rc == 0, err
    assert "warning:" in err and "matplotlib 0.0.1 -> " in err


# --------------------------------------------------------------------------- comparing


def test_an_unchanged_audit_checks_identical_exit_0(audit, tmp_path, monkeypatch):
    """Identical results; the audit (written before kpverify recorded versions) records no environment."""
    import kpverify.audit.check as check

    made, mkdtemp = [], tempfile.mkdtemp
    monkeypatch.setattr(check.tempfile, "mkdtemp", lambda **kw: made.append(mkdtemp(**kw)) or made[-1])
    d = _copy(audit, tmp_path, lambda doc, _: doc.pop("environment"))
    rc, out, err = _cli(["audit", "--check", str(d)])
    assert rc == 0, out + err
    took = out.split("re-run took ")[1].split(" s)")[0]
    assert out == (f"kpverify audit --check {d}: identical (profile tiny, seed 5, 2 claims, 3 counterexample "
                   f"files; re-run took {took} s)\nenvironment differences (checked -> this run): the checked audit "
                   f"records none (this run: {describe(environment())})\n")
    assert "kpverify audit: 2 claims, profile tiny, seed 5" in err  # the re-run's progress, on stderr
    assert len(made) == 1 and not Path(made[0]).exists()  # the re-run's folder is removed


@pytest.mark.parametrize("change, expected", [
    (lambda doc, d: _claim(doc, KEYS[1]).update(cases=99), f"{KEYS[1]}: cases 99 -> 4"),
    (lambda doc, d: _claim(doc, KEYS[1]).update(decided=1), f"{KEYS[1]}: decided 1 -> 4"),
    (lambda doc, d: _claim(doc, KEYS[0]).update(verdict="holds"), f"{KEYS[0]}: verdict 'holds' -> 'refuted'"),
    (lambda doc, d: _claim(doc, KEYS[0])["coverage"].update(extra=1), f"{KEYS[0]}: coverage.extra 1 -> '(absent)'"),
    (lambda doc, d: doc["summary"].update(holds=0), "audit.json: summary.holds 0 -> 1"),
    (lambda doc, d: [c.pop("paper_ref") for c in doc["claims"]], "claims' paper_ref: only in the re-run (2 of 2 claims)"),
    (lambda doc, d: (d / f"{CX}.png").unlink(), f"{CX}.png: missing -> present"),
    (lambda doc, d: (d / f"{CX}.png").write_bytes(b"not a png"), f"{CX}.png: the bytes differ"),
    (lambda doc, d: (d / f"{CX}.json").write_text(json.dumps(
        {**json.loads((d / f"{CX}.json").read_text()), "claim": "other"})), f"{CX}.json: claim 'other' -> "),
])
def test_each_change_is_one_listed_difference(audit, tmp_path, change, expected):
    diffs, files = compare_reports(_copy(audit, tmp_path, change), audit)
    assert len(diffs) == 1 and diffs[0].startswith(expected), diffs
    assert files == 3


def test_timings_run_settings_work_units_and_traceback_paths_are_not_differences(audit, tmp_path):
    def change(doc, d):
        doc["timing"]["total_seconds"] += 100
        doc["run"].update(workers=7, out="elsewhere")
        doc["environment"]["numpy"] = "0.0.1"
        for c in doc["claims"]:
            c["timing"]["elapsed_seconds"] += 1
            c["work_units"] += 10
        _claim(doc, KEYS[1])["error"] = 'Traceback:\n  File "/some/clone/x.py", line 1\nValueError: boom'
        (d / f"{CX}.rrd").write_bytes(b"row ids stamped with the clock")

    def other_clone(doc, d):
        _claim(doc, KEYS[1])["error"] = 'Traceback:\n  File "/another/clone/x.py", line 1\nValueError: boom'

    assert compare_reports(_copy(audit, tmp_path, change), _copy(audit, tmp_path, other_clone, "b")) == ([], 3)


# --------------------------------------------------------------------------- the command


def test_cli_exit_1_with_the_differences(audit, tmp_path):
    def change(doc, d):
        _claim(doc, KEYS[1]).update(cases=3)
        doc["environment"]["hypothesis"] = "6.100.0"

    d = _copy(audit, tmp_path, change)
    rc, out, err = _cli(["audit", "--check", str(d)])
    assert rc == 1, out + err
    assert "the checked audit records none" not in out
    lines = out.splitlines()
    assert lines[0].startswith(f"kpverify audit --check {d}: 1 difference (checked -> re-run;")
    assert lines[1] == f"  {KEYS[1]}: cases 3 -> 4"
    assert lines[2] == ("environment differences (checked -> this run): hypothesis 6.100.0 -> "
                        + metadata.version("hypothesis"))
    kept = Path(lines[3].removeprefix("the re-run is kept in "))
    assert lines[3].startswith("the re-run is kept in ") and (kept / "audit.json").is_file()
    assert compare_reports(audit, kept) == ([], 3)
    shutil.rmtree(kept)


@pytest.mark.parametrize("setup, argv_extra, expected", [
    ("none", [], "no such folder"),
    ("empty", [], "no audit.json"),
    ("bad-json", [], "valid JSON"),
    ("other-schema", [], "not 'kpverify.audit'"),
    ("partial", [], "status 'partial': finish it first with kpverify audit --resume"),
    ("unknown-profile", [], "profile 'huge'"),
    ("ok", ["--seed", "3"], "no --seed beside it"),
    ("ok", ["--claims", "boundedness"], "no --claims beside it"),
    ("ok", ["--resume", "x"], "no --resume beside it"),
])
def test_bad_input_is_one_line_exit_2(audit, tmp_path, setup, argv_extra, expected):
    d = tmp_path / "d"
    if setup == "empty":
        d.mkdir()
    elif setup == "bad-json":
        d.mkdir()
        (d / "audit.json").write_text("{not json")
    elif setup == "other-schema":
        d.mkdir()
        (d / "audit.json").write_text(json.dumps({"schema": "something.else"}))
    elif setup == "partial":
        d = _copy(audit, tmp_path, lambda doc, _: doc.update(status="partial"))
    elif setup == "unknown-profile":
        d = _copy(audit, tmp_path, lambda doc, _: doc.update(profile="huge"))
    elif setup == "ok":
        d = audit
    rc, out, err = _cli(["audit", "--check", str(d), *argv_extra])
    assert rc == 2 and out == "" and err.count("\n") == 1, err
    assert err.startswith("kpverify audit: error: --check: expected ") and expected in err, err
    with pytest.raises(ParameterError) if not argv_extra else contextlib.nullcontext():
        read_checked(d)


def test_a_claims_file_that_has_gone_is_bad_input(audit, tmp_path):
    d = _copy(audit, tmp_path, lambda doc, _: doc.update(claims_file=str(tmp_path / "gone.py")))
    rc, out, err = _cli(["audit", "--check", str(d)])
    assert rc == 2 and err.startswith("kpverify audit: error: --check: expected an audit whose claims load again")


# --------------------------------------------------------------------------- a real run


@pytest.mark.slow
def test_check_of_a_quick_audit_on_two_workers_in_a_subprocess(tmp_path):
    """The real command (fork pool re-run of a serial quick audit): identical, exit 0."""
    out = tmp_path / "quick"
    keys = ["boundedness.as-stated", "periodic-existence.repaired", "lipschitz-estimate.as-stated"]
    cmd = [sys.executable, "-m", "kpverify", "audit"]
    res = subprocess.run([*cmd, "--profile", "quick", "--seed", "2", "--claims", *keys, "--out", str(out)],
                         capture_output=True, text=True, timeout=600)
    assert res.returncode == 0, res.stderr
    res = subprocess.run([*cmd, "--check", str(out), "--workers", "2", "--executor", "processes"],
                         capture_output=True, text=True, timeout=600)
    assert res.returncode == 0, res.stdout + res.stderr
    assert ": identical (profile quick, seed 2, 3 claims" in res.stdout


# --------------------------------------------------------------------------- constraints.txt

ROOT = Path(__file__).resolve().parents[1]


def test_constraints_pin_every_dependency_within_pyprojects_ranges():
    """constraints.txt (``environment.constraints_text``) pins each requirement of pyproject, inside its range;
    after a change of the dependency lines, make it again as its header says."""
    import tomllib

    from packaging.requirements import Requirement
    from packaging.utils import canonicalize_name

    lines = (ROOT / "constraints.txt").read_text().splitlines()
    assert "constraints_text" in "\n".join(lines[:5]) and "pip install -c constraints.txt" in "\n".join(lines[:5])
    pins = {}
    for line in lines:
        if line.startswith("#"):
            continue
        name, _, version = line.partition("==")
        assert version and name == canonicalize_name(name), line
        pins[name] = version
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    for text in [*project["dependencies"], *(r for rs in project["optional-dependencies"].values() for r in rs)]:
        req = Requirement(text)
        name = canonicalize_name(req.name)
        assert name in pins, f"{name}: in pyproject, not pinned in constraints.txt"
        assert req.specifier.contains(pins[name]), f"{name}=={pins[name]} is outside pyproject's {req.specifier}"


def test_pinned_dependencies_follow_the_installed_requirements():
    from kpverify.audit.environment import constraints_text, pinned_dependencies

    pins = pinned_dependencies(ROOT / "pyproject.toml")
    for name in ("numpy", "hypothesis", "sortedcontainers", "pytest", "distributed", "dask"):  # direct and not
        assert pins[name] == metadata.version(name), name
    assert "kpverify" not in pins and list(pins) == sorted(pins)
    lines = constraints_text(ROOT / "pyproject.toml").splitlines()
    assert all(line.startswith("# ") for line in lines[:5]) and lines[5:] == [f"{n}=={v}" for n, v in pins.items()]
