"""Level sets and crossings of non-decreasing curves (the points u1, u2 of arXiv:2603.03891).

``level_set`` is {x : f(x) = level} as an interval (exact for piecewise-linear
curves, by bisection to adjacent floats otherwise); ``first_reach`` and
``last_below`` are its ends (by root finding for other curves); ``crossing`` is
where a monotone motion along a branch first meets a level, with the slope of the
piece it arrives on (``approach_slope``); ``curve_levels`` lists the flat levels
and knot values a strategy draws levels from.
"""

from __future__ import annotations

import math

import numpy as np

from ..errors import ParameterTypeError
from .piecewise_linear import PiecewiseLinear

EPS = float(np.finfo(float).eps)


def _find(pred, start: float, direction: int, want: bool, limit: float = 1e12):
    """A point x = start + direction * 2^k (or start) with bool(pred(x)) == want, or None."""
    step = 1.0
    x = start
    while abs(x - start) <= limit:
        if bool(pred(x)) == want:
            return x
        x = start + direction * step
        step *= 2.0
    return None


def _bisect(pred, a: float, b: float) -> tuple[float, float]:
    """pred(a) False, pred(b) True, pred monotone: shrink [a, b] (or [b, a]) to adjacent floats."""
    for _ in range(200):
        m = 0.5 * (a + b)
        if not (min(a, b) < m < max(a, b)) or abs(b - a) <= 2 * EPS * max(1.0, abs(a), abs(b)):
            break
        if pred(m):
            b = m
        else:
            a = m
    return a, b


def level_set(curve, level: float):
    """{x : curve(x) = level} as (lo, hi) (ends may be +-inf), or None when empty.

    Exact for piecewise-linear curves; by bisection to adjacent floats otherwise.
    """
    if isinstance(curve, PiecewiseLinear):
        return curve.level_set(level)
    rng = curve.range
    if level < rng.inf or level > rng.sup:
        return None
    if (level == rng.inf and not rng.inf_attained) or (level == rng.sup and not rng.sup_attained):
        return None
    ge = lambda x: float(curve(x)) >= level  # noqa: E731
    gt = lambda x: float(curve(x)) > level  # noqa: E731
    b = _find(ge, 0.0, +1, True)
    a2 = _find(gt, 0.0, -1, False)
    if b is None or a2 is None:
        return None
    a = _find(ge, 0.0, -1, False)
    lo = -math.inf if a is None else _bisect(ge, a, b)[1]
    b2 = _find(gt, 0.0, +1, True)
    hi = math.inf if b2 is None else _bisect(gt, a2, b2)[0]
    probe = lo if math.isfinite(lo) else hi
    if math.isfinite(probe) and abs(float(curve(probe)) - level) > 1e-9 * max(1.0, abs(level)):
        return None
    return (lo, max(lo, hi))


def approach_slope(phi: PiecewiseLinear, v: float, d: int) -> float:
    """Slope of the piecewise-linear branch phi on the side of v that a motion in direction d comes from.

    v comes from a level set and may land an ulp beyond a knot; a knot within a few ulps of v counts as v
    itself (otherwise a kink at v would give the slope of the piece on the far side).
    """
    X, slopes = phi.segments()
    tol = 64 * EPS * max(1.0, abs(v))
    if d > 0:
        j = int(np.searchsorted(X, v - tol, side="left"))  # X[j-1] < v - tol <= X[j]
    else:
        j = int(np.searchsorted(X, v + tol, side="right"))  # X[j-1] <= v + tol < X[j]
    return float(slopes[j])


