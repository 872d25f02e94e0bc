"""Tests of kpverify.recordings: write .rrd files, read them back with rerun's own reader."""

from __future__ import annotations

import os
import subprocess
import sys
from collections import defaultdict
from pathlib import Path

import numpy as np
import pyarrow as pa
import pytest

rr = pytest.importorskip("rerun")
from rerun.chunk import RrdReader  # noqa: E402

from kpverify.errors import ParameterError, ParameterTypeError  # noqa: E402
from kpverify.recordings import (  # noqa: E402
    MAX_SAMPLES,
    CurveArrays,
    RecordingError,
    TraceArrays,
    ViolationArrays,
    write_recording,
)

RERUN_EXE = Path(sys.executable).with_name("rerun")
N = 2001
MARKDOWN = "# Counterexample\n\nClaim **C3** fails: `|u1 - u2|` exceeds the bound (marker 7f3a)."


# --------------------------------------------------------------------------- data


def _trace(label: str, n: int = N, shift: float = 0.0, gammas: bool = True) -> TraceArrays:
    t = np.linspace(0.0, 4.0, n)
    r = np.sin(2 * t)
    u = 0.8 * np.sin(2 * t - 0.3) + shift
    w = np.tanh(u) + 0.5 * shift
    return TraceArrays(
        label, t, r, u, w,
        gamma_l=np.tanh(u) + 0.1 if gammas else None,
        gamma_r=np.tanh(u) - 0.1 if gammas else None,
    )


def _curves() -> list[CurveArrays]:
    x = np.linspace(-1.5, 1.5, 301)
    return [CurveArrays("gamma_l", x, np.tanh(x) + 0.1), CurveArrays("gamma_r", x, np.tanh(x) - 0.1)]


def _violation(t_violation: float | None = 2.5) -> ViolationArrays:
    t = np.linspace(0.0, 4.0, 1001)
    return ViolationArrays("|u1-u2|", t, 0.01 + 0.002 * t, 0.015, t_violation=t_violation)


def _two_trace_kwargs():
    return dict(
        traces=[_trace("u1"), _trace("u2", shift=0.01)],
        curves=_curves(),
        markdown=MARKDOWN,
        violation=_violation(),
    )


# --------------------------------------------------------------------------- reading back


def _chunks(path: Path, store=None) -> dict[str, list]:
    """entity path -> list of pyarrow RecordBatches (one per chunk) of one store."""
    out: dict[str, list] = defaultdict(list)
    for chunk in RrdReader(path).stream(store=store).to_chunks():
        out[chunk.entity_path].append(chunk.to_record_batch())
    return dict(out)


def _temporal(chunks, entity: str) -> tuple[np.ndarray, np.ndarray]:
    """(t in seconds, scalar values) of a time series entity, concatenated over chunks."""
    ts, ys = [], []
    for rb in chunks[entity]:
        if "t" in rb.schema.names:
            ts.append(rb.column("t").cast("int64").to_numpy() * 1e-9)
            ys.append(np.array([v[0] for v in rb.column("Scalars:scalars").to_pylist()]))
    assert ts, f"{entity} has no rows on timeline t"
    return np.concatenate(ts), np.concatenate(ys)


def _static(chunks, entity: str, column: str):
    values = [rb.column(column).to_pylist()[-1] for rb in chunks[entity] if column in rb.schema.names]
    assert values, f"{entity} has no {column}"
    return values[-1]


def _rrd_verify(path: Path) -> None:
    proc = subprocess.run([str(RERUN_EXE), "rrd", "verify", str(path)], capture_output=True, text=True, timeout=60)
    assert proc.returncode == 0, proc.stdout + proc.stderr


def _pylist(col) -> list:
    if pa.types.is_duration(col.type) or pa.types.is_timestamp(col.type):
        col = col.cast(pa.int64())
    return col.to_pylist()


