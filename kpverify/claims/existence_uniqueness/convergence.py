"""The convergence measurement: Euler at h, h/2, h/4 against the reference (or among themselves).

With E_k = max |u_{h_k} - u_ref| a well-posed problem gives E_k ~ C h_k; the check is an observed
order >= ORDER up to the error bars (docs/claims/existence_uniqueness.md).
"""

from __future__ import annotations

import math

import numpy as np

from ...dynamics import REFERENCE, as_method, solve_case
from ...scenario import Scenario
from ...solvers import solve
from ..base import Evaluation, Undecided
from .steps import coarse_steps

EPS = float(np.finfo(float).eps)
TINY = float(np.finfo(float).tiny)
#: a reference error estimate above this (relative to max(1, |u|)) cannot measure Euler's error: undecided
REF_ERROR_MAX = 1e-6
#: points of the comparison grid (a subset of the coarse Euler grid)
N_COMPARE = 100
#: comparison points closer than SETTLE coarse steps after a regime switch of the reference are left out
SETTLE = 8.0
#: the order a first-order method must show over h -> h/4
ORDER = 0.8


def euler_sequence(case: Scenario, n_coarse: int | None = None, events=()):
    """Forward Euler at h, h/2, h/4 (h = t_end / n_coarse); u on the coarse grid for each, and the times."""
    op, r = case.build()
    n_coarse = coarse_steps(case, events) if n_coarse is None else n_coarse
    init = case.initial
    h = case.t_end / n_coarse
    stride = max(1, n_coarse // N_COMPARE)
    idx = np.arange(0, n_coarse + 1, stride)
    if idx[-1] != n_coarse:
        idx = np.append(idx, n_coarse)
    us = []
    scale = 1.0
    for f in (1, 2, 4):
        sol = solve(op, r, K=case.K, u0=init.u0, w0=init.w0, t_end=case.t_end, method="euler", dt=h / f)
        if sol.t.size != n_coarse * f + 1:
            raise RuntimeError(f"Euler stored {sol.t.size} points, expected {n_coarse * f + 1}")
        us.append(sol.u[idx * f])
        scale = max(scale, float(np.max(np.abs(sol.u))), float(np.max(np.abs(sol.w))))
    times = sol.t[idx * 4]
    # rounding of 4 n_coarse steps, each a few ulps of |u| and of the increment
    rounding = 16.0 * 4 * n_coarse * EPS * scale
    return times, us, rounding, h


def first_order_check(errors, error_estimate: float, times=None, worst: int | None = None, *,
                      steps: float = 4.0, details=None) -> Evaluation:
    """lhs = errors[-1] against rhs = steps^-ORDER errors[0] + 100 error_estimate.

    The observed order over the step ratio ``steps`` must be >= ORDER, up to the
    error bars: errors at rounding level (every solver agrees within its
    estimate) show no order and do not count against it.  ``errors``: the first
    and last entries are compared (errors at h and h/steps).
    Raises ``Undecided`` when the error estimate is not finite (nothing can be compared).
    """
    e_first, e_last = float(errors[0]), float(errors[-1])
    details = dict(details or {})
    if not math.isfinite(error_estimate):
        raise Undecided("the reference error estimate is not finite", **details)
    rhs = steps ** (-ORDER) * e_first + Evaluation.CERTAINTY * error_estimate
    order = math.log(e_first / e_last) / math.log(steps) if e_first > 0 and e_last > 0 else math.nan
    details["observed_order"] = order
    return Evaluation(e_last, rhs, error_estimate=error_estimate, scale=max(abs(rhs), TINY),
                      t_violation=None if worst is None or times is None else float(times[worst]), details=details)


def settled_mask(times: np.ndarray, event_times, window: float) -> np.ndarray:
    """True at the times not within (t_ev, t_ev + window] of any event.

    Right after a regime switch (a turn, a knot of the branch, a breakpoint of r)
    Euler's error is set by the phase of its grid at the switch: O(h) only once
    h << the time since the switch.  E.g. a horizon ending 0.005 after u reaches
    a knot gives the same error for every h > 0.005 when u was linear before.
    """
    keep = np.ones(times.shape, dtype=bool)
    for te in event_times:
        keep &= ~((times > te) & (times <= te + window))
    return keep


def convergence_evaluation(case: Scenario, method="reference") -> Evaluation:
    """E(h/4) against the first-order bound (reference ``method``), or Euler's own Cauchy differences.

    The reference solution is solved with ``method`` when that is a reference method (its error
    estimate enters the bound), else with ``REFERENCE`` (only its regime switches are used).
    """
    m = as_method(method)
    ref = solve_case(case, 0, m if m.name == "reference" else REFERENCE)
    times, (u1, u2, u3), rounding, h = euler_sequence(case, events=ref.events)
    keep = settled_mask(times, [ev.t for ev in ref.events], SETTLE * h)
    if not keep.any():
        raise Undecided("every comparison point lies just after a regime switch (pre-asymptotic)")
    t_k = times[keep]
    if m.name == "reference":
        u_ref, _ = ref.at(t_k)
        dev = [np.abs(u[keep] - u_ref) for u in (u1, u2, u3)]
        E = [float(np.max(d)) for d in dev]
        err_ref = float(ref.error_estimate)
        if not err_ref <= REF_ERROR_MAX * max(1.0, float(np.max(np.abs(u_ref)))):
            raise Undecided("the reference error estimate is too large to measure Euler's error against",
                            reference_error=err_ref, **{"E_h/4": E[2]})
        return first_order_check(E, err_ref + rounding, t_k, int(np.argmax(dev[2])),
                                 details={"E_h": E[0], "E_h/2": E[1], "E_h/4": E[2], "reference_error": err_ref,
                                          "euler_rounding": rounding, "h": h, "compared_points": int(keep.sum())})
    d12, d23 = np.abs(u1 - u2)[keep], np.abs(u2 - u3)[keep]
    D = [float(np.max(d12)), float(np.max(d23))]
    return first_order_check(D, rounding, t_k, int(np.argmax(d23)), steps=2.0,
                             details={"D_h": D[0], "D_h/2": D[1], "euler_rounding": rounding, "h": h,
                                      "compared_points": int(keep.sum())})
