"""Input signals r(t), t >= 0, of the compensator ODE (1/K) u' + H(u) = r(t) (arXiv:2603.03891).

One family per module above the numerics they share; docs/signals.md describes them all.
"""

from .base import Signal
from .callable_signal import CallableSignal
from .constant import Constant
from .piecewise_linear import PiecewiseLinearSignal
from .saturating_burst import SaturatingBurst
from .serialization import signal_from_dict
from .sine import PAPER_FIG5_HZ, Sine
from .sine_train import SineTrain
from .step import Step
from .sum import Sum

__all__ = [
    "Signal",
    "Constant",
    "Step",
    "Sine",
    "SineTrain",
    "SaturatingBurst",
    "PiecewiseLinearSignal",
    "Sum",
    "CallableSignal",
    "signal_from_dict",
    "PAPER_FIG5_HZ",
]
