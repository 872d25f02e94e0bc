"""The markdown of the audit report, on hand-made ClaimResults (no search, no solving)."""

from __future__ import annotations

import math
import re

from kpverify.engine import ClaimResult
from kpverify.report import (
    ReportEntry,
    counterexample_markdown,
    describe_object,
    github_anchor,
    num,
    render_audit,
    render_report,
    text_table,
)

CLAIM = {
    "id": "boundedness",
    "variant": "as-stated",
    "paper_ref": "Boundedness theorem",
    "statement": "the solution u(t) is bounded for t >= 0, for any K > 0.",
    "hypotheses": "curves with values in [0, c]",
    "reading": "Bounded = sup_t |u(t)| < infinity.",
    "rationale": "",
    "quantity": "proven drift rate K*delta of u",
    "bound": "0",
}
REPAIRED = dict(CLAIM, variant="repaired", rationale="Added hypothesis: gamma_r(u_hi) >= R_inf.", quantity="excursion")

CASE = {
    "type": "scenario",
    "schema": "kpverify.scenario",
    "schema_version": 1,
    "operator": {
        "kind": "generalized_play",
        "left": {"kind": "piecewise_linear", "x": [0.0, 1.0], "y": [0.0, 0.5], "extrapolation": "constant"},
        "right": {"kind": "piecewise_linear", "x": [0.0, 1.0], "y": [0.0, 0.25], "extrapolation": "constant"},
    },
    "signal": {"kind": "constant", "value": 1.0},
    "K": 10.0,
    "initial": {"u0": 0.125, "w0": 0.0},
    "t_end": 20.0,
    "second": None,
}
RECORD = {
    "schema": "kpverify.counterexample",
    "schema_version": 1,
    "kpverify_version": "0.1.0",
    "claim": "boundedness",
    "variant": "as-stated",
    "statement": CLAIM["statement"],
    "hypotheses": CLAIM["hypotheses"],
    "quantity": CLAIM["quantity"],
    "bound": CLAIM["bound"],
    "case": CASE,
    "evaluation": {"lhs": 10.0, "rhs": 0.0, "violation": 10.0, "margin_ratio": 2.0, "error_estimate": 2e-13,
                   "t_violation": 3.5, "details": {"delta": 1.0, "proof": "drift"}},
    "certificate": {"certified": True, "violation_reference": 10.0, "violation_independent": 10.0,
                    "error_reference": 2e-13, "error_independent": 4e-11, "ratio": 2.7e11,
                    "methods": ["reference", "independent"], "detail": "ratio 2.7e+11"},
}


def _refuted():
    return ClaimResult("boundedness.as-stated", "boundedness", "as-stated", "refuted", 9, 9, 2.0,
                       reason="certified counterexample: ratio 2.7e+11",
                       coverage={"signal:constant": 32, "K:1e1": 24, "slope:flat": 96},
                       counterexample=RECORD, elapsed=1.5)


def _holds():
    return ClaimResult("boundedness.repaired", "boundedness", "repaired", "holds", 30, 28, 1.0000000000002713,
                       reason="28 decided cases without a violation",
                       coverage={"K:1e0": 3}, undecided_reasons={"outside the repaired hypotheses": 2})


def _inconclusive():
    return ClaimResult("periodic.as-stated", "periodic", "as-stated", "inconclusive", 0, 0, math.nan,
                       reason="no case could decide the claim")


def _entries():
    files = {"json": "counterexamples/boundedness.as-stated.json", "png": "counterexamples/boundedness.as-stated.png",
             "rrd": "counterexamples/boundedness.as-stated.rrd"}
    return [
        ReportEntry(_refuted(), CLAIM, files=files, seed=123,
                    replay_command="kpverify replay reports/counterexamples/boundedness.as-stated.json"),
        ReportEntry(_holds(), REPAIRED),
        ReportEntry(_inconclusive(), dict(CLAIM, id="periodic", statement="periodic solution")),
    ]


META = {"kpverify_version": "0.1.0", "profile": "quick", "profile_settings": {"max_examples": 30, "time_budget": 2.5},
        "seed": 7, "elapsed_seconds": 12.5, "workers": 2}


