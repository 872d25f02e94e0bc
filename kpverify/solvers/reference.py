"""Event-driven reference solver for (1/K) u' + H(u) = r(t) with piecewise-linear branches.

Between reversals of u the output is a non-decreasing piecewise-linear function of u (the branch);
on one linear piece the equation is linear and has a closed form through ``Signal.exp_integral``.
Regimes switch at events (a knot of the branch, a turning point of u, a breakpoint of r); turning
points are isolated rigorously from enclosures of r'.  The algorithm, its exclusion test and its
error budget: docs/solvers.md.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.optimize import brentq

from ..errors import ParameterError
from ..operators.program import plays_program
from ..signals.kernels import phi1 as _phi1
from ..signals.program import signal_program
from ..work import (DENSE, DENSE_POINT, PYTHON, PYTHON_DENSE, REFERENCE, REFERENCE_EVAL, WorkCapExceeded, charge,
                    python_dense_units, python_loop_units, remaining)
from .solution import Event, EventList, Solution

EPS = np.finfo(float).eps


def _derivative_bounds(r, a: float, b: float) -> tuple[float, float]:
    """Rigorous enclosure of r' on [a, b]."""
    fn = getattr(r, "derivative_bounds", None)
    if fn is not None:
        lo, hi = fn(a, b)
        return float(lo), float(hi)
    L = float(r.lipschitz_on(a, b))
    return -L, L


def _memo(obj, name: str, make):
    """A value computed once per (immutable) operator or signal, kept in its ``__dict__``."""
    key = "_kp_" + name
    d = getattr(obj, "__dict__", None)
    if d is None:  # pragma: no cover - objects without a __dict__
        return make()
    if key not in d:
        d[key] = make()
    return d[key]


def _put(table: dict, key, value, most: int = 16) -> None:
    """table[key] = value, dropping the oldest entry beyond ``most``."""
    if len(table) >= most:
        table.pop(next(iter(table)))
    table[key] = value


class _SmoothPiece:
    """The nonlinear ODE u' = K (r(t) - phi(u)) on a branch that is not piecewise linear.

    Integrated once over the window with DOP853 (rtol ``RTOL``) and dense output;
    ``lam`` = K Lip(phi) makes the root-isolation bounds of the module docstring
    conservative.
    """

    RTOL = 1e-13

    def __init__(self, r, K, t_a, u_a, branch, t_win):
        self.r, self.K, self.t_a, self.u_a, self.branch = r, K, t_a, u_a, branch
        self.lam = K * branch.lipschitz
        self.s = math.nan
        scale = max(1.0, abs(u_a))
        self.nfev = self._integrate(t_win, self.RTOL * scale)
        self.ng = 0
        self.err = 10 * self.RTOL * scale * max(1.0, K * (t_win - t_a))
        self.t_limit = t_win
        self._t_left = math.nextafter(t_win, -math.inf)

    def _integrate(self, t_win: float, atol: float) -> int:
        """Integrate over [t_a, t_win]; the number of right-hand sides evaluated."""
        from scipy.integrate import solve_ivp

        r, K, branch = self.r, self.K, self.branch
        self.sol = solve_ivp(
            lambda t, y: [K * (float(r(float(t))) - float(branch(float(y[0]))))],
            (self.t_a, t_win), [self.u_a], method="DOP853", rtol=self.RTOL, atol=atol, dense_output=True,
        )
        return int(self.sol.nfev)

    def u(self, t: float) -> float:
        if t <= self.t_a:
            return self.u_a
        return float(self.sol.sol(min(t, self.sol.t[-1]))[0])

    def u_many(self, t: np.ndarray) -> np.ndarray:
        """``u`` at many times (the same interpolant, element by element the same arithmetic)."""
        t = np.asarray(t, dtype=float)
        out = np.full(t.shape, float(self.u_a))
        after = t > self.t_a
        if after.any():
            out[after] = self.sol.sol(np.minimum(t[after], self.sol.t[-1]))[0]
        return out

    def w_of_u(self, u: float) -> float:
        return float(self.branch(u))

    def g(self, t: float, u: float | None = None) -> float:
        self.ng += 1
        if u is None:
            u = self.u(t)
        tr = self._t_left if t >= self.t_limit else t
        return self._e(tr, u)

    def _e(self, tr: float, u: float) -> float:
        """e = r(tr) - phi(u)."""
        return float(self.r(tr)) - self.w_of_u(u)


