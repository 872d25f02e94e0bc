"""Ctrl-C and SIGTERM that are never lost.

Python raises KeyboardInterrupt wherever the main thread happens to be when SIGINT
arrives -- and where that is a garbage-collector callback (Hypothesis installs one),
the exception is handed to ``sys.unraisablehook``, which prints it as "Exception
ignored ... Traceback" and drops it.  ``catch_interrupts()`` installs handlers for SIGINT
and SIGTERM that also *record* the request, and ``check()`` -- called by the engine
before every case and by the audit between claims -- raises KeyboardInterrupt again if
one was recorded, so an interruption always ends the run (with its partial report
written).  Within it, a recorded KeyboardInterrupt that reaches ``sys.unraisablehook``
is dropped quietly (``check()`` raises it again), so the user sees no traceback; every
other unraisable exception still goes to the hook that was there before.
"""

from __future__ import annotations

import contextlib
import signal
import sys
import threading

_requested = threading.Event()


def check() -> None:
    """Raise KeyboardInterrupt if SIGINT/SIGTERM arrived under ``catch_interrupts`` (even if it was swallowed)."""
    if _requested.is_set():
        raise KeyboardInterrupt


def _handler(signum, frame):
    _requested.set()
    raise KeyboardInterrupt


def _quiet_recorded_interrupts(hook):
    def unraisablehook(unraisable):
        if isinstance(unraisable.exc_value, KeyboardInterrupt) and _requested.is_set():
            return  # recorded: check() raises it again where it can be handled
        hook(unraisable)
    return unraisablehook


@contextlib.contextmanager
def catch_interrupts():
    """Within: SIGINT and SIGTERM raise KeyboardInterrupt and are remembered for ``check()``."""
    _requested.clear()
    previous = {}
    previous_hook = None
    if threading.current_thread() is threading.main_thread():
        for sig in (signal.SIGINT, signal.SIGTERM):
            previous[sig] = signal.signal(sig, _handler)
        previous_hook = sys.unraisablehook
        sys.unraisablehook = _quiet_recorded_interrupts(previous_hook)
    try:
        yield
    finally:
        for sig, old in previous.items():
            signal.signal(sig, old)
        if previous_hook is not None:
            sys.unraisablehook = previous_hook
        _requested.clear()
