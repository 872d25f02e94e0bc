"""Strategies of the operator claims: plays with non-Lipschitz-like curves, input pairs, windows, states.

Moved verbatim from the former single module (the same draws in the same order); the constants
below are the ranges the claims' texts quote (docs/claims/lipschitz_estimate.md).
"""

from __future__ import annotations

import functools
import math

import numpy as np
from hypothesis import strategies as st

from ... import strategies as S
from ...cases import OperatorCase
from ...coverage import cover
from ...curves import PiecewiseLinear, TanhCurve
from ...errors import ParameterError
from ...operators import GeneralizedPlay
from .measurement import structure

#: the largest number of samples an input pair is drawn with (a window may insert one more)
MAX_SAMPLES = 20
#: sample spacing of the common grid
DT = (0.01, 1.0)
#: decades of the inputs' amplitude
AMPLITUDE_EXP = (-3.0, 1.0)
#: where the inputs are centred: the generalized plays, the numerical section's models
CENTER = (-3.0, 3.0)
CENTER_NUMERICAL = (-1.0, 8.0)
#: the smallest |x - c| of the sqrt proxy's knots (decade), and its scale
SQRT_X_MIN_EXP = -8
SQRT_SCALE = (0.1, 2.0)
#: near-jumps: decades of the width, and the height
JUMP_WIDTH_EXP = (-7.0, -2.0)
JUMP_HEIGHT = (0.1, 2.0)
#: the steepest slope the strategies draw (a near-jump of the largest height and the smallest width)
MAX_SLOPE = JUMP_HEIGHT[1] / 10.0 ** JUMP_WIDTH_EXP[0]
#: the steepest slope of a sqrt proxy (its first segment next to the cusp)
SQRT_MAX_SLOPE = SQRT_SCALE[1] / math.sqrt(10.0 ** SQRT_X_MIN_EXP)
#: how far a non-admissible initial state may lie outside the admissible interval (per element)
STATE_OFFSET = 2.0

#: abscissae of the sqrt proxy: 0, +-1e-8 ... +-10 (slope up to 1e4 at 0)
_SQRT_X = np.concatenate([-np.logspace(1, SQRT_X_MIN_EXP, 10), [0.0], np.logspace(SQRT_X_MIN_EXP, 1, 10)])

def sqrt_proxy(scale: float, center: float, y0: float, extrapolation: str = "linear") -> PiecewiseLinear:
    """Piecewise-linear interpolant of y0 + scale sign(x - c) sqrt|x - c| at 0, +-1e-8, ..., +-10.

    A stand-in for the non-Lipschitz continuous curve (slope up to 1e4 scale at c;
    the exact sqrt has an infinite slope there, and ``CallableCurve`` requires a
    finite declared Lipschitz bound).
    """
    x = center + _SQRT_X
    y = y0 + scale * np.sign(_SQRT_X) * np.sqrt(np.abs(_SQRT_X))
    return PiecewiseLinear(x, y, extrapolation=extrapolation)


def _shifted(curve: PiecewiseLinear, dx: float, dy: float) -> PiecewiseLinear:
    return PiecewiseLinear(curve.x + dx, curve.y + dy, extrapolation=curve.extrapolation)


#: 0 exactly, or a float in [0, 1] (built once: see ``strategies.floats_in``)
_ZERO_OR_UNIT = st.just(0.0) | S.floats_in(0.0, 1.0)


@st.composite
def steep_plays(draw):
    """Generalized plays whose curves approximate non-Lipschitz continuous ones (sqrt cusp, near-jumps).

    gamma_l(x) = f(x + a) + g, gamma_r(x) = f(x - a) with a, g >= 0 (so gamma_r <= gamma_l;
    a = g = 0 gives gamma_r = gamma_l).
    """
    kind = draw(S.sampled(("sqrt", "jump", "staircase")))
    if kind == "sqrt":
        f = sqrt_proxy(draw(S.floats_in(*SQRT_SCALE)), draw(S.floats_in(-2.0, 2.0)), draw(S.floats_in(-1.0, 1.0)),
                       draw(S.sampled(("linear", "constant"))))
        cover("curve:sqrt-proxy(slope<=2e4)")
    else:
        n_jumps = 1 if kind == "jump" else draw(st.integers(2, 4))
        c0 = draw(S.floats_in(-3.0, 1.0))
        xs, ys = [], []
        y = draw(S.floats_in(-1.0, 1.0))
        x = c0
        for _ in range(n_jumps):
            width = 10.0 ** draw(S.floats_in(*JUMP_WIDTH_EXP))
            height = draw(S.floats_in(*JUMP_HEIGHT))
            xs += [x, x + width]
            ys += [y, y + height]
            x += width + draw(S.floats_in(0.05, 1.5))
            y += height
        f = PiecewiseLinear(xs, ys)
        cover(f"curve:near-jump({kind})")
    a = draw(_ZERO_OR_UNIT)
    g = draw(_ZERO_OR_UNIT)
    if a == 0 and g == 0:
        cover("pair:gamma_r=gamma_l")
    return GeneralizedPlay(_shifted(f, -a, g), _shifted(f, a, 0.0))


