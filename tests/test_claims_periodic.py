"""Unit tests of the periodic-input theorem's claims on hand-made cases whose answer is known."""

from __future__ import annotations

import math

import numpy as np
import pytest

from kpverify import dynamics as D
from kpverify.claims import CLAIMS
from kpverify.claims.base import Undecided, measure
from kpverify.claims.periodic import CLAIMS as PERIODIC_CLAIMS
from kpverify.claims.periodic import horizons
from kpverify.claims.periodic.horizons import iterate
from kpverify.claims.periodic.measurement import largest_increase
from kpverify.curves import PiecewiseLinear, TanhCurve
from kpverify.dynamics.frozen import frozen_range
from kpverify.operators import GeneralizedPlay, MSMAModel, Play, SaturatedPlay
from kpverify.scenario import Scenario
from kpverify.signals import PiecewiseLinearSignal, Sine

SIN = Sine(0.0, 0.3, 1.0, 0.0)  # r = 0.3 sin t, T = 2 pi, mean 0
TWO_PI = 2 * math.pi


def linear_H(slope=2.0):
    g = PiecewiseLinear.linear(slope, 0.0)
    return GeneralizedPlay(g, g)


def wide_band_play(s=20.0, a=1.0):
    return GeneralizedPlay(PiecewiseLinear.linear(s, s * a), PiecewiseLinear.linear(s, -s * a))


TRIANGLE = PiecewiseLinearSignal([0.0, 0.5, 1.0], [-1.0, 1.0, -1.0], period=1.0)


# --- helpers ------------------------------------------------------------------------------------
def test_largest_increase():
    t = np.arange(6.0)
    inc, tv = largest_increase(t, np.array([2.0, 1.0, 1.5, -3.0, 0.5, 0.0]))
    # |d| = 2, 1, 1.5, 3, 0.5, 0: running min 2, 1, 1, 1, 0.5, 0 -> increase 2 at t = 3
    assert inc == pytest.approx(2.0) and tv == 3.0
    assert largest_increase(t, np.array([3.0, 2.0, 2.0, 1.0, 0.0, 0.0]))[0] == 0.0


def test_state_at_is_exact_for_vector_memory():
    op = MSMAModel()
    r = Sine(1.1, 1.0, TWO_PI, -math.pi / 2)
    run = D.advance(op, r, 10.0, (1.0, None), 2.0)
    u_half, s_half = run.state_at(1.0)
    direct = D.advance(op, r, 10.0, (1.0, None), 1.0)
    assert u_half == pytest.approx(direct.x_end[0], abs=1e-9)
    assert np.allclose(s_half, direct.x_end[1], atol=1e-9)


def test_iteration_converges_for_a_linear_H():
    it = iterate(linear_H(), Sine(0.5, 1.0, 2.0), 5.0, (3.0, 6.0))
    assert it.kind == "periodic"
    v = D.verify_periodic(linear_H(), Sine(0.5, 1.0, 2.0), 5.0, it.state)
    assert v.periodic


def test_frozen_orbits_of_the_play_are_periodic():
    for u0 in (-1.0, -0.3, 0.4):
        v = D.verify_periodic(Play(1.0), SIN, 1.0, (u0, 0.0))
        assert v.periodic and v.residual <= v.tol
    v = D.verify_periodic(Play(1.0), SIN, 1.0, (0.0, 0.5))
    assert not v.periodic


def test_the_wide_band_play_has_an_exact_3T_periodic_solution():
    op = wide_band_play()
    it = iterate(op, TRIANGLE, 2.0, (1.05, 1.0), n_max=20, t_horizon=20.0)
    assert it.kind == "subharmonic" and it.order == 3
    v = D.verify_periodic(op, TRIANGLE, 2.0, it.state, 3)
    assert v.periodic and v.step > 1.0


# --- claims on hand-made cases -----------------------------------------------------------------
def sc(op, r, K, x, t_end, second=None):
    return Scenario.make(op, r, K=K, u0=x[0], w0=x[1], t_end=t_end, second=second)


