"""Cases of the periodic-input theorem (arXiv:2603.03891, Theorem 3.6): inputs, operators, states.

Candidate periodic states come from frozen-memory orbits (``dynamics.frozen``) or the reference
solver's Poincare iteration; the claims verify them with the method evaluated.  The constants
below are what the hypotheses texts (``statements``) quote.
"""

from __future__ import annotations

import math

import numpy as np
from hypothesis import strategies as st

from ... import strategies as S
from ...coverage import cover
from ...curves import PiecewiseLinear, TanhCurve, first_reach
from ...dynamics import period_of
from ...dynamics.frozen import frozen_range, invariant_box, reach_interval
from ...operators import GeneralizedPlay
from ...scenario import Scenario
from ...signals import PiecewiseLinearSignal, Sine
from .horizons import finite_horizon, iterate, iteration_horizon

#: periods of the inputs, values of the inputs, initial u
T_LO, T_HI = 0.2, 8.0
U0_RANGE = (-6.0, 6.0)
R_RANGE = (-4.0, 4.0)
#: gains; smooth (tanh) curves, whose branches the reference solver integrates numerically, take the smaller
GAINS = (0.1, 100.0)
GAINS_SMOOTH = (0.1, 10.0)
#: slopes of the strictly increasing single-valued curves
STRICT_SLOPES = (0.05, 5.0)
#: log10 of the size of a small perturbation of a state (in u and in each memory entry)
DELTA_EXP = (-4.0, -0.5)
#: the wide-band family: slopes, periods, amplitudes, |offset| <= WIDE_C, gains
WIDE_SLOPES = (10.0, 30.0)
WIDE_T = (0.5, 1.5)
WIDE_A = (0.5, 1.5)
WIDE_C = 0.3
WIDE_K = (1.0, 8.0)
#: rho = a / (K T A) of the wide-band settings each family draws
RHO_PLAYS = (0.1, 0.3)
RHO_FROZEN_TOUCHING = (0.1, 0.2)
RHO_SUBHARMONIC = (0.35, 0.7)
RHO_EDGE = (0.15, 0.3)
#: edge escapes: moderate slopes, log10 of the outward perturbation
EDGE_SLOPES = (1.0, 5.0)
EDGE_DELTA_EXP = (-2.0, -1.0)
#: u0 of the subharmonic family's "anywhere" states; the u0 a frozen candidate may have
SUBHARMONIC_U_RANGE = (-3.0, 3.0)
FROZEN_U_LIMITS = (U0_RANGE[0] - 10.0, U0_RANGE[1] + 10.0)
#: the numerical section: initial u, input values
NS_U_RANGE = (-3.0, 12.0)
NS_R_RANGE = (-4.0, 4.0)


@st.composite
def periodic_constants(draw, lo: float, hi: float, T_lo: float = T_LO, T_hi: float = T_HI):
    """r = c as a T-periodic signal with an explicit period T (a constant is T-periodic for every T)."""
    c = draw(S.floats_in(lo, hi))
    T = float(10.0 ** draw(S.floats_in(math.log10(T_lo), math.log10(T_hi))))
    cover("signal:constant-with-period")
    return PiecewiseLinearSignal([0.0, T], [c, c], period=T)


def periodic_signals(lo: float, hi: float):
    """T-periodic bounded Lipschitz inputs with values in [lo, hi] and periods in [T_LO, T_HI]."""
    return st.one_of(
        S.sines(lo, hi, omega_lo=2 * math.pi / T_HI, omega_hi=2 * math.pi / T_LO),
        S.triangle_waves(lo, hi, T_LO, T_HI),
        periodic_constants(lo, hi),
    )


@st.composite
def play_operators(draw):
    """Every generalized play the strategies offer: piecewise linear (any kind) or tanh curves."""
    # tanh plays cost ~0.1 s to draw (ordering check on a grid) and much more to solve: 1 draw in 8
    kind = draw(S.sampled(("pl",) * 7 + ("tanh",)))
    if kind == "tanh":
        lo = draw(S.floats_in(-3.0, 1.0))
        return draw(S.smooth_plays(lo, lo + draw(S.floats_in(0.2, 4.0))))
    return draw(S.generalized_plays())


