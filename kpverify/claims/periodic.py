"""Periodic-input theorem (the paper's Theorem 3.6): its statement and the steps of its proof.

Statement: under Assumption 1, if r is T-periodic and bounded, the solution of
(1/K) u' + H(u) = r, u(0) = u0, H(u)(0) = w0 "is T-periodic and stable".  The
proof defines a Poincare map, shows |u1 - u2| nonincreasing for two solutions
"by the monotonicity of H", gets a fixed point by Brouwer, uniqueness from the
Lipschitz continuity of H, and stability from |u - u_p| nonincreasing.

Everything about t -> infinity is decided from what can be proven:

* a T-periodic solution is *established* when the Poincare map of the full
  state x = (u, w) (u and the state vector for vector memory) returns to the
  same state: |P(x) - x| within the method's error estimate (plus a rounding
  floor).  Because r is T-periodic, P(x) is the state at t = T of the solution
  started from x at t = 0, so the map is iterated by restarting the solver
  from its exact final state (``Solution.final_state``);
* an mT-periodic (subharmonic, m >= 2) solution is established the same way
  with P^m, and *not* T-periodic when |P(x) - x| exceeds 100x the error: such a
  solution is not T-periodic and does not converge to a T-periodic one;
* non-existence by a proven drift (``boundedness.drift_rate``): if the mean of
  r over a period exceeds sup gamma_l (or is below inf gamma_r), u(t + T) - u(t)
  >= K T delta > 0 for every solution, so no solution is periodic;
* finite-time inequalities (contraction, monotonicity, stability) are measured
  on the solver's events and a uniform grid, with the error estimates of both
  solutions.

Candidate periodic states are found by Poincare iteration with the reference
solver (in the strategies or at the start of ``evaluate``) and *verified* by the
method being evaluated; the evaluation of a refutation never depends on how the
candidate was found.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from hypothesis import strategies as st

from .. import strategies as S
from ..certification import euler_with_estimate
from ..coverage import cover
from ..curves import PiecewiseLinear, TanhCurve
from ..operators import GeneralizedPlay
from ..scenario import Scenario
from ..signals import PiecewiseLinearSignal, Sine
from ..solvers import solve
from ..work import WorkCache
from .base import Claim, Evaluation
from .boundedness import drift_rate, first_reach, last_below

EPS = float(np.finfo(float).eps)
#: most periods a Poincare iteration runs
N_MAX = 12
#: longest horizon (time units) of an iteration or of a finite-time measurement
T_MAX_HORIZON = 16.0
#: the same for smooth (tanh) curves (numerical branches, slow)
N_MAX_SMOOTH = 6
T_MAX_HORIZON_SMOOTH = 8.0
#: subharmonic orders looked for
M_MAX = 4
CERTAINTY = Evaluation.CERTAINTY
#: scale of the measured quantities (distances, increases): a violation is significant (stops the search)
#: above 1e-3 * FINITE_SCALE = 0.1, about 100x the forward-Euler error estimate over these horizons, so that
#: shrunk counterexamples stay certifiable; margin ratio = violation / 100 + 1
FINITE_SCALE = 100.0
SCALE_NOTE = (
    "  Margin ratio = violation / scale + 1 with scale = max(100, 4 K t_end max|r - w|): a violation is "
    "significant (stops the search) above 1e-3 scale, about 100x the Euler error estimate at the "
    "certification step h = t_end/1e5, so that shrunk counterexamples stay certifiable."
)
STATE_SCALE_NOTE = SCALE_NOTE.replace("max|r - w|)", "max|r - w| max(1, L_H)) (the state includes w)")


def certifiable_scale(op, K: float, runs, state: bool = False) -> float:
    """max(100, 4 K t_end max|r - w| (x max(1, L) for state quantities)).

    Forward Euler with step h has error about h K max|r - w| / 2 in u (the
    dissipative case) and up to L times that in w; its step-halving estimate
    (certification step h = t_end / 1e5) is a few times that, so violations
    above 1e-3 of this scale (where the engine stops the search) remain about
    100x above it: shrunk counterexamples stay certifiable.
    """
    t_end = max(float(run.sol.t[-1]) for run in runs)
    e = max(float(np.max(np.abs(run.sol.e))) for run in runs)
    base = 4.0 * K * t_end * max(1.0, e) * (max(1.0, float(op.lipschitz)) if state else 1.0)
    return float(max(FINITE_SCALE, base))


# ----------------------------------------------------------------------------------------------
# states, distances, one run of the solver
# ----------------------------------------------------------------------------------------------
def period_of(r) -> float:
    T = r.period
    if T is None:
        raise ValueError(f"{r!r} is not periodic (no period)")
    return float(T)


def as_state(s):
    """A state as a float (scalar memory) or a float array (vector memory)."""
    a = np.asarray(s, dtype=float)
    return float(a) if a.ndim == 0 else a.copy()


def state_distance(xa, xb) -> float:
    """max(|u_a - u_b|, max_i |s_a,i - s_b,i|) for states x = (u, s)."""
    (ua, sa), (ub, sb) = xa, xb
    return float(max(abs(ua - ub), float(np.max(np.abs(np.atleast_1d(sa) - np.atleast_1d(sb))))))


def state_scale(x) -> float:
    u, s = x
    return float(max(1.0, abs(u), float(np.max(np.abs(np.atleast_1d(s))))))


def state_error_factor(op) -> float:
    """Bound of |state error| / |u, output error|: 1 for scalar memory, max(1, Lip of an element) else.

    By (qw) each element's output error is at most max(initial error, L_i sup|u error|).
    """
    elems = getattr(op, "elements", None)
    if op.scalar_memory or elems is None:
        return 1.0
    return float(max(1.0, max(e.lipschitz for e in elems)))


def rounding_floor(x, n_ops: float = 64.0) -> float:
    return n_ops * EPS * state_scale(x)


@dataclass
class Run:
    """One solve from x0 over [0, t_end]: the state at t_end, error bounds, the solution.

    ``err`` bounds the error of u, of the output w and (times ``state_error_factor``)
    of the state; ``err_u`` that of u alone (for forward Euler with steep curves
    much smaller than the output's).
    """

    x0: tuple
    x_end: tuple
    err: float
    sol: object
    method: str
    op: object = None
    err_u: float = math.nan

    def state_at(self, tau: float):
        """The exact state (u, s) of the computed solution at time tau (see ``state_at``)."""
        return state_at(self.op, self.sol, self.x0, tau)


def euler_pair(op, r, K: float, u0, s0, t_end: float):
    """``certification.euler_with_estimate`` (the same steps): the h/2 solution and its u-only error estimate."""
    fine = euler_with_estimate(op, r, K=K, u0=u0, w0=s0, t_end=t_end)
    return fine, fine.error_estimate_u


def advance(op, r, K: float, x0, t_end: float, method: str = "reference") -> Run:
    """Solve from x0 = (u0, state0) over [0, t_end] with the reference solver or Euler (step halving)."""
    u0, s0 = x0
    if method == "reference":
        sol = solve(op, r, K=K, u0=u0, w0=s0, t_end=t_end, method="reference")
        err_u = float(sol.error_estimate)
    elif method == "independent":
        sol, err_u = euler_pair(op, r, K, u0, s0, t_end)
    else:
        raise ValueError(f"method: expected 'reference' or 'independent', got {method!r}")
    x_end = (float(sol.u[-1]), as_state(sol.final_state))
    err = float(sol.error_estimate) * state_error_factor(op)
    return Run((float(u0), as_state(op.initial_state(u0, s0))), x_end, err, sol, method, op, err_u)


def state_at(op, sol, x0, tau: float):
    """The state (u(tau), s(tau)) of a computed solution.

    The solution u is monotone between the solver's recorded points (every
    reversal is an event of the reference solver; Euler stores every step and
    is linear in between), and the operator's state after a monotone move
    depends only on its end points, so applying the operator to the recorded
    values up to tau (and u(tau)) gives the state exactly.
    """
    tau = float(tau)
    if tau >= sol.t[-1]:
        return float(sol.u[-1]), as_state(sol.final_state)
    if op.scalar_memory:
        u, w = sol.at([tau])
        return float(u[0]), float(w[0])
    k = int(np.searchsorted(sol.t, tau, side="right"))
    u_tau = float(sol.at([tau])[0][0])
    samples = np.concatenate([sol.u[:k], [u_tau]])
    _, s = op.apply(samples, x0[1], return_state=True)
    return u_tau, as_state(s)


# ----------------------------------------------------------------------------------------------
# Poincare iteration (candidate search, reference solver) and verification (any method)
# ----------------------------------------------------------------------------------------------
@dataclass
class Iteration:
    """x_0, ..., x_n of the Poincare map and what they show."""

    states: list
    errors: list
    kind: str = "none"  # periodic | subharmonic | none
    index: int | None = None  # x_index is the (sub)periodic state found
    order: int = 1  # m for a subharmonic
    residuals: list = field(default_factory=list)

    @property
    def state(self):
        return None if self.index is None else self.states[self.index]


_ITERATION_CACHE = WorkCache(max_size=256)


def iterate_poincare(op, r, K: float, x0, n_max: int = N_MAX, m_max: int = M_MAX,
                     t_horizon: float = T_MAX_HORIZON) -> Iteration:
    """``_iterate_poincare`` memoised on its inputs (Hypothesis replays draws while shrinking).

    A hit charges the work units the computation cost (``kpverify.work``), so that search budgets,
    and hence verdicts, do not depend on what earlier searches in the process left in the cache.
    """
    import json

    s0 = x0[1] if x0[1] is not None else 0.0
    key = json.dumps([op.to_dict(), r.to_dict(), float(K), _jsonable_state((x0[0], s0)), x0[1] is None,
                      n_max, m_max, t_horizon], sort_keys=True)
    return _ITERATION_CACHE.get(key, lambda: _iterate_poincare(op, r, K, x0, n_max, m_max, t_horizon))


def _iterate_poincare(op, r, K: float, x0, n_max: int = N_MAX, m_max: int = M_MAX,
                      t_horizon: float = T_MAX_HORIZON) -> Iteration:
    """Iterate P from x0 with the reference solver until a fixed point (or an m-cycle) is reached.

    At most ``n_max`` periods and ``t_horizon`` time units.  A fixed point is the
    first x_k with |P(x_k) - x_k| <= err_k + floor; an m-cycle (2 <= m <= m_max)
    the first x_k with |x_{k+m} - x_k| <= sum of the m errors + floor.  These are
    candidates: ``verify_periodic`` decides, with any method.
    """
    T = period_of(r)
    if not getattr(op, "is_piecewise_linear", True):
        n_max, t_horizon = min(n_max, N_MAX_SMOOTH), min(t_horizon, T_MAX_HORIZON_SMOOTH)
    n = n_periods(T, n_max, t_horizon)
    x = (float(x0[0]), as_state(op.initial_state(x0[0], x0[1])))
    it = Iteration([x], [])
    for k in range(n):
        run = advance(op, r, K, x, T, "reference")
        it.states.append(run.x_end)
        it.errors.append(run.err)
        res = state_distance(run.x_end, x)
        it.residuals.append(res)
        if res <= run.err + rounding_floor(x):
            it.kind, it.index = "periodic", k
            return it
        for m in range(2, min(m_max, k + 1) + 1):
            j = k + 1 - m
            tol = sum(it.errors[j:k + 1]) + rounding_floor(it.states[j], 64.0 * m)
            if state_distance(run.x_end, it.states[j]) <= tol:
                it.kind, it.index, it.order = "subharmonic", j, m
                return it
        x = run.x_end
    return it


def n_periods(T: float, n_max: int = N_MAX, t_horizon: float = T_MAX_HORIZON) -> int:
    """How many periods fit the horizon (at least 1, at most n_max)."""
    return max(1, min(n_max, int(math.floor(t_horizon / T + 1e-9))))


@dataclass
class Verified:
    """One solve over m periods from x: residual |P^m(x) - x|, the first return P(x), errors."""

    x: tuple
    m: int
    residual: float
    err: float
    tol: float
    step: float  # |P(x) - x|
    run: Run

    @property
    def periodic(self) -> bool:
        return self.residual <= self.tol


def verify_periodic(op, r, K: float, x, m: int = 1, method: str = "reference") -> Verified:
    """Is x an mT-periodic state for ``method``?  residual <= err + floor decides."""
    T = period_of(r)
    run = advance(op, r, K, x, m * T, method)
    x = run.x0
    residual = state_distance(run.x_end, x)
    tol = run.err + rounding_floor(x, 64.0 * max(1, m))
    step = residual if m == 1 else state_distance(run.state_at(T), x)
    return Verified(x, m, residual, run.err, tol, step, run)


# ----------------------------------------------------------------------------------------------
# two solutions on a common grid
# ----------------------------------------------------------------------------------------------
#: uniform grid points added to the solvers' own points (dense output of the reference solver costs ~1 ms a point)
GRID_N = 101


def common_grid(sols, t_end: float, n: int = GRID_N) -> np.ndarray:
    pts = [np.linspace(0.0, t_end, n)] + [s.t[s.t <= t_end] for s in sols]
    return np.unique(np.concatenate(pts))


def largest_increase(t: np.ndarray, d: np.ndarray):
    """sup_{s <= t} (|d(t)| - |d(s)|) and the t where it is attained."""
    a = np.abs(d)
    run_min = np.minimum.accumulate(a)
    inc = a - run_min
    i = int(np.argmax(inc))
    return float(inc[i]), float(t[i])



def two_solution_runs(case, method: str, t_end: float | None = None):
    """Both solutions of a two-state case over [0, t_end] and their values on a common grid."""
    op, r = case.build()
    t_end = case.t_end if t_end is None else t_end
    xa = (case.initial.u0, case.initial.w0)
    xb = (case.second.u0, case.second.w0)
    ra = advance(op, r, case.K, xa, t_end, method)
    rb = advance(op, r, case.K, xb, t_end, method)
    t = common_grid([ra.sol, rb.sol], t_end)
    ua, wa = ra.sol.at(t)
    ub, wb = rb.sol.at(t)
    return ra, rb, t, ua, wa, ub, wb


# ----------------------------------------------------------------------------------------------
# the curves, the repaired boundedness hypothesis, frozen-memory orbits
# ----------------------------------------------------------------------------------------------
def boundary_curves(op):
    """(gamma_l, gamma_r) of a generalized play, (Gamma_l, Gamma_r) of a parallel connection."""
    if getattr(op, "is_generalized_play", False):
        return op.left, op.right
    return op.boundary_curves()


def invariant_box(op, r, u0: float):
    """[min(u0, u_lo), max(u0, u_hi)] with gamma_r(u_hi) >= sup r, gamma_l(u_lo) <= inf r, or None.

    Where u > u_hi the output is >= gamma_r(u) >= sup r >= r, so u' <= 0 (and the
    mirror below u_lo): the interval is invariant, and with it the compact
    admissible set {(u, w): u in the interval, gamma_r(u) <= w <= gamma_l(u)}
    (a retract of a rectangle, so Brouwer applies to the Poincare map of (u, w)).
    """
    left, right = boundary_curves(op)
    r_lo, r_hi = r.bounds
    u_hi = first_reach(right, r_hi)
    u_lo = last_below(left, r_lo)
    if u_hi is None or u_lo is None:
        return None
    return float(min(u0, u_lo)), float(max(u0, u_hi))


def mean_of(r) -> float:
    T = period_of(r)
    return float(r.integral(0.0, T) / T)


def frozen_band(op, level: float):
    """{u : gamma_r(u) <= level <= gamma_l(u)} as (lo, hi) (ends may be infinite), or None."""
    left, right = boundary_curves(op)
    lo = first_reach(left, level)
    hi = last_below(right, level)
    if lo is None or hi is None or lo > hi:
        return None
    return lo, hi


def frozen_excursion(r, K: float, level: float, n: int = 4001):
    """(min, max) over one period of U(t) = K int_0^t (r - level): u - u0 while the memory is frozen."""
    T = period_of(r)
    t = np.linspace(0.0, T, n)
    bp = getattr(r, "breakpoints", None)
    if bp is not None:
        t = np.union1d(t, np.asarray(r.breakpoints(0.0, T), float))
    rt = np.asarray(r(t), float) - level
    U = K * np.concatenate([[0.0], np.cumsum(0.5 * (rt[1:] + rt[:-1]) * np.diff(t))])
    return float(U.min()), float(U.max())


# ----------------------------------------------------------------------------------------------
# strategies
# ----------------------------------------------------------------------------------------------
T_LO, T_HI = 0.2, 8.0
U0_RANGE = (-6.0, 6.0)
R_RANGE = (-4.0, 4.0)
#: horizon of the finite-time measurements: up to 3 periods, at most about 5 time units (or one period)
FINITE_HORIZON = 5.0


def finite_horizon(T: float) -> float:
    return T * max(1, min(3, int(math.floor(FINITE_HORIZON / T + 1e-9))))


def iteration_horizon(T: float) -> float:
    return T * n_periods(T)


@st.composite
def periodic_constants(draw, lo: float, hi: float, T_lo: float = T_LO, T_hi: float = T_HI):
    """r = c as a T-periodic signal with an explicit period T (a constant is T-periodic for every T)."""
    c = draw(S.floats_in(lo, hi))
    T = float(10.0 ** draw(S.floats_in(math.log10(T_lo), math.log10(T_hi))))
    cover("signal:constant-with-period")
    return PiecewiseLinearSignal([0.0, T], [c, c], period=T)


def periodic_signals(lo: float, hi: float):
    """T-periodic bounded Lipschitz inputs with values in [lo, hi] and periods in [T_LO, T_HI]."""
    return st.one_of(
        S.sines(lo, hi, omega_lo=2 * math.pi / T_HI, omega_hi=2 * math.pi / T_LO),
        S.triangle_waves(lo, hi, T_LO, T_HI),
        periodic_constants(lo, hi),
    )


@st.composite
def play_operators(draw):
    """Every generalized play the strategies offer: piecewise linear (any kind) or tanh curves."""
    # tanh plays cost ~0.1 s to draw (ordering check on a grid) and much more to solve: 1 draw in 8
    kind = draw(st.sampled_from(["pl"] * 7 + ["tanh"]))
    if kind == "tanh":
        lo = draw(S.floats_in(-3.0, 1.0))
        return draw(S.smooth_plays(lo, lo + draw(S.floats_in(0.2, 4.0))))
    return draw(S.generalized_plays())


@st.composite
def single_valued_plays(draw, strict: bool = False):
    """gamma_l = gamma_r = gamma (H a monotone function, no memory); strictly increasing if ``strict``."""
    kind = draw(st.sampled_from(["pl", "pl", "pl", "tanh"]))
    if kind == "tanh":
        lo = draw(S.floats_in(-3.0, 1.0))
        g = TanhCurve(lo, lo + draw(S.floats_in(0.2, 4.0)), draw(S.floats_in(-2.0, 2.0)), draw(S.floats_in(0.2, 3.0)))
        cover("single-valued:tanh")
    elif strict:
        x = np.sort(np.asarray(draw(st.lists(S.floats_in(-5.0, 5.0), min_size=2, max_size=5, unique=True))))
        x = x[np.concatenate([[True], np.diff(x) >= 1e-3])]
        if x.size < 2:
            x = np.array([-1.0, 1.0])
        s = np.asarray(draw(st.lists(S.floats_in(0.05, 5.0), min_size=x.size - 1, max_size=x.size - 1)))
        y = draw(S.floats_in(-2.0, 2.0)) + np.concatenate([[0.0], np.cumsum(s * np.diff(x))])
        g = PiecewiseLinear(x, y, extrapolation="linear")
        cover("single-valued:strictly-increasing-pl")
    else:
        g = draw(S.pl_curves())
        cover("single-valued:pl")
    return GeneralizedPlay(g, g)


def gains_for(op):
    """K in [0.1, 100]; [0.1, 10] for smooth (tanh) curves, whose branches the reference solver integrates
    numerically (DOP853 at rtol 1e-13), which is slow for large K."""
    return S.gains(0.1, 100.0) if getattr(op, "is_piecewise_linear", True) else S.gains(0.1, 10.0)


def _scenario(op, r, K, x, t_end, second=None):
    return Scenario.make(op, r, K=K, u0=x[0], w0=x[1], t_end=t_end, second=second)


@st.composite
def admissible_point(draw, op, u_range=U0_RANGE):
    u0 = draw(S.floats_in(*u_range))
    return u0, draw(S.admissible_states(op, u0))


def reach_interval(op, lo: float, hi: float):
    """[inf gamma_l, sup gamma_r] within [lo, hi] (strictly inside where the bound is not attained)."""
    left, right = boundary_curves(op)
    rl, rr = left.range, right.range
    a = rl.inf if rl.inf_attained else rl.inf + 1e-3 * max(1.0, abs(rl.inf))
    b = rr.sup if rr.sup_attained else rr.sup - 1e-3 * max(1.0, abs(rr.sup))
    a, b = max(a, lo), min(b, hi)
    return (float(a), float(b)) if a <= b else None


@st.composite
def repaired_signals(draw, op, lo=R_RANGE[0], hi=R_RANGE[1]):
    """Periodic inputs inside the curves' reach: the repaired boundedness hypothesis holds."""
    reach = reach_interval(op, lo, hi)
    if reach is None:
        return draw(st.none())
    a, b = reach
    f1, f2 = draw(S.floats_in(0.0, 1.0)), draw(S.floats_in(0.0, 1.0))
    r_lo, r_hi = a + (b - a) * min(f1, f2), a + (b - a) * max(f1, f2)
    return draw(periodic_signals(r_lo, r_hi))