def _canonical(path: Path) -> dict:
    """Every store's content minus what rerun makes random (row ids, chunk ids, store ids, log_time)."""
    reader = RrdReader(path)
    out = {}
    for store in reader.recordings() + reader.blueprints():
        rows = []
        for chunk in reader.stream(store=store).to_chunks():
            rb = chunk.to_record_batch()
            cols = {n: _pylist(rb.column(n)) for n in sorted(rb.schema.names) if n not in ("rerun.controls.RowId", "log_time")}
            rows.append((chunk.entity_path, repr(cols)))
        key = (store.kind, store.application_id, store.recording_id if store.kind == "recording" else "")
        out[key] = sorted(rows)
    return out


def _no_temp_files(directory: Path) -> bool:
    return not [p for p in directory.iterdir() if p.name.endswith(".tmp")]


# --------------------------------------------------------------------------- fixtures


@pytest.fixture(scope="module")
def one_trace_file(tmp_path_factory) -> Path:
    path = tmp_path_factory.mktemp("rec") / "one.rrd"
    out = write_recording(path, traces=[_trace("solution")], curves=_curves(), markdown=MARKDOWN)
    assert out == path
    return path


@pytest.fixture(scope="module")
def two_trace_file(tmp_path_factory) -> Path:
    path = tmp_path_factory.mktemp("rec") / "two.rrd"
    write_recording(path, **_two_trace_kwargs())
    return path


# --------------------------------------------------------------------------- content


QUANTITIES = ("r", "u", "w", "e", "gamma_l", "gamma_r")


def _series(label: str, q: str) -> str:
    """The entity of a trace's quantity: u in its own view (/state), the rest in /signals."""
    return f"/{'state' if q == 'u' else 'signals'}/{label}/{q}"


def _phase_point(chunks, label: str) -> tuple[np.ndarray, np.ndarray]:
    """(t in seconds, (u, w) positions) of the moving phase point of a trace."""
    ts, ps = [], []
    for rb in chunks[f"/phase/uw/point/{label}"]:
        if "t" in rb.schema.names:
            ts.append(rb.column("t").cast("int64").to_numpy() * 1e-9)
            ps += [row[0] for row in rb.column("Points2D:positions").to_pylist()]
    assert ts, f"/phase/uw/point/{label} has no rows on timeline t"
    return np.concatenate(ts), np.array(ps)


def test_one_trace_entities_and_row_counts(one_trace_file):
    reader = RrdReader(one_trace_file)
    (store,) = reader.recordings()
    assert store.application_id == "kpverify"
    assert store.recording_id.startswith("kpverify-")
    chunks = _chunks(one_trace_file)
    expected_series = {_series("solution", q) for q in QUANTITIES}
    expected_static = {"/phase/uw", "/phase/uw/curve/gamma_l", "/phase/uw/curve/gamma_r",
                       "/phase/uw/trajectory/solution", "/phase/uw/initial", "/summary"}
    assert expected_series | expected_static <= set(chunks)
    assert not any(e.startswith(("/violation", "/difference")) for e in chunks)
    assert "/phase/uw/violation" not in chunks
    tr = _trace("solution")
    for q in QUANTITIES:
        t, y = _temporal(chunks, _series("solution", q))
        assert len(t) == N
        np.testing.assert_allclose(t, tr.t, atol=1e-9)  # ns resolution
    _, e = _temporal(chunks, _series("solution", "e"))
    np.testing.assert_array_equal(e, tr.r - tr.w)
    # static entities live on no timeline
    for entity in expected_static:
        assert all("t" not in rb.schema.names for rb in chunks[entity])
    # the phase point (u(t), w(t)) is indexed by time: one position per sample
    t, uw = _phase_point(chunks, "solution")
    np.testing.assert_allclose(t, tr.t, atol=1e-9)
    np.testing.assert_allclose(uw, np.column_stack([tr.u, tr.w]), rtol=1e-6, atol=1e-7)


def test_single_trace_series_are_named_by_quantity_only(one_trace_file):
    chunks = _chunks(one_trace_file)
    names = {q: _static(chunks, _series("solution", q), "SeriesLines:names") for q in QUANTITIES}
    assert names["u"] == ["u"] and names["r"] == ["r"], names


