"""Parameter sweeps of the Fig. 5 kind: steady-state max |e| over an (omega, K, A) grid (``kpverify sweep``).

Every point solves (1/K) u' + H(u) = r with H = ``MSMAModel()`` (the ILLUSTRATIVE
MSMA-like model of :mod:`kpverify.figures`), from u0 = 0 and the operator's default
state, for

    r(t) = A0 + A sin(2 pi f t + phi),   A0 = 1.1, phi = -pi/2  (``Sine.paper_fig5``'s offset and phase),

and reports the steady-state max |e| of e = r - H(u) exactly as ``figures.fig5_case``
does (``figures.steady_state_case``): >= ``periods`` periods, continued in chunks of 5
periods up to ``max_periods`` until the last two periods agree to ``tol``.  With A = 1
a point is ``fig5_case`` bit for bit.

Points are computed in tasks of a few points each on an executor
(:mod:`kpverify.executors`: serial, fork pool, dask) and stored in a fixed order --
flat index ``(i_hz * n_K + i_K) * n_A + i_A`` -- whatever the order they finish in.
The solver is deterministic and nothing is random, so every executor gives the same
numbers, and ``sweep.json`` (without its ``timing`` key) the same bytes.

``write_sweep`` writes ``sweep.json`` (settings and every point), ``sweep.csv`` (the
table), ``sweep.md`` (summary, largest values, per-A tables) and ``sweep.png`` (heat maps
of max |e| over (f, K), one panel per A value, at most six).
"""

from __future__ import annotations

import csv
import io
import json
import math
import re
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .errors import ParameterError, ParameterTypeError
from .io import writable_folder, write_bytes_atomic, write_text_atomic
from .signals import Sine
from .validation import finite_array

SWEEP_SCHEMA = "kpverify.sweep"
SWEEP_SCHEMA_VERSION = 1
#: The Fig. 5 input's offset and phase (``Sine.paper_fig5``); the amplitude is the sweep's A.
_FIG5 = Sine.paper_fig5(1.0)
OFFSET, PHASE = _FIG5.offset, _FIG5.phase
#: Largest grid accepted (points).
MAX_POINTS = 1_000_000
#: Largest number of values on one axis of a grid spec.
MAX_AXIS = 100_000
#: Points per task at most (tasks of a few seconds: fine progress, little lost on an interruption).
MAX_CHUNK = 16
#: Tasks per worker at least (when there are enough points): point costs vary 30x (a point that does
#: not settle runs its whole period budget), so many small tasks balance the workers.
TASKS_PER_WORKER = 8
#: Heat-map panels at most (A values; evenly spaced ones are shown when there are more).
MAX_PANELS = 6
#: Periods of each continuation run of an unsettled point (``figures.steady_state_case``'s ``chunk``).
CONTINUE_PERIODS = 5
OPTIONS = {"hz": "--hz", "K": "--K", "A": "--A"}
SPEC_EXPECTED = "start:stop:num[:log|lin] (e.g. 0.1:10:20:log) or a comma list (e.g. 0.5,1,2)"
CSV_COLUMNS = ("i_hz", "i_K", "i_A", "hz", "K", "A", "omega", "max_abs_e", "settled", "periods", "error_estimate",
               "d_max_abs_e", "d_w_sup", "d_u_period", "error")


# --------------------------------------------------------------------------- the grid


