"""The layout of a recording: colours, thinning of long series, the difference of two traces and the
blueprint (views with name-based ids, so its entity paths repeat from file to file)."""

from __future__ import annotations

import uuid

import numpy as np

from .arrays import TIMELINE
from .checks import CheckedTrace

_BLUEPRINT_NS = uuid.UUID("5b0e1f7e-3c1a-4f53-9a43-6b7a9d2c0e11")

# Colours (RGB) per quantity; a second trace uses a lighter shade of the same colour.
COLORS = {
    "r": (120, 120, 120),
    "u": (31, 119, 180),
    "w": (214, 39, 40),
    "e": (44, 160, 44),
    "gamma_l": (148, 103, 189),
    "gamma_r": (255, 127, 14),
}
CURVE_COLORS = [(148, 103, 189), (255, 127, 14), (140, 86, 75), (227, 119, 194), (23, 190, 207)]
TRAJ_COLORS = [(31, 119, 180), (214, 39, 40), (44, 160, 44), (188, 189, 34)]
QUANTITY_COLOR = (214, 39, 40)
BOUND_COLOR = (60, 60, 60)
VIOLATION_COLOR = (255, 0, 0)
POINT_RADIUS = -6.0  # the moving phase point: 6 ui points, whatever the zoom


def keep_indices(t: np.ndarray, max_samples: int, t_violation: float | None) -> np.ndarray | None:
    """Indices kept when thinning ``t`` to ``max_samples`` (``None``: keep everything)."""
    n = t.shape[0]
    if n <= max_samples:
        return None
    idx = np.unique(np.rint(np.linspace(0, n - 1, max_samples)).astype(np.int64))
    if t_violation is not None and t[0] <= t_violation <= t[-1]:
        j = int(np.searchsorted(t, t_violation, side="left"))
        extra = np.array([j - 1, j], dtype=np.int64)
        idx = np.union1d(idx, extra[(extra >= 0) & (extra < n)])
    return idx


def take(a: np.ndarray, idx: np.ndarray | None) -> np.ndarray:
    return a if idx is None else a[idx]


def lighter(rgb: tuple[int, int, int], k: int) -> tuple[int, int, int]:
    f = min(0.45 * k, 0.8)
    return tuple(int(round(c + (255 - c) * f)) for c in rgb)  # type: ignore[return-value]


def interp_state(tr: CheckedTrace, tv: float) -> tuple[float, float]:
    return float(np.interp(tv, tr.t, tr.series["u"])), float(np.interp(tv, tr.t, tr.series["w"]))


def difference(a: CheckedTrace, b: CheckedTrace) -> tuple[np.ndarray, dict[str, np.ndarray]] | None:
    """(t, {u: u1-u2, w: w1-w2}) on trace a's grid (b interpolated where grids differ)."""
    if a.t.shape == b.t.shape and np.array_equal(a.t, b.t):
        return a.t, {k: a.series[k] - b.series[k] for k in ("u", "w")}
    inside = (a.t >= b.t[0]) & (a.t <= b.t[-1])
    if np.count_nonzero(inside) < 2:
        return None
    t = a.t[inside]
    return t, {k: a.series[k][inside] - np.interp(t, b.t, b.series[k]) for k in ("u", "w")}


def make_blueprint(rrb, *, has_violation: bool, has_difference: bool):
    """One time-series view per scale (inputs and outputs; u; the violated quantity; differences), the phase
    plane and the summary."""
    left = [rrb.TimeSeriesView(origin="/signals", name="inputs and outputs: r, w = H(u), e = r - w, gamma(u)"),
            rrb.TimeSeriesView(origin="/state", name="u")]
    if has_violation:
        left.append(rrb.TimeSeriesView(origin="/violation", name="violated quantity against its bound"))
    if has_difference:
        left.append(rrb.TimeSeriesView(origin="/difference", name="difference of the two solutions"))
    right = [
        rrb.Spatial2DView(origin="/phase", name="phase plane (u, w): curves, trajectory, (u(t), w(t))"),
        rrb.TextDocumentView(origin="/summary", name="summary"),
    ]
    root = rrb.Horizontal(rrb.Vertical(*left), rrb.Vertical(*right), column_shares=[3, 2])
    _deterministic_ids(root)
    return rrb.Blueprint(root, rrb.TimePanel(timeline=TIMELINE), collapse_panels=False)


def _deterministic_ids(part, where: str = "root") -> None:
    """Replace the random uuid4 ids rerun gives views/containers by name-based uuid5 ids.

    Blueprint entity paths (``/view/<id>``, ``/container/<id>``) are then the same in
    every file with the same layout.
    """
    if hasattr(part, "id"):
        part.id = uuid.uuid5(_BLUEPRINT_NS, where)
    contents = getattr(part, "contents", None)
    if isinstance(contents, (list, tuple)):  # a container (a view's contents is a query)
        for k, sub in enumerate(contents):
            _deterministic_ids(sub, f"{where}/{k}")
