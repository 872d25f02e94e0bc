"""The paper's generalized play (definition (rv)) and its scalar-memory special cases."""

from __future__ import annotations

import math

import numpy as np

from ..clamps import clamp, clamp_scan
from ..curves import Curve, CurveRange, PiecewiseLinear, check_ordered, level_set
from ..errors import ParameterError, ParameterTypeError
from ..validation import finite_float, operator_number
from .base import HysteresisOperator


class GeneralizedPlay(HysteresisOperator):
    """H(u, w0) of the paper, section "Generalized play operator", definition (rv).

    On each linear piece (t_{i-1}, t_i] of the input,
    w(t) = min{gamma_l(u(t)), max{gamma_r(u(t)), w(t_{i-1})}}.  State: the scalar w.
    At t = 0 a w0 outside [gamma_r(u0), gamma_l(u0)] is projected onto it, as (rv)
    says; with ``strict=True`` that raises instead (the paper also *assumes*
    gamma_r(u0) <= w0 <= gamma_l(u0)).  The constructor checks gamma_r <= gamma_l
    (exactly for two piecewise-linear curves, else on a grid; see ``check_ordered``).
    """

    scalar_memory = True
    is_generalized_play = True

    def __init__(self, left: Curve, right: Curve, *, strict: bool = False):
        if not isinstance(left, Curve):
            raise ParameterTypeError("left", "a kpverify Curve (gamma_l)", left)
        if not isinstance(right, Curve):
            raise ParameterTypeError("right", "a kpverify Curve (gamma_r)", right)
        check_ordered(right, left)
        self.left = left
        self.right = right
        self.strict = bool(strict)

    @property
    def lipschitz(self) -> float:
        """max(Lip gamma_l, Lip gamma_r): by (qw), |w1 - w2| <= max(|w1(0)-w2(0)|, L ||u1-u2||)."""
        return max(self.left.lipschitz, self.right.lipschitz)

    @property
    def output_range(self) -> tuple[float, float]:
        return (self.right.range.inf, self.left.range.sup)

    @property
    def is_piecewise_linear(self) -> bool:
        return self.left.is_piecewise_linear and self.right.is_piecewise_linear

    def admissible_interval(self, u: float) -> tuple[float, float]:
        """[gamma_r(u), gamma_l(u)]: the outputs a state may have at input u."""
        return float(self.right(u)), float(self.left(u))

    def state_bounds(self, u: float) -> tuple[float, float]:
        """[gamma_r(u), gamma_l(u)]: the state is the output w."""
        return self.admissible_interval(u)

    def initial_state(self, u0: float, state0=None) -> float:
        u0 = finite_float("u0", u0)
        lo, hi = self.admissible_interval(u0)
        if state0 is None:
            return lo if lo > -math.inf else (hi if hi < math.inf else 0.0)
        w0 = scalar_state("w0", state0)
        if self.strict and not (lo <= w0 <= hi):
            raise ParameterError("w0", f"a value in [gamma_r(u0), gamma_l(u0)] = [{lo}, {hi}]", w0)
        return float(clamp(w0, lo, hi))

    def output(self, state, u: float) -> float:
        return float(state)

    def advance(self, state, u_from: float, u_to: float) -> float:
        return float(clamp(state, self.right(u_to), self.left(u_to)))

    def branch(self, state, u: float, direction: int) -> Curve:
        return play_branch(self.left, self.right, float(state))

    def _apply(self, u: np.ndarray, state0):
        w0 = self.initial_state(float(u[0]), state0)
        w = clamp_scan(w0, self.right(u), self.left(u))
        return w, float(w[-1])

    def to_dict(self) -> dict:
        return self._with_strict(
            {"kind": "generalized_play", "left": self.left.to_dict(), "right": self.right.to_dict()}
        )

    def _with_strict(self, data: dict) -> dict:
        if self.strict:
            data["strict"] = True
        return data

    @classmethod
    def from_dict(cls, data: dict) -> "GeneralizedPlay":
        """Inverse of ``to_dict`` for this class and its subclasses (via ``operator_from_dict``)."""
        from .serialization import operator_from_dict

        op = operator_from_dict(data)
        if not isinstance(op, cls):
            raise ParameterError("kind", f"a {cls.__name__} description", data.get("kind"))
        return op


def scalar_state(name: str, state0) -> float:
    """A scalar state given as a number or a one-element array, or raise naming ``name``."""
    if isinstance(state0, (bool, np.bool_)):
        raise ParameterTypeError(name, "a scalar state (a real number)", state0)
    try:
        arr = np.asarray(state0, dtype=float)
    except (TypeError, ValueError):
        raise ParameterTypeError(name, "a scalar state (a real number)", state0) from None
    if arr.shape not in ((), (1,)):
        raise ParameterTypeError(name, "a scalar state", f"shape {arr.shape}")
    return finite_float(name, float(arr.reshape(())))