class _CompiledSmoothPiece(_SmoothPiece):
    """``_SmoothPiece`` with its DOP853 integration, interpolant and e = r - phi compiled (``smooth_kernel``).

    For operators the forward Euler's kernel covers (plays of piecewise-linear, tanh and logistic curves)
    on signals with a ``SignalProgram``; the branch is the clamp of the phase-start ``state``.
    """

    #: most DOP853 steps of one piece (a smooth right-hand side at rtol 1e-13 takes tens)
    MAX_STEPS = 1_000_000

    def __init__(self, r, K, t_a, u_a, branch, t_win, sig, plan, state):
        from . import smooth_kernel as sk

        self._sk = sk
        self._plan = (np.array(np.atleast_1d(np.asarray(state, dtype=float)), dtype=float), plan["scalar"],
                      plan["weights"], plan["c0"], plan["k"], plan["kinds"], plan["par"], plan["xs"], plan["ys"],
                      plan["sl"], plan["lo"], plan["hi"], plan["ls"], plan["rs"])
        self._sig = sig.arrays
        super().__init__(r, K, t_a, u_a, branch, t_win)

    def _integrate(self, t_win: float, atol: float) -> int:
        sk = self._sk
        status, self.ts, self.yo, self.F, nfev = sk.integrate(
            float(self.t_a), float(self.u_a), float(t_win), self.RTOL, atol, self.MAX_STEPS, *sk.COEFFICIENTS,
            float(self.K), *self._sig, *self._plan)
        if status != sk.FINISHED or self.ts.size < 2:
            why = "a step below the float spacing" if status == sk.TOO_SMALL_STEP else f"{self.MAX_STEPS} steps"
            raise ParameterError("t_end", f"a horizon the smooth-branch integrator (DOP853) covers: it needed {why} "
                                 f"on [{self.t_a:.6g}, {t_win:.6g}]", t_win)
        self._t_last = float(self.ts[-1])
        return int(nfev)

    def u(self, t: float) -> float:
        if t <= self.t_a:
            return self.u_a
        return float(self._sk.dense(self.ts, self.yo, self.F, min(t, self._t_last)))

    def u_many(self, t: np.ndarray) -> np.ndarray:
        t = np.ascontiguousarray(t, dtype=float)
        out = self._sk.dense_many(self.ts, self.yo, self.F, float(self.t_a), float(self.u_a), self._t_last, t.ravel())
        return out.reshape(t.shape)

    def w_of_u(self, u: float) -> float:
        return float(self._sk.branch_value(float(u), *self._plan))

    def w_many(self, u: np.ndarray) -> np.ndarray:
        return self._sk.branch_many(np.ascontiguousarray(u, dtype=float), *self._plan)

    def _e(self, tr: float, u: float) -> float:
        return float(self._sk.gap(float(tr), float(u), *self._sig, *self._plan))


class _Piece:
    """The linear ODE on one piece of the branch, started at (t_a, u_a, w_a)."""

    __slots__ = ("r", "K", "t_a", "u_a", "w_a", "s", "lam", "nfev", "ng", "t_limit", "_t_left")

    def __init__(self, r, K, t_a, u_a, w_a, s, t_limit=math.inf):
        self.r, self.K, self.t_a, self.u_a, self.w_a, self.s = r, K, t_a, u_a, w_a, s
        self.lam = K * s
        self.nfev = 0
        self.ng = 0
        # r is evaluated as its left limit at the window end (a jump of r there must not mask a turn)
        self.t_limit = t_limit
        self._t_left = math.nextafter(t_limit, -math.inf) if math.isfinite(t_limit) else t_limit

    def u(self, t: float) -> float:
        dt = t - self.t_a
        if dt <= 0.0:
            return self.u_a
        self.nfev += 1
        E = self.r.exp_integral(self.t_a, t, self.lam)
        return self.u_a + self.K * (E - self.w_a * _phi1(self.lam, dt))

    def w_of_u(self, u: float) -> float:
        return self.w_a + self.s * (u - self.u_a)

    def g(self, t: float, u: float | None = None) -> float:
        self.ng += 1
        if u is None:
            u = self.u(t)
        tr = self._t_left if t >= self.t_limit else t
        return float(self.r(tr)) - self.w_of_u(u)