@st.composite
def as_stated_scenarios(draw, *, two: bool = False, horizon=iteration_horizon):
    """Assumption 1 and r T-periodic bounded, nothing else; any admissible initial state(s)."""
    op = draw(play_operators())
    r = draw(periodic_signals(*R_RANGE))
    K = draw(gains_for(op))
    x = draw(admissible_point(op))
    second = draw(admissible_point(op)) if two else None
    return _scenario(op, r, K, x, horizon(period_of(r)), second)


def _repaired_ok(case) -> bool:
    op, r = case.build()
    return invariant_box(op, r, case.initial.u0) is not None


@st.composite
def _repaired_raw(draw, ops, u_range, two, horizon):
    for _ in range(4):  # an operator whose curves' reach is empty admits no input: draw another
        op = draw(ops)
        r = draw(repaired_signals(op))
        if r is not None:
            break
    if r is None:
        return None
    K = draw(gains_for(op))
    x = draw(admissible_point(op, u_range))
    second = draw(admissible_point(op, u_range)) if two else None
    return _scenario(op, r, K, x, horizon(period_of(r)), second)


def repaired_scenarios(*, ops=None, u_range=U0_RANGE, two: bool = False, horizon=iteration_horizon):
    """As stated plus the repaired boundedness hypothesis (r within the curves' reach)."""
    ops = ops if ops is not None else play_operators()
    return _repaired_raw(ops, u_range, two, horizon).filter(lambda c: c is not None and _repaired_ok(c))


