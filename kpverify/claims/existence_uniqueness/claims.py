"""The existence-uniqueness claims: independent solvers converge to one trajectory (arXiv:2603.03891)."""

from __future__ import annotations

from ... import strategies as S
from ..base import Claim
from . import statements as T
from .convergence import convergence_evaluation
from .hypotheses import cauchy_problem_violations
from .strategies import R_RANGE, R_RANGE_NUMERICAL, U0_RANGE, U0_RANGE_NUMERICAL, as_stated_ops, cauchy_problems


class ExistenceUniqueness(T.ExistenceTexts, Claim):
    id = "existence-uniqueness"
    variant = "as-stated"
    #: input values and u0 the hypotheses state
    r_range = R_RANGE
    u0_range = U0_RANGE
    numerical = False

    def operators(self):
        """The strategy of the operators H the claim quantifies over."""
        return as_stated_ops()

    def cases(self):
        return cauchy_problems(self.operators(), *self.r_range, *self.u0_range)

    def evaluate(self, case, method="reference"):
        return convergence_evaluation(case, method)

    def violated_hypotheses(self, case) -> list[str]:
        return cauchy_problem_violations(case, self.r_range, self.u0_range, numerical=self.numerical)


class ExistenceUniquenessNumerical(T.ExistenceNumericalTexts, ExistenceUniqueness):
    variant = "numerical-section"
    r_range = R_RANGE_NUMERICAL
    u0_range = U0_RANGE_NUMERICAL
    numerical = True

    def operators(self):
        return S.numerical_section_operators()
