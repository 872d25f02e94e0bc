"""Continuous piecewise-linear non-decreasing curves: saturating or linearly extended boundary curves."""

from __future__ import annotations

import math

import numpy as np

from ..errors import ParameterError
from ..validation import finite_array, finite_float
from .base import Curve, CurveRange, modulus_check

_TINY = float(np.finfo(float).tiny)  # the smallest normal double

#: Most knots of a curve given by the user (API or file; docs/errors.md, "Limits"): a solve's cost grows
#: with the knots it crosses (10^4 knots took ~40 s for three periods of a sine).
MAX_KNOTS = 2000
#: Largest |knot| or |value| of a curve given by the user: the plays' branches step 1.0 beyond the last
#: knot and extend the knots by their span, which needs unit steps to be resolved (|x| << 2**53).
MAX_MAGNITUDE = 1e12


class PiecewiseLinear(Curve):
    """Continuous piecewise-linear non-decreasing curve through ``(x[i], y[i])``.

    ``x`` strictly increasing, ``y`` non-decreasing, both finite.  Beyond the end
    breakpoints the curve is extended by ``extrapolation``:

    * ``"constant"`` (default): held at ``y[0]`` left of ``x[0]`` and ``y[-1]``
      right of ``x[-1]`` -- a saturating curve whose bounds are attained;
    * ``"linear"``: continued with the slope of the first/last segment (needs
      at least two breakpoints); unbounded unless that slope is zero.
    """

    is_piecewise_linear = True

    def __init__(self, x, y, extrapolation: str = "constant"):
        for name, v in (("x", x), ("y", y)):  # refused before it is read (a list of 10^6 knots)
            if hasattr(v, "__len__") and not isinstance(v, (str, bytes)) and len(v) > MAX_KNOTS:
                raise ParameterError(name, f"at most {MAX_KNOTS} knots in a piecewise-linear curve", f"{len(v)} knots")
        x = finite_array("x", x, min_len=1)
        y = finite_array("y", y, min_len=1)
        if x.size > MAX_KNOTS:
            raise ParameterError("x", f"at most {MAX_KNOTS} knots in a piecewise-linear curve", f"{x.size} knots")
        for name, v in (("x", x), ("y", y)):
            if v.size and np.max(np.abs(v)) > MAX_MAGNITUDE:
                i = int(np.argmax(np.abs(v)))
                raise ParameterError(name, f"entries of magnitude at most {MAX_MAGNITUDE:g} in a piecewise-linear "
                                           f"curve", f"{v[i]:g} at index {i}")
        self._build(x, y, extrapolation)

    @classmethod
    def derived(cls, x, y, extrapolation: str = "constant") -> "PiecewiseLinear":
        """A curve computed from admitted ones (a play's branch, a weighted sum, a mirror image).

        The same checks as the constructor except the user-input limits ``MAX_KNOTS`` and
        ``MAX_MAGNITUDE``: a branch has the knots of both curves and far knots beyond them.
        """
        self = cls.__new__(cls)
        self._build(finite_array("x", x, min_len=1), finite_array("y", y, min_len=1), extrapolation)
        return self

    def _build(self, x: np.ndarray, y: np.ndarray, extrapolation: str) -> None:
        if x.shape != y.shape:
            raise ParameterError("y", f"as many values as breakpoints x ({x.size})", f"{y.size} values")
        if extrapolation not in ("constant", "linear"):
            raise ParameterError("extrapolation", "'constant' or 'linear'", extrapolation)
        if extrapolation == "linear" and x.size < 2:
            raise ParameterError("x", "at least 2 breakpoints for linear extrapolation", f"{x.size}")
        dx = np.diff(x)
        if np.any(dx <= 0):
            i = int(np.flatnonzero(dx <= 0)[0])
            raise ParameterError(
                "x", "strictly increasing breakpoints (no duplicates)",
                f"x[{i}]={float(x[i])!r}, x[{i + 1}]={float(x[i + 1])!r}",
            )
        dy = np.diff(y)
        if np.any(dy < 0):
            i = int(np.flatnonzero(dy < 0)[0])
            raise ParameterError("y", "non-decreasing values",
                                 f"y[{i}]={float(y[i])!r} > y[{i + 1}]={float(y[i + 1])!r}")
        self.x = x
        self.y = y
        self.extrapolation = extrapolation
        self.slopes = dy / dx if x.size > 1 else np.empty(0)
        if extrapolation == "linear":
            self.left_slope = float(self.slopes[0])
            self.right_slope = float(self.slopes[-1])
        else:
            self.left_slope = 0.0
            self.right_slope = 0.0

    @classmethod
    def linear(cls, slope: float, intercept: float = 0.0) -> "PiecewiseLinear":
        """The straight line ``slope * x + intercept`` (slope >= 0)."""
        slope = finite_float("slope", slope, nonnegative=True)
        intercept = finite_float("intercept", intercept)
        return cls([0.0, 1.0], [intercept, intercept + slope], extrapolation="linear")

    @classmethod
    def saturation(cls, lower: float, upper: float, x_lower: float, x_upper: float) -> "PiecewiseLinear":
        """Ramp from ``lower`` at ``x_lower`` to ``upper`` at ``x_upper``, constant outside."""
        return cls([x_lower, x_upper], [lower, upper])

    def __call__(self, x):
        xa = np.asarray(x, dtype=float)
        out = np.interp(xa, self.x, self.y)
        if self.extrapolation == "linear":
            if out.ndim == 0:
                if xa < self.x[0]:
                    out = self.y[0] + self.left_slope * (xa - self.x[0])
                elif xa > self.x[-1]:
                    out = self.y[-1] + self.right_slope * (xa - self.x[-1])
            else:
                # only the samples beyond the end knots (often none) are recomputed
                below = xa < self.x[0]
                if below.any():
                    out[below] = self.y[0] + self.left_slope * (xa[below] - self.x[0])
                above = xa > self.x[-1]
                if above.any():
                    out[above] = self.y[-1] + self.right_slope * (xa[above] - self.x[-1])
        return float(out) if np.ndim(out) == 0 else out

    @property
    def lipschitz(self) -> float:
        return float(self.slopes.max()) if self.slopes.size else 0.0

    @property
    def range(self) -> CurveRange:
        inf, inf_att = (float(self.y[0]), True) if self.left_slope == 0 else (-math.inf, False)
        sup, sup_att = (float(self.y[-1]), True) if self.right_slope == 0 else (math.inf, False)
        return CurveRange(inf, sup, inf_att, sup_att)

    @property
    def breakpoints(self) -> np.ndarray:
        return self.x.copy()

    def segments(self):
        """``(knots, slopes)``: knots x[0..n-1]; slopes of the n+1 pieces (-inf, x0), ..., (x[n-1], inf)."""
        return self.x, np.concatenate([[self.left_slope], self.slopes, [self.right_slope]])

    def derivative(self, x):
        xa = np.asarray(x, dtype=float)
        _, slopes = self.segments()
        idx = np.searchsorted(self.x, xa, side="right")
        out = slopes[idx]
        return float(out) if out.ndim == 0 else out

    def modulus(self, h: float, M: float) -> float:
        h, M = modulus_check(h, M)
        if h >= 2 * M:
            return float(self(M) - self(-M))
        # y -> f(y+h) - f(y) is piecewise linear; its max over [-M, M-h] is at a kink or an end.
        cand = np.concatenate([self.x, self.x - h, [-M, M - h]])
        cand = cand[(cand >= -M) & (cand <= M - h)]
        return float(np.max(self(cand + h) - self(cand)))

    def level_set(self, level: float) -> tuple[float, float] | None:
        """The interval {x : f(x) = level} as (lo, hi) (ends may be +-inf), or None if empty."""
        level = finite_float("level", level)
        rng = self.range
        if level < rng.inf or level > rng.sup or (level == rng.inf and not rng.inf_attained) or (
            level == rng.sup and not rng.sup_attained
        ):
            return None
        if level == self.y[0] and self.left_slope == 0:
            lo = -math.inf
        else:
            lo = self._first_reach(level)
        if level == self.y[-1] and self.right_slope == 0:
            hi = math.inf
        else:
            hi = -self._mirror()._first_reach(-level)
        # lo and hi come from two computations; rounding must not make the interval empty
        return (lo, max(lo, hi))

    def _first_reach(self, level: float) -> float:
        """Smallest x with f(x) >= level (level inside the range, not a flat left end)."""
        if level < self.y[0]:
            return float(self.x[0] + (level - self.y[0]) / self.left_slope)
        if level > self.y[-1]:
            return float(self.x[-1] + (level - self.y[-1]) / self.right_slope)
        i = int(np.searchsorted(self.y, level, side="left"))
        if i == 0:
            return float(self.x[0])
        x0, x1, y0, y1 = self.x[i - 1], self.x[i], self.y[i - 1], self.y[i]
        num = (level - y0) * (x1 - x0)
        if num < _TINY:  # level > y0 and x1 > x0: num > 0 unless it underflowed
            # a subnormal product has lost its relative accuracy (5e-324 * 0.75 rounds to 5e-324): with rises
            # of a few subnormals the point could land a whole piece off; the fraction (level - y0)/(y1 - y0)
            # is a quotient of exact differences, correctly rounded
            return float(x0 + (level - y0) / (y1 - y0) * (x1 - x0))
        return float(x0 + num / (y1 - y0))

    def _mirror(self) -> "PiecewiseLinear":
        """x -> -f(-x), also non-decreasing (used for the upper end of a level set); built once per curve
        (a curve is not changed after construction), as level sets are asked for many times per case."""
        m = self.__dict__.get("_mirror_curve")
        if m is None or m._source_x is not self.x or m._source_y is not self.y:
            m = PiecewiseLinear.derived(-self.x[::-1], -self.y[::-1], self.extrapolation)
            m._source_x, m._source_y = self.x, self.y
            self._mirror_curve = m
        return m

    def to_dict(self) -> dict:
        return {
            "kind": "piecewise_linear",
            "x": self.x.tolist(),
            "y": self.y.tolist(),
            "extrapolation": self.extrapolation,
        }
