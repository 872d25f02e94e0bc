"""Event handling of the compiled reference solver (kpverify/solvers/event_loop.py; arXiv:2603.03891).

1. Property: the compiled loop against the Python loop (``ReferenceSolver(..., compiled=False)``) on
   random plays, saturated plays, MSMA-like sums and Prandtl-Ishlinskii operators (1-30 plays) with
   random inputs: the same turn/signal/rest events, the same trajectory within the error estimates.
2. Adversarial placements against the 40-digit solver (tests/highprec), both loops: input reversals
   exactly at knot crossings and turns, breakpoints of r at extrema, two plays switching at the same
   instant, turning points on knots (double grazes), tangential touches (exact and perturbed).
3. The per-case work cap (``kpverify.work.WorkMeter(cap=...)``) ends a runaway solve, and
   ``kpverify.claims.base.measure`` reports it as an undecided case.

Regressions for the event-handling bugs these tests found (minimal reproducers) are at the end.
"""

from __future__ import annotations

import math
import sys
import time
import warnings
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, Phase, assume, given, settings
from hypothesis import strategies as st

sys.path.insert(0, str(Path(__file__).resolve().parent))
from highprec import solve_highprec  # noqa: E402
from test_solver_accuracy import ATOL, N_TIMES, Comparison, assert_accurate, plays  # noqa: E402
from test_solver_accuracy import signals as accuracy_signals  # noqa: E402

from kpverify import GeneralizedPlay, MSMAModel, ParallelPlays, PiecewiseLinear, Play  # noqa: E402
from kpverify.curves import TanhCurve  # noqa: E402
from kpverify.operators import PrandtlIshlinskii, SaturatedPlay, Stop  # noqa: E402
from kpverify.signals import Constant, PiecewiseLinearSignal, SaturatingBurst, Sine, Step, Sum  # noqa: E402
from kpverify.solvers import solve  # noqa: E402
from kpverify.solvers.solve import amplification  # noqa: E402
from kpverify.solvers.reference import ReferenceSolver  # noqa: E402
from kpverify.solvers.solution import EventList  # noqa: E402
from kpverify.work import WorkCapExceeded, WorkMeter  # noqa: E402

EPS = np.finfo(float).eps
KEY_KINDS = ("turn", "signal", "rest")  # "piece" differs by design: the compiled loop skips idle knots
PERTURBATIONS = (0.0, 1e-12, -1e-12, 1e-9, -1e-9)
PLAY1 = GeneralizedPlay(PiecewiseLinear.linear(1.0, 1.0), PiecewiseLinear.linear(1.0, -1.0))
# w = 0 meets gamma_r at its knot u = 1 and gamma_l at its knot u = -1 (a slope change at the level point)
GRAZE_KNOT = GeneralizedPlay(PiecewiseLinear([-3.0, -1.0, 1.0], [-0.5, 0.0, 2.0], "linear"),
                             PiecewiseLinear([-1.0, 1.0, 3.0], [-2.0, 0.0, 0.5], "linear"))


# ---------------------------------------------------------------------------------------------
# running both loops, comparing them, comparing them with highprec
# ---------------------------------------------------------------------------------------------
def run_loops(op, r, K, u0, w0, t_end):
    """(compiled solution, Python-loop solution); fails if the compiled loop was not taken."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # the Python loop's exclusion bounds overflow to inf
        fast = ReferenceSolver(op, r, K).run(u0, w0, t_end)
        slow = ReferenceSolver(op, r, K, compiled=False).run(u0, w0, t_end)
    assert isinstance(fast.events, EventList), "the compiled loop was not used"
    assert not isinstance(slow.events, EventList)
    return fast, slow


def window_ends(r, t_end) -> set:
    """The breakpoints and extrema of r in (0, t_end): the ends of the solver's windows."""
    ends = list(r.breakpoints(0.0, t_end))
    ext = getattr(r, "monotonicity_breaks", None)
    if ext is not None:
        ends += list(ext(0.0, t_end))
    return {float(t) for t in ends if 0.0 < t < t_end}


def key_events(sol):
    return [e for e in sol.events if e.kind in KEY_KINDS]


def coincident(sol, ends) -> list[float]:
    """Knot crossings ('piece') that land exactly on a window end (``test_knot_crossing_on_a_breakpoint``)."""
    return [e.t for e in sol.events if e.kind == "piece" and e.t in ends]


def turn_time_slack(r, e, f, scale) -> float:
    """How far two valid turn times may lie apart: a turn is declared where d g < -tol (tol = 64 eps
    max(1, |r|, |w|) at the piece start, <= 64 eps ``scale``), and at a turn g' ~ r' (u' = K g ~ 0),
    so its time is fixed only to ~tol/|r'|."""
    slope = min(abs(float(r.derivative(e.t))), abs(float(r.derivative(f.t))))
    return 2.0 * 64 * EPS * scale / slope if slope > 0 else math.inf


