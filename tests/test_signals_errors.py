"""Tests of kpverify.signals on bad input: every error names the parameter and what was expected."""

from __future__ import annotations

import math

import numpy as np
import pytest

from kpverify.errors import ParameterError, ParameterTypeError
from kpverify.signals import (
    CallableSignal,
    Constant,
    PiecewiseLinearSignal,
    SaturatingBurst,
    Sine,
    Step,
    Sum,
    signal_from_dict,
)

from test_signals_support import CALLABLE, FIG4, PL, periodic_func  # pytest puts tests/ on sys.path

pytestmark = pytest.mark.filterwarnings("error::RuntimeWarning")


# ---------------------------------------------------------------------------------------------
# bad inputs
# ---------------------------------------------------------------------------------------------
def _raises(exc, param, fn, *args, **kw):
    with pytest.raises(exc) as e:
        fn(*args, **kw)
    assert e.value.parameter == param, (e.value.parameter, param, str(e.value))
    assert param in str(e.value) and "expected" in str(e.value)


@pytest.mark.parametrize("bad", [math.nan, math.inf, -math.inf])
def test_non_finite_parameters(bad):
    _raises(ParameterError, "value", Constant, bad)
    _raises(ParameterError, "value", Step, bad, 0.1)
    _raises(ParameterError, "t0", Step, 1.0, bad)
    _raises(ParameterError, "rise", Step, 1.0, 0.1, bad)
    _raises(ParameterError, "initial", Step, 1.0, 0.1, 0.0, bad)
    _raises(ParameterError, "offset", Sine, bad, 1, 1)
    _raises(ParameterError, "amplitude", Sine, 0, bad, 1)
    _raises(ParameterError, "omega", Sine, 0, 1, bad)
    _raises(ParameterError, "phase", Sine, 0, 1, 1, bad)
    _raises(ParameterError, "hz", Sine.from_hz, 0, 1, bad)
    args = dict(a1=2.0, a2=0.1, n=4.0, h=0.2, sigma=0.1, mu=0.3, omega=100.0)
    for k in args:
        _raises(ParameterError, k, SaturatingBurst, **{**args, k: bad})
    _raises(ParameterError, "values", PiecewiseLinearSignal, [0, 1], [0, bad])
    _raises(ParameterError, "t", PiecewiseLinearSignal, [0, bad], [0, 1])
    _raises(ParameterError, "period", PiecewiseLinearSignal, [0, 1], [0, 0], period=bad)
    _raises(ParameterError, "lipschitz", CallableSignal, np.sin, bad)


@pytest.mark.parametrize("bad", ["1.0", None, True, [1.0], object()])
def test_wrong_types(bad):
    _raises(ParameterTypeError, "value", Constant, bad)
    _raises(ParameterTypeError, "t0", Step, 1.0, bad)
    _raises(ParameterTypeError, "omega", Sine, 0, 1, bad)
    _raises(ParameterTypeError, "sigma", SaturatingBurst, 2, 0.1, 4, 0.2, bad, 0.3, 100)
    _raises(ParameterTypeError, "lipschitz", CallableSignal, np.sin, bad)


def test_inadmissible_values():
    _raises(ParameterError, "t0", Step, 1.0, -0.1)
    _raises(ParameterError, "rise", Step, 1.0, 0.1, -1.0)
    _raises(ParameterError, "omega", Sine, 0, 1, 0.0)
    _raises(ParameterError, "omega", Sine, 0, 1, -2.0)
    _raises(ParameterError, "hz", Sine.from_hz, 0, 1, 0.0)
    _raises(ParameterError, "n", SaturatingBurst, 2, 0.1, 0.0, 0.2, 0.1, 0.3, 100)
    _raises(ParameterError, "h", SaturatingBurst, 2, 0.1, 4, -0.2, 0.1, 0.3, 100)
    _raises(ParameterError, "sigma", SaturatingBurst, 2, 0.1, 4, 0.2, 0.0, 0.3, 100)
    _raises(ParameterError, "omega", SaturatingBurst, 2, 0.1, 4, 0.2, 0.1, 0.3, -1)


def test_piecewise_linear_errors():
    _raises(ParameterError, "t", PiecewiseLinearSignal, [0.5, 1.0], [0, 1])
    _raises(ParameterError, "t", PiecewiseLinearSignal, [0.0, 1.0, 1.0], [0, 1, 2])
    _raises(ParameterError, "t", PiecewiseLinearSignal, [0.0, 2.0, 1.0], [0, 1, 2])
    _raises(ParameterError, "values", PiecewiseLinearSignal, [0.0, 1.0], [0, 1, 2])
    _raises(ParameterError, "t", PiecewiseLinearSignal, [], [])
    _raises(ParameterError, "period", PiecewiseLinearSignal, [0.0, 1.0], [0, 0], period=2.0)
    _raises(ParameterError, "period", PiecewiseLinearSignal, [0.0], [0], period=1.0)
    _raises(ParameterError, "values", PiecewiseLinearSignal, [0.0, 1.0], [0, 1], period=1.0)
    _raises(ParameterTypeError, "t", PiecewiseLinearSignal, ["0", "1"], [0, 1])
    _raises(ParameterTypeError, "values", PiecewiseLinearSignal, [0, 1], [True, False])
    _raises(ParameterTypeError, "t", PiecewiseLinearSignal, 3.0, [0])
    _raises(ParameterTypeError, "t", PiecewiseLinearSignal, [[0, 1]], [[0, 1]])


def test_sum_errors():
    _raises(ParameterError, "terms", Sum, [])
    _raises(ParameterTypeError, "terms[1]", Sum, [Constant(1), 2.0])
    _raises(ParameterTypeError, "terms", Sum, Constant(1))
    _raises(ParameterTypeError, "terms", Sum, 5)


