"""The search: Hypothesis tries to break a claim; a violation is shrunk and then certified.

``run_claim`` drives one claim: it draws cases from ``claim.cases()``, pushes
toward violations with ``hypothesis.target`` on the margin ratio, certifies every
significant violation when it is found (``certification.certify``: two independent
methods), lets Hypothesis shrink the first certified one -- a shrink step is accepted
only if its violation is certified too, so shrinking never ends on a case the second
method cannot confirm -- and returns a ``ClaimResult`` with the verdict and its
evidence.  Violations that no method confirms keep the search going and, if nothing
better turns up, make the verdict inconclusive with the largest of them.
"""

from __future__ import annotations

import contextlib
import math
import time
from collections import Counter
from dataclasses import dataclass, field

from hypothesis import HealthCheck, Phase, example, given, settings, target
from hypothesis import seed as hypothesis_seed

from .cases import case_to_dict
from .certification import attempt_proof, certify, with_proof
from .claims.base import measure
from .coverage import CoverageCounter
from .dynamics import REFERENCE
from .interrupts import check as check_interrupt
from .jsonvalues import encode, encode_float
from .work import CASE, CASES, DRAW, DRAWS, WorkCapExceeded, WorkMeter, charge

#: Search size per claim for each audit profile (``kpverify audit --profile``): at most
#: ``max_examples`` cases and about ``work_budget`` work units (``kpverify.work``; a unit is ~1 us of
#: CPU on the calibration machine; the solvers charge their work, the engine the Python of drawing and
#: measuring a case).  ``max_examples`` is about what the budget buys the cheapest cases (~4,000 units
#: each): it also paces Hypothesis's targeted phase (one hill-climbing pass at max_examples/2 below
#: 1000, passes from the 200th case on of up to max_examples/8 above), so a far larger ceiling would
#: spend most of a budget climbing.  Both are counts, so a profile gives the same cases, verdicts and
#: counterexamples on every machine, under any load and with any number of workers.  ``shrink_budget``
#: (default: the work budget) bounds the units shrinking may spend after the first counterexample, its
#: certifications and proof attempts included: the profiles give it a quarter to a third of the search
#: budget (shrinking is most of a refuted claim's CPU), so a quick counterexample is less shrunk and now
#: and then certified but not proved.
PROFILES = {
    "quick": {"max_examples": 500, "work_budget": 1_400_000, "shrink_budget": 500_000},
    "default": {"max_examples": 2000, "work_budget": 6_000_000, "shrink_budget": 1_500_000},
    "thorough": {"max_examples": 100_000, "work_budget": 500_000_000},
}

#: The largest share of a claim's work budget one case may spend (``run_claim``'s ``case_cap``).
CASE_CAP_SHARE = 0.2

#: A violation must exceed this relative size to stop the search (so shrinking keeps it certifiable).
SIGNIFICANCE = 1e-3


@dataclass
class ClaimResult:
    key: str
    id: str
    variant: str
    verdict: str  # holds | refuted | inconclusive
    cases: int  # cases the search evaluated (the shrink steps after the first violation are not counted)
    decided: int  # of those cases, the ones the claim could decide
    max_margin_ratio: float
    reason: str = ""
    coverage: dict = field(default_factory=dict)
    undecided_reasons: dict = field(default_factory=dict)
    within_error: int = 0
    counterexample: dict | None = None
    elapsed: float = 0.0
    work_units: float = 0.0
    shrink_steps: int = 0  # evaluations Hypothesis spent shrinking the first violation
    proof: dict | None = None  # kpverify.proofs on the counterexample (ProofResult.to_dict())

    def summary_row(self) -> dict:
        return {
            "id": self.id,
            "variant": self.variant,
            "verdict": self.verdict,
            "cases": self.cases,
            "max_margin_ratio": encode_float(self.max_margin_ratio),
        }


