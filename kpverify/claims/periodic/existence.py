"""Existence of a T-periodic solution and "the solution is T-periodic" (arXiv:2603.03891, Theorem 3.6)."""

from __future__ import annotations

import math

from hypothesis import strategies as st

from ...dynamics import REFERENCE, advance, drift_rate, jsonable_state, period_of, verify_periodic
from ...dynamics.frozen import mean_of
from ..base import Evaluation, Undecided
from . import hypotheses as H
from . import statements
from .claim import PeriodicClaim, initial
from .horizons import iterate, iteration_periods
from .measurement import measured
from .strategies import as_stated_scenarios, numerical_section_scenarios, repaired_scenarios, subharmonic_family


class Existence(PeriodicClaim):
    id = "periodic-existence"
    variant = "as-stated"
    texts = statements.EXISTENCE
    checks = H.AS_STATED + H.ONE_STATE

    def cases(self):
        return as_stated_scenarios()

    def evaluate(self, case, method=REFERENCE):
        op, r = case.build()
        T = period_of(r)
        delta = drift_rate(op, r)
        x0 = initial(case)
        r_lo, r_hi = r.bounds
        if abs(delta) <= 1e-12 * max(1.0, abs(r_lo), abs(r_hi)):
            delta = 0.0  # rounding of the mean, not a drift
        if delta != 0.0:
            run = advance(op, r, case.K, x0, T, method)
            increment = run.x_end[0] - run.x0[0]
            proven = case.K * T * abs(delta)
            if math.copysign(1.0, increment) != math.copysign(1.0, delta) or abs(increment) < proven - 2 * run.err_u:
                raise Undecided("solver disagrees with the proven drift", measured=increment, proven=proven)
            return Evaluation(proven, 0.0, error_estimate=run.err_u, scale=proven,
                              details={"delta": delta, "mean_r": mean_of(r), "output_range": list(op.output_range),
                                       "measured_increment": increment,
                                       "proof": "mean(r) - w >= delta on every period: u(t+T) - u(t) >= K T delta"})
        it = iterate(op, r, case.K, x0)
        if it.kind != "periodic":
            raise Undecided("no proven drift and the Poincare iteration reached no fixed point",
                            last_residual=it.residuals[-1] if it.residuals else None)
        v = verify_periodic(op, r, case.K, it.state, 1, method)
        if not v.periodic:
            raise Undecided("fixed point not confirmed by this method", residual=v.residual, tol=v.tol)
        return Evaluation(0.0, 0.0, error_estimate=v.tol,
                          details={"periodic_state": jsonable_state(v.x), "reached_after_periods": it.index,
                                   "residual": v.residual})


class ExistenceRepaired(Existence):
    variant = "repaired"
    texts = statements.EXISTENCE_REPAIRED
    checks = H.REPAIRED + H.ONE_STATE

    def cases(self):
        return repaired_scenarios()


class ExistenceNumerical(Existence):
    variant = "numerical-section"
    texts = statements.EXISTENCE_NUMERICAL
    checks = H.NUMERICAL + H.NS_ONE_STATE

    def cases(self):
        return numerical_section_scenarios()


class AllSolutions(PeriodicClaim):
    id = "periodic-all-solutions"
    variant = "as-stated"
    texts = statements.ALL_SOLUTIONS
    checks = H.AS_STATED + H.ONE_STATE

    def cases(self):
        return as_stated_scenarios()

    def evaluate(self, case, method=REFERENCE):
        op, r = case.build()
        v = verify_periodic(op, r, case.K, initial(case), 1, method)
        return measured(v.residual, [v.run], case.K, {"x0": jsonable_state(v.x), "x_T": jsonable_state(v.run.x_end)},
                        error_estimate=v.tol, state=True)


class AsymptoticallyPeriodic(PeriodicClaim):
    id = "periodic-all-solutions"
    variant = "repaired"
    texts = statements.ASYMPTOTICALLY_PERIODIC
    checks = H.REPAIRED + H.AFTER_A_PEAK

    def cases(self):
        return st.one_of(repaired_scenarios(), subharmonic_family())

    def evaluate(self, case, method=REFERENCE):
        op, r = case.build()
        it = iterate(op, r, case.K, initial(case), n_max=iteration_periods(period_of(r)))
        if it.kind == "none":
            raise Undecided("the Poincare iteration reached neither a fixed point nor a cycle",
                            last_residual=it.residuals[-1] if it.residuals else None)
        v = verify_periodic(op, r, case.K, it.state, it.order, method)
        step = v.step  # |P(x) - x|, read before the check: its dense point is charged whatever the outcome
        if not v.periodic:
            raise Undecided(f"the {it.order}T-periodic state is not confirmed by this method",
                            residual=v.residual, tol=v.tol)
        details = {"state": jsonable_state(v.x), "order": it.order, "reached_after_periods": it.index,
                   "residual_mT": v.residual, "first_return_distance": step}
        if it.order == 1:
            # a state that attracts weakly is near one that does not: the search climbs on log10 of the contraction
            q = it.contraction
            approach = math.log10(max(q, 1e-16)) if math.isfinite(q) else None
            return Evaluation(0.0, 0.0, error_estimate=v.tol, details=details, approach=approach)
        # the error of |P(x) - x|: both ends of the first period carry the run's error
        return measured(step, [v.run], case.K, details, error_estimate=2 * v.err + v.tol, state=True)


class AsymptoticallyPeriodicNumerical(AsymptoticallyPeriodic):
    variant = "numerical-section"
    texts = statements.ASYMPTOTICALLY_PERIODIC_NUMERICAL
    checks = H.NUMERICAL + H.NS_ONE_STATE

    def cases(self):
        return numerical_section_scenarios()
