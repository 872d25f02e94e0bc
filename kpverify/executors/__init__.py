"""Running independent tasks serially, on a fork process pool, or on dask.distributed.

``make_executor(workers, scheduler, kind)`` returns an :class:`Executor`, whose one method
``ex.imap_unordered(fn, items)`` yields ``(index, value)`` as the tasks finish; a task that
raised, died with its worker or could not be pickled yields ``(index, TaskFailure)``.
Results never depend on the executor: tasks are independent and deterministic, and the
caller orders them by index.  The executors, their interruption and the dask set-up are
described in docs/executors.md.
"""

from __future__ import annotations

from .choose import (DASK_MISSING, KINDS, check_scheduler, check_workers, chunk_size, distributed_available,
                     make_executor)
from .dask_cluster import CONNECT_TIMEOUT_S, DaskExecutor
from .dask_connect import SCHEDULER_EXPECTED
from .forkpool import ProcessExecutor
from .serial import SerialExecutor
from .shipping import WARM_MODULES, modules_to_ship
from .tasks import Executor, TaskFailure

__all__ = ["CONNECT_TIMEOUT_S", "DASK_MISSING", "DaskExecutor", "Executor", "KINDS", "ProcessExecutor",
           "SCHEDULER_EXPECTED", "SerialExecutor", "TaskFailure", "WARM_MODULES", "check_scheduler",
           "check_workers", "chunk_size", "distributed_available", "make_executor", "modules_to_ship"]
