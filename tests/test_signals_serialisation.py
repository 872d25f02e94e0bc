"""Tests of kpverify.signals: to_dict / signal_from_dict round trips, equality, ``a + b``, callables."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from hypothesis import given

from kpverify.errors import ParameterError, ParameterTypeError
from kpverify.signals import CallableSignal, Constant, Signal, Sine, Step, Sum, signal_from_dict

from test_signals_support import CALLABLE, CALLABLE_P, HYP, any_signal, smooth_func  # pytest puts tests/ on sys.path

pytestmark = pytest.mark.filterwarnings("error::RuntimeWarning")


# ---------------------------------------------------------------------------------------------
# serialisation, equality, algebra
# ---------------------------------------------------------------------------------------------
@HYP
@given(any_signal)
def test_to_dict_round_trip(s):
    d = s.to_dict()
    d2 = json.loads(json.dumps(d, allow_nan=False))
    s2 = signal_from_dict(d2)
    assert s2 == s and type(s2) is type(s) and hash(s2) == hash(s)
    t = np.linspace(0, 5, 7)
    np.testing.assert_array_equal(s2(t), s(t))
    assert repr(s).startswith(type(s).__name__)


def test_add_and_equality():
    a, b = Sine(1, 1, 1), Step(2, 0.1)
    s = a + b + 2.0
    assert isinstance(s, Sum) and len(s.terms) == 3 and s.terms[2] == Constant(2.0)
    assert (1.0 + a).terms[0] == Constant(1.0)
    assert sum([a, b]) == Sum([Constant(0), a, b])
    assert s(0.5) == pytest.approx(a(0.5) + b(0.5) + 2.0, abs=1e-15)
    assert a != b and a == Sine(1, 1, 1) and a != Sine(1, 1, 2)
    with pytest.raises(ParameterTypeError) as e:
        a + "x"
    assert e.value.parameter == "other"
    assert isinstance(a, Signal)


def test_callable_signal():
    c = CALLABLE
    d = c.to_dict()
    assert d["kind"] == "callable" and d["name"] == "smooth" and d["lipschitz"] == 3.8 and d["bounds"] == [-2.0, 2.0]
    json.dumps(d, allow_nan=False)
    with pytest.raises(ParameterError) as e:
        signal_from_dict(d)
    assert e.value.parameter == "kind" and "callable" in str(e.value)
    assert c(1.0) == smooth_func(1.0)
    assert c == CALLABLE and c != CallableSignal(lambda t: smooth_func(t), 3.8, bounds=(-2.0, 2.0), name="smooth",
                                                 check_resolution=1e-2)
    # scalar-only callables are evaluated point by point
    m = CallableSignal(math.sin, 1.0, check_resolution=1e-2)
    assert not m._vectorized and np.allclose(m(np.array([0.5, 1.0])), np.sin([0.5, 1.0]), atol=1e-16)
    assert c._vectorized
    assert CALLABLE_P.period == math.pi
