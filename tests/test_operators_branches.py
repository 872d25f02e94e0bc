"""Hysteresis operators: the saturated play against its definition, clamp_scan (the vectorised
recurrence of (rv)) against a plain loop, and branches (the output along a monotone input from a
state) against advance-then-output.  Shared strategies: test_operators.py.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from kpverify import (
    GeneralizedPlay,
    MSMAModel,
    ParallelPlays,
    PiecewiseLinear,
    Play,
    PrandtlIshlinskii,
    SaturatedPlay,
    Stop,
    TanhCurve,
)
from kpverify.clamps import clamp_scan
from kpverify.operators import play_branch

from test_operators import (  # the shared strategies and helpers (pytest puts tests/ on sys.path)
    FIXED_OPERATORS,
    SETTINGS,
    generalized_plays,
    inputs,
    parallel_plays,
    value,
)


def loop_play(w0, lo, hi):
    out, w = [], w0
    for a, b in zip(lo, hi):
        w = min(max(w, a), b)
        out.append(w)
    return np.array(out)


# --- saturated play, clamp_scan, branches --------------------------------------------


@SETTINGS
@given(st.floats(0.01, 3), st.floats(-3, 3), st.floats(0.1, 4), st.floats(0.2, 5), inputs, st.floats(-10, 10))
def test_saturated_play_equals_generalized_play_with_saturated_curves(a, lower, height, k, u, w0):
    upper = lower + height
    sp = SaturatedPlay(a, lower, upper, k)
    sat = lambda x: min(max(x, lower), upper)  # noqa: E731
    # plain recurrence of (rv) with gamma_l = sat(k(u + a)), gamma_r = sat(k(u - a))
    expected, w = [], None
    for i, v in enumerate(u):
        lo, hi = sat(k * (v - a)), sat(k * (v + a))
        w = min(hi, max(lo, w0 if i == 0 else w))
        expected.append(w)
    np.testing.assert_allclose(sp.apply(u, w0), expected, atol=1e-9)
    # the same curves written with redundant knots give the same operator
    x0, x1 = lower / k, upper / k
    left = PiecewiseLinear([x0 - a - 5, x0 - a, (x0 + x1) / 2 - a, x1 - a, x1 - a + 5], [lower, lower, (lower + upper) / 2, upper, upper])
    right = PiecewiseLinear([x0 + a, x1 + a], [lower, upper])
    np.testing.assert_allclose(GeneralizedPlay(left, right).apply(u, w0), sp.apply(u, w0), atol=1e-9)


@pytest.mark.parametrize("n", [0, 1, 2, 63, 64, 65, 80, 81, 82, 99, 100, 101, 1023, 1024, 1025, 4095, 4096, 4097])
def test_clamp_scan_equals_plain_loop_1d(n):
    rng = np.random.default_rng(n)
    lo = rng.normal(size=n) * 3
    hi = lo + rng.random(n) * 2
    w0 = float(rng.normal() * 3)
    np.testing.assert_array_equal(clamp_scan(w0, lo, hi), loop_play(w0, lo, hi))


@pytest.mark.parametrize("n", [0, 1, 64, 65, 81, 100, 1025, 4097])
@pytest.mark.parametrize("m", [1, 3, 7])
def test_clamp_scan_equals_plain_loop_2d(n, m):
    rng = np.random.default_rng(1000 * n + m)
    lo = rng.normal(size=(n, m)) * 3
    hi = lo + rng.random((n, m)) * 2
    w0 = rng.normal(size=m) * 3
    expected = np.column_stack([loop_play(w0[j], lo[:, j], hi[:, j]) for j in range(m)]).reshape(n, m)
    np.testing.assert_array_equal(clamp_scan(w0, lo, hi), expected)
    # the transposed (Fortran-ordered) layout ParallelPlays produces gives the same result
    np.testing.assert_array_equal(clamp_scan(w0, np.asfortranarray(lo), np.asfortranarray(hi)), expected)


@SETTINGS
@given(st.lists(st.tuples(value, st.floats(0, 3)), min_size=0, max_size=300), value)
def test_clamp_scan_property(pairs, w0):
    lo = np.array([p[0] for p in pairs], dtype=float)
    hi = lo + np.array([p[1] for p in pairs], dtype=float)
    np.testing.assert_array_equal(clamp_scan(w0, lo, hi), loop_play(w0, lo, hi))


def _check_branch(op, u, data):
    s = op.stream(u)
    for v in data.draw(st.lists(value, min_size=0, max_size=5)):  # leave the default state
        s.step(v)
    state, u_now = s.state, s.u
    direction = data.draw(st.sampled_from([1, -1]))
    curve = op.branch(state, u_now, direction)
    if getattr(op, "is_piecewise_linear", True):  # Stop: always piecewise linear
        assert isinstance(curve, PiecewiseLinear)
    far = st.one_of(st.floats(0, 8), st.floats(8, 80))
    vs = u_now + direction * np.array(data.draw(st.lists(far, min_size=1, max_size=8)))
    for v in vs:
        expected = op.output(op.advance(state, u_now, float(v)), float(v))
        assert curve(float(v)) == pytest.approx(expected, abs=1e-9)
    grid = np.sort(np.concatenate([vs, [u_now]]))
    assert np.all(np.diff(np.asarray(curve(grid))) >= -1e-12)  # a branch is non-decreasing


@pytest.mark.parametrize("op", FIXED_OPERATORS, ids=lambda op: type(op).__name__)
@settings(deadline=None, max_examples=25)
@given(u=value, data=st.data())
def test_branch_equals_advance_then_output(op, u, data):
    _check_branch(op, u, data)


@SETTINGS
@given(st.one_of(generalized_plays(), parallel_plays()), value, st.data())
def test_branch_equals_advance_then_output_random(op, u, data):
    _check_branch(op, u, data)


def test_branch_for_non_pl_curves_is_a_generic_curve():
    op = GeneralizedPlay(TanhCurve(-1.0, 1.0, -0.5, 1.0), TanhCurve(-1.0, 1.0, 0.5, 1.0))
    b = op.branch(0.0, 0.0, 1)
    assert not isinstance(b, PiecewiseLinear)
    assert b(3.0) == pytest.approx(op.right(3.0)) and b(0.0) == 0.0
    r = b.range
    assert (r.inf, r.sup) == (-1.0, 1.0) and not r.inf_attained and not r.sup_attained
    mixed = GeneralizedPlay(TanhCurve(-1.0, 1.0, -0.5, 1.0), PiecewiseLinear([0.0, 1.0], [-2.0, -1.0]))
    r = mixed.branch(-1.5, 0.0, -1).range  # min{tanh, max{right, -1.5}}: -1.5 far left, -1 far right
    assert (r.inf, r.inf_attained, r.sup, r.sup_attained) == (-1.5, True, -1.0, True)
    par = ParallelPlays([op, Play(1.0)], [1.0, 0.5], 0.1)
    pb = par.branch(np.array([0.0, 0.0]), 0.0, 1)
    assert not isinstance(pb, PiecewiseLinear)
    assert pb(2.0) == pytest.approx(par.output(par.advance(np.array([0.0, 0.0]), 0.0, 2.0), 2.0))
    assert pb.lipschitz == pytest.approx(par.lipschitz)


def test_stop_branch_shapes():
    st_ = Stop(1.0)
    up = st_.branch(0.25, 2.0, 1)
    assert up(2.0) == 0.25 and up(2.75) == 1.0 and up(10.0) == 1.0 and up(1.0) == -0.75
    down = st_.branch(0.25, 2.0, -1)
    assert down(2.0) == 0.25 and down(0.75) == -1.0 and down(-10.0) == -1.0


def test_play_branch_is_pl_with_right_extension_slopes():
    b = play_branch(PiecewiseLinear.linear(1.0, 1.0), PiecewiseLinear.linear(1.0, -1.0), 0.5)
    assert isinstance(b, PiecewiseLinear)
    assert b(-10.0) == -9.0 and b(0.0) == 0.5 and b(10.0) == 9.0


def test_parallel_branch_union_of_knots():
    op = MSMAModel()
    b = op.branch(op.initial_state(0.0), 0.0, 1)
    left, right = op.boundary_curves()
    xs = np.linspace(-2, 14, 321)
    np.testing.assert_allclose(b(xs), right(xs), atol=1e-12)  # from the all-low state the branch is Gamma_r
    pi = PrandtlIshlinskii([0.5], [1.0], 0.5)
    b = pi.branch(np.array([0.0]), 0.0, 1)
    assert b.left_slope == pytest.approx(1.5) and b.right_slope == pytest.approx(1.5)
