"""Benchmark: the reference solver on the whole Fig. 5 sweep against the paper's forward Euler.

In one run: (1) the Fig. 5 sweep with ``method="reference"`` (r = 1.1 + sin(2 pi f t - pi/2), f in {0.01,
0.1, 1, 10} Hz, K in {10, 50}, 5 periods, MSMAModel() from u0 = 0): wall time against the goal (0.2 s)
and the largest error estimate (``--tight``: against a tighter run); (2) the paper's Euler at dt = 1e-6
s, a fixed number of steps timed and extrapolated to the sweep; (3) Euler's error at that step against
the reference (0.5 s at 10 Hz); (4) the compiled Euler (issue #14) against the pure-Python loop it
replaced (still kpverify's loop for the operators the kernel does not cover: ``solve_euler(...,
compiled=False)``), per step for a play, MSMAModel() and a 30-play PI on the 10 Hz
input: warm in this process (and checked bitwise equal), cold in fresh subprocesses (numba import and
compile with an empty NUMBA_CACHE_DIR; then a second process loading that cache); (5) the reference
solver's smooth pieces (tanh and logistic curves) compiled (``solvers.smooth_kernel``) against scipy's
DOP853 with the Python right-hand side, CPU per solve and per right-hand side, the difference of u,
cold and cached first solves.  A sweep more than 5x over the goal is profiled (``--no-profile``).

Run:  python bench/bench_solvers.py [--steps 200000] [--tight] [--no-cold] [--smooth-repeat 5] [--json out.json]
"""

from __future__ import annotations

import argparse
import cProfile
import io
import json
import os
import platform
import pstats
import subprocess
import sys
import tempfile
import time

import numpy as np

from kpverify import MSMAModel, Play
from kpverify.curves import LogisticCurve, PiecewiseLinear, TanhCurve
from kpverify.operators.generalized_play import GeneralizedPlay
from kpverify.operators.parallel import ParallelPlays, PrandtlIshlinskii
from kpverify.signals import Sine
from kpverify.solvers import solve

GOAL_S = 0.2
HZ = (0.01, 0.1, 1.0, 10.0)
GAINS = (10.0, 50.0)
PERIODS = 5
DT = 1e-6


def compiled_ops():
    return {"play": Play(0.5), "tanh-play": GeneralizedPlay(TanhCurve(-1.0, 1.0, -0.5, 0.5), TanhCurve(-1.0, 1.0, 0.5, 0.5)),
            "msma": MSMAModel(), "pi30": PrandtlIshlinskii(np.linspace(0.05, 1.5, 30), np.full(30, 1.0 / 30), 0.1)}


_COLD = """
import json, sys, time
t0, c0 = time.perf_counter(), time.process_time()
sys.path.insert(0, {bench!r})
from bench_solvers import compiled_ops
from kpverify.signals import Sine
from kpverify.solvers.euler import solve_euler
op, r = compiled_ops()[sys.argv[1]], Sine.paper_fig5(10.0)
steps, dt = int(sys.argv[2]), float(sys.argv[3])
t1, c1 = time.perf_counter(), time.process_time()
solve_euler(op, r, 10.0, 0.0, None, steps * dt, dt)
t2, c2 = time.perf_counter(), time.process_time()
solve_euler(op, r, 10.0, 0.0, None, steps * dt, dt)
t3, c3 = time.perf_counter(), time.process_time()
print(json.dumps({{"import_s": t1 - t0, "first_s": t2 - t1, "first_cpu_s": c2 - c1, "second_s": t3 - t2,
                  "numba_loaded": "numba" in sys.modules}}))
"""


def cold_runs(template, *args):
    """Two fresh processes running ``template`` (its last line of output is JSON) with ``args``, sharing one empty
    NUMBA_CACHE_DIR: the first compiles, the second loads the cache."""
    code = template.format(bench=os.path.dirname(os.path.abspath(__file__)))
    out = []
    with tempfile.TemporaryDirectory(prefix="kpverify-numba-cache-") as cache:
        env = dict(os.environ, NUMBA_CACHE_DIR=cache)
        for _ in range(2):
            p = subprocess.run([sys.executable, "-c", code, *map(str, args)], env=env,
                               capture_output=True, text=True, check=True)
            out.append(json.loads(p.stdout.strip().splitlines()[-1]))
    return out


