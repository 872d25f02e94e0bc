"""The PNG of a case (kpverify.plots): legends that cover no data, and long periodic runs shown as their
last periods with the envelope of all periods."""

from __future__ import annotations

import numpy as np
import pytest

from kpverify.plots import PERIODS_SHOWN, envelope, periodic_window, render_view, view_figure
from kpverify.recordings import CurveArrays, TraceArrays, ViolationArrays
from kpverify.replay import CaseView


def _view(t_end: float, period: float | None, two: bool = False) -> CaseView:
    t = np.linspace(0.0, t_end, 4001)
    traces = []
    for k in range(2 if two else 1):
        r = np.sin(2 * np.pi * t) + 0.1 * k
        u = 3.0 * np.sin(2 * np.pi * t - 0.3) * (1 - np.exp(-t)) + k
        w = np.clip(u, -1, 1)
        traces.append(TraceArrays(f"u{k + 1}" if two else "u", t, r, u, w, gamma_l=w + 0.5, gamma_r=w - 0.5))
    curves = [CurveArrays("gamma_l", np.linspace(-4, 4, 50), np.linspace(-4, 4, 50) * 0.2 + 0.5)]
    viol = ViolationArrays("a quantity with a rather long name sup_{s<=t} |u1 - u2|(t)", t, np.abs(traces[0].u),
                           2.0, t_violation=float(t[-1]) * 0.9)
    return CaseView("scenario", traces, curves, violation=viol, period=period)


def _boxes(fig):
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    plots = [ax for ax in fig.axes if ax.axison]
    legends = [(ax, ax.get_legend()) for ax in fig.axes if ax.get_legend() is not None]
    return renderer, plots, legends


@pytest.mark.parametrize("two", [False, True])
def test_legends_cover_no_axes(two):
    fig = view_figure(_view(3.0, None, two=two), title="t")
    renderer, plots, legends = _boxes(fig)
    assert len(legends) == 5  # four time-series axes and the phase plane's legend
    for _, legend in legends:
        box = legend.get_window_extent(renderer)
        for ax in plots:
            assert not box.overlaps(ax.get_window_extent(renderer)), (legend.get_texts()[0].get_text(), ax.get_title())


def test_long_periodic_run_shows_its_last_periods_and_the_envelope():
    view = _view(100.0, 1.0)
    assert periodic_window(view) == (100.0 - PERIODS_SHOWN, 100.0)
    assert periodic_window(_view(5.0, 1.0)) is None and periodic_window(_view(100.0, None)) is None
    fig = view_figure(view)
    io_ax = fig.axes[0]
    assert io_ax.get_xlim() == pytest.approx((96.0, 100.0))
    assert f"the last {PERIODS_SHOWN} of 100 periods" in io_ax.get_title()
    assert any(len(ax.collections) for ax in fig.axes[:3])  # the shaded envelopes
    violation_ax = fig.axes[3]
    assert violation_ax.get_xlim()[0] < 10  # the violated quantity keeps the whole horizon
    assert render_view(view)[:4] == b"\x89PNG"


def test_envelope_bounds_every_period():
    t = np.linspace(0.0, 20.0, 20001)
    y = np.sin(2 * np.pi * t) + 2.0 * np.exp(-t)  # a transient above the periodic orbit
    x, lo, hi = envelope(t, y, 1.0, 18.0, 20.0)
    assert x[0] == 18.0 and x[-1] == 20.0
    assert np.all(lo <= hi)
    late = np.interp(x, t, y)
    assert np.all(lo <= late + 1e-3) and np.all(late <= hi + 1e-3)
    # at phase 0 the first period reaches 2 above the orbit: the envelope keeps it
    assert hi.max() == pytest.approx(np.max(y), abs=0.05)
    assert lo.min() == pytest.approx(-1.0, abs=1e-3)


def test_figures_legend_outside_covers_no_data():
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    from kpverify.figures.plotting import legend_outside, new_fig

    fig, ax = new_fig()
    FigureCanvasAgg(fig)
    t = np.linspace(0, 1, 50)
    ax.plot(t, t, label="K = 10: exact ln(R - w_a) - K s (t - t_a), K s = 5 /s, fitted 5 /s")
    ax.plot(t, 1 - t, label="K = 50")
    legend = legend_outside(fig, ax)
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    box = legend.get_window_extent(renderer)
    assert not box.overlaps(ax.get_window_extent(renderer))
    assert box.x1 <= fig.bbox.x1 + 1  # inside the figure
    assert "\n" in legend.get_texts()[0].get_text()  # the long label is wrapped
