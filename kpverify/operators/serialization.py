"""``operator_from_dict``: the inverse of every operator's ``to_dict``."""

from __future__ import annotations

import math

from ..curves import curve_from_dict
from ..curves.serialization import MAX_CURVE_MAGNITUDE
from ..errors import KpverifyError, ParameterError, ParameterTypeError, prefixed
from .base import HysteresisOperator
from .generalized_play import GeneralizedPlay, Play, SaturatedPlay
from .msma import MSMAModel
from .parallel import KPHysteron, KPOperator, ParallelPlays, PrandtlIshlinskii
from .stop import Stop


def _generalized_play(d: dict, name: str) -> GeneralizedPlay:
    return GeneralizedPlay(curve_from_dict(d["left"], f"{name}.left"), curve_from_dict(d["right"], f"{name}.right"),
                           **_strict(d, name))


def _parallel(d: dict, name: str) -> ParallelPlays:
    elements = d["elements"]
    if not isinstance(elements, (list, tuple)):
        raise ParameterTypeError(f"{name}.elements", "a list of operator dicts", elements)
    return ParallelPlays(
        [operator_from_dict(e, f"{name}.elements[{i}]") for i, e in enumerate(elements)],
        d["weights"],
        d.get("linear_slope", 0.0),
        d.get("offset", 0.0),
        **_strict(d, name),
    )


def _strict(d: dict, name: str = "operator") -> dict:
    if "strict" not in d:
        return {}
    if not isinstance(d["strict"], bool):
        raise ParameterTypeError(f"{name}.strict", "true or false", d["strict"])
    return {"strict": d["strict"]}


_FIELDS = {
    "generalized_play": ({"left", "right"}, _generalized_play),
    "play": ({"a"}, lambda d, nm: Play(d["a"], **_strict(d, nm))),
    "saturated_play": (
        {"a", "lower", "upper"},
        lambda d, nm: SaturatedPlay(d["a"], d["lower"], d["upper"], d.get("slope", 1.0), **_strict(d, nm)),
    ),
    "stop": ({"a"}, lambda d, nm: Stop(d["a"], **_strict(d, nm))),
    "kp_hysteron": ({"s1", "s2", "a"}, lambda d, nm: KPHysteron(d["s1"], d["s2"], d["a"], **_strict(d, nm))),
    "parallel_plays": ({"elements", "weights"}, _parallel),
    "prandtl_ishlinskii": (
        {"widths", "weights"},
        lambda d, nm: PrandtlIshlinskii(
            d["widths"], d["weights"], d.get("linear_slope", 0.0), d.get("saturations"), **_strict(d, nm)
        ),
    ),
    "kp_operator": (
        {"s_min", "s_max", "n", "a"},
        lambda d, nm: KPOperator(d["s_min"], d["s_max"], d["n"], d["a"], d.get("weights"), **_strict(d, nm)),
    ),
    "msma": (set(), lambda d, nm: MSMAModel(**{k: d[k] for k in ("widths", "slopes", "lowers") if k in d},
                                           **_strict(d, nm))),
}

_OPTIONAL = {
    "saturated_play": {"slope"},
    "parallel_plays": {"linear_slope", "offset"},
    "prandtl_ishlinskii": {"linear_slope", "saturations"},
    "kp_operator": {"weights"},
    "msma": {"widths", "slopes", "lowers"},
}

#: Every ``kind`` that ``operator_from_dict`` rebuilds.
OPERATOR_KINDS = tuple(sorted(_FIELDS))


def operator_from_dict(data: dict, name: str = "operator") -> HysteresisOperator:
    """Rebuild an operator written by its ``to_dict`` (curves through ``curve_from_dict``).

    Errors name the field as ``<name>.<field>`` (``operator.a``, ``operator.left.x``,
    ``operator.elements[0].a``).
    """
    if not isinstance(data, dict) or "kind" not in data:
        raise ParameterTypeError(name, "a dict with a 'kind' field", data)
    _check_magnitudes(data, name)
    kind = data["kind"]
    if not isinstance(kind, str) or kind not in _FIELDS:
        raise ParameterError(f"{name}.kind", f"one of {list(OPERATOR_KINDS)}", kind)
    required, build = _FIELDS[kind]
    allowed = required | _OPTIONAL.get(kind, set()) | {"kind", "strict"}
    missing = sorted(required - set(data))
    if missing:
        raise ParameterTypeError(f"{name}.{missing[0]}", f"a value (a field of a {kind!r} operator: "
                                 f"{sorted(required)})", "nothing (missing field)")
    extra = [k for k in data if k not in allowed]
    if extra:
        raise ParameterTypeError(f"{name}.{extra[0]}", f"a known field of a {kind!r} operator (one of "
                                 f"{sorted(allowed)})", "an unknown field")
    try:
        return build(data, name)
    except KpverifyError as exc:
        raise prefixed(exc, name) from None


def _check_magnitudes(node, path: str) -> None:
    """ParameterError naming the field of the first number above MAX_CURVE_MAGNITUDE in an operator's dict:
    its widths, levels and knots become curve knots, which the plays step 1.0 beyond (|x| << 2**53)."""
    stack = [(node, path)]
    while stack:
        value, where = stack.pop()
        if isinstance(value, dict):
            stack.extend((v, f"{where}.{k}") for k, v in value.items())
        elif isinstance(value, list):
            if value and all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in value):
                for i, v in enumerate(value):
                    if _too_big(v):
                        raise ParameterError(where, f"entries of magnitude at most {MAX_CURVE_MAGNITUDE:g} in an "
                                             "operator", f"{_shown(v)} at index {i}")
            else:
                stack.extend((v, f"{where}[{i}]") for i, v in enumerate(value))
        elif isinstance(value, (int, float)) and not isinstance(value, bool) and _too_big(value):
            raise ParameterError(where, f"a number of magnitude at most {MAX_CURVE_MAGNITUDE:g} in an operator",
                                 _shown(value))


def _shown(v) -> str:
    return f"{float(v):g}" if abs(v) < 1e308 else "a huge integer"


def _too_big(v) -> bool:
    """|v| above the limit; NaN and inf are left to the constructors (which say "finite")."""
    return abs(v) > MAX_CURVE_MAGNITUDE and not (isinstance(v, float) and not math.isfinite(v))
