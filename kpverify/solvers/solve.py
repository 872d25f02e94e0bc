"""``solve``: the one front door to the solvers (like scipy's solve_ivp)."""

from __future__ import annotations

from ..errors import ParameterError, ParameterTypeError
from ..validation import finite_float
from ..work import EULER_STEP, REFERENCE_EVAL, charge
from .euler import solve_euler
from .reference import ReferenceSolver
from .solution import Solution

METHODS = ("reference", "euler")


def solve(op, r, *, K: float, u0: float, w0=None, t_end: float, method: str = "reference", dt: float = 1e-6,
          allow_unstable: bool = False, error_estimate: str = "budget") -> Solution:
    """Solve (1/K) du/dt + H(u)(t) = r(t) on [0, t_end] with u(0) = u0 and H's initial state w0.

    ``op`` a ``HysteresisOperator``; ``r`` a ``kpverify.signals.Signal``; ``w0`` the
    initial state (a scalar for a generalized play, a vector for vector memory;
    None for the operator's default), projected onto the admissible set as the
    definition (rv) says (or rejected with ``strict=True`` operators).
    ``method="reference"``: event-driven with closed forms and an error estimate;
    ``method="euler"``: the paper's fixed-step forward Euler with step ``dt``.

    ``error_estimate`` (reference method): ``"budget"`` sums the local rounding and
    event-location budgets (amplified by 1 + K L T_flat); ``"sensitivity"`` also
    solves from a perturbed initial state and multiplies the budget by the observed
    amplification max|u_delta - u| / delta -- twice the cost, honest on flows that
    expand differences (used when certifying counterexamples).
    """
    from ..operators.base import HysteresisOperator
    from ..signals import Signal

    if not isinstance(op, HysteresisOperator):
        raise ParameterTypeError("op", "a kpverify HysteresisOperator", op)
    if not isinstance(r, Signal):
        raise ParameterTypeError("r", "a kpverify.signals.Signal", r)
    K = finite_float("K", K, positive=True)
    u0 = finite_float("u0", u0)
    t_end = finite_float("t_end", t_end, positive=True)
    if method not in METHODS:
        raise ParameterError("method", f"one of {METHODS}", method)
    r.validate_until(t_end)  # a CallableSignal's declarations are checked up to the horizon
    if method == "euler":
        dt = finite_float("dt", dt, positive=True)
        sol = solve_euler(op, r, K, u0, w0, t_end, dt, allow_unstable=allow_unstable)
        charge(EULER_STEP * sol.nfev)
        return sol
    if error_estimate not in ("budget", "sensitivity"):
        raise ParameterError("error_estimate", "'budget' or 'sensitivity'", error_estimate)
    sol = ReferenceSolver(op, r, K).run(u0, w0, t_end)
    charge(REFERENCE_EVAL * sol.nfev)
    if error_estimate == "sensitivity":
        sol.error_estimate *= amplification(op, r, K, u0, w0, t_end, sol)
    return sol


def amplification(op, r, K, u0, w0, t_end, sol) -> float:
    """max(1, max_t |u_delta(t) - u(t)| / delta) for a relative perturbation delta of u0 (and of w0)."""
    import numpy as np

    delta = 1e-8 * max(1.0, abs(u0))
    state = op.initial_state(u0, w0)
    w_pert = None if w0 is None else np.asarray(state, dtype=float) + delta * 0.5
    pert = ReferenceSolver(op, r, K).run(u0 + delta, w_pert if w_pert is None or w_pert.ndim else float(w_pert), t_end)
    charge(REFERENCE_EVAL * pert.nfev)
    grid = np.union1d(sol.t, np.linspace(0.0, t_end, 501))
    u1, w1 = sol.at(grid)
    u2, w2 = pert.at(grid)
    return max(1.0, float(np.max(np.abs(u2 - u1))) / delta, float(np.max(np.abs(w2 - w1))) / delta)