@st.composite
def wide_band_setting(draw, rho_lo: float = 0.1, rho_hi: float = 0.8, s_lo: float = 10.0, s_hi: float = 30.0):
    """(op, r, K): a steep wide-band play gamma_{l,r}(u) = s (u +- a), a T-periodic input of amplitude A, a gain K.

    The regime where u tracks r on a boundary (strong contraction: K s large)
    and the frozen-memory phases carry u across the band 2a in about half a
    period or more, a = rho K T A: there the frozen memory levels can cycle with
    a period of several T (exact subharmonics, rho ~ 0.45-0.65) and frozen
    orbits w = mean r coexist with orbits that touch both curves (rho ~ 0.1-0.25).
    """
    s = draw(S.floats_in(s_lo, s_hi))
    T = draw(S.floats_in(0.5, 1.5))
    A = draw(S.floats_in(0.5, 1.5))
    c = draw(S.floats_in(-0.3, 0.3))
    K = draw(S.floats_in(1.0, 8.0))
    rho = draw(S.floats_in(rho_lo, rho_hi))
    a = rho * K * T * A
    if draw(st.booleans()):
        f = draw(S.floats_in(0.2, 0.8))
        r = PiecewiseLinearSignal([0.0, f * T, T], [c - A, c + A, c - A], period=T)
    else:
        r = Sine(c, A, 2 * math.pi / T, draw(S.floats_in(-math.pi, math.pi)))
    cover("operator:wide-band-play")
    op = GeneralizedPlay(PiecewiseLinear.linear(s, s * a), PiecewiseLinear.linear(s, -s * a))
    return op, r, K


@st.composite
def subharmonic_family(draw, horizon=iteration_horizon):
    """Wide-band settings (rho in [0.35, 0.7]) from the state just after a positive peak, or any state."""
    op, r, K = draw(wide_band_setting(0.35, 0.7))
    _, r_hi = r.bounds
    if draw(st.sampled_from([True, True, False])):
        x = (float(first_reach(op.right, r_hi)), float(r_hi))
        cover("state:after-a-peak")
    else:
        x = draw(admissible_point(op, (-3.0, 3.0)))
    return _scenario(op, r, K, x, horizon(period_of(r)))