@st.composite
def single_valued_plays(draw, strict: bool = False):
    """gamma_l = gamma_r = gamma (H a monotone function, no memory); strictly increasing if ``strict``."""
    kind = draw(S.sampled(("pl", "pl", "pl", "tanh")))
    if kind == "tanh":
        lo = draw(S.floats_in(-3.0, 1.0))
        g = TanhCurve(lo, lo + draw(S.floats_in(0.2, 4.0)), draw(S.floats_in(-2.0, 2.0)), draw(S.floats_in(0.2, 3.0)))
        cover("single-valued:tanh")
    elif strict:
        x = np.sort(np.asarray(draw(st.lists(S.floats_in(-5.0, 5.0), min_size=2, max_size=5, unique=True))))
        x = x[np.concatenate([[True], np.diff(x) >= 1e-3])]
        if x.size < 2:
            x = np.array([-1.0, 1.0])
        s = np.asarray(draw(S.fixed_lists(S.floats_in(*STRICT_SLOPES), x.size - 1)))
        y = draw(S.floats_in(-2.0, 2.0)) + np.concatenate([[0.0], np.cumsum(s * np.diff(x))])
        g = PiecewiseLinear(x, y, extrapolation="linear")
        cover("single-valued:strictly-increasing-pl")
    else:
        g = draw(S.pl_curves())
        cover("single-valued:pl")
    return GeneralizedPlay(g, g)


def gains_for(op):
    """K in GAINS; GAINS_SMOOTH for smooth (tanh) curves, whose branches the reference solver integrates
    numerically (DOP853 at rtol 1e-13), which is slow for large K."""
    return S.gains(*GAINS) if getattr(op, "is_piecewise_linear", True) else S.gains(*GAINS_SMOOTH)


def _scenario(op, r, K, x, t_end, second=None):
    return Scenario.make(op, r, K=K, u0=x[0], w0=x[1], t_end=t_end, second=second)


@st.composite
def admissible_point(draw, op, u_range=U0_RANGE):
    u0 = draw(S.floats_in(*u_range))
    return u0, draw(S.admissible_states(op, u0))


@st.composite
def repaired_signals(draw, op, lo=R_RANGE[0], hi=R_RANGE[1]):
    """Periodic inputs inside the curves' reach: the repaired boundedness hypothesis holds."""
    reach = reach_interval(op, lo, hi)
    if reach is None:
        return draw(st.none())
    a, b = reach
    f1, f2 = draw(S.floats_in(0.0, 1.0)), draw(S.floats_in(0.0, 1.0))
    r_lo, r_hi = a + (b - a) * min(f1, f2), a + (b - a) * max(f1, f2)
    return draw(periodic_signals(r_lo, r_hi))


@st.composite
def as_stated_scenarios(draw, *, two: bool = False, horizon=iteration_horizon):
    """Assumption 1 and r T-periodic bounded, nothing else; any admissible initial state(s)."""
    op = draw(play_operators())
    r = draw(periodic_signals(*R_RANGE))
    K = draw(gains_for(op))
    x = draw(admissible_point(op))
    second = draw(admissible_point(op)) if two else None
    return _scenario(op, r, K, x, horizon(period_of(r)), second)


def _repaired_ok(case) -> bool:
    op, r = case.build()
    return invariant_box(op, r, case.initial.u0) is not None


@st.composite
def _repaired_raw(draw, ops, u_range, two, horizon):
    for _ in range(4):  # an operator whose curves' reach is empty admits no input: draw another
        op = draw(ops)
        r = draw(repaired_signals(op))
        if r is not None:
            break
    if r is None:
        return None
    K = draw(gains_for(op))
    x = draw(admissible_point(op, u_range))
    second = draw(admissible_point(op, u_range)) if two else None
    return _scenario(op, r, K, x, horizon(period_of(r)), second)


def repaired_scenarios(*, ops=None, u_range=U0_RANGE, two: bool = False, horizon=iteration_horizon):
    """As stated plus the repaired boundedness hypothesis (r within the curves' reach)."""
    ops = ops if ops is not None else play_operators()
    return _repaired_raw(ops, u_range, two, horizon).filter(lambda c: c is not None and _repaired_ok(c))


@st.composite
def wide_band_setting(draw, rho_lo: float = 0.1, rho_hi: float = 0.8, s_lo: float = WIDE_SLOPES[0],
                      s_hi: float = WIDE_SLOPES[1]):
    """(op, r, K): a steep wide-band play gamma_{l,r}(u) = s (u +- a), a T-periodic input of amplitude A, a gain K.

    a = rho K T A; docs/claims/periodic.md describes the regimes of rho.
    """
    s = draw(S.floats_in(s_lo, s_hi))
    T = draw(S.floats_in(*WIDE_T))
    A = draw(S.floats_in(*WIDE_A))
    c = draw(S.floats_in(-WIDE_C, WIDE_C))
    K = draw(S.floats_in(*WIDE_K))
    rho = draw(S.floats_in(rho_lo, rho_hi))
    a = rho * K * T * A
    if draw(st.booleans()):
        f = draw(S.floats_in(0.2, 0.8))
        r = PiecewiseLinearSignal([0.0, f * T, T], [c - A, c + A, c - A], period=T)
    else:
        r = Sine(c, A, 2 * math.pi / T, draw(S.floats_in(-math.pi, math.pi)))
    cover("operator:wide-band-play")
    op = GeneralizedPlay(PiecewiseLinear.linear(s, s * a), PiecewiseLinear.linear(s, -s * a))
    return op, r, K


