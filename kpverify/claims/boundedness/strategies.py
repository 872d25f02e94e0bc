"""The setting of the boundedness and error-bound theorems, drawn with exactly their hypotheses.

Curves with values in [0, c] (so 0 <= H(u(t)) along every solution), inputs with values in
(0, c'] for c' that may exceed the curves' range (the hypotheses do not tie r to the curves);
the repaired boundedness claim draws r within the curves' reach.  Moved verbatim from the former
``bounded_setting`` module (the same draws in the same order); docs/claims/boundedness.md.
"""

from __future__ import annotations

from hypothesis import strategies as st

from ... import strategies as S
from ...coverage import cover
from ...scenario import Scenario

#: the horizon of a case
T_END = 20.0
#: the smallest input value (0 < r)
R_MIN = 1e-3
#: the curves' top c, the largest input top c', K and u0
CURVE_TOP = (0.2, 3.0)
R_TOP_MAX = 4.0
K_RANGE = (0.1, 100.0)
U0_RANGE = (-6.0, 6.0)


@st.composite
def bounded_setting_scenarios(draw, *, t_end: float = T_END):
    """The setting as stated: curves in [0, c], inputs in [R_MIN, c'] (c' up to R_TOP_MAX)."""
    curve_top = draw(S.floats_in(*CURVE_TOP))
    op = draw(S.generalized_plays(lower=0.0, upper=curve_top) | S.smooth_plays(0.0, curve_top))
    r_top = draw(S.floats_in(2 * R_MIN, R_TOP_MAX))
    r = draw(S.signals(R_MIN, r_top))
    K = draw(S.gains(*K_RANGE))
    u0 = draw(S.floats_in(*U0_RANGE))
    w0 = draw(S.admissible_states(op, u0))
    lo, hi = op.output_range
    if r.bounds[1] > hi:
        cover("setting:r-above-curves")
    if r.bounds[0] < lo:
        cover("setting:r-below-curves")
    return Scenario.make(op, r, K=K, u0=u0, w0=w0, t_end=t_end)


@st.composite
def repaired_bounded_scenarios(draw, *, t_end: float = T_END):
    """The setting plus the repaired hypothesis: gamma_r reaches sup r, gamma_l reaches inf r.

    Drawn constructively (no rejection): the input's values lie in
    [max(R_MIN, inf gamma_l), sup gamma_r] for curves whose bounds are attained, and
    strictly inside that interval for tanh curves (bounds approached, never attained).
    """
    curve_top = draw(S.floats_in(*CURVE_TOP))
    smooth = draw(st.booleans())
    op = draw(S.smooth_plays(0.0, curve_top) if smooth else S.generalized_plays(lower=0.0, upper=curve_top))
    lo = max(R_MIN, op.left.range.inf)
    hi = op.right.range.sup
    if smooth:
        lo, hi = lo + 1e-3 * (hi - lo), hi - 1e-3 * (hi - lo)
    if not hi > lo:
        lo, hi = R_MIN, max(hi, 2 * R_MIN)
        cover("setting:degenerate-range")
    r = draw(S.signals(lo, hi))
    K = draw(S.gains(*K_RANGE))
    u0 = draw(S.floats_in(*U0_RANGE))
    w0 = draw(S.admissible_states(op, u0))
    return Scenario.make(op, r, K=K, u0=u0, w0=w0, t_end=t_end)
