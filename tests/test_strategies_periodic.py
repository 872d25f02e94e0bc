"""The periodic-input theorem's strategies draw what its hypotheses texts state (kpverify.claims.periodic)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from kpverify import dynamics as D
from kpverify.dynamics import frozen
from kpverify.claims.periodic import CLAIMS
from kpverify.claims.periodic import strategies as PS
from kpverify.curves import PiecewiseLinear, TanhCurve
from kpverify.operators import GeneralizedPlay, MSMAModel, Play, PrandtlIshlinskii, SaturatedPlay
from kpverify.scenario import Scenario
from kpverify.signals import Constant, PiecewiseLinearSignal, Sine

FAST = dict(deadline=None, database=None, suppress_health_check=list(HealthCheck))
BY_KEY = {c.key: c for c in CLAIMS}
#: claims whose cases run Poincare iterations while drawing (candidate states): fewer examples
CANDIDATE_CLAIMS = {"periodic-uniqueness.as-stated", "periodic-uniqueness.repaired",
                    "periodic-uniqueness-single-valued.repaired", "periodic-stability.as-stated",
                    "periodic-stability.repaired", "periodic-lyapunov-stability.as-stated",
                    "periodic-lyapunov-stability.repaired"}


@pytest.mark.parametrize("key", sorted(BY_KEY))
def test_drawn_cases_satisfy_the_stated_hypotheses(key):
    claim = BY_KEY[key]

    @settings(max_examples=20 if key in CANDIDATE_CLAIMS else 30, **FAST)
    @given(claim.cases())
    def check(case):
        assert claim.violated_hypotheses(case) == []

    check()


def sc(op, r, K, x, t_end=1.0, second=None):
    return Scenario.make(op, r, K=K, u0=x[0], w0=x[1], t_end=t_end, second=second)


SIN = Sine(0.0, 0.3, 1.0, 0.0)


def test_violated_hypotheses_reports_what_a_case_breaks():
    contraction = BY_KEY["periodic-contraction.as-stated"]
    good = sc(Play(1.0), SIN, 1.0, (0.0, 0.5), second=(0.1, 0.0))
    assert contraction.violated_hypotheses(good) == []
    # not periodic, out of range, inadmissible, no second state, not a play
    assert any("periodic" in m for m in contraction.violated_hypotheses(
        sc(Play(1.0), Constant(0.1), 1.0, (0.0, 0.5), second=(0.1, 0.0))))
    assert any("outside [-4, 4]" in m for m in contraction.violated_hypotheses(
        sc(Play(1.0), Sine(0.0, 5.0, 1.0), 1.0, (0.0, 0.5), second=(0.1, 0.0))))
    assert any("period" in m for m in contraction.violated_hypotheses(
        sc(Play(1.0), Sine(0.0, 0.3, 100.0), 1.0, (0.0, 0.5), second=(0.1, 0.0))))
    assert any("K = 1000" in m for m in contraction.violated_hypotheses(
        sc(Play(1.0), SIN, 1000.0, (0.0, 0.5), second=(0.1, 0.0))))
    assert any("initial u0" in m for m in contraction.violated_hypotheses(
        sc(Play(1.0), SIN, 1.0, (7.0, 6.5), second=(7.1, 6.5))))
    assert any("not admissible" in m for m in contraction.violated_hypotheses(
        sc(Play(1.0), SIN, 1.0, (0.0, 3.0), second=(0.1, 0.0))))
    assert any("two initial states" in m for m in contraction.violated_hypotheses(sc(Play(1.0), SIN, 1.0, (0.0, 0.5))))
    assert any("generalized play" in m for m in contraction.violated_hypotheses(
        sc(MSMAModel(), SIN, 1.0, (0.0, None), second=(0.1, None))))
    # the second state: far from the first and outside the range
    assert any("second u0" in m for m in contraction.violated_hypotheses(
        sc(Play(1.0), SIN, 1.0, (5.9, 5.0), second=(7.0, 6.5))))


def test_violated_hypotheses_of_the_repaired_and_restricted_variants():
    sat = SaturatedPlay(0.5, 0.0, 1.0)  # outputs in [0, 1]
    beyond = sc(sat, Sine(2.0, 0.5, 1.0), 1.0, (0.0, 0.0))
    assert BY_KEY["periodic-existence.as-stated"].violated_hypotheses(beyond) == []
    assert any("repaired boundedness" in m for m in BY_KEY["periodic-existence.repaired"].violated_hypotheses(beyond))
    # memory where gamma_l = gamma_r is required; a flat piece where strict increase is
    assert any("gamma_l = gamma_r" in m for m in BY_KEY["periodic-contraction.repaired"].violated_hypotheses(
        sc(Play(1.0), SIN, 1.0, (0.0, 0.5), second=(0.1, 0.0))))
    flat = PiecewiseLinear([0.0, 1.0], [0.0, 1.0], extrapolation="constant")
    one = GeneralizedPlay(flat, flat)
    pair = sc(one, SIN, 1.0, (0.5, 0.5), second=(0.2, 0.2))
    assert BY_KEY["periodic-contraction.repaired"].violated_hypotheses(pair) == []
    assert any("strictly increasing" in m
               for m in BY_KEY["periodic-uniqueness-single-valued.repaired"].violated_hypotheses(pair))
    # ordering of the memories
    ordered = BY_KEY["periodic-ordered-contraction.repaired"]
    assert ordered.violated_hypotheses(sc(Play(1.0), SIN, 1.0, (0.5, 0.5), second=(0.0, -0.5))) == []
    assert any("not ordered" in m for m in ordered.violated_hypotheses(
        sc(Play(1.0), SIN, 1.0, (0.5, -0.4), second=(0.0, 0.5))))
    assert any("u1(0)" in m for m in ordered.violated_hypotheses(
        sc(Play(1.0), SIN, 1.0, (0.0, -0.5), second=(0.5, 0.5))))
    # the numerical section: vector memory, u0 in [-3, 12]
    ns = BY_KEY["periodic-existence.numerical-section"]
    assert ns.violated_hypotheses(sc(MSMAModel(), Sine(1.0, 0.5, 1.0), 1.0, (0.0, None))) == []
    assert any("vector-memory" in m for m in ns.violated_hypotheses(sc(sat, Sine(0.5, 0.2, 1.0), 1.0, (0.0, 0.0))))
    assert any("outside [-3, 12]" in m for m in ns.violated_hypotheses(
        sc(MSMAModel(), Sine(1.0, 0.5, 1.0), 1.0, (-5.0, None))))


def test_the_asymptotic_variant_admits_the_state_after_a_peak():
    claim = BY_KEY["periodic-all-solutions.repaired"]
    op = GeneralizedPlay(PiecewiseLinear.linear(20.0, 20.0 * 8.0), PiecewiseLinear.linear(20.0, -20.0 * 8.0))
    r = Sine(0.0, 1.0, 2 * math.pi)
    peak = PS.after_a_peak(op, r)
    assert peak[0] > 6.0 and peak[1] == 1.0
    assert claim.violated_hypotheses(sc(op, r, 2.0, peak)) == []
    assert any("after a positive peak" in m for m in claim.violated_hypotheses(sc(op, r, 2.0, (peak[0], 0.5))))


# --- the public strategies ------------------------------------------------------------------------
@settings(max_examples=40, **FAST)
@given(PS.periodic_signals(*PS.R_RANGE))
def test_periodic_signals_have_a_period_in_range_and_values_in_range(r):
    assert PS.T_LO * (1 - 1e-9) <= r.period <= PS.T_HI * (1 + 1e-9)
    lo, hi = r.bounds
    assert PS.R_RANGE[0] - 1e-9 <= lo <= hi <= PS.R_RANGE[1] + 1e-9
    t = np.linspace(0.0, r.period, 7)
    assert np.allclose(r(t), r(t + r.period), atol=1e-9)


@settings(max_examples=30, **FAST)
@given(PS.single_valued_plays(strict=True))
def test_strict_single_valued_plays_are_strictly_increasing_functions(op):
    assert op.left.to_dict() == op.right.to_dict()
    g = op.left
    if isinstance(g, PiecewiseLinear):
        assert min(list(g.slopes) + [g.left_slope, g.right_slope]) >= PS.STRICT_SLOPES[0] * (1 - 1e-9)
    else:
        assert isinstance(g, TanhCurve)


@settings(max_examples=30, **FAST)
@given(st.data())
def test_ordered_states_are_ordered_and_admissible(data):
    op = data.draw(st.sampled_from([Play(1.0), SaturatedPlay(0.5, 0.0, 1.0), MSMAModel(),
                                    PrandtlIshlinskii([0.5, 1.0], [0.5, 0.5])]))
    (u1, s1), (u2, s2) = data.draw(PS.ordered_states(op))
    assert u1 >= u2 and np.all(np.atleast_1d(s1) >= np.atleast_1d(s2))
    for u, s in ((u1, s1), (u2, s2)):
        if op.scalar_memory:
            lo, hi = op.admissible_interval(u)
            assert lo - 1e-12 <= s <= hi + 1e-12
        else:
            for e, si in zip(op.elements, s):
                lo, hi = e.admissible_interval(u)
                assert lo - 1e-12 <= si <= hi + 1e-12


@settings(max_examples=30, **FAST)
@given(st.data())
def test_perturbed_states_are_admissible_and_near_or_in_range(data):
    op = Play(1.0)
    x_p = data.draw(PS.admissible_point(op))
    u, w = data.draw(PS.perturbed_state(op, x_p))
    lo, hi = op.admissible_interval(u)
    assert lo <= w <= hi
    assert abs(u - x_p[0]) <= 10.0 ** PS.DELTA_EXP[1] or PS.U0_RANGE[0] <= u <= PS.U0_RANGE[1]


@settings(max_examples=25, **FAST)
@given(PS.wide_band_setting(*PS.RHO_PLAYS))
def test_wide_band_settings(setting):
    op, r, K = setting
    s = op.left.left_slope
    a = float(op.left(0.0)) / s
    T = r.period
    A = 0.5 * (r.bounds[1] - r.bounds[0])
    assert PS.WIDE_SLOPES[0] * (1 - 1e-9) <= s <= PS.WIDE_SLOPES[1] * (1 + 1e-9) and PS.WIDE_K[0] <= K <= PS.WIDE_K[1]
    assert PS.WIDE_T[0] - 1e-9 <= T <= PS.WIDE_T[1] + 1e-9
    assert PS.RHO_PLAYS[0] - 1e-6 <= a / (K * T * A) <= PS.RHO_PLAYS[1] + 1e-6
    assert float(op.right(0.0)) == pytest.approx(-s * a)


@settings(max_examples=20, **FAST)
@given(st.data())
def test_repaired_signals_lie_inside_the_curves_reach(data):
    op = data.draw(PS.play_operators())
    r = data.draw(PS.repaired_signals(op))
    if r is not None:
        assert frozen.invariant_box(op, r, 0.0) is not None


@settings(max_examples=10, **FAST)
@given(PS.not_none(PS.edge_escapes()))
def test_edge_escapes_start_on_a_frozen_orbit_and_step_outward(case):
    op, r = case.build()
    lo, hi, m = frozen.frozen_range(op, r, case.K, PS.FROZEN_U_LIMITS)
    u_p, w_p = case.initial.u0, case.initial.w0
    assert w_p == m and u_p in (lo, hi)
    delta = case.second.u0 - u_p
    assert 10.0 ** PS.EDGE_DELTA_EXP[0] * (1 - 1e-9) <= abs(delta) <= 10.0 ** PS.EDGE_DELTA_EXP[1] * (1 + 1e-9)
    assert (delta > 0) == (u_p == hi)


def test_frozen_candidates_are_periodic():
    r = PiecewiseLinearSignal([0.0, 0.5, 1.0], [-1.0, 1.0, -1.0], period=1.0)

    @settings(max_examples=10, **FAST)
    @given(PS.frozen_candidate(Play(1.0), r, 2.0))
    def check(x):
        assert x is not None and D.verify_periodic(Play(1.0), r, 2.0, x).periodic

    check()
