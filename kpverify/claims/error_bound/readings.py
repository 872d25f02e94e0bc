"""The readings of the error-bound theorem (arXiv:2603.03891): which constant H is (docs/readings.md)."""

from __future__ import annotations

from ..readings import Reading, TheoremReadings

_FOLLOWS = ("holds (follows)", "the bound grows with H and sup gamma_l >= sup_t H(u(t)): it follows from the "
            "reading the claim tests, with the smallest H the premise allows")


def _h_readings(key: str) -> list:
    return [
        Reading("H", "H: any bound", "H is any constant with 0 <= H(u(t)) <= H; the claim tests the smallest, "
                "max(sup_t H(u(t)), R_inf^+), where the bound is tightest", decided_by=key, strongest=False),
        Reading("H", "H: sup along the solution", "H = sup_t H(u(t)); cases with sup_t H(u(t)) <= R_inf fail "
                "the premise (vacuous), the others are tested with exactly this H", decided_by=key, strongest=False),
        Reading("H", "H: sup of the curves", "H = sup gamma_l", strongest=False, argument=_FOLLOWS, requires=key),
    ]


THEOREMS = [
    TheoremReadings("error-bound", _h_readings("error-bound.as-stated")),
    TheoremReadings("error-bound-sharp", _h_readings("error-bound-sharp.as-stated")),
]
