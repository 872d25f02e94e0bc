"""An operator as plain arrays, for the compiled reference solver (``kpverify.solvers.event_loop``).

``plays_program(op)`` encodes a generalized play with piecewise-linear curves, or a sum
``offset + slope u + sum_i weights_i play_i(u)`` of such plays (ParallelPlays: Prandtl-Ishlinskii,
the MSMA-like model, KP grids), as ``PlaysProgram``; other operators give None.

Along a monotone move up from state w_i, element i outputs max(w_i, gamma_r,i(v)); along a move
down, min(w_i, gamma_l,i(v)).  A move down is a move up in mirrored coordinates
(v -> -v, w -> -w, gamma_l -> -gamma_l(-v)), so each element stores two non-decreasing curves:
``up`` = gamma_r and ``down`` = the mirrored gamma_l, each with its collinear knots merged (a knot
where the slope does not change is no event).  Curve c of element i (c = 2 i for up, 2 i + 1 for
down) has knots ``x[off[c]:off[c] + n[c]]``, values ``y[...]`` and end slopes ``ls[c]``, ``rs[c]``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..curves import PiecewiseLinear


@dataclass(frozen=True)
class PlaysProgram:
    weights: np.ndarray
    slope: float
    offset: float
    off: np.ndarray  # int64, 2 m
    n: np.ndarray  # int64, 2 m
    x: np.ndarray
    y: np.ndarray
    ls: np.ndarray
    rs: np.ndarray
    scalar: bool  # the state is a float (a GeneralizedPlay), not an array

    @property
    def size(self) -> int:
        return self.weights.size

    @property
    def arrays(self) -> tuple:
        """(weights, slope, x, y, off, n, ls, rs): the arguments of ``event_loop.run`` (built once)."""
        cached = self.__dict__.get("_arrays")
        if cached is None:
            cached = (self.weights, float(self.slope), self.x, self.y, self.off, self.n, self.ls, self.rs)
            object.__setattr__(self, "_arrays", cached)
        return cached


def merged(x: np.ndarray, y: np.ndarray, ls: float, rs: float) -> tuple[np.ndarray, np.ndarray]:
    """The knots of a piecewise-linear curve without those where the slope does not change."""
    if x.size <= 1:
        return x, y
    slopes = np.concatenate([[ls], np.diff(y) / np.diff(x), [rs]])  # the n + 1 pieces
    keep = slopes[1:] != slopes[:-1]  # knot k joins pieces k and k + 1
    if not keep.any():  # a straight line: one knot anchors it
        keep[0] = True
    return x[keep], y[keep]


def _curves(left: PiecewiseLinear, right: PiecewiseLinear):
    up = merged(right.x, right.y, right.left_slope, right.right_slope) + (right.left_slope, right.right_slope)
    mx, my = -left.x[::-1], -left.y[::-1]
    down = merged(mx, my, left.right_slope, left.left_slope) + (left.right_slope, left.left_slope)
    return up, down


def plays_program(op) -> PlaysProgram | None:
    """The arrays of ``op`` for the compiled solver, or None (another kind of operator or curve)."""
    cached = op.__dict__.get("_kp_program", False)
    if cached is not False:
        return cached
    from .generalized_play import GeneralizedPlay
    from .parallel import ParallelPlays

    if isinstance(op, GeneralizedPlay):
        elements, weights, slope, offset, scalar = [op], np.ones(1), 0.0, 0.0, True
    elif isinstance(op, ParallelPlays):
        elements, weights = op.elements, np.asarray(op.weights, float)
        slope, offset, scalar = float(op.linear_slope), float(op.offset), False
    else:
        elements = None
    prog = None
    if elements is not None and all(isinstance(e.left, PiecewiseLinear) and isinstance(e.right, PiecewiseLinear)
                                    for e in elements):
        curves = [c for e in elements for c in _curves(e.left, e.right)]
        n = np.array([c[0].size for c in curves], dtype=np.int64)
        off = np.concatenate([[0], np.cumsum(n)[:-1]]).astype(np.int64)
        prog = PlaysProgram(
            weights=weights.copy(), slope=slope, offset=offset, off=off, n=n,
            x=np.concatenate([c[0] for c in curves]).astype(float), y=np.concatenate([c[1] for c in curves]).astype(float),
            ls=np.array([c[2] for c in curves], float), rs=np.array([c[3] for c in curves], float), scalar=scalar,
        )
    op.__dict__["_kp_program"] = prog
    return prog
