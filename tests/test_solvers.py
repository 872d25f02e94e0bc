"""Unit tests of kpverify.solvers: the Solution API, dense output, events, bad input, semigroup."""

from __future__ import annotations

import math

import numpy as np
import pytest

from kpverify import (
    GeneralizedPlay,
    MSMAModel,
    ParameterError,
    ParameterTypeError,
    PiecewiseLinear,
    Play,
    PrandtlIshlinskii,
)
from kpverify.signals import Constant, PiecewiseLinearSignal, Sine, Step
from kpverify.solvers import METHODS, Event, Solution, solve

OMEGA = 2 * math.pi


def play_on_sine(**kw):
    return solve(Play(0.5), Sine(0.0, 1.0, OMEGA), K=10.0, u0=0.0, t_end=2.0, **kw)


def raises_naming(exc_type, name, fn, *args, **kw):
    with pytest.raises(exc_type) as excinfo:
        fn(*args, **kw)
    assert excinfo.value.parameter == name, excinfo.value
    assert str(excinfo.value).startswith(f"{name}:")
    return excinfo.value


# ---------------------------------------------------------------------------------------------
# Solution fields
# ---------------------------------------------------------------------------------------------
#: options that make each method cheap in these tests
CHEAP = {"reference": {}, "euler": {"dt": 1e-3}, "euler-halving": {"dt": 1e-3}}


def test_methods_table():
    assert set(METHODS) == set(CHEAP)
    for name, cls in METHODS.items():
        assert cls.name == name and isinstance(cls.options, dict)


@pytest.mark.parametrize("method", METHODS)
def test_solution_fields(method):
    r = Sine(0.0, 1.0, OMEGA)
    sol = solve(Play(0.5), r, K=10.0, u0=0.0, t_end=2.0, method=method, **CHEAP[method])
    assert isinstance(sol, Solution)
    assert sol.method == method and sol.K == 10.0
    assert sol.success and sol.status == 0 and isinstance(sol.message, str) and sol.message
    n = sol.t.size
    assert n >= 2 and sol.u.shape == sol.w.shape == sol.e.shape == (n,)
    assert sol.t[0] == 0.0 and sol.t_end == sol.t[-1] == 2.0
    assert np.all(np.diff(sol.t) >= 0)
    np.testing.assert_array_equal(sol.e, r(sol.t) - sol.w)
    assert sol.u[0] == 0.0 and sol.w[0] == -0.5  # default state: gamma_r(u0) = u0 - a
    assert sol.nfev > 0
    assert isinstance(sol.final_state, float)
    assert f"method={method!r}" in repr(sol)
    if method == "reference":
        assert 0 < sol.error_estimate < 1e-8
        assert sol.events and all(isinstance(e, Event) for e in sol.events)
    elif method == "euler":
        assert math.isnan(sol.error_estimate) and sol.events == []
        np.testing.assert_allclose(np.diff(sol.t), 1e-3, rtol=1e-9)
    else:  # the h/2 run of the step-halving pair, h = dt
        assert 0 < sol.error_estimate_u <= sol.error_estimate < 1e-1 and sol.events == []
        np.testing.assert_allclose(np.diff(sol.t), 5e-4, rtol=1e-9)


def test_vector_state_solution():
    op = PrandtlIshlinskii([0.2, 0.5], [1.0, 0.5], 0.3)
    sol = solve(op, Sine(0.0, 1.0, OMEGA), K=5.0, u0=0.0, w0=[0.1, -0.2], t_end=1.0)
    st = np.asarray(sol.final_state)
    assert st.shape == (2,)
    # the output is the operator's output at the final state
    assert sol.w[-1] == pytest.approx(op.output(st, sol.u[-1]), abs=1e-12)
    assert sol.w[0] == pytest.approx(0.3 * 0.0 + 1.0 * 0.1 + 0.5 * -0.2, abs=1e-15)


