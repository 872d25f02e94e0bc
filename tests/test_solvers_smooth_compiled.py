"""The reference solver's smooth pieces compiled (``solvers.smooth_kernel``) against scipy's DOP853 and mpmath.

1. The kernel is scipy's ``solve_ivp(method="DOP853", dense_output=True)`` for one equation: on the same
   right-hand side its interpolant agrees to rounding and it takes about as many evaluations.
2. Whole solves: the compiled smooth pieces against the Python loop's independent check
   (``ReferenceSolver(..., compiled=False)``: scipy with the Python right-hand side), within the solvers'
   own error estimates, on tanh, logistic and mixed operators and every compiled signal kind.
3. An autonomous monotone case against mpmath's Taylor integrator at 30 digits.
4. A piece the integrator cannot cover raises a ParameterError naming t_end (never a silently wrong u).
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from kpverify.curves import LogisticCurve, PiecewiseLinear, TanhCurve
from kpverify.errors import ParameterError
from kpverify.operators import GeneralizedPlay, ParallelPlays
from kpverify.signals import Constant, PiecewiseLinearSignal, Sine, Step
from kpverify.solvers import solve
from kpverify.solvers.reference import ReferenceSolver, _CompiledSmoothPiece, _SmoothPiece

TANH = GeneralizedPlay(TanhCurve(0.0, 3.0, -0.4, 0.8), TanhCurve(0.0, 3.0, 0.6, 0.8))


def _pieces(sol):
    return [s[5] for s in sol._dense.__self__.segments if s[5] is not None]


# --- 1. the kernel is scipy's DOP853 ----------------------------------------------------------------------
@pytest.mark.parametrize("K, window", [(1.0, (0.0, 0.7)), (8.0, (0.2, 1.9)), (0.3, (0.0, 5.0))])
def test_the_kernel_is_scipys_dop853_on_the_same_right_hand_side(K, window):
    from scipy.integrate import solve_ivp

    from kpverify.solvers.euler import kernel_plan
    from kpverify.signals.program import signal_program

    r = Sine(1.0, 1.5, 2.0)
    t_a, t_b = window
    u_a, w0 = -0.2, float(TANH.right(-0.2))
    branch = TANH.branch(w0, u_a, 1)
    sp = _SmoothPiece(r, K, t_a, u_a, branch, t_b)
    cp = _CompiledSmoothPiece(r, K, t_a, u_a, branch, t_b, signal_program(r), kernel_plan(TANH), w0)
    ts = np.linspace(t_a, t_b, 301)
    scale = max(1.0, abs(u_a))
    np.testing.assert_allclose(cp.u_many(ts), sp.u_many(ts), rtol=0, atol=1e-11 * scale)
    assert abs(cp.nfev - sp.nfev) <= 0.1 * sp.nfev  # the same step control (rounding may add or save a step)
    # the scipy piece is solve_ivp itself: the same call, checked once here
    ref = solve_ivp(lambda t, y: [K * (float(r(float(t))) - float(branch(float(y[0]))))], (t_a, t_b), [u_a],
                    method="DOP853", rtol=_SmoothPiece.RTOL, atol=_SmoothPiece.RTOL * scale, dense_output=True)
    np.testing.assert_array_equal(ref.sol(ts)[0], sp.u_many(ts))
    # e and w on the compiled piece are the branch's and the signal's
    for t in ts[::50]:
        u = cp.u(t)
        assert cp.w_of_u(u) == pytest.approx(float(branch(u)), abs=1e-15)
        assert cp.g(t, u) == pytest.approx(float(r(t)) - float(branch(u)), abs=4e-15)


# --- 2. whole solves against the Python loop's check ----------------------------------------------------
@st.composite
def smooth_curve_pairs(draw):
    kind = draw(st.sampled_from([TanhCurve, LogisticCurve]))
    lo = draw(st.floats(-2.0, 1.0))
    hi = lo + draw(st.floats(0.3, 4.0))
    c = draw(st.floats(-1.5, 1.5))
    a = draw(st.floats(0.0, 1.5))
    width = draw(st.floats(0.2, 2.0))
    return GeneralizedPlay(kind(lo, hi, c - a, width), kind(lo, hi, c + a, width))


@st.composite
def smooth_operators(draw):
    play = draw(smooth_curve_pairs())
    if draw(st.booleans()):
        return play
    other = draw(st.sampled_from([
        GeneralizedPlay(PiecewiseLinear([-1.0, 1.0], [0.0, 1.0]), PiecewiseLinear([0.0, 2.0], [0.0, 1.0])),
        draw(smooth_curve_pairs()),
    ]))
    return ParallelPlays([play, other], [draw(st.floats(0.1, 1.0)), draw(st.floats(0.1, 1.0))],
                         draw(st.floats(0.0, 0.5)), draw(st.floats(-0.5, 0.5)))


signals = st.one_of(
    st.builds(Sine, st.floats(-1.0, 2.0), st.floats(0.1, 2.0), st.floats(0.5, 8.0)),
    st.builds(lambda v: PiecewiseLinearSignal([0.0, 0.6, 1.1, 1.9], v + v[:1], period=1.9),
              st.lists(st.floats(-1.0, 3.0), min_size=3, max_size=3)),
    st.builds(lambda a, t0: Step(a, t0=t0), st.floats(-1.0, 3.0), st.floats(0.1, 2.0)),
    st.builds(Constant, st.floats(-1.0, 3.0)),
    st.builds(lambda a, b: Sine(a, 1.0, 3.0) + PiecewiseLinearSignal([0.0, 1.0, 2.0], [0.0, b, 0.0], period=2.0),
              st.floats(-1.0, 1.0), st.floats(-1.0, 1.0)),
)


@settings(max_examples=40, deadline=None)
@given(smooth_operators(), signals, st.floats(0.1, 10.0), st.floats(-2.0, 2.0), st.floats(0.5, 4.0))
def test_compiled_smooth_pieces_agree_with_the_python_loops_check(op, r, K, u0, t_end):
    fast = ReferenceSolver(op, r, K).run(u0, None, t_end)
    slow = ReferenceSolver(op, r, K, compiled=False).run(u0, None, t_end)
    pieces = _pieces(fast)
    assert pieces and all(isinstance(p, _CompiledSmoothPiece) for p in pieces)
    assert not any(isinstance(p, _CompiledSmoothPiece) for p in _pieces(slow))
    # up to the first kink a smooth piece reaches after t = 0: there the crossing time comes from the interpolant
    # of a DOP853 step that straddles the kink, which neither integration's error estimate covers (the known
    # limitation pinned by test_a_kink_crossing_inside_a_straddling_step_is_not_within_the_estimates)
    t_cut = min([e.t for sol in (fast, slow) for e in sol.events if e.kind == "piece" and e.t > 0.0] + [t_end])
    ts = np.linspace(0.0, t_cut, 401)
    uf, wf = fast.at(ts)
    us, ws = slow.at(ts)
    scale = max(1.0, float(np.max(np.abs(us))))
    tol = 20.0 * (fast.error_estimate + slow.error_estimate) + 1e-12 * scale
    assert np.max(np.abs(uf - us)) <= tol
    assert np.max(np.abs(wf - ws)) <= (1.0 + op.lipschitz) * tol
    if t_cut == t_end:
        assert fast.final_state == pytest.approx(slow.final_state, abs=(1.0 + op.lipschitz) * tol)


@pytest.mark.xfail(strict=True, reason="known limitation: a smooth piece locates a kink crossing on the interpolant "
                   "of a DOP853 step that straddles the kink (the step's later stages see the other side of phi'), so "
                   "the crossing time is off by ~5e-9 and both integrations miss their error estimates there (2.1e-8 "
                   "apart against 2.4e-10); stopping each step at the kink, or refining the crossing by integrating "
                   "to it, would mend it")
def test_a_kink_crossing_inside_a_straddling_step_is_not_within_the_estimates():
    """Found by the property test above in a fresh environment: the logistic play crosses its kink at u = -0.75."""
    op = GeneralizedPlay(LogisticCurve(0.502984205084926, 2.5612457457529563, -0.25066060991450057, 2.0),
                         LogisticCurve(0.502984205084926, 2.5612457457529563, 1.958250116304161, 2.0))
    r = Sine(1 / 3, 1.0, 3.0) + PiecewiseLinearSignal([0.0, 1.0, 2.0], [0.0, 1 / 3, 0.0], period=2.0)
    fast = ReferenceSolver(op, r, 9.0).run(-0.75, None, 1.0)
    slow = ReferenceSolver(op, r, 9.0, compiled=False).run(-0.75, None, 1.0)
    ts = np.linspace(0.0, 1.0, 401)
    assert np.max(np.abs(fast.at(ts)[0] - slow.at(ts)[0])) <= 20.0 * (fast.error_estimate + slow.error_estimate)


def test_compiled_dense_output_is_the_per_point_evaluation_bitwise():
    r = PiecewiseLinearSignal([0.0, 0.7, 1.3, 2.0, 3.1], [0.5, 2.6, 0.3, 2.9, 1.2])
    sol = solve(TANH, r, K=7.0, u0=-0.3, t_end=3.1)
    segments = [s for s in sol._dense.__self__.segments if s[5] is not None]
    assert len(segments) >= 2 and all(isinstance(s[5], _CompiledSmoothPiece) for s in segments)
    times = np.linspace(0.0, 3.1, 777)
    u, w = sol.at(times)
    checked = 0
    for t_a, t_b, *_, p in segments:
        inside = (times > t_a) & (times < t_b)
        for t, uu, ww in zip(times[inside], u[inside], w[inside]):
            assert uu == p.u(t) and ww == p.w_of_u(uu)
            checked += 1
    assert checked > 500


# --- 3. against mpmath ------------------------------------------------------------------------------------
@pytest.mark.parametrize("curve", [TanhCurve(0.0, 3.0, 0.6, 0.8), LogisticCurve(-1.0, 2.0, 0.3, 0.5)])
@pytest.mark.parametrize("K", [0.5, 6.0])
def test_a_monotone_smooth_solve_matches_mpmath(curve, K):
    """r = R above the output: u rises along gamma_r, u' = K (R - gamma_r(u)), u -> gamma_r^{-1}(R)."""
    mpmath = pytest.importorskip("mpmath")
    op = GeneralizedPlay(type(curve)(curve.lower, curve.upper, curve.center - 1.0, curve.scale), curve)
    u0 = curve.center - 1.0
    R = float(curve(u0)) + 0.7 * (curve.upper - float(curve(u0)))
    T = 3.0
    sol = solve(op, Constant(R), K=K, u0=u0, t_end=T)
    assert any(isinstance(p, _CompiledSmoothPiece) for p in _pieces(sol))
    ts = np.linspace(0.0, T, 13)
    u, _ = sol.at(ts)
    with mpmath.workdps(30):
        lo, up, c, s = (mpmath.mpf(v) for v in (curve.lower, curve.upper, curve.center, curve.scale))
        if isinstance(curve, TanhCurve):
            gamma = lambda u: lo + (up - lo) * (1 + mpmath.tanh((u - c) / s)) / 2  # noqa: E731
        else:
            gamma = lambda u: lo + (up - lo) / (1 + mpmath.exp(-(u - c) / s))  # noqa: E731
        f = mpmath.odefun(lambda t, u: mpmath.mpf(K) * (mpmath.mpf(R) - gamma(u)), 0, mpmath.mpf(u0))
        exact = np.array([float(f(mpmath.mpf(float(t)))) for t in ts])
    assert np.max(np.abs(u - exact)) <= max(sol.error_estimate, 1e-12)


