"""Readings and strongest counterexamples (kpverify.claims.readings, docs/readings.md)."""

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from kpverify.claims import CLAIMS, READINGS
from kpverify.claims.base import Evaluation, Undecided
from kpverify.claims.readings import (DEGENERACIES, Reading, Strongest, TheoremReadings, conclusion, degeneracies,
                                      reading_rows, reading_tables)
from kpverify.curves import PiecewiseLinear
from kpverify.operators import GeneralizedPlay
from kpverify.scenario import Scenario
from kpverify.signals import Constant, Sine

SETTINGS = settings(max_examples=25, deadline=None, database=None, derandomize=True,
                    suppress_health_check=list(HealthCheck))
STRONG = sorted(k for k, c in CLAIMS.items() if isinstance(c, Strongest))
TARGETED = [k for k in STRONG if CLAIMS[k].strategy is not None]


def _case(left, right, r, u0=0.0, w0=0.0):
    op = GeneralizedPlay(PiecewiseLinear(*left, extrapolation="linear"), PiecewiseLinear(*right, extrapolation="linear"))
    return Scenario.make(op, r, K=10.0, u0=u0, w0=w0, t_end=2.0)


def test_degeneracies_are_recognised():
    zero = ([0.0, 1.0], [0.0, 0.0])
    assert degeneracies(_case(zero, zero, Constant(1.0)), DEGENERACIES) == [
        "constant-H", "no-memory", "constant-input", "no-u1-u2"]
    band = _case(([0.0, 1.0], [0.5, 1.5]), ([0.0, 1.0], [-0.5, 0.5]), Sine(0.2, 0.1, 3.0, 0.0), w0=0.2)
    assert degeneracies(band, ["constant-H", "no-memory", "constant-input"]) == []
    assert degeneracies(band, ["no-u1-u2"]) == ["no-u1-u2"]  # a periodic input has no limit level
    held = _case(([0.0, 1.0], [0.5, 1.5]), ([0.0, 1.0], [-0.5, 0.5]), Constant(0.2), w0=0.2)
    assert degeneracies(held, DEGENERACIES) == ["constant-input"]
    # equal curves given on different knot grids are still one curve
    same = _case(([0.0, 2.0], [0.0, 2.0]), ([0.0, 1.0, 2.0], [0.0, 1.0, 2.0]), Sine(0.5, 0.1, 1.0, 0.0), w0=0.0)
    assert "no-memory" in degeneracies(same, ["no-memory"])
    # u1 = u2 (curves meet at the level) is degenerate for the limit theorems
    touch = _case(([0.0, 1.0], [0.0, 1.0]), ([0.0, 1.0, 2.0], [0.0, 1.0, 1.5]), Constant(1.0), u0=1.0, w0=1.0)
    assert "no-u1-u2" in degeneracies(touch, ["no-u1-u2"])


def test_strongest_refuses_degenerate_cases_and_records_what_it_avoids():
    claim = CLAIMS["boundedness.strongest"]
    zero = ([0.0, 1.0], [0.0, 0.0])
    with pytest.raises(Undecided, match="degenerate"):
        claim.evaluate(Scenario.make(GeneralizedPlay(PiecewiseLinear(*zero), PiecewiseLinear(*zero)),
                                     Constant(1.0), K=10.0, u0=0.0, w0=0.0, t_end=20.0))
    # curves in [1, 2] with memory above a sine in (0, 0.5): u drifts to -infinity under every reading of H
    op = GeneralizedPlay(PiecewiseLinear([0.0, 1.0], [1.5, 2.0]), PiecewiseLinear([0.0, 1.0], [1.0, 1.5]))
    case = Scenario.make(op, Sine(0.25, 0.2, 2.0, 0.0), K=2.0, u0=0.0, w0=1.2, t_end=20.0)
    ev = claim.evaluate(case)
    assert ev.violated and ev.details["avoids"] == ["constant-H", "no-memory", "constant-input"]
    assert set(ev.details["readings_violated"]) == {"H: any bound", "H: sup of the curves", "H: sup along the solution"}


def test_reading_check_makes_a_case_undecided_when_one_reading_excuses_it():
    claim = CLAIMS["constant-input-limit.reading-interval"]
    # the rest point u0 = 0.5 with w0 = R inside the band lies in [u1, u2]: a violation of the set reading only
    op = GeneralizedPlay(PiecewiseLinear([0.0, 1.0], [0.5, 1.5], extrapolation="linear"),
                         PiecewiseLinear([0.0, 1.0], [-0.5, 0.5], extrapolation="linear"))
    case = Scenario.make(op, Constant(0.4), K=10.0, u0=0.5, w0=0.4, t_end=2.0)
    assert CLAIMS["constant-input-limit.strongest"].evaluate(case).violated
    ev = claim.evaluate(case)  # decided, and no violation under every reading at once
    assert ev.decided and not ev.violated and ev.details["excused_by"] == "limit in the interval [u1, u2]"


