"""Forward Euler with a step-halving error estimate: the independent method of certification.

Euler at h and h/2; the h/2 solution carries error_estimate = 2 max|u_h - u_{h/2}| (and w) and
error_estimate_u = the u part alone (Richardson: for a first-order method in its asymptotic range
|u_h - u_{h/2}| estimates the error of u_{h/2}; twice that is reported).  An estimate, not a bound.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from ..errors import ParameterError
from .euler import solve_euler, step_limit
from .solution import Solution

#: default number of steps of the h/2 run
MAX_STEPS = 200_000
#: points on which the two runs are compared
COMPARE_POINTS = 2001


def euler_halving(op, r, K: float, u0: float, w0, t_end: float, *, max_steps: int = MAX_STEPS,
                  dt: float | None = None, keep: str = "fine") -> Solution:
    """Euler at h and h/2 (h = ``dt``, else t_end/(max_steps/2) within [1e-7, 0.5/(K L)]).

    ``keep="fine"`` returns the h/2 solution, ``"coarse"`` the h solution, with the estimate.
    """
    if dt is None:
        L = max(op.lipschitz, 1e-12)
        h = max(t_end / (max_steps / 2), 1e-7)
        h = min(h, 0.5 / (K * L))
        limit, why = step_limit(op)
        if t_end / (h / 2) > limit:  # the user chose K and t_end, not this step: say so
            raise ParameterError("K", f"K*L*t_end <= {limit / 4:.3g} for the Euler methods (their stable "
                                 f"step 0.5/(K*L) and its half take at most {limit:.3g} steps{why}; L = {L:.6g}, "
                                 f"t_end = {t_end:g})", K)
    else:
        h = dt
    coarse = solve_euler(op, r, K, u0, w0, t_end, h)
    fine = solve_euler(op, r, K, u0, w0, t_end, h / 2)
    grid = np.linspace(0.0, t_end, COMPARE_POINTS)
    uc, wc = coarse.at(grid)
    uf, wf = fine.at(grid)
    err_u = 2.0 * float(np.max(np.abs(uc - uf)))
    err = max(err_u, 2.0 * float(np.max(np.abs(wc - wf))))
    kept = fine if keep == "fine" else coarse
    return dataclasses.replace(kept, method="euler-halving", error_estimate=err, error_estimate_u=err_u,
                               error_kind="step-halving", nfev=coarse.nfev + fine.nfev,
                               message=f"forward Euler at h = {h:g} and h/2; estimate 2 max|u_h - u_(h/2)|")
