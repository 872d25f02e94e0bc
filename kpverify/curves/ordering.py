"""The paper's standing order gamma_r <= gamma_l of two boundary curves, checked."""

from __future__ import annotations

import numpy as np

from ..errors import ParameterError
from .base import Curve
from .piecewise_linear import PiecewiseLinear
from .smooth import Sigmoid


def check_ordered(right: Curve, left: Curve, *, resolution: float = 1e-2, span: float = 1e3) -> None:
    """Raise unless right <= left everywhere (the paper's gamma_r <= gamma_l).

    Two piecewise-linear curves are checked exactly: on the union of their
    breakpoints and by comparing the slopes of their extensions.  Otherwise the
    difference is sampled on ``[-span, span]`` with spacing ``resolution``, plus
    the breakpoints of either curve; the check then speaks only of that grid.
    """
    tol = 1e-12
    if isinstance(right, PiecewiseLinear) and isinstance(left, PiecewiseLinear):
        pts = np.union1d(right.x, left.x)
        d = left(pts) - right(pts)
        bad = d < -tol * np.maximum(1.0, np.abs(right(pts)))
        if np.any(bad):
            i = int(np.flatnonzero(bad)[0])
            raise ParameterError(
                "right", "gamma_r <= gamma_l everywhere", f"gamma_r({pts[i]})={right(pts[i])} > gamma_l={left(pts[i])}"
            )
        if right.right_slope > left.right_slope + tol:
            raise ParameterError("right", "gamma_r <= gamma_l everywhere", "gamma_r grows faster than gamma_l as x -> +inf")
        if right.left_slope < left.left_slope - tol:
            raise ParameterError("right", "gamma_r <= gamma_l everywhere", "gamma_l falls faster than gamma_r as x -> -inf")
        return
    if (type(right) is type(left) and isinstance(right, Sigmoid) and right.lower == left.lower
            and right.upper == left.upper and right.scale == left.scale):
        # same sigmoid shifted: ordered exactly when gamma_r is shifted right of gamma_l
        if right.center < left.center:
            raise ParameterError("right", "gamma_r <= gamma_l everywhere",
                                 f"gamma_r centred at {right.center} left of gamma_l at {left.center}")
        return
    n = int(round(2 * span / resolution)) + 1
    grid = np.linspace(-span, span, min(n, 2_000_001))
    grid = np.union1d(grid, np.concatenate([right.breakpoints, left.breakpoints]))
    d = np.asarray(left(grid)) - np.asarray(right(grid))
    bad = d < -tol * np.maximum(1.0, np.abs(np.asarray(right(grid))))
    if np.any(bad):
        i = int(np.flatnonzero(bad)[0])
        raise ParameterError("right", "gamma_r <= gamma_l everywhere", f"gamma_r({grid[i]}) > gamma_l({grid[i]}) (sampled)")
