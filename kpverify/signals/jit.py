"""Compiled evaluation of a ``SignalProgram``: r(t), r'(t+), an enclosure of r' on a window, and
E(t0, t1; lam) = int_{t0}^{t1} exp(-lam (t1 - s)) r(s) ds.

The same closed forms and floating-point steps as the families' own Python methods (sine.py,
step.py, piecewise_linear.py, kernels.py, doubledouble.py, intervals.py); ``math.fsum`` becomes a
compensated sum, so results agree to an ulp or two.  Imported only by the compiled solvers: numba
compiles on first use and caches next to this module.
"""

from __future__ import annotations

import math

import numpy as np
from ..jitcache import njit

from .doubledouble import reduced_phase_scalar
from .intervals import sin_range_scalar
from .kernels import geometric_periods
from .kernels import phi1 as _phi1_py
from .kernels import psi as _psi_py
from .program import CONSTANT, PIECEWISE_LINEAR, SINE, STEP

EPS = 2.220446049250313e-16
PI = math.pi
TWO_PI = 6.283185307179586
_INV_FACT = np.array([1.0 / math.factorial(k) for k in range(23)])


# --- small exact-arithmetic helpers -----------------------------------------------------------
@njit(cache=True)
def csum2(a, b, c):
    """a + b + c with one compensation step (math.fsum's result except in rare ties)."""
    s = a + b
    bb = s - a
    e = (a - (s - bb)) + (b - bb)
    s2 = s + c
    bb = s2 - s
    e2 = (s - (s2 - bb)) + (c - bb)
    return s2 + (e + e2)


#: one source with the Python paths: the plain-float functions compiled as they are
reduced_phase = njit(cache=True)(reduced_phase_scalar)
phi1 = njit(cache=True)(_phi1_py)
psi = njit(cache=True)(_psi_py)
_sin_range = njit(cache=True)(sin_range_scalar)
_geometric = njit(cache=True)(geometric_periods)


@njit(cache=True)
def _piece_exp(a, b, va, vb, t_end, lam):
    """int_a^b exp(-lam (t_end - s)) v(s) ds for v linear from va to vb."""
    D = b - a
    local = vb * phi1(lam, D) - (vb - va) * psi(lam, D)
    if lam != 0.0:
        local = local * math.exp(-lam * (t_end - b))
    return local


@njit(cache=True)
def _add(total, comp, x):
    """One step of Neumaier's compensated sum: (total, comp) + x."""
    t = total + x
    if abs(total) >= abs(x):
        comp += (total - t) + x
    else:
        comp += (x - t) + total
    return t, comp


# --- piecewise-linear terms: data = [period, n, t[n], v[n], piece slopes[n]] -------------------
@njit(cache=True)
def _pl_interp(d, o, n, x):
    tl = o + 2
    vl = tl + n
    if x >= d[tl + n - 1]:
        return d[vl + n - 1]
    j = np.searchsorted(d[tl:tl + n], x, side="right") - 1
    if d[tl + j] == x:
        return d[vl + j]
    s = (d[vl + j + 1] - d[vl + j]) / (d[tl + j + 1] - d[tl + j])
    return s * (x - d[tl + j]) + d[vl + j]


@njit(cache=True)
def _pl_local_exp(d, o, n, a, b, lam):
    """int_a^b exp(-lam (b - s)) r(s) ds in local time (0 <= a <= b)."""
    tl = o + 2
    knots = d[tl:tl + n]
    i0 = np.searchsorted(knots, a, side="right")
    i1 = np.searchsorted(knots, b, side="left")
    total = 0.0
    comp = 0.0
    pa = a
    va = _pl_interp(d, o, n, a)
    for i in range(i0, i1 + 1):
        pb = knots[i] if i < i1 else b
        vb = _pl_interp(d, o, n, pb)
        x = _piece_exp(pa, pb, va, vb, b, lam)
        total, comp = _add(total, comp, x)
        pa, va = pb, vb
    return total + comp


