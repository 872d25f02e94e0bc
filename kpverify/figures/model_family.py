"""The region PNG of a model-family survey of a Fig. 5 sentence of arXiv:2603.03891.

Left: every (model, f/K) point of the survey (``claims.numerical_section.family.survey``), f/K against the
parameter that matters, the reversal slope c = dH/du just after an input reversal (the linear part; 0 for
saturated plays and Prandtl-Ishlinskii models without one, drawn in a band below c = 0, one row per model).
Right: max|e|/A against f/K for every model, with the linear high-pass of the same gain for comparison.
docs/figures.md.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..errors import ParameterError, ParameterTypeError
from .plotting import save_png

_KIND_COLOR = {"illustrative": "black", "three-play": "tab:blue", "single-play": "tab:orange",
               "pi-no-linear": "tab:purple", "pi-linear": "tab:green"}


def _row_y(rows):
    """y of each model's row: its reversal slope c when c > 0, else a distinct row in the band below 0."""
    zero = [i for i, r in enumerate(rows) if not r["reversal_slope"] > 0]
    c_max = max((r["reversal_slope"] for r in rows), default=0.0) or 1.0
    band = 0.6 * c_max
    y = {}
    for j, i in enumerate(zero):
        y[i] = -band * (j + 1) / (len(zero) + 1)
    for i, r in enumerate(rows):
        if i not in y:
            y[i] = r["reversal_slope"]
    return y, band


def _point_status(row, grid, sentence):
    """(f/K, status) of each point: "violates", "holds" or "undecided" (a pair point sits at its upper f/K)."""
    M = row.get("max_abs_e") or [None] * len(grid)
    viol = set(row["violating_fk"])
    out = []
    for fk, m in zip(grid, M):
        if m is None:
            out.append((fk, "undecided"))
        elif fk in viol:
            out.append((fk, "violates"))
        else:
            out.append((fk, "holds"))
    if sentence == "fig5-approaches-amplitude":  # only the largest f/K is decided by that reading
        out = out[-1:]
    return out


def draw_model_family_region(result: dict, path) -> Path:
    """Draw the region PNG of one Fig. 5 ``survey`` result at ``path`` (matplotlib, Agg); returns the path."""
    if not isinstance(result, dict) or "models" not in result or "sentence" not in result:
        raise ParameterTypeError("result", "a dict returned by claims.numerical_section.family.survey", result)
    if not result["sentence"].startswith("fig5") or not result.get("grid_fk"):
        raise ParameterError("result", "the survey of a Fig. 5 sentence (one with an f/K grid)", result["sentence"])
    from matplotlib.figure import Figure
    from matplotlib.lines import Line2D

    grid = [float(g) for g in result["grid_fk"]]
    rows = result["models"]
    y, band = _row_y(rows)
    fig = Figure(figsize=(12.0, 5.8))
    ax, ax2 = fig.add_subplot(1, 2, 1), fig.add_subplot(1, 2, 2)
    style = {"violates": dict(marker="x", color="tab:red", s=30, lw=1.6),
             "holds": dict(marker="o", facecolors="none", edgecolors="tab:green", s=22, lw=1.0),
             "undecided": dict(marker=".", color="0.6", s=14)}
    for i, row in enumerate(rows):
        pts = _point_status(row, grid, result["sentence"])
        for status in style:
            xs = [fk for fk, s in pts if s == status]
            if xs:
                ax.scatter(xs, [y[i]] * len(xs), **style[status], zorder=3)
    ax.axhspan(-band, 0.0, color="0.93", zorder=0)
    ax.set_xscale("log")
    ax.set_xlabel("f / K  (M depends on f/K only)")
    ax.set_ylabel("reversal slope c = dH/du after a reversal\n(shaded: c = 0, one row per model)", fontsize=9)
    import textwrap

    ax.set_title(textwrap.fill(f"{result['sentence']}: {result['verdict']}", 110), fontsize=8)
    ax.legend([Line2D([], [], ls="", marker="x", color="tab:red"),
               Line2D([], [], ls="", marker="o", mfc="none", color="tab:green"),
               Line2D([], [], ls="", marker=".", color="0.6")],
              ["violates", "holds", "undecided (no steady state within the budget)"], fontsize=7, loc="upper left",
              bbox_to_anchor=(0.0, -0.12), ncol=3, frameon=False)
    ax.grid(True, alpha=0.3)
    A = float(result["amplitude"][1])
    seen = set()
    for row in rows:
        M = row.get("max_abs_e") or []
        xs = [fk for fk, m in zip(grid, M) if m is not None]
        ys = [m / A for m in M if m is not None]
        kind = row["kind"]
        ax2.plot(xs, ys, "-", color=_KIND_COLOR.get(kind, "0.5"), lw=1.0 if kind != "illustrative" else 2.0,
                 alpha=0.75, label=None if kind in seen else kind)
        seen.add(kind)
    fk = np.logspace(np.log10(grid[0]), np.log10(grid[-1]), 200)
    for s in (0.25, 0.5):  # |G| of u' = K (r - s u): w / sqrt(w^2 + (K s)^2), w = 2 pi f
        ax2.plot(fk, 2 * np.pi * fk / np.hypot(2 * np.pi * fk, s), ":", color="0.3", lw=1.0,
                 label=f"linear high-pass, slope {s:g}")
    ax2.axhline(1.0, color="0.2", lw=0.8, ls="--")
    ax2.set_xscale("log")
    ax2.set_xlabel("f / K")
    ax2.set_ylabel("steady-state max|e| / A")
    ax2.set_title(f"every model of the family (A0, A) = ({result['amplitude'][0]:g}, {A:g})", fontsize=9)
    ax2.legend(fontsize=7, loc="upper left", bbox_to_anchor=(0.0, -0.12), ncol=3, frameon=False)
    ax2.grid(True, alpha=0.3)
    fig.subplots_adjust(left=0.07, right=0.985, bottom=0.2, top=0.9, wspace=0.25)
    return save_png(fig, Path(path))
