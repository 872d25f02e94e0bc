"""The state x = (u, s) of the Cauchy problem (s = w for scalar memory, the element outputs else).

Distances, scales, the error factor of a state and its JSON form, once for every claim.
"""

from __future__ import annotations

import numpy as np

EPS = float(np.finfo(float).eps)


def as_state(s):
    """A memory state as a float (scalar memory) or a float array (vector memory)."""
    a = np.asarray(s, dtype=float)
    return float(a) if a.ndim == 0 else a.copy()


def state_distance(xa, xb) -> float:
    """max(|u_a - u_b|, max_i |s_a,i - s_b,i|) for states x = (u, s)."""
    (ua, sa), (ub, sb) = xa, xb
    return float(max(abs(ua - ub), float(np.max(np.abs(np.atleast_1d(sa) - np.atleast_1d(sb))))))


def state_scale(x) -> float:
    """max(1, |u|, max_i |s_i|)."""
    u, s = x
    return float(max(1.0, abs(u), float(np.max(np.abs(np.atleast_1d(s))))))


def rounding_floor(x, n_ops: float = 64.0) -> float:
    """``n_ops`` ulps of the state's scale: the resolution of a state comparison."""
    return n_ops * EPS * state_scale(x)


def state_error_factor(op) -> float:
    """Bound of |state error| / |u, output error|: 1 without elements, else max(1, max_i Lip(element_i)).

    By (qw) each element's output error is at most max(initial error, L_i sup|u error|).
    """
    elems = getattr(op, "elements", None)
    if elems is None:
        return 1.0
    return float(max(1.0, max(e.lipschitz for e in elems)))


def jsonable_state(x):
    """[u, s] with s a float or a list: the JSON form of a state (counterexample details, reports)."""
    u, s = x
    return [float(u), float(s) if np.ndim(s) == 0 else np.asarray(s, float).tolist()]


def jsonable_memory(w0):
    """A memory state (or None) as JSON: a float, a list, or null."""
    if w0 is None:
        return None
    a = np.asarray(w0, dtype=float)
    return float(a) if a.ndim == 0 else a.tolist()


def state_at(op, sol, x0, tau: float):
    """The state (u(tau), s(tau)) of a computed solution started at x0.

    u is monotone between the solver's recorded points (every reversal is an event of the
    reference solver; Euler stores every step and is linear in between), and the operator's
    state after a monotone move depends only on its end points, so applying the operator to the
    recorded values up to tau (and u(tau)) gives the state exactly.
    """
    tau = float(tau)
    if tau >= sol.t[-1]:
        return float(sol.u[-1]), as_state(sol.final_state)
    if op.scalar_memory:
        u, w = sol.at([tau])
        return float(u[0]), float(w[0])
    k = int(np.searchsorted(sol.t, tau, side="right"))
    u_tau = float(sol.at([tau])[0][0])
    samples = np.concatenate([sol.u[:k], [u_tau]])
    _, s = op.apply(samples, x0[1], return_state=True)
    return u_tau, as_state(s)
