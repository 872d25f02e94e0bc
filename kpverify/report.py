"""Markdown of the theorem audit (``audit.md``) and of a counterexample's recording panel.

Pure text: no solving, no files.  ``render_audit`` takes one ``ReportEntry``
per claim (its ``engine.ClaimResult``, its ``Claim.describe()`` texts and the
relative paths of its counterexample files) and returns GitHub-flavoured
markdown: a summary table first, then one section per claim.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field

from .jsonvalues import dumps

VERDICTS = ("holds", "refuted", "inconclusive", "unfinished")
_LIST_LIMIT = 12


# --------------------------------------------------------------------------- numbers and names


def num(x, digits: int = 6) -> str:
    """A number as text: floats with ``digits`` significant digits, NaN/None as an em dash."""
    if x is None:
        return "—"
    if isinstance(x, str):
        return {"inf": "∞", "-inf": "-∞", "nan": "—"}.get(x, x)
    if isinstance(x, bool):
        return str(x).lower()
    if isinstance(x, int):
        return str(x)
    try:
        x = float(x)
    except (TypeError, ValueError):
        return str(x)
    if math.isnan(x):
        return "—"
    if math.isinf(x):
        return "∞" if x > 0 else "-∞"
    return f"{x:.{digits}g}"


def margin(x) -> str:
    return num(x, 4)


def github_anchor(heading: str) -> str:
    """The anchor GitHub gives a heading: lower case, punctuation dropped, spaces to hyphens."""
    text = heading.strip().lower()
    text = re.sub(r"[^\w\- ]", "", text)
    return text.replace(" ", "-")


def section_title(result) -> str:
    return f"{result.id} ({result.variant})"


def _json_block(obj) -> list[str]:
    return ["```json", dumps(obj, indent=2), "```"]


def _md_escape_cell(text: str) -> str:
    return str(text).replace("|", "\\|").replace("\n", " ")


# --------------------------------------------------------------------------- cases in words


def _listing(values) -> str:
    vals = list(values)
    shown = ", ".join(num(v) for v in vals[:_LIST_LIMIT])
    if len(vals) > _LIST_LIMIT:
        shown += f", … ({len(vals)} values; exact list in the JSON)"
    return f"[{shown}]"


def _params(d: dict, skip=("kind",)) -> str:
    parts = []
    for k, v in d.items():
        if k in skip:
            continue
        if isinstance(v, dict):
            parts.append(f"{k}={describe_object(v)}")
        elif isinstance(v, list):
            if v and all(isinstance(e, dict) for e in v):
                parts.append(f"{k}=[" + "; ".join(describe_object(e) for e in v) + "]")
            else:
                parts.append(f"{k}={_listing(v)}")
        else:
            parts.append(f"{k}={num(v) if isinstance(v, (int, float)) and not isinstance(v, bool) else v}")
    return ", ".join(parts)


def describe_curve(d: dict) -> str:
    kind = d.get("kind")
    if kind == "piecewise_linear" and isinstance(d.get("x"), list) and isinstance(d.get("y"), list):
        pts = list(zip(d["x"], d["y"]))
        shown = ", ".join(f"({num(x)}, {num(y)})" for x, y in pts[:_LIST_LIMIT])
        if len(pts) > _LIST_LIMIT:
            shown += f", … ({len(pts)} points)"
        return f"piecewise linear through {shown}, {d.get('extrapolation', 'constant')} beyond"
    return f"{kind}({_params(d)})"


def describe_object(d) -> str:
    """A one-line description of an operator, curve or signal dict (kind and every parameter)."""
    if not isinstance(d, dict):
        return str(d)
    kind = d.get("kind")
    if kind == "piecewise_linear" and "x" in d:
        return describe_curve(d)
    if kind == "generalized_play" and "left" in d and "right" in d:
        return (f"generalized play with gamma_l = {describe_curve(d['left'])}; "
                f"gamma_r = {describe_curve(d['right'])}" + ("; strict" if d.get("strict") else ""))
    if kind == "constant" and "value" in d and len(d) == 2:
        return f"constant r(t) = {num(d['value'])}"
    return f"{kind}({_params(d)})"


def _state(init) -> str:
    if not isinstance(init, dict):
        return "—"
    w0 = init.get("w0")
    w = "the operator's default" if w0 is None else (_listing(w0) if isinstance(w0, list) else num(w0))
    return f"u0 = {num(init.get('u0'))}, w0 = {w}"


def case_lines(case: dict) -> list[str]:
    """Bullet lines that state a case (scenario or operator-level) in words and numbers."""
    if not isinstance(case, dict):
        return [f"- case: {case}"]
    if case.get("type") == "pair":  # kpverify.cases.ProblemPair: two problems, as nested lists
        return [line for key in ("first", "partner")
                for line in [f"- {key} problem:"] + ["  " + x for x in case_lines(case.get(key))]]
    if case.get("type") == "operator":
        t = case.get("t") or []
        horizon = f"[{num(t[0])}, {num(t[-1])}]" if t else "—"
        return [
            f"- operator: {describe_object(case.get('operator'))}",
            f"- inputs: piecewise linear u1 = {_listing(case.get('u1') or [])}, "
            f"u2 = {_listing(case.get('u2') or [])} at t = {_listing(t)} ({len(t)} samples, span {horizon})",
            f"- initial states: w1(0) = {num(case.get('w01')) if not isinstance(case.get('w01'), list) else _listing(case['w01'])}, "
            f"w2(0) = {num(case.get('w02')) if not isinstance(case.get('w02'), list) else _listing(case['w02'])}",
            f"- window: samples {case.get('window')}",
        ]
    out = [
        f"- operator: {describe_object(case.get('operator'))}",
        f"- input: {describe_object(case.get('signal'))}",
        f"- gain: K = {num(case.get('K'))}",
    ]
    if case.get("second") is not None:
        out.append(f"- initial state 1: {_state(case.get('initial'))}")
        out.append(f"- initial state 2: {_state(case.get('second'))}")
    else:
        out.append(f"- initial state: {_state(case.get('initial'))}")
    out.append(f"- horizon: t in [0, {num(case.get('t_end'))}]")
    if case.get("note"):
        out.append(f"- note: {case['note']}")
    return out


def evaluation_lines(record: dict) -> list[str]:
    ev = record.get("evaluation") or {}
    quantity = record.get("quantity") or "the quantity"
    bound = record.get("bound") or "its bound"
    tv = ev.get("t_violation")
    out = [
        f"- measured: `{quantity}` = **{num(ev.get('lhs'), 10)}** against `{bound}` = **{num(ev.get('rhs'), 10)}**",
        f"- violation lhs - rhs = {num(ev.get('violation'))}, margin ratio {margin(ev.get('margin_ratio'))}, "
        f"solver error estimate {num(ev.get('error_estimate'), 3)}",
        f"- where: t = {num(tv, 10)}" if tv is not None else "- where: not a single time (the quantity concerns the whole trajectory)",
    ]
    details = ev.get("details") or {}
    if details:
        out.append("- details: " + ", ".join(f"{k} = {_detail(v)}" for k, v in details.items()))
    return out


def _detail(v) -> str:
    if isinstance(v, list):
        return _listing(v)
    if isinstance(v, (int, float)) and not isinstance(v, bool):
        return num(v, 10)
    return str(v)


def counterexample_words(record: dict) -> str:
    """One sentence: what was run and what failed."""
    case = record.get("case") or {}
    ev = record.get("evaluation") or {}
    if case.get("type") == "operator":
        what = f"For the operator {describe_object(case.get('operator'))} on two piecewise-linear inputs"
    elif case.get("type") == "pair":
        a, b = case.get("first") or {}, case.get("partner") or {}
        what = (f"For (1/K) u' + H(u) = r with H the {describe_object(a.get('operator'))}, compared at r the "
                f"{describe_object(a.get('signal'))}, K = {num(a.get('K'))} and at r the "
                f"{describe_object(b.get('signal'))}, K = {num(b.get('K'))}")
    else:
        two = " from two initial states" if case.get("second") is not None else ""
        what = (f"For (1/K) u' + H(u) = r with H the {describe_object(case.get('operator'))}, "
                f"r the {describe_object(case.get('signal'))}, K = {num(case.get('K'))}{two}, on [0, {num(case.get('t_end'))}]")
    tv = ev.get("t_violation")
    when = f" at t = {num(tv)}" if tv is not None else ""
    return (f"{what}: `{record.get('quantity') or 'the quantity'}` reaches {num(ev.get('lhs'))}{when}, "
            f"beyond `{record.get('bound') or 'the bound'}` = {num(ev.get('rhs'))}.")


def counterexample_markdown(record: dict, *, replay_command: str | None = None, error_estimate=None,
                            notes=()) -> str:
    """The recording's summary panel: claim, variant, hypotheses, margin, error estimate, parameters, replay."""
    cert = record.get("certificate") or {}
    lines = [
        f"# {record.get('claim')} ({record.get('variant')})",
        "",
        "**certified counterexample**" if cert.get("certified") else "**violation found, not certified**",
        "",
        f"**Statement.** {record.get('statement', '')}",
        "",
        f"**Hypotheses (as tested).** {record.get('hypotheses', '')}",
        "",
        counterexample_words(record),
        "",
        *evaluation_lines(record),
    ]
    if error_estimate is not None:
        lines.append(f"- error estimate of the trajectories shown: {num(error_estimate, 3)}")
    if cert.get("detail"):
        lines.append(f"- certificate: {cert['detail']}")
    lines += ["", "## Parameters", "", *case_lines(record.get("case") or {})]
    for note in notes:
        lines += ["", f"*{note}*"]
    if replay_command:
        lines += ["", "## Replay", "", "```sh", replay_command, "```"]
    lines += ["", "## Exact case", "", *_json_block(record.get("case"))]
    return "\n".join(lines) + "\n"


