"""What the periodic-input claims measure with: the certifiable scale, the largest increase, Evaluations.

The scale and its rationale: docs/claims/periodic.md ("Margin ratios").
"""

from __future__ import annotations

import numpy as np

from ..base import Evaluation

#: scale of the measured quantities (distances, increases): a violation is significant (stops the search)
#: above 1e-3 * FINITE_SCALE = 0.1, about 100x the forward-Euler error estimate over these horizons, so that
#: shrunk counterexamples stay certifiable; margin ratio = violation / 100 + 1
FINITE_SCALE = 100.0
#: the factor of K t_end max|r - w| in the scale
SCALE_FACTOR = 4.0


def certifiable_scale(op, K: float, runs, state: bool = False) -> float:
    """max(100, 4 K t_end max|r - w| (x max(1, L) for state quantities)) over ``runs``."""
    t_end = max(float(run.sol.t[-1]) for run in runs)
    e = max(float(np.max(np.abs(run.sol.e))) for run in runs)
    base = SCALE_FACTOR * K * t_end * max(1.0, e) * (max(1.0, float(op.lipschitz)) if state else 1.0)
    return float(max(FINITE_SCALE, base))


def largest_increase(t: np.ndarray, d: np.ndarray):
    """sup_{s <= t} (|d(t)| - |d(s)|) and the t where it is attained."""
    a = np.abs(d)
    run_min = np.minimum.accumulate(a)
    inc = a - run_min
    i = int(np.argmax(inc))
    return float(inc[i]), float(t[i])


def measured(lhs: float, runs, K: float, details: dict, *, error_estimate: float, state: bool = False,
             t_violation: float | None = None) -> Evaluation:
    """Evaluation(lhs, 0, ...) with the certifiable scale of ``runs`` (``state``: of a state quantity)."""
    return Evaluation(lhs, 0.0, error_estimate=error_estimate, t_violation=t_violation,
                      scale=certifiable_scale(runs[0].op, K, runs, state), details=details)


def increase(value: float, t_violation: float, ra, rb, K: float, details: dict) -> Evaluation:
    """A largest increase of a u-distance of two runs: error 2 (err_u,a + err_u,b), the scale of u."""
    return measured(value, [ra, rb], K, details, error_estimate=2 * (ra.err_u + rb.err_u), t_violation=t_violation)
