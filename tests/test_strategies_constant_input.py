"""The constant-input package's strategies draw what its hypotheses state ("Theorem 3.4", arXiv:2603.03891)."""

from __future__ import annotations

import math

import pytest
from hypothesis import HealthCheck, given, settings

from kpverify.claims import constant_input
from kpverify.claims.constant_input import strategies as CS
from kpverify.curves import TanhCurve
from kpverify.dynamics import constant_input_limit, u1_u2
from kpverify.operators import GeneralizedPlay, MSMAModel, Play
from kpverify.scenario import Scenario
from kpverify.signals import Constant, Sine

CLAIMS = {c.key: c for c in constant_input.CLAIMS}
FAST = settings(max_examples=25, deadline=None, database=None, suppress_health_check=list(HealthCheck))


def case(op, r, u0, w0, K=10.0, t_end=2.0, second=None):
    return Scenario.make(op, r, K=K, u0=u0, w0=w0, t_end=t_end, second=second)


# --- hand-made cases that break one hypothesis each ------------------------------------------------
def test_violated_hypotheses_reports_each_broken_hypothesis():
    claim = CLAIMS["constant-input-limit.as-stated"]
    assert claim.violated_hypotheses(case(Play(1.0), Constant(0.5), 0.0, 0.9)) == []
    assert any("K in [0.1, 100]" in v for v in claim.violated_hypotheses(case(Play(1.0), Constant(0.5), 0.0, 0.9,
                                                                               K=1e3)))
    assert any("admissible" in v for v in claim.violated_hypotheses(case(Play(1.0), Constant(0.5), 0.0, 2.0)))
    assert claim.violated_hypotheses(case(Play(1.0), Constant(-0.5), 0.0, 0.9)) == ["r = R constant with R > 0"]
    assert claim.violated_hypotheses(case(Play(1.0), Sine(0.5, 0.1, 1.0), 0.0, 0.9)) == ["r = R constant with R > 0"]
    assert any("horizon" in v for v in claim.violated_hypotheses(case(Play(1.0), Constant(0.5), 0.0, 0.9, t_end=5.0)))
    assert any("numerical-section model" in v
               for v in CLAIMS["constant-input-limit.numerical-section"].violated_hypotheses(
                   case(Play(1.0), Constant(0.5), 0.0, 0.9)))
    assert any("generalized play" in v for v in claim.violated_hypotheses(case(MSMAModel(), Constant(2.0), 0.0, None)))


def test_violated_hypotheses_of_the_repairs():
    num = CLAIMS["constant-input-limit-numerical.repaired"]
    assert num.violated_hypotheses(case(MSMAModel(), Constant(2.0), 0.0, None)) == []
    assert num.violated_hypotheses(case(MSMAModel(), Constant(3.0), 0.0, None)) == ["inf Gamma_l < R < sup Gamma_r"]
    bad_state = [e.admissible_interval(0.0)[1] + 1.0 for e in MSMAModel().elements]
    assert any("admissible" in v for v in num.violated_hypotheses(case(MSMAModel(), Constant(2.0), 0.0, bad_state)))
    stab = CLAIMS["constant-input-stability.as-stated"]
    assert stab.violated_hypotheses(case(Play(1.0), Constant(0.5), 0.0, 0.5)) == ["a second initial state"]
    assert any("(u0', w0')" in v for v in stab.violated_hypotheses(
        case(Play(1.0), Constant(0.5), 0.0, 0.5, second=(0.0, 3.0))))
    rep = CLAIMS["constant-input-stability.repaired"]
    assert rep.violated_hypotheses(case(Play(1.0), Constant(0.5), 0.0, 0.9, second=(0.3, 0.7))) == []
    assert rep.violated_hypotheses(case(Play(1.0), Constant(0.5), 0.0, 0.5, second=(0.0, 0.6))) == [
        "w0 != R with R attained by the curve in the direction of motion"]
    assert rep.violated_hypotheses(case(Play(1.0), Constant(0.5), 0.0, 0.9, second=(0.0, 0.2))) == [
        "w0' - R of the sign of w0 - R"]


# --- what the strategies claim to draw -----------------------------------------------------------
@FAST
@given(CS.plateau_plays())
def test_plateau_plays_have_interval_level_sets_at_the_plateau(op):
    c = float(op.left.y[1])
    assert c > 0 and op.left.y[2] == c  # flat on [a, b] at c
    a, b, s = float(op.left.x[1]), float(op.left.x[2]), float(op.right.x[1] - op.left.x[1])
    u1, u2 = u1_u2(op, c)
    assert u1 == pytest.approx(b, abs=1e-12) and u2 == pytest.approx(a + s, abs=1e-12)
    assert (u1 > u2) == (s < b - a) or u1 == pytest.approx(u2, abs=1e-12)


@FAST
@given(CS.constant_input_cases())
def test_constant_input_cases_are_constant_positive_levels_within_the_horizon(c):
    op, r = c.build()
    assert isinstance(r, Constant) and r.value > 0 and math.isfinite(r.value)
    assert CS.K_MIN <= c.K <= CS.K_MAX and 0 < c.t_end <= CS.T_END
    if op.is_piecewise_linear:
        assert c.t_end == CS.T_END


@FAST
@given(CS.perturbed_cases(near_rest_only=True))
def test_near_rest_perturbations_stay_on_the_same_side_of_R(c):
    op, r = c.build()
    w = float(op.output(op.initial_state(c.initial.u0, c.initial.w0), c.initial.u0))
    w2 = float(op.output(op.initial_state(c.second.u0, c.second.w0), c.second.u0))
    assert (w - r.value) * (w2 - r.value) > 0
    assert abs(c.second.u0 - c.initial.u0) <= CS.U0_SHIFT + 1000.0 * CS.GAP_FRACTION * abs(w - r.value)


@FAST
@given(CS.perturbed_cases())
def test_small_perturbations_move_w0_by_delta(c):
    op, r = c.build()
    w = float(op.output(op.initial_state(c.initial.u0, c.initial.w0), c.initial.u0))
    delta = CS.PERTURBATION * max(1.0, abs(w))
    assert abs(float(c.second.w0) - w) == pytest.approx(delta, rel=1e-6)
    assert abs(c.second.u0 - c.initial.u0) <= 1000.0 * delta


def test_horizon_is_shortened_only_for_smooth_curves():
    tanh = GeneralizedPlay(TanhCurve(0, 3, -1, 1), TanhCurve(0, 3, 1, 1))
    lim = constant_input_limit(tanh, 1.5, 0.0, 0.2)
    assert CS.horizon(tanh, 100.0, [lim]) == pytest.approx(5.0 / (100.0 * lim.slope))
    assert CS.horizon(Play(1.0), 100.0, [constant_input_limit(Play(1.0), 0.5, 0.0, 0.9)]) == CS.T_END
