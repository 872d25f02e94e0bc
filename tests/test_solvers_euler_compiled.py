"""The compiled forward Euler (issue #14) against the Python loop it replaces (arXiv:2603.03891, the paper's scheme).

Same arithmetic in the same order: every stored t, u, w, e and the final state must agree bitwise.
"""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from kpverify import MSMAModel, ParameterError, Play
from kpverify.curves import PiecewiseLinear
from kpverify.curves import CallableCurve
from kpverify.curves.smooth import LogisticCurve, TanhCurve
from kpverify.operators.generalized_play import GeneralizedPlay, SaturatedPlay
from kpverify.operators.parallel import KPOperator, ParallelPlays, PrandtlIshlinskii
from kpverify.operators.stop import Stop
from kpverify.signals import Constant, PiecewiseLinearSignal, Sine, Sum
from kpverify.solvers import solve
from kpverify.solvers import euler
from kpverify.solvers.euler import kernel_plan, solve_euler

SETTINGS = settings(max_examples=40, deadline=None, derandomize=True,
                    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])


def assert_same(a, b):
    for name in ("t", "u", "w", "e"):
        x, y = getattr(a, name), getattr(b, name)
        assert x.shape == y.shape, name
        assert np.array_equal(x, y), (name, float(np.max(np.abs(x - y))))
    assert np.array_equal(np.asarray(a.final_state), np.asarray(b.final_state))
    assert type(a.final_state) is type(b.final_state)
    assert a.nfev == b.nfev


def both(op, r, K, u0, w0, t_end, dt, **kw):
    assert kernel_plan(op) is not None
    fast = solve_euler(op, r, K, u0, w0, t_end, dt, **kw)
    slow = solve_euler(op, r, K, u0, w0, t_end, dt, compiled=False, **kw)
    assert_same(fast, slow)
    return fast


# --- strategies ---------------------------------------------------------------
finite = st.floats(-3.0, 3.0, allow_nan=False)


@st.composite
def pl_curve(draw, lo=-3.0, hi=3.0):
    n = draw(st.integers(1, 8))
    xs = np.sort(np.array(draw(st.lists(st.floats(lo, hi), min_size=n, max_size=n, unique=True))))
    if np.any(np.diff(xs) <= 1e-9):
        xs = np.linspace(lo, hi, n) if n > 1 else xs[:1]
    ys = np.cumsum(np.array(draw(st.lists(st.floats(0.0, 2.0), min_size=n, max_size=n)))) - 1.0
    ext = draw(st.sampled_from(["constant", "linear"])) if n >= 2 else "constant"
    return PiecewiseLinear(xs, ys, extrapolation=ext)


@st.composite
def play(draw):
    """gamma_l a PL curve, gamma_r the same curve moved right by a > 0 (so gamma_r <= gamma_l)."""
    left = draw(pl_curve())
    a = draw(st.floats(0.05, 2.0))
    right = PiecewiseLinear(left.x + a, left.y, extrapolation=left.extrapolation)
    return GeneralizedPlay(left, right)


@st.composite
def sigmoid_play(draw):
    """tanh or logistic curves of equal bounds and width, gamma_r centred right of gamma_l (so gamma_r <= gamma_l)."""
    cls = draw(st.sampled_from([TanhCurve, LogisticCurve]))
    lo = draw(finite)
    hi = lo + draw(st.floats(0.1, 4.0))
    c, a, width = draw(finite), draw(st.floats(0.0, 2.0)), draw(st.floats(0.05, 3.0))
    return GeneralizedPlay(cls(lo, hi, c - a, width), cls(lo, hi, c + a, width))