@njit(cache=True)
def _pl_exp(d, o, n, t0, t1, lam):
    T = d[o]
    if T == 0.0:
        return _pl_local_exp(d, o, n, t0, t1, lam)
    D = t1 - t0
    s0 = np.fmod(t0, T)
    head_len = T - s0
    if D <= head_len:
        return _pl_local_exp(d, o, n, s0, s0 + D, lam)
    head = _pl_local_exp(d, o, n, s0, T, lam)
    rest = D - head_len
    k = int(math.floor(rest / T))
    tail_len = rest - k * T
    if tail_len < 0.0:
        k -= 1
        tail_len = rest - k * T
    if tail_len > T:
        k += 1
        tail_len = max(0.0, rest - k * T)
    one = _pl_local_exp(d, o, n, 0.0, T, lam) if k > 0 else 0.0
    tail = _pl_local_exp(d, o, n, 0.0, tail_len, lam) if tail_len > 0 else 0.0
    if lam == 0.0:
        return csum2(head, one * k, tail)
    w_head = math.exp(-lam * (tail_len + k * T))
    w_full = math.exp(-lam * tail_len)
    return csum2(w_head * head, w_full * one * _geometric(lam, T, k), tail)


@njit(cache=True)
def _pl_slope_range(d, o, n, a, b):
    tl = o + 2
    pl = tl + 2 * n
    knots = d[tl:tl + n]
    last = n - 2 if d[o] != 0.0 else n - 1  # periodic: n-1 pieces; held: n-1 pieces + the tail
    i0 = np.searchsorted(knots, a, side="right") - 1
    i1 = (np.searchsorted(knots, b, side="left") - 1) if b > a else i0
    i0 = min(max(i0, 0), last)
    i1 = min(max(i1, i0), last)
    lo = d[pl + i0]
    hi = lo
    for i in range(i0 + 1, i1 + 1):
        v = d[pl + i]
        lo = min(lo, v)
        hi = max(hi, v)
    return lo, hi


@njit(cache=True)
def _pl_dbounds(d, o, n, t0, t1):
    if n == 1:
        return 0.0, 0.0
    T = d[o]
    tl = o + 2
    if T == 0.0:
        b = t1 if math.isfinite(t1) else max(t0, d[tl + n - 1]) + 1.0
        return _pl_slope_range(d, o, n, t0, b)
    if t1 - t0 >= T:
        lo = np.inf
        hi = -np.inf
        for i in range(n - 1):
            lo = min(lo, d[tl + 2 * n + i])
            hi = max(hi, d[tl + 2 * n + i])
        return lo, hi
    s0 = np.fmod(t0, T)
    s1 = s0 + (t1 - t0)
    if s1 <= T:
        return _pl_slope_range(d, o, n, s0, s1)
    a, b = _pl_slope_range(d, o, n, s0, T)
    c, e = _pl_slope_range(d, o, n, 0.0, s1 - T)
    return min(a, c), max(b, e)


@njit(cache=True)
def _pl_deriv(d, o, n, t):
    if n == 1:
        return 0.0
    T = d[o]
    tl = o + 2
    npieces = n if T == 0.0 else n - 1
    s = np.fmod(t, T) if T != 0.0 else t
    i = np.searchsorted(d[tl:tl + n], s, side="right") - 1
    i = min(max(i, 0), npieces - 1)
    return d[tl + 2 * n + i]


# --- step terms: data = [value, t0, rise, initial, slope] --------------------------------------
@njit(cache=True)
def _step_eval(d, o, t):
    value, t0, rise, initial = d[o], d[o + 1], d[o + 2], d[o + 3]
    if t < t0:
        return initial
    if rise > 0 and t < t0 + rise:
        return initial + (value - initial) * ((t - t0) / rise)
    return value


