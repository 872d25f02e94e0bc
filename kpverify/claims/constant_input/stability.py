"""The constant-input stability claims (arXiv:2603.03891, "Theorem 3.4": "the solution is stable")."""

from __future__ import annotations

import math

from ...coverage import cover
from ..base import Undecided
from ..limit_measures import measured, same_limit_gap, state_violations
from . import statements as T
from .limit import ConstantInputClaim
from .measurement import output_at_start, predicted_limit, proven_limit
from .strategies import PERTURBATION, perturbed_cases


class ConstantInputStability(ConstantInputClaim):
    id = "constant-input-stability"
    variant = "as-stated"
    texts = T.STABILITY

    def cases(self):
        return perturbed_cases()

    def input_violations(self, case, op, r) -> list[str]:
        found = super().input_violations(case, op, r)
        if case.second is None:
            return found + ["a second initial state"]
        return found + state_violations(op, case.second.u0, case.second.w0, "(u0', w0')")

    def evaluate(self, case, method="reference"):
        R = float(case.build()[1].value)
        lims = []
        err = 0.0
        for which in (0, 1):
            lim, sol = proven_limit(case, method, which)
            err = max(err, float(sol.error_estimate))
            lims.append(lim)
        a, b = lims
        if a.kind == "diverge" and b.kind == "diverge":
            raise Undecided("both solutions diverge")
        cover(f"stability:{a.kind}->{b.kind}")
        lhs = same_limit_gap(a.value, b.value)
        pert = max(abs(case.second.u0 - case.initial.u0), PERTURBATION)
        return measured(lhs, err + 1e-12 * max(1.0, abs(a.value) if a.finite else 1.0),
                        scale=1.0, details={"R": R, "limit": a.value, "limit_perturbed": b.value,
                                            "perturbation": pert})


def _attained_off_rest(case) -> bool:
    """w0 != R and the predicted limit finite: the repaired claim's added hypothesis."""
    op, r = case.build()
    R = float(r.value)
    pred = predicted_limit(op, R, case.initial.u0, case.initial.w0)
    return output_at_start(case) != R and math.isfinite(pred)


class ConstantInputStabilityRepaired(ConstantInputStability):
    variant = "repaired"
    texts = T.STABILITY_REPAIRED

    def cases(self):
        def ok(c):
            op, r = c.build()
            return predicted_limit(op, float(r.value), c.initial.u0, c.initial.w0) not in (math.inf, -math.inf)

        return perturbed_cases(near_rest_only=True).filter(ok)

    def input_violations(self, case, op, r) -> list[str]:
        found = super().input_violations(case, op, r)
        if not found and not _attained_off_rest(case):
            found.append(T.ATTAINED)
        if not found and (output_at_start(case, 1) - r.value) * (output_at_start(case) - r.value) <= 0:
            found.append(T.SAME_SIDE)
        return found

    def evaluate(self, case, method="reference"):
        if not _attained_off_rest(case):
            raise Undecided("outside the repaired hypotheses")
        return super().evaluate(case, method)