def assert_loops_agree(fast, slow, r, t_end, n_grid=2001, events=None, amplification=1.0):
    """The compiled and the Python loop: same turn/signal/rest events at the same times (1e-9 relative,
    or a turn's own conditioning), u and w there, dense output and final state within the estimates.
    ``events``: compare the events too (None: yes)."""
    assert fast.success and slow.success
    assert math.isfinite(fast.error_estimate) and math.isfinite(slow.error_estimate)
    tol = max(fast.error_estimate, slow.error_estimate) * amplification + 1e-12
    ends = window_ends(r, t_end)
    if events is None:
        events = True
    ef, es = (key_events(fast), key_events(slow)) if events else ([], [])
    assert [e.kind for e in ef] == [e.kind for e in es], (
        f"event kinds differ:\ncompiled {[(e.kind, e.t) for e in ef]}\npython   {[(e.kind, e.t) for e in es]}")
    scale = max(1.0, *(float(np.max(np.abs(a))) for s in (fast, slow) for a in (s.w, r(s.t))))
    for e, f in zip(ef, es):
        dt = abs(e.t - f.t)
        slack = turn_time_slack(r, e, f, scale) if e.kind == "turn" else 0.0
        assert dt <= (1e-9 * max(1.0, abs(e.t)) + slack) * amplification, (
            f"{e.kind} at {e.t!r} (compiled) vs {f.t!r} (python)")
        assert abs(e.u - f.u) <= tol and abs(e.w - f.w) <= tol, (e, f, tol)
    grid = np.linspace(0.0, t_end, n_grid)
    uf, wf = fast.at(grid)
    us, ws = slow.at(grid)
    du, dw = float(np.max(np.abs(uf - us))), float(np.max(np.abs(wf - ws)))
    assert du <= tol and dw <= tol, f"dense output differs by u {du:.3g}, w {dw:.3g} > {tol:.3g}"
    ds = float(np.max(np.abs(np.atleast_1d(fast.final_state) - np.atleast_1d(slow.final_state))))
    assert ds <= tol, f"final state differs by {ds:.3g} > {tol:.3g}"


class EventComparison(Comparison):
    """``Comparison`` whose reference may also meet a highprec turn with a 'signal' event: at a breakpoint
    or extremum of r the loops restart the phase and choose the direction afresh, so a reversal placed
    exactly there is reported as 'signal' (the trajectory is still checked against highprec)."""

    def missed_turns(self, tol: float = 1e-6) -> list[float]:
        ref = np.array([e.t for e in self.sol.events if e.kind in ("turn", "rest", "signal")])
        return [t for t in self.hp.turn_times() if not (ref.size and np.min(np.abs(ref - t)) <= tol)]


def hp_compare(name, op, r, *, K, u0, t_end, w0=None):
    """Both loops against one highprec run (at ~51 uniform times plus both loops' points):
    ``(compiled Comparison, Python Comparison)`` for ``assert_accurate``."""
    t0 = time.process_time()
    fast, slow = run_loops(op, r, K, u0, w0, t_end)
    t1 = time.process_time()
    times = np.unique(np.concatenate([np.linspace(0.0, t_end, N_TIMES), fast.t, slow.t]))
    hp = solve_highprec(op, r, K=K, u0=u0, w0=w0, t_end=t_end, times=times)
    t2 = time.process_time()
    out = []
    for label, sol in (("compiled", fast), ("python", slow)):
        u, w = sol.at(times)
        state = np.atleast_1d(np.asarray(sol.final_state, dtype=float))
        out.append(EventComparison(f"{name} [{label}]", sol, hp, float(np.max(np.abs(u - hp.u))),
                              float(np.max(np.abs(w - hp.w))), float(np.max(np.abs(state - np.asarray(hp.final_W)))),
                              (t1 - t0) / 2, t2 - t1))
    return tuple(out)


def n_turns(sol) -> int:
    return sum(e.kind == "turn" for e in sol.events)


def assert_sensitively_accurate(c, op, r, *, K, u0, t_end, w0=None):
    """``assert_accurate`` with the 'sensitivity' error estimate (budget x the flow's measured amplification):
    a flow that grazes a knot at every turn amplifies perturbations ~10x per half period, which the default
    'budget' estimate does not claim to cover (test_solver_accuracy_events.py, the strict xfail there)."""
    assert c.sol.success, c.sol.message
    factor = amplification(op, r, K, u0, w0, t_end, c.sol)
    bound = max(ATOL, c.sol.error_estimate * factor)  # the flow may amplify past ATOL: then its estimate is the bar
    assert c.err <= bound and c.err_state <= bound, c.row()
    assert c.err <= c.sol.error_estimate * factor, f"sensitivity estimate not honest (x{factor:.3g}): " + c.row()
    assert not c.missed_turns(), f"turning points missed at {c.missed_turns()}: " + c.row()
    return factor


def assert_all_accurate(name, op, r, *, K, u0, t_end, w0=None, turns=None, sensitive=False):
    """Both loops accurate against highprec and agreeing with each other; ``turns``: the known count;
    ``sensitive``: the flow amplifies errors, so its estimate is the 'sensitivity' one."""
    cf, cs = hp_compare(name, op, r, K=K, u0=u0, t_end=t_end, w0=w0)
    factor = 1.0
    for c in (cf, cs):
        if sensitive:
            factor = max(factor, assert_sensitively_accurate(c, op, r, K=K, u0=u0, t_end=t_end, w0=w0))
        else:
            assert_accurate(c)
    assert_loops_agree(cf.sol, cs.sol, r, t_end, amplification=factor)
    if turns is not None:
        assert len(cf.hp.turn_times()) == turns, cf.row()
        assert n_turns(cf.sol) == turns and n_turns(cs.sol) == turns, (
            f"{n_turns(cf.sol)} compiled / {n_turns(cs.sol)} python turns, expected {turns}: {cf.row()}")
    return cf, cs


# ---------------------------------------------------------------------------------------------
# 1. property: compiled loop == Python loop
# ---------------------------------------------------------------------------------------------
def fl(lo, hi):
    """Floats without subnormals (a subnormal slope breaks the closed forms: ``test_subnormal_slope``)."""
    return st.floats(lo, hi, allow_nan=False, allow_infinity=False, allow_subnormal=False)


