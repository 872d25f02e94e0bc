"""The figures' plotting helpers: a new figure, e(t) of several gains, a legend outside the axes, PNG bytes
written atomically."""

from __future__ import annotations

import io
from pathlib import Path

from ..io import write_bytes_atomic


def save_png(fig, path: Path) -> Path:
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    FigureCanvasAgg(fig)
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=110)
    return write_bytes_atomic(path, buf.getvalue())


def new_fig(w=6.4, h=4.0):
    from matplotlib.figure import Figure

    fig = Figure(figsize=(w, h))
    return fig, fig.add_subplot(1, 1, 1)


def error_plot(cases, title: str, ylabel: str = "e(t)"):
    """(fig, ax, {K: line}): e(t) of each case (its ``_plot`` t and e), one line per K, labelled, gridded."""
    fig, ax = new_fig()
    lines = {}
    for c in cases:
        (lines[c["K"]],) = ax.plot(c["_plot"]["t"], c["_plot"]["e"], label=f"K = {c['K']:g}")
    ax.set_xlabel("t [s]")
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    ax.grid(True, alpha=0.3)
    return fig, ax, lines


def legend_outside(fig, ax, extra: float = 2.4, width: int = 34, **kw):
    """The legend of ``ax`` right of the axes, where it covers no data: the figure grows by ``extra`` inches
    for it and long labels are wrapped to ``width`` characters."""
    import textwrap

    handles, labels = ax.get_legend_handles_labels()
    w, h = fig.get_size_inches()
    fig.set_size_inches(w + extra, h)
    fig.subplots_adjust(left=0.8 / (w + extra), right=(w - 0.2) / (w + extra))
    kw.setdefault("fontsize", 7)
    return ax.legend(handles, [textwrap.fill(t, width) for t in labels], loc="upper left", bbox_to_anchor=(1.02, 1.0),
                     borderaxespad=0.0, **kw)

