"""Rebuilding a curve from the dict written by ``Curve.to_dict``."""

from __future__ import annotations

import inspect

from ..errors import KpverifyError, ParameterError, ParameterTypeError, prefixed
from .base import Curve
from .piecewise_linear import PiecewiseLinear
from .smooth import LogisticCurve, TanhCurve

_KINDS = {"piecewise_linear": PiecewiseLinear, "tanh": TanhCurve, "logistic": LogisticCurve}


def curve_from_dict(data: dict, name: str = "curve") -> Curve:
    """Rebuild a curve written by ``Curve.to_dict`` (callables cannot be rebuilt).

    Errors name the field as ``<name>.<field>`` (``name`` is where the dict sits, e.g.
    ``operator.left``): a missing or unknown field, or a value the constructor rejects.
    """
    if not isinstance(data, dict) or "kind" not in data:
        raise ParameterTypeError(name, "a dict with a 'kind' field", data)
    kind = data["kind"]
    if not isinstance(kind, str) or kind not in _KINDS:
        raise ParameterError(f"{name}.kind", f"one of {sorted(_KINDS)}", kind)
    cls = _KINDS[kind]
    params = list(inspect.signature(cls.__init__).parameters.values())[1:]
    fields = [p.name for p in params]
    for p in params:
        if p.default is inspect.Parameter.empty and p.name not in data:
            raise ParameterError(f"{name}.{p.name}", f"a value (missing field of a {kind!r} curve)")
    for key in data:
        if key != "kind" and key not in fields:
            raise ParameterError(f"{name}.{key}", f"only the fields {fields} in a {kind!r} curve", data[key])
    args = {k: v for k, v in data.items() if k != "kind"}
    try:
        return cls(**args)
    except KpverifyError as exc:
        raise prefixed(exc, name) from None
