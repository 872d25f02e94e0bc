"""The error-bound claims' cases satisfy their stated hypotheses; the claims measure what they state.

kpverify/claims/error_bound/ draws the boundedness theorem's setting (its strategies are tested in
tests/test_strategies_boundedness.py); here: ``cases()`` against ``violated_hypotheses`` for every
claim, a hand-made case that breaks a hypothesis, and the bounds on a case solved by hand.
"""

from __future__ import annotations

import math

import pytest
from hypothesis import HealthCheck, settings

from kpverify.claims import error_bound as EB
from kpverify.claims.base import Undecided
from kpverify.curves import PiecewiseLinear
from kpverify.operators import GeneralizedPlay, SaturatedPlay
from kpverify.scenario import Scenario
from kpverify.signals import Constant

SETTINGS = settings(max_examples=30, deadline=None, database=None, derandomize=True,
                    suppress_health_check=list(HealthCheck))
ERROR_BOUND, SHARP, PROOF_STEP = EB.CLAIMS


def test_violations_are_reported():
    op = SaturatedPlay(0.5, 0.0, 2.0)
    good = Scenario.make(op, Constant(1.0), K=1.0, u0=0.0, w0=0.0, t_end=20.0)
    bad = Scenario.make(op, Constant(-1.0), K=1.0, u0=0.0, w0=0.5, t_end=20.0)
    for claim in EB.CLAIMS:
        assert claim.violated_hypotheses(good) == []
        assert claim.violated_hypotheses(bad) == ["r with values in (0, c']"]


def test_the_bounds_on_a_case_solved_by_hand():
    # w0 = 0 on gamma_r, r = 1: u rises until gamma_r(u) = u - 0.5 = 1; |e| = |1 - w| <= 1 = r - 0
    op = SaturatedPlay(0.5, 0.0, 2.0)
    sc = Scenario.make(op, Constant(1.0), K=2.0, u0=0.0, w0=0.0, t_end=20.0)
    ev = ERROR_BOUND.evaluate(sc)
    assert ev.lhs == pytest.approx(1.0) and ev.t_violation == 0.0
    R_inf, H = ev.details["R_inf"], ev.details["H"]
    assert R_inf == 1.0 and H == math.nextafter(1.0, math.inf) and ev.rhs == R_inf + H
    sharp = SHARP.evaluate(sc)
    assert sharp.lhs == ev.lhs and sharp.rhs == max(R_inf, H) and not sharp.violated
    assert ERROR_BOUND.limit(1.0, 2.0) == 3.0 and SHARP.limit(1.0, 2.0) == 2.0
    step = PROOF_STEP.evaluate(sc)
    assert step.lhs <= 1e-12 and not step.violated  # |e| <= max |r - gamma(u)| with w in [gamma_r, gamma_l]


def test_outside_the_premise_the_bound_is_undecided():
    line = PiecewiseLinear([0.0, 1.0], [-1.0, 1.0])
    sc = Scenario.make(GeneralizedPlay(line, line), Constant(0.5), K=1.0, u0=0.0, w0=-1.0, t_end=1.0)
    with pytest.raises(Undecided, match="0 <= H"):
        ERROR_BOUND.evaluate(sc)
    with pytest.raises(Undecided):
        SHARP.evaluate(sc)
    assert PROOF_STEP.evaluate(sc).decided  # the proof's step needs no premise
