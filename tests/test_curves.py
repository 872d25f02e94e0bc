"""Boundary curves (the paper's gamma_l, gamma_r): values, stated properties, bad input."""

from __future__ import annotations

import bisect
import math
from fractions import Fraction

import numpy as np
import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st

from kpverify import CallableCurve, LogisticCurve, ParameterError, ParameterTypeError, PiecewiseLinear, TanhCurve
from kpverify.curves import check_ordered, curve_from_dict

SETTINGS = settings(deadline=None, max_examples=60)
EPS = np.finfo(float).eps
coord = st.floats(-10, 10, allow_nan=False, allow_infinity=False)


@st.composite
def pl_curves(draw, extrapolation=None):
    """A random non-decreasing PiecewiseLinear with 2..8 knots (flat pieces allowed)."""
    n = draw(st.integers(2, 8))
    x0 = draw(coord)
    dx = draw(st.lists(st.floats(0.05, 3.0), min_size=n - 1, max_size=n - 1))
    dy = draw(st.lists(st.one_of(st.just(0.0), st.floats(0.0, 3.0)), min_size=n - 1, max_size=n - 1))
    y0 = draw(coord)
    x = x0 + np.concatenate([[0.0], np.cumsum(dx)])
    y = y0 + np.concatenate([[0.0], np.cumsum(dy)])
    ext = extrapolation or draw(st.sampled_from(["constant", "linear"]))
    return PiecewiseLinear(x, y, extrapolation=ext)


def assert_param_error(excinfo, name: str, base) -> None:
    """The exception is a ValueError/TypeError subclass and its message names ``name``."""
    err = excinfo.value
    assert isinstance(err, base)
    assert getattr(err, "parameter", None) == name
    assert str(err).startswith(f"{name}:"), str(err)


# --- values ------------------------------------------------------------------


def test_piecewise_linear_values_and_extrapolation():
    c = PiecewiseLinear([0.0, 1.0, 3.0], [0.0, 2.0, 3.0])
    assert c(0.5) == 1.0 and c(2.0) == 2.5
    assert isinstance(c(0.5), float)
    np.testing.assert_array_equal(c(np.array([-5.0, 0.0, 1.0, 3.0, 9.0])), [0.0, 0.0, 2.0, 3.0, 3.0])
    lin = PiecewiseLinear([0.0, 1.0, 3.0], [0.0, 2.0, 3.0], extrapolation="linear")
    assert lin(-1.0) == -2.0 and lin(5.0) == 4.0
    np.testing.assert_allclose(lin(np.array([-1.0, 0.5, 5.0])), [-2.0, 1.0, 4.0])
    assert PiecewiseLinear([2.0], [7.0])(-100.0) == 7.0  # a single knot: a constant


def test_linear_and_saturation_constructors():
    line = PiecewiseLinear.linear(2.0, 1.0)
    assert line(-3.0) == -5.0 and line(10.0) == 21.0 and line.lipschitz == 2.0
    sat = PiecewiseLinear.saturation(-1.0, 1.0, 0.0, 4.0)
    assert sat(-9.0) == -1.0 and sat(2.0) == 0.0 and sat(9.0) == 1.0 and sat.lipschitz == 0.5


def test_derivative_is_the_right_derivative():
    c = PiecewiseLinear([0.0, 1.0, 3.0], [0.0, 2.0, 3.0], extrapolation="linear")
    np.testing.assert_allclose(c.derivative(np.array([-1.0, 0.0, 0.5, 1.0, 2.0, 3.0, 4.0])), [2, 2, 2, 0.5, 0.5, 0.5, 0.5])
    t = TanhCurve(0.0, 2.0, 0.0, 1.0)
    assert abs(t.derivative(0.0) - 1.0) < 1e-12


# --- stated properties ---------------------------------------------------------


def test_range_attained_flags():
    r = PiecewiseLinear([0.0, 1.0], [0.0, 1.0]).range
    assert (r.inf, r.sup, r.inf_attained, r.sup_attained) == (0.0, 1.0, True, True)
    r = PiecewiseLinear([0.0, 1.0], [0.0, 1.0], extrapolation="linear").range
    assert (r.inf, r.sup, r.inf_attained, r.sup_attained) == (-math.inf, math.inf, False, False)
    r = PiecewiseLinear([0.0, 1.0, 2.0], [0.0, 0.0, 1.0], extrapolation="linear").range
    assert (r.inf, r.inf_attained, r.sup, r.sup_attained) == (0.0, True, math.inf, False)
    r = TanhCurve(-1.0, 1.0).range
    assert (r.inf, r.sup, r.inf_attained, r.sup_attained) == (-1.0, 1.0, False, False)