def test_initial_state_projected_as_rv_says():
    # w0 outside [gamma_r(u0), gamma_l(u0)] = [-0.5, 0.5] is projected onto it (definition (rv) at t = 0)
    sol = solve(Play(0.5), Constant(0.0), K=1.0, u0=0.0, w0=5.0, t_end=0.1)
    assert sol.w[0] == 0.5
    raises_naming(ParameterError, "w0", solve, Play(0.5, strict=True), Constant(0.0), K=1.0, u0=0.0, w0=5.0, t_end=0.1)
    raises_naming(ParameterTypeError, "state0", solve, PrandtlIshlinskii([0.2, 0.5], [1.0, 0.5]), Constant(0.0),
                  K=1.0, u0=0.0, w0=[0.0, 0.0, 0.0], t_end=0.1)


# ---------------------------------------------------------------------------------------------
# dense output
# ---------------------------------------------------------------------------------------------
def test_at_matches_own_points_and_closed_form():
    """Play(a) from u = w = 0 under r = R: u = K R t up to u = a, then R + a - R exp(-K (t - t1))."""
    a, R, K = 0.5, 2.0, 3.0
    sol = solve(Play(a), Constant(R), K=K, u0=0.0, w0=0.0, t_end=1.0)
    u, w = sol.at(sol.t)
    np.testing.assert_allclose(u, sol.u, atol=1e-14, rtol=0)
    np.testing.assert_allclose(w, sol.w, atol=1e-14, rtol=0)
    t = np.linspace(0.0, 1.0, 201)
    t1 = a / (K * R)
    exact = np.where(t <= t1, K * R * t, R + a - R * np.exp(-K * (t - t1)))
    u, w = sol.at(t)
    np.testing.assert_allclose(u, exact, atol=1e-13, rtol=0)
    np.testing.assert_allclose(w, np.maximum(0.0, exact - a), atol=1e-13, rtol=0)
    assert sol.error_estimate >= np.max(np.abs(u - exact))
    np.testing.assert_allclose(sol.error_at(Constant(R), t), R - w, atol=0, rtol=0)


def test_at_scalar_and_empty():
    sol = play_on_sine()
    u, w = sol.at(0.5)
    assert u.shape == w.shape == (1,)
    u, w = sol.at([])
    assert u.size == w.size == 0
    u, w = sol.at([0.0, 2.0])  # the ends of the horizon are inside
    assert u[0] == 0.0 and u[1] == pytest.approx(sol.u[-1], abs=1e-14)


@pytest.mark.parametrize("times", [[2.1], [-0.1], [0.5, 3.0], [0.1, math.nan], [math.inf]])
@pytest.mark.parametrize("method", METHODS)
def test_at_outside_horizon_names_times(times, method):
    sol = play_on_sine(method=method, **CHEAP[method])
    raises_naming(ParameterError, "times", sol.at, times)


def test_euler_dense_output_interpolates():
    sol = play_on_sine(method="euler", dt=1e-3)
    u, w = sol.at(sol.t)
    np.testing.assert_array_equal(u, sol.u)
    mid = 0.5 * (sol.t[10] + sol.t[11])
    um, _ = sol.at(mid)
    assert um[0] == pytest.approx(0.5 * (sol.u[10] + sol.u[11]), abs=1e-15)


