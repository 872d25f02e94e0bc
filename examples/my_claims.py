"""Two claims of a user's own, for ``kpverify audit --claims-file examples/my_claims.py``.

``kpverify claims --claims-file examples/my_claims.py`` lists them; docs/claims.md explains
every part.  The first is a conjecture the search refutes, the second holds.
"""

import numpy as np
from hypothesis import strategies as st

from kpverify import MSMAModel, strategies as S
from kpverify.claims.base import Claim, Evaluation, Undecided
from kpverify.dynamics import solve_case, trajectory
from kpverify.scenario import Scenario


class MsmaSineClaim(Claim):
    """What both claims draw: the MSMA-like model driven by a sine, at a gain K in [1, 100]."""

    hypotheses = "H the MSMA-like model, r(t) = offset + A sin(omega t + phase), K in [1, 100], u0 = 0"
    t_end = 5.0

    def cases(self):
        return st.builds(lambda K, r: Scenario.make(MSMAModel(), r, K=K, u0=0.0, t_end=self.t_end),
                         S.gains(1.0, 100.0), S.sines(0.1, 2.1, 0.1, 10.0))

    def violated_hypotheses(self, case):
        return []  # every drawn case satisfies them


class SharperErrorBound(MsmaSineClaim):
    """Conjecture: for the MSMA-like model and a sine input, max|e| <= Lip(r) / K (refuted)."""

    id, variant = "my-sharper-error-bound", "as-stated"
    paper_ref = "a user's conjecture (not in arXiv:2603.03891)"
    statement = "For the MSMA-like model and r a sine, max_t |e(t)| <= Lip(r)/K."
    quantity, bound = "max_t |e(t)|", "Lip(r)/K"

    def evaluate(self, case, method="reference"):
        sol = solve_case(case, 0, method)  # method: passed on, never looked at
        _, r = case.build()
        t, u, w = trajectory(sol)
        return Evaluation(float(np.max(np.abs(r(t) - w))), r.lipschitz / case.K, error_estimate=sol.error_estimate)


class OutputInRange(MsmaSineClaim):
    """H(u)(t) stays in the operator's stated output range (holds)."""

    id, variant, t_end = "my-output-in-range", "as-stated", 3.0
    paper_ref = "a user's check (the MSMA-like model's range, section 'Numerical Cases')"
    statement = "For the MSMA-like model and r a sine, inf range(H) <= H(u)(t) <= sup range(H) for all t."
    quantity, bound = "max_t max(lo - w(t), w(t) - hi)", "0"

    def evaluate(self, case, method="reference"):
        sol = solve_case(case, 0, method)
        if sol.error_estimate > 1e-3:
            raise Undecided("solver error estimate above 1e-3", error_estimate=sol.error_estimate)
        lo, hi = case.build()[0].output_range
        _, _, w = trajectory(sol)
        excess = float(max(np.max(lo - w), np.max(w - hi)))
        return Evaluation(excess, 0.0, error_estimate=sol.error_estimate, scale=hi - lo)


CLAIMS = [SharperErrorBound(), OutputInRange()]
