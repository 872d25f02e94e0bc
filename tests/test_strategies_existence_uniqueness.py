"""The existence-uniqueness claims' cases satisfy their stated hypotheses; the strategies draw what they say.

kpverify/claims/existence_uniqueness/: ``cases()`` against ``violated_hypotheses``, hand-made
Cauchy problems that break one hypothesis each, and the ranges of ``strategies`` and ``steps``.
"""

from __future__ import annotations

import math

import numpy as np
from hypothesis import HealthCheck, given, settings

from kpverify.claims import existence_uniqueness as EU
from kpverify.claims.existence_uniqueness import strategies as ESt
from kpverify.claims.existence_uniqueness.steps import T_MAX, horizon, signal_time_scale
from kpverify.operators import MSMAModel, Play
from kpverify.scenario import Scenario
from kpverify.signals import Constant, SaturatingBurst, Sine, Step

SETTINGS = settings(max_examples=25, deadline=None, database=None, derandomize=True,
                    suppress_health_check=list(HealthCheck))
AS_STATED, NUMERICAL = EU.CLAIMS


def problem(op, r, K=1.0, u0=0.0, w0=None, t_end=None):
    t_end = horizon(K, op.lipschitz, signal_time_scale(r)) if t_end is None else t_end
    if w0 is None:
        w0 = op.initial_state(u0)
    return Scenario.make(op, r, K=K, u0=u0, w0=w0, t_end=t_end)


def test_a_good_hand_made_problem_violates_nothing():
    assert AS_STATED.violated_hypotheses(problem(Play(0.5), Sine(0.0, 1.0, 2.0), w0=-0.5)) == []
    assert NUMERICAL.violated_hypotheses(problem(MSMAModel(), Constant(2.0), u0=1.0)) == []


def test_violations_are_reported():
    op = Play(0.5)
    assert AS_STATED.violated_hypotheses(problem(op, Constant(0.5), K=1e4)) == ["K in [0.01, 1000]"]
    assert AS_STATED.violated_hypotheses(problem(op, Constant(5.0))) == ["r with values in [-3, 3]"]
    assert AS_STATED.violated_hypotheses(problem(op, Constant(0.5), u0=7.0)) == ["u0 in [-6, 6]"]
    assert AS_STATED.violated_hypotheses(problem(op, Constant(0.5), w0=3.0)) == ["w0 admissible at u0"]
    assert AS_STATED.violated_hypotheses(problem(op, Constant(0.5), t_end=5.0)) == [
        "the horizon min(T_MAX, DYN/(K L), N_MAX tau_r/RESOLVE)"]
    late = Step(1.0, 1.0, rise=0.5)
    assert AS_STATED.violated_hypotheses(problem(op, late)) == [
        "a step ramped (rise > 0) and starting to rise by t = 0.25"]
    burst = SaturatingBurst(1.0, 0.1, 2.0, 0.5, 0.1, 0.5, 10.0)
    assert AS_STATED.violated_hypotheses(problem(op, burst)) == [
        "r a constant, ramped step, sine, piecewise-linear input or triangle wave"]
    # the numerical section's claim: its models, unipolar inputs
    assert NUMERICAL.violated_hypotheses(problem(op, Constant(0.5))) == [
        "one of the numerical section's models (MSMA-like, PI, KP)"]
    assert NUMERICAL.violated_hypotheses(problem(MSMAModel(), Constant(-1.0), u0=1.0)) == [
        "r with values in [0, 3]"]
    assert AS_STATED.violated_hypotheses(problem(MSMAModel(), Constant(1.0), u0=1.0)) == ["H a generalized play"]


@SETTINGS
@given(AS_STATED.cases())
def test_cauchy_problems_ranges_and_horizon(sc):
    op, r = sc.build()
    lo, hi = r.bounds
    assert ESt.R_RANGE[0] <= lo <= hi <= ESt.R_RANGE[1]
    assert ESt.K_RANGE[0] <= sc.K <= ESt.K_RANGE[1] and ESt.U0_RANGE[0] <= sc.initial.u0 <= ESt.U0_RANGE[1]
    assert 0 < sc.t_end <= T_MAX and sc.t_end == horizon(sc.K, op.lipschitz, signal_time_scale(r))
    assert math.isfinite(op.lipschitz) and math.isfinite(r.lipschitz)
    if r.period is not None and not isinstance(r, Sine):  # triangle waves: the claim's shorter periods
        assert ESt.PERIOD_RANGE[0] * (1 - 1e-12) <= r.period <= ESt.PERIOD_RANGE[1] * (1 + 1e-12)


@SETTINGS
@given(NUMERICAL.cases())
def test_numerical_problems_are_unipolar(sc):
    op, r = sc.build()
    assert ESt.R_RANGE_NUMERICAL[0] <= r.bounds[0] and r.bounds[1] <= ESt.R_RANGE_NUMERICAL[1]
    assert ESt.U0_RANGE_NUMERICAL[0] <= sc.initial.u0 <= ESt.U0_RANGE_NUMERICAL[1]
    assert np.asarray(sc.initial.w0).shape == (len(op.elements),)


@SETTINGS
@given(ESt.as_stated_ops())
def test_as_stated_ops_have_lipschitz_ordered_curves(op):
    assert op.is_generalized_play and math.isfinite(op.lipschitz)
    x = np.linspace(-8.0, 8.0, 161)
    assert np.all(op.right(x) <= op.left(x) + 1e-12)
