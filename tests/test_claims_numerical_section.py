"""Helpers and hand-made cases of the numerical-section claims (kpverify/claims/numerical_section/).

Fig. 3: the closed-form ascending passage of the illustrative MSMAModel (entry times and rates of
docs/figures.md: last piece [5, 7], s = 1/2, rates 5/s and 25/s), the ln|e| fit and its error bound, and
the claim on a case that holds (the paper's), one that is violated (a vector state whose ascending branch
meets R before Gamma_r does) and one that is undecided (R just above a plateau: a 1e6 s passage).
Fig. 4: the burst proof (holds for the paper's burst, fails for a1 above the range, undecided without a
proven monotone tail) and eventually-constant inputs.  Fig. 5: the rigorous max|e| bound, the Poincare
candidate (time scaling K t), and the claims on known numbers (1.16210 at 1 Hz, K = 10; 0.50681 at 0.1 Hz).
Pairs: ``ProblemPair`` cases, their JSON form and errors, and counterexample files written before it.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from kpverify.cases import ProblemPair, case_from_dict, case_to_dict
from kpverify.claims import CLAIMS
from kpverify.claims.base import Undecided, measure
from kpverify.claims.numerical_section import CLAIMS as NS_CLAIMS
from kpverify.claims.numerical_section.measurement import pair_of
from kpverify.claims.numerical_section.strategies import FIG5_MAX_PERIODS, fig5_scenario, fig5_signal
from kpverify.dynamics import iterate_poincare, period_max_abs_e, steady_state, verify_periodic
from kpverify.dynamics.error_limits import burst_e_to_zero_proof
from kpverify.dynamics.passages import FIT_FACTOR, N_TAU, ascending_passage, fig3_horizon, fit_log_rate
from kpverify.errors import ParameterError, ParameterTypeError
from kpverify.operators import MSMAModel
from kpverify.scenario import Scenario
from kpverify.signals import Constant, PiecewiseLinearSignal, SaturatingBurst, Step
from kpverify.solvers import solve

OP = MSMAModel()


def fig3_case(op, R, K1=10.0, K2=50.0, u0=0.0, w0=None, initial=0.0):
    p1 = ascending_passage(op, R, K1, u0, w0)
    p2 = ascending_passage(op, R, K2, u0, w0)
    r = Step(R, 0.1, initial=initial)
    return ProblemPair(Scenario.make(op, r, K=K1, u0=u0, w0=w0, t_end=fig3_horizon(p1, K1)),
                       Scenario.make(op, r, K=K2, u0=u0, w0=w0, t_end=fig3_horizon(p2, K2)))


def fig5_case(hz, K, A0=1.1, A=1.0, periods=FIG5_MAX_PERIODS, partner=None):
    first = fig5_scenario(OP, fig5_signal(A0, A, hz), K, periods)
    if partner is None:
        return first
    hz2, K2 = partner
    return ProblemPair(first, fig5_scenario(OP, fig5_signal(A0, A, hz2), K2, periods))


def test_all_claims_registered_with_the_numerical_section_variant():
    keys = {c.key for c in NS_CLAIMS}
    assert keys == {
        "fig3-exponential-convergence.numerical-section",
        "fig4-error-converges-to-zero.numerical-section",
        "fig5-monotone-in-frequency.numerical-section",
        "fig5-monotone-in-gain.numerical-section",
        "fig5-below-amplitude.numerical-section",
    }
    for k in keys:
        assert k in CLAIMS
        assert "ILLUSTRATIVE" in CLAIMS[k].reading


# ---------------------------------------------------------------------------
# Fig. 3
# ---------------------------------------------------------------------------


def test_ascending_passage_of_the_paper_step_matches_the_closed_form():
    p10 = ascending_passage(OP, 2.0, 10.0)
    p50 = ascending_passage(OP, 2.0, 50.0)
    # Gamma_r = 0 on [0, 1] (e = 2: 1/(2K)), slope 1/2 on [1, 3], flat at 1 on [3, 5] (e = 1: 2/K),
    # last piece [5, 7] with s = 1/2
    t10 = 0.1 + 1 / 20 + math.log(2 / 1.5) / 5 + math.log(1.5 / 1) / 5 + 2 / 10
    assert p10.limit == 7.0 and p10.slope == 0.5 and p10.x_last == 5.0
    assert p10.t_entry == pytest.approx(t10, rel=1e-14)
    assert p10.t_entry == pytest.approx(0.488629436112, abs=1e-11)  # docs/figures.md
    assert p50.t_entry == pytest.approx(0.177725887222, abs=1e-11)
    assert fig3_horizon(p10, 10.0) == pytest.approx(t10 + N_TAU / 5.0)
    # R at the plateau level 1: u2 = 3, approached on [1, 3] (s = 1/2), still exponential
    p = ascending_passage(OP, 1.0, 10.0)
    assert (p.limit, p.slope, p.x_last) == (3.0, 0.5, 1.0)
    # R at the top level 3: u2 = 11 on the last ramp (s = 1/4)
    p = ascending_passage(OP, 3.0, 10.0)
    assert (p.limit, p.slope, p.x_last) == (11.0, 0.25, 7.0)  # element 3 alone on [7, 11]
    assert ascending_passage(OP, 3.5, 10.0) is None  # not attained


def test_fit_log_rate_recovers_an_exponential_and_bounds_its_error():
    t = np.linspace(0.0, 2.0, 201)
    e = 0.7 * np.exp(-3.0 * t)
    rate, bound, n = fit_log_rate(t, e, 1e-14)
    assert n == 201 and rate == pytest.approx(3.0, rel=1e-12) and bound < 1e-9
    # a perturbation of size delta moves the fit by at most the bound
    rng = np.random.default_rng(0)
    delta = 1e-6
    pert = e + delta * rng.uniform(-1, 1, e.size) * (np.abs(e) >= FIT_FACTOR * delta)
    rate2, bound2, _ = fit_log_rate(t, pert, delta)
    assert abs(rate2 - 3.0) <= bound2
    assert fit_log_rate(t[:5], e[:5], 1e-14) is None  # too few samples


def test_fig3_paper_case_holds_with_rates_5_and_25():
    claim = CLAIMS["fig3-exponential-convergence.numerical-section"]
    ev = claim.evaluate(fig3_case(OP, 2.0), "reference")
    assert ev.decided and not ev.violated and ev.lhs == 0.0
    assert ev.details["rates"] == pytest.approx([5.0, 25.0], rel=1e-12)
    assert ev.details["u2"] == 7.0
    for reg in ev.details["regimes"]:
        assert reg["limit_lo"] <= 7.0 <= reg["limit_hi"]
        assert reg["fit"]["rate"] == pytest.approx(reg["K"] * 0.5, rel=1e-9)


def test_fig3_independent_method_agrees():
    claim = CLAIMS["fig3-exponential-convergence.numerical-section"]
    ev = claim.evaluate(fig3_case(OP, 2.0), "independent")
    assert ev.decided and not ev.violated
    assert ev.details["rates"] == pytest.approx([5.0, 25.0], rel=1e-9)


def test_fig3_memo_keeps_the_search_and_the_certification_methods_apart():
    from kpverify.dynamics import CERTIFIED_REFERENCE, REFERENCE

    claim = CLAIMS["fig3-exponential-convergence.numerical-section"]
    case = fig3_case(OP, 2.0)
    search = [r["error_estimate"] for r in claim.evaluate(case, REFERENCE).details["regimes"]]
    certify = [r["error_estimate"] for r in claim.evaluate(case, CERTIFIED_REFERENCE).details["regimes"]]
    assert search != certify  # the budget and the sensitivity estimates: two entries, not one
    assert [r["error_estimate"] for r in claim.evaluate(case, "reference").details["regimes"]] == search


def test_fig3_is_violated_when_the_branch_meets_R_before_gamma_r():
    # element 3 starts on its gamma_l at u0 = 6 (output 0.5): the ascending branch is
    # 1 + 0.5 (v - 5) + 0.5 on [6, 7] and meets R = 2.4 at 6.8, while Gamma_r = 2.4 at u2 = 8.6
    w0 = [1.25, 2.5, 1.875]
    assert OP.output(OP.initial_state(6.0, w0), 6.0) == pytest.approx(2.0)
    claim = CLAIMS["fig3-exponential-convergence.numerical-section"]
    ev = claim.evaluate(fig3_case(OP, 2.4, u0=6.0, w0=w0, initial=2.0), "reference")
    assert ev.decided and ev.violated
    assert "limit vs u2" in ev.details["binding_part"]
    assert ev.lhs == pytest.approx((8.6 - 6.8) / 8.6, rel=1e-9)


def test_fig3_is_undecided_after_a_plateau_crossed_at_tiny_e():
    # R = 1 + 1e-7 just above the plateau Gamma_r = 1 on [3, 5]: the crossing takes 2/(K 1e-7) s and the
    # error estimate (amplified by K L times the flat time) swamps e at t_end
    claim = CLAIMS["fig3-exponential-convergence.numerical-section"]
    with pytest.raises(Undecided):
        claim.evaluate(fig3_case(OP, 1.0 + 1e-7), "reference")
    assert not measure(claim, fig3_case(OP, 1.0 + 1e-7)).decided


# ---------------------------------------------------------------------------
# Fig. 4
# ---------------------------------------------------------------------------


def test_burst_proof_for_the_paper_input_and_outside_the_range():
    p = burst_e_to_zero_proof(OP, SaturatingBurst.paper_fig4())
    assert p["kind"] == "zero" and p["t_b"] == pytest.approx(0.7)
    high = SaturatingBurst(3.5, 0.1, 4.0, 0.2, 0.1, 0.3, 100.0)
    p = burst_e_to_zero_proof(OP, high)
    assert p["kind"] == "nonzero" and p["limit_abs_e"] == pytest.approx(0.5)
    # a burst centred far beyond the search window: no proven monotone tail
    late = SaturatingBurst(2.0, 0.1, 4.0, 0.2, 0.1, 80.0, 100.0)
    assert burst_e_to_zero_proof(OP, late)["kind"] == "undecided"


def test_fig4_claim_on_hand_made_cases():
    claim = CLAIMS["fig4-error-converges-to-zero.numerical-section"]
    holds = claim.evaluate(Scenario.make(OP, SaturatingBurst.paper_fig4(), K=10.0, u0=0.0, t_end=1.0))
    assert holds.decided and holds.lhs == 0.0 and not holds.violated
    bad = claim.evaluate(Scenario.make(OP, SaturatingBurst(3.5, 0.1, 4.0, 0.2, 0.1, 0.3, 100.0), K=10.0, u0=0.0,
                                       t_end=1.0))
    assert bad.violated and bad.lhs == pytest.approx(0.5)
    und = measure(claim, Scenario.make(OP, SaturatingBurst(2.0, 0.1, 4.0, 0.2, 0.1, 80.0, 100.0), K=10.0, u0=0.0,
                                       t_end=1.0))
    assert not und.decided and "monotone tail" in und.reason
    # eventually constant: up to 2.5, back to 2 at t = 1; from above, u decreases to the descending crossing
    r = PiecewiseLinearSignal([0.0, 0.5, 1.0], [0.5, 2.5, 2.0])
    for method in ("reference", "independent"):
        ev = claim.evaluate(Scenario.make(OP, r, K=10.0, u0=0.0, t_end=2.0), method)
        assert ev.decided and ev.lhs == 0.0
        assert ev.details["rate"] == pytest.approx(5.0)
    # above the range: R = 3.5 drifts, e -> 0.5
    ev = claim.evaluate(Scenario.make(OP, Constant(3.5), K=10.0, u0=0.0, t_end=1.0))
    assert ev.violated and ev.lhs == pytest.approx(0.5)


# ---------------------------------------------------------------------------
# Fig. 5
# ---------------------------------------------------------------------------


def test_period_max_abs_e_is_exact_on_a_plateau_orbit_and_bounds_the_dense_maximum():
    # a constant output (w = 1.1: the orbit stays inside the loop) gives e = A sin(...) - exactly A
    r = fig5_signal(1.1, 1.0, 5.0)
    state = np.asarray([1.25, 2.1, 1.375])
    sol = solve(OP, r, K=10.0, u0=4.8816901138148125, w0=state, t_end=r.period)
    M, excess, t_max = period_max_abs_e(sol, r, 10.0, OP.lipschitz, r.period)
    assert M == pytest.approx(1.0, abs=1e-11) and excess < 1e-9 and t_max == pytest.approx(0.1)
    # a generic period: the bound M + excess is above a dense sampling, M below it (up to rounding)
    r = fig5_signal(1.1, 1.0, 1.0)
    sol = solve(OP, r, K=10.0, u0=0.0, t_end=r.period)
    M, excess, _ = period_max_abs_e(sol, r, 10.0, OP.lipschitz, r.period, n0=50)
    tt = np.linspace(0.0, r.period, 20001)
    dense = float(np.max(np.abs(sol.error_at(r, tt))))
    assert dense <= M + excess + 1e-12
    assert M >= dense - 1e-9


def test_candidate_search_uses_the_time_scaling():
    r1 = fig5_signal(1.1, 1.0, 1.0)
    r5 = fig5_signal(1.1, 1.0, 5.0)
    c1 = iterate_poincare(OP, r1, 10.0, (0.0, None), n_max=100, scale_time=True)
    c5 = iterate_poincare(OP, r5, 50.0, (0.0, None), n_max=100, scale_time=True)
    assert c1.established and c5.established
    # same f/K: the same iteration, and its state is periodic for both (f, K) in real time
    assert (c1.periods, c1.order) == (c5.periods, c5.order) and c1.state[0] == c5.state[0]
    assert np.array_equal(c1.state[1], c5.state[1])
    assert verify_periodic(OP, r1, 10.0, c1.state).periodic and verify_periodic(OP, r5, 50.0, c1.state).periodic
    o1 = steady_state(OP, r1, 10.0, 0.0, None, 100)
    o5 = steady_state(OP, r5, 50.0, 0.0, None, 100)
    assert o1.established and o5.established
    assert o1.M == pytest.approx(1.16210027, abs=1e-8)  # docs/figures.md, 1 Hz, K = 10
    assert o5.M == pytest.approx(o1.M, abs=1e-9)


def test_fig5_below_amplitude_hand_made_cases():
    claim = CLAIMS["fig5-below-amplitude.numerical-section"]
    bad = claim.evaluate(fig5_case(1.0, 10.0))
    assert bad.violated and bad.lhs == pytest.approx(1.16210027, abs=1e-8) and bad.rhs == 1.0
    ok = claim.evaluate(fig5_case(0.1, 10.0))
    assert ok.decided and not ok.violated and ok.lhs == pytest.approx(0.50681498, abs=1e-7)
    # 10 Hz, K = 10 needs 60 periods; a 10-period budget leaves it undecided
    und = measure(claim, fig5_case(10.0, 10.0, periods=10))
    assert not und.decided and "period budget" in und.reason


def test_fig5_monotone_claims_hand_made_cases():
    freq = CLAIMS["fig5-monotone-in-frequency.numerical-section"]
    gain = CLAIMS["fig5-monotone-in-gain.numerical-section"]
    # 1 Hz -> 5 Hz at K = 10: 1.16210 > 1.00000 (f/K = 0.1 -> 0.5)
    ev = freq.evaluate(fig5_case(1.0, 10.0, partner=(5.0, 10.0)))
    assert ev.violated and ev.lhs == pytest.approx(0.16210027, abs=1e-8)
    # 0.1 Hz -> 1 Hz at K = 10: 0.50681 < 1.16210
    ev = freq.evaluate(fig5_case(0.1, 10.0, partner=(1.0, 10.0)))
    assert ev.decided and not ev.violated
    # 5 Hz, K = 10 -> 50: the same two orbits (time scaling), max|e| grows with K
    ev = gain.evaluate(fig5_case(5.0, 10.0, partner=(5.0, 50.0)))
    assert ev.violated and ev.lhs == pytest.approx(0.16210027, abs=1e-8)
    # 1 Hz, K = 10 -> 50 (the paper's pair): 1.16210 > 0.71668, holds
    ev = gain.evaluate(fig5_case(1.0, 10.0, partner=(1.0, 50.0)))
    assert ev.decided and not ev.violated
    assert ev.details["M2"] == pytest.approx(0.71668174, abs=1e-7)


# ---------------------------------------------------------------------------
# pairs of problems (kpverify.cases.ProblemPair)
# ---------------------------------------------------------------------------


def test_problem_pair_round_trips_and_builds_its_first_problem():
    pair = fig5_case(1.0, 10.0, partner=(5.0, 10.0))
    d = case_to_dict(pair)
    assert d["type"] == "pair" and set(d) == {"type", "first", "partner"}
    back = case_from_dict(json.loads(json.dumps(d)))
    assert isinstance(back, ProblemPair) and case_to_dict(back) == d
    op, r = back.build()
    assert op.to_dict() == OP.to_dict() and r.omega == fig5_signal(1.1, 1.0, 1.0).omega


@pytest.mark.parametrize("edit, field, error", [
    (lambda d: d["partner"].update(K=-1.0), "case.partner.K", ParameterError),
    (lambda d: d["first"]["initial"].update(w0=[1.0, 2.0]), "case.first.initial.w0", ParameterTypeError),
    (lambda d: d["partner"]["operator"].update(widths=[0.5, -1.0, 1.5]), "case.partner.operator.widths",
     ParameterError),
    (lambda d: d["partner"].pop("t_end"), "case.partner.t_end", ParameterError),
    (lambda d: d.pop("partner"), "case.partner", ParameterError),
    (lambda d: d.update(first=3), "case.first", ParameterTypeError),
])
def test_problem_pair_errors_name_the_field(edit, field, error):
    d = case_to_dict(fig5_case(1.0, 10.0, partner=(5.0, 10.0)))
    edit(d)
    with pytest.raises(error) as info:
        case_from_dict(d)
    assert info.value.parameter == field


def test_a_pair_case_validates_against_the_counterexample_schema():
    from test_audit import errors, load_schema

    case_schema = load_schema("counterexample.schema.json")["properties"]["case"]
    case = case_to_dict(fig5_case(5.0, 10.0, partner=(5.0, 50.0)))
    assert errors(case, case_schema) == []
    case["partner"]["K"] = "ten"
    assert errors(case, case_schema) != []


def test_counterexample_files_written_before_problem_pair_still_read():
    # Fig. 5: the partner's signal and K in the note; Fig. 3: K2 and t_end2
    first = fig5_scenario(OP, fig5_signal(1.1, 1.0, 5.0), 10.0)
    legacy = Scenario.from_dict({**first.to_dict(), "note": json.dumps(
        {"n_max": 100, "partner": {"signal": fig5_signal(1.1, 1.0, 5.0).to_dict(), "K": 50.0}})})
    pair = pair_of(legacy)
    assert pair.partner.K == 50.0 and pair.partner.t_end == pytest.approx(20.0)
    assert case_to_dict(pair.partner) == case_to_dict(fig5_scenario(OP, fig5_signal(1.1, 1.0, 5.0), 50.0))
    sc = fig3_case(OP, 2.0).first
    old = Scenario.from_dict({**sc.to_dict(), "note": json.dumps({"K2": 50.0, "t_end2": 0.3})})
    assert (pair_of(old).partner.K, pair_of(old).partner.t_end) == (50.0, 0.3)
    with pytest.raises(Undecided):
        pair_of(sc)  # a single problem is no pair


def test_replay_views_and_reports_show_a_pair():
    from kpverify.replay import case_view
    from kpverify.report import case_lines, counterexample_words

    pair = fig3_case(OP, 2.0)
    view = case_view(pair)
    assert [tr.label for tr in view.traces] == ["u"] and any("pair" in n for n in view.notes)
    assert view.traces[0].t[-1] == pytest.approx(pair.first.t_end)
    d = case_to_dict(pair)
    lines = case_lines(d)
    assert lines[0] == "- first problem:" and "- partner problem:" in lines and "  - gain: K = 50" in lines
    words = counterexample_words({"case": d, "evaluation": {"lhs": 1.0, "rhs": 0.0}})
    assert "K = 10 and at r the" in words and "K = 50" in words