@pytest.mark.parametrize("key", TARGETED)
@SETTINGS
@given(data=st.data())
def test_targeted_strategies_satisfy_the_stated_hypotheses_and_avoid_the_degeneracies(key, data):
    claim = CLAIMS[key]
    case = data.draw(claim.strategy)
    assert claim.violated_hypotheses(case) == []
    if claim.id in ("boundedness", "periodic-existence", "periodic-all-solutions"):
        # curves above the input with a positive gap: never degenerate but for a constant input draw
        assert not set(degeneracies(case, claim.avoid)) - {"constant-input"}


def test_every_strongest_variant_wraps_its_statement_and_is_in_a_readings_table():
    for key in STRONG:
        c = CLAIMS[key]
        assert c.statement == c.base.statement and c.id == c.base.id
        assert any(th.strongest == key or any(r.decided_by == key for r in th.readings) for th in READINGS.values()), key


def _entry(key, verdict, cx=None, cases=10):
    cid, variant = key.split(".", 1)
    return {"key": key, "id": cid, "variant": variant, "verdict": verdict, "counterexample": cx, "cases": cases}


def test_a_table_whose_readings_disagree():
    th = TheoremReadings("t", [
        Reading("H", "a", "...", decided_by="t.as-stated", strongest=False),
        Reading("H", "b", "..."),
        Reading("H", "c", "...", strongest=False, argument=("holds (proof)", "because")),
        Reading("x", "d", "...", strongest=False, decided_by="t.reading-d"),
    ], strongest="t.strongest")
    entries = {e["key"]: e for e in [_entry("t.as-stated", "refuted", "a.json"), _entry("t.strongest", "refuted", "s.json"),
                                      _entry("t.reading-d", "holds")]}
    rows = reading_rows(th, entries)
    assert [(r["reading"], r["verdict"], r["counterexample"]) for r in rows] == [
        ("a", "refuted", "a.json"), ("b", "refuted", "s.json"), ("c", "holds (proof)", None), ("d", "holds", None)]
    assert conclusion(rows) == "false under a, b; true under c, d"
    entries["t.strongest"] = _entry("t.strongest", "holds", cases=300)
    rows = reading_rows(th, entries)
    assert rows[1]["verdict"] == "not refuted" and "300 cases" in rows[1]["basis"]
    assert conclusion(rows) == "false under a; true under c, d; undecided under b"
    assert conclusion([dict(r, verdict="refuted") for r in rows]) == "false under every reading"


def test_tables_cover_every_statement_of_an_audit():
    entries = [_entry("boundedness.as-stated", "refuted", "b.json"), _entry("boundedness.strongest", "refuted", "s.json"),
               _entry("error-bound.as-stated", "holds")]
    tables = reading_tables(READINGS, entries)
    assert list(tables) == ["boundedness", "error-bound"]
    assert tables["boundedness"]["conclusion"] == "false under every reading"
    assert tables["error-bound"]["readings"][0]["decided_by"] == "error-bound.as-stated"


def test_an_argument_that_rests_on_a_claim_falls_when_the_claim_does():
    th = READINGS["error-bound"]
    rows = reading_rows(th, {"error-bound.as-stated": _entry("error-bound.as-stated", "holds")})
    assert [r["verdict"] for r in rows] == ["holds", "holds", "holds (follows)"]
    rows = reading_rows(th, {"error-bound.as-stated": _entry("error-bound.as-stated", "refuted", "e.json")})
    assert [r["verdict"] for r in rows] == ["refuted", "refuted", "not decided"]


def test_strongest_variants_travel_to_workers_by_their_key():
    import pickle

    for key in STRONG:
        assert pickle.loads(pickle.dumps(CLAIMS[key])) is CLAIMS[key]


def test_strongest_counterexamples_are_searched_only_among_cases_the_checker_can_prove():
    from kpverify.claims.readings import not_provable
    from kpverify.curves import TanhCurve
    from kpverify.signals import SineTrain, Sum

    pl = _case(([0.0, 1.0], [0.5, 1.5]), ([0.0, 1.0], [-0.5, 0.5]), Sum([Sine(0.2, 0.1, 3.0, 0.0), Constant(0.1)]))
    assert not_provable(pl) is None
    train = Scenario.make(pl.build()[0], SineTrain(1.0, 0.3, 0.3, 0.5, 0.5), K=2.0, u0=0.0, w0=0.2, t_end=5.0)
    assert "sine_train" in not_provable(train)
    smooth = GeneralizedPlay(TanhCurve(0.0, 1.0, -0.5, 1.0), TanhCurve(0.0, 1.0, 0.5, 1.0))
    case = Scenario.make(smooth, Constant(0.5), K=1.0, u0=0.0, w0=0.5, t_end=2.0)
    assert "not piecewise linear" in not_provable(case)
    with pytest.raises(Undecided, match="provable"):
        CLAIMS["constant-input-limit.reading-interval"].evaluate(case)
