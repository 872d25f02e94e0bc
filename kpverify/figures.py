"""Reproduce the paper's "Numerical Cases" (Figs. 3-5) with the ILLUSTRATIVE MSMA-like model.

The paper's hysteresis H is identified from an MSMA actuator and its parameters are
not published; here H is :class:`kpverify.operators.msma.MSMAModel` with its default,
hand-chosen parameters, so the numbers below are those of an illustrative model and
are *not* expected to match the paper's plots -- only the qualitative statements the
paper's text makes about its figures are checked.

Everything is computed with ``kpverify.solve(..., method="reference")`` (the
event-driven closed-form solver), from u0 = 0 and the operator's default state at u0
(H(u0) = Gamma_r(0) = 0).  ``run_figures(out_dir)`` writes

* ``fig3a_error.png``, ``fig3b_log_error.png``  -- Case 1, step r = 2 at t = 0.1 s;
* ``fig4a_input.png``, ``fig4b_error.png``      -- Case 2, the saturating burst;
* ``fig5a_max_error.png``, ``fig5b_error_1hz.png`` -- Case 3, the sine sweep;
* ``figures.md`` (the table of numbers and of agreement with the paper's text) and
  ``figures.json`` (the same numbers, machine readable).

Reading of the paper's Fig. 5 frequencies: the text writes "omega = (2 pi)^-1 x
{0.01, 0.1, 1, 10} rad/s" but plots in Hz; we use f in {0.01, 0.1, 1, 10} Hz and
omega = 2 pi f (``Sine.paper_fig5(f)``).
"""

from __future__ import annotations

import io
import json
import math
import time
from pathlib import Path

import numpy as np

from .io import write_bytes_atomic, write_text_atomic
from .operators.msma import MSMAModel
from .signals import SaturatingBurst, Sine, Step
from .solvers import solve

GAINS = (10.0, 50.0)
FIG5_HZ = (0.01, 0.1, 1.0, 10.0)
#: |e| below this is treated as the rounding floor of e = r - w (w ~ 1, u ~ 7).
E_FLOOR = 1e-12
#: ln|e| is fitted where |e| >= FIT_MIN (well above the floor, so rounding does not bend the line).
FIT_MIN = 1e-10
#: a single solve slower than this (s) is reported as slow in figures.md.
SLOW_SOLVE_S = 2.0

PAPER_TEXT = {
    "fig3": "convergence clearly in line with the constant-input theorem (Theorem 3.4); "
            "exponential convergence rate depends on K",
    "fig4": "control error apparently converging to zero (Theorem 3.5)",
    "fig5": "qualitatively in accord with the linear transfer-function analysis of [2] (cf. [2, Fig. 7])",
}


# ----------------------------------------------------------------------------------------------
# helpers
# ----------------------------------------------------------------------------------------------
def _call_str(signal_expr: str, K: float, t_end: float, u0: float = 0.0, w0: str = "None") -> str:
    return (f"kpverify.solve(MSMAModel(), {signal_expr}, K={K:g}, u0={u0!r}, w0={w0}, "
            f"t_end={t_end!r}, method='reference')")


def _timed_solve(op, r, K, t_end, call, notes, u0=0.0, w0=None):
    """solve(...) with wall time; slow solves are noted with the exact call."""
    c0, t0 = time.process_time(), time.perf_counter()
    sol = solve(op, r, K=K, u0=u0, w0=w0, t_end=t_end, method="reference")
    wall, cpu = time.perf_counter() - t0, time.process_time() - c0
    if wall > SLOW_SOLVE_S:
        notes.append(f"slow reference solve: {wall:.2f} s wall ({cpu:.2f} s CPU) for `{call}` "
                     f"({len(sol.events)} events, nfev={sol.nfev})")
    return sol, wall


def _e_at(sol, r, times):
    times = np.asarray(times, dtype=float)
    _, w = sol.at(times)
    return np.asarray(r(times), dtype=float) - w


def _grid(sol, a, b, n):
    """n+1 uniform times on [a, b] plus the solver's own points (events) inside."""
    tt = np.linspace(a, b, n + 1)
    ev = sol.t[(sol.t > a) & (sol.t < b)]
    return np.union1d(tt, ev)


