"""A deterministic meter of solver work, for search budgets that do not depend on the machine.

A time budget would make the cases a search tries (and so possibly its verdict) depend on the
machine's load; the engine budgets *work units* instead, charged by the solvers while a
``WorkMeter`` is active.  A unit is about 1 us of CPU on the calibration machine (x86_64, 2026-12;
bench/bench_work_units.py measures every price below and fits the Python loop's): 0.5 per closed-form
evaluation of the compiled reference solver (``Solution.nfev``), 0.15 per dense-output point of a
compiled solution, 0.1 per step of the compiled forward Euler (its Python loop: per step and play-step,
``solvers.euler.work_units``).  The reference solver's Python loop
(smooth or callable curves, the stop, signals without a compiled form) is charged per event, per
smooth piece and its right-hand sides, per evaluation of e = r - w, plus the signal's own prices per
evaluation, closed form and enclosure of r' (``Signal.work_prices``): ``python_loop_units``.  The
engine also charges the Python work around the solvers, which no solver counts: ``DRAW`` per case
Hypothesis draws (its own engine and the strategy's Python, rejected draws included) and ``CASE`` per
case the claim measures (the measurement's Python and the engine's bookkeeping), so that a budget
stands for CPU time also for claims that solve little or nothing; the proof checker charges
``PROOF_BRACKET`` per bracket its event search examines.  The count is exact and the same on
every machine and in every process.
"""

from __future__ import annotations

import contextvars
import math

REFERENCE_EVAL = 0.5
DENSE_POINT = 0.15
EULER_STEP = 0.1
#: the forward Euler's Python loop (operators the kernel does not cover: the stop, callable curves), per step
#: and per step and play
PY_EULER_STEP = 0.5
PY_EULER_PLAY_STEP = 1.4
#: the Python loop, besides the signal's prices: per event and element of a sum of plays (branches and
#: states are built element by element); per smooth piece (a DOP853 integration set up) and per
#: right-hand side it evaluates; per evaluation of e = r - w (the root searches); per dense point on a
#: linear piece (plus the signal's closed form) and on a smooth piece (its interpolant)
PY_EVENT = 60.0
PY_SMOOTH_PIECE = 90.0
PY_SMOOTH_RHS = 6.0
PY_G = 17.0
PY_DENSE_LINEAR = 1.5
PY_DENSE_SMOOTH = 3.0
#: the same on a smooth piece compiled (``solvers.smooth_kernel``: tanh and logistic curves on a signal with
#: a ``SignalProgram``): per piece, right-hand side, evaluation of e and dense point; no signal price (r is
#: evaluated in the kernel)
PY_SMOOTH_PIECE_COMPILED = 60.0
PY_SMOOTH_RHS_COMPILED = 0.1
PY_G_COMPILED = 3.0
PY_DENSE_SMOOTH_COMPILED = 0.3
#: per bracket the proof checker's event search examines (kpverify.proofs.flow; Arb ball arithmetic): proofs
#: run on every significant violation and shrink step, so a shrinking budget must count them
PROOF_BRACKET = 60.0
#: (evaluation, closed form ``exp_integral``, enclosure ``derivative_bounds``) of a signal that declares
#: no ``work_prices``, in units
SIGNAL_PRICES = (1.0, 5.0, 5.0)
#: per draw of a case: Hypothesis's engine and the strategy's Python (3-4 ms for the operator and
#: numerical-section claims' draws of 20-60 choices, 2026-12)
DRAW = 3000.0
#: per measured case: the claim's Python around the solvers and the engine's bookkeeping (0.3-2 ms)
CASE = 1000.0

#: the cost kinds a meter tells apart (``WorkMeter.by_kind``; bench/bench_work_units.py fits one
#: constant per kind to the CPU time of the claims' searches)
REFERENCE = "reference-eval"
PYTHON = "python-loop"
DENSE = "dense-point"
PYTHON_DENSE = "python-dense-point"
EULER = "euler-step"
PYTHON_EULER = "python-euler-step"
DRAWS = "draw"
CASES = "case"
PROOF = "proof"
OTHER = "other"
KINDS = (REFERENCE, PYTHON, DENSE, PYTHON_DENSE, EULER, PYTHON_EULER, DRAWS, CASES, PROOF, OTHER)


def signal_prices(r) -> tuple[float, float, float]:
    """The signal's (evaluation, closed form, enclosure of r') prices (``Signal.work_prices``)."""
    return tuple(getattr(r, "work_prices", SIGNAL_PRICES))


