"""The Python loop's work units follow its counts (kpverify.work.python_loop_units), kind by kind.

A budget stands for CPU time only if each solve is charged what it does: per event and element, per
smooth piece and right-hand side, per evaluation of e = r - w, plus the signal's own prices
(``Signal.work_prices``); bench/bench_work_units.py measures and fits them.
"""

from __future__ import annotations

import numpy as np
import pytest

from kpverify import work
from kpverify.curves import PiecewiseLinear, TanhCurve
from kpverify.operators import GeneralizedPlay, MSMAModel, Play
from kpverify.signals import Constant, PiecewiseLinearSignal, SaturatingBurst, Sine, SineTrain
from kpverify.solvers import solve
from kpverify.solvers.reference import ReferenceSolver
from kpverify.work import WorkMeter

TANH = GeneralizedPlay(TanhCurve(0.0, 3.0, -0.4, 0.8), TanhCurve(0.0, 3.0, 0.6, 0.8))
FLAT = GeneralizedPlay(PiecewiseLinear([-6, -5, 5, 6], [0, 1, 1, 2]), PiecewiseLinear([-6, 8, 9], [0, 1, 2]))
SINE = Sine(1.0, 1.5, 2.0)


def _python_solve(op, r, K=5.0, t_end=3.0, compiled=False):
    with WorkMeter() as meter:
        sol = ReferenceSolver(op, r, K, compiled=compiled).run(0.0, None, t_end)
    return sol, meter


@pytest.mark.parametrize("op, r", [(FLAT, SINE), (TANH, SINE), (MSMAModel(), SINE),
                                   (FLAT, SineTrain(1.0, 0.5, 1.0, 0.5, 0.5, 1)),
                                   (Play(0.5), PiecewiseLinearSignal([0, 1, 2], [0.0, 2.0, -1.0]))],
                         ids=["PL play", "smooth play", "MSMA", "train", "PL signal"])
def test_a_python_loop_solve_is_charged_its_counts(op, r):
    sol, meter = _python_solve(op, r)
    counts = sol.work_counts
    assert meter.by_kind == {work.PYTHON: work.python_loop_units(counts, r)}
    assert counts["events"] >= 3 and counts["g"] > 0 and counts["bounds"] > 0
    assert counts["elements"] == (3 if isinstance(op, MSMAModel) else 1)
    if op is TANH:  # DOP853 on every piece: right-hand sides, no closed forms
        assert counts["smooth_pieces"] >= 1 and counts["smooth_rhs"] == sol.nfev and counts["linear_evals"] == 0
    else:
        assert counts["smooth_pieces"] == counts["smooth_rhs"] == 0 and counts["linear_evals"] == sol.nfev
    assert counts["smooth_pieces_compiled"] == counts["smooth_rhs_compiled"] == counts["g_compiled"] == 0


@pytest.mark.parametrize("r", [SINE, PiecewiseLinearSignal([0, 1, 2], [0.0, 2.0, -1.0]), SaturatingBurst.paper_fig4()],
                         ids=["sine", "PL signal", "burst"])
def test_smooth_pieces_are_charged_compiled_where_the_kernel_covers_them(r):
    """Tanh curves on a signal with a compiled form: the compiled pieces' prices (no signal price on their
    right-hand sides); on the burst (no compiled form) scipy's DOP853 and the Python prices."""
    sol, meter = _python_solve(TANH, r, compiled=True)
    counts = sol.work_counts
    assert meter.by_kind == {work.PYTHON: work.python_loop_units(counts, r)}
    compiled = not isinstance(r, SaturatingBurst)
    if compiled:
        assert counts["smooth_pieces_compiled"] >= 1 and counts["smooth_rhs_compiled"] == sol.nfev
        assert counts["g_compiled"] > 0 and counts["smooth_pieces"] == counts["smooth_rhs"] == counts["g"] == 0
    else:
        assert counts["smooth_pieces"] >= 1 and counts["smooth_rhs"] == sol.nfev and counts["smooth_pieces_compiled"] == 0
    assert counts["linear_evals"] == 0


def test_each_count_is_charged_at_its_price():
    r = SINE
    p_eval, p_exp, p_bounds = r.work_prices
    zero = dict(events=0, elements=1, smooth_pieces=0, smooth_rhs=0, g=0, linear_evals=0, bounds=0,
                smooth_pieces_compiled=0, smooth_rhs_compiled=0, g_compiled=0)
    price = {"events": work.PY_EVENT, "smooth_pieces": work.PY_SMOOTH_PIECE, "smooth_rhs": work.PY_SMOOTH_RHS + p_eval,
             "g": work.PY_G + p_eval, "linear_evals": p_exp, "bounds": p_bounds,
             "smooth_pieces_compiled": work.PY_SMOOTH_PIECE_COMPILED, "smooth_rhs_compiled": work.PY_SMOOTH_RHS_COMPILED,
             "g_compiled": work.PY_G_COMPILED}
    for name, expected in price.items():
        assert work.python_loop_units(dict(zero, **{name: 1}), r) == expected, name
    # events are charged per element of a sum of plays
    assert work.python_loop_units(dict(zero, events=2, elements=3), r) == 6 * work.PY_EVENT


