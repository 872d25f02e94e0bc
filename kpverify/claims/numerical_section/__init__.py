"""The sentences of the section "Numerical Cases" of arXiv:2603.03891 about its Figs. 3-5.

Fig. 3 (``fig3``): a step converges as the constant-input theorem (Theorem 3.4) says, at the rate
K s; Fig. 4 (``fig4``): e -> 0 for convergent inputs (Theorem 3.5); Fig. 5 (``fig5``): the
steady-state max|e| against frequency and gain, compared with a linear high-pass.  The paper's
identified MSMA model is unpublished, so every claim is tested on the ILLUSTRATIVE MSMA-like model
family (``models``); verdicts speak of that family.  ``family`` decides each sentence over a wider family
of plausible models (``survey``, ``claim.family_survey()``).  The mathematics: docs/claims/numerical_section.md.
"""

from .fig3 import Fig3ExponentialConvergence
from .fig4 import Fig4ErrorConvergesToZero
from .fig5 import Fig5BelowAmplitude, Fig5MonotoneInFrequency, Fig5MonotoneInGain

CLAIMS = [
    Fig3ExponentialConvergence(),
    Fig4ErrorConvergesToZero(),
    Fig5MonotoneInFrequency(),
    Fig5MonotoneInGain(),
    Fig5BelowAmplitude(),
]

__all__ = ["CLAIMS", "Fig3ExponentialConvergence", "Fig4ErrorConvergesToZero", "Fig5MonotoneInFrequency",
           "Fig5MonotoneInGain", "Fig5BelowAmplitude"]
