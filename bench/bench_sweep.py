"""Benchmark: one Fig. 5-type sweep serially, on a 2-worker fork pool and on a 2-worker dask LocalCluster.

On one grid (default f = 0.2:5:6:log Hz, K = 5:100:4:log, A = 0.5:1.5:3, 72 points) in one run: the
wall times, the speedups against the serial run (goal >= 1.7x on 2 workers; the LocalCluster's
start-up is timed apart), whether the three sweep.json documents (timing removed) are identical, the
per-point cost and an extrapolation to 10^4 points.  The load average and the workers' CPU share are
printed: with other jobs on the cores the share drops below 1 and so do the ratios (re-run then).

Run:  python bench/bench_sweep.py [--hz SPEC --K SPEC --A SPEC] [--workers 2] [--no-dask] [--json out.json]
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import sys
import time

import numpy as np

from kpverify.dynamics.memo import Memo
from kpverify.executors import distributed_available, make_executor
from kpverify.sweep import SweepGrid, parse_grid_spec, run_sweep, sweep_json, task_layout

GOAL_SPEEDUP = 1.7
EXTRAPOLATE_POINTS = 10_000


def _load() -> float:
    return os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")


def _doc(res) -> str:
    """sweep.json's text without its timing (the last key)."""
    text = sweep_json(res)
    return text[: text.index('\n  "timing"')]


def _timed(grid, executor, max_periods):
    Memo.clear_all()  # a cold start: no run may reuse the Poincare iterations of the one before
    c0, t0 = time.process_time(), time.perf_counter()
    res = run_sweep(grid, executor=executor, max_periods=max_periods)
    return res, time.perf_counter() - t0, time.process_time() - c0


def _modelled_wall(res, workers) -> float:
    """The wall time of ``res``'s tasks on ``workers`` idle cores: the tasks' measured CPU times, dispatched in
    task order to the first free worker (what both executors do), no overheads."""
    cpu = res.timing["point_cpu_s"]
    free = [0.0] * workers
    for idx in task_layout(len(cpu), res.timing["points_per_task"]):
        k = free.index(min(free))
        free[k] += sum(cpu[i] for i in idx)
    return max(free)


