"""Case counts from worker processes: each running claim writes its count to a small file in a
folder (at most every ``INTERVAL`` s, atomically); a thread of the parent reads the folder and
passes the counts to :class:`.progress.Progress`.  Works wherever the workers share this machine's
file system (fork pool, LocalCluster); elsewhere the ticks are silently dropped.
"""

from __future__ import annotations

import math
import os
import re
import shutil
import tempfile
import threading
import time
import zlib
from pathlib import Path

INTERVAL = 0.25


def tick_name(key: str) -> str:
    """The file name of a claim's count: the key itself when it is a safe file name."""
    return key if re.fullmatch(r"[A-Za-z0-9][A-Za-z0-9._-]{0,150}", key) else f"claim-{zlib.crc32(key.encode()):08x}"


class FileTicks:
    """The worker side: ``ticks(n)`` writes ``n`` to ``folder/<tick_name(key)>`` (throttled; errors ignored)."""

    def __init__(self, folder: str, key: str, interval: float = INTERVAL):
        self.path = os.path.join(folder, tick_name(key))
        self.interval = interval
        self._last = -math.inf
        self(0, force=True)  # announces that the claim started

    def __call__(self, n: int, force: bool = False) -> None:
        now = time.monotonic()
        if not force and now - self._last < self.interval:
            return
        self._last = now
        tmp = f"{self.path}.{os.getpid()}.tmp"
        try:
            with open(tmp, "w") as fh:
                fh.write(str(int(n)))
            os.replace(tmp, self.path)
        except OSError:
            pass


class TickReader:
    """The parent side (a context manager): a folder for the ticks and a thread that reports
    ``progress.cases(key, n)`` for every claim of ``keys`` that wrote one."""

    def __init__(self, progress, keys, interval: float = INTERVAL):
        self.progress = progress
        self.names = {tick_name(k): k for k in keys}
        self.interval = interval
        self.folder = tempfile.mkdtemp(prefix="kpverify-ticks-")
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._loop, name="kpverify-ticks", daemon=True)

    def __enter__(self):
        self._thread.start()
        return self

    def poll(self) -> None:
        try:
            entries = os.listdir(self.folder)
        except OSError:
            return
        for name in entries:
            key = self.names.get(name)
            if key is None:
                continue
            try:
                n = int(Path(self.folder, name).read_text() or 0)
            except (OSError, ValueError):
                continue
            self.progress.cases(key, n)

    def _loop(self) -> None:
        while not self._stop.wait(self.interval):
            self.poll()

    def __exit__(self, *exc):
        self._stop.set()
        self._thread.join(timeout=5)
        shutil.rmtree(self.folder, ignore_errors=True)
        return False
