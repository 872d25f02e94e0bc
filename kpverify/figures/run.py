"""The entry points: every number of Figs. 3-5 (``compute_figures``) and the files (``run_figures``)."""

from __future__ import annotations

import json
import time
from pathlib import Path

from ..io import write_text_atomic
from ..operators.msma import MSMAModel
from .common import FIG5_HZ, GAINS
from .fig3 import assess_fig3, fig3_case, plot_fig3
from .fig4 import assess_fig4, fig4_case, plot_fig4
from .fig5 import assess_fig5, fig5_case, fig5_slopes, plot_fig5
from .table import jsonable, markdown


def figure_steps(quick: bool = False) -> int:
    """How many cases :func:`compute_figures` runs (the total its ``progress`` counts to)."""
    return len(GAINS) * (2 + (2 if quick else len(FIG5_HZ))) + 1


def compute_figures(*, quick: bool = False, progress=None) -> dict:
    """All numbers of Figs. 3-5 (plot data under keys starting with ``_``).

    ``progress(done, total, label)`` is called after each case (``total = figure_steps(quick)``)."""
    op = MSMAModel()
    notes: list[str] = []
    t0 = time.perf_counter()
    res = {"quick": quick, "model": op.to_dict(), "notes": notes}
    total, done = figure_steps(quick), 0

    def step(label: str) -> None:
        nonlocal done
        done += 1
        if progress is not None:
            progress(done, total, label)

    def guarded(fn, *a, **kw):
        try:
            return fn(*a, **kw)
        except Exception as exc:  # a failing case is reported, not fatal for the others
            notes.append(f"FAILED: {fn.__name__}{a[1:]} {kw} raised {type(exc).__name__}: {exc}")
            return None
        finally:
            step(_step_label(fn.__name__, a[1:]))

    res["fig3"] = [c for c in (guarded(fig3_case, op, K, 3.0, 600 if quick else 3000, notes=notes) for K in GAINS) if c]
    res["fig4"] = [c for c in (guarded(fig4_case, op, K, 0.2 if quick else 3.0, 100 if quick else 1500, notes=notes)
                               for K in GAINS) if c]
    hzs = (1.0, 10.0) if quick else FIG5_HZ
    res["fig5_max_periods"] = max_periods = 10 if quick else 100
    res["fig5"] = [c for c in (guarded(fig5_case, op, hz, K, max_periods=max_periods, notes=notes)
                               for hz in hzs for K in GAINS) if c]
    res["fig5_slopes"] = fig5_slopes(op)
    step("Fig. 5 slopes")
    res["assessment"] = {
        "fig3": assess_fig3(res["fig3"]) if len(res["fig3"]) == len(GAINS) else "not computed (see notes)",
        "fig4": assess_fig4(res["fig4"]) if res["fig4"] else "not computed (see notes)",
        "fig5": assess_fig5(res["fig5"], res["fig5_slopes"]) if res["fig5"] else "not computed (see notes)",
    }
    res["wall_s"] = time.perf_counter() - t0
    return res


def _step_label(name: str, args) -> str:
    what = {"fig3_case": "Fig. 3, K = {}", "fig4_case": "Fig. 4, K = {}",
            "fig5_case": "Fig. 5, {} Hz, K = {}"}.get(name, name)
    return what.format(*(f"{a:g}" for a in args[:what.count("{}")]))


def run_figures(out_dir, *, quick: bool = False, progress=None) -> list[Path]:
    """Reproduce Figs. 3-5 into ``out_dir``: PNGs, ``figures.md`` and ``figures.json``; return the paths.

    ``progress``: as for :func:`compute_figures`.  ``quick=True`` (for tests) shortens the Fig. 4 horizon to 0.2 s and runs Fig. 5 at 1 and
    10 Hz only with a 10-period budget; its verdicts are not meaningful.
    """
    out = Path(out_dir)
    res = compute_figures(quick=quick, progress=progress)
    paths: list[Path] = []
    if res["fig3"]:
        paths += plot_fig3(res["fig3"], out)
    if res["fig4"]:
        paths += plot_fig4(res["fig4"], out)
    if res["fig5"]:
        paths += plot_fig5(res["fig5"], res["fig5_slopes"], out)
    res["files"] = [p.name for p in paths] + ["figures.md", "figures.json"]
    paths.append(write_text_atomic(out / "figures.md", markdown(res)))
    paths.append(write_text_atomic(out / "figures.json", json.dumps(jsonable(res), indent=2) + "\n"))
    return paths


class FiguresProgress:
    """``progress`` for :func:`run_figures` (a context manager): a live bar on a terminal, else a line per case."""

    def __init__(self, stream=None, *, live: bool | None = None, quick: bool = False):
        from ..live import StepBar

        self.bar = StepBar("kpverify figures", figure_steps(quick), stream, live=live, lines=True)

    def __enter__(self):
        self.bar.__enter__()
        return self

    def __call__(self, done: int, total: int, label: str) -> None:
        self.bar.update(done, label, total=total)

    def __exit__(self, *exc):
        self.bar.close()
        return False

