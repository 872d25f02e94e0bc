"""A user function t -> r(t) with a declared Lipschitz bound, checked on a grid."""

from __future__ import annotations

import json
import math
from collections.abc import Sequence
from numbers import Real
from typing import Callable

import numpy as np

from ..errors import ParameterError, ParameterTypeError
from ..validation import finite_float
from .arguments import check_reals
from .base import Signal, family
from .doubledouble import EPS
from .kernels import periodic_exp_integral
from .quadrature import kernel_quad


@family
class CallableSignal(Signal):
    """A user function t -> r(t) with a declared Lipschitz bound.

    At construction ``func`` is sampled on [0, check_horizon] with spacing
    ``check_resolution``: a non-finite value raises ParameterError naming ``func``, a
    difference quotient above ``lipschitz`` (beyond rounding) one naming ``lipschitz``,
    a sample outside declared ``bounds`` one naming ``bounds``, a violated declared
    ``period`` one naming ``period``; the solvers extend the first three checks to their
    horizon when it is beyond ``check_horizon`` (``validate_until``).  Undeclared bounds
    are reported as (-inf, inf).
    ``lipschitz_on`` returns the declared global bound; ``derivative`` is a one-sided
    second-order finite difference clipped to [-lipschitz, lipschitz] (approximate).
    ``breakpoints`` (keyword) declares the times where r' jumps (for a periodic signal:
    those in [0, period), repeated); integrals use adaptive Gauss--Kronrod quadrature
    split there, so their accuracy relies on ``func`` being smooth between them.
    ``func`` is called on arrays when it evaluates them elementwise correctly, else
    point by point.  ``to_dict`` records the name and the declared constants;
    ``signal_from_dict`` cannot rebuild a callable.
    """

    kind = "callable"
    #: a Python function per evaluation, adaptive quadrature per closed form (~100 us; kpverify.work)
    work_prices = (5.5, 95.0, 0.5)

    def __init__(self, func: Callable, lipschitz, bounds=None, period=None, limit=None, name="callable",
                 check_horizon=10.0, check_resolution=1e-3, *, breakpoints: Sequence[float] = ()):
        if not callable(func):
            raise ParameterTypeError("func", "a callable t -> r(t)", func)
        if not isinstance(name, str):
            raise ParameterTypeError("name", "a string", name)
        self.func = func
        self.name = name
        self._lipschitz = finite_float("lipschitz", lipschitz, nonnegative=True)
        if bounds is not None:
            if isinstance(bounds, (str, bytes)) or not hasattr(bounds, "__len__") or len(bounds) != 2:
                raise ParameterTypeError("bounds", "None or a pair (inf, sup)", bounds)
            lo = finite_float("bounds", bounds[0])
            hi = finite_float("bounds", bounds[1])
            if lo > hi:
                raise ParameterError("bounds", "a pair (inf, sup) with inf <= sup", bounds)
            bounds = (lo, hi)
        self._bounds = bounds
        self._period = None if period is None else finite_float("period", period, positive=True)
        self._limit = None if limit is None else finite_float("limit", limit)
        self.check_horizon = finite_float("check_horizon", check_horizon, positive=True)
        self.check_resolution = finite_float("check_resolution", check_resolution, positive=True)
        try:
            bp_list = list(breakpoints)
        except TypeError:
            raise ParameterTypeError("breakpoints", "a sequence of times", breakpoints) from None
        bp = check_reals("breakpoints", bp_list, min_len=0) if bp_list else np.empty(0)
        if bp.size and np.min(bp) < 0:
            raise ParameterError("breakpoints", "times >= 0", bp.tolist())
        if self._period is not None and bp.size and np.max(bp) >= self._period:
            raise ParameterError("breakpoints", f"times in [0, period = {self._period!r}) for a periodic signal",
                                 bp.tolist())
        self._bps = np.unique(bp)
        self._check()

    # --- construction checks -------------------------------------------------------------
    def _call_scalar(self, t: float) -> float:
        try:
            v = self.func(t)
        except Exception as exc:
            raise ParameterError("func", "a callable defined for every t >= 0", f"raised {exc!r} at t={t!r}") from exc
        if isinstance(v, (bool, np.bool_)) or not isinstance(v, (Real, np.floating, np.integer, np.ndarray)):
            raise ParameterTypeError("func", "a callable returning real numbers", f"{v!r} at t={t!r}")
        dtype = getattr(v, "dtype", None)
        if dtype is not None and dtype.kind == "f" and np.finfo(dtype).eps > np.finfo(float).eps:
            # the quadrature's tolerances are float64's: coarser values would keep it refining for minutes
            raise ParameterTypeError("func", "a callable returning float64 or Python float values (not coarser)",
                                     f"a {dtype} value at t={t!r}")
        try:
            return float(v)
        except (TypeError, ValueError):
            raise ParameterTypeError("func", "a callable returning real numbers", f"{v!r} at t={t!r}") from None

    def _raw(self, t: np.ndarray) -> np.ndarray:
        if self._vectorized:
            out = np.asarray(self.func(t), float)
        else:
            out = np.asarray([self._call_scalar(float(v)) for v in t.ravel()], float).reshape(t.shape)
        if out.size and not np.all(np.isfinite(out)):
            bad = int(np.flatnonzero(~np.isfinite(out.ravel()))[0])
            raise ParameterError("func", "finite values", f"{out.ravel()[bad]} at t={float(t.ravel()[bad])!r}")
        return out

    def _check(self):
        H, res = self.check_horizon, self.check_resolution
        n = int(math.ceil(H / res))
        if n > 10_000_000:
            raise ParameterError("check_resolution", "at most 1e7 check intervals (check_horizon/check_resolution)",
                                 res)
        grid = np.linspace(0.0, H, n + 1)
        vals = np.asarray([self._call_scalar(float(g)) for g in grid], float)
        if not np.all(np.isfinite(vals)):
            i = int(np.flatnonzero(~np.isfinite(vals))[0])
            raise ParameterError("func", "finite values", f"{vals[i]} at t={float(grid[i])!r}")
        # vectorised evaluation if it reproduces the pointwise values
        self._vectorized = False
        try:
            with np.errstate(all="ignore"):
                vv = self.func(grid)
            vv = np.asarray(vv)
            if vv.shape == grid.shape and vv.dtype.kind in "iuf" and np.allclose(vv, vals, rtol=1e-13, atol=0.0):
                self._vectorized = True
        except Exception:
            pass
        self._check_samples(grid, vals)
        self._checked_until = H
        scale = float(np.max(np.abs(vals)))
        if self._period is not None:
            shifted = self._raw(grid + self._period)
            tol = 1e-9 * max(1.0, scale)
            dev = np.abs(shifted - vals)
            if np.any(dev > tol):
                i = int(np.argmax(dev))
                raise ParameterError("period", f"a period of func (r(t + T) = r(t); at t={grid[i]:.6g} "
                                     f"they differ by {dev[i]:.3g})", self._period)
        self._range_scale = float(vals.max() - vals.min()) if vals.size else 0.0
        self._abs_scale = scale

    def validate_until(self, t_end) -> None:
        """Extend the construction checks (finite values, ``lipschitz``, ``bounds``) to [0, t_end].

        The solvers call this with their horizon: a declaration that fails beyond
        ``check_horizon`` is then reported (ParameterError naming ``func``, ``lipschitz``
        or ``bounds``) instead of silently used.  A periodic signal is checked over one
        period at most.
        """
        t_end = finite_float("t_end", t_end, nonnegative=True)
        until = t_end if self._period is None else min(t_end, self._period)
        t0 = self._checked_until
        if until <= t0:
            return
        res = self.check_resolution
        n = int(math.ceil((until - t0) / res))
        if n > 10_000_000:
            raise ParameterError("t_end", f"a horizon a callable signal can be checked on: at most 1e7 intervals of "
                                 f"check_resolution = {res:g} beyond check_horizon = {self.check_horizon:g}", t_end)
        grid = np.linspace(t0, until, n + 1)
        self._check_samples(grid, self._raw(grid))
        self._checked_until = until

    def _check_samples(self, grid: np.ndarray, vals: np.ndarray) -> None:
        """The Lipschitz and bounds declarations on consecutive samples ``vals`` at ``grid``."""
        dt = np.diff(grid)
        d = np.abs(np.diff(vals))
        allowance = 8 * EPS * np.maximum(np.abs(vals[:-1]), np.abs(vals[1:])) / dt
        q = d / dt
        bad = q > self._lipschitz * (1 + 1e-9) + allowance
        if np.any(bad):
            i = int(np.argmax(np.where(bad, q, -np.inf)))
            raise ParameterError("lipschitz", f"a bound >= the observed difference quotient {q[i]:.6g} "
                                 f"(between t={grid[i]:.6g} and t={grid[i + 1]:.6g})", self._lipschitz)
        scale = float(np.max(np.abs(vals)))
        if self._bounds is not None:
            lo, hi = self._bounds
            tol = 1e-12 * max(1.0, scale)
            out = (vals < lo - tol) | (vals > hi + tol)
            if np.any(out):
                i = int(np.flatnonzero(out)[0])
                raise ParameterError("bounds", f"an enclosure of the samples (r({grid[i]:.6g}) = {float(vals[i])!r})",
                                     list(self._bounds))

    # --- interface -----------------------------------------------------------------------
    def _eval(self, t):
        return self._raw(np.asarray(t, float))

    def _deriv(self, t):
        L = self._lipschitz
        if L == 0.0:
            return np.zeros(t.shape)
        h = 2.0 ** -18 * np.maximum(1.0, t)
        nb = np.array([self._next_breakpoint(float(v)) for v in t.ravel()]).reshape(t.shape) if self._bps.size \
            else np.full(t.shape, np.inf)
        h = np.minimum(h, np.maximum((nb - t) / 2.0, 1e-300))
        f0 = self._raw(t)
        f1 = self._raw(t + h)
        f2 = self._raw(t + 2 * h)
        d = (-3.0 * f0 + 4.0 * f1 - f2) / (2.0 * h)
        return np.clip(d, -L, L)

    @property
    def lipschitz(self) -> float:
        return self._lipschitz

    @property
    def bounds(self):
        return self._bounds if self._bounds is not None else (-math.inf, math.inf)

    @property
    def period(self):
        return self._period

    @property
    def limit(self):
        return self._limit

    @property
    def _is_constant(self):
        return self._lipschitz == 0.0

    def _bp_one_period(self):
        return self._bps

    def _breakpoints(self, t0, t1):
        if self._period is None or self._bps.size == 0:
            return self._bps
        T = self._period
        ks = np.arange(math.floor(t0 / T), math.floor(t1 / T) + 2, dtype=float)
        return (ks[:, None] * T + self._bps[None, :]).ravel()

    def _next_breakpoint(self, t):
        if self._bps.size == 0:
            return math.inf
        if self._period is None:
            k = self._bps[self._bps > t]
            return float(k[0]) if k.size else math.inf
        T = self._period
        k0 = math.floor(t / T)
        for k in (k0 - 1, k0, k0 + 1, k0 + 2):
            c = k * T + self._bps
            c = c[c > t]
            if c.size:
                return float(c.min())
        return math.inf  # pragma: no cover

    def _quad(self, a, b, lam, bps):
        width = b - a
        if self._lipschitz > 0 and self._range_scale > 0:
            w0 = max(width / 2000.0, self._range_scale / self._lipschitz)
        else:
            w0 = width / 16.0
        n = int(min(2000, math.ceil(width / w0)))
        splits = np.concatenate([np.asarray(bps, float), np.linspace(a, b, n + 1)])
        return kernel_quad(self._raw, a, b, lam, splits)

    def _exp_integral(self, t0, t1, lam):
        if self._period is None:
            return self._quad(t0, t1, lam, self._bps)
        return periodic_exp_integral(self._period, lambda a, b, lm: self._quad(a, b, lm, self._bps), t0, t1, lam)

    def to_dict(self):
        return {
            "kind": self.kind,
            "name": self.name,
            "lipschitz": self._lipschitz,
            "bounds": None if self._bounds is None else list(self._bounds),
            "period": self._period,
            "limit": self._limit,
            "check_horizon": self.check_horizon,
            "check_resolution": self.check_resolution,
            "breakpoints": self._bps.tolist(),
        }

    def __eq__(self, other) -> bool:
        return type(self) is type(other) and self.func is other.func and self.to_dict() == other.to_dict()

    def __hash__(self) -> int:
        return hash((id(self.func), json.dumps(self.to_dict(), sort_keys=True)))