@njit(cache=True)
def _step_exp(d, o, t0, t1, lam):
    value, s0, rise, initial = d[o], d[o + 1], d[o + 2], d[o + 3]
    total = 0.0
    comp = 0.0
    for piece in range(3):
        if piece == 0:
            if not s0 > 0:
                continue
            pa, pb, qa, qb = 0.0, s0, initial, initial
        elif piece == 1:
            if not rise > 0:
                continue
            pa, pb, qa, qb = s0, s0 + rise, initial, value
        else:
            pa, pb, qa, qb = s0 + rise, np.inf, value, value
        lo, hi = max(pa, t0), min(pb, t1)
        if hi <= lo:
            continue
        if qa == qb:
            ua = qa
            ub = qa
        else:
            ua = initial + (value - initial) * ((lo - s0) / rise)
            ub = initial + (value - initial) * ((hi - s0) / rise)
        x = _piece_exp(lo, hi, ua, ub, t1, lam)
        total, comp = _add(total, comp, x)
    return total + comp


@njit(cache=True)
def _step_dbounds(d, o, t0, t1):
    value, s0, rise, initial, slope = d[o], d[o + 1], d[o + 2], d[o + 3], d[o + 4]
    jumps = rise == 0.0 and s0 > 0.0 and value != initial
    if jumps:
        if t0 < s0 < t1:
            return (0.0, np.inf) if value > initial else (-np.inf, 0.0)
        return 0.0, 0.0
    if rise == 0.0 or value == initial:
        return 0.0, 0.0
    a, b = s0, s0 + rise
    if t1 > t0:
        on_ramp = t0 < b and t1 > a
        off_ramp = t0 < a or t1 > b
    else:
        on_ramp = a <= t0 < b
        off_ramp = not on_ramp
    lo = np.inf
    hi = -np.inf
    if on_ramp:
        lo, hi = slope, slope
    if off_ramp:
        lo, hi = min(lo, 0.0), max(hi, 0.0)
    return lo, hi


# --- sine terms: data = [offset, amplitude, omega, phase] --------------------------------------
@njit(cache=True)
def _sine_exp_value(d, o, t0, t1, lam):
    """(E(t0, t1; lam), r(t1)) of a sine term: the phase at t1 is reduced once for both."""
    offset, amp, w, ph = d[o], d[o + 1], d[o + 2], d[o + 3]
    D = t1 - t0
    if amp == 0.0:
        return offset * phi1(lam, D), offset
    x, y = lam * D, w * D
    if x * x + y * y <= 1.0:
        part_o = offset * phi1(lam, D)
        z = complex(x, y)
        mz = -z
        acc = complex(_INV_FACT[21], 0.0)
        for k in range(21, 0, -1):
            acc = acc * mz + _INV_FACT[k]
        vr, vi = D * acc.real, D * acc.imag
    else:
        em = math.expm1(-x)  # shared with phi1(lam, D) (the same operations)
        part_o = offset * (phi1(lam, D) if (lam == 0.0 or x < 1e-8) else -em / lam)
        ha, la = reduced_phase(w, t0, 0.0)
        hb, lb = reduced_phase(w, t1, 0.0)
        yr = (hb - ha) + (lb - la)
        ex = math.exp(-x)
        sh = math.sin(0.5 * yr)
        nr = -em + ex * 2.0 * (sh * sh)
        ni = ex * math.sin(yr)
        # (nr + i ni) / (lam + i w), w > 0
        den = lam * lam + w * w
        vr, vi = (nr * lam + ni * w) / den, (ni * lam - nr * w) / den
    hi, lo = reduced_phase(w, t1, ph)
    sh, ch = math.sin(hi), math.cos(hi)
    sb, cb = sh + ch * lo, ch - sh * lo
    part_a = amp * (sb * vr + cb * vi)
    return part_o + part_a, offset + amp * sb


@njit(cache=True)
def _sine_dbounds(d, o, t0, t1):
    amp, w, ph = d[o + 1], d[o + 2], d[o + 3]
    L = abs(amp) * w
    if L == 0.0:
        return 0.0, 0.0
    if math.isinf(t1):
        return -L, L
    hi, lo = reduced_phase(w, t0, ph)
    clo, chi = _sin_range(hi + lo + 0.5 * PI, w * (t1 - t0))
    k = amp * w
    a, b = k * clo, k * chi
    pad = 8 * EPS * L
    return max(-L, min(a, b) - pad), min(L, max(a, b) + pad)


