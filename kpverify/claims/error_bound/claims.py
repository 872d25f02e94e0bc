"""The error-bound claims: |e(t)| <= R_inf + H, the sharper max(R_inf, H), and the proof's middle step."""

from __future__ import annotations

import numpy as np

from ..base import Claim, Evaluation
from ..boundedness.setting import run_setting, setting_violations
from ..boundedness.strategies import bounded_setting_scenarios
from . import statements as T


class _ErrorBoundBase(Claim):
    """The cases and hypotheses of the boundedness theorem's setting."""

    variant = "as-stated"
    #: the quick profile's work budget buys 9 cases at horizon 20 (all decided): one case of slack
    min_decided = 8

    def cases(self):
        return bounded_setting_scenarios()

    def violated_hypotheses(self, case) -> list[str]:
        return setting_violations(case)


class ErrorBound(T.ErrorBoundTexts, _ErrorBoundBase):
    id = "error-bound"

    def limit(self, R_inf: float, H: float) -> float:
        """The bound of |e| for the edge constants."""
        return R_inf + H

    def evaluate(self, case, method="reference"):
        run = run_setting(case, method)
        run.require_hypotheses()
        e = run.e
        i = int(np.argmax(np.abs(e)))
        return Evaluation(float(abs(e[i])), self.limit(run.R_inf, run.H), error_estimate=run.sol.error_estimate,
                          t_violation=float(run.t[i]), details={"R_inf": run.R_inf, "H": run.H})


class ErrorBoundSharp(T.ErrorBoundSharpTexts, ErrorBound):
    id = "error-bound-sharp"

    def limit(self, R_inf: float, H: float) -> float:
        return max(R_inf, H)


class ErrorBoundProofStep(T.ProofStepTexts, _ErrorBoundBase):
    id = "error-bound-proof-step"

    def evaluate(self, case, method="reference"):
        run = run_setting(case, method)
        op, t, u = run.op, run.t, run.u
        rt = np.asarray(run.r(t))
        bound = np.maximum(np.abs(rt - op.left(u)), np.abs(rt - op.right(u)))
        gap = np.abs(run.e) - bound
        i = int(np.argmax(gap))
        return Evaluation(float(gap[i]), 0.0, error_estimate=run.sol.error_estimate * (1 + op.lipschitz),
                          scale=max(1.0, float(bound[i])), t_violation=float(t[i]))
