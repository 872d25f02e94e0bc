"""The audit end to end, in-process, on two fast claims with a tiny profile (engine.PROFILES is patched).

Also: the counterexample and scenario JSON Schemas, checked with ``jsonschema`` (the ``test`` extra);
a test also checks that they use only the keywords listed in ``SUPPORTED`` (jsonschema ignores unknown ones).
"""

from __future__ import annotations

import contextlib
import copy
import io
import json
import math
import zlib
from pathlib import Path

import jsonschema
import numpy as np
import pytest
import referencing

import kpverify
from kpverify import engine
from kpverify.audit import claim_seed, run_audit, strip_timing
from kpverify.claims import CLAIMS, VARIANTS
from kpverify.claims.base import Claim, Evaluation
from kpverify.cli import main
from kpverify.errors import ParameterError
from kpverify.scenario import Scenario

TINY = {"max_examples": 4, "time_budget": None}
REFUTED = "boundedness.as-stated"
FAST_CANDIDATES = ["operator-lipschitz.as-stated", "lipschitz-estimate.numerical-section",
                   "operator-lipschitz.numerical-section"]
SEED = 0
SCHEMAS = Path(kpverify.__file__).parent / "schemas"


def _fast_claim():
    for key in FAST_CANDIDATES:
        if key in CLAIMS:
            return key
    return None


KEYS = [REFUTED] + ([_fast_claim()] if _fast_claim() else [])


# --------------------------------------------------------------------------- the JSON Schemas, with jsonschema

#: The keywords the schemas use: jsonschema ignores a keyword it does not know, so a misspelt one
#: ("requried") would validate everything; ``_walk`` rejects any keyword not in this list.
SUPPORTED = {"$schema", "$id", "title", "description", "type", "required", "properties", "additionalProperties",
             "items", "minItems", "maxItems", "enum", "const", "anyOf", "oneOf", "allOf", "$ref", "$defs",
             "exclusiveMinimum", "minimum", "minLength"}


def load_schema(name: str) -> dict:
    return json.loads((SCHEMAS / name).read_text())


def _registry():
    resources = [(s["$id"], referencing.Resource.from_contents(s))
                 for s in (load_schema("scenario.schema.json"), load_schema("counterexample.schema.json"))]
    return referencing.Registry().with_resources(resources)


def errors(x, schema: dict, base: str = "counterexample.schema.json", path: str = "$") -> list[str]:
    """The messages of validating ``x`` against ``schema`` (draft 2020-12), a whole schema file or a part of
    ``base``; a part keeps the file's $id and $defs, so its references resolve as in the file."""
    doc = load_schema(base)
    if "$id" not in schema:
        schema = {**schema, "$id": doc["$id"], "$defs": {**doc.get("$defs", {}), **schema.get("$defs", {})}}
    validator = jsonschema.Draft202012Validator(schema, registry=_registry())
    return sorted(f"{path}{e.json_path[1:]}: {e.message}" for e in validator.iter_errors(x))


def _walk(schema, where="$"):
    assert isinstance(schema, dict), where
    unknown = set(schema) - SUPPORTED
    assert not unknown, f"{where}: keywords outside the list the schemas use (a typo?): {unknown}"
    for key in ("properties", "$defs"):
        for k, sub in schema.get(key, {}).items():
            _walk(sub, f"{where}.{key}.{k}")
    for key in ("items", "additionalProperties"):
        if isinstance(schema.get(key), dict):
            _walk(schema[key], f"{where}.{key}")
    for key in ("anyOf", "oneOf", "allOf"):
        for i, sub in enumerate(schema.get(key, [])):
            _walk(sub, f"{where}.{key}[{i}]")


# --------------------------------------------------------------------------- fixtures


@pytest.fixture(scope="module")
def tiny():
    with pytest.MonkeyPatch.context() as mp:
        mp.setitem(engine.PROFILES, "tiny", TINY)
        yield "tiny"


def _run_cli(argv):
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        rc = main(argv)
    return rc, out.getvalue(), err.getvalue()


@pytest.fixture(scope="module")
def audit(tiny, tmp_path_factory):
    out = tmp_path_factory.mktemp("audit")
    rc, stdout, stderr = _run_cli(["audit", "--profile", tiny, "--claims", *KEYS, "--seed", str(SEED), "--out", str(out)])
    doc = json.loads((out / "audit.json").read_text())
    return {"out": out, "rc": rc, "stdout": stdout, "stderr": stderr, "doc": doc,
            "md": (out / "audit.md").read_text()}


def _entry(doc, key):
    (entry,) = [c for c in doc["claims"] if c["key"] == key]
    return entry


