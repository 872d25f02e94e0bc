"""Fuzzing the file readers (issue #13): Hypothesis mutates the committed counterexample files
(reports/counterexamples/*.json), the example scenarios (examples/*.json) and the sample scenario -- one value replaced by a hostile one
(huge, tiny, non-finite, a numeric string, null, a list, a 400-digit integer), a field deleted or
added, a value wrapped in a list -- and runs ``kpverify simulate`` on the result (in-process,
under a SIGALRM timeout) and, for a counterexample, replay's reading of the file.  Every outcome
must be a clean exit 2 with one stderr line naming a field, or a successful run whose numbers are
finite and which raised no warning; an added field must never be ignored.  Fixed budget
(``MAX_EXAMPLES``, derandomized); no traceback, no hang, no NaN.
"""

from __future__ import annotations

import copy
import json
import math
import re
import signal
import warnings
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from kpverify.cli import main
from kpverify.errors import KpverifyError

from sample_files import SCENARIO  # noqa: E402 - pytest puts tests/ on sys.path

ROOT = Path(__file__).resolve().parents[1]
FILES = sorted((ROOT / "reports" / "counterexamples").glob("*.json"))
SCENARIOS = sorted((ROOT / "examples").glob("*.json"))
DOCS = ([("scenario", SCENARIO)] + [("scenario", json.loads(p.read_text())) for p in SCENARIOS]
        + [(p.name, json.loads(p.read_text())) for p in FILES])
MAX_EXAMPLES = 250  # ~10 s
TIMEOUT_S = 30
#: parts of a counterexample nobody reads back (texts, the certificate's record): not fuzzed
UNREAD = ("statement", "hypotheses", "certificate", "details", "quantity", "bound", "kpverify_version", "note")
HOSTILE = [1e308, -1e308, 1e51, 5e-324, 0, -1, 0.0, float("nan"), float("inf"), "1.0", "", None, True, [], {},
           [1.0], [0.0, "1.0"], [0.0, None], 10**400, "inf", {"kind": "constant", "value": 1.0}]
ERROR_LINE = re.compile(r"^kpverify simulate: error: (\S+?): expected .+")
NUMBER = re.compile(r"(?<![\w.])(nan|inf|-inf)(?![\w])")


def _paths(node, prefix=()):
    """Every (path, value) below ``node`` except the parts nobody reads."""
    if isinstance(node, dict):
        items = node.items()
    elif isinstance(node, list):
        items = enumerate(node)
    else:
        return
    for k, v in items:
        if k in UNREAD:
            continue
        yield prefix + (k,), v
        yield from _paths(v, prefix + (k,))


def _at(doc, path):
    node = doc
    for k in path[:-1]:
        node = node[k]
    return node, path[-1]


@st.composite
def mutated(draw):
    name, original = draw(st.sampled_from(DOCS))
    doc = copy.deepcopy(original)
    paths = [p for p, _ in _paths(doc)]
    path = draw(st.sampled_from(paths))
    parent, key = _at(doc, path)
    op = draw(st.sampled_from(["replace", "replace", "replace", "delete", "add", "wrap"]))
    added = None
    if op == "replace":
        parent[key] = draw(st.sampled_from(HOSTILE) | st.floats(allow_nan=False, width=64))
    elif op == "delete" and isinstance(parent, dict):
        del parent[key]
    elif op == "wrap":
        parent[key] = [parent[key]]
    elif op == "add" and isinstance(parent[key], dict):
        added = draw(st.sampled_from(["secnd", "x_", "omgea", "extra"]))
        parent[key][added] = draw(st.sampled_from([0.0, None, "x"]))
    elif op == "add" and isinstance(parent, dict):
        added = "typo_" + str(key)
        parent[added] = parent[key]
    return name, doc, op, path, added, _top_names(original)


def _top_names(doc) -> set:
    """The names a message may start with: the file's fields, its case's, and the file-level names."""
    case = doc.get("case") if isinstance(doc.get("case"), dict) else {}
    first = case.get("first") if isinstance(case.get("first"), dict) else {}
    return set(doc) | set(case) | set(first) | {"scenario", "counterexample", "case"}


class _Hang(Exception):
    pass


def _alarm(signum, frame):
    raise _Hang()


def _simulate(path):
    """(exit status, stdout, stderr, warnings) of ``kpverify simulate path``, in-process under a timeout."""
    import contextlib
    import io

    out, err = io.StringIO(), io.StringIO()
    old = signal.signal(signal.SIGALRM, _alarm)
    signal.alarm(TIMEOUT_S)
    try:
        with warnings.catch_warnings(record=True) as caught, contextlib.redirect_stdout(out), \
                contextlib.redirect_stderr(err):
            warnings.simplefilter("always")
            rc = main(["simulate", str(path)])
    except _Hang:
        pytest.fail(f"kpverify simulate {path} ran longer than {TIMEOUT_S} s")
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, old)
    return rc, out.getvalue(), err.getvalue(), [str(w.message) for w in caught]


def _read_counterexample(path):
    """None if replay's reading of the file (before any solve) accepts it, else the field its error names."""
    from kpverify.cases import check_record
    from kpverify.replay import load_counterexample

    try:
        record, claim, case = load_counterexample(path)
        check_record(record, claim, case)
    except KpverifyError as exc:
        assert getattr(exc, "parameter", None), exc
        return exc.parameter
    return None


@settings(max_examples=MAX_EXAMPLES, derandomize=True, deadline=None, database=None,
          suppress_health_check=list(HealthCheck))
@given(case=mutated())
def test_mutated_files_fail_cleanly_or_run_to_finite_numbers(case, tmp_path_factory):
    name, doc, op, path, added, tops = case
    p = tmp_path_factory.mktemp("fuzz") / "mutated.json"
    p.write_text(json.dumps(doc))
    rc, out, err, caught = _simulate(p)
    where = f"{name}: {op} at {'.'.join(map(str, path))}"
    assert "Traceback" not in err, (where, err)
    lines = err.strip().splitlines()
    if rc == 2:
        match = ERROR_LINE.match(lines[0]) if len(lines) == 1 else None
        assert match, (where, err)
        # the field is named as the user wrote it: a path from the file's top (or the case's), not an
        # internal argument name such as "x" or "t1"
        head = re.split(r"[.\[ ]", match.group(1))[0]
        assert head in tops | ({added} if added else set()), (where, lines[0])
    else:
        assert rc == 0, (where, rc, err)
        assert not NUMBER.search(out), (where, out)  # every number printed is finite
        assert not caught and not err.strip(), (where, caught, err)
    if name != "scenario":
        field = _read_counterexample(p)
        if rc == 2 and field is None:  # simulate refused what replay reads: only the horizon-type limits
            assert "expected" in lines[0], (where, lines)
    else:
        field = None
    if added is not None:  # an added field is named by simulate or by replay's reader, never ignored
        named = (rc == 2 and added in lines[0]) or (field is not None and added in field)
        assert named, (where, added, err, field)


def test_the_fuzzer_sees_every_committed_counterexample():
    assert len(DOCS) == len(FILES) + len(SCENARIOS) + 1 >= 10
    for _, doc in DOCS:
        assert any(True for _ in _paths(doc))
    assert math.isfinite(MAX_EXAMPLES) and MAX_EXAMPLES >= 50
