"""What the convergent-input claims require of the input and the horizon (arXiv:2603.03891, "Theorem 3.5")."""

from __future__ import annotations

from ...dynamics import burst_tail_start, constant_after
from ...signals import Constant, PiecewiseLinearSignal, SaturatingBurst, SineTrain, Step, Sum
from ..limit_measures import fmt_range
from .strategies import (INPUT_LO, OMEGA_MAX, PAPER_GAINS, R_TOP, SUM_HI, SUM_LO, TRAIN_AMP_MAX, TRAIN_DECAY_LO,
                         paper_fig4_case)
from .trains import MIN_PIECES


def _part_violations(r, lo: float, hi: float) -> list[str]:
    """A constant, a ramped step or a piecewise-linear input held after its last knot, values in [lo, hi] before."""
    if isinstance(r, Constant):
        return []
    if isinstance(r, Step):
        found = [] if r.rise > 0 else ["a ramped step (rise > 0, so that r is Lipschitz)"]
        return found + ([] if lo <= r.initial <= hi else [f"step values in {fmt_range(lo, hi)} before the limit"])
    if isinstance(r, PiecewiseLinearSignal):
        if r.period is not None:
            return ["a piecewise-linear input held after its last knot (not periodic)"]
        if not all(lo <= v <= hi for v in r.values[:-1]):
            return [f"piecewise-linear values in {fmt_range(lo, hi)} before the last knot"]
        return []
    return [f"an input of the stated families, not {type(r).__name__}"]


def train_violations(r: SineTrain) -> list[str]:
    """The sine trains of the repaired claims (``strategies.sine_trains``)."""
    found = []
    if not abs(r.amplitude) <= TRAIN_AMP_MAX:
        found.append(f"a sine train with |amplitude| <= {TRAIN_AMP_MAX:g}")
    if not r.omega <= OMEGA_MAX:
        found.append(f"a sine train with omega <= {OMEGA_MAX:g}")
    if not (TRAIN_DECAY_LO <= r.decay <= 1.0 and r.chirp <= r.decay):
        found.append(f"a sine train with decay in [{TRAIN_DECAY_LO:g}, 1] and chirp <= decay")
    if r.half_periods > 2:
        found.append("a sine train with 1 or 2 half periods per piece")
    return found


def signal_violations(r, omega_max: float = OMEGA_MAX, trains: bool = False) -> list[str]:
    """The input hypotheses: lim r = R_inf > 0 and r of the stated families (``strategies.convergent_signals``;
    with ``trains`` also the sine trains of ``strategies.sine_trains``)."""
    R = r.limit
    if R is None or not R > 0:
        return ["lim r = R_inf > 0"]
    if isinstance(r, SineTrain) and trains:
        return train_violations(r)
    if isinstance(r, SaturatingBurst):
        return [] if r.omega <= omega_max else [f"a Fig. 4 input with omega <= {omega_max:g}"]
    if isinstance(r, Sum):
        if not (len(r.terms) == 2 and isinstance(r.terms[0], Step) and isinstance(r.terms[1], PiecewiseLinearSignal)):
            return ["a sum of a ramped step and a piecewise-linear input held after its last knot"]
        return [v for part in r.terms for v in _part_violations(part, SUM_LO, SUM_HI)]
    return _part_violations(r, INPUT_LO, R_TOP)


def horizon_violations(case, r) -> list[str]:
    """The horizon reaches the time r becomes constant, or the proven tail start of a Fig. 4 input."""
    if isinstance(r, SineTrain):
        t_min = r.piece_start(MIN_PIECES)
        return [] if case.t_end >= t_min else [f"horizon >= {t_min:g}, {MIN_PIECES} pieces of the sine train "
                                                  f"(t_end = {case.t_end!r})"]
    tb = constant_after(r)
    if tb is None and isinstance(r, SaturatingBurst):
        tb = burst_tail_start(r)
    if tb is not None and case.t_end < tb:
        return [f"horizon >= {tb:g}, when r becomes constant or monotone (t_end = {case.t_end!r})"]
    return []


def is_paper_fig4(case) -> bool:
    """Is ``case`` the paper's Fig. 4 case (``strategies.paper_fig4_case``), whatever its horizon?"""
    ref = paper_fig4_case(case.K)
    return (case.K in PAPER_GAINS and case.operator == ref.operator and case.signal == ref.signal
            and case.initial.u0 == ref.initial.u0 and case.initial.w0 is None)
