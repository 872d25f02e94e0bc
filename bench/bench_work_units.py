"""Benchmark: calibration of the work units (kpverify.work) against CPU time, claim by claim (issue #14).

A search budget is counted in work units so that it does not depend on the machine; it stands for CPU time
only if every kind of cost is charged at its CPU price.  This runs every claim's search (generate phase,
``--cases`` cases, no budget but the default profile's per-case cap, no proof), records the CPU time and the units of each kind
(``WorkMeter.by_kind``) and turns the units into counts (evaluations, dense points, Euler steps, draws,
cases).  The solvers' prices are measured apart, on the MSMA model under the Fig. 5 input (a solve of 50
periods: the price per closed-form evaluation, the Python of the solve included; dense output at 4001
points; forward Euler steps); the Python prices (per draw and measured case, the Python loop's) are then
fitted to what CPU time is left (non-negative least squares; a draw and its case come together, so only
their sum is determined).  Then the reference solver's Python loop (smooth or callable curves, the sine
train, the Fig. 4 burst): each signal's prices (an evaluation, a closed form, an enclosure of r';
``Signal.work_prices``) measured apart, the loop's own prices (per event, per element, per smooth piece
and right-hand side, per evaluation of e) fitted to the CPU time of every Python-loop solve of the
claims' searches, and its dense output per point.  Then the proof checker's price per bracket of its event
search, on the committed counterexamples.  Last, the floor of any case: Hypothesis's own cost of drawing a flat tuple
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
    from kpverify.solvers.euler import work_units as euler_work_units

    op, r = MSMAModel(), Sine.paper_fig5(1.0)
    n50 = solve(op, r, K=10, u0=0.0, t_end=50.0).nfev
    per_eval = _cpu_per_call(lambda: solve(op, r, K=10, u0=0.0, t_end=50.0), 60) / n50
    sol = solve(op, r, K=10, u0=0.0, t_end=5.0)
    ts = np.linspace(0.0, 5.0, 4001)
    per_point = _cpu_per_call(lambda: sol.at(ts), 300) / ts.size
    steps = solve(op, r, K=10, u0=0.0, t_end=0.2, method="euler", dt=1e-6).nfev
    per_step = _cpu_per_call(lambda: solve(op, r, K=10, u0=0.0, t_end=0.2, method="euler", dt=1e-6), 5) / steps
    # the Python loop, per unit it is charged (solvers.euler.work_units): a stop and three plays of a callable curve
    python_euler = []
    for name, slow in python_euler_operators().items():
        steps = solve(slow, r, K=10, u0=0.0, t_end=0.02, method="euler", dt=1e-6).nfev
        units = euler_work_units(slow, steps)[0]
        cpu = _cpu_per_call(lambda: solve(slow, r, K=10, u0=0.0, t_end=0.02, method="euler", dt=1e-6), 3)
        python_euler.append(cpu / units)
        print(f"the Python Euler loop, {name}: {cpu / steps:.2f} us a step, charged {units / steps:.2f} units "
              f"({cpu / units:.2f} us per unit)", flush=True)
    return {work.REFERENCE: per_eval, work.DENSE: per_point, work.EULER: per_step,
            work.PYTHON_EULER: float(np.mean(python_euler))}


def python_euler_operators():
    """Operators the compiled Euler does not cover, by name: a stop, one and three plays of callable curves."""
    from kpverify.curves import CallableCurve
    from kpverify.operators import ParallelPlays
    from kpverify.operators.generalized_play import GeneralizedPlay
    from kpverify.operators.stop import Stop

    def play(a):
        return GeneralizedPlay(CallableCurve(lambda x, a=a: x + a, lipschitz=1.0),
                               CallableCurve(lambda x, a=a: x - a, lipschitz=1.0))

    return {"stop": Stop(0.5), "callable play": play(0.2),
            "3 callable plays": ParallelPlays([play(0.1), play(0.3), play(0.6)], [0.3, 0.3, 0.4])}


SIGNALS = ("constant", "step", "piecewise-linear", "sine", "sine train", "Fig. 4 burst", "callable")


def _signal(name: str):
    from kpverify import signals as S

    return {"constant": lambda: S.Constant(0.7), "step": lambda: S.Step(0.2, 1.1, 0.5),
            "piecewise-linear": lambda: S.PiecewiseLinearSignal([0.0, 0.7, 1.3, 2.0, 3.1], [0.5, 2.6, 0.3, 2.9, 1.2]),
            "sine": lambda: S.Sine.paper_fig5(1.0), "sine train": lambda: S.SineTrain(1.0, 0.5, 1.0, 0.5, 0.5, 1),
            "Fig. 4 burst": S.SaturatingBurst.paper_fig4,
            "callable": lambda: S.CallableSignal(lambda t: np.sin(t) + 0.3 * np.cos(3 * t), lipschitz=2.0)}[name]()


def signal_prices_measured() -> list:
    """(name, measured (evaluation, exp_integral, derivative_bounds) in us, declared ``work_prices``): on 2000
    random windows of mean length 0.05 in [0, 3] (the train: its first 10 pieces) and decay rates in [0, 50]."""
    from kpverify.work import signal_prices

    rng = np.random.default_rng(0)
    out = []
    for name in SIGNALS:
        r = _signal(name)
        horizon = r.piece_start(10) if name == "sine train" else 3.0
        a = rng.uniform(0.0, horizon, 2000)
        b = np.minimum(a + rng.exponential(0.05, 2000), horizon + 1.0)
        lam = rng.uniform(0.0, 50.0, 2000)
        n = 200 if name in ("Fig. 4 burst", "callable") else 2000
        it = iter(range(10 ** 9))
        ev = _cpu_per_call(lambda: r(float(a[next(it) % 2000])), 2000)
        ex = _cpu_per_call(lambda: r.exp_integral(float(a[(i := next(it) % 2000)]), float(b[i]), float(lam[i])), n)
        db = _cpu_per_call(lambda: r.derivative_bounds(float(a[(i := next(it) % 2000)]), float(b[i])), n)
        out.append((name, (ev, ex, db), signal_prices(r)))
    return out


class PythonLoopLog:
    """Times every solve of the reference solver's Python loop while active: (claim, CPU us, counts, signal
    prices) per solve, for the fit of the loop's own prices (``kpverify.work.PY_*``)."""

    def __init__(self):
        self.rows: list = []
        self.claim = None

    def __enter__(self):
        from kpverify.solvers import reference
        from kpverify.work import signal_prices

        self._orig = orig = reference.ReferenceSolver._run_python
        log = self

        def timed(solver, *args):
            t0 = time.process_time()
            sol = orig(solver, *args)
            cpu = (time.process_time() - t0) * 1e6
            log.rows.append((log.claim, cpu, sol.work_counts, signal_prices(solver.r), type(solver.r).__name__))
            return sol

        reference.ReferenceSolver._run_python = timed
        return self

    def __exit__(self, *exc):
        from kpverify.solvers import reference

        reference.ReferenceSolver._run_python = self._orig
        return False


