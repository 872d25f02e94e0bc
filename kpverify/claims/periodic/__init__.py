"""The periodic-input theorem (Theorem 3.6 of arXiv:2603.03891): its statement and the steps of its proof.

Under Assumption 1, if r is T-periodic and bounded, the solution of (1/K) u' + H(u) = r "is
T-periodic and stable"; the proof uses a Poincare map, contraction "by the monotonicity of H",
Brouwer and the Lipschitz continuity of H.  Modules: ``existence`` (existence, "every solution is
T-periodic"), ``uniqueness``, ``stability``, ``two_solutions`` (contraction, the monotonicity step,
the Poincare map); ``strategies``, ``statements``, ``hypotheses``, ``measurement``, ``horizons``.
How t -> infinity is decided from finite runs: docs/claims/periodic.md.
"""

from .existence import (AllSolutions, AsymptoticallyPeriodic, AsymptoticallyPeriodicNumerical, Existence,
                        ExistenceNumerical, ExistenceRepaired)
from .stability import LyapunovStability, LyapunovStabilitySingleValued, Stability, StabilitySingleValued
from .two_solutions import (Contraction, ContractionNumerical, ContractionSingleValued, MonotonicityStep,
                            MonotonicityStepSingleValued, OrderedContraction, OrderedContractionNumerical,
                            PoincareNonexpansive)
from .uniqueness import Uniqueness, UniquenessOutput, UniquenessSingleValued

CLAIMS = [
    Existence(), ExistenceRepaired(), ExistenceNumerical(),
    Uniqueness(), UniquenessOutput(), UniquenessSingleValued(),
    AllSolutions(), AsymptoticallyPeriodic(), AsymptoticallyPeriodicNumerical(),
    Stability(), StabilitySingleValued(),
    LyapunovStability(), LyapunovStabilitySingleValued(),
    Contraction(), ContractionSingleValued(), ContractionNumerical(),
    OrderedContraction(), OrderedContractionNumerical(),
    MonotonicityStep(), MonotonicityStepSingleValued(),
    PoincareNonexpansive(),
]

__all__ = ["CLAIMS"]
