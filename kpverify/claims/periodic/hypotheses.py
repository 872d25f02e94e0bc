"""The hypotheses texts of ``statements`` as checks: ``check(case) -> list of what the case violates``.

Ranges are compared with a relative tolerance of 1e-9 (the strategies compute periods and values
in floats); admissibility within 1e-9 of the state's scale.
"""

from __future__ import annotations

import math

import numpy as np

from ...curves import PiecewiseLinear, TanhCurve, first_reach, last_below
from ...dynamics import boundary_pair
from ...errors import KpverifyError
from .strategies import (DELTA_EXP, GAINS, GAINS_SMOOTH, NS_R_RANGE, NS_U_RANGE, R_RANGE, STRICT_SLOPES, T_HI,
                         T_LO, U0_RANGE, after_a_peak)
from .statements import fmt_range

REL_TOL = 1e-9


def _tol(*xs) -> float:
    return REL_TOL * max([1.0] + [abs(x) for x in xs if math.isfinite(x)])


def _within(x: float, lo: float, hi: float) -> bool:
    t = _tol(lo, hi, x)
    return lo - t <= x <= hi + t


def _states(case):
    init = [case.initial] + ([case.second] if case.second is not None else [])
    return [(i.u0, i.w0) for i in init]


def _memory(op, u: float, w):
    """The memory as an array: w itself, or the operator's default state at u."""
    return np.atleast_1d(np.asarray(op.initial_state(u, None) if w is None else w, float))


# --- the operator ------------------------------------------------------------------------------
def generalized_play(case) -> list[str]:
    """Assumption 1: a generalized play with non-decreasing Lipschitz curves gamma_r <= gamma_l."""
    op, _ = case.build()
    if not getattr(op, "is_generalized_play", False):
        return [f"Assumption 1: H must be a generalized play, not {type(op).__name__}"]
    if not math.isfinite(float(op.lipschitz)):
        return ["Assumption 1: the curves must be Lipschitz"]
    return []


def _strictly_increasing(g) -> bool:
    if isinstance(g, TanhCurve):
        return True
    if not isinstance(g, PiecewiseLinear):
        return False
    slopes = list(np.asarray(g.slopes, float)) + [g.left_slope, g.right_slope]
    return min(slopes) >= STRICT_SLOPES[0] * (1 - REL_TOL)


def single_valued(strict: bool = False):
    """gamma_l = gamma_r (no memory), piecewise linear or tanh; strictly increasing if ``strict``."""
    def check(case) -> list[str]:
        out = generalized_play(case)
        if out:
            return out
        op, _ = case.build()
        if op.left.to_dict() != op.right.to_dict():
            return ["gamma_l = gamma_r (H without memory): the two curves differ"]
        if not isinstance(op.left, (PiecewiseLinear, TanhCurve)):
            return [f"gamma must be piecewise linear or tanh, not {type(op.left).__name__}"]
        if strict and not _strictly_increasing(op.left):
            return [f"gamma must be strictly increasing (slopes >= {STRICT_SLOPES[0]:g}) or tanh"]
        return []
    return check


def vector_memory(case) -> list[str]:
    """The numerical section's models: parallel connections of plays (vector memory)."""
    op, _ = case.build()
    if op.scalar_memory or getattr(op, "elements", None) is None:
        return [f"H must be one of the numerical section's vector-memory models, not {type(op).__name__}"]
    return []


# --- the input and the gain --------------------------------------------------------------------
def periodic_input(r_range):
    """r T-periodic (T in [T_LO, T_HI]) and bounded with values in ``r_range``."""
    def check(case) -> list[str]:
        _, r = case.build()
        T = getattr(r, "period", None)
        if T is None:
            return ["r must be T-periodic (the input has no period)"]
        out = [] if _within(T, T_LO, T_HI) else [f"period T = {T!r} outside {fmt_range(T_LO, T_HI)}"]
        lo, hi = r.bounds
        if not (math.isfinite(lo) and math.isfinite(hi)):
            out.append("r must be bounded")
        elif not (_within(lo, *r_range) and _within(hi, *r_range)):
            out.append(f"r's values [{lo!r}, {hi!r}] outside {fmt_range(*r_range)}")
        return out
    return check


def gain(case) -> list[str]:
    """K in GAINS (GAINS_SMOOTH for curves that are not piecewise linear)."""
    op, _ = case.build()
    rng = GAINS if getattr(op, "is_piecewise_linear", True) else GAINS_SMOOTH
    return [] if _within(case.K, *rng) else [f"K = {case.K!r} outside {fmt_range(*rng)}"]


def reach(case) -> list[str]:
    """The repaired boundedness hypothesis: gamma_r reaches sup r and gamma_l comes down to inf r."""
    op, r = case.build()
    left, right = boundary_pair(op)
    r_lo, r_hi = r.bounds
    if first_reach(right, r_hi - _tol(r_hi)) is None:
        return ["repaired boundedness: no u_hi with gamma_r(u_hi) >= sup r"]
    if last_below(left, r_lo + _tol(r_lo)) is None:
        return ["repaired boundedness: no u_lo with gamma_l(u_lo) <= inf r"]
    return []


