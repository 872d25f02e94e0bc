"""Tests of kpverify.figures: the reproduction of the paper's numerical section (quick mode)."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from kpverify import MSMAModel
from kpverify.dynamics import steady_state
from kpverify.figures import GAINS, fig3_case, fig5_case, fig5_slopes, linear_prediction, run_figures
from kpverify.signals import Sine

PNGS = ("fig3a_error.png", "fig3b_log_error.png", "fig4a_input.png", "fig4b_error.png",
        "fig5a_max_error.png", "fig5b_error_1hz.png")


@pytest.fixture(scope="module")
def quick_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("figures")
    paths = run_figures(out, quick=True)
    return out, paths, json.loads((out / "figures.json").read_text())


def test_writes_pngs_and_table(quick_run):
    out, paths, res = quick_run
    names = {p.name for p in paths}
    for name in PNGS:
        assert name in names
        data = (out / name).read_bytes()
        assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 5000
    md = (out / "figures.md").read_text()
    assert "ILLUSTRATIVE" in md
    for fig in ("Fig. 3", "Fig. 4", "Fig. 5"):
        assert fig in md
    # the summary states agreement for each figure next to the paper's words
    assert "apparently converging to zero" in md and "linear transfer-function" in md
    assert md.count("AGREES") + md.count("DISAGREES") >= 3
    assert not any(p.name.startswith(".") for p in out.iterdir())  # no temporary leftovers
    assert res["notes"] == [] or all(not n.startswith("FAILED") for n in res["notes"])


def test_fig3_exact_rate_is_K_times_final_slope(quick_run):
    _, _, res = quick_run
    assert [c["K"] for c in res["fig3"]] == list(GAINS)
    for c in res["fig3"]:
        s = c["final_piece"]["slope_s"]
        # MSMAModel defaults: Gamma_r = 1 + 0.5 (u - 5) on [5, 7] reaches R = 2 at u = 7
        assert s == 0.5 and c["u_inf"] == 7.0 and c["final_piece"]["u_from"] == 5.0
        assert c["exact_rate"] == c["K"] * s
        assert c["fit"]["rate"] == pytest.approx(c["exact_rate"], rel=1e-6)
        assert c["fit"]["max_log_residual"] < 1e-4  # ln|e| is a straight line there
        assert c["turns"] == 0
        # the plateau of the flat part [3, 5] of Gamma_r: e = R - 1 = 1 for 2/K seconds
        flat = [p for p in c["plateaus"] if p["e"] == 1.0]
        assert len(flat) == 1 and flat[0]["t1"] - flat[0]["t0"] == pytest.approx(2.0 / c["K"], rel=1e-9)


def test_fig3_slope_from_the_solution_agrees():
    """Independent check of s: w against u on the final piece of the solver's own points."""
    c = fig3_case(MSMAModel(), 10.0, t_end=2.0, n=200)
    u_from = c["final_piece"]["u_from"]
    plot = c["_plot"]
    t, u = plot["t"], plot["u"]
    e = plot["e"]
    m = (u > u_from + 1e-6) & (t < 1.5)
    w = 2.0 - e[m]
    slope = np.polyfit(u[m], w, 1)[0]
    assert slope == pytest.approx(c["final_piece"]["slope_s"], rel=1e-9)


def test_fig5_steady_state_is_reported(quick_run):
    out, _, res = quick_run
    assert res["fig5"], res["notes"]
    assert res["fig5_max_periods"] == 10
    for c in res["fig5"]:
        assert isinstance(c["settled"], bool) and 0 <= c["periods"] <= 10
        if c["settled"]:  # a verified orbit: residual within tolerance, max|e| with a small rigorous error
            assert c["residual"] <= c["tol"] and c["order"] >= 1 and 0 < c["max_abs_e_error"] < 1e-6
            assert 0.0 < c["max_abs_e"] <= 2.1  # |e| <= max|r| + sup H bound is far; r in [0.1, 2.1], H in [0, 3]
            assert c["plot_periods"] >= min(c["periods"] + c["order"], 20)  # the time plot reaches the orbit
        else:  # no orbit within the budget: no steady-state value
            assert c["max_abs_e"] == "nan" and c["periods"] == 10 and "period budget" in c["reason"]
    md = (out / "figures.md").read_text()
    assert "dynamics.steady_state" in md and "residual / tolerance" in md
    # 1 Hz, K = 50 is periodic after 2 periods (cf. the full run in docs/figures.md)
    c = next(c for c in res["fig5"] if c["hz"] == 1.0 and c["K"] == 50.0)
    assert c["settled"] and c["periods"] == 2 and c["max_abs_e"] == pytest.approx(0.716681743, abs=1e-8)
    # the quick budget of 10 periods is too short for 1 Hz, K = 10 (it needs about 13): the verdict says so
    assert "NOT DECIDED" in res["assessment"]["fig5"] and "1 Hz/K=10" in res["assessment"]["fig5"]


def test_fig5_case_is_the_dynamics_steady_state():
    """The figures read the dynamics layer: fig5_case is dynamics.steady_state of Sine.paper_fig5(f), bit for bit."""
    op = MSMAModel()
    c = fig5_case(op, 0.1, 10.0, max_periods=30)
    orbit = steady_state(op, Sine.paper_fig5(0.1), 10.0, 0.0, None, 30)
    assert orbit.established and c["settled"]
    assert (c["max_abs_e"], c["max_abs_e_error"], c["order"], c["periods"], c["residual"], c["tol"]) == (
        orbit.M, orbit.err, orbit.order, orbit.periods, orbit.residual, orbit.tol)
    assert c["plot_periods"] == max(5, c["periods"] + c["order"]) and c["_plot"]["t"][-1] == c["plot_periods"] * 10.0


def test_linear_prediction_band():
    s = fig5_slopes(MSMAModel())
    assert (s["k_min"], s["k_max"]) == (0.25, 0.75)
    assert s["k_avg"] == pytest.approx(2.0 / 7.2)
    w = 2 * math.pi * np.array([0.01, 0.1, 1.0, 10.0])
    lo = linear_prediction(1.0, w, s["k_max"], 10.0)
    hi = linear_prediction(1.0, w, s["k_min"], 10.0)
    mid = linear_prediction(1.0, w, s["k_avg"], 10.0)
    assert np.all(lo <= mid) and np.all(mid <= hi) and np.all(hi < 1.0) and np.all(np.diff(mid) > 0)