# --- 4. a piece it cannot cover ------------------------------------------------------------------------------
def test_a_piece_beyond_the_step_limit_raises_naming_t_end(monkeypatch):
    monkeypatch.setattr(_CompiledSmoothPiece, "MAX_STEPS", 2)
    with pytest.raises(ParameterError) as info:
        solve(TANH, Sine(1.0, 1.5, 2.0), K=5.0, u0=0.0, t_end=3.0)
    assert info.value.parameter == "t_end" and "DOP853" in str(info.value)


# --- 5. kinks of a smooth branch end its pieces ------------------------------------------------------------
def test_the_clamp_branch_names_its_kinks():
    """A tanh play's branch from w inside the band switches from w to gamma_r where gamma_r(v) = w."""
    w = 1.2
    branch = TANH.branch(w, -0.5, 1)
    (v_star,) = [x for x in branch.breakpoints if float(TANH.right(x)) == pytest.approx(w, abs=1e-12)]
    assert float(branch(v_star - 0.1)) == w and float(branch(v_star + 0.1)) > w
    mixed = ParallelPlays([TANH, GeneralizedPlay(PiecewiseLinear([-1.0, 1.0], [0.0, 1.0]),
                                                 PiecewiseLinear([0.0, 2.0], [0.0, 1.0]))], [0.5, 1.0])
    knots = mixed.branch(np.array([w, 0.5]), 0.0, 1).breakpoints
    assert {-1.0, 1.0, 2.0} <= set(np.round(knots, 12)) and v_star in knots


