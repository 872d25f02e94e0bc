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


#: The most steps one compiled Euler solve takes: ~1.5 s for a play on a constant input, ~8 s on a sine (the
#: signal's vectorised evaluation costs more than the step); docs/solvers.md, docs/errors.md ("Limits").
MAX_STEPS = 100_000_000
#: The most play-steps (steps x plays of a parallel connection) of one compiled solve: ~4.5 ns each, ~10 s.
MAX_PLAY_STEPS = 2_000_000_000
#: The same two limits for the Python loop (operators the kernel does not cover: ~1-3 us per play-step).
MAX_PYTHON_STEPS = 10_000_000
MAX_PYTHON_PLAY_STEPS = 100_000_000
#: Steps per chunk: the signal is sampled chunk by chunk with the vectorised r(tt).
CHUNK = 65536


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


def _plays(op):
    """(the plays of ``op``, scalar memory) for a GeneralizedPlay or a ParallelPlays of them, else (None, False)."""
    from ..operators.generalized_play import GeneralizedPlay

    if isinstance(op, GeneralizedPlay):
        return [op], True
    plays = getattr(op, "elements", None)
    if plays is None or not all(isinstance(e, GeneralizedPlay) for e in plays):
        return None, False
    return list(plays), False


def _sigmoid_classes() -> tuple:
    """The sigmoid curve classes the kernel evaluates (the classes themselves: a subclass may change the formula),
    in the order of the kernel's kinds ``euler_kernel.TANH``, ``LOGISTIC``."""
    from ..curves.smooth import LogisticCurve, TanhCurve

    return (TanhCurve, LogisticCurve)


def covered(op) -> bool:
    """Whether the compiled kernel covers ``op`` (``kernel_plan`` is not None), without building the plan."""
    plays, _ = _plays(op)
    sigmoids = _sigmoid_classes()
    return plays is not None and all(isinstance(c, PiecewiseLinear) or type(c) in sigmoids
                                     for e in plays for c in (e.left, e.right))


def _n_plays(op) -> int:
    """The plays one step advances (1 for an operator that is not a parallel connection)."""
    return len(getattr(op, "elements", None) or [op])


def work_units(op, steps: int) -> tuple[float, str]:
    """(units, kind) of ``steps`` Euler steps of ``op`` (kpverify.work): compiled, or per play-step in Python."""
    from .. import work

    if covered(op):
        return work.EULER_STEP * steps, work.EULER
    return steps * (work.PY_EULER_STEP + work.PY_EULER_PLAY_STEP * _n_plays(op)), work.PYTHON_EULER


def kernel_plan(op):
    """The compiled kernel's arrays for ``op``, or None when the kernel does not cover it.

    Covered: a GeneralizedPlay, or a ParallelPlays (PrandtlIshlinskii, MSMAModel, KPOperator, ...) of
    them, whose boundary curves are all ``PiecewiseLinear``, ``TanhCurve`` or ``LogisticCurve`` (layout in
    ``euler_kernel``; a subclass of a sigmoid may change its formula, so only the classes themselves).
    """
    if not covered(op):
        return None
    from .euler_kernel import LOGISTIC, PL, TANH  # (imports numba: only for a plan)

    plays, scalar = _plays(op)
    if scalar:
        weights, c0, k = np.ones(1), 0.0, 0.0
    else:
        weights = np.ascontiguousarray(op.weights, dtype=float)
        c0, k = float(op.offset), float(op.linear_slope)
    curves = [c for e in plays for c in (e.left, e.right)]

    sigmoids = dict(zip(_sigmoid_classes(), (TANH, LOGISTIC)))
    linear = [isinstance(c, PiecewiseLinear) for c in curves]
    kinds = np.array([PL if lin else sigmoids[type(c)] for c, lin in zip(curves, linear)], dtype=np.int64)
    par = np.array([(0.0, 0.0, 0.0, 1.0) if lin else (c.lower, c.upper, c.center, c.scale)
                    for c, lin in zip(curves, linear)], dtype=float).reshape(len(curves), 4)
    sizes = np.array([c.x.size if lin else 0 for c, lin in zip(curves, linear)], dtype=np.int64)
    hi = np.cumsum(sizes)
    lo = hi - sizes
    pls = [c for c, lin in zip(curves, linear) if lin]
    xs = np.concatenate([c.x for c in pls] + [np.zeros(0)]).astype(float)
    ys = np.concatenate([c.y for c in pls] + [np.zeros(0)]).astype(float)
    sl = np.concatenate([np.append(c.slopes, 0.0) for c in pls] + [np.zeros(0)]).astype(float)
    ls = np.array([float(c.left_slope) if lin else 0.0 for c, lin in zip(curves, linear)])
    rs = np.array([float(c.right_slope) if lin else 0.0 for c, lin in zip(curves, linear)])
    return {"scalar": scalar, "weights": weights, "c0": c0, "k": k, "kinds": kinds, "par": par, "xs": xs,
            "ys": ys, "sl": sl, "lo": lo, "hi": hi, "ls": ls, "rs": rs, "plays": len(plays)}