def _max_abs_e(sol, r, a, b, n=400, n_refine=3):
    """max |e| on [a, b]: dense samples + the solver's event points, refined by bounded Brent.

    Returns (max, time of max).  The ``n_refine`` largest local maxima of the samples are
    refined with ``scipy.optimize.minimize_scalar(method="bounded")`` on the bracket of
    their neighbours (|e| is continuous and piecewise smooth between events).
    """
    from scipy.optimize import minimize_scalar

    tt = _grid(sol, a, b, n)
    ae = np.abs(_e_at(sol, r, tt))
    i_best = int(np.argmax(ae))
    best, t_best = float(ae[i_best]), float(tt[i_best])
    inner = np.flatnonzero((ae[1:-1] >= ae[:-2]) & (ae[1:-1] >= ae[2:])) + 1
    cand = inner[np.argsort(-ae[inner])][:n_refine] if inner.size else []
    for i in cand:
        lo, hi = float(tt[i - 1]), float(tt[i + 1])
        res = minimize_scalar(lambda x: -abs(float(_e_at(sol, r, [x])[0])), bounds=(lo, hi), method="bounded",
                              options={"xatol": 1e-13 * max(1.0, hi)})
        if -res.fun > best:
            best, t_best = float(-res.fun), float(res.x)
    return best, t_best


def _fmt(x, d=4):
    if x is None:
        return "-"
    if isinstance(x, str):
        return x
    if x == 0:
        return "0"
    if not math.isfinite(x):
        return str(x)
    a = abs(x)
    if a >= 1e4 or a < 1e-3:
        return f"{x:.{d - 1}e}"
    return f"{x:.{d}g}"


def _save_png(fig, path: Path) -> Path:
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    FigureCanvasAgg(fig)
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=110)
    return write_bytes_atomic(path, buf.getvalue())


def _new_fig(w=6.4, h=4.0):
    from matplotlib.figure import Figure

    fig = Figure(figsize=(w, h))
    return fig, fig.add_subplot(1, 1, 1)


# ----------------------------------------------------------------------------------------------
# Case 1 (Fig. 3): step r = 2 at t = 0.1 s
# ----------------------------------------------------------------------------------------------
def fig3_case(op, K: float, t_end: float = 3.0, n: int = 3000, notes=None) -> dict:
    """e(t) for the step, the final exponential regime and its rate (fitted and exact K s)."""
    notes = [] if notes is None else notes
    r = Step.paper_fig3()
    R = r.value
    call = _call_str("Step.paper_fig3()", K, t_end)
    sol, wall = _timed_solve(op, r, K, t_end, call, notes)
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
    tt = _grid(sol, 0.0, t_end, n)
    e = _e_at(sol, r, tt)
    u_dense, _ = sol.at(tt)
    # fit ln|e| on the final regime above the rounding floor
    fit = None
    if i_f is not None:
        tf = np.linspace(t_f, t_end, 2001)[1:]
        ef = np.abs(_e_at(sol, r, tf))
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


# ----------------------------------------------------------------------------------------------
# Case 2 (Fig. 4): the saturating burst
# ----------------------------------------------------------------------------------------------
def fig4_case(op, K: float, t_end: float = 3.0, n: int = 1500, notes=None) -> dict:
    notes = [] if notes is None else notes
    r = SaturatingBurst.paper_fig4()
    call = _call_str("SaturatingBurst.paper_fig4()", K, t_end)
    sol, wall = _timed_solve(op, r, K, t_end, call, notes)
    tt = _grid(sol, 0.0, t_end, n)
    e = _e_at(sol, r, tt)
    ae = np.abs(e)
    i = int(np.argmax(ae))
    half = t_end / 2.0
    e_half = float(_e_at(sol, r, [half])[0])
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


