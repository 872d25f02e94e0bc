"""Limits for t -> infinity that can be proven: constant-input limits, omega-limit sets, drifts, invariant intervals.

With r = R the equation is autonomous, u' = K (R - w), and along any monotone motion of u the output
is the branch phi through the current memory state, so the limit of u is the first crossing of phi
with R in the direction of sign(R - w), or a drift when there is none (the paper's constant-input
theorem; docs/dynamics.md).  ``omega_limit`` applies this from the state at which a convergent input
becomes constant or monotone (the convergent-input theorem; docs/claims/convergent_input.md).
A drift bound or an invariant interval decides boundedness.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from fractions import Fraction

import numpy as np

from ..curves import PiecewiseLinear, crossing, first_reach, last_below, level_set
from ..errors import ParameterTypeError
from ..signals import SaturatingBurst
from .inputs import burst_tail_start, constant_after
from .methods import REFERENCE
from .runs import solve_case

EPS = float(np.finfo(float).eps)


def boundary_pair(op):
    """(gamma_l, gamma_r) of a generalized play, or the summed (Gamma_l, Gamma_r) of vector memory."""
    if getattr(op, "is_generalized_play", False):
        return op.left, op.right
    if hasattr(op, "boundary_curves"):
        return op.boundary_curves()
    raise ParameterTypeError("op", "a generalized play or a parallel connection (an operator with boundary curves)", op)


def u1_u2(op, R: float):
    """(u1, u2): u1 = max{u : gamma_l(u) = R}, u2 = min{u : gamma_r(u) = R}; None where it does not exist."""
    left, right = boundary_pair(op)
    ll = level_set(left, R)
    lr = level_set(right, R)
    u1 = ll[1] if ll is not None and math.isfinite(ll[1]) else None
    u2 = lr[0] if lr is not None and math.isfinite(lr[0]) else None
    return u1, u2


def equilibrium_interval(op, R: float):
    """(u_L, u_R) = (inf{u : gamma_l(u) >= R}, sup{u : gamma_r(u) <= R}) (ends may be +-inf).

    {u : gamma_r(u) <= R <= gamma_l(u)}, the set of u at which (u, R) is an admissible
    state -- the rest points of r = R.  None when R is outside one curve's range.
    """
    left, right = boundary_pair(op)
    lo, hi = lowest_reaching(left, R), highest_below(right, R)
    if lo == math.inf or hi == -math.inf:
        return None
    return lo, hi


def lowest_reaching(left, R: float):
    """inf{u : gamma_l(u) >= R}: -inf when every u reaches R (R at or below an unattained inf), +inf when none does."""
    ls = level_set(left, R)
    if ls is not None:
        return ls[0]
    return -math.inf if R <= left.range.inf else math.inf


def highest_below(right, R: float):
    """sup{u : gamma_r(u) <= R}: +inf when every u is below (R at or above an unattained sup), -inf when none is."""
    ls = level_set(right, R)
    if ls is not None:
        return ls[1]
    return math.inf if R >= right.range.sup else -math.inf


@dataclass
class Limit:
    """The proven limit of u(t) for a constant input: kind rest | point | diverge | undecided."""

    kind: str
    value: float = math.nan
    direction: int = 0
    slope: float = math.nan
    proof: str = ""

    @property
    def decided(self) -> bool:
        return self.kind != "undecided"

    @property
    def finite(self) -> bool:
        return self.kind in ("rest", "point")


def exact_gap(op, state, u: float, R: float) -> Fraction:
    """R - H(u)(0) in exact rational arithmetic on the float data (the sum of a vector state rounds)."""
    if op.scalar_memory:
        return Fraction(R) - Fraction(float(op.output(state, u)))
    out = Fraction(float(op.offset)) + Fraction(float(op.linear_slope)) * Fraction(float(u))
    for a, b in zip(np.asarray(op.weights, float), np.asarray(state, float)):
        out += Fraction(float(a)) * Fraction(float(b))
    return Fraction(R) - out


def limit_from(op, R: float, u: float, state) -> Limit:
    """The proven limit of u for r = R from the state ``state`` at input u: rest, crossing or drift."""
    g = exact_gap(op, state, u, R)
    if g == 0:
        return Limit("rest", float(u), 0, 0.0,
                     "e = R - w = 0 exactly and r is constant: u = const is the (unique) solution")
    if not op.scalar_memory and abs(float(g)) <= 1e3 * EPS * max(1.0, abs(R)):
        # the branch is evaluated in floats: its crossing with R is not resolved this close to rest
        return Limit("undecided", proof="e(0) = R - H(u)(0) is nonzero but at rounding level (vector memory)")
    d = 1 if g > 0 else -1
    phi = op.branch(state, u, d)
    v, slope = crossing(phi, u, d, R)
    if v is None:
        return Limit("undecided", proof="no bracket for the crossing of the branch with R")
    if v == "diverge":
        side = "sup" if d > 0 else "inf"
        return Limit("diverge", d * math.inf, d,
                     proof=f"R is beyond the {side} of the branch (or equals it unattained): u is monotone "
                           "and has no point to converge to")
    if d * (v - u) < 0:  # cannot happen for an admissible state; guard against rounding
        v = float(u)
    how = (f"closed form on the last piece, u' = K*{slope:.6g}*(u* - u)" if isinstance(phi, PiecewiseLinear)
           else "monotone and bounded by the first zero of R - phi")
    return Limit("point", float(v), d, slope,
                 f"u moves {'up' if d > 0 else 'down'} along the branch until it equals R at u* ({how})")


def constant_input_limit(op, R: float, u0: float, w0) -> Limit:
    """The proven limit of u(t) for r = R from the initial state (u0, w0) (see the module docstring)."""
    state = op.initial_state(float(u0), w0)
    return limit_from(op, float(R), float(u0), state)


def _element_lipschitz(op):
    elems = getattr(op, "elements", None)
    if elems is None:
        return None
    return np.asarray([e.lipschitz for e in elems], dtype=float)


def limit_from_state(op, R: float, u: float, state, err: float):
    """Enclosure (kind, lo, hi, reason) of the limit for r = R from a computed state with error ``err``.

    The true state differs from the computed one by at most err in w (scalar memory)
    or L_i err in element i (vector memory, by (qw) for each element); the crossing of
    the branch with R is monotone in the state, so the extreme perturbed states
    enclose it.  Undecided when e = R - w is within the error of 0 (the direction of
    motion is then not known) or the perturbed states disagree on the kind of limit.
    """
    err = max(float(err), 0.0) if math.isfinite(err) else math.inf
    if not math.isfinite(err):
        return "undecided", math.nan, math.nan, "no error estimate"
    w = float(op.output(state, u))
    pad = 64 * EPS * max(1.0, abs(w), abs(R))
    lip = _element_lipschitz(op)
    if lip is None:
        eps = err + pad
        states = [float(state) - eps, float(state) + eps]
        dw = eps
    else:
        eps_i = lip * err + pad
        states = [np.asarray(state, float) - eps_i, np.asarray(state, float) + eps_i]
        dw = float(np.asarray(op.weights) @ eps_i)
    if abs(R - w) <= 10.0 * dw:
        return "undecided", math.nan, math.nan, "e = r - H(u) is within the error estimate of 0 (direction unknown)"
    d = 1 if R > w else -1
    results = []
    for s in states:
        st_ = op.advance(op.initial_state(u, s), u, u)
        lim = limit_from(op, R, u, st_)
        if lim.kind == "undecided" or lim.direction != d:
            return "undecided", math.nan, math.nan, "perturbed states lead to different regimes"
        results.append(lim)
    kinds = {r.kind for r in results}
    if kinds == {"diverge"}:
        return "diverge", d * math.inf, d * math.inf, ""
    if "diverge" in kinds:
        return "undecided", math.nan, math.nan, "within the error some states diverge, others converge"
    vals = [r.value for r in results]
    lo, hi = min(vals), max(vals)
    if abs(lo - u) <= err or abs(hi - u) <= err:
        lo, hi = min(lo, u - err), max(hi, u + err)
    return "point", lo, hi, ""


def trajectory_consistent(op, R: float, u0: float, w0, lim: Limit, sol) -> tuple[bool, str]:
    """Does the computed trajectory move as the proof says (monotone toward the limit, on the branch)?"""
    err = float(sol.error_estimate)
    if not math.isfinite(err):
        return False, "no error estimate"
    u_T, w_T = float(sol.u[-1]), float(sol.w[-1])
    scale = max(1.0, abs(u0), abs(u_T), abs(R))
    tol = 100.0 * err + 1e-9 * scale
    L = op.lipschitz
    if lim.kind == "rest":
        ok = abs(u_T - u0) <= tol and abs(w_T - R) <= tol * (1 + L)
        return ok, "" if ok else f"rest predicted but u moved to {u_T!r}"
    d = lim.direction
    state0 = op.initial_state(u0, w0)
    w_0 = float(op.output(state0, u0))
    if d * (u_T - u0) < -tol:
        return False, f"u moved against the proven direction ({u_T!r} from {u0!r})"
    if d * (w_T - R) > tol * (1 + L):
        return False, f"w crossed R ({w_T!r})"
    if d * (w_T - w_0) < -tol * (1 + L):
        return False, f"w moved against the proven direction ({w_T!r} from {w_0!r})"
    if lim.kind == "point" and d * (u_T - lim.value) > tol:
        return False, f"u passed the proven limit ({u_T!r} vs {lim.value!r})"
    phi = op.branch(state0, u0, d)
    if abs(float(phi(u_T)) - w_T) > tol * (1 + L):
        return False, f"w_T = {w_T!r} is not on the predicted branch ({float(phi(u_T))!r})"
    return True, ""


def drift_rate(op, r) -> float:
    """A proven drift delta of u in a fixed direction (sign: up or down), or 0 (``drift``)."""
    return drift(op, r)[0]


def drift(op, r) -> tuple[float, bool]:
    """(delta, over_periods): |u'|/K >= |delta| at every t (from the ranges of r and H), or, when
    ``over_periods``, only on average over every period of a periodic r (from its mean: u(t + T) - u(t) =
    K int (r - w)); delta = 0: no proven drift.  Either way u is unbounded (docs/dynamics.md)."""
    r_lo, r_hi = r.bounds
    w_lo, w_hi = op.output_range
    up = r_lo - w_hi
    down = w_lo - r_hi
    pointwise = max(up, down, 0.0)
    if r.period is not None:
        mean = r.integral(0.0, r.period) / r.period
        up = max(up, mean - w_hi)
        down = max(down, w_lo - mean)
    size = max(up, down, 0.0)
    return size * (1 if up >= down else -1), size > pointwise


def invariant_interval(op, r, u0: float):
    """[min(u0, u_lo), max(u0, u_hi)] when both exist, else None."""
    r_lo, r_hi = r.bounds
    u_hi = first_reach(op.right, r_hi)
    u_lo = last_below(op.left, r_lo)
    if u_hi is None or u_lo is None:
        return None
    return min(u0, u_lo), max(u0, u_hi)


@dataclass
class Omega:
    """omega(u): kind point (enclosure [lo, hi] of its single point u*) | empty | undecided."""

    kind: str
    lo: float = math.nan
    hi: float = math.nan
    error: float = 0.0
    reason: str = ""
    how: str = ""

    @property
    def mid(self) -> float:
        return 0.5 * (self.lo + self.hi)

    @property
    def half_width(self) -> float:
        return 0.5 * (self.hi - self.lo)


def _integral_range(r, R: float, K: float, u0: float, tb: float) -> tuple[float, float, float]:
    """(min, max, end value) of U(t) = u0 + K int_0^t (r - R) ds over [0, tb], r piecewise linear there: U is
    piecewise quadratic, its extremes at r's breakpoints or where r - R changes sign between them."""
    knots = sorted({0.0, float(tb), *(float(x) for x in r.breakpoints(0.0, tb) if 0.0 < x < tb)})
    ts = list(knots)
    for a, b in zip(knots, knots[1:]):
        # r's one-sided values inside the piece (r may jump at a knot: a step, or a sum with one)
        ga = float(r(math.nextafter(a, b))) - R
        gb = float(r(math.nextafter(b, a))) - R
        if ga * gb < 0.0:
            ts.append(a + ga / (ga - gb) * (b - a))
    values = [u0 + K * (float(r.integral(0.0, t)) - R * t) for t in sorted(ts)]
    return min(values), max(values), u0 + K * (float(r.integral(0.0, tb)) - R * tb)


