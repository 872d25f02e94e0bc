"""Fig. 4 of arXiv:2603.03891 (Case 2): the saturating burst r -> R_inf = 2 and the decay of e(t)."""

from __future__ import annotations

import math

import numpy as np

from ..signals import SaturatingBurst
from .common import call_str, e_at, sample_grid, timed_solve
from .plotting import error_plot, legend_outside, new_fig, save_png


def fig4_case(op, K: float, t_end: float = 3.0, n: int = 1500, notes=None) -> dict:
    """e(t) for the burst, its maximum, the tail (power-law exponent, monotonicity) and the quasi-static e."""
    notes = [] if notes is None else notes
    r = SaturatingBurst.paper_fig4()
    call = call_str("SaturatingBurst.paper_fig4()", K, t_end)
    sol, wall = timed_solve(op, r, K, t_end, call, notes)
    tt = sample_grid(sol, 0.0, t_end, n)
    e = e_at(sol, r, tt)
    ae = np.abs(e)
    i = int(np.argmax(ae))
    half = t_end / 2.0
    e_half = float(e_at(sol, r, [half])[0])
    e_end = float(e[-1])
    # local power-law exponent of the tail: |e| ~ t^-p between t_end/2 and t_end
    p = (-math.log(abs(e_end) / abs(e_half)) / math.log(2.0)) if e_end != 0 and e_half != 0 else math.nan
    # quasi-static tail: on the last linear piece (slope s) e' = r' - K s e, so e ~ r'/(K s) once the
    # transient has decayed; s from the solver's last two points (the same piece).
    du = float(sol.u[-1] - sol.u[-2])
    s_end = float((sol.w[-1] - sol.w[-2]) / du) if du != 0 else math.nan
    e_qs = float(r.derivative(t_end)) / (K * s_end) if s_end and math.isfinite(s_end) else math.nan
    tail = tt >= half
    monotone_tail = bool(np.all(np.diff(ae[tail]) <= 1e-12 * ae[tail][:-1] + 1e-15))
    return {
        "K": K, "t_end": t_end, "call": call, "wall_s": wall, "events": len(sol.events),
        "turns": sum(1 for ev in sol.events if ev.kind == "turn"), "error_estimate": float(sol.error_estimate),
        "max_abs_e": float(ae[i]), "t_max_abs_e": float(tt[i]), "e_half": e_half, "e_end": e_end,
        "r_end_minus_Rinf": float(r(t_end) - r.a1), "tail_exponent": p, "monotone_tail": monotone_tail,
        "slope_end": s_end, "e_quasi_static_end": e_qs,
        "u_end": float(sol.u[-1]), "w_end": float(sol.w[-1]),
        "_plot": {"t": tt, "e": e, "r": np.asarray(r(tt), float)},
    }


def assess_fig4(cases):
    ok = all(abs(c["e_end"]) < 1e-3 and c["monotone_tail"] for c in cases)
    verdict = "AGREES" if ok else "DISAGREES"
    mono = "decreases monotonically on [t_end/2, t_end]" if all(c["monotone_tail"] for c in cases) else \
        "is NOT monotone on [t_end/2, t_end] for every K"
    ex = "; ".join(f"K={c['K']:g}: |e({c['t_end']:g})| = {abs(c['e_end']):.3g} (quasi-static r'/(K s) = "
                   f"{c['e_quasi_static_end']:.3g}, s = {c['slope_end']:g}), local exponent over [t_end/2, t_end] "
                   f"{c['tail_exponent']:.2f}" for c in cases)
    return (f"{verdict}: |e| {mono} and is small at the horizon ({ex}). The approach is asymptotically algebraic, "
            f"e ~ r'/(K s) ~ t^-5 (r - 2 ~ -2 (h/t)^4), not exponential; for the smaller K the transient still "
            f"dominates at the horizon (larger local exponent).")


def plot_fig4(cases, out):
    paths = []
    fig, ax = new_fig()
    c = cases[0]
    ax.plot(c["_plot"]["t"], c["_plot"]["r"], color="k")
    ax.axhline(2.0, color="gray", ls=":", lw=1)
    ax.set_xlabel("t [s]")
    ax.set_ylabel("r(t)")
    ax.set_title("Fig. 4(a): input, r -> R_inf = 2")
    ax.grid(True, alpha=0.3)
    paths.append(save_png(fig, out / "fig4a_input.png"))
    fig, ax, _ = error_plot(cases, "Fig. 4(b): control error")
    legend_outside(fig, ax, extra=1.4)
    paths.append(save_png(fig, out / "fig4b_error.png"))
    return paths

