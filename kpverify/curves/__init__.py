"""Boundary curves of a generalized play (the paper's gamma_l, gamma_r; arXiv:2603.03891).

Every curve is continuous and non-decreasing (the paper's standing hypothesis on
gamma_l, gamma_r): ``base`` (the interface and its range), ``piecewise_linear``,
``smooth`` (tanh, logistic), ``callable_curve`` (user functions), ``serialization``
(``curve_from_dict``), ``ordering`` (gamma_r <= gamma_l) and ``levels`` (level sets,
crossings and the levels strategies draw from).
"""

from .base import Curve, CurveRange
from .callable_curve import CallableCurve
from .levels import (approach_slope, crossing, curve_levels, curve_levels_interior_first, first_reach,
                     last_below, level_set)
from .ordering import check_ordered
from .piecewise_linear import PiecewiseLinear
from .serialization import curve_from_dict
from .smooth import LogisticCurve, TanhCurve

__all__ = [
    "Curve", "CurveRange", "PiecewiseLinear", "TanhCurve", "LogisticCurve", "CallableCurve",
    "curve_from_dict", "check_ordered",
    "level_set", "first_reach", "last_below", "crossing", "approach_slope", "curve_levels",
    "curve_levels_interior_first",
]
