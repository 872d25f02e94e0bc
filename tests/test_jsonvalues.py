"""kpverify.jsonvalues: the one JSON encoding of numbers in every file kpverify writes.

A non-finite float is the string "inf", "-inf" or "nan", null means "not applicable", and
files are written with allow_nan=False.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from kpverify.errors import ParameterTypeError
from kpverify.io import write_json_atomic
from kpverify.jsonvalues import TAGS, decode_float, decode_float_or_nan, dumps, encode


def _same(a: float, b: float) -> bool:
    return (math.isnan(a) and math.isnan(b)) or a == b


@pytest.mark.parametrize("x", [0.0, -0.0, 1.5, -2.25e-300, 1e308, 5e-324, math.inf, -math.inf, math.nan, 3, -7])
def test_round_trip_of_one_number(x):
    text = dumps(x)
    back = decode_float(json.loads(text))
    assert _same(back, float(x)) and math.copysign(1.0, back) == math.copysign(1.0, float(x))
    assert "NaN" not in text and "Infinity" not in text


def test_the_tags():
    assert encode([math.inf, -math.inf, math.nan]) == ["inf", "-inf", "nan"]
    assert set(TAGS) == {"inf", "-inf", "nan"}
    assert decode_float("inf") == math.inf and decode_float("-inf") == -math.inf and math.isnan(decode_float("nan"))


def test_nested_numpy():
    doc = {"a": np.float64(0.1), "b": np.array([[1.0, np.nan], [np.inf, -np.inf]]), "c": (np.int64(3), np.bool_(True)),
           "d": [{"e": np.float32(0.5)}, None, "text", False], 7: np.array(2.0), "f": np.array([], float)}
    got = encode(doc)
    assert got == {"a": 0.1, "b": [[1.0, "nan"], ["inf", "-inf"]], "c": [3, True],
                   "d": [{"e": 0.5}, None, "text", False], "7": 2.0, "f": []}
    assert type(got["a"]) is float and type(got["c"][0]) is int and type(got["c"][1]) is bool
    assert json.loads(dumps(doc)) == got
    assert encode(got) == got  # idempotent: encoding an encoded document changes nothing


def test_floats_keep_every_bit():
    xs = np.random.default_rng(0).standard_normal(200) * 10.0 ** np.arange(-100, 100)
    back = [decode_float(v) for v in json.loads(dumps(xs))]
    assert np.array_equal(np.asarray(back), xs)


def test_null_is_not_a_number_but_may_mean_nan():
    with pytest.raises(ParameterTypeError, match=r"^value: expected a number or one of"):
        decode_float(None)
    assert math.isnan(decode_float_or_nan(None)) and decode_float_or_nan("inf") == math.inf


@pytest.mark.parametrize("bad", ["Infinity", "NaN", "INF", " inf", "1.5", "", True, [1.0], {"x": 1}])
def test_decode_rejects_anything_else(bad):
    with pytest.raises(ParameterTypeError) as info:
        decode_float(bad, "evaluation.lhs")
    assert info.value.parameter == "evaluation.lhs" and isinstance(info.value, TypeError)


def test_files_hold_tags_not_literals(tmp_path):
    path = tmp_path / "doc.json"
    write_json_atomic(path, {"x": math.nan, "y": [np.inf], "z": None})
    text = path.read_text()
    assert json.loads(text) == {"x": "nan", "y": ["inf"], "z": None} and "NaN" not in text and "Infinity" not in text


def test_allow_nan_false_really_refuses_a_stray_nan(monkeypatch, tmp_path):
    """A NaN that slipped past the encoder stops the write instead of becoming the literal NaN."""
    import kpverify.jsonvalues as jv

    monkeypatch.setattr(jv, "encode", lambda obj: obj)  # as if the encoder had missed it
    with pytest.raises(ValueError, match="not JSON compliant"):
        jv.dumps({"x": [1.0, math.nan]})
    with pytest.raises(ValueError, match="not JSON compliant"):
        write_json_atomic(tmp_path / "doc.json", {"x": math.inf})
    assert not (tmp_path / "doc.json").exists()


def test_unknown_objects_become_strings():
    from pathlib import PurePosixPath

    assert encode({"p": PurePosixPath("a/b")}) == {"p": "a/b"}


def test_sweep_files_use_the_tags_and_a_resume_reads_them_back(tmp_path):
    from kpverify.sweep import SweepGrid, SweepResult, check_settings, sweep_json
    from kpverify.sweep.checkpoint import CHECKPOINT_NAME, SweepCheckpoint, load_checkpoint

    grid, settings = SweepGrid([1.0], [10.0], [1.0]), check_settings()
    rec = {"hz": 1.0, "K": 10.0, "A": 1.0, "omega": 2 * math.pi, "max_abs_e": 0.5, "max_abs_e_error": math.inf,
           "settled": False, "order": None, "periods": 5, "residual": math.nan, "tol": None, "reason": "x", "error": None}
    point = json.loads(sweep_json(SweepResult(grid, settings, [rec], {})))["points"][0]
    assert point["max_abs_e_error"] == "inf" and point["residual"] == "nan" and point["error"] is None
    SweepCheckpoint(tmp_path, grid, settings, {0: (rec, 1.25, None)}).write()
    assert "NaN" not in (tmp_path / CHECKPOINT_NAME).read_text()
    _, _, completed = load_checkpoint(tmp_path)
    back, wall, cpu = completed[0]
    assert back["max_abs_e_error"] == math.inf and math.isnan(back["residual"]) and wall == 1.25 and cpu is None
    assert {k: v for k, v in back.items() if k != "residual"} == {k: v for k, v in rec.items() if k != "residual"}
