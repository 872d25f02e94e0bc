"""Generalized plays with piecewise-linear curves and their weighted sums, in balls (arXiv:2603.03891).

H(u) = offset + slope u + sum_i c_i w_i, each w_i a generalized play (definition (rv)):
w_i = min{gamma_l,i(u), max{gamma_r,i(u), w_i(prev)}} on every monotone stretch of u.  This
covers the play, the saturated play, KP hysterons, Prandtl-Ishlinskii, the MSMA-like model
and KP grids.  Only the validated operator objects' curve data are read; the play update
itself is the checker's own (``flow.py``).
"""

from __future__ import annotations

from flint import arb

from .balls import NotProved, Unsupported, hull


class BallCurve:
    """A non-decreasing piecewise-linear curve with exact knots.

    Piece j (0..n): j = 0 is (-inf, x_0], 1 <= j <= n-1 is [x_{j-1}, x_j], j = n is [x_{n-1}, inf).
    """

    def __init__(self, xs, ys, left_slope, right_slope):
        self.x = [arb(v) for v in xs]
        self.y = [arb(v) for v in ys]
        self.n = len(self.x)
        sl = [arb(left_slope)]
        for j in range(1, self.n):
            sl.append((self.y[j] - self.y[j - 1]) / (self.x[j] - self.x[j - 1]))
        sl.append(arb(right_slope))
        self.s = sl

    @classmethod
    def from_curve(cls, c) -> "BallCurve":
        if not getattr(c, "is_piecewise_linear", False) or not hasattr(c, "x"):
            raise Unsupported(f"curve kind {type(c).__name__} (only piecewise-linear curves have exact branches)")
        xs, ys = [float(v) for v in c.x], [float(v) for v in c.y]
        if c.extrapolation == "linear":
            return cls(xs, ys, (arb(ys[1]) - ys[0]) / (arb(xs[1]) - xs[0]),
                       (arb(ys[-1]) - ys[-2]) / (arb(xs[-1]) - xs[-2]))
        return cls(xs, ys, 0.0, 0.0)

    def coef(self, j: int):
        """(a, b): the curve is a + b u on piece j."""
        if j == 0:
            return self.y[0] - self.s[0] * self.x[0], self.s[0]
        k = j - 1 if j < self.n else self.n - 1
        return self.y[k] - self.s[j] * self.x[k], self.s[j]

    def at_piece(self, j: int, u: arb) -> arb:
        if j == 0:
            return self.y[0] + self.s[0] * (u - self.x[0])
        k = j - 1 if j < self.n else self.n - 1
        return self.y[k] + self.s[j] * (u - self.x[k])

    def locate(self, u: arb, d: int):
        """The piece entered from u moving in direction d; None when a knot lies inside the ball u."""
        def one(p):
            if d > 0:
                return sum(1 for x in self.x if x <= p)
            return sum(1 for x in self.x if x < p)
        a, b = one(u.lower()), one(u.upper())
        return a if a == b else None

    def __call__(self, u: arb) -> arb:
        """Enclosure of the curve over the ball u (monotone: its ends give the hull)."""
        lo_, hi_ = u.lower(), u.upper()
        return hull(self.at_piece(self.locate(lo_, 1), lo_), self.at_piece(self.locate(hi_, 1), hi_))

    def lipschitz(self) -> arb:
        out = self.s[0]
        for v in self.s[1:]:
            out = out.max(v)
        return out

    def mirrored(self) -> "BallCurve":
        m = BallCurve.__new__(BallCurve)
        m.x = [-v for v in reversed(self.x)]
        m.y = [-v for v in reversed(self.y)]
        m.n = self.n
        m.s = list(reversed(self.s))
        return m

    def first_reach(self, w: arb):
        """(a, j): a = min{v : c(v) >= w} and the piece j entered there moving up; None if never.

        Raises NotProved when w cannot be ordered against a knot value."""
        n = self.n
        def ge(y):  # y >= w decided
            if y.is_exact() and w.is_exact() and y == w:
                return True
            if y > w:
                return True
            if y < w:
                return False
            raise NotProved("an activation level of a play element cannot be ordered against a curve knot")
        k = next((i for i in range(n) if ge(self.y[i])), None)
        if k is None:
            if self.s[n].is_zero():
                return None
            return self.x[n - 1] + (w - self.y[n - 1]) / self.s[n], n
        if self.y[k].is_exact() and w.is_exact() and self.y[k] == w:
            if k == 0 and self.s[0].is_zero():
                return "always", None
            return self.x[k], k + 1
        if k == 0:
            if self.s[0].is_zero():
                return "always", None
            return self.x[0] + (w - self.y[0]) / self.s[0], 0
        return self.x[k - 1] + (w - self.y[k - 1]) / self.s[k], k


class BallOperator:
    """offset + slope u + sum_i c_i play_i: lists of (gamma_l, gamma_r) BallCurves and weights."""

    def __init__(self, left, right, weights, slope=0.0, offset=0.0):
        self.left, self.right = left, right
        self.mleft = [c.mirrored() for c in left]
        self.c = [arb(v) for v in weights]
        self.slope, self.offset = arb(slope), arb(offset)
        self.m = len(left)

    @classmethod
    def from_operator(cls, op) -> "BallOperator":
        if getattr(op, "is_generalized_play", False):
            return cls([BallCurve.from_curve(op.left)], [BallCurve.from_curve(op.right)], [1.0])
        elements = getattr(op, "elements", None)
        if elements is not None and all(getattr(e, "is_generalized_play", False) for e in elements):
            return cls([BallCurve.from_curve(e.left) for e in elements],
                       [BallCurve.from_curve(e.right) for e in elements],
                       [float(w) for w in op.weights], float(op.linear_slope), float(op.offset))
        raise Unsupported(f"operator kind {type(op).__name__} (not a sum of generalized plays)")

    def lipschitz(self) -> arb:
        out = self.slope
        for ci, l, r in zip(self.c, self.left, self.right):
            out += ci * l.lipschitz().max(r.lipschitz())
        return out

    def output_bounds(self):
        """(inf H, sup H) over all admissible states, or None where unbounded."""
        if not self.slope.is_zero():
            return None, None
        lo_, hi_ = self.offset, self.offset
        for ci, l, r in zip(self.c, self.left, self.right):
            if ci.is_zero():
                continue
            lo_ = None if lo_ is None or not r.s[0].is_zero() else lo_ + ci * r.y[0]
            hi_ = None if hi_ is None or not l.s[-1].is_zero() else hi_ + ci * l.y[-1]
        return lo_, hi_

    def boundary(self, side: str):
        """The summed boundary curve (Gamma_l for 'l', Gamma_r for 'r') as a function of a ball."""
        curves = self.left if side == "l" else self.right
        return lambda u: self.offset + self.slope * u + sum((ci * c(u) for ci, c in zip(self.c, curves)), arb(0))
