"""Texts of the convergent-input claims (arXiv:2603.03891, "Theorem 3.5"), built from the strategies' constants.

One dict per claim (``LimitClaim.texts``); a claim inherits what its dict leaves out.
"""

from __future__ import annotations

from ..limit_measures import fmt_range
from .strategies import (INPUT_LO, K_MAX, K_MIN, OMEGA_MAX, PAPER_CASE_ODDS, PAPER_GAINS, R_MIN, R_TOP,
                         SIGNAL_KINDS, SUM_HI, SUM_LO, TRAIN_AMP_MAX, TRAIN_CASE_ODDS, TRAIN_CASE_ODDS_NUMERICAL,
                         TRAIN_DECAY_LO, TRAIN_PIECES)

INPUTS = (
    "Lipschitz inputs with lim r = R_inf > 0: constants, ramped steps and piecewise-linear inputs held at R_inf "
    f"after their last knot (values in {fmt_range(INPUT_LO, R_TOP)} before), sums of a ramped step and such an "
    f"input (values in {fmt_range(SUM_LO, SUM_HI)} before), and the Fig. 4 family (a1 = R_inf, "
    f"omega <= {OMEGA_MAX:g}, one draw in {len(SIGNAL_KINDS) + 1})"
)
HYPOTHESES = (
    "Generalized plays with non-decreasing Lipschitz curves (piecewise linear with flat segments, saturating or "
    f"linearly extended; tanh); {INPUTS}; R_inf free in {fmt_range(R_MIN, R_TOP)}, at a flat level or a knot "
    "value of a curve, or equal to H(u)(0); curves sharing a plateau at R_inf for the proof-interval claim; "
    f"K in {fmt_range(K_MIN, K_MAX)}; any admissible (u0, w0).  H = max(sup H(u(t)), next float above R_inf), "
    "so 0 < R_inf < H is just R_inf > 0.  Horizon: until r is constant, or the proven tail start of the "
    "Fig. 4 input."
)
BASE = {
    "paper_ref": "Convergent-input theorem (the paper's 'Theorem 3.5'), section Main Results",
    "statement": (
        "Under Assumption 1, if lim_{t -> inf} r(t) = R_inf with 0 < R_inf < H, the solution u(t) is stable; "
        "with u1 the biggest point where gamma_l(u) = R_inf and u2 the smallest point where gamma_r(u) = R_inf, "
        "the omega-limit set of u(t) is the set {u1, u2}."
    ),
    "hypotheses": HYPOTHESES,
}

# --- convergent-input-limit --------------------------------------------------------------------
LIMIT = {
    "reading": (
        "'The omega-limit set of u is {u1, u2}': set equality, measured by the Hausdorff distance between "
        "omega(u) and {u1, u2} (points that do not exist are left out; an empty {u1, u2} or an empty omega(u) "
        "against a non-empty one gives infinity).  omega(u) is decided by proof (docs/claims/convergent_input.md): "
        "a single point u* for inputs constant after a finite time and for the Fig. 4 family with a proven "
        "ascending tail, empty when u provably drifts; otherwise undecided."
    ),
    "quantity": "Hausdorff distance between omega(u) and {u1, u2}",
}
PAPER_K = ", ".join(f"{k:g}" for k in PAPER_GAINS)
NUMERICAL_HYPOTHESES = (
    "The numerical section's vector-memory models (MSMA-like default and perturbed, Prandtl-Ishlinskii, KP) "
    "with every admissible vector state and the convergent inputs of the as-stated claim; one case in "
    f"{PAPER_CASE_ODDS} is the paper's Fig. 4 case itself (MSMA model from u0 = 0 with H(u)(0) = 0, r the "
    f"Fig. 4 input, K in {{{PAPER_K}}}).  u1, u2 are defined with the summed boundary curves (Gamma_l, Gamma_r)."
)
LIMIT_NUMERICAL = {
    "paper_ref": "Convergent-input theorem applied to the numerical section's models (Fig. 4, Case 2)",
    "hypotheses": NUMERICAL_HYPOTHESES,
}


def repaired_statement(g: str) -> str:
    """The repaired statement with boundary curves named ``g`` ("gamma" or the summed "Gamma")."""
    return (
        f"Under Assumption 1 with lim r(t) = R_inf and inf {g}_l < R_inf < sup {g}_r, u is bounded and its "
        "omega-limit set is a non-empty compact interval contained in the equilibrium interval "
        f"[u_L, u_R] = {{u : {g}_r(u) <= R_inf <= {g}_l(u)}}, u_L = min{{{g}_l = R_inf}}, "
        f"u_R = max{{{g}_r = R_inf}}; it is a single point when r is constant after a finite time."
    )


