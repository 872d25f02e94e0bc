"""Running independent tasks in parallel: serially, on a fork process pool, or on dask.distributed.

``make_executor(workers, scheduler, kind)`` returns an :class:`Executor`; its one method

    for index, value in ex.imap_unordered(fn, items): ...

runs ``fn`` on every item and yields ``(index, value)`` as the tasks finish (``index`` is the
position of the item in ``items``).  A tuple item is unpacked into ``fn``'s positional
arguments (like ``itertools.starmap``); any other item is passed as the single argument
(wrap a tuple argument in a 1-tuple).  ``fn`` must be a module-level function.

* A task that raised yields ``(index, TaskFailure)``: the exception's one-line summary and
  its traceback text.  So does a task whose worker process died (killed, out of memory,
  a crash in C code), and an item or result that cannot be pickled.
* On ``KeyboardInterrupt`` (or any exception) while waiting, or when the generator is
  closed early, the tasks that have not started are cancelled and the running workers are
  stopped at once: the fork pool terminates its processes; dask cancels the futures and
  closes the client and the LocalCluster it started.  (Tasks already running on a remote
  cluster cannot be stopped from the client: their results are dropped.)
* Workers of the fork pool and of a LocalCluster ignore SIGINT: Ctrl-C belongs to the parent,
  which then stops them.

Executors (``kind``):

``serial``
    ``fn`` in this process, in order.
``processes``
    a pool of forked processes (``fork`` start method: workers inherit every module and
    object loaded in the parent when the pool starts -- at the first ``imap_unordered``).
    Each worker runs one task at a time, so a dead worker is blamed on exactly its task
    and replaced; the other tasks go on.
``dask``
    ``distributed.Client`` on the scheduler at ``scheduler`` (a cluster started with
    ``dask scheduler`` / ``dask worker``), or on a ``LocalCluster`` of ``workers`` processes
    (one thread each) on 127.0.0.1 without dashboard.  Items and results are pickled with
    cloudpickle; modules of ``fn`` and of the items that are not installed packages (e.g. a
    user's claims file) are registered with ``cloudpickle.register_pickle_by_value`` so the
    workers do not need to import them; ``kpverify`` itself must be installed on the workers.
    A scheduler address is checked first (it parses, takes a TCP connection and answers dask's
    ``identity`` call, within ``CONNECT_TIMEOUT_S``); a LocalCluster runs with
    ``worker-saturation`` 1 (a worker holds only the task it runs) and imports ``WARM_MODULES``
    on its workers when it starts.  A script that starts a LocalCluster needs the
    ``if __name__ == "__main__":`` guard: the worker processes are spawned and import it.
``auto``
    ``dask`` on a scheduler if one is given; else ``serial`` for one worker; else a
    LocalCluster if ``distributed`` is installed (``pip install '.[distributed]'``), or the
    fork pool if not.

Results never depend on the executor: tasks are independent and deterministic, and the
caller orders them by index.
"""

from __future__ import annotations

import contextlib
import inspect
import logging
import math
import os
import signal
import sys
import threading
import traceback
from collections import deque
from dataclasses import dataclass
from typing import Callable, Iterable, Iterator

from .errors import ParameterError

KINDS = ("auto", "serial", "processes", "dask")
#: Seconds to wait for a dask scheduler before giving up (``--scheduler``).
CONNECT_TIMEOUT_S = 10.0
DASK_MISSING = "dask.distributed installed (pip install '.[distributed]')"
SCHEDULER_EXPECTED = "a reachable dask scheduler address such as tcp://host:8786"
#: Imported on every dask worker when the executor starts (the fork pool inherits them from the parent), so the
#: first tasks do not pay the imports of the solver stack (about a second per worker).
WARM_MODULES = ("kpverify.solvers", "kpverify.figures", "scipy.optimize")


# --------------------------------------------------------------------------- failures


@dataclass(frozen=True)
class TaskFailure:
    """A task that did not return: ``summary`` is one line (``ValueError: ...``), ``traceback`` the full text."""

    summary: str
    traceback: str = ""

    @classmethod
    def from_exception(cls, exc: BaseException, tb=None, prefix: str = "") -> "TaskFailure":
        text = (str(exc).strip().splitlines() or [""])[0]
        summary = f"{prefix}{type(exc).__name__}: {text}" if text else f"{prefix}{type(exc).__name__}"
        if tb is None:
            tb = exc.__traceback__
        lines = traceback.format_exception(type(exc), exc, tb)
        return cls(summary[:500], "".join(lines))

    def __str__(self) -> str:
        return self.summary


