"""Tests of kpverify.signals' integrals and exponential-kernel integrals against 30-digit mpmath quadrature."""

from __future__ import annotations

import math

import mpmath as mp
import numpy as np
import pytest
from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st

from kpverify.signals import CallableSignal, Constant, PiecewiseLinearSignal, SaturatingBurst, Sine, Step

from test_signals_support import (  # pytest puts tests/ on sys.path
    CALLABLE,
    CALLABLE_P,
    EPS,
    FEW,
    FIG4,
    FIG4_FRAC,
    HYP,
    LAMS,
    PL,
    PLP,
    any_signal,
    burst_splits,
    bursts,
    fl,
    mpf,
    pls,
    reference,
    rel_err,
    sines,
)

pytestmark = pytest.mark.filterwarnings("error::RuntimeWarning")


# family -> (signal, intervals short and long, quadrature piece length for oscillations)
INTEGRAL_CASES = {
    "constant": (Constant(-1.7), [(0.0, 1e-7), (0.3, 0.302), (0.0, 500.0)], None),
    "step": (Step.paper_fig3(), [(0.0999, 0.1001), (0.05, 0.1), (0.0, 50.0)], None),
    "step_rise": (Step(2.0, 0.1, rise=0.05, initial=-0.5), [(0.11, 0.11 + 1e-6), (0.0, 0.13), (0.0, 50.0)], None),
    "sine_fig5": (Sine.paper_fig5(1.0), [(0.25, 0.25 + 1e-6), (3.1, 3.2), (0.0, 40.0), (1e4, 1e4 + 3.3)], 2.0),
    "sine_fast": (Sine(0.3, -2.0, 1e3, 0.7), [(1.0, 1.0 + 1e-7), (0.0, 0.2)], 6e-3),
    "piecewise_linear": (PL, [(0.4, 0.4 + 1e-6), (0.0, 2.0), (0.0, 100.0)], None),
    "piecewise_linear_periodic": (PLP, [(0.7, 0.7 + 1e-6), (0.2, 4.0), (0.0, 60.3)], None),
    "saturating_burst_fig4": (FIG4, [(0.3, 0.3 + 1e-6), (0.0, 0.5), (0.0, 3.0)], 0.06),
    "saturating_burst_n1.5": (FIG4_FRAC, [(0.0, 1e-3), (0.2, 0.7), (0.0, 4.0)], 0.4),
    "sum": (Sine(1.0, 0.5, 2.0) + Step(1.0, 0.5) + PiecewiseLinearSignal([0, 1], [0, 1]),
            [(0.5, 0.5 + 1e-5), (0.0, 30.0)], 3.0),
    "callable": (CALLABLE, [(0.2, 0.2 + 1e-6), (0.0, 2.0), (0.0, 12.0)], 1.5),
    "callable_periodic": (CALLABLE_P, [(0.3, 0.3 + 1e-5), (0.0, 40.0)], 2.0),
}


# ---------------------------------------------------------------------------------------------
# integrals vs mpmath (30 digits)
# ---------------------------------------------------------------------------------------------
WORST: dict[str, float] = {}


@pytest.mark.parametrize("family", sorted(INTEGRAL_CASES))
def test_exp_integral_matches_mpmath(family):
    s, intervals, piece = INTEGRAL_CASES[family]
    extra = burst_splits(s) if isinstance(s, SaturatingBurst) else ()
    worst = 0.0
    for t0, t1 in intervals:
        for lam in LAMS:
            err = rel_err(s, t0, t1, lam, piece, extra)
            assert err < 1e-12, (family, t0, t1, lam, err)
            worst = max(worst, err)
    WORST[family] = worst
    assert s.integral(*intervals[0]) == s.exp_integral(*intervals[0], 0.0)


@FEW
@given(sines, fl(0, 50), fl(-9, 1.3), st.sampled_from(LAMS))
def test_sine_exp_integral_random(s, t0, logD, lam):
    D = 10.0 ** logD
    piece = 2 * math.pi / s.omega if D * s.omega > 6 else None
    assert rel_err(s, t0, t0 + D, lam, piece) < 1e-12


@FEW
@given(pls(), fl(0, 10), fl(0, 20), st.sampled_from(LAMS))
# a bump far from t1 (kernel ~1e-28 there): the reference must not drop it below mp.quad's absolute tolerance
@example(s=PiecewiseLinearSignal([0.0, 1.0, 2.5, 3.8125, 4.625, 4.875, 4.9375], [0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0]),
         t0=0.0, D=5.0, lam=1000.0)
# a subnormal result: compared absolutely
@example(s=PiecewiseLinearSignal([0.0], [2.225073858507e-311]), t0=0.0, D=1.0, lam=1000.0)
# the bump (kernel e^-500) dominates the tiny rest of the window: the reference must not skip it
@example(s=PiecewiseLinearSignal([0.0, 1.0, 2.0, 2.5, 4.5, 5.0], [0.0, 0.0, 1.0, 0.0, 8.38835926007033e-295, 0.0],
                                 period=5.0), t0=0.0, D=3.0, lam=1000.0)
def test_piecewise_linear_exp_integral_random(s, t0, D, lam):
    assert rel_err(s, t0, t0 + D, lam) < 1e-12


