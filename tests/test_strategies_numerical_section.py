"""The numerical-section strategies draw what the claims' hypotheses state (Figs. 3-5, arXiv:2603.03891)."""

from __future__ import annotations

import math

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from kpverify.cases import ProblemPair
from kpverify.claims import numerical_section
from kpverify.claims.numerical_section import models as M
from kpverify.claims.numerical_section import strategies as NS
from kpverify.dynamics.passages import ascending_passage, fig3_horizon
from kpverify.operators import MSMAModel
from kpverify.scenario import Scenario
from kpverify.signals import Constant, SaturatingBurst, Step

CLAIMS = {c.key: c for c in numerical_section.CLAIMS}
FAST = settings(max_examples=30, deadline=None, database=None, suppress_health_check=list(HealthCheck))
OP = MSMAModel()


def fig3_pair(R=2.0, K1=10.0, K2=50.0, u0=0.0, w0=None, initial=0.0):
    p = ascending_passage(OP, R, K1, u0, w0)
    t1, t2 = (fig3_horizon(p, K1), fig3_horizon(p, K2, K1)) if p is not None else (1.0, 1.0)
    r = Step(R, 0.1, initial=initial)
    return ProblemPair(Scenario.make(OP, r, K=K1, u0=u0, w0=w0, t_end=t1),
                       Scenario.make(OP, r, K=K2, u0=u0, w0=w0, t_end=t2))


def fig5(hz, K, partner=None):
    first = NS.fig5_scenario(OP, NS.fig5_signal(1.1, 1.0, hz), K)
    if partner is None:
        return first
    return ProblemPair(first, NS.fig5_scenario(OP, NS.fig5_signal(1.1, 1.0, partner[0]), partner[1]))


# --- the package's strategies -----------------------------------------------------------------------
@FAST
@given(op=M.msma_family())
def test_msma_family_draws_three_elements_in_the_ranges_with_h0_zero(op):
    assert M.in_msma_family(op)
    assert op.output(op.initial_state(0.0, None), 0.0) == 0.0  # lowers >= 0: H(0) = Gamma_r(0) = 0
    lo, hi = M.attainable_range(op)
    assert lo == pytest.approx(0.0, abs=1e-12) and hi == pytest.approx(3.0)


@FAST
@given(data=st.data())
def test_step_levels_are_attained_by_both_curves(data):
    op = data.draw(M.msma_family())
    R = data.draw(NS.step_levels(op))
    lo, hi = M.attainable_range(op)
    assert 0.0 < R <= hi and lo < R
    left, right = op.boundary_curves()
    assert math.isfinite(right.level_set(R)[0]) and math.isfinite(left.level_set(R)[0])


@FAST
@given(case=NS.fig3_cases().filter(lambda c: c is not None))
def test_fig3_pairs_share_the_step_and_order_the_gains(case):
    assert isinstance(case, ProblemPair)
    a, b = case.first, case.partner
    assert a.operator == b.operator and a.signal == b.signal and a.initial == b.initial
    assert 1.0 <= a.K < b.K <= 200.0 and a.t_end > b.t_end  # the faster gain needs the shorter horizon


@FAST
@given(case=NS.fig4_cases().filter(lambda c: c is not None))
def test_fig4_inputs_converge_to_an_attained_level(case):
    op, r = case.build()
    lo, hi = M.attainable_range(op)
    assert max(lo, 0.0) < r.limit <= hi and 1.0 <= case.K <= 100.0


@FAST
@given(pair=NS.fig5_frequency_pairs())
def test_fig5_frequency_pairs_order_the_grid_frequencies_at_one_gain(pair):
    (_, r1), (_, r2) = pair.first.build(), pair.partner.build()
    assert pair.first.K == pair.partner.K and r1.omega < r2.omega
    for r in (r1, r2):
        assert min(abs(r.omega / (2 * math.pi) - f) for f in NS.FIG5_HZ) < 1e-12
    assert pair.first.t_end == pytest.approx(NS.FIG5_MAX_PERIODS * r1.period)


@FAST
@given(pair=NS.fig5_gain_pairs())
def test_fig5_gain_pairs_order_the_gains_at_one_input(pair):
    assert pair.first.signal == pair.partner.signal and pair.first.K < pair.partner.K
    assert {pair.first.K, pair.partner.K} <= set(NS.FIG5_GAINS)


# --- hand-made cases that break a hypothesis --------------------------------------------------------
def test_violated_hypotheses_reports_each_broken_hypothesis():
    fig3 = CLAIMS["fig3-exponential-convergence.numerical-section"]
    assert fig3.violated_hypotheses(fig3_pair()) == []
    inner = fig3.violated_hypotheses(fig3_pair(2.4, u0=6.0, w0=[1.25, 2.5, 1.875], initial=2.0))
    assert any("Step" in v for v in inner)  # a step from r = 2 (and a state at u0 = 6)
    assert any("gains" in v for v in fig3.violated_hypotheses(fig3_pair(K1=50.0, K2=10.0)))
    assert any("R in (0, sup]" in v for v in fig3.violated_hypotheses(fig3_pair(R=3.0 + 1e-9)))
    assert fig3.violated_hypotheses(fig3_pair().first) != []  # a single problem
    fig4 = CLAIMS["fig4-error-converges-to-zero.numerical-section"]
    paper = Scenario.make(OP, SaturatingBurst.paper_fig4(), K=10.0, u0=0.0, t_end=1.0)
    assert fig4.violated_hypotheses(paper) == []
    assert any("Fig. 4 burst" in v
               for v in fig4.violated_hypotheses(Scenario.make(OP, Constant(2.0), K=10.0, u0=0.0, t_end=1.0)))
    high = SaturatingBurst(3.5, 0.1, 4.0, 0.2, 0.1, 0.3, 100.0)
    assert any("R_inf" in v for v in fig4.violated_hypotheses(Scenario.make(OP, high, K=10.0, u0=0.0, t_end=1.0)))
    bad_state = [e.admissible_interval(1.0)[1] + 0.5 for e in OP.elements]
    assert any("admissible" in v for v in fig4.violated_hypotheses(
        Scenario.make(OP, SaturatingBurst.paper_fig4(), K=10.0, u0=1.0, w0=bad_state, t_end=1.0)))
    late = Step(2.0, 0.5, rise=0.5, initial=1.0)
    assert any("horizon" in v for v in fig4.violated_hypotheses(Scenario.make(OP, late, K=10.0, u0=0.0, t_end=1.5)))
    below = CLAIMS["fig5-below-amplitude.numerical-section"]
    assert below.violated_hypotheses(fig5(1.0, 10.0)) == []
    assert any("K on the grid" in v for v in below.violated_hypotheses(fig5(1.0, 11.0)))
    assert any("f on the grid" in v for v in below.violated_hypotheses(fig5(1.25, 10.0)))
    gain = CLAIMS["fig5-monotone-in-gain.numerical-section"]
    assert gain.violated_hypotheses(fig5(5.0, 10.0, partner=(5.0, 50.0))) == []
    assert any("K1 < K2" in v for v in gain.violated_hypotheses(fig5(5.0, 50.0, partner=(5.0, 10.0))))
    freq = CLAIMS["fig5-monotone-in-frequency.numerical-section"]
    assert freq.violated_hypotheses(fig5(1.0, 10.0, partner=(5.0, 10.0))) == []
    assert any("f1 < f2" in v for v in freq.violated_hypotheses(fig5(1.0, 10.0, partner=(5.0, 50.0))))
    assert freq.violated_hypotheses(fig5(1.0, 10.0)) == ["two problems (a ProblemPair)"]
