"""``audit.json``: building it from claim runs, and reading it back to resume an audit.

Layout (schema ``kpverify.audit`` version 2): run settings that change results at the top
(profile, its settings, seed, the user's claims file), the ``environment`` (package versions,
``environment.py``), ``status`` ``complete`` or
``partial``, ``summary`` counts, one entry per claim in audit order -- a finished claim's
verdict and evidence, or ``{"verdict": "unfinished"}`` for one not run yet -- then ``run``
(workers, executor, output label, interruption) and ``timing``: the two keys that
``strip_timing`` drops (with ``environment``), so that two audits with the same seed and profile
compare equal.
"""

from __future__ import annotations

import hashlib
import math
from dataclasses import dataclass, field
from pathlib import Path

from .. import engine
from ..errors import ParameterError
from ..io import load_json
from ..jsonvalues import decode_float_or_nan, encode
from .environment import environment, resume_problems
from .running import ClaimRun, claim_seed

AUDIT_SCHEMA = "kpverify.audit"
AUDIT_SCHEMA_VERSION = 2
#: Keys of audit.json (top level and per claim) that hold timings or run settings, not results.
NON_RESULT_KEYS = ("timing", "run", "environment")
VERDICTS = ("holds", "refuted", "inconclusive", "unfinished")


def strip_timing(doc: dict) -> dict:
    """``audit.json`` without timings and run settings (what a determinism check compares)."""
    out = {k: v for k, v in doc.items() if k not in NON_RESULT_KEYS}
    out["claims"] = [{k: _untimed(k, v) for k, v in c.items() if k not in NON_RESULT_KEYS} for c in doc.get("claims", [])]
    return out


def _untimed(key: str, value):
    """A claim entry's value without its timing (the proof's ``seconds``)."""
    if key == "proof" and isinstance(value, dict):
        return {k: v for k, v in value.items() if k != "seconds"}
    return value


@dataclass
class Finished:
    """A claim that has run: its ``ClaimRun``, its counterexample files and notes, its audit.json entry."""

    run: ClaimRun
    files: dict = field(default_factory=dict)
    notes: list = field(default_factory=list)
    replay_command: str | None = None
    entry: dict | None = None


def counterexample_degeneracies(claim, record) -> list:
    """The degenerate corners (``claims.readings.DEGENERACIES``) a counterexample sits in, among those its
    statement's strongest variant avoids; [] without a counterexample or a strongest variant."""
    if not record:
        return []
    from ..cases import case_from_dict
    from ..claims import CLAIMS
    from ..claims.readings import degeneracies
    from ..errors import KpverifyError
    from ..scenario import Scenario

    strong = CLAIMS.get(f"{claim.id}.strongest")
    if strong is None or getattr(claim, "variant", "") == "strongest":
        return []
    case = case_from_dict(encode(record)["case"])
    if not isinstance(case, Scenario):  # a pair of problems (Fig. 5): no strongest variant to compare with
        return []
    try:
        return degeneracies(case, strong.avoid)
    except KpverifyError:  # an operator without boundary curves (the stop): reported without the words
        return []


def claim_entry(run: ClaimRun, claim, *, seed: int, files: dict, notes: list) -> dict:
    """One element of audit.json's ``claims`` for a finished claim."""
    result, error, cpu = run.result, run.error, run.cpu_seconds
    cx = encode(result.counterexample) if result.counterexample else None
    ev = (cx or {}).get("evaluation")
    return {
        "id": result.id,
        "variant": result.variant,
        "key": result.key,
        "verdict": result.verdict,
        "cases": result.cases,
        "shrink_steps": result.shrink_steps,
        "decided": result.decided,
        "within_error": result.within_error,
        "max_margin_ratio": encode(result.max_margin_ratio),
        "work_units": encode(round(float(result.work_units), 1)),
        "reason": result.reason,
        "seed": claim_seed(seed, result.key),
        "paper_ref": getattr(claim, "paper_ref", ""),
        "quantity": getattr(claim, "quantity", ""),
        "bound": getattr(claim, "bound", ""),
        "undecided_reasons": dict(sorted(result.undecided_reasons.items())),
        "coverage": dict(sorted(result.coverage.items())),
        "counterexample": files.get("json"),
        "degeneracies": counterexample_degeneracies(claim, result.counterexample),
        "certified": bool(cx["certificate"]["certified"]) if cx and cx.get("certificate") else None,
        "proof": encode(result.proof) if getattr(result, "proof", None) else None,
        "files": files,
        "evaluation": ev,
        "notes": notes,
        "error": error,
        "warnings": run.warnings,
        "timing": {"elapsed_seconds": round(float(result.elapsed), 3),
                   "cpu_seconds": round(cpu, 3) if math.isfinite(cpu) else None},
    }


