"""The readings of the convergent-input theorem (arXiv:2603.03891) and its strongest variants (docs/readings.md)."""

from __future__ import annotations

import math

from hypothesis import strategies as st

from ... import strategies as S
from ...scenario import Scenario
from ..readings import (H_ANY, H_CURVES, PRESUMED, Check, Reading, Strongest, TheoremReadings, h_curves_check,
                        h_readings, input_limit, u1_u2_readings)
from .limit import ConvergentInputLimit
from .proof_interval import ConvergentInputProofInterval
from .strategies import K_MAX, K_MIN, R_MIN, R_TOP, _horizon, eventually_constant_pl, flat_at, flat_plays


@st.composite
def flats_at_the_limit(draw):
    """A play with a flat exactly at R_inf (``flat_plays``), u0 inside that flat with w0 = R_inf, and a
    time-varying input on the flat's side of R_inf (above for a flat of gamma_r, below for gamma_l) held at
    R_inf after its last knot: u drifts along the flat and stops inside E(R_inf), away from u1 and u2."""
    R_inf = draw(S.floats_in(max(R_MIN, 0.05), min(R_TOP, 3.0)))
    op = draw(flat_plays(R_inf))
    flats = flat_at(op, R_inf)
    K = draw(S.gains(K_MIN, K_MAX))
    if not flats:  # the level set's ends rounded away: an ordinary draw of the same play
        u0 = draw(S.floats_in(-6.0, 6.0))
        r = draw(eventually_constant_pl(R_inf))
        return Scenario.make(op, r, K=K, u0=u0, w0=draw(S.admissible_states(op, u0)), t_end=_horizon(op, r, K))
    name, lo, hi = draw(st.sampled_from(flats))
    lo, hi = (lo, min(hi, lo + 4.0)) if name == "gamma_r" else (max(lo, hi - 4.0), hi)
    u0 = lo + (hi - lo) * draw(S.floats_in(0.05, 0.95))
    bump = draw(S.floats_in(0.01, 1.0))
    r = draw(eventually_constant_pl(R_inf, lo=R_inf, hi=R_inf + bump) if name == "gamma_r"
             else eventually_constant_pl(R_inf, lo=max(R_MIN, R_inf - bump), hi=R_inf))
    return Scenario.make(op, r, K=K, u0=u0, w0=R_inf, t_end=_horizon(op, r, K))


AVOID = ("constant-H", "no-memory", "constant-input", "no-u1-u2")
_EQUAL = "omega = {u1, u2} (set equality)"
_INCLUDED = "omega contained in {u1, u2}"
_ONE_OF = "u converges to u1 or to u2"


def _not_in_two_points(case, ev):
    """omega(u) is not contained in {u1, u2}: an interval, or one point other than u1, u2."""
    d = ev.details
    lo, hi = (d.get("u_star") or [None, None])
    pts = [p for p in (d.get("u1"), d.get("u2")) if p is not None]
    if lo is None or hi is None or not (math.isfinite(lo) and math.isfinite(hi)):
        return "omega(u) is empty (u diverges): empty is contained in {u1, u2}"
    tol = 100 * max(ev.error_estimate, 1e-15 * max(1.0, abs(lo), abs(hi)))
    if hi - lo > tol:
        return None
    if pts and min(abs(lo - p) for p in pts) <= tol:
        return "omega(u) is the single point u1 or u2"
    return None


_H_CURVES = Check(H_CURVES, h_curves_check(input_limit))
_ONE = Check(_INCLUDED, _not_in_two_points)

STRONGEST = [
    Strongest(ConvergentInputLimit(), avoid=AVOID, checks=(_H_CURVES, _ONE, Check(_ONE_OF, _not_in_two_points)),
              readings=(PRESUMED, H_ANY, H_CURVES, _EQUAL, _INCLUDED, _ONE_OF), strategy=flats_at_the_limit()),
    Strongest(ConvergentInputProofInterval(), avoid=AVOID, checks=(_H_CURVES,), readings=(PRESUMED, H_ANY, H_CURVES),
              strategy=flats_at_the_limit()),
]

THEOREMS = [
    TheoremReadings("convergent-input-limit", [
        *u1_u2_readings("convergent-input-limit.as-stated"),
        *h_readings(),
        Reading("omega(u) is {u1, u2}", _EQUAL, "Hausdorff distance between omega(u) and {u1, u2} is 0; with "
                "u1 != u2 no connected omega-limit of a bounded trajectory can satisfy it",
                decided_by="convergent-input-limit.numerical-section",
                note="the numerical-section variant on the paper's Fig. 4 input"),
        Reading("omega(u) is {u1, u2}", _INCLUDED, "omega(u) is a subset of {u1, u2}"),
        Reading("omega(u) is {u1, u2}", _ONE_OF, "lim u exists and is u1 or u2 (the paper's Fig. 4 text)"),
    ], strongest="convergent-input-limit.strongest"),
    TheoremReadings("convergent-input-proof-interval", [
        *u1_u2_readings("convergent-input-proof-interval.as-stated"),
        *h_readings(),
    ], strongest="convergent-input-proof-interval.strongest"),
]
