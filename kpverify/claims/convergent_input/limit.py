"""The convergent-input limit claims (arXiv:2603.03891, "Theorem 3.5"): omega(u) = {u1, u2}, and its repairs."""

from __future__ import annotations

import math

from ...coverage import cover
from ...dynamics import equilibrium_interval, omega_limit, u1_u2
from ..base import Undecided
from ..limit_measures import LevelInside, LimitClaim, dist_to_interval, measured, require_level_inside
from . import statements as T
from .hypotheses import horizon_violations, is_paper_fig4, signal_violations
from .strategies import K_MAX, K_MIN, convergent_input_cases
from .trains import is_train, train_omega


class ConvergentInputClaim(LimitClaim):
    """Base of the convergent-input claims: lim r = R_inf > 0, omega(u) decided by proof."""

    texts = T.BASE
    case_strategy = staticmethod(convergent_input_cases)
    gains = (K_MIN, K_MAX)
    #: do the claim's cases include slowly converging oscillations (``strategies.train_cases``)?
    trains = False

    def cases(self):
        return convergent_input_cases(numerical=self.numerical, trains=self.trains)

    def input_violations(self, case, op, r) -> list[str]:
        paper = self.numerical and is_paper_fig4(case)
        return ([] if paper else signal_violations(r, trains=self.trains)) + horizon_violations(case, r)

    def _omega(self, case, method):
        """(omega, R_inf, op) decided by proof with ``method``'s solution; Undecided otherwise."""
        om = omega_limit(case, method)
        if om.kind == "undecided":
            raise Undecided(om.reason)
        cover(f"omega:{om.kind}")
        op, r = case.build()
        return om, float(r.limit), op


class ConvergentInputLimit(ConvergentInputClaim):
    id = "convergent-input-limit"
    variant = "as-stated"
    texts = T.LIMIT

    def evaluate(self, case, method="reference"):
        om, R, op = self._omega(case, method)
        u1, u2 = u1_u2(op, R)
        pts = [p for p in (u1, u2) if p is not None]
        if om.kind == "empty" or not pts:
            lhs = math.inf
        else:
            lhs = max(abs(om.mid - p) for p in pts)
        return measured(lhs, om.half_width + om.error if om.kind == "point" else om.error,
                        scale=1.0, details={"R_inf": R, "u1": u1, "u2": u2, "omega": om.kind,
                                            "u_star": [om.lo, om.hi], "how": om.how})


class ConvergentInputLimitNumerical(ConvergentInputLimit):
    variant = "numerical-section"
    numerical = True
    texts = T.LIMIT_NUMERICAL


class ConvergentInputLimitRepaired(LevelInside, ConvergentInputClaim):
    id = "convergent-input-limit"
    variant = "repaired"
    texts = T.LIMIT_REPAIRED
    level_text = T.REPAIRED_LEVEL_INSIDE

    trains = True

    def evaluate(self, case, method="reference"):
        require_level_inside(case)
        op, r = case.build()
        if is_train(r):
            return self._evaluate_train(case, method)
        om, R, op = self._omega(case, method)
        lo, hi = equilibrium_interval(op, R)
        if om.kind == "empty":
            lhs = math.inf
        else:
            lhs = dist_to_interval(om.mid, lo, hi)
        return measured(lhs, (om.half_width if om.kind == "point" else 0.0) + om.error
                        + 1e-12 * max(1.0, abs(lo), abs(hi)),
                        scale=1.0, details={"R_inf": R, "u_L": lo, "u_R": hi, "omega": om.kind,
                                            "u_star": [om.lo, om.hi], "how": om.how})


    def _evaluate_train(self, case, method):
        """A sine-train input: the late range of u against the band's proven enclosure O(eps) of u([T0, inf))."""
        tw = train_omega(case, method)
        cover("omega:train")
        scale = max(1.0, abs(tw.equilibrium[0]), abs(tw.equilibrium[1]))
        err = tw.error + 1e-12 * scale
        ev = measured(tw.excess, err, scale=1.0, details={
            "R_inf": tw.R, "u_L": tw.equilibrium[0], "u_R": tw.equilibrium[1], "omega": "train",
            "eps": tw.eps, "T0": tw.T0, "late_range": list(tw.late), "late_halves_width": list(tw.halves),
            "band_enclosure": list(tw.enclosure), "allowance": list(tw.allowance),
            "outside_E": tw.distance, "interval": tw.interval,
            "flats": [{"curve": c, "lo": a, "hi": b, "overlap": o} for c, a, b, o in tw.flats],
            "how": "sine train: the envelope band at T0 (docs/claims/convergent_input.md)"})
        if ev.decided:
            cover("decided:omega-" + ("interval" if tw.interval else "shrinking-sweep"))
            if tw.flats:
                cover("decided:drift-along-flat-" + "+".join(sorted({c for c, *_ in tw.flats})))
            if tw.distance > err:
                cover("decided:late-range-within-allowance")
        return ev


class ConvergentInputLimitNumericalRepaired(ConvergentInputLimitRepaired):
    id = "convergent-input-limit-numerical"
    variant = "repaired"
    numerical = True
    texts = T.LIMIT_NUMERICAL_REPAIRED
    level_text = T.LEVEL_INSIDE
