"""Cases of the convergent-input claims (arXiv:2603.03891, "Theorem 3.5"): inputs with a limit R_inf.

Operators, free levels, gains and the constant-input horizon are the constant-input claims' own
(``constant_input.strategies``); the constants below are what the hypotheses texts quote.
"""

from __future__ import annotations

import math

import numpy as np
from hypothesis import strategies as st

from ... import strategies as S
from ...coverage import cover
from ...curves import PiecewiseLinear, curve_levels, level_set
from ...dynamics import (boundary_pair, burst_tail_start, constant_after, constant_input_limit,
                         equilibrium_interval)
from ...operators import GeneralizedPlay, MSMAModel
from ...scenario import Scenario
from ...signals import Constant, PiecewiseLinearSignal, SaturatingBurst, SineTrain, Step, Sum
from ..constant_input.strategies import K_MAX, K_MIN, R_MIN, R_TOP, T_END, horizon, plateau_plays, scalar_plays

#: steps and eventually-constant piecewise-linear inputs: values in [INPUT_LO, R_TOP] before the limit,
#: the piecewise-linear ones on knots up to PL_T_MAX
INPUT_LO = -1.0
PL_T_MAX = 3.0
#: sums: a ramped step plus an eventually-constant piecewise-linear input, values in [SUM_LO, SUM_HI] before
SUM_LO = -1.0
SUM_HI = 2.0
#: the kinds ``convergent_signals`` draws from (equally likely; "burst", the Fig. 4 family, is added to them)
SIGNAL_KINDS = ["constant", "constant", "step", "step", "pl", "pl", "pl", "pl", "sum", "sum", "sum"]
#: the largest frequency of a drawn Fig. 4 input
OMEGA_MAX = 20.0
#: one numerical case in PAPER_CASE_ODDS is the paper's Fig. 4 case, with K in PAPER_GAINS
PAPER_CASE_ODDS = 10
PAPER_GAINS = (10.0, 50.0)


@st.composite
def limit_levels(draw, op, u0: float, w0):
    """R_inf > 0: free, a flat level of a boundary curve (level sets are intervals), a knot value, H(u)(0)."""
    left, right = boundary_pair(op)
    fl, kl = curve_levels(left)
    fr, kr = curve_levels(right)
    w = float(op.output(op.initial_state(u0, w0), u0))
    kind = draw(st.sampled_from(["free", "free", "flat", "flat", "knot", "rest"]))
    cands = {"flat": fl + fr, "knot": kl + kr, "rest": [w]}.get(kind, [])
    cands = [v for v in cands if v > 0 and math.isfinite(v)]
    if not cands:
        cover("R_inf:free")
        return draw(S.floats_in(R_MIN, R_TOP))
    cover(f"R_inf:{kind}")
    return draw(st.sampled_from(cands))


@st.composite
def eventually_constant_pl(draw, R_inf: float, lo: float = INPUT_LO, hi: float = R_TOP, t_max: float = PL_T_MAX):
    """Piecewise-linear inputs (values in [lo, hi]) held at R_inf after the last knot."""
    n = draw(st.integers(1, 4))
    ts = sorted(set(round(x, 6) for x in draw(st.lists(S.floats_in(1e-2, t_max), min_size=n, max_size=n))))
    t = np.concatenate([[0.0], ts])
    v = draw(st.lists(S.floats_in(lo, hi), min_size=t.size - 1, max_size=t.size - 1))
    return PiecewiseLinearSignal(t, list(v) + [R_inf])


