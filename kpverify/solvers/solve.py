"""``solve``: the one front door to the solvers (like scipy's solve_ivp).

``METHODS`` maps a method name to its solver class; each class declares the options it takes,
and an option the chosen method does not use is an error (scipy only warns).
"""

from __future__ import annotations

import dataclasses

import numpy as np

from ..errors import ParameterError, ParameterTypeError
from ..validation import finite_float
from ..work import charge
from .euler import solve_euler
from .euler import work_units as euler_work_units
from .halving import MAX_STEPS, euler_halving
from .reference import ReferenceSolver
from .solution import Solution


class _Method:
    """A solver: ``options`` (name -> default) and ``run``."""

    name = ""
    options: dict = {}

    def run(self, op, r, K, u0, w0, t_end, **options) -> Solution:
        raise NotImplementedError


class Reference(_Method):
    """Event-driven, closed form on every linear piece; ``error_estimate`` "budget" or "sensitivity"."""

    name = "reference"
    options = {"error_estimate": "budget"}

    def run(self, op, r, K, u0, w0, t_end, error_estimate="budget"):
        if error_estimate not in ("budget", "sensitivity"):
            raise ParameterError("error_estimate", "'budget' or 'sensitivity'", error_estimate)
        sol = ReferenceSolver(op, r, K).run(u0, w0, t_end)  # it charges its own work
        if error_estimate == "budget":
            return sol
        factor = amplification(op, r, K, u0, w0, t_end, sol)
        return dataclasses.replace(sol, error_estimate=sol.error_estimate * factor,
                                   error_estimate_u=sol.error_estimate * factor, error_kind="sensitivity")


class Euler(_Method):
    """The paper's fixed-step forward Euler (step ``dt``, 1e-6 s by default); no error estimate."""

    name = "euler"
    options = {"dt": 1e-6, "allow_unstable": False}

    def run(self, op, r, K, u0, w0, t_end, dt=1e-6, allow_unstable=False):
        dt = finite_float("dt", dt, positive=True)
        sol = solve_euler(op, r, K, u0, w0, t_end, dt, allow_unstable=bool(allow_unstable))
        charge(*euler_work_units(op, sol.nfev))
        return sol


class EulerHalving(_Method):
    """Forward Euler at h and h/2 with the step-halving estimate (the certification's independent method)."""

    name = "euler-halving"
    options = {"max_steps": MAX_STEPS, "dt": None, "keep": "fine"}

    def run(self, op, r, K, u0, w0, t_end, max_steps=MAX_STEPS, dt=None, keep="fine"):
        if dt is not None:
            dt = finite_float("dt", dt, positive=True)
        if keep not in ("fine", "coarse"):
            raise ParameterError("keep", "'fine' or 'coarse'", keep)
        sol = euler_halving(op, r, K, u0, w0, t_end, max_steps=int(max_steps), dt=dt, keep=keep)
        charge(*euler_work_units(op, sol.nfev))
        return sol


METHODS = {cls.name: cls for cls in (Reference, Euler, EulerHalving)}


def solve(op, r, *, K: float, u0: float, w0=None, t_end: float, method: str = "reference", **options) -> Solution:
    """Solve (1/K) du/dt + H(u)(t) = r(t) on [0, t_end] with u(0) = u0 and H's initial state w0.

    ``op`` a ``HysteresisOperator``; ``r`` a ``kpverify.signals.Signal``; ``w0`` the initial state
    (a scalar for a generalized play, a vector for vector memory; None for the operator's default),
    projected onto the admissible set as the definition (rv) says (or rejected by ``strict``
    operators).  ``method``: a key of ``METHODS`` -- ``"reference"`` (options: ``error_estimate``
    ``"budget"`` or ``"sensitivity"``), ``"euler"`` (``dt``, ``allow_unstable``), ``"euler-halving"``
    (``max_steps``, ``dt``, ``keep``).  docs/solvers.md says what each estimate means.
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
    if not isinstance(method, str) or method not in METHODS:
        raise ParameterError("method", f"one of {tuple(METHODS)}", method)
    solver = METHODS[method]()
    for name in options:
        if name not in solver.options:
            raise ParameterError(name, f"an option of the method given (method {method!r} takes "
                                       f"{', '.join(solver.options) or 'no options'})", options[name])
    r.validate_until(t_end)  # a CallableSignal's declarations are checked up to the horizon
    return solver.run(op, r, K, u0, w0, t_end, **options)


def amplification(op, r, K, u0, w0, t_end, sol) -> float:
    """max(1, max_t |u_delta(t) - u(t)| / delta) for a relative perturbation delta of u0 (and of w0)."""
    delta = 1e-8 * max(1.0, abs(u0))
    state = op.initial_state(u0, w0)
    w_pert = None if w0 is None else np.asarray(state, dtype=float) + delta * 0.5
    pert = ReferenceSolver(op, r, K).run(u0 + delta, w_pert if w_pert is None or w_pert.ndim else float(w_pert), t_end)
    grid = np.union1d(sol.t, np.linspace(0.0, t_end, 501))
    u1, w1 = sol.at(grid)
    u2, w2 = pert.at(grid)
    return max(1.0, float(np.max(np.abs(u2 - u1))) / delta, float(np.max(np.abs(w2 - w1))) / delta)