_COLD_SMOOTH = """
import json, sys, time
t0 = time.perf_counter()
sys.path.insert(0, {bench!r})
from bench_solvers import smooth_ops
from kpverify.signals import Sine
from kpverify.solvers.reference import ReferenceSolver
op, r = smooth_ops()[sys.argv[1]], Sine(1.0, 1.5, 2.0)
t1 = time.perf_counter()
ReferenceSolver(op, r, 10.0).run(0.0, None, 5.0)
t2 = time.perf_counter()
print(json.dumps({{"import_s": t1 - t0, "first_s": t2 - t1}}))
"""


def smooth_ops():
    tanh = GeneralizedPlay(TanhCurve(0.0, 3.0, -0.4, 0.8), TanhCurve(0.0, 3.0, 0.6, 0.8))
    pl = GeneralizedPlay(PiecewiseLinear([-1.0, 1.0], [0.0, 1.0]), PiecewiseLinear([0.0, 2.0], [0.0, 1.0]))
    logistic = GeneralizedPlay(LogisticCurve(-1.0, 2.0, -0.7, 0.5), LogisticCurve(-1.0, 2.0, 0.3, 0.5))
    return {"tanh-play": tanh, "tanh+pl": ParallelPlays([tanh, pl], [0.5, 1.0], 0.1, 0.2),
            "3 sigmoids": ParallelPlays([tanh, logistic, tanh], [0.3, 0.5, 0.2])}


def _kernel_ns_per_rhs(sol, repeat: int = 200) -> float:
    """CPU ns per right-hand side of the DOP853 kernel alone, re-integrating the solve's longest compiled piece."""
    from kpverify.solvers import smooth_kernel as sk
    from kpverify.solvers.reference import _CompiledSmoothPiece

    pieces = [s[5] for s in sol._dense.__self__.segments if isinstance(s[5], _CompiledSmoothPiece)]
    p = max(pieces, key=lambda q: q.nfev)
    args = (float(p.t_a), float(p.u_a), float(p.t_limit), p.RTOL, p.RTOL * max(1.0, abs(p.u_a)), p.MAX_STEPS,
            *sk.COEFFICIENTS, float(p.K), *p._sig, *p._plan)
    nfev = sk.integrate(*args)[4]
    c0 = time.process_time()
    for _ in range(repeat):
        sk.integrate(*args)
    return (time.process_time() - c0) / repeat / nfev * 1e9


def smooth_pieces(repeat: int, cold: bool) -> list:
    """The reference solver's smooth pieces compiled (``smooth_kernel``) against scipy's DOP853 with the Python
    right-hand side (``compiled=False``): r = 1 + 1.5 sin(2 t), K = 10, 5 s from u0 = 0, CPU per solve and per
    right-hand side, and the largest difference of u on 2001 points (against the solves' error estimates)."""
    from kpverify.solvers.reference import ReferenceSolver

    r, rows = Sine(1.0, 1.5, 2.0), []
    ts = np.linspace(0.0, 5.0, 2001)
    for name, op in smooth_ops().items():
        ReferenceSolver(op, r, 10.0).run(0.0, None, 0.5)  # compiled (or loaded) once in this process
        out = {}
        for compiled in (False, True):
            c0 = time.process_time()
            for _ in range(repeat):
                solver = ReferenceSolver(op, r, 10.0, compiled=compiled)
                sol = solver.run(0.0, None, 5.0)
            cpu = (time.process_time() - c0) / repeat
            c = solver.work_counts()
            rhs = c["smooth_rhs_compiled"] if compiled else c["smooth_rhs"]
            out[compiled] = (cpu, rhs, sol)
        (cs, ns, ss), (cc, nc, sc) = out[False], out[True]
        kernel_ns = _kernel_ns_per_rhs(sc)
        row = {"operator": name, "scipy_ms": cs * 1e3, "compiled_ms": cc * 1e3, "speedup": cs / cc,
               "scipy_rhs": ns, "compiled_rhs": nc, "scipy_us_per_rhs": cs / ns * 1e6,
               "compiled_us_per_rhs": cc / nc * 1e6, "kernel_ns_per_rhs": kernel_ns,
               "max_abs_du": float(np.max(np.abs(ss.at(ts)[0] - sc.at(ts)[0]))),
               "error_estimates": (ss.error_estimate, sc.error_estimate)}
        if cold:
            runs = cold_runs(_COLD_SMOOTH, name)
            row.update({"cold_first_solve_s": runs[0]["first_s"], "cached_first_solve_s": runs[1]["first_s"]})
        rows.append(row)
    return rows


