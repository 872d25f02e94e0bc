"""The setting of the boundedness and error-bound theorems: its constants, its solution, its hypotheses.

Both theorems assume (besides Assumption 1) constants H > 0 and R_inf with 0 <= H(u(t)) <= H and
0 < r(t) <= R_inf < H for all t >= 0.  The constants are taken at the edge the statement allows,
R_inf = sup r and H = max(sup H(u(t)), next float above R_inf): a bound that holds for the smallest
constants holds for all larger ones (docs/claims/boundedness.md).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ...dynamics import invariant_interval, solve_case, trajectory
from ...signals import Constant, PiecewiseLinearSignal, Sine, Step
from ..base import Undecided
from ..lipschitz_estimate.hypotheses import admissible, curve_violations
from .strategies import K_RANGE, T_END

#: points of the uniform measurement grid (added to every solver point)
GRID_N = 4001


def edge_constants(r, w_max: float) -> tuple[float, float]:
    """(R_inf, H) at the edge the hypotheses allow: R_inf = sup r, H = max(sup w, R_inf^+)."""
    R_inf = float(r.bounds[1])
    H = max(float(w_max), math.nextafter(R_inf, math.inf))
    return R_inf, H


def hypotheses_hold_along(w: np.ndarray, H: float) -> bool:
    """0 <= H(u(t)) <= H at every measured point (up to 1e-12)."""
    return bool(np.all(w >= -1e-12) and np.all(w <= H + 1e-12))


@dataclass(frozen=True)
class SettingRun:
    """A case's solution on the measurement grid (t, u, w) with the edge constants (R_inf, H)."""

    op: object
    r: object
    sol: object
    t: np.ndarray
    u: np.ndarray
    w: np.ndarray
    R_inf: float
    H: float

    @property
    def e(self) -> np.ndarray:
        """The error e = r - H(u) on the grid."""
        return np.asarray(self.r(self.t)) - self.w

    def require_hypotheses(self) -> None:
        """Raise ``Undecided`` unless 0 <= H(u(t)) <= H along the solution."""
        if not hypotheses_hold_along(self.w, self.H):
            raise Undecided("0 <= H(u(t)) fails along the solution")


def run_setting(case, method) -> SettingRun:
    """Solve the case's first initial state with ``method``; the trajectory and the edge constants."""
    op, r = case.build()
    sol = solve_case(case, 0, method)
    t, u, w = trajectory(sol, GRID_N)
    R_inf, H = edge_constants(r, float(np.max(w)))
    return SettingRun(op, r, sol, t, u, w, R_inf, H)


def setting_violations(case, *, repaired: bool = False) -> list[str]:
    """The stated hypotheses of the setting (and, ``repaired``, the added one) that ``case`` fails."""
    op, r = case.build()
    if not getattr(op, "is_generalized_play", False):
        return ["H a generalized play"]
    out = curve_violations(op, lipschitz=True, max_slope=None)
    lo, hi = op.output_range
    if not (lo >= 0 and math.isfinite(hi)):
        out.append("curves with values in [0, c]")
    if not isinstance(r, (Constant, Step, Sine, PiecewiseLinearSignal)) or not math.isfinite(r.lipschitz):
        out.append("r Lipschitz: a constant, ramped step, sine, piecewise-linear input or triangle wave")
    r_lo, r_hi = r.bounds
    if not (r_lo > 0 and math.isfinite(r_hi)):
        out.append("r with values in (0, c']")
    if not (K_RANGE[0] <= case.K <= K_RANGE[1]):
        out.append(f"K in [{K_RANGE[0]:g}, {K_RANGE[1]:g}]")
    if not admissible(op, case.initial.u0, case.initial.w0):
        out.append("w0 admissible at u0")
    if case.t_end != T_END:
        out.append(f"horizon {T_END:g}")
    if repaired and invariant_interval(op, r, case.initial.u0) is None:
        out.append("gamma_r reaches sup r and gamma_l reaches inf r (the repaired hypothesis)")
    return out
