"""The texts of the numerical-section claims (Figs. 3-5 of arXiv:2603.03891), built from the strategies' constants."""

from __future__ import annotations

from ...dynamics.passages import N_TAU, T0_STEP
from ...dynamics.poincare import M_MAX
from ...signals import SaturatingBurst
from .models import DEFAULT_MODEL, LOWER_RANGE, SLOPE_RANGE, WIDTH_RANGE, fig5_models, model_text
from .strategies import (ABOVE_FLAT, FIG3_GAIN_RANGE, FIG3_K2_MAX, FIG3_PAPER_GAINS, FIG4_GAIN_RANGE, FIG4_GAINS,
                         FIG4_HORIZON, FIG4_U0_RANGE, FIG5_AMPLITUDES, FIG5_GAINS, FIG5_HZ, FIG5_MAX_PERIODS)

VARIANT = "numerical-section"


def fmt_range(lo: float, hi: float) -> str:
    """[lo, hi] as a hypotheses text writes it."""
    return f"[{lo:g}, {hi:g}]"


def fmt_set(values) -> str:
    """{v1, v2, ...} in increasing order."""
    return "{" + ", ".join(f"{v:g}" for v in sorted(values)) + "}"


ILLUSTRATIVE = (
    "The paper's identified MSMA model is unpublished: the verdict is about the ILLUSTRATIVE MSMA-like "
    f"model MSMAModel() ({model_text(DEFAULT_MODEL)}) and its perturbations, not about the paper's model.  "
    "The audit also decides the sentence over a family of plausible models (three saturated plays, single "
    "saturated plays, Prandtl-Ishlinskii with and without a linear part): audit.json 'family', "
    "docs/claims/numerical_section.md.  "
)
MSMA_FAMILY = (
    "MSMA-like model family (default illustrative MSMAModel, widths/slopes perturbed, widths/slopes/lowers "
    f"perturbed; three elements, widths in {fmt_range(*WIDTH_RANGE)}, slopes in {fmt_range(*SLOPE_RANGE)}, "
    f"lowers in {fmt_range(*LOWER_RANGE)}, so lowers >= 0)"
)

# ----------------------------------------------------------------------------------------------- Fig. 3
FIG3_PAPER_REF = "Section 'Numerical Cases', Case 1 and Fig. 3 (step r = R = 2 at t = 0.1 s, K = 10 and 50)"
FIG3_STATEMENT = (
    "For a constant input r = R = 2 applied at t = 0.1 s the convergence is clearly in line with the "
    "constant-input theorem (Theorem 3.4), while the exponential convergence rate depends on the gain K."
)
FIG3_HYPOTHESES = (
    f"{MSMA_FAMILY}; r = Step(R, t0 = {T0_STEP:g}) from r = 0; R in (0, sup] attained by both summed boundary "
    "curves: the paper's R = 2, free, a flat level of Gamma_l or Gamma_r, a knot value (kink), the top level, "
    f"or {ABOVE_FLAT[0]:g} to {ABOVE_FLAT[1]:g} above a plateau of Gamma_r; u0 = 0 with every element on its "
    "gamma_r (H(0) = 0, the paper's start); gains K1 < K2 (two problems, the same step from the same state): "
    f"the paper's ({FIG3_PAPER_GAINS[0]:g}, {FIG3_PAPER_GAINS[1]:g}) or two draws log-uniform in "
    f"{fmt_range(*FIG3_GAIN_RANGE)} (coinciding draws: K2 = min(2 K1, {FIG3_K2_MAX:g})).  Horizon per K: the "
    f"closed-form entry time into the last piece + {N_TAU:g}/(K s)."
)
FIG3_READING = ILLUSTRATIVE + (
    "'In line with the constant-input theorem': the proven limit of u (from the computed state at t_end by the "
    "constant-input analysis, an enclosure that carries the method's error) is u2 = min{Gamma_r = R}, the "
    "theorem's point for an upward motion.  'Exponential convergence': the proven last regime is a piece of "
    "slope s > 0, on which e(t) = e_a exp(-K s (t - t_a)) exactly (s = 0, or a limit reached by rest, would "
    "fail).  'The rate depends on K': rate = K s with the same s for both gains, i.e. rate(K2)/rate(K1) = "
    "K2/K1 (the strong reading; it implies rate(K1) != rate(K2)).  The computed e(t) on the last piece is "
    "fitted (ln|e| vs t) and must decay at K s within a rigorous bound of the fit's error.  For R at a flat "
    "level the last piece is the ascending one below the plateau; at a kink it is the piece below the kink; "
    "for piecewise-linear curves the piece below u2 always has s > 0 (continuity), so no attainable R gives "
    "a non-exponential approach."
)
FIG3_QUANTITY = ("largest of: |lim u - u2|/max(1, |u2|); [last regime not exponential]; |rate(K2)/rate(K1) / "
                 "(K2/K1) - 1|; |fitted rate - K s|/(K s) (each with its own error; the binding part is reported)")