def test_existence_refuted_by_drift():
    op = SaturatedPlay(0.5, 0.0, 1.0)
    r = Sine(2.0, 0.5, 1.0)
    ev = measure(CLAIMS["periodic-existence.as-stated"], sc(op, r, 1.0, (0.0, 0.0), TWO_PI))
    assert ev.violated and ev.lhs == pytest.approx(TWO_PI * 1.0, rel=1e-9)


def test_existence_holds_for_the_play_continuum_and_undecided_for_a_slow_transient():
    claim = CLAIMS["periodic-existence.as-stated"]
    ev = measure(claim, sc(Play(1.0), SIN, 1.0, (0.0, 0.0), TWO_PI))
    assert ev.decided and not ev.violated
    ev = measure(claim, sc(Play(1.0), SIN, 1.0, (0.0, 0.5), TWO_PI))
    assert not ev.decided


def test_uniqueness_refuted_by_the_play_continuum():
    case = sc(Play(1.0), SIN, 1.0, (-0.5, 0.0), TWO_PI, second=(0.2, 0.0))
    ev = measure(CLAIMS["periodic-uniqueness.as-stated"], case)
    assert ev.violated and ev.lhs == pytest.approx(0.7)
    ev_ind = measure(CLAIMS["periodic-uniqueness.as-stated"], case, "independent")
    assert ev_ind.violated
    # the weakened conclusion holds there: the periodic output is w = 0 for both
    ev = measure(CLAIMS["periodic-uniqueness.repaired"], case)
    assert ev.decided and not ev.violated and ev.lhs <= 1e-12
    # a candidate that is not periodic leaves the case undecided
    not_periodic = sc(Play(1.0), SIN, 1.0, (0.0, 0.5), TWO_PI, second=(0.2, 0.0))
    ev = measure(CLAIMS["periodic-uniqueness.as-stated"], not_periodic)
    assert not ev.decided


def test_uniqueness_holds_for_a_linear_H():
    op, r, K = linear_H(), Sine(0.5, 1.0, 2.0), 5.0
    xa = iterate(op, r, K, (3.0, 6.0)).state
    xb = iterate(op, r, K, (-2.0, -4.0)).state
    ev = measure(CLAIMS["periodic-uniqueness-single-valued.repaired"], sc(op, r, K, xa, r.period, second=xb))
    assert ev.decided and not ev.violated


def test_all_solutions_literal_and_asymptotic():
    claim = CLAIMS["periodic-all-solutions.as-stated"]
    assert measure(claim, sc(Play(1.0), SIN, 1.0, (0.0, 0.5), TWO_PI)).violated
    assert not measure(claim, sc(Play(1.0), SIN, 1.0, (0.0, 0.0), TWO_PI)).violated
    asym = CLAIMS["periodic-all-solutions.repaired"]
    # linear H: converges to the periodic solution -> decided, holds
    ev = measure(asym, sc(linear_H(), Sine(0.5, 1.0, 2.0), 5.0, (3.0, 6.0), math.pi))
    assert ev.decided and not ev.violated
    # the wide-band play from the state after a peak: an exact 3T-periodic solution
    ev = measure(asym, sc(wide_band_play(), TRIANGLE, 2.0, (1.05, 1.0), 12.0))
    assert ev.violated and ev.details["order"] == 3
    # the play's slow drift toward the continuum: undecided
    ev = measure(asym, sc(Play(1.0), SIN, 1.0, (0.0, 0.5), 2 * TWO_PI))
    assert not ev.decided


def test_contraction_and_monotonicity_fail_with_memory_hold_without():
    r0 = PiecewiseLinearSignal([0.0, 1.0], [0.0, 0.0], period=1.0)
    case = sc(Play(1.0), r0, 1.0, (0.0, 0.5), 3.0, second=(0.0, -0.5))
    for key in ("periodic-contraction.as-stated", "monotonicity-step.as-stated", "poincare-nonexpansive.as-stated"):
        ev = measure(CLAIMS[key], case)
        assert ev.violated, key
    ev = measure(CLAIMS["periodic-contraction.as-stated"], case, "independent")
    assert ev.violated
    lin = sc(linear_H(), Sine(0.5, 1.0, 2.0), 5.0, (3.0, 6.0), math.pi, second=(-2.0, -4.0))
    for key in ("periodic-contraction.repaired", "monotonicity-step.repaired"):
        ev = measure(CLAIMS[key], lin)
        assert ev.decided and not ev.violated, key


