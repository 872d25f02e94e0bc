"""Tests of kpverify.signals: values at known points (the paper's Figs. 3-5) and derivatives."""

from __future__ import annotations

import math
from fractions import Fraction

import mpmath as mp
import numpy as np
import pytest
from hypothesis import assume, example, given
from hypothesis import strategies as st

from kpverify.signals import PAPER_FIG5_HZ, Constant, PiecewiseLinearSignal, SaturatingBurst, Sine, Step, Sum

from test_signals_support import (  # pytest puts tests/ on sys.path
    CALLABLE,
    EPS,
    FIG4,
    HYP,
    LAMS,
    PL,
    PLP,
    any_signal,
    fl,
    magnitude,
    mp_model,
    mpf,
    pls,
    sines,
    steps,
    sums,
)

pytestmark = pytest.mark.filterwarnings("error::RuntimeWarning")


# ---------------------------------------------------------------------------------------------
# values at known points
# ---------------------------------------------------------------------------------------------
def test_paper_step_values():
    s = Step.paper_fig3()
    assert s(0.0) == 0.0 and s(0.0999) == 0.0 and s(0.1) == 2.0 and s(7.0) == 2.0
    assert s.lipschitz == math.inf and s.limit == 2.0 and s.bounds == (0.0, 2.0)
    np.testing.assert_array_equal(s.breakpoints(0, 1), [0.1])
    assert isinstance(s(0.2), float) and s(np.array([0.0, 0.2])).shape == (2,)


def test_step_with_rise_values():
    s = Step(3.0, 1.0, rise=2.0, initial=1.0)
    assert s(0.5) == 1.0 and s(1.0) == 1.0 and s(2.0) == 2.0 and s(3.0) == 3.0 and s(10) == 3.0
    assert s.lipschitz == 1.0
    assert s.derivative(1.0) == 1.0 and s.derivative(3.0) == 0.0 and s.derivative(0.5) == 0.0
    np.testing.assert_array_equal(s.breakpoints(0, 5), [1.0, 3.0])
    assert Step(2.0, 0.0).bounds == (2.0, 2.0) and Step(2.0, 0.0).lipschitz == 0.0


def test_paper_sine_values():
    for hz in PAPER_FIG5_HZ:
        s = Sine.paper_fig5(hz)
        assert s.omega == pytest.approx(2 * math.pi * hz, rel=1e-15)
        assert s(0.0) == pytest.approx(0.1, abs=1e-15)
        assert s(0.5 / hz) == pytest.approx(2.1, abs=1e-14)
        assert s.period == pytest.approx(1 / hz, rel=1e-15)
        assert s.bounds == pytest.approx((0.1, 2.1), abs=1e-15)
        assert s.lipschitz == pytest.approx(2 * math.pi * hz, rel=1e-15)
        assert s.limit is None
    assert Sine.from_hz(1, 2, 3, 4) == Sine(1, 2, 6 * math.pi, 4)


def test_sine_phase_is_accurate_at_large_times():
    s = Sine(0.5, 1.5, 2 * math.pi * 10.0, -math.pi / 2)
    for t in (1e3 + 0.1234, 1e5 + 0.77, 3.3e6 + 0.5):
        ref = mpf(s.offset) + mpf(s.amplitude) * mp.sin(mpf(s.omega) * mpf(t) + mpf(s.phase))
        assert abs(s(t) - float(ref)) <= 4 * EPS * 2.0
        dref = mpf(s.amplitude) * mpf(s.omega) * mp.cos(mpf(s.omega) * mpf(t) + mpf(s.phase))
        assert abs(s.derivative(t) - float(dref)) <= 8 * EPS * s.lipschitz


def test_paper_fig4_values():
    s = FIG4
    assert s.limit == 2.0 and s.period is None
    f, _ = mp_model(s)
    for t in (0.0, 0.05, 0.1, 0.2, 0.3, 0.31, 0.5, 1.0, 3.0, 50.0):
        assert abs(s(t) - float(f(mpf(t)))) <= 8 * EPS * (2 + abs(s.c))
    assert s(0.0) == 0.0
    assert abs(s(1e6) - 2.0) < 1e-20 + 2 * (0.2 / 1e6) ** 4 + 4 * EPS
    lo, hi = s.bounds
    assert -0.0102 < lo < -0.0101 and 2.14 < hi < 2.145


def test_piecewise_linear_values():
    assert PL(0.25) == 1.0 and PL(0.75) == 0.5 and PL(3.0) == 0.5 and PL(100.0) == 0.5
    assert PL.limit == 0.5 and PL.period is None and PL.bounds == (-1.0, 2.0) and PL.lipschitz == 6.0
    assert PLP(1.5) == 0.0 and PLP(1.5 + 0.25) == 1.0 and PLP(3 * 1.5 + 0.75) == pytest.approx(0.5, abs=1e-14)
    assert PLP.limit is None and PLP.period == 1.5
    assert PiecewiseLinearSignal([0.0], [4.0])(3.0) == 4.0


