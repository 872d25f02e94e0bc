"""The dask executor: tasks on the dask.distributed cluster at ``scheduler``, or on a LocalCluster of
``workers`` processes (one thread each, 127.0.0.1, no dashboard) that it starts and stops.

Tasks travel as cloudpickle bytes; modules a worker may not import are shipped by value
(:mod:`.shipping`); an interruption cancels the futures and closes the client and any
LocalCluster at once (docs/executors.md).
"""

from __future__ import annotations

import contextlib
import logging
import os
import signal
import threading

from ..errors import ParameterError
from .dask_connect import SCHEDULER_EXPECTED, disarm_failed_client, probe
from .shipping import modules_to_ship, warm_up
from .tasks import Executor, TaskFailure, call_item

#: Seconds to wait for a dask scheduler before giving up (``make_executor(scheduler=...)``).
CONNECT_TIMEOUT_S = 10.0


def _dask_call(payload: bytes):
    """Run a task sent as cloudpickle bytes of (fn, item).

    dask pickles task arguments with plain pickle (classes by reference) unless the top-level
    object belongs to a module registered by value, so an item whose class lives in a module the
    worker cannot import would fail to deserialize *inside dask's comm layer* -- which kills the
    worker's connection, and the task is retried forever.  Unpickled here, such a failure is an
    ordinary exception of the task, and comes back as a TaskFailure.
    """
    import pickle

    fn, item = pickle.loads(payload)
    return call_item(fn, item)


