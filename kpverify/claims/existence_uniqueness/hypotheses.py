"""Which stated hypotheses of the existence-uniqueness claims a Cauchy problem fails."""

from __future__ import annotations

import math

from ...operators import KPOperator, MSMAModel, PrandtlIshlinskii
from ...signals import Constant, PiecewiseLinearSignal, Sine, Step
from ..lipschitz_estimate.hypotheses import admissible, curve_violations
from .steps import horizon, signal_time_scale
from .strategies import K_RANGE, STEP_T0_MAX


def within(x: float, lo_hi) -> bool:
    lo, hi = lo_hi
    return lo <= x <= hi


def cauchy_problem_violations(case, r_range, u0_range, *, numerical: bool) -> list[str]:
    """Assumption 1 (ordered Lipschitz curves, Lipschitz r) and the ranges, state and horizon the texts state.

    The as-stated claim also names the input families (no Fig.-4 bursts; steps rising by ``STEP_T0_MAX``).
    """
    op, r = case.build()
    out = []
    if numerical and not isinstance(op, (MSMAModel, PrandtlIshlinskii, KPOperator)):
        out.append("one of the numerical section's models (MSMA-like, PI, KP)")
    if not numerical and not getattr(op, "is_generalized_play", False):
        out.append("H a generalized play")
    else:
        out += curve_violations(op, lipschitz=True, max_slope=None)
    if not math.isfinite(r.lipschitz):
        out.append("r Lipschitz")
    if not numerical and not isinstance(r, (Constant, Step, Sine, PiecewiseLinearSignal)):
        out.append("r a constant, ramped step, sine, piecewise-linear input or triangle wave")
    if not numerical and isinstance(r, Step) and not (r.t0 <= STEP_T0_MAX and r.rise > 0):
        out.append(f"a step ramped (rise > 0) and starting to rise by t = {STEP_T0_MAX:g}")
    lo, hi = r.bounds
    if not (within(lo, r_range) and within(hi, r_range)):
        out.append(f"r with values in [{r_range[0]:g}, {r_range[1]:g}]")
    if not (case.K > 0 and within(case.K, K_RANGE)):
        out.append(f"K in [{K_RANGE[0]:g}, {K_RANGE[1]:g}]")
    if not within(case.initial.u0, u0_range):
        out.append(f"u0 in [{u0_range[0]:g}, {u0_range[1]:g}]")
    if not admissible(op, case.initial.u0, case.initial.w0):
        out.append("w0 admissible at u0")
    if case.t_end != horizon(case.K, op.lipschitz, signal_time_scale(r)):
        out.append("the horizon min(T_MAX, DYN/(K L), N_MAX tau_r/RESOLVE)")
    return out
