"""What the constant-input claims measure: the proven limit checked against the method, and the predictions.

Limits are decided by proof (``kpverify.dynamics.constant_input_limit``); the method's trajectory only
has to agree with the proof (docs/claims/constant_input.md).
"""

from __future__ import annotations

import math

import numpy as np

from ...dynamics import constant_input_limit, equilibrium_interval, exact_gap, solve_case, trajectory_consistent, u1_u2
from ..base import Undecided


def checked_solution(case, which: int, method, R: float, lim):
    """Initial state ``which`` solved by ``method``; Undecided if the trajectory contradicts the proof of ``lim``."""
    init = case.initial if which == 0 else case.second
    op, _ = case.build()
    sol = solve_case(case, which, method)
    ok, why = trajectory_consistent(op, R, init.u0, init.w0, lim, sol)
    if not ok:
        raise Undecided(f"{method} trajectory contradicts the proof: {why}")
    return sol


def proven_limit(case, method, which: int = 0):
    """(limit, solution) of initial state ``which``: decided by proof, the method's trajectory checked."""
    op, r = case.build()
    R = float(r.value)
    init = case.initial if which == 0 else case.second
    lim = constant_input_limit(op, R, init.u0, init.w0)
    if not lim.decided:
        raise Undecided(lim.proof)
    return lim, checked_solution(case, which, method, R, lim)


def predicted_limit(op, R: float, u0: float, w0) -> float | None:
    """The repaired statement's prediction: u1 (w0 > R), u2 (w0 < R), u0 (w0 = R); +-inf when the curve misses R."""
    g = exact_gap(op, op.initial_state(u0, w0), u0, R)
    u1, u2 = u1_u2(op, R)
    if g == 0:
        return float(u0)
    if g < 0:
        return u1 if u1 is not None else -math.inf
    return u2 if u2 is not None else math.inf


def state_on(op, u0: float, w0, side: str) -> bool:
    """Is every element of a vector state on its gamma_r,i (side 'right') or gamma_l,i ('left')?"""
    state = np.asarray(op.initial_state(u0, w0), dtype=float)
    lo, hi = op.state_bounds(u0)
    return bool(np.all(state == (lo if side == "right" else hi)))


def numerical_prediction(op, R: float, u0: float, w0):
    """The interval the vector-memory repair predicts for lim u (constant-input-limit-numerical.repaired)."""
    U1, U2 = u1_u2(op, R)
    UL, UR = equilibrium_interval(op, R)
    g = exact_gap(op, op.initial_state(u0, w0), u0, R)
    if g == 0:
        return float(u0), float(u0)
    if g < 0:
        if state_on(op, u0, w0, "left"):
            return U1, U1
        return U1, min(float(u0), UR)
    if state_on(op, u0, w0, "right"):
        return U2, U2
    return max(float(u0), UL), U2


def output_at_start(case, which: int = 0) -> float:
    """H(u)(0) of initial state ``which``."""
    op, _ = case.build()
    init = case.initial if which == 0 else case.second
    return float(op.output(op.initial_state(init.u0, init.w0), init.u0))