@contextlib.contextmanager
def _without_local_constants():
    """Hypothesis (>= 6.131) seeds draws with literals scanned from the *local* modules loaded so far
    (``hypothesis.internal.conjecture.providers._get_local_constants``): which those are depends on
    what the process imported before, on the working folder and on whether kpverify is installed
    editable -- so the same seed would give different cases in a CLI run, a pytest run, a fork
    worker and a dask worker.  Searches run with that pool empty (Hypothesis's own global constants
    stay); the private hook is patched only if it exists."""
    try:
        from hypothesis.internal.conjecture import providers
    except ImportError:  # pragma: no cover
        yield
        return
    original = getattr(providers, "_get_local_constants", None)
    cache = getattr(providers, "CONSTANTS_CACHE", None)
    constants_type = getattr(providers, "Constants", None)
    if original is None or constants_type is None:  # pragma: no cover - other Hypothesis versions
        yield
        return
    empty = constants_type()
    if cache is not None:
        cache.cache.clear()
    providers._get_local_constants = lambda: empty
    try:
        yield
    finally:
        providers._get_local_constants = original
        if cache is not None:
            cache.cache.clear()


class _Violation(Exception):
    pass


class _OutOfBudget(BaseException):
    """Ends a search whose budget is spent (not an Exception: Hypothesis lets it through)."""


def capped_cases(strategy, cap: float | None, draw_cost: float = 0.0):
    """``strategy`` whose every draw may spend at most ``cap`` work units: strategies that solve (periodic
    candidates found by Poincare iteration) would otherwise draw without any bound; a draw over the cap
    is rejected (not a case).  Every draw first charges ``draw_cost`` units (``work.DRAW``: the Python
    cost of drawing, outside the cap)."""
    if cap is None and not draw_cost:
        return strategy
    from hypothesis import reject
    from hypothesis import strategies as st

    @st.composite
    def draw_capped(draw):
        if draw_cost:
            charge(draw_cost, DRAWS)
        if cap is None:
            return draw(strategy)
        with WorkMeter(cap=cap):
            try:
                return draw(strategy)
            except WorkCapExceeded:
                reject()

    return draw_capped()


def significant(ev) -> bool:
    return ev.violated and (ev.margin_ratio - 1.0) > SIGNIFICANCE


def _case_key(case) -> str:
    import json

    return json.dumps(case_to_dict(case), sort_keys=True, default=lambda o: o.tolist() if hasattr(o, "tolist") else repr(o))


