"""One JSON encoding of numbers for every file kpverify writes (docs/audit.md, "Numbers in JSON").

A finite float is a JSON number; a non-finite one is the string ``"inf"``, ``"-inf"`` or
``"nan"`` (``null`` is reserved for "not applicable").  Files are written with
``allow_nan=False`` (:func:`dumps`), so a NaN that bypassed :func:`encode` fails loudly
instead of becoming the non-standard literal ``NaN``.  :func:`decode_float` reads a number back.
"""

from __future__ import annotations

import json
import math

import numpy as np

from .errors import ParameterTypeError

#: The strings that stand for the non-finite floats.
TAGS = {"inf": math.inf, "-inf": -math.inf, "nan": math.nan}
EXPECTED = 'a number or one of the strings "inf", "-inf", "nan"'


def encode_float(x: float):
    """``x`` itself if finite, else its tag ``"inf"``, ``"-inf"`` or ``"nan"``."""
    if math.isnan(x):
        return "nan"
    if math.isinf(x):
        return "inf" if x > 0 else "-inf"
    return x


def encode(obj):
    """A copy of ``obj`` that ``json.dumps(allow_nan=False)`` accepts.

    Dicts (keys as strings), lists and tuples are copied recursively; numpy arrays and scalars
    become Python lists and numbers; non-finite floats their tags; ``None``, bools, ints and
    strings stay; anything else becomes ``str(obj)``.
    """
    if isinstance(obj, dict):
        return {str(k): encode(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [encode(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return encode(obj.tolist())
    if isinstance(obj, np.generic):
        return encode(obj.item())
    if isinstance(obj, float):
        return encode_float(obj)
    if obj is None or isinstance(obj, (bool, int, str)):
        return obj
    return str(obj)


def dumps(obj, **kwargs) -> str:
    """``json.dumps(encode(obj), allow_nan=False, **kwargs)``: the text of a file kpverify writes."""
    return json.dumps(encode(obj), allow_nan=False, **kwargs)


def decode_float(x, parameter: str = "value") -> float:
    """A number of a file kpverify wrote, back to float: a JSON number or a tag.

    Anything else (``null`` included) is a ParameterTypeError naming ``parameter``.
    """
    if isinstance(x, str) and x in TAGS:
        return TAGS[x]
    if isinstance(x, (int, float, np.integer, np.floating)) and not isinstance(x, (bool, np.bool_)):
        return float(x)
    raise ParameterTypeError(parameter, EXPECTED, x)


def decode_float_or_nan(x, parameter: str = "value") -> float:
    """:func:`decode_float`, with ``null`` (not applicable, or an older file's NaN) read as NaN."""
    return math.nan if x is None else decode_float(x, parameter)


__all__ = ["EXPECTED", "TAGS", "decode_float", "decode_float_or_nan", "dumps", "encode", "encode_float"]
