"""Hypothesis strategies for everything the paper's statements quantify over.

Small composable pieces, in the style of Hypothesis's own strategies: curves
(flat segments, saturation, steep and shallow slopes, bounds attained or not),
ordered curve pairs gamma_r <= gamma_l (touching or not), generalized plays and
the numerical section's vector-memory models, admissible initial states (on
either boundary curve, on both at once, in the interior), input signals of every
family at the edges of their hypotheses, and gains K across decades.  Every
strategy tags what it drew with ``kpverify.coverage.cover`` so that a verdict
can say what the search saw.  Arguments are checked and errors name them.
"""

from __future__ import annotations

import functools
import math

import numpy as np
from hypothesis import strategies as st

from .coverage import cover
from .curves import PiecewiseLinear, TanhCurve
from .errors import ParameterError
from .operators import GeneralizedPlay, KPOperator, MSMAModel, PrandtlIshlinskii
from .signals import Constant, PiecewiseLinearSignal, SaturatingBurst, Sine, Step

__all__ = [
    "floats_in", "gains", "slopes", "pl_curves", "curve_pairs", "generalized_plays", "smooth_plays",
    "numerical_section_operators", "admissible_states", "constants", "steps", "sines", "pl_signals",
    "triangle_waves", "bursts", "signals", "vector_states",
]


def _check_range(name_lo: str, lo: float, name_hi: str, hi: float) -> None:
    if not (math.isfinite(lo) and math.isfinite(hi)):
        raise ParameterError(name_lo, "finite bounds", (lo, hi))
    if not lo <= hi:
        raise ParameterError(name_hi, f"a value >= {name_lo} ({lo})", hi)


@functools.lru_cache(maxsize=4096)
def _floats(lo: float, hi: float, lo_neg: bool, hi_neg: bool) -> st.SearchStrategy[float]:
    # the sign bits are part of the key: st.floats(-0.0, x) draws -0.0, st.floats(0.0, x) does not
    return st.floats(lo, hi, allow_nan=False, allow_infinity=False, allow_subnormal=False)


def floats_in(lo: float, hi: float) -> st.SearchStrategy[float]:
    """Finite floats in [lo, hi], edges included (no NaN, no inf, no subnormals).

    The strategy object is built once per (lo, hi) (strategies are immutable): a strategy drawn
    inside a composite is otherwise rebuilt and re-validated by Hypothesis at every draw.
    """
    _check_range("lo", lo, "hi", hi)
    lo, hi = float(lo), float(hi)
    return _floats(lo, hi, math.copysign(1.0, lo) < 0, math.copysign(1.0, hi) < 0)


@functools.lru_cache(maxsize=1024)
def fixed_lists(elements: st.SearchStrategy, n: int) -> st.SearchStrategy[list]:
    """``st.lists(elements, min_size=n, max_size=n)``, built once per (elements, n) (see ``floats_in``)."""
    return st.lists(elements, min_size=n, max_size=n)


_SAMPLED: dict = {}
_PLAYS: dict = {}


def _built_once(table: dict, key, build):
    """``table[key]``, built by ``build()`` the first time (a table past 1024 entries starts afresh).  For the
    strategies whose arguments lru_cache cannot key (values that compare equal but draw differently)."""
    strategy = table.get(key)
    if strategy is None:
        if len(table) >= 1024:
            table.clear()
        strategy = table[key] = build()
    return strategy


def sampled(options: tuple) -> st.SearchStrategy:
    """``st.sampled_from(options)`` built once per tuple of options (see ``floats_in``); keyed by the
    options' types and reprs, so 1, 1.0, True and 0.0, -0.0 stay apart."""
    return _built_once(_SAMPLED, tuple((type(o), repr(o)) for o in options), lambda: st.sampled_from(tuple(options)))


def gains(lo: float = 1e-2, hi: float = 1e3) -> st.SearchStrategy[float]:
    """K > 0 log-uniform across decades, with the paper's K = 10 and 50 as explicit draws."""
    _check_range("lo", lo, "hi", hi)
    if not lo > 0:
        raise ParameterError("lo", "a gain > 0", lo)
    return _gains(float(lo), float(hi))


@functools.lru_cache(maxsize=256)
def _gains(lo: float, hi: float) -> st.SearchStrategy[float]:
    def tag(k):
        cover(f"K:1e{int(math.floor(math.log10(k)))}")
        return k

    paper = [k for k in (10.0, 50.0) if lo <= k <= hi]
    base = floats_in(math.log10(lo), math.log10(hi)).map(lambda e: float(min(max(10.0 ** e, lo), hi)))
    return (st.sampled_from(paper) | base if paper else base).map(tag)