def unfinished_entry(claim, *, seed: int) -> dict:
    """The audit.json entry of a claim that has not run (yet)."""
    return {"id": claim.id, "variant": claim.variant, "key": claim.key, "verdict": "unfinished",
            "seed": claim_seed(seed, claim.key), "paper_ref": getattr(claim, "paper_ref", "")}


def unfinished_result(claim) -> engine.ClaimResult:
    return engine.ClaimResult(claim.key, claim.id, claim.variant, "unfinished", 0, 0, math.nan,
                              reason="not run yet: the audit was interrupted; `kpverify audit --resume DIR` "
                                     "runs it")


def readings_of(entries: list, family: dict | None = None) -> dict:
    """The readings table of every statement (``kpverify.claims.readings``) from the audit's entries; a
    numerical-section statement surveyed over the model family (``family``: key -> survey) is decided there."""
    from ..claims import READINGS
    from ..claims.readings import reading_tables

    tables = reading_tables(READINGS, entries)
    for e in entries:
        f = (family or {}).get(e["key"])
        if not f:
            continue
        rows = []
        for g in f.get("readings") or [f]:
            cx = e.get("counterexample") if g["sentence"] == e["id"] else None
            rows.append({"term": "the sentence, read as", "reading": g["sentence"], "text": g["text"],
                         "verdict": g["verdict"], "counterexample": cx, "decided_by": "model-family survey",
                         "basis": f"{g['models_tested']} models of the MSMA-like family"
                                  + ("; the JSON is the illustrative model's counterexample" if cx else "")})
        tables[e["id"]] = {"readings": rows, "strongest": None, "figure": f.get("figure"),
                           "conclusion": "; ".join(f"{r['reading']}: {r['verdict']}" for r in rows)}
    return tables


def build_doc(claims, finished: dict, *, profile: str, settings: dict, seed: int, claims_file, run: dict,
              timing: dict, version: str, family: dict | None = None) -> dict:
    """The whole audit.json for ``claims`` (in order) of which ``finished`` (key -> Finished) have run."""
    entries = [finished[c.key].entry if c.key in finished else unfinished_entry(c, seed=seed) for c in claims]
    tables = readings_of(entries, family)
    for e in entries:
        if family and e["key"] in family:
            e["family"] = family[e["key"]]
        e["readings"] = tables[e["id"]]["readings"]
        e["readings_conclusion"] = tables[e["id"]]["conclusion"]
    counts = {v: sum(1 for e in entries if e["verdict"] == v) for v in VERDICTS}
    return {
        "schema": AUDIT_SCHEMA,
        "schema_version": AUDIT_SCHEMA_VERSION,
        "kpverify_version": version,
        "profile": profile,
        "profile_settings": encode(settings),
        "seed": int(seed),
        "claims_file": None if claims_file is None else str(claims_file),
        "environment": environment(),
        "status": "complete" if counts["unfinished"] == 0 else "partial",
        "summary": counts,
        "claims": entries,
        "readings": tables,
        "run": run,
        "timing": timing,
    }


# --------------------------------------------------------------------------- resuming


@dataclass
class ResumeState:
    """What ``kpverify audit --resume DIR`` takes from DIR/audit.json."""

    out: Path
    doc: dict
    profile: str
    seed: int
    keys: list
    claims_file: str | None
    finished: dict  # key -> Finished (only claims whose files are all present)
    warnings: list = field(default_factory=list)  # e.g. other plotting/recording versions than the audit's