@st.composite
def saturated_plays(draw):
    lower = draw(fl(-2, 1))
    return SaturatedPlay(draw(fl(0.05, 1.5)), lower, lower + draw(fl(0.1, 2)), draw(fl(0.2, 3)))


@st.composite
def msma_like(draw):
    m = draw(st.integers(1, 4))
    return MSMAModel(draw(st.lists(fl(0.1, 1.5), min_size=m, max_size=m)),
                     draw(st.lists(fl(0.1, 1.0), min_size=m, max_size=m)),
                     draw(st.lists(fl(-1, 2), min_size=m, max_size=m)))


@st.composite
def prandtl_ishlinskii(draw):
    m = draw(st.integers(1, 30))
    widths = draw(st.lists(fl(0.02, 1.5), min_size=m, max_size=m))
    weights = draw(st.lists(fl(0, 1), min_size=m, max_size=m))
    saturations = None
    if draw(st.booleans()):
        lows = draw(st.lists(fl(-2, 0), min_size=m, max_size=m))
        saturations = [(lo, lo + 0.1 + h) for lo, h in zip(lows, draw(st.lists(fl(0, 2), min_size=m, max_size=m)))]
    return PrandtlIshlinskii(widths, weights, draw(st.one_of(st.just(0.0), fl(0, 1))), saturations)


@st.composite
def operators(draw):
    kind = draw(st.sampled_from(["play", "saturated", "msma", "pi", "sum"]))
    if kind == "play":
        return draw(plays())
    if kind == "saturated":
        return draw(saturated_plays())
    if kind == "msma":
        return draw(msma_like())
    if kind == "pi":
        return draw(prandtl_ishlinskii())
    m = draw(st.integers(2, 4))
    elements = [draw(st.one_of(plays(), saturated_plays())) for _ in range(m)]
    return ParallelPlays(elements, draw(st.lists(fl(0.1, 2), min_size=m, max_size=m)),
                         draw(st.one_of(st.just(0.0), fl(0, 1))), draw(fl(-1, 1)))


@st.composite
def signals(draw, t_end):
    """Sine, PL (periodic or held), Step (jump or ramp), or a Sum of 2-3 of them (or constants)."""
    if draw(st.integers(0, 3)) == 0:
        terms = [draw(accuracy_signals(t_end, ("constant", "step", "sine", "pl", "pl_periodic")))
                 for _ in range(draw(st.integers(2, 3)))]
        return Sum(terms)
    return draw(accuracy_signals(t_end, ("step", "sine", "pl", "pl_periodic")))


@st.composite
def scenarios(draw):
    t_end = draw(fl(0.5, 3.0))
    op = draw(operators())
    r = draw(signals(t_end))
    K = draw(fl(0.5, 100))
    u0 = draw(fl(-3, 3))
    w0 = None
    if draw(st.booleans()):
        m = op.size if isinstance(op, ParallelPlays) else None
        w0 = draw(fl(-2, 2)) if m is None else draw(st.lists(fl(-2, 2), min_size=m, max_size=m))
    return op, r, K, u0, t_end, w0


PROPERTY = settings(max_examples=60, derandomize=True, database=None, deadline=None,
                    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])


@PROPERTY
@given(scenarios())
def test_compiled_loop_matches_python_loop(scenario):
    op, r, K, u0, t_end, w0 = scenario
    fast, slow = run_loops(op, r, K, u0, w0, t_end)
    assert_loops_agree(fast, slow, r, t_end)
    # the compiled loop stops at a subset of the Python loop's knots, never at more
    assert len(fast.events) <= len(slow.events)


@pytest.mark.slow
@settings(PROPERTY, max_examples=1500, phases=[Phase.explicit, Phase.generate])  # no 5-minute shrink
@given(scenarios())
def test_compiled_loop_matches_python_loop_long(scenario):
    op, r, K, u0, t_end, w0 = scenario
    fast, slow = run_loops(op, r, K, u0, w0, t_end)
    assert_loops_agree(fast, slow, r, t_end)


def test_ill_conditioned_turn_time():
    """Two equal plays, r = 1e-8 sin t: the turn at t ~ 0.9658 has r' ~ 6e-9, so its time is fixed only
    to ~tol/r' ~ 2e-6 s (highprec 0.9657642, compiled +3.8e-6, Python +2.5e-6: beyond the 1e-6 s of
    ``Comparison.missed_turns``) while u agrees with highprec to 1e-16."""
    op = PrandtlIshlinskii([0.25, 0.25], [1.0, 1.0])
    r = Sine(0.0, 1e-8, 1.0)
    cf, cs = hp_compare("ill-conditioned turn", op, r, K=12.0, u0=1.0, t_end=1.0)
    assert_loops_agree(cf.sol, cs.sol, r, 1.0)
    (t_hp,) = cf.hp.turn_times()
    scale = max(1.0, float(np.max(np.abs(cf.sol.w))), float(np.max(np.abs(cs.sol.w))))  # |w| up to 1.5
    slack = 2 * 64 * EPS * scale / abs(float(r.derivative(t_hp)))
    for c in (cf, cs):
        assert c.err <= min(1e-15, c.sol.error_estimate) and c.err_state <= 1e-15, c.row()
        (t,) = [e.t for e in c.sol.events if e.kind == "turn"]
        assert abs(t - t_hp) <= slack, c.row()


