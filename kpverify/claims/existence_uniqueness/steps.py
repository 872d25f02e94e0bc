"""The step sizes of the existence-uniqueness check: horizon, the input's time scale, regimes.

The coarse Euler step resolves the input (h <= tau_r / RESOLVE), the dynamics (K L h <= DYN /
N_COARSE) and every regime of the reference solution (PHASES steps at least), within N_MAX steps
(docs/claims/existence_uniqueness.md).
"""

from __future__ import annotations

import math

import numpy as np

from ...scenario import Scenario

#: coarse Euler steps over the horizon (then 2x and 4x as many): 7 * N_COARSE steps per case
N_COARSE = 250
#: horizon: at most T_MAX, and at most DYN time constants 1/(K L)
T_MAX = 2.0
DYN = 10.0
#: the coarse step resolves the input: h <= tau_r / RESOLVE, tau_r = (max r - min r) / Lip r
RESOLVE = 16.0
#: ... and every regime (time between two switches of the reference solution) spans >= PHASES coarse steps
PHASES = 4.0
#: at most this many coarse steps (the horizon is shortened instead)
N_MAX = 4000


def signal_time_scale(r) -> float:
    """tau_r = (sup r - inf r) / Lip r: the time r needs to move across its range at full speed (inf if constant).

    A forward-Euler step much longer than a fast rise of r sees it as a jump at a
    grid-dependent phase; its error is still O(h) but not yet a regular C h, so
    the observed order is meaningful only for h << tau_r.
    """
    lo, hi = r.bounds
    L = float(r.lipschitz)
    if not L > 0 or not hi > lo:
        return math.inf
    return (hi - lo) / L


def horizon(K: float, L: float, tau_r: float = math.inf) -> float:
    """min(T_MAX, DYN/(K L), N_MAX tau_r/RESOLVE): a few time constants, within N_MAX input-resolving steps."""
    kl = K * max(L, 0.0)
    t = T_MAX if kl * T_MAX <= DYN else DYN / kl
    if math.isfinite(tau_r):
        t = min(t, N_MAX * tau_r / RESOLVE)
    return t


def shortest_regime(event_times, t_end: float) -> float:
    """The shortest time between consecutive regime switches (from t = 0), inf if there is none."""
    ts = np.unique(np.concatenate([[0.0], np.asarray([t for t in event_times if 0 < t < t_end], float)]))
    return float(np.min(np.diff(ts))) if ts.size > 1 else math.inf


def coarse_steps(case: Scenario, events=()) -> int:
    """N_COARSE, or more so that h = t_end/N <= tau_r/RESOLVE and <= (shortest regime)/PHASES (at most N_MAX).

    ``events``: the reference solution's regime switches (turns and knots of the branch).  A regime
    shorter than a few steps makes Euler's error depend on the phase of its grid at the switches.
    """
    _, r = case.build()
    n = N_COARSE
    tau = signal_time_scale(r)
    if math.isfinite(tau):
        n = max(n, int(math.ceil(case.t_end * RESOLVE / tau * (1 - 1e-12))))
    gap = shortest_regime([ev.t for ev in events if ev.kind in ("turn", "piece")], case.t_end)
    if math.isfinite(gap) and gap > 0:
        n = max(n, int(math.ceil(case.t_end * PHASES / gap)))
    return min(n, N_MAX)
