"""Markdown of the theorem audit: a short ``audit.md`` and one page per claim (``claims/<key>.md``).

Pure text: no solving, no files.  ``render_report`` takes one ``ReportEntry`` per claim (its
``engine.ClaimResult``, its ``Claim.describe()`` texts and the paths of its counterexample
files relative to the report folder) and returns {relative path: markdown}.  audit.md: the run,
the definitions of every column, the summary table, one paragraph per theorem, how to replay
and view; a claim page: statement, hypotheses, reading, verdict, evidence, counterexample and
its commands.  Commands are relative to the folder the audit ran in (``meta["out_label"]``).
"""

from __future__ import annotations

from dataclasses import dataclass, field

from .casewords import (_json_block, _md_escape_cell, case_lines, certainty, counterexample_markdown,
                        counterexample_words, describe_curve, describe_object, evaluation_lines, evidence_words,
                        github_anchor, num)

__all__ = ["VERDICTS", "ReportEntry", "case_lines", "claim_page", "counterexample_markdown", "counterexample_words",
           "describe_curve", "describe_object", "evidence_words", "github_anchor", "num", "page_path", "plural",
           "render_audit", "render_report", "summary_table", "text_table"]

VERDICTS = ("holds", "refuted", "inconclusive", "unfinished")
PAPER = "Kopfová & Ruderman, arXiv:2603.03891"

COLUMNS = [
    ("claim", "the theorem, lemma or numerical statement of the paper (links to its page)"),
    ("variant", "*as-stated*: the paper's hypotheses as written; *repaired*: hypotheses amended so that the "
                "conclusion can hold; *numerical-section*: the setting of the paper's Sect. 5; *strongest*: the "
                "as-stated statement decided only on non-degenerate cases that violate every reading at once; "
                "*reading-…*: one reading of an ambiguous term (docs/readings.md)"),
    ("verdict", "*refuted*: a certified counterexample was found; *holds*: no case of the search violated the "
                "conclusion (evidence, not a proof); *inconclusive*: a violation that could not be certified, "
                "or too few decided cases; *unfinished*: not run yet"),
    ("cases", "the cases the search evaluated (shrink steps after the first violation not counted)"),
    ("lhs", "the claim's measured quantity in the counterexample"),
    ("bound", "the bound the claim asserts for that quantity"),
    ("violation", "lhs - bound: above 0 the claim's conclusion fails for that case"),
    ("certainty", "the certainty ratio: the smaller violation of two independent methods divided by the sum of "
                  "their error estimates; a refutation needs at least 100 -- unless it is proved"),
    ("proof", "*proved*: the ball-arithmetic checker (`kpverify prove`, docs/proofs.md) enclosed the exact "
              "solution event by event with rigorous Arb balls and proved the violation strictly above 0 -- a "
              "mathematical fact, independent of the float solvers; *not proved*: it could not (the claim page "
              "says which step failed); *unsupported*: the case uses a kind the checker has no enclosure for; "
              "a refutation that is not proved rests on the float agreement alone"),
]

PROOF_WORDS = {"proved": "proved", "not-proved": "not proved", "unsupported": "unsupported"}


def proof_cell(result) -> str:
    """The proof column of a claim: the checker's status on its counterexample, — without one."""
    proof = getattr(result, "proof", None)
    return PROOF_WORDS.get((proof or {}).get("status"), "—")


def plural(n: int, word: str, many: str | None = None) -> str:
    """``1 claim``, ``2 claims``."""
    return f"{n} {word if n == 1 else (many or word + 's')}"


def page_path(key: str) -> str:
    """A claim's page, relative to the report folder."""
    return f"claims/{key}.md"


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
    family: dict | None = None  # the model-family survey of a numerical-section claim (audit.json "family")
    degeneracies: list = field(default_factory=list)  # the degenerate corners its counterexample sits in


def family_words(family: dict) -> str:
    """The family verdict without its region, for a table cell ('model-dependent: fails on 28 of 31 models')."""
    from .claims.numerical_section.family import verdict_words

    return verdict_words(family.get("models_tested", 0), family.get("models_violating", 0))


def _record(entry: ReportEntry, records: dict):
    return records.get(entry.result.key) or entry.result.counterexample


def _figures(record) -> tuple[str, str, str, str]:
    """(lhs, bound, violation, certainty) of a counterexample record, em dashes without one."""
    if not record:
        return ("—",) * 4
    ev = record.get("evaluation") or {}
    return (num(ev.get("lhs"), 4), num(ev.get("rhs"), 4), num(ev.get("violation"), 4), num(certainty(record), 3))


