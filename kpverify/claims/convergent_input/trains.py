"""omega(u) for a slowly converging oscillation (``SineTrain``): the band argument (arXiv:2603.03891, Thm 3.5).

With eps = sup_{t >= T0} |r(t) - R_inf| (the train's envelope), H(u)(T0) in [R_inf - eps, R_inf + eps]
stays there for every t >= T0 (H moves only with u, and u' = K (r - H) points back into the band),
so u(t) lies in O(eps) = [u_L(R_inf - eps), u_R(R_inf + eps)] for every t >= T0, and O(eps) shrinks to
E(R_inf) = [u_L, u_R] as eps -> 0.  ``train_omega`` checks the band at T0 with the solver's error
estimate and reports the late range of u on [T0, T] (the observable omega(u)), the proven enclosure
O(eps) and whether u sweeps an interval or drifts along a flat.  docs/claims/convergent_input.md.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ...dynamics import boundary_pair, equilibrium_interval, highest_below, lowest_reaching, solve_case
from ...signals import SineTrain
from ..base import Undecided
from .strategies import flat_at

EPS = float(np.finfo(float).eps)
#: pieces the horizon must hold (the band is checked at the start of piece n // 2 of the n pieces)
MIN_PIECES = 8


@dataclass
class TrainOmega:
    """What the band argument proves about omega(u) for a sine-train input, and what the solution shows."""

    R: float
    eps: float  # sup_{t >= T0} |r - R|
    T0: float
    T: float
    late: tuple[float, float]  # (min, max) of the computed u on [T0, T]
    halves: tuple[float, float]  # widths of the computed late range on [T0, Tm] and [Tm, T]
    enclosure: tuple[float, float]  # O(eps): u(t) lies here for every t >= T0 (proven)
    equilibrium: tuple[float, float]  # E(R) = [u_L, u_R]
    error: float  # the solver's error estimate of u
    interval: bool  # a non-decaying sweep, wide in both halves of [T0, T]: omega(u) is an interval, not a point
    flats: list = field(default_factory=list)  # flats at level R the late range runs along: (curve, lo, hi, overlap)

    @property
    def allowance(self) -> tuple[float, float]:
        """How far O(eps) reaches beyond E(R) on the left and on the right (-> 0 as eps -> 0)."""
        return (max(self.equilibrium[0] - self.enclosure[0], 0.0), max(self.enclosure[1] - self.equilibrium[1], 0.0))

    @property
    def excess(self) -> float:
        """How far the late range leaves O(eps) (0 when the band argument and the solution agree)."""
        return max(self.enclosure[0] - self.late[0], self.late[1] - self.enclosure[1], 0.0)

    @property
    def distance(self) -> float:
        """How far the late range reaches outside E(R) (not counting the allowance)."""
        return max(self.equilibrium[0] - self.late[0], self.late[1] - self.equilibrium[1], 0.0)


def is_train(r) -> bool:
    return isinstance(r, SineTrain)


def _range(sol, a: float, b: float, which: int = 0) -> tuple[float, float]:
    """(min, max) of u (which = 0) or H(u) (1) on [a, b]: u is monotone between the reference solver's
    points (every turn is one), and H(u) is monotone along a monotone u."""
    ends = sol.at([a, b])[which]
    t = np.asarray(sol.t)
    inner = np.asarray(sol.u if which == 0 else sol.w)[(t > a) & (t < b)]
    vals = np.concatenate([np.asarray(ends, float).reshape(-1), inner.reshape(-1)])
    return float(vals.min()), float(vals.max())


def train_omega(case, method="reference") -> TrainOmega:
    """The band argument on ``case`` (a SineTrain input), from the solution by ``method``; Undecided if it fails."""
    op, r = case.build()
    R = float(r.offset)
    T = float(case.t_end)
    n = r._piece(T)
    if n < MIN_PIECES:
        raise Undecided(f"the horizon holds fewer than {MIN_PIECES} pieces of the sine train")
    T0 = r.piece_start(n // 2)
    eps = r.envelope(T0)
    sol = solve_case(case, 0, method)
    err = float(sol.error_estimate)
    if not math.isfinite(err):
        raise Undecided("no error estimate")
    _, H0 = sol.at([T0])
    H0 = float(np.asarray(H0).reshape(-1)[0])
    dH = err * (1.0 + float(op.lipschitz)) + 64 * EPS * max(1.0, abs(R))
    if not abs(H0 - R) <= eps - dH:
        raise Undecided("H(u)(T0) is not inside the envelope band [R_inf - eps, R_inf + eps] at T0 "
                        "(half the horizon)")
    E = equilibrium_interval(op, R)
    if E is None:
        raise Undecided("R_inf outside the range of a boundary curve")
    left, right = boundary_pair(op)
    enclosure = (float(lowest_reaching(left, R - eps)), float(highest_below(right, R + eps)))
    if not (math.isfinite(enclosure[0]) and math.isfinite(enclosure[1])):
        raise Undecided("the band's enclosure of u is unbounded")
    late = _range(sol, T0, T)
    Tm = 0.5 * (T0 + T)
    h1, h2 = _range(sol, T0, Tm), _range(sol, Tm, T)
    halves = (h1[1] - h1[0], h2[1] - h2[0])
    scale = max(1.0, abs(late[0]), abs(late[1]))
    thr = max(1e-6 * scale, 1e3 * err)
    # the sweep persists: the train's half-period swing S = 2 K |a| / omega does not decay (chirp = decay),
    # u sweeps at least S/4 in both halves of the late window (the second at least half the first), and
    # H(u) stays within the envelope eps(Tm) on the second half (u integrates r - H with H nearly fixed;
    # a single-valued H that tracks r gives a sweep that dies out instead)
    swing = 2.0 * case.K * abs(r.amplitude) / r.omega
    hl = _range(sol, Tm, T, which=1)
    interval = (r.chirp == r.decay and min(halves) > max(thr, 0.25 * swing) and halves[1] >= 0.5 * halves[0]
                and hl[1] - hl[0] <= r.envelope(Tm))
    flats = []
    for name, a, b in flat_at(op, R):
        overlap = min(b, late[1]) - max(a, late[0])
        if overlap > thr:
            flats.append((name, a, b, overlap))
    return TrainOmega(R, eps, T0, T, late, halves, enclosure, (float(E[0]), float(E[1])), err, interval, flats)
