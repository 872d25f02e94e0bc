"""Argument checks shared by the signals: times, windows [t0, t1], kernel rates lam, real sequences.

Each raises kpverify.errors.ParameterError or ParameterTypeError naming the parameter.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from numbers import Real

import numpy as np

from ..errors import ParameterError, ParameterTypeError
from ..validation import finite_array, finite_float


def check_times(name: str, t):
    """``t`` as a float array of finite times >= 0, and whether it was a scalar."""
    if isinstance(t, (bool, np.bool_)):
        raise ParameterTypeError(name, "a real time or an array of real times", t)
    if isinstance(t, (Real, np.floating, np.integer)):
        x = float(t)
        if not math.isfinite(x):
            raise ParameterError(name, "finite times (no NaN or inf)", t)
        if x < 0:
            raise ParameterError(name, "times >= 0 (signals are defined for t >= 0)", t)
        return np.asarray(x), True
    try:
        raw = np.asarray(t)
    except Exception:  # pragma: no cover - exotic objects
        raise ParameterTypeError(name, "a real time or an array of real times", t) from None
    if raw.dtype.kind not in "iuf":
        raise ParameterTypeError(name, "a real time or an array of real times", t)
    arr = raw.astype(float)
    if arr.size and not np.all(np.isfinite(arr)):
        bad = int(np.flatnonzero(~np.isfinite(arr.ravel()))[0])
        raise ParameterError(name, "finite times (no NaN or inf)", f"{arr.ravel()[bad]} at index {bad}")
    if arr.size and np.min(arr) < 0:
        bad = int(np.argmin(arr.ravel()))
        raise ParameterError(name, "times >= 0 (signals are defined for t >= 0)", f"{arr.ravel()[bad]} at index {bad}")
    return arr, arr.ndim == 0


def check_interval(t0, t1, *, allow_inf: bool = False) -> tuple[float, float]:
    """A window 0 <= t0 <= t1 (t1 may be inf when ``allow_inf``)."""
    t0 = finite_float("t0", t0, nonnegative=True)
    if isinstance(t1, bool) or not isinstance(t1, (Real, np.floating, np.integer)):
        raise ParameterTypeError("t1", "a real number", t1)
    t1f = float(t1)
    if math.isnan(t1f) or (math.isinf(t1f) and not (allow_inf and t1f > 0)):
        raise ParameterError("t1", "a finite number" + (" or +inf" if allow_inf else ""), t1)
    if not t1f >= t0:
        raise ParameterError("t1", f"a time >= t0 = {t0!r}", t1)
    return t0, t1f


def check_lam(lam) -> float:
    """``lam`` as a float >= 0 (the rate of the kernel exp(-lam (t1 - s)))."""
    return finite_float("lam", lam, nonnegative=True)


def check_reals(name: str, value, min_len: int = 1) -> np.ndarray:
    """A list/array of real numbers (no strings, no bools) as a finite float array."""
    if isinstance(value, (str, bytes, Mapping)) or value is None:
        raise ParameterTypeError(name, "a sequence of real numbers", value)
    try:
        raw = np.asarray(value)
    except Exception:  # pragma: no cover
        raise ParameterTypeError(name, "a sequence of real numbers", value) from None
    if raw.dtype.kind == "O":
        items = list(raw.ravel())
        if not all(isinstance(v, (Real, np.floating, np.integer)) and not isinstance(v, bool) for v in items):
            raise ParameterTypeError(name, "a sequence of real numbers", value)
    elif raw.dtype.kind not in "iuf":
        raise ParameterTypeError(name, "a sequence of real numbers", value)
    return finite_array(name, raw.astype(float) if raw.dtype.kind != "O" else np.asarray(items, float),
                        ndim=1, min_len=min_len)


def as_output(arr, scalar: bool):
    """A float for a scalar argument, else the array."""
    return float(arr) if scalar else arr
