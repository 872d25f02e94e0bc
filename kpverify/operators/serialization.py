"""``operator_from_dict``: the inverse of every operator's ``to_dict``."""

from __future__ import annotations

from ..curves import curve_from_dict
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
    kind = data["kind"]
    if not isinstance(kind, str) or kind not in _FIELDS:
        raise ParameterError(f"{name}.kind", f"one of {list(OPERATOR_KINDS)}", kind)
    required, build = _FIELDS[kind]
    allowed = required | _OPTIONAL.get(kind, set()) | {"kind", "strict"}
    missing = sorted(required - set(data))
    if missing:
        raise ParameterTypeError(f"{name} ({kind})", f"the fields {sorted(required)}", f"missing {missing}")
    extra = sorted(set(data) - allowed)
    if extra:
        raise ParameterTypeError(f"{name} ({kind})", f"only the fields {sorted(allowed)}", f"unknown {extra}")
    try:
        return build(data, name)
    except KpverifyError as exc:
        raise prefixed(exc, name) from None
