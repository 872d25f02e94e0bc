"""Uniqueness of the T-periodic solution (arXiv:2603.03891, Theorem 3.6) and what survives of it."""

from __future__ import annotations

import numpy as np
from hypothesis import strategies as st

from ...dynamics import REFERENCE, common_grid, jsonable_state, period_of, state_distance, verify_periodic
from ...dynamics.frozen import mean_of
from ..base import Undecided
from . import hypotheses as H
from . import statements
from .claim import PeriodicClaim, initial, second
from .measurement import measured
from .strategies import (any_signal, candidate_pairs, frozen_and_touching_pairs, generic_setting, not_none,
                         plays_setting, single_valued_plays)


class Uniqueness(PeriodicClaim):
    id = "periodic-uniqueness"
    variant = "as-stated"
    texts = statements.UNIQUENESS
    checks = H.AS_STATED + H.CANDIDATES

    def cases(self):
        return not_none(candidate_pairs(plays_setting()))

    def _pair(self, case, method):
        """Both candidates verified by ``method`` (Undecided unless both are T-periodic)."""
        op, r = case.build()
        va = verify_periodic(op, r, case.K, initial(case), 1, method)
        vb = verify_periodic(op, r, case.K, second(case), 1, method)
        if not (va.periodic and vb.periodic):
            raise Undecided("a candidate state is not T-periodic",
                            residuals=[va.residual, vb.residual], tols=[va.tol, vb.tol])
        return op, r, va, vb

    def evaluate(self, case, method=REFERENCE):
        op, r, va, vb = self._pair(case, method)
        d = state_distance(va.x, vb.x)
        return measured(d, [va.run, vb.run], case.K,
                        {"state_a": jsonable_state(va.x), "state_b": jsonable_state(vb.x),
                         "residuals": [va.residual, vb.residual], "mean_r": mean_of(r)},
                        error_estimate=va.tol + vb.tol, state=True)


class UniquenessOutput(Uniqueness):
    variant = "repaired"
    texts = statements.UNIQUENESS_OUTPUT

    def cases(self):
        return st.one_of(frozen_and_touching_pairs(), not_none(candidate_pairs(plays_setting())))

    def evaluate(self, case, method=REFERENCE):
        op, r, va, vb = self._pair(case, method)
        t = common_grid([va.run.sol, vb.run.sol], period_of(r))
        _, wa = va.run.sol.at(t)
        _, wb = vb.run.sol.at(t)
        gap = np.abs(wa - wb)
        i = int(np.argmax(gap))
        return measured(float(gap[i]), [va.run, vb.run], case.K,
                        {"state_a": jsonable_state(va.x), "state_b": jsonable_state(vb.x),
                         "u_distance": state_distance(va.x, vb.x), "mean_r": mean_of(r)},
                        error_estimate=va.err + vb.err, state=True, t_violation=float(t[i]))


class UniquenessSingleValued(Uniqueness):
    id = "periodic-uniqueness-single-valued"
    variant = "repaired"
    texts = statements.UNIQUENESS_SINGLE_VALUED
    checks = H.STRICT + H.CANDIDATES

    def cases(self):
        return not_none(candidate_pairs(generic_setting(single_valued_plays(strict=True), any_signal)))