# --- the initial states ------------------------------------------------------------------------
def _admissible(op, u: float, w) -> bool:
    if w is None:
        return True
    lo, hi = op.state_bounds(u)
    if op.scalar_memory:
        return _within(float(w), lo, hi)
    w = np.asarray(w, float)
    if w.shape != (len(op.elements),):
        return False
    return all(_within(float(wi), float(a), float(b)) for wi, a, b in zip(w, lo, hi))


def admissible(case) -> list[str]:
    """Every initial state admissible: w0 in [gamma_r(u0), gamma_l(u0)] (per element for vector memory)."""
    op, _ = case.build()
    names = ("initial", "second")
    return [f"{names[k]} state (u0, w0) = ({u!r}, {w!r}) is not admissible"
            for k, (u, w) in enumerate(_states(case)) if not _admissible(op, u, w)]


def u_range(lo_hi, which=(0, 1)):
    """u0 of the states ``which`` (0: initial, 1: second) in ``lo_hi``."""
    def check(case) -> list[str]:
        states = _states(case)
        return [f"{('initial', 'second')[k]} u0 = {states[k][0]!r} outside {fmt_range(*lo_hi)}"
                for k in which if k < len(states) and not _within(states[k][0], *lo_hi)]
    return check


def second_state(case) -> list[str]:
    """A second initial state (the claims of two solutions)."""
    return [] if case.second is not None else ["two initial states are required"]


def second_near_or_in(lo_hi):
    """The second state's u within 10^DELTA_EXP[1] of the first one's, or in ``lo_hi``."""
    delta = 10.0 ** DELTA_EXP[1]

    def check(case) -> list[str]:
        if case.second is None:
            return ["two initial states are required"]
        (ua, _), (ub, _) = _states(case)
        if _within(ub, *lo_hi) or abs(ub - ua) <= delta * (1 + REL_TOL):
            return []
        return [f"second u0 = {ub!r} neither in {fmt_range(*lo_hi)} nor within {delta:g} of the first"]
    return check


def first_in_or_after_a_peak(lo_hi):
    """u0 in ``lo_hi``, or the state just after a positive peak (on gamma_r at sup r)."""
    def check(case) -> list[str]:
        op, r = case.build()
        u0, w0 = case.initial.u0, case.initial.w0
        if _within(u0, *lo_hi):
            return []
        if getattr(op, "is_generalized_play", False) and w0 is not None:
            u_p, w_p = after_a_peak(op, r)
            if abs(u0 - u_p) <= _tol(u_p) and abs(float(w0) - w_p) <= _tol(w_p):
                return []
        return [f"u0 = {u0!r} neither in {fmt_range(*lo_hi)} nor the state just after a positive peak"]
    return check


def ordered(case) -> list[str]:
    """u1(0) >= u2(0) and w1(0) >= w2(0) (element-wise for vector memory)."""
    if case.second is None:
        return ["two initial states are required"]
    op, _ = case.build()
    (u1, w1), (u2, w2) = _states(case)
    s1, s2 = _memory(op, u1, w1), _memory(op, u2, w2)
    if s1.shape != s2.shape:
        return ["the memories are not ordered: they differ in shape"]
    out = [] if u1 >= u2 else [f"u1(0) = {u1!r} < u2(0) = {u2!r}"]
    if not np.all(s1 >= s2):
        out.append("the memories are not ordered: w1(0) >= w2(0) (element-wise) fails")
    return out


# --- the hypotheses of each kind of claim -------------------------------------------------------
AS_STATED = (generalized_play, periodic_input(R_RANGE), gain, admissible)
REPAIRED = AS_STATED + (reach,)
SINGLE_VALUED = (single_valued(), periodic_input(R_RANGE), gain, admissible)
STRICT = (single_valued(strict=True), periodic_input(R_RANGE), gain, admissible)
NUMERICAL = (vector_memory, periodic_input(NS_R_RANGE), reach, gain, admissible)
#: the initial states (beyond admissibility)
ONE_STATE = (u_range(U0_RANGE, (0,)),)
TWO_STATES = (u_range(U0_RANGE, (0,)), second_near_or_in(U0_RANGE))
CANDIDATES = (second_state,)
PERTURBED_CANDIDATE = (second_near_or_in(U0_RANGE),)
ORDERED = (u_range(U0_RANGE), ordered)
NS_ONE_STATE = (u_range(NS_U_RANGE, (0,)),)
NS_TWO_STATES = (u_range(NS_U_RANGE, (0,)), second_near_or_in(NS_U_RANGE))
NS_ORDERED = (u_range(NS_U_RANGE), ordered)
AFTER_A_PEAK = (first_in_or_after_a_peak(U0_RANGE),)


def violated(checks, case) -> list[str]:
    """Everything the case violates, check by check (a failed build is reported, not raised)."""
    try:
        case.build()
    except KpverifyError as exc:
        return [f"the case does not build: {exc}"]
    return [msg for check in checks for msg in check(case)]
