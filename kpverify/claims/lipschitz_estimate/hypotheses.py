"""Which stated hypotheses of the operator claims a case fails (``Claim.violated_hypotheses``).

Checked from what a case records: the curves (ordered, Lipschitz and how steep), the common grid
and its sample count, the window, the initial states (admissible, equal) and, for the numerical
section, the kind of operator.  The inputs' centre and amplitude are not recorded and not checked.
"""

from __future__ import annotations

import math

import numpy as np

from ...curves import check_ordered
from ...errors import ParameterError, ParameterTypeError
from ...operators import KPOperator, MSMAModel, PrandtlIshlinskii
from .measurement import structure
from .strategies import MAX_SAMPLES, MAX_SLOPE

#: relative slack of the slope bound (the knots of a near-jump are rounded)
SLOPE_SLACK = 1e-6


def admissible(op, u0: float, w0) -> bool:
    """w0 in [gamma_r(u0), gamma_l(u0)] (element-wise): the projection (rv) leaves it unchanged."""
    if w0 is None:
        return False
    try:
        s = np.asarray(op.initial_state(float(u0), w0), dtype=float)
    except (ParameterError, ParameterTypeError):
        return False
    w = np.asarray(w0, dtype=float)
    return s.shape == w.shape and bool(np.array_equal(s, w))


def curve_violations(op, *, lipschitz: bool, max_slope: float | None) -> list[str]:
    """gamma_r <= gamma_l for every element; with ``lipschitz`` finite slopes; slopes <= ``max_slope``."""
    out = []
    for i, e in enumerate(structure(op)[0]):
        try:
            check_ordered(e.right, e.left)
        except ParameterError:
            out.append(f"gamma_r <= gamma_l (element {i})")
        L = max(e.left.lipschitz, e.right.lipschitz)
        if lipschitz and not math.isfinite(L):
            out.append(f"Lipschitz gamma_l, gamma_r (element {i})")
        elif max_slope is not None and L > max_slope * (1 + SLOPE_SLACK):
            out.append(f"curves no steeper than slope {max_slope:.3g} (element {i}: {L:.3g})")
    return out


def grid_violations(case) -> list[str]:
    """Continuous piecewise-linear inputs on one strictly increasing grid; a window t1 <= t2 in it."""
    t, u1, u2 = (np.asarray(a, dtype=float) for a in (case.t, case.u1, case.u2))
    if not (t.ndim == 1 and t.shape == u1.shape == u2.shape and t.size >= 2):
        return ["u1, u2 sampled on one grid of at least 2 points"]
    out = []
    if not (np.all(np.isfinite(t)) and np.all(np.isfinite(u1)) and np.all(np.isfinite(u2))):
        out.append("finite samples")
    if not np.all(np.diff(t) > 0):
        out.append("a strictly increasing time grid")
    if t.size > MAX_SAMPLES + 1:
        out.append(f"at most {MAX_SAMPLES + 1} samples")
    i1, i2 = case.window
    if not 0 <= i1 <= i2 < t.size:
        out.append("a window t1 <= t2 inside [0, T]")
    return out


def state_violations(case, op, states: str) -> list[str]:
    """``states``: "admissible" (w0k at u_k(0)), "equal" (one w0, admissible at u1(0)), "equal-any", "any"."""
    w01, w02 = case.w01, case.w02
    if any(w is None or not np.all(np.isfinite(np.asarray(w, float))) for w in (w01, w02)):
        return ["finite initial states w01, w02"]
    out = []
    if states.startswith("equal") and not np.array_equal(np.asarray(w01, float), np.asarray(w02, float)):
        out.append("one initial state w0 for both inputs")
    if states == "admissible":
        if not admissible(op, case.u1[0], w01):
            out.append("w01 admissible at u1(0)")
        if not admissible(op, case.u2[0], w02):
            out.append("w02 admissible at u2(0)")
    elif states == "equal" and not admissible(op, case.u1[0], w01):
        out.append("w0 admissible at u1(0)")
    return out


def operator_case_violations(case, *, states: str, lipschitz: bool = False, numerical: bool = False) -> list[str]:
    """The hypotheses of an operator claim that ``case`` fails (see the functions above)."""
    op = case.build()
    try:
        structure(op)
    except ParameterTypeError:
        return ["H a generalized play or a parallel connection of generalized plays"]
    out = []
    if numerical and not isinstance(op, (MSMAModel, PrandtlIshlinskii, KPOperator)):
        out.append("one of the numerical section's models (MSMA-like, PI, KP)")
    out += curve_violations(op, lipschitz=lipschitz, max_slope=None if numerical else MAX_SLOPE)
    return out + grid_violations(case) + state_violations(case, op, states)