# ----------------------------------------------------------------------------------------------
# Case 3 (Fig. 5): the sine sweep, steady-state max |e|
# ----------------------------------------------------------------------------------------------
def _period_stats(sol, r, T, n_per):
    """max |e| on the last two periods of ``sol`` and the period-to-period differences."""
    t_end = sol.t_end
    m_last, t_last = _max_abs_e(sol, r, t_end - T, t_end, n_per)
    m_prev, _ = _max_abs_e(sol, r, t_end - 2 * T, t_end - T, n_per)
    ph = np.linspace(0.0, T, n_per + 1)
    u1, w1 = sol.at(t_end - T + ph)
    u0, w0 = sol.at(np.clip(t_end - 2 * T + ph, 0.0, None))
    return {
        "max_abs_e_last": m_last, "t_max_last": t_last, "max_abs_e_prev": m_prev,
        "d_max_abs_e": abs(m_last - m_prev),
        "d_w_sup": float(np.max(np.abs(w1 - w0))),
        "d_u_period": float(u1[-1] - u1[0]),
    }


def steady_state_case(op, r, K: float, expr: str, periods: int = 5, tol: float = 1e-6, max_periods: int = 100,
                      chunk: int = 5, n_per: int = 400, notes=None, plot: bool = True) -> dict:
    """Steady-state max |e| of the T-periodic input ``r`` (T = ``r.period``); see :func:`fig5_case`.

    ``expr`` is the Python expression of ``r`` shown in the ``call`` strings; ``plot=False``
    skips the dense e(t) of the first run (the ``_plot`` key).
    """
    notes = [] if notes is None else notes
    T = r.period
    t5 = periods * T
    call = _call_str(expr, K, t5)
    sol, wall = _timed_solve(op, r, K, t5, call, notes)
    st5 = _period_stats(sol, r, T, n_per)
    first = sol
    total, err_sum, err_max, wall_total = periods, sol.error_estimate, sol.error_estimate, wall
    st = st5

    def settled(s):
        return s["d_max_abs_e"] <= tol and s["d_w_sup"] <= tol and abs(s["d_u_period"]) <= tol

    while not settled(st) and total < max_periods:
        c = min(chunk, max_periods - total)
        c = max(c, 2)
        w0 = np.asarray(sol.final_state, float)
        call_c = _call_str(expr, K, c * T, u0=float(sol.u[-1]), w0=f"{w0.tolist()!r}")
        sol, wall_c = _timed_solve(op, r, K, c * T, call_c, notes, u0=float(sol.u[-1]), w0=w0)
        st = _period_stats(sol, r, T, n_per)
        total += c
        err_sum += sol.error_estimate
        err_max = max(err_max, sol.error_estimate)
        wall_total += wall_c
    out = {
        "K": K, "period": T, "call": call,
        "wall_s_5": wall, "wall_s_total": wall_total, "events_5": len(first.events),
        "error_estimate_5": float(first.error_estimate), "error_estimate_sum": float(err_sum),
        "error_estimate_max": float(err_max),
        "at_5_periods": st5, "periods": total, "final": st, "settled": bool(settled(st)),
        "max_abs_e": st["max_abs_e_last"],
    }
    if plot:
        # e(t) of the first run, for the time plot
        tt = _grid(first, 0.0, t5, 250 * periods)
        out["_plot"] = {"t": tt, "e": _e_at(first, r, tt)}
    return out


def fig5_case(op, hz: float, K: float, periods: int = 5, tol: float = 1e-6, max_periods: int = 100,
              chunk: int = 5, n_per: int = 400, notes=None) -> dict:
    """Steady-state max |e| over the last period of a >= ``periods``-period simulation.

    Settled when, between the last two periods, max |e| differs by <= tol, w(t) and
    w(t - T) differ by <= tol and u(t) - u(t - T) <= tol at the period end.  Otherwise the
    run is continued (from the exact final u and state -- r is T-periodic, so restarting
    at t = 0 is the same as continuing) by ``chunk`` periods, up to ``max_periods``.
    (The computation is :func:`steady_state_case` on ``Sine.paper_fig5(hz)``.)
    """
    r = Sine.paper_fig5(hz)
    case = steady_state_case(op, r, K, f"Sine.paper_fig5({hz:g})", periods=periods, tol=tol,
                             max_periods=max_periods, chunk=chunk, n_per=n_per, notes=notes)
    return {"hz": hz, "omega": r.omega, **case}


def linear_prediction(A: float, omega, k: float, K: float):
    """max |e| of the linearised loop u' = K (r - k u), e = r - k u: A omega / sqrt(omega^2 + (k K)^2)."""
    omega = np.asarray(omega, float)
    return A * omega / np.sqrt(omega ** 2 + (k * K) ** 2)


