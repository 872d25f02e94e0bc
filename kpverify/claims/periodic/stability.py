"""Stability of the T-periodic solution (arXiv:2603.03891, Theorem 3.6: "... and stable")."""

from __future__ import annotations

import numpy as np
from hypothesis import strategies as st

from ...dynamics import REFERENCE, jsonable_state, two_solution_runs, verify_periodic
from ..base import Evaluation, Undecided
from . import hypotheses as H
from . import statements
from .claim import PeriodicClaim, initial
from .measurement import certifiable_scale, increase, largest_increase
from .strategies import (any_signal, edge_escapes, generic_setting, not_none, plays_setting, single_valued_plays,
                         stability_scenarios)


def _single_valued_cases():
    return not_none(stability_scenarios(generic_setting(single_valued_plays(), any_signal)))


class Stability(PeriodicClaim):
    id = "periodic-stability"
    variant = "as-stated"
    texts = statements.STABILITY
    checks = H.AS_STATED + H.PERTURBED_CANDIDATE

    def cases(self):
        return not_none(stability_scenarios(plays_setting()))

    def _runs(self, case, method):
        """u_p's state verified by ``method`` (Undecided unless T-periodic), then both solutions."""
        op, r = case.build()
        vp = verify_periodic(op, r, case.K, initial(case), 1, method)
        if not vp.periodic:
            raise Undecided("u_p's state is not T-periodic", residual=vp.residual, tol=vp.tol)
        return op, two_solution_runs(case, method)

    def evaluate(self, case, method=REFERENCE):
        _, (rp, rq, t, up, wp, uq, wq) = self._runs(case, method)
        inc, tv = largest_increase(t, uq - up)
        return increase(inc, tv, rp, rq, case.K, {"x_p": jsonable_state(rp.x0), "x": jsonable_state(rq.x0),
                                                  "initial_gap": float(abs(uq[0] - up[0]))})


class StabilitySingleValued(Stability):
    variant = "repaired"
    texts = statements.STABILITY_SINGLE_VALUED
    checks = H.SINGLE_VALUED + H.PERTURBED_CANDIDATE

    def cases(self):
        return _single_valued_cases()


class LyapunovStability(Stability):
    id = "periodic-lyapunov-stability"
    variant = "as-stated"
    texts = statements.LYAPUNOV_STABILITY

    def cases(self):
        return st.one_of(not_none(edge_escapes()), not_none(stability_scenarios(plays_setting())))

    def evaluate(self, case, method=REFERENCE):
        op, (rp, rq, t, up, wp, uq, wq) = self._runs(case, method)
        du = np.abs(uq - up)
        gap = np.maximum(du, np.abs(wq - wp))
        delta = float(gap[0])  # x(0) and x_p(0) are exact
        C = max(1.0, op.lipschitz)
        bound = C * delta
        i, j = int(np.argmax(gap)), int(np.argmax(du))
        err_x, err_u = rp.err + rq.err, rp.err_u + rq.err_u
        tiny = 1e-300
        # sup |u - u_p| is a lower bound of the state deviation with a smaller error (w's error is up to L
        # times u's): use it when it is the more certain violation
        use_u = (du[j] - bound) / max(err_u, tiny) > (gap[i] - bound) / max(err_x, tiny)
        k, lhs, err = (j, float(du[j]), err_u) if use_u else (i, float(gap[i]), err_x)
        # the instability amplifies numerical errors as it amplifies delta: the state scale for both readings
        scale = max(bound, certifiable_scale(op, case.K, [rp, rq], state=True))
        return Evaluation(lhs, bound, error_estimate=err, scale=scale, t_violation=float(t[k]),
                          details={"delta": delta, "deviation": float(gap[i]), "u_deviation": float(du[j]),
                                   "measured": "u" if use_u else "state",
                                   "gain": float(gap[i] / delta) if delta else None,
                                   "x_p": jsonable_state(rp.x0), "x": jsonable_state(rq.x0)})


class LyapunovStabilitySingleValued(LyapunovStability):
    variant = "repaired"
    texts = statements.LYAPUNOV_STABILITY_SINGLE_VALUED
    checks = H.SINGLE_VALUED + H.PERTURBED_CANDIDATE

    def cases(self):
        return _single_valued_cases()
