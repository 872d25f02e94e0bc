"""The operator claims' cases satisfy their stated hypotheses; the package's strategies draw what they say.

kpverify/claims/lipschitz_estimate/: every claim's ``cases()`` against its ``violated_hypotheses``,
hand-made cases that break one hypothesis each (so the check cannot pass vacuously), and the
plays, input pairs, windows and states of ``strategies``.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from kpverify.cases import OperatorCase
from kpverify.claims import lipschitz_estimate as LE
from kpverify.claims.lipschitz_estimate import strategies as LS
from kpverify.claims.lipschitz_estimate.hypotheses import admissible
from kpverify.curves import PiecewiseLinear
from kpverify.errors import ParameterError
from kpverify.operators import GeneralizedPlay, MSMAModel, Play, PrandtlIshlinskii

SETTINGS = settings(max_examples=30, deadline=None, database=None, derandomize=True,
                    suppress_health_check=list(HealthCheck))
BY_KEY = {c.key: c for c in LE.CLAIMS}


def case(op, t, u1, u2, w01, w02, window=(0, -1)):
    t, u1, u2 = (np.asarray(a, float) for a in (t, u1, u2))
    if window[1] < 0:
        window = (window[0], t.size - 1)
    return OperatorCase(op.to_dict(), t, u1, u2, w01, w02, window, _built=op)


def test_a_good_hand_made_case_violates_nothing():
    c = case(Play(0.5), [0.0, 1.0, 2.0], [0.0, 1.0, 0.5], [0.0, 1.2, 0.4], -0.5, -0.5)
    for claim in LE.CLAIMS:
        expected = ["one of the numerical section's models (MSMA-like, PI, KP)"] if claim.variant != "as-stated" else []
        assert claim.violated_hypotheses(c) == expected, claim.key


def test_violations_are_reported():
    qw, initial, lip = (BY_KEY[k] for k in ("lipschitz-estimate.as-stated", "lipschitz-estimate-initial-data.as-stated",
                                             "operator-lipschitz.as-stated"))
    op = Play(0.5)
    # a state outside [gamma_r(u0), gamma_l(u0)] = [-0.5, 0.5]: a hypothesis of (qw), not of the initial-data reading
    c = case(op, [0.0, 1.0], [0.0, 1.0], [0.0, 1.0], 2.0, 0.0)
    assert qw.violated_hypotheses(c) == ["w01 admissible at u1(0)"]
    assert initial.violated_hypotheses(c) == []
    assert lip.violated_hypotheses(c) == ["one initial state w0 for both inputs", "w0 admissible at u1(0)"]
    # the grid and the window
    c = case(op, [0.0, 1.0, 1.0], [0.0, 1.0, 2.0], [0.0, 1.0, 2.0], 0.0, 0.0, window=(2, 1))
    assert qw.violated_hypotheses(c) == ["a strictly increasing time grid", "a window t1 <= t2 inside [0, T]"]
    n = LS.MAX_SAMPLES + 2
    c = case(op, np.arange(n), np.zeros(n), np.zeros(n), 0.0, 0.0)
    assert qw.violated_hypotheses(c) == [f"at most {LS.MAX_SAMPLES + 1} samples"]
    # a curve steeper than any the statement's search covers
    steep = PiecewiseLinear([0.0, 1e-9], [0.0, 1.0])
    op = GeneralizedPlay(steep, steep)
    c = case(op, [0.0, 1.0], [0.0, 1.0], [0.0, 1.0], 0.0, 0.0)
    assert len(qw.violated_hypotheses(c)) == 1 and "steeper" in qw.violated_hypotheses(c)[0]
    # the numerical section's claims need its models and (lipschitz) one state vector
    num = BY_KEY["operator-lipschitz.numerical-section"]
    pi = PrandtlIshlinskii([0.2, 0.5], [1.0, 0.5])
    c = case(pi, [0.0, 1.0], [0.0, 1.0], [0.0, 2.0], np.array([-0.2, -0.5]), np.array([-0.2, 0.0]))
    assert num.violated_hypotheses(c) == ["one initial state w0 for both inputs"]


def test_a_non_generalized_play_violates_everything_at_once():
    from kpverify.operators import Stop

    c = OperatorCase(Stop(0.5).to_dict(), np.array([0.0, 1.0]), np.zeros(2), np.zeros(2), 0.0, 0.0, (0, 1))
    assert BY_KEY["lipschitz-estimate.as-stated"].violated_hypotheses(c) == [
        "H a generalized play or a parallel connection of generalized plays"]


# --- the strategies ---------------------------------------------------------


@SETTINGS
@given(LS.steep_plays())
def test_steep_plays_ordered_and_no_steeper_than_stated(op):
    L = max(op.left.lipschitz, op.right.lipschitz)
    assert L <= LS.MAX_SLOPE * (1 + 1e-6)
    x = np.union1d(op.left.x, op.right.x)
    assert np.all(op.right(x) <= op.left(x))


@SETTINGS
@given(LS.S.floats_in(*LS.SQRT_SCALE), LS.S.floats_in(-2.0, 2.0))
def test_sqrt_proxy_slope_at_the_cusp(scale, c):
    f = LS.sqrt_proxy(scale, c, 0.0)
    # (the knots c +- 1e-8 are rounded: the slope next to the cusp is exact to ~1e-7 relative)
    assert f.lipschitz == pytest.approx(scale / np.sqrt(10.0 ** LS.SQRT_X_MIN_EXP), rel=1e-6)
    assert f.lipschitz <= LS.SQRT_MAX_SLOPE * (1 + 1e-6)
    assert f(c) == 0.0 and f(c + 1.0) == pytest.approx(scale)


@SETTINGS
@given(LS.tanh_plays())
def test_tanh_plays_ordered_and_serialise_as_plain_plays(op):
    assert op.right.center >= op.left.center
    assert 0.2 - 1e-12 <= op.left.upper - op.left.lower <= 4.0 + 1e-12
    back = GeneralizedPlay.from_dict(op.to_dict())
    x = np.linspace(-6.0, 6.0, 41)
    assert np.allclose(back.left(x), [op.left(float(v)) for v in x], rtol=0, atol=1e-15)


def test_tanh_play_rejects_a_negative_shift():
    with pytest.raises(ParameterError, match="^a"):
        LS.TanhPlay(0.0, 1.0, 0.0, -0.1, 1.0)


@SETTINGS
@given(st.data(), st.integers(2, 8), st.booleans())
def test_input_pairs_on_an_increasing_grid(data, n_max, allow_equal):
    op = Play(0.3)
    t, u1, u2 = data.draw(LS.input_pair(op, -1.0, 1.0, n_max=n_max, allow_equal=allow_equal))
    assert t[0] == 0.0 and 2 <= t.size <= n_max and t.shape == u1.shape == u2.shape
    dt = np.diff(t)
    assert np.all(dt > 0) and np.all(dt <= LS.DT[1] * (1 + 1e-12))


@SETTINGS
@given(st.data())
def test_window_inserts_t1_strictly_inside_an_interval(data):
    t, u1, u2 = np.array([0.0, 1.0, 3.0]), np.array([0.0, 2.0, 1.0]), np.array([0.0, 1.0, 1.0])
    t2, v1, v2, (i1, i2) = data.draw(LS.window(t, u1, u2))
    assert 0 <= i1 <= i2 < t2.size and np.all(np.diff(t2) > 0)
    if t2.size > t.size:  # an inserted t1: the inputs are unchanged (linear interpolation)
        assert i1 not in (0, t2.size - 1)
        assert np.allclose(np.interp(t2, t, u1), v1) and np.allclose(np.interp(t2, t, u2), v2)


@pytest.mark.parametrize("states", ["admissible", "equal", "any"])
def test_operator_case_states(states):
    ops = st.one_of(LS.S.generalized_plays(), st.just(MSMAModel()))

    @SETTINGS
    @given(LS.operator_cases(ops, states=states))
    def check(c):
        op = c.build()
        if states == "equal":
            assert np.array_equal(np.asarray(c.w01), np.asarray(c.w02)) and admissible(op, c.u1[0], c.w01)
        elif states == "admissible":
            assert admissible(op, c.u1[0], c.w01) and admissible(op, c.u2[0], c.w02)
        else:  # within STATE_OFFSET of the admissible interval (element-wise)
            for u0, w in ((c.u1[0], c.w01), (c.u2[0], c.w02)):
                p = np.asarray(op.initial_state(float(u0), w), float)
                assert np.all(np.abs(np.asarray(w, float) - p) <= LS.STATE_OFFSET)

    check()