def crossing(phi, u: float, d: int, level: float):
    """d = +1: min{v >= u : phi(v) >= level}; d = -1: max{v <= u : phi(v) <= level}.

    Returns (v, slope) with the slope of phi on the side of v that u comes from (``approach_slope`` for a
    piecewise-linear phi, also when level is a knot value), ("diverge", None) when there is no such v, or
    (None, None) when undecided.
    """
    if isinstance(phi, PiecewiseLinear):
        ls = phi.level_set(level)
        if ls is None:
            return "diverge", None
        v = ls[0] if d > 0 else ls[1]
        if not math.isfinite(v):
            return None, None
        return float(v), approach_slope(phi, float(v), d)
    rng = phi.range
    if d > 0 and (level > rng.sup or (level == rng.sup and not rng.sup_attained)):
        return "diverge", None
    if d < 0 and (level < rng.inf or (level == rng.inf and not rng.inf_attained)):
        return "diverge", None
    pred = (lambda x: float(phi(x)) >= level) if d > 0 else (lambda x: float(phi(x)) <= level)
    b = _find(pred, u, d, True)
    if b is None:
        return None, None
    _, v = _bisect(pred, u, b)
    slope = float(phi.derivative(v - d * 1e-9 * max(1.0, abs(v))))
    return float(v), slope


def first_reach(curve, level: float):
    """min{u : curve(u) >= level}, or None if the curve never reaches level."""
    rng = curve.range
    if level > rng.sup or (level == rng.sup and not rng.sup_attained):
        return None
    if hasattr(curve, "level_set") and level >= rng.inf:
        ls = curve.level_set(level) if level <= rng.sup else None
        if ls is not None:
            return ls[0]
    from scipy.optimize import brentq

    lo, hi = -1.0, 1.0
    while curve(lo) >= level:
        lo *= 2
        if lo < -1e12:
            return -math.inf
    while curve(hi) < level:
        hi *= 2
        if hi > 1e12:
            return None
    return brentq(lambda x: curve(x) - level, lo, hi, xtol=1e-14)


def last_below(curve, level: float):
    """max{u : curve(u) <= level}, or None if the curve is never that low."""
    rng = curve.range
    if level < rng.inf or (level == rng.inf and not rng.inf_attained):
        return None
    if hasattr(curve, "level_set") and level <= rng.sup:
        ls = curve.level_set(level) if level >= rng.inf else None
        if ls is not None:
            return ls[1]
    from scipy.optimize import brentq

    lo, hi = -1.0, 1.0
    while curve(hi) <= level:
        hi *= 2
        if hi > 1e12:
            return math.inf
    while curve(lo) > level:
        lo *= 2
        if lo < -1e12:
            return None
    return brentq(lambda x: curve(x) - level, lo, hi, xtol=1e-14)


def _flat_levels(curve: PiecewiseLinear, ends_first: bool) -> list[float]:
    """Levels of the flat pieces: the flat extensions (left, right) and the interior flats, in knot order."""
    interior = [float(curve.y[i]) for i, s in enumerate(curve.slopes) if s == 0]
    ends = [float(curve.y[0])] if curve.left_slope == 0 else []
    if curve.right_slope == 0:
        ends.append(float(curve.y[-1]))
    return ends + interior if ends_first else interior + ends


def curve_levels(curve) -> tuple[list[float], list[float]]:
    """(flat levels, knot values) of a piecewise-linear curve, flat ends first; ([finite inf/sup], []) otherwise."""
    if isinstance(curve, PiecewiseLinear):
        return _flat_levels(curve, ends_first=True), [float(v) for v in curve.y]
    rng = curve.range
    return [v for v in (rng.inf, rng.sup) if math.isfinite(v)], []


def curve_levels_interior_first(curve: PiecewiseLinear) -> tuple[list[float], list[float]]:
    """``curve_levels`` with the interior flats listed before the flat ends (piecewise-linear curves only).

    The order is what a strategy's ``sampled_from`` draws from, so both orders are kept.
    """
    if not isinstance(curve, PiecewiseLinear):
        raise ParameterTypeError("curve", "a PiecewiseLinear curve", curve)
    return _flat_levels(curve, ends_first=False), [float(v) for v in curve.y]