@settings(deadline=None, max_examples=5, suppress_health_check=[HealthCheck.too_slow])
@given(bursts.filter(lambda b: b.omega < 100), st.sampled_from([0.0, 0.25, 1.0]), fl(-5, 0.5), st.sampled_from(LAMS))
# mu = 5e-92 puts a reference split just right of 0, where sqrt(t) is not smooth (the reference was 3.2e-12 off;
# exp_integral was right to 2e-16 of the closed form t - 2 sqrt(t) + 2 log(1 + sqrt(t)) for a2 = 0)
@example(s=SaturatingBurst(1.0, 0.0, 0.5, 1.0, 1.0, 5.48050884959202e-92, 0.0), t0=0.0, logD=-1.0, lam=0.0)
def test_burst_exp_integral_random(s, t0, logD, lam):
    extra = burst_splits(s)
    piece = min(1.0, 2 * math.pi / s.omega) if s.omega > 0 else None
    assert rel_err(s, t0, t0 + 10.0 ** logD, lam, piece, extra) < 1e-12


def test_burst_reference_against_closed_form_near_the_cusp():
    """r = sqrt(t)/(1 + sqrt(t)) (a1 = h = 1, n = 1/2, a2 = 0) integrates to t - 2 sqrt(t) + 2 log(1 + sqrt(t)):
    the reference and exp_integral both match it when a split (mu) sits just right of t = 0 or the window starts
    there."""
    def F(t):
        r = mp.sqrt(mpf(t))
        return mpf(t) - 2 * r + 2 * mp.log(1 + r)

    for mu, t0, t1 in ((5.48050884959202e-92, 0.0, 0.1), (1e-12, 0.0, 1e-3), (0.5, 1e-300, 0.1), (0.0, 0.0, 3.0)):
        s = SaturatingBurst(1.0, 0.0, 0.5, 1.0, 1.0, mu, 0.0)
        exact = F(t1) - F(t0)
        ref, _ = reference(s, t0, t1, 0.0, None, burst_splits(s))
        assert abs(ref - exact) <= mpf("1e-25") * exact, (mu, t0, t1)
        assert abs(mpf(s.exp_integral(t0, t1, 0.0)) - exact) <= 1e-15 * exact, (mu, t0, t1)


@HYP
@given(any_signal, fl(0, 5), fl(0, 3), fl(0, 3), st.sampled_from(LAMS))
def test_exp_integral_composes(s, t0, d1, d2, lam):
    """E(t0, t2) = exp(-lam (t2 - t1)) E(t0, t1) + E(t1, t2); lam = 0 is the integral."""
    t1, t2 = t0 + d1, t0 + d1 + d2
    whole = s.exp_integral(t0, t2, lam)
    split = math.exp(-lam * (t2 - t1)) * s.exp_integral(t0, t1, lam) + s.exp_integral(t1, t2, lam)
    lo, hi = s.bounds
    scale = max(abs(lo), abs(hi), 1.0) * (t2 - t0)
    assert abs(whole - split) <= 1e-13 * scale + 1e-300
    assert s.exp_integral(t0, t2, 0.0) == s.integral(t0, t2)
    assert s.exp_integral(t0, t0, lam) == 0.0


def test_exp_integral_extreme_lambda_and_long_windows():
    for s in (Constant(2.0), Step(2, 0.1), Sine(1, 1, 3), PL, PLP, FIG4, Sine(1, 1, 3) + PLP):
        for lam in (1e-300, 1e12, 1e300):
            for t0, t1 in ((0.0, 1e9), (5.0, 5.0 + 1e-9)):
                v = s.exp_integral(t0, t1, lam)
                assert math.isfinite(v)
        # lam huge: E ~ r(t1) / lam
        v = s.exp_integral(0.0, 2.0, 1e12)
        assert v == pytest.approx(s(2.0) / 1e12, rel=1e-9, abs=1e-9 * (abs(s(2.0)) + 1) / 1e12)
    # long periodic window: geometric sum over periods vs a direct sum of the periods
    T = 1.5
    direct = math.fsum(math.exp(-0.01 * (3000 * T - (j + 1) * T)) * PLP.exp_integral(j * T, (j + 1) * T, 0.01)
                       for j in range(3000))
    assert PLP.exp_integral(0.0, 3000 * T, 0.01) == pytest.approx(direct, rel=1e-12)
    assert Constant(3.0).integral(2.0, 7.0) == 15.0


def test_quadrature_at_large_times_stops_at_the_rounding_floor():
    """r(s) is only known at doubles: near s = 1e8 the quadrature accepts that floor instead of grinding."""
    c = CallableSignal(lambda t: np.sin(3.0 * t), 3.0)
    for t1 in (1e3, 1e5, 1e8):
        for lam in (0.0, 1e3):
            got = c.exp_integral(t1, t1 + 1e-3, lam)
            a, b, L = mpf(t1), mpf(t1) + mpf(1e-3), mpf(lam)
            ref = mp.quad(lambda s: mp.exp(-L * (b - s)) * mp.sin(3 * s), [a, b])
            # the callable's own evaluation error: sin(3 t) loses ~eps * 3 t absolutely
            assert abs(got - float(ref)) <= 1e-3 * 16 * EPS * 3 * t1
    assert abs(FIG4.exp_integral(1e6, 1e6 + 1.0, 1e3) - 2.0 * (1 - math.exp(-1e3)) / 1e3) < 1e-15
