"""A signal as plain arrays, for the compiled solvers (``kpverify.signals.jit``).

``signal_program(r)`` flattens Constant, Step, Sine, PiecewiseLinearSignal and sums of them
into ``SignalProgram(codes, offsets, sizes, data)``: one row per term, the term's numbers in
``data[offsets[i]:offsets[i] + sizes[i]]``.  Any other kind (SaturatingBurst, CallableSignal)
gives None: the solvers then use their Python path.  No numba here (imports stay fast).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

#: term codes (kpverify.signals.jit switches on them)
CONSTANT, STEP, SINE, PIECEWISE_LINEAR = 0, 1, 2, 3


@dataclass(frozen=True)
class SignalProgram:
    codes: np.ndarray  # int64, one per term
    offsets: np.ndarray  # int64
    sizes: np.ndarray  # int64
    data: np.ndarray  # float64

    @property
    def arrays(self) -> tuple:
        """(codes, offsets, sizes, data): the argument of the compiled kernels (built once)."""
        cached = self.__dict__.get("_arrays")
        if cached is None:
            cached = (self.codes, self.offsets, self.sizes, self.data)
            object.__setattr__(self, "_arrays", cached)
        return cached


def _term(s) -> tuple[int, list[float]] | None:
    from .constant import Constant
    from .piecewise_linear import PiecewiseLinearSignal
    from .sine import Sine
    from .step import Step

    t = type(s)
    if t is Constant:
        return CONSTANT, [s.value]
    if t is Step:
        return STEP, [s.value, s.t0, s.rise, s.initial, s._slope]
    if t is Sine:
        return SINE, [s.offset, s.amplitude, s.omega, s.phase]
    if t is PiecewiseLinearSignal:
        period = s.period
        # [period (0: held after the last knot), n, t..., values..., piece slopes (n entries)...]
        n = s.t.size
        psl = np.zeros(n)
        psl[: s._piece_slopes.size] = s._piece_slopes
        return PIECEWISE_LINEAR, [0.0 if period is None else float(period), float(n), *s.t.tolist(),
                                  *s.values.tolist(), *psl.tolist()]
    return None


def _leaves(r, out: list) -> bool:
    from .sum import Sum

    if type(r) is Sum:
        return all(_leaves(s, out) for s in r.terms)
    term = _term(r)
    if term is None:
        return False
    out.append(term)
    return True


def signal_program(r) -> SignalProgram | None:
    """The arrays of ``r`` for the compiled kernels, or None when a term has no compiled form."""
    cached = r.__dict__.get("_kp_program", False) if hasattr(r, "__dict__") else False
    if cached is not False:
        return cached
    terms: list = []
    prog = None
    if _leaves(r, terms):
        sizes = np.array([len(d) for _, d in terms], dtype=np.int64)
        offsets = np.concatenate([[0], np.cumsum(sizes)[:-1]]).astype(np.int64)
        data = np.array([x for _, d in terms for x in d], dtype=float)
        prog = SignalProgram(np.array([c for c, _ in terms], dtype=np.int64), offsets, sizes, data)
    try:
        r.__dict__["_kp_program"] = prog
    except (AttributeError, TypeError):  # pragma: no cover - a signal without a __dict__
        pass
    return prog