# ---------------------------------------------------------------------------------------------
# 2. adversarial placements against highprec
# ---------------------------------------------------------------------------------------------
KNOT = GeneralizedPlay(PiecewiseLinear([-4.0, -1.0, 1.0], [-3.0, 0.0, 0.4], "linear"),
                       PiecewiseLinear([-2.0, 1.0, 3.0], [-3.0, 0.0, 0.4], "linear"))
RAMPS = {  # operator, rising ramp (0 to t_ramp, then held), K, u0, w0
    "play": (Play(0.5), PiecewiseLinearSignal([0.0, 1.0], [0.0, 1.5]), 20.0, 0.0, 0.0),
    "knot": (KNOT, PiecewiseLinearSignal([0.0, 1.0], [-1.0, 1.0]), 20.0, 0.0, None),
    "saturated": (SaturatedPlay(0.3, -0.5, 0.8, 1.5), PiecewiseLinearSignal([0.0, 1.0], [-0.6, 1.0]), 20.0, -1.0, None),
    "msma": (MSMAModel(), PiecewiseLinearSignal([0.0, 1.0], [0.0, 2.5]), 20.0, 0.0, None),
}


def _knot_crossings(op, r, K, u0, w0, t_end, limit=3):
    """Times of knot crossings ('piece' events of either loop) inside (0.05, 0.95) t_end, at most ``limit``
    (spread over the list), and the turn times of the solution."""
    fast, slow = run_loops(op, r, K, u0, w0, t_end)
    turns = [e.t for e in fast.events if e.kind == "turn"]
    ts = sorted({e.t for s in (fast, slow) for e in s.events
                 if e.kind == "piece" and 0.05 * t_end < e.t < 0.95 * t_end})
    assert ts, "the ramp crosses no knot"
    idx = np.unique(np.linspace(0, len(ts) - 1, min(limit, len(ts))).round().astype(int))
    return [ts[i] for i in idx], turns


@pytest.mark.parametrize("name", list(RAMPS))
def test_input_reversal_at_a_knot_crossing(name):
    """r rises as in a first solve and reverses exactly at one of its knot-crossing times t*."""
    op, ramp, K, u0, w0 = RAMPS[name]
    crossings, turns = _knot_crossings(op, ramp, K, u0, w0, 1.0)
    for t_star in crossings:
        r0, r_star = float(ramp(0.0)), float(ramp(t_star))
        r = PiecewiseLinearSignal([0.0, t_star, t_star + 0.4], [r0, r_star, r0])
        cf, cs = assert_all_accurate(f"{name} reversal at t*={t_star:.6g}", op, r, K=K, u0=u0, w0=w0,
                                     t_end=t_star + 0.5)
        # the turns of the first solve before t*, then one: u follows r up and turns once after t*
        assert len(cf.hp.turn_times()) == sum(t < t_star for t in turns) + 1, cf.row()


TRIANGLES = {  # operator, triangle up to t1 then down, K, u0, w0
    "play": (Play(0.5), [0.0, 0.5, 1.2], [0.0, 1.5, -0.5], 10.0, 0.0, 0.0),
    "msma": (MSMAModel(), [0.0, 0.5, 1.2], [0.0, 1.8, 0.2], 20.0, 0.0, None),
    "pi3": (PrandtlIshlinskii([0.1, 0.3, 0.6], [1.0, 0.5, 0.25], 0.2), [0.0, 0.5, 1.2], [0.0, 1.0, -1.0],
            10.0, 0.0, None),
}


@pytest.mark.parametrize("name", list(TRIANGLES))
@pytest.mark.parametrize("after", ["up", "down"])
def test_breakpoint_of_r_at_a_turn(name, after):
    """A first solve turns at t*; a knot of r placed exactly there: r rises again (e touches 0 and u goes on
    without turning) or falls faster (u turns at t*)."""
    op, tk, vk, K, u0, w0 = TRIANGLES[name]
    base = PiecewiseLinearSignal(tk, vk)
    fast, _ = run_loops(op, base, K, u0, w0, 1.2)
    t_star = next(e.t for e in fast.events if e.kind == "turn")
    assert tk[1] < t_star < tk[2]
    r_star = float(base(t_star))
    v_next = r_star + 0.5 if after == "up" else r_star - 1.0
    r = PiecewiseLinearSignal([0.0, tk[1], t_star, t_star + 0.3], [vk[0], vk[1], r_star, v_next])
    cf, _ = assert_all_accurate(f"{name} knot at turn, then {after}", op, r, K=K, u0=u0, w0=w0,
                                t_end=t_star + 0.4)
    if after == "down":
        assert len(cf.hp.turn_times()) == 1 and abs(cf.hp.turn_times()[0] - t_star) < 1e-6, cf.row()


def _sine_extremum(sine, t_end):
    t = sine.monotonicity_breaks(0.0, t_end)
    assert len(t), "no extremum"
    return float(t[0])


@pytest.mark.parametrize("shift", [0, 1, -1], ids=["exact", "+1ulp", "-1ulp"])
@pytest.mark.parametrize("rise", [0.0, 0.05], ids=["jump", "ramp"])
def test_breakpoint_of_r_at_an_extremum(shift, rise):
    """r = sine + step whose jump (or ramp start) is exactly at the sine's maximum (the same float the
    solver takes as a window end), or one ulp off: coinciding and nearly coinciding window ends."""
    sine = Sine(0.2, 1.0, 2 * math.pi, 0.3)
    t0 = _sine_extremum(sine, 1.0)
    for _ in range(abs(shift)):
        t0 = math.nextafter(t0, math.copysign(math.inf, shift))
    for op, K, u0 in ((Play(0.4), 10.0, 0.0), (MSMAModel(), 20.0, 0.5),
                      (SaturatedPlay(0.3, -0.5, 0.8, 1.5), 30.0, 0.0)):
        for jump in (0.5, -1.5):  # up: the reversal is delayed; down: the jump reverses u at once
            r = Sum([sine, Step(jump, t0, rise, 0.0)])
            assert_all_accurate(f"{type(op).__name__} step {jump:+g} at max", op, r, K=K, u0=u0, t_end=1.2)