#: the Python loop's own prices (kpverify.work) and the counts they multiply
LOOP_PRICES = ("PY_EVENT", "PY_SMOOTH_PIECE", "PY_SMOOTH_RHS", "PY_G", "PY_SMOOTH_PIECE_COMPILED",
               "PY_SMOOTH_RHS_COMPILED", "PY_G_COMPILED")


def _loop_features(counts: dict, prices: tuple) -> tuple[list, float]:
    """(the counts multiplying LOOP_PRICES, the units of the signal's own prices)."""
    p_eval, p_exp, p_bounds = prices
    x = [counts["events"] * counts["elements"], counts["smooth_pieces"], counts["smooth_rhs"], counts["g"],
         counts["smooth_pieces_compiled"], counts["smooth_rhs_compiled"], counts["g_compiled"]]
    signal = (p_eval * (counts["smooth_rhs"] + counts["g"]) + p_exp * counts["linear_evals"]
              + p_bounds * counts["bounds"])
    return x, signal


def fit_python_loop(rows: list) -> dict:
    """Least-squares fit (non-negative, relative errors) of LOOP_PRICES to the logged solves' CPU, the
    signals' prices fixed at their declared values; the measured and charged CPU per claim."""
    from scipy.optimize import nnls

    from kpverify import work

    feats = [_loop_features(c, p) for _, _, c, p, _ in rows]
    a = np.array([f[0] for f in feats], dtype=float)
    sig = np.array([f[1] for f in feats])
    cpu = np.array([r[1] for r in rows])
    wgt = 1.0 / np.sqrt(cpu + 50.0)
    scale = np.maximum(a.max(axis=0), 1.0)
    sol, _ = nnls(a / scale * wgt[:, None], (cpu - sig) * wgt)
    fitted = sol / scale
    declared = np.array([getattr(work, k) for k in LOOP_PRICES])
    per_claim = {}
    for (claim, c, counts, prices, _), row, s in zip(rows, a, sig):
        e = per_claim.setdefault(claim, [0, 0.0, 0.0, 0.0])
        e[0] += 1
        e[1] += c
        e[2] += row @ declared + s
        e[3] += row @ fitted + s
    pred = a @ fitted + sig
    r2 = 1.0 - float(np.sum((cpu - pred) ** 2) / np.sum((cpu - cpu.mean()) ** 2))
    # each signal's closed-form and enclosure prices in the solver's own windows (the loop's prices fitted)
    in_situ = {}
    for name in sorted({r[4] for r in rows}):
        idx = [i for i, r in enumerate(rows) if r[4] == name]
        cols = np.array([[rows[i][2]["linear_evals"], rows[i][2]["bounds"]] for i in idx], dtype=float)
        if len(idx) < 10 or not cols.any(axis=0).all():
            continue
        p_eval, p_exp, p_bounds = rows[idx[0]][3]
        rest = cpu[idx] - a[idx] @ fitted - sig[idx] + cols @ np.array([p_exp, p_bounds])
        sol_s, _ = nnls(cols * wgt[idx, None], rest * wgt[idx])
        in_situ[name] = (len(idx), sol_s, (p_exp, p_bounds))
    return {"fitted": dict(zip(LOOP_PRICES, fitted)), "declared": dict(zip(LOOP_PRICES, declared)),
            "r2": r2, "per_claim": per_claim, "solves": len(rows), "in_situ": in_situ}


