"""The paper's scheme: forward Euler with a fixed step (the paper uses dt = 1e-6 s).

u_{n+1} = u_n + dt K (r(t_n) - w_n),  w_{n+1} = H advanced exactly from u_n to u_{n+1}.
First order; stable for K L dt < 2 (L the operator's Lipschitz constant), which is checked.
"""

from __future__ import annotations

import bisect
import math

import numpy as np

from ..curves import PiecewiseLinear
from ..errors import ParameterError
from .solution import Solution


#: The most steps one Euler solve takes (~1.5 s per 1e6 steps of a play in the Python loop).
MAX_STEPS = 10_000_000  # ~10 s for a play, a minute for a few dozen elements (docs/errors.md)


def scalar_curve(curve):
    """A fast Python float -> float evaluator of a curve (bisect for piecewise-linear ones)."""
    if not isinstance(curve, PiecewiseLinear):
        return lambda x: float(curve(x))
    xs, ys = curve.x.tolist(), curve.y.tolist()
    sl = curve.slopes.tolist()
    x0, xn, y0, yn = xs[0], xs[-1], ys[0], ys[-1]
    ls, rs = curve.left_slope, curve.right_slope

    def f(x: float) -> float:
        if x <= x0:
            return y0 + ls * (x - x0)
        if x >= xn:
            return yn + rs * (x - xn)
        i = bisect.bisect_right(xs, x) - 1
        return ys[i] + sl[i] * (x - xs[i])

    return f


def _stepper(op):
    """(advance(state, u_old, u_new) -> state, output(state, u) -> w) specialised where possible."""
    from ..operators.generalized_play import GeneralizedPlay

    if isinstance(op, GeneralizedPlay):
        gl, gr = scalar_curve(op.left), scalar_curve(op.right)

        def adv(w, u_old, u_new):
            lo = gr(u_new)
            hi = gl(u_new)
            return lo if w < lo else (hi if w > hi else w)

        return adv, (lambda w, u: w), (lambda s: float(s))
    elems = getattr(op, "elements", None)
    if elems is not None and all(isinstance(e, GeneralizedPlay) for e in elems):
        gls = [scalar_curve(e.left) for e in elems]
        grs = [scalar_curve(e.right) for e in elems]
        wts = [float(c) for c in op.weights]
        k, c0 = float(op.linear_slope), float(op.offset)
        m = len(elems)

        def adv(ws, u_old, u_new):
            out = list(ws)
            for i in range(m):
                lo = grs[i](u_new)
                hi = gls[i](u_new)
                v = out[i]
                out[i] = lo if v < lo else (hi if v > hi else v)
            return out

        def outp(ws, u):
            return c0 + k * u + sum(wt * v for wt, v in zip(wts, ws))

        return adv, outp, (lambda s: np.asarray(s, dtype=float))
    return op.advance, (lambda s, u: op.output(s, u)), (lambda s: s)


def solve_euler(op, r, K: float, u0: float, state0, t_end: float, dt: float, *, allow_unstable: bool = False,
                store_every: int | None = None) -> Solution:
    """Forward Euler on the grid t_n = n dt up to t_end (the last step is shortened to land on t_end)."""
    L = op.lipschitz
    if K * L * dt >= 2 and not allow_unstable:
        raise ParameterError("dt", f"a step with K*L*dt < 2 for stability (K*L = {K * L:.6g}, so dt < {2 / (K * L):.6g})", dt)
    n = int(math.ceil(min(t_end / dt, 1e300) - 1e-9))
    if n > MAX_STEPS:
        raise ParameterError("dt", f"a step with t_end/dt <= {MAX_STEPS:.0e} (t_end = {t_end:g}, so dt >= "
                             f"{t_end / MAX_STEPS:.6g})", dt)
    every = store_every or max(1, n // 200_000)
    adv, outp, final = _stepper(op)
    state = op.initial_state(u0, state0)
    if not isinstance(state, float):
        state = list(np.asarray(state, dtype=float)) if np.ndim(state) else state
    u = float(u0)
    w = outp(state, u)
    ts, us, ws = [0.0], [u], [w]
    chunk = 65536
    step = 0
    while step < n:
        m = min(chunk, n - step)
        tt = (step + np.arange(m)) * dt
        rr = np.asarray(r(tt), dtype=float).tolist()
        for i in range(m):
            h = dt if step + i + 1 < n else t_end - (step + i) * dt
            u_new = u + h * K * (rr[i] - w)
            state = adv(state, u, u_new)
            u = u_new
            w = outp(state, u)
            if (step + i + 1) % every == 0 or step + i + 1 == n:
                ts.append(min((step + i + 1) * dt, t_end)); us.append(u); ws.append(w)
        step += m
    t_arr, u_arr, w_arr = np.asarray(ts), np.asarray(us), np.asarray(ws)
    return Solution(
        t=t_arr, u=u_arr, w=w_arr, e=np.asarray(r(t_arr)) - w_arr, method="euler", K=K,
        error_estimate=math.nan, error_kind="none", final_state=final(state), nfev=n,
        message=f"{n} fixed steps of {dt:g}; no error estimate (method 'euler-halving' estimates one)",
        _dense=lambda times: (np.interp(times, t_arr, u_arr), np.interp(times, t_arr, w_arr)),
    )
