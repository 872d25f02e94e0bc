"""PNG plots of a case (matplotlib, Agg canvas, no pyplot state).

``plot_view`` draws a :class:`kpverify.replay.CaseView`: on the left the time
series r, w, gamma_l(u(t)), gamma_r(u(t)); u; e = r - w; the violated quantity
against its bound; on the right the (u, w) phase plane with the boundary
curves.  Two-solution cases draw both trajectories (the second dashed).  Legends
sit outside the axes; a long periodic run shows its last periods and the envelope.
"""

from __future__ import annotations

import io
import textwrap
from pathlib import Path

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from .io import write_bytes_atomic

#: Most points drawn per series (longer series are thinned uniformly, ends kept).
MAX_PLOT_POINTS = 20_000
#: A periodic input over more than LONG_PERIODS periods: the time series show the last PERIODS_SHOWN
#: periods and, shaded behind them, the envelope of all periods (ENVELOPE_BINS phases per period).
LONG_PERIODS = 12
PERIODS_SHOWN = 4
ENVELOPE_BINS = 400

_COLORS = {"r": "0.45", "u": "tab:blue", "w": "tab:red", "e": "tab:green", "gamma_l": "tab:purple",
           "gamma_r": "tab:orange"}
_STYLES = ["-", "--", ":", "-."]
_TRAJ = ["tab:blue", "tab:red", "tab:green", "tab:olive"]


def _thin(*arrays):
    n = arrays[0].shape[0]
    if n <= MAX_PLOT_POINTS:
        return arrays
    idx = np.unique(np.rint(np.linspace(0, n - 1, MAX_PLOT_POINTS)).astype(int))
    return tuple(a[idx] for a in arrays)


def periodic_window(view) -> tuple[float, float] | None:
    """(start, end) of the last ``PERIODS_SHOWN`` periods when the input is periodic and the horizon holds
    more than ``LONG_PERIODS`` of them (the whole span would be a solid band), else None."""
    T = getattr(view, "period", None)
    if not T or not view.traces:
        return None
    t0 = min(float(tr.t[0]) for tr in view.traces)
    t1 = max(float(tr.t[-1]) for tr in view.traces)
    if (t1 - t0) <= LONG_PERIODS * T:
        return None
    return t1 - PERIODS_SHOWN * T, t1


def envelope(t, y, period: float, start: float, end: float, bins: int = ENVELOPE_BINS):
    """(x, lo, hi) over [start, end]: at each phase of the period, the least and largest y over all periods
    (y interpolated linearly at ``bins`` phases of every period the samples cover)."""
    t, y = np.asarray(t, float), np.asarray(y, float)
    first = int(np.floor(t[0] / period))
    last = int(np.ceil(t[-1] / period))
    phases = (np.arange(bins) + 0.5) / bins * period
    at = (np.arange(first, last)[:, None] * period + phases[None, :]).ravel()
    at = at[(at >= t[0]) & (at <= t[-1])]
    values = np.interp(at, t, y)
    k = np.minimum((np.mod(at, period) / period * bins).astype(int), bins - 1)
    lo = np.full(bins, np.inf)
    hi = np.full(bins, -np.inf)
    np.minimum.at(lo, k, values)
    np.maximum.at(hi, k, values)
    x = np.linspace(start, end, int(round((end - start) / period * bins)) + 1)
    at_x = np.mod(x, period)
    return x, np.interp(at_x, phases, lo, period=period), np.interp(at_x, phases, hi, period=period)


def _legend_outside(ax, width: int = 30) -> None:
    """A legend right of the axes, where it covers no data (long labels wrapped to ``width`` characters)."""
    handles, labels = ax.get_legend_handles_labels()
    if handles:
        labels = [textwrap.fill(label, width) for label in labels]
        ax.legend(handles, labels, fontsize=7, loc="upper left", bbox_to_anchor=(1.005, 1.0), borderaxespad=0.0,
                  framealpha=0.9)


def render_view(view, *, title: str = "") -> bytes:
    """The PNG bytes of ``view``."""
    buf = io.BytesIO()
    view_figure(view, title=title).savefig(buf, format="png", metadata={"Software": None})
    return buf.getvalue()


