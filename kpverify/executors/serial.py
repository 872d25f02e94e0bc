"""The serial executor: every task in this process, in order."""

from __future__ import annotations

from .tasks import Executor, TaskFailure, call_item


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
                value = call_item(fn, item)
            except Exception as exc:  # noqa: BLE001 - reported to the caller
                value = TaskFailure.from_exception(exc)
            yield i, value