def _share(res) -> float:
    """CPU time / wall time of the points, measured inside the workers: 1 when each worker had a core to itself,
    less when other processes took CPU from it."""
    return res.timing["point_cpu_s_sum"] / res.timing["point_wall_s_sum"]


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--hz", default="0.2:5:6:log", help="frequency grid spec (default 0.2:5:6:log)")
    ap.add_argument("--K", default="5:100:4:log", help="gain grid spec (default 5:100:4:log)")
    ap.add_argument("--A", default="0.5:1.5:3", help="amplitude grid spec (default 0.5:1.5:3)")
    ap.add_argument("--workers", type=int, default=2, help="workers of the parallel runs (default 2)")
    ap.add_argument("--max-periods", type=int, default=100, help="period budget of a point (default 100)")
    ap.add_argument("--no-dask", action="store_true", help="skip the dask LocalCluster run")
    ap.add_argument("--json", help="also write the numbers to this file")
    args = ap.parse_args(argv)

    grid = SweepGrid(parse_grid_spec("--hz", args.hz), parse_grid_spec("--K", args.K), parse_grid_spec("--A", args.A))
    n = grid.size
    res = {"python": sys.version.split()[0], "numpy": np.__version__, "machine": platform.machine(),
           "cpus": os.cpu_count(), "grid": {"hz": args.hz, "K": args.K, "A": args.A, "points": n},
           "workers": args.workers, "loadavg_before": _load()}
    print(f"python {res['python']}, numpy {res['numpy']}, {platform.machine()}, {os.cpu_count()} CPUs, "
          f"load average {res['loadavg_before']:.2f} (ratios drop when other jobs share the CPUs)")
    print(f"grid: {grid.describe()} = {n} points; period budget {args.max_periods}")

    # 1. serial
    serial, t_serial, cpu_serial = _timed(grid, None, args.max_periods)
    w = np.asarray(serial.timing["point_wall_s"], float)
    c = serial.timing["point_cpu_s_sum"] / n
    s = serial.summary()
    print(f"\nserial:            {t_serial:7.2f} s wall ({serial.timing['tasks']} tasks of <= "
          f"{serial.timing['points_per_task']} points; {s['settled']} settled, {s['unsettled']} not settled; "
          f"CPU share {_share(serial):.2f})")
    print(f"per point:         {t_serial / n:.4f} s wall on average, {c:.4f} s CPU; median {np.median(w):.4f} s, "
          f"largest {np.max(w):.3f} s")
    runs = {"serial": {"wall_s": t_serial, "cpu_s": cpu_serial, "tasks": serial.timing["tasks"],
                       "cpu_share": _share(serial)}}
    ref = _doc(serial)

    # 2. fork pool
    Memo.clear_all()  # before the fork: the workers must not inherit the serial run's memo
    with make_executor(args.workers, kind="processes") as ex:
        forked, t_fork, _ = _timed(grid, ex, args.max_periods)
        desc = ex.description
    same_fork = _doc(forked) == ref
    print(f"fork pool:         {t_fork:7.2f} s wall on {desc} ({forked.timing['tasks']} tasks of <= "
          f"{forked.timing['points_per_task']} points); speedup {t_serial / t_fork:.2f}x; identical to serial: "
          f"{same_fork}; CPU share of the workers {_share(forked):.2f}")
    runs["processes"] = {"wall_s": t_fork, "speedup": t_serial / t_fork, "identical": same_fork,
                         "tasks": forked.timing["tasks"], "cpu_share": _share(forked)}

    # 3. dask LocalCluster
    if not args.no_dask and distributed_available():
        t0 = time.perf_counter()
        with make_executor(args.workers, kind="dask") as ex:
            t_start = time.perf_counter() - t0
            dasked, t_dask, _ = _timed(grid, ex, args.max_periods)
            desc = ex.description
            t1 = time.perf_counter()
        t_close = time.perf_counter() - t1
        same_dask = _doc(dasked) == ref
        print(f"dask LocalCluster: {t_dask:7.2f} s wall on {desc} ({dasked.timing['tasks']} tasks); speedup "
              f"{t_serial / t_dask:.2f}x; identical to serial: {same_dask}; CPU share of the workers {_share(dasked):.2f}")
        print(f"                   cluster start-up {t_start:.2f} s, shutdown {t_close:.2f} s (once per campaign; "
              f"with them the speedup is {t_serial / (t_dask + t_start + t_close):.2f}x)")
        runs["dask"] = {"wall_s": t_dask, "speedup": t_serial / t_dask, "identical": same_dask,
                        "startup_s": t_start, "shutdown_s": t_close, "tasks": dasked.timing["tasks"],
                        "cpu_share": _share(dasked)}
    elif not args.no_dask:
        print("dask LocalCluster: skipped (dask.distributed not installed: pip install '.[distributed]')")

    res["loadavg_after"] = _load()
    res["runs"] = runs
    best = max(r.get("speedup", 0.0) for k, r in runs.items() if k != "serial")
    worst = min(r.get("speedup", np.inf) for k, r in runs.items() if k != "serial")
    print(f"\nspeedup on {args.workers} workers: " + ", ".join(f"{k} {r['speedup']:.2f}x" for k, r in runs.items()
                                                          if k != "serial")
          + f" (goal >= {GOAL_SPEEDUP}x: {'met' if worst >= GOAL_SPEEDUP else 'NOT met'}"
          + f"; load average now {res['loadavg_after']:.2f})")
    if any(r["cpu_share"] < 0.9 for r in runs.values()):
        print("  note: a CPU share below 0.9 means other processes took CPU from the workers during that run; "
              "the speedups are then lower than on an idle machine -- re-run when the load average is low")
    model = t_serial / _modelled_wall(forked, args.workers)
    print(f"  modelled speedup on {args.workers} idle cores (the measured CPU time of each task, dispatched in "
          f"order to the first free worker, no overheads): {model:.2f}x -- the load-balance limit of this grid")
    res["modelled_speedup"] = model

    # extrapolation to 10^4 points at this grid's per-point cost
    per = t_serial / n
    eff = min(1.0, best / args.workers)  # a measured 2.03x on 2 is noise above 2, not superlinearity
    ser = EXTRAPOLATE_POINTS * per
    print(f"\nextrapolation to {EXTRAPOLATE_POINTS} points at {per:.4f} s per point (this grid's mix of settled and "
          f"unsettled points; the cost depends on where the grid lies):")
    print(f"  serial: {ser:8.0f} s ({ser / 3600:.2f} h)")
    lines = [(args.workers, ser / best)] + [(k, ser / (k * eff)) for k in (8, 32, 128)]
    for k, t in lines:
        print(f"  {k:4d} workers: {t:8.0f} s ({t / 60:.1f} min)  (parallel efficiency {eff:.2f}, as measured on "
              f"{args.workers})")
    res["per_point_s"], res["per_point_cpu_s"] = per, c
    res["per_point_median_s"], res["per_point_max_s"] = float(np.median(w)), float(np.max(w))
    res["extrapolation"] = {"points": EXTRAPOLATE_POINTS, "serial_s": ser,
                            "workers_s": {str(k): t for k, t in lines}, "efficiency": eff}
    if args.json:
        with open(args.json, "w") as fh:
            json.dump(res, fh, indent=2)
    return 0


if __name__ == "__main__":  # the dask workers are spawned processes: they import this file
    raise SystemExit(main())