# --------------------------------------------------------------------------- the audit report


@dataclass
class ReportEntry:
    """One claim of the report."""

    result: object  # engine.ClaimResult
    claim: dict  # Claim.describe()
    files: dict = field(default_factory=dict)  # "json", "png", "rrd" -> path relative to the report
    replay_command: str | None = None
    error: str | None = None  # the claim raised instead of returning a result
    notes: list = field(default_factory=list)
    seed: int | None = None
    warnings: dict = field(default_factory=dict)  # warning text -> count, raised while the claim ran


def summary_table(entries) -> list[str]:
    lines = ["| claim | variant | verdict | cases | margin |", "|---|---|---|---:|---:|"]
    for e in entries:
        r = e.result
        verdict = f"**{r.verdict}**" if r.verdict == "refuted" else r.verdict
        if e.error:
            verdict += " (error)"
        link = f"[{r.id}](#{github_anchor(section_title(r))})"
        lines.append(f"| {link} | {r.variant} | {verdict} | {r.cases} | {margin(r.max_margin_ratio)} |")
    return lines


def coverage_lines(coverage: dict) -> list[str]:
    if not coverage:
        return ["- coverage: no tags were recorded"]
    groups: dict[str, list] = {}
    for tag, count in sorted(coverage.items()):
        group, _, rest = tag.partition(":")
        groups.setdefault(group if rest else "(other)", []).append((rest or tag, count))
    lines = ["- coverage (tags the strategies drew; counts include draws that were filtered out or shrunk):", "",
             "  | group | tags (count) |", "  |---|---|"]
    for group, tags in groups.items():
        lines.append(f"  | {group} | " + ", ".join(f"{_md_escape_cell(t)} ({c})" for t, c in tags) + " |")
    return lines