def rest_level_omega(op, r, R: float, case, tb: float, sol) -> Omega | None:
    """omega(u) = {U(tb)} by the rest-level argument, or None where it does not apply (docs/dynamics.md).

    A generalized play started at w0 = R (after the projection (rv)) keeps w = R while gamma_r(u) <= R <=
    gamma_l(u), i.e. while u is in [u_L, u_R]; then u' = K (r - R) and u = U(t) = u0 + K int_0^t (r - R).  If U
    stays strictly inside [u_L, u_R] up to tb, after which r = R, that is the solution (uniqueness), and u rests at
    U(tb).  The computed solution must agree (w = R and u(t_end) = U(tb) within its error estimate)."""
    from ..operators import GeneralizedPlay

    if not isinstance(op, GeneralizedPlay) or tb <= 0.0:
        return None
    u0 = float(case.initial.u0)
    state0 = op.initial_state(u0, case.initial.w0)
    if float(op.output(state0, u0)) != R:
        return None
    ends = equilibrium_interval(op, R)
    if ends is None:
        return None
    lo_u, hi_u, u_end = _integral_range(r, R, float(case.K), u0, tb)
    scale = max(1.0, abs(lo_u), abs(hi_u), abs(u0))
    margin = 1e-9 * scale
    if not (lo_u - ends[0] > margin and ends[1] - hi_u > margin):
        return None
    err = float(sol.error_estimate)
    tol = 100.0 * err + 1e-9 * scale
    if not (np.all(np.abs(np.asarray(sol.w, float) - R) <= tol) and abs(float(sol.u[-1]) - u_end) <= tol):
        return Omega("undecided", reason="the computed solution leaves the rest level w = R_inf that the "
                                         "rest-level argument proves")
    return Omega("point", u_end, u_end, 1e-12 * scale,
                 how="rest level: w = R_inf throughout, u = u0 + K int (r - R_inf) stays in [u_L, u_R]")


