"""Hypothesis strategies of the numerical-section claims (Figs. 3-5 of arXiv:2603.03891).

Fig. 3: steps R at t0 = 0.1 s on the MSMA family and two gains; Fig. 4: the burst family and
eventually-constant inputs; Fig. 5: sines on fixed grids of frequencies, gains and amplitudes.
The pair claims draw ``ProblemPair``s (the two problems compared).
"""

from __future__ import annotations

import math

from hypothesis import strategies as st

from ... import strategies as S
from ...cases import ProblemPair
from ...coverage import cover
from ...curves import curve_levels_interior_first as curve_levels
from ...dynamics.inputs import constant_after
from ...dynamics.passages import T0_STEP, ascending_passage, fig3_horizon
from ...dynamics.states import jsonable_memory
from ...scenario import Scenario
from ...signals import SaturatingBurst, Sine, Step
from ...strategies import vector_states
from .models import attainable_range, fig5_models, msma_family

#: Fig. 3: the paper's gains, and the range of the free ones (log-uniform)
FIG3_PAPER_GAINS = (10.0, 50.0)
FIG3_GAIN_RANGE = (1.0, 100.0)
#: Fig. 3: a free pair that coincides gets K2 = min(2 K1, FIG3_K2_MAX)
FIG3_K2_MAX = 200.0
#: Fig. 3: how far above a plateau of Gamma_r an "above-flat" level lies
ABOVE_FLAT = (1e-3, 0.1)
#: Fig. 4: the explicit gains and the range of the free ones (log-uniform)
FIG4_GAINS = (10.0, 50.0)
FIG4_GAIN_RANGE = (1.0, 100.0)
#: Fig. 4: u0 of a drawn (non-paper) initial state
FIG4_U0_RANGE = (0.0, 12.0)
#: Fig. 4: horizon after the input becomes constant (and of the bursts, whose proof needs no trajectory)
FIG4_HORIZON = 1.0
#: Fig. 5: the frequency grids (Hz), ordered so that the first (simplest) draw is a paper-like case
FIG5_HZ = (1.0, 0.1, 10.0, 0.01, 5.0, 2.0, 0.5, 0.2, 0.7, 1.5, 3.0, 7.0, 0.05, 0.02, 0.3)
FIG5_GAINS = (10.0, 50.0, 20.0, 30.0, 15.0, 40.0)
#: Fig. 5: (A0, A): the paper's (1.1, 1) first; all keep 0 < A0 - A and A0 + A < 3 = H
FIG5_AMPLITUDES = ((1.1, 1.0), (1.1, 0.8), (1.0, 0.5), (1.5, 1.2), (1.5, 0.5), (0.8, 0.7))
#: Fig. 5: the phase of r = A0 + A sin(2 pi f t + phase)
FIG5_PHASE = -math.pi / 2
#: Poincare iterations allowed to reach the Fig. 5 steady state
FIG5_MAX_PERIODS = 100


# ----------------------------------------------------------------------------------------------- Fig. 3
@st.composite
def step_levels(draw, op):
    """R in (0, sup]: the paper's R = 2, free, a flat level (plateau), a knot value (kink), the top level, or just
    above a plateau of Gamma_r (the motion crosses the plateau at a small constant e first)."""
    left, right = op.boundary_curves()
    lo, hi = max(left.range.inf, right.range.inf), min(left.range.sup, right.range.sup)
    fl, kl = curve_levels(left)
    fr, kr = curve_levels(right)
    kind = draw(st.sampled_from(["paper", "free", "flat", "kink", "top", "above-flat", "free", "flat", "kink"]))
    opts = {"paper": [2.0], "flat": fl + fr, "kink": kl + kr, "top": [hi], "above-flat": fr}.get(kind, [])
    opts = [v for v in opts if lo < v <= hi] if kind != "above-flat" else [v for v in opts if lo <= v < hi]
    if kind == "free" or not opts:
        cover("R:free")
        return draw(S.floats_in(max(lo, 0.0) + 1e-3, hi))
    cover(f"R:{kind}")
    v = draw(st.sampled_from(opts))
    if kind == "above-flat":  # a long passage over the plateau (e constant, not exponential) before the last piece
        v = min(hi, v + draw(S.floats_in(*ABOVE_FLAT)))
    return v


@st.composite
def fig3_cases(draw):
    """Step(R, 0.1) from u0 = 0, H(0) = 0 on the MSMA family; K1 < K2 (the paper's 10, 50 first): a ProblemPair."""
    op = draw(msma_family())
    R = draw(step_levels(op))
    pair = draw(st.sampled_from(["paper", "free"]))
    if pair == "paper":
        K1, K2 = FIG3_PAPER_GAINS
    else:
        a, b = draw(S.gains(*FIG3_GAIN_RANGE)), draw(S.gains(*FIG3_GAIN_RANGE))
        K1, K2 = min(a, b), max(a, b)
        if K2 <= K1 * (1 + 1e-9):
            K2 = min(2.0 * K1, FIG3_K2_MAX)
    cover(f"gains:{pair}")
    p = ascending_passage(op, R, K1)
    if p is None:  # cannot happen for 0 < R <= sup Gamma_r; kept as a guard
        return None
    r = Step(R, T0_STEP)
    first = Scenario.make(op, r, K=K1, u0=0.0, w0=None, t_end=fig3_horizon(p, K1))
    partner = Scenario.make(op, r, K=K2, u0=0.0, w0=None, t_end=fig3_horizon(p, K2, K1))
    return ProblemPair(first, partner)


