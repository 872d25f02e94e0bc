"""Texts of the constant-input claims (arXiv:2603.03891, "Theorem 3.4"), built from the strategies' constants.

One dict per claim (``LimitClaim.texts``); a claim inherits what its dict leaves out.
"""

from __future__ import annotations

from ..limit_measures import fmt_range
from .strategies import GAP_FRACTION, K_MAX, K_MIN, PERTURBATION, R_MIN, R_TOP, T_END, U0_SHIFT

GAINS = f"K in {fmt_range(K_MIN, K_MAX)}"
HYPOTHESES = (
    "Generalized plays with non-decreasing Lipschitz curves: piecewise linear (flat segments, saturating or "
    "linearly extended, touching or separated, curves sharing a plateau) and tanh (bounds never attained); "
    f"r = R with R > 0 drawn free in {fmt_range(R_MIN, R_TOP)}, at the initial output (w0 = R), at a flat level "
    f"or a knot value of a curve, or at gamma_l(u0), gamma_r(u0); {GAINS}; any admissible (u0, w0).  "
    "H = max(sup_t H(u(t)), next float above R), the smallest constant allowed, so 0 < R < H is just R > 0.  "
    f"Horizon {T_END:g}, shorter for tanh curves (the limit is decided by proof)."
)
BASE = {
    "paper_ref": "Constant-input theorem (the paper's 'Theorem 3.4'), section Main Results",
    "statement": (
        "Under Assumption 1, if r(t) = R for t >= 0 with 0 < R < H, the solution u(t) is stable; with u1 the "
        "highest u with gamma_l(u) = R and u2 the smallest u with gamma_r(u) = R, the solution converges, "
        "depending on the initial conditions, to u_* in {u1, u2}."
    ),
    "hypotheses": HYPOTHESES,
}

# --- constant-input-limit ----------------------------------------------------------------------
LIMIT_READING = (
    "'Converges to u_* from the set {u1, u2}': lim u(t) exists, is finite and equals u1 or u2 (u1, u2 that do "
    "not exist are left out of the set; an empty set or a divergent u violates).  The limit is decided by "
    "proof: exact rest (e = 0), the closed-form last regime on a piecewise-linear branch, monotone "
    "convergence to the first zero of R - phi for tanh curves, or a proven drift."
)
LIMIT = {"reading": LIMIT_READING, "quantity": "distance from lim u(t) to {u1, u2} (inf when u diverges)"}
NUMERICAL_HYPOTHESES = (
    "The numerical section's vector-memory models: the MSMA-like model (default and perturbed), "
    "Prandtl-Ishlinskii (saturated or not) and KP operators; every admissible vector state (per element on "
    "gamma_r,i, gamma_l,i or inside; all on gamma_r,i; all on gamma_l,i); R > 0 as for the as-stated claim; "
    f"{GAINS}.  u1, u2 are defined with the summed boundary curves (Gamma_l, Gamma_r) = "
    "op.boundary_curves(), between which the output always lies."
)
LIMIT_NUMERICAL = {
    "paper_ref": "Constant-input theorem applied to the numerical section's models (Fig. 3, Case 1)",
    "hypotheses": NUMERICAL_HYPOTHESES,
    "reading": LIMIT_READING + "  u1 = max{Gamma_l = R}, u2 = min{Gamma_r = R}.",
}
LIMIT_REPAIRED = {
    "statement": (
        "Under Assumption 1 with r = R > 0 and an admissible initial state (u0, w0): if w0 > R, u(t) -> u1 = "
        "max{u : gamma_l(u) = R} when gamma_l attains R, else u(t) -> -infinity; if w0 < R, u(t) -> u2 = "
        "min{u : gamma_r(u) = R} when gamma_r attains R, else u(t) -> +infinity; if w0 = R, u(t) = u0 for all t "
        "(an equilibrium that need not be u1 or u2: any u0 with gamma_r(u0) <= R <= gamma_l(u0))."
    ),
    "rationale": (
        "The as-stated conclusion fails in two ways: (a) w0 = R is an exact equilibrium u = u0, and u0 ranges "
        "over the whole interval [u_L, u_R] = {gamma_r(u) <= R <= gamma_l(u)}, not just {u1, u2}; (b) when the "
        "curve in the direction of motion does not attain R (saturating below R, tanh curves approaching R) u "
        "drifts to infinity.  The repair says which point is the limit (the sign of w0 - R selects it) and "
        "replaces the missing points by the proven drift.  Approach to u1/u2 is exponential for piecewise-linear "
        "curves (rate K times the slope of the curve just beyond the limit) and never completes in finite time."
    ),
    "reading": "lim u(t) (proven as for the as-stated claim) equals the predicted point or infinity.",
    "quantity": "|lim u(t) - predicted limit| (0 for equal infinities)",
}