def fig5_slopes(op: MSMAModel, A0: float = 1.1, A: float = 1.0) -> dict:
    """Representative slopes of the model's branches for the linear prediction.

    ``k_avg`` = 2A / (u_hi - u_lo), the average slope of the quasi-static loop of
    r in [A0 - A, A0 + A]: u_hi = min{u : Gamma_r(u) = A0 + A}, u_lo = max{u : Gamma_l(u) = A0 - A}.
    ``k_min``, ``k_max``: the smallest positive and the largest slope of Gamma_l and
    Gamma_r (every branch's slope at u lies between 0 and the slope of the boundary curve
    it follows there).
    """
    gl, gr = op.boundary_curves()
    u_hi = float(gr.level_set(A0 + A)[0])
    u_lo = float(gl.level_set(A0 - A)[1])
    sl = np.concatenate([gl.slopes, gr.slopes])
    pos = sl[sl > 0]
    return {"k_avg": 2 * A / (u_hi - u_lo), "u_lo": u_lo, "u_hi": u_hi,
            "k_min": float(pos.min()), "k_max": float(pos.max()), "lipschitz": float(op.lipschitz)}


# ----------------------------------------------------------------------------------------------
# assessments against the paper's text
# ----------------------------------------------------------------------------------------------
def _assess_fig3(cases):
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


def _assess_fig4(cases):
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


def _assess_fig5(cases, slopes, A=1.0):
    Ks = sorted({c["K"] for c in cases})
    hzs = sorted({c["hz"] for c in cases})
    tab = {(c["hz"], c["K"]): c["max_abs_e"] for c in cases}
    per_k = []
    all_mono = True
    for K in Ks:
        v = [tab[(f, K)] for f in hzs]
        mono = all(v[i] <= v[i + 1] + 1e-12 for i in range(len(v) - 1))
        all_mono &= mono
        i_pk = int(np.argmax(v))
        txt = f"K={K:g}: " + ", ".join(f"{x:.4g}" for x in v)
        if not mono:
            txt += f" (peak {v[i_pk]:.4g} at {hzs[i_pk]:g} Hz{' > A = 1' if v[i_pk] > A else ''})"
        per_k.append(txt)
    kord = all(tab[(f, Ks[-1])] <= tab[(f, Ks[0])] + 1e-12 for f in hzs)
    k_exc = [f for f in hzs if tab[(f, Ks[-1])] > tab[(f, Ks[0])] + 1e-12]
    # exceptions only where both are within 1e-2 of the high-frequency limit A count as "about equal"
    kord_approx = all(abs(tab[(f, Ks[0])] - A) < 1e-2 and abs(tab[(f, Ks[-1])] - A) < 1e-2 for f in k_exc)
    rises = all(tab[(hzs[0], K)] < tab[(hzs[-1], K)] for K in Ks)
    over_a = [f"{c['hz']:g} Hz/K={c['K']:g}" for c in cases if c["max_abs_e"] > A + 1e-3]
    inside, above, below = [], [], []
    for c in sorted(cases, key=lambda c: (c["hz"], c["K"])):
        lo = float(linear_prediction(A, c["omega"], slopes["k_max"], c["K"]))
        hi = float(linear_prediction(A, c["omega"], slopes["k_min"], c["K"]))
        tag = f"{c['hz']:g} Hz/K={c['K']:g}"
        (inside if lo <= c["max_abs_e"] <= hi else above if c["max_abs_e"] > hi else below).append(tag)
    unsettled = [f"{c['hz']:g} Hz/K={c['K']:g}" for c in cases if not c["settled"]]
    if all_mono and kord and not over_a:
        verdict = "AGREES qualitatively"
    elif rises and kord_approx:
        verdict = "PARTLY AGREES"
    else:
        verdict = "DISAGREES"
    if kord:
        k_txt = "the smaller error at every f"
    else:
        k_txt = ("the smaller error except at " + ", ".join(f"{f:g} Hz ({tab[(f, Ks[-1])]:.6g} vs {tab[(f, Ks[0])]:.6g})"
                                                           for f in k_exc)
                 + (", where both are within 1e-2 of A" if kord_approx else ""))
    txt = (f"{verdict}: max|e| over f = {', '.join(f'{f:g}' for f in hzs)} Hz is {'; '.join(per_k)}. "
           f"High-pass shape {'in the large' if rises else 'NOT found'}: small at low f, about A = 1 at the highest f; "
           f"the larger K gives {k_txt}. ")
    if not all_mono:
        txt += "Unlike the linear prediction max|e| is not monotone in f. "
    if over_a:
        txt += (f"It exceeds the input amplitude A = 1 at {', '.join(over_a)}, which no linear high-pass "
                f"A omega/sqrt(omega^2 + (kK)^2) <= A does. ")
    txt += (f"Quantitatively, against the linear band (k in [{slopes['k_min']:g}, {slopes['k_max']:g}]): "
            f"above at {', '.join(above) or 'no case'}; inside at {', '.join(inside) or 'no case'}"
            f"{'; below at ' + ', '.join(below) if below else ''} -- flat parts of H (slope 0) let the error grow "
            f"beyond what any positive slope predicts.")
    if unsettled:
        txt += f" Not settled within the period budget: {', '.join(unsettled)} (see the steady-state columns)."
    return txt