def test_ordered_contraction_holds_with_memory():
    case = sc(Play(1.0), SIN, 1.0, (0.5, 0.5), 3 * TWO_PI, second=(0.0, -0.5))
    ev = measure(CLAIMS["periodic-ordered-contraction.repaired"], case)
    assert ev.decided and not ev.violated


def test_stability_refuted_by_same_u0_other_memory():
    # u_p frozen at w = 0 (periodic); u from the same u0 with memory w0 = 0.9 drifts away
    case = sc(Play(1.0), SIN, 1.0, (0.0, 0.0), 2 * TWO_PI, second=(0.0, 0.9))
    ev = measure(CLAIMS["periodic-stability.as-stated"], case)
    assert ev.violated and ev.details["initial_gap"] == 0.0
    ev = measure(CLAIMS["periodic-lyapunov-stability.as-stated"], case)
    assert ev.violated
    # not periodic u_p: undecided
    ev = measure(CLAIMS["periodic-stability.as-stated"], sc(Play(1.0), SIN, 1.0, (0.0, 0.5), TWO_PI, second=(0.0, 0.0)))
    assert not ev.decided


def test_periodic_output_is_not_unique_for_a_wide_band_play():
    # gamma_{l,r} = 20 (u +- 0.5), triangle -1 -> 1 -> -1 of period 1, K = 3: a frozen orbit w = 0 and an orbit
    # that touches both curves (reached from the state just after a peak) are both T-periodic
    op = wide_band_play(20.0, 0.5)
    lo, hi, m = frozen_range(op, TRIANGLE, 3.0)
    assert lo <= hi and m == pytest.approx(0.0, abs=1e-15)
    it = iterate(op, TRIANGLE, 3.0, (0.5 + 1 / 20, 1.0))
    assert it.kind == "periodic"
    case = sc(op, TRIANGLE, 3.0, (lo, m), 1.0, second=it.state)
    ev = measure(CLAIMS["periodic-uniqueness.repaired"], case)
    assert ev.violated and ev.lhs > 0.5
    assert measure(CLAIMS["periodic-uniqueness.as-stated"], case).violated


def test_edge_of_the_continuum_escapes():
    # Play(0.5), r = sin(2 pi t), K = 2: u0 = lower edge of the frozen continuum; pushed outward by 0.1 the
    # solution's memory freezes below mean r and u drifts away: deviation well above max(1, L) delta
    op, r = Play(0.5), Sine(0.0, 1.0, TWO_PI)
    lo, hi, m = frozen_range(op, r, 2.0)
    u = lo - 0.1
    case = sc(op, r, 2.0, (lo, m), 3.0, second=(u, op.left(u)))
    ev = measure(CLAIMS["periodic-lyapunov-stability.as-stated"], case)
    assert ev.violated and ev.details["gain"] > 3.0
    assert measure(CLAIMS["periodic-stability.as-stated"], case).violated


def test_the_independent_method_separates_the_error_of_u():
    op = wide_band_play(20.0, 0.5)
    run = D.advance(op, TRIANGLE, 3.0, (0.55, 1.0), 1.0, "independent")
    assert 0 < run.err_u <= run.err


def test_undecided_cases_raise_undecided():
    not_periodic = sc(Play(1.0), SIN, 1.0, (0.0, 0.5), TWO_PI, second=(0.2, 0.0))
    with pytest.raises(Undecided, match="not T-periodic"):
        CLAIMS["periodic-uniqueness.as-stated"].evaluate(not_periodic)
    with pytest.raises(Undecided, match="not T-periodic"):
        CLAIMS["periodic-stability.as-stated"].evaluate(not_periodic)
    ev = measure(CLAIMS["periodic-uniqueness.as-stated"], not_periodic)
    assert not ev.decided and ev.reason == "a candidate state is not T-periodic" and len(ev.details["tols"]) == 2