@pytest.mark.parametrize("jump", [0.8, -0.8])
def test_jump_of_r_at_a_turn(jump):
    """A first solve with a sine turns at t*; a jump of r placed exactly at t*."""
    op, sine, K = Play(0.5), Sine(0.0, 1.0, 2 * math.pi), 5.0
    fast, _ = run_loops(op, sine, K, 0.0, None, 1.0)
    t_star = next(e.t for e in fast.events if e.kind == "turn")
    r = Sum([sine, Step(jump, t_star, 0.0, 0.0)])
    assert_all_accurate(f"jump {jump:+g} at a turn", op, r, K=K, u0=0.0, t_end=1.5)


SIMULTANEOUS = {
    # two (three) identical plays with different weights: they engage and release together
    "equal widths": (PrandtlIshlinskii([0.5, 0.5], [1.0, 2.0]), Sine(0.0, 1.5, 2 * math.pi), 10.0, 0.0, None),
    "three equal widths, slope": (PrandtlIshlinskii([0.3, 0.3, 0.3], [0.2, 1.0, 3.0], 0.5),
                                  PiecewiseLinearSignal([0.0, 0.3, 0.7, 1.0], [0.0, 1.5, -1.0, 0.0], period=1.0),
                                  20.0, 0.0, None),
    # widths 0.25 and 0.75 with states 0.25 and -0.25: both reach gamma_r at u = 0.5 at the same instant
    "different widths, same switch": (ParallelPlays([Play(0.25), Play(0.75)], [1.0, 2.0]),
                                      Sine(0.0, 2.0, 2 * math.pi), 10.0, 0.0, [0.25, -0.25]),
    # saturated plays whose gamma_r have the same knots u = 0.25 and 1.25
    "saturation knots coincide": (ParallelPlays([SaturatedPlay(0.25, 0.0, 1.0), SaturatedPlay(0.75, -0.5, 0.5)],
                                                [1.0, 0.5]),
                                  Sine(0.5, 1.5, 2 * math.pi, -math.pi / 2), 20.0, 0.0, None),
    # the MSMA model with two equal elements
    "msma twin elements": (MSMAModel([0.5, 0.5, 1.5], [0.5, 0.5, 0.25], [0.25, 0.25, 1.375]),
                           Sine(1.0, 1.0, 2 * math.pi), 30.0, 0.0, None),
}


@pytest.mark.parametrize("name", list(SIMULTANEOUS))
def test_two_plays_switch_at_the_same_instant(name):
    op, r, K, u0, w0 = SIMULTANEOUS[name]
    cf, cs = assert_all_accurate(name, op, r, K=K, u0=u0, w0=w0, t_end=2.0)
    if name == "different widths, same switch":
        # both elements start moving at the one instant u reaches 0.5
        ups = [e for e in cs.sol.events if e.kind == "piece" and abs(e.u - 0.5) < 1e-15]
        assert ups, "no knot crossing at u = 0.5"
        W = np.atleast_1d(ReferenceSolver(op, r, K).run(u0, w0, ups[0].t + 1e-3).final_state)
        assert W[0] > 0.25 and W[1] > -0.25


def _cos_points(omega, phase, lo, hi, offset=0.0):
    """Times in (lo, hi) where cos(omega t + phase) = 0 (offset = 0) or = 1 (offset = 1)."""
    first = (math.pi / 2 if offset == 0.0 else 0.0) - phase
    step = math.pi if offset == 0.0 else 2 * math.pi
    k = math.ceil((omega * lo - first) / step)
    out = []
    while (first + k * step) / omega < hi:
        if (first + k * step) / omega > lo:
            out.append((first + k * step) / omega)
        k += 1
    return out


def _inside(omega, phase, t_end, offset=0.0):
    """The points of ``_cos_points`` in (0, t_end); none may lie within 1e-3 s of 0 or t_end."""
    assume(not any(_cos_points(omega, phase, t - 1e-3, t + 1e-3, offset) for t in (0.0, t_end)))
    return _cos_points(omega, phase, 0.0, t_end, offset)


GRAZE = settings(max_examples=4, derandomize=True, database=None, deadline=None,
                 suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much])


@st.composite
def grazes(draw):
    K = draw(st.floats(1.0, 100.0))
    omega = draw(st.floats(2.0, 30.0))
    phase = draw(st.floats(-math.pi, math.pi))
    c = draw(st.one_of(st.just(1.0), st.floats(0.3, 1.0)))
    return K, omega, phase, c