def play_branch(left: Curve, right: Curve, w: float) -> Curve:
    """v -> min{gamma_l(v), max{gamma_r(v), w}}: the output along any monotone move from state w."""
    if not (isinstance(left, PiecewiseLinear) and isinstance(right, PiecewiseLinear)):
        return _ClampCurve(left, right, w)
    knots = np.union1d(left.x, right.x)
    extra = []
    for c in (left, right):
        ls = c.level_set(w)
        if ls is not None:
            extra += [x for x in ls if math.isfinite(x)]
        else:
            # w outside the range: crossing may still happen on an extension
            pass
    knots = np.union1d(knots, np.asarray(extra, dtype=float))
    # mathematically non-decreasing; the running max removes one-ulp rounding dips
    vals = np.maximum.accumulate(np.minimum(left(knots), np.maximum(right(knots), w)))
    # extension slopes: beyond all knots both curves are linear, so is the clamp
    def outer_slope(side: int) -> float:
        x_far = knots[-1] + 1.0 if side > 0 else knots[0] - 1.0
        v_far = min(left(x_far), max(right(x_far), w))
        v_end = vals[-1] if side > 0 else vals[0]
        return (v_far - v_end) / (x_far - (knots[-1] if side > 0 else knots[0]))

    sl, sr = outer_slope(-1), outer_slope(+1)
    if knots.size == 1:
        knots = np.array([knots[0], knots[0] + 1.0])
        vals = np.array([vals[0], vals[0] + sr])
    if sl == 0 and sr == 0:
        return PiecewiseLinear.derived(knots, vals)
    # linear extension with possibly different end slopes: add far knots so that the
    # first/last segment carries the right slope
    span = max(1.0, knots[-1] - knots[0])
    xs = np.concatenate([[knots[0] - span], knots, [knots[-1] + span]])
    ys = np.concatenate([[vals[0] - sl * span], vals, [vals[-1] + sr * span]])
    return PiecewiseLinear.derived(xs, np.maximum.accumulate(ys), extrapolation="linear")


class _ClampCurve(Curve):
    """min{gamma_l, max{gamma_r, w}} for general (non piecewise-linear) curves."""

    def __init__(self, left: Curve, right: Curve, w: float):
        self.left, self.right, self.w = left, right, w

    def __call__(self, x):
        if isinstance(x, float):
            return min(self.left(x), max(self.right(x), self.w))
        out = np.minimum(self.left(x), np.maximum(self.right(x), self.w))
        return float(out) if np.ndim(out) == 0 else out

    @property
    def lipschitz(self) -> float:
        return max(self.left.lipschitz, self.right.lipschitz)

    @property
    def range(self) -> CurveRange:
        rl, rr, w = self.left.range, self.right.range, self.w

        def side(l_val, l_att, r_val, r_att):
            m_val = max(r_val, w)
            m_att = (w >= r_val) or r_att
            val = min(l_val, m_val)
            if l_val < m_val:
                return val, l_att
            if m_val < l_val:
                return val, m_att
            return val, l_att or m_att

        inf, inf_att = side(rl.inf, rl.inf_attained, rr.inf, rr.inf_attained)
        sup, sup_att = side(rl.sup, rl.sup_attained, rr.sup, rr.sup_attained)
        return CurveRange(inf, sup, inf_att, sup_att)

    def modulus(self, h: float, M: float) -> float:
        """An upper bound: the clamp is no steeper than either curve."""
        return max(self.left.modulus(h, M), self.right.modulus(h, M))

    @property
    def breakpoints(self) -> np.ndarray:
        """The curves' own breakpoints and the ends of {gamma_r = w} and {gamma_l = w}: where the clamp switches
        between w and a curve (the branch's kinks, at which the reference solver starts a new smooth piece)."""
        cached = self.__dict__.get("_breakpoints")
        if cached is None:
            pts = [np.asarray(self.left.breakpoints, dtype=float), np.asarray(self.right.breakpoints, dtype=float)]
            for c in (self.left, self.right):
                ends = level_set(c, self.w)
                if ends is not None:
                    pts.append(np.array([e for e in ends if math.isfinite(e)], dtype=float))
            cached = self.__dict__["_breakpoints"] = np.unique(np.concatenate(pts))
        return cached

    def derivative(self, x):
        l, r = self.left(x), self.right(x)
        out = np.where(r > self.w, self.right.derivative(x), np.where(l < self.w, self.left.derivative(x), 0.0))
        return float(out) if np.ndim(out) == 0 else out

    def to_dict(self) -> dict:
        return {"kind": "clamp", "left": self.left.to_dict(), "right": self.right.to_dict(), "w": self.w}


class Play(GeneralizedPlay):
    """Classic play (backlash) of half-width a: gamma_l(u) = u + a, gamma_r(u) = u - a."""

    def __init__(self, a: float, *, strict: bool = False):
        self.a = operator_number("a", a, positive=True)
        super().__init__(PiecewiseLinear.linear(1.0, self.a), PiecewiseLinear.linear(1.0, -self.a), strict=strict)

    def to_dict(self) -> dict:
        return self._with_strict({"kind": "play", "a": self.a})


class SaturatedPlay(GeneralizedPlay):
    """Play of half-width a and slope k with output saturated to [lower, upper].

    It *is* the generalized play with saturated boundary curves
    gamma_l(u) = sat(k (u + a)), gamma_r(u) = sat(k (u - a)), sat = clip to
    [lower, upper], so its memory cannot wind up beyond the saturation.
    """

    def __init__(self, a: float, lower: float, upper: float, slope: float = 1.0, *, strict: bool = False):
        self.a = operator_number("a", a, positive=True)
        self.lower = operator_number("lower", lower)
        self.upper = operator_number("upper", upper)
        self.slope = operator_number("slope", slope, positive=True)
        if not self.upper > self.lower:
            raise ParameterError("upper", f"a value > lower ({self.lower})", upper)
        x0, x1 = self.lower / self.slope, self.upper / self.slope
        left = PiecewiseLinear([x0 - self.a, x1 - self.a], [self.lower, self.upper])
        right = PiecewiseLinear([x0 + self.a, x1 + self.a], [self.lower, self.upper])
        super().__init__(left, right, strict=strict)

    def to_dict(self) -> dict:
        return self._with_strict(
            {"kind": "saturated_play", "a": self.a, "lower": self.lower, "upper": self.upper, "slope": self.slope}
        )