def step_limit(op, compiled: bool | None = None) -> tuple[int, str]:
    """(the most steps one Euler solve of ``op`` takes, what sets it): compiled or Python loop, and the plays.

    ``compiled`` None: whether the kernel covers ``op``.
    """
    plays = _n_plays(op)
    if compiled is None:
        compiled = covered(op)
    steps, play_steps = (MAX_STEPS, MAX_PLAY_STEPS) if compiled else (MAX_PYTHON_STEPS, MAX_PYTHON_PLAY_STEPS)
    if plays * steps <= play_steps:
        return steps, ""
    return play_steps // plays, f" for {plays} plays (at most {play_steps:.0e} play-steps)"


def check_steps(op, K: float, t_end: float, dt: float, allow_unstable: bool = False,
                compiled: bool | None = None) -> int:
    """The number of steps n = ceil(t_end/dt), after the stability check and the step limit (``step_limit``)."""
    L = op.lipschitz
    if K * L * dt >= 2 and not allow_unstable:
        raise ParameterError("dt", f"a step with K*L*dt < 2 for stability (K*L = {K * L:.6g}, so dt < {2 / (K * L):.6g})", dt)
    n = int(math.ceil(min(t_end / dt, 1e300) - 1e-9))
    limit, why = step_limit(op, compiled)
    if n > limit:
        raise ParameterError("dt", f"a step with t_end/dt <= {limit:.3g}{why} (t_end = {t_end:g}, so dt >= "
                             f"{t_end / limit:.6g})", dt)
    return n


def solve_euler(op, r, K: float, u0: float, state0, t_end: float, dt: float, *, allow_unstable: bool = False,
                store_every: int | None = None, compiled: bool | None = None) -> Solution:
    """Forward Euler on the grid t_n = n dt up to t_end (the last step is shortened to land on t_end).

    ``compiled``: None runs the numba kernel where it covers ``op`` (``kernel_plan``) and the Python
    loop elsewhere; False forces the Python loop (same numbers, ~400x slower; kept for the operators
    the kernel does not cover and as its check).
    """
    plan = None if compiled is False else kernel_plan(op)
    n = check_steps(op, K, t_end, dt, allow_unstable, plan is not None)
    every = store_every or max(1, n // 200_000)
    state = op.initial_state(u0, state0)
    if plan is not None:
        t_arr, u_arr, w_arr, fin = _run_compiled(plan, r, K, float(u0), state, t_end, dt, n, every)
    else:
        t_arr, u_arr, w_arr, fin = _run_python(op, r, K, float(u0), state, t_end, dt, n, every)
    return Solution(
        t=t_arr, u=u_arr, w=w_arr, e=np.asarray(r(t_arr)) - w_arr, method="euler", K=K,
        error_estimate=math.nan, error_kind="none", final_state=fin, initial_state=state, nfev=n,
        message=f"{n} fixed steps of {dt:g}; no error estimate (method 'euler-halving' estimates one)",
        _dense=lambda times: (np.interp(times, t_arr, u_arr), np.interp(times, t_arr, w_arr)),
    )


def _run_compiled(plan, r, K, u, state, t_end, dt, n, every):
    from .euler_kernel import run_chunk

    st = np.array(np.atleast_1d(np.asarray(state, dtype=float)), dtype=float)  # a fresh contiguous copy
    if plan["scalar"]:
        w = float(st[0])
    else:  # the Python loop's output formula, term by term
        w = plan["c0"] + plan["k"] * u + sum(float(wt) * float(v) for wt, v in zip(plan["weights"], st))
    size = 1 + n // every + (1 if n % every else 0)
    ts, us, ws = np.empty(size), np.empty(size), np.empty(size)
    ts[0], us[0], ws[0] = 0.0, u, w
    stored, step = 1, 0
    while step < n:
        m = min(CHUNK, n - step)
        tt = (step + np.arange(m)) * dt
        rr = np.ascontiguousarray(r(tt), dtype=float)
        u, w, stored = run_chunk(rr, step, n, float(dt), float(t_end), float(K), float(u), float(w), st,
                                 plan["scalar"], plan["weights"], plan["c0"], plan["k"], plan["kinds"], plan["par"],
                                 plan["xs"], plan["ys"],
                                 plan["sl"], plan["lo"], plan["hi"], plan["ls"], plan["rs"], every, ts, us, ws, stored)
        step += m
    fin = float(st[0]) if plan["scalar"] else st
    return ts[:stored], us[:stored], ws[:stored], fin


def _run_python(op, r, K, u, state, t_end, dt, n, every):
    """The Python loop (operators the kernel does not cover, and its check)."""
    adv, outp, final = _stepper(op)
    if not isinstance(state, float):
        state = list(np.asarray(state, dtype=float)) if np.ndim(state) else state
    w = outp(state, u)
    ts, us, ws = [0.0], [u], [w]
    step = 0
    while step < n:
        m = min(CHUNK, n - step)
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
    return np.asarray(ts), np.asarray(us), np.asarray(ws), final(state)