def _next_knot(X: np.ndarray, u: float, d: int) -> tuple[int, float]:
    """(j, x): the piece j of the sorted knots X that u enters moving in direction d, and its end x beyond u (+-inf
    past the last knot)."""
    if d > 0:
        j = int(np.searchsorted(X, u, side="right"))
        return j, (X[j] if j < X.size else math.inf)
    j = int(np.searchsorted(X, u, side="left"))
    return j, (X[j - 1] if j > 0 else -math.inf)


def _tau_forward(dg: float, B: float, lam: float, tol: float) -> float:
    """Time before d*g, starting at dg >= -tol, can fall below -tol (rigorous lower bound)."""
    m = dg + tol
    if m <= 0:
        return 0.0
    if B <= 0:
        return math.inf
    if lam == 0.0:
        return m / B
    # dg e^{-lam t} - (B/lam)(1 - e^{-lam t}) = -tol  ->  e^{-lam t} = (B/lam - tol)/(dg + B/lam)
    num = B / lam - tol
    if num <= 0:
        return math.inf
    return math.log((dg + B / lam) / num) / lam


def _tau_backward(dg: float, B: float, lam: float, tol: float) -> float:
    m = dg + tol
    if m <= 0:
        return 0.0
    denom = B + lam * tol
    return math.inf if denom <= 0 else m / denom


