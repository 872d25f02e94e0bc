"""A deterministic meter of solver work, for search budgets that do not depend on the machine.

A time budget would make the cases a search tries (and so possibly its verdict) depend on the
machine's load; the engine budgets *work units* instead, charged by the solvers while a
``WorkMeter`` is active: 1 unit per closed-form piece evaluation of the reference solver
(``Solution.nfev``), 0.3 per dense-output point, 0.2 per Euler step -- the measured relative
costs (about 45 us, 14 us and 9 us of CPU on the calibration machine).  The count is exact and
the same on every machine and in every process.
"""

from __future__ import annotations

import contextvars

REFERENCE_EVAL = 1.0
DENSE_POINT = 0.3
EULER_STEP = 0.2

_ACTIVE: contextvars.ContextVar["WorkMeter | None"] = contextvars.ContextVar("kpverify_work", default=None)


def charge(units: float) -> None:
    """Add ``units`` to the active meter (no-op outside one)."""
    meter = _ACTIVE.get()
    if meter is not None:
        meter.units += units


class WorkMeter:
    """Context manager counting the work units charged while it is active (nested meters both count)."""

    def __init__(self):
        self.units = 0.0
        self._parent = None

    def __enter__(self):
        self._parent = _ACTIVE.get()
        self._token = _ACTIVE.set(self)
        return self

    def __exit__(self, *exc):
        _ACTIVE.reset(self._token)
        if self._parent is not None:
            self._parent.units += self.units
        return False


class WorkCache:
    """A memo whose hits charge the work units the computation cost when it was first made.

    Without this a cache would make a budget depend on what earlier searches in the same process
    (another claim, an earlier audit, a pytest session) left in it -- and the number of cases, and so
    possibly a verdict, with it.  Oldest entries are dropped beyond ``max_size``.
    """

    def __init__(self, max_size: int = 4096):
        self.max_size = int(max_size)
        self._entries: dict = {}

    def get(self, key, compute):
        """The value for ``key``: computed (and metered) once, then replayed with its charge."""
        hit = self._entries.get(key)
        if hit is not None:
            value, units = hit
            charge(units)
            return value
        with WorkMeter() as meter:
            value = compute()
        if len(self._entries) >= self.max_size:
            self._entries.pop(next(iter(self._entries)))
        self._entries[key] = (value, meter.units)
        return value

    def clear(self) -> None:
        self._entries.clear()

    def __len__(self) -> int:
        return len(self._entries)
