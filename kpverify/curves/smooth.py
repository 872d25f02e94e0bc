"""Smooth sigmoid boundary curves (tanh, logistic) whose bounds are approached, never attained."""

from __future__ import annotations

import math

import numpy as np

from ..errors import ParameterError
from ..validation import finite_float
from .base import Curve, CurveRange, modulus_check


class Sigmoid(Curve):
    """lower + (upper - lower) * s((x - center) / width) with s a smooth sigmoid onto (0, 1).

    The bounds ``lower`` and ``upper`` are approached but never attained.  The width is kept as ``scale``.
    """

    kind = ""
    _scale_name = "width"

    def __init__(self, lower: float, upper: float, center: float = 0.0, width: float = 1.0):
        self.lower = finite_float("lower", lower)
        self.upper = finite_float("upper", upper)
        if not self.upper > self.lower:
            raise ParameterError("upper", f"a value > lower ({self.lower})", upper)
        self.center = finite_float("center", center)
        self.scale = finite_float(self._scale_name, width, positive=True)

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
        h, M = modulus_check(h, M)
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


class TanhCurve(Sigmoid):
    """lower + (upper - lower) * (1 + tanh((x - center) / width)) / 2."""

    kind = "tanh"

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


class LogisticCurve(Sigmoid):
    """lower + (upper - lower) / (1 + exp(-(x - center) / width))."""

    kind = "logistic"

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