# ---------------------------------------------------------------------------------------------
# events
# ---------------------------------------------------------------------------------------------
def test_events_of_a_play_on_a_sine():
    r = Sine(0.0, 1.0, OMEGA)
    sol = play_on_sine()
    kinds = {e.kind for e in sol.events}
    assert {"turn", "piece"} <= kinds
    assert kinds <= {"turn", "piece", "signal", "rest"}
    ts = [e.t for e in sol.events]
    assert ts == sorted(ts) and 0 <= ts[0] and ts[-1] <= 2.0
    for e in sol.events:
        u, w = sol.at(e.t)
        assert u[0] == pytest.approx(e.u, abs=1e-12) and w[0] == pytest.approx(e.w, abs=1e-12)
        assert e.u - 0.5 - 1e-12 <= e.w <= e.u + 0.5 + 1e-12  # w in [gamma_r(u), gamma_l(u)]
    turns = [e for e in sol.events if e.kind == "turn"]
    assert len(turns) >= 3  # a 1 Hz sine over 2 s: u reverses near every extremum of r
    for e in turns:
        assert abs(r(e.t) - e.w) < 1e-12  # u' = K (r - w) vanishes
        d = 1e-4
        ub, _ = sol.at([e.t - d, e.t + d])
        assert (ub[0] - e.u) * (ub[1] - e.u) > 0  # a local extremum of u
    for e in sol.events:
        if e.kind == "piece":  # w reaches/leaves a boundary curve (w = u -+ a), or u crosses a curve knot
            on_curve = min(abs(e.w - (e.u - 0.5)), abs(e.w - (e.u + 0.5))) < 1e-12
            assert on_curve or e.u in (0.0, 1.0)  # Play's curves are PiecewiseLinear.linear: knots x = 0, 1
    assert any(e.kind == "piece" and abs(e.w - (e.u - 0.5)) < 1e-12 and e.u not in (0.0, 1.0) for e in sol.events)


def test_rest_event_for_e_zero_and_constant_r():
    sol = solve(Play(1.0), Constant(0.3), K=10.0, u0=0.0, w0=0.3, t_end=1.0)
    assert [e.kind for e in sol.events] == ["rest"]
    assert sol.events[0].t == 0.0
    assert np.all(sol.u == 0.0) and np.all(sol.w == 0.3) and np.all(sol.e == 0.0)
    u, w = sol.at(np.linspace(0, 1, 11))
    assert np.all(u == 0.0) and np.all(w == 0.3)


def test_rest_until_the_step_of_fig3():
    """Paper Case 1: r = 0 until the step at 0.1 s, H(0) = 0, so u rests on [0, 0.1]."""
    sol = solve(MSMAModel(), Step.paper_fig3(), K=10.0, u0=0.0, t_end=0.5)
    assert sol.events[0].kind == "rest" and sol.events[0].t == 0.0
    assert all(e.t >= 0.1 for e in sol.events[1:])
    u, _ = sol.at(np.linspace(0.0, 0.1, 11))
    assert np.all(u == 0.0)
    assert sol.u[-1] > 0


def test_step_jump_gives_a_signal_event_and_no_spurious_turn():
    """Regression: r was evaluated at the window end with its post-jump value, which reported a 'turn'
    1e-16 s before the jump and a 'rest' instead of the 'signal' event (fixed: left limit at t_win)."""
    r = Step(-1.0, 0.2, 0.0, 1.0)  # r = 1 before 0.2, -1 after
    sol = solve(Play(0.5), r, K=10.0, u0=0.0, t_end=1.0)
    assert not [e for e in sol.events if e.kind in ("turn", "rest") and e.t < 0.2]
    assert any(e.kind == "signal" and e.t == 0.2 for e in sol.events)


def test_solve_survives_a_state_on_a_curve_level():
    """Regression: play_branch built a branch whose values fell by one ulp at a level-set knot
    (1.8250000000000002 > 1.825) and PiecewiseLinear rejected it (ParameterError 'y')."""
    left = PiecewiseLinear([-2.237, -1.45, -0.057999999999999996], [0.051000000000000045, 1.0230000000000001, 2.293])
    right = PiecewiseLinear([-1.275, -0.48799999999999993, 0.904], [-0.417, 0.555, 1.825])
    sol = solve(GeneralizedPlay(left, right), Constant(0.0), K=1.0, u0=2.0, w0=1.825, t_end=1.0)
    assert sol.success and sol.u[-1] < 2.0


