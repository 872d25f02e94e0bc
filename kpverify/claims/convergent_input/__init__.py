"""The convergent-input theorem ("Theorem 3.5" of arXiv:2603.03891): for r -> R_inf, omega(u) = {u1, u2}.

Claims: convergent-input-limit (as stated, repaired, numerical section), convergent-input-limit-numerical
(repaired) and convergent-input-proof-interval (the proof's last step).  omega(u) is decided by proof
(``kpverify.dynamics.omega_limit``); the mathematics is in docs/claims/convergent_input.md.
Modules: ``statements`` (texts), ``strategies`` (cases, the sine-train hard cases among them), ``hypotheses``,
``trains`` (omega(u) for sine-train inputs by the band argument), ``limit``, ``proof_interval``.
"""

from .limit import (ConvergentInputLimit, ConvergentInputLimitNumerical, ConvergentInputLimitNumericalRepaired,
                    ConvergentInputLimitRepaired)
from .proof_interval import ConvergentInputProofInterval

CLAIMS = [
    ConvergentInputLimit(),
    ConvergentInputLimitRepaired(),
    ConvergentInputLimitNumerical(),
    ConvergentInputLimitNumericalRepaired(),
    ConvergentInputProofInterval(),
]