def _pages():
    return render_report(_entries(), meta=dict(META, out_label="reports"))


def test_audit_md_is_short_defines_every_column_and_links_to_claim_pages():
    pages = _pages()
    assert set(pages) == {"audit.md", "claims/boundedness.as-stated.md", "claims/boundedness.repaired.md",
                          "claims/periodic.as-stated.md"}
    md = pages["audit.md"]
    assert md == render_audit(_entries(), meta=dict(META, out_label="reports"))
    table = md[md.index("## Summary"):md.index("Columns:")]
    header = "| claim | variant | verdict | cases | lhs | bound | violation | certainty |"
    assert header in table
    assert "| [boundedness](claims/boundedness.as-stated.md) | as-stated | **refuted** | 9 | 10 | 0 | 10 | 2.7e+11 |" in table
    assert "| [boundedness](claims/boundedness.repaired.md) | repaired | holds | 30 | — | — | — | — |" in table
    assert "| [periodic](claims/periodic.as-stated.md) | as-stated | inconclusive | 0 | — | — | — | — |" in table
    assert "margin" not in md  # the undefined margin ratio is gone
    for column in [c.strip() for c in header.strip("|").split("|")]:
        assert f"- **{column}**: " in md, column  # every column is defined
    # one paragraph per theorem, naming each variant's verdict and linking its page
    para = md[md.index("## By theorem"):]
    assert para.count("**boundedness** (Boundedness theorem): ") == 1
    assert "[as-stated](claims/boundedness.as-stated.md) **refuted** after 9 cases — violation 10" in para
    assert "[repaired](claims/boundedness.repaired.md) **holds** after 30 cases" in para
    assert "**periodic**" in para
    assert "profile **quick**" in md and "seed 7" in md and "3 claims: 1 refuted, 1 holds, 1 inconclusive" in md
    assert "relative to the folder the audit ran in" in md
    assert len(md) < 6000  # the long form lives on the claim pages
    for link in re.findall(r"\]\(([^)#]+)\)", md):
        assert link in pages, link


def test_singular_counts():
    md = render_audit([_entries()[0]], meta=META)
    assert "1 claim: 1 refuted, 0 hold, 0 inconclusive." in md
    assert "1 claims" not in md


def test_claim_page_has_statement_variant_reading_verdict_evidence():
    pages = _pages()
    sec = pages["claims/boundedness.as-stated.md"]
    for text in ("# boundedness (as-stated)", "[← the audit](../audit.md)",
                 "**Verdict: refuted** — certified counterexample", "> the solution u(t) is bounded",
                 "**Variant:** as-stated", "**Hypotheses (as tested).** curves with values in [0, c]",
                 "**Reading.** Bounded", "## Evidence", "cases tried: 9 (9 decided",
                 "search seed: 123", "undecided cases: none", "| signal | constant (32) |", "| K | 1e1 (24) |"):
        assert text in sec, text
    assert "**Rationale.**" not in sec  # as-stated without a rationale
    rep = pages["claims/boundedness.repaired.md"]
    assert "**Rationale.** Added hypothesis" in rep
    assert "undecided cases: outside the repaired hypotheses (2)" in rep
    assert "## Minimal counterexample" not in rep and "## Commands" not in rep


def test_counterexample_in_words_numbers_plot_and_commands():
    sec = _pages()["claims/boundedness.as-stated.md"]
    assert "## Minimal counterexample" in sec
    for text in ("generalized play with gamma_l = piecewise linear through (0, 0), (1, 0.5), constant beyond",
                 "gamma_r = piecewise linear through (0, 0), (1, 0.25)", "input: constant r(t) = 1", "K = 10",
                 "u0 = 0.125, w0 = 0", "horizon: t in [0, 20]", "= **10** against the bound `0` = **0**",
                 "violation lhs - bound = 10", "certainty ratio (violation / combined error estimate of both methods) 2.7e+11",
                 "where: t = 3.5", "delta = 1", "certificate: ratio 2.7e+11"):
        assert text in sec, text
    assert "margin" not in sec
    assert "![boundedness (as-stated): time series and phase plane](../counterexamples/boundedness.as-stated.png)" in sec
    assert "[Rerun recording](../counterexamples/boundedness.as-stated.rrd)" in sec
    # replay and viewer commands relative to the same folder (the one the audit ran in)
    cmds = sec[sec.index("## Commands"):]
    assert "kpverify replay reports/counterexamples/boundedness.as-stated.json" in cmds
    assert "rerun reports/counterexamples/boundedness.as-stated.rrd" in cmds
    assert '"kind": "generalized_play"' in sec  # exact parameters
    for link in re.findall(r"\]\(([^)#]+)\)", sec):  # relative links only, from claims/
        assert link.startswith("../") and "://" not in link


