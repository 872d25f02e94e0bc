"""Boundary curves of a generalized play (the paper's gamma_l, gamma_r).

Every curve is continuous and non-decreasing (the paper's standing hypothesis on
gamma_l, gamma_r), reports its Lipschitz constant, its range (inf, sup and whether
each is attained), its local modulus of continuity |f|_M(h) (the paper's
definition under inequality (qw)), evaluates on arrays, and serialises to a dict.
"""

from __future__ import annotations

import inspect
import math
from abc import ABC, abstractmethod
from dataclasses import dataclass
from typing import Callable

import numpy as np

from .errors import KpverifyError, ParameterError, ParameterTypeError, prefixed
from .validation import finite_array, finite_float


@dataclass(frozen=True)
class CurveRange:
    """inf and sup of a curve over the real line, and whether each is attained."""

    inf: float
    sup: float
    inf_attained: bool
    sup_attained: bool


class Curve(ABC):
    """A continuous non-decreasing function R -> R."""

    #: True when the curve is piecewise linear (the reference solver uses closed forms).
    is_piecewise_linear: bool = False

    @abstractmethod
    def __call__(self, x):
        """Evaluate at a scalar (returns float) or an array (returns an array)."""

    @property
    @abstractmethod
    def lipschitz(self) -> float:
        """The smallest Lipschitz constant (an upper bound for user callables)."""

    @property
    @abstractmethod
    def range(self) -> CurveRange:
        """inf, sup over R and whether they are attained."""

    @abstractmethod
    def modulus(self, h: float, M: float) -> float:
        """Local modulus of continuity |f|_M(h) = sup{|f(y1)-f(y2)|: y1,y2 in [-M,M], |y1-y2|<=h}."""

    @abstractmethod
    def to_dict(self) -> dict:
        """A JSON-serialisable description; ``curve_from_dict`` inverts it."""

    @property
    def breakpoints(self) -> np.ndarray:
        """Abscissae where the curve is not smooth (empty for smooth curves)."""
        return np.empty(0)

    def derivative(self, x):
        """Right derivative at x (used by the adaptive integrator for smooth curves)."""
        x = np.asarray(x, dtype=float)
        h = 1e-7 * np.maximum(1.0, np.abs(x))
        return (self(x + h) - self(x)) / h

    def __repr__(self) -> str:
        body = ", ".join(f"{k}={v!r}" for k, v in self.to_dict().items() if k != "kind")
        return f"{type(self).__name__}({body})"

    def __eq__(self, other) -> bool:
        return type(self) is type(other) and self.to_dict() == other.to_dict()

    def __hash__(self) -> int:
        return hash(repr(self))


_TINY = float(np.finfo(float).tiny)  # the smallest normal double


def _modulus_check(h: float, M: float) -> tuple[float, float]:
    h = finite_float("h", h, nonnegative=True)
    M = finite_float("M", M, positive=True)
    return h, M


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
        x = finite_array("x", x, min_len=1)
        y = finite_array("y", y, min_len=1)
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
        h, M = _modulus_check(h, M)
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
        """x -> -f(-x), also non-decreasing (used for the upper end of a level set)."""
        m = PiecewiseLinear(-self.x[::-1], -self.y[::-1], self.extrapolation)
        return m

    def to_dict(self) -> dict:
        return {
            "kind": "piecewise_linear",
            "x": self.x.tolist(),
            "y": self.y.tolist(),
            "extrapolation": self.extrapolation,
        }


class _Sigmoid(Curve):
    """lower + (upper - lower) * s((x - center) / scale) with s a smooth sigmoid onto (0, 1).

    The bounds ``lower`` and ``upper`` are approached but never attained.
    """

    kind = ""

    def __init__(self, lower: float, upper: float, center: float, scale: float):
        self.lower = finite_float("lower", lower)
        self.upper = finite_float("upper", upper)
        if not self.upper > self.lower:
            raise ParameterError("upper", f"a value > lower ({self.lower})", upper)
        self.center = finite_float("center", center)
        self.scale = finite_float(self._scale_name, scale, positive=True)

    _scale_name = "scale"

    @staticmethod
    def _s(z):  # pragma: no cover - abstract
        raise NotImplementedError

    @staticmethod
    def _ds_max() -> float:  # pragma: no cover - abstract
        raise NotImplementedError

    def __call__(self, x):
        if isinstance(x, float):  # the solvers' scalar hot path
            return self.lower + (self.upper - self.lower) * self._s_scalar((x - self.center) / self.scale)
        z = (np.asarray(x, dtype=float) - self.center) / self.scale
        out = self.lower + (self.upper - self.lower) * self._s(z)
        return float(out) if np.ndim(out) == 0 else out

    @staticmethod
    def _s_scalar(z: float) -> float:  # pragma: no cover - abstract
        raise NotImplementedError

    @property
    def lipschitz(self) -> float:
        return (self.upper - self.lower) * self._ds_max() / self.scale

    @property
    def range(self) -> CurveRange:
        return CurveRange(self.lower, self.upper, False, False)

    def modulus(self, h: float, M: float) -> float:
        h, M = _modulus_check(h, M)
        if h >= 2 * M:
            return float(self(M) - self(-M))
        # The derivative is unimodal around ``center``: the best window is centred there, clipped.
        y1 = min(max(self.center - h / 2, -M), M - h)
        return float(self(y1 + h) - self(y1))

    def to_dict(self) -> dict:
        return {
            "kind": self.kind,
            "lower": self.lower,
            "upper": self.upper,
            "center": self.center,
            self._scale_name: self.scale,
        }


