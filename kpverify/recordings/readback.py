"""Reading a written recording back with Rerun's own reader: the check before a file is moved into place."""

from __future__ import annotations

from pathlib import Path

from .arrays import RecordingError


def check_readable(path: Path) -> None:
    from rerun.chunk import RrdReader

    if path.stat().st_size == 0:
        raise RecordingError(f"rerun wrote an empty file {path}")
    try:
        ok = bool(RrdReader(path).recordings())
    except Exception as exc:  # noqa: BLE001 - any reader failure means the file is unusable
        raise RecordingError(f"rerun wrote an unreadable file {path}: {exc}") from exc
    if not ok:
        raise RecordingError(f"rerun wrote a file without a recording store: {path}")