def test_markdown_and_blueprint_present(one_trace_file):
    chunks = _chunks(one_trace_file)
    assert _static(chunks, "/summary", "TextDocument:text") == [MARKDOWN]
    assert _static(chunks, "/summary", "TextDocument:media_type") == ["text/markdown"]
    reader = RrdReader(one_trace_file)
    (bp,) = reader.blueprints()
    assert bp.application_id == "kpverify"
    bchunks = _chunks(one_trace_file, store=bp)
    views = {}
    for entity, rbs in bchunks.items():
        for rb in rbs:
            if "ViewBlueprint:class_identifier" in rb.schema.names:
                views[rb.column("ViewBlueprint:space_origin").to_pylist()[0][0]] = rb.column(
                    "ViewBlueprint:class_identifier").to_pylist()[0][0]
    assert views == {"/signals": "TimeSeries", "/state": "TimeSeries", "/phase": "2D", "/summary": "TextDocument"}
    assert "/viewport" in bchunks
    assert _static(bchunks, "/time_panel", "TimePanelBlueprint:timeline") == ["t"]


def test_no_gamma_series_for_vector_memory(tmp_path):
    path = write_recording(tmp_path / "vec.rrd", traces=[_trace("solution", gammas=False)], curves=[], markdown="")
    chunks = _chunks(path)
    assert _series("solution", "u") in chunks
    assert not any("gamma" in e for e in chunks)
    _rrd_verify(path)


def test_two_traces_with_violation(two_trace_file):
    chunks = _chunks(two_trace_file)
    for label in ("u1", "u2"):
        for q in QUANTITIES:
            assert len(_temporal(chunks, _series(label, q))[0]) == N
        assert len(_phase_point(chunks, label)[0]) == N
    assert _static(chunks, _series("u2", "u"), "SeriesLines:names") == ["u (u2)"]
    a, b = _trace("u1"), _trace("u2", shift=0.01)
    t, du = _temporal(chunks, "/difference/u")
    assert len(t) == N
    np.testing.assert_array_equal(du, a.u - b.u)
    _, dw = _temporal(chunks, "/difference/w")
    np.testing.assert_array_equal(dw, a.w - b.w)
    v = _violation()
    tq, q = _temporal(chunks, "/violation/quantity")
    tb, bound = _temporal(chunks, "/violation/bound")
    assert len(tq) == len(tb) == len(v.t)
    np.testing.assert_array_equal(q, v.quantity)
    np.testing.assert_array_equal(bound, np.full(len(v.t), 0.015))
    t_at, q_at = _temporal(chunks, "/violation/at")
    np.testing.assert_allclose(t_at, [2.5], atol=1e-9)
    np.testing.assert_allclose(q_at, [0.01 + 0.002 * 2.5])
    # phase plane: true (u, w) positions (float32), the y-flip is a separate transform
    assert _static(chunks, "/phase/uw", "Transform3D:scale") == [[1.0, -1.0, 1.0]]
    initial = np.array(_static(chunks, "/phase/uw/initial", "Points2D:positions"))
    np.testing.assert_allclose(initial, [[a.u[0], a.w[0]], [b.u[0], b.w[0]]], rtol=1e-6)
    hit = np.array(_static(chunks, "/phase/uw/violation", "Points2D:positions"))
    expect = [[np.interp(2.5, tr.t, tr.u), np.interp(2.5, tr.t, tr.w)] for tr in (a, b)]
    np.testing.assert_allclose(hit, expect, rtol=1e-6)
    strip = np.array(_static(chunks, "/phase/uw/trajectory/u1", "LineStrips2D:strips")[0])
    assert strip.shape == (N, 2)
    curve = np.array(_static(chunks, "/phase/uw/curve/gamma_l", "LineStrips2D:strips")[0])
    assert curve.shape == (301, 2)
    assert _static(chunks, "/summary", "TextDocument:text") == [MARKDOWN]
    # blueprint has the violation and difference plots too
    reader = RrdReader(two_trace_file)
    origins = set()
    for rbs in _chunks(two_trace_file, store=reader.blueprints()[0]).values():
        for rb in rbs:
            if "ViewBlueprint:space_origin" in rb.schema.names:
                origins.add(rb.column("ViewBlueprint:space_origin").to_pylist()[0][0])
    assert origins == {"/signals", "/state", "/violation", "/difference", "/phase", "/summary"}


