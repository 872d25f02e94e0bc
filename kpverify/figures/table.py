"""The figures' table: figures.md (numbers and agreement with the paper's text) and the figures.json values."""

from __future__ import annotations

import math

import numpy as np

from .common import E_FLOOR, PAPER_TEXT
from .fig5 import linear_prediction


def fmt(x, d=4):
    """A number for the tables: "-" for None, scientific when tiny or huge, else d significant digits."""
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


def _finite(x):
    """x, or None (shown "-") when it is NaN or infinite: not applicable."""
    return x if x is not None and math.isfinite(x) else None


def _table(intro: list[str], header: str, rows: list[str]) -> list[str]:
    """A section of figures.md: its heading and paragraphs, a table (``header`` and its separator), a blank line."""
    return [*intro, header, "|" + "---|" * (header.count("|") - 1), *rows, ""]


def _header(res) -> list[str]:
    op_d = res["model"]
    intro = ["# Paper's numerical section (Figs. 3-5) reproduced with kpverify\n"]
    intro.append("> **The hysteresis model is ILLUSTRATIVE, not the identified one.** The paper's H is identified "
                 "from an MSMA actuator and its parameters are not published; these numbers use `MSMAModel()` with "
                 "its hand-chosen default parameters "
                 f"(widths {op_d['widths']}, slopes {op_d['slopes']}, lowers {op_d['lowers']}; H in [0, 3], "
                 "Lipschitz 1.25). Only the qualitative statements of the paper's text can be compared.\n")
    intro.append("Solver: `kpverify.solve(..., method=\"reference\")` (event-driven, closed form on each linear piece; "
                 "`error_estimate` bounds |u - u_exact| and |w - w_exact|, hence |e - e_exact|). Initial state: "
                 "u0 = 0, H's default state at u0 (H(u0) = Gamma_r(0) = 0). Frequencies of Fig. 5: f in Hz, "
                 "omega = 2 pi f (the paper's text writes omega = (2 pi)^-1 x {0.01, 0.1, 1, 10} rad/s but plots in "
                 "Hz)." + (" **quick mode**: shortened horizons and only some frequencies." if res["quick"] else "")
                 + "\n")
    intro.append("## Summary\n")
    rows = [f"| {k[3]} | {PAPER_TEXT[k]} | {res['assessment'][k]} |" for k in ("fig3", "fig4", "fig5")]
    return _table(intro, "| figure | what the paper's text says | model's numbers agree? |", rows)


def _fig3_row(c) -> str:
    fp, f = c["final_piece"], c["fit"]
    pl = "; ".join(f"e={p['e']:.3g} on [{p['t0']:.4g}, {p['t1']:.4g}]" for p in c["plateaus"])
    fit_s = f"{f['rate']:.10g} ([{f['t_from']:.3g}, {f['t_to']:.3g}] s, {f['points']} pts)" if f else "-"
    z = c["t_first_exact_zero"]
    zs = (f"{z:.4g} s (rounding: mathematically e > 0; u rounds to the knot {c['u_inf']:g})" if z is not None
          else f"never (|e| >= {E_FLOOR:g} up to t_end)" if c["t_first_below_floor"] is None
          else f"never; below {E_FLOOR:g} from {c['t_first_below_floor']:.4g} s")
    return (f"| {c['K']:g} | {c['t_end']:g} | {c['u_end']:.12g} | {fmt(c['e_end'])} | "
            f"[{fp['u_from']:g}, {fp['u_to']:g}], s = {fp['slope_s']:g} (entered at t = {fp['t_enter']:.6g}) | "
            f"{c['exact_rate']:g} | {fit_s} | {fmt(f['rel_diff_to_exact']) if f else '-'} | {pl} | {zs} | "
            f"{fmt(c['error_estimate'])} | {c['wall_s']:.3f} |")


def _fig4_row(c) -> str:
    return (f"| {c['K']:g} | {c['t_end']:g} | {c['max_abs_e']:.6g} ({c['t_max_abs_e']:.4g} s) | {fmt(c['e_half'])} | "
            f"{fmt(c['e_end'])} | {fmt(c['r_end_minus_Rinf'])} | {c['tail_exponent']:.3g} | {c['monotone_tail']} | "
            f"{fmt(c['e_quasi_static_end'])} (s = {c['slope_end']:g}) | {c['turns']} | "
            f"{fmt(c['error_estimate'])} | {c['wall_s']:.3f} |")


def _fig5_row(c, s) -> str:
    lin = float(linear_prediction(1.0, c["omega"], s["k_avg"], c["K"]))
    lo = float(linear_prediction(1.0, c["omega"], s["k_max"], c["K"]))
    hi = float(linear_prediction(1.0, c["omega"], s["k_min"], c["K"]))
    value = f"{c['max_abs_e']:.9g}" if c["settled"] else "-"
    settled = "yes" if c["settled"] else f"**no**: {c['reason']}"
    order = c["order"] if c["u"] is not None else "-"  # the order of a candidate orbit, if there is one
    return (f"| {c['hz']:g} | {c['K']:g} | {value} | {fmt(_finite(c['max_abs_e_error']))} | "
            f"{lin:.4g} | [{lo:.4g}, {hi:.4g}] | {settled} | {order} | {c['periods']} | "
            f"{fmt(_finite(c['residual']))} / {fmt(_finite(c['tol']))} | {c['wall_s']:.2f} |")