@SETTINGS
@given(pl_curves())
# a grid point one ulp (5.6e-17) left of the knot 0.29...: c there is 2.25 - 1 ulp (correctly rounded), so the
# quotient over that step is 4.4e-16 / 5.6e-17 = 8.0 although the exact slope is L = 7.7577
@example(c=PiecewiseLinear([0.0, 0.2900343758777298, 0.5800687517554596], [0.0, 2.25, 2.25]))
def test_lipschitz_is_the_largest_difference_quotient(c):
    grid = np.union1d(np.linspace(c.x[0] - 3, c.x[-1] + 3, 801), c.x)
    v = c(grid)
    h = np.diff(grid)
    q = np.diff(v) / h
    # Every grid step lies inside one piece (the knots are grid points), so its exact quotient is that piece's
    # slope <= L; only rounding of the two values can push q above L.  np.interp computes y_j + s (x - x_j)
    # (s = dy/dx rounded: 3 roundings; x - x_j, the product, the sum: 1 each), so a value is off by at most
    # (5 |s (x - x_j)| + |f|) eps/2 <= 5.5 eps Y, Y = max |c| over the grid (|s (x - x_j)| = |f - y_j| <= 2 Y);
    # the linear extensions y_end + s (x - x_end) likewise.  Two values: <= 11 eps Y, divided by h.  That is
    # ~1e-13 Y for the 801-point steps and only dominates for the ulp-sized steps next to a knot.
    rounding = 12 * EPS * float(np.max(np.abs(v))) / h
    assert np.all(q <= c.lipschitz * (1 + 1e-9) + 1e-12 + rounding)
    assert q.max() >= c.lipschitz * (1 - 1e-9) - 1e-12


def _brute_modulus(f, h, M, n=4001):
    y1 = np.linspace(-M, M - min(h, 2 * M), n)
    return float(np.max(np.asarray(f(y1 + min(h, 2 * M))) - np.asarray(f(y1))))


@SETTINGS
@given(pl_curves(), st.floats(0.0, 8.0), st.floats(0.1, 12.0))
def test_pl_modulus_against_brute_force(c, h, M):
    exact = c.modulus(h, M)
    brute = _brute_modulus(c, h, M)
    step = (2 * M) / 4000
    assert exact >= brute - 1e-9
    assert exact <= brute + c.lipschitz * step + 1e-9
    assert exact <= c.lipschitz * h + 1e-9  # never above L h


@pytest.mark.parametrize("curve", [TanhCurve(-1.0, 2.0, 0.7, 0.5), LogisticCurve(0.0, 1.0, -1.0, 2.0)])
@pytest.mark.parametrize("h,M", [(0.1, 1.0), (1.0, 3.0), (5.0, 2.0), (0.5, 0.2)])
def test_sigmoid_modulus_against_brute_force(curve, h, M):
    exact = curve.modulus(h, M)
    brute = _brute_modulus(curve, h, M, n=20001)
    assert brute - 1e-9 <= exact <= brute + 1e-6


def _exact_value(c: PiecewiseLinear, x: float) -> Fraction:
    """c(x) in exact arithmetic: the line through the (float) knots, the (float) end slopes outside."""
    X, Y = [Fraction(v) for v in c.x], [Fraction(v) for v in c.y]
    x = Fraction(float(x))
    if x <= X[0]:
        return Y[0] + Fraction(c.left_slope) * (x - X[0])
    if x >= X[-1]:
        return Y[-1] + Fraction(c.right_slope) * (x - X[-1])
    i = bisect.bisect_right(X, x)  # X[i-1] <= x < X[i]
    return Y[i - 1] + (Y[i] - Y[i - 1]) * (x - X[i - 1]) / (X[i] - X[i - 1])


@SETTINGS
@given(pl_curves(), st.floats(0.0, 1.0))
# the values rise by 5 ulps (1.1e-15) over [0, 1]: 1e-6 beyond either end of a level set c changes by 1e-21,
# far below an ulp of 1, so c evaluated in floats equals the level there; exactly, it does not
@example(c=PiecewiseLinear([0.0, 1.0], [1.0, 1.000000000000001]), frac=1.0)
@example(c=PiecewiseLinear([0.0, 1.0], [1.0, 1.000000000000001]), frac=0.0)
# a rise of one subnormal: (level - y0) * dx rounded to twice its value and put hi at 5.75 (a library bug)
@example(c=PiecewiseLinear([0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 6.75], [0.0] * 7 + [5e-324]), frac=0.0)
def test_level_set(c, frac):
    rng = c.range
    lo_v = c.y[0]
    hi_v = c.y[-1]
    level = lo_v + frac * (hi_v - lo_v)
    ls = c.level_set(level)
    assert ls is not None
    lo, hi = ls
    assert lo <= hi
    for x in (lo, hi):
        if math.isfinite(x):
            assert abs(c(x) - level) <= 1e-9 * max(1.0, abs(level))
    # just outside the level set the curve is off the level: checked exactly, since a double near the level
    # cannot resolve a change below an ulp of it (c rises by slope * 1e-6, which may be far less)
    eps = 1e-6
    if math.isfinite(lo):
        assert _exact_value(c, lo - eps) < level
    if math.isfinite(hi):
        assert _exact_value(c, hi + eps) > level
    # a level outside the range has an empty level set
    if rng.sup_attained:
        assert c.level_set(rng.sup + 1.0) is None
    if rng.inf_attained:
        assert c.level_set(rng.inf - 1.0) is None