def test_different_time_grids_difference_on_overlap(tmp_path):
    a = _trace("u1", n=401)
    b = _trace("u2", n=301, shift=0.01)
    b.t = b.t + 1.0  # overlap is [1, 4]
    path = write_recording(tmp_path / "grid.rrd", traces=[a, b], curves=[], markdown="")
    t, du = _temporal(_chunks(path), "/difference/u")
    inside = (a.t >= 1.0) & (a.t <= 5.0)
    np.testing.assert_allclose(t, a.t[inside], atol=1e-9)
    np.testing.assert_allclose(du, a.u[inside] - np.interp(a.t[inside], b.t, b.u))


def test_rrd_verify_accepts_files(one_trace_file, two_trace_file):
    assert RERUN_EXE.exists(), RERUN_EXE
    _rrd_verify(one_trace_file)
    _rrd_verify(two_trace_file)


# --------------------------------------------------------------------------- downsampling


def test_downsampling_keeps_first_last_and_violation(tmp_path):
    n = 20_001
    tr = _trace("u1", n=n)
    tv = float(tr.t[12_345] + 0.3 * (tr.t[12_346] - tr.t[12_345]))  # between two samples
    v = ViolationArrays("q", tr.t, tr.u, 1.0, t_violation=tv)
    path = write_recording(tmp_path / "long.rrd", traces=[tr], curves=[], markdown="", violation=v, max_samples=1000)
    chunks = _chunks(path)
    t, u = _temporal(chunks, "/state/u1/u")
    assert 1000 <= len(t) <= 1002
    assert np.all(np.diff(t) >= 0)
    np.testing.assert_allclose(t[[0, -1]], tr.t[[0, -1]], atol=1e-9)
    for j in (12_345, 12_346):  # the samples either side of t_violation survive
        assert np.min(np.abs(t - tr.t[j])) < 1e-9
    # kept values are the original samples, not interpolated
    idx = np.rint(t / tr.t[-1] * (n - 1)).astype(int)
    np.testing.assert_array_equal(u, tr.u[idx])
    assert len(_temporal(chunks, "/violation/quantity")[0]) <= 1002
    strip = np.array(_static(chunks, "/phase/uw/trajectory/u1", "LineStrips2D:strips")[0])
    assert strip.shape == (len(t), 2)


def test_short_series_are_not_downsampled(tmp_path):
    path = write_recording(tmp_path / "s.rrd", traces=[_trace("u1", n=500)], markdown="", max_samples=500)
    assert len(_temporal(_chunks(path), "/state/u1/u")[0]) == 500


# --------------------------------------------------------------------------- determinism


def test_same_data_gives_same_content(tmp_path):
    """Bytes differ (rerun stamps TUID row/chunk/store-info ids and a random blueprint store id),
    so the strongest check that holds is: identical content apart from those ids and log_time."""
    p1 = write_recording(tmp_path / "a.rrd", **_two_trace_kwargs())
    p2 = write_recording(tmp_path / "b.rrd", **_two_trace_kwargs())
    assert _canonical(p1) == _canonical(p2)
    proc = subprocess.run([str(RERUN_EXE), "rrd", "compare", "--unordered", str(p1), str(p2)],
                          capture_output=True, text=True, timeout=60)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert RrdReader(p1).recordings()[0].recording_id == RrdReader(p2).recordings()[0].recording_id


def test_different_data_gives_different_content(tmp_path):
    kw = _two_trace_kwargs()
    p1 = write_recording(tmp_path / "a.rrd", **kw)
    kw["traces"][1].u = kw["traces"][1].u.copy()
    kw["traces"][1].u[1000] += 1e-12
    p2 = write_recording(tmp_path / "b.rrd", **kw)
    assert _canonical(p1) != _canonical(p2)  # exact: a 1e-12 change is seen
    assert RrdReader(p1).recordings()[0].recording_id != RrdReader(p2).recordings()[0].recording_id
    # `rerun rrd compare` is approximate (it accepted relative changes up to ~1e-8 in 0.41)
    # and ignores store ids, so it is only a coarse check: a visible change must fail it.
    kw["traces"][1].u[1000] += 1e-3
    p3 = write_recording(tmp_path / "c.rrd", **kw)
    proc = subprocess.run([str(RERUN_EXE), "rrd", "compare", "--unordered", str(p1), str(p3)],
                          capture_output=True, text=True, timeout=60)
    assert proc.returncode != 0


