"""Sums of signals: what ``a + b`` builds."""

from __future__ import annotations

import math
from collections.abc import Mapping

import numpy as np

from ..errors import ParameterError, ParameterTypeError
from ..work import signal_prices
from .arguments import check_interval
from .base import Signal, family


#: Deepest nesting of sums, and most signals in one sum (docs/errors.md, "Limits").
MAX_SUM_DEPTH = 32
MAX_SUM_TERMS = 1000


@family
class Sum(Signal):
    """The sum of signals.

    Exact: values, derivatives, integrals (term-wise closed forms / quadrature), limit
    (sum of the limits when every term has one; None otherwise, even if a sum of
    non-convergent terms happens to converge).  Bounds-type statements are enclosures:
    ``lipschitz`` and ``lipschitz_on`` are the sums of the terms' constants (upper bounds),
    ``bounds`` the interval sum of the terms' bounds (exact when at most one term is
    non-constant), ``breakpoints`` the union of the terms' breakpoints (a superset if
    jumps cancel).  ``period``: the terms' common period when every non-constant term is
    periodic and the periods are integer fractions of the longest (within 1e-12
    relative); else None.
    """

    kind = "sum"

    def __init__(self, terms):
        if isinstance(terms, Signal) or isinstance(terms, (str, bytes, Mapping)):
            raise ParameterTypeError("terms", "a sequence of Signal objects", terms)
        try:
            terms = list(terms)
        except TypeError:
            raise ParameterTypeError("terms", "a sequence of Signal objects", terms) from None
        if not terms:
            raise ParameterError("terms", "at least one signal", "an empty sequence")
        for i, s in enumerate(terms):
            if not isinstance(s, Signal):
                raise ParameterTypeError(f"terms[{i}]", "a Signal", s)
        self.depth = 1 + max((t.depth for t in terms if isinstance(t, Sum)), default=0)
        if self.depth > MAX_SUM_DEPTH:
            raise ParameterError("terms", f"sums nested at most {MAX_SUM_DEPTH} deep", f"depth {self.depth}")
        self.leaves = sum(t.leaves if isinstance(t, Sum) else 1 for t in terms)
        if self.leaves > MAX_SUM_TERMS:
            raise ParameterError("terms", f"at most {MAX_SUM_TERMS} signals in a sum", self.leaves)
        self.terms: tuple[Signal, ...] = tuple(terms)

    @property
    def work_prices(self) -> tuple[float, float, float]:
        """The terms' prices added (kpverify.work)."""
        prices = [signal_prices(t) for t in self.terms]
        return tuple(sum(p[k] for p in prices) for k in range(3))

    @property
    def _is_constant(self):
        return all(s._is_constant for s in self.terms)

    def _eval(self, t):
        return sum((np.asarray(s._eval(t), float) for s in self.terms), np.zeros(t.shape))

    def _deriv(self, t):
        return sum((np.asarray(s._deriv(t), float) for s in self.terms), np.zeros(t.shape))

    def _eval_scalar(self, t):
        out = 0.0
        for s in self.terms:
            out += s._eval_scalar(t)
        return out

    def _deriv_scalar(self, t):
        out = 0.0
        for s in self.terms:
            out += s._deriv_scalar(t)
        return out

    @property
    def lipschitz(self) -> float:
        return float(sum(s.lipschitz for s in self.terms))

    def _lipschitz_on(self, t0, t1):
        return float(sum(s._lipschitz_on(t0, t1) for s in self.terms))

    def _derivative_bounds(self, t0, t1):
        lo = hi = 0.0
        for s in self.terms:
            a, b = s._derivative_bounds(t0, t1)
            lo += a
            hi += b
        return (lo, hi)

    def _monotonicity_breaks(self, t0, t1):
        parts = [np.asarray(s._monotonicity_breaks(t0, t1), float) for s in self.terms]
        return np.concatenate(parts) if parts else np.empty(0)

    @property
    def bounds(self):
        lo = hi = 0.0
        for s in self.terms:
            a, b = s.bounds
            lo += a
            hi += b
        return (lo, hi)

    @property
    def period(self):
        ps = [s.period for s in self.terms if not s._is_constant]
        if not ps or any(p is None for p in ps):
            return None
        T = max(ps)
        for p in ps:
            k = round(T / p)
            if k < 1 or k > 1000 or abs(T - k * p) > 1e-12 * T:
                return None
        return T

    @property
    def limit(self):
        lims = [s.limit for s in self.terms]
        if any(v is None for v in lims):
            return None
        return math.fsum(lims)

    def breakpoints(self, t0, t1) -> np.ndarray:
        t0, t1 = check_interval(t0, t1, allow_inf=True)
        parts = [s.breakpoints(t0, t1) for s in self.terms]
        bp = np.unique(np.concatenate(parts)) if parts else np.empty(0)
        return bp[(bp > t0) & (bp < t1)]

    def _breakpoints(self, t0, t1):
        return np.concatenate([np.asarray(s._breakpoints(t0, t1), float) for s in self.terms])

    def _next_breakpoint(self, t):
        return min(s._next_breakpoint(t) for s in self.terms)

    def validate_until(self, t_end) -> None:
        for s in self.terms:
            s.validate_until(t_end)

    def _exp_integral(self, t0, t1, lam):
        return math.fsum(s._exp_integral(t0, t1, lam) for s in self.terms)

    def to_dict(self):
        return {"kind": self.kind, "terms": [s.to_dict() for s in self.terms]}