# --- constant-input-limit-numerical.repaired ---------------------------------------------------
LEVEL_INSIDE = "inf Gamma_l < R < sup Gamma_r"
LIMIT_NUMERICAL_REPAIRED = {
    "paper_ref": "Constant-input theorem, numerical section's models (repairs constant-input-limit.numerical-section)",
    "statement": (
        "For the numerical section's vector-memory models (output sum of generalized plays, summed boundary "
        f"curves Gamma_l, Gamma_r), r = R with {LEVEL_INSIDE}, and an admissible state with output w0: "
        "u(t) -> u* with u* = u0 if w0 = R; u* in [U1, min(u0, U_R)] if w0 > R, and u* = U1 when every element "
        "starts on its gamma_l,i; u* in [max(u0, U_L), U2] if w0 < R, and u* = U2 when every element starts on "
        "its gamma_r,i (the paper's initial state H(u0) = Gamma_r(u0)).  U1 = max{Gamma_l = R}, "
        "U2 = min{Gamma_r = R}, [U_L, U_R] = {Gamma_r <= R <= Gamma_l}."
    ),
    "hypotheses": NUMERICAL_HYPOTHESES + f"  Only {LEVEL_INSIDE}.",
    "rationale": (
        "With vector memory the descending branch is sum_i min(gamma_l,i, w_i) <= Gamma_l and the ascending one "
        "sum_i max(gamma_r,i, w_i) >= Gamma_r, so the crossing with R lies between u0 and U1 (resp. U2), and it "
        "is U1 (U2) only when the branch is Gamma_l (Gamma_r), i.e. every element starts on that curve; "
        "elements that start inside their loop stop u earlier.  As for scalar memory, w0 = R is an equilibrium.  "
        f"Added hypothesis {LEVEL_INSIDE}: the level is attained by both summed curves (else u may drift)."
    ),
    "reading": "lim u(t) (proven from the branch through the vector state) lies in the predicted interval.",
    "quantity": "distance of lim u(t) from the predicted interval",
}

# --- constant-input-stability ------------------------------------------------------------------
STABILITY = {
    "statement": "Under the constant-input theorem's hypotheses the solution u(t) is stable.",
    "hypotheses": HYPOTHESES + "  A second admissible initial state near (u0, w0).",
    "reading": (
        "Lyapunov stability of the solution in the state (u, w): for every eps > 0 there is delta > 0 such that "
        "solutions from admissible initial states within delta of (u0, w0) stay within eps of u(t) for all "
        "t >= 0.  Tested through a necessary condition, continuity of the limit map (u0, w0) -> lim u(t): the "
        "second initial state is (u0, w0 +- delta) (u0 moved by O(delta) when w0 +- delta is not admissible at "
        f"u0), delta = {PERTURBATION:g} max(1, |w0|).  For a generalized play the proven limit depends on the "
        "state only through sign(w - R) (and u0 when w = R), so the measured jump is the same for every smaller "
        "delta: it is lim_{delta -> 0} |lim u_delta - lim u| exactly.  Cases where both solutions diverge are "
        "undecided (the limit map says nothing there)."
    ),
    "quantity": "|lim u_perturbed - lim u| (the jump of the limit map)",
}
ATTAINED = "w0 != R with R attained by the curve in the direction of motion"
SAME_SIDE = "w0' - R of the sign of w0 - R"
STABILITY_REPAIRED = {
    "statement": (
        "Under Assumption 1 with r = R > 0 and w0 != R, and R attained by gamma_l (if w0 > R) resp. gamma_r "
        "(if w0 < R): every admissible initial state (u0', w0') with w0' - R of the sign of w0 - R has the same "
        "limit, lim u = u1 resp. u2; in particular the limit map is locally constant at (u0, w0).  At w0 = R "
        "the limit map jumps by max(u0 - u1 [if u0 >= u1], u2 - u0 [if u0 <= u2]), which vanishes only when "
        "u1 = u0 = u2 (or when no nearby admissible state lies on the far side of R)."
    ),
    "rationale": (
        "The as-stated 'stable' fails at the equilibria w0 = R with u0 not in {u1, u2}: an arbitrarily small "
        f"increase of w0 sends u to u1, a decrease to u2.  Added hypothesis: {ATTAINED} (so the limit exists).  "
        f"Tested with perturbations of w0 up to {GAP_FRACTION:g} times the distance |w0 - R| (not only small "
        f"ones), with the u0 shifts admissibility needs or u0 shifted by up to {U0_SHIFT:g} (w0 projected onto "
        "the admissible interval, kept on the same side of R)."
    ),
    "reading": "The limit map is constant on the side of R that (u0, w0) lies on (limits decided by proof).",
    "hypotheses": HYPOTHESES + f"  A second admissible initial state with {SAME_SIDE}.  Only {ATTAINED}.",
}
