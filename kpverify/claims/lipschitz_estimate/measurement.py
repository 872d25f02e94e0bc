"""The measurement of (qw): both outputs and element states on the refined grid, moduli, the bound.

``reference`` evaluates by the operators' vectorised clamp scan (``apply``), ``independent`` by the
streaming evaluator (``op.stream``); no ODE is solved (docs/claims/lipschitz_estimate.md).
"""

from __future__ import annotations

import math

import numpy as np

from ...cases import OperatorCase
from ...curves import PiecewiseLinear
from ...dynamics import as_method
from ...errors import ParameterTypeError
from ...operators import GeneralizedPlay
from ..base import Evaluation
from .refinement import dense_refinement, envelope_bound, exact_refinement

EPS = float(np.finfo(float).eps)
TINY = float(np.finfo(float).tiny)


def structure(op):
    """(elements, weights, linear_slope, offset): H = offset + slope u + sum_i weights_i w_i."""
    if isinstance(op, GeneralizedPlay):
        return [op], np.ones(1), 0.0, 0.0
    elems = getattr(op, "elements", None)
    if elems is None or not all(isinstance(e, GeneralizedPlay) for e in elems):
        raise ParameterTypeError("op", "a generalized play or a parallel connection of them", type(op).__name__)
    return list(elems), np.asarray(op.weights, float), float(op.linear_slope), float(op.offset)


def initial_states(op, u0: float, w0) -> np.ndarray:
    """The element states at t = 0 after the projection (rv), shape (m,)."""
    return np.atleast_1d(np.asarray(op.initial_state(float(u0), w0), dtype=float))


def states_reference(op, u: np.ndarray, w0):
    """(outputs, element states (n, m)) by the vectorised clamp scan (``apply``)."""
    elements, _, _, _ = structure(op)
    s0 = initial_states(op, u[0], w0)
    out = np.asarray(op.apply(u, w0), dtype=float)
    W = np.column_stack([e.apply(u, float(s)) for e, s in zip(elements, s0)])
    return out, W


def states_stream(op, u: np.ndarray, w0):
    """(outputs, element states (n, m)) by the streaming evaluator, sample by sample."""
    s = op.stream(float(u[0]), w0)
    out = np.empty(u.size)
    W = np.empty((u.size, len(structure(op)[0])))
    out[0] = s.output
    W[0] = np.atleast_1d(s.state)
    for k in range(1, u.size):
        out[k] = s.step(float(u[k]))
        W[k] = np.atleast_1d(s.state)
    return out, W


def evaluate_states(op, u, w0, method):
    """``states_reference`` for a reference ``method``, ``states_stream`` for the independent one."""
    if as_method(method).name == "independent":
        return states_stream(op, u, w0)
    return states_reference(op, u, w0)


def all_piecewise_linear(op) -> bool:
    return all(isinstance(e.left, PiecewiseLinear) and isinstance(e.right, PiecewiseLinear) for e in structure(op)[0])


def element_moduli(elements, h: float, M: float) -> np.ndarray:
    """m_M(h) = max(|gamma_l|_M(h), |gamma_r|_M(h)) for every element."""
    if h <= 0:
        return np.zeros(len(elements))
    M = max(float(M), TINY)
    return np.asarray([max(e.left.modulus(h, M), e.right.modulus(h, M)) for e in elements])


def brute_force_modulus(curve, h: float, M: float, n: int = 4001) -> float:
    """sup |f(y1) - f(y2)| over a grid of [-M, M]^2 with |y1 - y2| <= h (a lower bound; for tests)."""
    y = np.linspace(-M, M, n)
    f = np.asarray(curve(y), float)
    best = 0.0
    step = y[1] - y[0]
    k = int(math.floor(h / step + 1e-12))
    for d in range(0, min(k, n - 1) + 1):
        best = max(best, float(np.max(np.abs(f[d:] - f[: n - d]))))
    # also the exact offset h from every grid point (y1 = y, y2 = y + h)
    yy = y[y + h <= M]
    if yy.size:
        best = max(best, float(np.max(np.asarray(curve(yy + h)) - np.asarray(curve(yy)))))
    return best


