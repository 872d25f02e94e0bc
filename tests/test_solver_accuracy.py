"""Accuracy of kpverify.solve against highprec, the independent 40-digit solver (tests/highprec/).

Here: the comparison (``compare``, ``assert_accurate``), the paper's three numerical cases with the
MSMA model, and randomised scenarios.  Required: the reference method agrees with highprec to <= 1e-9
(u and w = H(u), absolute, at ~50 uniform times plus the solver's own points), the true error stays
below ``sol.error_estimate``, and no turning point of highprec is missing from the reference's events.
Adversarial events and a sensitive flow: test_solver_accuracy_events.py; forward Euler and linear H:
test_solver_accuracy_analytic.py; highprec checked against closed forms: test_solver_accuracy_highprec.py.

``python tests/test_solver_accuracy.py [--random N]`` prints the table docs/solvers.md quotes;
``KPVERIFY_ACCURACY_EXAMPLES`` sets the number of randomised examples (default 8).
"""

from __future__ import annotations

import os
import sys
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

sys.path.insert(0, str(Path(__file__).resolve().parent))
from highprec import solve_highprec  # noqa: E402

from kpverify import GeneralizedPlay, MSMAModel, ParallelPlays, PiecewiseLinear  # noqa: E402
from kpverify.signals import (  # noqa: E402
    Constant,
    PiecewiseLinearSignal,
    SaturatingBurst,
    Sine,
    Step,
    Sum,
)
from kpverify.solvers import solve  # noqa: E402

ATOL = 1e-9
N_TIMES = 51
RANDOM_EXAMPLES = int(os.environ.get("KPVERIFY_ACCURACY_EXAMPLES", "8"))


# ---------------------------------------------------------------------------------------------
# comparison helper
# ---------------------------------------------------------------------------------------------
@dataclass
class Comparison:
    name: str
    sol: object
    hp: object
    err_u: float
    err_w: float
    err_state: float
    t_ref: float
    t_hp: float

    @property
    def err(self) -> float:
        return max(self.err_u, self.err_w)

    @property
    def ratio(self) -> float:
        return self.err / self.sol.error_estimate

    def missed_turns(self, tol: float = 1e-6) -> list[float]:
        """highprec turning points with no reference turn (or rest) within ``tol`` s."""
        ref = np.array([e.t for e in self.sol.events if e.kind in ("turn", "rest")])
        return [t for t in self.hp.turn_times() if not (ref.size and np.min(np.abs(ref - t)) <= tol)]

    def row(self) -> str:
        return (f"{self.name:34s} |ref-hp| u {self.err_u:8.1e}  w {self.err_w:8.1e}  state {self.err_state:8.1e}  "
                f"estimate {self.sol.error_estimate:8.1e}  ratio {self.ratio:8.1e}  "
                f"turns {len(self.hp.turn_times()):3d}  cpu ref {self.t_ref:5.2f}s  hp {self.t_hp:5.2f}s")


def compare(name, op, r, *, K, u0, t_end, w0=None, n=N_TIMES) -> Comparison:
    t0 = time.process_time()
    sol = solve(op, r, K=K, u0=u0, w0=w0, t_end=t_end)
    t1 = time.process_time()
    times = np.unique(np.concatenate([np.linspace(0.0, t_end, n), sol.t]))
    hp = solve_highprec(op, r, K=K, u0=u0, w0=w0, t_end=t_end, times=times)
    t2 = time.process_time()
    u, w = sol.at(times)
    state = np.atleast_1d(np.asarray(sol.final_state, dtype=float))
    return Comparison(
        name, sol, hp, float(np.max(np.abs(u - hp.u))), float(np.max(np.abs(w - hp.w))),
        float(np.max(np.abs(state - np.asarray(hp.final_W)))), t1 - t0, t2 - t1,
    )


def assert_accurate(c: Comparison, atol: float = ATOL) -> None:
    assert c.sol.success, c.sol.message
    assert c.err <= atol, c.row()
    assert c.err_state <= atol, c.row()
    assert c.err <= c.sol.error_estimate, "error estimate not honest: " + c.row()
    assert not c.missed_turns(), f"turning points missed at {c.missed_turns()}: " + c.row()