def frozen_range(op, r, K: float):
    """[lo, hi]: the u0 for which (u0, mean r) is a frozen-memory T-periodic state (or None)."""
    m = mean_of(r)
    band = frozen_band(op, m)
    if band is None:
        return None
    U_min, U_max = frozen_excursion(r, K, m)
    # the excursion is a quadrature (error ~1e-7 relative): keep 1e-6 inside the band
    pad = 1e-6 * max(1.0, U_max - U_min, abs(band[0]) if math.isfinite(band[0]) else 1.0,
                     abs(band[1]) if math.isfinite(band[1]) else 1.0)
    lo = max(band[0] - U_min + pad, U0_RANGE[0] - 10.0)
    hi = min(band[1] - U_max - pad, U0_RANGE[1] + 10.0)
    return (float(lo), float(hi), m) if lo <= hi else None


@st.composite
def frozen_candidate(draw, op, r, K):
    """(u0, mean r) with u0 + K int_0^t (r - mean r) inside the band at level mean r: memory frozen, T-periodic."""
    fr = frozen_range(op, r, K)
    if fr is None:
        return draw(st.none())
    lo, hi, m = fr
    where = draw(st.sampled_from(["low-edge", "high-edge", "inside"]))
    cover(f"candidate:frozen-{where}")
    u0 = lo if where == "low-edge" else hi if where == "high-edge" else lo + (hi - lo) * draw(S.floats_in(0.0, 1.0))
    return float(u0), m


@st.composite
def edge_escapes(draw):
    """A frozen orbit at an edge of the continuum (wide-band setting) and a perturbation pushing u outward.

    The perturbed solution touches the curve, its memory freezes at w_f != mean r
    and u drifts by K T (mean r - w_f) per period across the band: a deviation of
    the order of the band from a perturbation delta (for every delta > 0).
    """
    # moderate slopes: the certification (Euler) error of w grows with the slope, the instability does not need it
    op, r, K = draw(wide_band_setting(0.15, 0.3, 1.0, 5.0))
    fr = frozen_range(op, r, K)
    if fr is None:
        return None
    lo, hi, m = fr
    high = draw(st.booleans())
    delta = float(10.0 ** draw(S.floats_in(-2.0, -1.0)))
    u_p = hi if high else lo
    u = u_p + (delta if high else -delta)
    a, b = op.admissible_interval(u)
    cover("perturbation:edge-escape")
    return _scenario(op, r, K, (u_p, m), finite_horizon(period_of(r)), second=(u, float(min(max(m, a), b))))


@st.composite
def periodic_candidate(draw, op, r, K, u_range=U0_RANGE):
    """A candidate T-periodic state: a frozen-memory orbit or the limit of a Poincare iteration."""
    if draw(st.booleans()) and op.scalar_memory:
        x = draw(frozen_candidate(op, r, K))
        if x is not None:
            return x
    x0 = draw(admissible_point(op, u_range))
    it = iterate_poincare(op, r, K, x0)
    if it.kind == "periodic":
        cover("candidate:poincare-limit")
        return it.state[0], it.state[1]
    cover("candidate:not-converged")
    return x0


@st.composite
def generic_setting(draw, ops, signals):
    """(op, r, K) from an operator strategy and a signal strategy (a function of op; may give None)."""
    op = draw(ops)
    r = draw(signals(op))
    if r is None:
        return None
    return op, r, draw(gains_for(op))


@st.composite
def candidate_pairs(draw, settings):
    """Two candidate periodic states for the same operator, input and K."""
    setting = draw(settings)
    if setting is None:
        return None
    op, r, K = setting
    xa = draw(periodic_candidate(op, r, K))
    xb = draw(periodic_candidate(op, r, K))
    return _scenario(op, r, K, xa, period_of(r), second=xb)


@st.composite
def perturbed_state(draw, op, x_p, u_range=U0_RANGE):
    """A second initial state: same u with another memory, a small perturbation, or anything."""
    u_p, w_p = x_p
    kind = draw(st.sampled_from(["same-u", "near", "any"]))
    cover(f"perturbation:{kind}")
    if kind == "any":
        return draw(admissible_point(op, u_range))
    if kind == "same-u":
        return u_p, draw(S.admissible_states(op, u_p))
    delta = float(10.0 ** draw(S.floats_in(-4.0, -0.5)))
    u = u_p + delta * draw(st.sampled_from([-1.0, 0.0, 1.0]))
    dw = delta * draw(st.sampled_from([-1.0, 0.0, 1.0]))
    if op.scalar_memory:
        lo, hi = op.admissible_interval(u)
        return u, float(min(max(w_p + dw, lo), hi))
    lo = np.array([e.right(u) for e in op.elements])
    hi = np.array([e.left(u) for e in op.elements])
    return u, np.minimum(np.maximum(np.asarray(w_p, float) + dw, lo), hi)


@st.composite
def frozen_and_touching_pairs(draw):
    """A wide-band setting (rho in [0.1, 0.2]) with a frozen-memory orbit and the iteration's limit from just after
    a peak (there the limit is typically an orbit touching both curves)."""
    op, r, K = draw(wide_band_setting(0.1, 0.2))
    xa = draw(frozen_candidate(op, r, K))
    if xa is None:
        xa = draw(periodic_candidate(op, r, K))
    _, r_hi = r.bounds
    it = iterate_poincare(op, r, K, (float(first_reach(op.right, r_hi)), float(r_hi)))
    if it.kind == "periodic":
        cover("candidate:limit-after-a-peak")
        xb = it.state
    else:
        xb = draw(periodic_candidate(op, r, K))
    return _scenario(op, r, K, xa, period_of(r), second=xb)


@st.composite
def stability_scenarios(draw, settings):
    """initial = a candidate periodic state x_p, second = a perturbed state; horizon a few periods."""
    setting = draw(settings)
    if setting is None:
        return None
    op, r, K = setting
    x_p = draw(periodic_candidate(op, r, K))
    x = draw(perturbed_state(op, x_p))
    return _scenario(op, r, K, x_p, finite_horizon(period_of(r)), second=x)


def _any_signal(op):
    return periodic_signals(*R_RANGE)


def plays_setting():
    """Every play with any periodic input (as stated), or a wide-band setting (frozen and touching orbits)."""
    return st.one_of(generic_setting(play_operators(), _any_signal), wide_band_setting(0.1, 0.3))


def _not_none(strategy):
    return strategy.filter(lambda c: c is not None)


@st.composite
def ordered_states(draw, op, u_range=U0_RANGE):
    """(x1, x2) with u1 >= u2 and memory w1 >= w2 (element-wise for vector memory)."""
    ua, ub = draw(S.floats_in(*u_range)), draw(S.floats_in(*u_range))
    u1, u2 = max(ua, ub), min(ua, ub)
    s2 = draw(S.admissible_states(op, u2))
    if op.scalar_memory:
        lo, hi = op.admissible_interval(u1)
        lo = max(lo, s2)
        s1 = lo + (hi - lo) * draw(S.floats_in(0.0, 1.0))
        return (u1, float(s1)), (u2, float(s2))
    s1 = []
    for e, w2 in zip(op.elements, np.asarray(s2)):
        lo, hi = e.admissible_interval(u1)
        lo = max(lo, float(w2))
        s1.append(lo + (hi - lo) * draw(S.floats_in(0.0, 1.0)))
    return (u1, np.asarray(s1)), (u2, np.asarray(s2))


@st.composite
def ordered_scenarios(draw, ops, signals, u_range=U0_RANGE):
    op = draw(ops)
    r = draw(signals(op))
    if r is None:
        return None
    K = draw(gains_for(op))
    x1, x2 = draw(ordered_states(op, u_range))
    return _scenario(op, r, K, x1, finite_horizon(period_of(r)), second=x2)


# --- numerical section ---------------------------------------------------------------------
NS_U_RANGE = (-3.0, 12.0)


def _ns_signals(op):
    return repaired_signals(op, -4.0, 4.0)


def numerical_section_scenarios(*, two: bool = False, horizon=iteration_horizon):
    return repaired_scenarios(ops=S.numerical_section_operators(), u_range=NS_U_RANGE, two=two, horizon=horizon)


