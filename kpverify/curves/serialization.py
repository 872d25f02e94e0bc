"""Rebuilding a curve from the dict written by ``Curve.to_dict``."""

from __future__ import annotations

import inspect

import numpy as np

from ..errors import KpverifyError, ParameterError, ParameterTypeError, prefixed
from .base import Curve
from .piecewise_linear import PiecewiseLinear
from .smooth import LogisticCurve, TanhCurve

_KINDS = {"piecewise_linear": PiecewiseLinear, "tanh": TanhCurve, "logistic": LogisticCurve}


#: Most knots of a piecewise-linear curve read from a file (docs/errors.md, "Limits").
MAX_FILE_KNOTS = 2000
#: Largest knot or value of a curve read from a file: the plays' branches step 1.0 beyond the last knot
#: and extend the knots by their span, which needs unit steps to be resolved (|x| << 2**53).
MAX_CURVE_MAGNITUDE = 1e12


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
    for key in ("x", "y"):  # refused before they are read: the solver's cost grows with the knots it crosses
        if isinstance(args.get(key), list) and len(args[key]) > MAX_FILE_KNOTS:
            raise ParameterError(f"{name}.{key}", f"at most {MAX_FILE_KNOTS} knots in a curve of a file",
                                 f"{len(args[key])} knots")
    try:
        curve = cls(**args)
    except KpverifyError as exc:
        raise prefixed(exc, name) from None
    for key in ("x", "y"):  # the operators extend a curve's knots beyond its last ones: leave them headroom
        values = getattr(curve, key, None)
        if isinstance(values, np.ndarray) and values.size and np.max(np.abs(values)) > MAX_CURVE_MAGNITUDE:
            i = int(np.argmax(np.abs(values)))
            raise ParameterError(f"{name}.{key}", f"entries of magnitude at most {MAX_CURVE_MAGNITUDE:g} in a curve",
                                 f"{values[i]:g} at index {i}")
    return curve
