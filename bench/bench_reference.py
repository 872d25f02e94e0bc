"""Benchmark: the compiled reference solver (issue #14) against its Python loop, Euler and LSODA.

All numbers from one run; CPU times are the minimum of ``time.process_time`` over interleaved rounds
(a call shorter than ~10 ms is repeated inside a round and averaged).  Times, not pass/fail: each goal
of issue #14 is printed with whether this run meets it.

1. The paper's Fig. 5 sweep (arXiv:2603.03891, Case 3: r = 1.1 + sin(2 pi f t - pi/2), f in {0.01,
   0.1, 1, 10} Hz, K in {10, 50}, 5 periods, u0 = 0) for a generalized play with saturating 4-knot
   piecewise-linear curves, MSMAModel() and a 30-play Prandtl-Ishlinskii operator: the compiled
   reference solver (warm; the share inside the compiled ``event_loop.run``), its pure-Python loop
   (``ReferenceSolver(..., compiled=False)``), the compiled forward Euler at dt = 1e-6 (a fixed number of
   steps timed per case and extrapolated to t_end / dt) and scipy's LSODA (rtol 1e-10, atol 1e-12) on the
   current branch with a terminal turning-point event.  Accuracy of each against the independent
   40-digit solver (tests/highprec) at 1 and 10 Hz, K = 10 and 50.
2. Cold start: a fresh process with an empty NUMBA_CACHE_DIR (compile), a second one loading that
   cache, and warm; ``python -X importtime -c "import kpverify"`` and ``kpverify --help``.
3. Scaling of the compiled solver in the horizon, frequency, number of plays and knots per curve,
   with least-squares exponents on log-log axes.
4. Dense output ``Solution.at`` on 4001 and 100001 points, compiled against the Python loop.

Run:  python bench/bench_reference.py [--quick] [--json out.json] [--no-cold]
"""

from __future__ import annotations

import argparse
import inspect
import json
import math
import os
import platform
import re
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "tests"))

import numpy as np  # noqa: E402

from kpverify import GeneralizedPlay, MSMAModel, PiecewiseLinear  # noqa: E402
from kpverify.operators.parallel import PrandtlIshlinskii  # noqa: E402
from kpverify.signals import Sine  # noqa: E402
from kpverify.solvers import solve  # noqa: E402
from kpverify.solvers.euler import scalar_curve  # noqa: E402
from kpverify.solvers.reference import ReferenceSolver  # noqa: E402

HZ = (0.01, 0.1, 1.0, 10.0)
GAINS = (10.0, 50.0)
PERIODS = 5
DT = 1e-6
RTOL, ATOL = 1e-10, 1e-12
GOAL_SWEEP_S = 2e-3
GOAL_EVENT_S = {"play-PL": 3e-6, "MSMA": 3e-6, "PI-30": 10e-6}
#: the issue sets the 2 ms sweep goal for the PL generalized play and the MSMA model only
SWEEP_GOAL_MODELS = ("play-PL", "MSMA")
GOAL_DENSE_S = 1e-6


# --------------------------------------------------------------------------------------------------
# operators and cases
# --------------------------------------------------------------------------------------------------
def pl_play() -> GeneralizedPlay:
    """A generalized play with saturating 4-knot curves (constant beyond the knots) covering r in [0.1, 2.1]."""
    left = PiecewiseLinear([-1.0, 0.0, 1.5, 3.0], [0.0, 0.8, 1.9, 2.5])
    right = PiecewiseLinear([0.0, 1.0, 2.5, 4.0], [0.0, 0.5, 1.6, 2.5])
    return GeneralizedPlay(left, right)


def pi_operator(m: int) -> PrandtlIshlinskii:
    """m plays of widths 0.05..1.5, weights 1/m, linear part 0.1 u (as bench/bench_solvers.py)."""
    return PrandtlIshlinskii(np.linspace(0.05, 1.5, m), np.full(m, 1.0 / m), 0.1)


def knot_play(n: int) -> GeneralizedPlay:
    """A play whose curves f(u -+ 0.5), f(v) = 2.5 (1 - exp(-v / 1.5)), are sampled at n knots on [0, 6]."""
    v = np.linspace(0.0, 6.0, n)
    f = 2.5 * (1.0 - np.exp(-v / 1.5))
    return GeneralizedPlay(PiecewiseLinear(v - 0.5, f), PiecewiseLinear(v + 0.5, f))


def operators() -> dict:
    return {"play-PL": pl_play(), "MSMA": MSMAModel(), "PI-30": pi_operator(30)}


def sweep_cases():
    return [(hz, K, PERIODS / hz) for hz in HZ for K in GAINS]


def n_turns(events) -> int:
    table = getattr(events, "table", None)
    if table is not None:
        return int(np.sum(table[:, 1] == 0))
    return sum(1 for e in events if e.kind == "turn")


