"""The constant-input limit claims (arXiv:2603.03891, "Theorem 3.4"): lim u(t) in {u1, u2}, and its repairs."""

from __future__ import annotations

import math

from ...coverage import cover
from ...dynamics import u1_u2
from ...signals import Constant
from ..limit_measures import LevelInside, LimitClaim, dist_to_set, measured, require_level_inside, same_limit_gap
from . import statements as T
from .measurement import numerical_prediction, predicted_limit, proven_limit
from .strategies import K_MAX, K_MIN, T_END, constant_input_cases


class ConstantInputClaim(LimitClaim):
    """Base of the constant-input claims: r = R > 0 constant, the limit decided by proof."""

    texts = T.BASE
    case_strategy = staticmethod(constant_input_cases)
    gains = (K_MIN, K_MAX)

    def input_violations(self, case, op, r) -> list[str]:
        found = []
        if not (isinstance(r, Constant) and r.value > 0):
            found.append("r = R constant with R > 0")
        if not 0 < case.t_end <= T_END:
            found.append(f"horizon in (0, {T_END:g}] (t_end = {case.t_end!r})")
        return found

    def _limit(self, case, method):
        """(limit, solution, R, op) after checking the method's trajectory; Undecided otherwise."""
        op, r = case.build()
        lim, sol = proven_limit(case, method)
        cover(f"limit:{lim.kind}")
        return lim, sol, float(r.value), op


class ConstantInputLimit(ConstantInputClaim):
    id = "constant-input-limit"
    variant = "as-stated"
    texts = T.LIMIT

    def evaluate(self, case, method="reference"):
        lim, sol, R, op = self._limit(case, method)
        u1, u2 = u1_u2(op, R)
        pts = [p for p in (u1, u2) if p is not None]
        lhs = dist_to_set(lim.value, pts)
        return measured(lhs, sol.error_estimate, scale=1.0,
                        details={"R": R, "u1": u1, "u2": u2, "limit": lim.value, "limit_kind": lim.kind,
                                 "proof": lim.proof})


class ConstantInputLimitNumerical(ConstantInputLimit):
    variant = "numerical-section"
    numerical = True
    texts = T.LIMIT_NUMERICAL


class ConstantInputLimitRepaired(ConstantInputLimit):
    variant = "repaired"
    texts = T.LIMIT_REPAIRED

    def evaluate(self, case, method="reference"):
        lim, sol, R, op = self._limit(case, method)
        pred = predicted_limit(op, R, case.initial.u0, case.initial.w0)
        lhs = same_limit_gap(lim.value, pred)
        return measured(lhs, sol.error_estimate + 1e-12 * max(1.0, abs(pred) if math.isfinite(pred) else 1.0),
                        scale=1.0, details={"R": R, "predicted": pred, "limit": lim.value, "limit_kind": lim.kind})


class ConstantInputLimitNumericalRepaired(LevelInside, ConstantInputLimit):
    id = "constant-input-limit-numerical"
    variant = "repaired"
    numerical = True
    texts = T.LIMIT_NUMERICAL_REPAIRED
    level_text = T.LEVEL_INSIDE

    def evaluate(self, case, method="reference"):
        require_level_inside(case)
        lim, sol, R, op = self._limit(case, method)
        lo, hi = numerical_prediction(op, R, case.initial.u0, case.initial.w0)
        lhs = math.inf if not lim.finite else max(lo - lim.value, lim.value - hi, 0.0)
        return measured(lhs, sol.error_estimate + 1e-12 * max(1.0, abs(lo), abs(hi)), scale=1.0,
                        details={"R": R, "predicted": [lo, hi], "limit": lim.value, "limit_kind": lim.kind})
