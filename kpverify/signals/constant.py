"""The constant signal r(t) = value."""

from __future__ import annotations

import numpy as np

from ..validation import finite_float
from .base import Signal, family
from .kernels import phi1


@family
class Constant(Signal):
    """r(t) = value."""

    kind = "constant"
    work_prices = (0.3, 0.6, 0.4)  # kpverify.work; bench/bench_work_units.py

    def __init__(self, value):
        self.value = finite_float("value", value)

    def _eval(self, t):
        return np.full(t.shape, self.value)

    def _deriv(self, t):
        return np.zeros(t.shape)

    def _eval_scalar(self, t):
        return self.value

    def _deriv_scalar(self, t):
        return 0.0

    @property
    def lipschitz(self) -> float:
        return 0.0

    def _lipschitz_on(self, t0, t1):
        return 0.0

    def _derivative_bounds(self, t0, t1):
        return (0.0, 0.0)

    @property
    def bounds(self):
        return (self.value, self.value)

    @property
    def limit(self):
        return self.value

    @property
    def _is_constant(self):
        return True

    def _exp_integral(self, t0, t1, lam):
        return self.value * phi1(lam, t1 - t0)

    def to_dict(self):
        return {"kind": self.kind, "value": self.value}
