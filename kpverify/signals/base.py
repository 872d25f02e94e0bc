"""The Signal interface: an input r(t), t >= 0, of (1/K) u' + H(u) = r(t) (arXiv:2603.03891, eq. (1)).

Every signal evaluates on scalars and arrays, gives its right derivative, states its
Lipschitz constant, range, period, limit and breakpoints, integrates itself (also against
the kernel exp(-lam (t1 - s))) and serialises to a dict.  ``FAMILIES`` maps each ``kind``
to its class, so ``a + b`` builds a Sum without this module importing the families.
"""

from __future__ import annotations

import json
import math
from abc import ABC, abstractmethod
from numbers import Real

import numpy as np

from ..errors import ParameterError, ParameterTypeError
from ..validation import finite_float
from .arguments import as_output, check_interval, check_lam, check_times


class Signal(ABC):
    """An input signal r(t) defined for t >= 0.

    Times must be finite and >= 0 (else ``ParameterError`` naming ``t``).  Evaluation is
    vectorised: a scalar gives a float, an array an array of the same shape.
    """

    kind: str = ""
    #: work units (kpverify.work, ~1 us each) the reference solver's Python loop charges per evaluation r(t),
    #: per closed form ``exp_integral`` and per ``derivative_bounds`` with this signal (the compiled loop: its
    #: own prices); bench/bench_work_units.py measures them
    work_prices: tuple[float, float, float] = (1.0, 5.0, 5.0)

    # --- evaluation ------------------------------------------------------------------------
    # A valid float time (the solvers' hot path: thousands of calls) goes straight to the
    # plain-float ``_eval_scalar`` / ``_deriv_scalar``; everything else through ``check_times``.
    def __call__(self, t):
        """r(t): float for a scalar t, ndarray for an array t."""
        if isinstance(t, float) and 0.0 <= t < math.inf:
            return self._eval_scalar(float(t))
        arr, scalar = check_times("t", t)
        return as_output(np.asarray(self._eval(arr), float), scalar)

    def sample(self, t):
        """Alias of ``__call__`` (r at every time of ``t``)."""
        return self(t)

    def derivative(self, t):
        """Right derivative r'(t+) (vectorised)."""
        if isinstance(t, float) and 0.0 <= t < math.inf:
            return self._deriv_scalar(float(t))
        arr, scalar = check_times("t", t)
        return as_output(np.asarray(self._deriv(arr), float), scalar)

    @abstractmethod
    def _eval(self, t: np.ndarray) -> np.ndarray: ...

    @abstractmethod
    def _deriv(self, t: np.ndarray) -> np.ndarray: ...

    def _eval_scalar(self, t: float) -> float:
        """r(t) for one valid float t (subclasses override with plain-float code)."""
        return float(np.asarray(self._eval(np.asarray(t)), float))

    def _deriv_scalar(self, t: float) -> float:
        """r'(t+) for one valid float t (subclasses override with plain-float code)."""
        return float(np.asarray(self._deriv(np.asarray(t)), float))

    # --- what it states --------------------------------------------------------------------
    @property
    @abstractmethod
    def lipschitz(self) -> float:
        """sup over t >= 0 of |r'| (the Lipschitz constant; math.inf when r jumps)."""

    def lipschitz_on(self, t0, t1) -> float:
        """A rigorous upper bound of the Lipschitz constant of r on the window [t0, t1).

        For continuous r this is a bound of |r'| on [t0, t1]; a jump strictly inside
        (t0, t1) gives math.inf, a jump exactly at t1 is not counted (r is right-continuous,
        so the window between two consecutive breakpoints gets its finite bound).
        ``t1`` may be math.inf; ``t0 == t1`` bounds |r'(t0+)|.
        """
        if not (isinstance(t0, float) and isinstance(t1, float) and 0.0 <= t0 < math.inf and t0 <= t1):
            t0, t1 = check_interval(t0, t1, allow_inf=True)
        return float(self._lipschitz_on(float(t0), float(t1)))

    def _lipschitz_on(self, t0: float, t1: float) -> float:
        return self.lipschitz

    def derivative_bounds(self, t0, t1) -> tuple[float, float]:
        """A rigorous enclosure (lo, hi) of r'(t+) for t in the window [t0, t1).

        Same window convention as ``lipschitz_on``: a jump strictly inside (t0, t1) gives
        (lo, inf) for a jump up and (-inf, hi) for a jump down (r' as a measure); a jump at
        t1 is not counted.  ``t1`` may be math.inf; ``t0 == t1`` encloses r'(t0+).
        """
        if not (isinstance(t0, float) and isinstance(t1, float) and 0.0 <= t0 < math.inf and t0 <= t1):
            t0, t1 = check_interval(t0, t1, allow_inf=True)
        lo, hi = self._derivative_bounds(float(t0), float(t1))
        return (float(lo), float(hi))

    def _derivative_bounds(self, t0: float, t1: float) -> tuple[float, float]:
        L = self._lipschitz_on(t0, t1)
        return (-L, L)

    def monotonicity_breaks(self, t0, t1) -> np.ndarray:
        """Sorted times in (t0, t1) where the sign of r' changes (to or from 0 counts), where known.

        Sine: its extrema; PiecewiseLinearSignal and Step: the knots where the slope changes
        sign; Sum: the union over its terms (a hint, not the sum's own extrema);
        SaturatingBurst and CallableSignal: none listed (use ``derivative_bounds``).
        """
        t0, t1 = check_interval(t0, t1)
        out = np.unique(np.asarray(self._monotonicity_breaks(t0, t1), float))
        return out[(out > t0) & (out < t1)]

    def _monotonicity_breaks(self, t0: float, t1: float) -> np.ndarray:
        return np.empty(0)

    @property
    @abstractmethod
    def bounds(self) -> tuple[float, float]:
        """(inf, sup) of r over t >= 0."""

    @property
    def period(self) -> float | None:
        """The period T (r(t + T) = r(t) for all t >= 0), or None."""
        return None

    @property
    def limit(self) -> float | None:
        """lim_{t -> inf} r(t) when it exists (None when it does not or is not established)."""
        return None

    @property
    def _is_constant(self) -> bool:
        return False

    def validate_until(self, t_end) -> None:
        """Check the signal's declarations on [0, t_end] (the solvers call it with their horizon).

        A no-op for the closed-form signals (checked at construction); ``CallableSignal``
        extends its sampled checks, ``Sum`` asks its terms.
        """

    # --- breakpoints -----------------------------------------------------------------------
    def breakpoints(self, t0, t1) -> np.ndarray:
        """Sorted times in the open interval (t0, t1) where r or r' is discontinuous."""
        t0, t1 = check_interval(t0, t1, allow_inf=True)
        if math.isinf(t1) and self.period is not None and self._bp_one_period().size:
            raise ParameterError("t1", "a finite time (a periodic signal has infinitely many breakpoints)", t1)
        bp = np.asarray(self._breakpoints(t0, t1), float)
        bp = np.unique(bp)
        return bp[(bp > t0) & (bp < t1)]

    def _breakpoints(self, t0: float, t1: float) -> np.ndarray:
        return np.empty(0)

    def _bp_one_period(self) -> np.ndarray:
        return np.empty(0)

    def next_breakpoint(self, t) -> float:
        """The first breakpoint strictly after t (math.inf if there is none)."""
        t = finite_float("t", t, nonnegative=True)
        return float(self._next_breakpoint(t))

    def _next_breakpoint(self, t: float) -> float:
        bp = self._breakpoints(t, math.inf)
        bp = np.asarray(bp, float)
        bp = bp[bp > t]
        return float(bp.min()) if bp.size else math.inf

    # --- integrals -------------------------------------------------------------------------
    def integral(self, t0, t1) -> float:
        """int_{t0}^{t1} r(s) ds, 0 <= t0 <= t1."""
        if isinstance(t0, float) and isinstance(t1, float) and 0.0 <= t0 <= t1 < math.inf:
            t0, t1 = float(t0), float(t1)
        else:
            t0, t1 = check_interval(t0, t1)
        if t1 == t0:
            return 0.0
        return float(self._exp_integral(t0, t1, 0.0))

    def exp_integral(self, t0, t1, lam) -> float:
        """int_{t0}^{t1} exp(-lam (t1 - s)) r(s) ds for lam >= 0 (lam = 0 is ``integral``)."""
        if (isinstance(t0, float) and isinstance(t1, float) and isinstance(lam, float)
                and 0.0 <= t0 <= t1 < math.inf and 0.0 <= lam < math.inf):
            t0, t1, lam = float(t0), float(t1), float(lam)
        else:
            t0, t1 = check_interval(t0, t1)
            lam = check_lam(lam)
        if t1 == t0:
            return 0.0
        return float(self._exp_integral(t0, t1, lam))

    @abstractmethod
    def _exp_integral(self, t0: float, t1: float, lam: float) -> float: ...

    # --- serialisation, algebra ------------------------------------------------------------
    @abstractmethod
    def to_dict(self) -> dict:
        """{"kind": ..., parameters...}, JSON-serialisable; ``signal_from_dict`` inverts it."""

    def __add__(self, other) -> Signal:
        """The Sum of both sides' terms (a real number adds a Constant)."""
        other = as_signal(other)
        Sum = FAMILIES["sum"]
        left = list(self.terms) if isinstance(self, Sum) else [self]
        right = list(other.terms) if isinstance(other, Sum) else [other]
        return Sum(left + right)

    def __radd__(self, other) -> Signal:
        other = as_signal(other)
        return other.__add__(self)

    def __eq__(self, other) -> bool:
        return type(self) is type(other) and self.to_dict() == other.to_dict()

    def __hash__(self) -> int:
        return hash(json.dumps(self.to_dict(), sort_keys=True))

    def __repr__(self) -> str:
        body = ", ".join(f"{k}={v!r}" for k, v in self.to_dict().items() if k != "kind")
        return f"{type(self).__name__}({body})"


def as_signal(other) -> Signal:
    """``other`` as a Signal: a Signal as it is, a real number as a Constant."""
    if isinstance(other, Signal):
        return other
    if isinstance(other, (Real, np.floating, np.integer)) and not isinstance(other, bool):
        return FAMILIES["constant"](other)
    raise ParameterTypeError("other", "a Signal or a real number", other)


#: The signal families by ``kind`` ("constant", "sum", ...); each family module registers its class.
FAMILIES: dict[str, type[Signal]] = {}


def family(cls: type[Signal]) -> type[Signal]:
    """Class decorator: register a Signal family in ``FAMILIES`` under its ``kind``."""
    FAMILIES[cls.kind] = cls
    return cls
