"""Tests of kpverify.signals' stated constants: Lipschitz and derivative bounds, ranges, periods, breakpoints."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import example, given
from hypothesis import strategies as st
from scipy.optimize import minimize_scalar

from kpverify.errors import ParameterError
from kpverify.signals import CallableSignal, Constant, PiecewiseLinearSignal, SaturatingBurst, Sine, Step, Sum

from test_signals_support import (  # pytest puts tests/ on sys.path
    CALLABLE,
    CALLABLE_P,
    EPS,
    FIG4,
    FIG4_FRAC,
    HYP,
    PL,
    PLP,
    bursts,
    fl,
    magnitude,
    pls,
    sines,
    steps,
    sums,
)

pytestmark = pytest.mark.filterwarnings("error::RuntimeWarning")


# ---------------------------------------------------------------------------------------------
# lipschitz and lipschitz_on are true (and for closed forms tight) bounds
# ---------------------------------------------------------------------------------------------
def _dense(s, t0, t1, n=20001):
    t = np.linspace(t0, t1, n)
    extra = s.breakpoints(t0, t1) if math.isfinite(t1) else np.empty(0)
    return np.unique(np.concatenate([t, extra, np.nextafter(extra, np.inf)]))


def _assert_bounds_slopes(s, t0, t1, L):
    """L bounds |r'| and the difference quotients on the window [t0, t1) (half-open, as ``lipschitz_on``
    states it: a jump at t1, or a ramp starting there, lies outside; t1 itself is replaced by its
    predecessor, which loses nothing for continuous r)."""
    t = _dense(s, t0, t1)
    if t1 > t0:
        t = np.unique(np.append(t[t < t1], max(t0, float(np.nextafter(t1, -np.inf)))))
    d = np.abs(s.derivative(t))
    assert np.all(d <= L * (1 + 1e-12) + 1e-12), (s, t0, t1, L, d.max())
    v = s(t)
    bp = s.breakpoints(t0, t1)
    dq = np.abs(np.diff(v)) / np.diff(t)
    ok = np.ones(dq.size, bool)
    if bp.size and s.lipschitz == math.inf:  # jumps: skip the cells that contain one
        idx = np.searchsorted(t, bp, side="right") - 1
        ok[np.clip(idx - 1, 0, ok.size - 1)] = False
        ok[np.clip(idx, 0, ok.size - 1)] = False
    # rounding of r(t): relative to the magnitude of the terms r is computed from (1 - t/rise cancels),
    # plus the time axis' own, |t| eps L (e.g. a ramp ends at the rounded t0 + rise: a jump of ~eps t0 L)
    mag = np.maximum(np.maximum(np.abs(v[:-1]), np.abs(v[1:])), magnitude(s))
    mag = mag + np.maximum(np.abs(t[:-1]), np.abs(t[1:])) * L
    with np.errstate(over="ignore"):  # cells of a few subnormals: no quotient can be checked there
        allowance = 8 * EPS * mag / np.diff(t) + 8 * EPS * L
    assert np.all(dq[ok] <= L * (1 + 1e-12) + allowance[ok] + 1e-12)


@HYP
@given(st.one_of(steps, sines, pls(), sums, bursts))
@example(s=Step(0.0, 5e-324, 1.0, 1.0))  # a subnormal first cell: the rounding allowance overflowed
def test_lipschitz_is_a_bound(s):
    L = s.lipschitz
    horizon = 10.0 if not isinstance(s, SaturatingBurst) else s._tail_start()
    if math.isfinite(L):
        _assert_bounds_slopes(s, 0.0, horizon, L)
    else:
        assert isinstance(s, (Step, Sum, SaturatingBurst))


@HYP
@given(st.one_of(steps, sines, pls(), sums, bursts), fl(0, 8), fl(0, 3))
@example(s=Step(0.0, 1.0, 0.0, 1.0), t0=0.0, width=1.0)  # a jump exactly at t1 lies outside [t0, t1)
@example(s=Step(0.0, 1.0, 1.0, 1.0), t0=0.0, width=1.0)  # so does a ramp starting at t1 (r'(t1+) = -1)
@example(s=Step(0.0, 0.0, 1.75, 1.0), t0=1.0, width=1.0)  # r = 1 - t/1.75 ~ 0.14 rounds relative to 1, not 0.14
@example(s=Step(0.0, 1.0, 0.001, 1.0), t0=0.0, width=2.0)  # the ramp ends at fl(1 + 0.001): r jumps by ~1e-13
def test_lipschitz_on_is_a_bound(s, t0, width):
    t1 = t0 + width
    L = s.lipschitz_on(t0, t1)
    if math.isfinite(L):
        _assert_bounds_slopes(s, t0, t1, L)
    # lipschitz_on of the Fig. 4 family is tight to its rtol = 1e-3
    assert L <= s.lipschitz * (1 + 2e-3) + 1e-300 or isinstance(s, Sum) or not math.isfinite(s.lipschitz)


@HYP
@given(sines, fl(0, 50), fl(0, 0.5))
@example(s=Sine(0.0, 2.0, 73.5625, 2.0), t0=1.958984375, width=0.0)  # the rounding pad scales with lipschitz
def test_sine_lipschitz_on_is_exact(s, t0, width):
    t1 = t0 + width
    t = np.linspace(t0, t1, 5001)
    best = np.abs(s.derivative(t)).max()
    # refine the sampled maximum (the exact value lies between the samples)
    L = s.lipschitz_on(t0, t1)
    assert best <= L * (1 + 1e-13) + 1e-13
    step = width / 5000
    # tight up to the sampling (cos near its peak) and the bound's rounding pad 16 eps (1 + 2 pi) * lipschitz
    assert L <= best * (1 + 1e-13) + 0.5 * s.lipschitz * (s.omega * step) ** 2 + 128 * EPS * s.lipschitz + 1e-12


@HYP
@given(st.one_of(steps, sines, pls(), sums, bursts, st.builds(Constant, fl(-3, 3))), fl(0, 8), fl(0, 3))
@example(s=SaturatingBurst(1.0, 0.0, 0.5, 1.0, 1.0, 0.0, 0.0), t0=0.0, width=0.0)  # r'(0+) = inf: was (nan, inf)
def test_derivative_bounds_enclose(s, t0, width):
    t1 = t0 + width
    lo, hi = s.derivative_bounds(t0, t1)
    assert lo <= hi
    t = np.linspace(t0, t1, 4001)[:-1] if width > 0 else np.array([t0])  # the window [t0, t1)
    t = np.unique(np.concatenate([t, s.breakpoints(t0, t1)]))
    d = s.derivative(t)
    scale = max(abs(lo), abs(hi), 1e-300) if math.isfinite(lo) and math.isfinite(hi) else 0.0
    assert np.all(d >= lo - 1e-12 * scale) and np.all(d <= hi + 1e-12 * scale), (s, t0, t1, lo, hi)
    L = s.lipschitz_on(t0, t1)
    assert max(-lo, hi) <= L * (1 + 1e-12) or isinstance(s, SaturatingBurst)


def test_derivative_bounds_values():
    s = Sine(0.0, 2.0, 1.0)
    for (t0, t1), ref in (((0.0, 1.0), (2 * math.cos(1.0), 2.0)), ((0.0, 4.0), (-2.0, 2.0)),
                          ((1.0, 1.0), (2 * math.cos(1.0),) * 2)):
        lo, hi = s.derivative_bounds(t0, t1)
        assert lo <= ref[0] and hi >= ref[1] and ref[0] - lo < 4e-14 and hi - ref[1] < 4e-14
    assert PL.derivative_bounds(0.2, 0.7) == (-6.0, 4.0) and PL.derivative_bounds(1.0, math.inf) == (0.0, 0.75)
    assert PLP.derivative_bounds(1.2, 1.6) == (2.0, 4.0)
    assert Step(2, 0.1).derivative_bounds(0.0, 0.2) == (0.0, math.inf)
    assert Step(-2, 0.1).derivative_bounds(0.0, 0.2) == (-math.inf, 0.0)
    assert Step(2, 0.1).derivative_bounds(0.0, 0.1) == (0.0, 0.0)
    assert Step(2, 0.1, rise=0.5).derivative_bounds(0.2, 0.3) == (4.0, 4.0)
    assert Step(2, 0.1, rise=0.5).derivative_bounds(0.0, 0.3) == (0.0, 4.0)
    assert Constant(3).derivative_bounds(0, 1) == (0.0, 0.0)
    assert CALLABLE.derivative_bounds(0, 1) == (-3.8, 3.8)
    lo, hi = FIG4.derivative_bounds(1.0, 1.2)  # r is increasing there
    d = FIG4.derivative(np.linspace(1.0, 1.2, 20001))
    assert 0 < lo <= d.min() and d.max() <= hi and hi - d.max() < 1e-3 * hi and d.min() - lo < 1e-3 * hi
    lo, hi = FIG4.derivative_bounds(0.0, 1.0)
    d = FIG4.derivative(np.linspace(0.0, 1.0, 200001))
    assert lo <= d.min() and d.max() <= hi and hi - d.max() < 2e-3 * hi and d.min() - lo < 2e-3 * hi


def test_monotonicity_breaks():
    s = Sine(0.0, 1.0, 2.0, 0.3)
    m = s.monotonicity_breaks(0.0, 10.0)
    assert m.size == 6 and np.all(np.abs(s.derivative(m)) < 1e-14)
    np.testing.assert_array_equal(PL.monotonicity_breaks(0, 10), [0.5, 1.0, 3.0])  # slopes 4, -6, 0.75, 0
    np.testing.assert_array_equal(PiecewiseLinearSignal([0, 1, 2], [0, 1, 3]).monotonicity_breaks(0, 5), [2.0])
    assert FIG4.monotonicity_breaks(0, 1).size == 0
    np.testing.assert_allclose((s + PL).monotonicity_breaks(0, 2), np.sort(np.concatenate([m[m < 2], [0.5, 1.0]])))


def test_closed_form_lipschitz_values():
    assert Sine(0, -2.0, 3.0).lipschitz == 6.0
    assert PL.lipschitz_on(0.6, 0.9) == 6.0 and PL.lipschitz_on(1.0, 2.0) == 0.75 and PL.lipschitz_on(3.0, 9.0) == 0.0
    assert PL.lipschitz_on(0.2, math.inf) == 6.0 and PL.lipschitz_on(0.2, 0.5) == 4.0
    assert PLP.lipschitz_on(1.6, 1.9) == 4.0 and PLP.lipschitz_on(2.6, 3.4) == 4.0
    st_ = Step(2, 0.1)
    assert st_.lipschitz_on(0.0, 0.1) == 0.0 and st_.lipschitz_on(0.0, 0.2) == math.inf
    assert st_.lipschitz_on(0.1, 0.2) == 0.0
    assert Step(2, 0.1, rise=0.5).lipschitz_on(0.0, 0.1) == 0.0
    assert Step(2, 0.1, rise=0.5).lipschitz_on(0.0, 0.2) == 4.0
    assert Sum([Sine(0, 1, 2), Sine(0, 1, 3)]).lipschitz == 5.0
    assert CALLABLE.lipschitz_on(0, 1) == 3.8


def test_fig4_lipschitz_tight():
    s = FIG4
    L = s.lipschitz
    t = np.linspace(0.0, 1.5, 300001)
    d = np.abs(s.derivative(t))
    i = int(np.argmax(d))
    r = minimize_scalar(lambda x: -abs(s.derivative(x)), bounds=(t[i - 1], t[i + 1]), method="bounded",
                        options={"xatol": 1e-13})
    best = max(d[i], -r.fun)
    assert best <= L <= best * (1 + 2e-7)
    assert best <= s.lipschitz_on(0.25, 0.4) <= best * (1 + 2e-3)
    assert s.lipschitz_on(2.0, math.inf) < 1e-2
    assert SaturatingBurst(1, 0.1, 0.5, 0.2, 0.1, 0.3, 10).lipschitz == math.inf


# ---------------------------------------------------------------------------------------------
# bounds
# ---------------------------------------------------------------------------------------------
@HYP
@given(st.one_of(steps, sines, pls(), sums, bursts, st.builds(Constant, fl(-3, 3))))
def test_bounds_enclose_samples(s):
    lo, hi = s.bounds
    horizon = s._tail_start() if isinstance(s, SaturatingBurst) else 20.0
    v = s(_dense(s, 0.0, horizon, 40001))
    assert lo <= v.min() and v.max() <= hi


@HYP
@given(st.one_of(steps, sines, pls()))
def test_bounds_are_tight_for_closed_forms(s):
    lo, hi = s.bounds
    if isinstance(s, Sine):
        # attained at omega t + phase = -pi/2, pi/2 (mod 2 pi), t >= 0
        k = math.ceil((s.phase / math.pi + 0.5) / 2)
        ta = ((2 * k - 0.5) * math.pi - s.phase) / s.omega
        tb = ((2 * k + 0.5) * math.pi - s.phase) / s.omega
        got = sorted([s(ta), s(tb)])
        assert got[0] == pytest.approx(lo, abs=1e-12) and got[1] == pytest.approx(hi, abs=1e-12)
    elif isinstance(s, Step):
        v = s(np.array([0.0, s.t0 + s.rise, s.t0 + s.rise + 1]))
        assert v.min() == lo and v.max() == hi
    else:
        v = s(s.t)
        assert v.min() == lo and v.max() == hi


def _refined_extremes(s, horizon):
    t = np.linspace(0, horizon, 400001)
    v = s(t)
    out = []
    for sign in (1.0, -1.0):
        i = int(np.argmin(sign * v))
        a, b = t[max(i - 1, 0)], t[min(i + 1, t.size - 1)]
        r = minimize_scalar(lambda x: sign * s(x), bounds=(a, b), method="bounded", options={"xatol": 1e-14})
        out.append(sign * min(sign * v[i], r.fun))
    return out


@pytest.mark.parametrize("s", [FIG4, FIG4_FRAC, SaturatingBurst(1.0, -0.3, 2.0, 0.5, 0.3, 1.0, 7.0)])
def test_fig4_bounds_are_tight(s):
    lo, hi = s.bounds
    rmin, rmax = _refined_extremes(s, 3.0)
    scale = abs(s.a1) + abs(s.c)
    rmin, rmax = min(rmin, s.a1), max(rmax, s.a1)  # the limit a1 is approached
    assert lo <= rmin and rmax <= hi
    assert rmin - lo <= 2e-12 * scale and hi - rmax <= 2e-12 * scale


def test_sum_bounds_enclosure_and_callable_bounds():
    assert (Sine(1, 1, 1) + Constant(2)).bounds == (2.0, 4.0)
    assert (Sine(0, 1, 1) + Sine(0, 1, 1, math.pi)).bounds == (-2.0, 2.0)  # an enclosure of {0}
    assert CALLABLE.bounds == (-2.0, 2.0)
    assert CallableSignal(np.sin, 1.0).bounds == (-math.inf, math.inf)


# ---------------------------------------------------------------------------------------------
# period, limit, breakpoints
# ---------------------------------------------------------------------------------------------
@HYP
@given(st.one_of(sines, pls(periodic=True)), st.lists(fl(0, 20), min_size=1, max_size=5), st.integers(1, 5))
def test_period(s, ts, k):
    T = s.period
    t = np.asarray(ts)
    scale = max(np.abs(s(t)).max(), 1.0)
    slope = s.lipschitz
    assert np.allclose(s(t + k * T), s(t), rtol=0, atol=1e-12 * scale + 16 * EPS * (t.max() + k * T) * slope)


def test_sum_period_rules():
    w = 2.0
    assert Sum([Sine(0, 1, w), Sine(1, 2, 2 * w)]).period == pytest.approx(math.pi, rel=1e-15)
    assert Sum([Sine(0, 1, w), Constant(3)]).period == Sine(0, 1, w).period
    assert Sum([Sine(0, 1, 1), Sine(0, 1, math.sqrt(2))]).period is None
    assert Sum([Sine(0, 1, 1), Step(1, 2)]).period is None
    assert Sum([Constant(1), Constant(2)]).period is None
    assert Sum([PLP, Sine(0, 1, 2 * math.pi / 1.5)]).period == 1.5
    assert Sum([CALLABLE_P, Sine(0, 1, 2.0)]).period == pytest.approx(math.pi)


def test_limits():
    assert Constant(3).limit == 3 and Step(2, 1, initial=5).limit == 2 and Sine(1, 0, 3).limit == 1
    assert FIG4.limit == 2.0 and PL.limit == 0.5 and PLP.limit is None
    assert PiecewiseLinearSignal([0, 1, 2], [1, 1, 1], period=2).limit == 1.0
    assert (Step(2, 1) + Constant(1) + FIG4).limit == 5.0 and (Step(2, 1) + Sine(0, 1, 1)).limit is None
    assert CALLABLE.limit is None and CallableSignal(lambda t: 1 / (1 + t), 1.0, limit=0.0).limit == 0.0
    for s, t in ((Step(2, 1, rise=3), 10.0), (PL, 50.0), (FIG4, 1e4)):
        assert abs(s(t) - s.limit) < 1e-12


def test_breakpoints():
    np.testing.assert_array_equal(PL.breakpoints(0, 10), [0.5, 1.0, 3.0])
    np.testing.assert_array_equal(PL.breakpoints(0.5, 3.0), [1.0])  # open interval
    np.testing.assert_array_equal(PL.breakpoints(0, math.inf), [0.5, 1.0, 3.0])
    np.testing.assert_allclose(PLP.breakpoints(0, 3.2), [0.5, 1.0, 1.5, 2.0, 2.5, 3.0])  # slopes 2 -> 4 at 1.5
    smooth_wrap = PiecewiseLinearSignal([0, 1, 2, 3], [0, 1, -1, 0], period=3)  # slopes 1 ... 1: no kink at 3
    np.testing.assert_allclose(smooth_wrap.breakpoints(0, 6.5), [1, 2, 4, 5])
    kinky = PiecewiseLinearSignal([0, 1, 2], [0, 1, 0], period=2)
    np.testing.assert_allclose(kinky.breakpoints(0, 4.5), [1, 2, 3, 4])
    assert kinky.next_breakpoint(2.0) == 3.0 and kinky.next_breakpoint(2.5) == 3.0 and PL.next_breakpoint(3) == math.inf
    with pytest.raises(ParameterError) as e:
        kinky.breakpoints(0, math.inf)
    assert e.value.parameter == "t1"
    assert Sine(1, 1, 1).breakpoints(0, 100).size == 0 and FIG4.breakpoints(0, 10).size == 0
    assert Step(1, 1, initial=1).breakpoints(0, 3).size == 0
    np.testing.assert_array_equal((Step(1, 0.5) + PL).breakpoints(0, 5), [0.5, 1.0, 3.0])
    assert (Step(1, 0.5) + PL).next_breakpoint(0.7) == 1.0
    c = CallableSignal(lambda t: abs(t - 1.0), 1.0, breakpoints=[1.0])
    np.testing.assert_array_equal(c.breakpoints(0, 2), [1.0])
    out = PL.breakpoints(0.0, 2.0)
    assert out.dtype == float and np.all(np.diff(out) > 0)