def test_explicit_ids(tmp_path):
    path = write_recording(tmp_path / "ids.rrd", traces=[_trace("u1", n=50)], markdown="",
                           app_id="kp-app", recording_id="case-17")
    (store,) = RrdReader(path).recordings()
    assert (store.application_id, store.recording_id) == ("kp-app", "case-17")


# --------------------------------------------------------------------------- atomic write


def test_replaces_existing_file_and_leaves_no_temp(tmp_path):
    target = tmp_path / "out.rrd"
    target.write_bytes(b"old")
    write_recording(target, traces=[_trace("u1", n=50)], markdown="new")
    assert target.read_bytes() != b"old"
    assert _static(_chunks(target), "/summary", "TextDocument:text") == ["new"]
    assert _no_temp_files(tmp_path)


def test_failure_midway_keeps_old_file(tmp_path, monkeypatch):
    target = tmp_path / "out.rrd"
    target.write_bytes(b"old")

    def boom(*args, **kwargs):
        raise RuntimeError("simulated crash")

    monkeypatch.setattr(rr, "send_columns", boom)
    with pytest.raises(RuntimeError, match="simulated crash"):
        write_recording(target, traces=[_trace("u1", n=50)], markdown="new")
    assert target.read_bytes() == b"old"
    assert _no_temp_files(tmp_path)


# --------------------------------------------------------------------------- bad inputs


def _bad(**changes):
    kw = _two_trace_kwargs()
    kw.update(changes)
    return kw


def _with_trace(i: int, **fields):
    traces = [_trace("u1"), _trace("u2", shift=0.01)]
    for k, v in fields.items():
        setattr(traces[i], k, v)
    return traces


BAD_INPUTS = [
    ("traces[1].w", ParameterError, lambda: _bad(traces=_with_trace(1, w=np.zeros(N - 1)))),
    ("traces[0].u", ParameterError, lambda: _bad(traces=_with_trace(0, u=np.where(np.arange(N) == 7, np.nan, 0.0)))),
    ("traces[0].gamma_l", ParameterError, lambda: _bad(traces=_with_trace(0, gamma_l=np.full(N, np.inf)))),
    ("traces[0].t", ParameterError, lambda: _bad(traces=_with_trace(0, t=np.linspace(4.0, 0.0, N)))),
    ("traces[0].t", ParameterError, lambda: _bad(traces=_with_trace(0, t=np.linspace(0.0, 1e10, N)))),
    ("traces[0].t", ParameterError, lambda: _bad(traces=[TraceArrays("u1", [0.0], [0.0], [0.0], [0.0])])),
    ("traces[0].r", ParameterTypeError, lambda: _bad(traces=_with_trace(0, r=np.zeros((N, 2))))),
    ("traces[0].label", ParameterError, lambda: _bad(traces=_with_trace(0, label="a/b"))),
    ("traces[0].label", ParameterTypeError, lambda: _bad(traces=_with_trace(0, label=3))),
    ("traces[1]", ParameterTypeError, lambda: _bad(traces=[_trace("u1"), "u2"])),
    ("traces", ParameterError, lambda: _bad(traces=[_trace("u1"), _trace("u1")])),
    ("traces", ParameterError, lambda: _bad(traces=[])),
    ("traces", ParameterTypeError, lambda: _bad(traces=_trace("u1"))),
    ("curves[0].y", ParameterError, lambda: _bad(curves=[CurveArrays("g", [0.0, 1.0], [0.0, np.nan])])),
    ("curves[0].y", ParameterError, lambda: _bad(curves=[CurveArrays("g", [0.0, 1.0], [0.0])])),
    ("curves", ParameterError, lambda: _bad(curves=[CurveArrays("g", [0, 1], [0, 1])] * 2)),
    ("markdown", ParameterTypeError, lambda: _bad(markdown=None)),
    ("violation.bound", ParameterError, lambda: _bad(violation=ViolationArrays("q", [0, 1, 2], [0, 1, 2], [1, 1], None))),
    ("violation.quantity", ParameterError, lambda: _bad(violation=ViolationArrays("q", [0, 1, 2], [0, np.inf, 2], 1.0, None))),
    ("violation.t_violation", ParameterError, lambda: _bad(violation=_violation(t_violation=9.0))),
    ("violation.t_violation", ParameterError, lambda: _bad(violation=_violation(t_violation=float("nan")))),
    ("violation.t_violation", ParameterTypeError, lambda: _bad(violation=_violation(t_violation="2.5"))),
    ("violation", ParameterTypeError, lambda: _bad(violation={"t": [0, 1]})),
    ("max_samples", ParameterError, lambda: _bad(max_samples=1)),
    ("recording_id", ParameterTypeError, lambda: _bad(recording_id="")),
    ("app_id", ParameterTypeError, lambda: _bad(app_id=None)),
]