def test_iterate_applies_the_smooth_curve_limits(monkeypatch):
    calls = []
    monkeypatch.setattr(horizons, "iterate_poincare", lambda *a, **kw: calls.append(kw))
    tanh = GeneralizedPlay(TanhCurve(-1.0, 1.0, -0.5, 1.0), TanhCurve(-1.0, 1.0, 0.5, 1.0))
    horizons.iterate(tanh, SIN, 1.0, (0.0, 0.0))
    horizons.iterate(Play(1.0), SIN, 1.0, (0.0, 0.0), n_max=3)
    assert calls[0] == {"n_max": horizons.N_MAX_SMOOTH, "m_max": horizons.M_MAX,
                        "t_horizon": horizons.T_MAX_HORIZON_SMOOTH}
    assert calls[1] == {"n_max": 3, "m_max": horizons.M_MAX, "t_horizon": horizons.T_MAX_HORIZON}


def test_horizons():
    assert horizons.finite_horizon(1.0) == 3.0 and horizons.finite_horizon(2.0) == 4.0
    assert horizons.finite_horizon(7.0) == 7.0  # at least one period
    assert horizons.iteration_horizon(1.0) == 12.0 and horizons.iteration_horizon(8.0) == 16.0


def test_every_claim_states_its_hypotheses_as_checks():
    keys = [c.key for c in PERIODIC_CLAIMS]
    assert len(keys) == 21 and len(set(keys)) == 21
    for claim in PERIODIC_CLAIMS:
        assert claim.checks, claim.key
        assert claim.statement and claim.hypotheses and claim.reading and claim.quantity, claim.key


# --- the search's second target: nearness to a state that loses its attraction -------------------------
def kp_subharmonic_scenario(K: float) -> Scenario:
    """A single KP hysteron under a 4-knot periodic wave (T = 1.2656): T-periodic responses for K >= 13, attracting
    ever more weakly as K falls toward 13; 3T-periodic at K = 12, 2T-periodic at K = 10."""
    from kpverify.operators import KPOperator

    a = 0.23945110912256135
    r = PiecewiseLinearSignal([0.0, 0.826496628608056, 1.0657081228956542, 1.0983079969470901, 1.2656124909534576],
                              [-0.8558032446577649, -0.4782245935379241, a, -0.8992802666969272, -0.8558032446577649],
                              period=1.2656124909534576)
    op = KPOperator(0.0, 3.0, 2, a)
    return Scenario.make(op, r, K=K, u0=0.0, w0=np.array([-1.0 / 3.0]), t_end=horizons.iteration_horizon(r.period))


def test_iteration_contraction_is_the_mean_residual_ratio():
    it = D.Iteration(states=[], errors=[], residuals=[1.0, 0.1, 0.01, 1e-3], kind="periodic", index=3)
    assert it.contraction == pytest.approx(0.1)
    assert D.Iteration(states=[], errors=[], residuals=[1.0, 0.5, 0.25, 0.1], kind="periodic", index=1).contraction \
        == pytest.approx(0.5)
    assert math.isnan(D.Iteration(states=[], errors=[], residuals=[0.3]).contraction)


def test_asymptotic_periodicity_gives_the_search_a_measure_of_weakening_attraction():
    claim = CLAIMS["periodic-all-solutions.numerical-section"]
    approach = {}
    for K in (40.0, 16.0, 14.0, 13.0):
        ev = claim.evaluate(kp_subharmonic_scenario(K))
        assert ev.decided and not ev.violated and ev.details["order"] == 1
        approach[K] = ev.approach
    assert approach[40.0] < approach[16.0] < approach[14.0] < approach[13.0] < 0.0
    assert approach[40.0] < -12.0  # converged at once: the contraction is the rounding floor
    assert -1.0 < approach[13.0] < -0.6  # contraction ~0.15 a period next to the 2T-periodic response
    for K, order in ((10.0, 2), (12.0, 3)):
        ev = claim.evaluate(kp_subharmonic_scenario(K))
        assert ev.violated and ev.details["order"] == order and ev.approach is None


def test_the_engine_climbs_on_the_approach_target(monkeypatch):
    from kpverify import engine

    labels = []
    real = engine.target
    monkeypatch.setattr(engine, "target", lambda value, label="": (labels.append(label), real(value, label=label)))
    engine.run_claim(CLAIMS["periodic-all-solutions.numerical-section"], max_examples=15, seed=3, prove=False)
    assert "approach" in labels and "margin ratio" in labels