@functools.lru_cache(maxsize=None)
def slopes() -> st.SearchStrategy[float]:
    """Segment slopes: flat, shallow, ordinary and steep."""
    return st.one_of(
        st.just(0.0).map(lambda s: (cover("slope:flat"), s)[1]),
        floats_in(0.01, 0.3).map(lambda s: (cover("slope:shallow"), s)[1]),
        floats_in(0.3, 3.0).map(lambda s: (cover("slope:ordinary"), s)[1]),
        floats_in(3.0, 30.0).map(lambda s: (cover("slope:steep"), s)[1]),
    )


@functools.lru_cache(maxsize=256)
def _unique_lists(elements, n: int):
    return st.lists(elements, min_size=n, max_size=n, unique=True)


@st.composite
def _knots(draw, n_min: int, n_max: int, x_lo: float, x_hi: float):
    n = draw(st.integers(n_min, n_max))
    xs = draw(_unique_lists(floats_in(x_lo, x_hi), n))
    xs = sorted(round(x, 6) for x in xs)
    out = [xs[0]]
    for x in xs[1:]:
        if x - out[-1] >= 1e-3:
            out.append(x)
    if len(out) < n_min:
        out = list(np.linspace(x_lo, x_hi, n_min))
    return np.asarray(out, dtype=float)


@st.composite
def pl_curves(draw, *, y0_lo: float = -2.0, y0_hi: float = 2.0, x_lo: float = -5.0, x_hi: float = 5.0,
              max_knots: int = 6, extrapolation=None):
    """A non-decreasing piecewise-linear curve; ``extrapolation`` None draws both kinds."""
    _check_range("y0_lo", y0_lo, "y0_hi", y0_hi)
    x = draw(_knots(2, max_knots, x_lo, x_hi))
    s = draw(fixed_lists(slopes(), x.size - 1))
    y0 = draw(floats_in(y0_lo, y0_hi))
    y = np.concatenate([[y0], y0 + np.cumsum(np.asarray(s) * np.diff(x))])
    ext = extrapolation or draw(sampled(("constant", "linear")))
    cover(f"curve:{'saturating' if ext == 'constant' else 'unbounded-or-linear'}")
    return PiecewiseLinear(x, y, extrapolation=ext)


@st.composite
def curve_pairs(draw, *, lower: float | None = None, upper: float | None = None, touching=None,
                extrapolation=None, max_knots: int = 6, x_lo: float = -5.0, x_hi: float = 5.0):
    """(gamma_l, gamma_r) piecewise linear with gamma_r <= gamma_l on a common knot grid.

    ``lower``/``upper`` confine both curves' values to [lower, upper] (saturating
    curves, bounds attained).  ``touching`` True sets a zero gap at one knot: there
    gamma_r = gamma_l unless gamma_l (a running maximum) is held up by a larger gap
    at an earlier knot, so about a third of these draws do not touch; False keeps a
    positive gap everywhere, None draws either (including gamma_r = gamma_l
    everywhere: a single-valued H).
    """
    if lower is not None and upper is not None:
        _check_range("lower", lower, "upper", upper)
    x = draw(_knots(2, max_knots, x_lo, x_hi))
    n = x.size
    s = np.asarray(draw(fixed_lists(slopes(), n - 1)))
    y_r = np.concatenate([[0.0], np.cumsum(s * np.diff(x))])
    gap_kind = draw(sampled(("none", "some", "positive"))) if touching is None else (
        "some" if touching else "positive")
    if gap_kind == "none":
        gaps = np.zeros(n)
        cover("pair:gamma_r=gamma_l")
    else:
        gaps = np.asarray(draw(fixed_lists(floats_in(0.0, 2.0), n)))
        if gap_kind == "some":
            gaps[draw(st.integers(0, n - 1))] = 0.0
            cover("pair:touching")
        else:
            gaps = np.maximum(gaps, 0.05)
            cover("pair:separated")
    y_l = np.maximum.accumulate(y_r + gaps)
    bounded = lower is not None or upper is not None
    span = float(y_l.max())  # y_r[0] = 0 is the minimum of both curves
    if bounded:
        lo = -2.0 if lower is None else lower
        hi = (lo + 4.0) if upper is None else upper
        lo = hi - 4.0 if lower is None else lo
        if span > hi - lo:
            y_r, y_l, span = y_r * (hi - lo) / span, y_l * (hi - lo) / span, hi - lo
        base = lo + draw(floats_in(0.0, 1.0)) * ((hi - lo) - span)
    else:
        base = draw(floats_in(-2.0, 2.0))
    y_r, y_l = y_r + base, y_l + base
    ext = "constant" if bounded else (extrapolation or draw(sampled(("constant", "linear"))))
    if ext == "linear":
        sl = draw(slopes())
        sr = draw(slopes())
        xs = np.concatenate([[x[0] - 1.0], x, [x[-1] + 1.0]])
        y_r = np.concatenate([[y_r[0] - sl], y_r, [y_r[-1] + sr]])
        y_l = np.concatenate([[y_l[0] - sl], y_l, [y_l[-1] + sr]])
        x = xs
        cover("pair:linear-extension")
    else:
        cover("pair:saturating")
    if np.any(np.diff(y_r) == 0) or np.any(np.diff(y_l) == 0):
        cover("pair:flat-segment")
    return PiecewiseLinear(x, y_l, extrapolation=ext), PiecewiseLinear(x, y_r, extrapolation=ext)


