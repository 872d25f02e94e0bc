"""Fig. 4 of arXiv:2603.03891: for r -> R_inf the control error converges to zero (Theorem 3.5), proven."""

from __future__ import annotations

import numpy as np

from ...coverage import cover
from ...dynamics import constant_after
from ...dynamics.error_limits import burst_e_to_zero_proof, eventually_constant_e_limit
from ...signals import PiecewiseLinearSignal, SaturatingBurst, Step
from ..base import Evaluation, Undecided
from . import statements as T
from .measurement import FamilyClaim, solve_problem
from .models import attainable_range, in_msma_family
from .strategies import FIG4_GAIN_RANGE, FIG4_HORIZON, FIG4_U0_RANGE, fig4_cases


def _admissible(op, u0: float, w0) -> bool:
    """w0 is None (every element on its gamma_r) or an element-wise admissible state at u0."""
    if w0 is None:
        return True
    w = np.atleast_1d(np.asarray(w0, dtype=float))
    if w.size != len(op.elements):
        return False
    lo, hi = op.state_bounds(u0)
    return bool(np.all((lo <= w) & (w <= hi)))


def _undecided(result: dict) -> Undecided:
    """Undecided with the proof's reason and its other entries as details."""
    return Undecided(result["reason"], **{k: v for k, v in result.items() if k != "reason"})


class Fig4ErrorConvergesToZero(FamilyClaim):
    id = "fig4-error-converges-to-zero"
    variant = T.VARIANT
    paper_ref = T.FIG4_PAPER_REF
    statement = T.FIG4_STATEMENT
    hypotheses = T.FIG4_HYPOTHESES
    reading = T.FIG4_READING
    quantity = T.FIG4_QUANTITY
    bound = "0"
    #: the quick profile decides all of its 30 cases
    min_decided = 25

    def cases(self):
        return fig4_cases().filter(lambda c: c is not None)

    def evaluate(self, case, method="reference"):
        op, r = case.build()
        if isinstance(r, SaturatingBurst):
            proof = burst_e_to_zero_proof(op, r)
            if proof["kind"] == "undecided":
                raise _undecided(proof)
            cover(f"fig4:proof-{proof['kind']}")
            lhs = 0.0 if proof["kind"] == "zero" else float(proof["limit_abs_e"])
            return Evaluation(lhs, 0.0, error_estimate=0.0, scale=max(1.0, abs(r.a1)), details=proof,
                              reason=proof["reason"])
        tb = constant_after(r)
        R = r.limit
        if tb is None or R is None:
            raise Undecided("r is neither eventually constant nor of the Fig. 4 family")
        if case.t_end < tb:
            raise Undecided("horizon ends before r becomes constant")
        sol = solve_problem(case, method)
        res = eventually_constant_e_limit(op, float(R), case.K, sol)
        if res["kind"] == "undecided":
            raise _undecided(res)
        cover(f"fig4:limit-{res['kind']}")
        lhs = 0.0 if res["kind"] == "zero" else float(res["limit_abs_e"])
        return Evaluation(lhs, 0.0, error_estimate=float(sol.error_estimate), scale=max(1.0, abs(float(R))),
                          details=res)

    def violated_hypotheses(self, case) -> list[str]:
        op, r = case.build()
        out = []
        if not in_msma_family(op):
            out.append("the operator is in the MSMA-like model family")
            return out
        ramped = isinstance(r, Step) and r.rise > 0
        held = isinstance(r, PiecewiseLinearSignal) and r.period is None
        if not (isinstance(r, SaturatingBurst) or ramped or held):
            out.append("r is a Fig. 4 burst, a ramped step or a piecewise-linear input held after its last knot")
            return out
        lo, hi = attainable_range(op)
        R = r.limit
        if R is None or not (max(lo, 0.0) < R <= hi):
            out.append(f"the limit R_inf in (0, sup Gamma_r] attained by both summed curves (R_inf = {R!r})")
        if not FIG4_GAIN_RANGE[0] <= case.K <= FIG4_GAIN_RANGE[1]:
            out.append(f"K in [{FIG4_GAIN_RANGE[0]:g}, {FIG4_GAIN_RANGE[1]:g}] (K = {case.K!r})")
        u0, w0 = case.initial.u0, case.initial.w0
        if not (FIG4_U0_RANGE[0] <= u0 <= FIG4_U0_RANGE[1] and _admissible(op, u0, w0)):
            out.append(f"an admissible initial state with u0 in [{FIG4_U0_RANGE[0]:g}, {FIG4_U0_RANGE[1]:g}]")
        tb = constant_after(r)
        if tb is not None and case.t_end < (float(tb) + FIG4_HORIZON) * (1 - 1e-12):
            out.append(f"horizon {FIG4_HORIZON:g} s after r becomes constant (t_end = {case.t_end!r}, r constant "
                       f"after {tb!r})")
        return out