@st.composite
def parallel(draw):
    kind = draw(st.sampled_from(["plays", "msma", "pi", "pi-sat", "kp"]))
    if kind == "plays":
        m = draw(st.integers(1, 5))
        elems = [draw(st.one_of(play(), sigmoid_play())) for _ in range(m)]
        weights = draw(st.lists(st.floats(0.0, 2.0), min_size=m, max_size=m))
        return ParallelPlays(elems, weights, draw(st.floats(0.0, 1.0)), draw(finite))
    if kind == "msma":
        m = draw(st.integers(1, 4))
        f = st.lists(st.floats(0.1, 2.0), min_size=m, max_size=m)
        return MSMAModel(draw(f), draw(f), draw(st.lists(st.floats(-1.0, 2.0), min_size=m, max_size=m)))
    if kind in ("pi", "pi-sat"):
        m = draw(st.integers(1, 30))
        widths = np.linspace(0.05, draw(st.floats(0.1, 3.0)) + 0.05, m)
        weights = draw(st.lists(st.floats(0.0, 1.0), min_size=m, max_size=m))
        sat = [(-1.0 - i * 0.1, 1.0 + i * 0.1) for i in range(m)] if kind == "pi-sat" else None
        return PrandtlIshlinskii(widths, weights, draw(st.floats(0.0, 0.5)), saturations=sat)
    return KPOperator(-1.0, 1.0, draw(st.integers(2, 6)), draw(st.floats(0.05, 0.5)))


@st.composite
def signal(draw):
    kind = draw(st.sampled_from(["sine", "pl", "sum"]))
    sine = Sine(draw(finite), draw(st.floats(0.0, 3.0)), draw(st.floats(0.1, 60.0)), draw(finite))
    if kind == "sine":
        return sine
    n = draw(st.integers(2, 6))
    t = np.sort(np.array([0.0] + draw(st.lists(st.floats(0.01, 2.0), min_size=n - 1, max_size=n - 1, unique=True))))
    if np.any(np.diff(t) <= 1e-6):
        t = np.linspace(0.0, 2.0, n)
    pl = PiecewiseLinearSignal(t, draw(st.lists(finite, min_size=n, max_size=n)))
    return pl if kind == "pl" else Sum([pl, sine, Constant(draw(finite))])


@st.composite
def problem(draw, op_strategy):
    op = draw(op_strategy)
    r = draw(signal())
    K = draw(st.floats(0.1, 200.0))
    L = max(op.lipschitz, 1e-9)
    n = draw(st.integers(1, 3000))
    dt = min(draw(st.floats(1e-5, 0.05)), 1.9 / (K * L))
    t_end = n * dt * draw(st.floats(0.3, 1.0))  # the last step shortened to land on t_end
    u0 = draw(finite)
    w0 = None if draw(st.booleans()) else draw(finite) if op.scalar_memory else \
        np.array(draw(st.lists(finite, min_size=op.size, max_size=op.size)))
    return op, r, K, u0, w0, t_end, dt


# --- agreement with the Python loop --------------------------------------------
@SETTINGS
@given(problem(play()))
def test_compiled_play_equals_the_python_loop(p):
    both(*p)


@SETTINGS
@given(problem(sigmoid_play()))
def test_compiled_sigmoid_play_equals_the_python_loop(p):
    both(*p)


@SETTINGS
@given(problem(parallel()))
def test_compiled_parallel_plays_equal_the_python_loop(p):
    both(*p)


@settings(max_examples=10, deadline=None, derandomize=True)
@given(problem(st.sampled_from([Play(0.3), MSMAModel(), SaturatedPlay(0.5, -1.0, 1.0, 2.0)])),
       st.integers(1, 50))
def test_store_every_thins_the_same_points(p, every):
    fast = both(*p, store_every=every)
    n = fast.nfev
    assert fast.t.size == 1 + n // every + (1 if n % every else 0)
    assert fast.t[-1] == p[5]


def test_fig5_msma_at_the_paper_step_bitwise():
    """MSMA, the paper's Fig. 5 input at 10 Hz, dt = 1e-6 (200000 steps, every point stored)."""
    both(MSMAModel(), Sine.paper_fig5(10.0), 50.0, 0.0, None, 0.2, 1e-6)


def test_chunk_boundaries_do_not_change_the_numbers(monkeypatch):
    op, r = PrandtlIshlinskii(np.linspace(0.1, 3.0, 30), np.full(30, 1 / 30), 0.1), Sine.paper_fig5(1.0)
    ref = solve_euler(op, r, 10.0, 0.0, None, 0.05, 1e-5)
    monkeypatch.setattr(euler, "CHUNK", 7)
    assert_same(solve_euler(op, r, 10.0, 0.0, None, 0.05, 1e-5), ref)
    assert_same(solve_euler(op, r, 10.0, 0.0, None, 0.05, 1e-5, compiled=False), ref)