def _call(fn, item):
    return fn(*item) if isinstance(item, tuple) else fn(item)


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
    return _call(fn, item)


# --------------------------------------------------------------------------- base class


class Executor:
    """Runs independent tasks; a context manager (``close()`` on exit, idempotent)."""

    kind = "base"

    def __init__(self, workers: int = 1):
        self.workers = workers
        self._closed = False

    @property
    def description(self) -> str:  # pragma: no cover - overridden
        return self.kind

    def imap_unordered(self, fn: Callable, items: Iterable) -> Iterator[tuple[int, object]]:
        raise NotImplementedError  # pragma: no cover

    def close(self) -> None:
        self._closed = True

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
        return False

    def __repr__(self) -> str:
        return f"<{type(self).__name__} {self.description}>"


class SerialExecutor(Executor):
    """Every task in this process, in order."""

    kind = "serial"

    def __init__(self):
        super().__init__(1)

    @property
    def description(self) -> str:
        return "serial (this process)"

    def imap_unordered(self, fn, items):
        for i, item in enumerate(items):
            try:
                value = _call(fn, item)
            except Exception as exc:  # noqa: BLE001 - reported to the caller
                value = TaskFailure.from_exception(exc)
            yield i, value


# --------------------------------------------------------------------------- fork pool


def _fork_context():
    import multiprocessing as mp

    try:
        return mp.get_context("fork")  # workers inherit the loaded modules; no re-import of __main__
    except ValueError:  # pragma: no cover - platforms without fork
        return mp.get_context("spawn")


def _pool_worker(conn, close_fds=()) -> None:
    """A fork-pool worker: receive (index, pickled (fn, item)), send (index, ok, value); None ends it.

    ``close_fds``: the parent's ends of this worker's and the other workers' pipes, inherited by the
    fork; closed so that the parent's death is an EOF here (no orphan waits forever).
    """
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # Ctrl-C is the parent's: it terminates the workers
    with contextlib.suppress(AttributeError, ValueError):
        signal.pthread_sigmask(signal.SIG_UNBLOCK, {signal.SIGINT})
    for fd in close_fds:
        with contextlib.suppress(OSError):
            os.close(fd)
    from multiprocessing.reduction import ForkingPickler

    while True:
        try:
            msg = conn.recv()
        except (EOFError, OSError, KeyboardInterrupt):
            return
        if msg is None:
            return
        index, payload = msg
        try:
            fn, item = ForkingPickler.loads(payload)
            out = (index, True, _call(fn, item))
        except Exception as exc:  # noqa: BLE001 - reported to the parent
            out = (index, False, TaskFailure.from_exception(exc))
        try:
            conn.send(out)
        except Exception as exc:  # noqa: BLE001 - e.g. a result that cannot be pickled
            conn.send((index, False, TaskFailure.from_exception(exc, prefix="the result could not be sent: ")))


class _Worker:
    def __init__(self, ctx, others=()):
        parent, child = ctx.Pipe(duplex=True)
        fds = [parent.fileno()] + [w.conn.fileno() for w in others] if ctx.get_start_method() == "fork" else []
        self.proc = ctx.Process(target=_pool_worker, args=(child, fds), daemon=True, name="kpverify-worker")
        blocked = False
        try:  # no SIGINT between the fork and the worker's SIG_IGN
            signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGINT})
            blocked = True
        except (AttributeError, ValueError):  # pragma: no cover - no pthread_sigmask
            pass
        try:
            self.proc.start()
        finally:
            if blocked:
                signal.pthread_sigmask(signal.SIG_UNBLOCK, {signal.SIGINT})
        child.close()
        self.conn = parent
        self.task: int | None = None

    def stop(self, now: bool) -> None:
        if not now and self.proc.is_alive():
            with contextlib.suppress(Exception):
                self.conn.send(None)
            self.proc.join(timeout=2)
        if self.proc.is_alive():
            with contextlib.suppress(Exception):
                self.proc.terminate()
            self.proc.join(timeout=2)
            if self.proc.is_alive():  # pragma: no cover - SIGTERM ignored
                with contextlib.suppress(Exception):
                    self.proc.kill()
                self.proc.join(timeout=2)
        with contextlib.suppress(Exception):
            self.conn.close()
        with contextlib.suppress(Exception):
            self.proc.close()


