"""Hysteresis operators: bad input, each class its own test (non-finite or malformed inputs, widths,
weights, slopes, saturation levels, curves, states and thresholds); every error is a ParameterError
or ParameterTypeError naming the parameter.  Shared helpers: test_operators.py.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from kpverify import (
    GeneralizedPlay,
    KPHysteron,
    KPOperator,
    MSMAModel,
    ParallelPlays,
    ParameterError,
    ParameterTypeError,
    PiecewiseLinear,
    Play,
    PrandtlIshlinskii,
    SaturatedPlay,
    Stop,
    TanhCurve,
)

from test_operators import assert_param_error  # a shared helper (pytest puts tests/ on sys.path)


# --- bad input: each class its own test ------------------------------------------------


@pytest.mark.parametrize("bad", [math.nan, math.inf, -math.inf])
@pytest.mark.parametrize("op", [Play(1.0), Stop(1.0), MSMAModel()])
def test_non_finite_input_rejected(op, bad):
    with pytest.raises(ValueError) as e:
        op.apply([0.0, bad, 1.0])
    assert_param_error(e, "u", ParameterError)


def test_empty_and_non_numeric_input_rejected():
    with pytest.raises(ValueError) as e:
        Play(1.0).apply([])
    assert_param_error(e, "u", ParameterError)
    with pytest.raises(TypeError) as e:
        Play(1.0).apply([[0.0, 1.0]])
    assert_param_error(e, "u", ParameterTypeError)
    with pytest.raises(ValueError) as e:
        Play(1.0).stream(0.0).step(math.nan)
    assert_param_error(e, "u", ParameterError)


@pytest.mark.parametrize("a", [0.0, -1.0])
def test_non_positive_play_width_rejected(a):
    for cls in (Play, Stop):
        with pytest.raises(ValueError) as e:
            cls(a)
        assert_param_error(e, "a", ParameterError)
    with pytest.raises(ValueError) as e:
        SaturatedPlay(a, 0.0, 1.0)
    assert_param_error(e, "a", ParameterError)
    with pytest.raises(ValueError) as e:
        KPHysteron(0.0, 1.0, a)
    assert_param_error(e, "a", ParameterError)


def test_non_positive_pi_widths_rejected():
    with pytest.raises(ValueError) as e:
        PrandtlIshlinskii([0.5, 0.0], [1.0, 1.0])
    assert_param_error(e, "widths", ParameterError)
    with pytest.raises(ValueError) as e:
        MSMAModel(widths=(0.5, -1.0, 1.0))
    assert_param_error(e, "widths", ParameterError)


def test_negative_weights_rejected():
    with pytest.raises(ValueError) as e:
        ParallelPlays([Play(1.0), Play(2.0)], [1.0, -0.5])
    assert_param_error(e, "weights", ParameterError)
    with pytest.raises(ValueError) as e:
        PrandtlIshlinskii([0.5, 1.0], [1.0, -1.0])
    assert_param_error(e, "weights", ParameterError)
    with pytest.raises(ValueError) as e:
        KPOperator(-1.0, 1.0, 3, 0.5, weights=[1.0, -1.0, 1.0])
    assert_param_error(e, "weights", ParameterError)


def test_non_finite_weights_rejected():
    with pytest.raises(ValueError) as e:
        ParallelPlays([Play(1.0)], [math.inf])
    assert_param_error(e, "weights", ParameterError)


def test_negative_or_non_finite_linear_slope_rejected():
    with pytest.raises(ValueError) as e:
        ParallelPlays([Play(1.0)], [1.0], linear_slope=-0.1)
    assert_param_error(e, "linear_slope", ParameterError)
    with pytest.raises(ValueError) as e:
        PrandtlIshlinskii([1.0], [1.0], linear_slope=math.nan)
    assert_param_error(e, "linear_slope", ParameterError)


def test_mismatched_lengths_rejected():
    with pytest.raises(ValueError) as e:
        ParallelPlays([Play(1.0), Play(2.0)], [1.0])
    assert_param_error(e, "weights", ParameterError)
    with pytest.raises(ValueError) as e:
        PrandtlIshlinskii([0.5, 1.0, 2.0], [1.0, 1.0])
    assert_param_error(e, "weights", ParameterError)
    with pytest.raises(TypeError) as e:
        PrandtlIshlinskii([0.5, 1.0], [1.0, 1.0], saturations=[(0.0, 1.0)])
    assert_param_error(e, "saturations", ParameterTypeError)
    with pytest.raises(ValueError) as e:
        KPOperator(-1.0, 1.0, 3, 0.5, weights=[1.0, 1.0])
    assert_param_error(e, "weights", ParameterError)
    with pytest.raises(ValueError) as e:
        MSMAModel(widths=(0.5, 1.0), slopes=(1.0, 1.0, 1.0), lowers=(0.0, 1.0, 2.0))
    assert_param_error(e, "slopes", ParameterError)


def test_bad_saturation_levels_rejected():
    with pytest.raises(ValueError) as e:
        PrandtlIshlinskii([0.5], [1.0], saturations=[(1.0, 1.0)])
    assert_param_error(e, "saturations", ParameterError)
    with pytest.raises(ValueError) as e:
        SaturatedPlay(0.5, 1.0, 0.0)
    assert_param_error(e, "upper", ParameterError)


def test_pl_gamma_r_above_gamma_l_rejected():
    left = PiecewiseLinear([0.0, 1.0], [0.0, 1.0])
    right = PiecewiseLinear([-1.0, 0.0], [0.0, 1.0])  # right is left shifted left: above it
    with pytest.raises(ValueError) as e:
        GeneralizedPlay(left, right)
    assert_param_error(e, "right", ParameterError)


def test_sampled_gamma_r_above_gamma_l_rejected():
    with pytest.raises(ValueError) as e:
        GeneralizedPlay(TanhCurve(-1.0, 1.0, 0.5, 1.0), TanhCurve(-1.0, 1.0, -0.5, 1.0))
    assert_param_error(e, "right", ParameterError)


def test_non_curve_boundaries_rejected():
    with pytest.raises(TypeError) as e:
        GeneralizedPlay(lambda x: x, PiecewiseLinear([0, 1], [0, 1]))
    assert_param_error(e, "left", ParameterTypeError)
    with pytest.raises(TypeError) as e:
        ParallelPlays([Stop(1.0)], [1.0])
    assert_param_error(e, "elements[0]", ParameterTypeError)
    with pytest.raises(TypeError) as e:
        ParallelPlays(Play(1.0), [1.0])
    assert_param_error(e, "elements", ParameterTypeError)
    with pytest.raises(ValueError) as e:
        ParallelPlays([], [])
    assert_param_error(e, "elements", ParameterError)


def test_state_of_the_wrong_shape_rejected():
    op = MSMAModel()
    for bad in (0.5, [0.0, 0.0], np.zeros((3, 1))):
        with pytest.raises(TypeError) as e:
            op.apply([0.0, 1.0], bad)
        assert_param_error(e, "state0", ParameterTypeError)
    with pytest.raises(TypeError) as e:
        Play(1.0).apply([0.0, 1.0], [0.0, 1.0])
    assert_param_error(e, "w0", ParameterTypeError)
    with pytest.raises(TypeError) as e:
        Play(1.0).apply([0.0, 1.0], "zero")
    assert_param_error(e, "w0", ParameterTypeError)
    with pytest.raises(TypeError) as e:
        op.branch(np.zeros(2), 0.0, 1)
    assert_param_error(e, "state", ParameterTypeError)


def test_non_finite_state_rejected():
    with pytest.raises(ValueError) as e:
        Play(1.0).apply([0.0], math.nan)
    assert_param_error(e, "w0", ParameterError)
    with pytest.raises(ValueError) as e:
        MSMAModel().apply([0.0], [0.0, math.inf, 0.0])
    assert_param_error(e, "state0", ParameterError)


def test_w0_outside_interval_strict_mode_rejected():
    with pytest.raises(ValueError) as e:
        Play(1.0, strict=True).apply([0.0, 1.0], 1.5)
    assert_param_error(e, "w0", ParameterError)
    # non-strict: projected onto [gamma_r(u0), gamma_l(u0)] as (rv) says
    assert Play(1.0).apply([0.0], 1.5)[0] == 1.0
    with pytest.raises(ValueError) as e:
        Stop(1.0, strict=True).apply([0.0], 2.0)
    assert_param_error(e, "s0", ParameterError)
    assert Stop(1.0).apply([0.0], 2.0)[0] == 1.0
    m = MSMAModel(strict=True)
    with pytest.raises(ValueError) as e:
        m.apply([0.0, 1.0], [0.25, 5.0, 1.375])
    assert_param_error(e, "state0[1]", ParameterError)
    np.testing.assert_allclose(MSMAModel().initial_state(0.0, [0.0, 5.0, 1.375]), [0.25, 2.0, 1.375])


def test_kp_bad_thresholds_and_grid_rejected():
    with pytest.raises(ValueError) as e:
        KPHysteron(1.0, 1.0, 0.5)
    assert_param_error(e, "s2", ParameterError)
    with pytest.raises(ValueError) as e:
        KPOperator(1.0, -1.0, 4, 0.5)
    assert_param_error(e, "s_max", ParameterError)
    with pytest.raises(ValueError) as e:
        KPOperator(-1.0, 1.0, 1, 0.5)
    assert_param_error(e, "n", ParameterError)
    for bad_n in (3.0, True, "4"):
        with pytest.raises(TypeError) as e:
            KPOperator(-1.0, 1.0, bad_n, 0.5)
        assert_param_error(e, "n", ParameterTypeError)
    with pytest.raises(ValueError) as e:
        KPOperator(-1.0, 1.0, 4, 0.0)
    assert_param_error(e, "a", ParameterError)


def test_stop_branch_direction_zero_rejected():
    with pytest.raises(ValueError) as e:
        Stop(1.0).branch(0.0, 0.0, 0)
    assert_param_error(e, "direction", ParameterError)
