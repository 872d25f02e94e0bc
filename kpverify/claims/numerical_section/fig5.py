"""Fig. 5 of arXiv:2603.03891: the steady-state max|e| against frequency and gain, read three ways."""

from __future__ import annotations

import math

from ...coverage import cover
from ...signals import Sine
from ..base import Evaluation, Undecided
from . import statements as T
from .measurement import FamilyClaim, established_orbit, pair_of
from .models import fig5_models, on_gamma_r_at_zero
from .strategies import FIG5_AMPLITUDES, FIG5_GAINS, FIG5_HZ, FIG5_PHASE, fig5_frequency_pairs, fig5_gain_pairs, \
    fig5_signal, fig5_single


def _hz(r) -> float:
    return r.omega / (2 * math.pi)


def _grid_hz(r):
    """The grid frequency f of r (r = fig5_signal(A0, A, f)), or None."""
    for f in FIG5_HZ:
        if fig5_signal(r.offset, r.amplitude, f).omega == r.omega:
            return f
    return None


def peak_time(orbit, r) -> float:
    """The time at which the steady-state max|e| first occurs on the problem's own trajectory from t = 0.

    ``orbit.t_max`` is the phase within the orbit, which starts after ``orbit.periods`` periods of the
    Poincare iteration from the initial state (``dynamics.steady_state``): the real time is
    periods * T + t_max (arXiv:2603.03891, Fig. 5: max|e| "in steady state").
    """
    return float(orbit.periods) * float(r.period) + float(orbit.t_max)


def _orbit_details(orbit, r) -> dict:
    """The orbit's JSON plus its start time and the real time of its max|e| (its "t_max" stays the phase)."""
    d = orbit.to_dict()
    d["t_start"] = float(orbit.periods) * float(r.period)
    d["t_max_abs_e"] = peak_time(orbit, r)
    return d


def _problem_violations(problem) -> list[str]:
    """The Fig. 5 hypotheses one problem fails (model, input, gain, initial state)."""
    op, r = problem.build()
    out = []
    if op.to_dict() not in [m.to_dict() for m in fig5_models()]:
        out.append("the operator is the default illustrative model or one of its fixed perturbations")
    if not (isinstance(r, Sine) and r.phase == FIG5_PHASE and (r.offset, r.amplitude) in FIG5_AMPLITUDES):
        out.append("r = A0 + A sin(2 pi f t - pi/2) with (A0, A) from the list")
    elif _grid_hz(r) is None:
        out.append(f"f on the grid (f = {_hz(r)!r} Hz)")
    if problem.K not in FIG5_GAINS:
        out.append(f"K on the grid (K = {problem.K!r})")
    init = problem.initial
    if init.u0 != 0.0 or not on_gamma_r_at_zero(op, init.w0):
        out.append("u0 = 0, H(0) = 0")
    return out


def _pair_violations(case, same: str) -> list[str]:
    """Both problems' violations, plus: the same model, (A0, A), initial state and ``same`` ("K" or "f")."""
    try:
        pair = pair_of(case)
    except Undecided:  # not a pair at all
        return ["two problems (a ProblemPair)"]
    a, b = pair.first, pair.partner
    out = [f"first: {v}" for v in _problem_violations(a)] + [f"partner: {v}" for v in _problem_violations(b)]
    (_, ra), (_, rb) = a.build(), b.build()
    if a.operator != b.operator or a.initial.to_dict() != b.initial.to_dict():
        out.append("both problems have the same model and initial state")
    if (ra.offset, ra.amplitude) != (rb.offset, rb.amplitude):
        out.append("both problems have the same (A0, A)")
    if same == "K" and not (a.K == b.K and _hz(ra) < _hz(rb)):
        out.append("f1 < f2 at the same K")
    if same == "f" and not (a.signal == b.signal and a.K < b.K):
        out.append("K1 < K2 at the same f")
    return out