def claim_section(entry: ReportEntry, *, record: dict | None = None) -> list[str]:
    r, c = entry.result, entry.claim
    lines = [f"## {section_title(r)}", ""]
    lines.append(f"**Verdict: {r.verdict}** — {r.reason}" if r.reason else f"**Verdict: {r.verdict}**")
    lines.append("")
    if r.verdict == "unfinished":
        if c.get("statement"):
            lines += ["**Statement.**", "", f"> {c['statement']}", ""]
        return lines
    if entry.error:
        lines += ["The claim raised an error instead of returning a result:", "", "```", entry.error.rstrip(), "```", ""]
    if c.get("paper_ref"):
        lines += [f"*Paper:* {c['paper_ref']}", ""]
    if c.get("statement"):
        lines += ["**Statement.**", "", f"> {c['statement']}", ""]
    lines += [f"**Variant:** {r.variant}", ""]
    if c.get("hypotheses"):
        lines += [f"**Hypotheses (as tested).** {c['hypotheses']}", ""]
    if c.get("reading"):
        lines += [f"**Reading.** {c['reading']}", ""]
    if c.get("rationale") or r.variant == "repaired":
        lines += [f"**Rationale.** {c.get('rationale') or '(none given)'}", ""]
    if c.get("quantity") or c.get("bound"):
        lines += [f"**Compared:** `{c.get('quantity') or '?'}` against `{c.get('bound') or '?'}`.", ""]

    lines += ["### Evidence", ""]
    lines.append(f"- cases tried: {r.cases} ({r.decided} decided, {r.within_error} reached the bound within "
                 f"the error estimate)")
    lines.append(f"- largest margin ratio seen: {margin(r.max_margin_ratio)} (above 1 the conclusion fails)")
    if entry.seed is not None:
        lines.append(f"- search seed: {entry.seed}")
    if r.undecided_reasons:
        lines.append("- undecided cases: " + "; ".join(f"{k} ({v})" for k, v in sorted(r.undecided_reasons.items())))
    else:
        lines.append("- undecided cases: none")
    lines += coverage_lines(r.coverage)
    if entry.warnings:
        lines.append(f"- warnings raised during the search ({sum(entry.warnings.values())}):")
        lines += [f"  - `{_md_escape_cell(w)}` ({n}×)" for w, n in list(entry.warnings.items())[:10]]
        if len(entry.warnings) > 10:
            lines.append(f"  - … {len(entry.warnings) - 10} more in audit.json")
    lines.append("")

    cx = record if record is not None else r.counterexample
    if cx:
        certified = bool((cx.get("certificate") or {}).get("certified"))
        lines += ["### Minimal counterexample" if certified else "### Violation found (not certified)", ""]
        lines += [counterexample_words(cx), ""]
        lines += case_lines(cx.get("case") or {})
        lines += evaluation_lines(cx)
        if (cx.get("certificate") or {}).get("detail"):
            lines.append(f"- certificate: {cx['certificate']['detail']}")
        lines.append("")
        for note in entry.notes:
            lines += [f"*{note}*", ""]
        if entry.files.get("png"):
            lines += [f"![{r.id} ({r.variant}): time series and phase plane]({entry.files['png']})", ""]
        links = []
        if entry.files.get("json"):
            links.append(f"[counterexample JSON]({entry.files['json']})")
        if entry.files.get("rrd"):
            links.append(f"[Rerun recording]({entry.files['rrd']}) (open with `rerun {entry.files['rrd']}`)")
        if entry.files.get("png"):
            links.append(f"[plot]({entry.files['png']})")
        if links:
            lines += ["Files: " + " · ".join(links), ""]
        if entry.replay_command:
            lines += ["Replay (re-solves with both methods):", "", "```sh", entry.replay_command, "```", ""]
        lines += ["<details><summary>exact case (JSON)</summary>", "", *_json_block(cx.get("case")), "", "</details>", ""]
    return lines


