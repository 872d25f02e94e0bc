"""Tests of kpverify.signals: values, derivatives, stated constants, integrals (vs mpmath), serialisation."""

from __future__ import annotations

import bisect
import json
import math
from fractions import Fraction

import mpmath as mp
import numpy as np
import pytest
from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st
from scipy.optimize import minimize_scalar

from kpverify.errors import ParameterError, ParameterTypeError
from kpverify.signals import (
    PAPER_FIG5_HZ,
    CallableSignal,
    Constant,
    PiecewiseLinearSignal,
    SaturatingBurst,
    Signal,
    Sine,
    Step,
    Sum,
    signal_from_dict,
)

pytestmark = pytest.mark.filterwarnings("error::RuntimeWarning")

HYP = settings(deadline=None, max_examples=25, suppress_health_check=[HealthCheck.too_slow])
FEW = settings(deadline=None, max_examples=8, suppress_health_check=[HealthCheck.too_slow])
LAMS = (0.0, 1e-12, 1e-3, 1.0, 1e3, 1e6)
EPS = np.finfo(float).eps


def fl(lo, hi):
    return st.floats(lo, hi, allow_nan=False, allow_infinity=False)


# ---------------------------------------------------------------------------------------------
# strategies
# ---------------------------------------------------------------------------------------------
sines = st.builds(Sine, fl(-3, 3), fl(-3, 3), fl(0.01, 300), fl(-7, 7))
steps = st.builds(Step, fl(-3, 3), fl(0, 5), st.one_of(st.just(0.0), fl(1e-3, 2)), fl(-3, 3))
bursts = st.builds(
    SaturatingBurst, fl(-3, 3), fl(-1, 1), st.one_of(st.sampled_from([0.5, 1.0, 1.5, 2.0, 2.7, 4.0, 7.3]), fl(0.5, 8)),
    fl(0.05, 2), fl(0.03, 1), fl(-0.5, 2), fl(0, 300),
)


@st.composite
def pls(draw, periodic=None):
    m = draw(st.integers(1, 8))
    periodic = draw(st.booleans()) if periodic is None else periodic
    if periodic:
        m = max(m, 2)
    dt = draw(st.lists(fl(1e-3, 2), min_size=m - 1, max_size=m - 1))
    t = np.concatenate([[0.0], np.cumsum(dt)]) if m > 1 else np.array([0.0])
    v = draw(st.lists(fl(-3, 3), min_size=m, max_size=m))
    if periodic:
        v[-1] = v[0]
        return PiecewiseLinearSignal(t, v, period=float(t[-1]))
    return PiecewiseLinearSignal(t, v)


sums = st.lists(st.one_of(sines, steps, pls(), st.builds(Constant, fl(-3, 3))), min_size=1, max_size=3).map(Sum)
any_signal = st.one_of(st.builds(Constant, fl(-3, 3)), steps, sines, pls(), bursts, sums)


def smooth_func(t):
    return np.sin(3.0 * t) + 0.5 * np.cos(t) + 0.25 * t / (1.0 + t)


def smooth_func_mp(s):
    return mp.sin(3 * s) + mp.mpf("0.5") * mp.cos(s) + mp.mpf("0.25") * s / (1 + s)


CALLABLE = CallableSignal(smooth_func, lipschitz=3.8, bounds=(-2.0, 2.0), name="smooth", check_horizon=10.0,
                          check_resolution=1e-2)


def periodic_func(t):
    return 1.0 + np.sin(t) ** 2


CALLABLE_P = CallableSignal(periodic_func, lipschitz=1.0, period=math.pi, name="sin2", check_resolution=1e-2)


# ---------------------------------------------------------------------------------------------
# mpmath references (30 digits) and the scale int w * sum |terms|
# ---------------------------------------------------------------------------------------------
mp.mp.dps = 30


def mpf(x):
    return mp.mpf(float(x))


