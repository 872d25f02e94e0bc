"""Arb ball helpers for the proof checker (arXiv:2603.03891 counterexamples, docs/proofs.md).

Every number of the checker is a python-flint ``arb`` ball that contains the exact value.
Floats read from a file enter exactly (``arb(float)`` is exact).  Enclosures leave the checker
as outward-rounded floats (exact binary numbers), never as decimal strings (``repr`` does not
round-trip a radius).
"""

from __future__ import annotations

import math
from fractions import Fraction

from flint import arb, ctx


class NotProved(Exception):
    """A proof step that could not be completed at the working precision (the message says which)."""


class Unsupported(Exception):
    """A case, curve, signal or claim kind the checker has no rigorous enclosure for."""



def hull(a: arb, b: arb) -> arb:
    return a.union(b)




def sign(x: arb) -> int:
    """+1 / -1 when proved, 0 when x is exactly zero, None when undecided."""
    if x.is_zero():
        return 0
    if x > 0:
        return 1
    if x < 0:
        return -1
    return None


def exact_eq(a: arb, b: arb) -> bool:
    """a == b proved: both exact and equal."""
    return a.is_exact() and b.is_exact() and bool(a == b)




def interval(a: arb, b: arb) -> arb:
    """The ball covering [lower(a), upper(b)] (a <= b)."""
    return hull(a.lower(), b.upper())



def _fraction(x: arb) -> Fraction:
    m, e = x.man_exp()
    m, e = int(m), int(e)
    return Fraction(m * 2 ** e) if e >= 0 else Fraction(m, 2 ** (-e))


def _float_down(q: Fraction) -> float:
    f = float(q)
    return math.nextafter(f, -math.inf) if Fraction(f) > q else f


def _float_up(q: Fraction) -> float:
    f = float(q)
    return math.nextafter(f, math.inf) if Fraction(f) < q else f


def to_floats(x: arb) -> tuple[float, float]:
    """(lo, hi) floats with lo <= every point of x <= hi (outward rounded)."""
    if not x.is_finite():
        return (-math.inf, math.inf)
    return _float_down(_fraction(x.lower())), _float_up(_fraction(x.upper()))




class precision:
    """Context manager setting Arb's working precision in bits."""

    def __init__(self, bits: int):
        self.bits = int(bits)

    def __enter__(self):
        self.saved = ctx.prec
        ctx.prec = self.bits
        return self

    def __exit__(self, *exc):
        ctx.prec = self.saved
        return False


def amax(values):
    """Ball enclosing max of the balls."""
    out = values[0]
    for v in values[1:]:
        out = out.max(v)
    return out


def amin(values):
    """Ball enclosing min of the balls."""
    out = values[0]
    for v in values[1:]:
        out = out.min(v)
    return out