def test_callable_errors():
    _raises(ParameterTypeError, "func", CallableSignal, 3.0, 1.0)
    _raises(ParameterError, "func", CallableSignal, lambda t: math.nan if t > 5 else 0.0, 1.0, check_resolution=0.1)
    _raises(ParameterError, "func", CallableSignal, lambda t: 1.0 / (t - 2.0) if t != 2.0 else math.inf, 1e9,
            check_resolution=0.5)
    _raises(ParameterError, "func", CallableSignal, lambda t: math.log(t - 1.0), 10.0, check_resolution=0.1)
    _raises(ParameterTypeError, "func", CallableSignal, lambda t: "x", 1.0, check_resolution=0.1)
    _raises(ParameterError, "lipschitz", CallableSignal, lambda t: np.sin(3 * t), 2.0, check_resolution=1e-2)
    _raises(ParameterError, "bounds", CallableSignal, np.sin, 1.0, bounds=(-0.5, 0.5), check_resolution=1e-2)
    _raises(ParameterError, "bounds", CallableSignal, np.sin, 1.0, bounds=(1.0, -1.0))
    _raises(ParameterTypeError, "bounds", CallableSignal, np.sin, 1.0, bounds=1.0)
    _raises(ParameterError, "period", CallableSignal, np.sin, 1.0, period=3.0, check_resolution=1e-2)
    _raises(ParameterError, "period", CallableSignal, np.sin, 1.0, period=-1.0)
    _raises(ParameterError, "limit", CallableSignal, np.sin, 1.0, limit=math.nan)
    _raises(ParameterTypeError, "name", CallableSignal, np.sin, 1.0, name=3)
    _raises(ParameterError, "check_horizon", CallableSignal, np.sin, 1.0, check_horizon=0.0)
    _raises(ParameterError, "check_resolution", CallableSignal, np.sin, 1.0, check_resolution=1e-9)
    _raises(ParameterError, "breakpoints", CallableSignal, np.sin, 1.0, breakpoints=[-1.0])
    _raises(ParameterError, "breakpoints", CallableSignal, periodic_func, 1.0, period=math.pi, breakpoints=[4.0],
            check_resolution=0.1)
    # a callable that becomes non-finite beyond the check horizon is caught on evaluation
    c = CallableSignal(lambda t: 0.0 if t < 20 else math.nan, 1.0, check_resolution=0.1)
    _raises(ParameterError, "func", c, 25.0)


@pytest.mark.parametrize("s", [Constant(1), Step(2, 0.1), Sine(1, 1, 1), FIG4, PL, CALLABLE, Sine(1, 1, 1) + PL])
def test_bad_time_arguments(s):
    for bad in (math.nan, math.inf, -1.0, [0.0, math.nan], np.array([1.0, -2.0])):
        _raises(ParameterError, "t", s, bad)
        _raises(ParameterError, "t", s.derivative, bad)
    for bad in ("1.0", True, None, ["a"]):
        _raises(ParameterTypeError, "t", s, bad)
    _raises(ParameterError, "t0", s.integral, -1.0, 1.0)
    _raises(ParameterError, "t0", s.integral, math.nan, 1.0)
    _raises(ParameterError, "t1", s.integral, 2.0, 1.0)
    _raises(ParameterError, "t1", s.integral, 0.0, math.inf)
    _raises(ParameterError, "t1", s.exp_integral, 0.0, math.nan, 1.0)
    _raises(ParameterError, "lam", s.exp_integral, 0.0, 1.0, -1.0)
    _raises(ParameterError, "lam", s.exp_integral, 0.0, 1.0, math.inf)
    _raises(ParameterTypeError, "lam", s.exp_integral, 0.0, 1.0, "1")
    _raises(ParameterTypeError, "t1", s.exp_integral, 0.0, "1", 1.0)
    _raises(ParameterError, "t1", s.lipschitz_on, 1.0, 0.5)
    _raises(ParameterError, "t1", s.breakpoints, 1.0, 0.5)
    _raises(ParameterError, "t", s.next_breakpoint, -1.0)


def test_signal_from_dict_errors():
    _raises(ParameterTypeError, "d", signal_from_dict, [("kind", "constant")])
    _raises(ParameterError, "kind", signal_from_dict, {"value": 1.0})
    _raises(ParameterTypeError, "kind", signal_from_dict, {"kind": 3})
    _raises(ParameterError, "kind", signal_from_dict, {"kind": "square_wave"})
    _raises(ParameterError, "value", signal_from_dict, {"kind": "constant"})
    _raises(ParameterError, "omega", signal_from_dict, {"kind": "sine", "offset": 1, "amplitude": 1})
    _raises(ParameterError, "colour", signal_from_dict, {"kind": "constant", "value": 1, "colour": "red"})
    _raises(ParameterTypeError, "value", signal_from_dict, {"kind": "constant", "value": "1"})
    _raises(ParameterTypeError, "t", signal_from_dict, {"kind": "piecewise_linear", "t": "01", "values": [0, 1]})
    _raises(ParameterTypeError, "values", signal_from_dict, {"kind": "piecewise_linear", "t": [0, 1],
                                                             "values": [0, "1"]})
    _raises(ParameterTypeError, "terms", signal_from_dict, {"kind": "sum", "terms": {"kind": "constant"}})
    good = Sum([Constant(1), Sine(0, 1, 2)]).to_dict()
    good["terms"][1]["omega"] = -1.0
    _raises(ParameterError, "terms[1].omega", signal_from_dict, good)
    good["terms"][1] = {"kind": "callable"}
    _raises(ParameterError, "terms[1].kind", signal_from_dict, good)
