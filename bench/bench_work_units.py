"""Benchmark: calibration of the work units (kpverify.work) against CPU time, claim by claim (issue #14).

A search budget is counted in work units so that it does not depend on the machine; it stands for CPU time
only if every kind of cost is charged at its CPU price.  This runs every claim's search (generate phase,
``--cases`` cases, no budget but the default profile's per-case cap, no proof), records the CPU time and the units of each kind
(``WorkMeter.by_kind``) and turns the units into counts (evaluations, dense points, Euler steps, draws,
cases).  The solvers' prices are measured apart, on the MSMA model under the Fig. 5 input (a solve of 50
periods: the price per closed-form evaluation, the Python of the solve included; dense output at 4001
points; forward Euler steps); the Python prices (per draw and measured case, the Python loop's) are then
fitted to what CPU time is left (non-negative least squares; a draw and its case come together, so only
their sum is determined).  Then the Python loop (smooth curves, the sine train, the Fig. 4 burst), whose
prices each signal declares (``Signal.work_costs``) and whose dense output is charged one constant per point:
microseconds per charged unit for one solve and for 4001 dense points, kind by kind.  Last, the floor of any
case: Hypothesis's own cost of drawing a flat tuple
of k floats for a test that does nothing (k = 1, 10, 40), against which the fitted per-case price is
what the strategies and measurements add.  It prints the prices in microseconds
and, for each claim, the microseconds of CPU per unit with the constants in kpverify.work and with the
measured ones.
With good constants the per-claim ratios sit near 1 (one unit, one microsecond) whatever the claim.

Run:  python bench/bench_work_units.py [--cases 120] [--claims KEY ...]
"""

from __future__ import annotations

import argparse
import gc
import time

import numpy as np


def counts_of(by_kind: dict, prices: dict) -> dict:
    return {k: (units / prices[k] if prices.get(k) else 0.0) for k, units in by_kind.items()}


def _cpu_per_call(fn, repeat: int) -> float:
    fn()
    t0 = time.process_time()
    for _ in range(repeat):
        fn()
    return (time.process_time() - t0) / repeat * 1e6


def measure_solver_prices() -> dict:
    """Microseconds per closed-form evaluation (per-solve Python included), dense point and Euler step."""
    from kpverify import work
    from kpverify.operators import MSMAModel
    from kpverify.signals import Sine
    from kpverify.solvers import solve

    op, r = MSMAModel(), Sine.paper_fig5(1.0)
    n50 = solve(op, r, K=10, u0=0.0, t_end=50.0).nfev
    per_eval = _cpu_per_call(lambda: solve(op, r, K=10, u0=0.0, t_end=50.0), 60) / n50
    sol = solve(op, r, K=10, u0=0.0, t_end=5.0)
    ts = np.linspace(0.0, 5.0, 4001)
    per_point = _cpu_per_call(lambda: sol.at(ts), 300) / ts.size
    steps = solve(op, r, K=10, u0=0.0, t_end=0.2, method="euler", dt=1e-6).nfev
    per_step = _cpu_per_call(lambda: solve(op, r, K=10, u0=0.0, t_end=0.2, method="euler", dt=1e-6), 5) / steps
    return {work.REFERENCE: per_eval, work.DENSE: per_point, work.EULER: per_step}


def python_loop_prices() -> list:
    """(name, us per charged unit of a solve, us per dense point, units charged per dense point)."""
    from kpverify.curves import PiecewiseLinear, TanhCurve
    from kpverify.operators import GeneralizedPlay, MSMAModel
    from kpverify.signals import PiecewiseLinearSignal, SaturatingBurst, SineTrain
    from kpverify.solvers import solve
    from kpverify.work import WorkMeter

    tanh = GeneralizedPlay(TanhCurve(0.0, 3.0, -0.4, 0.8), TanhCurve(0.0, 3.0, 0.6, 0.8))
    flat = GeneralizedPlay(PiecewiseLinear([-6, -5, 5, 6], [0, 1, 1, 2]), PiecewiseLinear([-6, 8, 9], [0, 1, 2]))
    train = SineTrain(1.0, 0.5, 1.0, 0.5, 0.5, 1)
    cases = [("tanh play, piecewise-linear r", tanh, PiecewiseLinearSignal([0.0, 0.7, 1.3, 2.0, 3.1],
                                                                         [0.5, 2.6, 0.3, 2.9, 1.2]), 7.0, -0.3, 0.5, 3.1),
             ("tanh play, sine train", tanh, train, 4.0, 0.0, None, train.piece_start(20)),
             ("PL play, sine train", flat, train, 4.0, -4.0, 1.0, train.piece_start(40)),
             ("PL play, Fig. 4 burst", flat, SaturatingBurst.paper_fig4(), 10.0, 0.0, None, 2.0),
             ("MSMA, Fig. 4 burst", MSMAModel(), SaturatingBurst.paper_fig4(), 10.0, 0.0, None, 2.0)]
    out = []
    for name, op, r, K, u0, w0, T in cases:
        with WorkMeter() as m:
            sol = solve(op, r, K=K, u0=u0, w0=w0, t_end=T)
        per_solve = _cpu_per_call(lambda: solve(op, r, K=K, u0=u0, w0=w0, t_end=T), 3)
        ts = np.linspace(0.0, T, 4001)
        with WorkMeter() as md:
            sol.at(ts)
        per_point = _cpu_per_call(lambda: sol.at(ts), 1) / ts.size
        out.append((name, per_solve / max(m.units, 1e-9), per_point, md.units / ts.size))
    return out