def generalized_plays(**kw) -> st.SearchStrategy[GeneralizedPlay]:
    """Generalized plays with piecewise-linear curves (see ``curve_pairs`` for the options).

    Built once per set of options (keyed by the options' types and reprs; see ``floats_in``).
    """
    return _built_once(_PLAYS, tuple(sorted((k, type(v), repr(v)) for k, v in kw.items())),
                       lambda: curve_pairs(**kw).map(lambda p: GeneralizedPlay(left=p[0], right=p[1])))


@st.composite
def smooth_plays(draw, lower: float = 0.0, upper: float = 3.0):
    """Generalized plays with tanh curves: bounds approached, never attained."""
    _check_range("lower", lower, "upper", upper)
    c = draw(floats_in(-2.0, 2.0))
    a = draw(floats_in(0.0, 2.0))
    width = draw(floats_in(0.2, 3.0))
    cover("curve:smooth-unattained-bounds")
    return GeneralizedPlay(TanhCurve(lower, upper, c - a, width), TanhCurve(lower, upper, c + a, width))


@st.composite
def numerical_section_operators(draw):
    """The vector-memory models of the numerical section: the MSMA-like model, PI and KP operators."""
    kind = draw(sampled(("msma", "msma-perturbed", "prandtl-ishlinskii", "kp")))
    cover(f"operator:{kind}")
    if kind == "msma":
        return MSMAModel()
    if kind == "msma-perturbed":
        widths = draw(fixed_lists(floats_in(0.2, 2.0), 3))
        slopes_ = draw(fixed_lists(floats_in(0.2, 1.0), 3))
        return MSMAModel(widths=widths, slopes=slopes_)
    if kind == "prandtl-ishlinskii":
        m = draw(st.integers(1, 3))
        widths = draw(fixed_lists(floats_in(0.1, 2.0), m))
        weights = draw(fixed_lists(floats_in(0.1, 1.0), m))
        sat = draw(st.booleans())
        return PrandtlIshlinskii(widths, weights, saturations=[(0.0, 1.0)] * m if sat else None)
    n = draw(st.integers(2, 3))
    return KPOperator(0.0, 3.0, n, draw(floats_in(0.2, 1.0)))


@st.composite
def admissible_states(draw, op, u0: float):
    """w0 in [gamma_r(u0), gamma_l(u0)]: on gamma_r, on gamma_l, on both, or inside (per element)."""
    lo, hi = op.state_bounds(u0)
    if op.scalar_memory:
        return _pick(draw, lo, hi, "")
    return np.asarray([_pick(draw, float(a), float(b), "element-") for a, b in zip(lo, hi)])


def _pick(draw, lo: float, hi: float, prefix: str) -> float:
    if lo == hi:
        cover(f"state:{prefix}on-both-curves")
        return lo
    where = draw(sampled(("right", "left", "interior")))
    cover(f"state:{prefix}on-gamma_{'r' if where == 'right' else 'l'}" if where != "interior" else f"state:{prefix}interior")
    if where == "right":
        return lo
    if where == "left":
        return hi
    return float(lo + (hi - lo) * draw(floats_in(0.0, 1.0)))


# --- signals ------------------------------------------------------------

def constants(lo: float, hi: float) -> st.SearchStrategy:
    """Constant inputs r = R with R in [lo, hi]."""
    _check_range("lo", lo, "hi", hi)
    return floats_in(lo, hi).map(lambda v: (cover("signal:constant"), Constant(v))[1])