def test_level_set_of_plateaus_and_extensions():
    c = PiecewiseLinear([0.0, 1.0, 2.0, 3.0], [0.0, 1.0, 1.0, 2.0])
    assert c.level_set(1.0) == (1.0, 2.0)
    assert c.level_set(0.0) == (-math.inf, 0.0)
    assert c.level_set(2.0) == (3.0, math.inf)
    assert c.level_set(0.5) == (0.5, 0.5)
    assert c.level_set(2.5) is None
    lin = PiecewiseLinear([0.0, 1.0], [0.0, 1.0], extrapolation="linear")
    assert lin.level_set(-3.0) == (-3.0, -3.0) and lin.level_set(5.0) == (5.0, 5.0)
    # rises of a few subnormals: the ends stay on the right knots (the product (level - y0) * dx would underflow)
    tiny = PiecewiseLinear([0.0, 0.75], [0.0, 5e-324])
    assert tiny.level_set(0.0) == (-math.inf, 0.0) and tiny.level_set(5e-324) == (0.75, math.inf)
    assert PiecewiseLinear([0.0, 0.05], [0.0, 1e-322]).level_set(5e-323) == (0.025, 0.025)


# --- check_ordered (gamma_r <= gamma_l) ---------------------------------------


def test_check_ordered_accepts_ordered_curves():
    check_ordered(PiecewiseLinear([0.0, 1.0], [0.0, 1.0]), PiecewiseLinear([-1.0, 0.0], [0.0, 1.0]))
    check_ordered(TanhCurve(-1, 1, 1.0, 1.0), TanhCurve(-1, 1, -1.0, 1.0), span=20.0)


def test_check_ordered_rejects_pl_crossing():
    with pytest.raises(ValueError) as e:
        check_ordered(PiecewiseLinear([0.0, 1.0], [0.0, 2.0]), PiecewiseLinear([0.0, 1.0], [0.5, 1.5]))
    assert_param_error(e, "right", ParameterError)


def test_check_ordered_rejects_pl_extension_crossing():
    right = PiecewiseLinear([0.0, 1.0], [0.0, 2.0], extrapolation="linear")
    left = PiecewiseLinear([0.0, 1.0], [1.0, 2.5], extrapolation="linear")  # slower, crosses at x = 2
    with pytest.raises(ValueError) as e:
        check_ordered(right, left)
    assert_param_error(e, "right", ParameterError)


def test_check_ordered_rejects_sampled_crossing():
    with pytest.raises(ValueError) as e:
        check_ordered(TanhCurve(-1, 1, -1.0, 1.0), TanhCurve(-1, 1, 1.0, 1.0), span=20.0)
    assert_param_error(e, "right", ParameterError)


# --- serialisation ------------------------------------------------------------


@SETTINGS
@given(pl_curves())
def test_pl_round_trip(c):
    d = c.to_dict()
    c2 = curve_from_dict(d)
    assert c2 == c and c2.to_dict() == d
    xs = np.linspace(-20, 20, 101)
    np.testing.assert_array_equal(c2(xs), c(xs))


@pytest.mark.parametrize("curve", [TanhCurve(-1.0, 2.0, 0.5, 0.25), LogisticCurve(0.0, 3.0, 1.0, 2.0)])
def test_sigmoid_round_trip(curve):
    assert curve_from_dict(curve.to_dict()) == curve


def test_curve_from_dict_rejects_unknown_kind_and_bad_type():
    with pytest.raises(ValueError) as e:
        curve_from_dict({"kind": "spline"})
    assert_param_error(e, "curve.kind", ParameterError)
    with pytest.raises(TypeError) as e:
        curve_from_dict([1, 2])
    assert_param_error(e, "curve", ParameterTypeError)


# --- bad input: each class its own test -----------------------------------------


def test_decreasing_values_rejected():
    with pytest.raises(ValueError) as e:
        PiecewiseLinear([0.0, 1.0, 2.0], [0.0, 1.0, 0.5])
    assert_param_error(e, "y", ParameterError)


