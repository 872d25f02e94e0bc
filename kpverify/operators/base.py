"""The interface every hysteresis operator offers to solvers, claims and outputs.

An operator maps a continuous input u and an initial state to an output w = H(u).
All operators here are rate independent and exact on piecewise-linear inputs:
``apply`` evaluates the paper's definition (rv) at every breakpoint of the
linear interpolant of the samples.  Between reversals of u the output is a
non-decreasing function of u alone -- the *branch* through the current state --
which is what the reference solver integrates against.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from dataclasses import dataclass

import numpy as np

from ..curves import Curve
from ..errors import ParameterTypeError
from ..validation import finite_array, finite_float


@dataclass(frozen=True)
class OperatorInfo:
    """What an operator states about itself."""

    output_range: tuple[float, float]
    lipschitz: float
    scalar_memory: bool
    state: str


class HysteresisOperator(ABC):
    """Base class: batch ``apply``, streaming ``stream``, and the solver interface."""

    #: True when the state is a scalar; False for vector memory.
    scalar_memory: bool = True
    #: True only for the paper's generalized play (state = the output w, boundary curves
    #: ``left``/``right``); a scalar-memory operator such as the stop is not one.
    is_generalized_play: bool = False

    # --- what it states -------------------------------------------------
    @property
    @abstractmethod
    def lipschitz(self) -> float:
        """Lipschitz constant of the output in the sup norm of the input."""

    @property
    @abstractmethod
    def output_range(self) -> tuple[float, float]:
        """(inf, sup) of every possible output."""

    @property
    def state_description(self) -> str:
        return "scalar w" if self.scalar_memory else "vector of element outputs"

    @property
    def info(self) -> OperatorInfo:
        return OperatorInfo(self.output_range, self.lipschitz, self.scalar_memory, self.state_description)

    # --- state ---------------------------------------------------------
    @abstractmethod
    def initial_state(self, u0: float, state0=None):
        """The admissible state at input u0 given a requested initial state (rv at t = 0)."""

    @abstractmethod
    def state_bounds(self, u: float):
        """(lo, hi): every admissible state at input u lies in [lo, hi], in the state's shape.

        Scalars for scalar memory, arrays over the elements for vector memory (gamma_r,i(u), gamma_l,i(u)
        element-wise).  ``initial_state`` projects a requested state onto these bounds (rv at t = 0).
        """

    @abstractmethod
    def output(self, state, u: float) -> float:
        """H's value for an admissible state at input u."""

    @abstractmethod
    def advance(self, state, u_from: float, u_to: float):
        """The exact state after a monotone move of the input from u_from to u_to."""

    @abstractmethod
    def branch(self, state, u: float, direction: int) -> Curve:
        """Output as a non-decreasing function of v for a monotone move from u toward sign(direction).

        Valid for v >= u when direction > 0 and v <= u when direction < 0.  A
        ``PiecewiseLinear`` whenever the operator's curves are piecewise linear.
        """

    @abstractmethod
    def _apply(self, u: np.ndarray, state0) -> tuple[np.ndarray, object]:
        """Outputs at every sample and the final state (u already validated)."""

    @abstractmethod
    def to_dict(self) -> dict:
        """JSON-serialisable description."""

    # --- public calls --------------------------------------------------
    def apply(self, u, state0=None, *, return_state: bool = False):
        """Output at every sample of the piecewise-linear input ``u`` from ``state0``.

        With ``return_state`` also the state after the last sample, so that
        ``apply(u[k:], s)`` continues ``apply(u[:k+1])`` (the semigroup property).
        """
        u = finite_array("u", u, min_len=1)
        out, state = self._apply(u, state0)
        return (out, state) if return_state else out

    def stream(self, u0: float, state0=None) -> "OperatorStream":
        """A streaming evaluator that starts at input u0 and advances sample by sample."""
        return OperatorStream(self, u0, state0)

    def __repr__(self) -> str:
        return f"{type(self).__name__}({self.to_dict()!r})"


class OperatorStream:
    """Advance an operator one input sample at a time; ``state`` and ``output`` are exposed."""

    def __init__(self, op: HysteresisOperator, u0: float, state0=None):
        self.op = op
        self.u = finite_float("u0", u0)
        self.state = op.initial_state(self.u, state0)
        self.output = op.output(self.state, self.u)

    def step(self, u: float) -> float:
        """Move the input linearly to ``u``; return the new output."""
        u = finite_float("u", u)
        self.state = self.op.advance(self.state, self.u, u)
        self.u = u
        self.output = self.op.output(self.state, u)
        return self.output


def check_vector_state(name: str, state, size: int) -> np.ndarray:
    """A finite float vector of length ``size``, or raise naming ``name``."""
    arr = finite_array(name, state, ndim=None)
    if arr.shape != (size,):
        raise ParameterTypeError(name, f"shape ({size},)", f"shape {arr.shape}")
    return arr
