"""Input signals r(t), t >= 0, for the compensator ODE (1/K) u' + H(u) = r(t).

Every signal evaluates on scalars and arrays, reports its right derivative, a
Lipschitz constant (globally and on a window), its range, period, limit and the
times where r or r' jumps, integrates itself -- plainly and against the
exponential kernel exp(-lam (t1 - s)) that the reference solver needs -- and
serialises to a JSON-friendly dict (``signal_from_dict`` inverts it).

Families (see ``docs/signals.md``):

* :class:`Constant`       r = value
* :class:`Step`           the paper's Case 1 (Fig. 3): ``Step(2, 0.1)``; optional linear rise
* :class:`Sine`           the paper's Case 3 (Fig. 5): A0 + A sin(omega t + phi)
* :class:`SaturatingBurst`  the paper's Case 2 (Fig. 4):
  a1 t^n/(h^n + t^n) + a2/sqrt(2 pi sigma^2) exp(-(t-mu)^2/(2 sigma^2)) sin(omega t)
* :class:`PiecewiseLinearSignal`  linear interpolation, held or periodic after the last knot
* :class:`Sum`            sum of signals (``a + b``)
* :class:`CallableSignal` a user function with a declared Lipschitz bound (checked on a grid)

Accuracy.  ``integral`` and ``exp_integral`` are closed forms for Constant,
Step, Sine and PiecewiseLinearSignal (with ``expm1`` and series where the
closed forms cancel, and only factors exp(-lam * (distance)) <= 1, so nothing
overflows for any lam >= 0), a term-wise sum for Sum, and adaptive 21-point
Gauss--Kronrod quadrature (split at the breakpoints, the Gaussian window, the
oscillation scale and the exponential kernel's scale) for SaturatingBurst and
CallableSignal.  The error is ~1e-15 relative to the integral of the absolute
values of the terms; ``tests/test_signals.py`` checks it against 30-digit
mpmath quadrature.  Phases omega*t + phi are reduced modulo 2 pi in
double-double arithmetic, so sin(omega t + phi) is accurate to a few ulps even
for large omega*t.

Speed.  The solvers call ``r(t)``, ``r.derivative(t)``, ``r.exp_integral(t0, t1, lam)``
and ``r.derivative_bounds(t0, t1)`` thousands of times with Python floats: valid float
arguments skip the generic validation and numpy, and Constant, Step, Sine,
PiecewiseLinearSignal and Sum evaluate them in plain floats (``math``, ``bisect``) with
the same operations as their array paths: scalar and array results agree bit for bit,
up to libm's sin/cos against numpy's (an ulp at most where they differ).
"""

from __future__ import annotations

import json
import math
import warnings
from abc import ABC, abstractmethod
from bisect import bisect_left, bisect_right
from collections.abc import Mapping, Sequence
from numbers import Real
from typing import Callable

import numpy as np

from .errors import ParameterError, ParameterTypeError
from .validation import finite_array, finite_float

__all__ = [
    "Signal",
    "Constant",
    "Step",
    "Sine",
    "SaturatingBurst",
    "PiecewiseLinearSignal",
    "Sum",
    "CallableSignal",
    "signal_from_dict",
    "PAPER_FIG5_HZ",
]

#: The Fig. 5 frequencies in Hz (the paper's text is ambiguous about rad/s vs Hz; see docs/signals.md).
PAPER_FIG5_HZ = (0.01, 0.1, 1.0, 10.0)

_EPS = float(np.finfo(float).eps)
_TWO_PI = 6.283185307179586
_TWO_PI_LO = 2.4492935982947064e-16  # 2*pi - _TWO_PI
_PI = math.pi
_SPLIT = 134217729.0  # 2**27 + 1 (Dekker)


# ----------------------------------------------------------------------------------------------
# argument checks
# ----------------------------------------------------------------------------------------------
def _times(name: str, t):
    """``t`` as a float array of finite times >= 0, and whether it was a scalar."""
    if isinstance(t, (bool, np.bool_)):
        raise ParameterTypeError(name, "a real time or an array of real times", t)
    if isinstance(t, (Real, np.floating, np.integer)):
        x = float(t)
        if not math.isfinite(x):
            raise ParameterError(name, "finite times (no NaN or inf)", t)
        if x < 0:
            raise ParameterError(name, "times >= 0 (signals are defined for t >= 0)", t)
        return np.asarray(x), True
    try:
        raw = np.asarray(t)
    except Exception:  # pragma: no cover - exotic objects
        raise ParameterTypeError(name, "a real time or an array of real times", t) from None
    if raw.dtype.kind not in "iuf":
        raise ParameterTypeError(name, "a real time or an array of real times", t)
    arr = raw.astype(float)
    if arr.size and not np.all(np.isfinite(arr)):
        bad = int(np.flatnonzero(~np.isfinite(arr.ravel()))[0])
        raise ParameterError(name, "finite times (no NaN or inf)", f"{arr.ravel()[bad]} at index {bad}")
    if arr.size and np.min(arr) < 0:
        bad = int(np.argmin(arr.ravel()))
        raise ParameterError(name, "times >= 0 (signals are defined for t >= 0)", f"{arr.ravel()[bad]} at index {bad}")
    return arr, arr.ndim == 0


def _interval(t0, t1, *, allow_inf: bool = False) -> tuple[float, float]:
    """A window 0 <= t0 <= t1 (t1 may be inf when ``allow_inf``)."""
    t0 = finite_float("t0", t0, nonnegative=True)
    if isinstance(t1, bool) or not isinstance(t1, (Real, np.floating, np.integer)):
        raise ParameterTypeError("t1", "a real number", t1)
    t1f = float(t1)
    if math.isnan(t1f) or (math.isinf(t1f) and not (allow_inf and t1f > 0)):
        raise ParameterError("t1", "a finite number" + (" or +inf" if allow_inf else ""), t1)
    if not t1f >= t0:
        raise ParameterError("t1", f"a time >= t0 = {t0!r}", t1)
    return t0, t1f


def _lam(lam) -> float:
    return finite_float("lam", lam, nonnegative=True)


def _real_list(name: str, value, min_len: int = 1) -> np.ndarray:
    """A list/array of real numbers (no strings, no bools) as a finite float array."""
    if isinstance(value, (str, bytes, Mapping)) or value is None:
        raise ParameterTypeError(name, "a sequence of real numbers", value)
    try:
        raw = np.asarray(value)
    except Exception:  # pragma: no cover
        raise ParameterTypeError(name, "a sequence of real numbers", value) from None
    if raw.dtype.kind == "O":
        items = list(raw.ravel())
        if not all(isinstance(v, (Real, np.floating, np.integer)) and not isinstance(v, bool) for v in items):
            raise ParameterTypeError(name, "a sequence of real numbers", value)
    elif raw.dtype.kind not in "iuf":
        raise ParameterTypeError(name, "a sequence of real numbers", value)
    return finite_array(name, raw.astype(float) if raw.dtype.kind != "O" else np.asarray(items, float),
                        ndim=1, min_len=min_len)


def _out(arr, scalar: bool):
    return float(arr) if scalar else arr


# ----------------------------------------------------------------------------------------------
# accurate phases: omega*t + phase reduced mod 2 pi in double-double
# ----------------------------------------------------------------------------------------------
def _two_sum(a, b):
    s = a + b
    bb = s - a
    return s, (a - (s - bb)) + (b - bb)


def _split(a):
    c = _SPLIT * a
    hi = c - (c - a)
    return hi, a - hi


def _two_prod(a, b):
    p = a * b
    ah, al = _split(a)
    bh, bl = _split(b)
    return p, ((ah * bh - p) + ah * bl + al * bh) + al * bl


_TWO_PI_H, _TWO_PI_L = _split(_TWO_PI)


def _reduced_phase_scalar(omega: float, t: float, phase: float = 0.0):
    """``_reduced_phase`` for one float t, in plain Python floats (the solver's hot path).

    The same operations as ``_reduced_phase`` (two_prod, two_sum, the nearest k, two_prod
    of k 2 pi, two_sum), inlined: bit-for-bit the array version's result.
    """
    p = omega * t
    c = _SPLIT * omega
    ah = c - (c - omega)
    al = omega - ah
    c = _SPLIT * t
    bh = c - (c - t)
    bl = t - bh
    pe = ((ah * bh - p) + ah * bl + al * bh) + al * bl
    s = p + phase
    bb = s - p
    se = ((p - (s - bb)) + (phase - bb)) + pe
    k = s / _TWO_PI
    if -4503599627370496.0 < k < 4503599627370496.0:  # |k| >= 2^52 is integral already (inf, nan: as np.rint)
        k = float(round(k))
    kh = k * _TWO_PI
    c = _SPLIT * k
    kah = c - (c - k)
    kal = k - kah
    kl = ((kah * _TWO_PI_H - kh) + kah * _TWO_PI_L + kal * _TWO_PI_H) + kal * _TWO_PI_L
    r = s - kh
    small = (se - kl) - k * _TWO_PI_LO
    hi = r + small
    bb = hi - r
    return hi, (r - (hi - bb)) + (small - bb)


def _sin_cos_scalar(omega: float, t: float, phase: float = 0.0):
    hi, lo = _reduced_phase_scalar(omega, t, phase)
    sh, ch = math.sin(hi), math.cos(hi)
    return sh + ch * lo, ch - sh * lo


def _sin_range_scalar(a: float, width: float):
    """``_sin_range`` for one float theta = a and width (the same enclosure, in plain floats)."""
    if width >= _TWO_PI:
        return -1.0, 1.0
    b = a + width
    h = 0.5 * _PI
    has_max = (a <= h <= b) or (a <= h + _TWO_PI <= b) or (a <= h - _TWO_PI <= b)
    has_min = (a <= -h <= b) or (a <= 3 * h <= b) or (a <= -h + 2 * _TWO_PI <= b)
    sa, sb = math.sin(a), math.sin(b)
    pad = 4 * _EPS * (abs(a) + abs(b) + max(abs(sa), abs(sb))) + 1e-300
    hi = 1.0 if has_max else min(1.0, max(sa, sb) + pad)
    lo = -1.0 if has_min else max(-1.0, min(sa, sb) - pad)
    return lo, hi


def _reduced_phase(omega: float, t, phase: float = 0.0):
    """(hi, lo) with hi + lo = omega*t + phase (mod 2 pi) to ~1e-32 relative; |hi| <~ pi."""
    t = np.asarray(t, dtype=float)
    p, pe = _two_prod(np.float64(omega), t)
    s, se = _two_sum(p, np.float64(phase))
    se = se + pe
    k = np.rint(s / _TWO_PI)
    kh, kl = _two_prod(k, np.float64(_TWO_PI))
    r = s - kh  # exact (Sterbenz) for the nearest k
    small = (se - kl) - k * _TWO_PI_LO
    return _two_sum(r, small)


def _sin_cos(omega: float, t, phase: float = 0.0):
    """sin and cos of omega*t + phase with the phase reduced accurately."""
    hi, lo = _reduced_phase(omega, t, phase)
    sh, ch = np.sin(hi), np.cos(hi)
    return sh + ch * lo, ch - sh * lo


def _sin_range(theta, width):
    """Enclosure [lo, hi] of sin over [theta, theta + width] (arrays; |theta| <~ pi, width >= 0).

    Padded by the rounding of the arguments (relative, so a tiny phase keeps a tiny enclosure).
    """
    a = np.asarray(theta, float)
    width = np.asarray(width, float)
    b = a + width
    full = width >= _TWO_PI
    h = 0.5 * _PI

    def has(p):
        return (a <= p) & (b >= p)

    has_max = full | has(h) | has(h + _TWO_PI) | has(h - _TWO_PI)
    has_min = full | has(-h) | has(3 * h) | has(-h + 2 * _TWO_PI)
    sa, sb = np.sin(a), np.sin(b)
    pad = 4 * _EPS * (np.abs(a) + np.abs(b) + np.maximum(np.abs(sa), np.abs(sb))) + 1e-300
    hi = np.where(has_max, 1.0, np.minimum(1.0, np.maximum(sa, sb) + pad))
    lo = np.where(has_min, -1.0, np.maximum(-1.0, np.minimum(sa, sb) - pad))
    return lo, hi


