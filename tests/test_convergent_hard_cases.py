"""Hard cases behind the repaired convergent-input claims (arXiv:2603.03891, "Theorem 3.5").

The strategies really produce what they are for -- flats of the curves exactly at level R_inf, solutions
whose late range keeps a positive width (interval omega-limits), drift along a flat -- and the repaired
claims decide them (docs/claims/convergent_input.md, "Hard cases").
"""

from __future__ import annotations

import dataclasses
from collections import Counter

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from kpverify import GeneralizedPlay, PiecewiseLinear
from kpverify.claims.base import measure
from kpverify.claims.convergent_input import CLAIMS
from kpverify.claims.convergent_input import trains as trains_module
from kpverify.claims.convergent_input.strategies import flat_at, flat_plays, train_cases
from kpverify.claims.limit_measures import level_inside
from kpverify.coverage import CoverageCounter
from kpverify.dynamics import equilibrium_interval, solve_case
from kpverify.engine import run_claim
from kpverify.scenario import Scenario
from kpverify.signals import SineTrain

BY_KEY = {c.key: c for c in CLAIMS}
REPAIRED = BY_KEY["convergent-input-limit.repaired"]
NUMERICAL_REPAIRED = BY_KEY["convergent-input-limit-numerical.repaired"]
def FAST(n):
    """Derandomized settings (a fixed draw: the counts below are reproducible)."""
    return settings(max_examples=n, deadline=None, database=None, suppress_health_check=list(HealthCheck),
                    derandomize=True)

FLAT_PLAY = GeneralizedPlay(PiecewiseLinear([-2.0, 0.0, 3.0, 5.0], [0.0, 1.0, 1.0, 2.0]),
                            PiecewiseLinear([-1.0, 1.0, 4.0, 6.0], [0.0, 0.5, 0.5, 1.5]))


def sweep_case(u0=1.5, w0=1.0, K=2.0, pieces=24, r=None):
    r = r or SineTrain(1.0, 0.3, 0.3, 0.5, 0.5, 1)
    return Scenario.make(FLAT_PLAY, r, K=K, u0=u0, w0=w0, t_end=r.piece_start(pieces))


@FAST(60)
@given(st.floats(0.2, 2.5), st.data())
def test_flat_plays_put_a_flat_exactly_at_the_level(c, data):
    op = data.draw(flat_plays(c))
    flats = flat_at(op, c)
    assert flats, "no flat at the level"
    for name, lo, hi in flats:
        curve = op.left if name == "gamma_l" else op.right
        assert hi > lo
        for x in np.linspace(lo, hi, 9)[1:-1]:  # the ends come from level_set, to an ulp
            assert float(curve(x)) == c  # exactly, not approximately
    assert level_inside(op, c)  # the repaired claims' hypothesis holds: the flat is a hard case for them


def test_flat_plays_cover_each_curve():
    seen = Counter()

    @FAST(60)
    @given(st.floats(0.2, 2.5), st.data())
    def draw(c, data):
        seen[tuple(sorted(n for n, *_ in flat_at(data.draw(flat_plays(c)), c)))] += 1

    draw()
    assert seen[("gamma_l",)] and seen[("gamma_r",)] and seen[("gamma_l", "gamma_r")], seen


def late_range(case, T0):
    sol = solve_case(case)
    t = np.linspace(T0, case.t_end, 4001)
    u, _ = sol.at(t)
    return float(u.min()), float(u.max())


def test_train_cases_produce_interval_omega_limits_and_drift_along_flats():
    """Over a fixed draw of train cases: decided interval omega-limits with a late range of positive width
    (checked on the solution itself), some along a flat at R_inf, and the flat-sweep kind puts R_inf on a flat."""
    found = Counter()
    widths = []

    @FAST(40)
    @given(train_cases())
    def run(case):
        op, r = case.build()
        found["cases"] += 1
        if not level_inside(op, r.limit):
            return
        ev = measure(REPAIRED, case)
        if not ev.decided:
            found["undecided"] += 1
            return
        found["decided"] += 1
        d = ev.details
        assert ev.lhs == 0.0, d
        if d["interval"]:
            found["interval"] += 1
            lo, hi = late_range(case, d["T0"])
            widths.append(hi - lo)
            assert hi - lo > 1e-3 * max(1.0, abs(lo), abs(hi))  # the solution's late range has positive width
            assert hi - lo == pytest.approx(d["late_range"][1] - d["late_range"][0], rel=1e-3)
        if d["flats"]:
            found["flat"] += 1
            for f in d["flats"]:
                curve = op.left if f["curve"] == "gamma_l" else op.right
                assert float(curve(0.5 * (f["lo"] + f["hi"]))) == r.limit  # the flat is at level R_inf exactly
                assert min(f["hi"], d["late_range"][1]) - max(f["lo"], d["late_range"][0]) > 0

    run()
    assert found["decided"] >= 0.5 * (found["decided"] + found["undecided"]), found
    assert found["interval"] >= 8 and found["flat"] >= 5, found
    assert min(widths) > 0