@pytest.mark.parametrize("param,exc,make", BAD_INPUTS, ids=[f"{p}-{i}" for i, (p, _, _) in enumerate(BAD_INPUTS)])
def test_bad_inputs_name_the_parameter(tmp_path, param, exc, make):
    with pytest.raises(exc) as info:
        write_recording(tmp_path / "bad.rrd", **make())
    assert info.value.parameter == param
    assert str(info.value).startswith(f"{param}: expected")
    assert not (tmp_path / "bad.rrd").exists()
    assert _no_temp_files(tmp_path)


@pytest.mark.parametrize("where", ["missing_dir", "is_dir", "under_file", "suffix", "type"])
def test_bad_paths(tmp_path, where):
    (tmp_path / "afile").write_text("x")
    (tmp_path / "adir.rrd").mkdir()
    path = {
        "missing_dir": tmp_path / "nope" / "x.rrd",
        "is_dir": tmp_path / "adir.rrd",
        "under_file": tmp_path / "afile" / "x.rrd",
        "suffix": tmp_path / "x.txt",
        "type": 42,
    }[where]
    exc = ParameterTypeError if where == "type" else ParameterError
    with pytest.raises(exc) as info:
        write_recording(path, traces=[_trace("u1", n=10)], markdown="")
    assert info.value.parameter == "path"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["adir.rrd", "afile"]


def test_unwritable_directory(tmp_path):
    d = tmp_path / "ro"
    d.mkdir()
    d.chmod(0o555)
    try:
        if os.access(d, os.W_OK):
            pytest.skip("running with privileges that ignore directory permissions")
        with pytest.raises(ParameterError) as info:
            write_recording(d / "x.rrd", traces=[_trace("u1", n=10)], markdown="")
        assert info.value.parameter == "path"
    finally:
        d.chmod(0o755)


def test_temp_file_creation_failure_names_path(tmp_path, monkeypatch):
    import tempfile

    def refuse(*args, **kwargs):
        raise PermissionError(13, "Permission denied")

    monkeypatch.setattr(tempfile, "mkstemp", refuse)
    with pytest.raises(ParameterError) as info:
        write_recording(tmp_path / "x.rrd", traces=[_trace("u1", n=10)], markdown="")
    assert info.value.parameter == "path"
    assert "Permission denied" in str(info.value)


def test_default_threshold_200k(tmp_path):
    n = 200_001  # one more than MAX_SAMPLES: thinned to exactly MAX_SAMPLES rows
    tr = _trace("u1", n=n, gammas=False)
    path = write_recording(tmp_path / "big.rrd", traces=[tr], markdown="")
    t, u = _temporal(_chunks(path), "/state/u1/u")
    assert len(t) == MAX_SAMPLES
    np.testing.assert_array_equal(u[[0, -1]], tr.u[[0, -1]])


def test_rerun_disabled_raises_and_writes_nothing(tmp_path, monkeypatch):
    monkeypatch.setenv("RERUN", "off")
    with pytest.raises(RecordingError):
        write_recording(tmp_path / "x.rrd", traces=[_trace("u1", n=10)], markdown="")
    assert list(tmp_path.iterdir()) == []