# ---------------------------------------------------------------------------------------------
# bad input
# ---------------------------------------------------------------------------------------------
GOOD = dict(K=1.0, u0=0.0, t_end=1.0)


@pytest.mark.parametrize("field,value,exc", [
    ("K", 0.0, ParameterError), ("K", -1.0, ParameterError), ("K", math.nan, ParameterError),
    ("K", math.inf, ParameterError), ("K", True, ParameterTypeError), ("K", "1", ParameterTypeError),
    ("t_end", 0.0, ParameterError), ("t_end", -1.0, ParameterError), ("t_end", math.nan, ParameterError),
    ("u0", math.nan, ParameterError), ("u0", math.inf, ParameterError), ("u0", None, ParameterTypeError),
])
def test_bad_numbers_are_named(field, value, exc):
    kw = dict(GOOD, **{field: value})
    raises_naming(exc, field, solve, Play(0.5), Constant(1.0), **kw)


def test_bad_method_operator_signal():
    raises_naming(ParameterError, "method", solve, Play(0.5), Constant(1.0), method="rk4", **GOOD)
    raises_naming(ParameterTypeError, "op", solve, PiecewiseLinear.linear(1.0), Constant(1.0), **GOOD)
    raises_naming(ParameterTypeError, "op", solve, None, Constant(1.0), **GOOD)
    raises_naming(ParameterTypeError, "r", solve, Play(0.5), 1.0, **GOOD)
    raises_naming(ParameterTypeError, "r", solve, Play(0.5), lambda t: 1.0, **GOOD)
    raises_naming(ParameterError, "error_estimate", solve, Play(0.5), Constant(1.0), error_estimate="exact", **GOOD)


@pytest.mark.parametrize("method,option", [("reference", "dt"), ("reference", "max_steps"), ("euler", "error_estimate"),
                                           ("euler-halving", "allow_unstable"), ("euler", "tol")])
def test_options_a_method_does_not_use_are_rejected(method, option):
    kw = dict(GOOD, method=method)
    kw[option] = 1e-3
    raises_naming(ParameterError, option, solve, Play(0.5), Constant(1.0), **kw)


def test_solution_is_immutable_and_declares_its_estimates():
    import dataclasses

    sol = solve(Play(0.5), Sine(0.0, 1.0, OMEGA), K=10.0, u0=0.0, t_end=1.0)
    assert sol.error_kind == "budget" and sol.error_estimate_u == sol.error_estimate
    with pytest.raises(dataclasses.FrozenInstanceError):
        sol.error_estimate = 0.0
    sens = solve(Play(0.5), Sine(0.0, 1.0, OMEGA), K=10.0, u0=0.0, t_end=1.0, error_estimate="sensitivity")
    assert sens.error_kind == "sensitivity" and sens.error_estimate >= sol.error_estimate
    half = solve(Play(0.5), Sine(0.0, 1.0, OMEGA), K=10.0, u0=0.0, t_end=1.0, method="euler-halving", max_steps=2000)
    assert half.error_kind == "step-halving" and 0 < half.error_estimate_u <= half.error_estimate
    assert solve(Play(0.5), Constant(1.0), K=1.0, u0=0.0, t_end=1.0, method="euler", dt=0.01).error_kind == "none"


def test_top_level_solve_is_the_solver():
    import kpverify
    from kpverify.solvers import solve as s

    assert kpverify.solve is s


