"""Inequality (qw) of the section "Generalized play operator" of arXiv:2603.03891 and the remark after it.

(qw): max_[t1,t2] |eps1 - eps2| <= max{|eps1(t1) - eps2(t1)|, m_M(max_[t1,t2] |u1 - u2|)} for
eps_k = H(u_k, w0k); the remark: with Lipschitz curves H is Lipschitz continuous.  The maximum
over the continuous interval is computed exactly on a refined grid (``refinement``); no ODE is
solved.  Modules: ``statements`` (texts), ``strategies``, ``refinement``, ``measurement``,
``hypotheses``, ``claims``.  The mathematics: docs/claims/lipschitz_estimate.md.
"""

from .claims import (LipschitzEstimate, LipschitzEstimateInitialData, LipschitzEstimateNumerical, OperatorLipschitz,
                     OperatorLipschitzNumerical)

CLAIMS = [
    LipschitzEstimate(),
    LipschitzEstimateNumerical(),
    LipschitzEstimateInitialData(),
    OperatorLipschitz(),
    OperatorLipschitzNumerical(),
]

__all__ = ["CLAIMS", "LipschitzEstimate", "LipschitzEstimateNumerical", "LipschitzEstimateInitialData",
           "OperatorLipschitz", "OperatorLipschitzNumerical"]