def omega_limit(case, method=REFERENCE) -> Omega:
    """The proven omega-limit set of u for a convergent-input case, solving by ``method``.

    Inputs constant after t_b: the constant-input limit from the state at t_end >= t_b; the
    Fig. 4 family: the ascending crossing of R_inf after a proven monotone tail with e(T) > 0.
    """
    op, r = case.build()
    R = r.limit
    if R is None:
        return Omega("undecided", reason="r has no established limit")
    R = float(R)
    tb = constant_after(r)
    if tb == 0.0:
        lim = constant_input_limit(op, R, case.initial.u0, case.initial.w0)
        if not lim.decided:
            return Omega("undecided", reason=lim.proof)
        sol = solve_case(case, 0, method)
        ok, why = trajectory_consistent(op, R, case.initial.u0, case.initial.w0, lim, sol)
        if not ok:
            return Omega("undecided", reason=f"{method} trajectory contradicts the proof: {why}")
        err = float(sol.error_estimate)
        if lim.kind == "diverge":
            return Omega("empty", error=err, how="constant input: proven drift")
        return Omega("point", lim.value, lim.value, err, how=f"constant input: {lim.kind}")
    if tb is not None:
        if case.t_end < tb:
            return Omega("undecided", reason="horizon ends before r becomes constant")
        sol = solve_case(case, 0, method)
        err = float(sol.error_estimate)
        rest = rest_level_omega(op, r, R, case, tb, sol)
        if rest is not None:
            return rest
        kind, lo, hi, why = limit_from_state(op, R, float(sol.u[-1]), sol.final_state, err)
        if kind == "undecided":
            return Omega("undecided", reason=why)
        if kind == "diverge":
            return Omega("empty", error=err, how="constant after t_b: proven drift")
        return Omega("point", lo, hi, err, how="constant after t_b: limit from the state at t_end")
    if isinstance(r, SaturatingBurst):
        tt = burst_tail_start(r)
        if tt is None or case.t_end < tt:
            return Omega("undecided", reason="no proven monotone tail of the Fig. 4 input within the horizon")
        sol = solve_case(case, 0, method)
        err = float(sol.error_estimate)
        u_T, w_T = float(sol.u[-1]), float(sol.w[-1])
        e_T = float(r(case.t_end)) - w_T
        if not e_T > 10.0 * err * (1.0 + op.lipschitz) + 1e-12:
            return Omega("undecided", reason="e(T) <= 0 at the end of the horizon (descending: no proof)")
        kind, lo, hi, why = limit_from_state(op, R, u_T, sol.final_state, err)
        if kind == "undecided":
            return Omega("undecided", reason=why)
        if kind == "diverge":
            return Omega("empty", error=err, how="Fig. 4 tail: ascending without bound")
        return Omega("point", lo, hi, err, how="Fig. 4 tail: u non-decreasing to the ascending crossing of R_inf")
    return Omega("undecided", reason="r never becomes constant and is not of the Fig. 4 family")
