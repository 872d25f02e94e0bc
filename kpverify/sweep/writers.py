"""Writing a sweep: sweep.json (one line per point, ``timing`` last), sweep.csv, and all four files at once."""

from __future__ import annotations

import csv
import io
from pathlib import Path

from ..io import writable_folder, write_bytes_atomic, write_text_atomic
from ..jsonvalues import dumps, encode
from .heatmap import render_heatmap
from .markdown import sweep_markdown
from .point import POINT_FIELDS
from .result import SweepResult

CSV_COLUMNS = ("i_hz", "i_K", "i_A") + POINT_FIELDS


def check_out_dir(out, param: str = "out") -> Path:
    """Create ``out`` and check that it takes files (ParameterError naming ``param``)."""
    return writable_folder(out, param)


def sweep_json(result: SweepResult) -> str:
    """The text of sweep.json: two-space indentation, one line per point, ``timing`` last (:mod:`.jsonvalues`)."""
    doc = encode(result.to_dict())
    parts = []
    for k, v in doc.items():
        if k == "points":
            body = ",\n".join("    " + dumps(p) for p in v)
            parts.append(f'  "points": [\n{body}\n  ]')
        else:
            parts.append(f"  {dumps(k)}: " + dumps(v, indent=2).replace("\n", "\n  "))
    return "{\n" + ",\n".join(parts) + "\n}\n"


def strip_timing(doc: dict) -> dict:
    """sweep.json's document without ``timing`` (what a determinism check compares)."""
    return {k: v for k, v in doc.items() if k != "timing"}


def sweep_csv(result: SweepResult) -> str:
    """The text of sweep.csv: one row per point in grid order, floats as ``repr`` (exact), None as empty."""
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(CSV_COLUMNS)
    for flat, p in enumerate(result.points):
        i, j, k = result.grid.index(flat)
        row = [i, j, k]
        for c in CSV_COLUMNS[3:]:
            v = p.get(c)
            row.append("" if v is None else repr(float(v)) if isinstance(v, float) else v)
        w.writerow(row)
    return buf.getvalue()


def write_sweep(result: SweepResult, out_dir) -> list[Path]:
    """Write sweep.json, sweep.csv, sweep.md and sweep.png into ``out_dir`` (atomically); return the paths."""
    out = Path(out_dir)
    names = ["sweep.json", "sweep.csv", "sweep.md", "sweep.png"]
    paths = [write_text_atomic(out / "sweep.json", sweep_json(result)),
             write_text_atomic(out / "sweep.csv", sweep_csv(result)),
             write_text_atomic(out / "sweep.md", sweep_markdown(result, names)),
             write_bytes_atomic(out / "sweep.png", render_heatmap(result))]
    return paths