def test_commands_in_the_report_folder_itself():
    entry = _entries()[0]
    entry.replay_command = "kpverify replay counterexamples/boundedness.as-stated.json"
    page = render_report([entry], meta=dict(META, out_label="."))["claims/boundedness.as-stated.md"]
    assert "rerun counterexamples/boundedness.as-stated.rrd" in page and "the report folder itself" in page


def test_uncertified_violation_and_error_are_labelled():
    rec = dict(RECORD, certificate=dict(RECORD["certificate"], certified=False, ratio=3.0))
    res = ClaimResult("x.as-stated", "x", "as-stated", "inconclusive", 3, 3, 1.5, reason="violation found but not certified",
                      counterexample=rec)
    pages = render_report([ReportEntry(res, dict(CLAIM, id="x"), error="Traceback ...\nValueError: boom")], meta=META)
    page = pages["claims/x.as-stated.md"]
    assert "## Violation found (not certified)" in page
    assert "ValueError: boom" in page
    assert "inconclusive (error)" in pages["audit.md"]
    assert "| 10 | 0 | 10 | 3 |" in pages["audit.md"]  # the certainty ratio below 100 is shown as it is


def test_two_solution_and_operator_cases_in_words():
    two = dict(CASE, second={"u0": 1.0, "w0": None})
    md = counterexample_markdown(dict(RECORD, case=two), replay_command="kpverify replay x.json", error_estimate=1e-12)
    assert "initial state 1: u0 = 0.125, w0 = 0" in md
    assert "initial state 2: u0 = 1, w0 = the operator's default" in md
    assert "from two initial states" in md
    assert "```sh\nkpverify replay x.json\n```" in md
    op_case = {"type": "operator", "operator": {"kind": "play", "a": 0.5}, "t": [0.0, 1.0, 2.0], "u1": [0.0, 1.0, 0.0],
               "u2": [0.0, 0.5, 0.0], "w01": 0.0, "w02": [0.1, 0.2], "window": [0, -1]}
    md = counterexample_markdown(dict(RECORD, case=op_case))
    assert "play(a=0.5)" in md and "u1 = [0, 1, 0]" in md and "w2(0) = [0.1, 0.2]" in md


def test_numbers_and_objects():
    assert num(None) == "—" and num(math.nan) == "—" and num("inf") == "∞" and num(math.inf) == "∞"
    assert num(1.0000000000002713) == "1" and num(0.123456789) == "0.123457" and num(3) == "3"
    long = {"kind": "piecewise_linear", "t": list(range(20)), "values": [0.5] * 20, "period": None}
    text = describe_object(long)
    assert text.startswith("piecewise_linear(t=[0, 1,") and "(20 values; exact list in the JSON)" in text
    nested = {"kind": "sum", "terms": [{"kind": "constant", "value": 1.0}, {"kind": "sine", "amplitude": 2.0}]}
    assert describe_object(nested) == "sum(terms=[constant r(t) = 1; sine(amplitude=2)])"
    assert github_anchor("error-bound-proof-step (as-stated)") == "error-bound-proof-step-as-stated"


def test_text_table_is_aligned():
    out = text_table(_entries()).splitlines()
    assert out[0].split() == ["claim", "variant", "verdict", "cases", "violation", "certainty"]
    assert set(out[1]) <= {"-", " "}
    assert out[2].split() == ["boundedness", "as-stated", "refuted", "9", "10", "2.7e+11"]
    assert out[4].split() == ["periodic", "as-stated", "inconclusive", "0", "—", "—"]
    widths = {len(line) for line in out[:2]}
    assert len(widths) == 1
