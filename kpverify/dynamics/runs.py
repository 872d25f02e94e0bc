"""Solutions of a case: one solve by a method, a run from a state, two solutions on a common grid."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .methods import solve_with
from .states import as_state, state_at, state_error_factor


def solve_case(case, which: int = 0, method="reference", *, t_end: float | None = None,
               euler_steps: int | None = None):
    """Solve a ``Scenario``'s first (``which=0``) or second initial state with ``method``."""
    from ..errors import ParameterError

    op, r = case.build()
    init = case.initial if which == 0 else case.second
    if init is None:
        raise ParameterError("which", "0 (this scenario has a single initial state)", which)
    return solve_with(method, op, r, K=case.K, u0=init.u0, w0=init.w0,
                      t_end=case.t_end if t_end is None else t_end, euler_steps=euler_steps)


def measurement_grid(sol, n: int = 4001) -> np.ndarray:
    """The solver's own points (every event) plus a uniform grid of n points."""
    return np.union1d(sol.t, np.linspace(0.0, sol.t_end, n))


def trajectory(sol, n: int = 4001):
    """(t, u, w) on ``measurement_grid``."""
    t = measurement_grid(sol, n)
    u, w = sol.at(t)
    return t, u, w


@dataclass
class Run:
    """One solve from x0 over [0, t_end]: the state at t_end, error bounds, the solution.

    ``err`` bounds the error of u, of the output w and (times ``state_error_factor``) of the
    state; ``err_u`` that of u alone (for forward Euler with steep curves much smaller).
    """

    x0: tuple
    x_end: tuple
    err: float
    sol: object
    method: object
    op: object = None
    err_u: float = math.nan

    def state_at(self, tau: float):
        """The exact state (u, s) of the computed solution at time tau (``states.state_at``)."""
        return state_at(self.op, self.sol, self.x0, tau)


def advance(op, r, K: float, x0, t_end: float, method="reference", euler_steps: int | None = None) -> Run:
    """Solve from x0 = (u0, state0) over [0, t_end] with ``method``."""
    u0, s0 = x0
    sol = solve_with(method, op, r, K=K, u0=u0, w0=s0, t_end=t_end, euler_steps=euler_steps)
    x_end = (float(sol.u[-1]), as_state(sol.final_state))
    err = float(sol.error_estimate) * state_error_factor(op)
    start = sol.initial_state if sol.initial_state is not None else op.initial_state(u0, s0)
    return Run((float(u0), as_state(start)), x_end, err, sol, method, op, float(sol.error_estimate_u))


#: uniform grid points added to the solvers' own points on a common grid
GRID_N = 101


def common_grid(sols, t_end: float, n: int = GRID_N) -> np.ndarray:
    """A uniform n-point grid on [0, t_end] plus every solver point of every solution up to t_end."""
    pts = [np.linspace(0.0, t_end, n)] + [s.t[s.t <= t_end] for s in sols]
    return np.unique(np.concatenate(pts))


def two_solution_runs(case, method, t_end: float | None = None):
    """Both solutions of a two-state case over [0, t_end] and their values on a common grid."""
    op, r = case.build()
    t_end = case.t_end if t_end is None else t_end
    ra = advance(op, r, case.K, (case.initial.u0, case.initial.w0), t_end, method)
    rb = advance(op, r, case.K, (case.second.u0, case.second.w0), t_end, method)
    t = common_grid([ra.sol, rb.sol], t_end)
    ua, wa = ra.sol.at(t)
    ub, wb = rb.sol.at(t)
    return ra, rb, t, ua, wa, ub, wb