def _verdict_cell(entry: ReportEntry) -> str:
    r = entry.result
    text = f"**{r.verdict}**" if r.verdict == "refuted" else r.verdict
    if entry.family:
        text += f" (illustrative model); over the model family: {family_words(entry.family)}"
    return text + (" (error)" if entry.error else "")


def summary_table(entries, records=None) -> list[str]:
    records = records or {}
    lines = ["| claim | variant | verdict | cases | lhs | bound | violation | certainty | proof |",
             "|---|---|---|---:|---:|---:|---:|---:|---|"]
    for e in entries:
        r = e.result
        cells = _figures(_record(e, records))
        lines.append(f"| [{r.id}]({page_path(r.key)}) | {r.variant} | {_verdict_cell(e)} | {r.cases} | "
                     + " | ".join(cells) + f" | {proof_cell(r)} |")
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


def _in_run_folder(label: str, rel: str) -> str:
    """A report file's path as seen from the folder the audit ran in."""
    return rel if label in ("", ".") else f"{label.rstrip('/')}/{rel}"


def _commands(entry: ReportEntry, label: str) -> list[str]:
    cmds = []
    if entry.replay_command:
        cmds.append(entry.replay_command + "   # re-solve with both methods")
    if entry.files.get("rrd"):
        cmds.append(f"rerun {_in_run_folder(label, entry.files['rrd'])}   # open the recording")
    return cmds


def claim_page(entry: ReportEntry, *, record: dict | None = None, label: str = "reports") -> str:
    """The page of one claim (``claims/<key>.md``); its links are relative to that page."""
    r, c = entry.result, entry.claim
    lines = [f"# {r.id} ({r.variant})", "", "[← the audit](../audit.md)", ""]
    lines.append(f"**Verdict: {r.verdict}** — {r.reason}" if r.reason else f"**Verdict: {r.verdict}**")
    if entry.family:
        f = entry.family
        lines += ["", f"**Over the MSMA-like model family** (the paper's identified model is unpublished; "
                      f"docs/claims/numerical_section.md): {f.get('verdict')}."
                  + (f" Region: [PNG](../{f['figure']})." if f.get("figure") else "")]
        for g in f.get("readings") or []:
            if g.get("sentence") != f.get("sentence"):
                lines.append(f"Also read as {g['sentence']} ({g.get('text', '')}): {g.get('verdict')}.")
    lines.append("")
    if c.get("paper_ref"):
        lines += [f"*Paper:* {c['paper_ref']}", ""]
    if c.get("statement"):
        lines += ["**Statement.**", "", f"> {c['statement']}", ""]
    if r.verdict == "unfinished":
        return "\n".join(lines).rstrip() + "\n"
    if entry.error:
        lines += ["The claim raised an error instead of returning a result:", "", "```", entry.error.rstrip(), "```", ""]
    lines += [f"**Variant:** {r.variant}", ""]
    for name, key in (("Hypotheses (as tested)", "hypotheses"), ("Reading", "reading")):
        if c.get(key):
            lines += [f"**{name}.** {c[key]}", ""]
    if c.get("rationale") or r.variant == "repaired":
        lines += [f"**Rationale.** {c.get('rationale') or '(none given)'}", ""]
    if c.get("quantity") or c.get("bound"):
        lines += [f"**Compared:** lhs `{c.get('quantity') or '?'}` against the bound `{c.get('bound') or '?'}`.", ""]

    lines += ["## Evidence", ""]
    lines.append(f"- cases tried: {r.cases} ({r.decided} decided, {r.within_error} reached the bound within "
                 f"the error estimate)")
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
        lines += ["## Minimal counterexample" if certified else "## Violation found (not certified)", ""]
        lines += [counterexample_words(cx), ""]
        lines += case_lines(cx.get("case") or {})
        lines += evaluation_lines(cx)
        if (cx.get("certificate") or {}).get("detail"):
            lines.append(f"- certificate: {cx['certificate']['detail']}")
        proof = getattr(r, "proof", None)
        if proof:
            enc = proof.get("violation_enclosure")
            lines.append(f"- proof (`kpverify prove`, docs/proofs.md): **{PROOF_WORDS.get(proof.get('status'), proof.get('status'))}**"
                         + (f", violation in [{num(enc[0], 6)}, {num(enc[1], 6)}]" if enc else "")
                         + (f", {proof.get('precision_bits')} bits" if proof.get("precision_bits") else "")
                         + (f", {proof.get('seconds'):.2f} s" if isinstance(proof.get("seconds"), (int, float)) else "")
                         + (f"; {proof['reason']}" if proof.get("reason") else ""))
        lines.append("")
        for note in entry.notes:
            lines += [f"*{note}*", ""]
        if entry.files.get("png"):
            lines += [f"![{r.id} ({r.variant}): time series and phase plane](../{entry.files['png']})", ""]
        links = [f"[{what}](../{entry.files[k]})" for k, what in
                 (("json", "counterexample JSON"), ("rrd", "Rerun recording"), ("png", "plot")) if entry.files.get(k)]
        if links:
            lines += ["Files: " + " · ".join(links), ""]
        cmds = _commands(entry, label)
        if cmds:
            lines += ["## Commands", "", f"Run from the folder the audit ran in ({_where(label)}):", "",
                      "```sh", *cmds, "```", ""]
        lines += ["<details><summary>exact case (JSON)</summary>", "", *_json_block(cx.get("case")), "", "</details>", ""]
    return "\n".join(lines).rstrip() + "\n"


