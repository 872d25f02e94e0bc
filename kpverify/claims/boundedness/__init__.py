"""The boundedness theorem of arXiv:2603.03891: under its sign/bound hypotheses u is bounded, for any K.

A claim about all t >= 0, decided only from what can be proven: a drift bound (unbounded; refutes
the statement as written, whose hypotheses do not tie r to the curves) or an invariant interval
(bounded; the repaired variant adds the hypothesis that makes one exist).  The setting, shared
with the error-bound theorem, lives in ``strategies`` (draws) and ``setting`` (constants,
solution, hypotheses).  The mathematics: docs/claims/boundedness.md.
"""

from .claims import Boundedness, BoundednessRepaired

CLAIMS = [Boundedness(), BoundednessRepaired()]

__all__ = ["CLAIMS", "Boundedness", "BoundednessRepaired"]
