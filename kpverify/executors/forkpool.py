"""The fork pool: ``workers`` forked processes, one task per worker at a time.

Workers inherit every module loaded in the parent when the pool starts (at the first
``imap_unordered``) and ignore SIGINT; a worker that dies is blamed on exactly its task and
replaced, and an interruption terminates the pool at once (docs/executors.md).
"""

from __future__ import annotations

import contextlib
import os
import signal
from collections import deque

from .tasks import Executor, TaskFailure, call_item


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
            out = (index, True, call_item(fn, item))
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