# ----------------------------------------------------------------------------------------------
# the claims
# ----------------------------------------------------------------------------------------------
PAPER_REF = "Periodic-input theorem (the paper's Theorem 3.6; fifth theorem of 'Main Results')"
STATEMENT = (
    "Under Assumption 1, if r is T-periodic and bounded, the solution u of (1/K) u' + H(u) = r with "
    "u(0) = u0, H(u)(0) = w0 is T-periodic and stable."
)
HYP_AS_STATED = (
    "Assumption 1 and r T-periodic and bounded, nothing else: generalized plays with non-decreasing Lipschitz "
    "curves (piecewise linear, saturating or linearly extended, touching, separated or equal; or tanh curves); "
    "r a sine, a periodic triangle wave or a constant with an explicit period T (the Poincare period is "
    "r.period: 2 pi/omega, the triangle's period, or the constant's drawn T), periods in [0.2, 8], values in "
    "[-4, 4] not tied to the curves; K in [0.1, 100] ([0.1, 10] for tanh curves, whose branches the reference "
    "solver integrates numerically); any admissible (u0, w0), u0 in [-6, 6]."
)
HYP_REPAIRED_BOUNDS = (
    HYP_AS_STATED + "  Added (the repaired boundedness hypothesis): some u_hi with gamma_r(u_hi) >= sup r and "
    "some u_lo with gamma_l(u_lo) <= inf r (r drawn inside [inf gamma_l, sup gamma_r])."
)
HYP_NUMERICAL = (
    "The numerical section's vector-memory models (MSMA-like model, perturbed MSMA, Prandtl-Ishlinskii with or "
    "without saturation, KP operators); r a sine, triangle wave or constant with period in [0.2, 8] inside "
    "[inf Gamma_l, sup Gamma_r] (the repaired boundedness hypothesis, which the paper's Case 3 input satisfies), "
    "K in [0.1, 100], any admissible (u0, state vector), u0 in [-3, 12]."
)
HYP_SINGLE_VALUED = (
    "As stated, but gamma_l = gamma_r = gamma (H(u)(t) = gamma(u(t)), no memory): gamma piecewise linear "
    "(flat pieces allowed) or tanh; any periodic r in [-4, 4], K in [0.1, 100], any u0 in [-6, 6]."
)
WIDE_BAND_NOTE = (
    "  Also drawn (a family inside the same hypotheses): steep wide-band plays gamma_{l,r} = s (u +- a), s in "
    "[10, 30], a = rho K T A with rho in [0.1, 0.3], inputs c + A sin or c +- A triangles, T in [0.5, 1.5], "
    "A in [0.5, 1.5], |c| <= 0.3, K in [1, 8]."
)
DECIDE_PERIODIC = (
    "A T-periodic solution is established when the Poincare map of the full state returns to the same state "
    "within the method's error estimate (candidates found by Poincare iteration of the reference solver, at most "
    "12 periods and 16 time units, 6 and 8 for tanh curves) are verified by the method evaluated)."
)


class _Periodic(Claim):
    paper_ref = PAPER_REF
    statement = STATEMENT
    hypotheses = HYP_AS_STATED

    @staticmethod
    def _undecided(reason, **details):
        return Evaluation(0.0, 0.0, decided=False, reason=reason, details=details)


def _x(init):
    return (init.u0, init.w0)


def _jsonable_state(x):
    u, s = x
    return [float(u), float(s) if np.ndim(s) == 0 else np.asarray(s, float).tolist()]


# --- existence ------------------------------------------------------------------------------
class Existence(_Periodic):
    id = "periodic-existence"
    variant = "as-stated"
    paper_ref = PAPER_REF + ", proof (Poincare map + Brouwer)"
    statement = "Under Assumption 1 and r T-periodic and bounded, (1/K) u' + H(u) = r has a T-periodic solution."
    reading = (
        "Existence of a T-periodic solution (u, w), i.e. a fixed point of the Poincare map of the state.  "
        "Refuted by a proven drift: if the mean of r over a period exceeds sup gamma_l (or is below inf gamma_r) "
        "then u(t + T) - u(t) >= K T delta > 0 for every solution, so none is periodic.  Confirmed when the "
        "Poincare iteration reaches a fixed point.  " + DECIDE_PERIODIC
    )
    quantity = "proven increment K T delta of |u| over every period (0 when a periodic solution is established)"
    bound = "0"

    def cases(self):
        return as_stated_scenarios()

    def evaluate(self, case, method="reference"):
        op, r = case.build()
        T = period_of(r)
        delta = drift_rate(op, r)
        x0 = _x(case.initial)
        r_lo, r_hi = r.bounds
        if abs(delta) <= 1e-12 * max(1.0, abs(r_lo), abs(r_hi)):
            delta = 0.0  # rounding of the mean, not a drift
        if delta != 0.0:
            run = advance(op, r, case.K, x0, T, method)
            measured = run.x_end[0] - run.x0[0]
            proven = case.K * T * abs(delta)
            if math.copysign(1.0, measured) != math.copysign(1.0, delta) or abs(measured) < proven - 2 * run.err_u:
                return self._undecided("solver disagrees with the proven drift", measured=measured, proven=proven)
            return Evaluation(proven, 0.0, error_estimate=run.err_u, scale=proven,
                              details={"delta": delta, "mean_r": mean_of(r), "output_range": list(op.output_range),
                                       "measured_increment": measured,
                                       "proof": "mean(r) - w >= delta on every period: u(t+T) - u(t) >= K T delta"})
        it = iterate_poincare(op, r, case.K, x0)
        if it.kind != "periodic":
            return self._undecided("no proven drift and the Poincare iteration reached no fixed point",
                                   last_residual=it.residuals[-1] if it.residuals else None)
        v = verify_periodic(op, r, case.K, it.state, 1, method)
        if not v.periodic:
            return self._undecided("fixed point not confirmed by this method", residual=v.residual, tol=v.tol)
        return Evaluation(0.0, 0.0, error_estimate=v.tol,
                          details={"periodic_state": _jsonable_state(v.x), "reached_after_periods": it.index,
                                   "residual": v.residual})


class ExistenceRepaired(Existence):
    variant = "repaired"
    hypotheses = HYP_REPAIRED_BOUNDS
    statement = (
        "Under Assumption 1, r T-periodic and bounded, and some u_hi with gamma_r(u_hi) >= sup r and some u_lo "
        "with gamma_l(u_lo) <= inf r, there is a T-periodic solution (u_p, w_p)."
    )
    rationale = (
        "As stated, the proof's 'boundedness of solutions (as in Theorem 2.2)' is not available: the hypotheses "
        "do not tie r to the curves and a drift rules out every periodic solution.  With the repaired "
        "boundedness hypothesis the interval [min(u_lo, u_hi), max(u_lo, u_hi)] is invariant (where u > u_hi, "
        "w >= gamma_r(u) >= sup r >= r, so u' <= 0; mirror below u_lo), hence so is the compact admissible set "
        "X = {(u, w): u in it, gamma_r(u) <= w <= gamma_l(u)}, a retract of a rectangle (w -> clamp).  The "
        "Poincare map of (u, w) is continuous on X (by (qw) and Gronwall) and maps X into itself, so Brouwer "
        "gives a fixed point.  The map must be that of the state (u, w): P(u0) of the paper depends on w0 too."
    )
    reading = "Confirmed when the Poincare iteration reaches a fixed point; otherwise undecided.  " + DECIDE_PERIODIC

    def cases(self):
        return repaired_scenarios()


class ExistenceNumerical(Existence):
    variant = "numerical-section"
    hypotheses = HYP_NUMERICAL
    statement = ExistenceRepaired.statement.replace("gamma_r", "Gamma_r").replace("gamma_l", "Gamma_l") + (
        "  For vector memory: a T-periodic (u_p, state vector)."
    )
    rationale = (
        "The repaired existence statement for the numerical section's operators; the same Brouwer argument on "
        "the compact set {(u, s): u in the invariant interval, s_i in [gamma_r,i(u), gamma_l,i(u)]}."
    )
    reading = ExistenceRepaired.reading

    def cases(self):
        return numerical_section_scenarios()


# --- uniqueness -----------------------------------------------------------------------------
class Uniqueness(_Periodic):
    id = "periodic-uniqueness"
    variant = "as-stated"
    paper_ref = PAPER_REF + ", proof ('the Lipschitz continuity of H implies that the fixed point is unique')"
    statement = "Under Assumption 1 and r T-periodic and bounded, the T-periodic solution is unique."
    reading = (
        "Two T-periodic solutions are equal iff their states at t = 0 are equal.  A case carries two candidate "
        "periodic states (frozen-memory orbits w = mean r, or limits of Poincare iteration from arbitrary "
        "admissible states); both are verified by the method evaluated and their distance is measured.  "
        + DECIDE_PERIODIC
    )
    hypotheses = HYP_AS_STATED + WIDE_BAND_NOTE
    quantity = "max(|u_a(0) - u_b(0)|, |w_a(0) - w_b(0)|) of two verified T-periodic solutions"
    bound = "0"

    def cases(self):
        return _not_none(candidate_pairs(plays_setting()))

    def _pair(self, case, method):
        op, r = case.build()
        va = verify_periodic(op, r, case.K, _x(case.initial), 1, method)
        vb = verify_periodic(op, r, case.K, _x(case.second), 1, method)
        return op, r, va, vb

    def evaluate(self, case, method="reference"):
        op, r, va, vb = self._pair(case, method)
        if not (va.periodic and vb.periodic):
            return self._undecided("a candidate state is not T-periodic",
                                   residuals=[va.residual, vb.residual], tols=[va.tol, vb.tol])
        d = state_distance(va.x, vb.x)
        return Evaluation(d, 0.0, error_estimate=va.tol + vb.tol,
                          scale=certifiable_scale(op, case.K, [va.run, vb.run], True),
                          details={"state_a": _jsonable_state(va.x), "state_b": _jsonable_state(vb.x),
                                   "residuals": [va.residual, vb.residual], "mean_r": mean_of(r)})


