"""Steps of the proof on two solutions with the same r: contraction, monotonicity, the Poincare map.

arXiv:2603.03891, Theorem 3.6 (proof); the ordered contraction is what survives with memory.
"""

from __future__ import annotations

import numpy as np

from ... import strategies as S
from ...dynamics import REFERENCE, advance, period_of, two_solution_runs
from . import hypotheses as H
from . import statements
from .claim import PeriodicClaim, initial, second
from .measurement import increase, largest_increase, measured
from .strategies import (NS_U_RANGE, any_signal, not_none, ns_signals, ordered_scenarios, play_operators,
                         single_valued_plays, two_state_cases)


class Contraction(PeriodicClaim):
    id = "periodic-contraction"
    variant = "as-stated"
    texts = statements.CONTRACTION
    checks = H.AS_STATED + H.TWO_STATES

    def cases(self):
        return not_none(two_state_cases(play_operators()))

    def evaluate(self, case, method=REFERENCE):
        ra, rb, t, ua, wa, ub, wb = two_solution_runs(case, method)
        inc, tv = largest_increase(t, ua - ub)
        return increase(inc, tv, ra, rb, case.K, {"initial_gap": float(abs(ua[0] - ub[0])),
                                                  "initial_output_gap": float(wa[0] - wb[0])})


class ContractionSingleValued(Contraction):
    variant = "repaired"
    texts = statements.CONTRACTION_SINGLE_VALUED
    checks = H.SINGLE_VALUED + H.TWO_STATES

    def cases(self):
        return not_none(two_state_cases(single_valued_plays()))


class ContractionNumerical(Contraction):
    variant = "numerical-section"
    texts = statements.CONTRACTION_NUMERICAL
    checks = H.NUMERICAL + H.NS_TWO_STATES

    def cases(self):
        return not_none(two_state_cases(S.numerical_section_operators(), ns_signals, NS_U_RANGE))


class OrderedContraction(PeriodicClaim):
    id = "periodic-ordered-contraction"
    variant = "repaired"
    texts = statements.ORDERED_CONTRACTION
    checks = H.AS_STATED + H.ORDERED

    def cases(self):
        return not_none(ordered_scenarios(play_operators(), any_signal))

    def evaluate(self, case, method=REFERENCE):
        ra, rb, t, ua, wa, ub, wb = two_solution_runs(case, method)
        d = ua - ub
        nonpos = np.flatnonzero(d <= 0)
        stop = int(nonpos[0]) + 1 if nonpos.size else d.size
        dd = d[:stop]
        run_min = np.minimum.accumulate(dd)
        growth = dd - run_min
        i = int(np.argmax(growth))
        return increase(float(growth[i]), float(t[i]), ra, rb, case.K,
                        {"first_zero": float(t[stop - 1]) if nonpos.size else None})


class OrderedContractionNumerical(OrderedContraction):
    variant = "numerical-section"
    texts = statements.ORDERED_CONTRACTION_NUMERICAL
    checks = H.NUMERICAL + H.NS_ORDERED

    def cases(self):
        return not_none(ordered_scenarios(S.numerical_section_operators(), ns_signals, NS_U_RANGE))


class MonotonicityStep(PeriodicClaim):
    id = "monotonicity-step"
    variant = "as-stated"
    texts = statements.MONOTONICITY_STEP
    checks = H.AS_STATED + H.TWO_STATES

    def cases(self):
        return not_none(two_state_cases(play_operators()))

    def evaluate(self, case, method=REFERENCE):
        ra, rb, t, ua, wa, ub, wb = two_solution_runs(case, method)
        p = (wa - wb) * (ua - ub)
        i = int(np.argmin(p))
        err = ra.err + rb.err
        perr = err * (float(np.max(np.abs(wa - wb))) + float(np.max(np.abs(ua - ub)))) + err * err
        return measured(float(-p[i]), [ra, rb], case.K, {"u_gap": float(ua[i] - ub[i]), "w_gap": float(wa[i] - wb[i])},
                        error_estimate=perr, state=True, t_violation=float(t[i]))


class MonotonicityStepSingleValued(MonotonicityStep):
    variant = "repaired"
    texts = statements.MONOTONICITY_STEP_SINGLE_VALUED
    checks = H.SINGLE_VALUED + H.TWO_STATES

    def cases(self):
        return not_none(two_state_cases(single_valued_plays()))


class PoincareNonexpansive(PeriodicClaim):
    id = "poincare-nonexpansive"
    variant = "as-stated"
    texts = statements.POINCARE_NONEXPANSIVE
    checks = H.AS_STATED + H.TWO_STATES

    def cases(self):
        return not_none(two_state_cases(play_operators()))

    def evaluate(self, case, method=REFERENCE):
        op, r = case.build()
        T = period_of(r)
        ra = advance(op, r, case.K, initial(case), T, method)
        rb = advance(op, r, case.K, second(case), T, method)
        lhs = abs(ra.x_end[0] - rb.x_end[0]) - abs(ra.x0[0] - rb.x0[0])
        return measured(float(lhs), [ra, rb], case.K,
                        {"u0": [ra.x0[0], rb.x0[0]], "w0": [ra.x0[1], rb.x0[1]], "P": [ra.x_end[0], rb.x_end[0]]},
                        error_estimate=ra.err_u + rb.err_u)