class _Fig5Base(FamilyClaim):
    #: the search stops at its first certified violation: 3 decided cases in the quick profile (the first draws
    #: are paper-like counterexamples); a "holds" would have to rest on at least as many
    min_decided = 3
    variant = T.VARIANT
    paper_ref = T.FIG5_PAPER_REF
    statement = T.FIG5_STATEMENT
    hypotheses = T.FIG5_HYPOTHESES


class Fig5MonotoneInFrequency(_Fig5Base):
    id = "fig5-monotone-in-frequency"
    hypotheses = T.FIG5_HYPOTHESES + T.FIG5_PAIR_FREQUENCY
    reading = T.FIG5_READING_FREQUENCY
    quantity = T.FIG5_QUANTITY_FREQUENCY
    bound = "0"

    def cases(self):
        return fig5_frequency_pairs()

    def evaluate(self, case, method="reference"):
        pair = pair_of(case)
        _, r1 = pair.first.build()
        o1 = established_orbit(pair.first, method, "f1")
        _, r2 = pair.partner.build()
        o2 = established_orbit(pair.partner, method, "f2")
        cover("fig5:decided")
        # the plot and recording show the first problem (f1, the larger max|e| of a violation): its peak time
        return Evaluation(o1.M - o2.M, 0.0, error_estimate=o1.err + o2.err, scale=abs(r1.amplitude),
                          t_violation=peak_time(o1, r1),
                          details={"f1": _hz(r1), "f2": _hz(r2), "K": pair.first.K, "A0": r1.offset,
                                   "A": r1.amplitude, "M1": o1.M, "M2": o2.M, "orbit1": _orbit_details(o1, r1),
                                   "orbit2": _orbit_details(o2, r2)})

    def violated_hypotheses(self, case) -> list[str]:
        return _pair_violations(case, "K")


class Fig5MonotoneInGain(_Fig5Base):
    id = "fig5-monotone-in-gain"
    hypotheses = T.FIG5_HYPOTHESES + T.FIG5_PAIR_GAIN
    reading = T.FIG5_READING_GAIN
    quantity = T.FIG5_QUANTITY_GAIN
    bound = "0"

    def cases(self):
        return fig5_gain_pairs()

    def evaluate(self, case, method="reference"):
        pair = pair_of(case)
        _, r = pair.first.build()
        o1 = established_orbit(pair.first, method, "K1")
        o2 = established_orbit(pair.partner, method, "K2")
        cover("fig5:decided")
        # the plot and recording show the first problem (K1): t_violation is its peak time on its own
        # trajectory; the partner's (K2, the larger max|e| of a violation) is details["orbit2"]["t_max_abs_e"]
        return Evaluation(o2.M - o1.M, 0.0, error_estimate=o1.err + o2.err, scale=abs(r.amplitude),
                          t_violation=peak_time(o1, r),
                          details={"f": _hz(r), "K1": pair.first.K, "K2": float(pair.partner.K), "A0": r.offset,
                                   "A": r.amplitude, "M1": o1.M, "M2": o2.M, "orbit1": _orbit_details(o1, r),
                                   "orbit2": _orbit_details(o2, r)})

    def violated_hypotheses(self, case) -> list[str]:
        return _pair_violations(case, "f")


class Fig5BelowAmplitude(_Fig5Base):
    id = "fig5-below-amplitude"
    reading = T.FIG5_READING_AMPLITUDE
    quantity = T.FIG5_QUANTITY_AMPLITUDE
    bound = "A"

    def cases(self):
        return fig5_single()

    def evaluate(self, case, method="reference"):
        _, r = case.build()
        o = established_orbit(case, method, "orbit")
        cover("fig5:decided")
        return Evaluation(o.M, abs(r.amplitude), error_estimate=o.err, scale=abs(r.amplitude),
                          t_violation=peak_time(o, r),
                          details={"f": _hz(r), "K": case.K, "A0": r.offset, "A": r.amplitude,
                                   "orbit": _orbit_details(o, r)})

    def violated_hypotheses(self, case) -> list[str]:
        return _problem_violations(case)