class ProcessExecutor(Executor):
    """A pool of ``workers`` forked processes, one task per worker at a time."""

    kind = "processes"

    def __init__(self, workers: int):
        super().__init__(workers)
        self._ctx = _fork_context()
        self._pool: list[_Worker] = []

    @property
    def description(self) -> str:
        method = self._ctx.get_start_method()
        return f"{self.workers} local worker process{'es' if self.workers != 1 else ''} ({method} pool)"

    def processes(self) -> list:
        """The live worker processes (``multiprocessing.Process``)."""
        return [w.proc for w in self._pool if w.proc.is_alive()]

    def _start(self, n: int) -> None:
        while len(self._pool) < n:
            self._pool.append(_Worker(self._ctx, self._pool))

    def _stop_all(self, now: bool) -> None:
        pool, self._pool = self._pool, []
        if now:
            for w in pool:  # SIGTERM to every worker first, then wait: stopping takes one join, not n
                if w.proc.is_alive():
                    with contextlib.suppress(Exception):
                        w.proc.terminate()
        for w in pool:
            w.stop(now)

    def imap_unordered(self, fn, items):
        if self._closed:
            raise RuntimeError("imap_unordered on a closed executor")
        from multiprocessing.connection import wait
        from multiprocessing.reduction import ForkingPickler

        pending = deque(enumerate(items))
        if not pending:
            return
        completed = False
        try:
            self._start(min(self.workers, len(pending)))
            while True:
                failed, lost = [], []
                for w in self._pool:  # one task per idle worker
                    while w.task is None and pending:
                        i, item = pending.popleft()
                        try:
                            payload = bytes(ForkingPickler.dumps((fn, item)))
                        except Exception as exc:  # noqa: BLE001 - an unpicklable item fails its task only
                            failed.append((i, TaskFailure.from_exception(exc, prefix="the task could not be sent: ")))
                            continue
                        try:
                            w.conn.send((i, payload))
                        except OSError:  # the idle worker had died: the task goes back, the worker is replaced
                            pending.appendleft((i, item))
                            lost.append(w)
                            break
                        w.task = i
                for w in lost:
                    self._pool.remove(w)
                    w.stop(now=True)
                if lost:
                    self._start(min(self.workers, len(self._pool) + len(pending)))
                for i, f in failed:
                    yield i, f
                busy = [w for w in self._pool if w.task is not None]
                if not busy:
                    if not pending:
                        break
                    continue
                ready = wait([w.conn for w in busy] + [w.proc.sentinel for w in busy])
                for w in busy:
                    if w.conn not in ready and w.proc.sentinel not in ready:
                        continue
                    i = w.task
                    try:
                        got = w.conn.recv() if w.conn.poll() else None
                    except (EOFError, OSError):
                        got = None
                    if got is None:  # the process died with the task
                        w.proc.join(timeout=5)
                        code, pid = w.proc.exitcode, w.proc.pid
                        how = f"killed by signal {-code}" if code is not None and code < 0 else f"exit code {code}"
                        w.task = None
                        self._pool.remove(w)
                        w.stop(now=True)
                        if pending:
                            self._start(len(self._pool) + 1)
                        yield i, TaskFailure(f"WorkerDied: the worker process running task {i} died ({how})",
                                             f"worker process {pid} ended ({how}) while running task {i}\n")
                        continue
                    _, ok, value = got
                    w.task = None
                    yield i, value
            completed = True
        finally:
            if not completed:  # interrupted, closed early or failed: stop the workers now
                self._stop_all(now=True)

    def close(self) -> None:
        if self._closed:
            return
        self._closed = True
        self._stop_all(now=False)


# --------------------------------------------------------------------------- dask


def _warm_up(modules=WARM_MODULES) -> list:
    """Import ``modules`` in a dask worker; the names that failed."""
    import importlib

    failed = []
    for name in modules:
        try:
            importlib.import_module(name)
        except Exception:  # noqa: BLE001 - the tasks will report it
            failed.append(name)
    return failed


