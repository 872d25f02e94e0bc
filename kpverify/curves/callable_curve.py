"""A user function as a boundary curve, with a declared Lipschitz constant checked on a grid."""

from __future__ import annotations

import math
from typing import Callable

import numpy as np

from ..errors import ParameterError, ParameterTypeError
from ..validation import finite_float
from .base import Curve, CurveRange, modulus_check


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
        h, M = modulus_check(h, M)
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
