"""Interval enclosures: the range of sin over a phase interval, and interval products.

They serve the rigorous derivative bounds of Sine and the enclosures of SaturatingBurst.
"""

from __future__ import annotations

import math

import numpy as np

from .doubledouble import EPS, PI, TWO_PI


def sin_range_scalar(a: float, width: float):
    """``sin_range`` for one float theta = a and width (the same enclosure, in plain floats)."""
    if width >= TWO_PI:
        return -1.0, 1.0
    b = a + width
    h = 0.5 * PI
    has_max = (a <= h <= b) or (a <= h + TWO_PI <= b) or (a <= h - TWO_PI <= b)
    has_min = (a <= -h <= b) or (a <= 3 * h <= b) or (a <= -h + 2 * TWO_PI <= b)
    sa, sb = math.sin(a), math.sin(b)
    pad = 4 * EPS * (abs(a) + abs(b) + max(abs(sa), abs(sb))) + 1e-300
    hi = 1.0 if has_max else min(1.0, max(sa, sb) + pad)
    lo = -1.0 if has_min else max(-1.0, min(sa, sb) - pad)
    return lo, hi


def sin_range(theta, width):
    """Enclosure [lo, hi] of sin over [theta, theta + width] (arrays; |theta| <~ pi, width >= 0).

    Padded by the rounding of the arguments (relative, so a tiny phase keeps a tiny enclosure).
    """
    a = np.asarray(theta, float)
    width = np.asarray(width, float)
    b = a + width
    full = width >= TWO_PI
    h = 0.5 * PI

    def has(p):
        return (a <= p) & (b >= p)

    has_max = full | has(h) | has(h + TWO_PI) | has(h - TWO_PI)
    has_min = full | has(-h) | has(3 * h) | has(-h + 2 * TWO_PI)
    sa, sb = np.sin(a), np.sin(b)
    pad = 4 * EPS * (np.abs(a) + np.abs(b) + np.maximum(np.abs(sa), np.abs(sb))) + 1e-300
    hi = np.where(has_max, 1.0, np.minimum(1.0, np.maximum(sa, sb) + pad))
    lo = np.where(has_min, -1.0, np.maximum(-1.0, np.minimum(sa, sb) - pad))
    return lo, hi


def imul(alo, ahi, blo, bhi):
    """Interval product (arrays); 0 * inf counts as 0 (an exact zero factor)."""
    with np.errstate(invalid="ignore"):
        p = np.stack([alo * blo, alo * bhi, ahi * blo, ahi * bhi])
    p = np.where(np.isnan(p), 0.0, p)
    return p.min(axis=0), p.max(axis=0)
