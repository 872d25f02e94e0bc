"""Frozen-memory orbits of a T-periodic input, the invariant box, the curves' reach.

While u stays in the band {u : gamma_r(u) <= w <= gamma_l(u)} the memory w does not move and
u - u0 = K int_0^t (r - w); with w = mean r that is a T-periodic orbit, one for every u0 whose
excursion fits the band (the continuum behind the periodic-input theorem's failures,
arXiv:2603.03891, Theorem 3.6; docs/claims/periodic.md).
"""

from __future__ import annotations

import math

import numpy as np

from ..curves import first_reach, last_below
from .limits import boundary_pair
from .poincare import period_of


def invariant_box(op, r, u0: float):
    """[min(u0, u_lo), max(u0, u_hi)] with gamma_r(u_hi) >= sup r, gamma_l(u_lo) <= inf r, or None.

    Where u > u_hi the output is >= gamma_r(u) >= sup r >= r, so u' <= 0 (and the mirror
    below u_lo): the interval is invariant, and with it the compact admissible set over it.
    """
    left, right = boundary_pair(op)
    r_lo, r_hi = r.bounds
    u_hi = first_reach(right, r_hi)
    u_lo = last_below(left, r_lo)
    if u_hi is None or u_lo is None:
        return None
    return float(min(u0, u_lo)), float(max(u0, u_hi))


def mean_of(r) -> float:
    """(1/T) int_0^T r of a T-periodic signal."""
    T = period_of(r)
    return float(r.integral(0.0, T) / T)


def frozen_band(op, level: float):
    """{u : gamma_r(u) <= level <= gamma_l(u)} as (lo, hi) (ends may be infinite), or None."""
    left, right = boundary_pair(op)
    lo = first_reach(left, level)
    hi = last_below(right, level)
    if lo is None or hi is None or lo > hi:
        return None
    return lo, hi


def frozen_excursion(r, K: float, level: float, n: int = 4001):
    """(min, max) over one period of U(t) = K int_0^t (r - level): u - u0 while the memory is frozen."""
    T = period_of(r)
    t = np.linspace(0.0, T, n)
    bp = getattr(r, "breakpoints", None)
    if bp is not None:
        t = np.union1d(t, np.asarray(r.breakpoints(0.0, T), float))
    rt = np.asarray(r(t), float) - level
    U = K * np.concatenate([[0.0], np.cumsum(0.5 * (rt[1:] + rt[:-1]) * np.diff(t))])
    return float(U.min()), float(U.max())


def frozen_range(op, r, K: float, u_limits=(-math.inf, math.inf)):
    """(lo, hi, mean r): the u0 in ``u_limits`` for which (u0, mean r) is a frozen T-periodic state, or None."""
    m = mean_of(r)
    band = frozen_band(op, m)
    if band is None:
        return None
    U_min, U_max = frozen_excursion(r, K, m)
    # the excursion is a quadrature (error ~1e-7 relative): keep 1e-6 inside the band
    pad = 1e-6 * max(1.0, U_max - U_min, abs(band[0]) if math.isfinite(band[0]) else 1.0,
                     abs(band[1]) if math.isfinite(band[1]) else 1.0)
    lo = max(band[0] - U_min + pad, u_limits[0])
    hi = min(band[1] - U_max - pad, u_limits[1])
    return (float(lo), float(hi), m) if lo <= hi else None


def reach_interval(op, lo: float, hi: float):
    """[inf gamma_l, sup gamma_r] within [lo, hi] (strictly inside where the bound is not attained), or None.

    Known limitation: an infinite end (a curve unbounded below or above) gives nan here, hence None.
    """
    left, right = boundary_pair(op)
    rl, rr = left.range, right.range
    a = rl.inf if rl.inf_attained else rl.inf + 1e-3 * max(1.0, abs(rl.inf))
    b = rr.sup if rr.sup_attained else rr.sup - 1e-3 * max(1.0, abs(rr.sup))
    a, b = max(a, lo), min(b, hi)
    return (float(a), float(b)) if a <= b else None