def test_vectorised_shapes_and_sample():
    for s in (Constant(1), Step(2, 0.1), Sine(1, 1, 1), FIG4, PL, PLP, CALLABLE, Sine(1, 1, 1) + PL):
        t = np.linspace(0, 3, 12).reshape(3, 4)
        v = s(t)
        assert isinstance(v, np.ndarray) and v.shape == (3, 4)
        np.testing.assert_array_equal(s.sample(t), v)
        assert isinstance(s(1.0), float) and isinstance(s.derivative(1.0), float)
        assert s.derivative(t).shape == (3, 4)
        np.testing.assert_allclose(v.ravel(), [s(float(x)) for x in t.ravel()], rtol=0, atol=1e-15)


# ---------------------------------------------------------------------------------------------
# derivative
# ---------------------------------------------------------------------------------------------
def _fd_check(s, ts) -> int:
    """Check s' against central differences at the times ts away from breakpoints; return how many were checked.

    The step and the tolerance follow the continuous part: a Sum with a jump has lipschitz inf, but its
    sine terms still set the truncation error h^2 |r^(3)| / 6."""
    checked = 0
    terms = s.terms if isinstance(s, Sum) else (s,)
    L = sum(x.lipschitz for x in terms if math.isfinite(x.lipschitz)) or 1.0
    h = 1e-4 / max(1.0, L, *[getattr(x, "omega", 1.0) or 1.0 for x in terms])
    for t in ts:
        if t < 2 * h:
            continue
        bp = s.breakpoints(max(0.0, t - 3 * h), t + 3 * h)
        if bp.size:
            continue
        ht = min(h, 1e-4 * t)  # the cusp of t^n, n < 1 (a burst), has r^(3) ~ t^(n-3): the step shrinks with t
        fd = (s(t + ht) - s(t - ht)) / (2 * ht)
        assert abs(fd - s.derivative(t)) <= 1e-5 * (L + abs(s(t)) + 1.0), (s, t, fd, s.derivative(t))
        checked += 1
    return checked


@HYP
@given(any_signal, st.lists(fl(0.01, 6), min_size=1, max_size=6))
@example(s=Sum([Sine(0.0, 1.0, 28.0, 0.0), Step(0.0, 2.0, 0.0, 1.0)]), ts=[1.0])  # h from omega = 28, not from inf
@example(s=SaturatingBurst(1.0, 0.0, 0.5, 0.5, 1.0, 0.0, 0.0), ts=[0.015625])  # t^0.5: h = 1e-4 was 2.8e-5 off
def test_derivative_matches_finite_differences(s, ts):
    # a draw whose every time lies next to a breakpoint checks nothing: it is filtered, and Hypothesis's
    # filter_too_much health check fails the test when most draws are (not suppressed in HYP)
    assume(_fd_check(s, ts) > 0)


@HYP
@given(st.one_of(steps, sines, pls(), sums, st.builds(Constant, fl(-3, 3))), st.lists(fl(0, 60), min_size=1, max_size=6),
       fl(0, 3), st.sampled_from(LAMS))
def test_scalar_fast_paths_match_the_validated_paths(s, ts, width, lam):
    """Float arguments (the solvers' hot path) skip validation and numpy: same values as the array path
    (bit for bit, up to libm's against numpy's sin/cos) and as the validated path (Fraction arguments)."""
    ts = ts + s.breakpoints(0.0, 61.0).tolist()[:4]
    arr = np.array(ts)
    v, d = s(arr), s.derivative(arr)
    has_sine = any(isinstance(x, Sine) for x in (s.terms if isinstance(s, Sum) else (s,)))
    tol = 4 * EPS * magnitude(s) if has_sine else 0.0
    dtol = tol * (s.lipschitz if math.isfinite(s.lipschitz) else 1.0)
    for i, t in enumerate(ts):
        r, dr = s(t), s.derivative(t)
        assert type(r) is float and type(dr) is float
        assert abs(r - v[i]) <= tol and abs(dr - d[i]) <= dtol
        assert abs(r - s(Fraction(t))) <= tol and abs(dr - s.derivative(np.array(t))) <= dtol
        t1 = t + width
        assert s.exp_integral(t, t1, lam) == s.exp_integral(Fraction(t), Fraction(t1), Fraction(lam))
        assert s.integral(t, t1) == s.integral(Fraction(t), Fraction(t1))
        for b in (t, t1, math.inf):
            assert s.derivative_bounds(t, b) == s.derivative_bounds(Fraction(t), b if b == math.inf else Fraction(b))
            assert s.lipschitz_on(t, b) == s.lipschitz_on(Fraction(t), b if b == math.inf else Fraction(b))


def test_derivative_is_the_right_derivative_at_breakpoints():
    np.testing.assert_array_equal(PL.derivative(np.array([0.0, 0.5, 1.0, 3.0])), [4.0, -6.0, 0.75, 0.0])
    np.testing.assert_array_equal(PLP.derivative(np.array([1.5, 2.0, 2.5])), [4.0, -6.0, 2.0])
    assert Step(2, 0.1).derivative(0.1) == 0.0
    assert _fd_check(CALLABLE, [0.3, 1.7, 4.2]) == 3
