"""``kpverify audit --check DIR``: run the audit that DIR/audit.json records again, and compare.

``check_audit`` re-runs the same claims, profile, seed and claims file into a temporary folder;
``compare_reports`` lists what differs: audit.json's results (``strip_timing``, with
``work_units`` and the file paths in error tracebacks aside), which counterexample files
exist, and their content (JSON values, PNG bytes; recordings only exist: rerun-sdk stamps
their row ids with the clock).  Environment differences are listed beside: they explain most.
"""

from __future__ import annotations

import json
import shutil
import sys
import tempfile
import time
from collections import Counter
from dataclasses import dataclass, field
from pathlib import Path

from .. import engine
from ..errors import KpverifyError, ParameterError
from ..io import load_json
from .campaign import run_audit
from .document import AUDIT_SCHEMA, AUDIT_SCHEMA_VERSION, strip_timing
from .environment import differences as environment_differences
from .environment import describe, environment

#: claim-entry fields that are not compared: timings (``strip_timing``) and the work spent
IGNORED_FIELDS = ("work_units",)
#: options of ``kpverify audit`` that may not be given beside ``--check`` (the checked audit fixes them)
FIXED_OPTIONS = ("profile", "seed", "claims", "claims_file", "out", "resume", "fail_on")
SHOWN = 40  # difference lines printed


@dataclass
class CheckOutcome:
    """What ``check_audit`` found: result differences (empty: reproduced), environment differences
    (recorded -> this run), the re-run's folder (kept only when something differs), files compared."""

    folder: Path
    doc: dict
    differences: list = field(default_factory=list)
    environment: list = field(default_factory=list)
    rerun: Path | None = None
    files: int = 0
    seconds: float = 0.0

    @property
    def identical(self) -> bool:
        return not self.differences


def read_checked(folder, param: str = "check") -> dict:
    """DIR/audit.json of a complete audit, with profile, seed and claim keys; errors name ``param``."""
    p = Path(folder)
    if not (p / "audit.json").is_file():
        raise ParameterError(param, "a folder holding the audit.json of a kpverify audit",
                             f"{p} ({'no audit.json' if p.is_dir() else 'no such folder'})")
    doc = load_json(p / "audit.json", param)
    problem = None
    if not isinstance(doc, dict) or doc.get("schema") != AUDIT_SCHEMA:
        problem = f"schema {doc.get('schema') if isinstance(doc, dict) else None!r}, not {AUDIT_SCHEMA!r}"
    elif doc.get("schema_version") != AUDIT_SCHEMA_VERSION:
        problem = f"schema version {doc.get('schema_version')!r}, not {AUDIT_SCHEMA_VERSION}"
    elif doc.get("status") != "complete":
        problem = f"status {doc.get('status')!r}: finish it first with kpverify audit --resume {p}"
    elif doc.get("profile") not in engine.PROFILES or not isinstance(doc.get("seed"), int):
        problem = f"profile {doc.get('profile')!r}, seed {doc.get('seed')!r}: not a known profile and a seed"
    elif not isinstance(doc.get("claims"), list) or not doc["claims"] or not all(
            isinstance(c, dict) and isinstance(c.get("key"), str) for c in doc["claims"]):
        problem = "no list of claim entries with keys"
    if problem:
        raise ParameterError(param, "the audit.json of a complete kpverify audit", f"{p / 'audit.json'} ({problem})")
    return doc


def _claims(doc: dict, folder, param: str = "check"):
    from ..claims import get_claims
    from ..claims.user_file import load_claims_file

    try:
        extra = load_claims_file(doc["claims_file"]) if doc.get("claims_file") else ()
        return get_claims([c["key"] for c in doc["claims"]], extra=extra)
    except KpverifyError as exc:  # e.g. a claims file that has moved, a claim no longer registered
        raise ParameterError(param, f"an audit whose claims load again ({exc})", str(folder)) from None


def check_audit(folder, *, workers: int = 1, scheduler: str | None = None, executor: str = "auto", progress=None,
                keep: bool | None = None) -> CheckOutcome:
    """Re-run the audit recorded in ``folder`` into a temporary folder and compare (module docstring).

    ``keep``: keep the re-run's folder (default: only when something differs).
    """
    folder = Path(folder)
    doc = read_checked(folder)
    claims = _claims(doc, folder)
    tmp = Path(tempfile.mkdtemp(prefix="kpverify-check-"))
    start = time.perf_counter()
    try:
        run_audit(claims, profile=doc["profile"], seed=doc["seed"], out=tmp, workers=workers, scheduler=scheduler,
                  executor=executor, claims_file=doc.get("claims_file"), progress=progress,
                  out_label=(doc.get("run") or {}).get("out") or str(folder))
        diffs, files = compare_reports(folder, tmp)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    env = doc.get("environment")
    env = (environment_differences(env, environment()) if isinstance(env, dict) else
           [f"the checked audit records none (this run: {describe(environment())})"])
    out = CheckOutcome(folder, doc, diffs, env, tmp, files, time.perf_counter() - start)
    if not (diffs if keep is None else keep):
        shutil.rmtree(tmp, ignore_errors=True)
        out.rerun = None
    return out


# --------------------------------------------------------------------------- comparing


def _show(value) -> str:
    text = json.dumps(value, sort_keys=True) if isinstance(value, (dict, list)) else repr(value)
    return text if len(text) <= 80 else text[:77] + "..."