def test_euler_step_stability_check_names_dt():
    op, K = Play(0.5), 10.0  # K L = 10: stable iff dt < 0.2
    err = raises_naming(ParameterError, "dt", solve, op, Constant(1.0), K=K, u0=0.0, t_end=1.0, method="euler", dt=0.2)
    assert "K*L*dt < 2" in str(err)
    raises_naming(ParameterError, "dt", solve, op, Constant(1.0), K=K, u0=0.0, t_end=1.0, method="euler", dt=1.0)
    sol = solve(op, Constant(1.0), K=K, u0=0.0, t_end=1.0, method="euler", dt=0.19)
    assert sol.success
    sol = solve(op, Constant(1.0), K=K, u0=0.0, t_end=1.0, method="euler", dt=0.2, allow_unstable=True)
    assert sol.method == "euler"
    for bad in (0.0, -1e-3, math.nan):
        raises_naming(ParameterError, "dt", solve, op, Constant(1.0), K=K, u0=0.0, t_end=1.0, method="euler", dt=bad)
    # MSMA: L = sum k_i = 1.25, K = 50 -> dt < 0.032
    raises_naming(ParameterError, "dt", solve, MSMAModel(), Constant(1.0), K=50.0, u0=0.0, t_end=1.0,
                  method="euler", dt=0.032)


def test_euler_last_step_lands_on_t_end():
    sol = solve(Play(0.5), Constant(1.0), K=1.0, u0=0.0, t_end=1.0, method="euler", dt=0.3)
    np.testing.assert_allclose(sol.t, [0.0, 0.3, 0.6, 0.9, 1.0], atol=1e-15)
    # one Euler step inside the play: u grows by dt K (r - w) with w = gamma_r(0) = -0.5
    assert sol.u[1] == pytest.approx(0.3 * 1.5, abs=1e-15)


# ---------------------------------------------------------------------------------------------
# semigroup: restart from (u(T), final_state) with the input shifted by T
# ---------------------------------------------------------------------------------------------
def _shift_pl(r: PiecewiseLinearSignal, T: float) -> PiecewiseLinearSignal:
    t = np.concatenate([[T], r.t[r.t > T]])
    return PiecewiseLinearSignal(t - T, r(t))


@pytest.mark.parametrize("case", ["msma sine", "play pl", "pi sine"])
def test_final_state_semigroup(case):
    T1, T2 = 0.63, 1.5
    if case == "msma sine":
        op, K, u0 = MSMAModel(), 20.0, 0.0
        r = Sine(1.1, 1.0, OMEGA, -math.pi / 2)
        shifted = Sine(1.1, 1.0, OMEGA, -math.pi / 2 + OMEGA * T1)
    elif case == "play pl":
        op, K, u0 = Play(0.3), 8.0, 0.2
        r = PiecewiseLinearSignal([0.0, 0.3, 0.7, 1.0, 1.5], [0.0, 1.0, -0.5, 0.4, 0.4])
        shifted = _shift_pl(r, T1)
    else:
        op, K, u0 = PrandtlIshlinskii([0.2, 0.5], [1.0, 0.5], 0.3), 5.0, 0.0
        r = Sine(0.2, 1.0, 3.0, 0.4)
        shifted = Sine(0.2, 1.0, 3.0, 0.4 + 3.0 * T1)
    full = solve(op, r, K=K, u0=u0, t_end=T2)
    first = solve(op, r, K=K, u0=u0, t_end=T1)
    second = solve(op, shifted, K=K, u0=float(first.u[-1]), w0=first.final_state, t_end=T2 - T1)
    assert second.w[0] == pytest.approx(first.w[-1], abs=1e-14)  # the state carries over exactly
    t = np.linspace(T1, T2, 41)
    u_full, w_full = full.at(t)
    u_two, w_two = second.at(t - T1)
    tol = full.error_estimate + first.error_estimate + second.error_estimate + 1e-13
    assert np.max(np.abs(u_full - u_two)) <= tol
    assert np.max(np.abs(w_full - w_two)) <= tol
    np.testing.assert_allclose(np.asarray(second.final_state), np.asarray(full.final_state), atol=tol, rtol=0)