class UniquenessOutput(Uniqueness):
    variant = "repaired"
    statement = (
        "Under Assumption 1 and r T-periodic and bounded, all T-periodic solutions have the same output "
        "w_p = H(u_p) (hence the same error e = r - w_p), although u_p need not be unique."
    )
    rationale = (
        "As stated uniqueness fails: with memory a whole continuum of periodic solutions can exist (frozen memory "
        "w = mean r and any u0 whose oscillation K int (r - mean r) fits inside the band {gamma_r <= mean r <= "
        "gamma_l}); the proof's step 'Lipschitz continuity implies uniqueness' has no argument behind it.  "
        "Weakened conclusion (a conjecture, tested): the periodic output is unique.  Facts behind it: every "
        "periodic solution has mean w = mean r (integrate u' over a period); w increases only along gamma_r and "
        "decreases only along gamma_l, so a periodic solution touching neither has w constant = mean r."
    )
    reading = "sup over one period of |w_a(t) - w_b(t)| for two verified T-periodic solutions.  " + DECIDE_PERIODIC
    quantity = "sup_{0<=t<=T} |w_a(t) - w_b(t)|"
    hypotheses = HYP_AS_STATED + WIDE_BAND_NOTE + (
        "  Further wide-band settings with rho in [0.1, 0.2]: one candidate a frozen-memory orbit, the other the "
        "limit of the iteration from the state just after a positive peak (on gamma_r at sup r)."
    )

    def cases(self):
        return st.one_of(frozen_and_touching_pairs(), _not_none(candidate_pairs(plays_setting())))

    def evaluate(self, case, method="reference"):
        op, r, va, vb = self._pair(case, method)
        if not (va.periodic and vb.periodic):
            return self._undecided("a candidate state is not T-periodic",
                                   residuals=[va.residual, vb.residual], tols=[va.tol, vb.tol])
        T = period_of(r)
        t = common_grid([va.run.sol, vb.run.sol], T)
        _, wa = va.run.sol.at(t)
        _, wb = vb.run.sol.at(t)
        gap = np.abs(wa - wb)
        i = int(np.argmax(gap))
        return Evaluation(float(gap[i]), 0.0, error_estimate=va.err + vb.err, t_violation=float(t[i]),
                          scale=certifiable_scale(op, case.K, [va.run, vb.run], True),
                          details={"state_a": _jsonable_state(va.x), "state_b": _jsonable_state(vb.x),
                                   "u_distance": state_distance(va.x, vb.x), "mean_r": mean_of(r)})


class UniquenessSingleValued(Uniqueness):
    id = "periodic-uniqueness-single-valued"
    variant = "repaired"
    hypotheses = HYP_SINGLE_VALUED.replace("(flat pieces allowed)", "strictly increasing (slopes >= 0.05)")
    statement = (
        "If gamma_l = gamma_r = gamma is strictly increasing (H without memory), r T-periodic and bounded, the "
        "T-periodic solution (when it exists) is unique."
    )
    rationale = (
        "The paper's uniqueness argument works without memory: d = u1 - u2 obeys d' = -K (gamma(u1) - gamma(u2)), "
        "so |d| is nonincreasing and strictly decreasing while d != 0; two periodic solutions have |d| constant, "
        "hence d = 0."
    )
    reading = ("Two candidate periodic states from Poincare iteration of arbitrary states, both verified.  "
               + DECIDE_PERIODIC)

    def cases(self):
        return _not_none(candidate_pairs(generic_setting(single_valued_plays(strict=True), _any_signal)))


# --- all solutions periodic -----------------------------------------------------------------
class AllSolutions(_Periodic):
    id = "periodic-all-solutions"
    variant = "as-stated"
    paper_ref = PAPER_REF + ", statement ('the solution ... is T-periodic')"
    statement = "Under Assumption 1 and r T-periodic and bounded, the solution with any (u0, w0) is T-periodic."
    reading = (
        "Literal: the solution from the given (u0, w0) satisfies x(T) = x(0) for the state x = (u, w) (then x is "
        "T-periodic because r is).  Refuted by |x(T) - x(0)| above 100x the error estimate."
    )
    quantity = "|x(T) - x(0)| (state max-norm)"
    bound = "0"

    def cases(self):
        return as_stated_scenarios()

    def evaluate(self, case, method="reference"):
        op, r = case.build()
        v = verify_periodic(op, r, case.K, _x(case.initial), 1, method)
        return Evaluation(v.residual, 0.0, error_estimate=v.tol, scale=certifiable_scale(op, case.K, [v.run], True),
                          details={"x0": _jsonable_state(v.x), "x_T": _jsonable_state(v.run.x_end)})


class AsymptoticallyPeriodic(_Periodic):
    id = "periodic-all-solutions"
    variant = "repaired"
    hypotheses = HYP_REPAIRED_BOUNDS + (
        "  Also drawn (a family inside the same hypotheses): steep wide-band plays gamma_{l,r} = s (u +- a), s in "
        "[10, 30], a = rho K T A (rho in [0.35, 0.7]), inputs c + A sin or c +- A triangles, T in [0.5, 1.5], "
        "A in [0.5, 1.5], |c| <= 0.3, K in [1, 8], started just after a positive peak (on gamma_r at sup r) or "
        "anywhere."
    )
    statement = (
        "Under Assumption 1, r T-periodic and bounded and the repaired boundedness hypothesis, every solution "
        "converges to a T-periodic solution."
    )
    rationale = (
        "As stated ('the solution is T-periodic') fails for every transient.  The weakened reading the paper's "
        "'stable' and its Fig. 5 steady states suggest: every solution is asymptotically T-periodic."
    )
    reading = (
        "Decided only from exact returns of the Poincare iteration (at most 12 periods / 16 time units): "
        "holds for the case when it reaches a T-periodic state; refuted when it reaches an exactly mT-periodic "
        "state x (2 <= m <= 4, |P^m(x) - x| within the error) with |P(x) - x| above 100x the error -- the "
        "solution started at x is mT-periodic and not T-periodic, so it converges to no T-periodic solution (if "
        "|x(t) - y(t)| -> 0 with y T-periodic, mT-periodicity of both gives x = y); otherwise undecided."
    )
    quantity = ("|P(x) - x| on an exactly mT-periodic state x reached by the iteration (0 when a T-periodic state "
                "is reached)")
    bound = "0"

    def cases(self):
        return st.one_of(repaired_scenarios(), subharmonic_family())

    def evaluate(self, case, method="reference"):
        op, r = case.build()
        it = iterate_poincare(op, r, case.K, _x(case.initial), n_max=n_periods(period_of(r)))
        if it.kind == "none":
            return self._undecided("the Poincare iteration reached neither a fixed point nor a cycle",
                                   last_residual=it.residuals[-1] if it.residuals else None)
        v = verify_periodic(op, r, case.K, it.state, it.order, method)
        if not v.periodic:
            return self._undecided(f"the {it.order}T-periodic state is not confirmed by this method",
                                   residual=v.residual, tol=v.tol)
        details = {"state": _jsonable_state(v.x), "order": it.order, "reached_after_periods": it.index,
                   "residual_mT": v.residual, "first_return_distance": v.step}
        if it.order == 1:
            return Evaluation(0.0, 0.0, error_estimate=v.tol, details=details)
        # the error of |P(x) - x|: both ends of the first period carry the run's error
        return Evaluation(v.step, 0.0, error_estimate=2 * v.err + v.tol, 
                          scale=certifiable_scale(op, case.K, [v.run], True), details=details)


class AsymptoticallyPeriodicNumerical(AsymptoticallyPeriodic):
    variant = "numerical-section"
    hypotheses = HYP_NUMERICAL
    statement = (
        "For the numerical section's vector-memory operators, with r T-periodic inside the reach of the boundary "
        "curves, every solution converges to a T-periodic solution."
    )
    rationale = (
        "The repaired (asymptotic) reading of 'the solution is T-periodic' for the models of the numerical "
        "section (the paper's Fig. 5 reports steady-state errors for them); the literal reading fails for every "
        "transient as for scalar memory."
    )

    def cases(self):
        return numerical_section_scenarios()


