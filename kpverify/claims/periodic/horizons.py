"""How far this package iterates and measures: the Poincare search limits and the finite horizons.

``dynamics.iterate_poincare`` knows nothing of these limits; ``iterate`` applies them (the
smooth-curve limits first) before calling it.
"""

from __future__ import annotations

import math

from ...dynamics import iterate_poincare, n_periods

#: most periods a Poincare iteration runs
N_MAX = 12
#: longest horizon (time units) of an iteration or of a finite-time measurement
T_MAX_HORIZON = 16.0
#: the same for smooth (tanh) curves (numerical branches, slow)
N_MAX_SMOOTH = 6
T_MAX_HORIZON_SMOOTH = 8.0
#: subharmonic orders looked for
M_MAX = 4
#: horizon of the finite-time measurements: up to FINITE_PERIODS periods, at most about FINITE_HORIZON time
#: units (or one period)
FINITE_HORIZON = 5.0
FINITE_PERIODS = 3


def iteration_periods(T: float) -> int:
    """How many periods of length T an iteration may run (at most N_MAX within T_MAX_HORIZON)."""
    return n_periods(T, N_MAX, T_MAX_HORIZON)


def iterate(op, r, K: float, x0, n_max: int = N_MAX, t_horizon: float = T_MAX_HORIZON):
    """``dynamics.iterate_poincare`` within this package's limits (tighter for smooth curves)."""
    if not getattr(op, "is_piecewise_linear", True):
        n_max, t_horizon = min(n_max, N_MAX_SMOOTH), min(t_horizon, T_MAX_HORIZON_SMOOTH)
    return iterate_poincare(op, r, K, x0, n_max=n_max, m_max=M_MAX, t_horizon=t_horizon)


def finite_horizon(T: float) -> float:
    """Up to FINITE_PERIODS periods within about FINITE_HORIZON time units (at least one period)."""
    return T * max(1, min(FINITE_PERIODS, int(math.floor(FINITE_HORIZON / T + 1e-9))))


def iteration_horizon(T: float) -> float:
    """The time an iteration may run: T times ``iteration_periods``."""
    return T * iteration_periods(T)
