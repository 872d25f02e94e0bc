"""Progress of an audit on stderr: a line per claim as it finishes; on a terminal also a live status line."""

from __future__ import annotations

import sys
import threading
import time

from ..report import margin


class Progress:
    """Progress lines (thread-safe); ``live`` adds a status line rewritten in place (terminals only)."""

    def __init__(self, stream=None, total: int = 0, live: bool | None = None):
        self.stream = stream if stream is not None else sys.stderr
        self.total = total
        self.live = bool(live if live is not None else getattr(self.stream, "isatty", lambda: False)())
        self.done = 0
        self.running: dict[str, int] = {}
        self.lock = threading.Lock()
        self._last = 0.0

    def _status(self, force: bool = False) -> None:
        if not self.live:
            return
        now = time.monotonic()
        if not force and now - self._last < 0.2:
            return
        self._last = now
        parts = [f"{k} ({n} cases)" for k, n in self.running.items()]
        text = f"[{self.done}/{self.total}] running: " + ", ".join(parts) if parts else ""
        self.stream.write("\r\x1b[K" + text[:200])
        self.stream.flush()

    def message(self, text: str) -> None:
        with self.lock:
            if self.live:
                self.stream.write("\r\x1b[K")
            self.stream.write(text + "\n")
            self._status(force=True)
            self.stream.flush()

    def started(self, key: str) -> None:
        with self.lock:
            self.running[key] = 0
            self._status(force=True)

    def cases(self, key: str, n: int) -> None:
        with self.lock:
            if key in self.running:
                self.running[key] = n
                self._status()

    def finished(self, key: str, result, error: str | None, resumed: bool = False) -> None:
        with self.lock:
            self.running.pop(key, None)
            self.done += 1
        if error:
            line = f"[{self.done}/{self.total}] {key}: ERROR ({result.reason})"
        else:
            line = (f"[{self.done}/{self.total}] {key}: {result.verdict}, {result.cases} cases, "
                    f"margin {margin(result.max_margin_ratio)}, "
                    + ("from the earlier run" if resumed else f"{result.elapsed:.1f} s"))
        self.message(line)

    def close(self) -> None:
        with self.lock:
            if self.live:
                self.stream.write("\r\x1b[K")
                self.stream.flush()
