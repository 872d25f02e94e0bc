"""The existence-uniqueness theorem (first theorem of "Main Results" of arXiv:2603.03891).

"Suppose that Assumption 1 holds.  Then the solution of the Cauchy problem (1) for any K > 0 with
initial conditions u(0) = u0, H(u)(0) = w0, exists and is unique."  Shown numerically as the
convergence of independent solvers to one trajectory: forward Euler at h, h/2, h/4 against the
event-driven reference (``convergence``; step sizes in ``steps``).  Modules: ``statements``,
``strategies``, ``steps``, ``convergence``, ``hypotheses``, ``claims``.
The mathematics: docs/claims/existence_uniqueness.md.
"""

from .claims import ExistenceUniqueness, ExistenceUniquenessNumerical

CLAIMS = [ExistenceUniqueness(), ExistenceUniquenessNumerical()]

__all__ = ["CLAIMS", "ExistenceUniqueness", "ExistenceUniquenessNumerical"]