# ----------------------------------------------------------------------------------------------
# plots
# ----------------------------------------------------------------------------------------------
def _plot_fig3(cases, out):
    paths = []
    fig, ax = _new_fig()
    for c in cases:
        ax.plot(c["_plot"]["t"], c["_plot"]["e"], label=f"K = {c['K']:g}")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("e(t) = r(t) - H(u)(t)")
    ax.set_title("Fig. 3(a): control error, step r = 2 at t = 0.1 s")
    ax.grid(True, alpha=0.3)
    ax.legend()
    paths.append(_save_png(fig, out / "fig3a_error.png"))
    fig, ax = _new_fig()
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
    ax.legend(fontsize=6.5)
    paths.append(_save_png(fig, out / "fig3b_log_error.png"))
    return paths


def _plot_fig4(cases, out):
    paths = []
    fig, ax = _new_fig()
    c = cases[0]
    ax.plot(c["_plot"]["t"], c["_plot"]["r"], color="k")
    ax.axhline(2.0, color="gray", ls=":", lw=1)
    ax.set_xlabel("t [s]")
    ax.set_ylabel("r(t)")
    ax.set_title("Fig. 4(a): input, r -> R_inf = 2")
    ax.grid(True, alpha=0.3)
    paths.append(_save_png(fig, out / "fig4a_input.png"))
    fig, ax = _new_fig()
    for c in cases:
        ax.plot(c["_plot"]["t"], c["_plot"]["e"], label=f"K = {c['K']:g}")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("e(t)")
    ax.set_title("Fig. 4(b): control error")
    ax.grid(True, alpha=0.3)
    ax.legend()
    paths.append(_save_png(fig, out / "fig4b_error.png"))
    return paths


def _plot_fig5(cases, slopes, out, hz_b=1.0):
    paths = []
    fig, ax = _new_fig(6.8, 4.4)
    hzs = np.array(sorted({c["hz"] for c in cases}))
    fgrid = np.logspace(math.log10(hzs.min()) - 0.5, math.log10(hzs.max()) + 0.5, 300)
    wgrid = 2 * math.pi * fgrid
    for K, col in zip(GAINS, ("C0", "C1")):
        cs = sorted((c for c in cases if c["K"] == K), key=lambda c: c["hz"])
        if not cs:
            continue
        ax.plot([c["hz"] for c in cs], [c["max_abs_e"] for c in cs], "o-", color=col, label=f"model, K = {K:g}")
        ax.plot(fgrid, linear_prediction(1.0, wgrid, slopes["k_avg"], K), "--", color=col,
                label=f"linear, k = k_avg = {slopes['k_avg']:.3g}")
        ax.fill_between(fgrid, linear_prediction(1.0, wgrid, slopes["k_max"], K),
                        linear_prediction(1.0, wgrid, slopes["k_min"], K), color=col, alpha=0.15,
                        label=f"linear, k in [{slopes['k_min']:g}, {slopes['k_max']:g}]")
    ax.set_xscale("log")
    ax.set_xlabel("f [Hz]  (omega = 2 pi f)")
    ax.set_ylabel("steady-state max |e|")
    ax.set_title("Fig. 5(a): steady-state max |e| vs frequency")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7)
    paths.append(_save_png(fig, out / "fig5a_max_error.png"))
    fig, ax = _new_fig()
    for c in cases:
        if c["hz"] == hz_b:
            ax.plot(c["_plot"]["t"], c["_plot"]["e"], label=f"K = {c['K']:g}")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("e(t)")
    ax.set_title(f"Fig. 5(b): control error at f = {hz_b:g} Hz")
    ax.grid(True, alpha=0.3)
    ax.legend()
    paths.append(_save_png(fig, out / "fig5b_error_1hz.png"))
    return paths