# ---------------------------------------------------------------------------------------------
# the paper's numerical cases (MSMA model with the illustrative parameters)
# ---------------------------------------------------------------------------------------------
PAPER_CASES = {
    "fig3 step K=10": (Step.paper_fig3(), 10.0, 1.0),
    "fig3 step K=50": (Step.paper_fig3(), 50.0, 1.0),
    "fig4 burst K=10": (SaturatingBurst.paper_fig4(), 10.0, 1.0),
    "fig4 burst K=50": (SaturatingBurst.paper_fig4(), 50.0, 1.0),
    "fig5 sine 1Hz K=10": (Sine.paper_fig5(1.0), 10.0, 2.0),
    "fig5 sine 1Hz K=50": (Sine.paper_fig5(1.0), 50.0, 2.0),
    "fig5 sine 10Hz K=10": (Sine.paper_fig5(10.0), 10.0, 0.3),
    "fig5 sine 10Hz K=50": (Sine.paper_fig5(10.0), 50.0, 0.3),
}


def paper_case(name: str) -> Comparison:
    r, K, t_end = PAPER_CASES[name]
    return compare(name, MSMAModel(), r, K=K, u0=0.0, t_end=t_end)


@pytest.mark.parametrize("name", list(PAPER_CASES))
def test_paper_cases_agree_with_highprec(name):
    c = paper_case(name)
    assert_accurate(c)
    # the cases move the actuator: the step and the burst end near r = 2, the sine reverses
    kinds = {e.kind for e in c.sol.events}
    assert "piece" in kinds
    if name.startswith("fig5"):
        assert "turn" in kinds and len(c.hp.turn_times()) >= 2


# ---------------------------------------------------------------------------------------------
# randomised scenarios
# ---------------------------------------------------------------------------------------------
def grid(lo: int, hi: int, q: int = 8):
    """Multiples of 1/q in [lo, hi] (exact binary fractions: knots coincide, flats are exact)."""
    return st.integers(lo * q, hi * q).map(lambda k: k / q)


@st.composite
def pl_curves(draw):
    """Knots on a 1/8 grid in [-3, 3]; increments 0 (flats) or up to 1.5; saturating or linear ends."""
    xs = sorted(set(draw(st.lists(grid(-3, 3), min_size=1, max_size=5))))
    dys = draw(st.lists(st.one_of(st.just(0.0), grid(0, 1, 16)), min_size=len(xs), max_size=len(xs)))
    ys = np.cumsum(dys) - 1.0
    ext = draw(st.sampled_from(["constant", "linear"])) if len(xs) >= 2 else "constant"
    return np.asarray(xs, float), ys, ext


@st.composite
def plays(draw):
    """gamma_r(u) = f(u - a), gamma_l(u) = f(u + b) + c with f non-decreasing: gamma_r <= gamma_l."""
    x, y, ext = draw(pl_curves())
    a, b = draw(grid(0, 1)), draw(grid(0, 1))
    c = draw(st.one_of(st.just(0.0), grid(0, 1, 16)))
    return GeneralizedPlay(PiecewiseLinear(x - b, y + c, ext), PiecewiseLinear(x + a, y, ext))


@st.composite
def operators(draw):
    if draw(st.booleans()):
        return draw(plays())
    m = draw(st.integers(2, 3))
    els = [draw(plays()) for _ in range(m)]
    weights = draw(st.lists(grid(1, 2, 4), min_size=m, max_size=m))
    slope = draw(st.one_of(st.just(0.0), grid(0, 1, 4)))
    return ParallelPlays(els, weights, slope, draw(grid(-1, 1)))


def fl(lo, hi):
    return st.floats(lo, hi, allow_nan=False, allow_infinity=False)


