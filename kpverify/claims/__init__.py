"""The registry of claims: every statement of the paper and every step its proofs lean on.

``CLAIMS`` maps ``"<id>.<variant>"`` to a ``Claim``; modules are one per theorem.
"""

from __future__ import annotations

import importlib

from ..errors import ParameterError
from .base import VARIANTS, Claim, Evaluation

_MODULES = [
    "lipschitz_estimate",
    "existence_uniqueness",
    "boundedness",
    "constant_input",
    "convergent_input",
    "periodic",
    "error_bound",
    "numerical_section",
]


def _optional(module: str):
    try:
        return importlib.import_module(module, __name__)
    except ModuleNotFoundError as exc:
        if exc.name == f"{__name__}{module}":
            return None  # not written yet
        raise


def _load() -> tuple[dict[str, Claim], dict]:
    out: dict[str, Claim] = {}
    theorems: dict = {}
    for name in _MODULES:
        mod = _optional(f".{name}")
        if mod is None:
            continue
        readings = _optional(f".{name}.readings")
        extra = list(getattr(readings, "STRONGEST", ())) if readings else []
        for claim in [*mod.CLAIMS, *extra]:
            if claim.key in out:
                raise RuntimeError(f"duplicate claim key {claim.key}")
            out[claim.key] = claim
        for th in getattr(readings, "THEOREMS", ()) if readings else ():
            theorems[th.id] = th
    return out, theorems


#: claim key -> claim; READINGS: claim id -> ``readings.TheoremReadings`` (docs/readings.md)
CLAIMS, READINGS = _load()


def get_claims(ids=None, extra=()) -> list[Claim]:
    """Claims whose id (or id.variant) is in ``ids``; all when ids is None.

    ``extra``: further claims (e.g. from ``user_file.load_claims_file``), searched with the
    registered ones; a key both registered and extra is an error.
    """
    pool = dict(CLAIMS)
    for c in extra:
        if c.key in pool:
            raise ParameterError("claims_file", "claims whose keys differ from the registered ones", c.key)
        pool[c.key] = c
    if not ids:
        return list(pool.values())
    known_ids = {c.id for c in pool.values()}
    out = []
    for i in ids:
        if i in pool:
            out.append(pool[i])
        elif i in known_ids:
            out.extend(c for c in pool.values() if c.id == i)
        else:
            raise ParameterError("claims", f"claim ids among {sorted(known_ids)}", i)
    return out


__all__ = ["CLAIMS", "READINGS", "Claim", "Evaluation", "VARIANTS", "get_claims"]
