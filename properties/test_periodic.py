"""Periodic-input theorem (the paper's Theorem 3.6): its statement and the steps of its proof.

Verdicts (readings: kpverify/claims/periodic/statements.py, docs/claims/periodic.md): existence refuted as
stated (a proven drift), holds with the repaired boundedness hypothesis (also for vector memory);
uniqueness refuted as stated and in the "unique periodic output" reading, holds without memory; "the
solution is T-periodic" refuted literally and asymptotically (exact 3T-periodic solutions), the
numerical-section asymptotic reading holds on the decided cases; stability, Lyapunov stability,
contraction, the monotonicity step and the Poincare map's nonexpansiveness refuted with memory, hold
without; the ordered contraction holds with memory.
"""

from conftest import check_holds, check_refuted


def periodic_profile(profile, refuted: bool = False) -> dict:
    """A fixed number of cases instead of the engine's budgets.

    These cases cost up to about 1 s each (Poincare iterations and solves with the
    reference solver), so the quick profile's work budget would evaluate only a
    handful of some claims; a fixed number of cases (a third of the profile's, at
    least 20 -- so that a "holds" rests on ``claim.min_decided`` = 10 decided cases
    although up to a third of the candidates stay undecided -- or 30 for refuted
    claims, whose search stops at the first violation) keeps the verdicts reproducible.
    """
    n = profile["max_examples"]
    return {"max_examples": max(30 if refuted else 20, n // 3), "time_budget": None}


def holds(key, profile):
    check_holds(key, periodic_profile(profile))


def refuted(key, profile):
    check_refuted(key, periodic_profile(profile, refuted=True))


# --- existence ----------------------------------------------------------------------------------
def test_existence_as_stated_is_refuted(profile):
    refuted("periodic-existence.as-stated", profile)


def test_existence_repaired_holds(profile):
    holds("periodic-existence.repaired", profile)


def test_existence_numerical_section_holds(profile):
    holds("periodic-existence.numerical-section", profile)


# --- uniqueness ---------------------------------------------------------------------------------
def test_uniqueness_as_stated_is_refuted(profile):
    refuted("periodic-uniqueness.as-stated", profile)


def test_uniqueness_of_the_periodic_output_is_refuted(profile):
    refuted("periodic-uniqueness.repaired", profile)


def test_uniqueness_without_memory_holds(profile):
    holds("periodic-uniqueness-single-valued.repaired", profile)


# --- every solution periodic --------------------------------------------------------------------
def test_all_solutions_periodic_as_stated_is_refuted(profile):
    refuted("periodic-all-solutions.as-stated", profile)


def test_all_solutions_asymptotically_periodic_is_refuted(profile):
    refuted("periodic-all-solutions.repaired", profile)


def test_all_solutions_asymptotically_periodic_numerical_section_holds(profile):
    holds("periodic-all-solutions.numerical-section", profile)


# --- stability ----------------------------------------------------------------------------------
def test_stability_as_stated_is_refuted(profile):
    refuted("periodic-stability.as-stated", profile)


def test_stability_without_memory_holds(profile):
    holds("periodic-stability.repaired", profile)


def test_lyapunov_stability_in_the_state_is_refuted(profile):
    refuted("periodic-lyapunov-stability.as-stated", profile)


def test_lyapunov_stability_without_memory_holds(profile):
    holds("periodic-lyapunov-stability.repaired", profile)


# --- contraction, monotonicity, Poincare map ------------------------------------------------------
def test_contraction_as_stated_is_refuted(profile):
    refuted("periodic-contraction.as-stated", profile)


def test_contraction_without_memory_holds(profile):
    holds("periodic-contraction.repaired", profile)


def test_contraction_numerical_section_is_refuted(profile):
    refuted("periodic-contraction.numerical-section", profile)


def test_ordered_contraction_holds(profile):
    holds("periodic-ordered-contraction.repaired", profile)


def test_ordered_contraction_numerical_section_holds(profile):
    holds("periodic-ordered-contraction.numerical-section", profile)


def test_monotonicity_step_as_stated_is_refuted(profile):
    refuted("monotonicity-step.as-stated", profile)


def test_monotonicity_step_without_memory_holds(profile):
    holds("monotonicity-step.repaired", profile)


def test_poincare_map_nonexpansive_is_refuted(profile):
    refuted("poincare-nonexpansive.as-stated", profile)
