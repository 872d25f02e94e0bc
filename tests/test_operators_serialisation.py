"""Hysteresis operators: to_dict/from_dict round trips for every kind, rejected descriptions, and
the python examples of docs/operators.md.  Shared strategies: test_operators.py.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from kpverify import ParallelPlays, ParameterError, ParameterTypeError, Play, Stop, operator_from_dict
from kpverify.operators import OPERATOR_KINDS

from test_operators import (  # the shared strategies and helpers (pytest puts tests/ on sys.path)
    FIXED_OPERATORS,
    SETTINGS,
    assert_param_error,
    generalized_plays,
    parallel_plays,
)


# --- serialisation ------------------------------------------------------------------


@pytest.mark.parametrize("op", FIXED_OPERATORS + [Play(0.5, strict=True), Stop(1.0, strict=True)])
def test_round_trip_fixed(op):
    d = op.to_dict()
    op2 = operator_from_dict(d)
    assert type(op2) is type(op) and op2.to_dict() == d
    u = np.linspace(-3, 8, 57) * np.sin(np.linspace(0, 9, 57))
    np.testing.assert_array_equal(op2.apply(u), op.apply(u))


@SETTINGS
@given(st.one_of(generalized_plays(), parallel_plays()))
def test_round_trip_random(op):
    d = op.to_dict()
    op2 = operator_from_dict(d)
    assert op2.to_dict() == d
    u = np.linspace(-5, 5, 23)
    np.testing.assert_array_equal(op2.apply(u), op.apply(u))


def test_every_kind_round_trips_and_from_dict_classmethod():
    kinds = {op.to_dict()["kind"] for op in FIXED_OPERATORS}
    kinds |= {ParallelPlays([Play(1.0)], [1.0]).to_dict()["kind"]}
    assert kinds == set(OPERATOR_KINDS)
    assert isinstance(Play.from_dict(Play(0.3).to_dict()), Play)
    with pytest.raises(ValueError) as e:
        Play.from_dict(Stop(1.0).to_dict())
    assert_param_error(e, "kind", ParameterError)


def test_operator_from_dict_rejects_bad_descriptions():
    with pytest.raises(ValueError) as e:
        operator_from_dict({"kind": "preisach"})
    assert_param_error(e, "operator.kind", ParameterError)
    with pytest.raises(TypeError) as e:
        operator_from_dict({"kind": "play"})
    assert_param_error(e, "operator.a", ParameterTypeError)  # the missing field, by its path
    with pytest.raises(TypeError) as e:
        operator_from_dict({"kind": "play", "a": 1.0, "b": 2.0})
    assert_param_error(e, "operator.b", ParameterTypeError)  # the unknown field, by its path
    with pytest.raises(TypeError) as e:
        operator_from_dict("play")
    assert_param_error(e, "operator", ParameterTypeError)


def test_docs_examples_run():
    """Every python block of docs/operators.md runs and its assertions hold."""
    import pathlib
    import re

    doc = pathlib.Path(__file__).resolve().parents[1] / "docs" / "operators.md"
    blocks = re.findall(r"```python\n(.*?)```", doc.read_text(), re.S)
    assert len(blocks) >= 8
    for i, block in enumerate(blocks):
        exec(compile(block, f"{doc.name}[{i}]", "exec"), {})
