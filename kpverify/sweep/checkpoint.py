"""Checkpoints of a running sweep (``sweep.partial.json``), so that an interrupted sweep loses nothing.

``kpverify sweep`` keeps ``OUT/sweep.partial.json`` -- the grid, the settings and every
point computed so far -- rewritten atomically at most every ``interval`` seconds while the
sweep runs and once more when it is interrupted (Ctrl-C, SIGTERM); after a crash or SIGKILL
the last write is there.  ``kpverify sweep --resume OUT`` reloads it, computes only the
missing points and writes the same ``sweep.json`` (timing aside) as an uninterrupted sweep:
every point is a deterministic function of (f, K, A) and the settings.  The checkpoint is
removed once the final files are written.  JSON keeps floats exactly (``repr``; NaN and
infinities as the strings "nan", "inf", "-inf" of :mod:`kpverify.jsonvalues`).
"""

from __future__ import annotations

import time
from pathlib import Path

from ..errors import ParameterError
from ..io import load_json, write_text_atomic
from ..jsonvalues import decode_float, dumps
from .grid import SweepGrid
from .point import FLOAT_FIELDS, POINT_SETTINGS, check_settings

CHECKPOINT_NAME = "sweep.partial.json"
CHECKPOINT_SCHEMA = "kpverify.sweep-checkpoint"
#: 2: the point records of ``dynamics.steady_state`` (version 1 held the last-two-periods records)
CHECKPOINT_SCHEMA_VERSION = 2


class SweepCheckpoint:
    """The points computed so far (flat index -> (record, wall s, cpu s)), written to ``out`` as they come."""

    def __init__(self, out, grid, settings: dict, completed: dict | None = None, interval: float = 5.0):
        self.path = Path(out) / CHECKPOINT_NAME
        self.grid, self.settings = grid, dict(settings)
        self.completed = dict(completed or {})
        self.interval = float(interval)
        self._last = time.monotonic()

    def add(self, records) -> None:
        """``records``: [(flat, record, wall, cpu)] of one finished task; written if ``interval`` has passed."""
        for flat, rec, wall, cpu in records:
            self.completed[int(flat)] = (rec, wall, cpu)
        if time.monotonic() - self._last >= self.interval:
            self.write()

    def write(self) -> Path:
        from .. import __version__

        doc = {
            "schema": CHECKPOINT_SCHEMA,
            "schema_version": CHECKPOINT_SCHEMA_VERSION,
            "kpverify_version": __version__,
            "grid": {k: v for k, v in self.grid.to_dict().items() if k in ("hz", "K", "A")},
            "settings": {k: self.settings[k] for k in POINT_SETTINGS},
            "points": [[flat, rec, wall, cpu] for flat, (rec, wall, cpu) in sorted(self.completed.items())],
        }
        self._last = time.monotonic()
        return write_text_atomic(self.path, dumps(doc))

    def remove(self) -> None:
        self.path.unlink(missing_ok=True)


def load_checkpoint(out, *, param: str = "resume"):
    """(grid, settings, completed) from ``out``/sweep.partial.json; errors name ``param``."""
    from .. import __version__

    p = Path(out)
    path = p / CHECKPOINT_NAME
    if not path.is_file():
        why = "no such folder" if not p.is_dir() else f"no {CHECKPOINT_NAME}: nothing to resume"
        raise ParameterError(param, f"a folder holding the {CHECKPOINT_NAME} of an interrupted sweep", f"{p} ({why})")
    doc = load_json(path, param)
    if not isinstance(doc, dict) or doc.get("schema") != CHECKPOINT_SCHEMA:
        raise ParameterError(param, f"a {CHECKPOINT_NAME} with schema {CHECKPOINT_SCHEMA!r}", str(path))
    if doc.get("schema_version") != CHECKPOINT_SCHEMA_VERSION or doc.get("kpverify_version") != __version__:
        raise ParameterError(param, f"a checkpoint of schema version {CHECKPOINT_SCHEMA_VERSION} written by kpverify "
                             f"{__version__}", f"{path} (version {doc.get('schema_version')!r}, kpverify "
                             f"{doc.get('kpverify_version')!r})")
    try:
        g = doc["grid"]
        grid = SweepGrid(g["hz"], g["K"], g["A"])
        s = doc["settings"]
        settings = check_settings(max_periods=s["max_periods"])
        if {k: s[k] for k in POINT_SETTINGS} != {k: settings[k] for k in POINT_SETTINGS}:
            raise ValueError(f"settings {s!r}")
        completed = {}
        for flat, rec, wall, cpu in doc["points"]:
            if not (isinstance(flat, int) and 0 <= flat < grid.size and isinstance(rec, dict)):
                raise ValueError(f"point {flat!r}")
            completed[flat] = (_decoded(rec), _number(wall, "wall"), _number(cpu, "cpu"))
    except (KeyError, TypeError, ValueError) as exc:
        raise ParameterError(param, "a readable sweep checkpoint", f"{path} ({type(exc).__name__}: {exc})") from None
    return grid, settings, completed


def _number(x, name: str):
    return None if x is None else decode_float(x, name)


def _decoded(rec: dict) -> dict:
    """A point record read back: its float fields as floats (tags decoded)."""
    return {k: (_number(v, k) if k in FLOAT_FIELDS else v) for k, v in rec.items()}
