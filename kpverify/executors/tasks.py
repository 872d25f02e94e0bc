"""What every executor shares: :class:`TaskFailure` (a task that did not return), how an item is
passed to its task (:func:`call_item`) and the :class:`Executor` base class (see docs/executors.md)."""

from __future__ import annotations

import traceback
from dataclasses import dataclass
from typing import Callable, Iterable, Iterator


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


def call_item(fn, item):
    """``fn(*item)`` for a tuple item (like ``itertools.starmap``), else ``fn(item)``."""
    return fn(*item) if isinstance(item, tuple) else fn(item)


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
