"""Working precision, tolerances and polynomial helpers of highprec (see README.md here).

``DPS`` significant digits, Taylor ``ORDER``, truncation ``TOL``, turn threshold ``GTOL``,
shortest excluded interval ``TFLOOR``; Horner evaluation (with the derivative) and a Newton
iteration kept inside a sign-change bracket.
"""

from __future__ import annotations

import mpmath

DPS = 40
ORDER = 30
TOL = mpmath.mpf("1e-32")
GTOL = mpmath.mpf("1e-30")
TFLOOR = mpmath.mpf("1e-30")

mpf = mpmath.mpf
ZERO = mpf(0)


def to_mp(x) -> mpmath.mpf:
    return mpf(float(x)) if not isinstance(x, mpmath.mpf) else x


def horner(c, x):
    acc = ZERO
    for a in reversed(c):
        acc = acc * x + a
    return acc


def horner2(c, x):
    """(P(x), P'(x))."""
    p, dp = ZERO, ZERO
    for a in reversed(c):
        dp = dp * x + p
        p = p * x + a
    return p, dp


def safe_newton(f_df, a, b, fa, fb, xtol):
    """Root of f in [a, b] with f(a), f(b) of opposite signs (or zero): Newton kept inside a bracket."""
    if fa == 0:
        return a
    if fb == 0:
        return b
    x = (a + b) / 2
    for _ in range(400):
        fx, dfx = f_df(x)
        if fx == 0:
            return x
        if (fx > 0) == (fa > 0):
            a, fa = x, fx
        else:
            b, fb = x, fx
        if b - a < xtol:
            return (a + b) / 2
        xn = x - fx / dfx if dfx != 0 else None
        x = xn if (xn is not None and a < xn < b) else (a + b) / 2
    return (a + b) / 2
