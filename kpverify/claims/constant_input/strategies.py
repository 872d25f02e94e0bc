"""Cases of the constant-input claims (arXiv:2603.03891, "Theorem 3.4"): plays, levels R, perturbed states.

The constants below are the ranges the claims' hypotheses quote (``statements`` builds its texts from them).
"""

from __future__ import annotations

import math

from hypothesis import strategies as st

from ... import strategies as S
from ...coverage import cover
from ...curves import PiecewiseLinear, curve_levels, level_set
from ...dynamics import boundary_pair, constant_input_limit
from ...operators import GeneralizedPlay, MSMAModel
from ...scenario import Scenario
from ...signals import Constant

#: the horizon (the limit is decided by proof; ``horizon`` shortens it for smooth curves)
T_END = 2.0
#: free levels R are drawn in [R_MIN, R_TOP]
R_MIN = 1e-3
R_TOP = 4.0
#: gains K are drawn in [K_MIN, K_MAX]
K_MIN = 0.1
K_MAX = 100.0
#: the stability claim's delta, relative to max(1, |w0|)
PERTURBATION = 1e-6
#: the repaired stability claim perturbs w0 by up to this fraction of |w0 - R| ...
GAP_FRACTION = 0.5
#: ... or shifts u0 by up to this much
U0_SHIFT = 1.0


@st.composite
def levels(draw, op, u0: float, state, lo: float = R_MIN, hi: float = R_TOP, rest: bool = True):
    """A constant level R > 0: free, the initial output (rest), a flat level, a knot value, a curve value at u0."""
    left, right = boundary_pair(op)
    w = float(op.output(op.initial_state(u0, state), u0))
    flats_l, knots_l = curve_levels(left)
    flats_r, knots_r = curve_levels(right)
    options = {
        "rest": [w],
        "flat": flats_l + flats_r,
        "knot": knots_l + knots_r,
        "curve-at-u0": [float(left(u0)), float(right(u0))],
    }
    kinds = ["free", "free", "rest", "rest", "flat", "knot", "curve-at-u0"]
    kind = draw(st.sampled_from(kinds if rest else [k for k in kinds if k != "rest"]))
    cands = [v for v in options.get(kind, []) if v > 0 and math.isfinite(v)]
    if kind == "free" or not cands:
        cover("R:free")
        return draw(S.floats_in(lo, hi))
    cover(f"R:{kind}")
    return draw(st.sampled_from(cands))


#: the segment slopes of ``strategies.slopes`` without the flat ones (built once: see ``strategies.floats_in``)
_RISING = S.slopes().filter(lambda v: v > 0)


@st.composite
def plateau_plays(draw):
    """Generalized plays whose curves share an interior flat segment at a level c > 0.

    gamma_l rises to c at a, stays at c on [a, b], rises again; gamma_r is gamma_l
    (single-valued H) or gamma_l shifted right by s >= 0 (a play-like loop).  The level
    sets of c are intervals: u1 = b, u2 = a + s, and u1 > u2 when s < b - a.
    """
    c = draw(S.floats_in(0.1, 2.5))
    a = draw(S.floats_in(-3.0, 2.0))
    length = draw(S.floats_in(0.05, 3.0))
    d1, d2 = draw(S.floats_in(0.1, 2.0)), draw(S.floats_in(0.1, 2.0))
    s1, s2 = draw(_RISING), draw(_RISING)
    s1 = min(s1, c / d1)  # keep the curve >= 0 on its knots
    ext = draw(S.sampled(("constant", "linear")))
    x = [a - d1, a, a + length, a + length + d2]
    y = [c - s1 * d1, c, c, c + s2 * d2]
    left = PiecewiseLinear(x, y, extrapolation=ext)
    shift = draw(S.sampled((0.0, 0.0)) | S.floats_in(0.0, 2.0 * length))
    right = left if shift == 0.0 else PiecewiseLinear([v + shift for v in x], y, extrapolation=ext)
    cover("play:plateau-" + ("single-valued" if shift == 0.0 else "shifted"))
    return GeneralizedPlay(left, right)


@st.composite
def scalar_plays(draw):
    """Generalized plays of Assumption 1: piecewise-linear (bounded or not, flat segments, shared plateaus) and tanh.

    Kinds by weight: 2/8 general, 2/8 with values in [0, c], 1/8 touching curves, 2/8 plateaus,
    1/8 tanh (tanh plays are the costliest to draw and to solve).
    """
    kind = draw(st.integers(0, 7))
    if kind <= 1:
        return draw(S.generalized_plays())
    if kind <= 3:
        return draw(S.generalized_plays(lower=0.0, upper=draw(S.floats_in(0.2, 3.0))))
    if kind == 4:
        return draw(S.generalized_plays(touching=True))
    if kind <= 6:
        return draw(plateau_plays())
    lo = draw(S.floats_in(-1.0, 0.5))
    return draw(S.smooth_plays(lo, lo + draw(S.floats_in(0.5, 3.0))))