FIG3_HEADER = ("| K | t_end [s] | u(t_end) | e(t_end) | final piece (u range, slope s) | exact rate K s [1/s] | "
               "fitted rate [1/s] (window) | rel. diff | plateaus (e constant) | e first exactly 0 at | "
               "solver error estimate | wall [s] |")
FIG4_HEADER = ("| K | t_end [s] | max abs e (at t) | e(t_end/2) | e(t_end) | r(t_end) - 2 | tail exponent p "
               "(abs e ~ t^-p) | monotone on [t_end/2, t_end] | quasi-static r'(t_end)/(K s) | turning points | "
               "solver error estimate | wall [s] |")
FIG5_HEADER = ("| f [Hz] | K | steady max abs e | its error | linear (k_avg) | linear band | settled | m | periods | "
               "residual / tolerance | wall [s] |")


def _fig5_intro(res) -> list[str]:
    s = res["fig5_slopes"]
    return [
        "## Fig. 5: r(t) = 1.1 + sin(2 pi f t - pi/2), steady-state max |e|\n",
        f"Linear prediction A omega / sqrt(omega^2 + (k K)^2), A = 1, with k = k_avg = {s['k_avg']:.6g} "
        f"= 2A/(u_hi - u_lo), "
        f"the average slope of the quasi-static loop (u_lo = {s['u_lo']:g} where Gamma_l = 0.1, u_hi = {s['u_hi']:g} "
        f"where Gamma_r = 2.1); band: k between the smallest positive slope k_min = {s['k_min']:g} and the largest "
        f"slope k_max = {s['k_max']:g} of the branches (Gamma_l, Gamma_r; the operator's Lipschitz bound "
        f"{s['lipschitz']:g} is not the slope of any branch).\n",
        "Steady state: `kpverify.dynamics.steady_state` (the computation of the Fig. 5 claims and of `kpverify "
        "sweep`). The reference Poincare iteration from the initial state stops at the first state x_k that is "
        "T-periodic (|P(x_k) - x_k| within the solver's error plus 64 ulps) or mT-periodic (m <= 4) within the "
        f"budget of {res['fig5_max_periods']} periods; that orbit is re-solved over its m periods and must "
        "return to itself within that solve's error (the tolerance). max |e| is measured over those m periods "
        "with a rigorous bound between samples; its error adds the solver's error, the bound's excess and "
        "(1 + L) times the candidate's residual. A case is settled iff the orbit is verified; otherwise it has "
        "no steady-state value. periods = k, the periods before the periodic state.\n"]


def markdown(res) -> str:
    """The text of figures.md."""
    L = _header(res)
    L += _table(["## Fig. 3: step r = R = 2 at t = 0.1 s\n"], FIG3_HEADER, [_fig3_row(c) for c in res["fig3"]])
    L += _table(["## Fig. 4: r(t) = a1 t^n/(h^n + t^n) + a2/sqrt(2 pi sigma^2) exp(-(t - mu)^2/(2 sigma^2)) "
                 "sin(omega t), n = 4, h = 0.2, a1 = 2, a2 = 0.1, sigma = 0.1, mu = 0.3, omega = 100\n"],
                FIG4_HEADER, [_fig4_row(c) for c in res["fig4"]])
    L += _table(_fig5_intro(res), FIG5_HEADER,
                [_fig5_row(c, res["fig5_slopes"]) for c in sorted(res["fig5"], key=lambda c: (c["hz"], c["K"]))])
    L.append("## Solver notes\n")
    if res["notes"]:
        for n in res["notes"]:
            L.append(f"- {n}")
    else:
        L.append("- no failures, no solve slower than the threshold.")
    L.append(f"\nTotal wall time of this run: {res['wall_s']:.1f} s.\n")
    L.append("Files: " + ", ".join(f"`{p}`" for p in res["files"]) + "\n")
    return "\n".join(L)


def jsonable(x):
    """``x`` for figures.json: keys starting with ``_`` (plot data) dropped, numpy as Python, non-finite as str."""
    if isinstance(x, dict):
        return {k: jsonable(v) for k, v in x.items() if not k.startswith("_")}
    if isinstance(x, (list, tuple)):
        return [jsonable(v) for v in x]
    if isinstance(x, (np.floating, np.integer)):
        return x.item()
    if isinstance(x, np.ndarray):
        return x.tolist()
    if isinstance(x, float) and not math.isfinite(x):
        return str(x)
    return x