def parse_grid_spec(option: str, text) -> np.ndarray:
    """The values of a grid spec: ``start:stop:num[:log|lin]`` (lin by default) or ``a,b,c`` (or one number).

    ``log`` spacing is ``numpy.geomspace`` (end points exact).  Raises ParameterError naming ``option``.
    """
    if not isinstance(text, str) or not text.strip():
        raise ParameterError(option, SPEC_EXPECTED, text)
    s = text.strip()

    def num(x):
        try:
            v = float(x)
        except ValueError:
            raise ParameterError(option, SPEC_EXPECTED, text) from None
        if not math.isfinite(v):
            raise ParameterError(option, "finite values", text)
        return v

    if ":" in s:
        parts = s.split(":")
        if len(parts) not in (3, 4):
            raise ParameterError(option, SPEC_EXPECTED, text)
        start, stop = num(parts[0]), num(parts[1])
        if not re.fullmatch(r"\s*\d+\s*", parts[2]):
            raise ParameterError(option, f"an integer number of values num >= 1 in {SPEC_EXPECTED}", text)
        n = int(parts[2])
        if not 1 <= n <= MAX_AXIS:
            raise ParameterError(option, f"1 <= num <= {MAX_AXIS} values", text)
        spacing = parts[3].strip().lower() if len(parts) == 4 else "lin"
        if spacing not in ("lin", "log"):
            raise ParameterError(option, f"spacing 'log' or 'lin' in {SPEC_EXPECTED}", text)
        if spacing == "log":
            if not (start > 0 and stop > 0):
                raise ParameterError(option, "start > 0 and stop > 0 for log spacing", text)
            return np.geomspace(start, stop, n) if n > 1 else np.array([start])
        return np.linspace(start, stop, n)
    vals = [num(p) for p in s.split(",") if p.strip() != ""] if "," in s else [num(s)]
    if not vals:
        raise ParameterError(option, SPEC_EXPECTED, text)
    return np.asarray(vals, float)


def _axis(name: str, values) -> np.ndarray:
    opt = OPTIONS[name]
    try:
        arr = finite_array(opt, values, ndim=1, min_len=1)
    except ParameterTypeError:
        arr = np.atleast_1d(finite_array(opt, values, ndim=None))
        if arr.ndim != 1:
            raise
    if np.any(arr <= 0):
        i = int(np.flatnonzero(arr <= 0)[0])
        raise ParameterError(opt, "values > 0", f"{arr[i]!r} at position {i}")
    if arr.size > 1 and np.any(np.diff(arr) <= 0):
        i = int(np.flatnonzero(np.diff(arr) <= 0)[0])
        raise ParameterError(opt, "strictly increasing values", f"{arr[i]!r} then {arr[i + 1]!r}")
    arr = arr.copy()
    arr.setflags(write=False)
    return arr


@dataclass(frozen=True, eq=False)
class SweepGrid:
    """The (f, K, A) grid: f in Hz (omega = 2 pi f), gain K, sine amplitude A; each a 1-D increasing array > 0."""

    hz: np.ndarray
    K: np.ndarray
    A: np.ndarray

    def __post_init__(self):
        for name in ("hz", "K", "A"):
            object.__setattr__(self, name, _axis(name, getattr(self, name)))
        if self.size > MAX_POINTS:
            raise ParameterError("--hz x --K x --A", f"at most {MAX_POINTS} grid points", self.size)

    @property
    def shape(self) -> tuple[int, int, int]:
        return (self.hz.size, self.K.size, self.A.size)

    @property
    def size(self) -> int:
        return self.hz.size * self.K.size * self.A.size

    def index(self, flat: int) -> tuple[int, int, int]:
        """(i_hz, i_K, i_A) of the flat index (C order)."""
        i, j, k = np.unravel_index(flat, self.shape)
        return int(i), int(j), int(k)

    def point(self, flat: int) -> tuple[float, float, float]:
        i, j, k = self.index(flat)
        return float(self.hz[i]), float(self.K[j]), float(self.A[k])

    def to_dict(self) -> dict:
        return {"hz": self.hz.tolist(), "K": self.K.tolist(), "A": self.A.tolist(), "shape": list(self.shape),
                "order": "C order: index = (i_hz * n_K + i_K) * n_A + i_A"}

    def describe(self) -> str:
        return " x ".join(f"{n} {name}" + (f" in [{_g(v[0])}, {_g(v[-1])}]" if v.size > 1 else f" = {_g(v[0])}")
                          for name, n, v in (("f", self.hz.size, self.hz), ("K", self.K.size, self.K),
                                             ("A", self.A.size, self.A)))

    def __eq__(self, other):
        return (isinstance(other, SweepGrid) and np.array_equal(self.hz, other.hz)
                and np.array_equal(self.K, other.K) and np.array_equal(self.A, other.A))

    __hash__ = None


def _g(x) -> str:
    return f"{x:g}"


def sweep_signal(hz: float, A: float) -> Sine:
    """r(t) = 1.1 + A sin(2 pi hz t - pi/2): ``Sine.paper_fig5(hz)`` with amplitude A (the same object for A = 1)."""
    return Sine.from_hz(OFFSET, A, hz, PHASE)


# --------------------------------------------------------------------------- settings


