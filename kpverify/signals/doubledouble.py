"""Double-double arithmetic (Dekker's two-product, Knuth's two-sum) for accurate phases.

``reduced_phase`` gives omega*t + phase reduced modulo 2 pi as an unevaluated sum hi + lo,
so sin(omega t + phase) is accurate to a few ulps even for large omega*t; the ``*_scalar``
versions do the same operations in plain Python floats (the solvers' hot path).  Also the
float constants the signals share: EPS, PI, TWO_PI = fl(2 pi) and TWO_PI_LO = 2 pi - TWO_PI.
"""

from __future__ import annotations

import math

import numpy as np


EPS = float(np.finfo(float).eps)
TWO_PI = 6.283185307179586
TWO_PI_LO = 2.4492935982947064e-16  # 2*pi - TWO_PI
PI = math.pi
_SPLIT = 134217729.0  # 2**27 + 1 (Dekker)


def two_sum(a, b):
    """(s, e) with s = fl(a + b) and s + e = a + b exactly (Knuth's two-sum)."""
    s = a + b
    bb = s - a
    return s, (a - (s - bb)) + (b - bb)


def split(a):
    """(hi, lo) with hi + lo = a, each with half of the mantissa (Dekker's split)."""
    c = _SPLIT * a
    hi = c - (c - a)
    return hi, a - hi


def two_prod(a, b):
    """(p, e) with p = fl(a * b) and p + e = a * b exactly (Dekker's two-product)."""
    p = a * b
    ah, al = split(a)
    bh, bl = split(b)
    return p, ((ah * bh - p) + ah * bl + al * bh) + al * bl


_TWO_PI_H, _TWO_PI_L = split(TWO_PI)


def reduced_phase_scalar(omega: float, t: float, phase: float = 0.0):
    """``reduced_phase`` for one float t, in plain Python floats (the solver's hot path).

    The same operations as ``reduced_phase`` (two_prod, two_sum, the nearest k, two_prod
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
    k = s / TWO_PI
    if -4503599627370496.0 < k < 4503599627370496.0:  # |k| >= 2^52 is integral already (inf, nan: as np.rint)
        k = float(round(k))
    kh = k * TWO_PI
    c = _SPLIT * k
    kah = c - (c - k)
    kal = k - kah
    kl = ((kah * _TWO_PI_H - kh) + kah * _TWO_PI_L + kal * _TWO_PI_H) + kal * _TWO_PI_L
    r = s - kh
    small = (se - kl) - k * TWO_PI_LO
    hi = r + small
    bb = hi - r
    return hi, (r - (hi - bb)) + (small - bb)


def sin_cos_scalar(omega: float, t: float, phase: float = 0.0):
    """``sin_cos`` for one float t, in plain Python floats."""
    hi, lo = reduced_phase_scalar(omega, t, phase)
    sh, ch = math.sin(hi), math.cos(hi)
    return sh + ch * lo, ch - sh * lo


def reduced_phase(omega: float, t, phase: float = 0.0):
    """(hi, lo) with hi + lo = omega*t + phase (mod 2 pi) to ~1e-32 relative; |hi| <~ pi."""
    t = np.asarray(t, dtype=float)
    p, pe = two_prod(np.float64(omega), t)
    s, se = two_sum(p, np.float64(phase))
    se = se + pe
    k = np.rint(s / TWO_PI)
    kh, kl = two_prod(k, np.float64(TWO_PI))
    r = s - kh  # exact (Sterbenz) for the nearest k
    small = (se - kl) - k * TWO_PI_LO
    return two_sum(r, small)


def sin_cos(omega: float, t, phase: float = 0.0):
    """sin and cos of omega*t + phase with the phase reduced accurately."""
    hi, lo = reduced_phase(omega, t, phase)
    sh, ch = np.sin(hi), np.cos(hi)
    return sh + ch * lo, ch - sh * lo