# --------------------------------------------------------------------------- the audit


def test_exit_status_progress_and_summary(audit):
    assert audit["rc"] == 0, audit["stderr"]  # a refuted theorem is a finding
    err = audit["stderr"]
    assert f"[1/{len(KEYS)}]" in err and f"[{len(KEYS)}/{len(KEYS)}]" in err
    assert f"{REFUTED}: refuted" in err
    assert "Traceback" not in err
    out = audit["stdout"]
    assert out.splitlines()[0].split() == ["claim", "variant", "verdict", "cases", "violation", "certainty"]
    assert "refuted" in out and "took" in out


def test_audit_json_structure(audit):
    doc = audit["doc"]
    assert doc["kpverify_version"] == kpverify.__version__
    assert doc["profile"] == "tiny" and doc["seed"] == SEED
    assert doc["profile_settings"] == {"max_examples": 4, "time_budget": None}
    assert [c["key"] for c in doc["claims"]] == KEYS
    for c in doc["claims"]:
        for key in ("id", "variant", "verdict", "cases", "max_margin_ratio", "counterexample", "reason", "coverage",
                    "undecided_reasons", "seed", "timing"):
            assert key in c, key
        assert c["verdict"] in ("holds", "refuted", "inconclusive")
        assert isinstance(c["cases"], int) and c["cases"] > 0
        assert c["seed"] == SEED + zlib.crc32(c["key"].encode())
        assert isinstance(c["timing"]["elapsed_seconds"], float) and c["timing"]["cpu_seconds"] >= 0
    ref = _entry(doc, REFUTED)
    assert ref["verdict"] == "refuted" and ref["certified"] is True
    assert ref["counterexample"] == f"counterexamples/{REFUTED}.json"
    assert ref["max_margin_ratio"] > 1
    if len(KEYS) > 1:
        fast = _entry(doc, KEYS[1])
        assert fast["counterexample"] is None and fast["files"] == {}
    assert doc["summary"]["refuted"] >= 1
    assert "total_seconds" in doc["timing"] and "claims_cpu_seconds" in doc["timing"] and doc["run"]["workers"] == 1


def test_audit_md_sections(audit):
    md, out = audit["md"], audit["out"]
    assert "| claim | variant | verdict | cases | lhs | bound | violation | certainty |" in md
    assert "margin" not in md
    assert md.index("## Summary") < md.index("## By theorem")
    for key in KEYS:
        assert f"(claims/{key}.md)" in md
    page = (out / "claims" / f"{REFUTED}.md").read_text()
    for text in ("# boundedness (as-stated)", "**Statement.**", "**Variant:** as-stated", "**Hypotheses (as tested).**",
                 "**Reading.**", "**Verdict: refuted**", "## Evidence", "cases tried:", "coverage",
                 "## Minimal counterexample", "- operator:", "- input:", "- gain: K =", "- initial state:",
                 "- horizon:", "- measured:", "certainty ratio", f"kpverify replay {out}/counterexamples/{REFUTED}.json",
                 f"rerun {out}/counterexamples/{REFUTED}.rrd"):
        assert text in page, text
    # relative links that resolve inside the output folder, from audit.md and from the claim pages
    import re

    for key in KEYS:
        assert (out / "claims" / f"{key}.md").is_file()
    links = re.findall(r"\]\(([^)#]+)\)", page)
    assert f"../counterexamples/{REFUTED}.png" in links and f"../counterexamples/{REFUTED}.rrd" in links
    for link in links:
        assert (out / "claims" / link).resolve().is_file(), link
    for link in re.findall(r"\]\(([^)#]+)\)", md):
        assert (out / link).is_file(), link


