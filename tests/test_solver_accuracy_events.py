"""Accuracy of kpverify.solve against highprec on adversarial event configurations and a sensitive flow.

Grazes of a boundary curve at an extremum, e = r - H touching 0 tangentially, rests and holds at
e = 0, flats of the curves at the input's level, a turn just before a jump of r; on a flow that
amplifies perturbations ~1e8-fold only the 'sensitivity' error estimate stays honest (the default
'budget' one is a strict xfail).  The comparison itself: test_solver_accuracy.py.
"""

from __future__ import annotations

import functools
import math
import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent))
from highprec import solve_highprec  # noqa: E402
from test_solver_accuracy import assert_accurate, compare  # noqa: E402

from kpverify import GeneralizedPlay, MSMAModel, PiecewiseLinear, Play  # noqa: E402
from kpverify.signals import Constant, PiecewiseLinearSignal, Sine, Step, Sum  # noqa: E402
from kpverify.solvers import solve  # noqa: E402


# ---------------------------------------------------------------------------------------------
# adversarial event configurations
# ---------------------------------------------------------------------------------------------
OMEGA = 2.0 * math.pi
PLAY1 = GeneralizedPlay(PiecewiseLinear.linear(1.0, 1.0), PiecewiseLinear.linear(1.0, -1.0))  # play of half-width 1
# gamma_r flat at level 1 on [1, 2], gamma_l flat at level 1 on [0, 1]
FLAT = GeneralizedPlay(PiecewiseLinear([-1.0, 0.0, 1.0, 2.0], [0.0, 1.0, 1.0, 2.0]),
                       PiecewiseLinear([0.0, 1.0, 2.0, 3.0], [0.0, 1.0, 1.0, 2.0]))
# gamma_r with a knot at u = 1 (level 0): slope 1 below, 0.2 above
KNOT = GeneralizedPlay(PiecewiseLinear([-4.0, -1.0, 1.0], [-3.0, 0.0, 0.4], "linear"),
                       PiecewiseLinear([-2.0, 1.0, 3.0], [-3.0, 0.0, 0.4], "linear"))


def _adversarial():
    cases = {}
    # Double graze: inside the play (H = w = 0) u = (K A / omega) sin(omega t); with K A / omega = 1
    # u reaches gamma_r's level point u = 1 exactly at its maximum, where e = r - w = 0 turns, and
    # gamma_l's level point u = -1 exactly at its minimum: turn and piece events coincide.
    K = 10.0
    for d in (0.0, 1e-12, -1e-12, 1e-8):
        cases[f"double graze d={d:g}"] = (PLAY1, Sine(0.0, OMEGA / K * (1 + d), OMEGA, math.pi / 2), K, 0.0, 1.6, 0.0)
    # e grazes 0 tangentially: r = -A + A cos(omega t) <= 0 touches w = 0 at every period (eps = 0),
    # or crosses it for a few microseconds (eps > 0), or stays below by 1e-12 (eps < 0).
    for eps in (0.0, 1e-12, -1e-12):
        cases[f"tangent e=0 eps={eps:g}"] = (PLAY1, Sine(-0.5 + eps, 0.5, 3 * OMEGA, math.pi / 2), 5.0, 0.0, 1.0, 0.0)
    # r peaks exactly at the level of gamma_r's knot (the equilibrium touches the knot), large K
    cases["peak r at knot level K=50"] = (KNOT, Sine(-0.5, 0.5, OMEGA, -math.pi / 2), 50.0, 0.0, 1.5, None)
    # e = 0 held: at rest from t = 0 (PL input constant at the equilibrium), then moving, holding again
    hold = PiecewiseLinearSignal([0.0, 0.3, 0.8, 1.2, 1.5], [1.0, 1.0, 2.0, 2.0, 1.0])  # H(3) = Gamma_r(3) = 1
    cases["rest then ramp (MSMA)"] = (MSMAModel(), hold, 10.0, 3.0, 2.0, None)
    # e = 0 reached exactly mid-run (u inside the play, r ramps down to w and holds)
    down_hold = PiecewiseLinearSignal([0.0, 0.2, 0.4, 0.8, 1.0, 1.3], [0.5, 0.5, 0.0, 0.0, -0.5, 0.0])
    cases["hold at e=0 mid-run"] = (PLAY1, down_hold, 2.0, 0.0, 1.5, 0.0)
    # e -> 0 exponentially into a flat of gamma_r at the input's level, e falls below rounding
    cases["approach flat K=100"] = (FLAT, PiecewiseLinearSignal([0.0, 0.3], [0.0, 1.0]), 100.0, 0.0, 3.0, None)
    # constant input exactly at the level of the curves' flats, from several states
    for u0, w0 in ((1.5, None), (0.5, None), (2.5, 1.8), (0.0, 1.0)):
        cases[f"flat = constant u0={u0} w0={w0}"] = (FLAT, Constant(1.0), 10.0, u0, 1.5, w0)
    # a jump of r reverses the motion
    cases["step jump reverses"] = (FLAT, Step(-0.5, 0.4, 0.0, 1.5), 10.0, 0.5, 1.5, None)
    return cases