def mp_model(sig):
    """(r(s) in mpmath, sum of |terms|(s) in double -- only a scale for relative errors)."""
    if isinstance(sig, Constant):
        v = mpf(sig.value)
        return (lambda s: v), (lambda s: abs(sig.value) + 0 * s)
    if isinstance(sig, Step):
        a, r, vi, vv = mpf(sig.t0), mpf(sig.rise), mpf(sig.initial), mpf(sig.value)

        def f(s):
            if s < a:
                return vi
            if r > 0 and s < a + r:
                return vi + (vv - vi) * (s - a) / r
            return vv

        def sc(s):
            th = np.clip((s - sig.t0) / sig.rise, 0, 1) if sig.rise > 0 else (s >= sig.t0).astype(float)
            return abs(sig.initial) * (1 - th) + abs(sig.value) * th

        return f, sc
    if isinstance(sig, Sine):
        o, A, w, ph = map(mpf, (sig.offset, sig.amplitude, sig.omega, sig.phase))
        return (lambda s: o + A * mp.sin(w * s + ph)), (
            lambda s: abs(sig.offset) + np.abs(sig.amplitude * np.sin(sig.omega * s + sig.phase)))
    if isinstance(sig, SaturatingBurst):
        a1, a2, n, h, sg, mu, w = map(mpf, (sig.a1, sig.a2, sig.n, sig.h, sig.sigma, sig.mu, sig.omega))
        c = a2 / mp.sqrt(2 * mp.pi * sg ** 2)

        def f(s):
            return a1 * s ** n / (h ** n + s ** n) + c * mp.exp(-(s - mu) ** 2 / (2 * sg ** 2)) * mp.sin(w * s)

        return f, (lambda s: np.abs(sig.a1 * sig._g(s)) + np.abs(sig.c * sig._G(s) * np.sin(sig.omega * s)))
    if isinstance(sig, PiecewiseLinearSignal):
        tk = [mpf(x) for x in sig.t]
        vk = [mpf(x) for x in sig.values]
        T = sig.period

        def f(s):
            if T is not None:
                s = mp.fmod(s, mpf(T))
            if s >= tk[-1]:
                return vk[-1]
            i = bisect.bisect_right(tk, s) - 1
            return vk[i] + (vk[i + 1] - vk[i]) * (s - tk[i]) / (tk[i + 1] - tk[i])

        def sc(s):  # |values| interpolated: the magnitude of the two terms (1-th) v_i + th v_{i+1}
            return np.interp(np.fmod(s, T) if T is not None else s, sig.t, np.abs(sig.values))

        return f, sc
    if isinstance(sig, Sum):
        parts = [mp_model(t) for t in sig.terms]
        return (lambda s: mp.fsum(f(s) for f, _ in parts)), (lambda s: sum(a(s) for _, a in parts))
    if sig is CALLABLE:
        return smooth_func_mp, (lambda s: np.abs(smooth_func(s)))
    if sig is CALLABLE_P:
        return (lambda s: 1 + mp.sin(s) ** 2), (lambda s: np.abs(periodic_func(s)))
    raise TypeError(sig)


XG, WG = np.polynomial.legendre.leggauss(64)


