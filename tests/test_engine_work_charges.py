"""The engine charges the Python cost of drawing and measuring a case (kpverify.work.DRAW, CASE).

Without it a claim that solves nothing spends no work units, its budget never binds, and the audit's
wall time does not follow the profiles (arXiv:2603.03891's operator claims are such claims).
"""

from __future__ import annotations

from hypothesis import strategies as st

from kpverify import work
from kpverify.claims.base import Claim, Evaluation
from kpverify.engine import run_claim


class FreeClaim(Claim):
    """Cases cost no solver work; every other draw is rejected by the strategy."""

    id = "test-free"
    variant = "as-stated"

    def cases(self):
        return st.integers(0, 10**6).filter(lambda n: n % 2 == 0)

    def evaluate(self, case, method="reference"):
        return Evaluation(0.0, 1.0)


def test_a_case_without_solver_work_is_charged_its_draws_and_measurement():
    res = run_claim(FreeClaim(), max_examples=40, seed=3, work_budget=None)
    assert res.verdict == "holds" and res.cases == 40
    draws = (res.work_units - res.cases * work.CASE) / work.DRAW
    # every draw is charged, the rejected ones too: at least one per case, a whole number of them
    assert draws >= res.cases and abs(draws - round(draws)) < 1e-9


def test_the_work_budget_binds_for_claims_that_solve_nothing():
    per_case = work.DRAW + work.CASE
    res = run_claim(FreeClaim(), max_examples=10_000, seed=3, work_budget=25 * per_case)
    assert 5 <= res.cases <= 25
    assert "work budget" in res.reason


def test_the_charges_are_the_same_in_every_run():
    a = run_claim(FreeClaim(), max_examples=30, seed=11, work_budget=None)
    b = run_claim(FreeClaim(), max_examples=30, seed=11, work_budget=None)
    assert a.work_units == b.work_units and a.cases == b.cases