def check_settings(periods=5, tol=1e-6, max_periods=100, n_per=400) -> dict:
    """The per-point settings, validated (ParameterError naming --periods, --tol, --max-periods, n_per)."""
    def integer(name, v, lo):
        if isinstance(v, bool) or not isinstance(v, (int, np.integer)) or v < lo:
            raise ParameterError(name, f"an integer >= {lo}", v)
        return int(v)

    periods = integer("--periods", periods, 2)
    max_periods = integer("--max-periods", max_periods, 2)
    if max_periods < periods:
        raise ParameterError("--max-periods", f"an integer >= --periods ({periods})", max_periods)
    if isinstance(tol, bool) or not isinstance(tol, (int, float, np.floating)) or not (math.isfinite(tol) and tol > 0):
        raise ParameterError("--tol", "a finite number > 0", tol)
    n_per = integer("n_per", n_per, 10)
    return {"periods": periods, "tol": float(tol), "max_periods": max_periods,
            "continue_periods": CONTINUE_PERIODS, "samples_per_period": n_per}


# --------------------------------------------------------------------------- one point, one task


def sweep_point(hz: float, K: float, A: float, settings: dict, op=None) -> dict:
    """The steady-state record of one grid point (``figures.steady_state_case`` on ``sweep_signal(hz, A)``)."""
    from .figures import steady_state_case
    from .operators.msma import MSMAModel

    op = MSMAModel() if op is None else op
    r = sweep_signal(hz, A)
    c = steady_state_case(op, r, K, f"Sine.from_hz({OFFSET!r}, {A!r}, {hz!r}, {PHASE!r})",
                          periods=settings["periods"], tol=settings["tol"], max_periods=settings["max_periods"],
                          chunk=settings["continue_periods"], n_per=settings["samples_per_period"], plot=False)
    fin = c["final"]
    return {"hz": hz, "K": K, "A": A, "omega": r.omega, "max_abs_e": float(c["max_abs_e"]), "settled": c["settled"],
            "periods": int(c["periods"]), "error_estimate": float(c["error_estimate_sum"]),
            "d_max_abs_e": float(fin["d_max_abs_e"]), "d_w_sup": float(fin["d_w_sup"]),
            "d_u_period": float(fin["d_u_period"]), "error": None}


def _failed_point(hz, K, A, message: str) -> dict:
    return {"hz": hz, "K": K, "A": A, "omega": 2.0 * math.pi * hz, "max_abs_e": None, "settled": False,
            "periods": 0, "error_estimate": None, "d_max_abs_e": None, "d_w_sup": None, "d_u_period": None,
            "error": message}


def sweep_task(indices: list[int], params: list[tuple[float, float, float]], settings: dict) -> list:
    """[(flat index, point record, wall s, cpu s)] for a few points (module level: every executor ships it).

    Each point gets a fresh ``MSMAModel()`` so no state is shared between points; a point that
    raises is recorded with its error, the others go on.
    """
    out = []
    for flat, (hz, K, A) in zip(indices, params):
        t0, c0 = time.perf_counter(), time.process_time()
        try:
            rec = sweep_point(hz, K, A, settings)
        except Exception as exc:  # noqa: BLE001 - recorded in the point
            text = (str(exc).strip().splitlines() or [""])[0]
            rec = _failed_point(hz, K, A, f"{type(exc).__name__}: {text}"[:300])
        out.append((flat, rec, time.perf_counter() - t0, time.process_time() - c0))
    return out


# --------------------------------------------------------------------------- running