def reference(sig, t0, t1, lam, piece=None, extra=()):
    """(mp.quad value at 30 digits split at breakpoints/kernel scales/pieces, double-precision scale).

    Pieces (between t0, t1, breakpoints, ``extra`` and the ``piece`` grid) are split at
    b - k/lam, k = 1/4, 1/2, ..., 2048, where their own kernel decays, taken right to left
    (where the kernel is largest first) and integrated with mp.quad, whose tolerance is
    absolute, on kernel * r / Z with Z the scale gathered so far: the error is ~1e-30 of the
    final scale however small the integral is (a bump far from t1 followed by r = 0 included).
    The rest is dropped once it cannot reach 1e-40 of the scale gathered so far.
    """
    f, fa = mp_model(sig)
    pts = {t0, t1} | set(sig.breakpoints(t0, t1).tolist()) | {x for x in extra if t0 < x < t1}
    if piece and t1 - t0 > piece:
        a = max(t0, t1 - 120.0 / lam) if lam > 0 else t0
        b = t1
        if isinstance(sig, SaturatingBurst):  # oscillations only matter in the Gaussian window
            a, b = max(a, sig.mu - 12 * sig.sigma), min(t1, sig.mu + 12 * sig.sigma)
        if b > a:
            n = int(math.ceil((b - a) / piece))
            pts |= set(np.linspace(a, b, n + 1).tolist()) - {a, b} | ({a, b} - {t0, t1})
        pts = {p for p in pts if t0 <= p <= t1}
    pts = sorted(pts)
    if lam > 0:  # the kernel scales b - k/lam of every piece [a, b], measured from its right end
        fine = set(pts)
        for a, b in zip(pts[:-1], pts[1:]):
            k = 0.25
            while k / lam < b - a and k < 2 ** 12:
                fine.add(b - k / lam)
                k *= 2
        pts = sorted(fine)
    L, T1 = mpf(lam), mpf(t1)
    M = mpf(float(np.max(fa(np.linspace(t0, t1, 1001)))) or 1.0)  # the magnitude of the terms
    val = mp.mpf(0)
    scale = 0.0
    for a, b in reversed(list(zip(pts[:-1], pts[1:]))):
        if lam > 0 and scale > 0:  # M * (kernel at b) * min(b - a, 1/lam) bounds this piece and all to its left
            if M * mp.exp(-L * (T1 - mpf(b))) * mpf(min(b - a, 1.0 / lam)) <= mp.mpf("1e-40") * mpf(scale):
                break
        x = 0.5 * (a + b) + 0.5 * (b - a) * XG
        with np.errstate(under="ignore"):
            scale += 0.5 * (b - a) * float(np.sum(WG * np.exp(-lam * (t1 - x)) * fa(x)))
        Z = mpf(max(scale, 1e-290))
        # tanh-sinh copes with t^n at 0, also when a split point (mu ~ 1e-92, say) sits just right of 0:
        # Gauss-Legendre on [a, b] with 0 < a << b converges only like the sqrt(t) cusp allows (3e-12 off)
        method = "tanh-sinh" if a < b - a else "gauss-legendre"
        val += Z * mp.quad(lambda s: mp.exp(-L * (T1 - s)) * f(s) / Z, [mpf(a), mpf(b)], method=method)
    return val, scale


def _burst_splits(s):
    """Split points for the reference: the Gaussian window, and a geometric grid at 0 when t^n is not smooth."""
    pts = [s.mu + k * s.sigma for k in (-12, -8, -5, -3, -2, -1, 0, 1, 2, 3, 5, 8, 12)]
    if not float(s.n).is_integer():
        pts += [s.h * 2.0 ** k for k in range(-12, 3)]
    return pts


UNDERFLOW_SCALE = 1e-288


def rel_err(sig, t0, t1, lam, piece=None, extra=()):
    """|error| / scale; below UNDERFLOW_SCALE the comparison is absolute (1e-12 * UNDERFLOW_SCALE = 1e-300):
    doubles near the subnormal range cannot carry 12 relative digits."""
    got = sig.exp_integral(t0, t1, lam)
    ref, scale = reference(sig, t0, t1, lam, piece, extra)
    return float(abs(mp.mpf(got) - ref) / max(scale, UNDERFLOW_SCALE))


