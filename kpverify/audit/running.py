"""Running claims: one claim through the engine (``run_one``), many serially or in worker processes.

Each claim is searched with its own seed, ``claim_seed(seed, key) = seed + crc32(key)``, and a
deterministic work budget (``engine.PROFILES``), so results do not depend on which claims run,
in which order, in how many processes, or on how loaded the machine is.
"""

from __future__ import annotations

import contextlib
import math
import time
import traceback
import warnings
import zlib
from collections import Counter
from dataclasses import dataclass, field
from pathlib import Path

from .. import engine
from ..dynamics import REFERENCE, as_method
from ..interrupts import check as check_interrupt
from .progress import Progress
from .ticks import FileTicks, TickReader


def claim_seed(seed: int, key: str) -> int:
    """The search seed of one claim: the audit seed plus a stable hash of the claim key."""
    return int(seed) + zlib.crc32(key.encode("utf-8"))


class _CountingClaim:
    """A claim seen through a counter of its reference evaluations (the cases tried); all else delegated."""

    def __init__(self, claim, tick):
        self._claim = claim
        self._tick = tick
        self._n = 0

    def __getattr__(self, name):
        return getattr(self._claim, name)

    def evaluate(self, case, method=REFERENCE):
        if as_method(method) == REFERENCE:  # the search's evaluations, not the certification's
            self._n += 1
            self._tick(self._n)
        return self._claim.evaluate(case, method=method)


@dataclass
class ClaimRun:
    """What running one claim gave: the engine's result, an error (traceback) if the claim raised, the CPU
    time of the process, and the warnings raised meanwhile (message -> count)."""

    result: object
    error: str | None = None
    cpu_seconds: float = math.nan
    warnings: dict = field(default_factory=dict)


def run_one(claim, settings: dict, seed: int, tick=None) -> ClaimRun:
    """Run one claim through the engine; an exception of the claim becomes the run's error."""
    start = time.perf_counter()
    cpu = time.process_time()
    key = claim.key
    err = None
    counts: Counter = Counter()

    def count(message, category, filename, lineno, file=None, line=None):
        text = (str(message).splitlines() or [""])[0][:200]
        counts[f"{category.__name__}: {text} ({Path(filename).name}:{lineno})"] += 1

    with warnings.catch_warnings():
        warnings.simplefilter("always")
        # Hypothesis says this when the global random state changed during a draw -- which other threads
        # of a dask worker (its event loop) do at any time: a property of the process, not of the claim.
        warnings.filterwarnings("ignore", message="Do not use the `random` module inside strategies")
        warnings.showwarning = count
        try:
            target = _CountingClaim(claim, tick) if tick is not None else claim
            res = engine.run_claim(target, seed=claim_seed(seed, key), **settings)
        except KeyboardInterrupt:
            raise
        except Exception as exc:  # noqa: BLE001 - reported, never hidden
            err = traceback.format_exc()
            res = engine.ClaimResult(key, claim.id, claim.variant, "inconclusive", 0, 0, float("nan"),
                                     reason="the claim raised an error: " + _short(exc),
                                     elapsed=time.perf_counter() - start)
    return ClaimRun(res, err, time.process_time() - cpu, dict(sorted(counts.items())))


def _short(exc: BaseException) -> str:
    text = (str(exc).strip().splitlines() or [""])[0]
    return f"{type(exc).__name__}: {text}"[:300]


def _task(claim, settings: dict, seed: int, tick_folder: str | None = None) -> ClaimRun:
    """One claim in a worker (module level, so every executor can ship it); its case count goes to
    ``tick_folder`` (:mod:`.ticks`) when given."""
    return run_one(claim, settings, seed, FileTicks(tick_folder, claim.key) if tick_folder else None)


def run_claims(claims, settings: dict, seed: int, *, workers: int = 1, scheduler: str | None = None,
               executor: str = "auto", progress: Progress | None = None, on_result=None) -> dict:
    """{key: ClaimRun} for every claim, serially or on an executor (``kpverify.executors``).

    ``on_result(key, run)`` is called in this process as each claim finishes (while the others still run).
    """
    out = {}
    if not claims:
        return out
    if scheduler is None and (workers <= 1 or len(claims) <= 1) and executor in ("auto", "serial"):
        for claim in claims:
            check_interrupt()
            if progress:
                progress.started(claim.key)
            tick = (lambda n, k=claim.key: progress.cases(k, n)) if progress else None
            run = out[claim.key] = run_one(claim, settings, seed, tick)
            if progress:
                progress.finished(claim.key, run.result, run.error)
            if on_result:
                on_result(claim.key, run)
        return out

    from ..executors import TaskFailure, make_executor

    ticks = TickReader(progress, [c.key for c in claims]) if progress is not None and progress.live else None
    with make_executor(workers=min(workers, len(claims)) if scheduler is None else workers, scheduler=scheduler,
                       kind=executor) as ex, ticks or contextlib.nullcontext():
        if progress:
            progress.message(f"  running on {ex.description}")
        # (a claim from a --claims-file lives in a module dask workers cannot import: the executor
        # ships such modules by value)
        tasks = [(c, settings, seed) + ((ticks.folder,) if ticks else ()) for c in claims]
        for i, value in ex.imap_unordered(_task, tasks):
            check_interrupt()
            claim = claims[i]
            if isinstance(value, TaskFailure):  # e.g. a worker process died
                value = ClaimRun(engine.ClaimResult(claim.key, claim.id, claim.variant, "inconclusive", 0, 0,
                                                    float("nan"), reason="the worker failed: " + value.summary),
                                 value.traceback)
            out[claim.key] = value
            if progress:
                progress.finished(claim.key, value.result, value.error)
            if on_result:
                on_result(claim.key, value)
    return out