def _imul(alo, ahi, blo, bhi):
    """Interval product (arrays); 0 * inf counts as 0 (an exact zero factor)."""
    with np.errstate(invalid="ignore"):
        p = np.stack([alo * blo, alo * bhi, ahi * blo, ahi * bhi])
    p = np.where(np.isnan(p), 0.0, p)
    return p.min(axis=0), p.max(axis=0)


# ----------------------------------------------------------------------------------------------
# exponential-kernel building blocks (all factors exp(-x) with x >= 0: no overflow)
# ----------------------------------------------------------------------------------------------
def _phi1D(lam: float, D):
    """int_0^D exp(-lam u) du = (1 - exp(-lam D)) / lam, accurate for every lam*D >= 0."""
    D = np.asarray(D, float)
    if lam == 0.0:
        return D.copy()
    with np.errstate(over="ignore", invalid="ignore"):
        return -np.expm1(-lam * D) / lam


_INV_FACT = tuple(1.0 / math.factorial(k) for k in range(23))
_INV_FACT_PHI1 = _INV_FACT[21:0:-1]  # 1/21!, ..., 1/1!: the Horner coefficients of phi1 (Sine)

# psi(x) = (1 - e^{-x}(1 + x)) / x^2 = sum_j (-1)^j (j+1)/(j+2)! x^j
_PSI_COEF = [(-1) ** j * (j + 1) / math.factorial(j + 2) for j in range(22)]


def _psiD(lam: float, D):
    """int_0^D exp(-lam u) (u / D) du (0 for D = 0), accurate for every lam*D >= 0."""
    D = np.asarray(D, float)
    if lam == 0.0:
        return 0.5 * D
    out = np.zeros_like(D)
    with np.errstate(over="ignore", invalid="ignore"):
        x = lam * D
        small = x < 1.0
        if np.any(small):
            xs = x[small]
            acc = np.full_like(xs, _PSI_COEF[-1])
            for c in reversed(_PSI_COEF[:-1]):
                acc = acc * xs + c
            out[small] = D[small] * acc
        big = ~small
        if np.any(big):
            xl = x[big]
            ex = np.exp(-xl)
            num = -np.expm1(-xl) - np.where(xl > 800.0, 0.0, xl * ex)
            out[big] = num / (lam * xl)
    return out


def _phi1(lam: float, D: float) -> float:
    """``_phi1D`` for one float D."""
    if lam == 0.0:
        return D
    return -math.expm1(-lam * D) / lam


_PSI_REV = tuple(reversed(_PSI_COEF[:-1]))


def _psi(lam: float, D: float) -> float:
    """``_psiD`` for one float D."""
    if lam == 0.0:
        return 0.5 * D
    x = lam * D
    if x < 1.0:
        acc = _PSI_COEF[-1]
        for c in _PSI_REV:
            acc = acc * x + c
        return D * acc
    num = -math.expm1(-x) - (0.0 if x > 800.0 else x * math.exp(-x))
    return num / (lam * x)


def _linear_pieces_exp(ta, tb, va, vb, t_end: float, lam: float) -> float:
    """sum over pieces of int_{ta}^{tb} exp(-lam (t_end - s)) v(s) ds, v linear from va to vb.

    A few pieces (the solver's windows) in plain floats, many with numpy.
    """
    if len(ta) <= 16:
        parts = []
        for a, b, u, v in zip(ta, tb, va, vb):
            D = b - a
            local = v * _phi1(lam, D) - (v - u) * _psi(lam, D)
            if lam != 0.0:
                local = local * math.exp(-lam * (t_end - b))
            parts.append(local)
        return math.fsum(parts)
    ta = np.asarray(ta, float)
    tb = np.asarray(tb, float)
    va = np.asarray(va, float)
    vb = np.asarray(vb, float)
    if ta.size == 0:
        return 0.0
    D = tb - ta
    local = vb * _phi1D(lam, D) - (vb - va) * _psiD(lam, D)
    if lam != 0.0:
        with np.errstate(over="ignore"):
            local = local * np.exp(-lam * (t_end - tb))
    return math.fsum(local.tolist())


def _geometric_periods(lam: float, T: float, k: int) -> float:
    """sum_{j=0}^{k-1} exp(-lam j T)."""
    if k <= 0:
        return 0.0
    if lam == 0.0:
        return float(k)
    den = math.expm1(-lam * T)
    if den == 0.0:  # pragma: no cover - lam*T below ~1e-308
        return float(k)
    return math.expm1(-lam * T * k) / den


def _periodic_exp_integral(T: float, local, t0: float, t1: float, lam: float) -> float:
    """exp_integral of a T-periodic signal from its one-period version ``local(a, b, lam)``, 0<=a<=b<=T."""
    D = t1 - t0
    s0 = math.fmod(t0, T)
    head_len = T - s0
    if D <= head_len:
        return local(s0, s0 + D, lam)
    head = local(s0, T, lam)
    rest = D - head_len
    k = int(math.floor(rest / T))
    tail_len = rest - k * T
    if tail_len < 0.0:
        k -= 1
        tail_len = rest - k * T
    if tail_len > T:  # rounding
        k += 1
        tail_len = max(0.0, rest - k * T)
    one = local(0.0, T, lam) if k > 0 else 0.0
    tail = local(0.0, tail_len, lam) if tail_len > 0 else 0.0
    if lam == 0.0:
        return math.fsum([head, one * k, tail])
    w_head = math.exp(-lam * (tail_len + k * T))
    w_full = math.exp(-lam * tail_len)
    return math.fsum([w_head * head, w_full * one * _geometric_periods(lam, T, k), tail])


# ----------------------------------------------------------------------------------------------
# adaptive Gauss--Kronrod (G10, K21; QUADPACK qk21 constants)
# ----------------------------------------------------------------------------------------------
_XK_POS = np.array([
    0.995657163025808080735527280689003, 0.973906528517171720077964012084452,
    0.930157491355708226001207180059508, 0.865063366688984510732096688423493,
    0.780817726586416897063717578345042, 0.679409568299024406234327365114874,
    0.562757134668604683339000099272694, 0.433395394129247190799265943165784,
    0.294392862701460198131126603103866, 0.148874338981631210884826001129720,
])
_WK_POS = np.array([
    0.011694638867371874278064396062192, 0.032558162307964727478818972459390,
    0.054755896574351996031381300244580, 0.075039674810919952767043140916190,
    0.093125454583697605535065465083366, 0.109387158802297641899210590325805,
    0.123491976262065851077958109831074, 0.134709217311473325928054001771707,
    0.142775938577060080797094273138717, 0.147739104901338491374841515972068,
])
_WK_0 = 0.149445554002916905664936468389821
_WG_POS = np.array([
    0.066671344308688137593568809893332, 0.149451349150580593145776339657697,
    0.219086362515982043995534934228163, 0.269266719309996355091226921569469,
    0.295524224714752870173892994651338,
])
_NODES = np.concatenate([-_XK_POS, [0.0], _XK_POS[::-1]])
_WK = np.concatenate([_WK_POS, [_WK_0], _WK_POS[::-1]])
_WG = np.zeros(21)
for _i, _j in enumerate(range(1, 10, 2)):
    _WG[_j] = _WG_POS[_i]
    _WG[20 - _j] = _WG_POS[_i]
del _i, _j


def _gk21(r, a, b, kernel, to_s):
    """K21, G10, int |f|, variation of r over the nodes, int |kernel| on each piece; f = kernel * r(to_s)."""
    c = 0.5 * (a + b)
    h = 0.5 * (b - a)
    x = c[:, None] + h[:, None] * _NODES[None, :]
    sx = x if to_s is None else to_s(x)
    rv = np.asarray(r(sx.ravel()), float).reshape(x.shape)
    if kernel is None:
        fx = rv
        kmass = 2.0 * h
    else:
        kv = kernel(x)
        fx = kv * rv
        kmass = h * (np.abs(kv) @ _WK)
    K = h * (fx @ _WK)
    G = h * (fx @ _WG)
    A = h * (np.abs(fx) @ _WK)
    tv = np.abs(np.diff(rv, axis=1)).sum(axis=1)
    return K, G, A, tv, kmass


def _gk_adaptive(r, edges, kernel=None, to_s=None, rtol: float = 1e-14, max_evals: int = 4_000_000,
                 max_rounds: int = 300) -> float:
    """int kernel(x) r(to_s(x)) dx over [edges[0], edges[-1]], subdividing the pieces between ``edges``.

    A piece is accepted when |K21 - G10| <= rtol * max(int_piece |f|, int |f| * width / total width)
    or when |K21 - G10| is below the rounding floor 8 eps |s| |r'| int_piece |kernel| that the
    time axis itself imposes (r is only known at doubles; s is the time argument of r).
    |K21 - G10| overestimates the K21 error by orders of magnitude for smooth integrands, so the
    returned value is typically accurate to a few ulps of int |f|.  When ``max_evals`` integrand
    evaluations do not suffice (e.g. millions of oscillations in the window) a RuntimeWarning
    gives the estimated error.
    """
    edges = np.unique(np.asarray(edges, float))
    if edges.size < 2:
        return 0.0
    W = float(edges[-1] - edges[0])
    a, b = edges[:-1], edges[1:]
    parts: list[float] = []
    abs_done = 0.0
    evals = 0
    for _ in range(max_rounds):
        K, G, A, tv, kmass = _gk21(r, a, b, kernel, to_s)
        evals += 21 * a.size
        err = np.abs(K - G)
        if not (np.all(np.isfinite(K)) and np.all(np.isfinite(A))):
            raise ParameterError("signal", "finite values on the integration window", "a non-finite integrand")
        est = abs_done + float(A.sum())
        w = b - a
        thr = rtol * np.maximum(A, est * w / W)
        if to_s is None:
            smax = np.maximum(np.abs(a), np.abs(b))
        else:
            smax = np.maximum(np.abs(to_s(a)), np.abs(to_s(b)))
        floor = 8.0 * _EPS * smax * (tv / w) * kmass
        tiny = w <= 64 * _EPS * np.maximum(np.abs(a), np.abs(b))
        ok = (err <= thr) | (err <= floor) | tiny
        if evals + 42 * int(np.count_nonzero(~ok)) > max_evals:
            bad = float(err[~ok].sum())
            warnings.warn(f"exp_integral: adaptive quadrature stopped after {evals} evaluations with an estimated "
                          f"error {bad:.3g} (int |f| ~ {est:.3g}); split the window", RuntimeWarning, stacklevel=4)
            ok[:] = True
        parts.extend(K[ok].tolist())
        abs_done += float(A[ok].sum())
        if np.all(ok):
            break
        a, b = a[~ok], b[~ok]
        m = 0.5 * (a + b)
        a, b = np.concatenate([a, m]), np.concatenate([m, b])
    else:  # pragma: no cover - max_rounds exhausted
        K = _gk21(r, a, b, kernel, to_s)[0]
        parts.extend(K.tolist())
    return math.fsum(parts)