PL = PiecewiseLinearSignal([0, 0.5, 1.0, 3.0], [0.0, 2.0, -1.0, 0.5])
PLP = PiecewiseLinearSignal([0, 0.5, 1.0, 1.5], [0.0, 2.0, -1.0, 0.0], period=1.5)
FIG4 = SaturatingBurst.paper_fig4()
FIG4_FRAC = SaturatingBurst(a1=-1.3, a2=0.4, n=1.5, h=0.3, sigma=0.2, mu=0.5, omega=30.0)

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
def _fd_check(s, ts):
    # the step and the tolerance follow the continuous part: a Sum with a jump has lipschitz inf, but its
    # sine terms still set the truncation error h^2 |r^(3)| / 6
    terms = s.terms if isinstance(s, Sum) else (s,)
    L = sum(x.lipschitz for x in terms if math.isfinite(x.lipschitz)) or 1.0
    h = 1e-4 / max(1.0, L, *[getattr(x, "omega", 1.0) or 1.0 for x in terms])
    for t in ts:
        if t < 2 * h:
            continue
        bp = s.breakpoints(max(0.0, t - 3 * h), t + 3 * h)
        if bp.size:
            continue
        fd = (s(t + h) - s(t - h)) / (2 * h)
        assert abs(fd - s.derivative(t)) <= 1e-5 * (L + abs(s(t)) + 1.0), (s, t, fd, s.derivative(t))


@HYP
@given(any_signal, st.lists(fl(0.01, 6), min_size=1, max_size=6))
@example(s=Sum([Sine(0.0, 1.0, 28.0, 0.0), Step(0.0, 2.0, 0.0, 1.0)]), ts=[1.0])  # h from omega = 28, not from inf
def test_derivative_matches_finite_differences(s, ts):
    _fd_check(s, ts)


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
    tol = 4 * EPS * _magnitude(s) if has_sine else 0.0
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
    _fd_check(CALLABLE, [0.3, 1.7, 4.2])


# ---------------------------------------------------------------------------------------------
# lipschitz and lipschitz_on are true (and for closed forms tight) bounds
# ---------------------------------------------------------------------------------------------
def _dense(s, t0, t1, n=20001):
    t = np.linspace(t0, t1, n)
    extra = s.breakpoints(t0, t1) if math.isfinite(t1) else np.empty(0)
    return np.unique(np.concatenate([t, extra, np.nextafter(extra, np.inf)]))


def _magnitude(s):
    """The size of the terms r(t) is computed from (its rounding is relative to this, not to |r(t)|)."""
    if isinstance(s, Sum):
        return sum(_magnitude(x) for x in s.terms)
    if isinstance(s, SaturatingBurst):
        return abs(s.a1) + abs(s.c)
    lo, hi = s.bounds
    return max(abs(lo), abs(hi))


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
    mag = np.maximum(np.maximum(np.abs(v[:-1]), np.abs(v[1:])), _magnitude(s))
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


# ---------------------------------------------------------------------------------------------
# integrals vs mpmath (30 digits)
# ---------------------------------------------------------------------------------------------
WORST: dict[str, float] = {}


@pytest.mark.parametrize("family", sorted(INTEGRAL_CASES))
def test_exp_integral_matches_mpmath(family):
    s, intervals, piece = INTEGRAL_CASES[family]
    extra = _burst_splits(s) if isinstance(s, SaturatingBurst) else ()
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
    extra = _burst_splits(s)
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
        ref, _ = reference(s, t0, t1, 0.0, None, _burst_splits(s))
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


# ---------------------------------------------------------------------------------------------
# serialisation, equality, algebra
# ---------------------------------------------------------------------------------------------
@HYP
@given(any_signal)
def test_to_dict_round_trip(s):
    d = s.to_dict()
    d2 = json.loads(json.dumps(d, allow_nan=False))
    s2 = signal_from_dict(d2)
    assert s2 == s and type(s2) is type(s) and hash(s2) == hash(s)
    t = np.linspace(0, 5, 7)
    np.testing.assert_array_equal(s2(t), s(t))
    assert repr(s).startswith(type(s).__name__)


def test_add_and_equality():
    a, b = Sine(1, 1, 1), Step(2, 0.1)
    s = a + b + 2.0
    assert isinstance(s, Sum) and len(s.terms) == 3 and s.terms[2] == Constant(2.0)
    assert (1.0 + a).terms[0] == Constant(1.0)
    assert sum([a, b]) == Sum([Constant(0), a, b])
    assert s(0.5) == pytest.approx(a(0.5) + b(0.5) + 2.0, abs=1e-15)
    assert a != b and a == Sine(1, 1, 1) and a != Sine(1, 1, 2)
    with pytest.raises(ParameterTypeError) as e:
        a + "x"
    assert e.value.parameter == "other"
    assert isinstance(a, Signal)


