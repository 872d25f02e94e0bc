"""Ctrl-C that lands in a garbage-collector callback (Hypothesis installs one) is not lost and prints no traceback.

Python cannot raise an exception out of a gc callback: it hands it to ``sys.unraisablehook``, whose default prints
"Exception ignored ... Traceback" and drops it.  This is what made a real interrupted audit print a traceback now and
then (tests/test_resume.py); here the same thing happens deterministically, in a subprocess of its own.
"""

from __future__ import annotations

import subprocess
import sys
import textwrap

from kpverify import interrupts

SCRIPT = textwrap.dedent("""
    import gc, signal, sys
    from kpverify.interrupts import catch_interrupts, check

    def callback(phase, info):
        if phase == "start":
            {action}
            for _ in range(100):  # the Python-level signal handler runs here, inside the callback
                pass

    with catch_interrupts():
        gc.callbacks.append(callback)
        gc.collect()
        gc.callbacks.remove(callback)
        try:
            check()
        except KeyboardInterrupt:
            print("check raised KeyboardInterrupt")
        else:
            print("check did not raise")
    print("hook restored:", sys.unraisablehook is sys.__unraisablehook__)
""")


def _run(action: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-c", SCRIPT.format(action=action)], capture_output=True, text=True,
                          timeout=60)


def test_sigint_in_a_gc_callback_is_recorded_and_prints_nothing():
    res = _run("signal.raise_signal(signal.SIGINT)")
    assert res.returncode == 0, res.stderr
    assert res.stdout.splitlines() == ["check raised KeyboardInterrupt", "hook restored: True"]
    assert res.stderr == ""


def test_sigterm_in_a_gc_callback_is_recorded_and_prints_nothing():
    res = _run("signal.raise_signal(signal.SIGTERM)")
    assert res.returncode == 0, res.stderr
    assert res.stdout.splitlines()[0] == "check raised KeyboardInterrupt"
    assert res.stderr == ""


def test_other_unraisable_exceptions_still_reach_the_previous_hook():
    res = _run("raise ValueError('a genuine error in a callback')")
    assert res.returncode == 0, res.stderr
    assert res.stdout.splitlines()[0] == "check did not raise"
    assert "ValueError: a genuine error in a callback" in res.stderr


def test_a_keyboard_interrupt_not_recorded_is_not_hidden():
    """Only an interruption the handler recorded is dropped: a stray KeyboardInterrupt still shows."""
    res = _run("raise KeyboardInterrupt")
    assert res.returncode == 0, res.stderr
    assert res.stdout.splitlines()[0] == "check did not raise"
    assert "KeyboardInterrupt" in res.stderr


def test_the_hook_and_handlers_are_restored_in_process():
    import signal
    hook, sigint = sys.unraisablehook, signal.getsignal(signal.SIGINT)
    with interrupts.catch_interrupts():
        assert sys.unraisablehook is not hook
        assert signal.getsignal(signal.SIGINT) is not sigint
    assert sys.unraisablehook is hook and signal.getsignal(signal.SIGINT) is sigint


def test_outside_catch_interrupts_the_same_callback_prints_a_traceback():
    """The scenario is real: without ``catch_interrupts`` the same callback prints the traceback CI saw."""
    script = textwrap.dedent("""
        import gc, signal
        # Python's own Ctrl-C handler, whatever this process inherited (a background job starts with SIGINT
        # ignored, and then Python installs none)
        signal.signal(signal.SIGINT, signal.default_int_handler)
        def callback(phase, info):
            if phase == "start":
                signal.raise_signal(signal.SIGINT)
                for _ in range(100):
                    pass
        gc.callbacks.append(callback)
        gc.collect()
    """)
    res = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=60)
    assert "Traceback" in res.stderr and "KeyboardInterrupt" in res.stderr