def _kernel_quad(rfun, t0: float, t1: float, lam: float, splits) -> float:
    """int_{t0}^{t1} exp(-lam (t1 - s)) r(s) ds by adaptive Gauss--Kronrod.

    On [max(t0, t1/2), t1] the rule works in u = t1 - s, which keeps the kernel exp(-lam u)
    exact at every node however large lam is (the nodes are small numbers near u = 0,
    where the kernel lives); below t1/2 it works in s, which keeps the nodes of r exact far
    from t1 (there the kernel is <= exp(-lam t1/2), so its node sensitivity lam*s*kernel is
    harmless).  ``splits`` are times in (t0, t1) where to split; the kernel adds
    u = m/lam, m = 1/4 .. 1024.
    """
    splits = np.asarray(splits, float)
    if lam > 0:
        splits = np.concatenate([splits, t1 - np.array([0.25, 0.5, 1, 2, 4, 8, 16, 32, 64, 128, 256, 512, 1024])
                                 / lam])
    splits = splits[(splits > t0) & (splits < t1)]
    mid = max(t0, 0.5 * t1)
    parts = []
    if mid > t0:
        es = np.unique(np.concatenate([[t0, mid], splits[splits < mid]]))
        ks = None
        if lam > 0:
            def ks(x):
                with np.errstate(over="ignore", under="ignore"):
                    return np.exp(-lam * (t1 - x))
        parts.append(_gk_adaptive(rfun, es, kernel=ks))
    D = t1 - mid
    eu = np.unique(np.concatenate([[0.0, D], t1 - splits[splits > mid]]))
    eu = eu[(eu >= 0.0) & (eu <= D)]
    ku = None
    if lam > 0:
        def ku(u):
            with np.errstate(over="ignore", under="ignore"):
                return np.exp(-lam * u)
    parts.append(_gk_adaptive(rfun, eu, kernel=ku, to_s=lambda u: t1 - u))
    return math.fsum(parts)


# ----------------------------------------------------------------------------------------------
# branch and bound for rigorous suprema
# ----------------------------------------------------------------------------------------------
def _bb_sup(upper, value, a, b, *, fixed_ub: float, tol: float, max_levels: int, max_pieces: int,
            rtol: float = 0.0) -> float:
    """A rigorous upper bound of sup over the pieces [a_i, b_i] of a function.

    ``upper(a, b)`` gives a rigorous upper bound on each piece, ``value(t)`` attained values
    (witnesses).  ``fixed_ub`` is a bound for parts of the domain not covered by the pieces.
    Pieces whose bound is within ``tol + rtol * |best witness|`` of the best witness are not
    refined further.
    """
    a = np.asarray(a, float)
    b = np.asarray(b, float)
    best = float(np.max(value(np.concatenate([a, b, 0.5 * (a + b)]))))
    result = fixed_ub
    for _ in range(max_levels):
        ub = upper(a, b)
        thr = max(best + tol + rtol * abs(best), fixed_ub)
        keep = ub > thr
        if np.any(~keep):
            result = max(result, float(ub[~keep].max()))
        a, b, ub = a[keep], b[keep], ub[keep]
        if a.size == 0:
            return result
        if a.size > max_pieces or np.all(b - a <= 8 * _EPS * np.maximum(1.0, np.abs(b))):
            return max(result, float(ub.max()))
        m = 0.5 * (a + b)
        best = max(best, float(np.max(value(m))))
        a, b = np.concatenate([a, m]), np.concatenate([m, b])
    return max(result, float(np.max(upper(a, b))))


# ----------------------------------------------------------------------------------------------
# the interface
# ----------------------------------------------------------------------------------------------
class Signal(ABC):
    """An input signal r(t) defined for t >= 0.

    Times must be finite and >= 0 (else ``ParameterError`` naming ``t``).  Evaluation is
    vectorised: a scalar gives a float, an array an array of the same shape.
    """

    kind: str = ""

    # --- evaluation ------------------------------------------------------------------------
    # A valid float time (the solvers' hot path: thousands of calls) goes straight to the
    # plain-float ``_eval_scalar`` / ``_deriv_scalar``; everything else through ``_times``.
    def __call__(self, t):
        """r(t): float for a scalar t, ndarray for an array t."""
        if isinstance(t, float) and 0.0 <= t < math.inf:
            return self._eval_scalar(float(t))
        arr, scalar = _times("t", t)
        return _out(np.asarray(self._eval(arr), float), scalar)

    def sample(self, t):
        """Alias of ``__call__`` (r at every time of ``t``)."""
        return self(t)

    def derivative(self, t):
        """Right derivative r'(t+) (vectorised)."""
        if isinstance(t, float) and 0.0 <= t < math.inf:
            return self._deriv_scalar(float(t))
        arr, scalar = _times("t", t)
        return _out(np.asarray(self._deriv(arr), float), scalar)

    @abstractmethod
    def _eval(self, t: np.ndarray) -> np.ndarray: ...

    @abstractmethod
    def _deriv(self, t: np.ndarray) -> np.ndarray: ...

    def _eval_scalar(self, t: float) -> float:
        """r(t) for one valid float t (subclasses override with plain-float code)."""
        return float(np.asarray(self._eval(np.asarray(t)), float))

    def _deriv_scalar(self, t: float) -> float:
        """r'(t+) for one valid float t (subclasses override with plain-float code)."""
        return float(np.asarray(self._deriv(np.asarray(t)), float))

    # --- what it states --------------------------------------------------------------------
    @property
    @abstractmethod
    def lipschitz(self) -> float:
        """sup over t >= 0 of |r'| (the Lipschitz constant; math.inf when r jumps)."""

    def lipschitz_on(self, t0, t1) -> float:
        """A rigorous upper bound of the Lipschitz constant of r on the window [t0, t1).

        For continuous r this is a bound of |r'| on [t0, t1]; a jump strictly inside
        (t0, t1) gives math.inf, a jump exactly at t1 is not counted (r is right-continuous,
        so the window between two consecutive breakpoints gets its finite bound).
        ``t1`` may be math.inf; ``t0 == t1`` bounds |r'(t0+)|.
        """
        if not (isinstance(t0, float) and isinstance(t1, float) and 0.0 <= t0 < math.inf and t0 <= t1):
            t0, t1 = _interval(t0, t1, allow_inf=True)
        return float(self._lipschitz_on(float(t0), float(t1)))

    def _lipschitz_on(self, t0: float, t1: float) -> float:
        return self.lipschitz

    def derivative_bounds(self, t0, t1) -> tuple[float, float]:
        """A rigorous enclosure (lo, hi) of r'(t+) for t in the window [t0, t1).

        Same window convention as ``lipschitz_on``: a jump strictly inside (t0, t1) gives
        (lo, inf) for a jump up and (-inf, hi) for a jump down (r' as a measure); a jump at
        t1 is not counted.  ``t1`` may be math.inf; ``t0 == t1`` encloses r'(t0+).
        """
        if not (isinstance(t0, float) and isinstance(t1, float) and 0.0 <= t0 < math.inf and t0 <= t1):
            t0, t1 = _interval(t0, t1, allow_inf=True)
        lo, hi = self._derivative_bounds(float(t0), float(t1))
        return (float(lo), float(hi))

    def _derivative_bounds(self, t0: float, t1: float) -> tuple[float, float]:
        L = self._lipschitz_on(t0, t1)
        return (-L, L)

    def monotonicity_breaks(self, t0, t1) -> np.ndarray:
        """Sorted times in (t0, t1) where the sign of r' changes (to or from 0 counts), where known.

        Sine: its extrema; PiecewiseLinearSignal and Step: the knots where the slope changes
        sign; Sum: the union over its terms (a hint, not the sum's own extrema);
        SaturatingBurst and CallableSignal: none listed (use ``derivative_bounds``).
        """
        t0, t1 = _interval(t0, t1)
        out = np.unique(np.asarray(self._monotonicity_breaks(t0, t1), float))
        return out[(out > t0) & (out < t1)]

    def _monotonicity_breaks(self, t0: float, t1: float) -> np.ndarray:
        return np.empty(0)

    @property
    @abstractmethod
    def bounds(self) -> tuple[float, float]:
        """(inf, sup) of r over t >= 0."""

    @property
    def period(self) -> float | None:
        """The period T (r(t + T) = r(t) for all t >= 0), or None."""
        return None

    @property
    def limit(self) -> float | None:
        """lim_{t -> inf} r(t) when it exists (None when it does not or is not established)."""
        return None

    @property
    def _is_constant(self) -> bool:
        return False

    def validate_until(self, t_end) -> None:
        """Check the signal's declarations on [0, t_end] (the solvers call it with their horizon).

        A no-op for the closed-form signals (checked at construction); ``CallableSignal``
        extends its sampled checks, ``Sum`` asks its terms.
        """

    # --- breakpoints -----------------------------------------------------------------------
    def breakpoints(self, t0, t1) -> np.ndarray:
        """Sorted times in the open interval (t0, t1) where r or r' is discontinuous."""
        t0, t1 = _interval(t0, t1, allow_inf=True)
        if math.isinf(t1) and self.period is not None and self._bp_one_period().size:
            raise ParameterError("t1", "a finite time (a periodic signal has infinitely many breakpoints)", t1)
        bp = np.asarray(self._breakpoints(t0, t1), float)
        bp = np.unique(bp)
        return bp[(bp > t0) & (bp < t1)]

    def _breakpoints(self, t0: float, t1: float) -> np.ndarray:
        return np.empty(0)

    def _bp_one_period(self) -> np.ndarray:
        return np.empty(0)

    def next_breakpoint(self, t) -> float:
        """The first breakpoint strictly after t (math.inf if there is none)."""
        t = finite_float("t", t, nonnegative=True)
        return float(self._next_breakpoint(t))

    def _next_breakpoint(self, t: float) -> float:
        bp = self._breakpoints(t, math.inf)
        bp = np.asarray(bp, float)
        bp = bp[bp > t]
        return float(bp.min()) if bp.size else math.inf

    # --- integrals -------------------------------------------------------------------------
    def integral(self, t0, t1) -> float:
        """int_{t0}^{t1} r(s) ds, 0 <= t0 <= t1."""
        if isinstance(t0, float) and isinstance(t1, float) and 0.0 <= t0 <= t1 < math.inf:
            t0, t1 = float(t0), float(t1)
        else:
            t0, t1 = _interval(t0, t1)
        if t1 == t0:
            return 0.0
        return float(self._exp_integral(t0, t1, 0.0))

    def exp_integral(self, t0, t1, lam) -> float:
        """int_{t0}^{t1} exp(-lam (t1 - s)) r(s) ds for lam >= 0 (lam = 0 is ``integral``)."""
        if (isinstance(t0, float) and isinstance(t1, float) and isinstance(lam, float)
                and 0.0 <= t0 <= t1 < math.inf and 0.0 <= lam < math.inf):
            t0, t1, lam = float(t0), float(t1), float(lam)
        else:
            t0, t1 = _interval(t0, t1)
            lam = _lam(lam)
        if t1 == t0:
            return 0.0
        return float(self._exp_integral(t0, t1, lam))

    @abstractmethod
    def _exp_integral(self, t0: float, t1: float, lam: float) -> float: ...

    # --- serialisation, algebra ------------------------------------------------------------
    @abstractmethod
    def to_dict(self) -> dict:
        """{"kind": ..., parameters...}, JSON-serialisable; ``signal_from_dict`` inverts it."""

    def __add__(self, other) -> "Sum":
        other = _as_signal(other)
        left = list(self.terms) if isinstance(self, Sum) else [self]
        right = list(other.terms) if isinstance(other, Sum) else [other]
        return Sum(left + right)

    def __radd__(self, other) -> "Sum":
        other = _as_signal(other)
        return other.__add__(self)

    def __eq__(self, other) -> bool:
        return type(self) is type(other) and self.to_dict() == other.to_dict()

    def __hash__(self) -> int:
        return hash(json.dumps(self.to_dict(), sort_keys=True))

    def __repr__(self) -> str:
        body = ", ".join(f"{k}={v!r}" for k, v in self.to_dict().items() if k != "kind")
        return f"{type(self).__name__}({body})"


def _as_signal(other) -> Signal:
    if isinstance(other, Signal):
        return other
    if isinstance(other, (Real, np.floating, np.integer)) and not isinstance(other, bool):
        return Constant(other)
    raise ParameterTypeError("other", "a Signal or a real number", other)