class Measurement:
    """Both outputs and element states on the refined grid, and the original window in it."""

    def __init__(self, case: OperatorCase, method="reference"):
        op = case.build()
        self.op = op
        self.elements, self.weights, self.slope, self.offset = structure(op)
        t = np.asarray(case.t, float)
        u1 = np.asarray(case.u1, float)
        u2 = np.asarray(case.u2, float)
        self.exact = all_piecewise_linear(op)
        if self.exact:
            _, held1 = evaluate_states(op, u1, case.w01, method)
            _, held2 = evaluate_states(op, u2, case.w02, method)
            tr, ur1, ur2, orig = exact_refinement(t, u1, u2, self.elements, held1, held2)
        else:
            tr, ur1, ur2, orig = dense_refinement(t, u1, u2)
        self.t, self.u1, self.u2, self.orig = tr, ur1, ur2, orig
        self.out1, self.W1 = evaluate_states(op, ur1, case.w01, method)
        self.out2, self.W2 = evaluate_states(op, ur2, case.w02, method)
        n = t.size
        i1, i2 = int(case.window[0]) % n, int(case.window[1]) % n
        if i2 < i1:
            i1, i2 = i2, i1
        self.j1, self.j2 = int(orig[i1]), int(orig[i2])
        self.D = np.abs(self.out1 - self.out2)
        self.du = np.abs(self.u1 - self.u2)
        self.absu = np.maximum(np.abs(self.u1), np.abs(self.u2))
        L = float(op.lipschitz)
        mag = 1.0 + float(np.max(np.abs(np.concatenate([self.out1, self.out2])))) + L * float(np.max(self.absu))
        mag += float(np.sum(self.weights) * np.max(np.abs(np.concatenate([self.W1.ravel(), self.W2.ravel()]))))
        self.rounding = 64 * EPS * mag

    def envelope(self, j1: int) -> np.ndarray:
        """Running (from j1) upper bound of the continuous max of |H1 - H2|: monotone envelope per sub-interval."""
        if self.exact:
            return np.maximum.accumulate(self.D[j1:])
        a1, b1 = self.out1[j1:-1], self.out1[j1 + 1:]
        a2, b2 = self.out2[j1:-1], self.out2[j1 + 1:]
        env = np.concatenate([[self.D[j1]], envelope_bound(a1, b1, a2, b2)])
        return np.maximum.accumulate(env)

    def modulus_terms(self, j1: int, j_end: int, start_terms: np.ndarray, linear: bool):
        """rhs at every T = refined point in [t_{j1}, t_{j_end}].

        (qw)-type: slope h_T + sum_i weights_i max(start_terms_i, m_{M_T,i}(h_T));
        ``linear``: L h_T is done by the caller, so this returns (h_T, M_T) only.
        """
        h = np.maximum.accumulate(self.du[j1:j_end + 1])
        M = np.maximum.accumulate(self.absu[: j_end + 1])[j1:]
        if linear:
            return h, M, None
        rhs = np.empty(h.size)
        cache = {}
        for k, (hh, MM) in enumerate(zip(h, M)):
            key = (float(hh), float(MM))
            if key not in cache:
                m = element_moduli(self.elements, key[0], key[1])
                cache[key] = self.slope * key[0] + float(self.weights @ np.maximum(start_terms, m))
            rhs[k] = cache[key]
        return h, M, rhs


def worst_window_end(lhs: np.ndarray, rhs: np.ndarray, floor: float, informative=None) -> int:
    """Index of the window end T with the largest (lhs - rhs)/max(|rhs|, floor) (last on ties).

    Only ``informative`` ends are considered when there are any: the statement
    holds with equality at trivial ends (T = t1 in (qw); u1 = u2 on [0, T] for the
    Lipschitz bound), which would mask how close the other ends come to the bound.
    """
    ratio = (lhs - rhs) / np.maximum(np.abs(rhs), floor)
    if informative is not None and np.any(informative):
        ratio = np.where(informative, ratio, -np.inf)
    best = np.flatnonzero(ratio == ratio.max())
    return int(best[-1])


def qw_evaluation(meas: Measurement, j1: int, j2: int, start_terms: np.ndarray) -> Evaluation:
    """max_[t1,T] |H1 - H2| against the (qw)-type bound for every window end T in [t1, t2]."""
    lhs = np.maximum.accumulate(meas.D[j1:j2 + 1])
    upper = meas.envelope(j1)[: j2 - j1 + 1]
    h, M, rhs = meas.modulus_terms(j1, j2, start_terms, linear=False)
    floor = 1e3 * meas.rounding
    start = float(meas.weights @ start_terms)
    # ends where the max has grown beyond the start term (else lhs <= start <= rhs trivially)
    informative = upper > start + floor
    k = worst_window_end(lhs, rhs, floor, informative)
    jmax = j1 + int(np.argmax(meas.D[j1:j1 + k + 1]))
    return Evaluation(
        float(lhs[k]), float(rhs[k]), error_estimate=meas.rounding, scale=max(abs(float(rhs[k])), floor),
        t_violation=float(meas.t[jmax]),
        details={
            "t1": float(meas.t[j1]), "t2": float(meas.t[j1 + k]), "h": float(h[k]), "M": float(M[k]),
            "start_term": start, "refined_points": int(meas.t.size),
            "max_exact": bool(meas.exact), "informative": bool(informative[k]),
            "sampling_gap": float(upper[k] - lhs[k]),
        },
    )
