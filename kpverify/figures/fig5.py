"""Fig. 5 of arXiv:2603.03891 (Case 3): the steady-state max|e| of the sine input against frequency and gain.

The steady state is ``kpverify.dynamics.steady_state`` -- the computation of the Fig. 5 claims and of
``kpverify sweep``: a T- or mT-periodic orbit reached and verified within the period budget, its max|e|
with a rigorous error (docs/dynamics.md, docs/figures.md).
"""

from __future__ import annotations

import math
import time

import numpy as np

from ..dynamics import steady_state
from ..operators.msma import MSMAModel
from ..signals import Sine
from .common import GAINS, SLOW_SOLVE_S, call_str, e_at, sample_grid, timed_solve
from .plotting import error_plot, legend_outside, new_fig, save_png

#: the time plot (Fig. 5(b)) shows e(t) from rest until the orbit is reached, at most this many periods
PLOT_MAX_PERIODS = 20


def steady_state_case(op, r, K: float, expr: str, periods: int = 5, max_periods: int = 100, notes=None,
                      plot: bool = True) -> dict:
    """The steady state of the T-periodic input ``r`` from u0 = 0 and H's default state (``dynamics.steady_state``).

    Settled iff a T- or mT-periodic orbit is established and verified within ``max_periods`` periods; then
    ``max_abs_e`` is the orbit's and ``max_abs_e_error`` its rigorous error (NaN otherwise).  ``expr`` is the
    Python expression of ``r`` in the ``call`` strings.  ``plot``: ``_plot`` holds e(t) from rest over at least
    ``periods`` periods and up to the orbit's end (at most PLOT_MAX_PERIODS).
    """
    notes = [] if notes is None else notes
    T = r.period
    call = f"kpverify.dynamics.steady_state(MSMAModel(), {expr}, K={K:g}, u0=0.0, w0=None, n_max={max_periods})"
    c0, t0 = time.process_time(), time.perf_counter()
    orbit = steady_state(op, r, K, 0.0, None, max_periods)
    wall, cpu = time.perf_counter() - t0, time.process_time() - c0
    if wall > SLOW_SOLVE_S:
        notes.append(f"slow steady state: {wall:.2f} s wall ({cpu:.2f} s CPU) for `{call}` ({orbit.periods} periods)")
    d = orbit.to_dict()
    out = {"K": K, "period": T, "call": call, "wall_s": wall, "cpu_s": cpu, "settled": d.pop("established"),
           "max_abs_e_error": d.pop("error"), **d}
    if plot:
        n = max(periods, min(PLOT_MAX_PERIODS, orbit.periods + orbit.order)) if orbit.established else periods
        t_end = n * T
        sol, _ = timed_solve(op, r, K, t_end, call_str(expr, K, t_end), notes)
        tt = sample_grid(sol, 0.0, t_end, 250 * n)
        out["plot_periods"] = n
        out["_plot"] = {"t": tt, "e": e_at(sol, r, tt)}
    return out


def fig5_case(op, hz: float, K: float, periods: int = 5, max_periods: int = 100, notes=None) -> dict:
    """:func:`steady_state_case` of ``Sine.paper_fig5(hz)`` (f in Hz, omega = 2 pi f), with ``hz`` and ``omega``."""
    r = Sine.paper_fig5(hz)
    case = steady_state_case(op, r, K, f"Sine.paper_fig5({hz:g})", periods=periods, max_periods=max_periods,
                             notes=notes)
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



def _tag(c) -> str:
    return f"{c['hz']:g} Hz/K={c['K']:g}"


def _per_gain(tab, hzs, K, A):
    """(text, monotone, rises) of the settled values at gain K over the frequencies ``hzs``."""
    fs = [f for f in hzs if (f, K) in tab]
    v = [tab[(f, K)] for f in fs]
    mono = all(v[i] <= v[i + 1] + 1e-12 for i in range(len(v) - 1))
    txt = f"K={K:g}: " + ", ".join(f"{tab[(f, K)]:.4g}" if (f, K) in tab else "not settled" for f in hzs)
    if v and not mono:
        i_pk = int(np.argmax(v))
        txt += f" (peak {v[i_pk]:.4g} at {fs[i_pk]:g} Hz{' > A = 1' if v[i_pk] > A else ''})"
    return txt, mono, len(v) >= 2 and v[0] < v[-1]