class TanhCurve(_Sigmoid):
    """lower + (upper - lower) * (1 + tanh((x - center) / width)) / 2."""

    kind = "tanh"
    _scale_name = "width"

    def __init__(self, lower: float, upper: float, center: float = 0.0, width: float = 1.0):
        super().__init__(lower, upper, center, width)

    @staticmethod
    def _s(z):
        return 0.5 * (1.0 + np.tanh(z))

    @staticmethod
    def _s_scalar(z: float) -> float:
        return 0.5 * (1.0 + math.tanh(z))

    @staticmethod
    def _ds_max() -> float:
        return 0.5

    def derivative(self, x):
        z = (np.asarray(x, dtype=float) - self.center) / self.scale
        out = (self.upper - self.lower) * 0.5 / np.cosh(z) ** 2 / self.scale
        return float(out) if np.ndim(out) == 0 else out


class LogisticCurve(_Sigmoid):
    """lower + (upper - lower) / (1 + exp(-(x - center) / width))."""

    kind = "logistic"
    _scale_name = "width"

    def __init__(self, lower: float, upper: float, center: float = 0.0, width: float = 1.0):
        super().__init__(lower, upper, center, width)

    @staticmethod
    def _s(z):
        from scipy.special import expit

        return expit(z)

    @staticmethod
    def _s_scalar(z: float) -> float:
        return 1.0 / (1.0 + math.exp(-z)) if z >= 0 else math.exp(z) / (1.0 + math.exp(z))

    @staticmethod
    def _ds_max() -> float:
        return 0.25

    def derivative(self, x):
        from scipy.special import expit

        z = (np.asarray(x, dtype=float) - self.center) / self.scale
        s = expit(z)
        out = (self.upper - self.lower) * s * (1 - s) / self.scale
        return float(out) if np.ndim(out) == 0 else out


class CallableCurve(Curve):
    """A user function with a declared Lipschitz constant.

    At construction it is sampled on ``[-check_span, check_span]`` with spacing
    ``check_resolution``; a non-finite value, a decrease, or a difference quotient
    above ``lipschitz`` (beyond rounding) raises.  ``range`` is taken from the
    arguments ``inf``/``sup`` when given, else reported as unbounded and
    unattained.  ``modulus`` returns the bound ``min(L h, sup - inf)``.
    """

    def __init__(
        self,
        func: Callable,
        lipschitz: float,
        *,
        name: str = "callable",
        inf: float = -math.inf,
        sup: float = math.inf,
        inf_attained: bool = False,
        sup_attained: bool = False,
        check_span: float = 100.0,
        check_resolution: float = 1e-2,
    ):
        if not callable(func):
            raise ParameterTypeError("func", "a callable R -> R", func)
        self.func = func
        self._lipschitz = finite_float("lipschitz", lipschitz, nonnegative=True)
        self.name = str(name)
        lo, hi = _range_end("inf", inf), _range_end("sup", sup)
        if not lo <= hi:
            raise ParameterError("sup", f"a value >= inf ({lo})", sup)
        self._range = CurveRange(lo, hi, bool(inf_attained), bool(sup_attained))
        span = finite_float("check_span", check_span, positive=True)
        res = finite_float("check_resolution", check_resolution, positive=True)
        grid = np.linspace(-span, span, int(round(2 * span / res)) + 1)
        vals = np.asarray([float(func(g)) for g in grid]) if grid.size <= 20001 else np.asarray(func(grid), float)
        if not np.all(np.isfinite(vals)):
            i = int(np.flatnonzero(~np.isfinite(vals))[0])
            raise ParameterError("func", "finite values", f"{vals[i]} at x={grid[i]}")
        d = np.diff(vals)
        tol = 1e-12 * np.maximum(1.0, np.abs(vals[:-1]))
        if np.any(d < -tol):
            i = int(np.flatnonzero(d < -tol)[0])
            raise ParameterError("func", "a non-decreasing function", f"f({grid[i]})={vals[i]} > f({grid[i + 1]})={vals[i + 1]}")
        q = d / np.diff(grid)
        if np.any(q > self._lipschitz * (1 + 1e-9) + 1e-12):
            i = int(np.argmax(q))
            raise ParameterError("lipschitz", f"a bound >= the observed slope {q[i]:.6g}", self._lipschitz)

    def __call__(self, x):
        xa = np.asarray(x, dtype=float)
        if xa.ndim == 0:
            v = float(self.func(float(xa)))
            if not math.isfinite(v) and math.isfinite(float(xa)):
                raise ParameterError("func", "finite values", f"{v} at x={float(xa)!r}")
            return v
        out = np.asarray([float(self.func(v)) for v in xa.ravel()]).reshape(xa.shape)
        bad = ~np.isfinite(out) & np.isfinite(xa)
        if bad.any():
            i = int(np.flatnonzero(bad.ravel())[0])
            raise ParameterError("func", "finite values", f"{out.ravel()[i]} at x={float(xa.ravel()[i])!r}")
        return out

    @property
    def lipschitz(self) -> float:
        return self._lipschitz

    @property
    def range(self) -> CurveRange:
        return self._range

    def modulus(self, h: float, M: float) -> float:
        h, M = _modulus_check(h, M)
        return float(min(self._lipschitz * min(h, 2 * M), self._range.sup - self._range.inf))

    def to_dict(self) -> dict:
        return {"kind": "callable", "name": self.name, "lipschitz": self._lipschitz}