def compiled_vs_before(steps_compiled, steps_before, cold):
    """Per-step cost of the compiled loop (warm; cold in subprocesses) and of the old Python loop."""
    from kpverify.solvers.euler import solve_euler

    r, rows = Sine.paper_fig5(10.0), []
    tt = np.arange(65536) * DT
    t0 = time.perf_counter()
    for _ in range(20):
        r(tt)
    signal_ns = (time.perf_counter() - t0) / (20 * tt.size) * 1e9
    for name, op in compiled_ops().items():
        solve_euler(op, r, 10.0, 0.0, None, 10 * DT, DT)  # compiled (or loaded) once in this process
        t0, c0 = time.perf_counter(), time.process_time()
        solve_euler(op, r, 10.0, 0.0, None, steps_compiled * DT, DT)
        warm, warm_cpu = (time.perf_counter() - t0) / steps_compiled, (time.process_time() - c0) / steps_compiled
        t0, c0 = time.perf_counter(), time.process_time()
        before = solve_euler(op, r, 10.0, 0.0, None, steps_before * DT, DT, compiled=False)
        tb, ub, wb = before.t, before.u, before.w
        bef, bef_cpu = (time.perf_counter() - t0) / steps_before, (time.process_time() - c0) / steps_before
        new = solve_euler(op, r, 10.0, 0.0, None, steps_before * DT, DT)
        same = bool(np.array_equal(new.t, tb) and np.array_equal(new.u, ub) and np.array_equal(new.w, wb))
        row = {"operator": name, "plays": len(getattr(op, "elements", [op])), "warm_ns_per_step": 1e9 * warm,
               "warm_cpu_ns_per_step": 1e9 * warm_cpu, "before_ns_per_step": 1e9 * bef,
               "before_cpu_ns_per_step": 1e9 * bef_cpu, "bitwise_equal": same, "speedup": bef / warm}
        if cold:
            first, cached = cold_runs(_COLD, name, steps_compiled, repr(DT))
            row.update({"cold_first_call_s": first["first_s"], "cold_first_call_cpu_s": first["first_cpu_s"],
                        "cold_second_call_s": first["second_s"], "cached_first_call_s": cached["first_s"],
                        "import_s": first["import_s"], "numba_loaded_by_import": False})
        rows.append(row)
    return signal_ns, rows


def sweep_cases():
    for hz in HZ:
        for K in GAINS:
            yield hz, K, Sine.paper_fig5(hz), PERIODS / hz


def reference_sweep(op):
    rows, total, cpu = [], 0.0, 0.0
    for hz, K, r, t_end in sweep_cases():
        c0, t0 = time.process_time(), time.perf_counter()
        sol = solve(op, r, K=K, u0=0.0, t_end=t_end, method="reference")
        wall, c = time.perf_counter() - t0, time.process_time() - c0
        total += wall
        cpu += c
        rows.append({"hz": hz, "K": K, "t_end": t_end, "wall_s": wall, "cpu_s": c, "events": len(sol.events),
                     "nfev": sol.nfev, "error_estimate": sol.error_estimate, "_sol": sol, "_r": r})
    return total, cpu, rows


