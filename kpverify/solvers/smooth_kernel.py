"""The smooth branches of the reference solver, compiled: scipy's DOP853 with its dense output (numba).

On a branch that is not piecewise linear (tanh or logistic curves) the reference solver integrates
u' = K (r(t) - phi(u)) over the window with DOP853 (``reference._SmoothPiece``).  This module is the
same algorithm as ``scipy.integrate.solve_ivp(method="DOP853", dense_output=True)`` for one equation
-- its coefficients (``scipy.integrate._ivp.dop853_coefficients``), initial step, error norm, step
control and interpolant, formula for formula -- with the right-hand side compiled: r from its
``SignalProgram`` (``signals.jit.r_eval``) and the branch phi(v) = c0 + k v + sum_i c_i clamp(w_i,
gamma_r,i(v), gamma_l,i(v)) from the forward Euler's plan (``euler.kernel_plan``; ``euler_kernel``'s curve
formulas).  Sums are taken in another order than numpy's, so the numbers agree with scipy's to rounding,
not bitwise (tests/test_solvers_smooth_compiled.py).  Imported only when a smooth piece is integrated.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.integrate._ivp import dop853_coefficients as _coef

from ..jitcache import njit
from ..signals.jit import r_eval
from .euler_kernel import bounds_at
from .views import borrowed

#: scipy's DOP853 constants (rk.py): stages, step-control factors, the error estimator's order
N_STAGES = _coef.N_STAGES
SAFETY, MIN_FACTOR, MAX_FACTOR = 0.9, 0.2, 10.0
ERROR_EXPONENT = -1.0 / (7 + 1)
#: (A, B, C, E3, E5, D) as contiguous float arrays, the kernels' arguments
COEFFICIENTS = tuple(np.ascontiguousarray(a, dtype=float) for a in (_coef.A, _coef.B, _coef.C, _coef.E3, _coef.E5,
                                                                    _coef.D))
#: statuses of ``integrate``
FINISHED, TOO_SMALL_STEP, TOO_MANY_STEPS = 0, -1, -2


@njit(cache=True, inline="always")
def branch_value(v, state, scalar, weights, c0, k, kinds, par, xs, ys, sl, lo, hi, ls, rs):
    """phi(v): every element clamped from its phase-start output ``state[j]`` (the play branch (rv))."""
    acc = 0.0
    for j in range(state.shape[0]):
        low, high = bounds_at(v, j, kinds, par, xs, ys, sl, lo, hi, ls, rs)
        s = state[j]
        x = low if s < low else (high if s > high else s)
        if scalar:
            return x
        acc = acc + weights[j] * x
    return c0 + k * v + acc


@njit(cache=True, inline="always")  # inlined at its five sites: ~2x faster a call, ~7 s more to compile once
def _rhs(t, y, K, codes, offs, sizes, d, state, scalar, weights, c0, k, kinds, par, xs, ys, sl, lo, hi, ls, rs):
    return K * (r_eval(codes, offs, sizes, d, t)
                - branch_value(y, state, scalar, weights, c0, k, kinds, par, xs, ys, sl, lo, hi, ls, rs))


@njit(cache=True)
def integrate(t0, y0, t_bound, rtol, atol, max_steps, A, B, C, E3, E5, D, K, codes, offs, sizes, d, state, scalar,
              weights, c0, k, kinds, par, xs, ys, sl, lo, hi, ls, rs):
    """DOP853 from (t0, y0) to t_bound (> t0) with dense output, as scipy does it for one equation.

    Returns (status, ts, y_old, F, nfev): step i covers [ts[i], ts[i+1]] from y_old[i] with the
    interpolant rows F[i] (``dense``); status FINISHED, TOO_SMALL_STEP or TOO_MANY_STEPS (then the steps
    so far).  The arrays go down the right-hand side as ``borrowed`` views (the caller holds them).
    """
    A, B, C, E3, E5, D = borrowed(A), borrowed(B), borrowed(C), borrowed(E3), borrowed(E5), borrowed(D)
    codes, offs, sizes, d = borrowed(codes), borrowed(offs), borrowed(sizes), borrowed(d)
    state, weights, kinds, par = borrowed(state), borrowed(weights), borrowed(kinds), borrowed(par)
    xs, ys, sl, lo, hi, ls, rs = borrowed(xs), borrowed(ys), borrowed(sl), borrowed(lo), borrowed(hi), borrowed(ls), \
        borrowed(rs)
    cap = 64
    ts = np.empty(cap + 1)
    yo = np.empty(cap)
    F = np.empty((cap, 7))
    Kx = np.empty(16)
    nfev = 0
    t, y = t0, y0
    ts[0] = t0
    f = _rhs(t, y, K, codes, offs, sizes, d, state, scalar, weights, c0, k, kinds, par, xs, ys, sl, lo, hi, ls, rs)
    nfev += 1
    # select_initial_step (common.py), n = 1: norm(x) = |x|
    interval = abs(t_bound - t0)
    scale = atol + abs(y) * rtol
    d0 = abs(y / scale)
    d1 = abs(f / scale)
    h0 = 1e-6 if (d0 < 1e-5 or d1 < 1e-5) else 0.01 * d0 / d1
    h0 = min(h0, interval)
    y1 = y + h0 * f
    f1 = _rhs(t0 + h0, y1, K, codes, offs, sizes, d, state, scalar, weights, c0, k, kinds, par, xs, ys, sl, lo, hi,
              ls, rs)
    nfev += 1
    d2 = abs((f1 - f) / scale) / h0
    if d1 <= 1e-15 and d2 <= 1e-15:
        h1 = max(1e-6, h0 * 1e-3)
    else:
        h1 = (0.01 / max(d1, d2)) ** (1.0 / 8.0)
    h_abs = min(100 * h0, h1, interval)
    n = 0
    status = FINISHED
    while t < t_bound:
        if n >= max_steps:
            status = TOO_MANY_STEPS
            break
        min_step = 10 * abs(np.nextafter(t, np.inf) - t)
        if h_abs < min_step:
            h_abs = min_step
        accepted = False
        rejected = False
        h = 0.0
        t_new = t
        y_new = y
        f_new = f
        while not accepted:
            if h_abs < min_step:
                status = TOO_SMALL_STEP
                break
            h = h_abs
            t_new = t + h
            if t_new - t_bound > 0:
                t_new = t_bound
            h = t_new - t
            h_abs = abs(h)
            # rk_step
            Kx[0] = f
            for s in range(1, N_STAGES):
                dy = 0.0
                for i in range(s):
                    dy += Kx[i] * A[s, i]
                Kx[s] = _rhs(t + C[s] * h, y + dy * h, K, codes, offs, sizes, d, state, scalar, weights, c0, k,
                             kinds, par, xs, ys, sl, lo, hi, ls, rs)
            nfev += N_STAGES - 1
            acc = 0.0
            for i in range(N_STAGES):
                acc += Kx[i] * B[i]
            y_new = y + h * acc
            f_new = _rhs(t + h, y_new, K, codes, offs, sizes, d, state, scalar, weights, c0, k, kinds, par, xs, ys,
                         sl, lo, hi, ls, rs)
            nfev += 1
            Kx[N_STAGES] = f_new
            sc = atol + max(abs(y), abs(y_new)) * rtol
            e5 = 0.0
            e3 = 0.0
            for i in range(N_STAGES + 1):
                e5 += Kx[i] * E5[i]
                e3 += Kx[i] * E3[i]
            e5 /= sc
            e3 /= sc
            e5n2, e3n2 = e5 * e5, e3 * e3
            if e5n2 == 0 and e3n2 == 0:
                error_norm = 0.0
            else:
                error_norm = abs(h) * e5n2 / math.sqrt(e5n2 + 0.01 * e3n2)
            if error_norm < 1:
                if error_norm == 0:
                    factor = MAX_FACTOR
                else:
                    factor = min(MAX_FACTOR, SAFETY * error_norm ** ERROR_EXPONENT)
                if rejected:
                    factor = min(1.0, factor)
                h_abs *= factor
                accepted = True
            else:
                h_abs *= max(MIN_FACTOR, SAFETY * error_norm ** ERROR_EXPONENT)
                rejected = True
        if not accepted:
            break
        # the dense output of the step (_dense_output_impl): three more stages
        for s in range(N_STAGES + 1, 16):
            dy = 0.0
            for i in range(s):
                dy += Kx[i] * A[s, i]
            Kx[s] = _rhs(t + C[s] * h, y + dy * h, K, codes, offs, sizes, d, state, scalar, weights, c0, k, kinds,
                         par, xs, ys, sl, lo, hi, ls, rs)
        nfev += 16 - (N_STAGES + 1)
        if n == cap:
            cap *= 2
            ts2 = np.empty(cap + 1)
            ts2[:n + 1] = ts[:n + 1]
            ts = ts2
            yo2 = np.empty(cap)
            yo2[:n] = yo[:n]
            yo = yo2
            F2 = np.empty((cap, 7))
            F2[:n] = F[:n]
            F = F2
        dlt = y_new - y
        F[n, 0] = dlt
        F[n, 1] = h * f - dlt
        F[n, 2] = 2 * dlt - h * (f_new + f)
        for r in range(4):
            acc = 0.0
            for i in range(16):
                acc += D[r, i] * Kx[i]
            F[n, 3 + r] = h * acc
        yo[n] = y
        ts[n + 1] = t_new
        n += 1
        t, y, f = t_new, y_new, f_new
    return status, ts[:n + 1].copy(), yo[:n].copy(), F[:n].copy(), nfev


@njit(cache=True, inline="always")
def _segment(ts, t):
    """scipy's OdeSolution segment of t: searchsorted(ts, t, 'left') - 1, clipped to the steps."""
    lo_, hi_ = 0, ts.shape[0]
    while lo_ < hi_:
        mid = (lo_ + hi_) // 2
        if ts[mid] < t:
            lo_ = mid + 1
        else:
            hi_ = mid
    i = lo_ - 1
    n = ts.shape[0] - 1
    return 0 if i < 0 else (n - 1 if i > n - 1 else i)


