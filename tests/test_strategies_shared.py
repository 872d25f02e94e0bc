"""The shared strategies (kpverify/strategies.py) draw what their docstrings promise.

Every public strategy: ranges, monotonicity, the order gamma_r <= gamma_l (touching, separated or
equal as asked), admissible states that really are admissible, signals with the values, periods
and limits they are drawn for; and the argument checks name the parameter.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, find, given, settings
from hypothesis import strategies as st

from kpverify import strategies as S
from kpverify.curves import PiecewiseLinear, TanhCurve
from kpverify.errors import ParameterError
from kpverify.operators import GeneralizedPlay, KPOperator, MSMAModel, Play, PrandtlIshlinskii
from kpverify.signals import Constant, PiecewiseLinearSignal, SaturatingBurst, Sine, Step

SETTINGS = settings(max_examples=30, deadline=None, database=None, derandomize=True,
                    suppress_health_check=list(HealthCheck))
FIND = settings(max_examples=2000, database=None, suppress_health_check=list(HealthCheck))


def drawable(strategy, condition) -> bool:
    """Whether the strategy can draw a value meeting the condition (within FIND's examples)."""
    find(strategy, condition, settings=FIND)
    return True


def first(strategy):
    """Some value the strategy draws (raising what drawing raises)."""
    return find(strategy, lambda _: True, settings=FIND)


def gaps_at_knots(pair) -> np.ndarray:
    left, right = pair
    assert np.array_equal(left.x, right.x), "a common knot grid"
    return left.y - right.y


def admissible(op, u0, w) -> bool:
    """w in [gamma_r(u0), gamma_l(u0)] (element-wise for vector memory)."""
    if op.scalar_memory:
        lo, hi = op.admissible_interval(u0)
        return lo <= w <= hi
    return all(lo <= wi <= hi for wi, (lo, hi) in zip(w, (e.admissible_interval(u0) for e in op.elements)))


# --- numbers ----------------------------------------------------------------


@SETTINGS
@given(st.data(), S.floats_in(-1e3, 1e3), S.floats_in(0.0, 1e3))
def test_floats_in_stays_in_range_and_is_normal(data, lo, width):
    hi = lo + width
    x = data.draw(S.floats_in(lo, hi))
    assert lo <= x <= hi and math.isfinite(x)
    assert x == 0.0 or abs(x) >= np.finfo(float).tiny  # no subnormals


def test_floats_in_reaches_both_edges_and_rejects_bad_ranges():
    assert drawable(S.floats_in(-1.0, 2.0), lambda x: x == -1.0)
    assert drawable(S.floats_in(-1.0, 2.0), lambda x: x == 2.0)
    with pytest.raises(ParameterError, match="^hi"):
        S.floats_in(1.0, 0.0)
    with pytest.raises(ParameterError, match="^lo"):
        S.floats_in(-math.inf, 0.0)


@SETTINGS
@given(S.gains(0.1, 100.0))
def test_gains_positive_in_range(k):
    assert 0.1 <= k <= 100.0


def test_gains_draw_the_papers_gains_and_span_decades():
    assert drawable(S.gains(), lambda k: k == 10.0)
    assert drawable(S.gains(), lambda k: k == 50.0)
    assert drawable(S.gains(), lambda k: k < 0.1) and drawable(S.gains(), lambda k: k > 100.0)
    assert drawable(S.gains(1.0, 5.0), lambda k: 1.0 <= k <= 5.0)  # no paper gain in range: still draws
    with pytest.raises(ParameterError, match="^lo"):
        S.gains(0.0, 1.0)


@SETTINGS
@given(S.slopes())
def test_slopes_flat_to_steep(s):
    assert 0.0 <= s <= 30.0


def test_slopes_reach_every_kind():
    assert drawable(S.slopes(), lambda s: s == 0.0)
    assert drawable(S.slopes(), lambda s: 0 < s < 0.3)
    assert drawable(S.slopes(), lambda s: s > 3.0)


# --- curves and plays -------------------------------------------------------


@SETTINGS
@given(S.pl_curves(y0_lo=-1.0, y0_hi=1.0, x_lo=-2.0, x_hi=3.0, max_knots=5))
def test_pl_curves_non_decreasing_with_knots_in_range(c):
    assert isinstance(c, PiecewiseLinear)
    assert 2 <= c.x.size <= 5 and np.all(np.diff(c.x) > 0) and np.all(np.diff(c.y) >= 0)
    assert -2.0 <= c.x[0] and c.x[-1] <= 3.0 + 1e-6  # knots rounded to 6 decimals
    assert -1.0 <= c.y[0] <= 1.0
    assert c.extrapolation in ("constant", "linear")


def test_pl_curves_extrapolation_as_asked():
    assert drawable(S.pl_curves(), lambda c: c.extrapolation == "linear")
    assert drawable(S.pl_curves(), lambda c: c.extrapolation == "constant")
    assert first(S.pl_curves(extrapolation="linear")).extrapolation == "linear"


@SETTINGS
@given(S.curve_pairs())
def test_curve_pairs_ordered_on_a_common_grid(pair):
    left, right = pair
    assert np.all(gaps_at_knots(pair) >= 0)
    tol = 1e-12 * max(1.0, abs(left.right_slope), abs(left.left_slope))
    assert left.right_slope >= right.right_slope - tol and left.left_slope <= right.left_slope + tol  # beyond the ends
    assert np.all(np.diff(left.y) >= 0) and np.all(np.diff(right.y) >= 0)


def test_curve_pairs_draw_equal_touching_and_separated_curves():
    assert drawable(S.curve_pairs(), lambda p: np.all(gaps_at_knots(p) == 0))  # a single-valued H
    assert drawable(S.curve_pairs(), lambda p: np.any(gaps_at_knots(p) == 0) and np.any(gaps_at_knots(p) > 0))
    assert drawable(S.curve_pairs(), lambda p: np.all(gaps_at_knots(p) > 0))


@SETTINGS
@given(S.curve_pairs(touching=False))
def test_curve_pairs_separated_keep_a_positive_gap(pair):
    assert np.all(gaps_at_knots(pair) > 0)  # linear between knots, equal slopes beyond: positive everywhere
    left, right = pair
    assert left.right_slope == pytest.approx(right.right_slope, rel=1e-9, abs=1e-12)
    assert left.left_slope == pytest.approx(right.left_slope, rel=1e-9, abs=1e-12)


@SETTINGS
@given(S.curve_pairs(touching=True))
def test_curve_pairs_touching_zero_gap_at_a_knot_unless_held_up(pair):
    """The documented promise: a zero gap at some knot, gamma_r = gamma_l there unless gamma_l is held up."""
    left, right = pair
    g = gaps_at_knots(pair)
    held = np.concatenate([[False], left.y[1:] == left.y[:-1]])  # gamma_l flat into the knot: held by the running max
    assert np.any((g == 0) | held)


def test_curve_pairs_touching_draws_touching_curves():
    assert drawable(S.curve_pairs(touching=True), lambda p: np.any(gaps_at_knots(p) == 0))
    assert drawable(S.curve_pairs(touching=True, lower=0.0, upper=1.0), lambda p: np.any(gaps_at_knots(p) == 0))


@SETTINGS
@given(S.curve_pairs(lower=0.5, upper=2.0))
def test_curve_pairs_confined_saturate_within_bounds(pair):
    left, right = pair
    assert left.extrapolation == right.extrapolation == "constant"
    assert 0.5 - 1e-12 <= right.y.min() and left.y.max() <= 2.0 + 1e-12
    assert np.all(gaps_at_knots(pair) >= 0)


def test_curve_pairs_bad_bounds():
    with pytest.raises(ParameterError, match="^upper"):
        first(S.curve_pairs(lower=1.0, upper=0.0))


@SETTINGS
@given(S.generalized_plays(touching=False))
def test_generalized_plays_have_the_drawn_pair(op):
    assert isinstance(op, GeneralizedPlay)
    assert isinstance(op.left, PiecewiseLinear) and isinstance(op.right, PiecewiseLinear)
    assert np.all(op.left(op.left.x) > op.right(op.left.x))


@SETTINGS
@given(S.smooth_plays(0.5, 2.5))
def test_smooth_plays_tanh_ordered_bounds_not_attained(op):
    assert isinstance(op.left, TanhCurve) and isinstance(op.right, TanhCurve)
    assert op.right.center >= op.left.center  # gamma_r(x) = gamma_l(x - 2a) <= gamma_l(x)
    for c in (op.left, op.right):
        assert (c.lower, c.upper) == (0.5, 2.5)
        assert c.range.inf == 0.5 and c.range.sup == 2.5 and not c.range.inf_attained and not c.range.sup_attained
    x = np.linspace(-10, 10, 201)
    assert np.all(op.right(x) <= op.left(x))


@SETTINGS
@given(S.numerical_section_operators())
def test_numerical_section_operators_are_the_papers_models(op):
    assert isinstance(op, (MSMAModel, PrandtlIshlinskii, KPOperator))
    assert not op.scalar_memory and all(isinstance(e, GeneralizedPlay) for e in op.elements)
    if isinstance(op, PrandtlIshlinskii):
        assert 1 <= op.widths.size <= 3 and np.all((0.1 <= op.widths) & (op.widths <= 2.0))
        assert np.all((0.1 <= op.weights) & (op.weights <= 1.0))
        assert op.saturations is None or all(p == (0.0, 1.0) for p in map(tuple, op.saturations))
    if isinstance(op, KPOperator):
        assert (op.s_min, op.s_max) == (0.0, 3.0) and op.n in (2, 3) and 0.2 <= op.a <= 1.0


def test_numerical_section_operators_draw_every_kind():
    kinds = [MSMAModel, PrandtlIshlinskii, KPOperator]
    for kind in kinds:
        assert drawable(S.numerical_section_operators(), lambda op, k=kind: type(op) is k)
    default = MSMAModel().to_dict()
    assert drawable(S.numerical_section_operators(), lambda op: type(op) is MSMAModel and op.to_dict() != default)


# --- states -----------------------------------------------------------------

OPS = st.one_of(S.generalized_plays(), S.smooth_plays(), S.numerical_section_operators())


@SETTINGS
@given(st.data(), OPS, S.floats_in(-6.0, 12.0))
def test_admissible_states_really_admissible(data, op, u0):
    w = data.draw(S.admissible_states(op, u0))
    assert admissible(op, u0, w)
    # the projection (rv) leaves an admissible state unchanged
    assert np.array_equal(np.asarray(op.initial_state(u0, w), float), np.asarray(w, float))


def test_admissible_states_on_either_curve_or_inside():
    op = Play(0.5)  # [u0 - 0.5, u0 + 0.5]
    assert drawable(S.admissible_states(op, 1.0), lambda w: w == 0.5)
    assert drawable(S.admissible_states(op, 1.0), lambda w: w == 1.5)
    assert drawable(S.admissible_states(op, 1.0), lambda w: 0.5 < w < 1.5)
    single = GeneralizedPlay(PiecewiseLinear.linear(1.0), PiecewiseLinear.linear(1.0))
    assert first(S.admissible_states(single, 2.0)) == 2.0  # on both curves


@SETTINGS
@given(st.data(), S.numerical_section_operators(), S.floats_in(-1.0, 12.0))
def test_vector_states_admissible_and_all_on_one_curve_as_drawn(data, op, u0):
    w = data.draw(S.vector_states(op, u0))
    assert w.shape == (len(op.elements),) and admissible(op, u0, w)


def test_vector_states_all_right_and_all_left():
    op = MSMAModel()
    ends = np.asarray([e.admissible_interval(4.0) for e in op.elements])
    assert drawable(S.vector_states(op, 4.0), lambda w: np.array_equal(w, ends[:, 0]))
    assert drawable(S.vector_states(op, 4.0), lambda w: np.array_equal(w, ends[:, 1]))


# --- signals ----------------------------------------------------------------


def within(r, lo, hi, slack=1e-12) -> bool:
    a, b = r.bounds
    return lo - slack * max(1.0, abs(lo)) <= a <= b <= hi + slack * max(1.0, abs(hi))


@SETTINGS
@given(S.constants(-1.0, 2.0))
def test_constants(r):
    assert isinstance(r, Constant) and -1.0 <= r.value <= 2.0 and r.limit == r.value


@SETTINGS
@given(S.steps(0.5, 2.0, t0_max=0.25))
def test_steps_ramped_in_range(r):
    assert isinstance(r, Step)
    assert 0.5 <= r.initial <= 2.0 and 0.5 <= r.value <= 2.0
    assert 0.0 <= r.t0 <= 0.25 and 1e-3 <= r.rise <= 1.0
    assert math.isfinite(r.lipschitz) and r(r.t0 + r.rise + 1.0) == r.value and r(0.0) == r.initial


@SETTINGS
@given(S.sines(-1.0, 3.0, omega_lo=0.5, omega_hi=20.0))
def test_sines_values_and_periods(r):
    assert isinstance(r, Sine) and within(r, -1.0, 3.0)
    assert 0.5 * (1 - 1e-12) <= r.omega <= 20.0 * (1 + 1e-12)
    assert r.period == pytest.approx(2 * math.pi / r.omega)
    t = np.linspace(0.0, 3.0, 31)
    assert np.allclose(r(t + r.period), r(t), atol=1e-9)


def test_sines_short_and_long_periods_and_grazing():
    assert drawable(S.sines(0.0, 1.0), lambda r: r.omega > 10.0)
    assert drawable(S.sines(0.0, 1.0), lambda r: r.omega < 1.0)
    assert drawable(S.sines(0.0, 1.0), lambda r: r.amplitude > 0 and r.bounds[0] == 0.0)


@SETTINGS
@given(S.pl_signals(-2.0, 1.0, t_max=3.0, max_knots=5))
def test_pl_signals_values_and_eventually_constant(r):
    assert isinstance(r, PiecewiseLinearSignal) and r.period is None
    assert within(r, -2.0, 1.0, slack=0.0)
    assert r.t[0] == 0.0 and np.all(np.diff(r.t) > 0) and r.t[-1] <= 3.0 and r.t.size <= 5
    assert r(r.t[-1] + 10.0) == r.values[-1] == r.limit


@SETTINGS
@given(S.triangle_waves(0.0, 2.0, period_lo=0.2, period_hi=8.0))
def test_triangle_waves_periodic_with_the_period_drawn(r):
    assert isinstance(r, PiecewiseLinearSignal)
    T = r.period
    assert 0.2 * (1 - 1e-12) <= T <= 8.0 * (1 + 1e-12)
    assert within(r, 0.0, 2.0, slack=0.0)
    assert r.t[0] == 0.0 and r.t[-1] == T and 3 <= r.t.size <= 5  # 2-4 knots per period, then t = T
    assert r.values[-1] == r.values[0]
    t = np.linspace(0.0, T, 17)
    assert np.allclose(r(t + T), r(t), rtol=0, atol=1e-12) and np.allclose(r(t + 3 * T), r(t), rtol=0, atol=1e-9)


@SETTINGS
@given(S.bursts(0.5, 2.0))
def test_bursts_fig4_family_with_limit_a1(r):
    assert isinstance(r, SaturatingBurst)
    assert 0.5 <= r.a1 <= 2.0 and r.limit == r.a1
    assert 0.0 <= r.a2 <= 0.2 and r.n in (1.0, 2.0, 4.0) and 1.0 <= r.omega <= 100.0
    assert r(1e6) == pytest.approx(r.a1, rel=1e-5)


@SETTINGS
@given(S.signals(0.25, 1.5))
def test_signals_any_family_in_range_and_lipschitz(r):
    assert isinstance(r, (Constant, Step, Sine, PiecewiseLinearSignal))
    assert within(r, 0.25, 1.5) and math.isfinite(r.lipschitz)


def test_signal_strategies_reject_bad_ranges():
    for make in (S.constants, S.steps, S.sines, S.pl_signals, S.triangle_waves):
        with pytest.raises(ParameterError, match="^hi"):
            first(make(1.0, 0.0))
    with pytest.raises(ParameterError, match="^limit_hi"):
        first(S.bursts(2.0, 1.0))
    with pytest.raises(ParameterError, match="^upper"):
        first(S.smooth_plays(1.0, 0.0))