@dataclass
class SweepResult:
    """Every point of a sweep in flat (C) order, the settings, the failures of whole tasks and the timings."""

    grid: SweepGrid
    settings: dict
    points: list
    timing: dict = field(default_factory=dict)
    failures: list = field(default_factory=list)

    def values(self, key: str = "max_abs_e") -> np.ndarray:
        """``key`` of every point as an (n_hz, n_K, n_A) float array (NaN where missing)."""
        v = [np.nan if p.get(key) is None else float(p[key]) for p in self.points]
        return np.asarray(v, float).reshape(self.grid.shape)

    @property
    def max_abs_e(self) -> np.ndarray:
        return self.values("max_abs_e")

    @property
    def settled(self) -> np.ndarray:
        return np.asarray([bool(p["settled"]) for p in self.points]).reshape(self.grid.shape)

    def summary(self) -> dict:
        pts = self.points
        ok = [p for p in pts if p["error"] is None]
        unsettled = [p for p in ok if not p["settled"]]
        out = {"points": len(pts), "settled": len(ok) - len(unsettled), "unsettled": len(unsettled),
               "failed": len(pts) - len(ok)}
        if ok:
            best = max(ok, key=lambda p: p["max_abs_e"])
            low = min(ok, key=lambda p: p["max_abs_e"])
            out["largest_max_abs_e"] = {k: best[k] for k in ("hz", "K", "A", "max_abs_e", "settled")}
            out["smallest_max_abs_e"] = {k: low[k] for k in ("hz", "K", "A", "max_abs_e", "settled")}
            out["exceeding_A"] = sum(1 for p in ok if p["max_abs_e"] > p["A"])
            out["largest_ratio_to_A"] = max(p["max_abs_e"] / p["A"] for p in ok)
            out["max_error_estimate"] = max(p["error_estimate"] for p in ok)
        return out

    def to_dict(self) -> dict:
        from . import __version__
        from .operators.msma import MSMAModel

        pts = []
        for flat, p in enumerate(self.points):
            pts.append({"index": list(self.grid.index(flat)), **p})
        return {
            "schema": SWEEP_SCHEMA,
            "schema_version": SWEEP_SCHEMA_VERSION,
            "kpverify_version": __version__,
            "model": {**MSMAModel().to_dict(),
                      "note": "ILLUSTRATIVE MSMA-like model (hand-chosen parameters, not identified)"},
            "input": {"r": "offset + A sin(2 pi hz t + phase)", "offset": OFFSET, "phase": PHASE},
            "initial": {"u0": 0.0, "w0": "the operator's default state at u0 (H(u0) = Gamma_r(0) = 0)"},
            "method": "reference",
            "settings": dict(self.settings),
            "grid": self.grid.to_dict(),
            "summary": self.summary(),
            "points": pts,
            "timing": dict(self.timing),
        }

    def summary_lines(self) -> list[str]:
        s = self.summary()
        lines = [f"{s['points']} point{'s' if s['points'] != 1 else ''}: {s['settled']} settled, {s['unsettled']} not settled within "
                 f"{self.settings['max_periods']} periods, {s['failed']} failed"]
        if "largest_max_abs_e" in s:
            b = s["largest_max_abs_e"]
            lines.append(f"largest steady-state max|e| = {b['max_abs_e']:.6g} at f = {b['hz']:g} Hz, K = {b['K']:g}, "
                         f"A = {b['A']:g}; max|e| > A at {s['exceeding_A']} point(s) (largest max|e|/A "
                         f"{s['largest_ratio_to_A']:.4g})")
        t = self.timing
        if t:
            lines.append(f"took {t.get('wall_s', math.nan):.1f} s on {t.get('executor', '?')} "
                         f"({t.get('tasks', '?')} tasks of <= {t.get('points_per_task', '?')} points; "
                         f"{t.get('point_cpu_s_sum', math.nan):.1f} s CPU in the points)")
        return lines


def _task_layout(n: int, chunk: int) -> list[list[int]]:
    """Strided tasks: task k holds flat indices k, k + n_tasks, ... (neighbouring points, of similar cost,
    go to different tasks, so tasks cost about the same)."""
    n_tasks = max(1, math.ceil(n / chunk))
    return [list(range(k, n, n_tasks)) for k in range(n_tasks)]