def test_compiled_euler_converges_to_the_reference_solver():
    op, r = MSMAModel(), Sine.paper_fig5(1.0)
    ref = solve(op, r, K=10.0, u0=0.0, t_end=1.0)
    grid = np.linspace(0.0, 1.0, 501)
    errs = []
    for dt in (1e-3, 5e-4, 2.5e-4):
        sol = solve(op, r, K=10.0, u0=0.0, t_end=1.0, method="euler", dt=dt)
        errs.append(float(np.max(np.abs(sol.at(grid)[0] - ref.at(grid)[0]))))
    assert errs[0] > 1.6 * errs[1] > 2.56 * errs[2] > 0  # first order: halving dt roughly halves the error


# --- what the kernel does not cover --------------------------------------------
class ShiftedTanh(TanhCurve):
    """A subclass of a sigmoid: its formula may differ, so the kernel does not take it."""


def _callable_play(a):
    return GeneralizedPlay(CallableCurve(lambda x: x + a, lipschitz=1.0), CallableCurve(lambda x: x - a, lipschitz=1.0))


def fallback_ops():
    return [Stop(0.5), _callable_play(0.5), ParallelPlays([Play(0.2), _callable_play(0.3)], [1.0, 0.5]),
            GeneralizedPlay(ShiftedTanh(-1.0, 1.0, -0.5), ShiftedTanh(-1.0, 1.0, 0.5))]


@pytest.mark.parametrize("op", fallback_ops(), ids=["stop", "callable-play", "parallel-with-a-callable-play",
                                                    "sigmoid-subclass"])
def test_uncovered_operators_run_the_python_loop(op):
    assert kernel_plan(op) is None and not euler.covered(op)
    r = Sine(0.2, 1.0, 3.0)
    ref = solve(op, r, K=5.0, u0=0.0, t_end=1.0)
    sol = solve(op, r, K=5.0, u0=0.0, t_end=1.0, method="euler", dt=1e-4)
    assert np.all(np.isfinite(sol.u)) and np.all(np.isfinite(sol.w))
    grid = np.linspace(0.0, 1.0, 201)
    assert float(np.max(np.abs(sol.at(grid)[0] - ref.at(grid)[0]))) < 1e-3


# --- checks and limits ------------------------------------------------------------
def test_stability_check_names_dt_on_the_compiled_path():
    op = MSMAModel()  # L = 1.25
    with pytest.raises(ParameterError, match=r"^dt: .*K\*L\*dt < 2 .*K\*L = 12.5, so dt < 0.16") as exc:
        solve(op, Constant(1.0), K=10.0, u0=0.0, t_end=1.0, method="euler", dt=0.16)
    assert exc.value.parameter == "dt"
    unstable = solve(op, Constant(1.0), K=10.0, u0=0.0, t_end=1.0, method="euler", dt=0.16, allow_unstable=True)
    assert unstable.nfev == 7


def test_step_limits_are_said_before_any_work():
    r = Constant(1.0)
    with pytest.raises(ParameterError, match=r"^dt: .*t_end/dt <= 1e\+08 \(t_end = 1, so dt >= 1e-08\)"):
        solve(Play(0.5), r, K=1.0, u0=0.0, t_end=1.0, method="euler", dt=5e-9)
    kp = KPOperator(0.0, 1.0, 50, 0.5)  # 1225 plays: the play-steps bound
    with pytest.raises(ParameterError, match=r"^dt: .*t_end/dt <= 1.63e\+06 for 1225 plays \(at most 2e\+09 "
                                             r"play-steps\)"):
        solve(kp, r, K=1.0, u0=0.0, t_end=1.0, method="euler", dt=1e-7)
    with pytest.raises(ParameterError, match=r"^dt: .*t_end/dt <= 1e\+07 \(t_end = 1"):  # the Python loop
        solve(Stop(0.5), r, K=1.0, u0=0.0, t_end=1.0, method="euler", dt=5e-8)
    with pytest.raises(ParameterError, match=r"^K: expected K\*L\*t_end <= 2.5e\+07 .*at most 1e\+08 steps"):
        solve(Play(0.5), r, K=1e9, u0=0.0, t_end=1.0, method="euler-halving")


def test_import_and_help_do_not_load_numba():
    code = ("import sys, kpverify, kpverify.cli, kpverify.solvers.euler; "
            "print('numba' in sys.modules, 'kpverify.solvers.euler_kernel' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout.split()
    assert out == ["False", "False"]
