"""Piecewise-linear signals through knots (t[i], values[i]), held or periodic after the last knot."""

from __future__ import annotations

import math
from bisect import bisect_left, bisect_right

import numpy as np

from ..errors import ParameterError
from ..validation import finite_float
from .arguments import check_reals
from .base import Signal, family
from .kernels import linear_pieces_exp, periodic_exp_integral


@family
class PiecewiseLinearSignal(Signal):
    """Linear interpolation through the knots (t[i], values[i]), t[0] = 0, t strictly increasing.

    After the last knot r is held at values[-1], unless ``period`` is given: then
    r(t) = r(t mod period), which requires period == t[-1] and values[0] == values[-1]
    (continuity).  limit = values[-1] when not periodic.
    """

    kind = "piecewise_linear"
    work_prices = (0.4, 3.0, 1.2)  # kpverify.work; bench/bench_work_units.py

    def __init__(self, t, values, period=None):
        tk = check_reals("t", t, min_len=1)
        vk = check_reals("values", values, min_len=1)
        if tk.shape != vk.shape:
            raise ParameterError("values", f"as many values as knots t ({tk.size})", f"{vk.size} values")
        if tk[0] != 0.0:
            raise ParameterError("t", "knots starting at t[0] = 0", f"t[0]={float(tk[0])!r}")
        dt = np.diff(tk)
        if np.any(dt <= 0):
            i = int(np.flatnonzero(dt <= 0)[0])
            raise ParameterError("t", "strictly increasing knots",
                                 f"t[{i}]={float(tk[i])!r}, t[{i + 1}]={float(tk[i + 1])!r}")
        if period is not None:
            period = finite_float("period", period, positive=True)
            if period != tk[-1]:
                raise ParameterError("period", f"equal to the last knot t[-1] = {float(tk[-1])!r}", period)
            if vk[0] != vk[-1]:
                raise ParameterError("values", "values[0] == values[-1] for a periodic signal (continuity)",
                                     f"values[0]={float(vk[0])!r}, values[-1]={float(vk[-1])!r}")
        self.t = tk
        self.values = vk
        self._period = period
        self.slopes = np.diff(vk) / dt if tk.size > 1 else np.empty(0)
        if not np.all(np.isfinite(self.slopes)):
            raise ParameterError("t", "knots far enough apart for finite slopes", "an infinite slope")
        # slopes of the pieces [t_i, t_{i+1}) for i = 0..m-2, then the held tail (non-periodic)
        self._piece_slopes = np.concatenate([self.slopes, [0.0]]) if period is None else self.slopes
        kinks = []
        if tk.size > 1:
            s = self._piece_slopes if period is None else self.slopes
            for i in range(1, tk.size if period is None else tk.size - 1):
                if s[i] != s[i - 1]:
                    kinks.append(tk[i])
        self._kinks = np.asarray(kinks, float)
        self._wrap_kink = bool(period is not None and tk.size > 1 and self.slopes[-1] != self.slopes[0])
        # plain-float copies for the scalar paths
        self._tl = tk.tolist()
        self._vl = vk.tolist()
        self._sl = self.slopes.tolist()
        self._psl = self._piece_slopes.tolist()

    @property
    def _is_constant(self):
        return bool(np.all(self.values == self.values[0]))

    def _local(self, t):
        return np.fmod(t, self._period) if self._period is not None else t

    def _eval(self, t):
        return np.interp(self._local(t), self.t, self.values)

    def _deriv(self, t):
        if self.t.size == 1:
            return np.zeros(t.shape)
        s = self._local(t)
        idx = np.searchsorted(self.t, s, side="right") - 1
        idx = np.clip(idx, 0, self._piece_slopes.size - 1)
        return self._piece_slopes[idx]

    def _interp(self, x: float) -> float:
        """np.interp(x, t, values) for one float x >= 0, with np.interp's own operations."""
        tl = self._tl
        if x >= tl[-1]:
            return self._vl[-1]
        j = bisect_right(tl, x) - 1
        if tl[j] == x:
            return self._vl[j]
        return self._sl[j] * (x - tl[j]) + self._vl[j]

    def _eval_scalar(self, t):
        return self._interp(math.fmod(t, self._period) if self._period is not None else t)

    def _deriv_scalar(self, t):
        psl = self._psl
        if not psl:
            return 0.0
        s = math.fmod(t, self._period) if self._period is not None else t
        return psl[min(max(bisect_right(self._tl, s) - 1, 0), len(psl) - 1)]

    @property
    def lipschitz(self) -> float:
        return float(np.max(np.abs(self.slopes))) if self.slopes.size else 0.0

    def _slope_range(self, a, b):
        """(min, max) slope of the pieces meeting [a, b) (local time, a <= b)."""
        tl, psl = self._tl, self._psl
        i0 = bisect_right(tl, a) - 1
        i1 = bisect_left(tl, b) - 1 if b > a else i0
        last = len(psl) - 1
        i0 = min(max(i0, 0), last)
        i1 = min(max(i1, i0), last)
        if i1 == i0:
            return psl[i0], psl[i0]
        sl = psl[i0:i1 + 1]
        return min(sl), max(sl)

    def _slopes_on(self, a, b):
        """max |slope| of the pieces meeting [a, b) (local time, a <= b)."""
        lo, hi = self._slope_range(a, b)
        return max(abs(lo), abs(hi))

    def _derivative_bounds(self, t0, t1):
        if self.t.size == 1:
            return (0.0, 0.0)
        if self._period is None:
            return self._slope_range(t0, t1 if math.isfinite(t1) else max(t0, self._tl[-1]) + 1.0)
        T = self._period
        if t1 - t0 >= T:
            return (float(self.slopes.min()), float(self.slopes.max()))
        s0 = math.fmod(t0, T)
        s1 = s0 + (t1 - t0)
        if s1 <= T:
            return self._slope_range(s0, s1)
        a, b = self._slope_range(s0, T)
        c, d = self._slope_range(0.0, s1 - T)
        return (min(a, c), max(b, d))

    def _monotonicity_breaks(self, t0, t1):
        bp = self.breakpoints(t0, t1)
        if bp.size == 0:
            return bp
        before = self._deriv(np.nextafter(bp, -np.inf))
        after = self._deriv(bp)
        return bp[np.sign(before) != np.sign(after)]

    def _lipschitz_on(self, t0, t1):
        if self.t.size == 1:
            return 0.0
        if self._period is None:
            return self._slopes_on(t0, t1 if math.isfinite(t1) else max(t0, self._tl[-1]) + 1.0)
        T = self._period
        if t1 - t0 >= T:
            return self.lipschitz
        s0 = math.fmod(t0, T)
        s1 = s0 + (t1 - t0)
        if s1 <= T:
            return self._slopes_on(s0, s1)
        return max(self._slopes_on(s0, T), self._slopes_on(0.0, s1 - T))

    @property
    def bounds(self):
        return (float(self.values.min()), float(self.values.max()))

    @property
    def period(self):
        return self._period

    @property
    def limit(self):
        if self._period is None:
            return float(self.values[-1])
        return float(self.values[0]) if self._is_constant else None

    def _bp_one_period(self):
        if self._period is None:
            return self._kinks
        return np.concatenate([[0.0], self._kinks]) if self._wrap_kink else self._kinks

    def _breakpoints(self, t0, t1):
        if self._period is None:
            return self._kinks
        one = self._bp_one_period()
        if one.size == 0:
            return np.empty(0)
        T = self._period
        k0 = math.floor(t0 / T)
        k1 = math.floor(t1 / T) + 1
        ks = np.arange(k0, k1 + 1, dtype=float)
        return (ks[:, None] * T + one[None, :]).ravel()

    def _next_breakpoint(self, t):
        if self._period is None:
            k = self._kinks[self._kinks > t]
            return float(k[0]) if k.size else math.inf
        one = self._bp_one_period()
        if one.size == 0:
            return math.inf
        T = self._period
        k0 = math.floor(t / T)
        for k in (k0 - 1, k0, k0 + 1, k0 + 2):
            c = k * T + one
            c = c[c > t]
            if c.size:
                return float(c.min())
        return math.inf  # pragma: no cover

    def _local_exp(self, a, b, lam, t_end=None):
        """int_a^b exp(-lam (t_end - s)) r(s) ds in local time (t_end defaults to b)."""
        t_end = b if t_end is None else t_end
        tl = self._tl
        i0, i1 = bisect_right(tl, a), bisect_left(tl, b)  # the knots in (a, b): tl[i0:i1]
        if i1 - i0 <= 8:  # the solver's windows: plain floats
            pts = [a] + tl[i0:i1] + [b]
            v = [self._interp(p) for p in pts]
            return linear_pieces_exp(pts[:-1], pts[1:], v[:-1], v[1:], t_end, lam)
        inner = self.t[(self.t > a) & (self.t < b)]
        pts = np.concatenate([[a], inner, [b]])
        v = np.interp(pts, self.t, self.values)
        return linear_pieces_exp(pts[:-1], pts[1:], v[:-1], v[1:], t_end, lam)

    def _exp_integral(self, t0, t1, lam):
        if self._period is None:
            return self._local_exp(t0, t1, lam)
        return periodic_exp_integral(self._period, lambda a, b, lm: self._local_exp(a, b, lm), t0, t1, lam)

    def to_dict(self):
        return {"kind": self.kind, "t": self.t.tolist(), "values": self.values.tolist(), "period": self._period}