def _trains(odds, where: str) -> str:
    """The hard cases' sentence: one case in ``odds`` is a sine train, on the operators ``where`` says."""
    return (
        f"  Hard cases (one case in {odds}): slowly converging oscillations r = R_inf + a_k sin(...) "
        f"(SineTrain: |a| <= {TRAIN_AMP_MAX:g}, a_k = a (k+1)^-decay with decay in [{TRAIN_DECAY_LO:g}, 1], "
        f"frequencies omega (k+1)^-chirp with chirp = decay (a sweep that never decays) or below, omega <= "
        f"{OMEGA_MAX:g}, 1 or 2 half periods per piece) on {where}; horizon {TRAIN_PIECES[0]} to "
        f"{TRAIN_PIECES[1]} pieces."
    )


TRAINS = _trains(TRAIN_CASE_ODDS, "plays with a flat exactly at level R_inf on gamma_l, gamma_r or both (swing a "
                 "fraction of the flat: u drifts along it) or on the other plays with a swing inside the equilibrium "
                 "interval")
TRAIN_READING = (
    "  Sine-train inputs never become constant: with eps = sup_{t >= T0} |r - R_inf| (T0 the start of the "
    "middle piece), H(u)(T0) inside [R_inf - eps, R_inf + eps] (checked with the error estimate; undecided "
    "otherwise) stays there, so u(t) lies in O(eps) = [u_L(R_inf - eps), u_R(R_inf + eps)] for all t >= T0, "
    "and O(eps) shrinks to [u_L, u_R] as eps -> 0.  Measured: how far the computed u on [T0, T] leaves "
    "O(eps), i.e. its distance from [u_L, u_R] beyond the proven allowance O(eps) \\ [u_L, u_R].  A late "
    "range that stays wide (>= a quarter of the swing 2 K |a|/omega in both halves of [T0, T]) with H(u) nearly "
    "fixed while the train's swing does not decay is counted as an interval omega-limit."
)
REPAIRED_LEVEL_INSIDE = "inf gamma_l < R_inf < sup gamma_r"
LEVEL_INSIDE = "inf Gamma_l < R_inf < sup Gamma_r"
LIMIT_REPAIRED = {
    "statement": repaired_statement("gamma"),
    "hypotheses": HYPOTHESES + f"  Only {REPAIRED_LEVEL_INSIDE}." + TRAINS,
    "rationale": (
        "The as-stated set equality cannot hold unless u1 = u2 (an omega-limit set of a bounded continuous "
        "trajectory is connected), and it fails even then for eventually-constant inputs that end at rest "
        "elsewhere in the equilibrium interval.  The proof actually shows that u cannot stay above u2 + eps or "
        "below u1 - eps -- but that step needs gamma_r to increase strictly beyond u2 (delta = gamma_r(u(t1)) - "
        "gamma_r(u2) > 0), which fails on a flat segment at level R_inf; the correct interval is [u_L, u_R].  "
        f"Added hypothesis: {REPAIRED_LEVEL_INSIDE}, which makes u bounded (beyond a point where "
        "gamma_r > R_inf, eventually w > r) -- without it u can drift and omega(u) is empty.  The omega-limit "
        "set need not be a point in general (r = R_inf + sin(log(1 + t))/(1 + t) moves a play inside its loop "
        "back and forth forever); only containment is claimed for general convergent inputs."
    ),
    "reading": (
        "omega(u) decided by proof as for the as-stated claim; the distance of its point to [u_L, u_R] is "
        "measured (infinity when u provably drifts)." + TRAIN_READING
    ),
    "quantity": "distance of omega(u) from [u_L, u_R] (inf if omega(u) is empty); for sine trains, the "
                "distance of u on [T0, T] from the band enclosure O(eps)",
}
LIMIT_NUMERICAL_REPAIRED = {
    "paper_ref": "Convergent-input theorem, numerical section's models "
                 "(repairs convergent-input-limit.numerical-section)",
    "statement": repaired_statement("Gamma") + "  (Gamma_l, Gamma_r: the summed boundary curves of the "
                                               "vector-memory model.)",
    "hypotheses": NUMERICAL_HYPOTHESES + f"  Only {LEVEL_INSIDE}." + _trains(TRAIN_CASE_ODDS_NUMERICAL, "the models"),
    "rationale": (
        "Repairs convergent-input-limit.numerical-section the same way as the scalar repair: with vector memory "
        "the limit depends on every element's state, but every rest point has Gamma_r(u) <= R_inf <= "
        "Gamma_l(u), so omega(u) lies in [U_L, U_R] of the summed curves."
    ),
}

# --- convergent-input-proof-interval -----------------------------------------------------------
PROOF_INTERVAL = {
    "paper_ref": "Convergent-input theorem, proof: 'the omega-limit set cannot lie outside (u1 - eps, u2 + eps)'",
    "statement": (
        "For every eps > 0 the omega-limit set of u lies in (u1 - eps, u2 + eps), i.e. omega(u) is contained in "
        "[u1, u2] (the proof's final step)."
    ),
    "reading": (
        "Containment in the intersection over eps, [u1, u2] (empty when u1 > u2); measured by "
        "max(u1 - u*, u* - u2, 0) for the proven single point u* of omega(u).  Cases where u1 or u2 does not "
        "exist (the proof presupposes them) or omega(u) is empty are undecided."
    ),
    "quantity": "max(u1 - u*, u* - u2, 0)",
}
