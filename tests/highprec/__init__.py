"""An independent 40-digit solver of (1/K) u' + H(u)(t) = r(t) in mpmath (scope and method: README.md).

It certifies kpverify's reference solver (tests/test_solver_accuracy*.py) and shares no numerical
code with kpverify: operators and signals are rebuilt from their ``to_dict()`` descriptions.
"""

from .precision import DPS, GTOL, ORDER, TFLOOR, TOL
from .operators import MPCurve, operator_model
from .signals import MPSignal, mp_signal
from .solver import HighPrecSolver, HPEvent, HPResult, solve_highprec

__all__ = ["DPS", "GTOL", "ORDER", "TFLOOR", "TOL", "HPEvent", "HPResult", "HighPrecSolver", "MPCurve",
           "MPSignal", "mp_signal", "operator_model", "solve_highprec"]