# --- stability of the periodic solution ------------------------------------------------------
class Stability(_Periodic):
    id = "periodic-stability"
    variant = "as-stated"
    paper_ref = PAPER_REF + ", proof ('|v(t)| = |u(t) - u_p(t)| is nonincreasing over time')"
    statement = (
        "For any solution u and a T-periodic solution u_p (the proof takes u_p(0) = u(0) = u0), "
        "|u(t) - u_p(t)| is nonincreasing in t."
    )
    reading = (
        "u_p: a verified T-periodic solution (frozen-memory orbit or Poincare limit); u: the solution from a second "
        "admissible state -- the same u0 with another memory (the proof's choice), a small perturbation of "
        "(u_p(0), w_p(0)), or any state.  Measured on both solvers' events and a 101-point grid over up to 3 periods."
    )
    hypotheses = HYP_AS_STATED + WIDE_BAND_NOTE
    quantity = "largest increase sup_{s<=t} (|u - u_p|(t) - |u - u_p|(s))"
    bound = "0"

    def cases(self):
        return _not_none(stability_scenarios(plays_setting()))

    def _runs(self, case, method):
        op, r = case.build()
        vp = verify_periodic(op, r, case.K, _x(case.initial), 1, method)
        if not vp.periodic:
            return op, r, vp, None
        return op, r, vp, two_solution_runs(case, method)

    def evaluate(self, case, method="reference"):
        op, r, vp, runs = self._runs(case, method)
        if runs is None:
            return self._undecided("u_p's state is not T-periodic", residual=vp.residual, tol=vp.tol)
        rp, rq, t, up, wp, uq, wq = runs
        inc, tv = largest_increase(t, uq - up)
        return Evaluation(inc, 0.0, error_estimate=2 * (rp.err_u + rq.err_u), t_violation=tv,
                          scale=certifiable_scale(op, case.K, [rp, rq]),
                          details={"x_p": _jsonable_state(rp.x0), "x": _jsonable_state(rq.x0),
                                   "initial_gap": float(abs(uq[0] - up[0]))})


class StabilitySingleValued(Stability):
    variant = "repaired"
    hypotheses = HYP_SINGLE_VALUED
    statement = "If gamma_l = gamma_r (H without memory), |u(t) - u_p(t)| is nonincreasing for every solution u."
    rationale = (
        "The proof's computation (1/2)(v^2)' = -K (H(u) - H(u_p)) v <= 0 needs (H(u)(t) - H(u_p)(t))(u - u_p) >= 0 "
        "pointwise in time, which holds when H(u)(t) = gamma(u(t)) with gamma non-decreasing, not with memory."
    )

    def cases(self):
        return _not_none(stability_scenarios(generic_setting(single_valued_plays(), _any_signal)))


def _state_gap(op, ra, rb, t):
    """max(|u_a - u_b|, |s_a - s_b|) along a common grid (scalar memory: s = w)."""
    ua, wa = ra.sol.at(t)
    ub, wb = rb.sol.at(t)
    return np.maximum(np.abs(ua - ub), np.abs(wa - wb))


class LyapunovStability(Stability):
    id = "periodic-lyapunov-stability"
    variant = "as-stated"
    paper_ref = PAPER_REF + ", statement ('... and stable'), in the state (u, w)"
    statement = (
        "A T-periodic solution x_p = (u_p, w_p) is stable in the state: sup_t |x(t) - x_p(t)| <= "
        "max(1, L_H) |x(0) - x_p(0)| (max-norm), L_H the Lipschitz constant of the curves."
    )
    reading = (
        "Stability of the periodic solution in the state (u, w), in the quantitative (uniform, Lipschitz) form the "
        "proof's argument would give: |u - u_p| nonincreasing and (qw) bound |w - w_p| by max(|w(0) - w_p(0)|, "
        "L sup|u - u_p|).  Qualitative epsilon-delta Lyapunov stability has no rate and cannot be refuted by one "
        "finite run; details report the perturbation delta and the deviation reached (a growth from a small delta "
        "to O(1), as at the edge of a continuum of frozen-memory orbits, is what contradicts epsilon-delta "
        "stability).  Sup over the horizon (up to 3 periods) is a lower bound of the sup over t >= 0."
    )
    hypotheses = HYP_AS_STATED + WIDE_BAND_NOTE + (
        "  Also drawn: frozen-memory orbits at an edge of their continuum (wide-band settings with slopes s in "
        "[1, 5], rho in [0.15, 0.3]) perturbed by delta in [0.01, 0.1] outward in u."
    )

    def cases(self):
        return st.one_of(_not_none(edge_escapes()), _not_none(stability_scenarios(plays_setting())))

    quantity = ("sup_t max(|u - u_p|, |w - w_p|) over the horizon (or its lower bound sup_t |u - u_p| when that is "
                "the more certain violation: w's error estimate is up to L_H times u's)")
    bound = "max(1, L_H) * max(|u(0) - u_p(0)|, |w(0) - w_p(0)|)"

    def evaluate(self, case, method="reference"):
        op, r, vp, runs = self._runs(case, method)
        if runs is None:
            return self._undecided("u_p's state is not T-periodic", residual=vp.residual, tol=vp.tol)
        rp, rq, t, up, wp, uq, wq = runs
        du = np.abs(uq - up)
        gap = np.maximum(du, np.abs(wq - wp))
        delta = float(gap[0])  # x(0) and x_p(0) are exact
        C = max(1.0, op.lipschitz)
        bound = C * delta
        i, j = int(np.argmax(gap)), int(np.argmax(du))
        err_x, err_u = rp.err + rq.err, rp.err_u + rq.err_u
        tiny = 1e-300
        # sup |u - u_p| is a lower bound of the state deviation with a smaller error (w's error is up to L
        # times u's): use it when it is the more certain violation
        use_u = (du[j] - bound) / max(err_u, tiny) > (gap[i] - bound) / max(err_x, tiny)
        k, lhs, err = (j, float(du[j]), err_u) if use_u else (i, float(gap[i]), err_x)
        # the instability amplifies numerical errors as it amplifies delta: the state scale for both readings
        scale = max(bound, certifiable_scale(op, case.K, [rp, rq], state=True))
        return Evaluation(lhs, bound, error_estimate=err, scale=scale, t_violation=float(t[k]),
                          details={"delta": delta, "deviation": float(gap[i]), "u_deviation": float(du[j]),
                                   "measured": "u" if use_u else "state",
                                   "gain": float(gap[i] / delta) if delta else None,
                                   "x_p": _jsonable_state(rp.x0), "x": _jsonable_state(rq.x0)})


class LyapunovStabilitySingleValued(LyapunovStability):
    variant = "repaired"
    hypotheses = HYP_SINGLE_VALUED
    statement = LyapunovStability.statement + "  When gamma_l = gamma_r (H without memory)."
    rationale = (
        "Without memory |u - u_p| is nonincreasing and |w - w_p| = |gamma(u) - gamma(u_p)| <= L |u - u_p|, "
        "so the state deviation never exceeds max(1, L) times the initial one."
    )

    def cases(self):
        return _not_none(stability_scenarios(generic_setting(single_valued_plays(), _any_signal)))


# --- two solutions: contraction, monotonicity, Poincare map -----------------------------------
def _two_state_cases(ops, signals=_any_signal, u_range=U0_RANGE):
    @st.composite
    def build(draw):
        op = draw(ops)
        r = draw(signals(op))
        if r is None:
            return None
        K = draw(gains_for(op))
        xa = draw(admissible_point(op, u_range))
        xb = draw(perturbed_state(op, xa, u_range))
        return _scenario(op, r, K, xa, finite_horizon(period_of(r)), second=xb)

    return _not_none(build())


class Contraction(_Periodic):
    id = "periodic-contraction"
    variant = "as-stated"
    paper_ref = PAPER_REF + ", proof ('|w(t)| = |u1(t) - u2(t)| is nonincreasing in t')"
    statement = "Two solutions u1, u2 with the same r (any initial states): |u1(t) - u2(t)| is nonincreasing."
    reading = (
        "Both initial states (u0, w0) arbitrary admissible.  Measured on both solvers' events and a 101-point grid "
        "over up to 3 periods (at most about 5 time units, or one period)."
    )
    quantity = "largest increase sup_{s<=t} (|u1 - u2|(t) - |u1 - u2|(s))"
    bound = "0"

    def cases(self):
        return _two_state_cases(play_operators())

    def evaluate(self, case, method="reference"):
        ra, rb, t, ua, wa, ub, wb = two_solution_runs(case, method)
        inc, tv = largest_increase(t, ua - ub)
        return Evaluation(inc, 0.0, error_estimate=2 * (ra.err_u + rb.err_u), t_violation=tv,
                          scale=certifiable_scale(ra.op, case.K, [ra, rb]),
                          details={"initial_gap": float(abs(ua[0] - ub[0])),
                                   "initial_output_gap": float(wa[0] - wb[0])})


