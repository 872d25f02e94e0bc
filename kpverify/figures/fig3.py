"""Fig. 3 of arXiv:2603.03891 (Case 1): the step r = 2 at t = 0.1 s, e(t), its exponential regime and rate."""

from __future__ import annotations

import math

import numpy as np

from ..signals import Step
from .common import E_FLOOR, FIT_MIN, call_str, e_at, sample_grid, timed_solve
from .plotting import error_plot, legend_outside, new_fig, save_png


def fig3_case(op, K: float, t_end: float = 3.0, n: int = 3000, notes=None) -> dict:
    """e(t) for the step, the final exponential regime and its rate (fitted and exact K s)."""
    notes = [] if notes is None else notes
    r = Step.paper_fig3()
    R = r.value
    call = call_str("Step.paper_fig3()", K, t_end)
    sol, wall = timed_solve(op, r, K, t_end, call, notes)
    turns = [ev for ev in sol.events if ev.kind == "turn"]
    # exact final regime from the model: the motion is monotone increasing (e >= 0 for a step up
    # from rest), so H follows the ascending branch through the initial state up to u_inf.
    state0 = op.initial_state(0.0)
    branch = op.branch(state0, 0.0, +1)
    u_inf = float(branch.level_set(R)[0])
    X, slopes = branch.segments()
    j = int(np.searchsorted(X, u_inf, side="left"))
    s_final = float(slopes[j])
    u_piece = float(X[j - 1]) if j > 0 else -math.inf
    w_piece = float(branch(u_piece))
    exact_rate = K * s_final
    # the time the solution enters the final piece
    i_f = int(np.flatnonzero(sol.u >= u_piece)[0]) if np.any(sol.u >= u_piece) else None
    t_f = float(sol.t[i_f]) if i_f is not None else math.nan
    # dense samples
    tt = sample_grid(sol, 0.0, t_end, n)
    e = e_at(sol, r, tt)
    u_dense, _ = sol.at(tt)
    # fit ln|e| on the final regime above the rounding floor
    fit = None
    if i_f is not None:
        tf = np.linspace(t_f, t_end, 2001)[1:]
        ef = np.abs(e_at(sol, r, tf))
        m = ef >= FIT_MIN
        if m.sum() >= 10:
            p = np.polyfit(tf[m], np.log(ef[m]), 1)
            resid = float(np.max(np.abs(np.log(ef[m]) - np.polyval(p, tf[m]))))
            fit = {"rate": float(-p[0]), "t_from": float(tf[m][0]), "t_to": float(tf[m][-1]),
                   "points": int(m.sum()), "max_log_residual": resid,
                   "rel_diff_to_exact": float(abs(-p[0] - exact_rate) / exact_rate) if exact_rate else math.nan}
    # plateaus: consecutive solver points with equal w (a flat piece or a rest): e = r - w constant
    # there (r is piecewise constant); contiguous ones with the same e are merged.  A rest with
    # e == 0 after the step is the rounding end of the exponential regime, reported separately.
    plateaus = []
    for a in range(sol.t.size - 1):
        if sol.t[a + 1] > sol.t[a] and sol.w[a + 1] == sol.w[a]:
            tm = 0.5 * (sol.t[a] + sol.t[a + 1])
            ev = float(r(tm) - sol.w[a])
            if ev == 0.0 and sol.t[a] >= r.t0:
                continue
            if plateaus and plateaus[-1]["t1"] == float(sol.t[a]) and plateaus[-1]["e"] == ev:
                plateaus[-1]["t1"] = float(sol.t[a + 1])
            else:
                plateaus.append({"t0": float(sol.t[a]), "t1": float(sol.t[a + 1]), "e": ev, "w": float(sol.w[a])})
    after = tt > r.t0
    zero_t = tt[after & (e == 0.0)]
    floor_t = tt[after & (np.abs(e) < E_FLOOR)]
    return {
        "K": K, "R": R, "t_end": t_end, "call": call, "wall_s": wall, "events": len(sol.events), "turns": len(turns),
        "error_estimate": float(sol.error_estimate),
        "u_end": float(sol.u[-1]), "e_end": float(e[-1]), "u_inf": u_inf,
        "final_piece": {"u_from": u_piece, "u_to": u_inf, "w_from": w_piece, "slope_s": s_final, "t_enter": t_f},
        "exact_rate": exact_rate, "fit": fit, "plateaus": plateaus,
        "t_first_exact_zero": float(zero_t[0]) if zero_t.size else None,
        "t_first_below_floor": float(floor_t[0]) if floor_t.size else None,
        "_plot": {"t": tt, "e": e, "u": u_dense},
    }


def assess_fig3(cases):
    ok_conv = all(abs(c["e_end"]) < 1e-4 and abs(c["u_end"] - c["u_inf"]) < 1e-3 for c in cases)
    rates = [c["fit"]["rate"] if c["fit"] else math.nan for c in cases]
    ok_fit = all(c["fit"] and c["fit"]["rel_diff_to_exact"] < 1e-6 for c in cases)
    ks = [c["K"] for c in cases]
    ratio = rates[-1] / rates[0] if rates[0] else math.nan
    plateau_txt = "; ".join(
        f"K={c['K']:g}: " + ", ".join(f"e={p['e']:.3g} on [{p['t0']:.4g}, {p['t1']:.4g}] s" for p in c["plateaus"])
        for c in cases)
    verdict = "AGREES" if ok_conv and ok_fit else "DISAGREES"
    return (f"{verdict}: e -> 0 and u -> u_inf = {cases[0]['u_inf']:g} (the point where Gamma_r = 2) for both K; "
            f"the final regime is exactly exponential with rate K*s (s = {cases[0]['final_piece']['slope_s']:g}, the slope "
            f"of the last piece; fitted/exact agree to <= 1e-6 relative: {ok_fit}), so the rate ratio "
            f"{ratio:.4g} equals the K ratio {ks[-1] / ks[0]:g}. Caveat: the rate depends on the slope of H at the "
            f"limit point as much as on K, and log|e| is not a straight line overall: flat parts of H freeze e "
            f"(plateaus: {plateau_txt}).")


def plot_fig3(cases, out):
    paths = []
    fig, ax, _ = error_plot(cases, "Fig. 3(a): control error, step r = 2 at t = 0.1 s", "e(t) = r(t) - H(u)(t)")
    legend_outside(fig, ax, extra=1.4)
    paths.append(save_png(fig, out / "fig3a_error.png"))
    fig, ax = new_fig()
    for c in cases:
        t, e = c["_plot"]["t"], np.abs(c["_plot"]["e"])
        m = e > 0
        ax.plot(t[m], np.log(e[m]), lw=2.5, alpha=0.8, label=f"K = {c['K']:g}")
        if c["fit"]:
            f = c["fit"]
            tf = np.array([c["final_piece"]["t_enter"], f["t_to"]])
            e0 = c["final_piece"]["w_from"]
            ax.plot(tf, np.log(c["R"] - e0) - c["exact_rate"] * (tf - c["final_piece"]["t_enter"]), ":",
                    color="k", lw=1.2, zorder=3,
                    label=f"K = {c['K']:g}: exact ln(R - w_a) - K s (t - t_a), K s = {c['exact_rate']:g} /s, "
                          f"fitted {f['rate']:.8g} /s")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("ln |e(t)|")
    ax.set_title("Fig. 3(b): logarithmic convergence (points with e = 0 omitted)")
    ax.grid(True, alpha=0.3)
    legend_outside(fig, ax, extra=2.2, fontsize=6.5)
    paths.append(save_png(fig, out / "fig3b_log_error.png"))
    return paths

