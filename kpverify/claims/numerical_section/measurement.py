"""Measurement helpers of the numerical-section claims: solves, steady-state orbits, pairs, combined parts."""

from __future__ import annotations

import json
import math

from ...cases import ProblemPair
from ...coverage import cover
from ...dynamics import solve_case, steady_state
from ...scenario import Scenario
from ...signals import signal_from_dict
from ..base import Claim, Evaluation, Undecided
from .strategies import FIG5_MAX_PERIODS

#: ``max_steps`` of the independent method (Euler with step halving) for the Fig. 3 and Fig. 4 cases
EULER_STEPS = 40_000


def solve_problem(problem: Scenario, method):
    """The solution of one problem (a Scenario) with ``method`` (the independent one with ``EULER_STEPS``)."""
    return solve_case(problem, 0, method, euler_steps=EULER_STEPS)


def combine(parts, details, reason_prefix=""):
    """One Evaluation from several dimensionless (q, err, label) parts (rhs 0, scale 1).

    The chosen part is the violated one (q > 100 err) with the largest q - 100 err; when none is violated, the
    one with the largest q - err, reported as lhs = max(0, q - err) (a deviation inside its own error counts
    as exact agreement).  So the Evaluation is violated iff some part is.
    """
    def excess(p):
        return (p[0] - Evaluation.CERTAINTY * p[1]) if math.isfinite(p[0]) else math.inf

    violated = [p for p in parts if excess(p) > 0 and p[0] > 0]
    if violated:
        q, err, label = max(violated, key=excess)
    else:  # the largest deviation beyond its own error (so that the search can target it; 0 = exact agreement)
        q, err, label = max(parts, key=lambda p: p[0] - p[1])
        q = max(0.0, q - err)
    details = dict(details)
    details["binding_part"] = label
    details["parts"] = {lab: {"q": float(qq), "err": float(ee)} for qq, ee, lab in parts}
    return Evaluation(float(q), 0.0, error_estimate=float(err), scale=1.0, details=details,
                      reason=reason_prefix + label)


def pair_of(case) -> ProblemPair:
    """The ProblemPair of a pair claim's case (also from a counterexample file written before ProblemPair)."""
    if isinstance(case, ProblemPair):
        return case
    if isinstance(case, Scenario):
        pair = _legacy_pair(case)
        if pair is not None:
            return pair
    raise Undecided("a pair case (kpverify.cases.ProblemPair: the two problems compared) is needed")


def _legacy_pair(sc: Scenario) -> ProblemPair | None:
    """Files of kpverify <= 0.1 carried the partner as JSON in the note: Fig. 3 {"K2", "t_end2"}, Fig. 5 {"partner"}."""
    try:
        note = json.loads(sc.note) if sc.note else {}
    except ValueError:
        return None
    if not isinstance(note, dict):
        return None
    if "K2" in note:
        return ProblemPair(sc, Scenario(sc.operator, sc.signal, float(note["K2"]), sc.initial,
                                        float(note.get("t_end2", sc.t_end))))
    p = note.get("partner")
    if not (isinstance(p, dict) and isinstance(p.get("signal"), dict) and "K" in p):
        return None
    n = n_max_of(sc)
    t_end = n * signal_from_dict(p["signal"]).period
    return ProblemPair(sc, Scenario(sc.operator, p["signal"], float(p["K"]), sc.initial, t_end))


def n_max_of(problem: Scenario) -> int:
    """The period budget of a Fig. 5 problem: the periods its horizon holds, at most FIG5_MAX_PERIODS."""
    _, r = problem.build()
    return int(max(1, min(FIG5_MAX_PERIODS, math.floor(problem.t_end / r.period + 1e-9))))


def orbit_of(problem: Scenario, method):
    """The steady-state orbit of a Fig. 5 problem (``dynamics.steady_state``) with ``method``."""
    op, r = problem.build()
    orbit = steady_state(op, r, problem.K, problem.initial.u0, problem.initial.w0, n_max_of(problem), method)
    if orbit.established and orbit.order > 1:
        cover(f"fig5:subharmonic-{orbit.order}")
    return orbit


def established_orbit(problem: Scenario, method, which: str):
    """``orbit_of``, raising Undecided (details {which: orbit}) when no steady state is established."""
    orbit = orbit_of(problem, method)
    if not orbit.established:
        raise Undecided(orbit.reason, **{which: orbit.to_dict()})
    return orbit


class FamilyClaim(Claim):
    """A numerical-section claim whose sentence is also decided over the model family (``family``)."""

    def family_survey(self, models=None) -> dict:
        """The claim's sentence decided over the MSMA-like model family (``family.claim_family_survey``)."""
        from .family import claim_family_survey

        return claim_family_survey(self.id, models)