def _check_graze(K, omega, phase, c, deltas):
    """Inside the play (w = 0) u = u0 + c (sin(omega t + phase) - sin(phase)) with r = (c omega / K) cos(...):
    u0 puts the maxima of u at u = 1 + delta, on gamma_r's level point (the knot of GRAZE_KNOT), exactly at
    the turning points; c = 1 also puts the minima on gamma_l's (u = -1)."""
    t_end = 5 * math.pi / omega  # 2.5 periods
    zeros = _inside(omega, phase, t_end)
    r = Sine(0.0, c * omega / K, omega, phase + math.pi / 2)
    for op in (PLAY1, GRAZE_KNOT):
        for delta in deltas:
            u0 = 1.0 - c * (1.0 - math.sin(phase)) + delta
            assert_all_accurate(f"graze K={K:.4g} omega={omega:.4g} phase={phase:.4g} c={c:.3g} delta={delta:g}",
                                op, r, K=K, u0=u0, w0=0.0, t_end=t_end, turns=len(zeros), sensitive=True)


@GRAZE
@given(grazes())
def test_turning_points_on_knots(graze):
    _check_graze(*graze, PERTURBATIONS)


@pytest.mark.slow
@settings(GRAZE, max_examples=40)
@given(grazes())
def test_turning_points_on_knots_long(graze):
    _check_graze(*graze, PERTURBATIONS)


@st.composite
def touches(draw):
    K = draw(st.floats(0.5, 100.0))
    omega = draw(st.floats(3.0, 40.0))
    phase = draw(st.floats(-math.pi, math.pi))
    return K, omega, phase


def _check_touch(K, omega, phase, eps):
    """Inside PLAY1 (w = 0, u0 = 0.5): e = r = A (cos(omega t + phase) - 1) + eps touches 0 at every maximum of
    the cosine (eps = 0), crosses it twice (eps > 0) or stays below (eps < 0); u stays inside the play."""
    t_end = min(1.5, 6 * math.pi / omega)
    tops = _inside(omega, phase, t_end, offset=1.0)
    A = 0.6 / (K * t_end)  # |u'| <= 2 K A: u stays in (-0.7, 0.5]
    r = Sine(-A + eps, A, omega, phase + math.pi / 2)
    cf, cs = assert_all_accurate(f"touch K={K:.4g} omega={omega:.4g} phase={phase:.4g} eps={eps:g}", PLAY1, r,
                                 K=K, u0=0.5, w0=0.0, t_end=t_end,
                                 turns=2 * len(tops) if eps > 0 else (0 if eps < 0 else None))
    if eps == 0.0:
        assert len(cf.hp.turn_times()) == 0, cf.row()


@settings(GRAZE, max_examples=3)
@given(touches())
def test_e_touches_zero_tangentially(touch):
    for eps in PERTURBATIONS:
        _check_touch(*touch, eps)


@pytest.mark.slow
@settings(GRAZE, max_examples=40)
@given(touches())
def test_e_touches_zero_tangentially_long(touch):
    for eps in PERTURBATIONS:
        _check_touch(*touch, eps)


@pytest.mark.parametrize("sum_of_two", [False, True], ids=["play", "sum"])
def test_knot_reached_with_zero_velocity(sum_of_two):
    """u climbs along gamma_r (slope 1) and turns at u_max; a second operator whose gamma_r bends to slope 0.2
    exactly at u_max (+- 1e-12, 1e-9) is reached by u with zero velocity (or just missed, or just passed)."""
    r = PiecewiseLinearSignal([0.0, 0.6, 1.5], [0.0, 1.2, -1.0])
    K, t_end = 10.0, 1.5

    def build(right):
        play = GeneralizedPlay(PiecewiseLinear.linear(1.0, 1.0), right)
        return ParallelPlays([play, Play(0.3)], [1.0, 0.5]) if sum_of_two else play

    base = build(PiecewiseLinear.linear(1.0, -1.0))
    fast, _ = run_loops(base, r, K, 0.0, None, t_end)
    u_max = next(e.u for e in fast.events if e.kind == "turn")
    for delta in PERTURBATIONS:
        xk = u_max + delta
        right = PiecewiseLinear([xk - 4.0, xk, xk + 4.0], [xk - 5.0, xk - 1.0, xk - 0.2], "linear")
        assert_all_accurate(f"knot at u_max{delta:+g}", build(right), r, K=K, u0=0.0, t_end=t_end, turns=1)


# ---------------------------------------------------------------------------------------------
# 3. the per-case work cap
# ---------------------------------------------------------------------------------------------
SMOOTH_PLAY = GeneralizedPlay(TanhCurve(-1.0, 1.0, -0.3, 0.5), TanhCurve(-1.0, 1.0, 0.3, 0.5))
CAP_CASES = {  # operator, signal: a horizon of 1e4 s (millions of events)
    "compiled msma": (MSMAModel(), Sine.paper_fig5(10.0)),
    "compiled pi": (PrandtlIshlinskii(np.linspace(0.1, 1.0, 10), np.ones(10)), Sine(0.0, 1.5, 20.0)),
    "python stop": (Stop(0.5), Sine(0.0, 1.0, 2 * math.pi)),
    "python tanh play": (SMOOTH_PLAY, Sine(0.0, 1.5, 2 * math.pi)),
    "python burst": (Play(0.5), SaturatingBurst.paper_fig4()),
}


@pytest.mark.parametrize("name", list(CAP_CASES))
def test_work_cap_ends_a_long_solve(name):
    op, r = CAP_CASES[name]
    compiled = name.startswith("compiled")
    from kpverify.operators.program import plays_program
    from kpverify.signals.program import signal_program

    assert (plays_program(op) is not None and signal_program(r) is not None) == compiled
    start = time.process_time()
    with pytest.raises(WorkCapExceeded) as info, WorkMeter(cap=100) as meter:
        solve(op, r, K=10.0, u0=0.0, t_end=1e4)
    cpu = time.process_time() - start
    assert "work cap" in str(info.value) and meter.units > 100
    if compiled:  # checked after every event: it stops within one event of the cap
        assert meter.units < 200, meter.units
    # the Python loop checks after every event too, but one smooth piece (DOP853 over a window) or one
    # turn search of the burst costs up to ~1.2e5 units: the overshoot is one event, the time stays short
    assert cpu < 2.0, cpu
    # without a cap the first 0.05 s of the same problem solve normally
    with WorkMeter() as meter:
        sol = solve(op, r, K=10.0, u0=0.0, t_end=0.05)
    assert sol.success and meter.units > 0


