"""The forward Euler loop of ``euler.py`` compiled with numba (issue #14; scheme of arXiv:2603.03891).

Imported only by ``solve_euler`` on its first compiled run, so ``import kpverify`` does not import
numba; the kernels compile on their first call and are cached on disk (``cache=True``).  The
arithmetic is the Python loop's, operation for operation (same clamps, same curve formulas, the
same left-to-right sum of the weighted outputs), so both give bitwise the same numbers
(tests/test_solvers_euler_compiled.py).

A plan is a GeneralizedPlay or a ParallelPlays of them whose boundary curves are all
``PiecewiseLinear``, ``TanhCurve`` or ``LogisticCurve``: curve j (element i's gamma_l is 2 i, its
gamma_r 2 i + 1) is of kind ``kinds[j]`` (``PL``, ``TANH``, ``LOGISTIC``).  A piecewise-linear curve has
knots ``xs[lo[j]:hi[j]]``, values ``ys[...]``, piece slopes ``sl[...]`` (the last entry of each curve
unused) and end slopes ``ls[j]``, ``rs[j]`` (0 for constant extrapolation, as the class defines); a
sigmoid has ``par[j] = (lower, upper, center, width)`` and the scalar formula of ``curves.smooth``.
"""

from __future__ import annotations

import math

import numpy as np
from ..jitcache import njit

#: curve kinds of a plan
PL, TANH, LOGISTIC = 0, 1, 2


@njit(cache=True, inline="always")
def _curve(x, xs, ys, sl, a, b, ls, rs):
    """The value at x of the piecewise-linear curve on knots xs[a:b] (``euler.scalar_curve``'s formulas)."""
    x0 = xs[a]
    xn = xs[b - 1]
    if x <= x0:
        return ys[a] + ls * (x - x0)
    if x >= xn:
        return ys[b - 1] + rs * (x - xn)
    lo = a
    hi = b
    while lo < hi:  # bisect_right: the first knot > x
        mid = (lo + hi) // 2
        if x < xs[mid]:
            hi = mid
        else:
            lo = mid + 1
    i = lo - 1
    return ys[i] + sl[i] * (x - xs[i])


@njit(cache=True, inline="always")
def _sigmoid(x, kind, lower, upper, center, scale):
    """A sigmoid curve at x (``Sigmoid.__call__``'s scalar path, operation for operation)."""
    z = (x - center) / scale
    if kind == TANH:
        s = 0.5 * (1.0 + math.tanh(z))
    elif z >= 0:
        s = 1.0 / (1.0 + math.exp(-z))
    else:
        s = math.exp(z) / (1.0 + math.exp(z))
    return lower + (upper - lower) * s


@njit(cache=True, inline="always")
def bounds_at(x, j, kinds, par, xs, ys, sl, lo, hi, ls, rs):
    """(gamma_r,j(x), gamma_l,j(x)) of element j of a plan."""
    a, b = 2 * j + 1, 2 * j  # gamma_r, gamma_l
    if kinds[a] == PL:
        low = _curve(x, xs, ys, sl, lo[a], hi[a], ls[a], rs[a])
    else:
        low = _sigmoid(x, kinds[a], par[a, 0], par[a, 1], par[a, 2], par[a, 3])
    if kinds[b] == PL:
        high = _curve(x, xs, ys, sl, lo[b], hi[b], ls[b], rs[b])
    else:
        high = _sigmoid(x, kinds[b], par[b, 0], par[b, 1], par[b, 2], par[b, 3])
    return low, high


@njit(cache=True)
def run_chunk(rr, step0, n, dt, t_end, K, u, w, state, scalar, weights, c0, k,
              kinds, par, xs, ys, sl, lo, hi, ls, rs, every, ts, us, ws, stored):
    """Steps step0 .. step0 + len(rr) - 1 of the Euler loop (rr[i] = r(t_{step0+i})); returns (u, w, stored).

    ``state`` (the element outputs) is updated in place; every ``every``-th point and the last
    (step n) are written to ts, us, ws at index ``stored`` onwards.
    """
    m = state.shape[0]
    for i in range(rr.shape[0]):
        s = step0 + i
        h = dt if s + 1 < n else t_end - s * dt
        u_new = u + h * K * (rr[i] - w)
        for j in range(m):
            low, high = bounds_at(u_new, j, kinds, par, xs, ys, sl, lo, hi, ls, rs)
            v = state[j]
            state[j] = low if v < low else (high if v > high else v)
        u = u_new
        if scalar:
            w = state[0]
        else:
            acc = 0.0
            for j in range(m):
                acc = acc + weights[j] * state[j]
            w = c0 + k * u + acc
        if (s + 1) % every == 0 or s + 1 == n:
            ts[stored] = min((s + 1) * dt, t_end)
            us[stored] = u
            ws[stored] = w
            stored += 1
    return u, w, stored


def warm_up() -> None:
    """Compile (or load from the cache) the kernel on a two-step problem."""
    one = np.ones(1)
    idx0, idx1 = np.array([0, 1], dtype=np.int64), np.array([1, 2], dtype=np.int64)
    buf = np.empty(2)
    run_chunk(np.zeros(2), 0, 2, 0.5, 1.0, 1.0, 0.0, 0.0, np.zeros(1), True, one, 0.0, 0.0,
              np.zeros(2, dtype=np.int64), np.ones((2, 4)), np.zeros(2), np.zeros(2), np.zeros(2), idx0, idx1,
              np.zeros(2), np.zeros(2), 1, buf, buf.copy(), buf.copy(), 0)
