"""Readings of a statement's ambiguous terms, and the strongest counterexample (docs/readings.md).

A statement of arXiv:2603.03891 is decided once per plausible reading of its ambiguous terms
(``Reading``).  Each reading names the claim that decides it; ``Strongest`` wraps a statement's
as-stated claim into a variant that accepts only counterexamples that are non-degenerate for what
the theorem is about and violate every reading at once, so that one refutation stands under all
of them.  ``reading_tables`` turns the verdicts of an audit into one table per theorem with its
one-line conclusion.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from .base import Claim, Evaluation, Undecided

#: the degeneracies a strongest counterexample avoids, and what each means
DEGENERACIES = {
    "constant-H": "H identically constant (both boundary curves one constant)",
    "no-memory": "gamma_l = gamma_r everywhere (no hysteresis memory)",
    "constant-input": "a constant input",
    "no-u1-u2": "u1 or u2 does not exist, or u1 = u2 (the curves do not reach the input's limit with a band)",
}


#: names of readings shared by several statements
PRESUMED = "u1, u2: presumed to exist"
LEFT_OUT = "u1, u2: missing ones left out"
H_ANY = "H: any bound"
H_CURVES = "H: sup of the curves"
H_ALONG = "H: sup along the solution"


@dataclass(frozen=True)
class Reading:
    """One reading of a statement: the ambiguous ``term``, a short ``name`` and what it means.

    ``decided_by``: the key of the claim that decides the statement under this reading (its verdict
    is the reading's); ``strongest``: whether the theorem's strongest variant checks this reading
    (then its refutation refutes this reading too); ``argument``: a verdict that follows from logic
    alone (e.g. a vacuous statement), with the reason, when no search decides it.
    """

    term: str
    name: str
    text: str
    decided_by: str | None = None
    strongest: bool = True
    argument: tuple[str, str] | None = None
    note: str = ""
    #: the claim key the argument rests on: it holds only while that claim holds
    requires: str | None = None


# --------------------------------------------------------------------------- degeneracies


def _curves(op):
    from ..dynamics.limits import boundary_pair

    return boundary_pair(op)


def _probe_points(left, right) -> np.ndarray:
    """Points that decide equality of two piecewise-linear curves (knots, and one beyond each end)."""
    pts = [np.asarray(c.breakpoints, dtype=float) for c in (left, right) if hasattr(c, "breakpoints")]
    pts = np.concatenate(pts) if pts else np.zeros(0)
    pts = pts[np.isfinite(pts)]
    if pts.size == 0:
        return np.linspace(-50.0, 50.0, 401)
    lo, hi = float(pts.min()), float(pts.max())
    span = max(1.0, hi - lo)
    return np.unique(np.concatenate([pts, [lo - span, hi + span], np.linspace(lo - span, hi + span, 201)]))


def _same_curve(left, right) -> bool:
    x = _probe_points(left, right)
    return bool(np.all(np.asarray(left(x), dtype=float) == np.asarray(right(x), dtype=float)))


def _limit_level(r) -> float | None:
    lim = r.limit
    if lim is not None:
        return float(lim)
    lo, hi = r.bounds
    return float(lo) if lo == hi else None


def degeneracies(case, kinds) -> list[str]:
    """Which of the degeneracies ``kinds`` (keys of ``DEGENERACIES``) the scenario ``case`` has."""
    from ..dynamics.limits import u1_u2

    op, r = case.build()
    out = []
    left, right = _curves(op)
    if "constant-H" in kinds:
        lo, hi = op.output_range
        if lo == hi:
            out.append("constant-H")
    if "no-memory" in kinds and _same_curve(left, right):
        out.append("no-memory")
    if "constant-input" in kinds:
        lo, hi = r.bounds
        if lo == hi:
            out.append("constant-input")
    if "no-u1-u2" in kinds:
        R = _limit_level(r)
        u1, u2 = u1_u2(op, R) if R is not None else (None, None)
        if u1 is None or u2 is None or not u1 < u2:
            out.append("no-u1-u2")
    return out


#: the signal kinds the proof checker encloses (kpverify.proofs.signals)
PROVABLE_SIGNALS = ("constant", "step", "sine", "piecewise_linear", "sum", "saturating_burst")


def _signal_kinds(d: dict):
    yield d.get("kind")
    for part in d.get("terms") or d.get("signals") or []:
        if isinstance(part, dict):
            yield from _signal_kinds(part)


def not_provable(case) -> str | None:
    """Why the proof checker could not prove a violation of ``case`` (a curve or signal kind it has no exact
    enclosure for), or None: a strongest counterexample is searched only among cases it can prove."""
    op, r = case.build()
    if not getattr(op, "is_piecewise_linear", False):
        return f"{type(op).__name__} with curves that are not piecewise linear"
    kinds = set(_signal_kinds(r.to_dict())) - set(PROVABLE_SIGNALS)
    if kinds:
        return f"signal kind {sorted(kinds)[0]!r}"
    return None


# --------------------------------------------------------------------------- the strongest variant


@dataclass
class Check:
    """A reading the strongest variant checks: ``check(case, ev)`` returns None when the case violates
    the statement under this reading, else the reason it does not (the case is then undecided)."""

    reading: str
    check: object = None


class Strongest(Claim):
    """The as-stated statement, decided only on non-degenerate cases that violate every reading at once.

    ``base``: the as-stated claim (its strategy, hypotheses and measurement); ``avoid``: keys of
    ``DEGENERACIES``; ``checks``: one ``Check`` per reading that the base measurement alone does not
    settle; ``strategy``: optional extra cases (drawn with the base's, never instead of them).
    """

    variant = "strongest"
    min_decided = 4

    def __init__(self, base, *, avoid, checks=(), readings=(), strategy=None, variant="strongest", why=""):
        self.base = base
        self.id = base.id
        self.variant = variant
        self.avoid = tuple(avoid)
        self.checks = tuple(checks)
        self.reading_names = tuple(readings)
        self.strategy = strategy
        for name in ("paper_ref", "statement", "quantity", "bound"):
            setattr(self, name, getattr(base, name))
        words = "; ".join(DEGENERACIES[k] for k in self.avoid)
        self.hypotheses = f"{base.hypotheses}  Searched only among non-degenerate cases, avoiding: {words}."
        self.reading = ("A counterexample must violate the statement under "
                        + ("every reading at once: " if len(self.reading_names) > 1 else "the reading: ")
                        + "; ".join(self.reading_names) + ".  Measured as for the as-stated claim: "
                        + base.reading)
        self.rationale = why or ("The strongest counterexample: valid under every reading of the ambiguous terms "
                                 "and non-degenerate for what the theorem is about, so that no other reading of "
                                 "the statement and no corner case excuses it.")

    def __reduce__(self):
        # sent to a worker by its registry key: its checks are closures and its strategy is Hypothesis's
        return (_registered_claim, (self.key,))

    def cases(self):
        base = self.base.cases()
        return base if self.strategy is None else (base | self.strategy)

    def violated_hypotheses(self, case) -> list[str]:
        return self.base.violated_hypotheses(case)

    def evaluate(self, case, method="reference") -> Evaluation:
        deg = degeneracies(case, self.avoid)
        if deg:
            raise Undecided(f"degenerate: {DEGENERACIES[deg[0]]}")
        why = not_provable(case)
        if why:
            raise Undecided(f"the strongest counterexample must be provable by the checker: {why}")
        ev = self.base.evaluate(case, method=method)
        if ev.decided and ev.violation > 0:
            for c in self.checks:
                why = c.check(case, ev)
                if why:  # decided: not a violation under every reading at once
                    return Evaluation(0.0, 0.0, error_estimate=ev.error_estimate, scale=ev.scale,
                                      details={"excused_by": c.reading, "why": why, "as_stated_violation": ev.violation})
        ev.details = {**ev.details, "avoids": list(self.avoid), "readings_violated": list(self.reading_names)}
        return ev


def _registered_claim(key: str):
    """The registered claim ``key`` (how a ``Strongest`` variant is unpickled in a worker)."""
    from . import CLAIMS

    return CLAIMS[key]


# --------------------------------------------------------------------------- tables


@dataclass
class TheoremReadings:
    """The readings of one statement (claim id) and its strongest variant's key (if any)."""

    id: str
    readings: list = field(default_factory=list)
    strongest: str | None = None


def _verdict_of(entry) -> str:
    return (entry or {}).get("verdict") or "not run"


def reading_rows(theorem: TheoremReadings, entries: dict) -> list[dict]:
    """One row per reading: {"term", "reading", "text", "verdict", "counterexample", "decided_by", "basis"}.

    ``entries``: audit.json claim entries by key.  A reading the strongest variant checks is refuted by
    its counterexample; otherwise the reading takes the verdict of the claim that decides it, or the
    verdict its argument gives.
    """
    strong = entries.get(theorem.strongest) if theorem.strongest else None
    rows = []
    for rd in theorem.readings:
        row = {"term": rd.term, "reading": rd.name, "text": rd.text}
        if rd.strongest and strong and strong.get("verdict") == "refuted":
            row.update(verdict="refuted", counterexample=strong.get("counterexample"), decided_by=theorem.strongest,
                       basis="the strongest counterexample (non-degenerate, violates every reading)")
        elif rd.decided_by and rd.decided_by in entries:
            e = entries[rd.decided_by]
            row.update(verdict=_verdict_of(e), counterexample=e.get("counterexample"), decided_by=rd.decided_by,
                       basis=f"the claim {rd.decided_by}" + (f" ({rd.note})" if rd.note else ""))
        elif rd.argument and rd.requires and _verdict_of(entries.get(rd.requires)) != "holds":
            row.update(verdict="not decided", counterexample=None, decided_by=None,
                       basis=f"the argument rests on {rd.requires}, which did not hold here")
        elif rd.argument:
            row.update(verdict=rd.argument[0], counterexample=None, decided_by=None, basis=rd.argument[1])
        elif rd.strongest and strong:
            row.update(verdict="not refuted", counterexample=None, decided_by=theorem.strongest,
                       basis=f"no non-degenerate counterexample in {strong.get('cases', 0)} cases of the "
                             "strongest search; no claim decides this reading alone")
        elif rd.decided_by:
            row.update(verdict="not run", counterexample=None, decided_by=rd.decided_by,
                       basis=f"{rd.decided_by} is not part of this audit")
        else:
            row.update(verdict="not decided", counterexample=None, decided_by=None,
                       basis="no claim or argument decides this reading yet")
        rows.append(row)
    return rows


def conclusion(rows) -> str:
    """The one-line conclusion of a readings table."""
    false = [r["reading"] for r in rows if r["verdict"] == "refuted"]
    true = [r["reading"] for r in rows if r["verdict"] in ("holds",) or r["verdict"].startswith("holds")]
    open_ = [r["reading"] for r in rows if r["reading"] not in false and r["reading"] not in true]
    if false and not true and not open_:
        return "false under every reading"
    if not false and true and not open_:
        return "true under every reading (as far as the search and the arguments go)"
    parts = []
    if false:
        parts.append("false under " + ", ".join(false))
    if true:
        parts.append("true under " + ", ".join(true))
    if open_:
        parts.append("undecided under " + ", ".join(open_))
    return "; ".join(parts)


def _default_rows(entries) -> list[dict]:
    """A statement without a declared ambiguous term: one row per variant, as its claim reads it."""
    return [{"term": "-", "reading": f"{e['variant']} (the claim's reading)", "text": "no ambiguous term declared; "
             "the claim page states its reading", "verdict": _verdict_of(e), "counterexample": e.get("counterexample"),
             "decided_by": e["key"], "basis": f"the claim {e['key']}"} for e in entries
            if e.get("variant") not in ("strongest",) and not str(e.get("variant", "")).startswith("reading-")]


def reading_tables(theorems: dict, entries: list) -> dict:
    """{claim id: {"readings": rows, "conclusion", "strongest"}}, in audit order, for every claim id."""
    by_key = {e["key"]: e for e in entries}
    out = {}
    for e in entries:
        tid = e["id"]
        if tid in out:
            continue
        th = theorems.get(tid)
        rows = reading_rows(th, by_key) if th else _default_rows([x for x in entries if x["id"] == tid])
        strongest = th.strongest if th and th.strongest in by_key else None
        out[tid] = {"readings": rows, "conclusion": conclusion(rows), "strongest": strongest}
    return out


# --------------------------------------------------------------------------- shared reading checks


def initial_output(case) -> float:
    """H(u(0)) = the output of the case's initial state."""
    op, _ = case.build()
    u0 = case.initial.u0
    return float(op.output(op.initial_state(u0, case.initial.w0), u0))


def h_curves_check(level):
    """Reading "H = sup of the curves' range": the premise ``level(case) < H`` with H = sup gamma_l."""

    def check(case, ev):
        op, r = case.build()
        left, _ = _curves(op)
        lv, top = level(case), float(left.range.sup)
        if not lv < top:
            return f"the premise needs {lv:.6g} < H = sup gamma_l = {top:.6g}"
        return None

    return check


def h_along_check(level):
    """Reading "H = sup_t H(u(t))": the premise ``level(case) < H``, shown with the proven lower bound
    max(H(u(0)), inf gamma_r) of sup_t H(u(t)) (w(t) >= gamma_r(u(t)) always); undecided otherwise."""

    def check(case, ev):
        op, _ = case.build()
        _, right = _curves(op)
        lv = level(case)
        floor = max(initial_output(case), float(right.range.inf))
        if not lv < floor:
            return (f"the premise needs {lv:.6g} < H = sup_t H(u(t)); the proven lower bound "
                    f"max(H(u(0)), inf gamma_r) = {floor:.6g} does not show it")
        return None

    return check


def sup_input(case) -> float:
    return float(case.build()[1].bounds[1])


def input_limit(case) -> float:
    lv = _limit_level(case.build()[1])
    return math.nan if lv is None else lv


def u1_u2_readings(as_stated: str) -> list:
    """The two readings of "u1, u2" in the limit theorems; the as-stated claim decides the first."""
    return [Reading("u1, u2", LEFT_OUT, "the statement quantifies over all curves: a missing u1 or u2 is left out "
                    "of the set (an empty set refutes)", decided_by=as_stated, strongest=False),
            Reading("u1, u2", PRESUMED, "the theorem presumes u1 < u2 exist; otherwise it says nothing")]


def h_readings(decided_by: str | None = None) -> list:
    """The readings "H: any bound" and "H: sup of the curves" of the premises that bound H(u(t)) by H."""
    return [Reading("H", H_ANY, "H is any constant with 0 <= H(u(t)) <= H", decided_by=decided_by),
            Reading("H", H_CURVES, "H = sup gamma_l, the sup of the curves' range: the premise ties the input's "
                    "level to the curves")]
