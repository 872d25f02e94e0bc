"""kpverify: property-based audit of the claims of Kopfova & Ruderman's KP-hysteresis paper."""

from .curves import CallableCurve, Curve, CurveRange, LogisticCurve, PiecewiseLinear, TanhCurve
from .errors import KpverifyError, ParameterError, ParameterTypeError
from .operators import (
    GeneralizedPlay,
    HysteresisOperator,
    KPHysteron,
    KPOperator,
    MSMAModel,
    ParallelPlays,
    Play,
    PrandtlIshlinskii,
    SaturatedPlay,
    Stop,
    operator_from_dict,
)

from .solvers import Solution, solve

__version__ = "0.1.0"

__all__ = [
    "Curve", "CurveRange", "PiecewiseLinear", "TanhCurve", "LogisticCurve", "CallableCurve",
    "KpverifyError", "ParameterError", "ParameterTypeError",
    "HysteresisOperator", "GeneralizedPlay", "Play", "SaturatedPlay", "Stop",
    "ParallelPlays", "PrandtlIshlinskii", "KPHysteron", "KPOperator", "MSMAModel", "operator_from_dict",
    "solve", "Solution",
]
