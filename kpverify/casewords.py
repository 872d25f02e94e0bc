"""Cases and counterexamples in words: numbers, operators, signals, the measured quantity against its
bound, and a counterexample's recording panel (``counterexample_markdown``).  Pure text."""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field

from .jsonvalues import dumps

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


def github_anchor(heading: str) -> str:
    """The anchor GitHub gives a heading: lower case, punctuation dropped, spaces to hyphens."""
    text = heading.strip().lower()
    text = re.sub(r"[^\w\- ]", "", text)
    return text.replace(" ", "-")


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


def certainty(record: dict | None):
    """The certainty ratio of a counterexample record: its violation over the combined error estimate of
    the two methods (the certificate's ``ratio``); None without a certificate."""
    cert = (record or {}).get("certificate") or {}
    return cert.get("ratio")


def evidence_words(record: dict | None) -> str:
    """``violation V (lhs L against bound B), certainty ratio R`` for a counterexample record, else ''."""
    if not record:
        return ""
    ev = record.get("evaluation") or {}
    text = f"violation {num(ev.get('violation'), 4)} (lhs {num(ev.get('lhs'), 4)} against bound {num(ev.get('rhs'), 4)})"
    ratio = certainty(record)
    return text + (f", certainty ratio {num(ratio, 3)}" if ratio is not None else "")


def evaluation_lines(record: dict) -> list[str]:
    ev = record.get("evaluation") or {}
    quantity = record.get("quantity") or "the quantity"
    bound = record.get("bound") or "its bound"
    tv = ev.get("t_violation")
    ratio = certainty(record)
    out = [
        f"- measured: lhs `{quantity}` = **{num(ev.get('lhs'), 10)}** against the bound `{bound}` = "
        f"**{num(ev.get('rhs'), 10)}**",
        f"- violation lhs - bound = {num(ev.get('violation'))}; solver error estimate {num(ev.get('error_estimate'), 3)}"
        + (f"; certainty ratio (violation / combined error estimate of both methods) {num(ratio, 3)}"
           if ratio is not None else ""),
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
    """The recording's summary panel: claim, variant, hypotheses, violation, certainty, error estimate, parameters, replay."""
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