def view_figure(view, *, title: str = "") -> Figure:
    """The matplotlib Figure of ``view`` (Agg canvas)."""
    scenario = view.kind == "scenario"
    rows = ["io", "u"] + (["e"] if scenario else []) + (["violation"] if view.violation is not None else [])
    height = 2.4 * len(rows) + 1.2
    fig = Figure(figsize=(16, height), dpi=100)  # fixed margins: constrained layout costs more than the drawing
    FigureCanvasAgg(fig)
    window = periodic_window(view)
    gs = fig.add_gridspec(len(rows), 2, width_ratios=[3, 2], left=0.05, right=0.985, bottom=0.55 / height,
                          top=1 - (1.0 if window else 0.75) / height, hspace=0.5, wspace=0.42)
    axes = {}
    for i, name in enumerate(rows):
        shared = axes.get("io") if not (window and name == "violation") else None
        axes[name] = fig.add_subplot(gs[i, 0], sharex=shared)
    right = gs[:, 1].subgridspec(2, 1, height_ratios=[5, 1], hspace=0.12)
    phase = fig.add_subplot(right[0])
    phase_legend = fig.add_subplot(right[1])
    phase_legend.axis("off")
    tv = view.violation.t_violation if view.violation is not None else None
    two = len(view.traces) > 1

    def draw(ax, t, y, ls, color, label, lw=1.4, alpha=1.0):
        if window is not None:  # the last periods in full, and the envelope of all periods behind them
            x, lo, hi = envelope(t, y, view.period, *window)
            ax.fill_between(x, lo, hi, color=color, alpha=0.18, lw=0)
            keep = t >= window[0] - 1e-12 * max(1.0, abs(window[0]))
            t, y = t[keep], y[keep]
        tt, yy = _thin(t, y)
        ax.plot(tt, yy, ls, color=color, lw=lw, alpha=alpha, label=label)

    for k, tr in enumerate(view.traces):
        ls = _STYLES[k % len(_STYLES)]
        suffix = f" ({tr.label})" if two else ""
        t, r, u, w = (np.asarray(a, float) for a in (tr.t, tr.r, tr.u, tr.w))
        ax = axes["io"]
        if scenario and k == 0:  # both solutions of a two-solution case share r
            draw(ax, t, r, "-", _COLORS["r"], "r", lw=1.2)
        draw(ax, t, w, ls, _COLORS["w"], "w = H(u)" + suffix)
        for name, arr in (("gamma_l", tr.gamma_l), ("gamma_r", tr.gamma_r)):
            if arr is not None:
                draw(ax, t, np.asarray(arr, float), ls, _COLORS[name], f"{name}(u(t))" + suffix, lw=0.9, alpha=0.8)
        draw(axes["u"], t, u, ls, _COLORS["u"], "u" + suffix)
        if scenario:
            draw(axes["e"], t, r - w, ls, _COLORS["e"], "e = r - w" + suffix)
        tp, up, wp = _thin(tr.t, tr.u, tr.w)
        color = _TRAJ[k % len(_TRAJ)]
        phase.plot(up, wp, ls, color=color, lw=1.6, zorder=3, label=f"trajectory {tr.label}")
        phase.plot([tr.u[0]], [tr.w[0]], "o", color=color, ms=6, zorder=4, label=f"start of {tr.label}")
        if tv is not None and tr.t[0] <= tv <= tr.t[-1]:
            phase.plot([np.interp(tv, tr.t, tr.u)], [np.interp(tv, tr.t, tr.w)], "x", color="red", ms=10, mew=2,
                       zorder=5, label=f"at t_violation ({tr.label})")

    axes["io"].set_ylabel("r, w, curves" if scenario else "w, curves")
    what = ("input r, output w = H(u) and the boundary curves along u" if scenario
            else "operator output w = H(u) and the boundary curves along u")
    if window is not None:
        n = int(round((window[1] - min(float(tr.t[0]) for tr in view.traces)) / view.period))
        what += f"\nthe last {PERIODS_SHOWN} of {n} periods; shaded: the envelope over all periods"
    axes["io"].set_title(what, fontsize=10)
    axes["u"].set_ylabel("u")
    if scenario:
        axes["e"].set_ylabel("e")
        axes["e"].axhline(0.0, color="0.7", lw=0.8)
    if view.violation is not None:
        v = view.violation
        ax = axes["violation"]
        t, q = _thin(np.asarray(v.t, float), np.asarray(v.quantity, float))
        b = np.broadcast_to(np.asarray(v.bound, float), np.shape(v.t))
        tb, bb = _thin(np.asarray(v.t, float), np.asarray(b, float))
        ax.plot(t, q, "-", color="tab:red", lw=1.5, label=v.name)
        ax.plot(tb, bb, "--", color="0.2", lw=1.2, label="bound")
        if v.t_violation is not None:
            ax.plot([v.t_violation], [np.interp(v.t_violation, v.t, v.quantity)], "x", color="red", ms=10, mew=2,
                    label="violation")
        ax.set_ylabel("quantity")
        ax.set_title("violated quantity against its bound" + (" (the whole horizon)" if window else ""), fontsize=10)
    for name, ax in axes.items():
        if tv is not None and (window is None or name == "violation" or window[0] <= tv):
            ax.axvline(tv, color="red", lw=0.8, alpha=0.6)
        ax.grid(True, alpha=0.3)
        _legend_outside(ax)
    if window is not None:
        axes["io"].set_xlim(*window)
    axes[rows[-1]].set_xlabel("t [s]")
    if window is not None and "violation" in axes and rows[-1] == "violation":
        axes[rows[-2]].set_xlabel("t [s]")

    for k, c in enumerate(view.curves):
        phase.plot(c.x, c.y, "-", color=_COLORS.get(c.name.lower(), "0.3"), lw=1.0, alpha=0.9, zorder=2,
                   label=c.name)
    phase.set_xlabel("u")
    phase.set_ylabel("w")
    phase.set_title("phase plane (u, w)")
    phase.grid(True, alpha=0.3)
    handles, labels = phase.get_legend_handles_labels()
    if handles:  # below the phase plane, in its own space
        phase_legend.legend(handles, labels, fontsize=7, loc="upper center", ncol=2, framealpha=0.9)
    if title:
        fig.suptitle(title, fontsize=11)
    return fig


def plot_view(path, view, *, title: str = "") -> Path:
    """Write the PNG of ``view`` to ``path`` atomically."""
    return write_bytes_atomic(Path(path), render_view(view, title=title))
