"""examples/ and docs/scenarios.md: every scenario file simulates, the user-claim file audits and replays.

The scenarios are also validated against the scenario schema; the JSON blocks of
docs/scenarios.md are built, and its table names every operator kind.
"""

from __future__ import annotations

import contextlib
import io
import json
import re
from pathlib import Path

import jsonschema
import pytest

import kpverify
from kpverify.cli import main
from kpverify.engine import PROFILES
from kpverify.operators import OPERATOR_KINDS, operator_from_dict
from kpverify.scenario import Scenario
from kpverify.signals import signal_from_dict

ROOT = Path(__file__).resolve().parents[1]
EXAMPLES = ROOT / "examples"
SCENARIOS = sorted(EXAMPLES.glob("*.json"))
CLAIMS_FILE = EXAMPLES / "my_claims.py"
DOC = ROOT / "docs" / "scenarios.md"


def _cli(argv):
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        rc = main([str(a) for a in argv])
    return rc, out.getvalue(), err.getvalue()


def test_the_examples_are_there():
    names = {p.name for p in SCENARIOS}
    assert {"play-sine.json", "msma-fig5.json", "prandtl-ishlinskii-step.json", "two-solutions.json"} <= names
    assert CLAIMS_FILE.is_file()


@pytest.mark.parametrize("path", SCENARIOS, ids=lambda p: p.name)
def test_each_scenario_simulates_and_validates(path, tmp_path):
    data = json.loads(path.read_text())
    schema = json.loads((Path(kpverify.__file__).parent / "schemas" / "scenario.schema.json").read_text())
    jsonschema.Draft202012Validator(schema).validate(data)
    rc, out, err = _cli(["simulate", path, "--png", tmp_path / "s.png"])
    assert rc == 0, err
    lines = out.splitlines()
    traces = [line for line in lines if "final u" in line]
    assert len(traces) == (2 if data.get("second") else 1), out
    assert (tmp_path / "s.png").stat().st_size > 0
    assert data.get("note"), "every example says what it is"


def test_two_solutions_settle_at_the_same_output_and_different_u():
    rc, out, err = _cli(["simulate", EXAMPLES / "two-solutions.json"])
    assert rc == 0, err
    finals = [[float(x) for x in re.findall(r"final u (\S+)\s+w (\S+)", line)[0]] for line in out.splitlines()[1:]]
    (u1, w1), (u2, w2) = finals
    assert abs(w1 - 0.5) < 1e-3 and abs(w2 - 0.5) < 1e-3 and abs(u1 - u2) > 1.9


def test_a_scenario_without_second_is_one_solution():
    data = json.loads((EXAMPLES / "play-sine.json").read_text())
    assert "second" not in data
    assert Scenario.from_dict(data).second is None
    assert Scenario.from_dict(dict(data, second=None)).to_dict() == Scenario.from_dict(data).to_dict()


# --------------------------------------------------------------------------- docs/scenarios.md


def _json_blocks():
    return [json.loads(b) for b in re.findall(r"```json\n(.*?)```", DOC.read_text(), re.S)]


def test_the_doc_lists_every_operator_kind():
    text = DOC.read_text()
    for kind in OPERATOR_KINDS:
        assert f"| `{kind}` |" in text, kind


def test_every_json_block_of_the_doc_builds():
    blocks = _json_blocks()
    full = [b for b in blocks if "schema" in b]
    assert len(full) == 1 and len(blocks) >= 6
    for b in blocks:
        if "schema" in b:
            Scenario.from_dict(b).build()
        elif b["kind"] in OPERATOR_KINDS:
            operator_from_dict(b)
        else:
            signal_from_dict(b)


