"""Claims of the section "Numerical Cases" about its figures (Figs. 3-5), on the MSMA-like model family.

The paper's H is identified from an MSMA actuator and its parameters are not
published, so every claim here is tested on the ILLUSTRATIVE model
``MSMAModel()`` (three saturated plays in parallel, hand-chosen parameters, see
``kpverify/operators/msma.py`` and docs/figures.md) and on perturbations of it
(widths, slopes, lower saturation levels).  A verdict speaks of this model
family, not of the paper's identified model.

Fig. 3 (``fig3-exponential-convergence``).  Step r = R at t0 = 0.1 s from
u0 = 0 with every element on its gamma_r (H(0) = Gamma_r(0) = 0).  The motion is
upward along the ascending branch phi = Gamma_r (on u >= 0), u -> u2 = min{Gamma_r
= R}, and on the last piece [x_a, u2] of slope s the closed form is
e(t) = e_a exp(-K s (t - t_a)): rate K s, so rate(K2)/rate(K1) = K2/K1 exactly.
Everything is decided from the state at the end of the horizon computed by the
evaluating method (``upward_limit_enclosure``, or ``constant_input.limit_from_state``
when it does not apply, gives the proven limit with the method's error; the
branch through that state gives s, taken on the side the motion comes from,
``approach_slope``), and the computed e(t) on the last piece is fitted (ln|e|
against t) to check that it really decays at K s.  (The fit caught
``constant_input.crossing`` returning the slope beyond a kink when R is a knot
value: the level set lands an ulp past the knot.)

Fig. 4 (``fig4-error-converges-to-zero``).  e -> 0 is proven, not observed:
for inputs constant after t_b, from the constant-input analysis of the state at
t_end >= t_b; for the Fig. 4 family by ``burst_e_to_zero_proof`` (after the
rigorous t_b of ``convergent_input.burst_tail_start`` the input increases
strictly below a1; either e >= 0 from some time on and u increases to the
crossing of the ascending branch with a1, or e < 0 for ever and u decreases to
the crossing of the descending branch; both exist for 0 < a1 <= sup Gamma_r).

Fig. 5 (``fig5-monotone-in-frequency``, ``fig5-monotone-in-gain``,
``fig5-below-amplitude``).  r = A0 + A sin(2 pi f t - pi/2).  The steady state is
the T-periodic (or mT-periodic, m <= 4) orbit reached from the initial state by
Poincare iteration with the reference solver (restarts from the exact final
state are exact: r is T-periodic), accepted only when |P^m(x) - x| <= error
estimate + rounding floor within 100 periods (``find_periodic_candidate``);
otherwise the case is undecided.  The orbit is then re-solved by the evaluating
method over its m periods from x, must return to x within that method's error
(``steady_state``), and max|e| is measured on it with a rigorous upper bound
between samples (``period_max_abs_e``).  The ODE is
invariant under t -> K t (u(t) = U(K t), U the solution for K = 1 and frequency
f/K), so the steady-state max|e| depends on f/K only: monotonicity in f at fixed
K and in K at fixed f are the same statement about one function of f/K.  The
candidate search uses this (it iterates the K = 1 problem and caches by f/K); the
verification and the measurement use the actual f and K.

Pair cases (two gains, two frequencies) are one ``Scenario`` whose ``note``
carries the partner as JSON (``{"partner": {...}}``), so that a counterexample
file stays a plain scenario.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field

import numpy as np
from hypothesis import strategies as st

from .. import strategies as S
from ..certification import euler_with_estimate
from ..coverage import cover
from ..curves import PiecewiseLinear
from ..operators import MSMAModel
from ..scenario import Scenario
from ..signals import SaturatingBurst, Sine, Step, signal_from_dict
from ..solvers import solve
from ..work import WorkCache
from .base import Claim, Evaluation
from .constant_input import crossing, limit_from_state, vector_states
from .convergent_input import burst_tail_start, constant_after

EPS = float(np.finfo(float).eps)
VARIANT = "numerical-section"
ILLUSTRATIVE = (
    "The paper's identified MSMA model is unpublished: the verdict is about the ILLUSTRATIVE MSMA-like "
    "model MSMAModel() (widths 0.5, 1, 1.5; slopes 0.5, 0.5, 0.25; lowers 0.25, 2, 1.375) and its "
    "perturbations, not about the paper's model.  "
)
#: the paper's step time (Fig. 3)
T0_STEP = 0.1
#: the Fig. 3 horizon: entry into the last piece + N_TAU time constants 1/(K s) (e(t_end) ~ 0.02 e_a stays far
#: above the Euler error, so the direction of motion at t_end is known for both methods)
N_TAU = 4.0
#: the Fig. 3 ln|e| fit uses samples with |e| >= FIT_FACTOR * error bound of e
FIT_FACTOR = 100.0
#: samples of e on the last piece for the fit
FIT_SAMPLES = 33
#: ``max_steps`` of euler_with_estimate for the Fig. 3 and Fig. 4 cases (the h run takes half as many steps,
#: the h/2 run this many; the independent method, used by the certification only)
EULER_STEPS = 40_000
#: ``max_steps`` of euler_with_estimate per period of a Fig. 5 orbit (~2-3 s of Euler per orbit; error ~4e-4)
FIG5_EULER_STEPS = 60_000
#: Poincare iterations allowed to reach the Fig. 5 steady state
FIG5_MAX_PERIODS = 100


def _json_state(w0):
    if w0 is None:
        return None
    a = np.asarray(w0, dtype=float)
    return float(a) if a.ndim == 0 else a.tolist()


def _note(case) -> dict:
    try:
        d = json.loads(case.note) if case.note else {}
    except ValueError:
        d = {}
    return d if isinstance(d, dict) else {}


def _solve(op, r, K, u0, w0, t_end, method, euler_steps=None):
    if method == "reference":
        return solve(op, r, K=K, u0=u0, w0=w0, t_end=t_end, method="reference")
    if method == "independent":
        kw = {} if euler_steps is None else {"max_steps": int(euler_steps)}
        return euler_with_estimate(op, r, K=K, u0=u0, w0=w0, t_end=t_end, **kw)
    raise ValueError(f"method: expected 'reference' or 'independent', got {method!r}")


def _combine(parts, details, reason_prefix=""):
    """One Evaluation from several dimensionless (q, err, label) parts (rhs 0, scale 1).

    The chosen part is the violated one (q > 100 err) with the largest q - 100 err; when none is violated, the
    one with the largest q - err, reported as lhs = max(0, q - err) (a deviation inside its own error counts
    as exact agreement).  So the Evaluation is violated iff some part is.
    """
    def excess(p):
        return (p[0] - Evaluation.CERTAINTY * p[1]) if math.isfinite(p[0]) else math.inf

    violated = [p for p in parts if excess(p) > 0 and p[0] > 0]
    if violated:
        q, err, label = max(violated, key=excess)
    else:  # the largest deviation beyond its own error (so that the search can target it; 0 = exact agreement)
        q, err, label = max(parts, key=lambda p: p[0] - p[1])
        q = max(0.0, q - err)
    details = dict(details)
    details["binding_part"] = label
    details["parts"] = {lab: {"q": float(qq), "err": float(ee)} for qq, ee, lab in parts}
    return Evaluation(float(q), 0.0, error_estimate=float(err), scale=1.0, details=details,
                      reason=reason_prefix + label)


# ----------------------------------------------------------------------------------------------
# the model family
# ----------------------------------------------------------------------------------------------
#: the default illustrative model (operators are immutable; one instance saves its construction per draw)
_DEFAULT_MODEL = MSMAModel()


# strategies built once (building them inside a composite costs more than drawing from them)
_MSMA_KINDS = st.sampled_from(["default", "default", "widths-slopes", "all"])
_WIDTHS = st.tuples(*[S.floats_in(0.2, 2.0)] * 3)
_SLOPES = st.tuples(*[S.floats_in(0.2, 1.0)] * 3)
_LOWERS = st.tuples(*[S.floats_in(0.0, 2.5)] * 3)


@st.composite
def msma_family(draw):
    """MSMAModel(): default (the paper-like illustrative model), widths/slopes perturbed, or all perturbed.

    Lower levels stay >= 0, so Gamma_r(0) = 0 and the paper's initial state H(0) = 0 is on both the
    all-low branch and the rest point of r = 0; every element contributes [0, 1], H in [0, 3].
    """
    kind = draw(_MSMA_KINDS)
    cover(f"operator:msma-{kind}")
    if kind == "default":
        return _DEFAULT_MODEL
    widths = draw(_WIDTHS)
    slopes = draw(_SLOPES)
    if kind == "widths-slopes":
        return MSMAModel(widths=widths, slopes=slopes)
    return MSMAModel(widths=widths, slopes=slopes, lowers=draw(_LOWERS))


def attainable_range(op) -> tuple[float, float]:
    """[lo, hi]: the levels attained by both summed boundary curves (Gamma_l, Gamma_r) = op.boundary_curves()."""
    left, right = op.boundary_curves()
    lo = max(left.range.inf, right.range.inf)
    hi = min(left.range.sup, right.range.sup)
    return float(lo), float(hi)


def curve_levels(curve: PiecewiseLinear) -> tuple[list[float], list[float]]:
    """(flat levels, knot values) of a piecewise-linear curve."""
    flats = [float(curve.y[i]) for i, s in enumerate(curve.slopes) if s == 0]
    if curve.left_slope == 0:
        flats.append(float(curve.y[0]))
    if curve.right_slope == 0:
        flats.append(float(curve.y[-1]))
    return flats, [float(v) for v in curve.y]


@st.composite
def step_levels(draw, op):
    """R in (0, sup]: the paper's R = 2, free, a flat level (plateau), a knot value (kink), the top level, or just
    above a plateau of Gamma_r (the motion crosses the plateau at a small constant e first)."""
    left, right = op.boundary_curves()
    lo, hi = max(left.range.inf, right.range.inf), min(left.range.sup, right.range.sup)
    fl, kl = curve_levels(left)
    fr, kr = curve_levels(right)
    kind = draw(st.sampled_from(["paper", "free", "flat", "kink", "top", "above-flat", "free", "flat", "kink"]))
    opts = {"paper": [2.0], "flat": fl + fr, "kink": kl + kr, "top": [hi], "above-flat": fr}.get(kind, [])
    opts = [v for v in opts if lo < v <= hi] if kind != "above-flat" else [v for v in opts if lo <= v < hi]
    if kind == "free" or not opts:
        cover("R:free")
        return draw(S.floats_in(max(lo, 0.0) + 1e-3, hi))
    cover(f"R:{kind}")
    v = draw(st.sampled_from(opts))
    if kind == "above-flat":  # a long passage over the plateau (e constant, not exponential) before the last piece
        v = min(hi, v + draw(S.floats_in(1e-3, 0.1)))
    return v


# ----------------------------------------------------------------------------------------------
# Fig. 3: the ascending passage, its final regime, the fitted rate
# ----------------------------------------------------------------------------------------------
@dataclass
class Passage:
    """The predicted upward passage for r = R from (u0, state0): limit v*, last piece, entry time."""

    R: float
    limit: float
    slope: float  # slope of the last piece [x_last, v*]
    x_last: float  # knot where the last piece starts (-inf if none)
    t_entry: float  # time at which u reaches x_last (from t0)
    times: list = field(default_factory=list)


def approach_slope(phi: PiecewiseLinear, v: float, d: int) -> float:
    """Slope of the piecewise-linear branch phi on the side of v that a motion in direction d comes from.

    v comes from a level set and may land an ulp beyond a knot; a knot within a few ulps of v counts as v
    itself (otherwise a kink at v would give the slope of the piece on the far side).
    """
    X, slopes = phi.segments()
    tol = 64 * EPS * max(1.0, abs(v))
    if d > 0:
        j = int(np.searchsorted(X, v - tol, side="left"))  # X[j-1] < v - tol <= X[j]
    else:
        j = int(np.searchsorted(X, v + tol, side="right"))  # X[j-1] <= v + tol < X[j]
    return float(slopes[j])


_PASSAGES = WorkCache(max_size=4096)


def ascending_passage(op, R: float, K: float, u0: float = 0.0, w0=None, t0: float = T0_STEP) -> Passage | None:
    """``_ascending_passage``, cached (the strategy and the evaluation need the same passage)."""
    w0k = None if w0 is None else tuple(np.atleast_1d(np.asarray(w0, float)).tolist())
    key = (json.dumps(op.to_dict(), sort_keys=True), float(R), float(K), float(u0), w0k, float(t0))
    return _PASSAGES.get(key, lambda: _ascending_passage(op, R, K, u0, w0, t0))


def _ascending_passage(op, R: float, K: float, u0: float = 0.0, w0=None, t0: float = T0_STEP) -> Passage | None:
    """Closed-form passage along the ascending branch through the initial state (None if R is not attained).

    On a piece of slope s > 0 from x to x' the time is ln(e(x)/e(x'))/(K s); on a flat piece (s = 0)
    it is (x' - x)/(K e), e = R - phi(x) > 0 constant.
    """
    state = op.initial_state(u0, w0)
    phi = op.branch(state, u0, +1)
    ls = phi.level_set(R)
    if ls is None or not math.isfinite(ls[0]):
        return None
    v = float(ls[0])
    X, slopes = phi.segments()
    knots = [float(x) for x in X if u0 < x < v]
    pts = [float(u0)] + knots
    t = float(t0)
    times = []
    for a, b in zip(pts[:-1], pts[1:]):
        ea, eb = R - float(phi(a)), R - float(phi(b))
        if ea <= 0 or eb <= 0:
            return None
        j = int(np.searchsorted(X, 0.5 * (a + b), side="right"))
        s = float(slopes[j])
        dt = (b - a) / (K * ea) if s == 0 else math.log(ea / eb) / (K * s)
        t += dt
        times.append(dt)
    s_last = approach_slope(phi, v, +1)
    # the last linear piece: merge collinear pieces below v (the branch carries knots of both curves)
    i = len(knots)
    while i > 0:
        a = pts[i - 1]
        jj = int(np.searchsorted(X, 0.5 * (a + pts[i]), side="right"))
        if abs(float(slopes[jj]) - s_last) > 1e-12 * max(1.0, abs(s_last)):
            break
        i -= 1
    x_last = pts[i] if i > 0 else -math.inf
    t_entry = float(t0) + sum(times[:i])
    return Passage(R, v, s_last, x_last, t_entry, times)


def fig3_horizon(p: Passage, K: float, K_passage: float | None = None, t0: float = T0_STEP) -> float:
    """Entry into the last piece + N_TAU time constants 1/(K s).

    ``K_passage``: the gain ``p`` was computed for (default K); every passage time scales as 1/K.
    """
    t_entry = p.t_entry if K_passage is None else t0 + (p.t_entry - t0) * (K_passage / K)
    if not p.slope > 0:
        return t_entry + 1.0
    return float(t_entry + N_TAU / (K * p.slope))


def fit_log_rate(t: np.ndarray, e: np.ndarray, err_e: float):
    """Least-squares rate of ln|e| against t and a rigorous bound of its error.

    Samples with |e| >= FIT_FACTOR * err_e only.  With ln|e| perturbed by at most delta_i <= err_e/|e_i|
    (1 + small), the slope moves by at most sum |t_i - tbar| delta_i / sum (t_i - tbar)^2.
    Returns (rate, error bound, number of samples) or None when fewer than 10 samples qualify.
    """
    ae = np.abs(e)
    m = ae >= max(FIT_FACTOR * err_e, 1e-280)
    if int(m.sum()) < 10:
        return None
    tt, ly = t[m], np.log(ae[m])
    tb = tt.mean()
    d = tt - tb
    den = float(np.sum(d * d))
    if den <= 0:
        return None
    slope = float(np.sum(d * (ly - ly.mean())) / den)
    delta = 1.01 * err_e / ae[m] + 8 * EPS * np.maximum(1.0, np.abs(ly))
    bound = float(np.sum(np.abs(d) * delta) / den)
    return -slope, bound, int(m.sum())


def upward_limit_enclosure(op, R: float, u: float, state, err: float):
    """(kind, lo, hi, phi, reason): the proven limit of u for r = R from a computed state, moving up.

    The true state differs from the computed one by at most L_i err in element i (inequality (qw)), so its
    ascending branch lies within dw = sum_i weight_i (L_i err + pad) of phi, the branch through the computed
    state (each element's clamp is 1-Lipschitz in its state).  If R - w >= 10 dw the true motion is upward,
    and its crossing with R lies in [min{phi >= R - dw}, min{phi >= R + dw}] (one branch, two level sets).
    Returns kind None when this shortcut does not apply (downward motion, or R + dw beyond sup phi), for
    the caller to fall back on ``constant_input.limit_from_state``.
    """
    elems = getattr(op, "elements", None)
    if elems is None:
        return None, math.nan, math.nan, None, "not a vector-memory model"
    w = float(op.output(state, u))
    pad = 64 * EPS * max(1.0, abs(w), abs(R))
    lip = np.asarray([e.lipschitz for e in elems], dtype=float)
    dw = float(np.asarray(op.weights) @ (lip * err + pad))
    if not R - w > 10.0 * dw:
        return None, math.nan, math.nan, None, "not an upward motion beyond the error"
    phi = op.branch(state, u, +1)
    lo_set, hi_set = phi.level_set(R - dw), phi.level_set(R + dw)
    if lo_set is None or hi_set is None or not (math.isfinite(lo_set[0]) and math.isfinite(hi_set[0])):
        return None, math.nan, math.nan, phi, "R + error beyond the branch's range"
    return "point", float(max(u, lo_set[0])), float(max(u, hi_set[0])), phi, ""


def final_regime(op, r, K: float, sol, R: float, x_last: float) -> dict:
    """What the computed solution proves about t -> inf for r = R after the step (see the module docstring).

    ``x_last``: the knot where the predicted last piece starts (``Passage.x_last``, from the branch through
    the initial state).  The fit of ln|e| uses the computed solution where u >= x_last, so a trajectory that
    does not follow the prediction shows up as a wrong rate.
    """
    err = float(sol.error_estimate)
    u_T = float(sol.u[-1])
    state_T = np.asarray(sol.final_state, dtype=float)
    kind, lo, hi, phi, why = upward_limit_enclosure(op, R, u_T, state_T, err)
    how = "upward enclosure on the branch through the computed state"
    if kind is None:
        kind, lo, hi, why = limit_from_state(op, R, u_T, state_T, err)
        phi, how = None, "constant_input.limit_from_state"
    out = {"K": K, "t_end": float(sol.t_end), "u_end": u_T, "error_estimate": err, "limit_kind": kind,
           "limit_lo": lo, "limit_hi": hi, "undecided_reason": why, "x_last": x_last, "limit_proof": how}
    if kind != "point":
        return out
    w_T = float(op.output(state_T, u_T))
    d = 1 if R > w_T else -1
    if phi is None:
        phi = op.branch(state_T, u_T, d)
    v, _ = crossing(phi, u_T, d, R)
    s = approach_slope(phi, v, d) if isinstance(v, float) else None
    out.update({"direction": d, "v_star": v, "slope": s, "rate": K * s if s is not None else math.nan})
    # the computed e(t) on the last piece: from the first computed point with u >= x_last (after the step)
    idx = np.flatnonzero((sol.u >= x_last) & (sol.t >= r.t0))
    if idx.size == 0 or d < 0:
        out["fit"] = None
        return out
    i0 = int(idx[0])
    t_a = float(sol.t[i0])
    tt = np.linspace(t_a, float(sol.t_end), FIT_SAMPLES)
    _, w = sol.at(tt)
    e = np.asarray(r(tt), dtype=float) - w
    err_e = err * (1.0 + op.lipschitz) + 64 * EPS * max(1.0, abs(R))
    fit = fit_log_rate(tt, e, err_e)
    out["t_last_piece"] = t_a
    out["fit"] = None if fit is None else {"rate": fit[0], "bound": fit[1], "samples": fit[2]}
    return out


@st.composite
def fig3_cases(draw):
    """Step(R, 0.1) from u0 = 0, H(0) = 0 on the MSMA family; K1 < K2 (the paper's 10, 50 first)."""
    op = draw(msma_family())
    R = draw(step_levels(op))
    pair = draw(st.sampled_from(["paper", "free"]))
    if pair == "paper":
        K1, K2 = 10.0, 50.0
    else:
        a, b = draw(S.gains(1.0, 100.0)), draw(S.gains(1.0, 100.0))
        K1, K2 = min(a, b), max(a, b)
        if K2 <= K1 * (1 + 1e-9):
            K2 = min(2.0 * K1, 200.0)
    cover(f"gains:{pair}")
    p = ascending_passage(op, R, K1)
    if p is None:  # cannot happen for 0 < R <= sup Gamma_r; kept as a guard
        return None
    r = Step(R, T0_STEP)
    note = json.dumps({"K2": K2, "t_end2": fig3_horizon(p, K2, K1)})
    return Scenario.make(op, r, K=K1, u0=0.0, w0=None, t_end=fig3_horizon(p, K1), note=note)


#: evaluations of identical Fig. 3 cases (Hypothesis redraws the paper's case often); deterministic
_FIG3_MEMO = WorkCache(max_size=4096)


class Fig3ExponentialConvergence(Claim):
    id = "fig3-exponential-convergence"
    variant = VARIANT
    paper_ref = "Section 'Numerical Cases', Case 1 and Fig. 3 (step r = R = 2 at t = 0.1 s, K = 10 and 50)"
    statement = (
        "For a constant input r = R = 2 applied at t = 0.1 s the convergence is clearly in line with the "
        "constant-input theorem (Theorem 3.4), while the exponential convergence rate depends on the gain K."
    )
    hypotheses = (
        "MSMA-like model family (default illustrative MSMAModel, widths/slopes perturbed, widths/slopes/lowers "
        "perturbed, lowers >= 0); r = Step(R, t0 = 0.1) from r = 0; R in (0, sup] attained by both summed "
        "boundary curves: the paper's R = 2, free, a flat level of Gamma_l or Gamma_r, a knot value (kink), the "
        "top level; u0 = 0 with every element on its gamma_r (H(0) = 0, the paper's start); gains K1 < K2: the "
        "paper's (10, 50) or two draws log-uniform in [1, 100].  Horizon per K: the closed-form entry time into "
        "the last piece + 4/(K s)."
    )
    reading = ILLUSTRATIVE + (
        "'In line with the constant-input theorem': the proven limit of u (from the computed state at t_end by the "
        "constant-input analysis, an enclosure that carries the method's error) is u2 = min{Gamma_r = R}, the "
        "theorem's point for an upward motion.  'Exponential convergence': the proven last regime is a piece of "
        "slope s > 0, on which e(t) = e_a exp(-K s (t - t_a)) exactly (s = 0, or a limit reached by rest, would "
        "fail).  'The rate depends on K': rate = K s with the same s for both gains, i.e. rate(K2)/rate(K1) = "
        "K2/K1 (the strong reading; it implies rate(K1) != rate(K2)).  The computed e(t) on the last piece is "
        "fitted (ln|e| vs t) and must decay at K s within a rigorous bound of the fit's error.  For R at a flat "
        "level the last piece is the ascending one below the plateau; at a kink it is the piece below the kink; "
        "for piecewise-linear curves the piece below u2 always has s > 0 (continuity), so no attainable R gives "
        "a non-exponential approach."
    )
    quantity = ("largest of: |lim u - u2|/max(1, |u2|); [last regime not exponential]; |rate(K2)/rate(K1) / "
                "(K2/K1) - 1|; |fitted rate - K s|/(K s) (each with its own error; the binding part is reported)")
    bound = "0"

    def cases(self):
        return fig3_cases().filter(lambda c: c is not None)

    def evaluate(self, case, method="reference"):
        key = (json.dumps(case.to_dict(), sort_keys=True), method)
        got = _FIG3_MEMO.get(key, lambda: self._evaluate(case, method))
        if got.decided and "rate ratio vs K2/K1" in got.details.get("parts", {}):
            cover("fig3:rate-ratio-decided")
        return got

    def _evaluate(self, case, method):
        op, r = case.build()
        R = float(r.value)
        note = _note(case)
        K1 = float(case.K)
        K2 = float(note.get("K2", 5.0 * K1))
        horizons = (float(case.t_end), float(note.get("t_end2", case.t_end)))
        left, right = op.boundary_curves()
        ls = right.level_set(R)
        if ls is None or not math.isfinite(ls[0]):
            return Evaluation(0, 0, decided=False, reason="R is not attained by Gamma_r (outside the hypotheses)")
        u2 = float(ls[0])
        scale_u = max(1.0, abs(u2))
        regimes = []
        p = ascending_passage(op, R, K1, case.initial.u0, case.initial.w0, r.t0)  # x_last does not depend on K
        if p is None:
            return Evaluation(0, 0, decided=False, reason="R is not attained by the ascending branch")
        for K, t_end in ((K1, horizons[0]), (K2, horizons[1])):
            sol = _solve(op, r, K, case.initial.u0, case.initial.w0, t_end, method, euler_steps=EULER_STEPS)
            reg = final_regime(op, r, K, sol, R, p.x_last)
            if reg["limit_kind"] == "undecided":
                return Evaluation(0, 0, decided=False, reason=reg["undecided_reason"],
                                  details={"K": K, "regimes": regimes + [reg]})
            regimes.append(reg)
        parts = []
        for reg in regimes:
            K = reg["K"]
            if reg["limit_kind"] == "diverge":
                parts.append((math.inf, 0.0, f"K={K:g}: u diverges"))
                continue
            lo, hi = reg["limit_lo"], reg["limit_hi"]
            dist = max(lo - u2, u2 - hi, 0.0)
            parts.append((dist / scale_u, (reg["error_estimate"] + 16 * EPS * scale_u) / scale_u,
                          f"K={K:g}: limit vs u2"))
            s = reg.get("slope")
            parts.append((0.0 if (s is not None and s > 0) else 1.0, 0.0, f"K={K:g}: exponential last regime"))
            fit = reg.get("fit")
            if fit is not None and s is not None and s > 0:
                rate = K * s
                parts.append((abs(fit["rate"] - rate) / rate, fit["bound"] / rate + 1e-9,
                              f"K={K:g}: fitted rate vs K s"))
        s1, s2 = regimes[0].get("slope"), regimes[1].get("slope")
        if s1 and s2 and s1 > 0 and s2 > 0:
            ratio = (K2 * s2) / (K1 * s1)
            parts.append((abs(ratio / (K2 / K1) - 1.0), 1e-10, "rate ratio vs K2/K1"))
        details = {"R": R, "u2": u2, "K1": K1, "K2": K2, "regimes": regimes}
        if s1 and s2:
            details["rates"] = [K1 * s1, K2 * s2]
        return _combine(parts, details)


# ----------------------------------------------------------------------------------------------
# Fig. 4: e -> 0 for convergent inputs
# ----------------------------------------------------------------------------------------------
def burst_e_to_zero_proof(op, r: SaturatingBurst, t_max: float = 50.0) -> dict:
    """Proof that e(t) -> 0 for the Fig. 4 input, from any initial state, or the reason there is none.

    Let t_b be the rigorous time after which r' > 0 and r < a1 (``burst_tail_start``).  (A) If e(tau) >= 0
    for some tau >= t_b, then e >= 0 on [tau, inf): at the last zero sigma before a negative value u
    decreases, every element output is non-increasing, so e(t) >= r(t) - r(sigma) > 0, a contradiction.
    Hence u is non-decreasing, w = phi(u) for the ascending branch phi >= Gamma_r through the state at tau;
    u stays below min{v : phi(v) >= a1} <= u2 (else e < 0), converges, and e -> a1 - phi(lim u) >= 0, which
    must be 0 (else u' -> K e > 0 and u would be unbounded).  (B) Otherwise e < 0 on [t_b, inf): u decreases,
    w = psi(u) for the descending branch psi <= Gamma_l; inf Gamma_l < a1 keeps u bounded below (else e > 0
    eventually), and e -> a1 - psi(lim u) <= 0 must be 0 likewise.  Needs: a1 attained by Gamma_r (so by
    every ascending branch) and inf Gamma_l < a1 (so for every descending branch).
    """
    left, right = op.boundary_curves()
    a1 = float(r.a1)
    out = {"a1": a1, "sup_Gamma_r": right.range.sup, "inf_Gamma_l": left.range.inf}
    tb = burst_tail_start(r, t_max=t_max)
    out["t_b"] = tb
    if tb is None:
        out.update(kind="undecided", reason=f"no proven monotone tail of r before t = {t_max:g}")
        return out
    ls = right.level_set(a1)
    attained_up = ls is not None and math.isfinite(ls[0])
    below_down = left.range.inf < a1
    if attained_up and below_down:
        out.update(kind="zero", reason="proof (A)/(B): e -> 0 from any state at t_b")
        return out
    # outside the hypotheses: a1 above sup Gamma_r (u drifts up, e -> a1 - sup) or below inf Gamma_l
    if not attained_up and a1 > right.range.sup:
        out.update(kind="nonzero", limit_abs_e=a1 - right.range.sup,
                   reason="a1 > sup Gamma_r: u increases without bound, e -> a1 - sup Gamma_r")
        return out
    out.update(kind="undecided", reason="a1 at an unattained bound of the curves")
    return out


def eventually_constant_e_limit(op, R: float, K: float, sol) -> dict:
    """lim |e| for an input constant (= R) after t_b <= t_end, from the computed state at t_end.

    ``limit_from_state`` proves the limit of u (an enclosure carrying the method's error): a finite point
    means w -> R, e -> 0 (exponentially on a piece of slope s > 0: rate K s; or exactly at a rest).  When
    e(t_end) is within the error of 0 the direction is unknown; then e -> 0 still follows when both the
    ascending and the descending branch through the state attain R.
    """
    err = float(sol.error_estimate)
    u_T = float(sol.u[-1])
    state = np.asarray(sol.final_state, dtype=float)
    w_T = float(op.output(state, u_T))
    out = {"R": R, "u_end": u_T, "e_end": R - w_T, "error_estimate": err}
    kind, lo, hi, why = limit_from_state(op, R, u_T, state, err)
    if kind == "point":
        d = 1 if R > w_T else -1
        phi = op.branch(state, u_T, d)
        v, _ = crossing(phi, u_T, d, R)
        s = approach_slope(phi, v, d) if isinstance(v, float) else None
        out.update(kind="zero", limit=[lo, hi], slope=s, rate=K * s if s is not None else None,
                   how="constant-input analysis of the state at t_end")
        return out
    if kind == "diverge":
        d = 1 if R > w_T else -1
        rng = op.branch(state, u_T, d).range
        lim_w = rng.sup if d > 0 else rng.inf
        out.update(kind="nonzero", limit_abs_e=abs(R - lim_w), how="proven drift: R beyond the branch")
        return out
    attained = []
    for d in (+1, -1):
        ls = op.branch(state, u_T, d).level_set(R)
        attained.append(ls is not None and math.isfinite(ls[0] if d > 0 else ls[1]))
    if all(attained):
        out.update(kind="zero", how="e(t_end) within the error of 0; both branches attain R")
        return out
    out.update(kind="undecided", reason=why)
    return out


@st.composite
def fig4_cases(draw):
    """The Fig. 4 family (the paper's burst first) and eventually-constant inputs, limit in (0, sup Gamma_r]."""
    op = draw(msma_family())
    lo, hi = attainable_range(op)
    kind = draw(st.sampled_from(["paper-burst", "burst", "burst", "step", "pl"]))
    cover(f"fig4:{kind}")
    if kind == "paper-burst":
        r = SaturatingBurst.paper_fig4()
    elif kind == "burst":
        r = draw(S.bursts(max(lo, 0.0) + 1e-3, hi))
    elif kind == "step":
        v0 = draw(S.floats_in(0.05, hi))
        v1 = draw(S.floats_in(max(lo, 0.0) + 1e-3, hi))
        r = Step(v1, draw(S.floats_in(0.0, 1.0)), rise=draw(S.floats_in(1e-3, 1.0)), initial=v0)
    else:
        r = draw(S.pl_signals(0.05, hi, t_max=3.0))
        if not (r.limit is not None and r.limit > max(lo, 0.0)):
            return None
    K = draw(st.sampled_from([10.0, 50.0]) | S.gains(1.0, 100.0))
    state_kind = draw(st.sampled_from(["paper", "paper", "other"]))
    if state_kind == "paper":
        u0, w0 = 0.0, None
    else:
        u0 = draw(S.floats_in(0.0, 12.0))
        w0 = draw(vector_states(op, u0))
    cover(f"state:{state_kind}")
    tb = constant_after(r)
    t_end = 1.0 if tb is None else float(tb) + 1.0
    return Scenario.make(op, r, K=K, u0=u0, w0=_json_state(w0), t_end=t_end)


class Fig4ErrorConvergesToZero(Claim):
    id = "fig4-error-converges-to-zero"
    variant = VARIANT
    paper_ref = "Section 'Numerical Cases', Case 2 and Fig. 4 (r -> R_inf = a1 = 2, K = 10 and 50)"
    statement = ("For r(t) = a1 t^n/(h^n + t^n) + a2/sqrt(2 pi sigma^2) exp(-(t - mu)^2/(2 sigma^2)) sin(omega t) "
                 "-> R_inf = a1 the control error is apparently converging to zero, in accord with Theorem 3.5.")
    hypotheses = (
        "MSMA-like model family (as for Fig. 3); inputs: the paper's burst (n = 4, h = 0.2, a1 = 2, a2 = 0.1, "
        "sigma = 0.1, mu = 0.3, omega = 100), the Fig. 4 family (strategies.bursts) and eventually-constant "
        "inputs (ramped steps, piecewise-linear inputs held after their last knot), all with the limit in "
        "(0, sup Gamma_r] (attained by both summed curves: 0 < R_inf < H); K = 10, 50 or log-uniform in [1, 100]; "
        "the paper's initial state (u0 = 0, H(0) = 0) or any admissible vector state with u0 in [0, 12]."
    )
    reading = ILLUSTRATIVE + (
        "'The control error is converging to zero': lim_{t -> inf} e(t) = 0, decided by proof only.  Inputs "
        "constant after t_b: the constant-input analysis of the computed state at t_end >= t_b (exponential on "
        "the last piece, rate K s, or an exact rest).  The Fig. 4 family: after the rigorous t_b of "
        "burst_tail_start (r' > 0, r < a1) e -> 0 from any state, by the monotonicity argument of "
        "burst_e_to_zero_proof; this needs no trajectory (the burst's own solver is seconds per case), so the "
        "method is not used for these cases.  e -> 0 fails only for a1 outside the attained range (a1 > 3: u "
        "drifts, e -> a1 - 3), which the hypotheses exclude."
    )
    quantity = "lim_{t -> inf} |e(t)| (proven)"
    bound = "0"

    def cases(self):
        return fig4_cases().filter(lambda c: c is not None)

    def evaluate(self, case, method="reference"):
        op, r = case.build()
        if isinstance(r, SaturatingBurst):
            proof = burst_e_to_zero_proof(op, r)
            if proof["kind"] == "undecided":
                return Evaluation(0, 0, decided=False, reason=proof["reason"], details=proof)
            cover(f"fig4:proof-{proof['kind']}")
            lhs = 0.0 if proof["kind"] == "zero" else float(proof["limit_abs_e"])
            return Evaluation(lhs, 0.0, error_estimate=0.0, scale=max(1.0, abs(r.a1)), details=proof,
                              reason=proof["reason"])
        tb = constant_after(r)
        R = r.limit
        if tb is None or R is None:
            return Evaluation(0, 0, decided=False, reason="r is neither eventually constant nor of the Fig. 4 family")
        if case.t_end < tb:
            return Evaluation(0, 0, decided=False, reason="horizon ends before r becomes constant")
        sol = _solve(op, r, case.K, case.initial.u0, case.initial.w0, case.t_end, method, euler_steps=EULER_STEPS)
        res = eventually_constant_e_limit(op, float(R), case.K, sol)
        if res["kind"] == "undecided":
            return Evaluation(0, 0, decided=False, reason=res["reason"], details=res)
        cover(f"fig4:limit-{res['kind']}")
        lhs = 0.0 if res["kind"] == "zero" else float(res["limit_abs_e"])
        return Evaluation(lhs, 0.0, error_estimate=float(sol.error_estimate), scale=max(1.0, abs(float(R))),
                          details=res)


# ----------------------------------------------------------------------------------------------
# Fig. 5: steady-state max |e| of r = A0 + A sin(2 pi f t - pi/2)
# ----------------------------------------------------------------------------------------------
def fig5_signal(A0: float, A: float, hz: float) -> Sine:
    return Sine.from_hz(A0, A, hz, -math.pi / 2)


def state_error_factor(op) -> float:
    """|element state error| <= max(1, max_i Lip(element_i)) * solution error (inequality (qw) per element)."""
    elems = getattr(op, "elements", None)
    if elems is None:
        return 1.0
    return float(max(1.0, max(e.lipschitz for e in elems)))


def _state_dist(xa, xb) -> float:
    return float(max(abs(xa[0] - xb[0]), float(np.max(np.abs(np.atleast_1d(xa[1]) - np.atleast_1d(xb[1]))))))


def _floor(x) -> float:
    return 64.0 * EPS * float(max(1.0, abs(x[0]), float(np.max(np.abs(np.atleast_1d(x[1]))))))


@dataclass
class Candidate:
    """Result of the Poincare iteration from the initial state (reference solver, K = 1 after time scaling)."""

    established: bool
    periods: int  # iterations done before the (sub)periodic state ``x`` was reached
    x: tuple  # (u, state): the mT-periodic state found, or the last iterate
    residuals: list  # |P(x_k) - x_k| for k = 0, 1, ...
    order: int = 1  # m: x returns to itself after m periods
    residual: float = math.nan  # |P^m(x) - x| of the state found


_CANDIDATES = WorkCache(max_size=4096)
#: subharmonic orders looked for (an mT-periodic steady state; its max|e| is taken over m periods)
M_MAX = 4


def _candidate_key(op, r: Sine, K: float, u0: float, w0, n_max: int):
    w0k = None if w0 is None else tuple(np.atleast_1d(np.asarray(w0, float)).tolist())
    return (json.dumps(op.to_dict(), sort_keys=True), r.offset, r.amplitude, r.phase, repr(r.omega / K),
            float(u0), w0k, int(n_max))


def find_periodic_candidate(op, r: Sine, K: float, u0: float, w0, n_max: int = FIG5_MAX_PERIODS) -> Candidate:
    """Iterate the Poincare map from (u0, w0) until a T- or mT-periodic state is reached (cached).

    x_k is T-periodic when |P(x_k) - x_k| <= error + floor, mT-periodic (2 <= m <= M_MAX) when
    |x_{k+m} - x_k| <= the m errors + floor; at most n_max periods.  Time scaling: (1/K) u' + H(u) = r(t)
    with r of angular frequency omega is, in tau = K t, the same problem with K = 1 and frequency omega/K;
    the iteration runs on the latter (the states after each period are the same).
    """
    return _CANDIDATES.get(_candidate_key(op, r, K, u0, w0, n_max),
                           lambda: _find_periodic_candidate(op, r, K, u0, w0, n_max))


def _find_periodic_candidate(op, r: Sine, K: float, u0: float, w0, n_max: int) -> Candidate:
    rn = Sine(r.offset, r.amplitude, r.omega / K, r.phase)
    T = rn.period
    x = (float(u0), np.asarray(op.initial_state(float(u0), w0), dtype=float))
    factor = state_error_factor(op)
    states, errs, residuals = [x], [], []
    cand = None
    for k in range(n_max):
        sol = solve(op, rn, K=1.0, u0=x[0], w0=x[1], t_end=T, method="reference")
        x_new = (float(sol.u[-1]), np.asarray(sol.final_state, dtype=float))
        err = float(sol.error_estimate) * factor
        res = _state_dist(x_new, x)
        residuals.append(res)
        errs.append(err)
        states.append(x_new)
        if res <= err + _floor(x):
            cand = Candidate(True, k, x, residuals, 1, res)
            break
        for m in range(2, min(M_MAX, k + 1) + 1):
            j = k + 1 - m
            d = _state_dist(x_new, states[j])
            if d <= sum(errs[j:k + 1]) + m * _floor(states[j]):
                cand = Candidate(True, j, states[j], residuals, m, d)
                break
        if cand is not None:
            break
        x = x_new
    if cand is None:
        cand = Candidate(False, n_max, x, residuals, 1, residuals[-1] if residuals else math.nan)
    return cand


def _segment_lambdas(sol, K: float, L: float, times: np.ndarray) -> np.ndarray:
    """K * (slope of the solver segment containing each interval [times_i, times_i+1]), clipped to [0, K L]."""
    mids = 0.5 * (times[:-1] + times[1:])
    j = np.clip(np.searchsorted(sol.t, mids, side="right") - 1, 0, sol.t.size - 2)
    du = sol.u[j + 1] - sol.u[j]
    dw = sol.w[j + 1] - sol.w[j]
    with np.errstate(divide="ignore", invalid="ignore"):
        s = np.where(np.abs(du) > 1e-12 * np.maximum(1.0, np.abs(sol.u[j])), dw / du, L)
    s = np.clip(np.nan_to_num(s, nan=L), 0.0, L)
    return K * np.minimum(L, s * (1 + 1e-9) + 1e-12)


def period_max_abs_e(sol, r: Sine, K: float, L: float, T: float, n0: int = 200, rounds: int = 40,
                     tol_rel: float = 1e-10) -> tuple[float, float, float]:
    """(M, excess, t_max): M = max of the sampled |e| over [0, T], M + excess bounds max |e| of the solution.

    Reference solutions: between consecutive grid points (every solver event is a grid point) the solution
    is on one linear piece of slope s, so e' = r' - lambda e (lambda = K s) and, with R2 = |A| omega^2
    >= |r''|, |e'| <= max(|e'(a)|, R2/lambda) and |e''| <= 2 R2 + lambda |e'(a)|; a C^2 function exceeds the
    larger end value by at most |e''| h^2/8.  Intervals whose bound beats the best sample are bisected.
    Euler solutions: the max over all steps (their linear interpolation), plus the same curvature bound with
    the largest lambda and a global |e'| bound over one step.
    """
    R2 = abs(r.amplitude) * r.omega ** 2
    R1 = abs(r.amplitude) * r.omega
    if sol.method != "reference":
        t = sol.t[sol.t <= T * (1 + 1e-12)]
        _, w = sol.at(t)
        e = np.asarray(r(t), dtype=float) - w
        i = int(np.argmax(np.abs(e)))
        M = float(abs(e[i]))
        h = float(np.max(np.diff(t))) if t.size > 1 else T
        lam = K * L
        e1 = R1 + lam * (M + 1.0)
        excess = (2 * R2 + lam * e1) * h * h / 8.0
        return M, float(excess), float(t[i])
    t = np.union1d(np.linspace(0.0, T, n0 + 1), sol.t[sol.t <= T])
    _, w = sol.at(t)
    e = np.asarray(r(t), dtype=float) - w
    for _ in range(rounds):
        lam = _segment_lambdas(sol, K, L, t)
        ea = e[:-1]
        dea = np.asarray(r.derivative(t[:-1]), dtype=float) - lam * ea
        h = np.diff(t)
        U = np.maximum(np.abs(e[:-1]), np.abs(e[1:])) + (2 * R2 + lam * np.abs(dea)) * h * h / 8.0
        M = float(np.max(np.abs(e)))
        flag = np.flatnonzero(U > M + tol_rel * max(1.0, M))
        if flag.size == 0:
            break
        if flag.size > 64:
            flag = flag[np.argsort(-U[flag])[:64]]
        mids = 0.5 * (t[flag] + t[flag + 1])
        mids = mids[(mids > t[flag]) & (mids < t[flag + 1])]
        if mids.size == 0:
            break
        _, wm = sol.at(mids)
        em = np.asarray(r(mids), dtype=float) - wm
        order = np.argsort(np.concatenate([t, mids]), kind="stable")
        t = np.concatenate([t, mids])[order]
        e = np.concatenate([e, em])[order]
    lam = _segment_lambdas(sol, K, L, t)
    dea = np.asarray(r.derivative(t[:-1]), dtype=float) - lam * e[:-1]
    h = np.diff(t)
    U = np.maximum(np.abs(e[:-1]), np.abs(e[1:])) + (2 * R2 + lam * np.abs(dea)) * h * h / 8.0
    i = int(np.argmax(np.abs(e)))
    M = float(abs(e[i]))
    return M, float(max(0.0, float(np.max(U)) - M)), float(t[i])


@dataclass
class Orbit:
    """The steady state of one Fig. 5 case: established or not, and max|e| over its period."""

    established: bool
    reason: str = ""
    periods: int | None = None
    residual: float = math.nan
    tol: float = math.nan
    M: float = math.nan
    err: float = math.nan
    t_max: float = math.nan
    x: tuple | None = None
    order: int = 1

    def to_dict(self) -> dict:
        return {"established": self.established, "reason": self.reason, "periods": self.periods, "order": self.order,
                "residual": self.residual, "tol": self.tol, "max_abs_e": self.M, "error": self.err,
                "t_max": self.t_max,
                "u": None if self.x is None else self.x[0],
                "state": None if self.x is None else np.asarray(self.x[1]).tolist()}


def steady_state(op, r: Sine, K: float, u0: float, w0, n_max: int, method: str = "reference") -> Orbit:
    """Steady-state orbit of the case and its max|e| (see the module docstring); undecided when not reached.

    The candidate (reference Poincare iteration from (u0, w0)) is re-solved by ``method`` over its m periods;
    it must return to itself within that method's error, and max|e| is measured over those m periods.
    """
    cand = find_periodic_candidate(op, r, K, u0, w0, n_max)
    if not cand.established:
        return Orbit(False, "no periodic orbit reached within the period budget (reference Poincare iteration)",
                     cand.periods, residual=cand.residual)
    x, m = cand.x, cand.order
    horizon = m * r.period
    sol = _solve(op, r, K, x[0], x[1], horizon, method, euler_steps=FIG5_EULER_STEPS * m)
    err = float(sol.error_estimate)
    if not math.isfinite(err):
        return Orbit(False, "no error estimate", cand.periods, order=m)
    x_end = (float(sol.u[-1]), np.asarray(sol.final_state, dtype=float))
    residual = _state_dist(x_end, x)
    tol = err * state_error_factor(op) + m * _floor(x)
    if residual > tol:
        return Orbit(False, f"{method}: the reference's periodic state does not return to itself within the error",
                     cand.periods, residual, tol, x=x, order=m)
    M, excess, t_max = period_max_abs_e(sol, r, K, op.lipschitz, horizon)
    # |e - e_exact| <= |w - w_exact| <= err; the candidate returns to itself to within the reference residual
    # res_ref (machine precision), so its orbit is within ~res_ref of the periodic one: max|e| moves by
    # <= (1 + L) res_ref.  (The independent method's own residual is its discretisation error, already in err.)
    M_err = err + excess + (1.0 + op.lipschitz) * float(cand.residual)
    if m > 1:
        cover(f"fig5:subharmonic-{m}")
    return Orbit(True, "", cand.periods, residual, tol, M, M_err, t_max, x, m)


#: the frequency grids (Hz), ordered so that the first (simplest) draw is a paper-like case
FIG5_HZ = (1.0, 0.1, 10.0, 0.01, 5.0, 2.0, 0.5, 0.2, 0.7, 1.5, 3.0, 7.0, 0.05, 0.02, 0.3)
FIG5_GAINS = (10.0, 50.0, 20.0, 30.0, 15.0, 40.0)
#: (A0, A): the paper's (1.1, 1) first; all keep 0 < A0 - A and A0 + A < 3 = H
FIG5_AMPLITUDES = ((1.1, 1.0), (1.1, 0.8), (1.0, 0.5), (1.5, 1.2), (1.5, 0.5), (0.8, 0.7))


def fig5_models():
    """The default illustrative model first, then a few perturbations (discrete: steady states are costly)."""
    return (
        MSMAModel(),
        MSMAModel(widths=(0.4, 1.0, 1.5)),
        MSMAModel(slopes=(0.6, 0.5, 0.3)),
        MSMAModel(lowers=(0.5, 2.0, 1.0)),
        MSMAModel(widths=(0.5, 0.8, 2.0), slopes=(0.4, 0.6, 0.25)),
    )


@st.composite
def _fig5_common(draw):
    i = draw(st.integers(0, len(fig5_models()) - 1))
    op = fig5_models()[i]
    cover("operator:msma-default" if i == 0 else "operator:msma-perturbed")
    A0, A = draw(st.sampled_from(FIG5_AMPLITUDES))
    cover("fig5:paper-amplitude" if (A0, A) == (1.1, 1.0) else "fig5:perturbed-amplitude")
    return op, A0, A


def _fig5_scenario(op, r, K, n_max, partner=None):
    note = {"n_max": n_max}
    if partner is not None:
        note["partner"] = partner
    return Scenario.make(op, r, K=K, u0=0.0, w0=None, t_end=n_max * r.period, note=json.dumps(note))


@st.composite
def fig5_frequency_pairs(draw):
    """Same K, A0, A, model; f1 < f2 from the grid (first: 1 Hz and 5 Hz at K = 10)."""
    op, A0, A = draw(_fig5_common())
    K = draw(st.sampled_from(FIG5_GAINS))
    f1 = draw(st.sampled_from([f for f in FIG5_HZ if f < 10.0]))
    order2 = (5.0, 10.0, 2.0, 1.5, 3.0, 7.0) + FIG5_HZ
    f2 = draw(st.sampled_from(list(dict.fromkeys(f for f in order2 if f > f1))))
    cover("fig5:f/K<=0.1" if f2 / K <= 0.1 else "fig5:f/K>0.1")
    r1, r2 = fig5_signal(A0, A, f1), fig5_signal(A0, A, f2)
    return _fig5_scenario(op, r1, K, FIG5_MAX_PERIODS, {"signal": r2.to_dict(), "K": K})


@st.composite
def fig5_gain_pairs(draw):
    """Same f, A0, A, model; K1 < K2 from the grid (first: 5 Hz with K = 10 and 50)."""
    op, A0, A = draw(_fig5_common())
    f = draw(st.sampled_from((5.0,) + FIG5_HZ))
    K1 = draw(st.sampled_from([k for k in FIG5_GAINS if k < 50.0]))
    K2 = draw(st.sampled_from([k for k in (50.0,) + FIG5_GAINS if k > K1]))
    r = fig5_signal(A0, A, f)
    return _fig5_scenario(op, r, K1, FIG5_MAX_PERIODS, {"signal": r.to_dict(), "K": K2})


@st.composite
def fig5_single(draw):
    """One (f, K, A0, A, model) (first: the paper's 1 Hz, K = 10)."""
    op, A0, A = draw(_fig5_common())
    f = draw(st.sampled_from(FIG5_HZ))
    K = draw(st.sampled_from(FIG5_GAINS))
    return _fig5_scenario(op, fig5_signal(A0, A, f), K, FIG5_MAX_PERIODS)


def _n_max(case, r) -> int:
    return int(max(1, min(FIG5_MAX_PERIODS, math.floor(case.t_end / r.period + 1e-9))))


def _orbit_of(case, method):
    op, r = case.build()
    return steady_state(op, r, case.K, case.initial.u0, case.initial.w0, _n_max(case, r), method)


def _partner_orbit(case, method):
    op, r = case.build()
    p = _note(case).get("partner")
    if not p:
        raise ValueError("a Fig. 5 pair case needs a partner in its note")
    r2 = signal_from_dict(p["signal"])
    K2 = float(p["K"])
    return r2, K2, steady_state(op, r2, K2, case.initial.u0, case.initial.w0, _n_max(case, r), method)


HIGH_PASS = (
    "A first-order high-pass |G(i omega)| A = A omega / sqrt(omega^2 + (k K)^2) (the linearised loop "
    "u' = K (r - k u)) is increasing in omega, decreasing in K and below A."
)
FIG5_HYP = (
    "MSMA-like model family (the default illustrative model and four fixed perturbations of widths, slopes "
    "or lowers); r = A0 + A sin(2 pi f t - pi/2) with (A0, A) = (1.1, 1) (the paper's) or five perturbations "
    "keeping 0 < r < 3 = H; f in {0.01, ..., 10} Hz (1-2-5 grid plus the paper's decades and 0.3, 0.7, 1.5, "
    "3, 7), K in {10, 15, 20, 30, 40, 50}; initial state u0 = 0, H(0) = 0 (the paper's start).  Steady state: "
    "the T- (or mT-, m <= 4) periodic orbit reached by Poincare iteration with the reference solver within 100 "
    "periods, accepted when |P^m(x) - x| <= error + floor (else undecided), re-solved by the evaluating method "
    "over its m periods (it must return to x within that method's error); max|e| over those m periods."
)


class _Fig5Base(Claim):
    variant = VARIANT
    paper_ref = "Section 'Numerical Cases', Case 3 and Fig. 5(a) (steady-state max|e| vs frequency, K = 10, 50)"
    statement = (
        "The obtained numerical results (steady-state max|e| against the input frequency, for K = 10 and 50) are "
        "qualitatively in accord with the approximative analysis based on linear transfer functions of [2] "
        "(cf. [2, Fig. 7])."
    )
    hypotheses = FIG5_HYP

    @staticmethod
    def _undecided(which, orbit):
        return Evaluation(0, 0, decided=False, reason=orbit.reason, details={which: orbit.to_dict()})


class Fig5MonotoneInFrequency(_Fig5Base):
    id = "fig5-monotone-in-frequency"
    reading = ILLUSTRATIVE + HIGH_PASS + (
        "  Reading (a): the steady-state max|e| is non-decreasing in the frequency at fixed K, A0, A and model: "
        "for f1 < f2, M(f1) <= M(f2).  (By the time scaling t -> K t, M depends on f/K only.)"
    )
    quantity = "M(f1) - M(f2) for f1 < f2 (steady-state max|e|)"
    bound = "0"

    def cases(self):
        return fig5_frequency_pairs()

    def evaluate(self, case, method="reference"):
        op, r1 = case.build()
        o1 = _orbit_of(case, method)
        if not o1.established:
            return self._undecided("f1", o1)
        r2, K2, o2 = _partner_orbit(case, method)
        if not o2.established:
            return self._undecided("f2", o2)
        f1, f2 = r1.omega / (2 * math.pi), r2.omega / (2 * math.pi)
        cover("fig5:decided")
        return Evaluation(o1.M - o2.M, 0.0, error_estimate=o1.err + o2.err, scale=abs(r1.amplitude),
                          t_violation=o1.t_max,
                          details={"f1": f1, "f2": f2, "K": case.K, "A0": r1.offset, "A": r1.amplitude,
                                   "M1": o1.M, "M2": o2.M, "orbit1": o1.to_dict(), "orbit2": o2.to_dict()})


class Fig5MonotoneInGain(_Fig5Base):
    id = "fig5-monotone-in-gain"
    reading = ILLUSTRATIVE + HIGH_PASS + (
        "  Reading (b): the steady-state max|e| is non-increasing in K at fixed frequency, A0, A and model: for "
        "K1 < K2, M(K2) <= M(K1).  By the time scaling t -> K t, M(f, K) = F(f/K), so (b) is equivalent to (a) "
        "on the same range of f/K; it is kept as its own claim because the paper states both readings at once."
    )
    quantity = "M(K2) - M(K1) for K1 < K2 (steady-state max|e|)"
    bound = "0"

    def cases(self):
        return fig5_gain_pairs()

    def evaluate(self, case, method="reference"):
        op, r = case.build()
        o1 = _orbit_of(case, method)
        if not o1.established:
            return self._undecided("K1", o1)
        _, K2, o2 = _partner_orbit(case, method)
        if not o2.established:
            return self._undecided("K2", o2)
        cover("fig5:decided")
        return Evaluation(o2.M - o1.M, 0.0, error_estimate=o1.err + o2.err, scale=abs(r.amplitude),
                          t_violation=o2.t_max,
                          details={"f": r.omega / (2 * math.pi), "K1": case.K, "K2": K2, "A0": r.offset,
                                   "A": r.amplitude, "M1": o1.M, "M2": o2.M, "orbit1": o1.to_dict(),
                                   "orbit2": o2.to_dict()})


class Fig5BelowAmplitude(_Fig5Base):
    id = "fig5-below-amplitude"
    reading = ILLUSTRATIVE + HIGH_PASS + (
        "  Reading (c): the steady-state max|e| stays at or below the input amplitude A (a high-pass gain "
        "never exceeds 1)."
    )
    quantity = "steady-state max|e|"
    bound = "A"

    def cases(self):
        return fig5_single()

    def evaluate(self, case, method="reference"):
        op, r = case.build()
        o = _orbit_of(case, method)
        if not o.established:
            return self._undecided("orbit", o)
        cover("fig5:decided")
        return Evaluation(o.M, abs(r.amplitude), error_estimate=o.err, scale=abs(r.amplitude), t_violation=o.t_max,
                          details={"f": r.omega / (2 * math.pi), "K": case.K, "A0": r.offset, "A": r.amplitude,
                                   "orbit": o.to_dict()})


CLAIMS = [
    Fig3ExponentialConvergence(),
    Fig4ErrorConvergesToZero(),
    Fig5MonotoneInFrequency(),
    Fig5MonotoneInGain(),
    Fig5BelowAmplitude(),
]