def test_no_smooth_piece_integrates_across_a_kink():
    """The regression Hypothesis found: DOP853 across the kink of a mixed operator's branch missed its error
    estimate 70-fold (the compiled and scipy integrations differed by 2.3e-8 against estimates of 3.4e-10)."""
    from kpverify.operators.serialization import operator_from_dict

    op = operator_from_dict({
        "kind": "parallel_plays", "linear_slope": 0.19755120365953144, "offset": 0.07457381823869025,
        "weights": [0.5535224067545889, 0.764907406697772], "elements": [
            {"kind": "generalized_play",
             "left": {"kind": "logistic", "lower": -0.4510649368446158, "upper": 1.5308380768983525,
                      "center": 0.48249465740436004, "width": 0.99999},
             "right": {"kind": "logistic", "lower": -0.4510649368446158, "upper": 1.5308380768983525,
                       "center": 1.48750534259564, "width": 0.99999}},
            {"kind": "generalized_play",
             "left": {"kind": "piecewise_linear", "x": [-1.0, 1.0], "y": [0.0, 1.0], "extrapolation": "constant"},
             "right": {"kind": "piecewise_linear", "x": [0.0, 2.0], "y": [0.0, 1.0], "extrapolation": "constant"}}]})
    r, K, T = Sine(1.0515406409408223, 0.8611204560155541, 3.6985271998029345), 4.652933296296045, 3.171875
    fast = ReferenceSolver(op, r, K).run(0.0, None, T)
    slow = ReferenceSolver(op, r, K, compiled=False).run(0.0, None, T)
    ts = np.linspace(0.0, T, 401)
    assert np.max(np.abs(fast.at(ts)[0] - slow.at(ts)[0])) < 1e-11
    for sol in (fast, slow):
        for t_a, t_b, u_a, *_, p in sol._dense.__self__.segments:
            if p is None:
                continue
            u_b = p.u(t_b)
            lo, hi = min(u_a, u_b), max(u_a, u_b)
            kinks = np.asarray(p.branch.breakpoints)
            assert not np.any((kinks > lo + 1e-12) & (kinks < hi - 1e-12)), (t_a, t_b)
