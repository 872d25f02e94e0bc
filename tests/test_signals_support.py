"""Shared material of the tests/test_signals_*.py files (it holds no tests).

Hypothesis strategies for every signal family, two callable signals, the fixed signals PL,
PLP, FIG4 and FIG4_FRAC, and the 30-digit mpmath references the integral tests compare with.
"""

from __future__ import annotations

import bisect
import math

import mpmath as mp
import numpy as np
from hypothesis import HealthCheck, settings
from hypothesis import strategies as st

from kpverify.signals import CallableSignal, Constant, PiecewiseLinearSignal, SaturatingBurst, Sine, Step, Sum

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


def burst_splits(s):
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


def magnitude(s):
    """The size of the terms r(t) is computed from (its rounding is relative to this, not to |r(t)|)."""
    if isinstance(s, Sum):
        return sum(magnitude(x) for x in s.terms)
    if isinstance(s, SaturatingBurst):
        return abs(s.a1) + abs(s.c)
    lo, hi = s.bounds
    return max(abs(lo), abs(hi))