def test_sweep_along_a_flat_of_gamma_l_is_decided_as_an_interval():
    case = sweep_case()
    ev = REPAIRED.evaluate(case)
    d = ev.details
    assert ev.decided and ev.lhs == 0.0
    assert d["interval"] and [f["curve"] for f in d["flats"]] == ["gamma_l"]
    assert (d["u_L"], d["u_R"]) == (0.0, 5.0)  # E(1) = {gamma_r <= 1 <= gamma_l}
    lo, hi = d["late_range"]
    # w stays 1 on the flat, u = u* + K int (r - 1): the swing is 2 K a / omega = 4
    assert hi - lo == pytest.approx(4.0, rel=1e-6)
    assert 0.0 <= lo and hi <= 5.0
    assert d["band_enclosure"][0] <= lo and hi <= d["band_enclosure"][1]
    # the as-stated and proof-interval claims need points of omega(u): undecided
    for key in ("convergent-input-limit.as-stated", "convergent-input-proof-interval.as-stated"):
        assert not measure(BY_KEY[key], case).decided


def test_shrinking_sweep_is_not_counted_as_an_interval():
    case = sweep_case(r=SineTrain(1.0, 0.3, 0.3, 0.5, 0.0, 1))  # constant frequency: the swing -> 0
    ev = REPAIRED.evaluate(case)
    assert ev.decided and ev.lhs == 0.0 and not ev.details["interval"]


def test_undecided_when_the_band_is_not_reached():
    # far below the flat with a small gain: H(u)(T0) is still below R_inf - eps
    case = sweep_case(u0=-5.0, w0=0.0, K=0.002, pieces=10)
    ev = measure(REPAIRED, case)
    assert not ev.decided and "band" in ev.reason


def test_a_solution_leaving_the_band_enclosure_is_a_violation(monkeypatch):
    """The check can fail: a (wrong) solution whose late u leaves O(eps) is measured as a violation."""
    real = trains_module.solve_case

    def shifted(case, which=0, method="reference"):
        sol = real(case, which, method)
        u = np.where(sol.t > 0.75 * case.t_end, sol.u + 3.0, sol.u)
        return dataclasses.replace(sol, u=u)

    monkeypatch.setattr(trains_module, "solve_case", shifted)
    ev = REPAIRED.evaluate(sweep_case())
    assert ev.decided and ev.lhs > 1.0


def test_numerical_models_decide_train_cases():
    found = Counter()

    @FAST(25)
    @given(train_cases(numerical=True))
    def run(case):
        op, r = case.build()
        if not level_inside(op, r.limit):
            return
        ev = measure(NUMERICAL_REPAIRED, case)
        found["decided" if ev.decided else "undecided"] += 1
        if ev.decided:
            assert ev.lhs == 0.0, ev.details
            found["interval"] += bool(ev.details["interval"])

    run()
    assert found["decided"] >= 5 and found["interval"] >= 1, found


def test_coverage_counts_reach_the_claim_result():
    res = run_claim(REPAIRED, max_examples=60, seed=1, work_budget=600_000, prove=False)
    assert res.verdict == "holds", res.reason
    cov = res.coverage
    assert cov.get("decided:omega-interval", 0) >= 3, cov
    assert sum(v for k, v in cov.items() if k.startswith("decided:drift-along-flat-")) >= 1, cov
    assert cov.get("decided:omega-interval", 0) <= res.decided


def test_equilibrium_interval_of_the_example():
    assert equilibrium_interval(FLAT_PLAY, 1.0) == (0.0, 5.0)
    with CoverageCounter() as cov:
        REPAIRED.evaluate(sweep_case())
    assert cov.counts["decided:omega-interval"] == 1 and cov.counts["decided:drift-along-flat-gamma_l"] == 1


def test_a_train_case_round_trips_through_counterexample_json():
    import json

    from kpverify.cases import case_from_dict, case_to_dict

    case = sweep_case()
    back = case_from_dict(json.loads(json.dumps(case_to_dict(case))))
    assert back == case and back.build()[1] == case.build()[1]
    assert REPAIRED.evaluate(back).details == REPAIRED.evaluate(case).details


def test_a_sine_train_sweeps_a_flat_of_gamma_l_below_u1_forever():
    """The convergent-input theorem's proof step omega(u) in [u1, u2] fails for a train too (README, docs/dynamics.md):
    gamma_l flat at R_inf = 1 on [-5, 5], w0 = 1, so w stays 1 and u = u0 + K int (r - 1); with decay = chirp
    every half period moves u by 2 K a / omega = 4, so u sweeps [-4, 0] forever, 5 below u1 = 5 (the checker cannot
    prove omega(u) for trains yet: the solver's late range against this closed form)."""
    from kpverify.dynamics import equilibrium_interval, u1_u2
    from kpverify.signals import SineTrain
    from kpverify.solvers import solve

    op = GeneralizedPlay(PiecewiseLinear([-6, -5, 5, 6], [0, 1, 1, 2]), PiecewiseLinear([-6, 8, 9], [0, 1, 2]))
    r = SineTrain(1.0, 0.5, 1.0, 0.5, 0.5, 1)
    assert u1_u2(op, 1.0) == (5.0, 8.0) and tuple(equilibrium_interval(op, 1.0)) == (-5.0, 8.0)
    sol = solve(op, r, K=4.0, u0=-4.0, w0=1.0, t_end=r.piece_start(200))
    assert float(np.max(np.abs(sol.w - 1.0))) <= 1e-12 and sol.error_estimate < 1e-4
    late = sol.t >= r.piece_start(100)
    lo, hi = float(sol.u[late].min()), float(sol.u[late].max())
    assert abs(lo + 4.0) <= 1e-9 and abs(hi) <= 1e-9
