"""The MSMA-like model family and its survey (kpverify/claims/numerical_section/family.py), the region PNG
(kpverify/figures/model_family.py) and the real time of a Fig. 5 violation (arXiv:2603.03891, Fig. 5).

Family: every draw lies in the documented ranges, starts at H(0) = 0 and attains r's range; a model moved out
of a range is caught.  Survey: the verdict words on tiny families whose answer is known (a linear H, whose
max|e| is the high-pass A w / sqrt(w^2 + (K c)^2) exactly, and the illustrative model, 1.1621 > A at f/K = 0.1).
Fig. 5: t_violation is the time of the steady-state maximum on the problem's own trajectory (13th period).
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from kpverify.claims import CLAIMS
from kpverify.claims.numerical_section import family as F
from kpverify.claims.numerical_section.fig5 import peak_time
from kpverify.claims.numerical_section.models import attainable_range
from kpverify.claims.numerical_section.strategies import FIG5_MAX_PERIODS, fig5_scenario, fig5_signal
from kpverify.errors import ParameterError, ParameterTypeError
from kpverify.operators import MSMAModel, PrandtlIshlinskii
from kpverify.replay import case_view
from kpverify.solvers import solve


def linear_model(c: float) -> F.FamilyModel:
    """H = c u (a PI model whose one play has weight 0): e is exactly the first-order high-pass of r."""
    op = PrandtlIshlinskii([1.0], [0.0], linear_slope=c)
    return F.FamilyModel("pi-linear", f"linear-{c:g}", {"half_width": (1.0,), "weight": (0.0,), "linear_slope": c},
                         op, (0.0,))


# ------------------------------------------------------------------------------------------ the family
def test_default_family_draws_lie_in_the_documented_ranges():
    fam = F.model_family()
    assert len(fam) == 1 + sum(F.DEFAULT_COUNTS.values())
    assert [m.kind for m in fam].count("illustrative") == 1
    for kind, n in F.DEFAULT_COUNTS.items():
        assert sum(m.kind == kind for m in fam) == n
    for m in fam:
        assert F.in_documented_ranges(m) == [], m.name
        p = m.params
        if m.kind in ("three-play", "single-play"):
            R = F.THREE_PLAY_RANGES if m.kind == "three-play" else F.SINGLE_PLAY_RANGES
            th = p["threshold"]
            assert R["threshold_1"][0] <= th[0] <= R["threshold_1"][1]
            assert all(R["threshold_gap"][0] <= b - a <= R["threshold_gap"][1] for a, b in zip(th, th[1:])) \
                if m.kind == "three-play" else len(th) == 1
            for name in ("half_width", "slope", "height"):
                assert all(R[name][0] <= v <= R[name][1] for v in p[name]), (m.name, name)
            assert len(m.op.elements) == len(th)
        if m.kind.startswith("pi"):
            assert all(F.PI_RANGES["half_width"][0] <= v <= F.PI_RANGES["half_width"][1] for v in p["half_width"])
            assert all(F.PI_RANGES["weight"][0] <= v <= F.PI_RANGES["weight"][1] for v in p["weight"])
            if m.kind == "pi-linear":
                assert F.PI_RANGES["linear_slope"][0] <= m.reversal_slope <= F.PI_RANGES["linear_slope"][1]
            else:
                assert m.reversal_slope == 0.0
            assert m.op.linear_slope == m.reversal_slope


def test_family_models_start_at_H_zero_and_attain_the_inputs_range():
    for m in F.model_family():
        w0 = m.op.initial_state(0.0, None if m.w0 is None else np.asarray(m.w0))
        assert m.op.output(w0, 0.0) == pytest.approx(0.0, abs=1e-12), m.name
        lo, hi = attainable_range(m.op)
        assert lo <= 0.1 and hi >= 2.1, m.name  # Case 3's r in [0.1, 2.1] and R = 2 of Cases 1-2


def test_saturated_play_parameters_are_what_the_operator_does():
    m = F.model_family({"three-play": 1, "single-play": 0, "pi-no-linear": 0, "pi-linear": 0})[1]
    left, right = m.op.boundary_curves()
    th, k, h = m.params["threshold"], m.params["slope"], m.params["height"]
    assert float(right(th[0])) == pytest.approx(0.0, abs=1e-12)  # Gamma_r rises from 0 at the first threshold
    assert float(right(th[0] + 0.5 * min(h[0] / k[0], th[1] - th[0]))) > 0
    assert float(right(1e3)) == pytest.approx(sum(h))  # saturated at the sum of the heights
    a = m.params["half_width"][0]
    assert float(left(th[0] - 2 * a)) == pytest.approx(0.0, abs=1e-12)  # gamma_l: gamma_r shifted by 2 a


def test_the_illustrative_model_is_in_the_three_play_ranges():
    m = F.illustrative_model()
    assert m.op.to_dict() == MSMAModel().to_dict()
    assert m.params["threshold"] == pytest.approx((1.0, 5.0, 7.0))
    assert F.in_documented_ranges(m) == []


def test_out_of_range_models_are_caught():
    m = F.model_family({"three-play": 1})[1]
    bad = dataclasses.replace(m, params=dict(m.params, slope=(0.1,) + m.params["slope"][1:]))
    assert F.in_documented_ranges(bad) == ["slope"]
    th = m.params["threshold"]
    bad = dataclasses.replace(m, params=dict(m.params, threshold=(th[0], th[0] + 4.5, th[0] + 5.0)))
    assert F.in_documented_ranges(bad) == ["threshold_gap"]
    pi = F.model_family({"pi-no-linear": 1})[1]
    assert F.in_documented_ranges(dataclasses.replace(pi, params=dict(pi.params, linear_slope=0.2))) == ["linear_slope"]


def test_family_is_deterministic_and_counts_are_independent():
    a, b = F.model_family(seed=5), F.model_family(seed=5)
    assert [m.to_dict() for m in a] == [m.to_dict() for m in b]
    c = F.model_family({"three-play": 3, "single-play": 0, "pi-no-linear": 0, "pi-linear": 2}, seed=5)
    assert [m.to_dict() for m in c if m.kind == "pi-linear"] == [m.to_dict() for m in a if m.kind == "pi-linear"][:2]
    assert F.model_family(seed=6)[1].to_dict() != a[1].to_dict()


def test_family_bad_input():
    with pytest.raises(ParameterError, match="counts"):
        F.model_family({"five-play": 1})
    with pytest.raises(ParameterTypeError, match="counts"):
        F.model_family({"three-play": -1})
    with pytest.raises(ParameterTypeError, match="seed"):
        F.model_family(seed=1.5)
    with pytest.raises(ParameterError, match="thresholds"):
        F.saturated_plays([-0.1], [0.5], [0.5], [2.5])
    with pytest.raises(ParameterError, match="sentence"):
        F.survey("fig6", [linear_model(1.0)])
    with pytest.raises(ParameterTypeError, match="models"):
        F.survey("fig5-below-amplitude", [MSMAModel()])
    with pytest.raises(ParameterError, match="grid"):
        F.survey("fig5-below-amplitude", [linear_model(1.0)], grid=(0.1, 0.01))


# ------------------------------------------------------------------------------------------ the survey
GRID = (0.01, 0.1)


def test_survey_holds_on_a_linear_model_with_the_exact_high_pass():
    lin = linear_model(0.5)
    res = F.survey("fig5-below-amplitude", [lin], grid=GRID)
    assert res["verdict"] == "holds on every model tested"
    assert (res["models_tested"], res["models_violating"]) == (1, 0)
    for fk, M in zip(GRID, res["models"][0]["max_abs_e"]):
        w = 2 * math.pi * fk
        assert M == pytest.approx(w / math.hypot(w, 0.5), rel=1e-6)  # A = 1, K = SURVEY_K, f = K fk
    assert F.survey("fig5-monotone-in-frequency", [lin], grid=GRID)["verdict"] == "holds on every model tested"


def test_survey_fails_on_the_illustrative_model_and_is_model_dependent_on_both():
    ill = F.illustrative_model()
    res = F.survey("fig5-below-amplitude", [ill], grid=GRID)
    assert res["verdict"] == "fails on every model tested"
    assert res["models"][0]["violating_fk"] == [0.1]
    assert res["models"][0]["max_abs_e"][1] == pytest.approx(1.16210027, abs=1e-7)
    both = F.survey("fig5-below-amplitude", [linear_model(0.5), ill], grid=GRID)
    assert (both["models_tested"], both["models_violating"]) == (2, 1)
    assert both["verdict"].startswith("model-dependent: fails on 1 of 2 models (f/K in [0.1, 0.1]; illustrative 1")
    assert both["region"]["fk_min"] == both["region"]["fk_max"] == 0.1
    assert both["region"]["parameter_violating_max"] == 0.0 and both["region"]["parameter_holding_min"] == 0.5
    fields = F.audit_fields(both)
    assert fields["violating_models"] == ["MSMAModel()"] and "models" not in fields
    # M(0.1) = 1.1621 > M(0.5) = 1: the monotone reading fails at the upper f/K of the pair
    mono = F.survey("fig5-monotone-in-gain", [ill], grid=(0.1, 0.5))
    assert mono["verdict"] == "fails on every model tested" and mono["models"][0]["violating_fk"] == [0.5]
    assert F.survey("fig5-approaches-amplitude", [ill], grid=(0.1, 2.0))["verdict"] == "holds on every model tested"


def test_survey_undecided_models_are_not_tested():
    ill = F.illustrative_model()  # f/K = 0.2 does not settle within 1500 periods (slow drift to the orbit)
    res = F.survey("fig5-below-amplitude", [ill], grid=(0.2, 0.3), n_max=20)
    assert res["models_tested"] == 0 and res["models_undecided"] == 1
    assert res["verdict"] == "undecided on every model"


def test_fig3_and_fig4_sentences_hold_on_a_small_family():
    fam = F.model_family({"three-play": 1, "single-play": 1, "pi-no-linear": 1, "pi-linear": 1})
    for s in ("fig3-exponential-convergence", "fig4-error-converges-to-zero"):
        res = F.survey(s, fam)
        assert res["verdict"] == "holds on every model tested" and res["models_tested"] == len(fam), s


def test_claim_family_survey_shape():
    claim = CLAIMS["fig5-below-amplitude.numerical-section"]
    small = [linear_model(0.5), F.illustrative_model()]
    out = claim.family_survey(small)
    assert out["sentence"] == "fig5-below-amplitude" and out["models_tested"] == 2
    assert [r["sentence"] for r in out["readings"]] == ["fig5-below-amplitude", "fig5-approaches-amplitude"]
    for key in ("verdict", "models_tested", "models_violating", "models_undecided", "region", "violating_models"):
        assert key in out


def test_region_png(tmp_path):
    from kpverify.figures.model_family import draw_model_family_region

    res = F.survey("fig5-below-amplitude", [linear_model(0.5), F.illustrative_model()], grid=GRID)
    p = draw_model_family_region(res, tmp_path / "region.png")
    assert p.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    with pytest.raises(ParameterError):
        draw_model_family_region(F.survey("fig4-error-converges-to-zero", [F.illustrative_model()]), tmp_path / "x.png")


# ------------------------------------------------------------------------------------------ Fig. 5 time
def test_fig5_violation_time_is_the_time_of_the_steady_state_maximum():
    """1 Hz, K = 10 from rest: the orbit starts after 13 periods; max|e| = 1.1621 at t = 13.998, not 0.998."""
    claim = CLAIMS["fig5-below-amplitude.numerical-section"]
    r = fig5_signal(1.1, 1.0, 1.0)
    case = fig5_scenario(MSMAModel(), r, 10.0, FIG5_MAX_PERIODS)
    ev = claim.evaluate(case)
    o = ev.details["orbit"]
    T = r.period
    assert ev.violated and o["periods"] == 13
    assert ev.t_violation == pytest.approx(13 * T + o["t_max"]) == pytest.approx(o["t_max_abs_e"])
    assert o["t_start"] == pytest.approx(13 * T) and ev.t_violation > o["t_start"] + 0.99 * T
    # the problem's own trajectory from t = 0: |e| over the orbit's period peaks at t_violation with the value M
    sol = solve(MSMAModel(), r, K=10.0, u0=0.0, t_end=case.t_end)
    t = np.linspace(o["t_start"], o["t_start"] + T, 200_001)
    _, w = sol.at(t)
    e = np.abs(np.asarray(r(t)) - np.asarray(w))
    i = int(np.argmax(e))
    assert t[i] == pytest.approx(ev.t_violation, abs=2e-5)
    _, wv = sol.at(np.array([ev.t_violation]))
    assert abs(float(r(ev.t_violation)) - float(wv[0])) == pytest.approx(ev.lhs, abs=1e-8)
    # in the transient first period the same phase (the old, wrong time) is another state with another |e|
    u_old, w_old = sol.at(np.array([o["t_max"]]))
    u_new, _ = sol.at(np.array([ev.t_violation]))
    assert abs(abs(float(r(o["t_max"])) - float(w_old[0])) - ev.lhs) > 0.01
    assert abs(float(u_old[0]) - float(u_new[0])) > 0.01


def test_fig5_violation_time_reaches_the_plot_and_recording_view():
    """case_view (the PNG, the recording's /violation/at, the phase-plane cross) keeps the real time."""
    claim = CLAIMS["fig5-below-amplitude.numerical-section"]
    r = fig5_signal(1.1, 1.0, 1.0)
    case = fig5_scenario(MSMAModel(), r, 10.0, FIG5_MAX_PERIODS)
    ev = claim.evaluate(case)
    view = case_view(case, claim, ev)
    assert view.violation.t_violation == ev.t_violation
    tr = view.traces[0]
    e_at = abs(np.interp(ev.t_violation, tr.t, tr.r) - np.interp(ev.t_violation, tr.t, tr.w))
    assert e_at == pytest.approx(ev.lhs, abs=1e-3)  # linear interpolation of the view's samples


def test_fig5_pair_claims_mark_the_first_problems_peak():
    freq = CLAIMS["fig5-monotone-in-frequency.numerical-section"]
    from kpverify.cases import ProblemPair

    r1, r5 = fig5_signal(1.1, 1.0, 1.0), fig5_signal(1.1, 1.0, 5.0)
    pair = ProblemPair(fig5_scenario(MSMAModel(), r1, 10.0), fig5_scenario(MSMAModel(), r5, 10.0))
    ev = freq.evaluate(pair)
    assert ev.violated
    o1 = ev.details["orbit1"]
    assert ev.t_violation == o1["t_max_abs_e"]
    assert ev.details["orbit2"]["t_max_abs_e"] >= ev.details["orbit2"]["t_start"]
    # on the first problem's own trajectory from t = 0, |e| at t_violation is the steady-state max of its period
    first = pair.first
    op, r = first.build()
    sol = solve(op, r, K=first.K, u0=first.initial.u0, t_end=first.t_end)
    t = np.linspace(o1["t_start"], o1["t_start"] + r1.period, 100_001)
    e = np.abs(np.asarray(r(t)) - np.asarray(sol.at(t)[1]))
    assert t[int(np.argmax(e))] == pytest.approx(ev.t_violation, abs=2e-5)


def test_peak_time_helper():
    o = type("O", (), {"periods": 4, "t_max": 0.25})()
    assert peak_time(o, fig5_signal(1.1, 1.0, 2.0)) == pytest.approx(4 * 0.5 + 0.25)


def test_survey_argument_errors():
    lin = [linear_model(1.0)]
    with pytest.raises(ParameterError, match="amplitude"):
        F.survey("fig5-below-amplitude", lin, grid=GRID, amplitude=(0.5, 1.0))
    with pytest.raises(ParameterTypeError, match="n_max"):
        F.survey("fig5-below-amplitude", lin, grid=GRID, n_max=0)
    with pytest.raises(ParameterTypeError, match="grid"):
        F.survey("fig5-below-amplitude", lin, grid=None)


@pytest.mark.slow
def test_default_family_survey_of_the_three_fig5_sentences():
    """The documented results (docs/claims/numerical_section.md): model-dependent; every c = 0 model fails."""
    for s in F.FIG5_SENTENCES:
        res = F.survey(s)
        assert res["models_tested"] + res["models_undecided"] == 31
        assert res["verdict"].startswith(f"model-dependent: fails on {res['models_violating']} of "
                                         f"{res['models_tested']} models")
        zero = [r for r in res["models"] if r["tested"] and r["reversal_slope"] == 0.0]
        assert zero and all(r["violating"] for r in zero), s
        assert res["region"]["parameter_holding_min"] > 0
        assert F.survey(s) == res  # the cached default survey is the same, and a copy
    assert F.survey("fig5-approaches-amplitude")["verdict"] == "holds on every model tested"
