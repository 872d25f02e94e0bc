"""Running a sweep: points in strided tasks on an executor, stored in grid order whatever order they finish in."""

from __future__ import annotations

import math
import sys
import time

import numpy as np

from ..errors import ParameterError, ParameterTypeError
from .grid import SweepGrid
from .point import check_settings, failed_point, sweep_task
from .result import SweepResult

#: Points per task at most (tasks of a few seconds: fine progress, little lost on an interruption).
MAX_CHUNK = 16
#: Tasks per worker at least (when there are enough points): point costs vary 10x (a point that does
#: not settle runs its whole period budget), so many small tasks balance the workers.
TASKS_PER_WORKER = 8


def task_layout(n: int, chunk: int) -> list[list[int]]:
    """Strided tasks: task k holds flat indices k, k + n_tasks, ... (neighbouring points, of similar cost,
    go to different tasks, so tasks cost about the same)."""
    n_tasks = max(1, math.ceil(n / chunk))
    return [list(range(k, n, n_tasks)) for k in range(n_tasks)]


def run_sweep(grid: SweepGrid, *, executor=None, chunk: int | None = None, max_periods: int = 100, progress=None,
              completed: dict | None = None, on_task=None) -> SweepResult:
    """The steady state (``point.sweep_point``) at every point of ``grid``, in grid order.

    ``executor``: a :class:`kpverify.executors.Executor` (not closed here); None runs serially.
    ``chunk``: points per task (default: >= 8 tasks per worker when the grid allows, <= 16 points each).
    ``progress(done_points, total_points)`` is called in this process as tasks finish.
    ``completed``: points already computed (flat index -> (record, wall s, cpu s), e.g. from
    ``checkpoint.load_checkpoint``): only the others are computed.  ``on_task(records)`` gets
    each finished task's [(flat, record, wall s, cpu s)] (not a task that failed as a whole).
    """
    from ..executors import SerialExecutor, TaskFailure, chunk_size

    if not isinstance(grid, SweepGrid):
        raise ParameterTypeError("grid", "a SweepGrid", grid)
    settings = check_settings(max_periods)
    own = executor is None
    ex = SerialExecutor() if own else executor
    n = grid.size
    completed = dict(completed or {})
    pending = [i for i in range(n) if i not in completed]
    if chunk is None:
        chunk = chunk_size(len(pending), ex.workers, per_worker=TASKS_PER_WORKER, cap=MAX_CHUNK)
    elif isinstance(chunk, bool) or not isinstance(chunk, (int, np.integer)) or chunk < 1:
        raise ParameterError("chunk", "an integer >= 1 (points per task)", chunk)
    layout = [[pending[j] for j in idx] for idx in task_layout(len(pending), int(chunk))] if pending else []
    tasks = [(idx, [grid.point(i) for i in idx], settings) for idx in layout]
    points: list = [None] * n
    wall_pt, cpu_pt = [math.nan] * n, [math.nan] * n
    for flat, (rec, w, c) in completed.items():
        points[flat] = rec
        wall_pt[flat] = math.nan if w is None else w
        cpu_pt[flat] = math.nan if c is None else c
    failures = []
    done = len(completed)
    t0 = time.perf_counter()
    try:
        for k, value in ex.imap_unordered(sweep_task, tasks):
            idx = layout[k]
            if isinstance(value, TaskFailure):
                failures.append({"task": k, "points": list(idx), "summary": value.summary,
                                 "traceback": value.traceback})
                for i in idx:
                    points[i] = failed_point(*grid.point(i), "the task failed: " + value.summary)
            else:
                for flat, rec, w, c in value:
                    points[flat] = rec
                    wall_pt[flat], cpu_pt[flat] = w, c
                if on_task is not None:
                    on_task(value)
            done += len(idx)
            if progress is not None:
                progress(done, n)
    finally:
        if hasattr(progress, "close"):  # a live bar is taken down however the loop ends
            progress.close()
        if own:
            ex.close()
    wall = time.perf_counter() - t0
    timing = {"wall_s": wall, "executor": ex.description, "kind": ex.kind, "workers": ex.workers,
              "points_per_task": int(chunk), "tasks": len(layout), "resumed_points": len(completed),
              "point_wall_s_sum": float(np.nansum(wall_pt)), "point_cpu_s_sum": float(np.nansum(cpu_pt)),
              "point_wall_s": [None if math.isnan(w) else w for w in wall_pt],
              "point_cpu_s": [None if math.isnan(c) else c for c in cpu_pt]}
    return SweepResult(grid, settings, points, timing, failures)


class SweepProgress:
    """``progress`` for :func:`run_sweep`: on a terminal a live bar (``rich``); elsewhere a line on ``stream``
    at most every ``interval`` s, and at the end.  ``close()`` removes the bar."""

    def __init__(self, stream=None, interval: float = 2.0, prefix: str = "kpverify sweep: ", live: bool | None = None):
        from ..live import StepBar

        self.stream = stream if stream is not None else sys.stderr
        self.interval = interval
        self.prefix = prefix
        self.t0 = time.perf_counter()
        self._last = -math.inf
        self._bar = StepBar(prefix.rstrip(": ") + " points", 0, self.stream, live=live)
        self.live = self._bar.live
        self._started = False

    def __call__(self, done: int, total: int) -> None:
        if self.live:
            if not self._started:
                self._bar.total = total
                self._bar.__enter__()
                self._started = True
            self._bar.update(done, total=total)
            if done >= total:
                self.close()
            return
        now = time.perf_counter()
        if done < total and now - self._last < self.interval:
            return
        self._last = now
        el = now - self.t0
        eta = f", about {el * (total - done) / done:.0f} s left" if 0 < done < total else ""
        self.stream.write(f"{self.prefix}[{done}/{total} points] {el:.1f} s{eta}\n")
        self.stream.flush()

    def close(self) -> None:
        self._bar.close()
