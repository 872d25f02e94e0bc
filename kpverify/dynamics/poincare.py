"""The Poincare map of a T-periodic input: one iteration (candidates) and one verification (any method).

Because r is T-periodic, P(x) is the state at t = T of the solution started from x at t = 0, so the
map is iterated by restarting the solver from its exact final state.  docs/dynamics.md.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass, field

from ..errors import ParameterError
from .memo import Memo
from .methods import REFERENCE
from .runs import Run, advance
from .states import as_state, rounding_floor, state_distance

#: subharmonic orders looked for by default
M_MAX = 4


def period_of(r) -> float:
    """The period T of a periodic signal (ParameterError for an aperiodic one)."""
    T = getattr(r, "period", None)
    if T is None:
        raise ParameterError("r", "a periodic signal (one with a period)", r)
    return float(T)


def n_periods(T: float, n_max: int, t_horizon: float = math.inf) -> int:
    """How many periods fit the horizon (at least 1, at most n_max)."""
    if not math.isfinite(t_horizon):
        return max(1, int(n_max))
    return max(1, min(n_max, int(math.floor(t_horizon / T + 1e-9))))


@dataclass
class Iteration:
    """x_0, ..., x_n of the Poincare map and what they show.

    ``kind``: periodic | subharmonic | none; ``index``: x_index is the (sub)periodic state found
    after ``index`` periods; ``order`` m; ``residual``: |P^m(x) - x| of that state.
    """

    states: list
    errors: list
    kind: str = "none"
    index: int | None = None
    order: int = 1
    residuals: list = field(default_factory=list)
    residual: float = math.nan

    @property
    def state(self):
        return None if self.index is None else self.states[self.index]

    @property
    def established(self) -> bool:
        return self.kind != "none"

    @property
    def contraction(self) -> float:
        """The iteration's mean contraction per period, (|x_k - x_(k-1)| / |x_1 - x_0|)^(1/(k-1)) up to the state
        found (nan with fewer than two steps): an estimate of how strongly P attracts toward it, near 1 where
        the T-periodic state is about to lose its attraction (docs/dynamics.md)."""
        res = self.residuals if self.index is None else self.residuals[: self.index + 1]
        if len(res) < 2 or not res[0] > 0:
            return math.nan
        return (max(res[-1], 0.0) / res[0]) ** (1.0 / (len(res) - 1))

    @property
    def periods(self) -> int:
        """Periods iterated before the state found (all of them when none was found)."""
        return len(self.errors) if self.index is None else self.index


def _time_scaled(r, K: float):
    """(r(t/K), 1): (1/K) u' + H(u) = r(t) in tau = K t is the same problem with K = 1 (Sine inputs)."""
    from ..signals import Sine

    if not isinstance(r, Sine):
        raise ParameterError("r", "a Sine (time scaling of other inputs is not implemented)", r)
    return Sine(r.offset, r.amplitude, r.omega / K, r.phase), 1.0


_ITERATIONS = Memo("poincare-iteration")


def iterate_poincare(op, r, K: float, x0, *, n_max: int, m_max: int = M_MAX, t_horizon: float = math.inf,
                     scale_time: bool = False) -> Iteration:
    """Iterate P from x0 with the reference solver until a fixed point (or an m-cycle) is reached.

    At most ``n_max`` periods within ``t_horizon``.  A fixed point is the first x_k with
    |P(x_k) - x_k| <= err_k + floor; an m-cycle (2 <= m <= m_max) the first x_k with
    |x_{k+m} - x_k| <= the m errors + floor.  These are candidates: ``verify_periodic`` decides,
    with any method.  ``scale_time``: iterate the K = 1 problem (same states; cached by omega/K).
    Memoised (``memo.Memo``).
    """
    if scale_time:
        r, K = _time_scaled(r, K)
    n = n_periods(period_of(r), n_max, t_horizon)
    return _ITERATIONS.get(_iterate, op, r, float(K), float(x0[0]), x0[1], n, int(m_max))


def _iterate(op, r, K, u0, s0, n, m_max) -> Iteration:
    T = period_of(r)
    x = (float(u0), as_state(op.initial_state(u0, s0)))
    it = Iteration([x], [])
    for k in range(n):
        run = advance(op, r, K, x, T, REFERENCE)
        it.states.append(run.x_end)
        it.errors.append(run.err)
        res = state_distance(run.x_end, x)
        it.residuals.append(res)
        if res <= run.err + rounding_floor(x):
            it.kind, it.index, it.residual = "periodic", k, res
            return it
        for m in range(2, min(m_max, k + 1) + 1):
            j = k + 1 - m
            tol = sum(it.errors[j:k + 1]) + rounding_floor(it.states[j], 64.0 * m)
            d = state_distance(run.x_end, it.states[j])
            if d <= tol:
                it.kind, it.index, it.order, it.residual = "subharmonic", j, m, d
                return it
        x = run.x_end
    if it.residuals:
        it.residual = it.residuals[-1]
    return it


@dataclass
class Verified:
    """One solve over m periods from x: residual |P^m(x) - x| against tol = error + floor."""

    x: tuple
    m: int
    T: float
    residual: float
    err: float
    tol: float
    run: Run

    @property
    def periodic(self) -> bool:
        return self.residual <= self.tol

    @functools.cached_property
    def step(self) -> float:
        """|P(x) - x| (the first return; = residual for m = 1)."""
        return self.residual if self.m == 1 else state_distance(self.run.state_at(self.T), self.x)


def verify_periodic(op, r, K: float, x, m: int = 1, method=REFERENCE, euler_steps: int | None = None) -> Verified:
    """Is x an mT-periodic state for ``method``?  residual <= err + floor decides."""
    T = period_of(r)
    run = advance(op, r, K, x, m * T, method, euler_steps=euler_steps)
    x = run.x0
    residual = state_distance(run.x_end, x)
    tol = run.err + rounding_floor(x, 64.0 * max(1, m))
    return Verified(x, m, T, residual, run.err, tol, run)
