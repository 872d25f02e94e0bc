"""The texts of the error-bound claims, one class per claim: the theorem, its sharper reading, its proof's step."""

from __future__ import annotations

from ..boundedness.statements import GRID_TEXT, PREMISE, SETTING_HYPOTHESES


def conclusion(bound: str) -> str:
    """The theorem with ``bound`` in place of the conclusion's R_inf + H."""
    return f"{PREMISE}, then |e(t)| <= {bound} for all t >= 0."


class ErrorBoundTexts:
    paper_ref = "Error-bound theorem (the paper's Theorem 3.7 in its own numbering)"
    statement = conclusion("R_inf + H")
    hypotheses = SETTING_HYPOTHESES
    reading = f"The bound is checked {GRID_TEXT} of the horizon."
    quantity = "max_t |e(t)|"
    bound = "R_inf + H"


class ErrorBoundSharpTexts(ErrorBoundTexts):
    statement = conclusion("max(R_inf, H)")
    rationale = (
        "A sharper reading of the same hypotheses: e = r - w lies in [r - H, r] within [-H, R_inf], "
        "so |e| <= max(R_inf, H) = H; the paper's R_inf + H is conservative by R_inf."
    )
    reading = "max(R_inf, H), attained in the limit when w = H and r -> 0."
    bound = "max(R_inf, H)"


class ProofStepTexts(ErrorBoundTexts):
    paper_ref = "Error-bound theorem, proof"
    statement = "|e(t)| <= max{|r(t) - gamma_l(u(t))|, |r(t) - gamma_r(u(t))|} (the proof's middle step)."
    reading = (
        "The proof writes H(u)(t) in [gamma_l(u(t)), gamma_r(u(t))], an interval with its ends swapped "
        "(gamma_r <= gamma_l); the inequality it draws holds for w in [gamma_r, gamma_l], which is what is tested."
    )
    quantity = "|e(t)| - max{|r - gamma_l(u)|, |r - gamma_r(u)|}"
    bound = "0"