def test_counterexample_files(audit):
    base = audit["out"] / "counterexamples"
    rec = json.loads((base / f"{REFUTED}.json").read_text())
    assert rec["schema"] == "kpverify.counterexample" and rec["claim"] == "boundedness"
    assert rec["certificate"]["certified"] is True
    assert (base / f"{REFUTED}.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    from rerun.chunk import RrdReader

    reader = RrdReader(base / f"{REFUTED}.rrd")
    (store,) = reader.recordings()
    chunks = list(reader.stream(store=store).to_chunks())
    entities = {c.entity_path for c in chunks}
    for e in ("/state/u/u", "/signals/u/r", "/signals/u/w", "/signals/u/e", "/signals/u/gamma_l", "/violation/quantity",
              "/violation/bound", "/phase/uw/curve/gamma_l", "/phase/uw/trajectory/u", "/phase/uw/point/u", "/summary"):
        assert e in entities, e
    (summary,) = [c for c in chunks if c.entity_path == "/summary"]
    text = str(summary.to_record_batch()["TextDocument:text"].to_pylist())
    assert "kpverify replay" in text and "Hypotheses" in text and "certainty ratio" in text


def test_every_written_counterexample_validates(audit):
    files = sorted((audit["out"] / "counterexamples").glob("*.json"))
    assert files
    for f in files:
        rec = json.loads(f.read_text())
        assert errors(rec, load_schema("counterexample.schema.json")) == [], f.name


def test_replay_reproduces(audit, tmp_path):
    path = audit["out"] / "counterexamples" / f"{REFUTED}.json"
    rc, out, err = _run_cli(["replay", str(path), "--rrd", str(tmp_path / "replay.rrd")])
    assert rc == 0, err
    assert "reproduces: yes" in out and "error estimate" in out
    assert "against bound" in out and "violation lhs - bound" in out and "certainty ratio" in out
    assert "margin" not in out  # the report's words (casewords): violation and certainty, not margin
    assert (tmp_path / "replay.rrd").is_file()


def test_replay_that_does_not_reproduce_exits_1(audit, tmp_path):
    rec = json.loads((audit["out"] / "counterexamples" / f"{REFUTED}.json").read_text())
    ramp = {"kind": "piecewise_linear", "x": [0.0, 1.0], "y": [0.0, 2.0], "extrapolation": "constant"}
    rec["case"] = dict(rec["case"], operator={"kind": "generalized_play", "left": ramp, "right": ramp},
                       signal={"kind": "constant", "value": 1.0}, t_end=20.0)  # the claim's horizon: it fits
    p = tmp_path / "bounded.json"
    p.write_text(json.dumps(rec))
    rc, out, err = _run_cli(["replay", str(p)])
    assert rc == 1, err
    assert "reproduces: NO" in out


@pytest.mark.slow
def test_fail_on_refuted_with_workers_is_identical_to_serial(audit, tiny, tmp_path):
    rc, out, err = _run_cli(["audit", "--profile", tiny, "--claims", *KEYS, "--seed", str(SEED), "--out",
                             str(tmp_path), "--workers", "2", "--fail-on", "refuted"])
    assert rc == 1, err
    doc = json.loads((tmp_path / "audit.json").read_text())
    assert doc["run"]["workers"] == 2
    assert strip_timing(doc) == strip_timing(audit["doc"])


def test_strip_timing_and_claim_seed():
    doc = {"a": 1, "timing": {}, "run": {}, "claims": [{"id": "x", "timing": {"elapsed_seconds": 1.0}}]}
    assert strip_timing(doc) == {"a": 1, "claims": [{"id": "x"}]}
    assert claim_seed(5, "boundedness.as-stated") == 5 + zlib.crc32(b"boundedness.as-stated")


# --------------------------------------------------------------------------- hooks and failures


class _WithSeries:
    """Delegates to the boundedness claim and adds the optional violation_series hook."""

    def __init__(self, claim):
        self._c = claim

    def __getattr__(self, name):
        return getattr(self._c, name)

    def violation_series(self, case, method):
        t = np.linspace(0.0, case.t_end, 11)
        return t, 2.0 * t, 1.0


def test_violation_series_hook(audit):
    from kpverify.cases import case_from_dict
    from kpverify.replay import case_view

    rec = json.loads((audit["out"] / "counterexamples" / f"{REFUTED}.json").read_text())
    case = case_from_dict(rec["case"])
    ev = Evaluation(10.0, 0.0, t_violation=4.0)
    view = case_view(case, _WithSeries(CLAIMS[REFUTED]), ev)
    assert view.violation.t.size == 11 and view.violation.quantity[-1] == 2.0 * case.t_end
    assert float(view.violation.bound) == 1.0 and view.violation.t_violation == 4.0
    flat = case_view(case, CLAIMS[REFUTED], ev).violation  # without the hook: lhs against rhs
    assert list(flat.quantity) == [10.0, 10.0] and flat.bound == 0.0 and list(flat.t) == [0.0, case.t_end]


class _Broken(Claim):
    """Evaluates one case, then raises."""

    id = "broken"
    variant = "as-stated"
    statement = "evaluated once"

    def __init__(self):
        self.calls = 0

    def cases(self):
        from hypothesis import strategies as st

        return st.integers()

    def evaluate(self, case, method="reference"):
        self.calls += 1
        if self.calls > 1:
            raise ValueError("boom")
        return Evaluation(0.0, 1.0)


def test_a_claim_that_raises_is_reported_not_fatal(tiny, tmp_path):
    outcome = run_audit([_Broken()], profile=tiny, seed=0, out=tmp_path)
    (c,) = outcome.doc["claims"]
    assert c["verdict"] == "inconclusive" and "ValueError: boom" in c["error"]
    md = (tmp_path / "audit.md").read_text()
    assert "inconclusive (error)" in md and "the claim raised an error" in md
    assert "ValueError: boom" in (tmp_path / "claims" / f"{c['key']}.md").read_text()


def test_bad_out_and_profile(tiny, tmp_path):
    f = tmp_path / "file"
    f.write_text("x")
    with pytest.raises(ParameterError, match="^out:"):
        run_audit([_Broken()], profile=tiny, out=f / "sub")
    with pytest.raises(ParameterError, match="^out:"):
        run_audit([_Broken()], profile=tiny, out=f)
    with pytest.raises(ParameterError, match="^profile:"):
        run_audit([_Broken()], profile="nope", out=tmp_path)
    with pytest.raises(ParameterError, match="^workers:"):
        run_audit([_Broken()], profile=tiny, out=tmp_path, workers=0)


# --------------------------------------------------------------------------- schemas


@pytest.mark.parametrize("name", ["scenario.schema.json", "counterexample.schema.json"])
def test_schema_files_use_only_known_keywords(name):
    schema = load_schema(name)
    assert schema["$schema"] == "https://json-schema.org/draft/2020-12/schema"
    _walk(schema)


def test_counterexample_schema_variants_match_the_claims():
    assert load_schema("counterexample.schema.json")["properties"]["variant"]["enum"] == list(VARIANTS)


def _scenarios():
    from kpverify.curves import PiecewiseLinear
    from kpverify.operators import GeneralizedPlay
    from kpverify.signals import signal_from_dict

    op = GeneralizedPlay(PiecewiseLinear([0.0, 1.0], [0.0, 1.0]), PiecewiseLinear([0.5, 1.5], [0.0, 1.0]))
    r = signal_from_dict({"kind": "constant", "value": 0.5})
    return [Scenario.make(op, r, K=2.0, u0=0.1, w0=0.0, t_end=3.0),
            Scenario.make(op, r, K=2.0, u0=0.1, w0=None, t_end=3.0, second=(0.7, 0.2), note="two"),
            Scenario.make(op, r, K=2.0, u0=0.1, w0=np.array([0.0]), t_end=3.0)]


def test_scenario_schema_describes_to_dict():
    schema = load_schema("scenario.schema.json")
    for sc in _scenarios():
        d = json.loads(json.dumps(sc.to_dict()))
        assert errors(d, schema, "scenario.schema.json") == []
        assert Scenario.from_dict(d).to_dict() == d
    bad = json.loads(json.dumps(_scenarios()[0].to_dict()))
    for mutate in (lambda d: d.pop("K"), lambda d: d.update(K=-1.0), lambda d: d.update(schema_version=2),
                   lambda d: d.update(extra=1), lambda d: d["operator"].pop("kind"),
                   lambda d: d.update(initial={"u0": "0"}), lambda d: d.update(second={"u0": 1.0, "w0": "x"})):
        d = copy.deepcopy(bad)
        mutate(d)
        assert errors(d, schema, "scenario.schema.json"), d


def test_counterexample_schema_rejects_broken_records(audit):
    rec = json.loads((audit["out"] / "counterexamples" / f"{REFUTED}.json").read_text())
    schema = load_schema("counterexample.schema.json")
    for mutate in (lambda d: d.pop("certificate"), lambda d: d.update(variant="other"),
                   lambda d: d["evaluation"].update(lhs="big"), lambda d: d["case"].pop("type"),
                   lambda d: d["case"].update(type="operator"), lambda d: d["certificate"].update(certified=1)):
        d = copy.deepcopy(rec)
        mutate(d)
        assert errors(d, schema), d
    op_case = {"type": "operator", "operator": {"kind": "play", "a": 0.5}, "t": [0.0, 1.0], "u1": [0.0, 1.0],
               "u2": [0.0, 0.5], "w01": None, "w02": [0.1], "window": [0, -1]}
    good = dict(rec, case=op_case, evaluation=dict(rec["evaluation"], lhs="inf", margin_ratio=None))
    assert errors(good, schema) == []


@pytest.mark.parametrize("name", ["scenario.schema.json", "counterexample.schema.json"])
def test_schema_files_are_valid_draft_2020_12(name):
    jsonschema.Draft202012Validator.check_schema(load_schema(name))


def test_the_validator_reports_what_fails():
    schema = load_schema("scenario.schema.json")
    assert errors({"schema": "kpverify.scenario"}, schema, "scenario.schema.json")[0].startswith("$: ")
    assert errors(True, {"const": 1}) != [] and errors(1, {"const": 1}) == []  # a bool is not the number 1
    assert errors({"K": 0}, schema["properties"]["K"], "scenario.schema.json") != []


def test_simulate_in_process(audit, tmp_path):
    rec = json.loads((audit["out"] / "counterexamples" / f"{REFUTED}.json").read_text())
    p = tmp_path / "scenario.json"
    p.write_text(json.dumps(dict({k: v for k, v in rec["case"].items() if k != "type"}, t_end=2.0)))
    rc, out, err = _run_cli(["simulate", str(p), "--png", str(tmp_path / "s.png"), "--rrd", str(tmp_path / "s.rrd")])
    assert rc == 0, err
    for text in ("final u", "max|e|", "events", "error estimate"):
        assert text in out
    assert (tmp_path / "s.png").is_file() and (tmp_path / "s.rrd").is_file()
    rc, out, err = _run_cli(["simulate", str(p), "--method", "euler"])
    assert rc == 0 and "method euler" in out
    assert not math.isnan(float(out.split("error estimate")[-1].split()[0]))


class _Warns(_Broken):
    id = "warns"

    def evaluate(self, case, method="reference"):
        import warnings

        warnings.warn("invalid value encountered", RuntimeWarning)
        return Evaluation(0.0, 1.0)


def test_warnings_are_counted_not_printed(tiny, tmp_path, capsys):
    outcome = run_audit([_Warns()], profile=tiny, seed=0, out=tmp_path)
    (c,) = outcome.doc["claims"]
    (text, n), = c["warnings"].items()
    assert text.startswith("RuntimeWarning: invalid value encountered (test_audit.py:") and n == c["cases"]
    assert "RuntimeWarning" not in capsys.readouterr().err
    assert "warnings raised during the search" in (tmp_path / "claims" / f"{c['key']}.md").read_text()


def test_operator_level_case_plot_and_recording(tmp_path):
    from kpverify.cases import OperatorCase
    from kpverify.plots import plot_view
    from kpverify.replay import case_view, write_view_recording

    t = np.linspace(0.0, 1.0, 6)
    case = OperatorCase({"kind": "play", "a": 0.25}, t, np.array([0, 1, 0.2, 0.8, -0.5, 0.0]),
                        np.array([0, 0.9, 0.3, 0.7, -0.4, 0.1]), 0.0, 0.1)
    claim = CLAIMS.get("lipschitz-estimate.as-stated") or CLAIMS[REFUTED]
    view = case_view(case, claim, Evaluation(0.3, 0.2, t_violation=0.4))
    assert view.kind == "operator" and [tr.label for tr in view.traces] == ["u1", "u2"]
    assert [c.name for c in view.curves] == ["gamma_l", "gamma_r"]
    assert plot_view(tmp_path / "op.png", view, title="operator case").read_bytes()[:4] == b"\x89PNG"
    assert write_view_recording(tmp_path / "op.rrd", view, "# operator case").is_file()


class _BrokenAtOnce(_Broken):
    """Raises on its very first evaluation: a real error, not 'the search drew no valid case'."""

    id = "broken-at-once"

    def evaluate(self, case, method="reference"):
        raise ValueError("boom at once")


def test_a_claim_raising_on_its_first_case_is_an_error_not_an_empty_search(tiny, tmp_path):
    with pytest.raises(ValueError, match="boom at once"):
        engine.run_claim(_BrokenAtOnce(), max_examples=4, seed=0)
    outcome = run_audit([_BrokenAtOnce()], profile=tiny, seed=0, out=tmp_path)
    (c,) = outcome.doc["claims"]
    assert c["verdict"] == "inconclusive" and "ValueError: boom at once" in c["error"]
    assert "drew no valid case" not in c["reason"]


def test_target_ignores_ratios_within_the_error_estimate(monkeypatch):
    """In an equality case the margin ratio above 1 is rounding noise: target() must not climb on it."""
    seen = []
    monkeypatch.setattr(engine, "target", lambda value, label="": seen.append(value))

    class _Equality(_Broken):
        id = "equality"

        def evaluate(self, case, method="reference"):
            return Evaluation(1.0 + 1e-13, 1.0, error_estimate=1e-12)

    engine.run_claim(_Equality(), max_examples=5, seed=0)
    assert seen and all(v == 1.0 for v in seen)
