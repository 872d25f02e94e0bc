"""The claims of inequality (qw) and of the Lipschitz remark after it (arXiv:2603.03891).

``evaluate`` measures both outputs on the refined grid (``measurement.Measurement``) and compares
with the bound at every window end; ``method`` picks the clamp scan or the streaming evaluator.
"""

from __future__ import annotations

import numpy as np

from ... import strategies as S
from ..base import Claim, Evaluation
from . import statements as T
from .hypotheses import operator_case_violations
from .measurement import Measurement, qw_evaluation, worst_window_end
from .strategies import CENTER, CENTER_NUMERICAL, as_stated_plays, operator_cases


class _OperatorClaim(Claim):
    """Cases: ``operator_cases`` over the as-stated plays or (``numerical``) the numerical section's models."""

    numerical = False
    #: how the cases draw the initial states ("admissible", "any", "equal"), and how they are checked
    states = "admissible"
    checked_states = None
    lipschitz_curves = False

    def cases(self):
        if self.numerical:
            return operator_cases(S.numerical_section_operators(), center=CENTER_NUMERICAL, states=self.states)
        return operator_cases(as_stated_plays(), center=CENTER, states=self.states)

    def violated_hypotheses(self, case) -> list[str]:
        return operator_case_violations(case, states=self.checked_states or self.states,
                                        lipschitz=self.lipschitz_curves, numerical=self.numerical)


class LipschitzEstimate(T.QwTexts, _OperatorClaim):
    id = "lipschitz-estimate"
    variant = "as-stated"

    def evaluate(self, case, method="reference"):
        m = Measurement(case, method)
        start = np.abs(m.W1[m.j1] - m.W2[m.j1])
        return qw_evaluation(m, m.j1, m.j2, start)


class LipschitzEstimateNumerical(T.QwNumericalTexts, LipschitzEstimate):
    variant = "numerical-section"
    numerical = True


class LipschitzEstimateInitialData(T.InitialDataTexts, LipschitzEstimate):
    id = "lipschitz-estimate-initial-data"
    states = "any"

    def evaluate(self, case, method="reference"):
        m = Measurement(case, method)
        start = np.atleast_1d(np.abs(np.asarray(case.w01, float) - np.asarray(case.w02, float)))
        return qw_evaluation(m, 0, m.j2, start)


class OperatorLipschitz(T.LipschitzTexts, _OperatorClaim):
    id = "operator-lipschitz"
    variant = "as-stated"
    states = "equal"
    lipschitz_curves = True

    def constant(self, op) -> float:
        return max(op.left.lipschitz, op.right.lipschitz)

    def evaluate(self, case, method="reference"):
        m = Measurement(case, method)
        L = self.constant(m.op)
        lhs = np.maximum.accumulate(m.D)
        upper = m.envelope(0)
        h, _, _ = m.modulus_terms(0, m.t.size - 1, None, linear=True)
        rhs = L * h
        floor = 1e3 * m.rounding
        informative = rhs > floor  # where u1 = u2 on [0, T], lhs = rhs = 0 trivially
        k = worst_window_end(lhs, rhs, floor, informative)
        jmax = int(np.argmax(m.D[: k + 1]))
        return Evaluation(float(lhs[k]), float(rhs[k]), error_estimate=m.rounding,
                          scale=max(abs(float(rhs[k])), floor), t_violation=float(m.t[jmax]),
                          details={"T": float(m.t[k]), "L": L, "op_lipschitz": float(m.op.lipschitz),
                                   "sup_du": float(h[k]), "max_exact": bool(m.exact),
                                   "informative": bool(informative[k]), "sampling_gap": float(upper[k] - lhs[k])})


class OperatorLipschitzNumerical(T.LipschitzNumericalTexts, OperatorLipschitz):
    variant = "numerical-section"
    numerical = True
    #: the text asks one state vector for both inputs, not its admissibility
    checked_states = "equal-any"

    def constant(self, op) -> float:
        return float(op.lipschitz)