@st.composite
def convergent_signals(draw, R_inf: float, bursts: bool = True, omega_max: float = OMEGA_MAX):
    """Lipschitz inputs with limit R_inf: constant, ramped step, eventually-constant PL, a sum, Fig. 4 family.

    Fig. 4 inputs are one draw in twelve and their frequency is capped at ``omega_max``: the
    reference solver needs seconds per oscillation of the burst (rigorous derivative bounds).
    """
    kinds = SIGNAL_KINDS + (["burst"] if bursts else [])
    kind = draw(st.sampled_from(kinds))
    cover(f"signal:convergent-{kind}")
    if kind == "constant":
        return Constant(R_inf)
    if kind == "step":
        return Step(R_inf, draw(S.floats_in(0.0, 1.5)), rise=draw(S.floats_in(1e-3, 1.5)),
                    initial=draw(S.floats_in(INPUT_LO, R_TOP)))
    if kind == "pl":
        return draw(eventually_constant_pl(R_inf))
    if kind == "sum":
        a = draw(S.floats_in(SUM_LO, SUM_HI))
        step = Step(R_inf - a, draw(S.floats_in(0.0, 1.0)), rise=draw(S.floats_in(1e-3, 1.0)),
                    initial=draw(S.floats_in(SUM_LO, SUM_HI)))
        return Sum([step, draw(eventually_constant_pl(a, lo=SUM_LO, hi=SUM_HI))])
    return SaturatingBurst(R_inf, draw(S.floats_in(0.0, 0.2)), draw(st.sampled_from([1.0, 2.0, 4.0])),
                           draw(S.floats_in(0.05, 1.0)), draw(S.floats_in(0.05, 0.3)), draw(S.floats_in(0.0, 1.0)),
                           draw(S.floats_in(1.0, omega_max)))


def _horizon(op, r, K: float) -> float:
    """How long to solve: until r becomes constant, or max(1, proven tail start) for a Fig. 4 input.

    Constant inputs: ``constant_input.strategies.horizon`` (shortened for smooth curves, whose
    reference integrator is slow once e = r - w sinks into rounding).
    """
    pl = getattr(op, "is_piecewise_linear", True)
    tb = constant_after(r)
    if tb == 0.0:
        return horizon(op, K, [constant_input_limit(op, float(r.limit), 0.0, None)], T_END) if not pl else T_END
    if tb is not None:
        return float(tb)  # the state at t_b decides; later the solution may sink into rounding
    if isinstance(r, SaturatingBurst):
        tt = burst_tail_start(r)
        return float(max(tt, 1.0)) if tt is not None else T_END
    return T_END


def paper_fig4_case(K: float) -> Scenario:
    """The paper's Fig. 4 case: the MSMA-like model from u0 = 0 with H(u)(0) = 0, r the Fig. 4 input."""
    op = MSMAModel()
    r = SaturatingBurst.paper_fig4()
    return Scenario.make(op, r, K=K, u0=0.0, w0=None, t_end=_horizon(op, r, K))


@st.composite
def convergent_input_cases(draw, *, numerical: bool = False, plateaus: bool = False, trains: bool = False):
    """Scenarios with a convergent input, an operator, K and an admissible initial state.

    ``plateaus``: half the operators are ``plateau_plays`` with R_inf at their shared flat level;
    ``trains``: one case in TRAIN_CASE_ODDS is a slowly converging oscillation (``train_cases``).
    """
    R_inf = None
    if numerical:
        if draw(st.integers(0, PAPER_CASE_ODDS - 1)) == 0:
            cover("case:paper-fig4")
            return paper_fig4_case(draw(st.sampled_from(list(PAPER_GAINS))))
    if trains and draw(st.integers(0, (TRAIN_CASE_ODDS_NUMERICAL if numerical else TRAIN_CASE_ODDS) - 1)) == 0:
        return draw(train_cases(numerical=numerical))
    if numerical:
        op = draw(S.numerical_section_operators())
        u0 = draw(S.floats_in(-1.0, 12.0) if isinstance(op, MSMAModel) else S.floats_in(-4.0, 4.0))
        w0 = draw(S.vector_states(op, u0))
    else:
        plateau = plateaus and draw(st.booleans())
        op = draw(plateau_plays() if plateau else scalar_plays())
        u0 = draw(S.floats_in(-6.0, 6.0))
        w0 = draw(S.admissible_states(op, u0))
        if plateau:
            cover("R_inf:plateau-level")
            R_inf = float(op.left.y[1])
    if R_inf is None:
        R_inf = draw(limit_levels(op, u0, w0))
    r = draw(convergent_signals(R_inf))
    K = draw(S.gains(K_MIN, K_MAX))
    t_end = _horizon(op, r, K)
    if constant_after(r) == 0.0 and not getattr(op, "is_piecewise_linear", True):
        t_end = horizon(op, K, [constant_input_limit(op, R_inf, u0, w0)], T_END)
    return Scenario.make(op, r, K=K, u0=u0, w0=w0, t_end=t_end)