def run_sweep(grid: SweepGrid, *, executor=None, chunk: int | None = None, periods: int = 5, tol: float = 1e-6,
              max_periods: int = 100, n_per: int = 400, progress=None, completed: dict | None = None,
              on_task=None) -> SweepResult:
    """Steady-state max |e| at every point of ``grid`` (see the module doc).

    ``executor``: a :class:`kpverify.executors.Executor` (not closed here); None runs serially.
    ``chunk``: points per task (default: >= 8 tasks per worker when the grid allows, <= 16 points each).
    ``progress(done_points, total_points)`` is called in this process as tasks finish.
    ``completed``: points already computed (flat index -> (record, wall s, cpu s), e.g. from
    ``sweep_checkpoint.load_checkpoint``): only the others are computed.  ``on_task(records)`` gets
    each finished task's [(flat, record, wall s, cpu s)] (not a task that failed as a whole).
    """
    from .executors import SerialExecutor, TaskFailure, chunk_size

    if not isinstance(grid, SweepGrid):
        raise ParameterTypeError("grid", "a SweepGrid", grid)
    settings = check_settings(periods, tol, max_periods, n_per)
    own = executor is None
    ex = SerialExecutor() if own else executor
    n = grid.size
    completed = dict(completed or {})
    pending = [i for i in range(n) if i not in completed]
    if chunk is None:
        chunk = chunk_size(len(pending), ex.workers, per_worker=TASKS_PER_WORKER, cap=MAX_CHUNK)
    elif isinstance(chunk, bool) or not isinstance(chunk, (int, np.integer)) or chunk < 1:
        raise ParameterError("chunk", "an integer >= 1 (points per task)", chunk)
    layout = [[pending[j] for j in idx] for idx in _task_layout(len(pending), int(chunk))] if pending else []
    tasks = [(idx, [grid.point(i) for i in idx], settings) for idx in layout]
    points: list = [None] * n
    wall_pt, cpu_pt = [math.nan] * n, [math.nan] * n
    for flat, (rec, w, c) in completed.items():
        points[flat] = rec
        wall_pt[flat] = math.nan if w is None else w
        cpu_pt[flat] = math.nan if c is None else c
    failures = []
    done = len(completed)
    t0 = time.perf_counter()
    try:
        for k, value in ex.imap_unordered(sweep_task, tasks):
            idx = layout[k]
            if isinstance(value, TaskFailure):
                failures.append({"task": k, "points": list(idx), "summary": value.summary,
                                 "traceback": value.traceback})
                for i in idx:
                    points[i] = _failed_point(*grid.point(i), "the task failed: " + value.summary)
            else:
                for flat, rec, w, c in value:
                    points[flat] = rec
                    wall_pt[flat], cpu_pt[flat] = w, c
                if on_task is not None:
                    on_task(value)
            done += len(idx)
            if progress is not None:
                progress(done, n)
    finally:
        if own:
            ex.close()
    wall = time.perf_counter() - t0
    timing = {"wall_s": wall, "executor": ex.description, "kind": ex.kind, "workers": ex.workers,
              "points_per_task": int(chunk), "tasks": len(layout), "resumed_points": len(completed),
              "point_wall_s_sum": float(np.nansum(wall_pt)), "point_cpu_s_sum": float(np.nansum(cpu_pt)),
              "point_wall_s": [None if math.isnan(w) else w for w in wall_pt],
              "point_cpu_s": [None if math.isnan(c) else c for c in cpu_pt]}
    return SweepResult(grid, settings, points, timing, failures)


class SweepProgress:
    """``progress`` for :func:`run_sweep`: a line on ``stream`` at most every ``interval`` s, and at the end."""

    def __init__(self, stream=None, interval: float = 2.0, prefix: str = "kpverify sweep: "):
        self.stream = stream if stream is not None else sys.stderr
        self.interval = interval
        self.prefix = prefix
        self.t0 = time.perf_counter()
        self._last = -math.inf

    def __call__(self, done: int, total: int) -> None:
        now = time.perf_counter()
        if done < total and now - self._last < self.interval:
            return
        self._last = now
        el = now - self.t0
        eta = f", about {el * (total - done) / done:.0f} s left" if 0 < done < total else ""
        self.stream.write(f"{self.prefix}[{done}/{total} points] {el:.1f} s{eta}\n")
        self.stream.flush()


# --------------------------------------------------------------------------- writing


def check_out_dir(out, param: str = "--out") -> Path:
    """Create ``out`` and check that it takes files (ParameterError naming ``param``)."""
    return writable_folder(out, param)