def assess_fig5(cases, slopes, A=1.0):
    """The verdict on Fig. 5 against the paper's words, from the settled cases (the others are named)."""
    ok = [c for c in cases if c["settled"]]
    unsettled = [_tag(c) for c in cases if not c["settled"]]
    if not ok:
        return "NOT DECIDED: no case reached a verified periodic orbit within the period budget."
    Ks = sorted({c["K"] for c in cases})
    hzs = sorted({c["hz"] for c in cases})
    tab = {(c["hz"], c["K"]): c["max_abs_e"] for c in ok}
    per_k, all_mono, rises = [], True, True
    for K in Ks:
        txt, mono, up = _per_gain(tab, hzs, K, A)
        per_k.append(txt)
        all_mono &= mono
        rises &= up
    both = [f for f in hzs if (f, Ks[0]) in tab and (f, Ks[-1]) in tab]
    k_exc = [f for f in both if tab[(f, Ks[-1])] > tab[(f, Ks[0])] + 1e-12]
    kord = not k_exc
    # exceptions only where both are within 1e-2 of the high-frequency limit A count as "about equal"
    kord_approx = all(abs(tab[(f, Ks[0])] - A) < 1e-2 and abs(tab[(f, Ks[-1])] - A) < 1e-2 for f in k_exc)
    over_a = [_tag(c) for c in ok if c["max_abs_e"] > A + 1e-3]
    inside, above, below = [], [], []
    for c in sorted(ok, key=lambda c: (c["hz"], c["K"])):
        lo = float(linear_prediction(A, c["omega"], slopes["k_max"], c["K"]))
        hi = float(linear_prediction(A, c["omega"], slopes["k_min"], c["K"]))
        (inside if lo <= c["max_abs_e"] <= hi else above if c["max_abs_e"] > hi else below).append(_tag(c))
    if not all(sum((f, K) in tab for f in hzs) >= 2 for K in Ks):
        verdict = "NOT DECIDED (fewer than two settled frequencies at some K)"
    elif all_mono and kord and not over_a:
        verdict = "AGREES qualitatively"
    elif rises and kord_approx:
        verdict = "PARTLY AGREES"
    else:
        verdict = "DISAGREES"
    if kord:
        k_txt = "the smaller error at every f where both settled"
    else:
        k_txt = ("the smaller error except at "
                 + ", ".join(f"{f:g} Hz ({tab[(f, Ks[-1])]:.6g} vs {tab[(f, Ks[0])]:.6g})" for f in k_exc)
                 + (", where both are within 1e-2 of A" if kord_approx else ""))
    txt = (f"{verdict}: steady-state max|e| (verified periodic orbits; every value within "
           f"{max(c['max_abs_e_error'] for c in ok):.1e}) over f = {', '.join(f'{f:g}' for f in hzs)} Hz is "
           f"{'; '.join(per_k)}. High-pass shape {'in the large' if rises else 'NOT found'}: small at low f, about "
           f"A = 1 at the highest f; the larger K gives {k_txt}. ")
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
        txt += (f" No periodic orbit verified within the period budget: {', '.join(unsettled)} (left out; see the "
                f"steady-state columns).")
    return txt


def plot_fig5(cases, slopes, out, hz_b=1.0):
    """fig5a_max_error.png (settled cases against the linear band) and fig5b_error_1hz.png (e(t) at ``hz_b``)."""
    paths = []
    fig, ax = new_fig(6.8, 4.4)
    hzs = np.array(sorted({c["hz"] for c in cases}))
    fgrid = np.logspace(math.log10(hzs.min()) - 0.5, math.log10(hzs.max()) + 0.5, 300)
    wgrid = 2 * math.pi * fgrid
    for K, col in zip(GAINS, ("C0", "C1")):
        cs = sorted((c for c in cases if c["K"] == K), key=lambda c: c["hz"])
        if not cs:
            continue
        if any(c["settled"] for c in cs):
            cs = [c for c in cs if c["settled"]]
            ax.plot([c["hz"] for c in cs], [c["max_abs_e"] for c in cs], "o-", color=col, label=f"model, K = {K:g}")
        ax.plot(fgrid, linear_prediction(1.0, wgrid, slopes["k_avg"], K), "--", color=col,
                label=f"linear, k = k_avg = {slopes['k_avg']:.3g}")
        ax.fill_between(fgrid, linear_prediction(1.0, wgrid, slopes["k_max"], K),
                        linear_prediction(1.0, wgrid, slopes["k_min"], K), color=col, alpha=0.15,
                        label=f"linear, k in [{slopes['k_min']:g}, {slopes['k_max']:g}]")
    ax.set_xscale("log")
    ax.set_xlabel("f [Hz]  (omega = 2 pi f)")
    ax.set_ylabel("steady-state max |e|")
    unsettled = [_tag(c) for c in cases if not c["settled"]]
    ax.set_title("Fig. 5(a): steady-state max |e| vs frequency"
                 + (f"\n(no verified orbit, not shown: {', '.join(unsettled)})" if unsettled else ""), fontsize=10)
    ax.grid(True, which="both", alpha=0.3)
    legend_outside(fig, ax, extra=2.4)
    paths.append(save_png(fig, out / "fig5a_max_error.png"))
    shown = [c for c in cases if c["hz"] == hz_b]
    fig, ax, lines = error_plot(shown, f"Fig. 5(b): control error at f = {hz_b:g} Hz, from rest")
    for c in shown:
        if c["settled"]:
            col = lines[c["K"]].get_color()
            ax.axhline(c["max_abs_e"], color=col, ls=":", lw=1)
            ax.axhline(-c["max_abs_e"], color=col, ls=":", lw=1)
            if c["periods"] < c["plot_periods"]:
                ax.axvline(c["periods"] * c["period"], color=col, ls="--", lw=0.8)
    fig.set_size_inches(8.0, 4.0)
    fig.subplots_adjust(left=0.09, right=0.74)
    ax.legend(title="dotted: steady-state\nmax |e| (the orbit's);\ndashed: periodic\nfrom here on", title_fontsize=7,
              fontsize=8, loc="upper left", bbox_to_anchor=(1.02, 1.0))
    paths.append(save_png(fig, out / "fig5b_error_1hz.png"))
    return paths