def render_audit(entries, *, meta: dict) -> str:
    """The whole ``audit.md``.  ``meta``: kpverify_version, profile, profile_settings, seed, and optionally
    elapsed_seconds, workers, paper."""
    counts = {v: sum(1 for e in entries if e.result.verdict == v) for v in VERDICTS}
    settings = meta.get("profile_settings") or {}
    budget = settings.get("time_budget")
    work = settings.get("work_budget")
    lines = [
        "# Theorem audit",
        "",
        f"Paper: {meta.get('paper', 'Kopfova & Ruderman, KP-hysteresis inversion-free feedforward control')}.",
        "",
    ]
    if counts["unfinished"]:
        lines += [f"> **Partial report** ({meta.get('interrupted') or 'the audit is still running'}): "
                  f"{counts['unfinished']} of {len(entries)} claims are unfinished. "
                  "Continue with `kpverify audit --resume DIR` (DIR: this folder).", ""]
    lines += [
        f"kpverify {meta.get('kpverify_version')}, profile **{meta.get('profile')}** "
        f"(up to {settings.get('max_examples', '?')} cases per claim"
        + (f", work budget {work:g} solver units per claim" if work is not None else "")
        + (f", time budget {num(budget)} s per claim" if budget is not None else "") + f"), seed {meta.get('seed')}"
        + (f", claims file `{meta['claims_file']}`" if meta.get("claims_file") else "") + "."
        + (f" Took {meta['elapsed_seconds']:.1f} s" + (f" with {meta['workers']} workers" if meta.get("workers", 1) > 1 else "")
           + "." if meta.get("elapsed_seconds") is not None else ""),
        "",
        f"{len(entries)} claims: {counts['refuted']} refuted, {counts['holds']} hold, "
        f"{counts['inconclusive']} inconclusive" + (f", {counts['unfinished']} unfinished" if counts["unfinished"] else "")
        + ".",
        "",
        "## Summary",
        "",
        *summary_table(entries),
        "",
        "*margin*: the largest margin ratio (lhs - rhs)/scale + 1 over the decided cases; above 1 the claim's "
        "conclusion fails for that case (a verdict *refuted* needs a certified violation: at least 100 times the "
        "combined error estimate of two independent methods). — : no case decided.",
        "",
    ]
    records = meta.get("records") or {}
    for e in entries:
        lines += claim_section(e, record=records.get(e.result.key))
    return "\n".join(lines).rstrip() + "\n"


def text_table(entries) -> str:
    """The summary table for the terminal (aligned plain text)."""
    rows = [("claim", "variant", "verdict", "cases", "margin")]
    for e in entries:
        r = e.result
        rows.append((r.id, r.variant, r.verdict + (" (error)" if e.error else ""), str(r.cases), margin(r.max_margin_ratio)))
    widths = [max(len(row[i]) for row in rows) for i in range(5)]
    out = []
    for k, row in enumerate(rows):
        cells = [row[i].ljust(widths[i]) if i < 3 else row[i].rjust(widths[i]) for i in range(5)]
        out.append("  ".join(cells).rstrip())
        if k == 0:
            out.append("  ".join("-" * w for w in widths))
    return "\n".join(out)
