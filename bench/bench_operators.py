"""Benchmark: vectorised operators against a plain-Python loop of the same recurrence.

Times ``GeneralizedPlay.apply`` (piecewise-linear gamma_l, gamma_r) and
``MSMAModel.apply`` on 10^6 samples, and, in the same run and on the same data,
a plain-Python loop of definition (rv) -- curve evaluation by bisection plus
w = min(gamma_l(u), max(gamma_r(u), w)) -- on the first 10^5 samples (scaled to
samples/s).  The loop's outputs are compared with ``apply`` as a correctness check.

Run:  python bench/bench_operators.py [--n 1000000] [--loop-n 100000] [--json out.json]
"""

from __future__ import annotations

import argparse
import bisect
import json
import platform
import sys
import time

import numpy as np

from kpverify import GeneralizedPlay, MSMAModel, PiecewiseLinear

GOAL = 1e7  # samples/s for GeneralizedPlay.apply


def make_input(n: int, seed: int = 0) -> np.ndarray:
    """A rough signal: two sines plus noise (about 2n/3 reversals, the hardest case for a play)."""
    rng = np.random.default_rng(seed)
    t = np.linspace(0.0, 1.0, n)
    return 3.0 * np.sin(2 * np.pi * 7 * t) * np.cos(2 * np.pi * 1.3 * t) + 0.05 * rng.normal(size=n)


def best_time(fn, repeat: int) -> float:
    fn()  # warm up (allocations, caches)
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return min(times)


def pl_eval_python(xs: list[float], ys: list[float], v: float) -> float:
    """Constant-extrapolated piecewise-linear interpolation in plain Python."""
    if v <= xs[0]:
        return ys[0]
    if v >= xs[-1]:
        return ys[-1]
    i = bisect.bisect_right(xs, v)
    x0, x1, y0, y1 = xs[i - 1], xs[i], ys[i - 1], ys[i]
    return y0 + (v - x0) * (y1 - y0) / (x1 - x0)


def loop_generalized_play(op: GeneralizedPlay, u: np.ndarray) -> np.ndarray:
    lx, ly = op.left.x.tolist(), op.left.y.tolist()
    rx, ry = op.right.x.tolist(), op.right.y.tolist()
    uu = u.tolist()
    w = op.initial_state(uu[0])
    out = [0.0] * len(uu)
    for i, v in enumerate(uu):
        hi = pl_eval_python(lx, ly, v)
        lo = pl_eval_python(rx, ry, v)
        w = min(hi, max(lo, w))
        out[i] = w
    return np.asarray(out)


def loop_msma(op: MSMAModel, u: np.ndarray) -> np.ndarray:
    curves = [(e.left.x.tolist(), e.left.y.tolist(), e.right.x.tolist(), e.right.y.tolist()) for e in op.elements]
    weights = op.weights.tolist()
    offset = op.offset
    uu = u.tolist()
    ws = op.initial_state(uu[0]).tolist()
    out = [0.0] * len(uu)
    m = len(ws)
    for i, v in enumerate(uu):
        y = offset
        for j in range(m):
            lx, ly, rx, ry = curves[j]
            wj = min(pl_eval_python(lx, ly, v), max(pl_eval_python(rx, ry, v), ws[j]))
            ws[j] = wj
            y += weights[j] * wj
        out[i] = y
    return np.asarray(out)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=1_000_000, help="samples for the vectorised runs")
    ap.add_argument("--loop-n", type=int, default=100_000, help="samples for the plain-Python loop")
    ap.add_argument("--repeat", type=int, default=5, help="timed repetitions (best is reported)")
    ap.add_argument("--json", help="also write the numbers to this file")
    args = ap.parse_args(argv)

    u = make_input(args.n)
    u_msma = np.clip(6.0 + 2.0 * u, 0.0, None)  # unipolar excitation for the MSMA model
    gp = GeneralizedPlay(
        PiecewiseLinear([-3.0, -1.0, 0.0, 1.5, 3.0], [-2.0, -1.0, 0.0, 1.5, 2.0]),
        PiecewiseLinear([-2.0, 0.0, 1.0, 2.5, 4.0], [-2.0, -1.0, 0.0, 1.5, 2.0]),
    )
    msma = MSMAModel()
    results = {"python": sys.version.split()[0], "numpy": np.__version__, "machine": platform.machine(), "n": args.n}
    rows = []
    for name, op, x, loop in (("GeneralizedPlay (PL)", gp, u, loop_generalized_play), ("MSMAModel", msma, u_msma, loop_msma)):
        t_vec = best_time(lambda: op.apply(x), args.repeat)
        xs = x[: args.loop_n]
        t0 = time.perf_counter()
        ref = loop(op, xs)
        t_loop = time.perf_counter() - t0
        err = float(np.max(np.abs(ref - op.apply(xs))))
        vec_rate, loop_rate = args.n / t_vec, args.loop_n / t_loop
        rows.append((name, vec_rate, loop_rate, err))
        results[name] = {
            "vectorised_s": t_vec,
            "vectorised_samples_per_s": vec_rate,
            "loop_s": t_loop,
            "loop_n": args.loop_n,
            "loop_samples_per_s": loop_rate,
            "speedup": vec_rate / loop_rate,
            "max_abs_diff_vs_loop": err,
        }
    print(f"numpy {np.__version__}, python {results['python']}, {args.n} samples (loop: {args.loop_n}, scaled)")
    print(f"{'operator':24s} {'apply [samples/s]':>18s} {'python loop':>14s} {'ratio':>8s} {'max |diff|':>11s}")
    for name, vr, lr, err in rows:
        print(f"{name:24s} {vr:18.3e} {lr:14.3e} {vr / lr:8.1f} {err:11.1e}")
    gp_rate = rows[0][1]
    verdict = "meets" if gp_rate >= GOAL else "MISSES"
    print(f"goal {GOAL:.0e} samples/s for GeneralizedPlay.apply: {verdict} ({gp_rate:.3e})")
    results["goal_met"] = gp_rate >= GOAL
    if args.json:
        with open(args.json, "w") as fh:
            json.dump(results, fh, indent=2)
    return 0 if all(r[3] < 1e-9 for r in rows) else 1


if __name__ == "__main__":
    raise SystemExit(main())