@contextlib.contextmanager
def _sigint_ignored():
    """SIGINT ignored while worker processes start, so they inherit SIG_IGN (the parent owns Ctrl-C)."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    old = signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, old)


class DaskExecutor(Executor):
    """Tasks on a dask.distributed cluster: the one at ``scheduler``, or a LocalCluster of ``workers`` processes."""

    kind = "dask"

    def __init__(self, workers: int = 1, scheduler: str | None = None, timeout: float | None = None):
        super().__init__(workers)
        import distributed

        timeout = CONNECT_TIMEOUT_S if timeout is None else timeout

        self.scheduler = scheduler
        self.cluster = None
        self.client = None
        self._scratch = None
        self._shipped: set[str] = set()
        self.connected = None
        if scheduler is not None:
            probe(scheduler, timeout)  # a bad or dead address fails here, before a Client exists
            try:
                self.client = distributed.Client(scheduler, timeout=timeout, set_as_default=False)
            except Exception as exc:  # noqa: BLE001 - bad address, refused, timed out, not a scheduler
                disarm_failed_client(exc, distributed.Client)
                raise ParameterError("scheduler", SCHEDULER_EXPECTED,
                                     f"{scheduler} ({type(exc).__name__}: {str(exc).splitlines()[0] if str(exc) else ''})"
                                     ) from None
            try:
                info = self.client.scheduler_info()
                self.connected = sum(w.get("nthreads", 1) for w in info.get("workers", {}).values())
            except Exception:  # noqa: BLE001 - the count is for chunking and the description only
                self.connected = None
            self.workers = max(1, self.connected or workers)
        else:
            import tempfile

            self._scratch = tempfile.mkdtemp(prefix="kpverify-dask-")
            import dask

            try:
                # worker-saturation 1: a worker holds only the task it runs (the default 1.1 queues a second
                # one on it, which can leave the other worker idle at the end of a run of long tasks)
                with _sigint_ignored(), dask.config.set({"distributed.scheduler.worker-saturation": 1.0}):
                    self.cluster = distributed.LocalCluster(
                        n_workers=workers, threads_per_worker=1, processes=True, host="127.0.0.1",
                        dashboard_address=None, silence_logs=logging.CRITICAL, local_directory=self._scratch,
                        # no dashboard; the scheduler's small HTTP server (metrics) on a free port, not on
                        # 8787, which another cluster on this machine may hold
                        scheduler_kwargs={"dashboard": False, "dashboard_address": "127.0.0.1:0"})
                self.client = distributed.Client(self.cluster, set_as_default=False)
            except BaseException:
                self.close()
                raise
        try:
            self.client.run(warm_up)
        except Exception:  # noqa: BLE001 - a worker without kpverify: its tasks will say so
            pass

    @property
    def description(self) -> str:
        addr = getattr(self.client, "scheduler", None)
        addr = getattr(addr, "address", None) or self.scheduler or "?"
        if self.cluster is not None:
            return (f"dask LocalCluster, {self.workers} worker process{'es' if self.workers != 1 else ''} "
                    f"on 127.0.0.1 (scheduler {addr})")
        if self.connected == 0 and self.client is not None:  # workers may have joined since
            with contextlib.suppress(Exception):
                n = sum(w.get("nthreads", 1) for w in self.client.scheduler_info()["workers"].values())
                if n:
                    self.connected = self.workers = n
        if self.connected == 0:
            return f"dask cluster at {addr} (no workers connected yet: the tasks wait for `dask worker`)"
        return f"dask cluster at {addr} ({self.workers} worker thread{'s' if self.workers != 1 else ''})"

    def processes(self) -> list:
        """The pids of the LocalCluster's worker processes (empty for a remote cluster)."""
        if self.cluster is None:
            return []
        pids = []
        for w in list(getattr(self.cluster, "workers", {}).values()):
            pid = getattr(getattr(w, "process", None), "pid", None)
            if pid:
                pids.append(pid)
        return pids

    def _ship(self, fn, items) -> None:
        try:
            import cloudpickle
        except ImportError:  # pragma: no cover - distributed requires cloudpickle
            return
        for mod in modules_to_ship([fn, *items]):
            if mod.__name__ not in self._shipped:
                with contextlib.suppress(Exception):
                    cloudpickle.register_pickle_by_value(mod)
                self._shipped.add(mod.__name__)

    def imap_unordered(self, fn, items):
        if self._closed:
            raise RuntimeError("imap_unordered on a closed executor")
        from distributed import as_completed

        items = list(items)
        if not items:
            return
        self._ship(fn, items)
        token = os.urandom(6).hex()
        name = getattr(fn, "__name__", "task")
        keys = [f"kpverify-{name}-{token}-{i}" for i in range(len(items))]
        import cloudpickle

        payloads = []
        for item in items:
            try:
                payloads.append(cloudpickle.dumps((fn, item)))
            except Exception as exc:  # noqa: BLE001 - an item that cannot be pickled fails alone
                payloads.append(TaskFailure.from_exception(exc, prefix="the task could not be pickled: "))
        failed = {i: p for i, p in enumerate(payloads) if isinstance(p, TaskFailure)}
        for i, failure in failed.items():
            yield i, failure
        todo = [i for i in range(len(items)) if i not in failed]
        if not todo:
            return
        futures = self.client.map(_dask_call, [payloads[i] for i in todo], key=[keys[i] for i in todo], pure=False)
        index = {f.key: (j, i) for j, (f, i) in enumerate(zip(futures, todo))}
        completed = False
        try:
            for fut in as_completed(futures, loop=self.client.loop):
                j, i = index[fut.key]
                futures[j] = None
                if fut.status == "finished":
                    try:
                        value = fut.result()
                    except Exception as exc:  # noqa: BLE001 - e.g. the result could not be fetched
                        value = TaskFailure.from_exception(exc)
                else:
                    value = self._failure(fut)
                fut.release()
                yield i, value
            completed = True
        finally:
            if not completed:
                left = [f for f in futures if f is not None]
                with contextlib.suppress(Exception):
                    self.client.cancel(left, force=True)
                self.close()  # stop the running workers (a LocalCluster's processes) now

    @staticmethod
    def _failure(fut) -> TaskFailure:
        try:
            exc = fut.exception(timeout=5)
        except Exception as e:  # noqa: BLE001 - cancelled or lost
            return TaskFailure.from_exception(e, tb=None)
        if exc is None:  # pragma: no cover - status not "finished" but no exception
            return TaskFailure(f"TaskFailed: dask task status {fut.status}")
        try:
            tb = fut.traceback(timeout=5)
        except Exception:  # noqa: BLE001
            tb = None
        return TaskFailure.from_exception(exc, tb=tb)

    def close(self) -> None:
        if self._closed:
            return
        self._closed = True
        client, cluster, self.client, self.cluster = self.client, self.cluster, None, None
        quiet = contextlib.nullcontext()
        if cluster is not None:
            with contextlib.suppress(ImportError):
                from distributed.utils import silence_logging_cmgr

                quiet = silence_logging_cmgr(logging.CRITICAL)  # no shutdown chatter of our own cluster
        with quiet:
            if client is not None:
                with contextlib.suppress(Exception):
                    client.close(timeout=10)
            if cluster is not None:
                with contextlib.suppress(Exception):
                    cluster.close(timeout=10)
        if self._scratch is not None:
            import shutil

            shutil.rmtree(self._scratch, ignore_errors=True)
            self._scratch = None