# ----------------------------------------------------------------------------------------------
# Constant
# ----------------------------------------------------------------------------------------------
class Constant(Signal):
    """r(t) = value."""

    kind = "constant"

    def __init__(self, value):
        self.value = finite_float("value", value)

    def _eval(self, t):
        return np.full(t.shape, self.value)

    def _deriv(self, t):
        return np.zeros(t.shape)

    def _eval_scalar(self, t):
        return self.value

    def _deriv_scalar(self, t):
        return 0.0

    @property
    def lipschitz(self) -> float:
        return 0.0

    def _lipschitz_on(self, t0, t1):
        return 0.0

    def _derivative_bounds(self, t0, t1):
        return (0.0, 0.0)

    @property
    def bounds(self):
        return (self.value, self.value)

    @property
    def limit(self):
        return self.value

    @property
    def _is_constant(self):
        return True

    def _exp_integral(self, t0, t1, lam):
        return self.value * _phi1(lam, t1 - t0)

    def to_dict(self):
        return {"kind": self.kind, "value": self.value}


# ----------------------------------------------------------------------------------------------
# Step
# ----------------------------------------------------------------------------------------------
class Step(Signal):
    """``initial`` for t < t0, ``value`` for t >= t0 + rise, linear in between when rise > 0.

    With rise == 0 the step is a jump at t0 (right-continuous: r(t0) = value), its
    Lipschitz constant is math.inf and t0 is a breakpoint.  The paper's Case 1 (Fig. 3)
    is ``Step(2, 0.1)`` (= :meth:`paper_fig3`).
    """

    kind = "step"

    def __init__(self, value, t0, rise=0.0, initial=0.0):
        self.value = finite_float("value", value)
        self.t0 = finite_float("t0", t0, nonnegative=True)
        self.rise = finite_float("rise", rise, nonnegative=True)
        self.initial = finite_float("initial", initial)
        self._slope = (self.value - self.initial) / self.rise if self.rise > 0 else 0.0
        if not math.isfinite(self._slope):
            raise ParameterError("rise", "a rise long enough for a finite slope (value - initial)/rise", rise)

    @classmethod
    def paper_fig3(cls) -> "Step":
        """The paper's Case 1: r = R = 2 applied at t = 0.1 s."""
        return cls(2.0, 0.1)

    @property
    def _jumps(self) -> bool:
        return self.rise == 0.0 and self.t0 > 0.0 and self.value != self.initial

    @property
    def _is_constant(self):
        return self.value == self.initial or (self.t0 == 0.0 and self.rise == 0.0)

    def _pieces(self):
        """(start, end, value at start, value at end) of the linear pieces covering [0, inf)."""
        p = []
        if self.t0 > 0:
            p.append((0.0, self.t0, self.initial, self.initial))
        if self.rise > 0:
            p.append((self.t0, self.t0 + self.rise, self.initial, self.value))
        p.append((self.t0 + self.rise, math.inf, self.value, self.value))
        return p

    def _eval(self, t):
        out = np.where(t < self.t0, self.initial, self.value)
        if self.rise > 0:
            ramp = (t >= self.t0) & (t < self.t0 + self.rise)
            out = np.where(ramp, self.initial + (self.value - self.initial) * ((t - self.t0) / self.rise), out)
        return out

    def _deriv(self, t):
        if self.rise > 0:
            return np.where((t >= self.t0) & (t < self.t0 + self.rise), self._slope, 0.0)
        return np.zeros(t.shape)

    def _eval_scalar(self, t):
        if t < self.t0:
            return self.initial
        if self.rise > 0 and t < self.t0 + self.rise:
            return self.initial + (self.value - self.initial) * ((t - self.t0) / self.rise)
        return self.value

    def _deriv_scalar(self, t):
        if self.rise > 0 and self.t0 <= t < self.t0 + self.rise:
            return self._slope
        return 0.0

    @property
    def lipschitz(self) -> float:
        if self._jumps:
            return math.inf
        return abs(self._slope) if self.rise > 0 and self.t0 + self.rise > 0 else 0.0

    def _lipschitz_on(self, t0, t1):
        if self._jumps:
            return math.inf if t0 < self.t0 < t1 else 0.0
        if self.rise == 0.0:
            return 0.0
        a, b = self.t0, self.t0 + self.rise
        hit = (t0 < b and t1 > a) if t1 > t0 else (a <= t0 < b)
        return abs(self._slope) if hit else 0.0

    def _derivative_bounds(self, t0, t1):
        if self._jumps:
            if t0 < self.t0 < t1:
                return (0.0, math.inf) if self.value > self.initial else (-math.inf, 0.0)
            return (0.0, 0.0)
        if self.rise == 0.0 or self.value == self.initial:
            return (0.0, 0.0)
        a, b = self.t0, self.t0 + self.rise
        if t1 > t0:
            on_ramp = t0 < b and t1 > a
            off_ramp = t0 < a or t1 > b
        else:
            on_ramp = a <= t0 < b
            off_ramp = not on_ramp
        vals = ([self._slope] if on_ramp else []) + ([0.0] if off_ramp else [])
        return (min(vals), max(vals))

    @property
    def bounds(self):
        if self.t0 == 0.0 and self.rise == 0.0:
            return (self.value, self.value)
        return (min(self.initial, self.value), max(self.initial, self.value))

    @property
    def limit(self):
        return self.value

    def _breakpoints(self, t0, t1):
        if self.value == self.initial:
            return np.empty(0)
        if self.rise == 0.0:
            return np.array([self.t0]) if self.t0 > 0 else np.empty(0)
        return np.array([self.t0, self.t0 + self.rise])

    def _exp_integral(self, t0, t1, lam):
        ta, tb, va, vb = [], [], [], []
        for (pa, pb, qa, qb) in self._pieces():
            lo, hi = max(pa, t0), min(pb, t1)
            if hi <= lo:
                continue
            if qa == qb:
                ua = ub = qa
            else:  # the ramp
                ua = self.initial + (self.value - self.initial) * ((lo - self.t0) / self.rise)
                ub = self.initial + (self.value - self.initial) * ((hi - self.t0) / self.rise)
            ta.append(lo)
            tb.append(hi)
            va.append(ua)
            vb.append(ub)
        return _linear_pieces_exp(ta, tb, va, vb, t1, lam)

    def to_dict(self):
        return {"kind": self.kind, "value": self.value, "t0": self.t0, "rise": self.rise, "initial": self.initial}


# ----------------------------------------------------------------------------------------------
# Sine
# ----------------------------------------------------------------------------------------------
class Sine(Signal):
    """offset + amplitude * sin(omega t + phase), omega > 0 (rad/s).

    The paper's Case 3 (Fig. 5) is A0 + A sin(omega t + phi) with A0 = 1.1, A = 1,
    phi = -pi/2 (:meth:`paper_fig5`); period 2 pi / omega.
    """

    kind = "sine"

    def __init__(self, offset, amplitude, omega, phase=0.0):
        self.offset = finite_float("offset", offset)
        self.amplitude = finite_float("amplitude", amplitude)
        self.omega = finite_float("omega", omega, positive=True)
        self.phase = finite_float("phase", phase)

    @classmethod
    def from_hz(cls, offset, amplitude, hz, phase=0.0) -> "Sine":
        """The sine of frequency ``hz`` (omega = 2 pi hz)."""
        hz = finite_float("hz", hz, positive=True)
        return cls(offset, amplitude, 2.0 * math.pi * hz, phase)

    @classmethod
    def paper_fig5(cls, hz: float = 1.0) -> "Sine":
        """The paper's Case 3: 1.1 + sin(2 pi hz t - pi/2) (hz in PAPER_FIG5_HZ)."""
        return cls.from_hz(1.1, 1.0, hz, -math.pi / 2)

    @property
    def _is_constant(self):
        return self.amplitude == 0.0

    def _eval(self, t):
        s, _ = _sin_cos(self.omega, t, self.phase)
        return self.offset + self.amplitude * s

    def _deriv(self, t):
        _, c = _sin_cos(self.omega, t, self.phase)
        return (self.amplitude * self.omega) * c

    def _eval_scalar(self, t):
        hi, lo = _reduced_phase_scalar(self.omega, t, self.phase)
        return self.offset + self.amplitude * (math.sin(hi) + math.cos(hi) * lo)

    def _deriv_scalar(self, t):
        hi, lo = _reduced_phase_scalar(self.omega, t, self.phase)
        return (self.amplitude * self.omega) * (math.cos(hi) - math.sin(hi) * lo)

    @property
    def lipschitz(self) -> float:
        return abs(self.amplitude) * self.omega

    def _lipschitz_on(self, t0, t1):
        L = abs(self.amplitude) * self.omega
        if L == 0.0 or math.isinf(t1):
            return L
        width = self.omega * (t1 - t0)
        if width >= _PI:
            return L
        hi, lo = _reduced_phase_scalar(self.omega, t0, self.phase)
        # max |cos| over [theta, theta + width] is at an end unless a multiple of pi lies inside
        th = hi + lo
        a = math.fmod(th, _PI)
        if a < 0:
            a += _PI
        b = a + width
        if a <= 8 * _EPS or b >= _PI - 8 * _EPS * (1 + b):
            return L
        m = max(abs(math.cos(a)), abs(math.cos(b)))
        return min(L, L * (m + 16 * _EPS * (1 + b)))

    def _derivative_bounds(self, t0, t1):
        L = abs(self.amplitude) * self.omega
        if L == 0.0:
            return (0.0, 0.0)
        if math.isinf(t1):
            return (-L, L)
        hi, lo = _reduced_phase_scalar(self.omega, t0, self.phase)
        clo, chi = _sin_range_scalar(hi + lo + 0.5 * _PI, self.omega * (t1 - t0))
        k = self.amplitude * self.omega
        a, b = k * clo, k * chi
        lo_, hi_ = min(a, b), max(a, b)
        pad = 8 * _EPS * L
        return (max(-L, lo_ - pad), min(L, hi_ + pad))

    def _monotonicity_breaks(self, t0, t1):
        if self.amplitude == 0.0:
            return np.empty(0)
        # extrema: omega t + phase = pi/2 + k pi
        k0 = math.ceil((self.omega * t0 + self.phase - 0.5 * _PI) / _PI) - 1
        k1 = math.floor((self.omega * t1 + self.phase - 0.5 * _PI) / _PI) + 1
        if k1 - k0 > 10_000_000:
            raise ParameterError("t1", "a window with at most 1e7 extrema", t1)
        k = np.arange(k0, k1 + 1, dtype=float)
        return ((0.5 + k) * _PI - self.phase) / self.omega

    @property
    def bounds(self):
        A = abs(self.amplitude)
        return (self.offset - A, self.offset + A)

    @property
    def period(self):
        return 2.0 * math.pi / self.omega

    @property
    def limit(self):
        return self.offset if self.amplitude == 0.0 else None

    def _exp_integral(self, t0, t1, lam):
        D = t1 - t0
        part_o = self.offset * _phi1(lam, D)
        if self.amplitude == 0.0:
            return part_o
        w = self.omega
        x, y = lam * D, w * D
        z = complex(x, y)
        if abs(z) <= 1.0:
            # D * phi1(z), phi1(z) = (1 - e^{-z})/z = sum_k (-z)^k/(k+1)!, Horner from k = 21
            mz = -z
            acc = complex(_INV_FACT[21])
            for c in _INV_FACT_PHI1:
                acc = acc * mz + c
            val = D * acc
        else:
            ha, la = _reduced_phase_scalar(w, t0)
            hb, lb = _reduced_phase_scalar(w, t1)
            yr = (hb - ha) + (lb - la)  # omega*D mod 2 pi, accurate
            ex = math.exp(-x)
            nr = -math.expm1(-x) + ex * 2.0 * math.sin(0.5 * yr) ** 2
            ni = ex * math.sin(yr)
            val = complex(nr, ni) / complex(lam, w)
        sb, cb = _sin_cos_scalar(w, t1, self.phase)
        part_a = self.amplitude * math.fsum([sb * val.real, cb * val.imag])
        return math.fsum([part_o, part_a])

    def to_dict(self):
        return {"kind": self.kind, "offset": self.offset, "amplitude": self.amplitude, "omega": self.omega,
                "phase": self.phase}


