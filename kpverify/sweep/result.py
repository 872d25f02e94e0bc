"""The result of a sweep: every point in grid order, its summary and the document sweep.json holds."""

from __future__ import annotations

import math
from collections import Counter
from dataclasses import dataclass, field

import numpy as np

from .grid import SweepGrid
from .point import OFFSET, PHASE, POINT_SETTINGS

SWEEP_SCHEMA = "kpverify.sweep"
#: 2: the steady state of ``kpverify.dynamics.steady_state`` (version 1: the last-two-periods test)
SWEEP_SCHEMA_VERSION = 2
STEADY_STATE = ("kpverify.dynamics.steady_state: the reference Poincare iteration from the initial state until a "
                "T- or mT-periodic state (m <= m_max) within max_periods periods, verified by one reference solve "
                "over its m periods; max_abs_e over that orbit, max_abs_e_error its rigorous error")


def _where(p) -> dict:
    return {k: p[k] for k in ("hz", "K", "A", "max_abs_e", "max_abs_e_error")}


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
        """The orbits' max|e| (NaN where no orbit was verified or the point failed)."""
        return self.values("max_abs_e")

    @property
    def settled(self) -> np.ndarray:
        return np.asarray([bool(p["settled"]) for p in self.points]).reshape(self.grid.shape)

    @property
    def failed(self) -> np.ndarray:
        return np.asarray([p["error"] is not None for p in self.points]).reshape(self.grid.shape)

    def summary(self) -> dict:
        """Counts; over the settled points: extremes, max|e| > A beyond its error, largest error, orders m."""
        pts = self.points
        ok = [p for p in pts if p["error"] is None]
        done = [p for p in ok if p["settled"]]
        out = {"points": len(pts), "settled": len(done), "unsettled": len(ok) - len(done), "failed": len(pts) - len(ok)}
        if done:
            out["largest_max_abs_e"] = _where(max(done, key=lambda p: p["max_abs_e"]))
            out["smallest_max_abs_e"] = _where(min(done, key=lambda p: p["max_abs_e"]))
            out["exceeding_A"] = sum(1 for p in done if p["max_abs_e"] - p["max_abs_e_error"] > p["A"])
            out["largest_ratio_to_A"] = max(p["max_abs_e"] / p["A"] for p in done)
            out["largest_max_abs_e_error"] = max(p["max_abs_e_error"] for p in done)
            out["orders"] = {str(m): n for m, n in sorted(Counter(p["order"] for p in done).items())}
        return out

    def to_dict(self) -> dict:
        from .. import __version__
        from ..operators.msma import MSMAModel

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
            "steady_state": STEADY_STATE,
            "settings": {k: self.settings[k] for k in POINT_SETTINGS},
            "grid": self.grid.to_dict(),
            "summary": self.summary(),
            "points": pts,
            "timing": dict(self.timing),
        }

    def summary_lines(self) -> list[str]:
        s = self.summary()
        lines = [f"{s['points']} point{'s' if s['points'] != 1 else ''}: {s['settled']} settled (verified periodic "
                 f"orbit), {s['unsettled']} not settled within {self.settings['max_periods']} periods, "
                 f"{s['failed']} failed"]
        if "largest_max_abs_e" in s:
            b = s["largest_max_abs_e"]
            lines.append(f"largest steady-state max|e| = {b['max_abs_e']:.6g} at f = {b['hz']:g} Hz, K = {b['K']:g}, "
                         f"A = {b['A']:g}; max|e| > A beyond its error at {s['exceeding_A']} point(s) (largest max|e|/A "
                         f"{s['largest_ratio_to_A']:.4g})")
        t = self.timing
        if t:
            lines.append(f"took {t.get('wall_s', math.nan):.1f} s on {t.get('executor', '?')} "
                         f"({t.get('tasks', '?')} tasks of <= {t.get('points_per_task', '?')} points; "
                         f"{t.get('point_cpu_s_sum', math.nan):.1f} s CPU in the points)")
        return lines
