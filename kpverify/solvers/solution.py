"""The result of ``kpverify.solve``: arrays, events, error estimate and dense output."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from ..errors import ParameterError, ParameterTypeError
from ..validation import finite_array
from ..work import DENSE, DENSE_POINT, charge


@dataclass(frozen=True)
class Event:
    """A regime switch of the reference solver.

    ``kind`` is one of ``"turn"`` (e = r - w changes sign: u reverses),
    ``"piece"`` (u crosses a breakpoint of the current branch of H: w reaches or
    leaves a boundary curve, or a curve's own breakpoint), ``"signal"`` (a
    breakpoint of r), ``"rest"`` (u stays put because e = 0 and r is constant).
    """

    t: float
    kind: str
    u: float
    w: float


class EventList(Sequence):
    """The events of a compiled solve, an (n, 4) array t/kind/u/w, as a sequence of ``Event``."""

    KINDS = ("turn", "piece", "signal", "rest")  # the codes of kpverify.solvers.event_loop

    def __init__(self, table: np.ndarray):
        self.table = table

    def __len__(self) -> int:
        return self.table.shape[0]

    def __getitem__(self, i):
        if isinstance(i, slice):
            return [self[j] for j in range(*i.indices(len(self)))]
        t, k, u, w = self.table[i].tolist()
        return Event(t, self.KINDS[int(k)], u, w)

    @property
    def times(self) -> np.ndarray:
        return self.table[:, 0]


#: how an error estimate was obtained (``Solution.error_kind``)
ERROR_KINDS = ("budget", "sensitivity", "step-halving", "none")


@dataclass(frozen=True)
class Solution:
    """Like scipy's OdeResult: ``t, u, w, e`` at the solver's own points, plus dense output.

    Built once by a solver and never changed.  ``error_estimate`` bounds |u - u_exact| and
    |w - w_exact| over the horizon, ``error_estimate_u`` |u - u_exact| alone (smaller for
    forward Euler with steep curves), ``error_kind`` says how they were obtained
    (``ERROR_KINDS``; docs/solvers.md); ``final_state`` is the operator's exact state at t_end,
    ``initial_state`` the state at t = 0 the solver started from (w0 projected by (rv); None when the
    method does not record it).
    """

    t: np.ndarray
    u: np.ndarray
    w: np.ndarray
    e: np.ndarray
    method: str
    K: float
    error_estimate: float
    error_kind: str = "none"
    error_estimate_u: float | None = None
    final_state: object = None
    initial_state: object = None
    events: list = field(default_factory=list)
    nfev: int = 0
    status: int = 0
    message: str = "The solver reached t_end."
    _dense: object = None
    #: work units ``at`` charges per point, or a function of the times giving the units (kpverify.work)
    dense_cost: object = DENSE_POINT
    dense_kind: str = DENSE
    #: what the Python loop's work units count (events, pieces, evaluations; ``work.python_loop_units``)
    work_counts: dict | None = None

    def __post_init__(self):
        if self.error_kind not in ERROR_KINDS:
            raise ParameterError("error_kind", f"one of {ERROR_KINDS}", self.error_kind)
        if self.error_estimate_u is None:
            object.__setattr__(self, "error_estimate_u", self.error_estimate)

    @property
    def success(self) -> bool:
        return self.status == 0

    @property
    def t_end(self) -> float:
        return float(self.t[-1])

    def at(self, times) -> tuple[np.ndarray, np.ndarray]:
        """(u, w) at arbitrary times in [0, t_end] (exact closed forms for the reference method)."""
        times = np.atleast_1d(finite_array("times", times, ndim=None))
        if times.ndim != 1:
            raise ParameterTypeError("times", "a number or a 1-dimensional array", f"shape {times.shape}")
        if times.size and (times.min() < self.t[0] - 1e-12 or times.max() > self.t[-1] * (1 + 1e-12) + 1e-12):
            raise ParameterError("times", f"values in [{self.t[0]}, {self.t[-1]}]", f"[{times.min()}, {times.max()}]")
        times = np.clip(times, self.t[0], self.t[-1])
        cost = self.dense_cost
        charge(cost(times) if callable(cost) else cost * times.size, self.dense_kind)
        return self._dense(times)

    def error_at(self, r, times) -> np.ndarray:
        """e = r - w at arbitrary times for the signal r."""
        _, w = self.at(times)
        return np.asarray(r(np.asarray(times, dtype=float))) - w

    def __repr__(self) -> str:
        return (
            f"Solution(method={self.method!r}, K={self.K}, t_end={self.t_end}, points={self.t.size}, "
            f"events={len(self.events)}, error_estimate={self.error_estimate:.3g}, status={self.status})"
        )