def _range_end(name: str, value) -> float:
    """An end of a declared range: a real number, +-inf allowed, NaN not."""
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise ParameterTypeError(name, "a real number or +-inf", value)
    if math.isnan(value):
        raise ParameterError(name, "a real number or +-inf (not NaN)", value)
    return float(value)


_KINDS = {"piecewise_linear": PiecewiseLinear, "tanh": TanhCurve, "logistic": LogisticCurve}


def curve_from_dict(data: dict, name: str = "curve") -> Curve:
    """Rebuild a curve written by ``Curve.to_dict`` (callables cannot be rebuilt).

    Errors name the field as ``<name>.<field>`` (``name`` is where the dict sits, e.g.
    ``operator.left``): a missing or unknown field, or a value the constructor rejects.
    """
    if not isinstance(data, dict) or "kind" not in data:
        raise ParameterTypeError(name, "a dict with a 'kind' field", data)
    kind = data["kind"]
    if not isinstance(kind, str) or kind not in _KINDS:
        raise ParameterError(f"{name}.kind", f"one of {sorted(_KINDS)}", kind)
    cls = _KINDS[kind]
    params = list(inspect.signature(cls.__init__).parameters.values())[1:]
    fields = [p.name for p in params]
    for p in params:
        if p.default is inspect.Parameter.empty and p.name not in data:
            raise ParameterError(f"{name}.{p.name}", f"a value (missing field of a {kind!r} curve)")
    for key in data:
        if key != "kind" and key not in fields:
            raise ParameterError(f"{name}.{key}", f"only the fields {fields} in a {kind!r} curve", data[key])
    args = {k: v for k, v in data.items() if k != "kind"}
    try:
        return cls(**args)
    except KpverifyError as exc:
        raise prefixed(exc, name) from None


def check_ordered(right: Curve, left: Curve, *, resolution: float = 1e-2, span: float = 1e3) -> None:
    """Raise unless right <= left everywhere (the paper's gamma_r <= gamma_l).

    Two piecewise-linear curves are checked exactly: on the union of their
    breakpoints and by comparing the slopes of their extensions.  Otherwise the
    difference is sampled on ``[-span, span]`` with spacing ``resolution``, plus
    the breakpoints of either curve; the check then speaks only of that grid.
    """
    tol = 1e-12
    if isinstance(right, PiecewiseLinear) and isinstance(left, PiecewiseLinear):
        pts = np.union1d(right.x, left.x)
        d = left(pts) - right(pts)
        bad = d < -tol * np.maximum(1.0, np.abs(right(pts)))
        if np.any(bad):
            i = int(np.flatnonzero(bad)[0])
            raise ParameterError(
                "right", "gamma_r <= gamma_l everywhere", f"gamma_r({pts[i]})={right(pts[i])} > gamma_l={left(pts[i])}"
            )
        if right.right_slope > left.right_slope + tol:
            raise ParameterError("right", "gamma_r <= gamma_l everywhere", "gamma_r grows faster than gamma_l as x -> +inf")
        if right.left_slope < left.left_slope - tol:
            raise ParameterError("right", "gamma_r <= gamma_l everywhere", "gamma_l falls faster than gamma_r as x -> -inf")
        return
    if (type(right) is type(left) and isinstance(right, _Sigmoid) and right.lower == left.lower
            and right.upper == left.upper and right.scale == left.scale):
        # same sigmoid shifted: ordered exactly when gamma_r is shifted right of gamma_l
        if right.center < left.center:
            raise ParameterError("right", "gamma_r <= gamma_l everywhere",
                                 f"gamma_r centred at {right.center} left of gamma_l at {left.center}")
        return
    n = int(round(2 * span / resolution)) + 1
    grid = np.linspace(-span, span, min(n, 2_000_001))
    grid = np.union1d(grid, np.concatenate([right.breakpoints, left.breakpoints]))
    d = np.asarray(left(grid)) - np.asarray(right(grid))
    bad = d < -tol * np.maximum(1.0, np.abs(np.asarray(right(grid))))
    if np.any(bad):
        i = int(np.flatnonzero(bad)[0])
        raise ParameterError("right", "gamma_r <= gamma_l everywhere", f"gamma_r({grid[i]}) > gamma_l({grid[i]}) (sampled)")
