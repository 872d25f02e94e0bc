"""The readings of the boundedness theorem (arXiv:2603.03891) and its strongest variant (docs/readings.md)."""

from __future__ import annotations

from hypothesis import strategies as st

from ... import strategies as S
from ...scenario import Scenario
from ..readings import (H_ALONG, H_ANY, H_CURVES, Check, Reading, Strongest, TheoremReadings, h_along_check,
                        h_curves_check, sup_input)
from .claims import Boundedness
from .strategies import K_RANGE, R_MIN, T_END, U0_RANGE


@st.composite
def curves_above_input(draw):
    """The as-stated setting where the curves' floor lies above the whole input: curves with values in
    [a, c], a > 0, a positive gap (memory), and a time-varying input in [R_MIN, < a]."""
    a = draw(S.floats_in(0.05, 2.0))
    c = a + draw(S.floats_in(0.2, 2.0))
    op = draw(S.generalized_plays(lower=a, upper=c, touching=False))
    r_hi = draw(S.floats_in(2 * R_MIN, 0.95 * a))
    r = draw(st.one_of(S.sines(R_MIN, r_hi), S.triangle_waves(R_MIN, r_hi), S.pl_signals(R_MIN, r_hi)))
    u0 = draw(S.floats_in(*U0_RANGE))
    return Scenario.make(op, r, K=draw(S.gains(*K_RANGE)), u0=u0, w0=draw(S.admissible_states(op, u0)), t_end=T_END)



STRONGEST = [
    Strongest(Boundedness(), avoid=("constant-H", "no-memory", "constant-input"),
              checks=(Check(H_CURVES, h_curves_check(sup_input)), Check(H_ALONG, h_along_check(sup_input))),
              readings=(H_ANY, H_CURVES, H_ALONG), strategy=curves_above_input()),
]

THEOREMS = [
    TheoremReadings("boundedness", [
        Reading("H", H_ANY, "H is any constant with 0 <= H(u(t)) <= H for all t (the claim takes the smallest, "
                "max(sup_t H(u(t)), R_inf^+))", decided_by="boundedness.as-stated"),
        Reading("H", H_CURVES, "H = sup gamma_l, the sup of the curves' range: the premise R_inf < H ties the "
                "input to the curves"),
        Reading("H", H_ALONG, "H = sup_t H(u(t)) along the solution: the premise asks R_inf < sup_t H(u(t))"),
    ], strongest="boundedness.strongest"),
]
