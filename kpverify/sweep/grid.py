"""The (f, K, A) grid of a sweep: grid specs (``start:stop:num[:log|lin]`` or a comma list) and ``SweepGrid``."""

from __future__ import annotations

import math
import re
from dataclasses import dataclass

import numpy as np

from ..errors import ParameterError, ParameterTypeError
from ..validation import finite_array

#: Largest grid accepted (points).
MAX_POINTS = 1_000_000
#: Largest number of values on one axis of a grid spec.
MAX_AXIS = 100_000
SPEC_EXPECTED = "start:stop:num[:log|lin] (e.g. 0.1:10:20:log) or a comma list (e.g. 0.5,1,2)"


def parse_grid_spec(option: str, text) -> np.ndarray:
    """The values of a grid spec: ``start:stop:num[:log|lin]`` (lin by default) or ``a,b,c`` (or one number).

    ``log`` spacing is ``numpy.geomspace`` (end points exact).  Raises ParameterError naming ``option``.
    """
    if not isinstance(text, str) or not text.strip():
        raise ParameterError(option, SPEC_EXPECTED, text)
    s = text.strip()

    def num(x):
        try:
            v = float(x)
        except ValueError:
            raise ParameterError(option, SPEC_EXPECTED, text) from None
        if not math.isfinite(v):
            raise ParameterError(option, "finite values", text)
        return v

    if ":" in s:
        parts = s.split(":")
        if len(parts) not in (3, 4):
            raise ParameterError(option, SPEC_EXPECTED, text)
        start, stop = num(parts[0]), num(parts[1])
        if not re.fullmatch(r"\s*\d+\s*", parts[2]):
            raise ParameterError(option, f"an integer number of values num >= 1 in {SPEC_EXPECTED}", text)
        n = int(parts[2])
        if not 1 <= n <= MAX_AXIS:
            raise ParameterError(option, f"1 <= num <= {MAX_AXIS} values", text)
        spacing = parts[3].strip().lower() if len(parts) == 4 else "lin"
        if spacing not in ("lin", "log"):
            raise ParameterError(option, f"spacing 'log' or 'lin' in {SPEC_EXPECTED}", text)
        if spacing == "log":
            if not (start > 0 and stop > 0):
                raise ParameterError(option, "start > 0 and stop > 0 for log spacing", text)
            return np.geomspace(start, stop, n) if n > 1 else np.array([start])
        return np.linspace(start, stop, n)
    items = s.split(",")
    if any(not p.strip() for p in items):
        raise ParameterError(option, f"{SPEC_EXPECTED}, with no empty item", text)
    vals = [num(p) for p in items]
    return np.asarray(vals, float)


def _axis(name: str, values) -> np.ndarray:
    try:
        arr = finite_array(name, values, ndim=1, min_len=1)
    except ParameterTypeError:
        arr = np.atleast_1d(finite_array(name, values, ndim=None))
        if arr.ndim != 1:
            raise
    if np.any(arr <= 0):
        i = int(np.flatnonzero(arr <= 0)[0])
        raise ParameterError(name, "values > 0", f"{arr[i]!r} at position {i}")
    if arr.size > 1 and np.any(np.diff(arr) <= 0):
        i = int(np.flatnonzero(np.diff(arr) <= 0)[0])
        raise ParameterError(name, "strictly increasing values", f"{arr[i]!r} then {arr[i + 1]!r}")
    arr = arr.copy()
    arr.setflags(write=False)
    return arr


@dataclass(frozen=True, eq=False)
class SweepGrid:
    """The (f, K, A) grid: f in Hz (omega = 2 pi f), gain K, sine amplitude A; each a 1-D increasing array > 0."""

    hz: np.ndarray
    K: np.ndarray
    A: np.ndarray

    def __post_init__(self):
        for name in ("hz", "K", "A"):
            object.__setattr__(self, name, _axis(name, getattr(self, name)))
        if self.size > MAX_POINTS:
            raise ParameterError("grid", f"at most {MAX_POINTS} grid points", self.size)

    @property
    def shape(self) -> tuple[int, int, int]:
        return (self.hz.size, self.K.size, self.A.size)

    @property
    def size(self) -> int:
        return self.hz.size * self.K.size * self.A.size

    def index(self, flat: int) -> tuple[int, int, int]:
        """(i_hz, i_K, i_A) of the flat index (C order)."""
        i, j, k = np.unravel_index(flat, self.shape)
        return int(i), int(j), int(k)

    def point(self, flat: int) -> tuple[float, float, float]:
        i, j, k = self.index(flat)
        return float(self.hz[i]), float(self.K[j]), float(self.A[k])

    def to_dict(self) -> dict:
        return {"hz": self.hz.tolist(), "K": self.K.tolist(), "A": self.A.tolist(), "shape": list(self.shape),
                "order": "C order: index = (i_hz * n_K + i_K) * n_A + i_A"}

    def describe(self) -> str:
        return " x ".join(f"{n} {name}" + (f" in [{_g(v[0])}, {_g(v[-1])}]" if v.size > 1 else f" = {_g(v[0])}")
                          for name, n, v in (("f", self.hz.size, self.hz), ("K", self.K.size, self.K),
                                             ("A", self.A.size, self.A)))

    def __eq__(self, other):
        return (isinstance(other, SweepGrid) and np.array_equal(self.hz, other.hz)
                and np.array_equal(self.K, other.K) and np.array_equal(self.A, other.A))

    __hash__ = None


def _g(x) -> str:
    return f"{x:g}"

