"""The texts of the periodic-input claims (arXiv:2603.03891, Theorem 3.6), composed from fragments.

Every range, horizon and count quoted is formatted from the constant the strategies or the
measurements use (``strategies``, ``horizons``, ``measurement``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

from ...dynamics.runs import GRID_N
from ...solvers.halving import MAX_STEPS
from ..base import Evaluation
from .horizons import FINITE_HORIZON, FINITE_PERIODS, M_MAX, N_MAX, N_MAX_SMOOTH, T_MAX_HORIZON, T_MAX_HORIZON_SMOOTH
from .measurement import FINITE_SCALE, SCALE_FACTOR
from .strategies import (DELTA_EXP, EDGE_DELTA_EXP, EDGE_SLOPES, GAINS, GAINS_SMOOTH, NS_R_RANGE, NS_U_RANGE,
                         R_RANGE, RHO_EDGE, RHO_FROZEN_TOUCHING, RHO_PLAYS, RHO_SUBHARMONIC, STRICT_SLOPES,
                         SUBHARMONIC_U_RANGE, T_HI, T_LO, U0_RANGE, WIDE_A, WIDE_C, WIDE_K, WIDE_SLOPES, WIDE_T)


def fmt_range(lo: float, hi: float) -> str:
    """[lo, hi] with the shortest float forms."""
    return f"[{lo:g}, {hi:g}]"


def _pow10(x: float) -> str:
    e = math.log10(x)
    return f"1e{int(e)}" if e == int(e) else f"{x:g}"


@dataclass(frozen=True)
class Texts:
    """What ``Claim.describe`` reports of one claim."""

    statement: str
    hypotheses: str
    reading: str
    quantity: str
    paper_ref: str
    rationale: str = ""
    bound: str = "0"


PAPER_REF = "Periodic-input theorem (the paper's Theorem 3.6; fifth theorem of 'Main Results')"
STATEMENT = (
    "Under Assumption 1, if r is T-periodic and bounded, the solution u of (1/K) u' + H(u) = r with "
    "u(0) = u0, H(u)(0) = w0 is T-periodic and stable."
)

# --- hypotheses --------------------------------------------------------------------------------
_GAINS = f"K in {fmt_range(*GAINS)} ({fmt_range(*GAINS_SMOOTH)} for tanh curves"
_PERIODS = f"periods in {fmt_range(T_LO, T_HI)}"
_DELTA = f"10^{DELTA_EXP[0]:g} to 10^{DELTA_EXP[1]:g}"
#: the initial states of each kind of case
ONE_STATE = f"any admissible (u0, w0), u0 in {fmt_range(*U0_RANGE)}"
TWO_STATES = (
    f"{ONE_STATE}; the second state the same u0 with another admissible memory, a perturbation of the first by "
    f"{_DELTA} in u and in the memory (clamped to the admissible interval), or another such state"
)
CANDIDATES = (
    "two candidate T-periodic states, any admissible: frozen-memory orbits (u0, mean r) or limits of the Poincare "
    f"iteration from admissible states with u0 in {fmt_range(*U0_RANGE)} (a candidate the method evaluated does not "
    "verify leaves the case undecided)"
)
PERTURBED_CANDIDATE = (
    "a candidate T-periodic state x_p (a frozen-memory orbit or a Poincare limit, any admissible; unverified: "
    f"undecided) and a second admissible state: x_p's u with another memory, x_p perturbed by {_DELTA} in u and "
    f"in the memory, or any admissible state with u0 in {fmt_range(*U0_RANGE)}"
)


def as_stated(states: str) -> str:
    """Assumption 1 and r T-periodic bounded, nothing else; ``states`` says which initial states."""
    return (
        "Assumption 1 and r T-periodic and bounded, nothing else: generalized plays with non-decreasing Lipschitz "
        "curves (piecewise linear, saturating or linearly extended, touching, separated or equal; or tanh curves); "
        "r a sine, a periodic triangle wave or a constant with an explicit period T (the Poincare period is "
        f"r.period: 2 pi/omega, the triangle's period, or the constant's drawn T), {_PERIODS}, values in "
        f"{fmt_range(*R_RANGE)} not tied to the curves; {_GAINS}, whose branches the reference solver integrates "
        f"numerically); {states}."
    )


def single_valued(curves: str, states: str) -> str:
    """gamma_l = gamma_r = gamma of the kind ``curves``."""
    return (
        "As stated, but gamma_l = gamma_r = gamma (H(u)(t) = gamma(u(t)), no memory): gamma " + curves + "; any "
        f"periodic r in {fmt_range(*R_RANGE)} ({_PERIODS}), {_GAINS}); {states}."
    )


SINGLE_VALUED_CURVES = "piecewise linear (flat pieces allowed) or tanh"
STRICT_CURVES = f"piecewise linear strictly increasing (slopes >= {STRICT_SLOPES[0]:g}) or tanh"


def numerical(states: str) -> str:
    """The numerical section's vector-memory models with inputs inside the curves' reach."""
    return (
        "The numerical section's vector-memory models (MSMA-like model, perturbed MSMA, Prandtl-Ishlinskii with or "
        "without saturation, KP operators); r a sine, triangle wave or constant with period in "
        f"{fmt_range(T_LO, T_HI)} and values in {fmt_range(*NS_R_RANGE)} inside [inf Gamma_l, sup Gamma_r] (the repaired boundedness "
        f"hypothesis, which the paper's Case 3 input satisfies), K in {fmt_range(*GAINS)}, {states}."
    )


NS_ONE_STATE = f"any admissible (u0, state vector), u0 in {fmt_range(*NS_U_RANGE)}"
NS_TWO_STATES = (
    f"{NS_ONE_STATE}; the second state the same u0 with another admissible state vector, a perturbation of the "
    f"first by {_DELTA} in u and in every entry (clamped), or another such state"
)


def reach(g: str) -> str:
    """The repaired boundedness hypothesis for the curves named g_l, g_r."""
    return f"some u_hi with {g}_r(u_hi) >= sup r and some u_lo with {g}_l(u_lo) <= inf r"


REPAIRED_BOUNDS = (
    f"  Added (the repaired boundedness hypothesis): {reach('gamma')} (r drawn inside [inf gamma_l, sup gamma_r])."
)


def wide_band(rho, extra: str = "") -> str:
    """The steep wide-band family with rho in ``rho``."""
    return (
        f"steep wide-band plays gamma_{{l,r}} = s (u +- a), s in {fmt_range(*WIDE_SLOPES)}, a = rho K T A with rho "
        f"in {fmt_range(*rho)}, inputs c + A sin or c +- A triangles, T in {fmt_range(*WIDE_T)}, A in "
        f"{fmt_range(*WIDE_A)}, |c| <= {WIDE_C:g}, K in {fmt_range(*WIDE_K)}{extra}"
    )


WIDE_BAND_NOTE = f"  Also drawn (a family inside the same hypotheses): {wide_band(RHO_PLAYS)}."


def ordered(memory: str) -> str:
    return f"u1(0) >= u2(0) and {memory}"


SCALAR_ORDER = ordered("w1(0) >= w2(0)")
VECTOR_ORDER = ordered("s1(0) >= s2(0) element-wise")

# --- readings ----------------------------------------------------------------------------------
DECIDE_PERIODIC = (
    "A T-periodic solution is established when the Poincare map of the full state returns to the same state "
    "within the method's error estimate; candidates (found by Poincare iteration of the reference solver, at most "
    f"{N_MAX} periods and {T_MAX_HORIZON:g} time units, {N_MAX_SMOOTH} and {T_MAX_HORIZON_SMOOTH:g} for tanh "
    "curves) are verified by the method evaluated."
)
_GRID = f"a {GRID_N}-point grid over up to {FINITE_PERIODS} periods"
_EVENTS = f"Measured on both solvers' events and {_GRID}"


def scale_note(state: bool = False, ratio: str = "violation / scale") -> str:
    """How the margin ratio is scaled (docs/claims/periodic.md, "Margin ratios")."""
    spread = "max|r - w| max(1, L_H)) (the state includes w)" if state else "max|r - w|)"
    return (
        f"  Margin ratio = {ratio} + 1 with scale = max({FINITE_SCALE:g}, {SCALE_FACTOR:g} K t_end {spread}: a "
        "violation is significant (stops the search) above 1e-3 scale, about "
        f"{Evaluation.CERTAINTY:g}x the Euler error estimate at the certification step h = t_end/"
        f"{_pow10(MAX_STEPS / 2)}, so that shrunk counterexamples stay certifiable."
    )


SCALE_NOTE = scale_note()
STATE_SCALE_NOTE = scale_note(state=True)
WITHOUT_MEMORY = "If gamma_l = gamma_r (H without memory)"
WITHOUT_MEMORY_RATIONALE = (
    "The proof's computation (1/2)(v^2)' = -K (H(u) - H(u_p)) v <= 0 needs (H(u)(t) - H(u_p)(t))(u - u_p) >= 0 "
    "pointwise in time, which holds when H(u)(t) = gamma(u(t)) with gamma non-decreasing, not with memory."
)

# --- existence ---------------------------------------------------------------------------------
EXISTENCE = Texts(
    paper_ref=PAPER_REF + ", proof (Poincare map + Brouwer)",
    statement="Under Assumption 1 and r T-periodic and bounded, (1/K) u' + H(u) = r has a T-periodic solution.",
    hypotheses=as_stated(ONE_STATE),
    reading=(
        "Existence of a T-periodic solution (u, w), i.e. a fixed point of the Poincare map of the state.  "
        "Refuted by a proven drift: if the mean of r over a period exceeds sup gamma_l (or is below inf gamma_r) "
        "then u(t + T) - u(t) >= K T delta > 0 for every solution, so none is periodic.  Confirmed when the "
        "Poincare iteration reaches a fixed point.  " + DECIDE_PERIODIC
    ),
    quantity="proven increment K T delta of |u| over every period (0 when a periodic solution is established)",
)
_CONFIRMED = "Confirmed when the Poincare iteration reaches a fixed point; otherwise undecided.  " + DECIDE_PERIODIC
EXISTENCE_REPAIRED = replace(
    EXISTENCE,
    hypotheses=as_stated(ONE_STATE) + REPAIRED_BOUNDS,
    statement=f"Under Assumption 1, r T-periodic and bounded, and {reach('gamma')}, there is a T-periodic solution "
              "(u_p, w_p).",
    rationale=(
        "As stated, the proof's 'boundedness of solutions (as in Theorem 2.2)' is not available: the hypotheses "
        "do not tie r to the curves and a drift rules out every periodic solution.  With the repaired "
        "boundedness hypothesis the interval [min(u_lo, u_hi), max(u_lo, u_hi)] is invariant (where u > u_hi, "
        "w >= gamma_r(u) >= sup r >= r, so u' <= 0; mirror below u_lo), hence so is the compact admissible set "
        "X = {(u, w): u in it, gamma_r(u) <= w <= gamma_l(u)}, a retract of a rectangle (w -> clamp).  The "
        "Poincare map of (u, w) is continuous on X (by (qw) and Gronwall) and maps X into itself, so Brouwer "
        "gives a fixed point.  The map must be that of the state (u, w): P(u0) of the paper depends on w0 too."
    ),
    reading=_CONFIRMED,
)
EXISTENCE_NUMERICAL = replace(
    EXISTENCE,
    hypotheses=numerical(NS_ONE_STATE),
    statement=f"Under Assumption 1, r T-periodic and bounded, and {reach('Gamma')}, there is a T-periodic "
              "solution: for vector memory a T-periodic (u_p, state vector).",
    rationale=(
        "The repaired existence statement for the numerical section's operators; the same Brouwer argument on "
        "the compact set {(u, s): u in the invariant interval, s_i in [gamma_r,i(u), gamma_l,i(u)]}."
    ),
    reading=_CONFIRMED,
)

# --- uniqueness --------------------------------------------------------------------------------
UNIQUENESS = Texts(
    paper_ref=PAPER_REF + ", proof ('the Lipschitz continuity of H implies that the fixed point is unique')",
    statement="Under Assumption 1 and r T-periodic and bounded, the T-periodic solution is unique.",
    hypotheses=as_stated(CANDIDATES) + WIDE_BAND_NOTE,
    reading=(
        "Two T-periodic solutions are equal iff their states at t = 0 are equal.  A case carries two candidate "
        "periodic states (frozen-memory orbits w = mean r, or limits of Poincare iteration from arbitrary "
        "admissible states); both are verified by the method evaluated and their distance is measured.  "
        + DECIDE_PERIODIC + STATE_SCALE_NOTE
    ),
    quantity="max(|u_a(0) - u_b(0)|, |w_a(0) - w_b(0)|) of two verified T-periodic solutions",
)
UNIQUENESS_OUTPUT = replace(
    UNIQUENESS,
    statement=(
        "Under Assumption 1 and r T-periodic and bounded, all T-periodic solutions have the same output "
        "w_p = H(u_p) (hence the same error e = r - w_p), although u_p need not be unique."
    ),
    rationale=(
        "As stated uniqueness fails: with memory a whole continuum of periodic solutions can exist (frozen memory "
        "w = mean r and any u0 whose oscillation K int (r - mean r) fits inside the band {gamma_r <= mean r <= "
        "gamma_l}); the proof's step 'Lipschitz continuity implies uniqueness' has no argument behind it.  "
        "Weakened conclusion (a conjecture, tested): the periodic output is unique.  Facts behind it: every "
        "periodic solution has mean w = mean r (integrate u' over a period); w increases only along gamma_r and "
        "decreases only along gamma_l, so a periodic solution touching neither has w constant = mean r."
    ),
    reading=("sup over one period of |w_a(t) - w_b(t)| for two verified T-periodic solutions.  " + DECIDE_PERIODIC
             + STATE_SCALE_NOTE),
    quantity="sup_{0<=t<=T} |w_a(t) - w_b(t)|",
    hypotheses=as_stated(CANDIDATES) + WIDE_BAND_NOTE + (
        f"  Further wide-band settings with rho in {fmt_range(*RHO_FROZEN_TOUCHING)}: one candidate a frozen-memory "
        "orbit, the other the limit of the iteration from the state just after a positive peak (on gamma_r at "
        "sup r)."
    ),
)
UNIQUENESS_SINGLE_VALUED = replace(
    UNIQUENESS,
    hypotheses=single_valued(STRICT_CURVES, CANDIDATES),
    statement=(
        "If gamma_l = gamma_r = gamma is strictly increasing (H without memory), r T-periodic and bounded, the "
        "T-periodic solution (when it exists) is unique."
    ),
    rationale=(
        "The paper's uniqueness argument works without memory: d = u1 - u2 obeys d' = -K (gamma(u1) - gamma(u2)), "
        "so |d| is nonincreasing and strictly decreasing while d != 0; two periodic solutions have |d| constant, "
        "hence d = 0."
    ),
    reading=("Two candidate periodic states from Poincare iteration of arbitrary states, both verified.  "
             + DECIDE_PERIODIC + STATE_SCALE_NOTE),
)

# --- all solutions periodic --------------------------------------------------------------------
ALL_SOLUTIONS = Texts(
    paper_ref=PAPER_REF + ", statement ('the solution ... is T-periodic')",
    statement="Under Assumption 1 and r T-periodic and bounded, the solution with any (u0, w0) is T-periodic.",
    hypotheses=as_stated(ONE_STATE),
    reading=(
        "Literal: the solution from the given (u0, w0) satisfies x(T) = x(0) for the state x = (u, w) (then x is "
        f"T-periodic because r is).  Refuted by |x(T) - x(0)| above {Evaluation.CERTAINTY:g}x the error estimate."
        + STATE_SCALE_NOTE
    ),
    quantity="|x(T) - x(0)| (state max-norm)",
)
_ASYMPTOTIC_READING = (
    f"Decided only from exact returns of the Poincare iteration (at most {N_MAX} periods / {T_MAX_HORIZON:g} time "
    "units): holds for the case when it reaches a T-periodic state; refuted when it reaches an exactly mT-periodic "
    f"state x (2 <= m <= {M_MAX}, |P^m(x) - x| within the error) with |P(x) - x| above {Evaluation.CERTAINTY:g}x the "
    "error -- the solution started at x is mT-periodic and not T-periodic, so it converges to no T-periodic "
    "solution (if |x(t) - y(t)| -> 0 with y T-periodic, mT-periodicity of both gives x = y); otherwise undecided."
    + STATE_SCALE_NOTE
)
ASYMPTOTICALLY_PERIODIC = Texts(
    paper_ref=PAPER_REF,
    hypotheses=as_stated(ONE_STATE) + REPAIRED_BOUNDS + (
        "  Also drawn (a family inside the same hypotheses): "
        + wide_band(RHO_SUBHARMONIC, ", started just after a positive peak (on gamma_r at sup r, whatever u0 that "
                                     f"is) or anywhere with u0 in {fmt_range(*SUBHARMONIC_U_RANGE)}") + "."
    ),
    statement=(
        "Under Assumption 1, r T-periodic and bounded and the repaired boundedness hypothesis, every solution "
        "converges to a T-periodic solution."
    ),
    rationale=(
        "As stated ('the solution is T-periodic') fails for every transient.  The weakened reading the paper's "
        "'stable' and its Fig. 5 steady states suggest: every solution is asymptotically T-periodic."
    ),
    reading=_ASYMPTOTIC_READING,
    quantity=("|P(x) - x| on an exactly mT-periodic state x reached by the iteration (0 when a T-periodic state "
              "is reached)"),
)
ASYMPTOTICALLY_PERIODIC_NUMERICAL = replace(
    ASYMPTOTICALLY_PERIODIC,
    hypotheses=numerical(NS_ONE_STATE),
    statement=(
        "For the numerical section's vector-memory operators, with r T-periodic inside the reach of the boundary "
        "curves, every solution converges to a T-periodic solution."
    ),
    rationale=(
        "The repaired (asymptotic) reading of 'the solution is T-periodic' for the models of the numerical "
        "section (the paper's Fig. 5 reports steady-state errors for them); the literal reading fails for every "
        "transient as for scalar memory."
    ),
)

# --- stability ---------------------------------------------------------------------------------
STABILITY = Texts(
    paper_ref=PAPER_REF + ", proof ('|v(t)| = |u(t) - u_p(t)| is nonincreasing over time')",
    statement=(
        "For any solution u and a T-periodic solution u_p (the proof takes u_p(0) = u(0) = u0), "
        "|u(t) - u_p(t)| is nonincreasing in t."
    ),
    reading=(
        "u_p: a verified T-periodic solution (frozen-memory orbit or Poincare limit); u: the solution from a second "
        "admissible state -- the same u0 with another memory (the proof's choice), a small perturbation of "
        f"(u_p(0), w_p(0)), or any state.  {_EVENTS}." + SCALE_NOTE
    ),
    hypotheses=as_stated(PERTURBED_CANDIDATE) + WIDE_BAND_NOTE,
    quantity="largest increase sup_{s<=t} (|u - u_p|(t) - |u - u_p|(s))",
)
STABILITY_SINGLE_VALUED = replace(
    STABILITY,
    hypotheses=single_valued(SINGLE_VALUED_CURVES, PERTURBED_CANDIDATE),
    statement=f"{WITHOUT_MEMORY}, |u(t) - u_p(t)| is nonincreasing for every solution u.",
    rationale=WITHOUT_MEMORY_RATIONALE,
)
_LYAPUNOV = (
    "T-periodic solution x_p = (u_p, w_p) is stable in the state: sup_t |x(t) - x_p(t)| <= max(1, L_H) "
    "|x(0) - x_p(0)| (max-norm), L_H the Lipschitz constant of the curves."
)
LYAPUNOV_STABILITY = Texts(
    paper_ref=PAPER_REF + ", statement ('... and stable'), in the state (u, w)",
    statement="A " + _LYAPUNOV,
    reading=(
        "Stability of the periodic solution in the state (u, w), in the quantitative (uniform, Lipschitz) form the "
        "proof's argument would give: |u - u_p| nonincreasing and (qw) bound |w - w_p| by max(|w(0) - w_p(0)|, "
        "L sup|u - u_p|).  Qualitative epsilon-delta Lyapunov stability has no rate and cannot be refuted by one "
        "finite run; details report the perturbation delta and the deviation reached (a growth from a small delta "
        "to O(1), as at the edge of a continuum of frozen-memory orbits, is what contradicts epsilon-delta "
        f"stability).  Sup over the horizon (up to {FINITE_PERIODS} periods) is a lower bound of the sup over "
        "t >= 0." + scale_note(state=True, ratio="excess / max(bound, scale)")
    ),
    hypotheses=as_stated(PERTURBED_CANDIDATE) + WIDE_BAND_NOTE + (
        "  Also drawn: frozen-memory orbits at an edge of their continuum (wide-band settings with slopes s in "
        f"{fmt_range(*EDGE_SLOPES)}, rho in {fmt_range(*RHO_EDGE)}) perturbed by delta in "
        f"{fmt_range(10.0 ** EDGE_DELTA_EXP[0], 10.0 ** EDGE_DELTA_EXP[1])} outward in u."
    ),
    quantity=("sup_t max(|u - u_p|, |w - w_p|) over the horizon (or its lower bound sup_t |u - u_p| when that is "
              "the more certain violation: w's error estimate is up to L_H times u's)"),
    bound="max(1, L_H) * max(|u(0) - u_p(0)|, |w(0) - w_p(0)|)",
)
LYAPUNOV_STABILITY_SINGLE_VALUED = replace(
    LYAPUNOV_STABILITY,
    hypotheses=single_valued(SINGLE_VALUED_CURVES, PERTURBED_CANDIDATE),
    statement=f"{WITHOUT_MEMORY}, a " + _LYAPUNOV,
    rationale=(
        "Without memory |u - u_p| is nonincreasing and |w - w_p| = |gamma(u) - gamma(u_p)| <= L |u - u_p|, "
        "so the state deviation never exceeds max(1, L) times the initial one."
    ),
)

# --- two solutions: contraction, monotonicity, Poincare map ------------------------------------
_CONTRACTION_READING = (
    f"Both initial states (u0, w0) arbitrary admissible.  {_EVENTS} (at most about {FINITE_HORIZON:g} time units, "
    "or one period)." + SCALE_NOTE
)
CONTRACTION = Texts(
    paper_ref=PAPER_REF + ", proof ('|w(t)| = |u1(t) - u2(t)| is nonincreasing in t')",
    statement="Two solutions u1, u2 with the same r (any initial states): |u1(t) - u2(t)| is nonincreasing.",
    hypotheses=as_stated(TWO_STATES),
    reading=_CONTRACTION_READING,
    quantity="largest increase sup_{s<=t} (|u1 - u2|(t) - |u1 - u2|(s))",
)
CONTRACTION_SINGLE_VALUED = replace(
    CONTRACTION,
    hypotheses=single_valued(SINGLE_VALUED_CURVES, TWO_STATES),
    statement=f"{WITHOUT_MEMORY}, |u1(t) - u2(t)| is nonincreasing for any two solutions.",
    rationale=WITHOUT_MEMORY_RATIONALE,
)
CONTRACTION_NUMERICAL = replace(
    CONTRACTION,
    hypotheses=numerical(NS_TWO_STATES),
    statement="For the numerical section's vector-memory operators, |u1(t) - u2(t)| is nonincreasing.",
    rationale="The proof's contraction step for the models of the numerical section.",
)
_ORDERED_READING = f"Measured up to the first grid time where u1 - u2 <= 0, over up to {FINITE_PERIODS} periods."


def _ordered_statement(order: str) -> str:
    return f"If {order}, then u1 - u2 is nonincreasing (and >= 0) up to the first time u1 = u2."


ORDERED_CONTRACTION = Texts(
    paper_ref=PAPER_REF + ", proof (contraction step), a version that holds with memory",
    hypotheses=as_stated(ONE_STATE + ", for both states") + f"  Initial states ordered: {SCALAR_ORDER}.",
    statement=_ordered_statement(SCALAR_ORDER),
    rationale=(
        "The contraction step fails with memory ((w1 - w2)(u1 - u2) < 0 is possible).  What survives: the "
        "generalized play is order preserving (w = clamp(w_prev, gamma_r(u), gamma_l(u)) is monotone in w_prev and "
        "u), so while u1 >= u2 the order w1 >= w2 persists and (u1 - u2)' = -K (w1 - w2) <= 0.  After u1 = u2 the "
        "order of u may reverse while w1 > w2 persists, and |u1 - u2| can grow again."
    ),
    reading=_ORDERED_READING + SCALE_NOTE,
    quantity="largest increase of u1 - u2 before its first zero",
)
ORDERED_CONTRACTION_NUMERICAL = replace(
    ORDERED_CONTRACTION,
    hypotheses=numerical(NS_ONE_STATE + ", for both states") + f"  Initial states ordered: {VECTOR_ORDER}.",
    statement=_ordered_statement(VECTOR_ORDER),
    rationale=(
        "Each element of a parallel connection is order preserving and H = offset + slope u + sum_i weights_i w_i "
        "with weights >= 0, so the same argument applies."
    ),
)
MONOTONICITY_STEP = Texts(
    paper_ref=PAPER_REF + ", proof ('-(H(u1(t)) - H(u2(t))) w(t) <= 0 by the monotonicity of H')",
    statement="Along two solutions with the same r: (H(u1)(t) - H(u2)(t)) (u1(t) - u2(t)) >= 0 for all t.",
    hypotheses=as_stated(TWO_STATES),
    reading=f"Both initial states arbitrary admissible; events plus {_GRID}." + STATE_SCALE_NOTE,
    quantity="-min_t (w1 - w2)(u1 - u2)",
)
MONOTONICITY_STEP_SINGLE_VALUED = replace(
    MONOTONICITY_STEP,
    hypotheses=single_valued(SINGLE_VALUED_CURVES, TWO_STATES),
    statement=f"{WITHOUT_MEMORY}: (H(u1)(t) - H(u2)(t))(u1(t) - u2(t)) >= 0.",
    rationale=(
        "H 'monotone' in the proof means pointwise monotone in u(t), true for a function gamma of u(t); a "
        "hysteresis operator is monotone only in the order sense (u1 >= u2 on [0, t] and w1(0) >= w2(0) imply "
        "w1 >= w2), and with different memories the product can be negative."
    ),
)
POINCARE_NONEXPANSIVE = Texts(
    paper_ref=PAPER_REF + ", proof ('|P(u1(0)) - P(u2(0))| <= |u1(0) - u2(0)|')",
    statement="The Poincare map P : u(0) -> u(T) satisfies |P(u1(0)) - P(u2(0))| <= |u1(0) - u2(0)|.",
    hypotheses=as_stated(TWO_STATES),
    reading=(
        "P(u(0)) = u(T) of the solution from (u(0), w(0)), any admissible memories.  With memory P is not a "
        "function of u(0) alone (u1(0) = u2(0) with different w0 gives different u(T)), which is what a violation "
        "with equal u(0) shows." + SCALE_NOTE
    ),
    quantity="|u1(T) - u2(T)| - |u1(0) - u2(0)|",
)
