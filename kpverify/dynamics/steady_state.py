"""The steady state of a periodic input and its max|e| (Fig. 5 claims, ``kpverify figures``, the sweep).

The steady state is the T- (or mT-, m <= 4) periodic orbit reached from the initial state by the
reference Poincare iteration (``poincare.iterate_poincare``), re-solved by the evaluating method over
its m periods, which must return to the orbit's state within that method's error; max|e| is measured
on it with a rigorous bound between samples.  docs/dynamics.md.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .methods import REFERENCE
from .poincare import iterate_poincare, verify_periodic

#: ``max_steps`` of the independent method per period of an orbit (~2-3 s of Euler per orbit; error ~4e-4)
EULER_STEPS_PER_PERIOD = 60_000


def _segment_lambdas(sol, K: float, L: float, times: np.ndarray) -> np.ndarray:
    """K * (slope of the solver segment containing each interval [times_i, times_i+1]), clipped to [0, K L]."""
    mids = 0.5 * (times[:-1] + times[1:])
    j = np.clip(np.searchsorted(sol.t, mids, side="right") - 1, 0, sol.t.size - 2)
    du = sol.u[j + 1] - sol.u[j]
    dw = sol.w[j + 1] - sol.w[j]
    with np.errstate(divide="ignore", invalid="ignore"):
        s = np.where(np.abs(du) > 1e-12 * np.maximum(1.0, np.abs(sol.u[j])), dw / du, L)
    s = np.clip(np.nan_to_num(s, nan=L), 0.0, L)
    return K * np.minimum(L, s * (1 + 1e-9) + 1e-12)


def period_max_abs_e(sol, r, K: float, L: float, T: float, n0: int = 200, rounds: int = 40,
                     tol_rel: float = 1e-10) -> tuple[float, float, float]:
    """(M, excess, t_max): M = max of the sampled |e| over [0, T], M + excess bounds max |e| of the solution.

    Reference solutions: between consecutive grid points (every solver event is a grid point) the solution
    is on one linear piece of slope s, so e' = r' - lambda e (lambda = K s) and, with R2 = |A| omega^2
    >= |r''|, |e'| <= max(|e'(a)|, R2/lambda) and |e''| <= 2 R2 + lambda |e'(a)|; a C^2 function exceeds the
    larger end value by at most |e''| h^2/8.  Intervals whose bound beats the best sample are bisected.
    Euler solutions: the max over all steps (their linear interpolation), plus the same curvature bound with
    the largest lambda and a global |e'| bound over one step.
    """
    R2 = abs(r.amplitude) * r.omega ** 2
    R1 = abs(r.amplitude) * r.omega
    if sol.method != "reference":
        t = sol.t[sol.t <= T * (1 + 1e-12)]
        _, w = sol.at(t)
        e = np.asarray(r(t), dtype=float) - w
        i = int(np.argmax(np.abs(e)))
        M = float(abs(e[i]))
        h = float(np.max(np.diff(t))) if t.size > 1 else T
        lam = K * L
        e1 = R1 + lam * (M + 1.0)
        excess = (2 * R2 + lam * e1) * h * h / 8.0
        return M, float(excess), float(t[i])
    t = np.union1d(np.linspace(0.0, T, n0 + 1), sol.t[sol.t <= T])
    _, w = sol.at(t)
    e = np.asarray(r(t), dtype=float) - w
    for _ in range(rounds):
        lam = _segment_lambdas(sol, K, L, t)
        ea = e[:-1]
        dea = np.asarray(r.derivative(t[:-1]), dtype=float) - lam * ea
        h = np.diff(t)
        U = np.maximum(np.abs(e[:-1]), np.abs(e[1:])) + (2 * R2 + lam * np.abs(dea)) * h * h / 8.0
        M = float(np.max(np.abs(e)))
        flag = np.flatnonzero(U > M + tol_rel * max(1.0, M))
        if flag.size == 0:
            break
        if flag.size > 64:
            flag = flag[np.argsort(-U[flag])[:64]]
        mids = 0.5 * (t[flag] + t[flag + 1])
        mids = mids[(mids > t[flag]) & (mids < t[flag + 1])]
        if mids.size == 0:
            break
        _, wm = sol.at(mids)
        em = np.asarray(r(mids), dtype=float) - wm
        order = np.argsort(np.concatenate([t, mids]), kind="stable")
        t = np.concatenate([t, mids])[order]
        e = np.concatenate([e, em])[order]
    lam = _segment_lambdas(sol, K, L, t)
    dea = np.asarray(r.derivative(t[:-1]), dtype=float) - lam * e[:-1]
    h = np.diff(t)
    U = np.maximum(np.abs(e[:-1]), np.abs(e[1:])) + (2 * R2 + lam * np.abs(dea)) * h * h / 8.0
    i = int(np.argmax(np.abs(e)))
    M = float(abs(e[i]))
    return M, float(max(0.0, float(np.max(U)) - M)), float(t[i])


@dataclass
class Orbit:
    """The steady state of one Fig. 5 case: established or not, and max|e| over its period."""

    established: bool
    reason: str = ""
    periods: int | None = None
    residual: float = math.nan
    tol: float = math.nan
    M: float = math.nan
    err: float = math.nan
    t_max: float = math.nan
    x: tuple | None = None
    order: int = 1

    def to_dict(self) -> dict:
        return {"established": self.established, "reason": self.reason, "periods": self.periods, "order": self.order,
                "residual": self.residual, "tol": self.tol, "max_abs_e": self.M, "error": self.err,
                "t_max": self.t_max,
                "u": None if self.x is None else self.x[0],
                "state": None if self.x is None else np.asarray(self.x[1]).tolist()}


def steady_state(op, r, K: float, u0: float, w0, n_max: int, method=REFERENCE,
                 euler_steps_per_period: int = EULER_STEPS_PER_PERIOD) -> Orbit:
    """Steady-state orbit of the case and its max|e| (see the module docstring); undecided when not reached.

    The candidate (reference Poincare iteration from (u0, w0)) is re-solved by ``method`` over its m periods;
    it must return to itself within that method's error, and max|e| is measured over those m periods.
    """
    cand = iterate_poincare(op, r, K, (u0, w0), n_max=n_max, scale_time=True)
    if not cand.established:
        return Orbit(False, "no periodic orbit reached within the period budget (reference Poincare iteration)",
                     cand.periods, residual=cand.residual)
    x, m = cand.state, cand.order
    horizon = m * r.period
    v = verify_periodic(op, r, K, x, m, method, euler_steps=euler_steps_per_period * m)
    sol = v.run.sol
    err = float(sol.error_estimate)
    if not math.isfinite(err):
        return Orbit(False, "no error estimate", cand.periods, order=m)
    residual, tol = v.residual, v.tol
    if residual > tol:
        return Orbit(False, f"{method}: the reference's periodic state does not return to itself within the error",
                     cand.periods, residual, tol, x=x, order=m)
    M, excess, t_max = period_max_abs_e(sol, r, K, op.lipschitz, horizon)
    # |e - e_exact| <= |w - w_exact| <= err; the candidate returns to itself to within the reference residual
    # res_ref (machine precision), so its orbit is within ~res_ref of the periodic one: max|e| moves by
    # <= (1 + L) res_ref.  (The independent method's own residual is its discretisation error, already in err.)
    M_err = err + excess + (1.0 + op.lipschitz) * float(cand.residual)
    return Orbit(True, "", cand.periods, residual, tol, M, M_err, t_max, x, m)
