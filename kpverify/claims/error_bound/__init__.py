"""The error-bound theorem (last theorem of "Main Results" of arXiv:2603.03891) and its proof's step.

|e(t)| <= R_inf + H for all t >= 0, e = r - H(u), under the hypotheses of the boundedness theorem
(0 <= H(u(t)) <= H, 0 < r(t) <= R_inf < H); the sharper max(R_inf, H) follows from the same
hypotheses, and the proof's middle step is tested on its own.  The cases and the setting come
from ``claims.boundedness`` (``strategies``, ``setting``).  The mathematics: docs/claims/error_bound.md.
"""

from .claims import ErrorBound, ErrorBoundProofStep, ErrorBoundSharp

CLAIMS = [ErrorBound(), ErrorBoundSharp(), ErrorBoundProofStep()]

__all__ = ["CLAIMS", "ErrorBound", "ErrorBoundSharp", "ErrorBoundProofStep"]