def test_callable_signal():
    c = CALLABLE
    d = c.to_dict()
    assert d["kind"] == "callable" and d["name"] == "smooth" and d["lipschitz"] == 3.8 and d["bounds"] == [-2.0, 2.0]
    json.dumps(d, allow_nan=False)
    with pytest.raises(ParameterError) as e:
        signal_from_dict(d)
    assert e.value.parameter == "kind" and "callable" in str(e.value)
    assert c(1.0) == smooth_func(1.0)
    assert c == CALLABLE and c != CallableSignal(lambda t: smooth_func(t), 3.8, bounds=(-2.0, 2.0), name="smooth",
                                                 check_resolution=1e-2)
    # scalar-only callables are evaluated point by point
    m = CallableSignal(math.sin, 1.0, check_resolution=1e-2)
    assert not m._vectorized and np.allclose(m(np.array([0.5, 1.0])), np.sin([0.5, 1.0]), atol=1e-16)
    assert c._vectorized
    assert CALLABLE_P.period == math.pi


# ---------------------------------------------------------------------------------------------
# bad inputs
# ---------------------------------------------------------------------------------------------
def _raises(exc, param, fn, *args, **kw):
    with pytest.raises(exc) as e:
        fn(*args, **kw)
    assert e.value.parameter == param, (e.value.parameter, param, str(e.value))
    assert param in str(e.value) and "expected" in str(e.value)


@pytest.mark.parametrize("bad", [math.nan, math.inf, -math.inf])
def test_non_finite_parameters(bad):
    _raises(ParameterError, "value", Constant, bad)
    _raises(ParameterError, "value", Step, bad, 0.1)
    _raises(ParameterError, "t0", Step, 1.0, bad)
    _raises(ParameterError, "rise", Step, 1.0, 0.1, bad)
    _raises(ParameterError, "initial", Step, 1.0, 0.1, 0.0, bad)
    _raises(ParameterError, "offset", Sine, bad, 1, 1)
    _raises(ParameterError, "amplitude", Sine, 0, bad, 1)
    _raises(ParameterError, "omega", Sine, 0, 1, bad)
    _raises(ParameterError, "phase", Sine, 0, 1, 1, bad)
    _raises(ParameterError, "hz", Sine.from_hz, 0, 1, bad)
    args = dict(a1=2.0, a2=0.1, n=4.0, h=0.2, sigma=0.1, mu=0.3, omega=100.0)
    for k in args:
        _raises(ParameterError, k, SaturatingBurst, **{**args, k: bad})
    _raises(ParameterError, "values", PiecewiseLinearSignal, [0, 1], [0, bad])
    _raises(ParameterError, "t", PiecewiseLinearSignal, [0, bad], [0, 1])
    _raises(ParameterError, "period", PiecewiseLinearSignal, [0, 1], [0, 0], period=bad)
    _raises(ParameterError, "lipschitz", CallableSignal, np.sin, bad)


@pytest.mark.parametrize("bad", ["1.0", None, True, [1.0], object()])
def test_wrong_types(bad):
    _raises(ParameterTypeError, "value", Constant, bad)
    _raises(ParameterTypeError, "t0", Step, 1.0, bad)
    _raises(ParameterTypeError, "omega", Sine, 0, 1, bad)
    _raises(ParameterTypeError, "sigma", SaturatingBurst, 2, 0.1, 4, 0.2, bad, 0.3, 100)
    _raises(ParameterTypeError, "lipschitz", CallableSignal, np.sin, bad)


