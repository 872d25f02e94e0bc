"""The texts of the existence-uniqueness claims, one class per claim; the numbers are the check's constants."""

from __future__ import annotations

from ..base import Evaluation
from ..lipschitz_estimate.statements import num
from .convergence import N_COMPARE, ORDER, SETTLE
from .steps import DYN, N_COARSE, N_MAX, RESOLVE, T_MAX
from .strategies import K_RANGE, R_RANGE, R_RANGE_NUMERICAL, STEP_T0_MAX, U0_RANGE, U0_RANGE_NUMERICAL


def interval(lo: float, hi: float) -> str:
    """[lo, hi] as the texts write it."""
    return f"[{num(lo)}, {num(hi)}]"


_C = f"{Evaluation.CERTAINTY:g}"
_HORIZON = f"horizon min({T_MAX:g}, {DYN:g}/(K L), {N_MAX} tau_r/{RESOLVE:g})"
_K = f"K log-uniform in {interval(*K_RANGE)}"
#: comparison points of the coarse grid at the default step count
_POINTS = N_COARSE // max(1, N_COARSE // N_COMPARE) + 1


class ExistenceTexts:
    paper_ref = "Existence-uniqueness theorem (first theorem of 'Main Results'; the paper's Theorem 3.2)"
    statement = (
        "Under Assumption 1 (gamma_l, gamma_r non-decreasing and Lipschitz, r Lipschitz), for any K > 0 and "
        "initial conditions u(0) = u0, H(u)(0) = w0, the Cauchy problem (1/K) u' + H(u) = r has exactly one "
        "solution."
    )
    hypotheses = (
        "Generalized plays with Lipschitz piecewise-linear curves (flats, saturation, steep/shallow slopes, touching, "
        f"linear extension) and tanh curves; Lipschitz inputs (constants, ramped steps starting to rise by "
        f"t = {STEP_T0_MAX:g}, sines, piecewise-linear, triangle waves; not the Fig.-4 bursts, whose reference "
        f"solution takes seconds) with values in {interval(*R_RANGE)}; {_K} (and 10, 50); "
        f"u0 in {interval(*U0_RANGE)}, w0 admissible (on gamma_r, gamma_l, inside); {_HORIZON}."
    )
    reading = (
        "Existence and uniqueness shown numerically as convergence of independent solvers to one trajectory: "
        f"forward Euler at h, h/2, h/4 (h = min(t_end/{N_COARSE}, tau_r/{RESOLVE:g}), tau_r = (max r - min r)/Lip r, "
        f"so that K L h <= {DYN / N_COARSE:g} and the steps resolve the input) against the event-driven reference "
        f"solution, max over ~{_POINTS} points of the coarse Euler grid (without those within {SETTLE:g} coarse steps "
        "after a regime switch of the reference solution, where Euler's error depends on the grid phase at the "
        f"switch); the errors must decrease with observed order >= {ORDER:g} "
        f"(E(h/4) <= 4^-{ORDER:g} E(h) + {_C} err, violated beyond another {_C} err; err = reference error estimate + "
        "Euler rounding).  Non-uniqueness (or a solver converging to "
        "another trajectory) would keep E(h/4) near E(h).  Independent method: Euler's own Cauchy differences "
        f"|u_{{h/2}} - u_{{h/4}}| <= 2^-{ORDER:g} |u_h - u_{{h/2}}| + {_C} rounding."
    )
    quantity = "E(h/4) = max |u_euler(h/4) - u_ref|"
    bound = f"4^-{ORDER:g} E(h) + {_C} err (observed order >= {ORDER:g})"


class ExistenceNumericalTexts(ExistenceTexts):
    statement = (
        "The Cauchy problem with the numerical section's vector-memory operators (MSMA-like model, PI, KP) has "
        "exactly one solution for any K > 0 and admissible initial data."
    )
    hypotheses = (
        "MSMA-like model (default and perturbed), PI (saturated or not), KP operators; Lipschitz inputs with values "
        f"in {interval(*R_RANGE_NUMERICAL)} (unipolar, as in the paper); K in {interval(*K_RANGE)}; "
        f"u0 in {interval(*U0_RANGE_NUMERICAL)}; admissible element states; {_HORIZON}."
    )