def _clean(x):
    if isinstance(x, dict):
        return {k: _clean(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_clean(v) for v in x]
    if isinstance(x, (np.bool_,)):
        return bool(x)
    if isinstance(x, (np.floating, np.integer)):
        x = x.item()
    if isinstance(x, float) and not math.isfinite(x):
        return None
    return x


def sweep_json(result: SweepResult) -> str:
    """The text of sweep.json: two-space indentation, one line per point, ``timing`` last."""
    doc = _clean(result.to_dict())
    parts = []
    for k, v in doc.items():
        if k == "points":
            body = ",\n".join("    " + json.dumps(p) for p in v)
            parts.append(f'  "points": [\n{body}\n  ]')
        else:
            parts.append(f"  {json.dumps(k)}: " + json.dumps(v, indent=2).replace("\n", "\n  "))
    return "{\n" + ",\n".join(parts) + "\n}\n"


def strip_timing(doc: dict) -> dict:
    """sweep.json's document without ``timing`` (what a determinism check compares)."""
    return {k: v for k, v in doc.items() if k != "timing"}


def sweep_csv(result: SweepResult) -> str:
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


def _pick(n: int, most: int) -> list[int]:
    """At most ``most`` evenly spaced indices of range(n), ends included."""
    if n <= most:
        return list(range(n))
    return sorted({int(round(x)) for x in np.linspace(0, n - 1, most)})


def _is_log_spaced(x: np.ndarray) -> bool:
    """Geometric (and not arithmetic) with >= 3 values, or two values a decade or more apart."""
    if x.size < 2 or np.any(x <= 0):
        return False
    if x.size == 2:
        return x[1] / x[0] >= 10.0
    lr = np.diff(np.log(x))
    d = np.diff(x)
    geometric = np.allclose(lr, lr[0], rtol=1e-6, atol=0.0)
    arithmetic = np.allclose(d, d[0], rtol=1e-6, atol=0.0)
    return bool(geometric and not arithmetic)


def _edges(x: np.ndarray, log: bool) -> np.ndarray:
    if x.size == 1:
        v = float(x[0])
        return np.array([v / 10 ** 0.25, v * 10 ** 0.25]) if log else np.array([0.5 * v, 1.5 * v])
    y = np.log(x) if log else x.astype(float)
    mid = 0.5 * (y[1:] + y[:-1])
    e = np.concatenate([[y[0] - (mid[0] - y[0])], mid, [y[-1] + (y[-1] - mid[-1])]])
    if log:
        return np.exp(e)
    if e[0] < 0 <= x[0]:  # the values are > 0: no axis below 0
        e[0] = 0.0
    return e


def _fmt(x) -> str:
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return "-"
    a = abs(x)
    if a != 0 and (a >= 1e4 or a < 1e-3):
        return f"{x:.3e}"
    return f"{x:.5g}"


def sweep_markdown(result: SweepResult, files=()) -> str:
    g, st, s = result.grid, result.settings, result.summary()
    t = result.timing
    L = ["# Sweep: steady-state max |e| of the MSMA-like model\n"]
    L.append("> **The hysteresis model is ILLUSTRATIVE, not the identified one** (`MSMAModel()` with its hand-chosen "
             "defaults, as in `kpverify figures`).\n")
    L.append(f"Input r(t) = {OFFSET:g} + A sin(2 pi f t - pi/2) (the paper's Fig. 5 input with amplitude A); "
             f"u0 = 0, H's default state at u0; reference solver. Grid: {g.describe()} ({g.size} points). "
             f"Steady state: >= {st['periods']} periods, continued in chunks of {st['continue_periods']} periods "
             f"up to {st['max_periods']} until max |e|, sup |w(t) - w(t - T)| and u(t) - u(t - T) agree to "
             f"{st['tol']:g} between the last two periods; max |e| over the last period "
             f"({st['samples_per_period']} samples + event points, refined by bounded Brent).\n")
    L.append("## Summary\n")
    L.append(f"- points: {s['points']}; settled: {s['settled']}; not settled within {st['max_periods']} periods: "
             f"{s['unsettled']}; failed: {s['failed']}")
    if "largest_max_abs_e" in s:
        b, lo = s["largest_max_abs_e"], s["smallest_max_abs_e"]
        L.append(f"- largest max |e| = {b['max_abs_e']:.9g} at f = {b['hz']:g} Hz, K = {b['K']:g}, A = {b['A']:g}; "
                 f"smallest {lo['max_abs_e']:.6g} at f = {lo['hz']:g} Hz, K = {lo['K']:g}, A = {lo['A']:g}")
        L.append(f"- max |e| > A (impossible for a linear high-pass A omega / sqrt(omega^2 + (kK)^2) <= A) at "
                 f"{s['exceeding_A']} of {s['settled'] + s['unsettled']} points; largest max |e| / A = "
                 f"{s['largest_ratio_to_A']:.6g}")
        L.append(f"- largest solver error estimate (sum over a point's runs): {_fmt(s['max_error_estimate'])}")
    if t:
        L.append(f"- ran on {t['executor']} in {t['wall_s']:.1f} s ({t['tasks']} tasks of <= {t['points_per_task']} "
                 f"points; {t['point_cpu_s_sum']:.1f} s CPU in the points, "
                 f"{t['point_cpu_s_sum'] / max(1, g.size):.3g} s per point)")
    L.append("")
    ok = [(flat, p) for flat, p in enumerate(result.points) if p["error"] is None]
    if ok:
        L.append("## Largest values\n")
        L.append("| f [Hz] | K | A | max abs e | max abs e / A | settled | periods | error estimate |")
        L.append("|---|---|---|---|---|---|---|---|")
        for _, p in sorted(ok, key=lambda fp: (-fp[1]["max_abs_e"], fp[0]))[:10]:
            L.append(f"| {p['hz']:g} | {p['K']:g} | {p['A']:g} | {p['max_abs_e']:.9g} | {p['max_abs_e'] / p['A']:.4g} | "
                     f"{p['settled']} | {p['periods']} | {_fmt(p['error_estimate'])} |")
        L.append("")
    ia, ih, ik = _pick(g.A.size, MAX_PANELS), _pick(g.hz.size, 12), _pick(g.K.size, 10)
    sub = len(ia) < g.A.size or len(ih) < g.hz.size or len(ik) < g.K.size
    L.append("## max |e| over f x K, per A\n")
    L.append("Rows f [Hz], columns K; `*` not settled, `error` failed."
             + (f" Evenly spaced subsets shown ({len(ia)} of {g.A.size} A values, {len(ih)} of {g.hz.size} "
                f"f values, {len(ik)} of {g.K.size} K values); every point is in sweep.csv." if sub else "") + "\n")
    V = result.max_abs_e
    S = result.settled
    for k in ia:
        L.append(f"### A = {g.A[k]:g}\n")
        L.append("| f \\ K | " + " | ".join(f"{g.K[j]:g}" for j in ik) + " |")
        L.append("|---" * (len(ik) + 1) + "|")
        for i in ih:
            cells = []
            for j in ik:
                v = V[i, j, k]
                cells.append("error" if math.isnan(v) else f"{v:.4g}" + ("" if S[i, j, k] else "*"))
            L.append(f"| {g.hz[i]:g} | " + " | ".join(cells) + " |")
        L.append("")
    uns = [p for p in result.points if p["error"] is None and not p["settled"]]
    if uns:
        L.append("## Not settled\n")
        L.append(f"{len(uns)} point(s) did not settle within {st['max_periods']} periods (last-two-period differences "
                 f"shown; their max |e| is that of the last period)" + (", the first 20:" if len(uns) > 20 else ":")
                 + "\n")
        L.append("| f [Hz] | K | A | max abs e | d max abs e | sup abs dw | du per period |")
        L.append("|---|---|---|---|---|---|---|")
        for p in uns[:20]:
            L.append(f"| {p['hz']:g} | {p['K']:g} | {p['A']:g} | {p['max_abs_e']:.6g} | {_fmt(p['d_max_abs_e'])} | "
                     f"{_fmt(p['d_w_sup'])} | {_fmt(p['d_u_period'])} |")
        L.append("")
    bad = [p for p in result.points if p["error"] is not None]
    if bad or result.failures:
        L.append("## Failures\n")
        for p in bad[:20]:
            L.append(f"- f = {p['hz']:g} Hz, K = {p['K']:g}, A = {p['A']:g}: {p['error']}")
        for f in result.failures[:5]:
            L.append(f"\nTask {f['task']} ({len(f['points'])} points): {f['summary']}\n")
            L.append("```\n" + f["traceback"].rstrip() + "\n```")
        L.append("")
    if files:
        L.append("Files: " + ", ".join(f"`{n}`" for n in files) + "\n")
    return "\n".join(L)


def render_heatmap(result: SweepResult) -> bytes:
    """PNG bytes: max |e| over (f, K), one panel per A value (at most MAX_PANELS, evenly spaced)."""
    from matplotlib import colors, ticker
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    g = result.grid
    ia = _pick(g.A.size, MAX_PANELS)
    n = len(ia)
    ncols = min(3, n)
    nrows = math.ceil(n / ncols)
    fig = Figure(figsize=(4.6 * ncols + 1.2, 3.9 * nrows + 0.9), dpi=100)
    FigureCanvasAgg(fig)
    V = result.max_abs_e
    S = result.settled
    shown = V[:, :, ia]
    finite = shown[np.isfinite(shown)]
    vmin, vmax = (float(finite.min()), float(finite.max())) if finite.size else (0.0, 1.0)
    if vmax <= vmin:
        vmin, vmax = vmin - 0.5 * max(abs(vmin), 1e-3), vmax + 0.5 * max(abs(vmax), 1e-3)
    norm = colors.Normalize(vmin=vmin, vmax=vmax)
    import matplotlib

    cmap = matplotlib.colormaps["viridis"].with_extremes(bad="0.8")
    logx, logy = _is_log_spaced(g.hz), _is_log_spaced(g.K)
    ex, ey = _edges(g.hz, logx), _edges(g.K, logy)
    mesh = None
    top, bottom = 1 - 0.85 / fig.get_figheight(), 0.55 / fig.get_figheight()
    gs = fig.add_gridspec(nrows, ncols, left=0.07, right=0.86, bottom=bottom, top=top, hspace=0.45, wspace=0.28)
    for p, k in enumerate(ia):
        ax = fig.add_subplot(gs[p // ncols, p % ncols])
        Z = np.ma.masked_invalid(V[:, :, k].T)
        mesh = ax.pcolormesh(ex, ey, Z, cmap=cmap, norm=norm, shading="flat")
        if logx:
            ax.set_xscale("log")
        if logy:
            ax.set_yscale("log")
        A = float(g.A[k])
        if g.hz.size >= 3 and g.K.size >= 3 and finite.size:
            zk = V[:, :, k]
            if np.nanmin(zk) < A < np.nanmax(zk):
                ax.contour(g.hz, g.K, zk.T, levels=[A], colors="white", linewidths=1.0, linestyles="--")
        uns = ~S[:, :, k] & np.isfinite(V[:, :, k])
        if uns.any() and g.hz.size * g.K.size <= 900:
            ii, jj = np.nonzero(uns)
            ax.plot(g.hz[ii], g.K[jj], "x", color="red", ms=5, mew=1.2, ls="none")
        ax.set_xlim(ex[0], ex[-1])
        ax.set_ylim(ey[0], ey[-1])
        for axis, vals in ((ax.xaxis, g.hz), (ax.yaxis, g.K)):  # ticks at (some of) the grid values
            ticks = vals[_pick(vals.size, 7)]
            axis.set_major_locator(ticker.FixedLocator(ticks))
            axis.set_major_formatter(ticker.FixedFormatter([f"{v:.3g}" for v in ticks]))
            axis.set_minor_formatter(ticker.NullFormatter())
            axis.set_minor_locator(ticker.NullLocator())
        ax.set_xlabel("f [Hz]  (omega = 2 pi f)")
        ax.set_ylabel("K")
        ax.set_title(f"A = {A:g}" + (f" ({int(uns.sum())} not settled)" if uns.any() else ""), fontsize=10)
    cax = fig.add_axes([0.89, bottom, 0.022, top - bottom])
    fig.colorbar(mesh, cax=cax, label="steady-state max |e|")
    which = ("A = " + ", ".join(f"{g.A[k]:g}" for k in ia)
             + (f" ({n} of {g.A.size} values, evenly spaced)" if n < g.A.size else ""))
    fig.suptitle(f"steady-state max |e|, r = {OFFSET:g} + A sin(2 pi f t - pi/2), MSMA-like model (illustrative)\n"
                 f"{which}; white dashed: max |e| = A; red x: not settled", fontsize=10)
    buf = io.BytesIO()
    fig.savefig(buf, format="png", metadata={"Software": None})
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


__all__ = ["MAX_POINTS", "OFFSET", "PHASE", "SweepGrid", "SweepProgress", "SweepResult", "check_out_dir",
           "check_settings", "parse_grid_spec", "run_sweep", "strip_timing", "sweep_point", "sweep_signal",
           "sweep_task", "write_sweep"]
