"""The constant-input theorem ("Theorem 3.4" of arXiv:2603.03891): for r = R, u converges to u1 or u2, stably.

Claims: constant-input-limit (as stated, repaired, numerical section), constant-input-limit-numerical
(repaired) and constant-input-stability (as stated, repaired).  Limits are decided by proof
(``kpverify.dynamics.constant_input_limit``); the mathematics is in docs/claims/constant_input.md.
Modules: ``statements`` (texts), ``strategies`` (cases), ``measurement``, ``limit``, ``stability``.
"""

from .limit import (ConstantInputLimit, ConstantInputLimitNumerical, ConstantInputLimitNumericalRepaired,
                    ConstantInputLimitRepaired)
from .stability import ConstantInputStability, ConstantInputStabilityRepaired

CLAIMS = [
    ConstantInputLimit(),
    ConstantInputLimitRepaired(),
    ConstantInputLimitNumerical(),
    ConstantInputLimitNumericalRepaired(),
    ConstantInputStability(),
    ConstantInputStabilityRepaired(),
]
