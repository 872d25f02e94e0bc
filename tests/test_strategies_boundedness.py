"""The boundedness claims' cases against their stated hypotheses; the setting's strategies and constants.

kpverify/claims/boundedness/: ``cases()`` against ``violated_hypotheses`` (the repaired strategy's
documented fallback for curves that cannot reach any input range is counted and must be reported),
hand-made cases that break one hypothesis each, the ranges the strategies draw, the edge constants.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings

from kpverify.claims import boundedness as B
from kpverify.claims.base import Undecided
from kpverify.claims.boundedness import setting
from kpverify.claims.boundedness import strategies as BS
from kpverify.curves import PiecewiseLinear, TanhCurve
from kpverify.operators import GeneralizedPlay, SaturatedPlay
from kpverify.scenario import Scenario
from kpverify.signals import Constant, SaturatingBurst, Sine

SETTINGS = settings(max_examples=30, deadline=None, database=None, derandomize=True,
                    suppress_health_check=list(HealthCheck))
AS_STATED, REPAIRED = B.CLAIMS
REPAIRED_HYPOTHESIS = "gamma_r reaches sup r and gamma_l reaches inf r (the repaired hypothesis)"
#: the share of repaired draws that may take the degenerate fallback (about 10% of random draws, 7 of these
#: 40 derandomised examples: Hypothesis's small early examples take it more often)
DEGENERATE_MAX = 0.3


def scenario(op, r, K=1.0, u0=0.0, w0=None, t_end=BS.T_END):
    return Scenario.make(op, r, K=K, u0=u0, w0=op.initial_state(u0) if w0 is None else w0, t_end=t_end)


def degenerate(op) -> bool:
    """The repaired strategy's fallback: no input range [max(R_MIN, inf gamma_l), sup gamma_r] (shrunk for tanh)."""
    lo, hi = max(BS.R_MIN, op.left.range.inf), op.right.range.sup
    if isinstance(op.left, TanhCurve):
        lo, hi = lo + 1e-3 * (hi - lo), hi - 1e-3 * (hi - lo)
    return not hi > lo


@SETTINGS
@given(AS_STATED.cases())
def test_as_stated_cases_satisfy_the_stated_hypotheses(sc):
    assert AS_STATED.violated_hypotheses(sc) == []


def test_repaired_cases_satisfy_the_hypotheses_but_for_the_counted_fallback():
    """Cases off the fallback satisfy every hypothesis; the fallback may miss the repaired one, and is rare."""
    seen = {"cases": 0, "fallback": 0}

    @settings(SETTINGS, max_examples=40)
    @given(REPAIRED.cases())
    def check(sc):
        seen["cases"] += 1
        violated = REPAIRED.violated_hypotheses(sc)
        if degenerate(sc.build()[0]):
            seen["fallback"] += 1
            assert set(violated) <= {REPAIRED_HYPOTHESIS}
        else:
            assert violated == []

    check()
    assert seen["fallback"] <= DEGENERATE_MAX * seen["cases"], seen


def test_violations_are_reported():
    op = SaturatedPlay(0.5, 0.0, 2.0)
    assert AS_STATED.violated_hypotheses(scenario(op, Constant(1.0))) == []
    assert REPAIRED.violated_hypotheses(scenario(op, Constant(1.0))) == []
    assert AS_STATED.violated_hypotheses(scenario(op, Constant(0.0))) == ["r with values in (0, c']"]
    assert AS_STATED.violated_hypotheses(scenario(op, Constant(1.0), K=500.0)) == ["K in [0.1, 100]"]
    assert AS_STATED.violated_hypotheses(scenario(op, Constant(1.0), w0=1.9)) == ["w0 admissible at u0"]
    assert AS_STATED.violated_hypotheses(scenario(op, Constant(1.0), t_end=5.0)) == ["horizon 20"]
    burst = SaturatingBurst(1.0, 0.1, 2.0, 0.5, 0.1, 0.5, 10.0)
    assert "r Lipschitz: a constant, ramped step, sine, piecewise-linear input or triangle wave" in (
        AS_STATED.violated_hypotheses(scenario(op, burst)))
    below = SaturatedPlay(0.5, -1.0, 2.0)
    assert AS_STATED.violated_hypotheses(scenario(below, Constant(1.0))) == ["curves with values in [0, c]"]
    # above the curves: fine as stated (that is the refutation), outside the repaired hypotheses
    assert AS_STATED.violated_hypotheses(scenario(op, Constant(3.0))) == []
    assert REPAIRED.violated_hypotheses(scenario(op, Constant(3.0))) == [REPAIRED_HYPOTHESIS]


@SETTINGS
@given(AS_STATED.cases())
def test_bounded_setting_ranges(sc):
    op, r = sc.build()
    lo, hi = op.output_range
    assert lo >= 0.0 and hi <= BS.CURVE_TOP[1]
    assert BS.R_MIN - 1e-12 <= r.bounds[0] and r.bounds[1] <= BS.R_TOP_MAX + 1e-12
    assert BS.K_RANGE[0] <= sc.K <= BS.K_RANGE[1] and BS.U0_RANGE[0] <= sc.initial.u0 <= BS.U0_RANGE[1]
    assert sc.t_end == BS.T_END


@SETTINGS
@given(REPAIRED.cases())
def test_repaired_inputs_within_the_curves_reach(sc):
    op, r = sc.build()
    if degenerate(op):
        return
    lo, hi = r.bounds
    assert max(BS.R_MIN, op.left.range.inf) <= lo + 1e-12 and hi <= op.right.range.sup + 1e-12
    if isinstance(op.left, TanhCurve):  # bounds never attained: strictly inside
        assert op.left.range.inf < lo and hi < op.right.range.sup


def test_edge_constants_are_the_smallest_allowed():
    R_inf, H = setting.edge_constants(Sine(1.0, 0.5, 1.0), 1.2)
    assert R_inf == 1.5 and H == math.nextafter(1.5, math.inf)
    assert setting.edge_constants(Constant(0.5), 2.0) == (0.5, 2.0)
    assert setting.hypotheses_hold_along(np.array([0.0, 1.0]), 1.0)
    assert not setting.hypotheses_hold_along(np.array([-1e-9, 1.0]), 1.0)


def test_a_run_outside_the_premise_is_undecided():
    op = GeneralizedPlay(PiecewiseLinear([0.0, 1.0], [-1.0, 1.0]), PiecewiseLinear([0.0, 1.0], [-1.0, 1.0]))
    run = setting.run_setting(scenario(op, Constant(0.5), t_end=1.0), "reference")
    assert np.allclose(run.e, 0.5 - run.w)
    with pytest.raises(Undecided, match="0 <= H"):
        run.require_hypotheses()
