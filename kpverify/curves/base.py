"""The curve interface: a continuous non-decreasing function R -> R (the paper's gamma_l, gamma_r).

Every curve reports its Lipschitz constant, its range (inf, sup and whether each
is attained), its local modulus of continuity |f|_M(h) (the paper's definition
under inequality (qw), arXiv:2603.03891), evaluates on arrays, and serialises to
a dict.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from dataclasses import dataclass

import numpy as np

from ..validation import finite_float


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


def modulus_check(h: float, M: float) -> tuple[float, float]:
    """The arguments of ``Curve.modulus``, validated: h >= 0 and M > 0, both finite."""
    h = finite_float("h", h, nonnegative=True)
    M = finite_float("M", M, positive=True)
    return h, M
