"""Strategies of the existence-uniqueness claims: Cauchy problems with Lipschitz data, short horizons.

Moved from the former single module with the same draws in the same order (its private triangle
waves were the shared strategy with shorter periods, and draw identically); the constants are the
ranges the claims' texts quote.
"""

from __future__ import annotations

from hypothesis import strategies as st

from ... import strategies as S
from ...coverage import cover
from ...scenario import Scenario
from ..lipschitz_estimate.strategies import tanh_plays
from .steps import T_MAX, horizon, signal_time_scale

#: the as-stated claim: input values, u0
R_RANGE = (-3.0, 3.0)
U0_RANGE = (-6.0, 6.0)
#: the numerical section: unipolar inputs, as in the paper
R_RANGE_NUMERICAL = (0.0, 3.0)
U0_RANGE_NUMERICAL = (-1.0, 12.0)
#: gains K (log-uniform, with the paper's 10 and 50)
K_RANGE = (1e-2, 1e3)
#: steps start rising by STEP_T0_MAX; piecewise-linear inputs are constant after PL_T_MAX
STEP_T0_MAX = 0.25
PL_T_MAX = 2.0
#: periods of the triangle waves (shorter than the shared strategy's: the horizon is at most T_MAX)
PERIOD_RANGE = (0.1, 4.0)


def as_stated_ops():
    """Generalized plays with Lipschitz curves: piecewise linear (touching or not) and tanh."""
    return st.one_of(S.generalized_plays(), S.generalized_plays(touching=True), tanh_plays())


@st.composite
def cauchy_problems(draw, ops, r_lo: float, r_hi: float, u0_lo: float, u0_hi: float):
    """Scenario: operator, Lipschitz input, K across decades, admissible (u0, w0), a short horizon."""
    op = draw(ops)
    lo = draw(S.floats_in(r_lo, r_hi))
    hi = draw(S.floats_in(lo, r_hi))
    # (the Fig.-4 bursts are left out: the reference solver's quadrature takes seconds per case;
    # steps rise by t0 <= 0.25 so that the rise falls inside the (input-resolving) horizon)
    r = draw(st.one_of(S.constants(lo, hi), S.steps(lo, hi, t0_max=STEP_T0_MAX), S.sines(lo, hi),
                       S.pl_signals(lo, hi, t_max=PL_T_MAX), S.triangle_waves(lo, hi, *PERIOD_RANGE)))
    K = draw(S.gains(*K_RANGE))
    u0 = draw(S.floats_in(u0_lo, u0_hi))
    w0 = draw(S.admissible_states(op, u0))
    t_end = horizon(K, op.lipschitz, signal_time_scale(r))
    cover("horizon:" + ("T_MAX" if t_end == T_MAX else "shortened"))
    return Scenario.make(op, r, K=K, u0=u0, w0=w0, t_end=t_end)
