"""The upward passage of a step r = R along the ascending branch, and what a computed solution proves of it.

Fig. 3 of arXiv:2603.03891: the closed-form passage (entry times, the last linear piece), the
horizon that resolves the last piece, the fitted decay rate of ln|e| with a rigorous error bound,
and the proven final regime from the state at the end of the horizon (docs/claims/numerical_section.md).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..curves import approach_slope, crossing
from .limits import limit_from_state
from .memo import Memo

EPS = float(np.finfo(float).eps)
#: the paper's step time (Fig. 3)
T0_STEP = 0.1
#: the Fig. 3 horizon: entry into the last piece + N_TAU time constants 1/(K s) (e(t_end) ~ 0.02 e_a stays far
#: above the Euler error, so the direction of motion at t_end is known for both methods)
N_TAU = 4.0
#: the ln|e| fit uses samples with |e| >= FIT_FACTOR * error bound of e
FIT_FACTOR = 100.0
#: samples of e on the last piece for the fit
FIT_SAMPLES = 33


@dataclass
class Passage:
    """The predicted upward passage for r = R from (u0, state0): limit v*, last piece, entry time."""

    R: float
    limit: float
    slope: float  # slope of the last piece [x_last, v*]
    x_last: float  # knot where the last piece starts (-inf if none)
    t_entry: float  # time at which u reaches x_last (from t0)
    times: list = field(default_factory=list)


_PASSAGES = Memo("ascending-passage")


def ascending_passage(op, R: float, K: float, u0: float = 0.0, w0=None, t0: float = T0_STEP) -> Passage | None:
    """``_ascending_passage``, memoised (the strategy and the evaluation need the same passage)."""
    return _PASSAGES.get(_ascending_passage, op, float(R), float(K), float(u0), w0, float(t0))


def _ascending_passage(op, R: float, K: float, u0: float = 0.0, w0=None, t0: float = T0_STEP) -> Passage | None:
    """Closed-form passage along the ascending branch through the initial state (None if R is not attained).

    On a piece of slope s > 0 from x to x' the time is ln(e(x)/e(x'))/(K s); on a flat piece (s = 0)
    it is (x' - x)/(K e), e = R - phi(x) > 0 constant.
    """
    state = op.initial_state(u0, w0)
    phi = op.branch(state, u0, +1)
    ls = phi.level_set(R)
    if ls is None or not math.isfinite(ls[0]):
        return None
    v = float(ls[0])
    X, slopes = phi.segments()
    knots = [float(x) for x in X if u0 < x < v]
    pts = [float(u0)] + knots
    t = float(t0)
    times = []
    for a, b in zip(pts[:-1], pts[1:]):
        ea, eb = R - float(phi(a)), R - float(phi(b))
        if ea <= 0 or eb <= 0:
            return None
        j = int(np.searchsorted(X, 0.5 * (a + b), side="right"))
        s = float(slopes[j])
        dt = (b - a) / (K * ea) if s == 0 else math.log(ea / eb) / (K * s)
        t += dt
        times.append(dt)
    s_last = approach_slope(phi, v, +1)
    # the last linear piece: merge collinear pieces below v (the branch carries knots of both curves)
    i = len(knots)
    while i > 0:
        a = pts[i - 1]
        jj = int(np.searchsorted(X, 0.5 * (a + pts[i]), side="right"))
        if abs(float(slopes[jj]) - s_last) > 1e-12 * max(1.0, abs(s_last)):
            break
        i -= 1
    x_last = pts[i] if i > 0 else -math.inf
    t_entry = float(t0) + sum(times[:i])
    return Passage(R, v, s_last, x_last, t_entry, times)


def fig3_horizon(p: Passage, K: float, K_passage: float | None = None, t0: float = T0_STEP) -> float:
    """Entry into the last piece + N_TAU time constants 1/(K s).

    ``K_passage``: the gain ``p`` was computed for (default K); every passage time scales as 1/K.
    """
    t_entry = p.t_entry if K_passage is None else t0 + (p.t_entry - t0) * (K_passage / K)
    if not p.slope > 0:
        return t_entry + 1.0
    return float(t_entry + N_TAU / (K * p.slope))


def fit_log_rate(t: np.ndarray, e: np.ndarray, err_e: float):
    """Least-squares rate of ln|e| against t and a rigorous bound of its error.

    Samples with |e| >= FIT_FACTOR * err_e only.  With ln|e| perturbed by at most delta_i <= err_e/|e_i|
    (1 + small), the slope moves by at most sum |t_i - tbar| delta_i / sum (t_i - tbar)^2.
    Returns (rate, error bound, number of samples) or None when fewer than 10 samples qualify.
    """
    ae = np.abs(e)
    m = ae >= max(FIT_FACTOR * err_e, 1e-280)
    if int(m.sum()) < 10:
        return None
    tt, ly = t[m], np.log(ae[m])
    tb = tt.mean()
    d = tt - tb
    den = float(np.sum(d * d))
    if den <= 0:
        return None
    slope = float(np.sum(d * (ly - ly.mean())) / den)
    delta = 1.01 * err_e / ae[m] + 8 * EPS * np.maximum(1.0, np.abs(ly))
    bound = float(np.sum(np.abs(d) * delta) / den)
    return -slope, bound, int(m.sum())


def upward_limit_enclosure(op, R: float, u: float, state, err: float):
    """(kind, lo, hi, phi, reason): the proven limit of u for r = R from a computed state, moving up.

    The true state differs from the computed one by at most L_i err in element i (inequality (qw)), so its
    ascending branch lies within dw = sum_i weight_i (L_i err + pad) of phi, the branch through the computed
    state (each element's clamp is 1-Lipschitz in its state).  If R - w >= 10 dw the true motion is upward,
    and its crossing with R lies in [min{phi >= R - dw}, min{phi >= R + dw}] (one branch, two level sets).
    Returns kind None when this shortcut does not apply (downward motion, or R + dw beyond sup phi), for
    the caller to fall back on ``limits.limit_from_state``.
    """
    elems = getattr(op, "elements", None)
    if elems is None:
        return None, math.nan, math.nan, None, "not a vector-memory model"
    w = float(op.output(state, u))
    pad = 64 * EPS * max(1.0, abs(w), abs(R))
    lip = np.asarray([e.lipschitz for e in elems], dtype=float)
    dw = float(np.asarray(op.weights) @ (lip * err + pad))
    if not R - w > 10.0 * dw:
        return None, math.nan, math.nan, None, "not an upward motion beyond the error"
    phi = op.branch(state, u, +1)
    lo_set, hi_set = phi.level_set(R - dw), phi.level_set(R + dw)
    if lo_set is None or hi_set is None or not (math.isfinite(lo_set[0]) and math.isfinite(hi_set[0])):
        return None, math.nan, math.nan, phi, "R + error beyond the branch's range"
    return "point", float(max(u, lo_set[0])), float(max(u, hi_set[0])), phi, ""


def final_regime(op, r, K: float, sol, R: float, x_last: float) -> dict:
    """What the computed solution proves about t -> inf for r = R after the step (docs/claims/numerical_section.md).

    ``x_last``: the knot where the predicted last piece starts (``Passage.x_last``, from the branch through
    the initial state).  The fit of ln|e| uses the computed solution where u >= x_last, so a trajectory that
    does not follow the prediction shows up as a wrong rate.
    """
    err = float(sol.error_estimate)
    u_T = float(sol.u[-1])
    state_T = np.asarray(sol.final_state, dtype=float)
    kind, lo, hi, phi, why = upward_limit_enclosure(op, R, u_T, state_T, err)
    how = "upward enclosure on the branch through the computed state"
    if kind is None:
        kind, lo, hi, why = limit_from_state(op, R, u_T, state_T, err)
        phi, how = None, "dynamics.limit_from_state"
    out = {"K": K, "t_end": float(sol.t_end), "u_end": u_T, "error_estimate": err, "limit_kind": kind,
           "limit_lo": lo, "limit_hi": hi, "undecided_reason": why, "x_last": x_last, "limit_proof": how}
    if kind != "point":
        return out
    w_T = float(op.output(state_T, u_T))
    d = 1 if R > w_T else -1
    if phi is None:
        phi = op.branch(state_T, u_T, d)
    v, _ = crossing(phi, u_T, d, R)
    s = approach_slope(phi, v, d) if isinstance(v, float) else None
    out.update({"direction": d, "v_star": v, "slope": s, "rate": K * s if s is not None else math.nan})
    # the computed e(t) on the last piece: from the first computed point with u >= x_last (after the step)
    idx = np.flatnonzero((sol.u >= x_last) & (sol.t >= r.t0))
    if idx.size == 0 or d < 0:
        out["fit"] = None
        return out
    i0 = int(idx[0])
    t_a = float(sol.t[i0])
    tt = np.linspace(t_a, float(sol.t_end), FIT_SAMPLES)
    _, w = sol.at(tt)
    e = np.asarray(r(tt), dtype=float) - w
    err_e = err * (1.0 + op.lipschitz) + 64 * EPS * max(1.0, abs(R))
    fit = fit_log_rate(tt, e, err_e)
    out["t_last_piece"] = t_a
    out["fit"] = None if fit is None else {"rate": fit[0], "bound": fit[1], "samples": fit[2]}
    return out
