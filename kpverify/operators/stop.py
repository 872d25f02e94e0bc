"""The stop operator: the complement of the classic play, s = u - Play(a)(u)."""

from __future__ import annotations

import numpy as np

from ..clamps import clamp, clamp_scan
from ..curves import PiecewiseLinear
from ..errors import ParameterError
from ..validation import finite_float, operator_number
from .base import HysteresisOperator
from .generalized_play import scalar_state


class Stop(HysteresisOperator):
    """Stop of half-width a: s_i = clamp(s_{i-1} + u_i - u_{i-1}, -a, a).

    It equals u - Play(a)(u) when the play starts from w0 = u0 - s0 (Visintin,
    Ch. III).  State: the scalar s (so ``scalar_memory`` is True), but it is *not*
    a generalized play in the sense of the paper's definition (rv) -- its output
    is not confined between two boundary curves of u -- hence
    ``is_generalized_play = False``.  Output range [-a, a]; Lipschitz constant 2
    in the sup norm (1 for u, 1 for the play).  Default initial state s0 = 0; a
    requested s0 outside [-a, a] is clipped, or raises with ``strict=True``.
    """

    scalar_memory = True
    is_generalized_play = False

    def __init__(self, a: float, *, strict: bool = False):
        self.a = operator_number("a", a, positive=True)
        self.strict = bool(strict)

    @property
    def lipschitz(self) -> float:
        return 2.0

    @property
    def output_range(self) -> tuple[float, float]:
        return (-self.a, self.a)

    @property
    def state_description(self) -> str:
        return "scalar s in [-a, a]"

    def initial_state(self, u0: float, state0=None) -> float:
        finite_float("u0", u0)
        if state0 is None:
            return 0.0
        s0 = scalar_state("s0", state0)
        if self.strict and not (-self.a <= s0 <= self.a):
            raise ParameterError("s0", f"a value in [-a, a] = [{-self.a}, {self.a}]", s0)
        return float(clamp(s0, -self.a, self.a))

    def state_bounds(self, u: float) -> tuple[float, float]:
        """[-a, a] at every input."""
        return -self.a, self.a

    def output(self, state, u: float) -> float:
        return float(state)

    def advance(self, state, u_from: float, u_to: float) -> float:
        return float(clamp(float(state) + (u_to - u_from), -self.a, self.a))

    def branch(self, state, u: float, direction: int) -> PiecewiseLinear:
        """v -> min(a, s + v - u) for direction > 0, v -> max(-a, s + v - u) for direction < 0."""
        s, u, a = float(state), float(u), self.a
        if direction > 0:
            v_sat = u + a - s  # where s + v - u reaches a
            return PiecewiseLinear.derived([v_sat - 1.0, v_sat, v_sat + 1.0], [a - 1.0, a, a], extrapolation="linear")
        if direction < 0:
            v_sat = u - a - s  # where s + v - u reaches -a
            return PiecewiseLinear.derived([v_sat - 1.0, v_sat, v_sat + 1.0], [-a, -a, -a + 1.0], extrapolation="linear")
        raise ParameterError("direction", "a non-zero number (its sign picks the branch)", direction)

    def _apply(self, u: np.ndarray, state0):
        s0 = self.initial_state(float(u[0]), state0)
        # the play w = u - s with w_i = clamp(w_{i-1}, u_i - a, u_i + a), w_0 = u_0 - s_0
        w = clamp_scan(u[0] - s0, u - self.a, u + self.a)
        s = np.clip(u - w, -self.a, self.a)
        s[0] = s0
        return s, float(s[-1])

    def to_dict(self) -> dict:
        data = {"kind": "stop", "a": self.a}
        if self.strict:
            data["strict"] = True
        return data