@st.composite
def steps(draw, lo: float, hi: float, t0_max: float = 1.0):
    """Steps from ``initial`` to ``value`` (both in [lo, hi]) with a rise time (Lipschitz) > 0."""
    _check_range("lo", lo, "hi", hi)
    v0, v1 = draw(floats_in(lo, hi)), draw(floats_in(lo, hi))
    t0 = draw(floats_in(0.0, t0_max))
    rise = draw(floats_in(1e-3, 1.0))
    cover("signal:step")
    return Step(v1, t0, rise=rise, initial=v0)


@st.composite
def sines(draw, lo: float, hi: float, omega_lo: float = 0.1, omega_hi: float = 100.0):
    """offset + A sin(omega t + phase) with values in [lo, hi]; periods short and long."""
    _check_range("lo", lo, "hi", hi)
    mid = draw(floats_in(lo, hi))
    amp = draw(floats_in(0.0, min(mid - lo, hi - mid)))
    omega = 10.0 ** draw(floats_in(math.log10(omega_lo), math.log10(omega_hi)))
    phase = draw(floats_in(-math.pi, math.pi))
    cover("signal:sine:" + ("fast" if omega > 10 else "slow" if omega < 1 else "moderate"))
    if amp == min(mid - lo, hi - mid) and amp > 0:
        cover("signal:grazes-bound")
    return Sine(mid, amp, omega, phase)


@st.composite
def pl_signals(draw, lo: float, hi: float, t_max: float = 5.0, max_knots: int = 6):
    """Piecewise-linear inputs with values in [lo, hi], constant after the last knot (convergent)."""
    _check_range("lo", lo, "hi", hi)
    n = draw(st.integers(2, max_knots))
    ts = sorted(set(round(x, 6) for x in draw(fixed_lists(floats_in(1e-3, t_max), n - 1))))
    t = np.concatenate([[0.0], ts])
    v = np.asarray(draw(fixed_lists(floats_in(lo, hi), t.size)))
    cover("signal:piecewise-linear-eventually-constant")
    return PiecewiseLinearSignal(t, v)


@st.composite
def triangle_waves(draw, lo: float, hi: float, period_lo: float = 0.1, period_hi: float = 20.0):
    """Periodic piecewise-linear inputs (one period of 2-4 knots, repeated)."""
    _check_range("lo", lo, "hi", hi)
    T = 10.0 ** draw(floats_in(math.log10(period_lo), math.log10(period_hi)))
    k = draw(st.integers(1, 3))
    inner = sorted(set(draw(fixed_lists(floats_in(0.05, 0.95), k))))
    t = np.unique(np.concatenate([[0.0], np.asarray(inner) * T, [T]]))
    v = np.asarray(draw(fixed_lists(floats_in(lo, hi), t.size - 1)))
    v = np.concatenate([v, [v[0]]])
    cover("signal:triangle-periodic")
    return PiecewiseLinearSignal(t, v, period=T)


@st.composite
def bursts(draw, limit_lo: float, limit_hi: float):
    """The Fig. 4 family a1 t^n/(h^n+t^n) + a2 N(t; mu, sigma) sin(omega t), limit a1."""
    _check_range("limit_lo", limit_lo, "limit_hi", limit_hi)
    a1 = draw(floats_in(limit_lo, limit_hi))
    cover("signal:fig4-burst")
    return SaturatingBurst(a1, draw(floats_in(0.0, 0.2)), draw(sampled((1.0, 2.0, 4.0))),
                           draw(floats_in(0.05, 1.0)), draw(floats_in(0.05, 0.3)), draw(floats_in(0.0, 1.0)),
                           draw(floats_in(1.0, 100.0)))


def signals(lo: float, hi: float) -> st.SearchStrategy:
    """Any bounded Lipschitz input with values in [lo, hi] (constants, steps, sines, PL, triangles)."""
    return st.one_of(constants(lo, hi), steps(lo, hi), sines(lo, hi), pl_signals(lo, hi), triangle_waves(lo, hi))


@st.composite
def vector_states(draw, op, u0: float):
    """Vector memory states: per element (``admissible_states``) or every element on gamma_r / gamma_l."""
    kind = draw(sampled(("mixed", "all-right", "all-left")))
    cover(f"state:vector-{kind}")
    if kind == "mixed":
        return draw(admissible_states(op, u0))
    lo, hi = op.state_bounds(u0)
    return np.asarray(lo if kind == "all-right" else hi, dtype=float)