# ----------------------------------------------------------------------------------------------- Fig. 4
_B = SaturatingBurst.paper_fig4()
FIG4_PAPER_REF = "Section 'Numerical Cases', Case 2 and Fig. 4 (r -> R_inf = a1 = 2, K = 10 and 50)"
FIG4_STATEMENT = (
    "For r(t) = a1 t^n/(h^n + t^n) + a2/sqrt(2 pi sigma^2) exp(-(t - mu)^2/(2 sigma^2)) sin(omega t) "
    "-> R_inf = a1 the control error is apparently converging to zero, in accord with Theorem 3.5."
)
FIG4_HYPOTHESES = (
    f"{MSMA_FAMILY}; inputs: the paper's burst (n = {_B.n:g}, h = {_B.h:g}, a1 = {_B.a1:g}, a2 = {_B.a2:g}, "
    f"sigma = {_B.sigma:g}, mu = {_B.mu:g}, omega = {_B.omega:g}), the Fig. 4 family (kpverify.strategies.bursts) "
    "and eventually-constant inputs (ramped steps, piecewise-linear inputs held after their last knot), all with "
    "the limit in (0, sup Gamma_r] (attained by both summed curves: 0 < R_inf < H); K = "
    f"{' or '.join(f'{k:g}' for k in FIG4_GAINS)} or log-uniform in {fmt_range(*FIG4_GAIN_RANGE)}; the paper's "
    "initial state (u0 = 0, H(0) = 0) or any admissible vector state with u0 in "
    f"{fmt_range(*FIG4_U0_RANGE)}; horizon: {FIG4_HORIZON:g} s after r becomes constant ({FIG4_HORIZON:g} s for "
    "the bursts)."
)
FIG4_READING = ILLUSTRATIVE + (
    "'The control error is converging to zero': lim_{t -> inf} e(t) = 0, decided by proof only.  Inputs "
    "constant after t_b: the constant-input analysis of the computed state at t_end >= t_b (exponential on "
    "the last piece, rate K s, or an exact rest).  The Fig. 4 family: after the rigorous t_b of "
    "burst_tail_start (r' > 0, r < a1) e -> 0 from any state, by the monotonicity argument of "
    "burst_e_to_zero_proof; this needs no trajectory (the burst's own solver is seconds per case), so the "
    "method is not used for these cases.  e -> 0 fails only for a1 outside the attained range (a1 > 3: u "
    "drifts, e -> a1 - 3), which the hypotheses exclude."
)
FIG4_QUANTITY = "lim_{t -> inf} |e(t)| (proven)"

# ----------------------------------------------------------------------------------------------- Fig. 5
HIGH_PASS = (
    "A first-order high-pass |G(i omega)| A = A omega / sqrt(omega^2 + (k K)^2) (the linearised loop "
    "u' = K (r - k u)) is increasing in omega, decreasing in K and below A."
)
FIG5_PAPER_REF = "Section 'Numerical Cases', Case 3 and Fig. 5(a) (steady-state max|e| vs frequency, K = 10, 50)"
FIG5_STATEMENT = (
    "The obtained numerical results (steady-state max|e| against the input frequency, for K = 10 and 50) are "
    "qualitatively in accord with the approximative analysis based on linear transfer functions of [2] "
    "(cf. [2, Fig. 7])."
)
_AMPS = ", ".join(f"({a0:g}, {a:g})" for a0, a in FIG5_AMPLITUDES)
FIG5_HYPOTHESES = (
    f"MSMA-like model family (the default illustrative model and {len(fig5_models()) - 1} fixed perturbations of "
    f"widths, slopes or lowers); r = A0 + A sin(2 pi f t - pi/2) with (A0, A) in {{{_AMPS}}} (the first is the "
    f"paper's; all keep 0 < r < 3 = H); f in {fmt_set(FIG5_HZ)} Hz, K in {fmt_set(FIG5_GAINS)}; initial state "
    "u0 = 0, H(0) = 0 (the paper's start).  Steady state: the T- (or mT-, m <= "
    f"{M_MAX}) periodic orbit reached by Poincare iteration with the reference solver within {FIG5_MAX_PERIODS} "
    "periods, accepted when |P^m(x) - x| <= error + floor (else undecided), re-solved by the evaluating method "
    "over its m periods (it must return to x within that method's error); max|e| over those m periods."
)
FIG5_PAIR_FREQUENCY = "  Pairs: f1 < f2 at the same K, (A0, A) and model (two problems)."
FIG5_PAIR_GAIN = "  Pairs: K1 < K2 at the same f, (A0, A) and model (two problems)."
FIG5_READING_FREQUENCY = ILLUSTRATIVE + HIGH_PASS + (
    "  Reading (a): the steady-state max|e| is non-decreasing in the frequency at fixed K, A0, A and model: "
    "for f1 < f2, M(f1) <= M(f2).  (By the time scaling t -> K t, M depends on f/K only.)"
)
FIG5_READING_GAIN = ILLUSTRATIVE + HIGH_PASS + (
    "  Reading (b): the steady-state max|e| is non-increasing in K at fixed frequency, A0, A and model: for "
    "K1 < K2, M(K2) <= M(K1).  By the time scaling t -> K t, M(f, K) = F(f/K), so (b) is equivalent to (a) "
    "on the same range of f/K; it is kept as its own claim because the paper states both readings at once."
)
FIG5_READING_AMPLITUDE = ILLUSTRATIVE + HIGH_PASS + (
    "  Reading (c): the steady-state max|e| stays at or below the input amplitude A (a high-pass gain "
    "never exceeds 1)."
)
FIG5_QUANTITY_FREQUENCY = "M(f1) - M(f2) for f1 < f2 (steady-state max|e|)"
FIG5_QUANTITY_GAIN = "M(K2) - M(K1) for K1 < K2 (steady-state max|e|)"
FIG5_QUANTITY_AMPLITUDE = "steady-state max|e|"
