"""Numerical section (Figs. 3-5) on the ILLUSTRATIVE MSMA-like model family (the paper's model is unpublished).

Verdicts (see kpverify/claims/numerical_section/ and docs/claims/numerical_section.md for the readings):
* Fig. 3, exponential convergence to u2 with rate K s (rate ratio K2/K1): holds;
* Fig. 4, e -> 0 for r -> R_inf (the Fig. 4 family by proof, eventually-constant inputs from the final
  state): holds;
* Fig. 5, "qualitatively in accord with the linear high-pass analysis": all three readings refuted --
  steady-state max|e| is not monotone in f (1.1621 at 1 Hz > 1.0000 at 5 Hz, K = 10), not monotone in K
  (5 Hz: 1.0000 at K = 10 < 1.1621 at K = 50) and exceeds the amplitude A = 1 (1.1621 at 1 Hz, K = 10).
"""

from conftest import check_holds, check_refuted


def fixed_profile(profile, refuted: bool = False) -> dict:
    """The profile's number of cases without the engine's time budget.

    Fig. 3 cases cost ~15-30 ms to evaluate and ~20 ms to draw, Fig. 5 steady states 0.1-7 s (Poincare
    iterations with the reference solver).  When the time budget ends a search, Hypothesis may raise
    FlakyFailure on replaying an earlier case (an engine issue, reported); a fixed number of cases avoids it.
    The Fig. 5 searches stop at their first (certified) violation.
    """
    n = profile["max_examples"]
    return {"max_examples": max(5, n // 3) if refuted else n, "time_budget": None}


def test_fig3_exponential_convergence_holds(profile):
    check_holds("fig3-exponential-convergence.numerical-section", fixed_profile(profile))


def test_fig4_error_converges_to_zero_holds(profile):
    check_holds("fig4-error-converges-to-zero.numerical-section", fixed_profile(profile))


def test_fig5_monotone_in_frequency_is_refuted(profile):
    check_refuted("fig5-monotone-in-frequency.numerical-section", fixed_profile(profile, refuted=True))


def test_fig5_monotone_in_gain_is_refuted(profile):
    check_refuted("fig5-monotone-in-gain.numerical-section", fixed_profile(profile, refuted=True))


def test_fig5_below_amplitude_is_refuted(profile):
    check_refuted("fig5-below-amplitude.numerical-section", fixed_profile(profile, refuted=True))
