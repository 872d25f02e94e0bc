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
from ...curves import curve_levels
from ...dynamics import boundary_pair, burst_tail_start, constant_after, constant_input_limit
from ...operators import MSMAModel
from ...scenario import Scenario
from ...signals import Constant, PiecewiseLinearSignal, SaturatingBurst, Step, Sum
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
def convergent_input_cases(draw, *, numerical: bool = False, plateaus: bool = False):
    """Scenarios with a convergent input, an operator, K and an admissible initial state.

    ``plateaus``: half the operators are ``plateau_plays`` with R_inf at their shared flat level.
    """
    R_inf = None
    if numerical:
        if draw(st.integers(0, PAPER_CASE_ODDS - 1)) == 0:
            cover("case:paper-fig4")
            return paper_fig4_case(draw(st.sampled_from(list(PAPER_GAINS))))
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