def tight_difference(op, rows, n=2000):
    """max |w - w_tight| on a dense grid, the tight run with h_min_rel = 1e-13."""
    from kpverify.solvers.reference import ReferenceSolver

    out = []
    for row in rows:
        tight = ReferenceSolver(op, row["_r"], row["K"], h_min_rel=1e-13).run(0.0, None, row["t_end"])
        tt = np.union1d(np.linspace(0.0, row["t_end"], n + 1), row["_sol"].t)
        _, w = row["_sol"].at(tt)
        _, wt = tight.at(tt)
        out.append(float(np.max(np.abs(w - wt))))
    return out


def euler_timing(op, steps):
    per, per_cpu = [], []
    for K in GAINS:
        r = Sine.paper_fig5(10.0)
        c0, t0 = time.process_time(), time.perf_counter()
        solve(op, r, K=K, u0=0.0, t_end=steps * DT, method="euler", dt=DT)
        per.append((time.perf_counter() - t0) / steps)
        per_cpu.append((time.process_time() - c0) / steps)
    return per, per_cpu


def euler_error(op, t_end, every):
    out = []
    for K in GAINS:
        r = Sine.paper_fig5(10.0)
        se = solve(op, r, K=K, u0=0.0, t_end=t_end, method="euler", dt=DT)
        sr = solve(op, r, K=K, u0=0.0, t_end=t_end, method="reference")
        idx = np.arange(0, se.t.size, every)
        tt = se.t[idx]
        ur, wr = sr.at(tt)
        out.append({"K": K, "t_end": t_end, "points": int(idx.size), "stored": int(se.t.size),
                    "max_abs_dw": float(np.max(np.abs(se.w[idx] - wr))),
                    "max_abs_du": float(np.max(np.abs(se.u[idx] - ur))),
                    "ref_error_estimate": float(sr.error_estimate)})
    return out


