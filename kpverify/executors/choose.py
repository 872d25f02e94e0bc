"""Choosing an executor: :func:`make_executor` (``auto``: dask on a scheduler, serial for one worker,
else the fork pool -- a local dask LocalCluster only when asked for with ``kind="dask"``), the checks
of ``workers`` and ``scheduler``, and :func:`chunk_size` (items per task)."""

from __future__ import annotations

import math

from ..errors import ParameterError
from .dask_cluster import DaskExecutor
from .dask_connect import SCHEDULER_EXPECTED
from .forkpool import ProcessExecutor
from .serial import SerialExecutor
from .tasks import Executor

KINDS = ("auto", "serial", "processes", "dask")
DASK_MISSING = "dask.distributed installed (pip install '.[distributed]')"


def distributed_available() -> bool:
    """True when ``dask.distributed`` can be imported."""
    try:
        import distributed  # noqa: F401
    except ImportError:
        return False
    return True


def check_workers(workers) -> int:
    """``workers`` as an int >= 1, or ParameterError naming ``workers``."""
    if isinstance(workers, bool) or not isinstance(workers, int):
        try:
            import numpy as np

            ok = isinstance(workers, np.integer)
        except ImportError:  # pragma: no cover
            ok = False
        if not ok:
            raise ParameterError("workers", "an integer >= 1", workers)
    if workers < 1:
        raise ParameterError("workers", "an integer >= 1", workers)
    return int(workers)


def check_scheduler(scheduler) -> str | None:
    """A non-empty address string (or None); reachability is checked when connecting."""
    if scheduler is None:
        return None
    if not isinstance(scheduler, str) or not scheduler.strip():
        raise ParameterError("scheduler", SCHEDULER_EXPECTED, scheduler)
    return scheduler.strip()


def make_executor(workers: int = 1, scheduler: str | None = None, kind: str = "auto") -> Executor:
    """The executor for ``workers`` local processes or the dask scheduler at ``scheduler`` (docs/executors.md).

    Raises ParameterError naming ``workers`` (not an int >= 1; dask needed but not installed),
    ``scheduler`` (empty, unreachable within ``CONNECT_TIMEOUT_S`` s, not a scheduler; dask not
    installed) or ``kind`` (unknown, or a scheduler with a kind other than auto/dask).
    """
    workers = check_workers(workers)
    scheduler = check_scheduler(scheduler)
    if kind not in KINDS:
        raise ParameterError("kind", f"one of {list(KINDS)}", kind)
    if scheduler is not None and kind not in ("auto", "dask"):
        raise ParameterError("scheduler", f"no scheduler with the {kind!r} executor (only with dask)", scheduler)
    if kind == "auto":
        if scheduler is not None:
            kind = "dask"
        elif workers == 1:
            kind = "serial"
        else:  # the fork pool starts in milliseconds; a LocalCluster costs seconds (docs/executors.md)
            kind = "processes"
    if kind == "serial":
        return SerialExecutor()
    if kind == "processes":
        return ProcessExecutor(workers)
    if not distributed_available():
        raise ParameterError("scheduler" if scheduler is not None else "workers", DASK_MISSING,
                             scheduler if scheduler is not None else workers)
    return DaskExecutor(workers, scheduler)


def chunk_size(n_items: int, workers: int, *, per_worker: int = 4, cap: int | None = None) -> int:
    """Items per task so that there are >= ``per_worker`` tasks per worker (fewer items: one each), at most ``cap``."""
    if n_items <= 0:
        return 1
    size = max(1, math.ceil(n_items / (per_worker * max(1, workers))))
    return min(size, cap) if cap else size
