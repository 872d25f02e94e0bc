"""The step: the paper's Case 1 (Fig. 3 of arXiv:2603.03891), with an optional linear rise."""

from __future__ import annotations

import math

import numpy as np

from ..errors import ParameterError
from ..validation import finite_float
from .base import Signal, family
from .kernels import linear_pieces_exp


@family
class Step(Signal):
    """``initial`` for t < t0, ``value`` for t >= t0 + rise, linear in between when rise > 0.

    With rise == 0 the step is a jump at t0 (right-continuous: r(t0) = value), its
    Lipschitz constant is math.inf and t0 is a breakpoint.  The paper's Case 1 (Fig. 3)
    is ``Step(2, 0.1)`` (= :meth:`paper_fig3`).
    """

    kind = "step"
    work_prices = (0.4, 3.0, 0.9)  # kpverify.work; bench/bench_work_units.py

    def __init__(self, value, t0, rise=0.0, initial=0.0):
        self.value = finite_float("value", value)
        self.t0 = finite_float("t0", t0, nonnegative=True)
        self.rise = finite_float("rise", rise, nonnegative=True)
        self.initial = finite_float("initial", initial)
        self._slope = (self.value - self.initial) / self.rise if self.rise > 0 else 0.0
        if not math.isfinite(self._slope):
            raise ParameterError("rise", "a rise long enough for a finite slope (value - initial)/rise", rise)

    @classmethod
    def paper_fig3(cls) -> "Step":
        """The paper's Case 1: r = R = 2 applied at t = 0.1 s."""
        return cls(2.0, 0.1)

    @property
    def _jumps(self) -> bool:
        return self.rise == 0.0 and self.t0 > 0.0 and self.value != self.initial

    @property
    def _is_constant(self):
        return self.value == self.initial or (self.t0 == 0.0 and self.rise == 0.0)

    def _pieces(self):
        """(start, end, value at start, value at end) of the linear pieces covering [0, inf)."""
        p = []
        if self.t0 > 0:
            p.append((0.0, self.t0, self.initial, self.initial))
        if self.rise > 0:
            p.append((self.t0, self.t0 + self.rise, self.initial, self.value))
        p.append((self.t0 + self.rise, math.inf, self.value, self.value))
        return p

    def _eval(self, t):
        out = np.where(t < self.t0, self.initial, self.value)
        if self.rise > 0:
            ramp = (t >= self.t0) & (t < self.t0 + self.rise)
            out = np.where(ramp, self.initial + (self.value - self.initial) * ((t - self.t0) / self.rise), out)
        return out

    def _deriv(self, t):
        if self.rise > 0:
            return np.where((t >= self.t0) & (t < self.t0 + self.rise), self._slope, 0.0)
        return np.zeros(t.shape)

    def _eval_scalar(self, t):
        if t < self.t0:
            return self.initial
        if self.rise > 0 and t < self.t0 + self.rise:
            return self.initial + (self.value - self.initial) * ((t - self.t0) / self.rise)
        return self.value

    def _deriv_scalar(self, t):
        if self.rise > 0 and self.t0 <= t < self.t0 + self.rise:
            return self._slope
        return 0.0

    @property
    def lipschitz(self) -> float:
        if self._jumps:
            return math.inf
        return abs(self._slope) if self.rise > 0 and self.t0 + self.rise > 0 else 0.0

    def _lipschitz_on(self, t0, t1):
        if self._jumps:
            return math.inf if t0 < self.t0 < t1 else 0.0
        if self.rise == 0.0:
            return 0.0
        a, b = self.t0, self.t0 + self.rise
        hit = (t0 < b and t1 > a) if t1 > t0 else (a <= t0 < b)
        return abs(self._slope) if hit else 0.0

    def _derivative_bounds(self, t0, t1):
        if self._jumps:
            if t0 < self.t0 < t1:
                return (0.0, math.inf) if self.value > self.initial else (-math.inf, 0.0)
            return (0.0, 0.0)
        if self.rise == 0.0 or self.value == self.initial:
            return (0.0, 0.0)
        a, b = self.t0, self.t0 + self.rise
        if t1 > t0:
            on_ramp = t0 < b and t1 > a
            off_ramp = t0 < a or t1 > b
        else:
            on_ramp = a <= t0 < b
            off_ramp = not on_ramp
        vals = ([self._slope] if on_ramp else []) + ([0.0] if off_ramp else [])
        return (min(vals), max(vals))

    @property
    def bounds(self):
        if self.t0 == 0.0 and self.rise == 0.0:
            return (self.value, self.value)
        return (min(self.initial, self.value), max(self.initial, self.value))

    @property
    def limit(self):
        return self.value

    def _breakpoints(self, t0, t1):
        if self.value == self.initial:
            return np.empty(0)
        if self.rise == 0.0:
            return np.array([self.t0]) if self.t0 > 0 else np.empty(0)
        return np.array([self.t0, self.t0 + self.rise])

    def _exp_integral(self, t0, t1, lam):
        ta, tb, va, vb = [], [], [], []
        for (pa, pb, qa, qb) in self._pieces():
            lo, hi = max(pa, t0), min(pb, t1)
            if hi <= lo:
                continue
            if qa == qb:
                ua = ub = qa
            else:  # the ramp
                ua = self.initial + (self.value - self.initial) * ((lo - self.t0) / self.rise)
                ub = self.initial + (self.value - self.initial) * ((hi - self.t0) / self.rise)
            ta.append(lo)
            tb.append(hi)
            va.append(ua)
            vb.append(ub)
        return linear_pieces_exp(ta, tb, va, vb, t1, lam)

    def to_dict(self):
        return {"kind": self.kind, "value": self.value, "t0": self.t0, "rise": self.rise, "initial": self.initial}