# ----------------------------------------------------------------------------------------------
# SaturatingBurst (the Fig. 4 family)
# ----------------------------------------------------------------------------------------------
class SaturatingBurst(Signal):
    """a1 t^n/(h^n + t^n) + a2/sqrt(2 pi sigma^2) exp(-(t - mu)^2/(2 sigma^2)) sin(omega t).

    The paper's Case 2 (Fig. 4): n = 4, h = 0.2, a1 = 2, a2 = 0.1, sigma = 0.1, mu = 0.3,
    omega = 100 (:meth:`paper_fig4`); r -> R_inf = a1.  n > 0 may be any real (t^n for
    t >= 0), h > 0, sigma > 0, omega >= 0.

    ``bounds`` and ``lipschitz`` are *rigorous enclosures* (branch and bound with interval
    arithmetic on each term; a floating-point safety margin of a few ulps is added): the
    returned inf is <= the true inf and the sup >= the true sup, tight to ~1e-12 of
    |a1| + |a2|/sqrt(2 pi sigma^2); ``lipschitz`` is an upper bound of sup |r'| tight to
    ~1e-7 relative (math.inf when n < 1 and a1 != 0: r' is unbounded at t = 0).
    ``lipschitz_on`` is a rigorous bound, tight to ``rtol`` (default 1e-3) relative.
    Integrals use adaptive Gauss--Kronrod quadrature (error ~1e-15 relative to the
    integral of |r| times the kernel).
    """

    kind = "saturating_burst"

    def __init__(self, a1, a2, n, h, sigma, mu, omega):
        self.a1 = finite_float("a1", a1)
        self.a2 = finite_float("a2", a2)
        self.n = finite_float("n", n, positive=True)
        self.h = finite_float("h", h, positive=True)
        self.sigma = finite_float("sigma", sigma, positive=True)
        self.mu = finite_float("mu", mu)
        self.omega = finite_float("omega", omega, nonnegative=True)
        self.c = self.a2 / (self.sigma * math.sqrt(2.0 * math.pi))
        n = self.n
        self._tstar = self.h * ((n - 1.0) / (n + 1.0)) ** (1.0 / n) if n > 1 else 0.0
        sw = self.sigma * self.omega
        self._xstar = self.sigma * math.sqrt(1.0 - sw * sw) if sw < 1.0 else 0.0
        self._cache: dict = {}

    @classmethod
    def paper_fig4(cls) -> "SaturatingBurst":
        return cls(a1=2.0, a2=0.1, n=4.0, h=0.2, sigma=0.1, mu=0.3, omega=100.0)

    @property
    def _is_constant(self):
        return self.a1 == 0.0 and (self.a2 == 0.0 or self.omega == 0.0)

    # --- the terms -----------------------------------------------------------------------
    def _g(self, t):
        t = np.asarray(t, float)
        s = t / self.h
        with np.errstate(over="ignore", divide="ignore", invalid="ignore", under="ignore"):
            low = s <= 1.0
            sn = np.where(low, s, 1.0) ** self.n
            q = np.where(low, 1.0, s) ** (-self.n)
            return np.where(low, sn / (1.0 + sn), 1.0 / (1.0 + q))

    def _gp(self, t):
        """g'(t) (inf at t = 0 when n < 1); t may be inf (-> 0)."""
        t = np.asarray(t, float)
        s = t / self.h
        n = self.n
        with np.errstate(over="ignore", divide="ignore", invalid="ignore", under="ignore"):
            low = s <= 1.0
            sl = np.where(low, s, 1.0)
            sh = np.where(low, 1.0, s)
            gl = sl ** (n - 1.0) / (1.0 + sl ** n) ** 2
            gh = sh ** (-n - 1.0) / (1.0 + sh ** (-n)) ** 2
            out = (n / self.h) * np.where(low, gl, gh)
        return np.where(np.isnan(out), 0.0, out)

    def _G(self, t):
        z = (np.asarray(t, float) - self.mu) / self.sigma
        with np.errstate(over="ignore", under="ignore", invalid="ignore"):
            out = np.exp(-0.5 * z * z)
        return np.where(np.isnan(out), 0.0, out)

    def _eval(self, t):
        s, _ = _sin_cos(self.omega, t)
        return self.a1 * self._g(t) + self.c * self._G(t) * s

    def _deriv(self, t):
        s, co = _sin_cos(self.omega, t)
        z2 = (t - self.mu) / (self.sigma * self.sigma)
        term1 = self.a1 * self._gp(t) if self.a1 != 0.0 else np.zeros(np.shape(t))
        return term1 + self.c * self._G(t) * (self.omega * co - z2 * s)

    # --- interval pieces -----------------------------------------------------------------
    def _gp_range(self, a, b):
        """(min, max) of g' on [a, b] (b may be inf)."""
        ga, gb = self._gp(a), self._gp(b)
        if self.n > 1.0:
            hi = self._gp(np.clip(self._tstar, a, b))
        else:
            hi = ga
        return np.minimum(ga, gb), hi

    def _G_range(self, a, b):
        Ga, Gb = self._G(a), self._G(b)
        return np.minimum(Ga, Gb), self._G(np.clip(self.mu, a, b))

    def _env_sup(self, a, b):
        """sup over [a, b] of G(t) sqrt(omega^2 + ((t - mu)/sigma^2)^2) (exact: unimodal in |t - mu|)."""
        mu = self.mu
        xlo = np.where(b < mu, mu - b, np.where(a > mu, a - mu, 0.0))
        xhi = np.maximum(np.abs(mu - a), np.abs(b - mu))
        xs = np.clip(self._xstar, xlo, xhi)
        s2 = self.sigma * self.sigma
        with np.errstate(over="ignore", under="ignore", invalid="ignore"):
            out = np.exp(-0.5 * (xs / self.sigma) ** 2) * np.sqrt(self.omega ** 2 + (xs / s2) ** 2)
        return np.where(np.isnan(out), 0.0, out)

    def _dphase(self, a, b):
        hi, lo = _reduced_phase(self.omega, a)
        return hi + lo, self.omega * (b - a)

    def _dr_enclosure(self, a, b):
        """Rigorous [lo, hi] of r' on each piece [a, b] (b may be inf)."""
        a = np.asarray(a, float)
        b = np.asarray(b, float)
        glo, ghi = self._gp_range(a, b)
        env = (abs(self.a1) * ghi if self.a1 != 0.0 else 0.0) + abs(self.c) * self._env_sup(a, b)
        env = np.broadcast_to(np.asarray(env, float), a.shape)
        lo, hi = -env, env
        fin = np.isfinite(b)
        if np.any(fin):
            af, bf = a[fin], b[fin]
            th, wd = self._dphase(af, bf)
            slo, shi = _sin_range(th, wd)
            clo, chi = _sin_range(th + 0.5 * _PI, wd)
            s2 = self.sigma * self.sigma
            zlo, zhi = (af - self.mu) / s2, (bf - self.mu) / s2
            plo, phi_ = _imul(zlo, zhi, slo, shi)
            Plo, Phi = self.omega * clo - phi_, self.omega * chi - plo
            Glo, Ghi = self._G_range(af, bf)
            t2lo, t2hi = _imul(Glo, Ghi, Plo, Phi)
            t2lo, t2hi = _imul(np.full(af.shape, self.c), np.full(af.shape, self.c), t2lo, t2hi)
            t1lo, t1hi = _imul(np.full(af.shape, self.a1), np.full(af.shape, self.a1), glo[fin], ghi[fin])
            with np.errstate(invalid="ignore"):
                nlo, nhi = t1lo + t2lo, t1hi + t2hi
            lo = lo.copy()
            hi = hi.copy()
            lo[fin] = np.fmax(lo[fin], nlo)
            hi[fin] = np.fmin(hi[fin], nhi)
        with np.errstate(invalid="ignore"):
            pad = 64 * _EPS * (np.abs(lo) + np.abs(hi)) + 1e-300
            lo, hi = lo - pad, hi + pad
        return np.where(np.isnan(lo), -np.inf, lo), np.where(np.isnan(hi), np.inf, hi)

    def _dr_upper(self, a, b):
        """Rigorous upper bound of |r'| on each piece [a, b] (b may be inf)."""
        lo, hi = self._dr_enclosure(a, b)
        return np.maximum(np.abs(lo), np.abs(hi))

    def _derivative_bounds(self, t0, t1, rtol=1e-3):
        if t1 == t0:
            d = float(self._deriv(np.array([t0]))[0])
            if not math.isfinite(d):  # r'(0+) = sign(a1) inf when n < 1: as on any window starting at 0
                return (0.0, math.inf) if d > 0 else (-math.inf, 0.0)
            pad = 64 * _EPS * abs(d) + 1e-300
            return (d - pad, d + pad)
        T = self._tail_start()
        fixed_lo, fixed_hi = math.inf, -math.inf
        hi_end = t1
        if t1 > T:
            lo_tail = max(t0, T)
            flo, fhi = self._dr_enclosure(np.array([lo_tail]), np.array([t1]))
            fixed_lo, fixed_hi = float(flo[0]), float(fhi[0])
            hi_end = lo_tail
        if hi_end <= t0:
            return (fixed_lo, fixed_hi)
        if self.n < 1.0 and self.a1 != 0.0 and t0 == 0.0:  # r'(0+) = sign(a1) * inf
            sup_inf = (0.0, math.inf) if self.a1 > 0 else (-math.inf, 0.0)
        else:
            sup_inf = None
        key = ("dbounds", t0, t1, rtol)
        if key in self._cache:
            return self._cache[key]
        e = self._partition(t0, hi_end, base=8)
        a, b = e[:-1], e[1:]
        with np.errstate(invalid="ignore"):
            w = self._deriv(np.concatenate([e, 0.5 * (a + b)]))
        wf = w[np.isfinite(w)]
        scale = float(np.max(np.abs(wf))) + 1e-300 if wf.size else 1.0
        tol = rtol * scale
        elo, ehi = self._dr_enclosure(a, b)
        hi, lo = float(np.max(ehi)), float(np.min(elo))
        kw = dict(tol=tol, rtol=rtol, max_levels=24, max_pieces=4_000)
        if hi > float(np.max(w)) + tol:
            hi = _bb_sup(lambda x, y: self._dr_enclosure(x, y)[1], self._deriv, a, b, fixed_ub=fixed_hi, **kw)
        if lo < float(np.min(w)) - tol:
            lo = -_bb_sup(lambda x, y: -self._dr_enclosure(x, y)[0], lambda t: -self._deriv(t), a, b,
                          fixed_ub=-fixed_lo, **kw)
        hi, lo = max(hi, fixed_hi), min(lo, fixed_lo)
        if sup_inf is not None:
            lo, hi = min(lo, sup_inf[0]), max(hi, sup_inf[1])
        self._remember(key, (lo, hi))
        return (lo, hi)

    def derivative_bounds(self, t0, t1, rtol: float = 1e-3) -> tuple[float, float]:
        """Rigorous enclosure (lo, hi) of r' on [t0, t1], tight to ``rtol`` of max |r'| (t1 may be inf)."""
        t0, t1 = _interval(t0, t1, allow_inf=True)
        rtol = finite_float("rtol", rtol, positive=True)
        lo, hi = self._derivative_bounds(t0, t1, rtol)
        return (float(lo), float(hi))

    def _r_enclosure(self, a, b):
        """Rigorous [lo, hi] of r on finite pieces [a, b]."""
        a = np.asarray(a, float)
        b = np.asarray(b, float)
        ga, gb = self._g(a), self._g(b)
        t1lo, t1hi = np.minimum(self.a1 * ga, self.a1 * gb), np.maximum(self.a1 * ga, self.a1 * gb)
        th, wd = self._dphase(a, b)
        slo, shi = _sin_range(th, wd)
        Glo, Ghi = self._G_range(a, b)
        plo, phi_ = _imul(Glo, Ghi, slo, shi)
        t2lo, t2hi = _imul(np.full(a.shape, self.c), np.full(a.shape, self.c), plo, phi_)
        nlo, nhi = t1lo + t2lo, t1hi + t2hi
        m = 0.5 * (a + b)
        rm = self._eval(m)
        L = self._dr_upper(a, b)
        half = 0.5 * (b - a)
        with np.errstate(invalid="ignore"):
            Lh = np.where(np.isnan(L * half), np.inf, L * half)
        mlo, mhi = rm - Lh, rm + Lh
        pad = 16 * _EPS * (abs(self.a1) + abs(self.c))
        return np.maximum(nlo, mlo) - pad, np.minimum(nhi, mhi) + pad

    def _tail_start(self) -> float:
        return max(self.mu + 40.0 * self.sigma, 50.0 * self.h, 1.0)

    def _partition(self, t0: float, t1: float, base: int = 64) -> np.ndarray:
        """Initial pieces on [t0, t1] (finite): critical points, the Gaussian window, oscillations."""
        pts = [t0, t1, self._tstar, self.mu, self.mu - self._xstar, self.mu + self._xstar]
        pts += [self.mu + k * self.sigma for k in (-12, -8, -5, -3, -2, -1, 1, 2, 3, 5, 8, 12)]
        pts += [self.h * f for f in (0.25, 0.5, 1.0, 2.0, 4.0, 8.0)]
        pts = [p for p in pts if t0 <= p <= t1]
        grid = [np.linspace(t0, t1, base + 1)]
        if self.omega > 0 and self.c != 0:
            lo, hi = max(t0, self.mu - 12 * self.sigma), min(t1, self.mu + 12 * self.sigma)
            if hi > lo:
                n = int(min(20000, math.ceil((hi - lo) / (_PI / self.omega))))
                grid.append(np.linspace(lo, hi, n + 1))
        e = np.unique(np.concatenate([np.asarray(pts, float)] + grid))
        return e

    # --- stated constants ----------------------------------------------------------------
    @property
    def lipschitz(self) -> float:
        if "lipschitz" not in self._cache:
            self._cache["lipschitz"] = self._lip(0.0, math.inf, rtol=1e-7, max_levels=60, max_pieces=100_000)
        return self._cache["lipschitz"]

    def lipschitz_on(self, t0, t1, rtol: float = 1e-3) -> float:
        """Rigorous upper bound of |r'| on [t0, t1], tight to ``rtol`` relative (t1 may be inf)."""
        t0, t1 = _interval(t0, t1, allow_inf=True)
        rtol = finite_float("rtol", rtol, positive=True)
        return self._lipschitz_on(t0, t1, rtol)

    def _lipschitz_on(self, t0, t1, rtol=1e-3):
        out = self._lip(t0, t1, rtol=rtol, max_levels=24, max_pieces=4_000)
        return min(out, self._cache["lipschitz"]) if "lipschitz" in self._cache else out

    def _lip(self, t0, t1, *, rtol, max_levels, max_pieces) -> float:
        if self.n < 1.0 and self.a1 != 0.0 and t0 == 0.0:
            return math.inf
        if t1 == t0:
            return float(abs(self._deriv(np.array([t0]))[0]) * (1 + 64 * _EPS))
        T = self._tail_start()
        fixed = 0.0
        hi = t1
        if t1 > T:
            lo_tail = max(t0, T)
            fixed = float(self._dr_upper(np.array([lo_tail]), np.array([t1]))[0])
            hi = lo_tail
        if hi <= t0:
            return fixed
        key = ("lip", t0, t1, rtol)
        if key in self._cache:
            return self._cache[key]
        e = self._partition(t0, hi, base=8)
        a, b = e[:-1], e[1:]
        ub = float(np.max(self._dr_upper(a, b)))
        best = float(np.max(np.abs(self._deriv(np.concatenate([e, 0.5 * (a + b)])))))
        if ub <= best * (1 + rtol) + 1e-300:
            out = max(ub, fixed)
        else:
            out = _bb_sup(self._dr_upper, lambda t: np.abs(self._deriv(t)), a, b, fixed_ub=fixed,
                          tol=1e-300, rtol=rtol, max_levels=max_levels, max_pieces=max_pieces)
        self._remember(key, out)
        return out

    def _remember(self, key, value):
        if len(self._cache) > 512:
            for k in [k for k in self._cache if isinstance(k, tuple)][:256]:
                del self._cache[k]
        self._cache[key] = value

    @property
    def bounds(self):
        if "bounds" not in self._cache:
            T = self._tail_start()
            gT = float(self._g(np.array([T]))[0])
            GT = float(self._G_range(np.array([T]), np.array([math.inf]))[1][0])
            tail_lo = min(self.a1 * gT, self.a1) - abs(self.c) * GT
            tail_hi = max(self.a1 * gT, self.a1) + abs(self.c) * GT
            e = self._partition(0.0, T, base=256)
            tol = 1e-13 * (abs(self.a1) + abs(self.c)) + 1e-300
            sup = _bb_sup(lambda a, b: self._r_enclosure(a, b)[1], self._eval, e[:-1], e[1:], fixed_ub=tail_hi,
                          tol=tol, max_levels=80, max_pieces=100_000)
            ninf = _bb_sup(lambda a, b: -self._r_enclosure(a, b)[0], lambda t: -self._eval(t), e[:-1], e[1:],
                           fixed_ub=-tail_lo, tol=tol, max_levels=80, max_pieces=100_000)
            self._cache["bounds"] = (-ninf, sup)
        return self._cache["bounds"]

    @property
    def limit(self):
        return self.a1

    # --- integrals -----------------------------------------------------------------------
    def _exp_integral(self, t0, t1, lam):
        pts = [np.array([self.mu + k * self.sigma for k in (-12, -8, -5, -3, -2, -1, 0, 1, 2, 3, 5, 8, 12)]),
               np.array([self.h * k for k in (0.25, 0.5, 1, 2, 4, 8, 16, 64, 256)])]
        if self.omega > 0 and self.c != 0:
            lo, hi = max(t0, self.mu - 12 * self.sigma), min(t1, self.mu + 12 * self.sigma)
            if hi > lo:
                n = int(min(100_000, math.ceil((hi - lo) / (_PI / self.omega))))
                pts.append(np.linspace(lo, hi, n + 1))
        if lam > 0:
            pts.append(t1 - np.array([0.25, 0.5, 1, 2, 4, 8, 16, 32, 64, 128, 256, 512, 1024]) / lam)
        e = np.unique(np.concatenate(pts))
        e = e[(e > t0) & (e < t1)]
        parts = []
        if t0 == 0.0 and self.a1 != 0.0 and not float(self.n).is_integer() and self.n < 60:
            # t^n is not smooth at 0: integrate [0, e1] after s = e1 v^m (v in [0, 1]).
            e1 = float(e[0]) if e.size else t1
            m = float(math.ceil(8.0 / self.n))

            def kern(v):
                sv = e1 * v ** m
                with np.errstate(over="ignore", under="ignore"):
                    k = np.exp(-lam * (t1 - sv)) if lam > 0 else 1.0
                return k * (e1 * m) * v ** (m - 1.0)

            parts.append(_gk_adaptive(self._eval, np.linspace(0.0, 1.0, 5), kernel=kern, to_s=lambda v: e1 * v ** m))
            t0 = e1
        if t1 > t0:
            parts.append(_kernel_quad(self._eval, t0, t1, lam, e))
        return math.fsum(parts)

    def to_dict(self):
        return {"kind": self.kind, "a1": self.a1, "a2": self.a2, "n": self.n, "h": self.h, "sigma": self.sigma,
                "mu": self.mu, "omega": self.omega}


