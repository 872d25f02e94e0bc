"""Hysteresis operators: the paper's generalized play (definition (rv)) and the models built on it.

Here: analytic cases (play loop, stop, Prandtl-Ishlinskii, KP hysteron and operator, MSMA model) and
properties of every operator (rate independence, semigroup, streaming = batch, output within the
boundary curves, the Lipschitz estimate), plus the strategies and helpers that the other
test_operators_*.py modules import.  Saturated play, clamp_scan and branches:
test_operators_branches.py; to_dict/from_dict and docs/operators.md: test_operators_serialisation.py;
bad input: test_operators_bad_input.py.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from kpverify import (
    GeneralizedPlay,
    KPHysteron,
    KPOperator,
    MSMAModel,
    ParallelPlays,
    PiecewiseLinear,
    Play,
    PrandtlIshlinskii,
    SaturatedPlay,
    Stop,
    TanhCurve,
)

SETTINGS = settings(deadline=None, max_examples=40)
value = st.floats(-6, 6, allow_nan=False, allow_infinity=False)
inputs = st.lists(value, min_size=1, max_size=40).map(np.array)
ATOL = 1e-12


def assert_param_error(excinfo, name: str, base) -> None:
    """The exception is a ValueError/TypeError subclass and its message names ``name``."""
    err = excinfo.value
    assert isinstance(err, base)
    assert getattr(err, "parameter", None) == name
    assert str(err).startswith(f"{name}:"), str(err)


# --- strategies ------------------------------------------------------------------


@st.composite
def pl_pair(draw, extrapolation=None):
    """(left, right) PL curves with right <= left: left(x) = right(x + shift) + gap."""
    n = draw(st.integers(2, 6))
    x0 = draw(st.floats(-4, 2))
    dx = draw(st.lists(st.floats(0.1, 2.0), min_size=n - 1, max_size=n - 1))
    dy = draw(st.lists(st.one_of(st.just(0.0), st.floats(0.0, 2.0)), min_size=n - 1, max_size=n - 1))
    x = x0 + np.concatenate([[0.0], np.cumsum(dx)])
    y = draw(st.floats(-2, 2)) + np.concatenate([[0.0], np.cumsum(dy)])
    ext = extrapolation or draw(st.sampled_from(["constant", "linear"]))
    shift = draw(st.floats(0.0, 2.0))
    gap = draw(st.floats(0.0, 1.0))
    right = PiecewiseLinear(x, y, extrapolation=ext)
    left = PiecewiseLinear(x - shift, y + gap, extrapolation=ext)
    return left, right


@st.composite
def generalized_plays(draw):
    left, right = draw(pl_pair())
    return GeneralizedPlay(left, right)


@st.composite
def parallel_plays(draw):
    m = draw(st.integers(1, 4))
    elems = [draw(generalized_plays()) for _ in range(m)]
    weights = draw(st.lists(st.floats(0.0, 2.0), min_size=m, max_size=m))
    slope = draw(st.one_of(st.just(0.0), st.floats(0.0, 1.0)))
    offset = draw(st.floats(-1.0, 1.0))
    return ParallelPlays(elems, weights, slope, offset)


FIXED_OPERATORS = [
    Play(0.7),
    SaturatedPlay(0.5, -1.0, 2.0, 1.5),
    Stop(0.8),
    KPHysteron(-1.0, 1.0, 0.5),
    PrandtlIshlinskii([0.2, 0.6, 1.5], [1.0, 0.5, 0.25], 0.3),
    PrandtlIshlinskii([0.3, 1.0], [1.0, 2.0], 0.0, saturations=[(-1.0, 1.0), (0.0, 2.0)]),
    KPOperator(-3.0, 3.0, 5, 0.75),
    MSMAModel(),
    GeneralizedPlay(TanhCurve(-1.0, 1.0, -0.5, 1.0), TanhCurve(-1.0, 1.0, 0.5, 1.0)),
]
any_operator = st.one_of(st.sampled_from(FIXED_OPERATORS), generalized_plays(), parallel_plays())


# --- analytic cases ----------------------------------------------------------------


def test_classic_play_loop_on_a_triangle_input():
    a = 1.0
    up1 = np.linspace(0.0, 3.0, 31)
    down = np.linspace(3.0, -3.0, 61)
    up2 = np.linspace(-3.0, 3.0, 61)
    u = np.concatenate([up1, down[1:], up2[1:]])
    w = Play(a).apply(u, 0.0)
    expected = np.concatenate(
        [np.maximum(up1 - a, 0.0), np.minimum(down[1:] + a, 2.0), np.maximum(up2[1:] - a, -2.0)]
    )
    np.testing.assert_allclose(w, expected, atol=ATOL)
    # the major loop: ascending branch u - a, descending branch u + a
    assert w[-1] == pytest.approx(2.0) and w[30 + 60] == pytest.approx(-2.0)


def test_play_default_state_is_gamma_r():
    assert Play(0.5).apply([1.0, 1.0])[0] == pytest.approx(0.5)
    assert GeneralizedPlay(PiecewiseLinear([0, 1], [0, 1]), PiecewiseLinear([1, 2], [0, 1])).initial_state(1.5) == 0.5


@SETTINGS
@given(
    st.sampled_from([Play(0.5), MSMAModel(), PrandtlIshlinskii([0.2, 1.0], [1.0, 0.5], 0.2), KPOperator(-2, 2, 4, 0.5)]),
    st.lists(st.floats(-3, 3.9), min_size=1, max_size=15),
    st.lists(st.floats(-3, 6), min_size=0, max_size=10),
)
def test_wiping_out_property(op, history, tail):
    """From the default state, rising to a new maximum M erases any history below M."""
    u0, M = -3.0, 4.0
    a = np.array([u0, *history, M, *tail])
    b = np.array([u0, M, *tail])
    ya = op.apply(a)
    yb = op.apply(b)
    k = len(history) + 1
    np.testing.assert_allclose(ya[k:], yb[1:], atol=1e-12)


def test_stop_equals_u_minus_play():
    rng = np.random.default_rng(3)
    u = np.cumsum(rng.normal(size=500))
    for a, s0 in [(0.5, 0.0), (1.0, 0.7), (2.0, -2.0)]:
        s = Stop(a).apply(u, s0)
        w = Play(a).apply(u, u[0] - s0)
        np.testing.assert_allclose(s, u - w, atol=1e-9)
        assert np.all(np.abs(s) <= a)


def test_stop_recurrence_by_hand():
    u = np.array([0.0, 0.5, 2.0, 1.0, -3.0, -2.5])
    s = Stop(1.0).apply(u, 0.0)
    np.testing.assert_allclose(s, [0.0, 0.5, 1.0, 0.0, -1.0, -0.5], atol=ATOL)


def test_prandtl_ishlinskii_is_linear_term_plus_weighted_plays():
    rng = np.random.default_rng(5)
    u = np.cumsum(rng.normal(size=300))
    widths, weights, slope = [0.1, 0.5, 2.0], [1.0, 0.3, 0.7], 0.4
    pi = PrandtlIshlinskii(widths, weights, slope)
    expected = slope * u + sum(w * Play(a).apply(u) for a, w in zip(widths, weights))
    np.testing.assert_allclose(pi.apply(u), expected, atol=1e-9)
    # on a monotone increasing input from the default state every play follows u - a
    up = np.linspace(0.0, 5.0, 11)
    np.testing.assert_allclose(
        pi.apply(up), slope * up + sum(w * (up - a) for a, w in zip(widths, weights)), atol=1e-12
    )
    assert pi.lipschitz == pytest.approx(slope + sum(weights))
    assert pi.output_range == (-math.inf, math.inf)


def test_saturated_prandtl_ishlinskii_range():
    pi = PrandtlIshlinskii([0.3, 1.0], [1.0, 2.0], 0.0, saturations=[(-1.0, 1.0), (0.0, 2.0)])
    assert pi.output_range == (-1.0, 5.0)
    u = np.concatenate([np.linspace(0, 10, 11), np.linspace(10, -10, 21)])
    y = pi.apply(u)
    assert y.max() == pytest.approx(5.0) and y.min() == pytest.approx(-1.0)


def test_kp_hysteron_known_values():
    h = KPHysteron(-1.0, 1.0, 0.5)
    np.testing.assert_allclose(KPHysteron.ridge([-1.0, 0.0, 0.25, 0.5, 2.0], 0.5), [-1, -1, 0, 1, 1])
    assert h.right(1.25) == 0.0 and h.left(-1.25) == 0.0  # gamma_r = R(u - s2), gamma_l = R(u - s1 + a)
    assert h.output_range == (-1.0, 1.0) and h.lipschitz == pytest.approx(4.0)
    u = np.array([-3.0, 0.0, 1.0, 1.25, 1.5, 3.0, 0.0, -1.0, -1.25, -1.5, -3.0])
    np.testing.assert_allclose(h.apply(u), [-1, -1, -1, 0, 1, 1, 1, 1, 0, -1, -1], atol=ATOL)
    # a minor loop: rise to 1.25 (output 0), then the output stays 0 down to u = s1 - a/2
    u = np.array([-3.0, 1.25, 0.0, -1.0, -1.25, -1.375])
    np.testing.assert_allclose(h.apply(u), [-1, 0, 0, 0, 0, -0.5], atol=ATOL)


def test_kp_operator_grid_and_major_branch():
    op = KPOperator(-2.0, 2.0, 5, 0.5)
    assert op.size == 10 and op.grid.shape == (10, 2)
    assert np.all(op.grid[:, 0] < op.grid[:, 1])
    assert op.weights.sum() == pytest.approx(1.0)
    assert op.output_range == pytest.approx((-1.0, 1.0))
    up = np.linspace(-4.0, 4.0, 81)
    y = op.apply(up)
    expected = sum(w * KPHysteron.ridge(up - s2, 0.5) for w, (s1, s2) in zip(op.weights, op.grid))
    np.testing.assert_allclose(y, expected, atol=1e-12)
    assert y[0] == pytest.approx(-1.0) and y[-1] == pytest.approx(1.0)
    W = np.arange(25.0).reshape(5, 5)
    op2 = KPOperator(-2.0, 2.0, 5, 0.5, weights=W)
    np.testing.assert_array_equal(op2.weights, W[np.triu_indices(5, 1)])


def test_msma_model_features():
    m = MSMAModel()
    assert m.output_range == (0.0, 3.0) and m.size == 3 and m.lipschitz == pytest.approx(1.25)
    left, right = m.boundary_curves()
    assert isinstance(left, PiecewiseLinear) and isinstance(right, PiecewiseLinear)
    for R in np.linspace(0.1, 2.1, 41):
        for curve in (left, right):
            ls = curve.level_set(float(R))
            assert ls is not None and ls[1] >= 0.0, (R, ls)
    u1 = left.level_set(2.0)[1]  # highest u with gamma_l(u) = R
    u2 = right.level_set(2.0)[0]  # smallest u with gamma_r(u) = R
    assert u1 == pytest.approx(14 / 3) and u2 == pytest.approx(7.0)
    # flat regions (non-strict monotonicity): the level sets of 1 are intervals
    lo, hi = right.level_set(1.0)
    assert hi - lo == pytest.approx(2.0)
    lo, hi = left.level_set(1.0)
    assert hi - lo == pytest.approx(1.0)
    u = np.concatenate([np.linspace(0, 12, 121), np.linspace(12, 0, 121)])
    y = m.apply(u)
    assert y[0] == 0.0 and y.max() == pytest.approx(3.0) and np.all((y >= 0) & (y <= 3.0 + 1e-12))
    # large hysteresis: at u = 5 the two major branches differ by more than 1
    assert left(5.0) - right(5.0) > 1.0


def test_info_flags():
    assert Play(1.0).is_generalized_play and Play(1.0).scalar_memory
    assert Stop(1.0).scalar_memory and not Stop(1.0).is_generalized_play
    assert not MSMAModel().scalar_memory and not MSMAModel().is_generalized_play
    info = MSMAModel().info
    assert info.output_range == (0.0, 3.0) and not info.scalar_memory


# --- rate independence, semigroup, streaming ------------------------------------------


def _refine(u, counts):
    """Insert counts[i] extra samples on each linear piece of u; return (refined, original indices)."""
    pieces, idx, pos = [u[:1]], [0], 0
    for i in range(len(u) - 1):
        k = counts[i % len(counts)]
        t = np.linspace(0.0, 1.0, k + 2)[1:-1]
        pieces.append(u[i] + t * (u[i + 1] - u[i]))
        pieces.append(u[i + 1 : i + 2])  # the original sample, exactly
        pos += k + 1
        idx.append(pos)
    return np.concatenate(pieces), np.array(idx)


@SETTINGS
@given(any_operator, inputs, st.lists(st.integers(0, 4), min_size=1, max_size=5))
def test_rate_independence_extra_samples_on_linear_pieces(op, u, counts):
    fine, idx = _refine(u, counts)
    np.testing.assert_array_equal(fine[idx], u)
    np.testing.assert_allclose(op.apply(fine)[idx], op.apply(u), atol=1e-9)


@SETTINGS
@given(any_operator, inputs, st.floats(0.3, 3.0), st.integers(2, 6))
def test_rate_independence_monotone_time_warp(op, u, p, density):
    """Sample u(phi(s)), phi(s) = T (s / T)^p, on a uniform s-grid plus the preimages of the
    original sample times: the outputs at those preimages equal the original outputs."""
    n = len(u)
    t = np.arange(n, dtype=float)
    T = max(n - 1, 1)
    s_grid = np.linspace(0.0, T, density * n)
    t_new = T * (s_grid / T) ** p if n > 1 else s_grid * 0
    t_new = t_new[np.min(np.abs(t_new[:, None] - t[None, :]), axis=1) > 1e-9]  # keep knots exact
    times = np.concatenate([t, t_new])
    order = np.argsort(times, kind="stable")
    warped = np.interp(times, t, u)[order]
    warped[np.argsort(order)[:n]] = u  # the preimages of the original times carry u exactly
    idx = np.argsort(order)[:n]
    np.testing.assert_allclose(op.apply(warped)[idx], op.apply(u), atol=1e-9)


@SETTINGS
@given(any_operator, inputs, st.lists(st.integers(1, 3), min_size=1, max_size=5))
def test_rate_independence_time_warp(op, u, reps):
    """A monotone time warp that stops the clock (repeated samples) changes nothing at the original samples."""
    counts = [reps[i % len(reps)] for i in range(len(u))]
    warped = np.repeat(u, counts)
    idx = np.cumsum(counts) - 1
    np.testing.assert_allclose(op.apply(warped)[idx], op.apply(u), atol=1e-12)


@SETTINGS
@given(any_operator, inputs, st.data())
def test_semigroup_property(op, u, data):
    k = data.draw(st.integers(0, len(u) - 1))
    full, state = op.apply(u, return_state=True)
    first, mid = op.apply(u[: k + 1], return_state=True)
    second, end = op.apply(u[k:], mid, return_state=True)
    np.testing.assert_allclose(np.concatenate([first, second[1:]]), full, atol=ATOL)
    np.testing.assert_allclose(np.asarray(end, dtype=float), np.asarray(state, dtype=float), atol=ATOL)


@SETTINGS
@given(any_operator, inputs)
def test_streaming_equals_batch(op, u):
    batch = op.apply(u)
    s = op.stream(float(u[0]))
    out = [s.output] + [s.step(float(v)) for v in u[1:]]
    np.testing.assert_allclose(out, batch, atol=1e-12)


@SETTINGS
@given(st.one_of(generalized_plays(), parallel_plays(), st.sampled_from(FIXED_OPERATORS)), inputs, st.data())
def test_output_within_boundary_curves(op, u, data):
    if isinstance(op, Stop):
        y = op.apply(u)
        assert np.all(np.abs(y) <= op.a)
        return
    if op.scalar_memory:
        state0 = data.draw(st.floats(-10, 10))
    else:
        state0 = np.array(data.draw(st.lists(st.floats(-10, 10), min_size=op.size, max_size=op.size)))
    y = op.apply(u, state0)
    for v, yv in zip(u, y):
        lo, hi = op.admissible_interval(float(v))
        assert lo - 1e-9 <= yv <= hi + 1e-9
    lo, hi = op.output_range
    assert np.all((y >= lo - 1e-9) & (y <= hi + 1e-9))


@SETTINGS
@given(generalized_plays(), inputs, inputs)
def test_lipschitz_estimate_qw(op, u1, u2):
    """(qw) with t1 = 0: max|w1 - w2| <= max{|w1(0) - w2(0)|, m_M(max|u1 - u2|)}."""
    n = min(len(u1), len(u2))
    u1, u2 = u1[:n], u2[:n]
    w1, w2 = op.apply(u1), op.apply(u2)
    M = max(float(np.max(np.abs(np.concatenate([u1, u2])))), 1e-3)
    h = float(np.max(np.abs(u1 - u2)))
    m = max(op.left.modulus(h, M), op.right.modulus(h, M))
    assert np.max(np.abs(w1 - w2)) <= max(abs(w1[0] - w2[0]), m) + 1e-9
    assert np.max(np.abs(w1 - w2)) <= max(abs(w1[0] - w2[0]), op.lipschitz * h) + 1e-9


@settings(max_examples=60, deadline=None)
@given(any_operator, value, st.one_of(st.none(), value, st.lists(value, min_size=1, max_size=4)), value)
def test_state_bounds_are_where_initial_state_and_advance_put_the_state(op, u0, requested, u1):
    """``state_bounds(u)`` (the claims' admissibility checks read it) bounds every state the operator makes at u."""
    if isinstance(requested, list) and op.scalar_memory:
        requested = requested[0]
    if isinstance(requested, list) and not op.scalar_memory:
        requested = (requested * op.size)[:op.size]
    if not op.scalar_memory and requested is not None and np.ndim(requested) == 0:
        requested = [requested] * op.size
    s0 = op.initial_state(u0, requested)
    lo, hi = op.state_bounds(u0)
    assert np.shape(lo) == np.shape(hi) == np.shape(s0)
    assert np.all(lo <= s0) and np.all(s0 <= hi)
    s1 = op.advance(s0, u0, u1)
    lo1, hi1 = op.state_bounds(u1)
    assert np.all(lo1 <= s1) and np.all(s1 <= hi1)
    if op.scalar_memory and op.is_generalized_play:
        assert op.state_bounds(u0) == op.admissible_interval(u0)
    elif not op.scalar_memory:
        ends = [e.admissible_interval(u0) for e in op.elements]
        assert np.array_equal(lo, [a for a, _ in ends]) and np.array_equal(hi, [b for _, b in ends])


def test_state_bounds_of_a_stop_and_of_the_msma_model():
    assert Stop(0.5).state_bounds(3.0) == (-0.5, 0.5)
    m = MSMAModel()
    lo, hi = m.state_bounds(0.0)
    assert lo.shape == hi.shape == (m.size,)
    assert np.array_equal(m.initial_state(0.0, hi + 10.0), hi)
