"""The texts of the boundedness claims (one class per claim) and of the setting shared with the error bound."""

from __future__ import annotations

from .setting import GRID_N
from .strategies import K_RANGE, T_END

K_TEXT = f"K in [{K_RANGE[0]:g}, {K_RANGE[1]:g}]"
#: the theorems' common premise
PREMISE = "Under Assumption 1, if 0 <= H(u(t)) <= H and 0 < r(t) <= R_inf < H for all t >= 0"
#: the hypotheses of the error-bound theorem (the boundedness claims refer to them)
SETTING_HYPOTHESES = (
    "Generalized plays with non-decreasing Lipschitz curves (piecewise linear or tanh) with values in [0, c]; "
    "Lipschitz inputs (constants, ramped steps, sines, piecewise-linear, triangle waves) with values in (0, c']; "
    f"{K_TEXT}; any admissible (u0, w0); R_inf = sup r and H = max(sup_t H(u(t)), next float above R_inf) "
    f"(the smallest constants the statement allows); horizon {T_END:g}."
)
GRID_TEXT = f"at every solver event and on a {GRID_N}-point grid"

_AS_FOR = (
    f"As for the error bound: curves with values in [0, c], inputs with values in (0, c'], {K_TEXT}, any "
    "admissible (u0, w0), and the constants R_inf = sup r, H = max(sup H(u(t)), R_inf^+)"
)

_ADDED = "some u_hi has gamma_r(u_hi) >= R_inf and some u_lo has gamma_l(u_lo) <= inf_t r(t)"


class BoundednessTexts:
    paper_ref = "Boundedness theorem (the paper's 'Theorem 2.2' in one cross-reference)"
    statement = f"{PREMISE}, the solution u(t) is bounded for t >= 0, for any K > 0."
    hypotheses = f"{_AS_FOR}."
    reading = (
        "Bounded = sup_t |u(t)| < infinity over t in [0, infinity).  Decided by proof only: a proven drift "
        "(refutes) or an invariant interval (confirms); other cases are undecided."
    )
    quantity = "proven drift rate K*delta of u (at every t, or on average over every period of r)"
    bound = "0 (a bounded solution cannot drift)"


class BoundednessRepairedTexts(BoundednessTexts):
    hypotheses = f"{_AS_FOR}; added: {_ADDED}."
    rationale = (
        "The as-stated hypotheses do not tie r to the curves: with sup gamma_l < inf r the solution drifts to "
        f"+infinity (and with inf gamma_r > sup r to -infinity).  Added hypothesis: {_ADDED}.  Sharpened "
        "conclusion: u(t) stays in [min(u0, u_lo), max(u0, u_hi)] for all t, u_hi the first such point and u_lo the "
        "last."
    )
    reading = f"The explicit invariant interval is checked {GRID_TEXT}."
    quantity = "excursion of u beyond [min(u0, u_lo), max(u0, u_hi)]"
    bound = "0"
