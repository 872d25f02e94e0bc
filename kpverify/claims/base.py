"""Claims: a statement of the paper (or a step of a proof) that a search tries to break.

A claim draws cases from a Hypothesis strategy over exactly what the statement quantifies over
(``cases``) and measures each case (``evaluate``) as an ``Evaluation``: the quantity the
conclusion bounds (``lhs``), its bound (``rhs``) and an error estimate of ``lhs - rhs``.  A case
that cannot decide the claim raises ``Undecided(reason, **details)``; ``measure`` turns it into an
undecided Evaluation for the engine and the certification (docs/claims.md).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

VARIANTS = ("as-stated", "repaired", "numerical-section")


@dataclass
class Evaluation:
    """The measurement of one case.  Violated iff ``lhs - rhs`` beats 100x the error estimate."""

    lhs: float
    rhs: float
    error_estimate: float = 0.0
    decided: bool = True
    reason: str = ""
    scale: float | None = None
    t_violation: float | None = None
    details: dict = field(default_factory=dict)
    #: for a case that does not violate the claim: how near it comes to a case that would (larger is nearer), for
    #: the search to climb on where the margin ratio is flat (``kpverify.engine``: a second Hypothesis target);
    #: None when the claim has no such measure
    approach: float | None = None

    CERTAINTY = 100.0

    @property
    def violation(self) -> float:
        return self.lhs - self.rhs

    @property
    def margin_ratio(self) -> float:
        """(lhs - rhs)/scale + 1: above 1 the conclusion fails.  scale defaults to |rhs| (or 1)."""
        if not (math.isfinite(self.lhs) and math.isfinite(self.rhs)):
            return math.inf if self.lhs > self.rhs else 0.0
        scale = self.scale if self.scale else (abs(self.rhs) if self.rhs != 0 else 1.0)
        return (self.lhs - self.rhs) / scale + 1.0

    @property
    def violated(self) -> bool:
        return self.decided and self.violation > self.CERTAINTY * max(self.error_estimate, 0.0) and self.violation > 0

    @property
    def within_error(self) -> bool:
        """lhs exceeds rhs, but not by enough to be certain."""
        return self.decided and 0 < self.violation <= self.CERTAINTY * max(self.error_estimate, 0.0)


class Undecided(Exception):
    """Raised by ``Claim.evaluate`` when the case cannot decide the claim (the reason is reported)."""

    def __init__(self, reason: str, **details):
        super().__init__(reason)
        self.reason = reason
        self.details = details


class Claim:
    """Base class of a claim; subclasses set the texts and implement ``cases`` and ``evaluate``.

    ``evaluate(case, method)`` receives a ``kpverify.dynamics.Method`` (or its name) and passes it
    on to the dynamics layer (``dynamics.solve_case``, ``dynamics.advance``, ...) without looking at
    it: the search calls it with ``REFERENCE``, the certification with ``CERTIFIED_REFERENCE`` and
    ``INDEPENDENT``.  Operator-level claims, which solve no ODE, may ignore ``method``.
    ``min_decided``: the fewest decided cases a "holds" of a property run must rest on.
    """

    id: str = ""
    variant: str = "as-stated"
    paper_ref: str = ""
    statement: str = ""
    hypotheses: str = ""
    reading: str = ""
    #: why this variant exists (for repaired: what was added or weakened, and why)
    rationale: str = ""
    #: the quantity compared, for reports and recordings
    quantity: str = ""
    bound: str = ""
    min_decided: int = 10

    @property
    def key(self) -> str:
        return f"{self.id}.{self.variant}"

    def cases(self):
        """A Hypothesis strategy of cases (``Scenario`` or ``OperatorCase``)."""
        raise NotImplementedError

    def evaluate(self, case, method: str = "reference") -> Evaluation:
        raise NotImplementedError

    def violated_hypotheses(self, case) -> list[str]:
        """The stated hypotheses that ``case`` fails (empty when it satisfies every one); each claim implements it."""
        raise NotImplementedError(f"{type(self).__name__} does not check its hypotheses")

    def describe(self) -> dict:
        return {
            "id": self.id,
            "variant": self.variant,
            "paper_ref": self.paper_ref,
            "statement": self.statement,
            "hypotheses": self.hypotheses,
            "reading": self.reading,
            "rationale": self.rationale,
            "quantity": self.quantity,
            "bound": self.bound,
        }

    def __repr__(self) -> str:
        return f"<Claim {self.key}>"


def measure(claim, case, method="reference") -> Evaluation:
    """``claim.evaluate(case, method)``, with ``Undecided`` as an undecided Evaluation (the one place)."""
    from ..work import WorkCapExceeded

    try:
        return claim.evaluate(case, method=method)
    except Undecided as exc:
        return Evaluation(0.0, 0.0, decided=False, reason=exc.reason, details=exc.details)
    except WorkCapExceeded as exc:
        return Evaluation(0.0, 0.0, decided=False, reason="per-case work cap reached", details={"detail": exc.detail})