def run_claim(claim, *, max_examples: int = 100, seed: int = 0, work_budget: float | None = None,
              shrink_budget: float | None = None, time_budget: float | None = None, explicit_cases=(),
              phases=None, case_cap: float | None = None, prove: bool = True) -> ClaimResult:
    """Search ``claim`` for a certified counterexample; see the module docstring.

    ``work_budget`` (solver work units, deterministic) and ``time_budget`` (seconds, depends on
    the machine: for interactive use only) stop the search early once spent.  After the first
    significant violation, shrinking may spend ``shrink_budget`` more units (default: the work
    budget); then only the failing cases already seen still fail, so Hypothesis ends with the
    smallest of them.  ``case_cap`` (units) ends a single runaway case as undecided
    ("per-case work cap reached"); by default a fifth of the work budget.  ``prove``: run the
    ball-arithmetic checker (kpverify.proofs) on the counterexample, and on violations the float
    agreement cannot certify.
    """
    stats = {"n": 0, "decided": 0, "max_ratio": -math.inf, "within": 0, "shrink": 0}
    reasons: Counter = Counter()
    failures: list = []
    failing: dict = {}  # case key -> evaluation, for the cases that violated the claim
    certificates: dict = {}  # case key -> Certificate of a significant violation
    proofs: dict = {}  # case key -> proof attempt (kpverify.proofs) of a significant violation
    uncertified: list = []  # (case, evaluation, certificate) of significant violations not certified

    def certificate(case, ev=None):
        key = _case_key(case)
        if key not in certificates:
            cert = certify(claim, case)
            if ev is not None and prove:
                # the proof certifies what the float agreement cannot (a stiff case: Euler's estimate too
                # large), and revokes a float agreement its enclosure contradicts (an artefact of rounding):
                # a shrink step is accepted only if it stays certified this way
                proofs[key] = attempt_proof(counterexample_record(claim, case, ev, cert))
                cert = with_proof(cert, proofs[key])
            certificates[key] = cert
        return certificates[key]

    def proved(case) -> bool:
        return (proofs.get(_case_key(case)) or {}).get("status") == "proved"
    start = time.perf_counter()
    meter = WorkMeter()
    if shrink_budget is None:
        shrink_budget = work_budget
    cap = case_cap if case_cap is not None else (None if work_budget is None else CASE_CAP_SHARE * work_budget)

    def probe(case):
        check_interrupt()  # a Ctrl-C swallowed inside a gc callback still ends the search
        if failures and shrink_budget is not None and meter.units - stats["shrink_from"] > shrink_budget:
            ev = failing.get(_case_key(case))
            if ev is None:
                # shrinking is over budget: stop here (the last failure appended is the smallest so far;
                # drawing on would still cost the strategies' own solves)
                raise _OutOfBudget()
            failures.append((case, ev))
            raise _Violation(f"{claim.key}: lhs {ev.lhs!r} > rhs {ev.rhs!r}")
        if not failures and ((work_budget is not None and meter.units > work_budget)
                             or (time_budget is not None and time.perf_counter() - start > time_budget)):
            # spent: end the search (a BaseException, so Hypothesis does not take it for a failure)
            stats["out_of_budget"] = "work" if work_budget is not None and meter.units > work_budget else "time"
            raise _OutOfBudget()
        stats["evaluating"] = True
        charge(CASE, CASES)  # the Python around the solvers (outside the per-case cap: it is not the case's own solve)
        with WorkMeter(cap=cap):
            ev = measure(claim, case, REFERENCE)
        stats["evaluating"] = False
        searching = not failures  # after the first significant violation an evaluation is a shrink step
        stats["n" if searching else "shrink"] += 1
        if not ev.decided:
            if searching:
                reasons[ev.reason or "undecided"] += 1
            return
        stats["decided"] += searching
        ratio = ev.margin_ratio
        if math.isfinite(ratio):
            stats["max_ratio"] = max(stats["max_ratio"], ratio)
            # within the error estimate the ratio is rounding noise: do not let the target phase climb on it
            target(1.0 if ev.within_error and ratio > 1.0 else max(min(ratio, 1e9), -1e9), label="margin ratio")
        elif ratio > 0:
            stats["max_ratio"] = math.inf
        if ev.approach is not None and math.isfinite(ev.approach):
            target(float(ev.approach), label="approach")  # the claim's own measure of nearness to a violation
        if ev.within_error:
            stats["within"] += 1
        if significant(ev):
            cert = certificate(case, ev)
            if not cert.certified:
                # a violation the second method cannot confirm: never a refutation, never a shrink step;
                # the search goes on (the largest one is reported if no certified violation turns up)
                uncertified.append((case, ev, cert))
                return
            if not failures:
                stats["shrink_from"] = meter.units
            if shrink_budget is not None:
                failing[_case_key(case)] = ev
            failures.append((case, ev))
            raise _Violation(f"{claim.key}: lhs {ev.lhs!r} > rhs {ev.rhs!r}")

    test = given(capped_cases(claim.cases(), cap, DRAW))(probe)
    for case in explicit_cases:
        test = example(case)(test)
    test = settings(
        max_examples=max_examples,
        deadline=None,
        database=None,
        derandomize=False,
        suppress_health_check=list(HealthCheck),
        phases=phases or [Phase.explicit, Phase.generate, Phase.target, Phase.shrink],
        report_multiple_bugs=False,
        print_blob=False,
    )(test)
    test = hypothesis_seed(seed)(test)
    with CoverageCounter() as cov, meter, _without_local_constants():
        try:
            test()
        except (_Violation, _OutOfBudget):
            pass
        except Exception as exc:  # Unsatisfiable etc.: the search could not draw valid cases
            if stats.get("evaluating") and not failures:
                raise  # the claim itself raised: a real error, reported as such by the caller
            if not failures and stats["n"] == 0:
                return ClaimResult(claim.key, claim.id, claim.variant, "inconclusive", 0, 0, math.nan,
                                   reason=f"search drew no valid case ({type(exc).__name__})",
                                   elapsed=time.perf_counter() - start)
            if not failures:
                raise
    elapsed = time.perf_counter() - start
    common = dict(
        key=claim.key, id=claim.id, variant=claim.variant, cases=stats["n"], decided=stats["decided"],
        max_margin_ratio=stats["max_ratio"] if stats["decided"] else math.nan, coverage=dict(cov.counts),
        undecided_reasons=dict(reasons), within_error=stats["within"], work_units=round(meter.units, 1),
        shrink_steps=stats["shrink"],
    )
    if failures:
        # Hypothesis replays the shrunk example last; every accepted step was certified, so it is -- else
        # fall back to the largest certified violation seen
        case, ev = failures[-1]
        cert = certificate(case)
        if not cert.certified:  # pragma: no cover - shrink steps are certified before they are accepted
            certified_ones = [(c, e) for c, e in failures if certificate(c).certified]
            if certified_ones:
                case, ev = max(certified_ones, key=lambda ce: ce[1].violation)
                cert = certificate(case)
        if not proved(case):
            # a proof outweighs minimality: the smallest shrunk case the checker proved, if there is one
            proven = [(c, e) for c, e in failures if proved(c)]
            if proven:
                case, ev = proven[-1]
                cert = certificate(case)
        proof = proofs.get(_case_key(case))
        if proof is None and prove:
            proof = attempt_proof(counterexample_record(claim, case, ev, cert))
            cert = with_proof(cert, proof)
        cx = counterexample_record(claim, case, ev, cert)
        common["proof"] = proof
        if cert.certified:
            return ClaimResult(verdict="refuted", reason="certified counterexample: " + cert.detail,
                               counterexample=cx, elapsed=time.perf_counter() - start, **common)
        return ClaimResult(verdict="inconclusive", reason="violation found but not certified: " + cert.detail,
                           counterexample=cx, elapsed=time.perf_counter() - start, **common)
    if uncertified:
        case, ev, cert = max(uncertified, key=lambda x: x[1].violation)
        cx = counterexample_record(claim, case, ev, cert)
        common["proof"] = proofs.get(_case_key(case))
        return ClaimResult(verdict="inconclusive",
                           reason=f"{len(uncertified)} violations found, none certified; the largest: " + cert.detail,
                           counterexample=cx, elapsed=time.perf_counter() - start, **common)
    if stats["decided"] == 0:
        why = ", ".join(f"{k} ({v})" for k, v in reasons.most_common(3)) or "no case decided"
        return ClaimResult(verdict="inconclusive", reason=f"no case could decide the claim: {why}",
                           elapsed=elapsed, **common)
    reason = f"{stats['decided']} decided cases without a violation"
    if stats.get("out_of_budget") == "work":
        reason += f" (search stopped by the {work_budget:g}-unit work budget)"
    elif stats.get("out_of_budget") == "time":
        reason += f" (search stopped by the {time_budget:g} s time budget)"
    if reasons:
        reason += f"; {sum(reasons.values())} undecided ({', '.join(reasons)})"
    if stats["within"]:
        reason += f"; {stats['within']} cases reached the bound within the error estimate (equality cases)"
    return ClaimResult(verdict="holds", reason=reason, elapsed=elapsed, **common)


def counterexample_record(claim, case, ev, cert) -> dict:
    """The counterexample file's content (schema ``kpverify/schemas/counterexample.schema.json``)."""
    from . import __version__

    return {
        "schema": "kpverify.counterexample",
        "schema_version": 1,
        "kpverify_version": __version__,
        "claim": claim.id,
        "variant": claim.variant,
        "statement": claim.statement,
        "hypotheses": claim.hypotheses,
        "quantity": claim.quantity,
        "bound": claim.bound,
        "case": case_to_dict(case),
        "evaluation": encode({
            "lhs": ev.lhs,
            "rhs": ev.rhs,
            "violation": ev.violation,
            "margin_ratio": ev.margin_ratio,
            "error_estimate": ev.error_estimate,
            "t_violation": ev.t_violation,
            "details": ev.details,
        }),
        "certificate": cert.to_dict(),
    }
