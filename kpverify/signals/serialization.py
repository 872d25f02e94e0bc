"""``signal_from_dict``: rebuild a signal from its ``to_dict()``."""

from __future__ import annotations

from collections.abc import Mapping, Sequence

from ..errors import ParameterError, ParameterTypeError, renamed
from .base import Signal
from .callable_signal import CallableSignal
from .constant import Constant
from .piecewise_linear import PiecewiseLinearSignal
from .saturating_burst import SaturatingBurst
from .sine import Sine
from .sine_train import SineTrain
from .step import Step
from .sum import MAX_SUM_DEPTH, Sum


_SCHEMA: dict[str, tuple[type, tuple[str, ...], tuple[str, ...]]] = {
    "constant": (Constant, ("value",), ()),
    "step": (Step, ("value", "t0"), ("rise", "initial")),
    "sine": (Sine, ("offset", "amplitude", "omega"), ("phase",)),
    "sine_train": (SineTrain, ("offset", "amplitude", "omega", "decay"), ("chirp", "half_periods")),
    "saturating_burst": (SaturatingBurst, ("a1", "a2", "n", "h", "sigma", "mu", "omega"), ()),
    "piecewise_linear": (PiecewiseLinearSignal, ("t", "values"), ("period",)),
    "sum": (Sum, ("terms",), ()),
}


def signal_from_dict(d, _depth: int = 1) -> Signal:
    """Rebuild a signal from ``Signal.to_dict()`` output.

    Raises ParameterTypeError when ``d`` is not a dict or a field has the wrong type,
    ParameterError for an unknown ``kind``, a missing or unexpected field, or a kind
    that cannot be rebuilt (``callable``).
    """
    if not isinstance(d, Mapping):
        raise ParameterTypeError("d", "a dict with a 'kind' field", d)
    if "kind" not in d:
        raise ParameterError("kind", "a 'kind' field in the signal dict", sorted(d))
    kind = d["kind"]
    if not isinstance(kind, str):
        raise ParameterTypeError("kind", "a string", kind)
    if kind == CallableSignal.kind:
        raise ParameterError("kind", "a rebuildable signal kind: a 'callable' signal wraps a Python function that "
                             "a dict does not contain; construct CallableSignal(func, ...) again", kind)
    if kind not in _SCHEMA:
        raise ParameterError("kind", f"one of {sorted(_SCHEMA)}", kind)
    cls, required, optional = _SCHEMA[kind]
    for f in required:
        if f not in d:
            raise ParameterError(f, f"a '{f}' field in a {kind!r} signal dict", None)
    for f in d:
        if f != "kind" and f not in required and f not in optional:
            raise ParameterError(str(f), f"only the fields {list(required + optional)} in a {kind!r} signal dict",
                                 d[f])
    if kind == "sum":
        if _depth == 1 and _sum_depth(d) > MAX_SUM_DEPTH:  # said before descending (no RecursionError)
            raise ParameterError("terms", f"sums nested at most {MAX_SUM_DEPTH} deep", f"deeper than {MAX_SUM_DEPTH}")
        terms = d["terms"]
        if isinstance(terms, (str, bytes, Mapping)) or not isinstance(terms, Sequence):
            raise ParameterTypeError("terms", "a list of signal dicts", terms)
        built = []
        for i, td in enumerate(terms):
            try:
                built.append(signal_from_dict(td, _depth + 1))
            except (ParameterError, ParameterTypeError) as exc:
                raise renamed(exc, f"terms[{i}].{exc.parameter}") from exc
        return Sum(built)
    kwargs = {f: d[f] for f in required + optional if f in d}
    if kind == "piecewise_linear" and kwargs.get("period") is None:
        kwargs.pop("period", None)
    return cls(**kwargs)


def _sum_depth(d) -> int:
    """How deep sums nest in the dict ``d`` (iterative: a file nested thousands deep is measured, not recursed)."""
    deepest, stack = 0, [(d, 1)]
    while stack:
        node, depth = stack.pop()
        if isinstance(node, Mapping) and node.get("kind") == "sum":
            deepest = max(deepest, depth)
            if depth > MAX_SUM_DEPTH:
                break
            terms = node.get("terms")
            if isinstance(terms, Sequence) and not isinstance(terms, (str, bytes)):
                stack.extend((t, depth + 1) for t in terms)
    return deepest
