"""The boundedness claims: as stated (refuted by a proven drift) and repaired (an invariant interval)."""

from __future__ import annotations

import math

import numpy as np

from ...dynamics import drift, invariant_interval
from ..base import Claim, Evaluation, Undecided
from . import statements as T
from .setting import run_setting, setting_violations
from .strategies import bounded_setting_scenarios, repaired_bounded_scenarios


#: how the drift is proved (``dynamics.drift``): at every t, or on average over every period of r
DRIFT_PROOFS = {False: "drift: |r - w| >= delta with a fixed sign at every t",
                True: "drift: the mean of r - w over every period of r is at least delta in size, with a fixed sign "
                      "(w stays in the range of the curves)"}


class Boundedness(T.BoundednessTexts, Claim):
    """Decided by proof only: a proven drift (``dynamics.drift_rate``) or an invariant interval."""

    id = "boundedness"
    variant = "as-stated"

    def cases(self):
        return bounded_setting_scenarios()

    def violated_hypotheses(self, case) -> list[str]:
        return setting_violations(case)

    def evaluate(self, case, method="reference"):
        run = run_setting(case, method)
        run.require_hypotheses()
        op, r, u, sol = run.op, run.r, run.u, run.sol
        delta, over_periods = drift(op, r)
        if delta != 0.0:
            measured = (u[-1] - u[0]) / case.t_end
            proven = case.K * abs(delta)
            # the measured drift must agree in sign and at least reach the proven rate
            consistent = (math.copysign(1.0, measured) == math.copysign(1.0, delta)
                          and abs(measured) >= proven * (1 - 1e-6))
            if not consistent:
                raise Undecided("solver disagrees with the proven drift")
            return Evaluation(proven, 0.0, error_estimate=sol.error_estimate / case.t_end, scale=proven,
                              details={"delta": delta, "measured_rate": float(measured),
                                       "u_end": float(u[-1]), "proof": DRIFT_PROOFS[over_periods]})
        box = invariant_interval(op, r, case.initial.u0)
        if box is None:
            raise Undecided("no proven drift and no invariant interval")
        lo, hi = box
        excess = max(float(np.max(u)) - hi, lo - float(np.min(u)))
        return Evaluation(excess, 0.0, error_estimate=sol.error_estimate, scale=max(1.0, hi - lo),
                          details={"interval": [lo, hi]})


class BoundednessRepaired(T.BoundednessRepairedTexts, Boundedness):
    variant = "repaired"
    #: the quick profile's work budget buys 7 cases at horizon 20, 3 of them outside the repaired
    #: hypotheses (the strategy's fallback for curves that cannot reach an input range): 4 decide
    min_decided = 4

    def cases(self):
        return repaired_bounded_scenarios()

    def violated_hypotheses(self, case) -> list[str]:
        return setting_violations(case, repaired=True)

    def evaluate(self, case, method="reference"):
        op, r = case.build()
        box = invariant_interval(op, r, case.initial.u0)
        if box is None:
            raise Undecided("outside the repaired hypotheses")
        run = run_setting(case, method)
        t, u = run.t, run.u
        lo, hi = box
        i_hi, i_lo = int(np.argmax(u)), int(np.argmin(u))
        up, down = float(u[i_hi]) - hi, lo - float(u[i_lo])
        excess, tv = (up, t[i_hi]) if up >= down else (down, t[i_lo])
        return Evaluation(excess, 0.0, error_estimate=run.sol.error_estimate, scale=max(1.0, hi - lo),
                          t_violation=float(tv), details={"interval": [lo, hi]})
