"""Small argument checks shared by every layer (they raise the package exceptions).

Every number kpverify admits is finite and of magnitude at most ``MAX_MAGNITUDE`` (1e50): a
product of a few admitted numbers then stays finite in float64 (docs/errors.md, "Limits").
"""

from __future__ import annotations

import math
from numbers import Real

import numpy as np

from .errors import ParameterError, ParameterTypeError

#: Largest magnitude of an admitted number (a gain, a time, a knot, a level, an initial state).
MAX_MAGNITUDE = 1e50
_EXPECTED = f"a finite number of magnitude at most {MAX_MAGNITUDE:g}"


def _huge_int(value) -> str:
    return f"an integer of about {int(value.bit_length() * 0.30103) + 1} digits"


def finite_float(name: str, value, *, positive: bool = False, nonnegative: bool = False) -> float:
    """Return ``value`` as a finite float of magnitude <= MAX_MAGNITUDE, or raise naming ``name``."""
    if isinstance(value, bool) or not isinstance(value, (Real, np.floating, np.integer)):
        raise ParameterTypeError(name, "a real number", value)
    try:
        x = float(value)
    except OverflowError:
        raise ParameterError(name, _EXPECTED, _huge_int(int(value))) from None
    if not math.isfinite(x):
        raise ParameterError(name, "a finite number", value)
    if abs(x) > MAX_MAGNITUDE:
        raise ParameterError(name, _EXPECTED, x)
    if positive and not x > 0:
        raise ParameterError(name, "a number > 0", value)
    if nonnegative and not x >= 0:
        raise ParameterError(name, "a number >= 0", value)
    return x


def _first_not_real(arr: np.ndarray):
    """(index, entry) of the first entry of an object array that is not a real number, else None."""
    for i, v in enumerate(arr.ravel()):
        if isinstance(v, bool) or not isinstance(v, (Real, np.floating, np.integer)):
            return i, v
    return None


def finite_array(name: str, value, *, ndim: int | None = 1, min_len: int = 0) -> np.ndarray:
    """Return ``value`` as a float64 array of finite real entries (no strings, booleans, None or complex
    numbers; magnitudes <= MAX_MAGNITUDE), or raise naming ``name``."""
    if isinstance(value, (str, bytes)):
        raise ParameterTypeError(name, "an array of real numbers", value)
    try:
        raw = np.asarray(value)
    except (TypeError, ValueError):
        raise ParameterTypeError(name, "an array of real numbers", value) from None
    kind = raw.dtype.kind
    if kind == "c":
        raise ParameterTypeError(name, "an array of real numbers (not complex)", f"dtype {raw.dtype}")
    if raw.size and (kind in "OUSb" or isinstance(value, (list, tuple))):
        try:
            bad = _first_not_real(np.asarray(value, dtype=object))
        except (TypeError, ValueError):
            bad = None  # ragged: said below
        if bad is not None:
            i, v = bad
            raise ParameterTypeError(name, "an array of real numbers", f"{v!r} at index {i}")
    try:
        arr = np.asarray(raw, dtype=float)
    except OverflowError:
        raise ParameterError(name, f"entries of magnitude at most {MAX_MAGNITUDE:g}", "a huge integer") from None
    except (TypeError, ValueError):
        raise ParameterTypeError(name, "an array of real numbers", value) from None
    if ndim is not None and arr.ndim != ndim:
        raise ParameterTypeError(name, f"a {ndim}-dimensional array", f"shape {arr.shape}")
    if arr.size and not np.all(np.isfinite(arr)):
        bad = int(np.flatnonzero(~np.isfinite(arr.ravel()))[0])
        raise ParameterError(name, "finite entries (no NaN or inf)", f"{arr.ravel()[bad]} at index {bad}")
    if arr.size and np.max(np.abs(arr)) > MAX_MAGNITUDE:
        bad = int(np.flatnonzero(np.abs(arr.ravel()) > MAX_MAGNITUDE)[0])
        raise ParameterError(name, f"entries of magnitude at most {MAX_MAGNITUDE:g}", f"{arr.ravel()[bad]:g} at index {bad}")
    if arr.ndim >= 1 and arr.shape[0] < min_len:
        raise ParameterError(name, f"at least {min_len} entries", f"{arr.shape[0]}")
    return arr


def known_fields(prefix: str, data: dict, allowed) -> None:
    """ParameterError naming ``<prefix><key>`` for the first key of ``data`` not in ``allowed`` (a typo such
    as ``"secnd"`` would otherwise be ignored silently)."""
    extra = [k for k in data if k not in allowed]
    if extra:
        raise ParameterError(f"{prefix}{extra[0]}", f"a known field (one of {sorted(allowed)})", "an unknown field")


#: Largest magnitude of an operator's own parameter (widths, levels, slopes, weights; docs/errors.md
#: "Limits"): the same bound as a curve's knots and values (kpverify.curves.piecewise_linear.MAX_MAGNITUDE).
MAX_OPERATOR_MAGNITUDE = 1e12


def operator_number(name: str, value, **kw) -> float:
    """``finite_float`` with magnitude <= MAX_OPERATOR_MAGNITUDE, naming ``name``."""
    x = finite_float(name, value, **kw)
    if abs(x) > MAX_OPERATOR_MAGNITUDE:
        raise ParameterError(name, f"a number of magnitude at most {MAX_OPERATOR_MAGNITUDE:g} in an operator", x)
    return x


def operator_array(name: str, value, **kw) -> np.ndarray:
    """``finite_array`` with entries of magnitude <= MAX_OPERATOR_MAGNITUDE, naming ``name``."""
    arr = finite_array(name, value, **kw)
    if arr.size and np.max(np.abs(arr)) > MAX_OPERATOR_MAGNITUDE:
        i = int(np.argmax(np.abs(arr.ravel())))
        raise ParameterError(name, f"entries of magnitude at most {MAX_OPERATOR_MAGNITUDE:g} in an operator",
                             f"{arr.ravel()[i]:g} at index {i}")
    return arr
