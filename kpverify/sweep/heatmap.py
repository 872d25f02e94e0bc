"""sweep.png: heat maps of the steady-state max|e| over (f, K), one panel per A value (at most MAX_PANELS).

Cells: the orbit's max|e| on a shared colour scale; red where no periodic orbit was verified within the
period budget (not settled), grey where the point failed -- at any grid density.
"""

from __future__ import annotations

import io
import math
import textwrap

import numpy as np

from .point import OFFSET
from .result import SweepResult

#: Heat-map panels at most (A values; evenly spaced ones are shown when there are more).
MAX_PANELS = 6
#: The colours of the cells without a value.
UNSETTLED_COLOUR, FAILED_COLOUR = "#d62728", "0.8"
#: Margins in inches: left of the panels (tick labels and the y label), right of them (the colour bar and its label).
LEFT_IN, RIGHT_IN = 0.85, 1.25


def pick(n: int, most: int) -> list[int]:
    """At most ``most`` evenly spaced indices of range(n), ends included."""
    if n <= most:
        return list(range(n))
    return sorted({int(round(x)) for x in np.linspace(0, n - 1, most)})


def is_log_spaced(x: np.ndarray) -> bool:
    """Geometric (and not arithmetic) with >= 3 values, or two values a decade or more apart."""
    if x.size < 2 or np.any(x <= 0):
        return False
    if x.size == 2:
        return x[1] / x[0] >= 10.0
    lr = np.diff(np.log(x))
    d = np.diff(x)
    geometric = np.allclose(lr, lr[0], rtol=1e-6, atol=0.0)
    arithmetic = np.allclose(d, d[0], rtol=1e-6, atol=0.0)
    return bool(geometric and not arithmetic)


def edges(x: np.ndarray, log: bool) -> np.ndarray:
    """Cell edges around the grid values x (midpoints; in log space when ``log``); one value gets a cell of its own."""
    if x.size == 1:
        v = float(x[0])
        return np.array([v / 10 ** 0.25, v * 10 ** 0.25]) if log else np.array([0.5 * v, 1.5 * v])
    y = np.log(x) if log else x.astype(float)
    mid = 0.5 * (y[1:] + y[:-1])
    e = np.concatenate([[y[0] - (mid[0] - y[0])], mid, [y[-1] + (y[-1] - mid[-1])]])
    if log:
        return np.exp(e)
    if e[0] < 0 <= x[0]:  # the values are > 0: no axis below 0
        e[0] = 0.0
    return e



def _ticks(axis, vals) -> None:
    """Ticks at (some of) the grid values."""
    from matplotlib import ticker

    ticks = vals[pick(vals.size, 7)]
    axis.set_major_locator(ticker.FixedLocator(ticks))
    axis.set_major_formatter(ticker.FixedFormatter([f"{v:.3g}" for v in ticks]))
    axis.set_minor_formatter(ticker.NullFormatter())
    axis.set_minor_locator(ticker.NullLocator())


def _title(result: SweepResult, ia: list[int], width: float) -> str:
    """The figure's title, wrapped to ``width`` inches (about 12 characters an inch at 10 pt)."""
    g = result.grid
    which = ("A = " + ", ".join(f"{g.A[k]:g}" for k in ia)
             + (f" ({len(ia)} of {g.A.size} values, evenly spaced)" if len(ia) < g.A.size else ""))
    lines = [f"steady-state max |e|, r = {OFFSET:g} + A sin(2 pi f t - pi/2), MSMA-like model (illustrative)",
             f"{which}; white dashed: max |e| = A; red: not settled (no periodic orbit verified within "
             f"{result.settings['max_periods']} periods); grey: failed"]
    return "\n".join(textwrap.fill(line, max(30, int(12 * width))) for line in lines)


def render_heatmap(result: SweepResult) -> bytes:
    """PNG bytes of :func:`heatmap_figure`."""
    buf = io.BytesIO()
    heatmap_figure(result).savefig(buf, format="png", metadata={"Software": None})
    return buf.getvalue()


def heatmap_figure(result: SweepResult):
    """The figure: max |e| over (f, K), one panel per A value (at most MAX_PANELS, evenly spaced)."""
    import matplotlib
    from matplotlib import colors
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    g = result.grid
    ia = pick(g.A.size, MAX_PANELS)
    n = len(ia)
    ncols = min(3, n)
    nrows = math.ceil(n / ncols)
    width = 4.6 * ncols + LEFT_IN + RIGHT_IN - 0.6
    title = _title(result, ia, width)
    top_in = 0.45 + 0.2 * title.count("\n") + 0.2
    fig = Figure(figsize=(width, 3.9 * nrows - 0.5 + top_in + 0.55), dpi=100)
    FigureCanvasAgg(fig)
    V = result.max_abs_e
    S, F = result.settled, result.failed
    shown = V[:, :, ia]
    finite = shown[np.isfinite(shown)]
    vmin, vmax = (float(finite.min()), float(finite.max())) if finite.size else (0.0, 1.0)
    if vmax <= vmin:
        vmin, vmax = vmin - 0.5 * max(abs(vmin), 1e-3), vmax + 0.5 * max(abs(vmax), 1e-3)
    norm = colors.Normalize(vmin=vmin, vmax=vmax)
    cmap = matplotlib.colormaps["viridis"].with_extremes(bad=FAILED_COLOUR)
    red = colors.ListedColormap([UNSETTLED_COLOUR])
    logx, logy = is_log_spaced(g.hz), is_log_spaced(g.K)
    ex, ey = edges(g.hz, logx), edges(g.K, logy)
    mesh = None
    top, bottom = 1 - top_in / fig.get_figheight(), 0.55 / fig.get_figheight()
    right = 1 - RIGHT_IN / width
    gs = fig.add_gridspec(nrows, ncols, left=LEFT_IN / width, right=right, bottom=bottom, top=top, hspace=0.45,
                          wspace=0.28)
    for p, k in enumerate(ia):
        ax = fig.add_subplot(gs[p // ncols, p % ncols])
        mesh = ax.pcolormesh(ex, ey, np.ma.masked_invalid(V[:, :, k].T), cmap=cmap, norm=norm, shading="flat")
        uns = ~S[:, :, k] & ~F[:, :, k]
        if uns.any():
            ax.pcolormesh(ex, ey, np.ma.masked_where(~uns.T, np.zeros(uns.T.shape)), cmap=red, shading="flat")
        if logx:
            ax.set_xscale("log")
        if logy:
            ax.set_yscale("log")
        A = float(g.A[k])
        zk = V[:, :, k]
        if g.hz.size >= 3 and g.K.size >= 3 and np.isfinite(zk).any() and np.nanmin(zk) < A < np.nanmax(zk):
            ax.contour(g.hz, g.K, np.ma.masked_invalid(zk.T), levels=[A], colors="white", linewidths=1.0,
                       linestyles="--")
        ax.set_xlim(ex[0], ex[-1])
        ax.set_ylim(ey[0], ey[-1])
        _ticks(ax.xaxis, g.hz)
        _ticks(ax.yaxis, g.K)
        ax.set_xlabel("f [Hz]  (omega = 2 pi f)")
        ax.set_ylabel("K")
        ax.set_title(f"A = {A:g}" + (f" ({int(uns.sum())} not settled)" if uns.any() else ""), fontsize=10)
    cax = fig.add_axes([right + 0.25 / width, bottom, 0.22 / width, top - bottom])
    fig.colorbar(mesh, cax=cax, label="steady-state max |e|")
    fig.suptitle(title, fontsize=10)
    return fig
