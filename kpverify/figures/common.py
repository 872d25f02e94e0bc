"""What the figures share: the paper's gains and words, timed reference solves, e(t) on sample grids."""

from __future__ import annotations

import time

import numpy as np

from ..solvers import solve

GAINS = (10.0, 50.0)
FIG5_HZ = (0.01, 0.1, 1.0, 10.0)
#: |e| below this is treated as the rounding floor of e = r - w (w ~ 1, u ~ 7).
E_FLOOR = 1e-12
#: ln|e| is fitted where |e| >= FIT_MIN (well above the floor, so rounding does not bend the line).
FIT_MIN = 1e-10
#: a single solve (or steady state) slower than this (s) is reported as slow in figures.md.
SLOW_SOLVE_S = 2.0

PAPER_TEXT = {
    "fig3": "convergence clearly in line with the constant-input theorem (Theorem 3.4); "
            "exponential convergence rate depends on K",
    "fig4": "control error apparently converging to zero (Theorem 3.5)",
    "fig5": "qualitatively in accord with the linear transfer-function analysis of [2] (cf. [2, Fig. 7])",
}


def call_str(signal_expr: str, K: float, t_end: float, u0: float = 0.0, w0: str = "None") -> str:
    """The Python call that reproduces a solve (shown in figures.md and in the slow-solve notes)."""
    return (f"kpverify.solve(MSMAModel(), {signal_expr}, K={K:g}, u0={u0!r}, w0={w0}, "
            f"t_end={t_end!r}, method='reference')")


def timed_solve(op, r, K, t_end, call, notes, u0=0.0, w0=None):
    """solve(...) with wall time; slow solves are noted with the exact call."""
    c0, t0 = time.process_time(), time.perf_counter()
    sol = solve(op, r, K=K, u0=u0, w0=w0, t_end=t_end, method="reference")
    wall, cpu = time.perf_counter() - t0, time.process_time() - c0
    if wall > SLOW_SOLVE_S:
        notes.append(f"slow reference solve: {wall:.2f} s wall ({cpu:.2f} s CPU) for `{call}` "
                     f"({len(sol.events)} events, nfev={sol.nfev})")
    return sol, wall


def e_at(sol, r, times):
    """e = r - w of the solution at ``times``."""
    times = np.asarray(times, dtype=float)
    _, w = sol.at(times)
    return np.asarray(r(times), dtype=float) - w


def sample_grid(sol, a, b, n):
    """n+1 uniform times on [a, b] plus the solver's own points (events) inside."""
    tt = np.linspace(a, b, n + 1)
    ev = sol.t[(sol.t > a) & (sol.t < b)]
    return np.union1d(tt, ev)