class TanhPlay(GeneralizedPlay):
    """The generalized play of ``strategies.smooth_plays``: tanh curves of equal bounds and width.

    gamma_l centred at c - a, gamma_r at c + a (a >= 0), so gamma_r(x) = gamma_l(x - 2a) <= gamma_l(x)
    analytically (tanh is increasing); the grid check of the base constructor (2e5 points,
    tens of ms per draw) is not repeated.  It serialises as a plain ``generalized_play``.
    """

    def __init__(self, lower: float, upper: float, center: float, a: float, width: float):
        if not a >= 0:
            raise ParameterError("a", "a value >= 0 (gamma_r <= gamma_l)", a)
        self.left = TanhCurve(lower, upper, center - a, width)
        self.right = TanhCurve(lower, upper, center + a, width)
        self.strict = False


@functools.lru_cache(maxsize=512)
def _tanh_play(lower: float, upper: float, center: float, a: float, width: float) -> GeneralizedPlay:
    return TanhPlay(lower, upper, center, a, width)


@st.composite
def tanh_plays(draw):
    """As ``strategies.smooth_plays`` with random bounds: tanh curves, bounds approached, never attained."""
    lo = draw(S.floats_in(-2.0, 1.0))
    hi = lo + draw(S.floats_in(0.2, 4.0))
    c = draw(S.floats_in(-2.0, 2.0))
    a = draw(S.floats_in(0.0, 2.0))
    width = draw(S.floats_in(0.2, 3.0))
    cover("curve:smooth-unattained-bounds")
    return _tanh_play(lo, hi, c, a, width)


def as_stated_plays():
    """Every kind of continuous non-decreasing gamma_r <= gamma_l the strategies build.

    Piecewise-linear and steep curves are drawn twice as often as tanh ones (exact maxima).
    """
    pl = S.generalized_plays()
    return st.one_of(pl, S.generalized_plays(touching=True), steep_plays(), pl, steep_plays(), tanh_plays())


def _knots_of(op) -> np.ndarray:
    xs = []
    for e in structure(op)[0]:
        for c in (e.left, e.right):
            if isinstance(c, PiecewiseLinear):
                xs.append(c.x)
            else:
                xs.append(np.asarray([getattr(c, "center", 0.0)]))
    return np.unique(np.concatenate(xs))


