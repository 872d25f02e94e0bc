"""What a recording is made of: :class:`TraceArrays`, :class:`CurveArrays`, :class:`ViolationArrays`
(plain numpy arrays), the limits and :class:`RecordingError` (docs/recordings.md)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import KpverifyError

MAX_SAMPLES = 200_000
"""Default maximum number of samples kept per time series (docs/recordings.md, "Long traces")."""

TIMELINE = "t"
"""Name of the (duration) timeline every time series is logged on."""

MAX_ABS_T = 1e9  # seconds; Rerun stores durations as int64 nanoseconds (limit ~9.2e9 s)


class RecordingError(KpverifyError, RuntimeError):
    """Rerun failed to produce a readable recording (e.g. logging disabled via ``RERUN=off``)."""


@dataclass
class TraceArrays:
    """One solution trajectory sampled at times ``t`` (all arrays 1-D, same length >= 2).

    ``label`` names the trace in entity paths (``signals/<label>/...``, ``state/<label>/u``); it must be
    non-empty and use only ``A-Z a-z 0-9 _ . -``.  ``t`` must be non-decreasing
    (repeated times are allowed).  ``w`` is H(u).  ``gamma_l`` / ``gamma_r`` are the
    boundary curves evaluated along the trajectory, gamma_l(u(t)) and gamma_r(u(t)).
    Either may be ``None``, e.g. for operators whose memory is a vector.
    """

    label: str
    t: np.ndarray
    r: np.ndarray
    u: np.ndarray
    w: np.ndarray
    gamma_l: np.ndarray | None = None
    gamma_r: np.ndarray | None = None


@dataclass
class CurveArrays:
    """A boundary curve y = gamma(x) sampled for the phase plane (``x``, ``y`` same length >= 2)."""

    name: str
    x: np.ndarray
    y: np.ndarray


@dataclass
class ViolationArrays:
    """A quantity checked against a bound, on its own time grid ``t`` (non-decreasing).

    ``bound`` is an array the length of ``t``, or a scalar that is broadcast.
    ``t_violation`` (or ``None``) is the time of the violation.  It must lie inside
    ``t`` and inside the time range of at least one trace.
    """

    name: str
    t: np.ndarray
    quantity: np.ndarray
    bound: np.ndarray | float
    t_violation: float | None = None