def _installed_locations() -> tuple[str, ...]:
    import sysconfig

    roots = {sys.prefix, sys.base_prefix, sys.exec_prefix, sys.base_exec_prefix}
    for key in ("stdlib", "platstdlib", "purelib", "platlib"):
        with contextlib.suppress(Exception):
            roots.add(sysconfig.get_paths()[key])
    return tuple(os.path.realpath(r) + os.sep for r in roots if r)


def modules_to_ship(objects) -> list:
    """Modules of ``objects`` (functions, classes, instances; one level into tuples, lists and dict values)
    that are not ``kpverify``, ``__main__`` (cloudpickle ships it by value anyway), builtins, or
    installed under this Python's prefix: the ones a remote worker may not be able to import."""
    roots = _installed_locations()
    found, seen = [], set()

    def visit(obj, depth):
        if depth < 1 and isinstance(obj, (tuple, list)):
            for o in obj:
                visit(o, depth + 1)
            return
        if depth < 1 and isinstance(obj, dict):
            for o in obj.values():
                visit(o, depth + 1)
            return
        if isinstance(obj, type) or inspect.isfunction(obj) or inspect.ismethod(obj) or inspect.isbuiltin(obj):
            name = getattr(obj, "__module__", None)
        else:
            name = type(obj).__module__
        if not name or name in seen:
            return
        seen.add(name)
        top = name.split(".")[0]
        if name == "__main__" or top in ("kpverify", "builtins") or top in sys.stdlib_module_names:
            return
        mod = sys.modules.get(name)
        path = getattr(mod, "__file__", None)
        if mod is None or not path:
            return
        if os.path.realpath(path).startswith(roots):
            return
        found.append(mod)

    for obj in objects:
        visit(obj, 0)
    return found


def _probe(address: str, timeout: float) -> None:
    """ParameterError naming --scheduler unless ``address`` parses and (tcp/tls/ws) takes a connection.

    A ``distributed.Client`` whose constructor fails can still try to close itself at interpreter exit
    (a traceback and a 20 s wait), so the usual failures are caught here, before one exists.
    """
    import socket

    from distributed.comm import get_address_host_port, parse_address

    try:
        scheme, _ = parse_address(address)
        host, port = get_address_host_port(address)
    except Exception as exc:  # noqa: BLE001 - unknown scheme, no port, ...
        raise ParameterError("--scheduler", SCHEDULER_EXPECTED, f"{address} ({str(exc).splitlines()[0]})") from None
    if scheme in ("tcp", "tls", "ws", "wss"):
        try:
            socket.create_connection((host, port), timeout=timeout).close()
        except OSError as exc:
            why = "timed out" if isinstance(exc, TimeoutError) else (exc.strerror or str(exc) or type(exc).__name__)
            raise ParameterError("--scheduler", SCHEDULER_EXPECTED, f"{address} (cannot connect: {why})") from None
    if scheme == "tcp":  # something listens: is it a scheduler? (a Client would wait forever on a silent port)
        why = _identify(address, timeout)
        if why:
            raise ParameterError("--scheduler", SCHEDULER_EXPECTED, f"{address} ({why})")


def _identify(address: str, timeout: float) -> str | None:
    """None if the scheduler at ``address`` answers dask's ``identity`` within ``timeout`` s, else why not."""
    import asyncio
    from concurrent.futures import ThreadPoolExecutor

    from distributed.comm import connect

    async def ask():
        comm = await connect(address, timeout=timeout)
        try:
            await comm.write({"op": "identity", "reply": True})
            return await comm.read()
        finally:
            comm.abort()

    def run():
        return asyncio.run(asyncio.wait_for(ask(), timeout))

    pool = ThreadPoolExecutor(1, thread_name_prefix="kpverify-probe")  # own thread: no clash with a running loop
    try:
        answer = pool.submit(run).result(timeout + 5)
    except Exception as exc:  # noqa: BLE001 - timed out, garbage, closed
        text = str(exc).splitlines()[0] if str(exc) else ""
        if isinstance(exc, TimeoutError) or "Timeout" in type(exc).__name__:
            return f"no answer from a dask scheduler within {timeout:g} s"
        return f"not a dask scheduler: {type(exc).__name__}{': ' + text if text else ''}"
    finally:
        pool.shutdown(wait=False)
    if not isinstance(answer, dict) or answer.get("type") != "Scheduler":
        return f"not a dask scheduler: it answered {str(answer)[:60]!r}"
    return None