def python_dense_prices() -> list:
    """(name, us per dense point, units charged per point) of the Python loop's dense output at 4001 points."""
    from kpverify.curves import PiecewiseLinear, TanhCurve
    from kpverify.operators import GeneralizedPlay
    from kpverify.solvers import solve
    from kpverify.work import WorkMeter

    tanh = GeneralizedPlay(TanhCurve(0.0, 3.0, -0.4, 0.8), TanhCurve(0.0, 3.0, 0.6, 0.8))
    flat = GeneralizedPlay(PiecewiseLinear([-6, -5, 5, 6], [0, 1, 1, 2]), PiecewiseLinear([-6, 8, 9], [0, 1, 2]))
    train = _signal("sine train")
    cases = [("tanh play (compiled smooth pieces), sine", tanh, _signal("sine"), 10.0, 0.0, None, 5.0),
             ("tanh play (scipy smooth pieces), Fig. 4 burst", tanh, _signal("Fig. 4 burst"), 10.0, 0.0, None, 2.0),
             ("PL play, sine train", flat, train, 4.0, -4.0, 1.0, train.piece_start(40)),
             ("PL play, Fig. 4 burst", flat, _signal("Fig. 4 burst"), 10.0, 0.0, None, 2.0)]
    out = []
    for name, op, r, K, u0, w0, T in cases:
        sol = solve(op, r, K=K, u0=u0, w0=w0, t_end=T)
        ts = np.linspace(0.0, T, 4001)
        with WorkMeter() as md:
            sol.at(ts)
        per_point = _cpu_per_call(lambda: sol.at(ts), 1) / ts.size
        out.append((name, per_point, md.units / ts.size))
    return out