def _value_differences(a, b, where: str = "") -> list[str]:
    """``path a -> b`` for each leaf that differs (lists of other lengths: as a whole)."""
    if isinstance(a, dict) and isinstance(b, dict):
        return [d for k in sorted(set(a) | set(b), key=str) for d in
                _value_differences(a.get(k, "(absent)"), b.get(k, "(absent)"), f"{where}.{k}" if where else str(k))]
    if isinstance(a, list) and isinstance(b, list) and len(a) == len(b):
        return [d for i, pair in enumerate(zip(a, b)) for d in _value_differences(*pair, f"{where}[{i}]")]
    return [] if a == b else [f"{where or 'the value'} {_show(a)} -> {_show(b)}"]


def _comparable(entry: dict) -> dict:
    out = {k: v for k, v in entry.items() if k not in IGNORED_FIELDS}
    if isinstance(out.get("error"), str):  # a traceback names files by absolute path: keep its last line
        out["error"] = (out["error"].strip().splitlines() or [""])[-1]
    return out


def _file_differences(a: Path, b: Path, rel: str) -> list[str]:
    fa, fb = a / rel, b / rel
    if not fa.is_file() or not fb.is_file():
        return [f"{rel}: {'present' if fa.is_file() else 'missing'} -> {'present' if fb.is_file() else 'missing'}"]
    if rel.endswith(".rrd"):
        return []
    if rel.endswith(".json"):
        try:
            return [f"{rel}: {d}" for d in _value_differences(json.loads(fa.read_text()), json.loads(fb.read_text()))]
        except (ValueError, UnicodeDecodeError):
            pass
    return [] if fa.read_bytes() == fb.read_bytes() else [f"{rel}: the bytes differ"]


def compare_reports(a, b) -> tuple[list[str], int]:
    """(differences, files compared) between the audits in folders ``a`` (reference) and ``b``."""
    a, b = Path(a), Path(b)
    da, db = strip_timing(load_json(a / "audit.json", "check")), strip_timing(load_json(b / "audit.json", "check"))
    ca, cb = {c["key"]: c for c in da.pop("claims")}, {c["key"]: c for c in db.pop("claims")}
    diffs = [f"audit.json: {d}" for d in _value_differences(da, db)]
    one_sided = Counter()  # a field only one side writes (another kpverify): one line, not one per claim
    for key in [*ca, *(k for k in cb if k not in ca)]:
        if key not in ca or key not in cb:
            diffs.append(f"{key}: {'present' if key in ca else 'absent'} -> {'present' if key in cb else 'absent'}")
            continue
        x, y = _comparable(ca[key]), _comparable(cb[key])
        for name in set(x) ^ set(y):
            one_sided[(name, name in y)] += 1
            x.pop(name, None), y.pop(name, None)
        diffs += [f"{key}: {d}" for d in _value_differences(x, y)]
    diffs += [f"claims' {name}: only in the {'re-run' if in_b else 'checked audit'} ({n} of {len(cb if in_b else ca)} "
              "claims)" for (name, in_b), n in sorted(one_sided.items())]
    rels = sorted({r for c in [*ca.values(), *cb.values()] for r in (c.get("files") or {}).values()
                   if isinstance(r, str)})
    for rel in rels:
        diffs += _file_differences(a, b, rel)
    return diffs, len(rels)


# --------------------------------------------------------------------------- the command


def command(args, stdout=None, stderr=None) -> int:
    """``kpverify audit --check DIR`` (``args``: the audit parser's namespace): exit 0 identical, 1 not."""
    from ..interrupts import catch_interrupts
    from .progress import Progress

    stdout, stderr = stdout or sys.stdout, stderr or sys.stderr
    given = [f"--{k.replace('_', '-')}" for k in FIXED_OPTIONS if getattr(args, k, None) is not None]
    if given:
        raise ParameterError("check", f"no {'/'.join(given)} beside it (the audit being checked fixes its profile, "
                             "seed, claims, claims file and folder)", " ".join(given))
    read_checked(args.check)  # bad input fails before anything runs
    try:
        with catch_interrupts():
            out = check_audit(args.check, workers=args.workers, scheduler=args.scheduler, executor=args.executor,
                              progress=Progress(stderr))
    except KeyboardInterrupt:
        print("kpverify audit --check: interrupted (nothing was written beside the checked audit)", file=stderr)
        return 130
    head = f"kpverify audit --check {args.check}"
    what = (f"profile {out.doc['profile']}, seed {out.doc['seed']}, {len(out.doc['claims'])} claims, "
            f"{out.files} counterexample files; re-run took {out.seconds:.1f} s")
    if out.identical:
        print(f"{head}: identical ({what})", file=stdout)
    else:
        print(f"{head}: {len(out.differences)} difference{'s' if len(out.differences) != 1 else ''} "
              f"(checked -> re-run; {what}):", file=stdout)
        for line in out.differences[:SHOWN]:
            print(f"  {line}", file=stdout)
        if len(out.differences) > SHOWN:
            print(f"  ... and {len(out.differences) - SHOWN} more", file=stdout)
    if out.environment:
        print(f"environment differences (checked -> this run): {'; '.join(out.environment)}", file=stdout)
    elif not out.identical:
        print("the environment is the same as the checked audit's", file=stdout)
    if out.rerun is not None:
        print(f"the re-run is kept in {out.rerun}", file=stdout)
    return 0 if out.identical else 1