def after_a_peak(op, r):
    """The state just after a positive peak: on gamma_r at sup r."""
    _, r_hi = r.bounds
    return float(first_reach(op.right, r_hi)), float(r_hi)


@st.composite
def subharmonic_family(draw, horizon=iteration_horizon):
    """Wide-band settings (RHO_SUBHARMONIC) from the state just after a positive peak, or any state."""
    op, r, K = draw(wide_band_setting(*RHO_SUBHARMONIC))
    if draw(S.sampled((True, True, False))):
        x = after_a_peak(op, r)
        cover("state:after-a-peak")
    else:
        x = draw(admissible_point(op, SUBHARMONIC_U_RANGE))
    return _scenario(op, r, K, x, horizon(period_of(r)))


@st.composite
def frozen_candidate(draw, op, r, K):
    """(u0, mean r) with u0 + K int_0^t (r - mean r) inside the band at level mean r: memory frozen, T-periodic."""
    fr = frozen_range(op, r, K, FROZEN_U_LIMITS)
    if fr is None:
        return draw(st.none())
    lo, hi, m = fr
    where = draw(S.sampled(("low-edge", "high-edge", "inside")))
    cover(f"candidate:frozen-{where}")
    u0 = lo if where == "low-edge" else hi if where == "high-edge" else lo + (hi - lo) * draw(S.floats_in(0.0, 1.0))
    return float(u0), m


@st.composite
def edge_escapes(draw):
    """A frozen orbit at an edge of the continuum (wide-band setting) and a perturbation pushing u outward.

    The perturbed solution touches the curve, its memory freezes at w_f != mean r
    and u drifts by K T (mean r - w_f) per period across the band: a deviation of
    the order of the band from a perturbation delta (for every delta > 0).
    """
    # moderate slopes: the certification (Euler) error of w grows with the slope, the instability does not need it
    op, r, K = draw(wide_band_setting(*RHO_EDGE, *EDGE_SLOPES))
    fr = frozen_range(op, r, K, FROZEN_U_LIMITS)
    if fr is None:
        return None
    lo, hi, m = fr
    high = draw(st.booleans())
    delta = float(10.0 ** draw(S.floats_in(*EDGE_DELTA_EXP)))
    u_p = hi if high else lo
    u = u_p + (delta if high else -delta)
    a, b = op.admissible_interval(u)
    cover("perturbation:edge-escape")
    return _scenario(op, r, K, (u_p, m), finite_horizon(period_of(r)), second=(u, float(min(max(m, a), b))))


@st.composite
def periodic_candidate(draw, op, r, K, u_range=U0_RANGE):
    """A candidate T-periodic state: a frozen-memory orbit or the limit of a Poincare iteration."""
    if draw(st.booleans()) and op.scalar_memory:
        x = draw(frozen_candidate(op, r, K))
        if x is not None:
            return x
    x0 = draw(admissible_point(op, u_range))
    it = iterate(op, r, K, x0)
    if it.kind == "periodic":
        cover("candidate:poincare-limit")
        return it.state[0], it.state[1]
    cover("candidate:not-converged")
    return x0


@st.composite
def generic_setting(draw, ops, signals):
    """(op, r, K) from an operator strategy and a signal strategy (a function of op; may give None)."""
    op = draw(ops)
    r = draw(signals(op))
    if r is None:
        return None
    return op, r, draw(gains_for(op))


@st.composite
def candidate_pairs(draw, settings):
    """Two candidate periodic states for the same operator, input and K."""
    setting = draw(settings)
    if setting is None:
        return None
    op, r, K = setting
    xa = draw(periodic_candidate(op, r, K))
    xb = draw(periodic_candidate(op, r, K))
    return _scenario(op, r, K, xa, period_of(r), second=xb)


