"""Progress of an audit on stderr: a line per claim as it finishes; on a terminal (``rich``) also a live
display of the claims done and of every running claim with its case count (ticks from worker processes
arrive through :mod:`.ticks`)."""

from __future__ import annotations

import sys
import threading

from ..live import console, live_stream
from ..report import evidence_words


class Progress:
    """Progress lines (thread-safe); ``live`` adds the live display (default: when the stream is a terminal)."""

    def __init__(self, stream=None, total: int = 0, live: bool | None = None):
        self.stream = stream if stream is not None else sys.stderr
        self.total = total
        self.live = live_stream(self.stream, live)
        self.done = 0
        self.running: dict[str, int] = {}
        self.finished_keys: set[str] = set()
        self.lock = threading.RLock()
        self._bar = None
        self._tasks: dict[str, int] = {}
        self._overall = None

    # the rich display, started at the first event
    def _display(self):
        if self._bar is None and self.live:
            from rich.progress import BarColumn, MofNCompleteColumn, Progress as Bar, SpinnerColumn, TextColumn
            from rich.progress import TimeElapsedColumn

            class _TotalBar(BarColumn):  # a bar for the claims done, none (no pulsing) for a running claim
                def render(self, task):
                    return super().render(task) if task.total is not None else ""

            self._bar = Bar(SpinnerColumn(), TextColumn("{task.description}"), _TotalBar(bar_width=20),
                            TextColumn("{task.fields[info]}"), TimeElapsedColumn(),
                            console=console(self.stream), transient=True, refresh_per_second=5)
            self._overall = self._bar.add_task("claims", total=max(self.total, 1), info=f"0/{self.total} done")
            self._bar.start()
        return self._bar

    def message(self, text: str) -> None:
        with self.lock:
            bar = self._display()
            if bar is not None:
                bar.console.print(text, markup=False, highlight=False)
            else:
                self.stream.write(text + "\n")
                self.stream.flush()

    def started(self, key: str) -> None:
        self.cases(key, 0)

    def cases(self, key: str, n: int) -> None:
        """``key`` has tried ``n`` cases so far (starts showing it; ignored once it finished)."""
        with self.lock:
            if key in self.finished_keys:
                return
            self.running[key] = n
            bar = self._display()
            if bar is None:
                return
            if key not in self._tasks:
                self._tasks[key] = bar.add_task(key, total=None, info="")
            bar.update(self._tasks[key], info=f"{n} case{'' if n == 1 else 's'}")

    def finished(self, key: str, result, error: str | None, resumed: bool = False) -> None:
        with self.lock:
            self.running.pop(key, None)
            self.finished_keys.add(key)
            self.done += 1
            if self._bar is not None:
                task = self._tasks.pop(key, None)
                if task is not None:
                    self._bar.remove_task(task)
                self._bar.update(self._overall, completed=self.done, total=max(self.total, 1),
                                 info=f"{self.done}/{self.total} done")
            done = self.done
        if error:
            line = f"[{done}/{self.total}] {key}: ERROR ({result.reason})"
        else:
            cases = f"{result.cases} case{'' if result.cases == 1 else 's'}"
            extra = evidence_words(result.counterexample)
            line = (f"[{done}/{self.total}] {key}: {result.verdict}, {cases}" + (f", {extra}" if extra else "")
                    + ", " + ("from the earlier run" if resumed else f"{result.elapsed:.1f} s"))
        self.message(line)

    def close(self) -> None:
        with self.lock:
            if self._bar is not None:
                self._bar.stop()
                self._bar = None
                self._tasks.clear()
            self.live = False  # later messages are plain lines