def _where(label: str) -> str:
    if label in ("", "."):
        return "the report folder itself"
    if label.startswith("/"):
        return f"the report is `{label}`: absolute paths, usable from any folder"
    return f"the folder that holds `{label}`; for the committed report `reports`, the repository root"


READING_VERDICT_WORDS = {"refuted": "**refuted**", "holds": "holds (no counterexample found)"}


def readings_lines(table: dict, entries_by_key: dict) -> list[str]:
    """A statement's readings: its strongest counterexample first, the table, the one-line conclusion."""
    lines = []
    strong = table.get("strongest")
    if strong and strong in entries_by_key:
        r = entries_by_key[strong].result
        cx = (r.counterexample or {}).get("evaluation") or {}
        avoids = ", ".join((cx.get("details") or {}).get("avoids") or [])
        if r.verdict == "refuted":
            lines += [f"Strongest counterexample: [{r.key}]({page_path(r.key)}) -- non-degenerate (avoids: "
                      f"{avoids or '-'}) and a violation under every reading it lists; the as-stated claim's "
                      "counterexample is the smallest exhibit.", ""]
        else:
            lines += [f"Strongest search: [{r.key}]({page_path(r.key)}) **{r.verdict}** after "
                      f"{plural(r.cases, 'case')}: no non-degenerate counterexample that violates every reading "
                      "at once was found.", ""]
    lines += ["| term | reading | verdict | counterexample | decided by |", "|---|---|---|---|---|"]
    for row in table.get("readings", []):
        cx = row.get("counterexample")
        link = f"[JSON]({cx})" if cx else "—"
        lines.append(f"| {_md_escape_cell(row['term'])} | {_md_escape_cell(row['reading'])} | "
                     f"{READING_VERDICT_WORDS.get(row['verdict'], row['verdict'])} | {link} | "
                     f"{_md_escape_cell(row.get('basis') or '')} |")
    lines += ["", f"Conclusion: {table.get('conclusion', '')}.", ""]
    if table.get("figure"):
        lines += [f"Where it fails over the model family (f/K against the model's reversal slope): "
                  f"[PNG]({table['figure']}).", ""]
    return lines


def theorem_paragraphs(entries, records, readings=None) -> list[str]:
    """One paragraph per claim id: its paper reference and each variant's verdict, with links; then its
    readings table (``readings``: claim id -> table, from audit.json)."""
    groups: dict[str, list] = {}
    for e in entries:
        groups.setdefault(e.result.id, []).append(e)
    lines = []
    for cid, group in groups.items():
        ref = next((e.claim.get("paper_ref") for e in group if e.claim.get("paper_ref")), "")
        parts = []
        for e in group:
            r = e.result
            bit = f"[{r.variant}]({page_path(r.key)}) **{r.verdict}**" + (" (the claim raised an error)" if e.error else "")
            if r.verdict != "unfinished":
                bit += f" after {plural(r.cases, 'case')}"
            words = evidence_words(_record(e, records))
            if words:
                bit += f" — {words}"
            if r.verdict == "refuted" and e.degeneracies:
                bit += " (a degenerate corner: " + ", ".join(e.degeneracies) + ")"
            parts.append(bit)
        lines += [f"**{cid}**" + (f" ({ref})" if ref else "") + ": " + "; ".join(parts) + ".", ""]
        if readings and cid in readings:
            lines += readings_lines(readings[cid], {e.result.key: e for e in group})
    return lines