# --- the program -------------------------------------------------------------------------------
@njit(cache=True)
def r_eval(codes, offs, sizes, d, t):
    """r(t) (a Sum adds its terms in order from 0.0, as Sum._eval_scalar)."""
    out = 0.0
    for i in range(codes.size):
        c, o = codes[i], offs[i]
        if c == CONSTANT:
            v = d[o]
        elif c == STEP:
            v = _step_eval(d, o, t)
        elif c == SINE:
            hi, lo = reduced_phase(d[o + 2], t, d[o + 3])
            v = d[o] + d[o + 1] * (math.sin(hi) + math.cos(hi) * lo)
        else:
            n = int(d[o + 1])
            T = d[o]
            v = _pl_interp(d, o, n, np.fmod(t, T) if T != 0.0 else t)
        out = v if codes.size == 1 else out + v
    return out


@njit(cache=True)
def r_deriv(codes, offs, sizes, d, t):
    """r'(t+)."""
    out = 0.0
    for i in range(codes.size):
        c, o = codes[i], offs[i]
        if c == CONSTANT:
            v = 0.0
        elif c == STEP:
            v = d[o + 4] if (d[o + 2] > 0 and d[o + 1] <= t < d[o + 1] + d[o + 2]) else 0.0
        elif c == SINE:
            hi, lo = reduced_phase(d[o + 2], t, d[o + 3])
            v = (d[o + 1] * d[o + 2]) * (math.cos(hi) - math.sin(hi) * lo)
        else:
            v = _pl_deriv(d, o, int(d[o + 1]), t)
        out = v if codes.size == 1 else out + v
    return out


@njit(cache=True)
def r_dbounds(codes, offs, sizes, d, t0, t1):
    """Rigorous enclosure (lo, hi) of r'(t+) on the window [t0, t1) (Signal.derivative_bounds)."""
    lo = 0.0
    hi = 0.0
    for i in range(codes.size):
        c, o = codes[i], offs[i]
        if c == CONSTANT:
            a, b = 0.0, 0.0
        elif c == STEP:
            a, b = _step_dbounds(d, o, t0, t1)
        elif c == SINE:
            a, b = _sine_dbounds(d, o, t0, t1)
        else:
            a, b = _pl_dbounds(d, o, int(d[o + 1]), t0, t1)
        if codes.size == 1:
            return a, b
        lo += a
        hi += b
    return lo, hi


@njit(cache=True)
def r_exp_integral_value(codes, offs, sizes, d, t0, t1, lam):
    """(E(t0, t1; lam), r(t1)) in one pass (t1 > t0): what a piece needs for u and e at one time."""
    total = 0.0
    comp = 0.0
    value = 0.0
    for i in range(codes.size):
        c, o = codes[i], offs[i]
        if c == SINE:
            x, v = _sine_exp_value(d, o, t0, t1, lam)
        elif c == CONSTANT:
            x, v = d[o] * phi1(lam, t1 - t0), d[o]
        elif c == STEP:
            x, v = _step_exp(d, o, t0, t1, lam), _step_eval(d, o, t1)
        else:
            n = int(d[o + 1])
            T = d[o]
            x = _pl_exp(d, o, n, t0, t1, lam)
            v = _pl_interp(d, o, n, np.fmod(t1, T) if T != 0.0 else t1)
        if codes.size == 1:
            return x, v
        total, comp = _add(total, comp, x)
        value += v
    return total + comp, value


@njit(cache=True)
def r_exp_integral(codes, offs, sizes, d, t0, t1, lam):
    """E(t0, t1; lam) = int_{t0}^{t1} exp(-lam (t1 - s)) r(s) ds, lam >= 0."""
    if t1 == t0:
        return 0.0
    return r_exp_integral_value(codes, offs, sizes, d, t0, t1, lam)[0]