class ContractionSingleValued(Contraction):
    variant = "repaired"
    hypotheses = HYP_SINGLE_VALUED
    statement = "If gamma_l = gamma_r (H without memory), |u1(t) - u2(t)| is nonincreasing for any two solutions."
    rationale = StabilitySingleValued.rationale

    def cases(self):
        return _two_state_cases(single_valued_plays())


class ContractionNumerical(Contraction):
    variant = "numerical-section"
    hypotheses = HYP_NUMERICAL
    statement = "For the numerical section's vector-memory operators, |u1(t) - u2(t)| is nonincreasing."
    rationale = "The proof's contraction step for the models of the numerical section."

    def cases(self):
        return _two_state_cases(S.numerical_section_operators(), _ns_signals, NS_U_RANGE)


class OrderedContraction(_Periodic):
    id = "periodic-ordered-contraction"
    variant = "repaired"
    hypotheses = HYP_AS_STATED + "  Initial states ordered: u1(0) >= u2(0) and w1(0) >= w2(0)."
    paper_ref = PAPER_REF + ", proof (contraction step), a version that holds with memory"
    statement = (
        "If u1(0) >= u2(0) and w1(0) >= w2(0), then u1 - u2 is nonincreasing (and >= 0) up to the first time "
        "u1 = u2."
    )
    rationale = (
        "The contraction step fails with memory ((w1 - w2)(u1 - u2) < 0 is possible).  What survives: the "
        "generalized play is order preserving (w = clamp(w_prev, gamma_r(u), gamma_l(u)) is monotone in w_prev and "
        "u), so while u1 >= u2 the order w1 >= w2 persists and (u1 - u2)' = -K (w1 - w2) <= 0.  After u1 = u2 the "
        "order of u may reverse while w1 > w2 persists, and |u1 - u2| can grow again."
    )
    reading = "Measured up to the first grid time where u1 - u2 <= 0, over up to 3 periods."
    quantity = "largest increase of u1 - u2 before its first zero"
    bound = "0"

    def cases(self):
        return _not_none(ordered_scenarios(play_operators(), _any_signal))

    def evaluate(self, case, method="reference"):
        ra, rb, t, ua, wa, ub, wb = two_solution_runs(case, method)
        d = ua - ub
        nonpos = np.flatnonzero(d <= 0)
        stop = int(nonpos[0]) + 1 if nonpos.size else d.size
        dd = d[:stop]
        run_min = np.minimum.accumulate(dd)
        growth = dd - run_min
        i = int(np.argmax(growth))
        return Evaluation(float(growth[i]), 0.0, error_estimate=2 * (ra.err_u + rb.err_u), t_violation=float(t[i]),
                          scale=certifiable_scale(ra.op, case.K, [ra, rb]),
                          details={"first_zero": float(t[stop - 1]) if nonpos.size else None})


class OrderedContractionNumerical(OrderedContraction):
    variant = "numerical-section"
    hypotheses = HYP_NUMERICAL + "  Initial states ordered: u1(0) >= u2(0) and s1(0) >= s2(0) element-wise."
    statement = OrderedContraction.statement.replace("w1(0) >= w2(0)", "s1(0) >= s2(0) element-wise")
    rationale = (
        "Each element of a parallel connection is order preserving and H = offset + slope u + sum_i weights_i w_i "
        "with weights >= 0, so the same argument applies."
    )

    def cases(self):
        return _not_none(ordered_scenarios(S.numerical_section_operators(), _ns_signals, NS_U_RANGE))


class MonotonicityStep(_Periodic):
    id = "monotonicity-step"
    variant = "as-stated"
    paper_ref = PAPER_REF + ", proof ('-(H(u1(t)) - H(u2(t))) w(t) <= 0 by the monotonicity of H')"
    statement = "Along two solutions with the same r: (H(u1)(t) - H(u2)(t)) (u1(t) - u2(t)) >= 0 for all t."
    reading = "Both initial states arbitrary admissible; events plus a 101-point grid over up to 3 periods."
    quantity = "-min_t (w1 - w2)(u1 - u2)"
    bound = "0"

    def cases(self):
        return _two_state_cases(play_operators())

    def evaluate(self, case, method="reference"):
        ra, rb, t, ua, wa, ub, wb = two_solution_runs(case, method)
        p = (wa - wb) * (ua - ub)
        i = int(np.argmin(p))
        err = ra.err + rb.err
        perr = err * (float(np.max(np.abs(wa - wb))) + float(np.max(np.abs(ua - ub)))) + err * err
        return Evaluation(float(-p[i]), 0.0, error_estimate=perr, t_violation=float(t[i]), 
                          scale=certifiable_scale(ra.op, case.K, [ra, rb], True),
                          details={"u_gap": float(ua[i] - ub[i]), "w_gap": float(wa[i] - wb[i])})


class MonotonicityStepSingleValued(MonotonicityStep):
    variant = "repaired"
    hypotheses = HYP_SINGLE_VALUED
    statement = "If gamma_l = gamma_r (H without memory): (H(u1)(t) - H(u2)(t))(u1(t) - u2(t)) >= 0."
    rationale = (
        "H 'monotone' in the proof means pointwise monotone in u(t), true for a function gamma of u(t); a "
        "hysteresis operator is monotone only in the order sense (u1 >= u2 on [0, t] and w1(0) >= w2(0) imply "
        "w1 >= w2), and with different memories the product can be negative."
    )

    def cases(self):
        return _two_state_cases(single_valued_plays())


class PoincareNonexpansive(_Periodic):
    id = "poincare-nonexpansive"
    variant = "as-stated"
    paper_ref = PAPER_REF + ", proof ('|P(u1(0)) - P(u2(0))| <= |u1(0) - u2(0)|')"
    statement = "The Poincare map P : u(0) -> u(T) satisfies |P(u1(0)) - P(u2(0))| <= |u1(0) - u2(0)|."
    reading = (
        "P(u(0)) = u(T) of the solution from (u(0), w(0)), any admissible memories.  With memory P is not a "
        "function of u(0) alone (u1(0) = u2(0) with different w0 gives different u(T)), which is what a violation "
        "with equal u(0) shows."
    )
    quantity = "|u1(T) - u2(T)| - |u1(0) - u2(0)|"
    bound = "0"

    def cases(self):
        return _two_state_cases(play_operators())

    def evaluate(self, case, method="reference"):
        op, r = case.build()
        T = period_of(r)
        ra = advance(op, r, case.K, _x(case.initial), T, method)
        rb = advance(op, r, case.K, _x(case.second), T, method)
        lhs = abs(ra.x_end[0] - rb.x_end[0]) - abs(ra.x0[0] - rb.x0[0])
        return Evaluation(float(lhs), 0.0, error_estimate=ra.err_u + rb.err_u,
                          scale=certifiable_scale(op, case.K, [ra, rb]),
                          details={"u0": [ra.x0[0], rb.x0[0]], "w0": [ra.x0[1], rb.x0[1]],
                                   "P": [ra.x_end[0], rb.x_end[0]]})


for _cls in (Stability, StabilitySingleValued, Contraction, ContractionSingleValued, ContractionNumerical,
             OrderedContraction, OrderedContractionNumerical, PoincareNonexpansive):
    if SCALE_NOTE not in _cls.reading:
        _cls.reading = _cls.reading + SCALE_NOTE
for _cls in (Uniqueness, UniquenessOutput, UniquenessSingleValued, AllSolutions, AsymptoticallyPeriodic,
             AsymptoticallyPeriodicNumerical, MonotonicityStep, MonotonicityStepSingleValued):
    if STATE_SCALE_NOTE not in _cls.reading:
        _cls.reading = _cls.reading + STATE_SCALE_NOTE
LyapunovStability.reading += STATE_SCALE_NOTE.replace("violation / scale", "excess / max(bound, scale)")

CLAIMS = [
    Existence(), ExistenceRepaired(), ExistenceNumerical(),
    Uniqueness(), UniquenessOutput(), UniquenessSingleValued(),
    AllSolutions(), AsymptoticallyPeriodic(), AsymptoticallyPeriodicNumerical(),
    Stability(), StabilitySingleValued(),
    LyapunovStability(), LyapunovStabilitySingleValued(),
    Contraction(), ContractionSingleValued(), ContractionNumerical(),
    OrderedContraction(), OrderedContractionNumerical(),
    MonotonicityStep(), MonotonicityStepSingleValued(),
    PoincareNonexpansive(),
]