# ----------------------------------------------------------------------------------------------
# the table
# ----------------------------------------------------------------------------------------------
def _markdown(res) -> str:
    op_d = res["model"]
    L = []
    L.append("# Paper's numerical section (Figs. 3-5) reproduced with kpverify\n")
    L.append("> **The hysteresis model is ILLUSTRATIVE, not the identified one.** The paper's H is identified from an "
             "MSMA actuator and its parameters are not published; these numbers use `MSMAModel()` with its "
             "hand-chosen default parameters "
             f"(widths {op_d['widths']}, slopes {op_d['slopes']}, lowers {op_d['lowers']}; H in [0, 3], "
             "Lipschitz 1.25). Only the qualitative statements of the paper's text can be compared.\n")
    L.append("Solver: `kpverify.solve(..., method=\"reference\")` (event-driven, closed form on each linear piece; "
             "`error_estimate` bounds |u - u_exact| and |w - w_exact|, hence |e - e_exact|). Initial state: u0 = 0, "
             "H's default state at u0 (H(u0) = Gamma_r(0) = 0). Frequencies of Fig. 5: f in Hz, omega = 2 pi f (the "
             "paper's text writes omega = (2 pi)^-1 x {0.01, 0.1, 1, 10} rad/s but plots in Hz)."
             + (" **quick mode**: shortened horizons and only some frequencies." if res["quick"] else "") + "\n")
    L.append("## Summary\n")
    L.append("| figure | what the paper's text says | model's numbers agree? |")
    L.append("|---|---|---|")
    for k in ("fig3", "fig4", "fig5"):
        L.append(f"| {k[3]} | {PAPER_TEXT[k]} | {res['assessment'][k]} |")
    L.append("")
    # Fig. 3
    L.append("## Fig. 3: step r = R = 2 at t = 0.1 s\n")
    L.append("| K | t_end [s] | u(t_end) | e(t_end) | final piece (u range, slope s) | exact rate K s [1/s] | "
             "fitted rate [1/s] (window) | rel. diff | plateaus (e constant) | e first exactly 0 at | "
             "solver error estimate | wall [s] |")
    L.append("|---|---|---|---|---|---|---|---|---|---|---|---|")
    for c in res["fig3"]:
        fp, f = c["final_piece"], c["fit"]
        pl = "; ".join(f"e={p['e']:.3g} on [{p['t0']:.4g}, {p['t1']:.4g}]" for p in c["plateaus"])
        fit_s = f"{f['rate']:.10g} ([{f['t_from']:.3g}, {f['t_to']:.3g}] s, {f['points']} pts)" if f else "-"
        z = c["t_first_exact_zero"]
        zs = (f"{z:.4g} s (rounding: mathematically e > 0; u rounds to the knot {c['u_inf']:g})" if z is not None
              else f"never (|e| >= {E_FLOOR:g} up to t_end)" if c["t_first_below_floor"] is None
              else f"never; below {E_FLOOR:g} from {c['t_first_below_floor']:.4g} s")
        L.append(f"| {c['K']:g} | {c['t_end']:g} | {c['u_end']:.12g} | {_fmt(c['e_end'])} | "
                 f"[{fp['u_from']:g}, {fp['u_to']:g}], s = {fp['slope_s']:g} (entered at t = {fp['t_enter']:.6g}) | "
                 f"{c['exact_rate']:g} | {fit_s} | {_fmt(f['rel_diff_to_exact']) if f else '-'} | {pl} | {zs} | "
                 f"{_fmt(c['error_estimate'])} | {c['wall_s']:.3f} |")
    L.append("")
    # Fig. 4
    L.append("## Fig. 4: r(t) = a1 t^n/(h^n + t^n) + a2/sqrt(2 pi sigma^2) exp(-(t - mu)^2/(2 sigma^2)) sin(omega t), "
             "n = 4, h = 0.2, a1 = 2, a2 = 0.1, sigma = 0.1, mu = 0.3, omega = 100\n")
    L.append("| K | t_end [s] | max abs e (at t) | e(t_end/2) | e(t_end) | r(t_end) - 2 | tail exponent p (abs e ~ t^-p) | "
             "monotone on [t_end/2, t_end] | quasi-static r'(t_end)/(K s) | turning points | "
             "solver error estimate | wall [s] |")
    L.append("|---|---|---|---|---|---|---|---|---|---|---|---|")
    for c in res["fig4"]:
        L.append(f"| {c['K']:g} | {c['t_end']:g} | {c['max_abs_e']:.6g} ({c['t_max_abs_e']:.4g} s) | {_fmt(c['e_half'])} | "
                 f"{_fmt(c['e_end'])} | {_fmt(c['r_end_minus_Rinf'])} | {c['tail_exponent']:.3g} | {c['monotone_tail']} | "
                 f"{_fmt(c['e_quasi_static_end'])} (s = {c['slope_end']:g}) | {c['turns']} | "
                 f"{_fmt(c['error_estimate'])} | {c['wall_s']:.3f} |")
    L.append("")
    # Fig. 5
    s = res["fig5_slopes"]
    L.append("## Fig. 5: r(t) = 1.1 + sin(2 pi f t - pi/2), steady-state max |e|\n")
    L.append(f"Linear prediction A omega / sqrt(omega^2 + (k K)^2), A = 1, with k = k_avg = {s['k_avg']:.6g} "
             f"= 2A/(u_hi - u_lo), "
             f"the average slope of the quasi-static loop (u_lo = {s['u_lo']:g} where Gamma_l = 0.1, u_hi = {s['u_hi']:g} "
             f"where Gamma_r = 2.1); band: k between the smallest positive slope k_min = {s['k_min']:g} and the largest "
             f"slope k_max = {s['k_max']:g} of the branches (Gamma_l, Gamma_r; the operator's Lipschitz bound "
             f"{s['lipschitz']:g} is not the slope of any branch).\n")
    L.append("Steady state: >= 5 periods; max |e| over the last period (dense samples + event points, refined by bounded "
             "Brent); evidence = the differences between the last two periods: of max |e|, sup |w(t) - w(t - T)|, and "
             "u(t) - u(t - T) at the end. If one exceeds 1e-6 the run is continued (exactly, from the final u and state) "
             "in chunks of 5 periods up to the budget.\n")
    L.append("| f [Hz] | K | steady max abs e | linear (k_avg) | linear band | periods | settled | "
             "d max abs e (last 2) | sup abs dw | du per period | at 5 periods: max abs e, d max abs e, du | "
             "solver error estimate (5 periods / sum) | wall [s] (5 periods / total) |")
    L.append("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for c in sorted(res["fig5"], key=lambda c: (c["hz"], c["K"])):
        lin = float(linear_prediction(1.0, c["omega"], s["k_avg"], c["K"]))
        lo = float(linear_prediction(1.0, c["omega"], s["k_max"], c["K"]))
        hi = float(linear_prediction(1.0, c["omega"], s["k_min"], c["K"]))
        f5, fin = c["at_5_periods"], c["final"]
        L.append(f"| {c['hz']:g} | {c['K']:g} | {c['max_abs_e']:.9g} | {lin:.4g} | [{lo:.4g}, {hi:.4g}] | {c['periods']} | "
                 f"{c['settled']} | {_fmt(fin['d_max_abs_e'])} | {_fmt(fin['d_w_sup'])} | {_fmt(fin['d_u_period'])} | "
                 f"{f5['max_abs_e_last']:.6g}, {_fmt(f5['d_max_abs_e'])}, {_fmt(f5['d_u_period'])} | "
                 f"{_fmt(c['error_estimate_5'])} / {_fmt(c['error_estimate_sum'])} | "
                 f"{c['wall_s_5']:.2f} / {c['wall_s_total']:.2f} |")
    L.append("")
    L.append("## Solver notes\n")
    if res["notes"]:
        for n in res["notes"]:
            L.append(f"- {n}")
    else:
        L.append("- no failures, no solve slower than the threshold.")
    L.append(f"\nTotal wall time of this run: {res['wall_s']:.1f} s.\n")
    L.append("Files: " + ", ".join(f"`{p}`" for p in res["files"]) + "\n")
    return "\n".join(L)


def _jsonable(x):
    if isinstance(x, dict):
        return {k: _jsonable(v) for k, v in x.items() if not k.startswith("_")}
    if isinstance(x, (list, tuple)):
        return [_jsonable(v) for v in x]
    if isinstance(x, (np.floating, np.integer)):
        return x.item()
    if isinstance(x, np.ndarray):
        return x.tolist()
    if isinstance(x, float) and not math.isfinite(x):
        return str(x)
    return x


# ----------------------------------------------------------------------------------------------
# the entry point
# ----------------------------------------------------------------------------------------------
def compute_figures(*, quick: bool = False) -> dict:
    """All numbers of Figs. 3-5 (plot data under keys starting with ``_``)."""
    op = MSMAModel()
    notes: list[str] = []
    t0 = time.perf_counter()
    res = {"quick": quick, "model": op.to_dict(), "notes": notes}

    def guarded(fn, *a, **kw):
        try:
            return fn(*a, **kw)
        except Exception as exc:  # a failing case is reported, not fatal for the others
            notes.append(f"FAILED: {fn.__name__}{a[1:]} {kw} raised {type(exc).__name__}: {exc}")
            return None

    res["fig3"] = [c for c in (guarded(fig3_case, op, K, 3.0, 600 if quick else 3000, notes=notes) for K in GAINS) if c]
    res["fig4"] = [c for c in (guarded(fig4_case, op, K, 0.2 if quick else 3.0, 100 if quick else 1500, notes=notes)
                               for K in GAINS) if c]
    hzs = (1.0, 10.0) if quick else FIG5_HZ
    kw = dict(max_periods=10, n_per=100) if quick else dict(max_periods=100, n_per=400)
    res["fig5"] = [c for c in (guarded(fig5_case, op, hz, K, notes=notes, **kw) for hz in hzs for K in GAINS) if c]
    res["fig5_slopes"] = fig5_slopes(op)
    res["assessment"] = {
        "fig3": _assess_fig3(res["fig3"]) if len(res["fig3"]) == len(GAINS) else "not computed (see notes)",
        "fig4": _assess_fig4(res["fig4"]) if res["fig4"] else "not computed (see notes)",
        "fig5": _assess_fig5(res["fig5"], res["fig5_slopes"]) if res["fig5"] else "not computed (see notes)",
    }
    res["wall_s"] = time.perf_counter() - t0
    return res


def run_figures(out_dir, *, quick: bool = False) -> list[Path]:
    """Reproduce Figs. 3-5 into ``out_dir``: PNGs, ``figures.md`` and ``figures.json``; return the paths.

    ``quick=True`` (for tests) shortens the Fig. 4 horizon to 0.2 s and runs Fig. 5 at 1 and
    10 Hz only with a 10-period budget and coarser sampling; its verdicts are not meaningful.
    """
    out = Path(out_dir)
    res = compute_figures(quick=quick)
    paths: list[Path] = []
    if res["fig3"]:
        paths += _plot_fig3(res["fig3"], out)
    if res["fig4"]:
        paths += _plot_fig4(res["fig4"], out)
    if res["fig5"]:
        paths += _plot_fig5(res["fig5"], res["fig5_slopes"], out)
    res["files"] = [p.name for p in paths] + ["figures.md", "figures.json"]
    paths.append(write_text_atomic(out / "figures.md", _markdown(res)))
    paths.append(write_text_atomic(out / "figures.json", json.dumps(_jsonable(res), indent=2) + "\n"))
    return paths
