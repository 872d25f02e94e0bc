"""The readings of the periodic-input theorem's statements (arXiv:2603.03891, Theorem 3.6) and their
strongest variants: non-degenerate (curves with memory, H not constant, a non-constant periodic
input) and valid under every reading (docs/readings.md)."""

from __future__ import annotations

from hypothesis import strategies as st

from ... import strategies as S
from ...dynamics import drift_rate, period_of
from ..readings import Check, Reading, Strongest, TheoremReadings, h_curves_check, sup_input
from .existence import AllSolutions, Existence
from .stability import LyapunovStability, Stability
from .two_solutions import Contraction, MonotonicityStep, PoincareNonexpansive
from .horizons import iteration_horizon
from .strategies import _scenario, admissible_point, gains_for, periodic_signals
from .uniqueness import Uniqueness


@st.composite
def curves_above_input(draw):
    """Assumption 1 with a positive periodic input below the curves' floor: curves with values in [a, c],
    a > 0, a positive gap (memory), r T-periodic in [0.001, < a] (time-varying unless drawn constant)."""
    a = draw(S.floats_in(0.05, 2.0))
    c = a + draw(S.floats_in(0.2, 2.0))
    op = draw(S.generalized_plays(lower=a, upper=c, touching=False))
    r = draw(periodic_signals(1e-3, draw(S.floats_in(2e-3, 0.95 * a))))
    return _scenario(op, r, draw(gains_for(op)), draw(admissible_point(op)), iteration_horizon(period_of(r)))


AVOID = ("constant-H", "no-memory", "constant-input")

_ONLY = "hypotheses: Assumption 1 and r periodic only"
_PREMISE = "hypotheses: with the boundedness premise"
_U = "periodic: u"
_STATE = "periodic: the state (u, w)"


def _premise(case, ev):
    """The boundedness theorem's premise 0 < r <= R_inf < H with H = sup gamma_l (the strictest H)."""
    _, r = case.build()
    if not r.bounds[0] > 0:
        return f"the premise needs r > 0; inf r = {r.bounds[0]:.6g}"
    return h_curves_check(sup_input)(case, ev)


def _drift(case, ev):
    """No T-periodic solution at all, and none that any solution converges to: a proven drift."""
    op, r = case.build()
    return None if drift_rate(op, r) != 0.0 else "no proven drift: some solution may be (or tend to) T-periodic"


#: the proof's steps, each with one reading (as written): (as-stated claim, term, reading, what it says)
_AS_WRITTEN = (
    (Stability(), "u_p", "u_p(0) = u(0) (the proof's choice) or any u_p",
     "|u - u_p| nonincreasing for a T-periodic u_p and any solution u"),
    (LyapunovStability(), "stable", "the quantitative (Lipschitz) stability bound",
     "sup |x - x_p| <= max(1, L_H) |x(0) - x_p(0)|"),
    (Contraction(), "solutions", "any two initial states", "|u1 - u2| nonincreasing for any admissible (u0, w0) pairs"),
    (MonotonicityStep(), "solutions", "any two initial states", "(H(u1) - H(u2))(u1 - u2) >= 0 along any two solutions"),
    (PoincareNonexpansive(), "P", "P acting on u(0), memories arbitrary", "|P(u1(0)) - P(u2(0))| <= |u1(0) - u2(0)|"),
)

STRONGEST = [
    Strongest(Existence(), avoid=AVOID, checks=(Check(_PREMISE, _premise),), readings=(_ONLY, _PREMISE, _U, _STATE),
              strategy=curves_above_input()),
    Strongest(AllSolutions(), avoid=AVOID,
              checks=(Check("some solution is T-periodic", _drift),
                      Check("every solution tends to a T-periodic one", _drift)),
              readings=("every solution is T-periodic", "some solution is T-periodic",
                        "every solution tends to a T-periodic one"), strategy=curves_above_input()),
    Strongest(Uniqueness(), avoid=AVOID, readings=("unique in the state (u, w) at t = 0",)),
    *(Strongest(claim, avoid=AVOID, readings=(name,)) for claim, _, name, _ in _AS_WRITTEN),
]

THEOREMS = [
    TheoremReadings("periodic-existence", [
        Reading("hypotheses", _ONLY, "Assumption 1 and r T-periodic and bounded, nothing tying r to the curves",
                decided_by="periodic-existence.as-stated"),
        Reading("hypotheses", _PREMISE, "with the boundedness theorem's premise 0 < r <= R_inf < H, H = sup "
                "gamma_l (the strictest reading of H)"),
        Reading("periodic", _U, "u(t + T) = u(t) for all t"),
        Reading("periodic", _STATE, "(u, w)(t + T) = (u, w)(t) for all t", decided_by="periodic-existence.as-stated"),
        Reading("hypotheses", "hypotheses: repaired (r within the curves' reach)",
                "the repaired variant's hypotheses: the curves reach the input's range", strongest=False,
                decided_by="periodic-existence.repaired"),
    ], strongest="periodic-existence.strongest"),
    TheoremReadings("periodic-all-solutions", [
        Reading("the solution is T-periodic", "every solution is T-periodic", "the literal statement: x(T) = x(0) "
                "for every (u0, w0)", decided_by="periodic-all-solutions.as-stated"),
        Reading("the solution is T-periodic", "some solution is T-periodic", "= the existence statement",
                decided_by="periodic-existence.as-stated"),
        Reading("the solution is T-periodic", "every solution tends to a T-periodic one",
                "every solution converges to a T-periodic solution", decided_by="periodic-all-solutions.repaired"),
    ], strongest="periodic-all-solutions.strongest"),
    TheoremReadings("periodic-uniqueness", [
        Reading("unique", "unique in the state (u, w) at t = 0", "two T-periodic solutions with different states",
                decided_by="periodic-uniqueness.as-stated"),
        Reading("unique", "unique output w_p = H(u_p)", "all T-periodic solutions have one output (and one error "
                "e = r - w_p), u_p itself need not be unique",
                strongest=False, decided_by="periodic-uniqueness.repaired"),
    ], strongest="periodic-uniqueness.strongest"),
    *(TheoremReadings(claim.id, [Reading(term, name, text, decided_by=claim.key)], strongest=f"{claim.id}.strongest")
      for claim, term, name, text in _AS_WRITTEN),
]