class ReferenceSolver:
    """Event-driven closed-form solver; see the module docstring.  Use ``kpverify.solve``."""

    #: bisection evaluations allowed per integration chunk before leaves are accepted with a budget
    MAX_ISOLATION_EVALS = 400
    #: most events of one solve: 5e6 for the compiled loop (~10 s at ~2 us an event), 2e5 for the Python
    #: loop (~40-100 s at 200-500 us an event); docs/errors.md, "Limits"
    MAX_EVENTS = 5_000_000
    MAX_EVENTS_PYTHON = 200_000

    def __init__(self, op, r, K: float, h_min_rel: float = 1e-10, max_events: int | None = None,
                 compiled: bool = True):
        self.op, self.r, self.K = op, r, K
        self.compiled = compiled
        self.h_min_rel = h_min_rel
        self.max_events = self.MAX_EVENTS if max_events is None else int(max_events)
        self.lipschitz = _memo(op, "lipschitz", lambda: op.lipschitz)
        self.err = 0.0
        self.nfev = 0
        self.nbounds = 0
        # what the Python loop's work units count (``work_counts``; kpverify.work.python_loop_units)
        self.counts = {"events": 0, "smooth_pieces": 0, "smooth_rhs": 0, "g": 0, "smooth_pieces_compiled": 0,
                       "smooth_rhs_compiled": 0, "g_compiled": 0}
        self._smooth_kernel = False  # (SignalProgram, Euler plan) of compiled smooth pieces, None, or not yet known
        self.elements = max(1, len(getattr(op, "elements", ())))
        self.segments: list[tuple] = []  # (t_a, t_b, u_a, w_a, s)
        self.events: list[Event] = []
        self.max_flat_time = 0.0
        self._flat_since: float | None = None

    def _dbounds(self, a: float, b: float) -> tuple[float, float]:
        self.nbounds += 1
        return _derivative_bounds(self.r, a, b)

    def work_counts(self) -> dict:
        """The Python loop's counts so far: events, smooth pieces and their right-hand sides, evaluations of
        e = r - w, closed-form evaluations on linear pieces, enclosures of r' (and the operator's elements)."""
        # every evaluation not on a smooth piece is a closed form on a linear one
        c = self.counts
        return dict(c, linear_evals=self.nfev - c["smooth_rhs"] - c["smooth_rhs_compiled"], bounds=self.nbounds,
                    elements=self.elements)

    def _smooth_piece(self, t, u, branch, t_win, state):
        """The piece on a smooth branch: compiled where the signal and the operator have compiled forms (and
        ``compiled``), else scipy's DOP853 (the Python loop's independent check keeps ``compiled=False``)."""
        if self._smooth_kernel is False:
            self._smooth_kernel = None
            sig = signal_program(self.r) if self.compiled else None
            if sig is not None:
                from .euler import kernel_plan

                plan = _memo(self.op, "euler_plan", lambda: kernel_plan(self.op))
                self._smooth_kernel = None if plan is None else (sig, plan)
        if self._smooth_kernel is None:
            return _SmoothPiece(self.r, self.K, t, u, branch, t_win)
        sig, plan = self._smooth_kernel
        return _CompiledSmoothPiece(self.r, self.K, t, u, branch, t_win, sig, plan, state)

    def _python_work(self) -> float:
        """Work units of the Python loop so far (``kpverify.work.python_loop_units``)."""
        return python_loop_units(self.work_counts(), self.r)

    # --- root isolation ------------------------------------------------
    def _excluded(self, piece, d, a, b, ga, gb, tol):
        """True when d*g >= -tol on all of [a, b] is guaranteed (see module docstring)."""
        if d * gb < -tol:
            return False
        lo, hi = self._dbounds(a, b)
        # (d g)' = d r' - lambda (d g): adverse part max(-d r', 0), favourable part max(d r', 0)
        B_adv = max(-lo, 0.0) if d > 0 else max(hi, 0.0)
        B_fav = max(hi, 0.0) if d > 0 else max(-lo, 0.0)
        lam = piece.lam
        return _tau_forward(d * ga, B_adv, lam, tol) + _tau_backward(d * gb, B_fav, lam, tol) >= (b - a)

    def _first_turn(self, piece, d, a, b, ga, gb, tol, h_min, depth=0):
        """First time in (a, b] where d*g < -tol, or None (bisection, left first)."""
        if self._excluded(piece, d, a, b, ga, gb, tol):
            return None
        self._isolation_evals += 1
        if self._isolation_evals > self.MAX_ISOLATION_EVALS:
            # the bounds cannot separate g from 0 here (g stays tiny against B/lambda): accept the
            # interval as a leaf and budget a possibly missed dip over its whole length
            h_min = max(h_min, b - a)
        if d * gb < -tol and b - a > h_min:
            # a sign change inside: take Brent's root t* and prove it is the first (no dip on [a, t*]);
            # only when that fails, bisect (docs/solvers.md)
            t_star, t_before = self._refine_turn(piece, d, a, b, tol, both=True)
            if t_star <= a or self._excluded(piece, d, a, t_before, ga, piece.g(t_before), tol):
                return t_star
        if b - a <= h_min:
            if d * gb < -tol:
                return self._refine_turn(piece, d, a, b, tol)
            lo, hi = self._dbounds(a, b)
            B = max(abs(lo), abs(hi))
            self.err += self.K * self.lipschitz * B * (b - a) ** 2
            return None
        m = 0.5 * (a + b)
        gm = piece.g(m)
        left = self._first_turn(piece, d, a, m, ga, gm, tol, h_min, depth + 1)
        if left is not None:
            return left
        return self._first_turn(piece, d, m, b, gm, gb, tol, h_min, depth + 1)

    def _crossing(self, piece, a, b, x_end):
        """The time in [a, b] where the (monotone) u reaches x_end."""
        f = lambda tt: piece.u(tt) - x_end  # noqa: E731
        return brentq(f, a, b, xtol=4 * EPS * max(1.0, b), rtol=4 * EPS)

    def _refine_turn(self, piece, d, a, b, tol, both=False):
        """The turn in (a, b]: Brent's root, reported on the side where d g <= 0; with ``both``, also the
        point just before it (d g >= 0 there) that the first-turn proof checks up to."""
        f = lambda t: d * piece.g(t)  # noqa: E731
        fa = f(a)
        if fa <= 0:
            return (a, a) if both else a
        xtol = 4 * EPS * max(1.0, abs(b))
        t = t_before = brentq(f, a, b, xtol=xtol, rtol=4 * EPS, maxiter=200)
        if f(t) > 0:
            # Brent may stop on the side where e has not changed sign yet; the turn is reported on the side
            # where it has (the other end of its last bracket), else the next phase turns again at once
            t2 = min(b, t + 2 * (xtol + 4 * EPS * abs(t)))
            if f(t2) <= 0:
                t = t2
        return (t, t_before) if both else t

    # --- main loop -----------------------------------------------------
    def run(self, u0: float, state0, t_end: float) -> Solution:
        if self.compiled:
            sig, plays = signal_program(self.r), plays_program(self.op)
            if sig is not None and plays is not None:
                return self._run_compiled(sig, plays, u0, state0, t_end)
        if self.max_events > self.MAX_EVENTS_PYTHON:
            self.max_events = self.MAX_EVENTS_PYTHON
        return self._run_python(u0, state0, t_end)

    def _run_compiled(self, sig, plays, u0, state0, t_end: float) -> Solution:
        """The event loop in compiled code (``event_loop.run``): same algorithm, events and budget.

        The operator's initial state (for ``state0`` None) and r's windows are memoised on the immutable
        operator and signal, e = r(t) - w and max |u| come from the kernel: ~10 us of Python a solve."""
        from . import event_loop

        op, K = self.op, self.K
        u0 = float(u0)
        if state0 is None:
            table = _memo(op, "compiled_initial", dict)
            key = (u0, math.copysign(1.0, u0))
            hit = table.get(key)
            if hit is None:
                hit = self._initial_arrays(u0, None)
                _put(table, key, hit)
            states0, w0 = hit
        else:
            states0, w0 = self._initial_arrays(u0, state0)
        arrays = _memo(self.r, "windows_array", dict)
        windows = arrays.get(t_end)
        if windows is None:
            windows = np.asarray(self._windows(t_end), dtype=float)
            _put(arrays, t_end, windows)
        room = remaining()
        max_evals = -1 if not math.isfinite(room) else max(0, int(room / REFERENCE_EVAL))
        program = sig.arrays
        weights, slope, x, y, off, n, ls, rs = plays.arrays
        (status, t_arr, u_arr, w_arr, e_arr, u_max, segs, evs, states, budget, max_flat,
         nfev) = event_loop.run(program, windows, weights, slope, x, y, off, n, ls, rs, float(K), float(self.lipschitz),
                                u0, w0, states0, float(t_end), self.h_min_rel, self.max_events, max_evals)
        if status == event_loop.TOO_MANY_EVENTS:
            raise ParameterError("t_end", f"a horizon the solver covers within {self.max_events} events", t_end)
        charge(REFERENCE_EVAL * nfev, REFERENCE)  # raises WorkCapExceeded past an active meter's cap
        if status == event_loop.WORK_CAP:
            raise WorkCapExceeded(f"the reference solver reached the per-case work cap after {nfev} evaluations "
                                  f"(t = {float(t_arr[-1]):.6g} of t_end = {t_end:g})")
        amplification = 1.0 + K * self.lipschitz * max_flat
        err = 10.0 * amplification * budget + 1e-15 * max(1.0, u_max)

        def dense(times):
            times = np.ascontiguousarray(times, dtype=float)
            if segs.shape[0] == 0:
                return np.full(times.shape, u0), np.full(times.shape, w0)
            u, w = event_loop.dense(program, segs, float(K), times.ravel())
            return u.reshape(times.shape), w.reshape(times.shape)

        return Solution(
            t=t_arr, u=u_arr, w=w_arr, e=e_arr, method="reference", K=K, error_estimate=err, error_kind="budget",
            final_state=float(states[0]) if plays.scalar else states, events=EventList(evs), nfev=int(nfev),
            initial_state=float(states0[0]) if plays.scalar else states0.copy(),
            _dense=dense, dense_cost=DENSE_POINT, dense_kind=DENSE,
        )

    def _initial_arrays(self, u0: float, state0):
        """(states as a float array, w0): the operator's initial state for the compiled loop."""
        state = self.op.initial_state(u0, state0)
        return np.array(np.atleast_1d(np.asarray(state, dtype=float)), dtype=float), float(self.op.output(state, u0))

    def _run_python(self, u0: float, state0, t_end: float) -> Solution:
        """The event loop in Python: operators or signals without a compiled form (smooth or callable
        curves, the stop, SaturatingBurst, CallableSignal); also the tests' independent check."""
        op, r, K = self.op, self.r, self.K
        state = op.initial_state(u0, state0)
        start = state.copy() if isinstance(state, np.ndarray) else state
        t, u = 0.0, float(u0)
        w = op.output(state, u)
        windows = self._windows(t_end)
        h_min = self.h_min_rel * max(1.0, t_end)
        ts, us, ws = [t], [u], [w]
        wi = 0
        phase = None  # (d, state at phase start, u at phase start, branch)
        h = t_end / 64.0
        n_events = self.counts["events"] = 0
        room = remaining()
        while t < t_end:
            while windows[wi + 1] <= t:
                wi += 1
            t_win = windows[wi + 1]
            rt = float(r(t))
            tol = 64 * EPS * max(1.0, abs(rt), abs(w))
            if phase is None:
                d = self._direction(t, t_win, rt - w, tol)
                if d == 0:  # e = 0 and r constant up to the window end: u rests exactly
                    self._record(t, t_win, u, w, 0.0)
                    self.events.append(Event(t, "rest", u, w))
                    t = t_win
                    ts.append(t), us.append(u), ws.append(w)
                    continue
                branch = op.branch(state, u, d)
                phase = (d, state, u, branch, t)
            d, state_s, u_s, branch, t_phase = phase
            if getattr(branch, "is_piecewise_linear", False):
                _, slopes = branch.segments()
                j, x_end = _next_knot(branch.x, u, d)
                s = float(slopes[j])
                piece = _Piece(r, K, t, u, w, s, t_limit=t_win)
            else:
                # a kink of the branch (a curve's knot, or where an element's clamp switches) ends the piece: DOP853
                # starts afresh there, so its error control never integrates across a jump of phi'
                _, x_end = _next_knot(_memo(branch, "kinks", lambda: np.asarray(branch.breakpoints, dtype=float)), u, d)
                piece = self._smooth_piece(t, u, branch, t_win, state_s)
                s = math.nan
                self.err += piece.err
            event, t_new, u_new = self._integrate_piece(piece, d, t, rt - w, t_win, x_end, tol, h_min, h)
            h = max(self._last_h, h_min)
            if event == "turn" and t_new - t_phase <= h_min:
                # degenerate point (e ~ 0 and r' ~ 0): rest for h_min, budget the error
                t_new = min(t + h_min, t_win)
                u_new = u
                lo, hi = self._dbounds(t, t_new)
                G = tol + max(abs(lo), abs(hi)) * (t_new - t)
                self.err += K * G * (t_new - t) * (1.0 + self.lipschitz)
                event = "rest"
                s = 0.0
            w_new = piece.w_of_u(u_new) if event != "rest" else w
            self.err += 8 * EPS * (abs(u) + abs(u_new) + abs(w) * (t_new - t) * K + abs(w_new))
            self.nfev += piece.nfev
            c = self.counts
            if isinstance(piece, _CompiledSmoothPiece):
                c["g_compiled"] += piece.ng
                c["smooth_pieces_compiled"] += 1
                c["smooth_rhs_compiled"] += piece.nfev
            else:
                c["g"] += piece.ng
                if isinstance(piece, _SmoothPiece):
                    c["smooth_pieces"] += 1
                    c["smooth_rhs"] += piece.nfev
            self._record(t, t_new, u, w, s, piece)
            t, u, w = t_new, u_new, w_new
            ts.append(t), us.append(u), ws.append(w)
            if event in ("turn", "rest"):
                state = op.advance(state_s, u_s, u)
                phase = None
                self.events.append(Event(t, event, u, w))
            elif event == "piece":
                self.events.append(Event(t, "piece", u, w))
                if t >= t_win and t < t_end:  # the knot is crossed exactly at a breakpoint of r: it is one too
                    self.events.append(Event(t, "signal", u, w))
                    state = op.advance(state_s, u_s, u)
                    phase = None
            elif t < t_end:
                self.events.append(Event(t, "signal", u, w))
                # a jump of r may reverse the motion: restart the phase from the exact state
                state = op.advance(state_s, u_s, u)
                phase = None
            n_events = self.counts["events"] = n_events + 1
            if n_events > self.max_events:
                raise ParameterError("t_end", f"a horizon the solver covers within {self.max_events} events", t_end)
            if self._python_work() > room:
                charge(self._python_work(), PYTHON)
                raise WorkCapExceeded(f"the reference solver reached the per-case work cap after {self.nfev} "
                                      f"evaluations (t = {t:.6g} of t_end = {t_end:g})")
        charge(self._python_work(), PYTHON)
        if phase is not None:
            state = op.advance(phase[1], phase[2], u)
        t_arr, u_arr, w_arr = np.asarray(ts), np.asarray(us), np.asarray(ws)
        e_arr = np.asarray(r(t_arr)) - w_arr
        self._close_flat(t)
        amplification = 1.0 + K * self.lipschitz * self.max_flat_time
        err = 10.0 * amplification * self.err + 1e-15 * max(1.0, float(np.max(np.abs(u_arr))))
        return Solution(
            t=t_arr, u=u_arr, w=w_arr, e=e_arr, method="reference", K=K, error_estimate=err, error_kind="budget",
            final_state=state, initial_state=start, events=self.events, nfev=self.nfev, _dense=self._dense,
            dense_cost=self._dense_units, dense_kind=PYTHON_DENSE, work_counts=self.work_counts(),
        )

    def _integrate_piece(self, piece, d, t, g, t_win, x_end, tol, h_min, h):
        """Advance on one piece; return (event, t_event, u_event), event in turn/piece/signal."""
        a, ga = t, g
        hh = min(max(h, h_min), t_win - a)
        while True:
            self._isolation_evals = 0
            b = min(a + hh, t_win)
            ub = piece.u(b)
            gb = piece.g(b, ub)
            t_turn = self._first_turn(piece, d, a, b, ga, gb, tol, h_min)
            t_stop = b if t_turn is None else t_turn
            u_stop = ub if t_turn is None else piece.u(t_stop)
            if d * (u_stop - x_end) >= 0:
                t_c = self._crossing(piece, a, t_stop, x_end)
                self.err += self.K * abs(piece.g(t_c, x_end)) * 8 * EPS * max(1.0, t_c)
                self._last_h = hh
                return "piece", t_c, float(x_end)
            if t_turn is not None:
                self._last_h = hh
                return "turn", t_turn, u_stop
            if b >= t_win:
                self._last_h = hh
                return "signal", t_win, ub
            a, ga = b, gb
            hh *= 2.0

    def _direction(self, t: float, t_win: float, g: float, tol: float) -> int:
        if g > tol:
            return 1
        if g < -tol:
            return -1
        lo, hi = self._dbounds(t, t_win)
        if lo == 0.0 and hi == 0.0:
            return 0
        dr = float(self.r.derivative(t))
        if dr > 0:
            return 1
        if dr < 0:
            return -1
        # r' = 0 at t: look a little ahead
        for k in range(1, 60):
            tt = min(t + (t_win - t) * 2.0 ** (-60 + k), t_win)
            dv = float(self.r(tt)) - float(self.r(t))
            if dv > 0:
                return 1
            if dv < 0:
                return -1
        return 0

    def _windows(self, t_end: float) -> list[float]:
        """[0, breakpoints and monotonicity breaks of r in (0, t_end), t_end, inf] (memoised on r)."""
        table = _memo(self.r, "windows", dict)
        hit = table.get(t_end)
        if hit is None:
            hit = self._windows_of(t_end)
            _put(table, t_end, hit)
        return hit

    def _windows_of(self, t_end: float) -> list[float]:
        bps = np.asarray(self.r.breakpoints(0.0, t_end), dtype=float)
        ext = getattr(self.r, "monotonicity_breaks", None)
        extra = np.asarray(ext(0.0, t_end), dtype=float) if ext is not None else np.empty(0)
        pts = np.union1d(np.concatenate([bps, extra]), [0.0, t_end])
        pts = pts[(pts >= 0) & (pts <= t_end)]
        return [float(p) for p in pts] + [math.inf]

    def _record(self, t_a, t_b, u_a, w_a, s, piece=None):
        if t_b > t_a:
            self.segments.append((t_a, t_b, u_a, w_a, s, piece if isinstance(piece, _SmoothPiece) else None))
            if s == 0.0:
                if self._flat_since is None:
                    self._flat_since = t_a
            else:
                self._close_flat(t_a)

    def _close_flat(self, t):
        if self._flat_since is not None:
            self.max_flat_time = max(self.max_flat_time, t - self._flat_since)
            self._flat_since = None

    def _dense_units(self, times: np.ndarray) -> float:
        """Work units of ``_dense`` at ``times``: a closed form per point on a linear piece, the interpolant on a
        smooth one (``work.python_dense_units``)."""
        seg = self.segments
        if not seg or times.size == 0:
            return 0.0
        kind = _memo(self, "smooth_segments", lambda: np.asarray(
            [0 if s[5] is None else (2 if isinstance(s[5], _CompiledSmoothPiece) else 1) for s in seg]))
        starts = _memo(self, "segment_starts", lambda: np.asarray([s[0] for s in seg]))
        idx = np.clip(np.searchsorted(starts, times.ravel(), side="right") - 1, 0, len(seg) - 1)
        n_smooth, n_compiled = int(np.count_nonzero(kind[idx] == 1)), int(np.count_nonzero(kind[idx] == 2))
        return python_dense_units(times.size - n_smooth - n_compiled, n_smooth, self.r, n_compiled)

    def _dense(self, times: np.ndarray):
        seg = self.segments
        if not seg:
            u0 = self.events[0].u if self.events else 0.0
            return np.full(times.shape, u0), np.full(times.shape, 0.0)
        starts = _memo(self, "segment_starts", lambda: np.asarray([s[0] for s in seg]))
        idx = np.clip(np.searchsorted(starts, times, side="right") - 1, 0, len(seg) - 1)
        u_out = np.empty(times.shape)
        w_out = np.empty(times.shape)
        flat_t, flat_i = times.ravel(), idx.ravel()
        if flat_t.size == 0:
            return u_out, w_out
        order = np.argsort(flat_i, kind="stable")
        for at in np.split(order, np.flatnonzero(np.diff(flat_i[order])) + 1):  # the times of one piece
            t_a, t_b, u_a, w_a, s, smooth = seg[flat_i[at[0]]]
            if isinstance(smooth, _CompiledSmoothPiece):  # interpolant and branch compiled, all its times at once
                uu = smooth.u_many(np.minimum(flat_t[at], t_b))
                u_out.flat[at] = uu
                w_out.flat[at] = smooth.w_many(uu)
                continue
            if smooth is not None:  # its DOP853 interpolant at all its times at once
                p, uu = smooth, smooth.u_many(np.minimum(flat_t[at], t_b)).tolist()
            else:
                p = _Piece(self.r, self.K, t_a, u_a, w_a, s)
                uu = [p.u(min(flat_t[k], t_b)) for k in at]
            for k, u in zip(at, uu):
                u_out.flat[k] = u
                w_out.flat[k] = p.w_of_u(u)
        return u_out, w_out