def load_resume(out, *, version: str) -> ResumeState:
    """Read ``out``/audit.json of an earlier (possibly interrupted) audit; errors name ``resume``."""
    p = Path(out)
    if not p.is_dir():
        raise ParameterError("resume", "a folder written by kpverify audit", f"{p} (no such folder)")
    path = p / "audit.json"
    if not path.is_file():
        raise ParameterError("resume", "a folder holding the audit.json of an earlier audit", f"{p} (no audit.json)")
    doc = load_json(path, "resume")
    if not isinstance(doc, dict) or doc.get("schema") != AUDIT_SCHEMA:
        raise ParameterError("resume", f"an audit.json with schema {AUDIT_SCHEMA!r}", str(path))
    if doc.get("schema_version") != AUDIT_SCHEMA_VERSION:
        raise ParameterError("resume", f"an audit.json of schema version {AUDIT_SCHEMA_VERSION}",
                             f"{path} (version {doc.get('schema_version')!r})")
    if doc.get("kpverify_version") != version:
        raise ParameterError("resume", f"an audit written by kpverify {version} (results of another version "
                             "would be mixed in)", f"{path} (kpverify {doc.get('kpverify_version')!r})")
    refusals, warnings = resume_problems(doc.get("environment"))
    if refusals:
        raise ParameterError("resume", "an audit that ran on the installed versions (results of others would be "
                             "mixed in; start a new audit, or install its versions)", f"{path} ({'; '.join(refusals)})")
    entries = doc.get("claims")
    if not isinstance(entries, list) or not all(isinstance(e, dict) and isinstance(e.get("key"), str)
                                                for e in entries):
        raise ParameterError("resume", "an audit.json whose claims are a list of entries with keys", str(path))
    if not isinstance(doc.get("profile"), str) or not isinstance(doc.get("seed"), int):
        raise ParameterError("resume", "an audit.json naming its profile and seed", str(path))
    finished = {}
    for e in entries:
        if e.get("verdict") == "unfinished":
            continue
        why = doubt(p, e)
        fin = None
        if why is None:
            try:
                fin = _finished_from_entry(p, e)
            except (KeyError, TypeError, ValueError) as exc:
                why = f"its entry does not read ({type(exc).__name__}: {str(exc)[:80]})"
        if fin is None:  # an entry we cannot trust is run again, and the user is told why
            warnings.append(f"{e['key']}: run again: {why or 'its counterexample file is missing'}")
            continue
        finished[e["key"]] = fin
    return ResumeState(p, doc, doc["profile"], doc["seed"], [e["key"] for e in entries], doc.get("claims_file"),
                       finished, warnings)


def file_sha256(path) -> str:
    """The SHA-256 of a file (recorded beside each counterexample file: ``--resume`` checks it)."""
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


def doubt(out: Path, e: dict) -> str | None:
    """Why a finished entry of a partial audit.json cannot be trusted (its claim is run again), or None."""
    if e.get("verdict") not in VERDICTS[:3]:
        return f"verdict {e.get('verdict')!r} is not one of {list(VERDICTS[:3])}"
    counts = {k: e.get(k) for k in ("cases", "decided", "within_error")}
    if not all(isinstance(v, int) and not isinstance(v, bool) and v >= 0 for v in counts.values()):
        return f"its counts {counts} are not integers >= 0"
    if counts["decided"] > counts["cases"] or counts["within_error"] > counts["cases"]:
        return f"its counts {counts} exceed its cases"
    files = e.get("files") or {}
    if not isinstance(files, dict) or not all(isinstance(v, str) for v in files.values()):
        return "its files are not a map of names"
    if e.get("verdict") == "refuted" and not files.get("json"):
        return "it is refuted but names no counterexample file"
    if files.get("json"):
        cx = out / files["json"]
        if not cx.is_file():
            return f"its counterexample file {files['json']} is missing"
        if e.get("counterexample_sha256") != file_sha256(cx):
            return f"its counterexample file {files['json']} does not match the SHA-256 recorded beside it"
    return None


def _finished_from_entry(out: Path, e: dict) -> Finished | None:
    files = dict(e.get("files") or {})
    if any(not (out / rel).is_file() for rel in files.values()):
        return None  # a counterexample file is missing: run the claim again
    record = load_json(out / files["json"], "resume") if files.get("json") else None
    timing = e.get("timing") or {}
    result = engine.ClaimResult(
        key=e["key"], id=e["id"], variant=e["variant"], verdict=e["verdict"], cases=int(e["cases"]),
        decided=int(e["decided"]), max_margin_ratio=decode_float_or_nan(e["max_margin_ratio"], "max_margin_ratio"),
        reason=e["reason"],
        coverage=dict(e["coverage"]), undecided_reasons=dict(e["undecided_reasons"]),
        within_error=int(e["within_error"]), counterexample=record,
        elapsed=float(timing.get("elapsed_seconds") or 0.0), work_units=float(e.get("work_units") or 0.0),
        shrink_steps=int(e.get("shrink_steps") or 0), proof=e.get("proof") or None,
    )
    cpu = timing.get("cpu_seconds")
    run = ClaimRun(result, e.get("error"), math.nan if cpu is None else float(cpu), dict(e.get("warnings") or {}))
    return Finished(run, files, list(e.get("notes") or []), None, e)