# --- hard cases: slowly converging oscillations and flats at level R_inf ------------------------------
#: sine trains (kpverify.signals.SineTrain): |amplitude| <= TRAIN_AMP_MAX, omega in [TRAIN_OMEGA_LO, OMEGA_MAX],
#: decay in [TRAIN_DECAY_LO, 1], chirp in [0, decay], 1 or 2 half periods per piece, horizons of
#: TRAIN_PIECES pieces (the omega-limit is judged on the second half of them)
TRAIN_AMP_MAX = 0.5
TRAIN_OMEGA_LO = 0.05
TRAIN_DECAY_LO = 0.25
TRAIN_PIECES = (16, 40)
#: one case in TRAIN_CASE_ODDS of the repaired claims is a sine-train case (``train_cases``); one in
#: TRAIN_CASE_ODDS_NUMERICAL for the numerical section's models (costlier, and fewer decided)
TRAIN_CASE_ODDS = 3
TRAIN_CASE_ODDS_NUMERICAL = 6
#: the kinds of sine-train case (``train_cases``), equally likely
TRAIN_KINDS = ("flat-sweep", "band-sweep", "decaying")


@st.composite
def flat_plays(draw, c: float):
    """Generalized plays with a flat segment exactly at level c on gamma_l, on gamma_r or on both.

    A base curve rises to c at a, stays at c on [a, a + length], rises again.  "left": gamma_l is the
    base, gamma_r the base shifted right by s >= 0 and lowered by drop in (0, top - c); "right":
    gamma_r is the base, gamma_l the base shifted left and raised by lift in (0, c - bottom); "both":
    gamma_r the base shifted right by s (a shared plateau at c).  inf gamma_l < c < sup gamma_r always.
    """
    a = draw(S.floats_in(-3.0, 2.0))
    length = draw(S.floats_in(0.2, 4.0))
    d1, d2 = draw(S.floats_in(0.1, 2.0)), draw(S.floats_in(0.1, 2.0))
    s1, s2 = draw(S.floats_in(0.05, 3.0)), draw(S.floats_in(0.05, 3.0))
    s1 = min(s1, c / d1)  # the base stays >= 0 on its knots
    ext = draw(st.sampled_from(["constant", "linear"]))
    x = [a - d1, a, a + length, a + length + d2]
    y = [c - s1 * d1, c, c, c + s2 * d2]
    which = draw(st.sampled_from(["left", "right", "both"]))
    shift = draw(S.floats_in(0.0, 2.0))
    base = PiecewiseLinear(x, y, extrapolation=ext)
    if which == "left":
        drop = draw(S.floats_in(0.05, 0.95)) * s2 * d2
        left, right = base, PiecewiseLinear([v + shift for v in x], [v - drop for v in y], extrapolation=ext)
    elif which == "right":
        lift = draw(S.floats_in(0.05, 0.95)) * s1 * d1
        left, right = PiecewiseLinear([v - shift for v in x], [v + lift for v in y], extrapolation=ext), base
    else:
        shift = min(shift, 0.5 * length)
        left, right = base, PiecewiseLinear([v + shift for v in x], y, extrapolation=ext)
    cover(f"play:flat-at-R_inf-{which}")
    return GeneralizedPlay(left, right)


def flat_at(op, R: float):
    """The flat segments of the boundary curves exactly at level R: [(curve name, lo, hi)].

    A level set {curve = R} longer than 1e-9 (relative) whose midpoint evaluates to R exactly (a
    crossing's level set is a point, up to the rounding of its ends).
    """
    left, right = boundary_pair(op)
    out = []
    for name, curve in (("gamma_l", left), ("gamma_r", right)):
        ls = level_set(curve, R)
        if ls is None:
            continue
        lo, hi = float(ls[0]), float(ls[1])
        if not hi - lo > 1e-9 * max(1.0, abs(lo), abs(hi)):
            continue
        mid = 0.5 * (lo + hi) if math.isfinite(lo) and math.isfinite(hi) else (lo + 1.0 if math.isfinite(lo)
                                                                                 else hi - 1.0)
        if math.isfinite(mid) and float(curve(mid)) == R:
            out.append((name, lo, hi))
    return out