def proof_bracket_price() -> tuple[float, int, int]:
    """(us of CPU per bracket, runs, brackets) of the proof checker's flows on the committed counterexamples
    (``kpverify prove`` on reports/counterexamples/*.json): the price ``work.PROOF_BRACKET`` stands for."""
    import contextlib
    import io
    from pathlib import Path

    from kpverify.cli import main as cli
    from kpverify.proofs import flow

    rows, orig = [], flow.Flow._run

    def timed(self):
        t0 = time.process_time()
        try:
            return orig(self)
        finally:
            rows.append((time.process_time() - t0, self.calls))

    flow.Flow._run = timed
    try:
        for path in sorted((Path(__file__).resolve().parents[1] / "reports" / "counterexamples").glob("*.json")):
            with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(io.StringIO()):
                cli(["prove", str(path)])
    finally:
        flow.Flow._run = orig
    cpu, brackets = sum(r[0] for r in rows), sum(r[1] for r in rows)
    return cpu * 1e6 / max(brackets, 1), len(rows), brackets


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
              work.PYTHON_DENSE: 1.0, work.EULER: work.EULER_STEP, work.PYTHON_EULER: 1.0, work.DRAWS: work.DRAW,
              work.CASES: work.CASE,
              work.PROOF: work.PROOF_BRACKET}
    current = dict(prices, **{work.PYTHON: 1.0})
    kinds = list(prices)
    solver_prices = measure_solver_prices()
    print("solver prices measured apart (microseconds): " +
          ", ".join(f"{k} {v:.4f}" for k, v in solver_prices.items()), flush=True)
    rows = []
    cap = engine.CASE_CAP_SHARE * engine.PROFILES["default"]["work_budget"]
    engine.run_claim(CLAIMS[keys[0]], max_examples=5, seed=0, prove=False)  # compile the kernels
    with PythonLoopLog() as loop_log:
        for key in keys:
            loop_log.claim = key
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
    print("\nthe signals' prices for the Python loop (us per call, measured / declared in Signal.work_prices):")
    for name, measured, declared in signal_prices_measured():
        print(f"  {name:18s} " + "  ".join(f"{what} {m:7.1f} / {d:g}" for what, m, d in
                                           zip(("r(t)", "exp_integral", "derivative_bounds"), measured, declared)))
    if loop_log.rows:
        fit = fit_python_loop(loop_log.rows)
        print(f"\nthe Python loop's own prices (us), fitted to {fit['solves']} solves of the claims above "
              f"(R^2 = {fit['r2']:.3f}) / declared in kpverify.work:")
        print("  " + ", ".join(f"{k} {fit['fitted'][k]:.1f} / {fit['declared'][k]:g}" for k in LOOP_PRICES))
        print("  the signals' closed form and enclosure of r' in the solver's windows (fitted / declared, us):")
        for name, (n, (p_exp, p_bounds), declared) in fit["in_situ"].items():
            print(f"    {name:22s} {n:5d} solves: exp_integral {p_exp:7.1f} / {declared[0]:g}, "
                  f"derivative_bounds {p_bounds:7.1f} / {declared[1]:g}")
        print(f"  {'claim':55s} {'solves':>6} {'CPU ms':>8} {'us/unit declared':>16} {'fitted':>7}")
        for key, (n, cpu, units, pred) in fit["per_claim"].items():
            print(f"  {key:55s} {n:6d} {cpu / 1e3:8.1f} {cpu / max(units, 1e-9):16.2f} {cpu / max(pred, 1e-9):7.2f}")
    print("\nthe Python loop's dense output at 4001 points:")
    for name, per_point, charged in python_dense_prices():
        print(f"  {name:34s} {per_point:8.2f} us per point, charged {charged:.3g} "
              f"({per_point / charged:.2f} us per unit)")
    per_bracket, runs, brackets = proof_bracket_price()
    print(f"\nthe proof checker on the committed counterexamples: {per_bracket:.1f} us per bracket ({runs} flows, "
          f"{brackets} brackets; work.PROOF_BRACKET {work.PROOF_BRACKET:g})")
    floor = {k: hypothesis_floor(k) for k in (1, 10, 40)}
    print("Hypothesis alone, a case of k floats and a test that does nothing: " +
          ", ".join(f"k = {k}: {v:.2f} ms" for k, v in floor.items()) +
          f" (about {(floor[40] - floor[1]) / 39 * 1e3:.0f} us a choice)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