def hypothesis_floor(k: int, n: int = 2000) -> float:
    """Milliseconds of CPU per case Hypothesis spends drawing k floats for a test that does nothing."""
    from hypothesis import HealthCheck, Phase, given, seed, settings
    from hypothesis import strategies as st

    @seed(1)
    @settings(max_examples=n, database=None, deadline=None, suppress_health_check=list(HealthCheck),
              phases=[Phase.generate])
    @given(st.tuples(*[st.floats(-5.0, 5.0)] * k))
    def nothing(x):
        pass

    t0 = time.process_time()
    nothing()
    return (time.process_time() - t0) / n * 1e3


def main(argv=None) -> int:
    from hypothesis import Phase
    from scipy.optimize import nnls

    from kpverify import engine, work
    from kpverify.audit.running import claim_seed
    from kpverify.claims import CLAIMS

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cases", type=int, default=120)
    ap.add_argument("--claims", nargs="*", default=None)
    ap.add_argument("--seed", type=int, default=1)
    args = ap.parse_args(argv)
    keys = args.claims or list(CLAIMS)

    # the units of each kind are a count times the kind's constant (no budget: the constants do not steer
    # the search, only the per-case cap, a little)
    prices = {work.REFERENCE: work.REFERENCE_EVAL, work.PYTHON: 1.0, work.DENSE: work.DENSE_POINT,
              work.PYTHON_DENSE: work.PYTHON_DENSE_POINT, work.EULER: work.EULER_STEP, work.DRAWS: work.DRAW,
              work.CASES: work.CASE}
    current = dict(prices, **{work.PYTHON: 1.0})
    kinds = list(prices)
    solver_prices = measure_solver_prices()
    print("solver prices measured apart (microseconds): " +
          ", ".join(f"{k} {v:.4f}" for k, v in solver_prices.items()), flush=True)
    rows = []
    cap = engine.CASE_CAP_SHARE * engine.PROFILES["default"]["work_budget"]
    engine.run_claim(CLAIMS[keys[0]], max_examples=5, seed=0, prove=False)  # compile the kernels
    for key in keys:
        claim = CLAIMS[key]
        meter = work.WorkMeter()
        gc.collect()
        cpu = time.process_time()
        with meter:
            res = engine.run_claim(claim, max_examples=args.cases, seed=claim_seed(args.seed, key), prove=False,
                                   phases=[Phase.generate], case_cap=cap)
        cpu = time.process_time() - cpu
        counts = counts_of(meter.by_kind, prices)
        rows.append((key, res.cases, cpu, counts))
        print(f"  {key:55s} {res.cases:4d} cases {cpu:6.2f} s", flush=True)

    a = np.array([[r[3].get(k, 0.0) for k in kinds] for r in rows])
    b = np.array([r[2] * 1e6 for r in rows])
    fixed = np.array([solver_prices.get(k, 0.0) for k in kinds])
    free = [i for i, k in enumerate(kinds) if k not in solver_prices]
    rest = b - a @ fixed
    scale = np.maximum(a[:, free].max(axis=0), 1.0)  # columns of comparable size for the solver
    sol, _ = nnls(a[:, free] / scale, rest)
    fitted = fixed.copy()
    fitted[free] = sol / scale
    pred = a @ fitted
    r2 = 1.0 - float(np.sum((b - pred) ** 2) / np.sum((b - b.mean()) ** 2))
    print(f"\nprices (microseconds per count; the Python ones fitted, R^2 = {r2:.3f} over {len(rows)} claims):")
    for k, c in zip(kinds, fitted):
        how = "measured" if k in solver_prices else "fitted"
        print(f"  {k:20s} {how:8s} {c:10.4f}   kpverify.work {current[k]:10.4f}")
    cur = np.array([current[k] for k in kinds])
    ratios_cur = b / np.maximum(a @ cur, 1e-9)
    ratios_fit = b / np.maximum(pred, 1e-9)
    print(f"\n{'claim':55s} {'cases':>5} {'CPU s':>6} {'us/unit now':>11} {'fitted':>7}")
    for (key, n, cpu, _), rc, rf in zip(rows, ratios_cur, ratios_fit):
        print(f"{key:55s} {n:5d} {cpu:6.2f} {rc:11.2f} {rf:7.2f}")
    for name, r in (("now", ratios_cur), ("fitted", ratios_fit)):
        print(f"us per unit, {name}: median {np.median(r):.2f}, 10-90% {np.percentile(r, 10):.2f}-"
              f"{np.percentile(r, 90):.2f}, max/min {r.max() / r.min():.1f}")
    print("\nthe Python loop, its declared prices against CPU:")
    for name, solve_ratio, per_point, charged in python_loop_prices():
        print(f"  {name:32s} solve {solve_ratio:5.2f} us per unit; dense output {per_point:8.2f} us per point, "
              f"charged {charged:g} ({per_point / charged:.2g} us per unit)")
    floor = {k: hypothesis_floor(k) for k in (1, 10, 40)}
    print("Hypothesis alone, a case of k floats and a test that does nothing: " +
          ", ".join(f"k = {k}: {v:.2f} ms" for k, v in floor.items()) +
          f" (about {(floor[40] - floor[1]) / 39 * 1e3:.0f} us a choice)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
