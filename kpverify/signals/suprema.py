"""Rigorous suprema by branch and bound (SaturatingBurst's bounds and Lipschitz constants)."""

from __future__ import annotations

import numpy as np

from .doubledouble import EPS


def bb_sup(upper, value, a, b, *, fixed_ub: float, tol: float, max_levels: int, max_pieces: int,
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
        if a.size > max_pieces or np.all(b - a <= 8 * EPS * np.maximum(1.0, np.abs(b))):
            return max(result, float(ub.max()))
        m = 0.5 * (a + b)
        best = max(best, float(np.max(value(m))))
        a, b = np.concatenate([a, m]), np.concatenate([m, b])
    return max(result, float(np.max(upper(a, b))))
