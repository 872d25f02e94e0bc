"""The readings of the constant-input theorem (arXiv:2603.03891) and its strongest variants (docs/readings.md)."""

from __future__ import annotations

import math

from ..readings import (H_ALONG, H_ANY, H_CURVES, PRESUMED, Check, Reading, Strongest, TheoremReadings,
                        h_curves_check, h_readings, input_limit, u1_u2_readings)
from .limit import ConstantInputLimit
from .stability import ConstantInputStability

AVOID = ("constant-H", "no-memory", "no-u1-u2")
_SET = "limit in the set {u1, u2}"
_INTERVAL = "limit in the interval [u1, u2]"


def _outside_interval(case, ev):
    d = ev.details
    lim, u1, u2 = d.get("limit"), d.get("u1"), d.get("u2")
    if lim is None or u1 is None or u2 is None or not math.isfinite(lim):
        return "no finite limit against existing u1, u2"
    tol = 100 * max(ev.error_estimate, 1e-15 * max(1.0, abs(lim)))
    if u1 - tol <= lim <= u2 + tol:
        return f"the limit {lim:.9g} lies in [u1, u2] = [{u1:.9g}, {u2:.9g}]"
    return None


_H_CURVES = Check(H_CURVES, h_curves_check(input_limit))

STRONGEST = [
    Strongest(ConstantInputLimit(), avoid=AVOID, checks=(_H_CURVES,), readings=(PRESUMED, H_ANY, H_CURVES, _SET)),
    Strongest(ConstantInputLimit(), avoid=AVOID, checks=(_H_CURVES, Check(_INTERVAL, _outside_interval)),
              readings=(PRESUMED, H_ANY, H_CURVES, _INTERVAL), variant="reading-interval",
              why="The weaker conclusion a reader may mean: the limit lies in [u1, u2], which contains every "
                  "point between them; decided on non-degenerate cases with u1 < u2."),
    Strongest(ConstantInputStability(), avoid=AVOID, checks=(_H_CURVES,), readings=(PRESUMED, H_ANY, H_CURVES)),
]

_ALONG_ARGUMENT = (
    "holds (proof)",
    "for a generalized play the premise R < sup_t H(u(t)) forces w0 > R (w(t) moves monotonically toward R, so "
    "sup_t H(u(t)) = max(w0, R)); then u decreases, w meets gamma_l and u -> max{u : gamma_l(u) = R} = u1 when "
    "gamma_l attains R (u1 exists under the presumption); the repaired claim checks this prediction numerically",
)

THEOREMS = [
    TheoremReadings("constant-input-limit", [
        *u1_u2_readings("constant-input-limit.as-stated"),
        *h_readings(),
        Reading("H", H_ALONG, "H = sup_t H(u(t)): the premise asks R < sup_t H(u(t))", strongest=False,
                argument=_ALONG_ARGUMENT),
        Reading("converges to u_* from {u1, u2}", _SET, "lim u(t) equals u1 or u2"),
        Reading("converges to u_* from {u1, u2}", _INTERVAL, "lim u(t) lies in [u1, u2]", strongest=False,
                decided_by="constant-input-limit.reading-interval"),
    ], strongest="constant-input-limit.strongest"),
    TheoremReadings("constant-input-stability", [
        *u1_u2_readings("constant-input-stability.as-stated"),
        *h_readings(),
        Reading("stable", "Lyapunov stability in the state (u, w)", "for every eps > 0 a delta > 0 such that "
                "solutions from states within delta stay within eps", decided_by="constant-input-stability.as-stated"),
        Reading("stable", "the limit depends continuously on the initial state", "tested through the limit map: "
                "a jump of the limit refutes it (the as-stated claim's necessary condition)",
                decided_by="constant-input-stability.as-stated"),
        Reading("stable", "asymptotic stability", "Lyapunov stability and attraction of nearby solutions",
                decided_by="constant-input-stability.as-stated",
                note="asymptotic stability includes Lyapunov stability: refuted whenever that is"),
        Reading("H", H_ALONG, "H = sup_t H(u(t)): only states with w0 > R satisfy the premise", strongest=False),
    ], strongest="constant-input-stability.strongest"),
]