# ----------------------------------------------------------------------------------------------
# PiecewiseLinearSignal
# ----------------------------------------------------------------------------------------------
class PiecewiseLinearSignal(Signal):
    """Linear interpolation through the knots (t[i], values[i]), t[0] = 0, t strictly increasing.

    After the last knot r is held at values[-1], unless ``period`` is given: then
    r(t) = r(t mod period), which requires period == t[-1] and values[0] == values[-1]
    (continuity).  limit = values[-1] when not periodic.
    """

    kind = "piecewise_linear"

    def __init__(self, t, values, period=None):
        tk = _real_list("t", t, min_len=1)
        vk = _real_list("values", values, min_len=1)
        if tk.shape != vk.shape:
            raise ParameterError("values", f"as many values as knots t ({tk.size})", f"{vk.size} values")
        if tk[0] != 0.0:
            raise ParameterError("t", "knots starting at t[0] = 0", f"t[0]={float(tk[0])!r}")
        dt = np.diff(tk)
        if np.any(dt <= 0):
            i = int(np.flatnonzero(dt <= 0)[0])
            raise ParameterError("t", "strictly increasing knots",
                                 f"t[{i}]={float(tk[i])!r}, t[{i + 1}]={float(tk[i + 1])!r}")
        if period is not None:
            period = finite_float("period", period, positive=True)
            if period != tk[-1]:
                raise ParameterError("period", f"equal to the last knot t[-1] = {float(tk[-1])!r}", period)
            if vk[0] != vk[-1]:
                raise ParameterError("values", "values[0] == values[-1] for a periodic signal (continuity)",
                                     f"values[0]={float(vk[0])!r}, values[-1]={float(vk[-1])!r}")
        self.t = tk
        self.values = vk
        self._period = period
        self.slopes = np.diff(vk) / dt if tk.size > 1 else np.empty(0)
        if not np.all(np.isfinite(self.slopes)):
            raise ParameterError("t", "knots far enough apart for finite slopes", "an infinite slope")
        # slopes of the pieces [t_i, t_{i+1}) for i = 0..m-2, then the held tail (non-periodic)
        self._piece_slopes = np.concatenate([self.slopes, [0.0]]) if period is None else self.slopes
        kinks = []
        if tk.size > 1:
            s = self._piece_slopes if period is None else self.slopes
            for i in range(1, tk.size if period is None else tk.size - 1):
                if s[i] != s[i - 1]:
                    kinks.append(tk[i])
        self._kinks = np.asarray(kinks, float)
        self._wrap_kink = bool(period is not None and tk.size > 1 and self.slopes[-1] != self.slopes[0])
        # plain-float copies for the scalar paths
        self._tl = tk.tolist()
        self._vl = vk.tolist()
        self._sl = self.slopes.tolist()
        self._psl = self._piece_slopes.tolist()

    @property
    def _is_constant(self):
        return bool(np.all(self.values == self.values[0]))

    def _local(self, t):
        return np.fmod(t, self._period) if self._period is not None else t

    def _eval(self, t):
        return np.interp(self._local(t), self.t, self.values)

    def _deriv(self, t):
        if self.t.size == 1:
            return np.zeros(t.shape)
        s = self._local(t)
        idx = np.searchsorted(self.t, s, side="right") - 1
        idx = np.clip(idx, 0, self._piece_slopes.size - 1)
        return self._piece_slopes[idx]

    def _interp(self, x: float) -> float:
        """np.interp(x, t, values) for one float x >= 0, with np.interp's own operations."""
        tl = self._tl
        if x >= tl[-1]:
            return self._vl[-1]
        j = bisect_right(tl, x) - 1
        if tl[j] == x:
            return self._vl[j]
        return self._sl[j] * (x - tl[j]) + self._vl[j]

    def _eval_scalar(self, t):
        return self._interp(math.fmod(t, self._period) if self._period is not None else t)

    def _deriv_scalar(self, t):
        psl = self._psl
        if not psl:
            return 0.0
        s = math.fmod(t, self._period) if self._period is not None else t
        return psl[min(max(bisect_right(self._tl, s) - 1, 0), len(psl) - 1)]

    @property
    def lipschitz(self) -> float:
        return float(np.max(np.abs(self.slopes))) if self.slopes.size else 0.0

    def _slope_range(self, a, b):
        """(min, max) slope of the pieces meeting [a, b) (local time, a <= b)."""
        tl, psl = self._tl, self._psl
        i0 = bisect_right(tl, a) - 1
        i1 = bisect_left(tl, b) - 1 if b > a else i0
        last = len(psl) - 1
        i0 = min(max(i0, 0), last)
        i1 = min(max(i1, i0), last)
        if i1 == i0:
            return psl[i0], psl[i0]
        sl = psl[i0:i1 + 1]
        return min(sl), max(sl)

    def _slopes_on(self, a, b):
        """max |slope| of the pieces meeting [a, b) (local time, a <= b)."""
        lo, hi = self._slope_range(a, b)
        return max(abs(lo), abs(hi))

    def _derivative_bounds(self, t0, t1):
        if self.t.size == 1:
            return (0.0, 0.0)
        if self._period is None:
            return self._slope_range(t0, t1 if math.isfinite(t1) else max(t0, self._tl[-1]) + 1.0)
        T = self._period
        if t1 - t0 >= T:
            return (float(self.slopes.min()), float(self.slopes.max()))
        s0 = math.fmod(t0, T)
        s1 = s0 + (t1 - t0)
        if s1 <= T:
            return self._slope_range(s0, s1)
        a, b = self._slope_range(s0, T)
        c, d = self._slope_range(0.0, s1 - T)
        return (min(a, c), max(b, d))

    def _monotonicity_breaks(self, t0, t1):
        bp = self.breakpoints(t0, t1)
        if bp.size == 0:
            return bp
        before = self._deriv(np.nextafter(bp, -np.inf))
        after = self._deriv(bp)
        return bp[np.sign(before) != np.sign(after)]

    def _lipschitz_on(self, t0, t1):
        if self.t.size == 1:
            return 0.0
        if self._period is None:
            return self._slopes_on(t0, t1 if math.isfinite(t1) else max(t0, self._tl[-1]) + 1.0)
        T = self._period
        if t1 - t0 >= T:
            return self.lipschitz
        s0 = math.fmod(t0, T)
        s1 = s0 + (t1 - t0)
        if s1 <= T:
            return self._slopes_on(s0, s1)
        return max(self._slopes_on(s0, T), self._slopes_on(0.0, s1 - T))

    @property
    def bounds(self):
        return (float(self.values.min()), float(self.values.max()))

    @property
    def period(self):
        return self._period

    @property
    def limit(self):
        if self._period is None:
            return float(self.values[-1])
        return float(self.values[0]) if self._is_constant else None

    def _bp_one_period(self):
        if self._period is None:
            return self._kinks
        return np.concatenate([[0.0], self._kinks]) if self._wrap_kink else self._kinks

    def _breakpoints(self, t0, t1):
        if self._period is None:
            return self._kinks
        one = self._bp_one_period()
        if one.size == 0:
            return np.empty(0)
        T = self._period
        k0 = math.floor(t0 / T)
        k1 = math.floor(t1 / T) + 1
        ks = np.arange(k0, k1 + 1, dtype=float)
        return (ks[:, None] * T + one[None, :]).ravel()

    def _next_breakpoint(self, t):
        if self._period is None:
            k = self._kinks[self._kinks > t]
            return float(k[0]) if k.size else math.inf
        one = self._bp_one_period()
        if one.size == 0:
            return math.inf
        T = self._period
        k0 = math.floor(t / T)
        for k in (k0 - 1, k0, k0 + 1, k0 + 2):
            c = k * T + one
            c = c[c > t]
            if c.size:
                return float(c.min())
        return math.inf  # pragma: no cover

    def _local_exp(self, a, b, lam, t_end=None):
        """int_a^b exp(-lam (t_end - s)) r(s) ds in local time (t_end defaults to b)."""
        t_end = b if t_end is None else t_end
        tl = self._tl
        i0, i1 = bisect_right(tl, a), bisect_left(tl, b)  # the knots in (a, b): tl[i0:i1]
        if i1 - i0 <= 8:  # the solver's windows: plain floats
            pts = [a] + tl[i0:i1] + [b]
            v = [self._interp(p) for p in pts]
            return _linear_pieces_exp(pts[:-1], pts[1:], v[:-1], v[1:], t_end, lam)
        inner = self.t[(self.t > a) & (self.t < b)]
        pts = np.concatenate([[a], inner, [b]])
        v = np.interp(pts, self.t, self.values)
        return _linear_pieces_exp(pts[:-1], pts[1:], v[:-1], v[1:], t_end, lam)

    def _exp_integral(self, t0, t1, lam):
        if self._period is None:
            return self._local_exp(t0, t1, lam)
        return _periodic_exp_integral(self._period, lambda a, b, lm: self._local_exp(a, b, lm), t0, t1, lam)

    def to_dict(self):
        return {"kind": self.kind, "t": self.t.tolist(), "values": self.values.tolist(), "period": self._period}


