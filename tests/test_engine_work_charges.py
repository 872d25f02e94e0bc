"""The engine charges the Python cost of drawing and measuring a case (kpverify.work.DRAW, CASE).

Without it a claim that solves nothing spends no work units, its budget never binds, and the audit's
wall time does not follow the profiles (arXiv:2603.03891's operator claims are such claims).
"""

from __future__ import annotations

from hypothesis import assume
from hypothesis import strategies as st

from kpverify import work
from kpverify.claims.base import Claim, Evaluation
from kpverify.engine import run_claim


#: every draw FreeClaim's strategy makes, the rejected ones included
DRAWS: list = []


@st.composite
def _even(draw):
    n = draw(st.integers(0, 10**6))
    DRAWS.append(n)
    assume(n % 2 == 0)  # an odd draw is rejected: no case, but a draw
    return n


class FreeClaim(Claim):
    """Cases cost no solver work; every odd draw is rejected by the strategy."""

    id = "test-free"
    variant = "as-stated"

    def cases(self):
        return _even()

    def evaluate(self, case, method="reference"):
        return Evaluation(0.0, 1.0)


def test_a_case_without_solver_work_is_charged_its_draws_and_measurement():
    DRAWS.clear()
    res = run_claim(FreeClaim(), max_examples=40, seed=3, work_budget=None)
    assert res.verdict == "holds" and res.cases == 40
    draws = (res.work_units - res.cases * work.CASE) / work.DRAW
    rejected = sum(1 for n in DRAWS if n % 2)
    # every draw is charged, the rejected ones too
    assert rejected > 0 and draws == len(DRAWS) == res.cases + rejected


def test_the_work_budget_binds_for_claims_that_solve_nothing():
    per_case = work.DRAW + work.CASE
    res = run_claim(FreeClaim(), max_examples=10_000, seed=3, work_budget=25 * per_case)
    assert 5 <= res.cases <= 25
    assert "work budget" in res.reason


def test_the_charges_are_the_same_in_every_run():
    a = run_claim(FreeClaim(), max_examples=30, seed=11, work_budget=None)
    b = run_claim(FreeClaim(), max_examples=30, seed=11, work_budget=None)
    assert a.work_units == b.work_units and a.cases == b.cases
