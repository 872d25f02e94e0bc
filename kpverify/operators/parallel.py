"""Weighted parallel connections of generalized plays: Prandtl-Ishlinskii and KP operators.

H(u) = offset + linear_slope * u + sum_i weights_i * w_i, each w_i a generalized play
(definition (rv) of the paper's section "Generalized play operator") with its own
boundary curves.  The memory is the vector (w_1, ..., w_m).  The paper's numerical
section uses three saturated plays in parallel (see ``msma.py``); the KP operator is
a weighted grid of KP hysterons, each of which is a generalized play.
"""

from __future__ import annotations

import math
from numbers import Integral

import numpy as np

from ..clamps import clamp, clamp_scan
from ..curves import Curve, CurveRange, PiecewiseLinear
from ..errors import ParameterError, ParameterTypeError
from ..validation import finite_float, operator_array, operator_number
from .base import HysteresisOperator, check_vector_state
from .generalized_play import GeneralizedPlay, Play, SaturatedPlay, play_branch


class ParallelPlays(HysteresisOperator):
    """offset + linear_slope * u + sum_i weights_i * GeneralizedPlay_i(u).

    Vector memory (``scalar_memory = False``): the state is the array of the
    element outputs w_i, shape (m,).  ``state0=None`` starts every element at its
    own default (``GeneralizedPlay.initial_state``, i.e. w_i = gamma_r,i(u0)); a
    vector is projected element-wise onto [gamma_r,i(u0), gamma_l,i(u0)] as (rv)
    says, or raises with ``strict=True`` (or when that element is strict).
    Lipschitz constant linear_slope + sum_i weights_i L_i, by (qw) for each element.
    Weights must be finite and >= 0, linear_slope >= 0, so every branch is non-decreasing.
    """

    scalar_memory = False
    is_generalized_play = False

    def __init__(self, elements, weights, linear_slope: float = 0.0, offset: float = 0.0, *, strict: bool = False):
        if isinstance(elements, GeneralizedPlay) or not isinstance(elements, (list, tuple)):
            raise ParameterTypeError("elements", "a list of GeneralizedPlay operators", elements)
        if len(elements) == 0:
            raise ParameterError("elements", "at least one element", "an empty list")
        for i, e in enumerate(elements):
            if not isinstance(e, GeneralizedPlay):
                raise ParameterTypeError(f"elements[{i}]", "a GeneralizedPlay (a play with boundary curves)", e)
        m = len(elements)
        weights = operator_array("weights", weights, ndim=None)
        if weights.shape != (m,):
            raise ParameterError("weights", f"{m} weights (one per element)", f"shape {weights.shape}")
        if np.any(weights < 0):
            i = int(np.flatnonzero(weights < 0)[0])
            raise ParameterError("weights", "weights >= 0", f"weights[{i}]={float(weights[i])!r}")
        self.elements = list(elements)
        self.weights = weights
        self.linear_slope = operator_number("linear_slope", linear_slope, nonnegative=True)
        self.offset = operator_number("offset", offset)
        self.strict = bool(strict)

    @property
    def size(self) -> int:
        """Number of elements m (the length of the state vector)."""
        return len(self.elements)

    # --- what it states ---------------------------------------------------
    @property
    def lipschitz(self) -> float:
        return self.linear_slope + float(sum(w * e.lipschitz for w, e in zip(self.weights, self.elements)))

    @property
    def output_range(self) -> tuple[float, float]:
        if self.linear_slope > 0:
            return (-math.inf, math.inf)
        lo = hi = self.offset
        for w, e in zip(self.weights, self.elements):
            if w > 0:
                elo, ehi = e.output_range
                lo += float(w) * elo
                hi += float(w) * ehi
        return (float(lo), float(hi))

    @property
    def state_description(self) -> str:
        return f"vector of the {self.size} element outputs w_i, shape ({self.size},)"

    @property
    def is_piecewise_linear(self) -> bool:
        return all(e.is_piecewise_linear for e in self.elements)

    def boundary_curves(self) -> tuple[Curve, Curve]:
        """(Gamma_l, Gamma_r) = offset + slope u + sum_i weights_i (gamma_l,i, gamma_r,i).

        The output always lies in [Gamma_r(u), Gamma_l(u)]; Gamma_r is the ascending
        branch from the all-low state, Gamma_l the descending one from the all-high state.
        """
        left = weighted_sum([e.left for e in self.elements], self.weights, self.linear_slope, self.offset)
        right = weighted_sum([e.right for e in self.elements], self.weights, self.linear_slope, self.offset)
        return left, right

    def admissible_interval(self, u: float) -> tuple[float, float]:
        """[Gamma_r(u), Gamma_l(u)]: every output the operator can have at input u."""
        lo, hi = self.state_bounds(float(u))
        base = self.offset + self.linear_slope * float(u)
        return base + float(self.weights @ lo), base + float(self.weights @ hi)

    # --- state --------------------------------------------------------------
    def state_bounds(self, u: float) -> tuple[np.ndarray, np.ndarray]:
        """(gamma_r,i(u), gamma_l,i(u)) over the elements, as two arrays."""
        lo = np.array([e.right(u) for e in self.elements], dtype=float)
        hi = np.array([e.left(u) for e in self.elements], dtype=float)
        return lo, hi

    def _bounds(self, u: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(n, m) arrays gamma_r,i(u_k), gamma_l,i(u_k)."""
        n, m = u.shape[0], self.size
        lo = np.empty((m, n))
        hi = np.empty((m, n))
        for i, e in enumerate(self.elements):
            lo[i] = e.right(u)
            hi[i] = e.left(u)
        return lo.T, hi.T

    def initial_state(self, u0: float, state0=None) -> np.ndarray:
        u0 = finite_float("u0", u0)
        if state0 is None:
            return np.array([e.initial_state(u0, None) for e in self.elements], dtype=float)
        w0 = check_vector_state("state0", state0, self.size)
        lo, hi = self.state_bounds(u0)
        for i, e in enumerate(self.elements):
            if (self.strict or e.strict) and not (lo[i] <= w0[i] <= hi[i]):
                raise ParameterError(
                    f"state0[{i}]", f"a value in [gamma_r(u0), gamma_l(u0)] = [{lo[i]}, {hi[i]}]", float(w0[i])
                )
        return clamp(w0, lo, hi)

    def output(self, state, u: float) -> float:
        return self.offset + self.linear_slope * float(u) + float(self.weights @ np.asarray(state, dtype=float))

    def advance(self, state, u_from: float, u_to: float) -> np.ndarray:
        lo, hi = self.state_bounds(float(u_to))
        return clamp(np.asarray(state, dtype=float), lo, hi)

    def branch(self, state, u: float, direction: int) -> Curve:
        """v -> offset + slope v + sum_i weights_i min{gamma_l,i(v), max{gamma_r,i(v), w_i}}.

        A ``PiecewiseLinear`` when every element's curves are piecewise linear.
        """
        state = check_vector_state("state", state, self.size)
        curves = [play_branch(e.left, e.right, float(w)) for e, w in zip(self.elements, state)]
        return weighted_sum(curves, self.weights, self.linear_slope, self.offset)

    def _apply(self, u: np.ndarray, state0):
        w0 = self.initial_state(float(u[0]), state0)
        lo, hi = self._bounds(u)
        W = clamp_scan(w0, lo, hi)
        out = W @ self.weights
        if self.linear_slope:
            out += self.linear_slope * u
        if self.offset:
            out += self.offset
        return out, W[-1].copy()

    # --- serialisation ------------------------------------------------------
    def _with_strict(self, data: dict) -> dict:
        if self.strict:
            data["strict"] = True
        return data

    def to_dict(self) -> dict:
        return self._with_strict(
            {
                "kind": "parallel_plays",
                "elements": [e.to_dict() for e in self.elements],
                "weights": self.weights.tolist(),
                "linear_slope": self.linear_slope,
                "offset": self.offset,
            }
        )


# --------------------------------------------------------------------------
# weighted sums of curves (branches and boundary curves of a parallel connection)
# --------------------------------------------------------------------------


def weighted_sum(curves, weights, slope: float = 0.0, offset: float = 0.0) -> Curve:
    """offset + slope x + sum_i weights_i c_i(x), weights >= 0 and slope >= 0.

    Exact ``PiecewiseLinear`` when every c_i is one: values on the union of the
    knots, extension slopes slope + sum_i weights_i (left/right slope of c_i).
    Otherwise a ``WeightedSumCurve``.
    """
    weights = np.asarray(weights, dtype=float)
    if all(isinstance(c, PiecewiseLinear) for c in curves):
        used = [(w, c) for w, c in zip(weights, curves) if w > 0]
        knots = np.unique(np.concatenate([c.x for _, c in used])) if used else np.array([0.0])
        vals = offset + slope * knots
        sl = sr = slope
        for w, c in used:
            vals = vals + w * np.asarray(c(knots), dtype=float)
            sl += w * c.left_slope
            sr += w * c.right_slope
        return pl_with_end_slopes(knots, vals, sl, sr)
    return WeightedSumCurve(curves, weights, slope, offset)


def pl_with_end_slopes(knots: np.ndarray, vals: np.ndarray, left_slope: float, right_slope: float) -> PiecewiseLinear:
    """The PiecewiseLinear through (knots, vals) continued with the given end slopes."""
    vals = np.maximum.accumulate(np.asarray(vals, dtype=float))  # guard against rounding
    if left_slope == 0 and right_slope == 0:
        return PiecewiseLinear.derived(knots, vals)
    span = max(1.0, float(knots[-1] - knots[0]))
    xs = np.concatenate([[knots[0] - span], knots, [knots[-1] + span]])
    ys = np.concatenate([[vals[0] - left_slope * span], vals, [vals[-1] + right_slope * span]])
    return PiecewiseLinear.derived(xs, np.maximum.accumulate(ys), extrapolation="linear")


class WeightedSumCurve(Curve):
    """offset + slope x + sum_i weights_i c_i(x) for general (not all piecewise-linear) curves."""

    def __init__(self, curves, weights, slope: float = 0.0, offset: float = 0.0):
        self.curves = list(curves)
        self.weights = np.asarray(weights, dtype=float)
        self.slope = float(slope)
        self.offset = float(offset)

    def _terms(self):
        return [(w, c) for w, c in zip(self.weights, self.curves) if w > 0]

    def __call__(self, x):
        xa = np.asarray(x, dtype=float)
        out = self.offset + self.slope * xa
        for w, c in self._terms():
            out = out + w * np.asarray(c(xa), dtype=float)
        return float(out) if np.ndim(out) == 0 else out

    @property
    def lipschitz(self) -> float:
        """slope + sum_i weights_i Lip(c_i) (an upper bound)."""
        return self.slope + float(sum(w * c.lipschitz for w, c in self._terms()))

    @property
    def range(self) -> CurveRange:
        if self.slope > 0:
            return CurveRange(-math.inf, math.inf, False, False)
        inf = sup = self.offset
        inf_att = sup_att = True
        for w, c in self._terms():
            r = c.range
            inf += w * r.inf
            sup += w * r.sup
            # a sum of non-decreasing functions attains its inf iff every term does (on a half-line)
            inf_att &= r.inf_attained
            sup_att &= r.sup_attained
        return CurveRange(inf, sup, inf_att and math.isfinite(inf), sup_att and math.isfinite(sup))

    def modulus(self, h: float, M: float) -> float:
        """An upper bound: slope min(h, 2M) + sum_i weights_i |c_i|_M(h)."""
        h = finite_float("h", h, nonnegative=True)
        M = finite_float("M", M, positive=True)
        return self.slope * min(h, 2 * M) + float(sum(w * c.modulus(h, M) for w, c in self._terms()))

    @property
    def breakpoints(self) -> np.ndarray:
        parts = [c.breakpoints for _, c in self._terms()]
        return np.unique(np.concatenate(parts)) if parts else np.empty(0)

    def derivative(self, x):
        xa = np.asarray(x, dtype=float)
        out = self.slope + 0.0 * xa
        for w, c in self._terms():
            out = out + w * np.asarray(c.derivative(xa), dtype=float)
        return float(out) if np.ndim(out) == 0 else out

    def to_dict(self) -> dict:
        return {
            "kind": "weighted_sum",
            "offset": self.offset,
            "slope": self.slope,
            "weights": self.weights.tolist(),
            "curves": [c.to_dict() for c in self.curves],
        }


# --------------------------------------------------------------------------
# Prandtl-Ishlinskii
# --------------------------------------------------------------------------


class PrandtlIshlinskii(ParallelPlays):
    """Prandtl-Ishlinskii operator linear_slope * u + sum_i weights_i Play(widths_i)(u).

    With ``saturations=[(lower_i, upper_i), ...]`` the elements are
    ``SaturatedPlay(widths_i, lower_i, upper_i)`` (slope 1) instead, as in the
    paper's numerical section (saturated PI plays in parallel, Krejci 1996).
    Default state: every play at w_i = u0 - widths_i (its gamma_r).
    """

    def __init__(self, widths, weights, linear_slope: float = 0.0, saturations=None, *, strict: bool = False):
        widths = operator_array("widths", widths, min_len=1)
        if np.any(widths <= 0):
            i = int(np.flatnonzero(widths <= 0)[0])
            raise ParameterError("widths", "widths > 0", f"widths[{i}]={float(widths[i])!r}")
        weights_arr = operator_array("weights", weights, ndim=None)
        if weights_arr.shape != widths.shape:
            raise ParameterError("weights", f"{widths.size} weights (one per width)", f"shape {weights_arr.shape}")
        self.widths = widths
        if saturations is None:
            self.saturations = None
            elements = [Play(a, strict=strict) for a in widths]
        else:
            sat = _saturation_pairs(saturations, widths.size)
            self.saturations = sat
            elements = [SaturatedPlay(a, lo, hi, strict=strict) for a, (lo, hi) in zip(widths, sat)]
        super().__init__(elements, weights_arr, linear_slope, 0.0, strict=strict)

    def to_dict(self) -> dict:
        return self._with_strict(
            {
                "kind": "prandtl_ishlinskii",
                "widths": self.widths.tolist(),
                "weights": self.weights.tolist(),
                "linear_slope": self.linear_slope,
                "saturations": None if self.saturations is None else [list(p) for p in self.saturations],
            }
        )


def _saturation_pairs(saturations, m: int) -> list[tuple[float, float]]:
    try:
        arr = np.asarray(saturations, dtype=float)
    except (TypeError, ValueError):
        raise ParameterTypeError("saturations", "a list of (lower, upper) pairs", saturations) from None
    if arr.shape != (m, 2):
        raise ParameterTypeError("saturations", f"{m} (lower, upper) pairs, shape ({m}, 2)", f"shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise ParameterError("saturations", "finite levels", saturations)
    bad = np.flatnonzero(~(arr[:, 1] > arr[:, 0]))
    if bad.size:
        i = int(bad[0])
        raise ParameterError("saturations", "lower < upper in every pair", f"saturations[{i}]={arr[i].tolist()}")
    return [(float(lo), float(hi)) for lo, hi in arr]


# --------------------------------------------------------------------------
# Krasnosel'skii-Pokrovskii
# --------------------------------------------------------------------------


class KPHysteron(GeneralizedPlay):
    """Krasnosel'skii-Pokrovskii hysteron (KP kernel) with thresholds s1 < s2 and ridge width a.

    Ridge R(x) = -1 (x <= 0), -1 + 2x/a (0 <= x <= a), 1 (x >= a).  The kernel
    follows R(u - s2) on increasing inputs and R(u - s1 + a) on decreasing ones,
    i.e. it is the generalized play with gamma_r(u) = R(u - s2), gamma_l(u) =
    R(u - s1 + a) (ramps on [s2, s2 + a] and [s1 - a, s1]); output range [-1, 1],
    Lipschitz 2/a.  References: M. A. Krasnosel'skii, A. V. Pokrovskii, *Systems
    with Hysteresis*, Springer 1989; the KP kernel as used by H. T. Banks,
    A. J. Kurdila, G. Webb, "Identification of hysteretic control influence
    operators representing smart actuators, Part I: formulation", Math. Problems
    in Engineering 3 (1997) 287-328.
    """

    def __init__(self, s1: float, s2: float, a: float, *, strict: bool = False):
        self.s1 = operator_number("s1", s1)
        self.s2 = operator_number("s2", s2)
        self.a = operator_number("a", a, positive=True)
        if not self.s1 < self.s2:
            raise ParameterError("s2", f"a threshold > s1 ({self.s1}) (Preisach half-plane s1 < s2)", s2)
        right = PiecewiseLinear([self.s2, self.s2 + self.a], [-1.0, 1.0])
        left = PiecewiseLinear([self.s1 - self.a, self.s1], [-1.0, 1.0])
        super().__init__(left, right, strict=strict)

    @staticmethod
    def ridge(x, a: float):
        """R(x) = clip(-1 + 2 x / a, -1, 1)."""
        return np.clip(-1.0 + 2.0 * np.asarray(x, dtype=float) / a, -1.0, 1.0)

    def to_dict(self) -> dict:
        return self._with_strict({"kind": "kp_hysteron", "s1": self.s1, "s2": self.s2, "a": self.a})


class KPOperator(ParallelPlays):
    """Weighted KP operator: sum_k weights_k KPHysteron(s1_k, s2_k, a) over a triangular grid.

    The grid discretises the Preisach half-plane {s1 < s2} restricted to
    [s_min, s_max]^2: with nodes g_0 < ... < g_{n-1} equally spaced on
    [s_min, s_max], the hysterons are all pairs (s1, s2) = (g_i, g_j), i < j, in
    lexicographic order -- n (n - 1) / 2 of them (``grid``).  ``weights``: None
    (uniform 1/N, output range [-1, 1]), N values in that order, or an (n, n)
    array whose strictly upper triangle is used.  Weights >= 0.  At most ``MAX_NODES`` nodes.
    """

    #: n (n - 1) / 2 hysterons, one Python object each, every one advanced at every event of a solve: 50 nodes
    #: (1225 hysterons) take ~10-20 s for a few periods of a sine (docs/errors.md, "Limits"); 500 took hours.
    MAX_NODES = 50

    def __init__(self, s_min: float, s_max: float, n: int, a: float, weights=None, *, strict: bool = False):
        self.s_min = operator_number("s_min", s_min)
        self.s_max = operator_number("s_max", s_max)
        if not self.s_max > self.s_min:
            raise ParameterError("s_max", f"a value > s_min ({self.s_min})", s_max)
        if isinstance(n, bool) or not isinstance(n, Integral):
            raise ParameterTypeError("n", "an integer number of grid nodes", n)
        if n < 2:
            raise ParameterError("n", "at least 2 grid nodes", n)
        if n > self.MAX_NODES:
            raise ParameterError("n", f"at most {self.MAX_NODES} grid nodes (n (n - 1) / 2 hysterons)", n)
        self.n = int(n)
        self.a = operator_number("a", a, positive=True)
        nodes = np.linspace(self.s_min, self.s_max, self.n)
        iu, ju = np.triu_indices(self.n, 1)
        self.grid = np.column_stack([nodes[iu], nodes[ju]])
        N = self.grid.shape[0]
        if weights is None:
            w = np.full(N, 1.0 / N)
        else:
            w = operator_array("weights", weights, ndim=None)
            if w.shape == (self.n, self.n):
                w = w[iu, ju]
            elif w.shape != (N,):
                raise ParameterError(
                    "weights", f"{N} weights (one per hysteron) or an ({self.n}, {self.n}) array", f"shape {w.shape}"
                )
        elements = [KPHysteron(s1, s2, self.a, strict=strict) for s1, s2 in self.grid]
        super().__init__(elements, w, 0.0, 0.0, strict=strict)

    def to_dict(self) -> dict:
        return self._with_strict(
            {
                "kind": "kp_operator",
                "s_min": self.s_min,
                "s_max": self.s_max,
                "n": self.n,
                "a": self.a,
                "weights": self.weights.tolist(),
            }
        )