@st.composite
def signals(draw, t_end, kinds=("constant", "step", "sine", "pl", "pl_periodic", "sum", "burst")):
    kind = draw(st.sampled_from(kinds))
    if kind == "constant":
        return Constant(draw(fl(-2, 2)))
    if kind == "step":
        rise = draw(st.one_of(st.just(0.0), fl(1e-3, 0.5)))
        return Step(draw(fl(-2, 2)), draw(fl(0, t_end)), rise, draw(fl(-2, 2)))
    if kind == "sine":
        return Sine(draw(fl(-1, 1)), draw(fl(0, 2)), draw(fl(0.5, 40)), draw(fl(-3.2, 3.2)))
    if kind in ("pl", "pl_periodic"):
        dts = draw(st.lists(fl(0.02, t_end / 2), min_size=1, max_size=5))
        t = np.concatenate([[0.0], np.cumsum(dts)])
        v = np.asarray(draw(st.lists(fl(-2, 2), min_size=t.size, max_size=t.size)))
        if kind == "pl_periodic":
            v[-1] = v[0]
            return PiecewiseLinearSignal(t, v, period=float(t[-1]))
        return PiecewiseLinearSignal(t, v)
    if kind == "sum":
        return Sum([draw(signals(t_end, ("sine",))), draw(signals(t_end, ("step", "pl", "pl_periodic")))])
    # highprec needs an integer exponent (analytic r); omega kept moderate for its step count
    return SaturatingBurst(draw(fl(-2, 2)), draw(fl(0, 0.2)), float(draw(st.sampled_from([1, 2, 4]))),
                           draw(fl(0.1, 0.5)), draw(fl(0.05, 0.3)), draw(fl(0, t_end)), draw(fl(0, 60)))


@st.composite
def scenarios(draw):
    t_end = draw(fl(0.5, 1.5))
    op = draw(operators())
    r = draw(signals(t_end))
    K = 10.0 ** draw(fl(-1, 2))
    u0 = draw(fl(-3, 3))
    w0 = None if draw(st.booleans()) else draw(st.lists(fl(-2, 2), min_size=1, max_size=1))[0]
    if isinstance(op, ParallelPlays) and w0 is not None:
        w0 = [w0] * op.size
    return op, r, K, u0, t_end, w0


@settings(max_examples=RANDOM_EXAMPLES, deadline=None, derandomize=True, database=None,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
@given(scenarios())
def test_random_scenarios_agree_with_highprec(scenario):
    op, r, K, u0, t_end, w0 = scenario
    c = compare("random", op, r, K=K, u0=u0, t_end=t_end, w0=w0)
    assert_accurate(c)


# ---------------------------------------------------------------------------------------------
# the table docs/solvers.md quotes
# ---------------------------------------------------------------------------------------------
def main(argv=None) -> None:  # pragma: no cover - a report, not a test
    """Print the per-scenario table; ``--random N`` adds N randomised scenarios (hypothesis draws)."""
    import argparse
    import warnings

    from test_solver_accuracy_events import ADVERSARIAL

    ap = argparse.ArgumentParser()
    ap.add_argument("--random", type=int, default=0)
    args = ap.parse_args(argv)
    rows = [paper_case(n) for n in PAPER_CASES]
    for name, (op, r, K, u0, t_end, w0) in ADVERSARIAL.items():
        rows.append(compare(name, op, r, K=K, u0=u0, t_end=t_end, w0=w0))
    for c in rows:
        print(c.row(), flush=True)
    print(f"paper + adversarial: max |ref - highprec| = {max(c.err for c in rows):.2e}; "
          f"worst error/estimate = {max(c.ratio for c in rows):.2e}")
    if args.random:
        from hypothesis.errors import NonInteractiveExampleWarning

        rand = []
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", NonInteractiveExampleWarning)
            for i in range(args.random):
                op, r, K, u0, t_end, w0 = scenarios().example()
                c = compare(f"random {i} {r.kind} K={K:.3g}", op, r, K=K, u0=u0, t_end=t_end, w0=w0)
                rand.append(c)
                print(c.row(), flush=True)
        print(f"random: max |ref - highprec| = {max(c.err for c in rand):.2e}; "
              f"worst error/estimate = {max(c.ratio for c in rand):.2e}; "
              f"estimate exceeded in {sum(c.err > c.sol.error_estimate for c in rand)} of {len(rand)}")


if __name__ == "__main__":  # pragma: no cover
    main()
