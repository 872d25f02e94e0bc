"""Write one counterexample or simulation as a Rerun ``.rrd`` recording (rerun-sdk 0.41).

Callers hand plain numpy arrays wrapped in three small dataclasses to :func:`write_recording`
and get one ``.rrd`` file that opens in the Rerun viewer (``rerun FILE.rrd``) with a fixed
layout; nothing here knows about solvers or claims.  The entities, the layout, the thinning of
long series and what is (and is not) reproducible are described in docs/recordings.md.
"""

from __future__ import annotations

from .arrays import MAX_SAMPLES, TIMELINE, CurveArrays, RecordingError, TraceArrays, ViolationArrays
from .writing import write_recording

__all__ = [
    "MAX_SAMPLES",
    "TIMELINE",
    "TraceArrays",
    "CurveArrays",
    "ViolationArrays",
    "RecordingError",
    "write_recording",
]