@st.composite
def input_pair(draw, op, center_lo: float, center_hi: float, n_max: int = MAX_SAMPLES, allow_equal: bool = True):
    """(t, u1, u2): a common grid and two piecewise-linear inputs of many relative shapes."""
    n = draw(st.integers(2, n_max))
    dt = draw(S.fixed_lists(S.floats_in(*DT), n - 1))
    t = np.concatenate([[0.0], np.cumsum(dt)])
    amp = 10.0 ** draw(S.floats_in(*AMPLITUDE_EXP))
    cover("input:amplitude-" + ("small" if amp < 0.05 else "large" if amp > 2 else "moderate"))
    c = draw(S.floats_in(center_lo, center_hi))
    b = np.asarray(draw(S.fixed_lists(S.floats_in(-1.0, 1.0), n)))
    shape = draw(S.sampled(("random", "decaying-oscillation", "monotone")))
    cover(f"input:{shape}")
    k = np.arange(n)
    if shape == "decaying-oscillation":
        b = (-1.0) ** k * (1.0 - k / n) * (0.5 + 0.5 * np.abs(b))
    elif shape == "monotone":
        b = np.cumsum(np.abs(b))
        b = 2 * b / max(b[-1], 1e-300) - 1
    u1 = c + amp * b
    knots = _knots_of(op)
    if draw(st.booleans()):  # some samples exactly at curve knots
        idx = draw(st.lists(st.integers(0, n - 1), min_size=1, max_size=max(1, n // 2)))
        for i in idx:
            u1[i] = draw(st.sampled_from(list(knots)))
        cover("input:samples-at-knots")
    kinds = ["equal", "shift", "partial", "diverge", "perturbed", "independent", "scaled"]
    kind = draw(st.sampled_from(kinds if allow_equal else kinds[1:]))
    cover(f"inputs:{kind}")
    if kind == "equal":
        u2 = u1.copy()
    elif kind == "shift":
        u2 = u1 + draw(S.sampled((-1.0, 1.0))) * 10.0 ** draw(S.floats_in(-4.0, 0.5))
    elif kind == "partial":
        a = draw(st.integers(0, n - 1))
        z = draw(st.integers(a, n - 1))
        d = 10.0 ** draw(S.floats_in(-4.0, 0.5))
        u2 = u1.copy()
        u2[a:z + 1] += d * np.asarray(draw(S.fixed_lists(S.floats_in(-1.0, 1.0), z - a + 1)))
    elif kind == "diverge":  # equal up to a sample, then drifting apart monotonically
        a = draw(st.integers(0, n - 1))
        d = draw(S.sampled((-1.0, 1.0))) * 10.0 ** draw(S.floats_in(-4.0, 0.5))
        ramp = np.clip(k - a, 0, None) / max(n - 1 - a, 1)
        u2 = u1 + d * ramp
    elif kind == "perturbed":
        d = 10.0 ** draw(S.floats_in(-6.0, 0.0))
        u2 = u1 + d * np.asarray(draw(S.fixed_lists(S.floats_in(-1.0, 1.0), n)))
    elif kind == "independent":
        u2 = c + amp * np.asarray(draw(S.fixed_lists(S.floats_in(-1.0, 1.0), n)))
    else:
        u2 = c + draw(S.floats_in(0.0, 2.0)) * (u1 - c)
    return t, u1, u2


def insert_point(t, u1, u2, j: int, theta: float):
    """Add the sample at t_j + theta (t_{j+1} - t_j) (same inputs); returns the new arrays and its index."""
    tau = t[j] + theta * (t[j + 1] - t[j])
    if not (t[j] < tau < t[j + 1]):
        return t, u1, u2, j
    v1 = u1[j] + theta * (u1[j + 1] - u1[j])
    v2 = u2[j] + theta * (u2[j + 1] - u2[j])
    return (np.insert(t, j + 1, tau), np.insert(u1, j + 1, v1), np.insert(u2, j + 1, v2), j + 1)


@st.composite
def window(draw, t, u1, u2):
    """(t, u1, u2, (i1, i2)); t1 is a sample or a point inside a sample interval."""
    n = t.size
    if n > 1 and draw(st.booleans()):
        j = draw(st.integers(0, n - 2))
        t, u1, u2, i1 = insert_point(t, u1, u2, j, draw(S.floats_in(0.01, 0.99)))
        cover("window:t1-inside-interval")
    else:
        i1 = draw(st.integers(0, n - 1))
        cover("window:t1=0" if i1 == 0 else "window:t1-at-sample")
    i2 = draw(st.integers(i1, t.size - 1))
    if i2 == i1:
        cover("window:degenerate")
    return t, u1, u2, (i1, i2)


def _state(draw, op, u0, mode: str):
    """An initial state: admissible at u0, or (mode 'any') possibly outside [gamma_r(u0), gamma_l(u0)]."""
    w = draw(S.admissible_states(op, u0))
    if mode == "any" and draw(st.booleans()):
        offsets = S.fixed_lists(S.floats_in(-STATE_OFFSET, STATE_OFFSET), np.size(w))
        off = np.asarray(draw(offsets))
        w = (w + off) if np.ndim(w) else float(w + off[0])
        cover("state:non-admissible")
    return w


def _project(op, u0, w):
    """The state admissible at u0 nearest to w (element-wise)."""
    s = op.initial_state(float(u0), w)
    return float(s) if np.ndim(s) == 0 else np.asarray(s, float)


@st.composite
def operator_cases(draw, ops, *, center=CENTER, states: str = "admissible"):
    """OperatorCase over ``ops``.

    ``states``: "admissible" (each w0k admissible at u_k(0); sometimes the two
    equal where possible), "equal" (one w0, given raw to both inputs and
    projected by (rv) at the two u_k(0)), "any" (arbitrary states, projected by (rv)).
    """
    op = draw(ops)
    # one initial state and equal inputs: H(u, w0) = H(u, w0), nothing to test
    t, u1, u2 = draw(input_pair(op, *center, allow_equal=states != "equal"))
    t, u1, u2, win = draw(window(t, u1, u2))
    w01 = _state(draw, op, u1[0], states)
    if states == "equal":
        w02 = w01
        cover("state:equal")
    else:
        how = draw(S.sampled(("own", "same-projected")))
        w02 = _state(draw, op, u2[0], states) if how == "own" else _project(op, u2[0], w01)
    return OperatorCase(op.to_dict(), t, u1, u2, w01, w02, win, _built=op)
