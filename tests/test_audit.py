"""The audit end to end, in-process, on two fast claims with a tiny profile (engine.PROFILES is patched).

Also: the counterexample and scenario JSON Schemas.  ``jsonschema`` is not a
dependency, so the files are checked with the small validator below (the subset
of draft 2020-12 the schemas use; a test checks they use nothing else), and
additionally with ``jsonschema`` when it is installed.
"""

from __future__ import annotations

import contextlib
import copy
import io
import json
import math
import zlib
from pathlib import Path

import numpy as np
import pytest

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


# --------------------------------------------------------------------------- a small JSON Schema validator

SUPPORTED = {"$schema", "$id", "title", "description", "type", "required", "properties", "additionalProperties",
             "items", "minItems", "maxItems", "enum", "const", "anyOf", "oneOf", "allOf", "$ref", "$defs",
             "exclusiveMinimum", "minimum", "minLength"}


def load_schema(name: str) -> dict:
    return json.loads((SCHEMAS / name).read_text())


def _resolve(ref: str, base: str):
    file, _, frag = ref.partition("#")
    name = file or base
    node = load_schema(name)
    for part in [p for p in frag.split("/") if p]:
        node = node[part]
    return node, name


def _is_type(x, t: str) -> bool:
    return {
        "object": lambda: isinstance(x, dict),
        "array": lambda: isinstance(x, list),
        "string": lambda: isinstance(x, str),
        "number": lambda: isinstance(x, (int, float)) and not isinstance(x, bool),
        "integer": lambda: isinstance(x, int) and not isinstance(x, bool),
        "boolean": lambda: isinstance(x, bool),
        "null": lambda: x is None,
    }[t]()


def _equal(a, b) -> bool:
    return isinstance(a, bool) == isinstance(b, bool) and a == b


def errors(x, schema: dict, base: str = "counterexample.schema.json", path: str = "$") -> list[str]:
    out = []
    if "$ref" in schema:
        target, name = _resolve(schema["$ref"], base)
        out += errors(x, target, name, path)
    if "type" in schema:
        types = schema["type"] if isinstance(schema["type"], list) else [schema["type"]]
        if not any(_is_type(x, t) for t in types):
            return out + [f"{path}: expected {types}, got {type(x).__name__}"]
    if "const" in schema and not _equal(x, schema["const"]):
        out.append(f"{path}: expected {schema['const']!r}, got {x!r}")
    if "enum" in schema and not any(_equal(x, e) for e in schema["enum"]):
        out.append(f"{path}: {x!r} not in {schema['enum']}")
    if "minLength" in schema and isinstance(x, str) and len(x) < schema["minLength"]:
        out.append(f"{path}: shorter than {schema['minLength']}")
    if "exclusiveMinimum" in schema and _is_type(x, "number") and not x > schema["exclusiveMinimum"]:
        out.append(f"{path}: {x} <= {schema['exclusiveMinimum']}")
    if "minimum" in schema and _is_type(x, "number") and not x >= schema["minimum"]:
        out.append(f"{path}: {x} < {schema['minimum']}")
    if isinstance(x, dict):
        for key in schema.get("required", []):
            if key not in x:
                out.append(f"{path}: missing {key!r}")
        props = schema.get("properties", {})
        for key, value in x.items():
            if key in props:
                out += errors(value, props[key], base, f"{path}.{key}")
            elif schema.get("additionalProperties") is False:
                out.append(f"{path}: unexpected {key!r}")
            elif isinstance(schema.get("additionalProperties"), dict):
                out += errors(value, schema["additionalProperties"], base, f"{path}.{key}")
    if isinstance(x, list):
        if "minItems" in schema and len(x) < schema["minItems"]:
            out.append(f"{path}: fewer than {schema['minItems']} items")
        if "maxItems" in schema and len(x) > schema["maxItems"]:
            out.append(f"{path}: more than {schema['maxItems']} items")
        if "items" in schema:
            for i, v in enumerate(x):
                out += errors(v, schema["items"], base, f"{path}[{i}]")
    for sub in schema.get("allOf", []):
        out += errors(x, sub, base, path)
    if "anyOf" in schema and all(errors(x, s, base, path) for s in schema["anyOf"]):
        out.append(f"{path}: matches none of anyOf")
    if "oneOf" in schema:
        ok = sum(1 for s in schema["oneOf"] if not errors(x, s, base, path))
        if ok != 1:
            out.append(f"{path}: matches {ok} of oneOf (expected exactly 1)")
    return out