@st.composite
def constant_input_cases(draw, *, numerical: bool = False, t_end: float = T_END, rest: bool = True):
    """Scenarios r = R > 0 with an operator, K, an admissible initial state and a level R of every kind."""
    if numerical:
        op = draw(S.numerical_section_operators())
        u0 = draw(S.floats_in(-1.0, 12.0) if isinstance(op, MSMAModel) else S.floats_in(-4.0, 4.0))
        w0 = draw(S.vector_states(op, u0))
    else:
        op = draw(scalar_plays())
        u0 = draw(S.floats_in(-6.0, 6.0))
        w0 = draw(S.admissible_states(op, u0))
    R = draw(levels(op, u0, w0, rest=rest))
    K = draw(S.gains(K_MIN, K_MAX))
    t_end = horizon(op, K, [constant_input_limit(op, R, u0, w0)], t_end)
    return Scenario.make(op, Constant(R), K=K, u0=u0, w0=w0, t_end=t_end)


def horizon(op, K: float, limits, t_max: float = T_END) -> float:
    """t_max, shortened to 5 time constants 1/(K s) of the final approach for non-piecewise-linear curves.

    The limit is decided by proof, so the trajectory is needed only to check that it moves as
    the proof says; stopping before e = R - w sinks into rounding keeps the reference solver's
    smooth-branch integrator out of its slow regime (sign changes of a rounding-level e).
    """
    if getattr(op, "is_piecewise_linear", True):
        return t_max
    t = t_max
    for lim in limits:
        if lim.kind == "point" and math.isfinite(lim.slope) and lim.slope > 0:
            t = min(t, 5.0 / (K * lim.slope))
    return float(max(t, 1e-3))


def perturbed_state(op, u0: float, w0, sigma: int, delta: float):
    """An admissible state (u0', w0') near (u0, w0) with w0' = w0 + sigma*delta, or None.

    If w0 + sigma*delta is not admissible at u0, u0 is moved by the smallest eta with
    gamma_l(u0 + eta) >= w0 + delta (sigma = +1) or gamma_r(u0 - eta) <= w0 - delta
    (sigma = -1); None if that needs eta > 1000 delta (a flat curve: no nearby state).
    """
    lo, hi = op.admissible_interval(u0)
    w = float(op.output(op.initial_state(u0, w0), u0))
    target = w + sigma * delta
    if lo <= target <= hi:
        return float(u0), float(target)
    curve = op.left if sigma > 0 else op.right
    ls = level_set(curve, target)
    if ls is None:
        return None
    u_new = ls[0] if sigma > 0 else ls[1]
    if not math.isfinite(u_new) or abs(u_new - u0) > 1000.0 * delta:
        return None
    lo2, hi2 = op.admissible_interval(u_new)
    if not (lo2 <= target <= hi2):
        return None
    return float(u_new), float(target)


@st.composite
def stability_cases(draw, *, near_rest_only: bool = False, t_end: float = T_END):
    """A constant-input case with a second, perturbed initial state (w moved by +-delta), or None."""
    base = draw(constant_input_cases(t_end=t_end, rest=not near_rest_only))
    op, r = base.build()
    R = float(r.value)
    u0, w0 = base.initial.u0, base.initial.w0
    w = float(op.output(op.initial_state(u0, w0), u0))
    if near_rest_only and w == R:
        return None
    sigma = draw(S.sampled((1, -1)))
    if near_rest_only:
        gap = abs(w - R)
        delta = draw(S.floats_in(1e-9, GAP_FRACTION)) * gap
        if draw(st.booleans()):
            # a state farther away: u0 shifted, w projected, same side of R
            u_new = u0 + draw(S.floats_in(-U0_SHIFT, U0_SHIFT))
            lo, hi = op.admissible_interval(u_new)
            w_new = min(max(w + sigma * delta, lo), hi)
            if (w_new - R) * (w - R) > 0:
                cover("perturbation:shifted-u0")
                lims = [constant_input_limit(op, R, u0, w0), constant_input_limit(op, R, u_new, w_new)]
                return Scenario.make(op, r, K=base.K, u0=u0, w0=w0, t_end=horizon(op, base.K, lims, t_end),
                                     second=(u_new, w_new))
    else:
        delta = PERTURBATION * max(1.0, abs(w))
    for s in (sigma, -sigma):
        p = perturbed_state(op, u0, w0, s, delta)
        if p is not None:
            cover(f"perturbation:{'up' if s > 0 else 'down'}")
            lims = [constant_input_limit(op, R, u0, w0), constant_input_limit(op, R, *p)]
            return Scenario.make(op, r, K=base.K, u0=u0, w0=w0, t_end=horizon(op, base.K, lims, t_end), second=p)
    return None


def perturbed_cases(*, near_rest_only: bool = False):
    """``stability_cases`` without the draws that found no perturbed state."""
    return stability_cases(near_rest_only=near_rest_only).filter(lambda c: c is not None)