# --------------------------------------------------------------------------------------------------
# timing: minimum CPU per call over interleaved rounds; the compiled kernel's own share
# --------------------------------------------------------------------------------------------------
class KernelClock:
    """Wraps ``event_loop.run`` to add up the CPU time spent inside the compiled loop."""

    def __init__(self):
        from kpverify.solvers import event_loop

        self.module, self.inner, self.total = event_loop, event_loop.run, 0.0
        clock = self

        def run(*args):
            c0 = time.process_time()
            try:
                return clock.inner(*args)
            finally:
                clock.total += time.process_time() - c0

        self.wrapper = run
        self.install()

    def install(self):
        self.module.run = self.wrapper

    def restore(self):
        self.module.run = self.inner


def timed(fns: dict, rounds: int, min_s: float, kernel: KernelClock | None = None, seed: dict | None = None) -> dict:
    """{key: (min CPU per call, kernel CPU per call in that round)}; rounds interleave all keys.

    ``seed``: CPU per call already measured (a first round) for some keys."""
    reps = {}
    for key, fn in fns.items():  # calibration (and warm-up) call; none for slow calls (min_s <= 0)
        if min_s <= 0:
            reps[key] = 1
            continue
        c0 = time.process_time()
        fn()
        c = time.process_time() - c0
        reps[key] = max(1, min(10_000, int(math.ceil(min_s / max(c, 1e-6)))))
    best = {key: (math.inf, math.nan) for key in fns}
    best.update(seed or {})
    for _ in range(rounds):
        for key, fn in fns.items():
            k0 = kernel.total if kernel else 0.0
            c0 = time.process_time()
            for _ in range(reps[key]):
                fn()
            c = (time.process_time() - c0) / reps[key]
            k = ((kernel.total - k0) / reps[key]) if kernel else math.nan
            if c < best[key][0]:
                best[key] = (c, k)
    return best


def exponent(x, y) -> float:
    x, y = np.asarray(x, float), np.asarray(y, float)
    ok = (x > 0) & (y > 0) & np.isfinite(y)
    return float(np.polyfit(np.log(x[ok]), np.log(y[ok]), 1)[0]) if ok.sum() >= 2 else math.nan


def verdict(value: float, goal: float) -> str:
    return f"{'met' if value <= goal else 'MISSED'} ({value / goal:.2f}x the goal)"


# --------------------------------------------------------------------------------------------------
# the comparison methods
# --------------------------------------------------------------------------------------------------
def compiled_solve(op, r, K, t_end):
    return solve(op, r, K=K, u0=0.0, t_end=t_end)


def python_solve(op, r, K, t_end):
    return ReferenceSolver(op, r, K, compiled=False).run(0.0, None, t_end)


def euler_solve(op, r, K, t_end):
    return solve(op, r, K=K, u0=0.0, t_end=t_end, method="euler", dt=DT)