def test_dense_output_is_charged_per_point_by_piece_kind():
    ts = np.linspace(0.0, 3.0, 101)
    linear, _ = _python_solve(FLAT, SINE)
    smooth, _ = _python_solve(TANH, SINE)
    compiled, _ = _python_solve(TANH, SINE, compiled=True)
    for sol, per_point in ((linear, work.PY_DENSE_LINEAR + SINE.work_prices[1]), (smooth, work.PY_DENSE_SMOOTH),
                           (compiled, work.PY_DENSE_SMOOTH_COMPILED)):
        with WorkMeter() as meter:
            sol.at(ts)
        assert meter.by_kind == {work.PYTHON_DENSE: pytest.approx(per_point * ts.size, rel=1e-12)}
        with WorkMeter() as meter:
            sol.at(np.array([]))
        assert meter.units == 0.0


def test_compiled_and_euler_dense_output_are_charged_the_compiled_price():
    ts = np.linspace(0.0, 1.0, 51)
    for method, options in (("reference", {}), ("euler", {"dt": 1e-3})):
        sol = solve(Play(0.5), SINE, K=5.0, u0=0.0, t_end=1.0, method=method, **options)
        with WorkMeter() as meter:
            sol.at(ts)
        assert meter.by_kind == {work.DENSE: pytest.approx(work.DENSE_POINT * ts.size, rel=1e-12)}, method


def test_signal_prices_of_sums_and_defaults():
    a, b = SINE, SaturatingBurst.paper_fig4()
    assert work.signal_prices(a + b) == pytest.approx(tuple(x + y for x, y in zip(a.work_prices, b.work_prices)))
    assert work.signal_prices(object()) == work.SIGNAL_PRICES
    # the burst's quadratures cost ~50x a sine's closed form: its prices say so
    assert b.work_prices[1] > 30 * a.work_prices[1] and Constant(1.0).work_prices[1] < a.work_prices[1]


def test_a_proof_is_charged_per_bracket_of_its_event_search(capsys):
    """Proofs run on every shrink step: the shrinking budget must see them (kpverify.work.PROOF_BRACKET)."""
    from pathlib import Path

    from kpverify.cli import main as cli
    from kpverify.proofs import flow

    calls = []
    orig = flow.Flow._run

    def counted(self):
        try:
            return orig(self)
        finally:
            calls.append(self.calls)

    path = Path(__file__).resolve().parents[1] / "reports" / "counterexamples" / "convergent-input-limit.strongest.json"
    flow.Flow._run = counted
    try:
        with WorkMeter() as meter:
            assert cli(["prove", str(path)]) == 0
    finally:
        flow.Flow._run = orig
    capsys.readouterr()
    assert calls and sum(calls) > 0
    assert meter.by_kind == {work.PROOF: work.PROOF_BRACKET * sum(calls)}


@pytest.mark.parametrize("method", ["euler", "euler-halving"])
def test_euler_steps_are_charged_compiled_or_per_play_step_in_python(method):
    """The compiled kernel covers piecewise-linear and sigmoid curves at EULER_STEP a step; the Python loop (a stop,
    callable curves) is charged per step and play-step: it is ~10-40x slower a step."""
    from kpverify.curves import CallableCurve
    from kpverify.operators import ParallelPlays
    from kpverify.operators.stop import Stop

    slow = GeneralizedPlay(CallableCurve(lambda x: x + 0.3, lipschitz=1.0), CallableCurve(lambda x: x - 0.3, lipschitz=1.0))
    cases = [(TANH, work.EULER, work.EULER_STEP), (MSMAModel(), work.EULER, work.EULER_STEP),
             (Stop(0.5), work.PYTHON_EULER, work.PY_EULER_STEP + work.PY_EULER_PLAY_STEP),
             (ParallelPlays([Play(0.2), slow], [1.0, 0.5]), work.PYTHON_EULER,
              work.PY_EULER_STEP + 2 * work.PY_EULER_PLAY_STEP)]
    for op, kind, per_step in cases:
        with WorkMeter() as meter:
            sol = solve(op, SINE, K=5.0, u0=0.0, t_end=0.5, method=method, **({"dt": 1e-3} if method == "euler" else {}))
        assert sol.nfev > 100
        euler_kinds = {k: v for k, v in meter.by_kind.items() if k in (work.EULER, work.PYTHON_EULER)}
        assert euler_kinds == {kind: pytest.approx(per_step * sol.nfev)}, type(op).__name__
        assert set(meter.by_kind) <= {kind, work.DENSE}  # euler-halving compares the two runs on a grid
