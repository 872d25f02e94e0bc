"""sweep.md: the settings, the summary, the largest values, per-A tables, the unsettled and the failed points."""

from __future__ import annotations

import math

from .heatmap import MAX_PANELS, pick
from .point import OFFSET
from .result import SweepResult


def _fmt(x) -> str:
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return "-"
    a = abs(x)
    if a != 0 and (a >= 1e4 or a < 1e-3):
        return f"{x:.3e}"
    return f"{x:.5g}"


def _head(result: SweepResult) -> list[str]:
    g, st, s, t = result.grid, result.settings, result.summary(), result.timing
    L = ["# Sweep: steady-state max |e| of the MSMA-like model\n"]
    L.append("> **The hysteresis model is ILLUSTRATIVE, not the identified one** (`MSMAModel()` with its hand-chosen "
             "defaults, as in `kpverify figures`).\n")
    L.append(f"Input r(t) = {OFFSET:g} + A sin(2 pi f t - pi/2) (the paper's Fig. 5 input with amplitude A); "
             f"u0 = 0, H's default state at u0; reference solver. Grid: {g.describe()} ({g.size} points). "
             f"Steady state (`kpverify.dynamics.steady_state`, as in the Fig. 5 claims and `kpverify figures`): the "
             f"reference Poincare iteration until a T- or mT-periodic state (m <= {st['m_max']}) within "
             f"{st['max_periods']} periods, verified by one reference solve over its m periods (residual within the "
             f"tolerance = that solve's error); max |e| over the orbit with a rigorous error. A point without a "
             f"verified orbit is not settled and has no max |e|.\n")
    L.append("## Summary\n")
    L.append(f"- points: {s['points']}; settled: {s['settled']}; not settled within {st['max_periods']} periods: "
             f"{s['unsettled']}; failed: {s['failed']}")
    if "largest_max_abs_e" in s:
        b, lo = s["largest_max_abs_e"], s["smallest_max_abs_e"]
        L.append(f"- largest max |e| = {b['max_abs_e']:.9g} at f = {b['hz']:g} Hz, K = {b['K']:g}, A = {b['A']:g}; "
                 f"smallest {lo['max_abs_e']:.6g} at f = {lo['hz']:g} Hz, K = {lo['K']:g}, A = {lo['A']:g}")
        L.append(f"- max |e| > A beyond its error (impossible for a linear high-pass A omega / sqrt(omega^2 + (kK)^2) "
                 f"<= A) at {s['exceeding_A']} of {s['settled']} settled points; largest max |e| / A = "
                 f"{s['largest_ratio_to_A']:.6g}")
        L.append(f"- largest error of a max |e|: {_fmt(s['largest_max_abs_e_error'])}; orbit orders m: "
                 + ", ".join(f"{n} of order {m}" for m, n in s["orders"].items()))
    if t:
        L.append(f"- ran on {t['executor']} in {t['wall_s']:.1f} s ({t['tasks']} tasks of <= {t['points_per_task']} "
                 f"points; {t['point_cpu_s_sum']:.1f} s CPU in the points, "
                 f"{t['point_cpu_s_sum'] / max(1, g.size):.3g} s per point)")
    L.append("")
    return L


def _tables(result: SweepResult) -> list[str]:
    g, L = result.grid, []
    done = [(flat, p) for flat, p in enumerate(result.points) if p["error"] is None and p["settled"]]
    if done:
        L.append("## Largest values\n")
        L.append("| f [Hz] | K | A | max abs e | its error | max abs e / A | m | periods |")
        L.append("|---|---|---|---|---|---|---|---|")
        for _, p in sorted(done, key=lambda fp: (-fp[1]["max_abs_e"], fp[0]))[:10]:
            L.append(f"| {p['hz']:g} | {p['K']:g} | {p['A']:g} | {p['max_abs_e']:.9g} | {_fmt(p['max_abs_e_error'])} | "
                     f"{p['max_abs_e'] / p['A']:.4g} | {p['order']} | {p['periods']} |")
        L.append("")
    ia, ih, ik = pick(g.A.size, MAX_PANELS), pick(g.hz.size, 12), pick(g.K.size, 10)
    sub = len(ia) < g.A.size or len(ih) < g.hz.size or len(ik) < g.K.size
    L.append("## max |e| over f x K, per A\n")
    L.append("Rows f [Hz], columns K; `n.s.` not settled, `error` failed."
             + (f" Evenly spaced subsets shown ({len(ia)} of {g.A.size} A values, {len(ih)} of {g.hz.size} "
                f"f values, {len(ik)} of {g.K.size} K values); every point is in sweep.csv." if sub else "") + "\n")
    V, S, F = result.max_abs_e, result.settled, result.failed
    for k in ia:
        L.append(f"### A = {g.A[k]:g}\n")
        L.append("| f \\ K | " + " | ".join(f"{g.K[j]:g}" for j in ik) + " |")
        L.append("|---" * (len(ik) + 1) + "|")
        for i in ih:
            cells = ["error" if F[i, j, k] else f"{V[i, j, k]:.4g}" if S[i, j, k] else "n.s." for j in ik]
            L.append(f"| {g.hz[i]:g} | " + " | ".join(cells) + " |")
        L.append("")
    return L


def _problems(result: SweepResult) -> list[str]:
    st, L = result.settings, []
    uns = [p for p in result.points if p["error"] is None and not p["settled"]]
    if uns:
        L.append("## Not settled\n")
        L.append(f"{len(uns)} point(s) have no periodic orbit verified within {st['max_periods']} periods (periods "
                 f"iterated, the last residual |P(x) - x| of the iteration, and why)"
                 + (", the first 20:" if len(uns) > 20 else ":") + "\n")
        L.append("| f [Hz] | K | A | periods | residual | tolerance | reason |")
        L.append("|---|---|---|---|---|---|---|")
        for p in uns[:20]:
            L.append(f"| {p['hz']:g} | {p['K']:g} | {p['A']:g} | {p['periods']} | {_fmt(p['residual'])} | "
                     f"{_fmt(p['tol'])} | {p['reason']} |")
        L.append("")
    bad = [p for p in result.points if p["error"] is not None]
    if bad or result.failures:
        L.append("## Failures\n")
        for p in bad[:20]:
            L.append(f"- f = {p['hz']:g} Hz, K = {p['K']:g}, A = {p['A']:g}: {p['error']}")
        for f in result.failures[:5]:
            L.append(f"\nTask {f['task']} ({len(f['points'])} points): {f['summary']}\n")
            L.append("```\n" + f["traceback"].rstrip() + "\n```")
        L.append("")
    return L


def sweep_markdown(result: SweepResult, files=()) -> str:
    """The text of sweep.md."""
    L = _head(result) + _tables(result) + _problems(result)
    if files:
        L.append("Files: " + ", ".join(f"`{n}`" for n in files) + "\n")
    return "\n".join(L)