def test_inadmissible_values():
    _raises(ParameterError, "t0", Step, 1.0, -0.1)
    _raises(ParameterError, "rise", Step, 1.0, 0.1, -1.0)
    _raises(ParameterError, "omega", Sine, 0, 1, 0.0)
    _raises(ParameterError, "omega", Sine, 0, 1, -2.0)
    _raises(ParameterError, "hz", Sine.from_hz, 0, 1, 0.0)
    _raises(ParameterError, "n", SaturatingBurst, 2, 0.1, 0.0, 0.2, 0.1, 0.3, 100)
    _raises(ParameterError, "h", SaturatingBurst, 2, 0.1, 4, -0.2, 0.1, 0.3, 100)
    _raises(ParameterError, "sigma", SaturatingBurst, 2, 0.1, 4, 0.2, 0.0, 0.3, 100)
    _raises(ParameterError, "omega", SaturatingBurst, 2, 0.1, 4, 0.2, 0.1, 0.3, -1)


def test_piecewise_linear_errors():
    _raises(ParameterError, "t", PiecewiseLinearSignal, [0.5, 1.0], [0, 1])
    _raises(ParameterError, "t", PiecewiseLinearSignal, [0.0, 1.0, 1.0], [0, 1, 2])
    _raises(ParameterError, "t", PiecewiseLinearSignal, [0.0, 2.0, 1.0], [0, 1, 2])
    _raises(ParameterError, "values", PiecewiseLinearSignal, [0.0, 1.0], [0, 1, 2])
    _raises(ParameterError, "t", PiecewiseLinearSignal, [], [])
    _raises(ParameterError, "period", PiecewiseLinearSignal, [0.0, 1.0], [0, 0], period=2.0)
    _raises(ParameterError, "period", PiecewiseLinearSignal, [0.0], [0], period=1.0)
    _raises(ParameterError, "values", PiecewiseLinearSignal, [0.0, 1.0], [0, 1], period=1.0)
    _raises(ParameterTypeError, "t", PiecewiseLinearSignal, ["0", "1"], [0, 1])
    _raises(ParameterTypeError, "values", PiecewiseLinearSignal, [0, 1], [True, False])
    _raises(ParameterTypeError, "t", PiecewiseLinearSignal, 3.0, [0])
    _raises(ParameterTypeError, "t", PiecewiseLinearSignal, [[0, 1]], [[0, 1]])


def test_sum_errors():
    _raises(ParameterError, "terms", Sum, [])
    _raises(ParameterTypeError, "terms[1]", Sum, [Constant(1), 2.0])
    _raises(ParameterTypeError, "terms", Sum, Constant(1))
    _raises(ParameterTypeError, "terms", Sum, 5)


def test_callable_errors():
    _raises(ParameterTypeError, "func", CallableSignal, 3.0, 1.0)
    _raises(ParameterError, "func", CallableSignal, lambda t: math.nan if t > 5 else 0.0, 1.0, check_resolution=0.1)
    _raises(ParameterError, "func", CallableSignal, lambda t: 1.0 / (t - 2.0) if t != 2.0 else math.inf, 1e9,
            check_resolution=0.5)
    _raises(ParameterError, "func", CallableSignal, lambda t: math.log(t - 1.0), 10.0, check_resolution=0.1)
    _raises(ParameterTypeError, "func", CallableSignal, lambda t: "x", 1.0, check_resolution=0.1)
    _raises(ParameterError, "lipschitz", CallableSignal, lambda t: np.sin(3 * t), 2.0, check_resolution=1e-2)
    _raises(ParameterError, "bounds", CallableSignal, np.sin, 1.0, bounds=(-0.5, 0.5), check_resolution=1e-2)
    _raises(ParameterError, "bounds", CallableSignal, np.sin, 1.0, bounds=(1.0, -1.0))
    _raises(ParameterTypeError, "bounds", CallableSignal, np.sin, 1.0, bounds=1.0)
    _raises(ParameterError, "period", CallableSignal, np.sin, 1.0, period=3.0, check_resolution=1e-2)
    _raises(ParameterError, "period", CallableSignal, np.sin, 1.0, period=-1.0)
    _raises(ParameterError, "limit", CallableSignal, np.sin, 1.0, limit=math.nan)
    _raises(ParameterTypeError, "name", CallableSignal, np.sin, 1.0, name=3)
    _raises(ParameterError, "check_horizon", CallableSignal, np.sin, 1.0, check_horizon=0.0)
    _raises(ParameterError, "check_resolution", CallableSignal, np.sin, 1.0, check_resolution=1e-9)
    _raises(ParameterError, "breakpoints", CallableSignal, np.sin, 1.0, breakpoints=[-1.0])
    _raises(ParameterError, "breakpoints", CallableSignal, periodic_func, 1.0, period=math.pi, breakpoints=[4.0],
            check_resolution=0.1)
    # a callable that becomes non-finite beyond the check horizon is caught on evaluation
    c = CallableSignal(lambda t: 0.0 if t < 20 else math.nan, 1.0, check_resolution=0.1)
    _raises(ParameterError, "func", c, 25.0)