def euler_timer(op, r, K, t_end, steps):
    """A call of ``steps`` Euler steps storing every n-th point as the whole case (n = t_end/dt) would
    (solve_euler stores at most ~200000 points), so that the time extrapolates to t_end / dt steps."""
    try:
        from kpverify.solvers.euler import solve_euler

        takes_stride = "store_every" in inspect.signature(solve_euler).parameters
    except ImportError:
        takes_stride = False
    if not takes_stride:
        return lambda: euler_solve(op, r, K, steps * DT)
    every = max(1, int(math.ceil(t_end / DT - 1e-9)) // 200_000)
    return lambda: solve_euler(op, r, K, 0.0, None, steps * DT, DT, store_every=every)


def euler_compiled_covers(op) -> bool | None:
    try:
        from kpverify.solvers.euler import kernel_plan
    except ImportError:
        return None
    return kernel_plan(op) is not None


def _fast_signal(r):
    if type(r) is Sine:
        off, amp, om, ph = r.offset, r.amplitude, r.omega, r.phase
        return lambda t: off + amp * math.sin(om * t + ph)
    return lambda t: float(r(t))


def lsoda_solve(op, r, K, t_end, dense=False, max_events=1_000_000):
    """scipy LSODA on u' = K (r - b(u)), b = op.branch(state, u, d); terminal event at d (r - b(u)) = 0
    crossing downwards (a turning point), restarted there with the state ``op.advance``d and d = -d.

    Returns (turns, nfev, segments); segments [(t_a, t_b, dense interpolant)] when ``dense``."""
    from scipy.integrate import solve_ivp

    rf = _fast_signal(r)
    state = op.initial_state(0.0, None)
    t, u = 0.0, 0.0
    e = rf(t) - float(op.output(state, u))
    d = 1 if e > 0 else -1 if e < 0 else (1 if float(r.derivative(0.0)) >= 0 else -1)
    turns, nfev, segs = 0, 0, []
    while t < t_end:
        b = scalar_curve(op.branch(state, u, d))  # float -> float, bisect (the Euler loop's evaluator)

        def rhs(tt, y, b=b):
            return [K * (rf(tt) - b(y[0]))]

        def event(tt, y, b=b, d=d):
            return d * (rf(tt) - b(y[0]))

        event.terminal, event.direction = True, -1
        sol = solve_ivp(rhs, (t, t_end), [u], method="LSODA", rtol=RTOL, atol=ATOL, events=event,
                        dense_output=dense)
        nfev += sol.nfev
        if sol.status == 1:
            t_new, u_new = float(sol.t_events[0][0]), float(sol.y_events[0][0][0])
        elif sol.status == 0:
            t_new, u_new = float(sol.t[-1]), float(sol.y[0, -1])
        else:
            raise RuntimeError(f"LSODA failed at t = {t:g}: {sol.message}")
        if dense:
            segs.append((t, t_new, sol.sol))
        state = op.advance(state, u, u_new)
        if sol.status == 1:
            if not t_new > t:
                raise RuntimeError(f"LSODA made no progress at t = {t:g}")
            d, turns = -d, turns + 1
            if turns > max_events:
                raise RuntimeError(f"more than {max_events} LSODA restarts")
        t, u = t_new, u_new
    return turns, nfev, segs


def lsoda_at(segs, times):
    out = np.empty(times.size)
    starts = np.array([s[0] for s in segs])
    idx = np.clip(np.searchsorted(starts, times, side="right") - 1, 0, len(segs) - 1)
    for k, (tt, i) in enumerate(zip(times, idx)):
        t_a, t_b, sol = segs[i]
        out[k] = float(sol(min(max(tt, t_a), t_b))[0])
    return out


# --------------------------------------------------------------------------------------------------
# 1. the Fig. 5 sweep
# --------------------------------------------------------------------------------------------------
def fig5_sweep(ops, rounds, min_s, euler_steps, kernel, slow_rounds):
    cases = sweep_cases()
    fast, slow, info, seed = {}, {}, {}, {}
    for name, op in ops.items():
        for hz, K, t_end in cases:
            r = Sine.paper_fig5(hz)
            fast[(name, "compiled", hz, K)] = lambda op=op, r=r, K=K, t=t_end: compiled_solve(op, r, K, t)
            fast[(name, "euler", hz, K)] = euler_timer(op, r, K, t_end, euler_steps)
            slow[(name, "python", hz, K)] = lambda op=op, r=r, K=K, t=t_end: python_solve(op, r, K, t)
            slow[(name, "lsoda", hz, K)] = lambda op=op, r=r, K=K, t=t_end: lsoda_solve(op, r, K, t)
            sc = compiled_solve(op, r, K, t_end)
            c0 = time.process_time()
            sp = python_solve(op, r, K, t_end)
            c1 = time.process_time()
            turns, nfev, _ = lsoda_solve(op, r, K, t_end)
            c2 = time.process_time()
            seed[(name, "python", hz, K)], seed[(name, "lsoda", hz, K)] = (c1 - c0, math.nan), (c2 - c1, math.nan)
            info[(name, hz, K)] = {"events": len(sc.events), "turns": n_turns(sc.events), "nfev": sc.nfev,
                                   "events_python": len(sp.events), "turns_python": n_turns(sp.events),
                                   "turns_lsoda": turns, "nfev_lsoda": nfev,
                                   "error_estimate": float(sc.error_estimate)}
    t_fast = timed(fast, rounds, min_s, kernel)
    t_slow = timed(slow, slow_rounds - 1, 0.0, seed=seed)  # the first round: the pass above
    out = {}
    for name in ops:
        rows = []
        for hz, K, t_end in cases:
            c, k = t_fast[(name, "compiled", hz, K)]
            e_step = t_fast[(name, "euler", hz, K)][0] / euler_steps
            row = dict(info[(name, hz, K)], hz=hz, K=K, t_end=t_end, compiled_s=c, kernel_s=k,
                       python_s=t_slow[(name, "python", hz, K)][0], lsoda_s=t_slow[(name, "lsoda", hz, K)][0],
                       euler_s_per_step=e_step, euler_steps=t_end / DT, euler_s=e_step * t_end / DT)
            rows.append(row)
        out[name] = rows
    return out


def print_sweep(name, rows, euler_steps, covered):
    print(f"\n[{name}]  (compiled and kernel in ms; the Python loop, LSODA in ms; Euler extrapolated, in s)")
    print(f"{'f[Hz]':>6s} {'K':>3s} {'events':>6s} {'turns':>5s} {'compiled':>9s} {'kernel':>7s} {'us/event':>8s} "
          f"{'nfev/ev':>7s} {'py events':>9s} {'python':>8s} {'LSODA':>8s} {'turns':>5s} {'nfev':>6s} {'Euler[s]':>9s}")
    for w in rows:
        print(f"{w['hz']:6g} {w['K']:3g} {w['events']:6d} {w['turns']:5d} {1e3 * w['compiled_s']:9.3f} "
              f"{1e3 * w['kernel_s']:7.3f} {1e6 * w['compiled_s'] / w['events']:8.2f} {w['nfev'] / w['events']:7.1f} "
              f"{w['events_python']:9d} "
              f"{1e3 * w['python_s']:8.2f} {1e3 * w['lsoda_s']:8.1f} {w['turns_lsoda']:5d} {w['nfev_lsoda']:6d} "
              f"{w['euler_s']:9.3f}")
    tot = {k: sum(w[k] for w in rows)
           for k in ("compiled_s", "kernel_s", "python_s", "lsoda_s", "euler_s", "events", "nfev")}
    ev = tot["events"]
    eul = "compiled kernel" if covered else ("Python loop" if covered is False else "?")
    print(f"sweep total: compiled {1e3 * tot['compiled_s']:.3f} ms ({1e3 * tot['kernel_s']:.3f} ms inside the "
          f"compiled loop, {1e3 * (tot['compiled_s'] - tot['kernel_s']):.3f} ms Python around it), {ev} events, "
          f"{1e6 * tot['compiled_s'] / ev:.2f} us per event ({1e6 * tot['kernel_s'] / ev:.2f} us in the loop), "
          f"{tot['nfev'] / ev:.2f} closed-form evaluations per event")
    print(f"  Python loop {tot['python_s']:.4f} s = {tot['python_s'] / tot['compiled_s']:.1f}x compiled "
          f"({sum(w['events_python'] for w in rows)} events)")
    print(f"  LSODA rtol {RTOL:g} {tot['lsoda_s']:.4f} s = {tot['lsoda_s'] / tot['compiled_s']:.1f}x compiled")
    print(f"  Euler dt {DT:g} ({eul}; {euler_steps} steps timed per case with the full case's storage stride, "
          f"extrapolated to "
          f"{sum(w['euler_steps'] for w in rows):.3g} steps = sum t_end/dt): {tot['euler_s']:.2f} s = "
          f"{tot['euler_s'] / tot['compiled_s']:.0f}x compiled "
          f"({1e9 * tot['euler_s'] / sum(w['euler_steps'] for w in rows):.1f} ns per step)")
    return tot


def profile_compiled(op, kernel, calls=20, top=10):
    """The functions taking the most own time in ``calls`` compiled Fig. 5 sweeps (cProfile, without
    the ``KernelClock`` wrapper)."""
    import cProfile
    import pstats

    cases = [(Sine.paper_fig5(hz), K, t_end) for hz, K, t_end in sweep_cases()]
    kernel.restore()
    pr = cProfile.Profile()
    pr.enable()
    for _ in range(calls):
        for r, K, t_end in cases:
            compiled_solve(op, r, K, t_end)
    pr.disable()
    kernel.install()
    stats = pstats.Stats(pr).stats
    total = sum(v[2] for v in stats.values())
    rows = sorted(stats.items(), key=lambda kv: -kv[1][2])[:top]
    out = []
    for (path, line, func), (_, ncalls, tottime, _, _) in rows:
        parts = Path(path).parts
        where = "/".join(parts[-2:]) if len(parts) >= 2 else path
        if str(path).startswith(str(ROOT)):
            where = Path(path).relative_to(ROOT).as_posix()
        out.append({"function": f"{where}:{line}({func})", "calls_per_sweep": ncalls / calls,
                    "us_per_sweep": 1e6 * tottime / calls, "share": tottime / total})
    return out, 1e6 * total / calls


# --------------------------------------------------------------------------------------------------
# accuracy against the 40-digit solver
# --------------------------------------------------------------------------------------------------
def accuracy(ops, periods, n_grid):
    from highprec import solve_highprec

    rows = []
    for name, op in ops.items():
        for hz in (1.0, 10.0):
            for K in GAINS:
                r, t_end = Sine.paper_fig5(hz), periods / hz
                grid = np.linspace(0.0, t_end, n_grid)
                sc, sp = compiled_solve(op, r, K, t_end), python_solve(op, r, K, t_end)
                _, _, segs = lsoda_solve(op, r, K, t_end, dense=True)
                se = euler_solve(op, r, K, t_end)
                pick = np.unique(np.searchsorted(se.t, grid).clip(0, se.t.size - 1))
                te = se.t[pick]
                times = np.union1d(grid, te)
                c0 = time.process_time()
                hp = solve_highprec(op, r, K=K, u0=0.0, t_end=t_end, times=times)
                c_hp = time.process_time() - c0
                ig, ie = np.searchsorted(times, grid), np.searchsorted(times, te)
                uh, wh = np.asarray(hp.u, float), np.asarray(hp.w, float)
                uc, wc = sc.at(grid)
                up, wp = sp.at(grid)
                ul = lsoda_at(segs, grid)
                row = {"op": name, "hz": hz, "K": K, "t_end": t_end, "points": int(grid.size), "hp_cpu_s": c_hp,
                       "compiled_u": float(np.max(np.abs(uc - uh[ig]))),
                       "compiled_w": float(np.max(np.abs(wc - wh[ig]))),
                       "python_u": float(np.max(np.abs(up - uh[ig]))), "python_w": float(np.max(np.abs(wp - wh[ig]))),
                       "lsoda_u": float(np.max(np.abs(ul - uh[ig]))),
                       "euler_u": float(np.max(np.abs(se.u[pick] - uh[ie]))),
                       "euler_w": float(np.max(np.abs(se.w[pick] - wh[ie]))),
                       "estimate": float(sc.error_estimate)}
                rows.append(row)
    return rows


def print_accuracy(rows, periods, n_grid):
    print(f"\naccuracy against the 40-digit solver (tests/highprec), {periods} period(s), max over {n_grid} "
          f"uniform times (Euler: at its own steps nearest to them), |u - u_hp| (and |w - w_hp|):")
    print(f"{'operator':>8s} {'f':>3s} {'K':>3s} {'compiled u/w':>17s} {'estimate':>8s} {'python u/w':>17s} "
          f"{'LSODA u':>8s} {'Euler u/w':>17s}")
    for w in rows:
        print(f"{w['op']:>8s} {w['hz']:3g} {w['K']:3g} {w['compiled_u']:8.1e}/{w['compiled_w']:8.1e} "
              f"{w['estimate']:8.1e} {w['python_u']:8.1e}/{w['python_w']:8.1e} {w['lsoda_u']:8.1e} "
              f"{w['euler_u']:8.1e}/{w['euler_w']:8.1e}")
    worst = {k: max(w[k] for w in rows) for k in ("compiled_u", "python_u", "lsoda_u", "euler_u")}
    honest = all(max(w["compiled_u"], w["compiled_w"]) <= w["estimate"] for w in rows)
    print(f"worst |u - u_hp|: compiled {worst['compiled_u']:.1e}, Python loop {worst['python_u']:.1e}, "
          f"LSODA {worst['lsoda_u']:.1e}, Euler dt {DT:g} {worst['euler_u']:.1e}; compiled error <= its "
          f"error_estimate in every case: {honest}")
    return worst, honest


# --------------------------------------------------------------------------------------------------
# 2. cold start, import time, CLI
# --------------------------------------------------------------------------------------------------
_COLD = r"""
import json, sys, time
t0, c0 = time.perf_counter(), time.process_time()
import numpy as np
from kpverify import MSMAModel
from kpverify.signals import Sine
from kpverify.solvers import solve
t1, c1 = time.perf_counter(), time.process_time()
numba_at_import = "numba" in sys.modules
op, r, tt = MSMAModel(), Sine.paper_fig5(1.0), np.linspace(0.0, 5.0, 4001)
sol = solve(op, r, K=10.0, u0=0.0, t_end=5.0)
t2, c2 = time.perf_counter(), time.process_time()
sol.at(tt)
t3, c3 = time.perf_counter(), time.process_time()
solve(op, r, K=10.0, u0=0.0, t_end=5.0).at(tt)
t4, c4 = time.perf_counter(), time.process_time()
print(json.dumps({"import_s": t1 - t0, "import_cpu_s": c1 - c0, "solve_s": t2 - t1, "solve_cpu_s": c2 - c1,
                  "dense_s": t3 - t2, "dense_cpu_s": c3 - c2, "again_s": t4 - t3, "again_cpu_s": c4 - c3,
                  "numba_at_import": numba_at_import, "events": len(sol.events)}))
"""


def _env(**extra):
    env = dict(os.environ, **extra)
    env["PYTHONPATH"] = str(ROOT) + (os.pathsep + env["PYTHONPATH"] if env.get("PYTHONPATH") else "")
    return env


def cold_runs():
    out = []
    with tempfile.TemporaryDirectory(prefix="kpverify-numba-cache-") as cache:
        env = _env(NUMBA_CACHE_DIR=cache)
        for _ in range(2):
            p = subprocess.run([sys.executable, "-c", _COLD], env=env, capture_output=True, text=True, check=True,
                               cwd=str(ROOT))
            out.append(json.loads(p.stdout.strip().splitlines()[-1]))
    return out


def import_time(args, runs=3):
    """(min cumulative import time of kpverify [s], min wall [s], numba imported) over ``runs`` processes."""
    best_cum, best_wall, numba = math.inf, math.inf, False
    for _ in range(runs):
        t0 = time.perf_counter()
        p = subprocess.run([sys.executable, "-X", "importtime", *args], env=_env(), capture_output=True, text=True,
                           cwd=str(ROOT))
        wall = time.perf_counter() - t0
        if p.returncode != 0:
            raise RuntimeError(f"{args} failed: {p.stderr[-500:]}")
        cum = math.nan
        for line in p.stderr.splitlines():
            m = re.match(r"import time:\s+(\d+)\s*\|\s*(\d+)\s*\|\s*(\S+)\s*$", line)
            if m and m.group(3) == "kpverify":
                cum = int(m.group(2)) * 1e-6
            if m and m.group(3).split(".")[0] == "numba":
                numba = True
        best_cum, best_wall = min(best_cum, cum), min(best_wall, wall)
    return best_cum, best_wall, numba


def cli_wall(runs=3):
    """min wall of the console script ``kpverify --help`` (if installed) and of ``python -m kpverify --help``."""
    out = {}
    script = shutil.which("kpverify")
    cmds = {"python -m kpverify --help": [sys.executable, "-m", "kpverify", "--help"]}
    if script:
        cmds["kpverify --help"] = [script, "--help"]
    for label, cmd in cmds.items():
        best = math.inf
        for _ in range(runs):
            t0 = time.perf_counter()
            subprocess.run(cmd, env=_env(), capture_output=True, check=True, cwd=str(ROOT))
            best = min(best, time.perf_counter() - t0)
        out[label] = best
    return out


# --------------------------------------------------------------------------------------------------
# 3. scaling
# --------------------------------------------------------------------------------------------------
def scaling(quick, rounds, min_s, kernel):
    msma = MSMAModel()
    horizons = (5, 10, 20, 40, 80) if quick else (5, 20, 80, 320, 1280)
    freqs = (0.1, 0.3, 1.0, 3.0, 10.0)
    plays = (1, 3, 10, 30, 100)
    knots = (5, 20, 100, 500)
    configs = {}
    for p in horizons:
        configs[("horizon [periods, 1 Hz]", p)] = (msma, Sine.paper_fig5(1.0), float(p))
    for f in freqs:
        configs[("frequency [Hz, t_end 10 s]", f)] = (msma, Sine.paper_fig5(f), 10.0)
    for m in plays:
        configs[("plays of a PI [1 Hz, 5 periods]", m)] = (pi_operator(m), Sine.paper_fig5(1.0), 5.0)
    for n in knots:
        configs[("knots per curve [play, 1 Hz, 5 periods]", n)] = (knot_play(n), Sine.paper_fig5(1.0), 5.0)
    K = 10.0
    events = {key: len(compiled_solve(op, r, K, t).events) for key, (op, r, t) in configs.items()}
    fns = {key: (lambda op=op, r=r, t=t: compiled_solve(op, r, K, t)) for key, (op, r, t) in configs.items()}
    t = timed(fns, rounds, min_s, kernel)
    table = {}
    for (group, x), (c, k) in t.items():
        table.setdefault(group, []).append({"x": x, "events": events[(group, x)], "cpu_s": c, "kernel_s": k})
    return table


def print_scaling(table):
    print("\nscaling of the compiled reference solver (MSMAModel() for horizon and frequency; K = 10; CPU per solve)")
    fits = {}
    for group, rows in table.items():
        xs = [w["x"] for w in rows]
        print(f"\n{group:>40s}: " + " ".join(f"{x:>9g}" for x in xs))
        print(f"{'events':>40s}: " + " ".join(f"{w['events']:9d}" for w in rows))
        print(f"{'CPU [ms]':>40s}: " + " ".join(f"{1e3 * w['cpu_s']:9.3f}" for w in rows))
        print(f"{'in the compiled loop [ms]':>40s}: " + " ".join(f"{1e3 * w['kernel_s']:9.3f}" for w in rows))
        print(f"{'us per event':>40s}: " + " ".join(f"{1e6 * w['cpu_s'] / w['events']:9.2f}" for w in rows))
        print(f"{'us per event in the loop':>40s}: "
              + " ".join(f"{1e6 * w['kernel_s'] / w['events']:9.2f}" for w in rows))
        fit = {"cpu": exponent(xs, [w["cpu_s"] for w in rows]), "kernel": exponent(xs, [w["kernel_s"] for w in rows]),
               "events": exponent(xs, [w["events"] for w in rows]),
               "per_event": exponent(xs, [w["cpu_s"] / w["events"] for w in rows]),
               "kernel_per_event": exponent(xs, [w["kernel_s"] / w["events"] for w in rows])}
        fits[group] = fit
        print(f"{'fitted exponents':>40s}: CPU {fit['cpu']:.2f}, in the loop {fit['kernel']:.2f}, events "
              f"{fit['events']:.2f}, CPU per event {fit['per_event']:.2f} (in the loop {fit['kernel_per_event']:.2f})")
    return fits


# --------------------------------------------------------------------------------------------------
# 4. dense output
# --------------------------------------------------------------------------------------------------
def dense_output(ops, rounds, py_rounds, sizes):
    rows = []
    for name, op in ops.items():
        r, K, t_end = Sine.paper_fig5(1.0), 10.0, 5.0
        sc, sp = compiled_solve(op, r, K, t_end), python_solve(op, r, K, t_end)
        for n in sizes:
            tt = np.linspace(0.0, t_end, n)
            t = timed({"compiled": lambda: sc.at(tt)}, rounds, 0.01)
            t.update(timed({"python": lambda: sp.at(tt)}, py_rounds, 0.0))
            diff = float(np.max(np.abs(sc.at(tt)[0] - sp.at(tt)[0])))
            rows.append({"op": name, "points": n, "compiled_s_per_point": t["compiled"][0] / n,
                         "python_s_per_point": t["python"][0] / n, "max_abs_du": diff})
    return rows


# --------------------------------------------------------------------------------------------------
def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="fewer rounds, shorter horizons (< 60 s)")
    ap.add_argument("--no-cold", action="store_true", help="skip the fresh-process cold-start runs")
    ap.add_argument("--json", help="also write the numbers to this file")
    args = ap.parse_args(argv)
    q = args.quick
    rounds, slow_rounds, min_s = (2, 1, 0.003) if q else (5, 3, 0.02)
    euler_steps = 200_000 if q else 500_000
    subprocess_runs = 1 if q else 3
    periods_hp, n_grid = (1, 201) if q else (2, 401)
    dense_sizes = (4001, 100001)
    wall0, cpu0 = time.perf_counter(), time.process_time()
    last = [wall0, cpu0]

    def mark(label):
        w, c = time.perf_counter(), time.process_time()
        print(f"[section {label}: {w - last[0]:.1f} s wall, {c - last[1]:.1f} s CPU]")
        last[:] = [w, c]

    import numba
    import scipy

    load = os.getloadavg() if hasattr(os, "getloadavg") else (math.nan,) * 3
    res = {"python": sys.version.split()[0], "numpy": np.__version__, "scipy": scipy.__version__,
           "numba": numba.__version__, "machine": platform.machine(), "cpus": os.cpu_count(), "loadavg": list(load),
           "quick": q, "rounds": rounds, "slow_rounds": slow_rounds}
    print(f"python {res['python']}, numpy {res['numpy']}, scipy {res['scipy']}, numba {res['numba']}, "
          f"{res['machine']}, {res['cpus']} CPUs, load average {load[0]:.2f}; {'--quick, ' if q else ''}"
          f"CPU = min time.process_time over {rounds} interleaved rounds ({slow_rounds} for the Python loop and "
          f"LSODA), calls under {1e3 * min_s:g} ms repeated within a round")

    ops = operators()
    kernel = KernelClock()
    c0, t0 = time.process_time(), time.perf_counter()
    compiled_solve(ops["MSMA"], Sine.paper_fig5(1.0), 10.0, 5.0)
    first = (time.process_time() - c0, time.perf_counter() - t0)
    print(f"first compiled solve in this process (numba import + load of the cache next to the module, or compile): "
          f"{first[0]:.2f} s CPU, {first[1]:.2f} s wall")
    res["first_call_in_process"] = {"cpu_s": first[0], "wall_s": first[1]}

    # 1. Fig. 5 sweep
    print(f"\n=== 1. Fig. 5 sweep: r = 1.1 + sin(2 pi f t - pi/2), f in {HZ} Hz, K in {GAINS}, {PERIODS} periods, "
          f"u0 = 0 ===")
    print("compiled = kpverify.solve (warm); kernel = inside the compiled event_loop.run; python = "
          "ReferenceSolver(compiled=False); LSODA = scipy solve_ivp LSODA rtol 1e-10 atol 1e-12 on the current "
          "branch, terminal turning-point event, restarted with op.advance (right-hand side in plain floats); "
          "Euler = the compiled forward Euler (solve_euler, dt = 1e-6), a fixed number of steps timed, extrapolated "
          "to the case (not run: the 0.01 Hz cases alone are 5e8 steps each)")
    sweep = fig5_sweep(ops, rounds, min_s, euler_steps, kernel, slow_rounds)
    totals = {}
    for name, rows in sweep.items():
        totals[name] = print_sweep(name, rows, euler_steps, euler_compiled_covers(ops[name]))
    tt = np.arange(65536) * DT
    sig = timed({"r": lambda: Sine.paper_fig5(10.0)(tt)}, rounds, min_s)["r"][0] / tt.size
    print(f"\nthe signal alone (Sine, vectorised r(tt), 65536 points a chunk, as Euler samples it): "
          f"{1e9 * sig:.1f} ns per point, included in Euler's ns per step above")
    res["sweep"] = {"cases": sweep, "totals": totals, "euler_steps_timed": euler_steps, "signal_s_per_point": sig}
    prof, prof_total = profile_compiled(ops["MSMA"], kernel)
    print(f"\nwhere a compiled MSMA sweep's time goes (cProfile own time, {prof_total / 1e3:.2f} ms per sweep "
          f"under the profiler):")
    for w in prof:
        print(f"  {100 * w['share']:5.1f}%  {w['us_per_sweep']:8.1f} us  {w['calls_per_sweep']:6.0f} calls  "
              f"{w['function']}")
    res["sweep"]["profile_msma"] = prof
    mark("1 (sweep)")
    acc = accuracy(ops, periods_hp, n_grid)
    worst, honest = print_accuracy(acc, periods_hp, n_grid)
    res["accuracy"] = {"cases": acc, "worst": worst, "estimate_honest": honest}
    mark("1 (accuracy)")

    # 2. cold / warm
    print("\n=== 2. cold and warm start (MSMAModel(), 1 Hz, K = 10, 5 periods; then Solution.at on 4001 points) ===")
    if not args.no_cold:
        cold, cached = cold_runs()
        wt = timed({"solve": lambda: compiled_solve(ops["MSMA"], Sine.paper_fig5(1.0), 10.0, 5.0)}, rounds, min_s)
        print(f"{'':28s} {'solve wall':>10s} {'solve CPU':>10s} {'at() wall':>10s} {'at() CPU':>10s} {'import':>8s}")
        for label, c in (("fresh process, empty cache", cold), ("fresh process, cache", cached)):
            print(f"{label:28s} {c['solve_s']:9.3f}s {c['solve_cpu_s']:9.3f}s {c['dense_s']:9.3f}s "
                  f"{c['dense_cpu_s']:9.3f}s {c['import_s']:7.3f}s   "
                  f"(again in that process: {1e3 * c['again_s']:.2f} ms)")
        print(f"{'warm (this process)':28s} {'':10s} {1e3 * wt['solve'][0]:8.3f}ms")
        print(f"numba imported by `import kpverify` in the fresh process: {cold['numba_at_import']}")
        res["cold"] = {"empty_cache": cold, "cache": cached, "warm_cpu_s": wt["solve"][0]}
    cum, wall, numba_imp = import_time(["-c", "import kpverify"], subprocess_runs)
    print(f"python -X importtime -c 'import kpverify': kpverify cumulative {1e3 * cum:.1f} ms (process wall "
          f"{1e3 * wall:.0f} ms); numba among the imports: {numba_imp}")
    hcum, hwall, hnumba = import_time(["-m", "kpverify", "--help"], 1)
    clis = cli_wall(subprocess_runs)
    print(f"python -X importtime -m kpverify --help: numba among the imports: {hnumba}; wall "
          + ", ".join(f"`{k}` {1e3 * v:.0f} ms" for k, v in clis.items()) + f" (min of {subprocess_runs})")
    mark("2")
    res["import"] = {"kpverify_cumulative_s": cum, "process_wall_s": wall, "numba_imported": numba_imp,
                     "help_numba_imported": hnumba, "cli_wall_s": clis}

    # 3. scaling
    print("\n=== 3. scaling (compiled) ===")
    table = scaling(q, rounds, min_s, kernel)
    fits = print_scaling(table)
    res["scaling"] = {"table": {g: rows for g, rows in table.items()}, "exponents": fits}
    mark("3")

    # 4. dense output
    print("\n=== 4. dense output Solution.at (1 Hz, K = 10, 5 periods; CPU per point) ===")
    dense = dense_output(ops, rounds, 1 if q else 3, dense_sizes)
    print(f"{'operator':>8s} {'points':>7s} {'compiled [us]':>13s} {'python [us]':>11s} {'ratio':>7s} {'max|du|':>8s}")
    for w in dense:
        print(f"{w['op']:>8s} {w['points']:7d} {1e6 * w['compiled_s_per_point']:13.3f} "
              f"{1e6 * w['python_s_per_point']:11.2f} {w['python_s_per_point'] / w['compiled_s_per_point']:6.0f}x "
              f"{w['max_abs_du']:8.1e}")
    res["dense"] = dense
    mark("4")

    # goals
    print("\n=== goals of issue #14 (this run) ===")
    goals = []
    for name, tot in totals.items():
        if name not in SWEEP_GOAL_MODELS:
            continue
        goals.append((f"Fig. 5 sweep {name}, compiled warm total <= {1e3 * GOAL_SWEEP_S:g} ms",
                      tot["compiled_s"], GOAL_SWEEP_S, f"{1e3 * tot['compiled_s']:.3f} ms"))
    for name, tot in totals.items():
        per = tot["compiled_s"] / tot["events"]
        goals.append((f"per-event cost {name} <= {1e6 * GOAL_EVENT_S[name]:g} us", per, GOAL_EVENT_S[name],
                      f"{1e6 * per:.2f} us (in the compiled loop {1e6 * tot['kernel_s'] / tot['events']:.2f} us)"))
    for w in dense:
        goals.append((f"dense output {w['op']} at {w['points']} points <= 1 us per point", w["compiled_s_per_point"],
                      GOAL_DENSE_S, f"{1e6 * w['compiled_s_per_point']:.3f} us"))
    for label, value, goal, shown in goals:
        print(f"{label:58s} {shown:42s} {verdict(value, goal)}")
    both = f"{not numba_imp} / {not hnumba}"
    print(f"{'no numba at `import kpverify` / `kpverify --help`':58s} {both:42s} "
          f"{'met' if not (numba_imp or hnumba) else 'MISSED'}")
    print(f"{'accuracy vs the 40-digit solver: compiled error <= estimate':58s} {str(honest):42s} "
          f"{'met' if honest else 'MISSED'}")
    res["goals"] = [{"goal": g[0], "value": g[1], "target": g[2], "met": g[1] <= g[2]} for g in goals]
    kernel.restore()
    wall, cpu = time.perf_counter() - wall0, time.process_time() - cpu0
    print(f"\nbenchmark: {wall:.1f} s wall, {cpu:.1f} s CPU in this process (subprocesses not counted)")
    res["bench_wall_s"], res["bench_cpu_s"] = wall, cpu
    if args.json:
        with open(args.json, "w") as fh:
            json.dump(res, fh, indent=2, default=lambda o: o.item() if hasattr(o, "item") else str(o))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