def python_loop_units(counts: dict, r) -> float:
    """Units of the reference solver's Python loop for its ``counts`` (``Solution.work_counts``) on the
    signal ``r``."""
    p_eval, p_exp, p_bounds = signal_prices(r)
    return (PY_EVENT * counts["events"] * counts["elements"] + PY_SMOOTH_PIECE * counts["smooth_pieces"]
            + (PY_SMOOTH_RHS + p_eval) * counts["smooth_rhs"] + (PY_G + p_eval) * counts["g"]
            + p_exp * counts["linear_evals"] + p_bounds * counts["bounds"]
            + PY_SMOOTH_PIECE_COMPILED * counts.get("smooth_pieces_compiled", 0)
            + PY_SMOOTH_RHS_COMPILED * counts.get("smooth_rhs_compiled", 0) + PY_G_COMPILED * counts.get("g_compiled", 0))


def python_dense_units(linear_points: int, smooth_points: int, r, compiled_smooth_points: int = 0) -> float:
    """Units of the Python loop's dense output: points on linear pieces (a closed form each), on smooth ones, and
    on compiled smooth ones."""
    return (linear_points * (PY_DENSE_LINEAR + signal_prices(r)[1]) + smooth_points * PY_DENSE_SMOOTH
            + compiled_smooth_points * PY_DENSE_SMOOTH_COMPILED)

_ACTIVE: contextvars.ContextVar["WorkMeter | None"] = contextvars.ContextVar("kpverify_work", default=None)


class WorkCapExceeded(Exception):
    """A solve would pass the per-case work cap of an active ``WorkMeter(cap=...)``.

    ``kpverify.claims.base.measure`` turns it into an undecided case whose reason names the cap.
    """

    def __init__(self, detail: str):
        super().__init__(detail)
        self.detail = detail


def charge(units: float, kind: str = OTHER) -> None:
    """Add ``units`` (of the cost ``kind``, one of ``KINDS``) to every active meter (no-op outside one); past a
    meter's cap, WorkCapExceeded."""
    _charge_kinds(((kind, units),), units)


def _charge_kinds(parts, total: float) -> None:
    """Add ``total`` units, made of ``parts`` (kind, units), to every active meter; then check the caps."""
    meter = _ACTIVE.get()
    over = None
    while meter is not None:
        meter.units += total
        for kind, units in parts:
            meter.by_kind[kind] = meter.by_kind.get(kind, 0.0) + units
        if meter.cap is not None and meter.units > meter.cap and over is None:
            over = meter
        meter = meter._parent
    if over is not None:
        raise WorkCapExceeded(f"the per-case work cap of {over.cap:g} units was reached")


def remaining() -> float:
    """Units left before the tightest active cap (math.inf without one): solvers stop there."""
    meter = _ACTIVE.get()
    room = math.inf
    while meter is not None:
        if meter.cap is not None:
            room = min(room, meter.cap - meter.units)
        meter = meter._parent
    return max(room, 0.0)


class WorkMeter:
    """Context manager counting the work units charged while it is active (enclosing meters count
    them too); with ``cap``, a charge past the cap raises ``WorkCapExceeded``."""

    def __init__(self, cap: float | None = None):
        self.units = 0.0
        self.by_kind: dict[str, float] = {}  # units per cost kind (``KINDS``): what bench_work_units fits
        self.cap = None if cap is None else float(cap)
        self._parent = None

    def __enter__(self):
        self._parent = _ACTIVE.get()
        self._token = _ACTIVE.set(self)
        return self

    def __exit__(self, *exc):
        _ACTIVE.reset(self._token)
        return False


class WorkCache:
    """A memo whose hits charge the work units the computation cost when it was first made.

    Without this a cache would make a budget depend on what earlier searches in the same process
    (another claim, an earlier audit, a pytest session) left in it -- and the number of cases, and so
    possibly a verdict, with it.  Oldest entries are dropped beyond ``max_size``.
    """

    def __init__(self, max_size: int = 4096):
        self.max_size = int(max_size)
        self._entries: dict = {}

    def get(self, key, compute):
        """The value for ``key``: computed (and metered) once, then replayed with its charge."""
        hit = self._entries.get(key)
        if hit is not None:
            value, units, by_kind = hit
            _charge_kinds(by_kind, units)  # the total at once, as when it was computed; kind by kind too
            return value
        with WorkMeter() as meter:
            value = compute()
        if len(self._entries) >= self.max_size:
            self._entries.pop(next(iter(self._entries)))
        self._entries[key] = (value, meter.units, tuple(meter.by_kind.items()))
        return value

    def clear(self) -> None:
        self._entries.clear()

    def __len__(self) -> int:
        return len(self._entries)
