"""Ctrl-C and SIGTERM that are never lost.

Python raises KeyboardInterrupt wherever the main thread happens to be when SIGINT
arrives -- and where that is a garbage-collector callback (Hypothesis installs one),
the exception is printed as "Exception ignored" and dropped.  ``catch_interrupts()``
installs handlers for SIGINT and SIGTERM that also *record* the request, and
``check()`` -- called by the engine before every case and by the audit between
claims -- raises KeyboardInterrupt again if one was recorded, so an interruption
always ends the run (with its partial report written).
"""

from __future__ import annotations

import contextlib
import signal
import threading

_requested = threading.Event()


def check() -> None:
    """Raise KeyboardInterrupt if SIGINT/SIGTERM arrived under ``catch_interrupts`` (even if it was swallowed)."""
    if _requested.is_set():
        raise KeyboardInterrupt


def _handler(signum, frame):
    _requested.set()
    raise KeyboardInterrupt


@contextlib.contextmanager
def catch_interrupts():
    """Within: SIGINT and SIGTERM raise KeyboardInterrupt and are remembered for ``check()``."""
    _requested.clear()
    previous = {}
    if threading.current_thread() is threading.main_thread():
        for sig in (signal.SIGINT, signal.SIGTERM):
            previous[sig] = signal.signal(sig, _handler)
    try:
        yield
    finally:
        for sig, old in previous.items():
            signal.signal(sig, old)
        _requested.clear()