@st.composite
def perturbed_state(draw, op, x_p, u_range=U0_RANGE):
    """A second initial state: same u with another memory, a small perturbation, or anything."""
    u_p, w_p = x_p
    kind = draw(S.sampled(("same-u", "near", "any")))
    cover(f"perturbation:{kind}")
    if kind == "any":
        return draw(admissible_point(op, u_range))
    if kind == "same-u":
        return u_p, draw(S.admissible_states(op, u_p))
    delta = float(10.0 ** draw(S.floats_in(*DELTA_EXP)))
    u = u_p + delta * draw(S.sampled((-1.0, 0.0, 1.0)))
    dw = delta * draw(S.sampled((-1.0, 0.0, 1.0)))
    lo, hi = op.state_bounds(u)
    if op.scalar_memory:
        return u, float(min(max(w_p + dw, lo), hi))
    return u, np.minimum(np.maximum(np.asarray(w_p, float) + dw, lo), hi)


@st.composite
def frozen_and_touching_pairs(draw):
    """A wide-band setting (RHO_FROZEN_TOUCHING) with a frozen-memory orbit and the iteration's limit from just
    after a peak (there the limit is typically an orbit touching both curves)."""
    op, r, K = draw(wide_band_setting(*RHO_FROZEN_TOUCHING))
    xa = draw(frozen_candidate(op, r, K))
    if xa is None:
        xa = draw(periodic_candidate(op, r, K))
    it = iterate(op, r, K, after_a_peak(op, r))
    if it.kind == "periodic":
        cover("candidate:limit-after-a-peak")
        xb = it.state
    else:
        xb = draw(periodic_candidate(op, r, K))
    return _scenario(op, r, K, xa, period_of(r), second=xb)


@st.composite
def stability_scenarios(draw, settings):
    """initial = a candidate periodic state x_p, second = a perturbed state; horizon a few periods."""
    setting = draw(settings)
    if setting is None:
        return None
    op, r, K = setting
    x_p = draw(periodic_candidate(op, r, K))
    x = draw(perturbed_state(op, x_p))
    return _scenario(op, r, K, x_p, finite_horizon(period_of(r)), second=x)


def any_signal(op):
    """Every periodic input in R_RANGE, whatever the operator (as stated: r is not tied to the curves)."""
    return periodic_signals(*R_RANGE)


def plays_setting():
    """Every play with any periodic input (as stated), or a wide-band setting (frozen and touching orbits)."""
    return st.one_of(generic_setting(play_operators(), any_signal), wide_band_setting(*RHO_PLAYS))


def not_none(strategy):
    return strategy.filter(lambda c: c is not None)


@st.composite
def ordered_states(draw, op, u_range=U0_RANGE):
    """(x1, x2) with u1 >= u2 and memory w1 >= w2 (element-wise for vector memory)."""
    ua, ub = draw(S.floats_in(*u_range)), draw(S.floats_in(*u_range))
    u1, u2 = max(ua, ub), min(ua, ub)
    s2 = draw(S.admissible_states(op, u2))
    bounds = op.state_bounds(u1)
    if op.scalar_memory:
        lo, hi = bounds
        lo = max(lo, s2)
        s1 = lo + (hi - lo) * draw(S.floats_in(0.0, 1.0))
        return (u1, float(s1)), (u2, float(s2))
    s1 = []
    for a, hi, w2 in zip(*bounds, np.asarray(s2)):
        lo, hi = max(float(a), float(w2)), float(hi)
        s1.append(lo + (hi - lo) * draw(S.floats_in(0.0, 1.0)))
    return (u1, np.asarray(s1)), (u2, np.asarray(s2))


@st.composite
def ordered_scenarios(draw, ops, signals, u_range=U0_RANGE):
    """Two ordered initial states (``ordered_states``) over a few periods."""
    op = draw(ops)
    r = draw(signals(op))
    if r is None:
        return None
    K = draw(gains_for(op))
    x1, x2 = draw(ordered_states(op, u_range))
    return _scenario(op, r, K, x1, finite_horizon(period_of(r)), second=x2)


@st.composite
def two_state_cases(draw, ops, signals=any_signal, u_range=U0_RANGE):
    """Any admissible first state and a second one from ``perturbed_state``, over a few periods."""
    op = draw(ops)
    r = draw(signals(op))
    if r is None:
        return None
    K = draw(gains_for(op))
    xa = draw(admissible_point(op, u_range))
    xb = draw(perturbed_state(op, xa, u_range))
    return _scenario(op, r, K, xa, finite_horizon(period_of(r)), second=xb)


def ns_signals(op):
    """Periodic inputs in NS_R_RANGE inside the curves' reach (the repaired boundedness hypothesis)."""
    return repaired_signals(op, *NS_R_RANGE)


def numerical_section_scenarios(*, two: bool = False, horizon=iteration_horizon):
    return repaired_scenarios(ops=S.numerical_section_operators(), u_range=NS_U_RANGE, two=two, horizon=horizon)