@st.composite
def sine_trains(draw, R_inf: float, swing: float | None, K: float, sweeping: bool, a_max: float = TRAIN_AMP_MAX):
    """SineTrain(R_inf, a, omega, decay, chirp, m) whose half-period swing K int|r - R_inf| is ``swing``.

    ``sweeping``: chirp = decay, so the swing 2 K a/omega stays constant while a -> 0 (the solution
    can sweep an interval forever); otherwise chirp in [0, decay) and the swing shrinks to 0.
    |a| <= a_max (<= TRAIN_AMP_MAX); omega in [TRAIN_OMEGA_LO, OMEGA_MAX] (the swing is met within them).
    """
    a_max = min(a_max, TRAIN_AMP_MAX)
    m = draw(st.sampled_from([1, 1, 2]))
    decay = draw(S.floats_in(TRAIN_DECAY_LO, 1.0))
    omega = draw(S.floats_in(0.2, 4.0))
    if swing is None:
        a = draw(S.floats_in(min(0.01, 0.5 * a_max), a_max))
    else:
        a = 0.5 * swing * omega / K  # swing = 2 K a / omega
        if a > a_max:
            omega = min(OMEGA_MAX, max(TRAIN_OMEGA_LO, 2.0 * K * a_max / swing))
            a = min(a_max, 0.5 * swing * omega / K)
        a = max(a, 1e-6)
    a *= draw(st.sampled_from([1.0, -1.0]))
    chirp = decay if sweeping else draw(st.sampled_from([0.0, 0.5])) * decay
    return SineTrain(R_inf, a, omega, decay, chirp, m)


@st.composite
def train_cases(draw, *, numerical: bool = False):
    """Cases with a slowly converging oscillation r = R_inf + a_k sin(...) (``SineTrain``).

    "flat-sweep": a play with a flat exactly at R_inf (``flat_plays``), half the time started on the
    flat with w0 = R_inf, and a sweeping train whose swing is a fraction of the flat (omega(u) is an
    interval along the flat); "band-sweep": a piecewise-linear play or a numerical model, R_inf from
    ``limit_levels``, a sweeping train whose swing is a fraction of the equilibrium interval at R_inf (an
    oscillation inside the band); "decaying": a train whose swing shrinks to 0.  Horizon: TRAIN_PIECES pieces.
    """
    kind = draw(st.sampled_from(TRAIN_KINDS))
    cover(f"signal:convergent-sine-train-{kind}")
    K = draw(S.gains(K_MIN, K_MAX))
    if numerical:
        op = draw(S.numerical_section_operators())
        u0 = draw(S.floats_in(-1.0, 12.0) if isinstance(op, MSMAModel) else S.floats_in(-4.0, 4.0))
        w0 = draw(S.vector_states(op, u0))
        R_inf = draw(limit_levels(op, u0, w0))
    elif kind == "flat-sweep":
        R_inf = draw(S.floats_in(0.2, 2.5))
        op = draw(flat_plays(R_inf))
        flats = flat_at(op, R_inf)
        lo, hi = flats[0][1], flats[0][2]
        if draw(st.booleans()):
            u0 = draw(S.floats_in(lo, hi))
            w0 = R_inf if op.admissible_interval(u0)[0] <= R_inf <= op.admissible_interval(u0)[1] else None
            cover("initial:on-the-flat")
        else:
            u0 = draw(S.floats_in(-6.0, 6.0))
            w0 = None
        if w0 is None:
            w0 = draw(S.admissible_states(op, u0))
    else:
        op = draw(st.one_of(S.generalized_plays(), plateau_plays()))
        u0 = draw(S.floats_in(-6.0, 6.0))
        w0 = draw(S.admissible_states(op, u0))
        R_inf = draw(limit_levels(op, u0, w0))
    swing = None
    if kind == "flat-sweep" and not numerical:
        swing = draw(S.floats_in(0.05, 0.9)) * (flats[0][2] - flats[0][1])
    elif kind == "band-sweep":
        band = equilibrium_interval(op, R_inf)
        width = band[1] - band[0] if band is not None else math.nan
        swing = draw(S.floats_in(0.05, 0.9)) * width if math.isfinite(width) and width > 0 else \
            draw(S.floats_in(0.05, 2.0))
    left, right = boundary_pair(op)
    gap = min(R_inf - left.range.inf, right.range.sup - R_inf)  # keeps O(eps) bounded: R_inf +- a in range
    a_max = 0.9 * gap if math.isfinite(gap) and gap > 0 else TRAIN_AMP_MAX
    r = draw(sine_trains(R_inf, swing, K, sweeping=kind != "decaying", a_max=a_max))
    t_end = r.piece_start(draw(st.integers(*TRAIN_PIECES)))
    return Scenario.make(op, r, K=K, u0=u0, w0=w0, t_end=t_end)
