"""The checks of :func:`~kpverify.recordings.write_recording`'s inputs (each error names the field,
e.g. ``traces[1].w``) and the default recording id, a hash of the checked inputs."""

from __future__ import annotations

import hashlib
import math
import os
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import ParameterError, ParameterTypeError
from ..validation import finite_array
from .arrays import MAX_ABS_T, CurveArrays, TraceArrays, ViolationArrays

_NAME_RE = re.compile(r"^[A-Za-z0-9_.\-]+$")


def _check_name(param: str, value, *, what: str) -> str:
    if not isinstance(value, str):
        raise ParameterTypeError(param, f"a string ({what})", value)
    if not _NAME_RE.match(value):
        raise ParameterError(param, f"a non-empty {what} of letters, digits, '_', '.', '-'", value)
    return value


def _check_time(param: str, value) -> np.ndarray:
    t = finite_array(param, value, ndim=1, min_len=2)
    if np.any(np.diff(t) < 0):
        bad = int(np.flatnonzero(np.diff(t) < 0)[0])
        raise ParameterError(param, "non-decreasing times", f"t[{bad}]={t[bad]} > t[{bad + 1}]={t[bad + 1]}")
    if np.max(np.abs(t)) > MAX_ABS_T:
        raise ParameterError(param, f"times with |t| <= {MAX_ABS_T:g} s", f"max |t| = {np.max(np.abs(t))}")
    return t


def _check_same_len(param: str, value, n: int) -> np.ndarray:
    arr = finite_array(param, value, ndim=1)
    if arr.shape[0] != n:
        raise ParameterError(param, f"{n} entries (one per time sample)", f"{arr.shape[0]}")
    return arr


@dataclass
class CheckedTrace:  # validated copy
    label: str
    t: np.ndarray
    series: dict[str, np.ndarray]  # r, u, w, e, [gamma_l], [gamma_r]


def validate_trace(i: int, tr) -> CheckedTrace:
    p = f"traces[{i}]"
    if not isinstance(tr, TraceArrays):
        raise ParameterTypeError(p, "a TraceArrays", tr)
    label = _check_name(f"{p}.label", tr.label, what="trace label")
    t = _check_time(f"{p}.t", tr.t)
    n = t.shape[0]
    series = {name: _check_same_len(f"{p}.{name}", getattr(tr, name), n) for name in ("r", "u", "w")}
    series["e"] = series["r"] - series["w"]
    for name in ("gamma_l", "gamma_r"):
        value = getattr(tr, name)
        if value is not None:
            series[name] = _check_same_len(f"{p}.{name}", value, n)
    return CheckedTrace(label, t, series)


def validate_curve(i: int, c) -> CurveArrays:
    p = f"curves[{i}]"
    if not isinstance(c, CurveArrays):
        raise ParameterTypeError(p, "a CurveArrays", c)
    name = _check_name(f"{p}.name", c.name, what="curve name")
    x = finite_array(f"{p}.x", c.x, ndim=1, min_len=2)
    y = _check_same_len(f"{p}.y", c.y, x.shape[0])
    return CurveArrays(name, x, y)


def validate_violation(v, traces: list[CheckedTrace]) -> ViolationArrays:
    p = "violation"
    if not isinstance(v, ViolationArrays):
        raise ParameterTypeError(p, "a ViolationArrays or None", v)
    name = v.name
    if not isinstance(name, str) or not name:
        raise ParameterTypeError(f"{p}.name", "a non-empty string", name)
    t = _check_time(f"{p}.t", v.t)
    n = t.shape[0]
    quantity = _check_same_len(f"{p}.quantity", v.quantity, n)
    if np.ndim(v.bound) == 0:
        b = finite_array(f"{p}.bound", v.bound, ndim=0)
        bound = np.full(n, float(b))
    else:
        bound = _check_same_len(f"{p}.bound", v.bound, n)
    tv = v.t_violation
    if tv is not None:
        if isinstance(tv, bool) or not isinstance(tv, (int, float, np.integer, np.floating)):
            raise ParameterTypeError(f"{p}.t_violation", "a real number or None", tv)
        tv = float(tv)
        if not math.isfinite(tv):
            raise ParameterError(f"{p}.t_violation", "a finite number or None", tv)
        if not t[0] <= tv <= t[-1]:
            raise ParameterError(f"{p}.t_violation", f"a time in [{t[0]}, {t[-1]}] (the range of {p}.t)", tv)
        if not any(tr.t[0] <= tv <= tr.t[-1] for tr in traces):
            raise ParameterError(f"{p}.t_violation", "a time inside the time range of at least one trace", tv)
    return ViolationArrays(name, t, quantity, bound, tv)


def validate_path(path) -> Path:
    if not isinstance(path, (str, os.PathLike)):
        raise ParameterTypeError("path", "a str or os.PathLike", path)
    p = Path(os.fspath(path))
    if p.suffix != ".rrd":
        raise ParameterError("path", "a file name ending in '.rrd'", str(p))
    if p.is_dir():
        raise ParameterError("path", "a file path, not a directory", str(p))
    parent = p.parent
    if not parent.is_dir():
        raise ParameterError("path", "a path whose parent directory exists", str(p))
    if not os.access(parent, os.W_OK | os.X_OK):
        raise ParameterError("path", "a path in a writable directory", str(p))
    return p


def default_recording_id(traces, curves, markdown, violation, max_samples) -> str:
    h = hashlib.sha256(b"kpverify-recording-v1")

    def feed(obj):
        if isinstance(obj, np.ndarray):
            h.update(str(obj.shape).encode())
            h.update(np.ascontiguousarray(obj, dtype="<f8").tobytes())
        else:
            h.update(repr(obj).encode())
        h.update(b"\x00")

    for tr in traces:
        feed(tr.label), feed(tr.t)
        for k in sorted(tr.series):
            feed(k), feed(tr.series[k])
    for c in curves:
        feed(c.name), feed(c.x), feed(c.y)
    feed(markdown)
    if violation is not None:
        feed(violation.name), feed(violation.t), feed(violation.quantity), feed(violation.bound)
        feed(violation.t_violation)
    feed(max_samples)
    return "kpverify-" + h.hexdigest()[:32]
