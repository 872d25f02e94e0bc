"""The convergent-input proof's last step (arXiv:2603.03891, "Theorem 3.5"): omega(u) in [u1, u2]."""

from __future__ import annotations

from ...dynamics import equilibrium_interval, u1_u2
from ..base import Undecided
from ..limit_measures import measured
from . import statements as T
from .limit import ConvergentInputClaim
from .strategies import convergent_input_cases


class ConvergentInputProofInterval(ConvergentInputClaim):
    id = "convergent-input-proof-interval"
    variant = "as-stated"
    texts = T.PROOF_INTERVAL

    def cases(self):
        return convergent_input_cases(plateaus=True)

    def evaluate(self, case, method="reference"):
        op, r = case.build()
        u1, u2 = u1_u2(op, float(r.limit))
        if u1 is None or u2 is None:
            raise Undecided("u1 or u2 does not exist")
        om, R, op = self._omega(case, method)
        if om.kind == "empty":
            raise Undecided("omega(u) is empty")
        lhs = max(u1 - om.mid, om.mid - u2, 0.0)
        return measured(lhs, om.half_width + om.error + 1e-12 * max(1.0, abs(u1), abs(u2)),
                        scale=1.0, details={"R_inf": R, "u1": u1, "u2": u2, "u_star": [om.lo, om.hi],
                                            "equilibrium_interval": list(equilibrium_interval(op, R) or ())})