def test_euler_final_state_semigroup():
    op, r, K, dt = MSMAModel(), Sine(1.1, 1.0, OMEGA, -math.pi / 2), 20.0, 1e-3
    T1, T2 = 0.25, 0.5  # multiples of dt: the restarted grid is the same grid
    full = solve(op, r, K=K, u0=0.0, t_end=T2, method="euler", dt=dt)
    first = solve(op, r, K=K, u0=0.0, t_end=T1, method="euler", dt=dt)
    shifted = Sine(1.1, 1.0, OMEGA, -math.pi / 2 + OMEGA * T1)
    second = solve(op, shifted, K=K, u0=float(first.u[-1]), w0=first.final_state, t_end=T2 - T1, method="euler", dt=dt)
    n1 = first.t.size - 1
    np.testing.assert_allclose(second.u, full.u[n1:], atol=1e-12, rtol=0)
    np.testing.assert_allclose(second.w, full.w[n1:], atol=1e-12, rtol=0)


# ---------------------------------------------------------------------------------------------
# methods agree
# ---------------------------------------------------------------------------------------------
def test_euler_close_to_reference_for_small_dt():
    op, r = GeneralizedPlay(PiecewiseLinear([0.0, 1.0, 2.0], [0.0, 1.0, 1.5]),
                            PiecewiseLinear([1.0, 2.0, 3.0], [0.0, 1.0, 1.5])), Sine(0.7, 0.6, OMEGA)
    ref = solve(op, r, K=10.0, u0=0.5, t_end=1.0)
    eul = solve(op, r, K=10.0, u0=0.5, t_end=1.0, method="euler", dt=1e-4)
    u, w = ref.at(eul.t[::20])
    assert np.max(np.abs(u - eul.u[::20])) < 1e-3 and np.max(np.abs(w - eul.w[::20])) < 1e-3

@pytest.mark.parametrize("kind", ["smooth", "linear"])
def test_python_loop_dense_output_is_the_per_point_evaluation_bitwise(kind):
    """Solution.at groups the times by piece (a smooth piece evaluates its interpolant at all of them at once):
    the numbers must be those of evaluating each time alone, in any order of the times."""
    from kpverify.curves import TanhCurve
    from kpverify.operators import GeneralizedPlay
    from kpverify.signals import SineTrain
    from kpverify.solvers.reference import _Piece

    if kind == "smooth":
        op = GeneralizedPlay(TanhCurve(0.0, 3.0, -0.4, 0.8), TanhCurve(0.0, 3.0, 0.6, 0.8))
        r, T = PiecewiseLinearSignal([0.0, 0.7, 1.3, 2.0, 3.1], [0.5, 2.6, 0.3, 2.9, 1.2]), 3.1
    else:  # the sine train has no compiled form: linear pieces in the Python loop
        op = GeneralizedPlay(PiecewiseLinear([-6, -5, 5, 6], [0, 1, 1, 2]), PiecewiseLinear([-6, 8, 9], [0, 1, 2]))
        r, T = SineTrain(1.0, 0.5, 1.0, 0.5, 0.5, 1), 60.0
    sol = solve(op, r, K=7.0, u0=-0.3, t_end=T)
    times = np.concatenate([np.linspace(0.0, T, 1501), sol.t, [T, 0.0]])
    np.random.default_rng(0).shuffle(times)
    u, w = sol.at(times)
    seg = sol._dense.__self__.segments  # the Python loop's pieces (t_a, t_b, u_a, w_a, s, smooth piece or None)
    smooth = sum(s[5] is not None for s in seg)
    assert (smooth >= 2) if kind == "smooth" else (smooth == 0 and len(seg) >= 10)
    starts = np.asarray([s[0] for s in seg])
    for t, uu, ww in zip(times, u, w):
        t_a, t_b, u_a, w_a, s, sm = seg[min(max(int(np.searchsorted(starts, t, side="right")) - 1, 0), len(seg) - 1)]
        p = sm if sm is not None else _Piece(r, 7.0, t_a, u_a, w_a, s)
        ref = p.u(min(t, t_b))
        assert uu == ref and ww == p.w_of_u(ref)
    assert sol.at(np.array([]))[0].shape == (0,)
