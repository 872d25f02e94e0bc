"""The base of the periodic-input claims: texts from ``statements``, hypotheses from ``hypotheses``."""

from __future__ import annotations

from ..base import Claim
from .hypotheses import violated
from .statements import Texts


class PeriodicClaim(Claim):
    """A claim of the periodic-input theorem: ``texts`` sets the descriptions, ``checks`` the hypotheses."""

    texts: Texts | None = None
    checks: tuple = ()

    def __init_subclass__(cls, **kw):
        super().__init_subclass__(**kw)
        if "texts" in cls.__dict__ and cls.texts is not None:
            for name in ("paper_ref", "statement", "hypotheses", "reading", "rationale", "quantity", "bound"):
                setattr(cls, name, getattr(cls.texts, name))

    def violated_hypotheses(self, case) -> list[str]:
        """The stated hypotheses (``hypotheses``) the case fails; empty when it satisfies all of them."""
        return violated(self.checks, case)


def initial(case):
    """The first initial state (u0, w0) of a case."""
    return case.initial.u0, case.initial.w0


def second(case):
    """The second initial state (u0, w0) of a two-state case."""
    return case.second.u0, case.second.w0