@pytest.mark.parametrize("bad", [math.nan, math.inf, -math.inf])
def test_non_finite_breakpoints_rejected(bad):
    with pytest.raises(ValueError) as e:
        PiecewiseLinear([0.0, bad], [0.0, 1.0])
    assert_param_error(e, "x", ParameterError)


@pytest.mark.parametrize("bad", [math.nan, math.inf])
def test_non_finite_values_rejected(bad):
    with pytest.raises(ValueError) as e:
        PiecewiseLinear([0.0, 1.0], [0.0, bad])
    assert_param_error(e, "y", ParameterError)


def test_unsorted_breakpoints_rejected():
    with pytest.raises(ValueError) as e:
        PiecewiseLinear([0.0, 2.0, 1.0], [0.0, 1.0, 2.0])
    assert_param_error(e, "x", ParameterError)


def test_duplicate_breakpoints_rejected():
    with pytest.raises(ValueError) as e:
        PiecewiseLinear([0.0, 1.0, 1.0], [0.0, 1.0, 2.0])
    assert_param_error(e, "x", ParameterError)


def test_mismatched_lengths_rejected():
    with pytest.raises(ValueError) as e:
        PiecewiseLinear([0.0, 1.0, 2.0], [0.0, 1.0])
    assert_param_error(e, "y", ParameterError)


def test_empty_and_non_numeric_breakpoints_rejected():
    with pytest.raises(ValueError) as e:
        PiecewiseLinear([], [])
    assert_param_error(e, "x", ParameterError)
    with pytest.raises(TypeError) as e:
        PiecewiseLinear(["a", "b"], [0.0, 1.0])
    assert_param_error(e, "x", ParameterTypeError)
    with pytest.raises(TypeError) as e:
        PiecewiseLinear([[0.0, 1.0]], [[0.0, 1.0]])
    assert_param_error(e, "x", ParameterTypeError)


def test_bad_extrapolation_rejected():
    with pytest.raises(ValueError) as e:
        PiecewiseLinear([0.0, 1.0], [0.0, 1.0], extrapolation="cubic")
    assert_param_error(e, "extrapolation", ParameterError)
    with pytest.raises(ValueError) as e:
        PiecewiseLinear([0.0], [0.0], extrapolation="linear")
    assert_param_error(e, "x", ParameterError)


def test_negative_linear_slope_rejected():
    with pytest.raises(ValueError) as e:
        PiecewiseLinear.linear(-1.0)
    assert_param_error(e, "slope", ParameterError)


def test_sigmoid_bad_parameters_rejected():
    with pytest.raises(ValueError) as e:
        TanhCurve(1.0, 1.0)
    assert_param_error(e, "upper", ParameterError)
    with pytest.raises(ValueError) as e:
        LogisticCurve(0.0, 1.0, 0.0, 0.0)
    assert_param_error(e, "width", ParameterError)
    with pytest.raises(ValueError) as e:
        TanhCurve(0.0, math.inf)
    assert_param_error(e, "upper", ParameterError)


def test_modulus_bad_arguments_rejected():
    c = PiecewiseLinear([0.0, 1.0], [0.0, 1.0])
    with pytest.raises(ValueError) as e:
        c.modulus(-1.0, 1.0)
    assert_param_error(e, "h", ParameterError)
    with pytest.raises(ValueError) as e:
        c.modulus(1.0, 0.0)
    assert_param_error(e, "M", ParameterError)


def test_level_set_non_finite_level_rejected():
    with pytest.raises(ValueError) as e:
        PiecewiseLinear([0.0, 1.0], [0.0, 1.0]).level_set(math.nan)
    assert_param_error(e, "level", ParameterError)


def test_callable_curve_checks():
    c = CallableCurve(lambda x: 0.5 * math.tanh(x), lipschitz=0.5, inf=-0.5, sup=0.5, check_span=5.0)
    assert c(0.0) == 0.0 and c.lipschitz == 0.5
    assert c.modulus(1.0, 3.0) <= 0.5
    with pytest.raises(ValueError) as e:
        CallableCurve(lambda x: -x, lipschitz=1.0, check_span=2.0)
    assert_param_error(e, "func", ParameterError)
    with pytest.raises(ValueError) as e:
        CallableCurve(lambda x: 3 * x, lipschitz=1.0, check_span=2.0)
    assert_param_error(e, "lipschitz", ParameterError)
    with pytest.raises(ValueError) as e:
        CallableCurve(lambda x: math.nan, lipschitz=1.0, check_span=2.0)
    assert_param_error(e, "func", ParameterError)
    with pytest.raises(TypeError) as e:
        CallableCurve(3.0, lipschitz=1.0)
    assert_param_error(e, "func", ParameterTypeError)