ADVERSARIAL = _adversarial()


@pytest.mark.parametrize("name", list(ADVERSARIAL))
def test_adversarial_events(name):
    op, r, K, u0, t_end, w0 = ADVERSARIAL[name]
    c = compare(name, op, r, K=K, u0=u0, t_end=t_end, w0=w0)
    assert_accurate(c)
    if name.startswith("double graze"):
        assert len(c.hp.turn_times()) == 3  # the extrema at t = 1/4, 3/4, 5/4
    if name == "tangent e=0 eps=1e-12":
        assert len(c.hp.turn_times()) >= 4  # it does cross: two turns around each of 2 maxima
    if name in ("flat = constant u0=1.5 w0=None", "flat = constant u0=0.0 w0=1.0"):  # e = 0 from t = 0
        assert [e.kind for e in c.sol.events] == ["rest"] and np.all(c.sol.u == 0.0 + u0)


def test_turn_just_before_a_jump():
    """Play(0.5), r = sin(2 pi t) + 2 [t >= 0.443], K = 5: u turns at t = 0.3934, 0.05 s before r jumps up.

    Regression: the turn search evaluated g at the window end with the post-jump r(t_win), whose sign
    masked the sign change (error 3e-2 against an estimate of 2e-12); fixed by the left limit.
    """
    c = compare("turn before jump", Play(0.5), Sum([Sine(0.0, 1.0, OMEGA), Step(2.0, 0.443, 0.0, 0.0)]),
                K=5.0, u0=0.0, t_end=1.0)
    assert abs(c.hp.turn_times()[0] - 0.39338583) < 1e-6  # highprec sees the turn
    assert_accurate(c)


# A sensitive flow: a steep play (curves 3u -+ 0.6) driven by a small fast sine.  u oscillates by
# K A / omega = 0.03 inside the play and grazes a boundary curve once per period; the map over one
# period then expands differences by a factor ~ K * 3 * period > 2 (like forward Euler with the
# period as its step), so perturbations grow ~1e8-fold in 2 s.  No double-precision solver can be
# accurate to its rounding level here; an error estimate must say so.
SENSITIVE = (GeneralizedPlay(PiecewiseLinear.linear(3.0, 0.6), PiecewiseLinear.linear(3.0, -0.6)),
             Sine(0.0, 0.1, 160.0), 50.0, 0.0, 2.0)
SENSITIVE_TIMES = np.linspace(0.0, 2.0, 21)


@functools.lru_cache(maxsize=None)
def _sensitive_hp(du0: float):
    op, r, K, u0, t_end = SENSITIVE
    return solve_highprec(op, r, K=K, u0=u0 + du0, t_end=t_end, times=SENSITIVE_TIMES)


def test_sensitive_flow_is_resolved_by_highprec():
    """The exact flow amplifies a 1e-20 change of u0 (and of w0 = gamma_r(u0)) to > 1e-13 at t = 2.

    highprec resolves it (the change stays < 1e-10, so its own ~1e-32 errors are amplified to < 1e-20).
    """
    a, b = _sensitive_hp(0.0), _sensitive_hp(1e-20)
    d = np.abs(a.u - b.u)
    assert d[0] == pytest.approx(1e-20, rel=1e-6)
    assert 1e-13 < d[-1] < 1e-10


def _sensitive_error(mode: str):
    op, r, K, u0, t_end = SENSITIVE
    sol = solve(op, r, K=K, u0=u0, t_end=t_end, error_estimate=mode)
    hp = _sensitive_hp(0.0)
    u, w = sol.at(SENSITIVE_TIMES)
    return max(np.max(np.abs(u - hp.u)), np.max(np.abs(w - hp.w))), sol.error_estimate


@pytest.mark.xfail(strict=True, reason="the default ('budget') error estimate ignores the amplification of local "
                   "(rounding) errors by the flow: on a sensitive scenario the true error is 2e-7 against an "
                   "estimate of 3e-10 (error_estimate='sensitivity' covers it)")
def test_budget_error_estimate_honest_on_a_sensitive_flow():
    err, est = _sensitive_error("budget")
    assert err <= est, (err, est)


def test_sensitivity_error_estimate_honest_on_a_sensitive_flow():
    err, est = _sensitive_error("sensitivity")
    assert 1e-9 < err <= est, (err, est)
    assert est < 1e-1  # still says something