@pytest.mark.parametrize("s", [Constant(1), Step(2, 0.1), Sine(1, 1, 1), FIG4, PL, CALLABLE, Sine(1, 1, 1) + PL])
def test_bad_time_arguments(s):
    for bad in (math.nan, math.inf, -1.0, [0.0, math.nan], np.array([1.0, -2.0])):
        _raises(ParameterError, "t", s, bad)
        _raises(ParameterError, "t", s.derivative, bad)
    for bad in ("1.0", True, None, ["a"]):
        _raises(ParameterTypeError, "t", s, bad)
    _raises(ParameterError, "t0", s.integral, -1.0, 1.0)
    _raises(ParameterError, "t0", s.integral, math.nan, 1.0)
    _raises(ParameterError, "t1", s.integral, 2.0, 1.0)
    _raises(ParameterError, "t1", s.integral, 0.0, math.inf)
    _raises(ParameterError, "t1", s.exp_integral, 0.0, math.nan, 1.0)
    _raises(ParameterError, "lam", s.exp_integral, 0.0, 1.0, -1.0)
    _raises(ParameterError, "lam", s.exp_integral, 0.0, 1.0, math.inf)
    _raises(ParameterTypeError, "lam", s.exp_integral, 0.0, 1.0, "1")
    _raises(ParameterTypeError, "t1", s.exp_integral, 0.0, "1", 1.0)
    _raises(ParameterError, "t1", s.lipschitz_on, 1.0, 0.5)
    _raises(ParameterError, "t1", s.breakpoints, 1.0, 0.5)
    _raises(ParameterError, "t", s.next_breakpoint, -1.0)


def test_signal_from_dict_errors():
    _raises(ParameterTypeError, "d", signal_from_dict, [("kind", "constant")])
    _raises(ParameterError, "kind", signal_from_dict, {"value": 1.0})
    _raises(ParameterTypeError, "kind", signal_from_dict, {"kind": 3})
    _raises(ParameterError, "kind", signal_from_dict, {"kind": "square_wave"})
    _raises(ParameterError, "value", signal_from_dict, {"kind": "constant"})
    _raises(ParameterError, "omega", signal_from_dict, {"kind": "sine", "offset": 1, "amplitude": 1})
    _raises(ParameterError, "colour", signal_from_dict, {"kind": "constant", "value": 1, "colour": "red"})
    _raises(ParameterTypeError, "value", signal_from_dict, {"kind": "constant", "value": "1"})
    _raises(ParameterTypeError, "t", signal_from_dict, {"kind": "piecewise_linear", "t": "01", "values": [0, 1]})
    _raises(ParameterTypeError, "values", signal_from_dict, {"kind": "piecewise_linear", "t": [0, 1],
                                                             "values": [0, "1"]})
    _raises(ParameterTypeError, "terms", signal_from_dict, {"kind": "sum", "terms": {"kind": "constant"}})
    good = Sum([Constant(1), Sine(0, 1, 2)]).to_dict()
    good["terms"][1]["omega"] = -1.0
    _raises(ParameterError, "terms[1].omega", signal_from_dict, good)
    good["terms"][1] = {"kind": "callable"}
    _raises(ParameterError, "terms[1].kind", signal_from_dict, good)
