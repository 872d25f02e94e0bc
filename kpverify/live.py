"""Live progress on a terminal with ``rich``: a bar of steps (figures, sweep) and the console it draws on.

On a stream that is not a terminal nothing is drawn: the callers print plain lines instead
(``live_stream`` says which).  ``StepBar`` is a context manager; ``advance(label)`` moves it.
"""

from __future__ import annotations

import sys


def live_stream(stream, live: bool | None = None) -> bool:
    """Whether to draw on ``stream``: ``live`` when given, else whether the stream is a terminal."""
    if live is not None:
        return bool(live)
    try:
        return bool(stream.isatty())
    except (AttributeError, ValueError):
        return False


def console(stream):
    """A rich Console on ``stream`` that draws even when the stream only claims to be a terminal."""
    from rich.console import Console

    return Console(file=stream, force_terminal=True, highlight=False, soft_wrap=True)


def step_columns():
    from rich.progress import BarColumn, MofNCompleteColumn, TextColumn, TimeElapsedColumn, TimeRemainingColumn

    return (TextColumn("{task.description}"), BarColumn(), MofNCompleteColumn(), TextColumn("{task.fields[info]}"),
            TimeElapsedColumn(), TextColumn("left"), TimeRemainingColumn())


class StepBar:
    """A bar of ``total`` steps on ``stream`` when it is a terminal (else silent); ``lines`` prints a plain
    line per step instead when the stream is not a terminal."""

    def __init__(self, description: str, total: int, stream=None, *, live: bool | None = None, lines: bool = False):
        self.stream = stream if stream is not None else sys.stderr
        self.live = live_stream(self.stream, live)
        self.description, self.total, self.lines = description, total, lines
        self.done = 0
        self._bar = None
        self._task = None

    def __enter__(self):
        if self.live:
            from rich.progress import Progress

            self._bar = Progress(*step_columns(), console=console(self.stream), transient=True,
                                 refresh_per_second=8)
            self._task = self._bar.add_task(self.description, total=self.total, info="")
            self._bar.start()
        return self

    def advance(self, label: str = "", steps: int = 1) -> None:
        self.update(self.done + steps, label)

    def update(self, done: int, label: str = "", total: int | None = None) -> None:
        self.done = done
        if total is not None:
            self.total = total
        if self._bar is not None:
            self._bar.update(self._task, completed=done, total=self.total, info=label)
        elif self.lines:
            self.stream.write(f"{self.description} [{done}/{self.total}] {label}".rstrip() + "\n")
            self.stream.flush()

    def print(self, text: str) -> None:
        """A line above the bar (or just a line)."""
        if self._bar is not None:
            self._bar.console.print(text, markup=False, highlight=False)
        else:
            self.stream.write(text + "\n")
            self.stream.flush()

    def close(self) -> None:
        if self._bar is not None:
            self._bar.stop()
            self._bar = None

    def __exit__(self, *exc):
        self.close()
        return False