def render_audit(entries, *, meta: dict) -> str:
    """The short ``audit.md``.  ``meta``: kpverify_version, profile, profile_settings, seed, and optionally
    elapsed_seconds, workers, paper, records (key -> counterexample record), out_label, claims_file,
    environment (one line: the package versions)."""
    counts = {v: sum(1 for e in entries if e.result.verdict == v) for v in VERDICTS}
    settings = meta.get("profile_settings") or {}
    budget, work, shrink = settings.get("time_budget"), settings.get("work_budget"), settings.get("shrink_budget")
    records = meta.get("records") or {}
    label = meta.get("out_label", "reports")
    lines = ["# Theorem audit", "", f"Paper: {meta.get('paper', PAPER)}.", ""]
    if counts["unfinished"]:
        lines += [f"> **Partial report** ({meta.get('interrupted') or 'the audit is still running'}): "
                  f"{counts['unfinished']} of {plural(len(entries), 'claim')} unfinished. "
                  "Continue with `kpverify audit --resume DIR` (DIR: this folder).", ""]
    took = ""
    if meta.get("elapsed_seconds") is not None:
        workers = meta.get("workers", 1)
        took = f" Took {meta['elapsed_seconds']:.1f} s" + (f" with {workers} workers" if workers > 1 else "") + "."
    lines += [
        f"kpverify {meta.get('kpverify_version')}, profile **{meta.get('profile')}** "
        f"(up to {settings.get('max_examples', '?')} cases per claim"
        + (f", work budget {work:g} work units per claim" if work is not None else "")
        + (f", {shrink:g} more for shrinking" if shrink is not None else "")
        + (f", time budget {num(budget)} s per claim" if budget is not None else "") + f"), seed {meta.get('seed')}"
        + (f", claims file `{meta['claims_file']}`" if meta.get("claims_file") else "") + "." + took,
        "",
        *([f"Software: {meta['environment']} (`environment` in audit.json; `kpverify audit --check DIR` runs the "
           "audit again and compares).", ""] if meta.get("environment") else []),
        f"{plural(len(entries), 'claim')}: {counts['refuted']} refuted, {counts['holds']} "
        f"hold{'s' if counts['holds'] == 1 else ''}, {counts['inconclusive']} inconclusive"
        + (f", {counts['unfinished']} unfinished" if counts["unfinished"] else "") + ".",
        "",
        "## Summary",
        "",
        *summary_table(entries, records),
        "",
        "Columns:",
        "",
        *[f"- **{name}**: {text}." for name, text in COLUMNS],
        "",
        "lhs, bound, violation and certainty are those of the claim's counterexample (— : none was found).",
        "",
        "## By theorem",
        "",
        "Each statement is decided once per reading of its ambiguous terms (docs/readings.md); a *strongest* "
        "variant searches only non-degenerate cases that violate every reading at once.",
        "",
        *theorem_paragraphs(entries, records, meta.get("readings")),
        "## Replaying and viewing",
        "",
        "Each claim page ends with the commands for its counterexample: `kpverify replay FILE.json` re-solves it "
        "with both methods, `rerun FILE.rrd` opens its recording. Both are given relative to the folder the audit "
        f"ran in ({_where(label)}).",
        "",
    ]
    return "\n".join(lines).rstrip() + "\n"


def render_report(entries, *, meta: dict) -> dict:
    """{path relative to the report folder: markdown}: ``audit.md`` and one ``claims/<key>.md`` per entry."""
    records = meta.get("records") or {}
    label = meta.get("out_label", "reports")
    pages = {"audit.md": render_audit(entries, meta=meta)}
    for e in entries:
        pages[page_path(e.result.key)] = claim_page(e, record=records.get(e.result.key), label=label)
    return pages


def text_table(entries) -> str:
    """The summary table for the terminal (aligned plain text)."""
    rows = [("claim", "variant", "verdict", "cases", "violation", "certainty")]
    for e in entries:
        r = e.result
        _, _, violation, cert = _figures(r.counterexample)
        rows.append((r.id, r.variant, r.verdict + (" (error)" if e.error else ""), str(r.cases), violation, cert))
    widths = [max(len(row[i]) for row in rows) for i in range(len(rows[0]))]
    out = []
    for k, row in enumerate(rows):
        cells = [row[i].ljust(widths[i]) if i < 3 else row[i].rjust(widths[i]) for i in range(len(row))]
        out.append("  ".join(cells).rstrip())
        if k == 0:
            out.append("  ".join("-" * w for w in widths))
    return "\n".join(out)