# ----------------------------------------------------------------------------------------------
# Sum
# ----------------------------------------------------------------------------------------------
class Sum(Signal):
    """The sum of signals.

    Exact: values, derivatives, integrals (term-wise closed forms / quadrature), limit
    (sum of the limits when every term has one; None otherwise, even if a sum of
    non-convergent terms happens to converge).  Bounds-type statements are enclosures:
    ``lipschitz`` and ``lipschitz_on`` are the sums of the terms' constants (upper bounds),
    ``bounds`` the interval sum of the terms' bounds (exact when at most one term is
    non-constant), ``breakpoints`` the union of the terms' breakpoints (a superset if
    jumps cancel).  ``period``: the terms' common period when every non-constant term is
    periodic and the periods are integer fractions of the longest (within 1e-12
    relative); else None.
    """

    kind = "sum"

    def __init__(self, terms):
        if isinstance(terms, Signal) or isinstance(terms, (str, bytes, Mapping)):
            raise ParameterTypeError("terms", "a sequence of Signal objects", terms)
        try:
            terms = list(terms)
        except TypeError:
            raise ParameterTypeError("terms", "a sequence of Signal objects", terms) from None
        if not terms:
            raise ParameterError("terms", "at least one signal", "an empty sequence")
        for i, s in enumerate(terms):
            if not isinstance(s, Signal):
                raise ParameterTypeError(f"terms[{i}]", "a Signal", s)
        self.terms: tuple[Signal, ...] = tuple(terms)

    @property
    def _is_constant(self):
        return all(s._is_constant for s in self.terms)

    def _eval(self, t):
        return sum((np.asarray(s._eval(t), float) for s in self.terms), np.zeros(t.shape))

    def _deriv(self, t):
        return sum((np.asarray(s._deriv(t), float) for s in self.terms), np.zeros(t.shape))

    def _eval_scalar(self, t):
        out = 0.0
        for s in self.terms:
            out += s._eval_scalar(t)
        return out

    def _deriv_scalar(self, t):
        out = 0.0
        for s in self.terms:
            out += s._deriv_scalar(t)
        return out

    @property
    def lipschitz(self) -> float:
        return float(sum(s.lipschitz for s in self.terms))

    def _lipschitz_on(self, t0, t1):
        return float(sum(s._lipschitz_on(t0, t1) for s in self.terms))

    def _derivative_bounds(self, t0, t1):
        lo = hi = 0.0
        for s in self.terms:
            a, b = s._derivative_bounds(t0, t1)
            lo += a
            hi += b
        return (lo, hi)

    def _monotonicity_breaks(self, t0, t1):
        parts = [np.asarray(s._monotonicity_breaks(t0, t1), float) for s in self.terms]
        return np.concatenate(parts) if parts else np.empty(0)

    @property
    def bounds(self):
        lo = hi = 0.0
        for s in self.terms:
            a, b = s.bounds
            lo += a
            hi += b
        return (lo, hi)

    @property
    def period(self):
        ps = [s.period for s in self.terms if not s._is_constant]
        if not ps or any(p is None for p in ps):
            return None
        T = max(ps)
        for p in ps:
            k = round(T / p)
            if k < 1 or k > 1000 or abs(T - k * p) > 1e-12 * T:
                return None
        return T

    @property
    def limit(self):
        lims = [s.limit for s in self.terms]
        if any(v is None for v in lims):
            return None
        return math.fsum(lims)

    def breakpoints(self, t0, t1) -> np.ndarray:
        t0, t1 = _interval(t0, t1, allow_inf=True)
        parts = [s.breakpoints(t0, t1) for s in self.terms]
        bp = np.unique(np.concatenate(parts)) if parts else np.empty(0)
        return bp[(bp > t0) & (bp < t1)]

    def _breakpoints(self, t0, t1):
        return np.concatenate([np.asarray(s._breakpoints(t0, t1), float) for s in self.terms])

    def _next_breakpoint(self, t):
        return min(s._next_breakpoint(t) for s in self.terms)

    def validate_until(self, t_end) -> None:
        for s in self.terms:
            s.validate_until(t_end)

    def _exp_integral(self, t0, t1, lam):
        return math.fsum(s._exp_integral(t0, t1, lam) for s in self.terms)

    def to_dict(self):
        return {"kind": self.kind, "terms": [s.to_dict() for s in self.terms]}