def test_the_doc_scenario_is_the_play_example_and_its_output_is_current(tmp_path):
    (doc_scenario,) = [b for b in _json_blocks() if "schema" in b]
    hand_written = tmp_path / "hand-written.json"
    hand_written.write_text(json.dumps(doc_scenario))
    shown = re.search(r"\$ kpverify simulate examples/play-sine.json\n(.*?)```", DOC.read_text(), re.S).group(1)
    for path in (EXAMPLES / "play-sine.json", hand_written):
        rc, out, err = _cli(["simulate", path])
        assert rc == 0 and out == shown, err


# --------------------------------------------------------------------------- examples/my_claims.py


@pytest.fixture(scope="module")
def user_audit(tmp_path_factory):
    out = tmp_path_factory.mktemp("user-audit")
    rc, stdout, err = _cli(["audit", "--claims-file", CLAIMS_FILE, "--profile", "quick", "--out", out])
    return {"rc": rc, "stdout": stdout, "err": err, "out": out, "doc": json.loads((out / "audit.json").read_text())}


def test_the_claims_file_alone_audits_only_its_claims(user_audit):
    assert user_audit["rc"] == 0, user_audit["err"]
    claims = {c["key"]: c for c in user_audit["doc"]["claims"]}
    assert set(claims) == {"my-sharper-error-bound.as-stated", "my-output-in-range.as-stated"}
    refuted, holds = claims["my-sharper-error-bound.as-stated"], claims["my-output-in-range.as-stated"]
    assert refuted["verdict"] == "refuted" and refuted["certified"]
    assert holds["verdict"] == "holds" and holds["shrink_steps"] == 0
    # cases counts the search; the evaluations spent shrinking are reported beside it
    most = PROFILES["quick"]["max_examples"]
    assert 1 <= refuted["cases"] <= most and refuted["shrink_steps"] > 0
    assert holds["decided"] <= holds["cases"] <= most


def test_the_report_replays_a_user_claim_with_its_file(user_audit):
    out = user_audit["out"]
    pages = "\n".join(p.read_text() for p in out.rglob("*.md"))
    commands = [line for line in pages.splitlines() if line.startswith("kpverify replay ")]
    assert commands and all(f"--claims-file {CLAIMS_FILE}" in c for c in commands), commands
    cx = out / "counterexamples" / "my-sharper-error-bound.as-stated.json"
    rc, stdout, err = _cli(["replay", cx, "--claims-file", CLAIMS_FILE])
    assert rc == 0, err
    assert "reproduces: yes" in stdout
    rc, _, err = _cli(["replay", cx])
    assert rc == 2 and "needs --claims-file FILE.py" in err and len(err.strip().splitlines()) == 1
    rc, stdout, err = _cli(["simulate", cx, "--claims-file", CLAIMS_FILE])
    assert rc == 0 and "final u" in stdout, err


def test_the_claim_authors_page_runs():
    """docs/claims.md: its example runs (search, shrink, certify) and it names every Claim member it documents."""
    from kpverify.claims.base import Claim

    text = (ROOT / "docs" / "claims.md").read_text()
    for block in re.findall(r"```python\n(.*?)```", text, re.S):
        exec(compile(block, "docs/claims.md", "exec"), {"__name__": "claims_doc"})
    for member in ("cases()", "evaluate(case, method)", "violated_hypotheses(case)", "min_decided", "Undecided",
                   "CERTIFIED_REFERENCE", "INDEPENDENT", "error_estimate_u", "certifiable_scale", "second=",
                   "OperatorCase", "ProblemPair", "level_set"):
        assert member in text, member
    assert all(hasattr(Claim, m) for m in ("cases", "evaluate", "violated_hypotheses", "min_decided", "describe"))


def test_the_doc_error_line_is_current(tmp_path):
    data = json.loads((EXAMPLES / "play-sine.json").read_text())
    data["operator"] = {"kind": "play"}
    path = tmp_path / "no-a.json"
    path.write_text(json.dumps(data))
    rc, _, err = _cli(["simulate", path])
    assert rc == 2
    assert len(err.splitlines()) == 1 and f"`{err.strip()}`" in DOC.read_text()