# ----------------------------------------------------------------------------------------------- Fig. 4
@st.composite
def fig4_cases(draw):
    """The Fig. 4 family (the paper's burst first) and eventually-constant inputs, limit in (0, sup Gamma_r]."""
    op = draw(msma_family())
    lo, hi = attainable_range(op)
    kind = draw(st.sampled_from(["paper-burst", "burst", "burst", "step", "pl"]))
    cover(f"fig4:{kind}")
    if kind == "paper-burst":
        r = SaturatingBurst.paper_fig4()
    elif kind == "burst":
        r = draw(S.bursts(max(lo, 0.0) + 1e-3, hi))
    elif kind == "step":
        v0 = draw(S.floats_in(0.05, hi))
        v1 = draw(S.floats_in(max(lo, 0.0) + 1e-3, hi))
        r = Step(v1, draw(S.floats_in(0.0, 1.0)), rise=draw(S.floats_in(1e-3, 1.0)), initial=v0)
    else:
        r = draw(S.pl_signals(0.05, hi, t_max=3.0))
        if not (r.limit is not None and r.limit > max(lo, 0.0)):
            return None
    K = draw(st.sampled_from(list(FIG4_GAINS)) | S.gains(*FIG4_GAIN_RANGE))
    state_kind = draw(st.sampled_from(["paper", "paper", "other"]))
    if state_kind == "paper":
        u0, w0 = 0.0, None
    else:
        u0 = draw(S.floats_in(*FIG4_U0_RANGE))
        w0 = draw(vector_states(op, u0))
    cover(f"state:{state_kind}")
    tb = constant_after(r)
    t_end = FIG4_HORIZON if tb is None else float(tb) + FIG4_HORIZON
    return Scenario.make(op, r, K=K, u0=u0, w0=jsonable_memory(w0), t_end=t_end)


# ----------------------------------------------------------------------------------------------- Fig. 5
def fig5_signal(A0: float, A: float, hz: float) -> Sine:
    """r = A0 + A sin(2 pi hz t - pi/2)."""
    return Sine.from_hz(A0, A, hz, FIG5_PHASE)


@st.composite
def _fig5_common(draw):
    i = draw(st.integers(0, len(fig5_models()) - 1))
    op = fig5_models()[i]
    cover("operator:msma-default" if i == 0 else "operator:msma-perturbed")
    A0, A = draw(st.sampled_from(FIG5_AMPLITUDES))
    cover("fig5:paper-amplitude" if (A0, A) == (1.1, 1.0) else "fig5:perturbed-amplitude")
    return op, A0, A


def fig5_scenario(op, r, K, n_max=FIG5_MAX_PERIODS) -> Scenario:
    """One Fig. 5 problem from u0 = 0, H(0) = 0 over n_max periods (the period budget of its steady state,
    which ``measurement.n_max_of`` reads back from the horizon)."""
    return Scenario.make(op, r, K=K, u0=0.0, w0=None, t_end=n_max * r.period)


@st.composite
def fig5_frequency_pairs(draw):
    """Same K, A0, A, model; f1 < f2 from the grid (first: 1 Hz and 5 Hz at K = 10)."""
    op, A0, A = draw(_fig5_common())
    K = draw(st.sampled_from(FIG5_GAINS))
    f1 = draw(st.sampled_from([f for f in FIG5_HZ if f < 10.0]))
    order2 = (5.0, 10.0, 2.0, 1.5, 3.0, 7.0) + FIG5_HZ
    f2 = draw(st.sampled_from(list(dict.fromkeys(f for f in order2 if f > f1))))
    cover("fig5:f/K<=0.1" if f2 / K <= 0.1 else "fig5:f/K>0.1")
    return ProblemPair(fig5_scenario(op, fig5_signal(A0, A, f1), K), fig5_scenario(op, fig5_signal(A0, A, f2), K))


@st.composite
def fig5_gain_pairs(draw):
    """Same f, A0, A, model; K1 < K2 from the grid (first: 5 Hz with K = 10 and 50)."""
    op, A0, A = draw(_fig5_common())
    f = draw(st.sampled_from((5.0,) + FIG5_HZ))
    K1 = draw(st.sampled_from([k for k in FIG5_GAINS if k < 50.0]))
    K2 = draw(st.sampled_from([k for k in (50.0,) + FIG5_GAINS if k > K1]))
    r = fig5_signal(A0, A, f)
    return ProblemPair(fig5_scenario(op, r, K1), fig5_scenario(op, r, K2))


@st.composite
def fig5_single(draw):
    """One (f, K, A0, A, model) (first: the paper's 1 Hz, K = 10)."""
    op, A0, A = draw(_fig5_common())
    f = draw(st.sampled_from(FIG5_HZ))
    K = draw(st.sampled_from(FIG5_GAINS))
    return fig5_scenario(op, fig5_signal(A0, A, f), K)