# ----------------------------------------------------------------------------------------------
# CallableSignal
# ----------------------------------------------------------------------------------------------
class CallableSignal(Signal):
    """A user function t -> r(t) with a declared Lipschitz bound.

    At construction ``func`` is sampled on [0, check_horizon] with spacing
    ``check_resolution``: a non-finite value raises ParameterError naming ``func``, a
    difference quotient above ``lipschitz`` (beyond rounding) one naming ``lipschitz``,
    a sample outside declared ``bounds`` one naming ``bounds``, a violated declared
    ``period`` one naming ``period``; the solvers extend the first three checks to their
    horizon when it is beyond ``check_horizon`` (``validate_until``).  Undeclared bounds
    are reported as (-inf, inf).
    ``lipschitz_on`` returns the declared global bound; ``derivative`` is a one-sided
    second-order finite difference clipped to [-lipschitz, lipschitz] (approximate).
    ``breakpoints`` (keyword) declares the times where r' jumps (for a periodic signal:
    those in [0, period), repeated); integrals use adaptive Gauss--Kronrod quadrature
    split there, so their accuracy relies on ``func`` being smooth between them.
    ``func`` is called on arrays when it evaluates them elementwise correctly, else
    point by point.  ``to_dict`` records the name and the declared constants;
    ``signal_from_dict`` cannot rebuild a callable.
    """

    kind = "callable"

    def __init__(self, func: Callable, lipschitz, bounds=None, period=None, limit=None, name="callable",
                 check_horizon=10.0, check_resolution=1e-3, *, breakpoints: Sequence[float] = ()):
        if not callable(func):
            raise ParameterTypeError("func", "a callable t -> r(t)", func)
        if not isinstance(name, str):
            raise ParameterTypeError("name", "a string", name)
        self.func = func
        self.name = name
        self._lipschitz = finite_float("lipschitz", lipschitz, nonnegative=True)
        if bounds is not None:
            if isinstance(bounds, (str, bytes)) or not hasattr(bounds, "__len__") or len(bounds) != 2:
                raise ParameterTypeError("bounds", "None or a pair (inf, sup)", bounds)
            lo = finite_float("bounds", bounds[0])
            hi = finite_float("bounds", bounds[1])
            if lo > hi:
                raise ParameterError("bounds", "a pair (inf, sup) with inf <= sup", bounds)
            bounds = (lo, hi)
        self._bounds = bounds
        self._period = None if period is None else finite_float("period", period, positive=True)
        self._limit = None if limit is None else finite_float("limit", limit)
        self.check_horizon = finite_float("check_horizon", check_horizon, positive=True)
        self.check_resolution = finite_float("check_resolution", check_resolution, positive=True)
        try:
            bp_list = list(breakpoints)
        except TypeError:
            raise ParameterTypeError("breakpoints", "a sequence of times", breakpoints) from None
        bp = _real_list("breakpoints", bp_list, min_len=0) if bp_list else np.empty(0)
        if bp.size and np.min(bp) < 0:
            raise ParameterError("breakpoints", "times >= 0", bp.tolist())
        if self._period is not None and bp.size and np.max(bp) >= self._period:
            raise ParameterError("breakpoints", f"times in [0, period = {self._period!r}) for a periodic signal",
                                 bp.tolist())
        self._bps = np.unique(bp)
        self._check()

    # --- construction checks -------------------------------------------------------------
    def _call_scalar(self, t: float) -> float:
        try:
            v = self.func(t)
        except Exception as exc:
            raise ParameterError("func", "a callable defined for every t >= 0", f"raised {exc!r} at t={t!r}") from exc
        if isinstance(v, (bool, np.bool_)) or not isinstance(v, (Real, np.floating, np.integer, np.ndarray)):
            raise ParameterTypeError("func", "a callable returning real numbers", f"{v!r} at t={t!r}")
        try:
            return float(v)
        except (TypeError, ValueError):
            raise ParameterTypeError("func", "a callable returning real numbers", f"{v!r} at t={t!r}") from None

    def _raw(self, t: np.ndarray) -> np.ndarray:
        if self._vectorized:
            out = np.asarray(self.func(t), float)
        else:
            out = np.asarray([self._call_scalar(float(v)) for v in t.ravel()], float).reshape(t.shape)
        if out.size and not np.all(np.isfinite(out)):
            bad = int(np.flatnonzero(~np.isfinite(out.ravel()))[0])
            raise ParameterError("func", "finite values", f"{out.ravel()[bad]} at t={float(t.ravel()[bad])!r}")
        return out

    def _check(self):
        H, res = self.check_horizon, self.check_resolution
        n = int(math.ceil(H / res))
        if n > 10_000_000:
            raise ParameterError("check_resolution", "at most 1e7 check intervals (check_horizon/check_resolution)",
                                 res)
        grid = np.linspace(0.0, H, n + 1)
        vals = np.asarray([self._call_scalar(float(g)) for g in grid], float)
        if not np.all(np.isfinite(vals)):
            i = int(np.flatnonzero(~np.isfinite(vals))[0])
            raise ParameterError("func", "finite values", f"{vals[i]} at t={float(grid[i])!r}")
        # vectorised evaluation if it reproduces the pointwise values
        self._vectorized = False
        try:
            with np.errstate(all="ignore"):
                vv = self.func(grid)
            vv = np.asarray(vv)
            if vv.shape == grid.shape and vv.dtype.kind in "iuf" and np.allclose(vv, vals, rtol=1e-13, atol=0.0):
                self._vectorized = True
        except Exception:
            pass
        self._check_samples(grid, vals)
        self._checked_until = H
        scale = float(np.max(np.abs(vals)))
        if self._period is not None:
            shifted = self._raw(grid + self._period)
            tol = 1e-9 * max(1.0, scale)
            dev = np.abs(shifted - vals)
            if np.any(dev > tol):
                i = int(np.argmax(dev))
                raise ParameterError("period", f"a period of func (r(t + T) = r(t); at t={grid[i]:.6g} "
                                     f"they differ by {dev[i]:.3g})", self._period)
        self._range_scale = float(vals.max() - vals.min()) if vals.size else 0.0
        self._abs_scale = scale

    def validate_until(self, t_end) -> None:
        """Extend the construction checks (finite values, ``lipschitz``, ``bounds``) to [0, t_end].

        The solvers call this with their horizon: a declaration that fails beyond
        ``check_horizon`` is then reported (ParameterError naming ``func``, ``lipschitz``
        or ``bounds``) instead of silently used.  A periodic signal is checked over one
        period at most.
        """
        t_end = finite_float("t_end", t_end, nonnegative=True)
        until = t_end if self._period is None else min(t_end, self._period)
        t0 = self._checked_until
        if until <= t0:
            return
        res = self.check_resolution
        n = int(math.ceil((until - t0) / res))
        if n > 10_000_000:
            raise ParameterError("t_end", f"a horizon a callable signal can be checked on: at most 1e7 intervals of "
                                 f"check_resolution = {res:g} beyond check_horizon = {self.check_horizon:g}", t_end)
        grid = np.linspace(t0, until, n + 1)
        self._check_samples(grid, self._raw(grid))
        self._checked_until = until

    def _check_samples(self, grid: np.ndarray, vals: np.ndarray) -> None:
        """The Lipschitz and bounds declarations on consecutive samples ``vals`` at ``grid``."""
        dt = np.diff(grid)
        d = np.abs(np.diff(vals))
        allowance = 8 * _EPS * np.maximum(np.abs(vals[:-1]), np.abs(vals[1:])) / dt
        q = d / dt
        bad = q > self._lipschitz * (1 + 1e-9) + allowance
        if np.any(bad):
            i = int(np.argmax(np.where(bad, q, -np.inf)))
            raise ParameterError("lipschitz", f"a bound >= the observed difference quotient {q[i]:.6g} "
                                 f"(between t={grid[i]:.6g} and t={grid[i + 1]:.6g})", self._lipschitz)
        scale = float(np.max(np.abs(vals)))
        if self._bounds is not None:
            lo, hi = self._bounds
            tol = 1e-12 * max(1.0, scale)
            out = (vals < lo - tol) | (vals > hi + tol)
            if np.any(out):
                i = int(np.flatnonzero(out)[0])
                raise ParameterError("bounds", f"an enclosure of the samples (r({grid[i]:.6g}) = {float(vals[i])!r})",
                                     list(self._bounds))

    # --- interface -----------------------------------------------------------------------
    def _eval(self, t):
        return self._raw(np.asarray(t, float))

    def _deriv(self, t):
        L = self._lipschitz
        if L == 0.0:
            return np.zeros(t.shape)
        h = 2.0 ** -18 * np.maximum(1.0, t)
        nb = np.array([self._next_breakpoint(float(v)) for v in t.ravel()]).reshape(t.shape) if self._bps.size \
            else np.full(t.shape, np.inf)
        h = np.minimum(h, np.maximum((nb - t) / 2.0, 1e-300))
        f0 = self._raw(t)
        f1 = self._raw(t + h)
        f2 = self._raw(t + 2 * h)
        d = (-3.0 * f0 + 4.0 * f1 - f2) / (2.0 * h)
        return np.clip(d, -L, L)

    @property
    def lipschitz(self) -> float:
        return self._lipschitz

    @property
    def bounds(self):
        return self._bounds if self._bounds is not None else (-math.inf, math.inf)

    @property
    def period(self):
        return self._period

    @property
    def limit(self):
        return self._limit

    @property
    def _is_constant(self):
        return self._lipschitz == 0.0

    def _bp_one_period(self):
        return self._bps

    def _breakpoints(self, t0, t1):
        if self._period is None or self._bps.size == 0:
            return self._bps
        T = self._period
        ks = np.arange(math.floor(t0 / T), math.floor(t1 / T) + 2, dtype=float)
        return (ks[:, None] * T + self._bps[None, :]).ravel()

    def _next_breakpoint(self, t):
        if self._bps.size == 0:
            return math.inf
        if self._period is None:
            k = self._bps[self._bps > t]
            return float(k[0]) if k.size else math.inf
        T = self._period
        k0 = math.floor(t / T)
        for k in (k0 - 1, k0, k0 + 1, k0 + 2):
            c = k * T + self._bps
            c = c[c > t]
            if c.size:
                return float(c.min())
        return math.inf  # pragma: no cover

    def _quad(self, a, b, lam, bps):
        width = b - a
        if self._lipschitz > 0 and self._range_scale > 0:
            w0 = max(width / 2000.0, self._range_scale / self._lipschitz)
        else:
            w0 = width / 16.0
        n = int(min(2000, math.ceil(width / w0)))
        splits = np.concatenate([np.asarray(bps, float), np.linspace(a, b, n + 1)])
        return _kernel_quad(self._raw, a, b, lam, splits)

    def _exp_integral(self, t0, t1, lam):
        if self._period is None:
            return self._quad(t0, t1, lam, self._bps)
        return _periodic_exp_integral(self._period, lambda a, b, lm: self._quad(a, b, lm, self._bps), t0, t1, lam)

    def to_dict(self):
        return {
            "kind": self.kind,
            "name": self.name,
            "lipschitz": self._lipschitz,
            "bounds": None if self._bounds is None else list(self._bounds),
            "period": self._period,
            "limit": self._limit,
            "check_horizon": self.check_horizon,
            "check_resolution": self.check_resolution,
            "breakpoints": self._bps.tolist(),
        }

    def __eq__(self, other) -> bool:
        return type(self) is type(other) and self.func is other.func and self.to_dict() == other.to_dict()

    def __hash__(self) -> int:
        return hash((id(self.func), json.dumps(self.to_dict(), sort_keys=True)))


# ----------------------------------------------------------------------------------------------
# from dict
# ----------------------------------------------------------------------------------------------
_SCHEMA: dict[str, tuple[type, tuple[str, ...], tuple[str, ...]]] = {
    "constant": (Constant, ("value",), ()),
    "step": (Step, ("value", "t0"), ("rise", "initial")),
    "sine": (Sine, ("offset", "amplitude", "omega"), ("phase",)),
    "saturating_burst": (SaturatingBurst, ("a1", "a2", "n", "h", "sigma", "mu", "omega"), ()),
    "piecewise_linear": (PiecewiseLinearSignal, ("t", "values"), ("period",)),
    "sum": (Sum, ("terms",), ()),
}


def _prefixed(exc: Exception, prefix: str) -> Exception:
    cls = type(exc)
    return cls(f"{prefix}{exc.parameter}", exc.expected, exc.got)


def signal_from_dict(d) -> Signal:
    """Rebuild a signal from ``Signal.to_dict()`` output.

    Raises ParameterTypeError when ``d`` is not a dict or a field has the wrong type,
    ParameterError for an unknown ``kind``, a missing or unexpected field, or a kind
    that cannot be rebuilt (``callable``).
    """
    if not isinstance(d, Mapping):
        raise ParameterTypeError("d", "a dict with a 'kind' field", d)
    if "kind" not in d:
        raise ParameterError("kind", "a 'kind' field in the signal dict", sorted(d))
    kind = d["kind"]
    if not isinstance(kind, str):
        raise ParameterTypeError("kind", "a string", kind)
    if kind == CallableSignal.kind:
        raise ParameterError("kind", "a rebuildable signal kind: a 'callable' signal wraps a Python function that "
                             "a dict does not contain; construct CallableSignal(func, ...) again", kind)
    if kind not in _SCHEMA:
        raise ParameterError("kind", f"one of {sorted(_SCHEMA)}", kind)
    cls, required, optional = _SCHEMA[kind]
    for f in required:
        if f not in d:
            raise ParameterError(f, f"a '{f}' field in a {kind!r} signal dict", None)
    for f in d:
        if f != "kind" and f not in required and f not in optional:
            raise ParameterError(str(f), f"only the fields {list(required + optional)} in a {kind!r} signal dict",
                                 d[f])
    if kind == "sum":
        terms = d["terms"]
        if isinstance(terms, (str, bytes, Mapping)) or not isinstance(terms, Sequence):
            raise ParameterTypeError("terms", "a list of signal dicts", terms)
        built = []
        for i, td in enumerate(terms):
            try:
                built.append(signal_from_dict(td))
            except (ParameterError, ParameterTypeError) as exc:
                raise _prefixed(exc, f"terms[{i}].") from exc
        return Sum(built)
    kwargs = {f: d[f] for f in required + optional if f in d}
    if kind == "piecewise_linear" and kwargs.get("period") is None:
        kwargs.pop("period", None)
    return cls(**kwargs)
