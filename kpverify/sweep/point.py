"""One sweep point: the steady state of r = 1.1 + A sin(2 pi f t - pi/2) (``dynamics.steady_state``), and tasks."""

from __future__ import annotations

import math
import time

import numpy as np

from ..dynamics import steady_state
from ..dynamics.poincare import M_MAX
from ..errors import ParameterError
from ..signals import Sine

#: The Fig. 5 input's offset and phase (``Sine.paper_fig5``); the amplitude is the sweep's A.
_FIG5 = Sine.paper_fig5(1.0)
OFFSET, PHASE = _FIG5.offset, _FIG5.phase
#: The fields of a point record, in order.
POINT_FIELDS = ("hz", "K", "A", "omega", "max_abs_e", "max_abs_e_error", "settled", "order", "periods", "residual",
                "tol", "reason", "error")
#: Its float fields; ``None`` in them means not applicable (no orbit) or not computed (a failed point).
FLOAT_FIELDS = ("hz", "K", "A", "omega", "max_abs_e", "max_abs_e_error", "residual", "tol")
#: The settings a point depends on (what sweep.json and the checkpoint record).
POINT_SETTINGS = ("max_periods", "m_max")


def sweep_signal(hz: float, A: float) -> Sine:
    """r(t) = 1.1 + A sin(2 pi hz t - pi/2): ``Sine.paper_fig5(hz)`` with amplitude A (the same object for A = 1)."""
    return Sine.from_hz(OFFSET, A, hz, PHASE)


def check_settings(max_periods=100) -> dict:
    """The per-point settings, validated: ``max_periods``, the period budget of ``dynamics.steady_state``
    (with the subharmonic orders m <= ``m_max``)."""
    def integer(name, v, lo):
        if isinstance(v, bool) or not isinstance(v, (int, np.integer)) or v < lo:
            raise ParameterError(name, f"an integer >= {lo}", v)
        return int(v)

    max_periods = integer("max_periods", max_periods, 1)
    return {"max_periods": max_periods, "m_max": M_MAX}


def _applicable(x) -> float | None:
    """A float, or None where it is NaN (not applicable: no orbit, no tolerance)."""
    return None if math.isnan(x) else float(x)


def sweep_point(hz: float, K: float, A: float, settings: dict, op=None) -> dict:
    """One grid point's record: ``dynamics.steady_state`` of ``sweep_signal(hz, A)`` from u0 = 0, H's default state.

    ``settled`` iff a T- or mT-periodic orbit is established and verified within ``max_periods``
    periods; then ``max_abs_e`` is the orbit's and ``max_abs_e_error`` its rigorous error.
    """
    from ..operators.msma import MSMAModel

    op = MSMAModel() if op is None else op
    r = sweep_signal(hz, A)
    orbit = steady_state(op, r, K, 0.0, None, settings["max_periods"])
    ok = bool(orbit.established)
    return {"hz": hz, "K": K, "A": A, "omega": r.omega,
            "max_abs_e": float(orbit.M) if ok else None, "max_abs_e_error": float(orbit.err) if ok else None,
            "settled": ok, "order": int(orbit.order) if ok or orbit.x is not None else None,
            "periods": int(orbit.periods), "residual": float(orbit.residual), "tol": _applicable(orbit.tol),
            "reason": orbit.reason or None, "error": None}


def failed_point(hz, K, A, message: str) -> dict:
    """The record of a point whose computation raised ``message``."""
    return {"hz": hz, "K": K, "A": A, "omega": 2.0 * math.pi * hz, "max_abs_e": None, "max_abs_e_error": None,
            "settled": False, "order": None, "periods": 0, "residual": None, "tol": None, "reason": None,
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
            rec = failed_point(hz, K, A, f"{type(exc).__name__}: {text}"[:300])
        out.append((flat, rec, time.perf_counter() - t0, time.process_time() - c0))
    return out