@njit(cache=True, inline="always")
def _interp(ts, yo, F, i, t):
    """Dop853DenseOutput._call_impl of step i at t."""
    x = (t - ts[i]) / (ts[i + 1] - ts[i])
    y = 0.0
    for q in range(7):
        y += F[i, 6 - q]
        if q % 2 == 0:
            y *= x
        else:
            y *= 1 - x
    return y + yo[i]


@njit(cache=True)
def dense(ts, yo, F, t):
    """u(t) from the interpolant (scipy's OdeSolution at a scalar t)."""
    return _interp(ts, yo, F, _segment(ts, t), t)


@njit(cache=True)
def dense_many(ts, yo, F, t_a, u_a, t_last, times):
    """u at many times: u_a up to t_a, the interpolant after (times past the last step are clipped to it)."""
    out = np.empty(times.shape[0])
    for q in range(times.shape[0]):
        t = times[q]
        if t <= t_a:
            out[q] = u_a
        else:
            tt = min(t, t_last)
            out[q] = _interp(ts, yo, F, _segment(ts, tt), tt)
    return out


@njit(cache=True)
def branch_many(vs, state, scalar, weights, c0, k, kinds, par, xs, ys, sl, lo, hi, ls, rs):
    out = np.empty(vs.shape[0])
    for q in range(vs.shape[0]):
        out[q] = branch_value(vs[q], state, scalar, weights, c0, k, kinds, par, xs, ys, sl, lo, hi, ls, rs)
    return out


@njit(cache=True)
def gap(tr, u, codes, offs, sizes, d, state, scalar, weights, c0, k, kinds, par, xs, ys, sl, lo, hi, ls, rs):
    """e = r(tr) - phi(u)."""
    return r_eval(codes, offs, sizes, d, tr) - branch_value(u, state, scalar, weights, c0, k, kinds, par, xs, ys, sl,
                                                            lo, hi, ls, rs)