def profile_sweep(op, top):
    pr = cProfile.Profile()
    pr.enable()
    reference_sweep(op)
    pr.disable()
    buf = io.StringIO()
    st = pstats.Stats(pr, stream=buf)
    st.sort_stats("tottime").print_stats(top)
    st.sort_stats("cumulative").print_stats(top)
    return buf.getvalue()


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=200_000, help="Euler steps timed per 10 Hz case")
    ap.add_argument("--euler-horizon", type=float, default=0.5, help="horizon [s] of the Euler error run at 10 Hz")
    ap.add_argument("--every", type=int, default=50, help="compare every n-th stored Euler point with the reference")
    ap.add_argument("--tight", action="store_true", help="also compare with a tighter reference run (h_min_rel=1e-13)")
    ap.add_argument("--no-profile", action="store_true", help="do not profile the sweep when it misses the goal")
    ap.add_argument("--top", type=int, default=15, help="functions shown by the profile")
    ap.add_argument("--compiled-steps", type=int, default=2_000_000, help="steps of the compiled Euler timed per operator")
    ap.add_argument("--before-steps", type=int, default=20_000, help="steps of the old Python loop timed per operator")
    ap.add_argument("--no-cold", action="store_true", help="skip the cold-start subprocesses of the compiled kernels")
    ap.add_argument("--smooth-repeat", type=int, default=5, help="solves timed per operator, smooth pieces")
    ap.add_argument("--json", help="also write the numbers to this file")
    args = ap.parse_args(argv)

    op = MSMAModel()
    res = {"python": sys.version.split()[0], "numpy": np.__version__, "machine": platform.machine(),
           "goal_s": GOAL_S, "dt": DT}
    load = os.getloadavg() if hasattr(os, "getloadavg") else (float("nan"),) * 3
    res["loadavg"], res["cpus"] = list(load), os.cpu_count()
    print(f"python {res['python']}, numpy {res['numpy']}, {platform.machine()}, {os.cpu_count()} CPUs, "
          f"load average {load[0]:.2f} (wall times are inflated when the load exceeds the CPUs; CPU times are "
          f"printed too); MSMAModel() defaults, u0 = 0")

    # 1. the reference sweep
    c0 = time.process_time()
    solve(op, Sine.paper_fig5(1.0), K=10.0, u0=0.0, t_end=0.1, method="reference")  # load (or compile) the kernel
    load_cpu = time.process_time() - c0
    total, cpu, rows = reference_sweep(op)
    print(f"\nFig. 5 sweep, method='reference', {PERIODS} periods per case (warm: the first solve of this process, "
          f"which loads or compiles the kernel, took {load_cpu:.2f} s CPU before it):")
    print(f"{'f [Hz]':>7s} {'K':>4s} {'t_end [s]':>10s} {'wall [s]':>9s} {'cpu [s]':>8s} {'events':>7s} {'nfev':>7s} "
          f"{'error_estimate':>15s}")
    for row in rows:
        print(f"{row['hz']:7g} {row['K']:4g} {row['t_end']:10g} {row['wall_s']:9.3f} {row['cpu_s']:8.3f} {row['events']:7d} "
              f"{row['nfev']:7d} {row['error_estimate']:15.3e}")
    max_est = max(row["error_estimate"] for row in rows)
    ratio = total / GOAL_S
    print(f"reference sweep seconds: {total:.3f}  (goal {GOAL_S} s; ratio to goal {ratio:.1f}x, "
          f"{'meets' if total <= GOAL_S else 'MISSES'})")
    print(f"reference sweep CPU seconds: {cpu:.3f}  (ratio to goal {cpu / GOAL_S:.1f}x)")
    print(f"reference max error_estimate: {max_est:.3e}")
    res["reference"] = {"sweep_s": total, "sweep_cpu_s": cpu, "ratio_to_goal": ratio, "max_error_estimate": max_est,
                        "cases": [{k: v for k, v in row.items() if not k.startswith("_")} for row in rows]}
    if args.tight:
        diffs = tight_difference(op, rows)
        print(f"reference vs tighter run (h_min_rel=1e-13), max |w - w_tight|: {max(diffs):.3e} "
              f"(per case: {', '.join(f'{d:.1e}' for d in diffs)})")
        res["reference"]["max_diff_to_tight"] = max(diffs)

    # 2. Euler timing and extrapolation
    per, per_cpu = euler_timing(op, args.steps)
    us_step = 1e6 * float(np.mean(per))
    us_step_cpu = 1e6 * float(np.mean(per_cpu))
    steps_sweep = sum(t_end / DT for _, _, _, t_end in sweep_cases())
    euler_sweep = steps_sweep * us_step * 1e-6
    print(f"\nEuler dt = {DT:g} s, {args.steps} steps timed per 10 Hz case (K = {', '.join(f'{k:g}' for k in GAINS)}): "
          f"{', '.join(f'{1e6 * p:.3f}' for p in per)} us/step")
    print(f"Euler us/step: {us_step:.3f} (CPU: {us_step_cpu:.3f})")
    print(f"Euler extrapolated sweep time: {euler_sweep:.4g} s ({steps_sweep:.4g} steps = sum t_end/dt)")
    print(f"ratio Euler / reference sweep: {euler_sweep / total:.4g} "
          f"(CPU times: {steps_sweep * us_step_cpu * 1e-6 / cpu:.4g})")
    res["euler"] = {"us_per_step": us_step, "us_per_step_cpu": us_step_cpu, "per_case_us": [1e6 * p for p in per],
                    "sweep_steps": steps_sweep,
                    "extrapolated_sweep_s": euler_sweep, "ratio_to_reference": euler_sweep / total}

    # 3. Euler error at dt = 1e-6
    errs = euler_error(op, args.euler_horizon, args.every)
    for e in errs:
        print(f"Euler error at dt = {DT:g} (10 Hz, K = {e['K']:g}, t in [0, {e['t_end']:g}] s, {e['points']} points): "
              f"max |w_E - w_ref| = {e['max_abs_dw']:.3e}, max |u_E - u_ref| = {e['max_abs_du']:.3e} "
              f"(reference error_estimate {e['ref_error_estimate']:.1e})")
    res["euler"]["error"] = errs
    print(f"Euler error at dt = {DT:g}: {max(e['max_abs_dw'] for e in errs):.3e} (max |w_E - w_ref| = max |e_E - e_ref|)")

    # 4. compiled Euler against the Python loop before it (issue #14)
    signal_ns, crow = compiled_vs_before(args.compiled_steps, args.before_steps, not args.no_cold)
    print(f"\ncompiled Euler vs the pure-Python loop before it, Fig. 5 input at 10 Hz, K = 10, dt = {DT:g} "
          f"({args.compiled_steps} compiled steps, {args.before_steps} Python steps; ns per step, wall):")
    print(f"{'operator':>9s} {'plays':>5s} {'compiled':>9s} {'before':>9s} {'speedup':>8s} {'bitwise':>7s}"
          + ("" if args.no_cold else f" {'cold 1st call [s]':>17s} {'cold cpu [s]':>12s} {'cached 1st [s]':>14s}"))
    for row in crow:
        line = (f"{row['operator']:>9s} {row['plays']:5d} {row['warm_ns_per_step']:9.1f} {row['before_ns_per_step']:9.0f} "
                f"{row['speedup']:7.1f}x {str(row['bitwise_equal']):>7s}")
        if not args.no_cold:
            line += (f" {row['cold_first_call_s']:17.3f} {row['cold_first_call_cpu_s']:12.3f} "
                     f"{row['cached_first_call_s']:14.3f}")
        print(line)
    print(f"the signal alone (Sine.paper_fig5, vectorised r(tt) in chunks of 65536): {signal_ns:.1f} ns per point, "
          f"included in every compiled step above")
    if not args.no_cold:
        print("cold = a fresh process with an empty NUMBA_CACHE_DIR: numba import + compile + the run; "
              "cached = a second fresh process loading that cache")
    res["euler_compiled"] = {"signal_ns_per_point": signal_ns, "operators": crow}

    # 5. the reference solver's smooth pieces, compiled against scipy's DOP853
    srows = smooth_pieces(args.smooth_repeat, not args.no_cold)
    print("\nthe reference solver's smooth pieces: compiled (smooth_kernel) vs scipy's DOP853 with the Python "
          "right-hand side, r = 1 + 1.5 sin(2t), K = 10, 5 s (CPU per solve):")
    print(f"{'operator':>10s} {'scipy ms':>9s} {'compiled ms':>11s} {'speedup':>8s} {'us/rhs scipy':>12s} "
          f"{'us/rhs compiled':>15s} {'kernel ns/rhs':>13s} {'max|du|':>9s} {'err est.':>9s}"
          + ("" if args.no_cold else f" {'cold 1st solve [s]':>18s} {'cached 1st [s]':>14s}"))
    for row in srows:
        line = (f"{row['operator']:>10s} {row['scipy_ms']:9.2f} {row['compiled_ms']:11.2f} {row['speedup']:7.1f}x "
                f"{row['scipy_us_per_rhs']:12.2f} {row['compiled_us_per_rhs']:15.3f} {row['kernel_ns_per_rhs']:13.1f} "
                f"{row['max_abs_du']:9.1e} "
                f"{max(row['error_estimates']):9.1e}")
        if not args.no_cold:
            line += f" {row['cold_first_solve_s']:18.2f} {row['cached_first_solve_s']:14.2f}"
        print(line)
    print("(us/rhs: the whole solve's CPU over its right-hand sides, events and turn searches included; kernel ns/rhs: "
          "the DOP853 kernel alone on the solve's longest piece)")
    res["smooth_pieces"] = srows

    if ratio > 5 and not args.no_profile:
        prof = profile_sweep(op, args.top)
        print("\nprofile of the reference sweep (cProfile; times inflated by profiling):")
        print(prof)
        res["profile"] = prof
    if args.json:
        with open(args.json, "w") as fh:
            json.dump(res, fh, indent=2)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
