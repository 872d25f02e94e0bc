"""The mathematics of solutions, below the claims: methods, states, runs, Poincare maps, steady states, limits.

No Hypothesis and no claim prose here; every claim, figure and sweep reads these (docs/dynamics.md).
"""

from .inputs import burst_tail_start, constant_after
from .limits import (Limit, Omega, boundary_pair, constant_input_limit, drift, drift_rate,
                     equilibrium_interval, exact_gap, highest_below, invariant_interval, limit_from, limit_from_state,
                     lowest_reaching, omega_limit, trajectory_consistent, u1_u2)
from .memo import Memo, memo_key
from .methods import CERTIFIED_REFERENCE, INDEPENDENT, REFERENCE, Method, as_method, solve_with
from .poincare import Iteration, Verified, iterate_poincare, n_periods, period_of, verify_periodic
from .runs import Run, advance, common_grid, measurement_grid, solve_case, trajectory, two_solution_runs
from .states import (as_state, jsonable_memory, jsonable_state, rounding_floor, state_at, state_distance,
                     state_error_factor, state_scale)
from .steady_state import Orbit, period_max_abs_e, steady_state

__all__ = [
    "Method", "REFERENCE", "CERTIFIED_REFERENCE", "INDEPENDENT", "as_method", "solve_with",
    "as_state", "state_distance", "state_scale", "state_error_factor", "rounding_floor", "jsonable_state",
    "jsonable_memory", "state_at",
    "Run", "advance", "solve_case", "two_solution_runs", "measurement_grid", "trajectory", "common_grid",
    "Iteration", "Verified", "iterate_poincare", "verify_periodic", "n_periods", "period_of",
    "Orbit", "steady_state", "period_max_abs_e",
    "Limit", "boundary_pair", "u1_u2", "equilibrium_interval", "lowest_reaching", "highest_below", "exact_gap", "limit_from", "constant_input_limit",
    "limit_from_state", "trajectory_consistent", "drift_rate", "drift", "invariant_interval", "Omega",
    "omega_limit",
    "Memo", "memo_key", "constant_after", "burst_tail_start",
]