def test_measure_reports_the_work_cap_as_undecided():
    from kpverify.claims import CLAIMS
    from kpverify.claims.base import measure
    from kpverify.scenario import InitialState, Scenario

    claim = CLAIMS["existence-uniqueness.as-stated"]
    case = Scenario(operator=Play(0.5).to_dict(), signal=Sine(0.0, 1.0, 2 * math.pi).to_dict(), K=10.0,
                    initial=InitialState(0.0, 0.0), t_end=2.0)
    with WorkMeter(cap=100):
        ev = measure(claim, case)
    assert not ev.decided and ev.reason == "per-case work cap reached", ev
    assert "work cap" in ev.details["detail"]
    with WorkMeter() as meter:
        ev = measure(claim, case)
    assert ev.decided and meter.units > 100  # the cap, not the case, made it undecided


# ---------------------------------------------------------------------------------------------
# event-handling regressions (minimal reproducers of the bugs these tests found)
# ---------------------------------------------------------------------------------------------
@pytest.mark.parametrize("compiled", [True, False], ids=["compiled", "python"])
def test_subnormal_slope(compiled):
    """Regression: phi1 = -expm1(-lam D)/lam underflowed for a subnormal lam = K s (now the series below 1e-8)."""
    op, r = PrandtlIshlinskii([1.0], [5e-324]), Constant(1.0)
    sol = ReferenceSolver(op, r, 2.0, compiled=compiled).run(0.0, None, 1.0)
    t = np.linspace(0.0, 1.0, 11)
    hp = solve_highprec(op, r, K=2.0, u0=0.0, t_end=1.0, times=t)
    assert np.max(np.abs(sol.at(t)[0] - hp.u)) <= 1e-9


FAST_SINES = {"compiled": (True, Sine(0.0, 2.0, 30.0)), "python": (False, Sine(0.0, 1.0, 50.0))}


