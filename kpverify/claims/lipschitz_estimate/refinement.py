"""The refinements of the common grid of (qw): exact (every knot and held-value crossing), or dense.

Between two points of the exact refinement every element state of both inputs is linear in t,
so the maximum of |H1 - H2| over the continuous interval is attained at a point of the grid
(docs/claims/lipschitz_estimate.md).
"""

from __future__ import annotations

import math

import numpy as np

#: points inserted per sample interval when the curves are not piecewise linear
DENSE = 48


def break_values(element, w_held: float) -> np.ndarray:
    """Input values where an element's state, held at w_held, may stop being linear in u.

    The knots of gamma_l and gamma_r and the finite ends of the level sets
    {gamma_r = w_held} and {gamma_l = w_held}.
    """
    vals = [element.left.x, element.right.x]
    for c in (element.left, element.right):
        ls = c.level_set(float(w_held))
        if ls is not None:
            vals.append(np.asarray([x for x in ls if math.isfinite(x)], dtype=float))
    return np.concatenate(vals)


def exact_refinement(t, u1, u2, elements, held1, held2):
    """Refine the common grid so that every element state of both inputs is linear between points.

    ``held_k`` (n, m): the element states of input k at the samples (the value
    held from the previous sample on each interval).  Returns (t, u1, u2, orig)
    with ``orig`` the indices of the original samples in the refined grid.  An
    inserted point caused by input k carries u_k = the break value exactly; the
    other input is interpolated there.
    """
    t = np.asarray(t, float)
    us = (np.asarray(u1, float), np.asarray(u2, float))
    helds = (np.asarray(held1, float), np.asarray(held2, float))
    T, U1, U2, orig = [t[0]], [us[0][0]], [us[1][0]], [0]
    for j in range(t.size - 1):
        ta, tb = t[j], t[j + 1]
        pts = {}  # time -> [u1 value or None, u2 value or None]
        for k in (0, 1):
            ua, ub = us[k][j], us[k][j + 1]
            if ua == ub:
                continue
            lo, hi = min(ua, ub), max(ua, ub)
            vals = np.concatenate([break_values(e, helds[k][j, i]) for i, e in enumerate(elements)])
            vals = np.unique(vals[(vals > lo) & (vals < hi)])
            for x in vals:
                tau = ta + (x - ua) / (ub - ua) * (tb - ta)
                if not (ta < tau < tb):
                    continue
                slot = pts.setdefault(float(tau), [None, None])
                slot[k] = float(x)
        for tau in sorted(pts):
            slot = pts[tau]
            th = (tau - ta) / (tb - ta)
            T.append(tau)
            U1.append(slot[0] if slot[0] is not None else us[0][j] + (us[0][j + 1] - us[0][j]) * th)
            U2.append(slot[1] if slot[1] is not None else us[1][j] + (us[1][j + 1] - us[1][j]) * th)
        T.append(tb)
        U1.append(us[0][j + 1])
        U2.append(us[1][j + 1])
        orig.append(len(T) - 1)
    return np.asarray(T), np.asarray(U1), np.asarray(U2), np.asarray(orig)


def dense_refinement(t, u1, u2, per_interval: int = DENSE):
    """Insert ``per_interval`` - 1 uniform points in every sample interval (linear interpolation)."""
    t = np.asarray(t, float)
    th = np.arange(per_interval) / per_interval
    T = [t[0]]
    U1 = [u1[0]]
    U2 = [u2[0]]
    orig = [0]
    for j in range(t.size - 1):
        for s in th[1:]:
            T.append(t[j] + (t[j + 1] - t[j]) * s)
            U1.append(u1[j] + (u1[j + 1] - u1[j]) * s)
            U2.append(u2[j] + (u2[j + 1] - u2[j]) * s)
        T.append(t[j + 1])
        U1.append(u1[j + 1])
        U2.append(u2[j + 1])
        orig.append(len(T) - 1)
    return np.asarray(T), np.asarray(U1), np.asarray(U2), np.asarray(orig)


def envelope_bound(a1, b1, a2, b2):
    """sup |f1 - f2| on an interval where f1 runs monotonically a1 -> b1 and f2 a2 -> b2."""
    return np.maximum(np.maximum(a1, b1) - np.minimum(a2, b2), np.maximum(a2, b2) - np.minimum(a1, b1))
