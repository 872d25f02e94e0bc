"""``write_recording``: one ``.rrd`` file, written to a temporary file, read back and moved into place."""

from __future__ import annotations

import os
import tempfile
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from ..errors import ParameterError, ParameterTypeError
from .arrays import MAX_SAMPLES, TIMELINE, CurveArrays, RecordingError, TraceArrays, ViolationArrays
from .checks import default_recording_id, validate_curve, validate_path, validate_trace, validate_violation
from .layout import (BOUND_COLOR, COLORS, CURVE_COLORS, POINT_RADIUS, QUANTITY_COLOR, TRAJ_COLORS, VIOLATION_COLOR, difference,
                     interp_state, keep_indices, lighter, make_blueprint, take)
from .readback import check_readable


def write_recording(
    path: str | os.PathLike,
    *,
    traces: Sequence[TraceArrays],
    curves: Sequence[CurveArrays] = (),
    markdown: str = "",
    violation: ViolationArrays | None = None,
    app_id: str = "kpverify",
    recording_id: str | None = None,
    max_samples: int = MAX_SAMPLES,
) -> Path:
    """Write a Rerun recording of ``traces`` (plus curves, violation, markdown) to ``path``.

    Parameters
    ----------
    path:
        Target file, must end in ``.rrd``; its directory must exist and be writable.
        The file is written to a temporary file in the same directory, checked to be
        readable, and then moved onto ``path`` with ``os.replace``.  A crash therefore
        never leaves a half-written ``path``, and an existing file is replaced whole.
    traces:
        One or more :class:`TraceArrays` with distinct labels.  With exactly two
        traces, ``difference/u`` and ``difference/w`` are also written, on the first
        trace's grid (the second trace is interpolated linearly if the grids differ,
        and only the overlap is written; nothing if it holds fewer than two samples).
    curves:
        Boundary curves to draw in the phase plane (distinct names).
    markdown:
        Text of the ``summary`` panel.
    violation:
        Optional violated quantity against its bound (see :class:`ViolationArrays`).
    app_id, recording_id:
        Rerun application id and recording id.  The default ``recording_id`` is
        derived from a hash of all inputs, so it does not change between runs.
    max_samples:
        Series longer than this are thinned uniformly (docs/recordings.md, "Long traces").

    Returns the target path.  Raises :class:`ParameterError` /
    :class:`ParameterTypeError` naming the bad field (for example
    ``traces[1].w`` or ``path``), and :class:`RecordingError` if Rerun produced no
    readable file.
    """
    import rerun as rr
    import rerun.blueprint as rrb

    target = validate_path(path)
    if isinstance(traces, (str, bytes)) or not isinstance(traces, Sequence):
        raise ParameterTypeError("traces", "a sequence of TraceArrays", traces)
    if len(traces) == 0:
        raise ParameterError("traces", "at least one TraceArrays", "an empty sequence")
    vtraces = [validate_trace(i, tr) for i, tr in enumerate(traces)]
    labels = [tr.label for tr in vtraces]
    if len(set(labels)) != len(labels):
        raise ParameterError("traces", "distinct labels", labels)
    if isinstance(curves, (str, bytes)) or not isinstance(curves, Sequence):
        raise ParameterTypeError("curves", "a sequence of CurveArrays", curves)
    vcurves = [validate_curve(i, c) for i, c in enumerate(curves)]
    cnames = [c.name for c in vcurves]
    if len(set(cnames)) != len(cnames):
        raise ParameterError("curves", "distinct names", cnames)
    if not isinstance(markdown, str):
        raise ParameterTypeError("markdown", "a string", markdown)
    vviol = None if violation is None else validate_violation(violation, vtraces)
    if not isinstance(app_id, str) or not app_id:
        raise ParameterTypeError("app_id", "a non-empty string", app_id)
    if recording_id is not None and (not isinstance(recording_id, str) or not recording_id):
        raise ParameterTypeError("recording_id", "a non-empty string or None", recording_id)
    if isinstance(max_samples, bool) or not isinstance(max_samples, (int, np.integer)):
        raise ParameterTypeError("max_samples", "an integer", max_samples)
    if max_samples < 2:
        raise ParameterError("max_samples", "an integer >= 2", max_samples)
    max_samples = int(max_samples)
    if recording_id is None:
        recording_id = default_recording_id(vtraces, vcurves, markdown, vviol, max_samples)

    tv = vviol.t_violation if vviol is not None else None
    diff = difference(vtraces[0], vtraces[1]) if len(vtraces) == 2 else None

    blueprint = make_blueprint(rrb, has_violation=vviol is not None, has_difference=diff is not None)

    try:
        fd, tmp_name = tempfile.mkstemp(prefix=f".{target.name}.", suffix=".tmp", dir=target.parent)
    except OSError as exc:
        raise ParameterError("path", "a path in a writable directory", f"{exc.strerror}: {target}") from exc
    os.close(fd)
    tmp = Path(tmp_name)
    rec = None
    try:
        rec = rr.RecordingStream(app_id, recording_id=recording_id, send_properties=False)
        if not rr.is_enabled(recording=rec):
            raise RecordingError("rerun logging is disabled (is the RERUN environment variable set to off?)")
        rec.set_log_time_enabled(False)
        rec.set_log_tick_enabled(False)
        rec.save(tmp, default_blueprint=blueprint)

        def series(entity: str, t: np.ndarray, y: np.ndarray, idx, *, name: str, color, points=False):
            rec.log(
                entity,
                rr.SeriesPoints(names=name, colors=[color], marker_sizes=[6.0])
                if points
                else rr.SeriesLines(names=name, colors=[color]),
                static=True,
            )
            rr.send_columns(
                entity,
                indexes=[rr.TimeColumn(TIMELINE, duration=take(t, idx))],
                columns=rr.Scalars.columns(scalars=take(y, idx)),
                recording=rec,
            )

        # one view per scale: inputs and outputs (r, w, e and the boundary curves along u), then u
        single = len(vtraces) == 1
        trace_idx = []
        for k, tr in enumerate(vtraces):
            idx = keep_indices(tr.t, max_samples, tv)
            trace_idx.append(idx)
            for q, y in tr.series.items():
                view = "state" if q == "u" else "signals"
                series(f"{view}/{tr.label}/{q}", tr.t, y, idx, name=q if single else f"{q} ({tr.label})",
                       color=lighter(COLORS[q], k))

        # violated quantity against its bound
        if vviol is not None:
            idx = keep_indices(vviol.t, max_samples, tv)
            series("violation/quantity", vviol.t, vviol.quantity, idx, name=vviol.name, color=QUANTITY_COLOR)
            series("violation/bound", vviol.t, vviol.bound, idx, name=f"bound of {vviol.name}", color=BOUND_COLOR)
            if tv is not None:
                q_at = np.array([np.interp(tv, vviol.t, vviol.quantity)])
                series("violation/at", np.array([tv]), q_at, None, name="violation", color=VIOLATION_COLOR, points=True)

        # difference of two traces
        if diff is not None:
            dt, dser = diff
            idx = keep_indices(dt, max_samples, tv)
            a, b = vtraces[0].label, vtraces[1].label
            for q in ("u", "w"):
                series(f"difference/{q}", dt, dser[q], idx, name=f"{q}_{a} - {q}_{b}", color=COLORS[q])

        # phase plane: boundary curves and trajectories (static), the state (u(t), w(t)) on the timeline;
        # phase/uw is flipped so that w points up on screen
        rec.log("phase/uw", rr.Transform3D(scale=[1.0, -1.0, 1.0]), static=True)
        for k, c in enumerate(vcurves):
            rec.log(
                f"phase/uw/curve/{c.name}",
                rr.LineStrips2D([np.column_stack([c.x, c.y])], colors=[CURVE_COLORS[k % len(CURVE_COLORS)]], labels=[c.name]),
                static=True,
            )
        for k, (tr, idx) in enumerate(zip(vtraces, trace_idx)):
            uw = np.column_stack([take(tr.series["u"], idx), take(tr.series["w"], idx)])
            color = TRAJ_COLORS[k % len(TRAJ_COLORS)]
            rec.log(f"phase/uw/trajectory/{tr.label}", rr.LineStrips2D([uw], colors=[color], labels=[tr.label]),
                    static=True)
            moving = f"phase/uw/point/{tr.label}"
            rec.log(moving, rr.Points2D.from_fields(colors=[color], radii=[POINT_RADIUS], labels=[f"{tr.label}(t)"],
                                                    show_labels=False), static=True)
            rr.send_columns(moving, indexes=[rr.TimeColumn(TIMELINE, duration=take(tr.t, idx))],
                            columns=rr.Points2D.columns(positions=uw).partition(lengths=np.ones(len(uw), dtype=np.int64)),
                            recording=rec)
        rec.log(
            "phase/uw/initial",
            rr.Points2D(
                [[tr.series["u"][0], tr.series["w"][0]] for tr in vtraces],
                labels=[f"{tr.label}(t0)" for tr in vtraces],
                colors=[TRAJ_COLORS[k % len(TRAJ_COLORS)] for k in range(len(vtraces))],
            ),
            static=True,
        )
        if tv is not None:
            hit = [tr for tr in vtraces if tr.t[0] <= tv <= tr.t[-1]]
            rec.log(
                "phase/uw/violation",
                rr.Points2D(
                    [list(interp_state(tr, tv)) for tr in hit],
                    labels=[f"{tr.label}(t={tv:.6g})" for tr in hit],
                    colors=[VIOLATION_COLOR] * len(hit),
                ),
                static=True,
            )

        rec.log("summary", rr.TextDocument(markdown, media_type=rr.MediaType.MARKDOWN), static=True)

        rec.disconnect()  # flushes and writes the footer
        rec = None
        check_readable(tmp)
        with open(tmp, "rb") as fh:
            os.fsync(fh.fileno())
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)
        os.replace(tmp, target)
    except BaseException:
        if rec is not None:
            try:
                rec.disconnect()
            except Exception:  # pragma: no cover - best effort cleanup
                pass
        tmp.unlink(missing_ok=True)
        raise
    return target