def _disarm_failed_client(exc: BaseException, client_cls) -> None:
    """A Client whose constructor raised closes itself again when collected -- on a loop that no longer
    runs: a 2 x timeout wait and a traceback at exit.  Find it in the traceback, stop its loop, mark it closed."""
    tb = exc.__traceback__
    seen = set()
    while tb is not None:
        obj = tb.tb_frame.f_locals.get("self")
        if isinstance(obj, client_cls) and id(obj) not in seen:
            seen.add(id(obj))
            with contextlib.suppress(Exception):
                obj.status = "closed"
            with contextlib.suppress(Exception):
                obj._loop_runner.stop()
        tb = tb.tb_next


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
            _probe(scheduler, timeout)  # a bad or dead address fails here, before a Client exists
            try:
                self.client = distributed.Client(scheduler, timeout=timeout, set_as_default=False)
            except Exception as exc:  # noqa: BLE001 - bad address, refused, timed out, not a scheduler
                _disarm_failed_client(exc, distributed.Client)
                raise ParameterError("--scheduler", SCHEDULER_EXPECTED,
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
            self.client.run(_warm_up)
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


# --------------------------------------------------------------------------- factory


def distributed_available() -> bool:
    """True when ``dask.distributed`` can be imported."""
    try:
        import distributed  # noqa: F401
    except ImportError:
        return False
    return True


def check_workers(workers) -> int:
    """``workers`` as an int >= 1, or ParameterError naming ``--workers``."""
    if isinstance(workers, bool) or not isinstance(workers, int):
        try:
            import numpy as np

            ok = isinstance(workers, np.integer)
        except ImportError:  # pragma: no cover
            ok = False
        if not ok:
            raise ParameterError("--workers", "an integer >= 1", workers)
    if workers < 1:
        raise ParameterError("--workers", "an integer >= 1", workers)
    return int(workers)


def check_scheduler(scheduler) -> str | None:
    """A non-empty address string (or None); reachability is checked when connecting."""
    if scheduler is None:
        return None
    if not isinstance(scheduler, str) or not scheduler.strip():
        raise ParameterError("--scheduler", SCHEDULER_EXPECTED, scheduler)
    return scheduler.strip()


def make_executor(workers: int = 1, scheduler: str | None = None, kind: str = "auto") -> Executor:
    """The executor for ``workers`` local processes or the dask scheduler at ``scheduler`` (see the module doc).

    Raises ParameterError naming ``--workers`` (not an int >= 1; dask needed but not installed),
    ``--scheduler`` (empty, unreachable within ``CONNECT_TIMEOUT_S`` s, not a scheduler; dask not
    installed) or ``kind`` (unknown, or a scheduler with a kind other than auto/dask).
    """
    workers = check_workers(workers)
    scheduler = check_scheduler(scheduler)
    if kind not in KINDS:
        raise ParameterError("kind", f"one of {list(KINDS)}", kind)
    if scheduler is not None and kind not in ("auto", "dask"):
        raise ParameterError("--scheduler", f"no scheduler with the {kind!r} executor (only with dask)", scheduler)
    if kind == "auto":
        if scheduler is not None:
            kind = "dask"
        elif workers == 1:
            kind = "serial"
        else:
            kind = "dask" if distributed_available() else "processes"
    if kind == "serial":
        return SerialExecutor()
    if kind == "processes":
        return ProcessExecutor(workers)
    if not distributed_available():
        raise ParameterError("--scheduler" if scheduler is not None else "--workers", DASK_MISSING,
                             scheduler if scheduler is not None else workers)
    return DaskExecutor(workers, scheduler)


def chunk_size(n_items: int, workers: int, *, per_worker: int = 4, cap: int | None = None) -> int:
    """Items per task so that there are >= ``per_worker`` tasks per worker (fewer items: one each), at most ``cap``."""
    if n_items <= 0:
        return 1
    size = max(1, math.ceil(n_items / (per_worker * max(1, workers))))
    return min(size, cap) if cap else size


__all__ = ["CONNECT_TIMEOUT_S", "DaskExecutor", "Executor", "KINDS", "ProcessExecutor", "SerialExecutor",
           "TaskFailure", "check_scheduler", "check_workers", "chunk_size", "distributed_available",
           "make_executor", "modules_to_ship"]