@pytest.mark.parametrize("name", list(FAST_SINES))
def test_fast_sine_turns_are_accurate(name):
    """Fast sines (|r'| = 50-60 at the turns): accurate, every turn found by both loops."""
    _, r = FAST_SINES[name]
    cf, cs = hp_compare(f"fast sine {name}", Play(5.0), r, K=5.0, u0=0.0, w0=0.0, t_end=1.0)
    assert_accurate(cf)
    assert_accurate(cs)
    assert len(cf.hp.turn_times()) == int(r.omega // math.pi) == n_turns(cf.sol) == n_turns(cs.sol)


@pytest.mark.parametrize("name", list(FAST_SINES))
def test_no_spurious_rest_after_a_fast_turn(name):
    """Play(5), w = 0 inside it, r = A sin(omega t): e = r crosses 0 transversally (|r'| = A omega = 50-60)
    and u never rests (highprec: no rest).  Regression: Brent's turn, up to xtol = 4 eps max(1, t) off, was
    reported where g had not changed sign by more than tol = 64 eps; the next phase kept the old direction,
    turned again at once and recorded a 'rest' of h_min (58 of 144 fast-sine cases compiled, 11 Python)."""
    compiled, r = FAST_SINES[name]
    sol = ReferenceSolver(Play(5.0), r, 5.0, compiled=compiled).run(0.0, 0.0, 1.0)
    assert [e.t for e in sol.events if e.kind == "rest"] == []


@pytest.mark.parametrize("case", ["rest after the jump", "jump reverses", "reversal at a knot"])
def test_knot_crossing_on_a_breakpoint(case):
    """u = t crosses the idle knot u = 1 of the MSMA element exactly when the step drops at t = 1, and the KNOT
    reversal at a knot crossing.  Regression: a knot crossed exactly at a breakpoint of r was reported as 'piece'
    only, without that window's 'signal' event and phase restart; both loops now report both."""
    if case == "reversal at a knot":
        op, ramp, K, u0, w0 = RAMPS["knot"]
        t_star = 0.9008474699208538  # a knot crossing of the ramp's solution (``_knot_crossings``)
        r, t_end = PiecewiseLinearSignal([0.0, t_star, t_star + 0.4], [-1.0, float(ramp(t_star)), -1.0]), t_star + 0.5
    else:
        op, K, u0, w0, t_end = MSMAModel([1.0], [1.0], [1.0]), 1.0, 0.0, None, 2.0
        r = Step(0.0 if case == "rest after the jump" else -1.0, 1.0, 0.0, 1.0)
    fast, slow = run_loops(op, r, K, u0, w0, t_end)
    assert coincident(slow, window_ends(r, t_end))  # the placement is exact
    assert_loops_agree(fast, slow, r, t_end, events=True)


SLOW_TURN_PLAY = GeneralizedPlay(PiecewiseLinear([-3.875, -1.125, 1.5], [-0.75, -0.75, -0.75], "linear"),
                                 PiecewiseLinear([-2.125, 0.625, 3.25], [-0.75, -0.75, -0.75], "linear"))
SLOW_TURN = (  # found by the long property sweep (seed 1): two equal saturated plays and two flat plays
    ParallelPlays([SaturatedPlay(1.1, 0.8650633666889845, 1.9375920489354344, 0.3288773087935464)] * 2
                  + [SLOW_TURN_PLAY] * 2, [0.99999, 0.485198084219464, 1.395337093475617, 1.9],
                  0.41985494949648416, 0.11178663906838282),
    Sum([Sine(0.5469791247207687, 1.1, 1.1, 2.2343018260591228),
         PiecewiseLinearSignal([0.0, 0.8863351175022401, 1.312864800804631, 2.2198775963431316, 2.274633492917484],
                               [0.0, 0.8863351175022401, 0.0, 0.42652968330239094, 0.0])]),
    0.9070127955385008, 0.0, 2.1030572923429878)


def test_no_spurious_rest_after_a_slow_turn():
    """Regression: after the turn at t = 1.874280146 (|r'| = 0.019, g = -6e-17) the compiled loop turned again
    within h_min and recorded a 'rest' of 2.1e-10 s (the Python loop did not; both agreed with highprec)."""
    op, r, K, u0, t_end = SLOW_TURN
    fast, slow = run_loops(op, r, K, u0, None, t_end)
    assert [e.t for e in slow.events if e.kind == "rest"] == []
    assert [e.t for e in fast.events if e.kind == "rest"] == []


# ---------------------------------------------------------------------------------------------
# 4. the compiled loop's own bookkeeping (issue #14, speed): e from the kernel, memoised initial
#    states, reference-count-free array views, each bracket end evaluated once
# ---------------------------------------------------------------------------------------------
E_SIGNALS = {
    "sine": Sine.paper_fig5(1.0),
    "sum": Sum([Sine(0.3, 0.8, 7.0, 0.4), Constant(0.2), Step(0.5, 0.7, 0.3, -0.2)]),
    "periodic pl": PiecewiseLinearSignal([0.0, 0.3, 0.7, 1.0], [0.0, 1.4, -0.6, 0.0], period=1.0),
    "held pl": PiecewiseLinearSignal([0.0, 0.4, 1.1], [0.2, 1.5, -0.9]),
    "jump": Step(1.2, 0.5, 0.0, -0.3),
    "ramp": Step(1.2, 0.5, 0.2, -0.3),
}


@pytest.mark.parametrize("name", list(E_SIGNALS))
def test_compiled_e_is_r_minus_w(name):
    """The kernel's e at the solver's points is bit for bit r(t) - w with r vectorised (Solution.e)."""
    r = E_SIGNALS[name]
    sol = solve(MSMAModel(), r, K=10.0, u0=0.0, t_end=2.5)
    assert isinstance(sol.events, EventList), "the compiled loop was not used"
    np.testing.assert_array_equal(sol.e, r(sol.t) - sol.w)
    assert sol.t[0] == 0.0 and sol.t[-1] == 2.5 and sol.t.shape == sol.u.shape == sol.w.shape == sol.e.shape


def _same_solution(a, b):
    for name in ("t", "u", "w", "e"):
        np.testing.assert_array_equal(getattr(a, name), getattr(b, name), err_msg=name)
    np.testing.assert_array_equal(a.events.table, b.events.table)
    np.testing.assert_array_equal(np.atleast_1d(a.final_state), np.atleast_1d(b.final_state))
    assert a.error_estimate == b.error_estimate and a.nfev == b.nfev
    grid = np.linspace(0.0, a.t_end, 257)
    for x, y in zip(a.at(grid), b.at(grid)):
        np.testing.assert_array_equal(x, y)


@pytest.mark.parametrize("op", [MSMAModel(), Play(0.4)], ids=["msma", "play"])
def test_repeated_compiled_solves_share_nothing(op):
    """The memoised initial state and the kernel's scratch arrays leak nothing between solves: a solve after
    its predecessor's arrays were overwritten equals one on fresh objects and one with the state given."""
    from kpverify.operators.serialization import operator_from_dict

    r, kw = Sine(0.4, 1.3, 9.0, 0.3), dict(K=50.0, u0=0.2, t_end=1.5)
    first = solve(op, r, **kw)
    for arr in (first.t, first.u, first.w, first.e, first.events.table):
        arr[:] = -7.0
    if isinstance(first.final_state, np.ndarray):
        first.final_state[:] = 99.0
    again = solve(op, r, **kw)
    fresh = solve(operator_from_dict(op.to_dict()), Sine(0.4, 1.3, 9.0, 0.3), **kw)
    given_state = solve(op, r, w0=op.initial_state(0.2, None), **kw)
    _same_solution(again, fresh)
    _same_solution(again, given_state)
    other = solve(op, r, K=50.0, u0=-0.2, t_end=1.5)  # another u0: another memo entry
    assert other.u[0] == -0.2 and not np.array_equal(other.u[:3], again.u[:3])


def test_fig5_evaluations_per_event():
    """Bracket ends and Brent's roots are evaluated once (u and g passed on): the paper's Fig. 5 sweep for the
    MSMA-like model takes at most 7.5 closed-form evaluations an event (9.0 when ends were re-evaluated)."""
    op, nfev, events = MSMAModel(), 0, 0
    for hz in (0.01, 0.1, 1.0, 10.0):
        for K in (10.0, 50.0):
            sol = solve(op, Sine.paper_fig5(hz), K=K, u0=0.0, t_end=5.0 / hz)
            nfev, events = nfev + sol.nfev, events + len(sol.events)
    assert events > 300 and nfev / events <= 7.5, (nfev, events)