def _walk(schema, where="$"):
    assert isinstance(schema, dict), where
    unknown = set(schema) - SUPPORTED
    assert not unknown, f"{where}: keywords the test validator does not know: {unknown}"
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
    assert out.splitlines()[0].split() == ["claim", "variant", "verdict", "cases", "margin"]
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
    assert md.index("## Summary") < md.index(f"## {REFUTED.replace('.', ' (')})")
    assert "| claim | variant | verdict | cases | margin |" in md
    for key in KEYS:
        cid, variant = key.split(".", 1)
        assert f"## {cid} ({variant})" in md
    sec = md[md.index("## boundedness (as-stated)"):]
    for text in ("**Statement.**", "**Variant:** as-stated", "**Hypotheses (as tested).**", "**Reading.**",
                 "**Verdict: refuted**", "### Evidence", "cases tried:", "coverage", "largest margin ratio seen:",
                 "### Minimal counterexample", "- operator:", "- input:", "- gain: K =", "- initial state:",
                 "- horizon:", "- measured:", f"kpverify replay {out}/counterexamples/{REFUTED}.json"):
        assert text in sec, text
    # relative links that resolve inside the output folder
    import re

    links = re.findall(r"\]\(([^)#]+)\)", md)
    assert f"counterexamples/{REFUTED}.png" in links and f"counterexamples/{REFUTED}.rrd" in links
    for link in links:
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
    for e in ("/timeseries/u/u", "/timeseries/u/r", "/timeseries/u/e", "/timeseries/u/gamma_l", "/violation/quantity",
              "/violation/bound", "/phase/uw/curve/gamma_l", "/phase/uw/trajectory/u", "/summary"):
        assert e in entities, e
    (summary,) = [c for c in chunks if c.entity_path == "/summary"]
    text = str(summary.to_record_batch()["TextDocument:text"].to_pylist())
    assert "kpverify replay" in text and "Hypotheses" in text and "margin ratio" in text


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
    assert "reproduces: yes" in out and "margin ratio" in out and "error estimate" in out
    assert (tmp_path / "replay.rrd").is_file()


def test_replay_that_does_not_reproduce_exits_1(audit, tmp_path):
    rec = json.loads((audit["out"] / "counterexamples" / f"{REFUTED}.json").read_text())
    ramp = {"kind": "piecewise_linear", "x": [0.0, 1.0], "y": [0.0, 2.0], "extrapolation": "constant"}
    rec["case"] = dict(rec["case"], operator={"kind": "generalized_play", "left": ramp, "right": ramp},
                       signal={"kind": "constant", "value": 1.0}, t_end=2.0)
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
    assert "inconclusive (error)" in md and "ValueError: boom" in md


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


def test_with_jsonschema_when_installed(audit):
    jsonschema = pytest.importorskip("jsonschema")
    referencing = pytest.importorskip("referencing")
    scen, cx = load_schema("scenario.schema.json"), load_schema("counterexample.schema.json")
    registry = referencing.Registry().with_resources(
        [(s["$id"], referencing.Resource.from_contents(s)) for s in (scen, cx)])
    validator = jsonschema.Draft202012Validator(cx, registry=registry)
    jsonschema.Draft202012Validator.check_schema(cx)
    for f in (audit["out"] / "counterexamples").glob("*.json"):
        validator.validate(json.loads(f.read_text()))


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
    assert "warnings raised during the search" in (tmp_path / "audit.md").read_text()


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
