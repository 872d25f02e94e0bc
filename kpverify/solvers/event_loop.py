"""The reference solver's event loop, compiled (numba): the algorithm of ``reference.py`` and
docs/solvers.md, step for step, on a ``SignalProgram`` and a ``PlaysProgram``.

One linear piece of the branch at a time: u has the closed form
u(t) = u_a + K (E(t_a, t; lam) - w_a phi1(lam, t - t_a)), lam = K s; turning points are isolated by
bisection with the rigorous exclusion test, then Brent's method (scipy's brentq, ported);
branch knots are crossed exactly.  The branch is never built: each element of the sum of plays
keeps its own mode (engaged on its curve, or waiting at its level w_i) and its next kink, so a
turn costs O(m) and knots of the curve the motion does not follow are no events.
Every closed-form evaluation is used once: a chunk end's u and g serve the turn search, Brent's
brackets (the iterates of scipy's brentq, started from the values already known) and the next
chunk, and Brent returns u and g at its root.  The arrays go down the loop as reference-count-free
``borrowed`` views.  Imported lazily by ``reference.py``; numba compiles on first use and caches
its kernels (``kpverify.jitcache``).
"""

from __future__ import annotations

import math

import numpy as np

from ..jitcache import njit

from ..signals.jit import phi1 as _phi1
from ..signals.jit import r_dbounds, r_deriv, r_eval, r_exp_integral, r_exp_integral_value
from . import reference
from .views import borrowed  # numba's atomic incref/decref of the arrays passed down took half the loop's time


#: one source with the Python loop: its plain-float helpers, compiled as they are
_tau_forward = njit(cache=True)(reference._tau_forward)
_tau_backward = njit(cache=True)(reference._tau_backward)

EPS = 2.220446049250313e-16
TINY = 2.2250738585072014e-308
MAX_ISOLATION_EVALS = 400

# event codes (Event.kind: kpverify.solvers.solution)
TURN, PIECE, SIGNAL, REST = 0, 1, 2, 3
#: status codes of ``run``
OK, TOO_MANY_EVENTS, WORK_CAP = 0, 1, 2


# --- curves: knots x[o:o+n], values y[o:o+n], end slopes ls, rs ---------------------------------
@njit(cache=True)
def c_eval(x, y, o, n, ls, rs, v):
    if v < x[o]:
        return y[o] + ls * (v - x[o]) if ls != 0.0 else y[o]
    last = o + n - 1
    if v >= x[last]:
        return y[last] + rs * (v - x[last]) if rs != 0.0 else y[last]
    j = o + np.searchsorted(x[o:o + n], v, side="right") - 1
    if x[j] == v:
        return y[j]
    return (y[j + 1] - y[j]) / (x[j + 1] - x[j]) * (v - x[j]) + y[j]


@njit(cache=True)
def c_slope_right(x, y, o, n, ls, rs, v):
    """The curve's slope on (v, v + dv)."""
    j = np.searchsorted(x[o:o + n], v, side="right") - 1
    if j < 0:
        return ls
    if j >= n - 1:
        return rs
    return (y[o + j + 1] - y[o + j]) / (x[o + j + 1] - x[o + j])


@njit(cache=True)
def c_next_knot(x, o, n, v):
    """The first knot strictly above v (inf if none)."""
    j = np.searchsorted(x[o:o + n], v, side="right")
    return x[o + j] if j < n else np.inf


@njit(cache=True)
def c_first_reach(x, y, o, n, ls, rs, level):
    """The smallest v with c(v) >= level (PiecewiseLinear._first_reach), inf when never."""
    last = o + n - 1
    if level < y[o]:
        return x[o] + (level - y[o]) / ls if ls > 0.0 else -np.inf
    if level > y[last]:
        return x[last] + (level - y[last]) / rs if rs > 0.0 else np.inf
    i = np.searchsorted(y[o:o + n], level, side="left")
    if i == 0:
        return x[o]
    x0, x1, y0, y1 = x[o + i - 1], x[o + i], y[o + i - 1], y[o + i]
    num = (level - y0) * (x1 - x0)
    if num < TINY:
        return x0 + (level - y0) / (y1 - y0) * (x1 - x0)
    return x0 + num / (y1 - y0)


@njit(cache=True)
def advance_states(states, u, x, y, off, n, ls, rs, out):
    """out_i = clamp(w_i, gamma_r,i(u), gamma_l,i(u)): the exact state after a monotone move to u."""
    for i in range(states.size):
        cu, cd = 2 * i, 2 * i + 1
        lo = c_eval(x, y, off[cu], n[cu], ls[cu], rs[cu], u)
        hi = -c_eval(x, y, off[cd], n[cd], ls[cd], rs[cd], -u)
        v = states[i]
        out[i] = lo if v < lo else (hi if v > hi else v)


# --- one linear piece ---------------------------------------------------------------------------
@njit(cache=True)
def piece_u(sig, P, t, cnt):
    """u(t) on the piece P = (t_a, u_a, w_a, s, lam, K, t_limit, t_left)."""
    codes, offs, sizes, data = sig
    dt = t - P[0]
    if dt <= 0.0:
        return P[1]
    cnt[0] += 1
    E = r_exp_integral(codes, offs, sizes, data, P[0], t, P[4])
    return P[1] + P[5] * (E - P[2] * _phi1(P[4], dt))


@njit(cache=True)
def piece_ug(sig, P, t, cnt):
    """(u(t), g(t)) on the piece, sharing the signal's work at t (one evaluation)."""
    codes, offs, sizes, data = sig
    dt = t - P[0]
    if dt <= 0.0:
        return P[1], piece_g(sig, P, t, P[1])
    cnt[0] += 1
    E, rt = r_exp_integral_value(codes, offs, sizes, data, P[0], t, P[4])
    u = P[1] + P[5] * (E - P[2] * _phi1(P[4], dt))
    if t >= P[6]:
        rt = r_eval(codes, offs, sizes, data, P[7])
    return u, rt - (P[2] + P[3] * (u - P[1]))


@njit(cache=True)
def piece_g(sig, P, t, u):
    codes, offs, sizes, data = sig
    tr = P[7] if t >= P[6] else t
    return r_eval(codes, offs, sizes, data, tr) - (P[2] + P[3] * (u - P[1]))


@njit(cache=True)
def _excluded(sig, P, d, a, b, ga, gb, tol):
    """True when d g >= -tol on all of [a, b] is guaranteed (reference.py, ``_excluded``)."""
    if d * gb < -tol:
        return False
    codes, offs, sizes, data = sig
    lo, hi = r_dbounds(codes, offs, sizes, data, a, b)
    B_adv = max(-lo, 0.0) if d > 0 else max(hi, 0.0)
    B_fav = max(hi, 0.0) if d > 0 else max(-lo, 0.0)
    return _tau_forward(d * ga, B_adv, P[4], tol) + _tau_backward(d * gb, B_fav, P[4], tol) >= (b - a)


@njit(cache=True)
def _f(sig, P, mode, d, x_end, t, cnt):
    """(f(t), u(t)): f = u - x_end (mode 0) or d g (mode 1)."""
    if mode == 0:
        u = piece_u(sig, P, t, cnt)
        return u - x_end, u
    u, g = piece_ug(sig, P, t, cnt)
    return d * g, u


@njit(cache=True)
def brentq(sig, P, mode, d, x_end, xa, xb, fa, fb, ua, ub, xtol, rtol, maxiter, cnt):
    """scipy.optimize.brentq (Zeros/brentq.c) on f = u - x_end (mode 0) or d g (mode 1), started from the
    values fa = f(xa), fb = f(xb) the caller has (u there: ua, ub, nan when not known).  Returns (the root
    x, f(x), u(x)): the caller needs no evaluation at x again."""
    xpre, xcur = xa, xb
    xblk, fblk, spre, scur = 0.0, 0.0, 0.0, 0.0
    fpre, fcur = fa, fb
    upre, ucur, ublk = ua, ub, np.nan
    if fpre == 0.0:
        return xpre, fpre, upre
    if fcur == 0.0:
        return xcur, fcur, ucur
    for _ in range(maxiter):
        if fpre != 0.0 and fcur != 0.0 and ((fpre < 0.0) != (fcur < 0.0)):
            xblk, fblk, ublk = xpre, fpre, upre
            spre = scur = xcur - xpre
        if abs(fblk) < abs(fcur):
            xpre, xcur, xblk = xcur, xblk, xcur
            fpre, fcur, fblk = fcur, fblk, fcur
            upre, ucur, ublk = ucur, ublk, ucur
        delta = (xtol + rtol * abs(xcur)) / 2
        sbis = (xblk - xcur) / 2
        if fcur == 0.0 or abs(sbis) < delta:
            return xcur, fcur, ucur
        if abs(spre) > delta and abs(fcur) < abs(fpre):
            if xpre == xblk:
                stry = -fcur * (xcur - xpre) / (fcur - fpre)
            else:
                dpre = (fpre - fcur) / (xpre - xcur)
                dblk = (fblk - fcur) / (xblk - xcur)
                stry = -fcur * (fblk * dblk - fpre * dpre) / (dblk * dpre * (fblk - fpre))
            if 2 * abs(stry) < min(abs(spre), 3 * abs(sbis) - delta):
                spre, scur = scur, stry
            else:
                spre, scur = sbis, sbis
        else:
            spre, scur = sbis, sbis
        xpre, fpre, upre = xcur, fcur, ucur
        if abs(scur) > delta:
            xcur += scur
        else:
            xcur += delta if sbis > 0 else -delta
        fcur, ucur = _f(sig, P, mode, d, x_end, xcur, cnt)
    return xcur, fcur, ucur


@njit(cache=True)
def _refine_turn(sig, P, d, a, b, ga, gb, ua, ub, cnt):
    """(the turn in (a, b], the point just before it, g there, u at the turn): Brent's root, reported on the
    side where d g <= 0, and the point where d g >= 0 that the first-turn proof checks up to (reference.py).
    g and u at a and b are the caller's (u: nan when not known)."""
    fa = d * ga
    if fa <= 0:
        return a, a, ga, ua
    xtol = 4 * EPS * max(1.0, abs(b))
    t, ft, ut = brentq(sig, P, 1, d, 0.0, a, b, fa, d * gb, ua, ub, xtol, 4 * EPS, 200, cnt)
    if ft > 0:
        t2 = min(b, t + 2 * (xtol + 4 * EPS * abs(t)))
        u2, g2 = piece_ug(sig, P, t2, cnt)
        if d * g2 <= 0:
            return t2, t, d * ft, u2
    return t, t, d * ft, ut


@njit(cache=True)
def _first_turn(sig, P, d, a, b, ga, gb, ua, ub, tol, h_min, K, lip, cnt, acc, stack):
    """(the first time in (a, b] where d g < -tol, u there), or (nan, nan) (bisection, left half first).

    ``cnt`` = [closed-form evaluations, isolation evaluations of this chunk]; ``acc[0]`` the error budget;
    ``stack`` (256, 6) scratch: a, b, g(a), g(b), u(a), u(b).
    """
    top = 0
    stack[0, 0], stack[0, 1], stack[0, 2], stack[0, 3], stack[0, 4], stack[0, 5] = a, b, ga, gb, ua, ub
    top = 1
    codes, offs, sizes, data = sig
    while top > 0:
        top -= 1
        a, b, ga, gb, ua, ub = stack[top, 0], stack[top, 1], stack[top, 2], stack[top, 3], stack[top, 4], stack[top, 5]
        if _excluded(sig, P, d, a, b, ga, gb, tol):
            continue
        cnt[1] += 1
        hm = h_min
        if cnt[1] > MAX_ISOLATION_EVALS:
            hm = max(hm, b - a)
        if d * gb < -tol and b - a > hm and top < 254:
            # a sign change inside: Brent's root t*, proved first when [a, t*] is excluded; else bisect
            ts, tb, g_tb, u_ts = _refine_turn(sig, P, d, a, b, ga, gb, ua, ub, cnt)
            if ts <= a or _excluded(sig, P, d, a, tb, ga, g_tb, tol):
                return ts, u_ts
        if b - a <= hm or top >= 254:
            if d * gb < -tol:
                ts, tb, g_tb, u_ts = _refine_turn(sig, P, d, a, b, ga, gb, ua, ub, cnt)
                return ts, u_ts
            lo, hi = r_dbounds(codes, offs, sizes, data, a, b)
            B = max(abs(lo), abs(hi))
            acc[0] += K * lip * B * (b - a) ** 2
            continue
        m = 0.5 * (a + b)
        um, gm = piece_ug(sig, P, m, cnt)
        stack[top, 0], stack[top, 1], stack[top, 2], stack[top, 3], stack[top, 4], stack[top, 5] = m, b, gm, gb, um, ub
        stack[top + 1, 0], stack[top + 1, 1], stack[top + 1, 2] = a, m, ga
        stack[top + 1, 3], stack[top + 1, 4], stack[top + 1, 5] = gm, ua, um
        top += 2
    return np.nan, np.nan


@njit(cache=True)
def _integrate_piece(sig, P, d, t, g, t_win, x_end, tol, h_min, h, K, lip, cnt, acc, stack):
    """Advance on one piece: (event, t_event, u_event, last chunk length).  Each chunk end is evaluated
    once: its u and g are passed on to the turn search, Brent's brackets and the next chunk."""
    a, ga, ua = t, g, P[1]
    hh = min(max(h, h_min), t_win - a)
    while True:
        cnt[1] = 0
        b = min(a + hh, t_win)
        ub, gb = piece_ug(sig, P, b, cnt)
        t_turn, u_turn = _first_turn(sig, P, d, a, b, ga, gb, ua, ub, tol, h_min, K, lip, cnt, acc, stack)
        turned = not math.isnan(t_turn)
        t_stop = t_turn if turned else b
        u_stop = ub
        if turned:
            u_stop = u_turn if not math.isnan(u_turn) else piece_u(sig, P, t_stop, cnt)
        if d * (u_stop - x_end) >= 0:
            t_c = brentq(sig, P, 0, d, x_end, a, t_stop, ua - x_end, u_stop - x_end, ua, u_stop,
                         4 * EPS * max(1.0, t_stop), 4 * EPS, 100, cnt)[0]
            acc[0] += K * abs(piece_g(sig, P, t_c, x_end)) * 8 * EPS * max(1.0, t_c)
            return PIECE, t_c, x_end, hh
        if turned:
            return TURN, t_turn, u_stop, hh
        if b >= t_win:
            return SIGNAL, t_win, ub, hh
        a, ga, ua = b, gb, ub
        hh *= 2.0


@njit(cache=True)
def _direction(sig, t, t_win, g, tol):
    codes, offs, sizes, data = sig
    if g > tol:
        return 1
    if g < -tol:
        return -1
    lo, hi = r_dbounds(codes, offs, sizes, data, t, t_win)
    if lo == 0.0 and hi == 0.0:
        return 0
    dr = r_deriv(codes, offs, sizes, data, t)
    if dr > 0:
        return 1
    if dr < 0:
        return -1
    r0 = r_eval(codes, offs, sizes, data, t)
    for k in range(1, 60):
        tt = min(t + (t_win - t) * 2.0 ** (-60 + k), t_win)
        dv = r_eval(codes, offs, sizes, data, tt) - r0
        if dv > 0:
            return 1
        if dv < 0:
            return -1
    return 0


# --- growing output arrays ------------------------------------------------------------------------
@njit(cache=True)
def _grow(a):
    b = np.empty((a.shape[0] * 2, a.shape[1]))
    b[: a.shape[0]] = a
    return b


@njit(cache=True)
def _grow_cols(a):
    b = np.empty((a.shape[0], a.shape[1] * 2))
    b[:, : a.shape[1]] = a
    return b


@njit(cache=True)
def _modes(d, u, states, x, y, off, n, ls, rs, eng, kink, slope):
    """Each element's mode at the start of a monotone move from u in direction d (mirrored coords)."""
    p = d * u
    for i in range(states.size):
        c = 2 * i if d > 0 else 2 * i + 1
        q = d * states[i]
        cv = c_eval(x, y, off[c], n[c], ls[c], rs[c], p)
        k = np.inf
        if cv < q:
            k = c_first_reach(x, y, off[c], n[c], ls[c], rs[c], q)
        if cv >= q or k <= p:
            eng[i] = True
            kink[i] = c_next_knot(x, off[c], n[c], p)
            slope[i] = c_slope_right(x, y, off[c], n[c], ls[c], rs[c], p)
        else:
            eng[i] = False
            kink[i] = k
            slope[i] = 0.0


@njit(cache=True)
def _pass_kinks(d, p, x, y, off, n, ls, rs, eng, kink, slope):
    """Elements whose next kink is at p (reached exactly): engage, or move to the next knot."""
    for i in range(kink.size):
        if kink[i] <= p:
            c = 2 * i if d > 0 else 2 * i + 1
            eng[i] = True
            kink[i] = c_next_knot(x, off[c], n[c], p)
            slope[i] = c_slope_right(x, y, off[c], n[c], ls[c], rs[c], p)


@njit(cache=True)
def run(sig, windows, weights, lin_slope, x, y, off, n, ls, rs, K, lip, u0, w0, states0, t_end, h_min_rel,
        max_events, max_evals):
    """The event loop of ``ReferenceSolver.run``.  Returns (status, t, u, w, e = r(t) - w at the points,
    max |u|, segments (j, 5) t_a/t_b/u_a/w_a/s, events (e, 4) t/kind/u/w, final states, error budget,
    max flat time, evaluations).

    The arrays go down the loop as ``borrowed`` views (made in ``_run``, whose caller holds every array it is
    passed for the whole call)."""
    codes, offs, sizes, data = sig
    m = states0.size
    eng = np.zeros(m, dtype=np.bool_)
    kink = np.empty(m)
    slope = np.empty(m)
    states = states0.copy()
    state_s = states0.copy()
    cnt = np.zeros(2, dtype=np.int64)
    acc = np.zeros(1)
    P = np.empty(8)
    stack = np.empty((256, 6))
    status, pts, segs, evs, max_flat = _run(sig, windows, weights, lin_slope, x, y, off, n, ls, rs, K, lip, u0, w0,
                                            t_end, h_min_rel, max_events, max_evals, eng, kink, slope, states,
                                            state_s, cnt, acc, P, stack)
    return (status, pts[0].copy(), pts[1].copy(), pts[2].copy(), pts[3].copy(), np.max(np.abs(pts[1])), segs, evs,
            states, acc[0], max_flat, cnt[0])


@njit(cache=True)
def _run(sig, windows, weights, lin_slope, x, y, off, n, ls, rs, K, lip, u0, w0, t_end, h_min_rel, max_events,
         max_evals, eng, kink, slope, states, state_s, cnt, acc, P, stack):
    """``run``'s loop; ``states`` holds the initial states and receives the final ones."""
    codes, offs, sizes, data = borrowed(sig[0]), borrowed(sig[1]), borrowed(sig[2]), borrowed(sig[3])
    sig = (codes, offs, sizes, data)
    windows, weights, x, y, off, n, ls, rs = (borrowed(windows), borrowed(weights), borrowed(x), borrowed(y),
                                              borrowed(off), borrowed(n), borrowed(ls), borrowed(rs))
    eng, kink, slope = borrowed(eng), borrowed(kink), borrowed(slope)
    states, state_s = borrowed(states), borrowed(state_s)
    cnt, acc, P, stack = borrowed(cnt), borrowed(acc), borrowed(P), borrowed(stack)
    m = states.size
    pts = np.empty((4, 64))  # t, u, w, e = r(t) - w (filled at the end)
    segs = np.empty((64, 5))
    evs = np.empty((64, 4))
    npt, nseg, nev = 0, 0, 0
    t, u, w = 0.0, u0, w0
    pts[0, 0], pts[1, 0], pts[2, 0] = t, u, w
    npt = 1
    h_min = h_min_rel * max(1.0, t_end)
    wi = 0
    active = False
    d = 0
    u_s = u
    t_phase = 0.0
    h = t_end / 64.0
    n_events = 0
    max_flat = 0.0
    flat_since = np.nan
    status = OK
    while t < t_end:
        while windows[wi + 1] <= t:
            wi += 1
        t_win = windows[wi + 1]
        rt = r_eval(codes, offs, sizes, data, t)
        tol = 64 * EPS * max(1.0, abs(rt), abs(w))
        if not active:
            d = _direction(sig, t, t_win, rt - w, tol)
            if d == 0:  # e = 0 and r constant up to the window end: u rests exactly
                if t_win > t:
                    if nseg == segs.shape[0]:
                        segs = _grow(segs)
                    segs[nseg, 0], segs[nseg, 1], segs[nseg, 2], segs[nseg, 3], segs[nseg, 4] = t, t_win, u, w, 0.0
                    nseg += 1
                    if math.isnan(flat_since):
                        flat_since = t
                if nev == evs.shape[0]:
                    evs = _grow(evs)
                evs[nev, 0], evs[nev, 1], evs[nev, 2], evs[nev, 3] = t, REST, u, w
                nev += 1
                t = t_win
                if npt == pts.shape[1]:
                    pts = _grow_cols(pts)
                pts[0, npt], pts[1, npt], pts[2, npt] = t, u, w
                npt += 1
                continue
            state_s[:] = states
            u_s = u
            t_phase = t
            _modes(d, u, states, x, y, off, n, ls, rs, eng, kink, slope)
            active = True
        s = lin_slope
        kmin = np.inf
        for i in range(m):
            s += weights[i] * slope[i]
            kmin = min(kmin, kink[i])
        x_end = d * kmin
        P[0], P[1], P[2], P[3], P[4], P[5] = t, u, w, s, K * s, K
        P[6] = t_win
        P[7] = np.nextafter(t_win, -np.inf) if math.isfinite(t_win) else t_win
        event, t_new, u_new, last_h = _integrate_piece(sig, P, d, t, rt - w, t_win, x_end, tol, h_min, h, K, lip,
                                                       cnt, acc, stack)
        h = max(last_h, h_min)
        if event == TURN and t_new - t_phase <= h_min:
            # degenerate point (e ~ 0 and r' ~ 0): rest for h_min, budget the error
            t_new = min(t + h_min, t_win)
            u_new = u
            lo, hi = r_dbounds(codes, offs, sizes, data, t, t_new)
            G = tol + max(abs(lo), abs(hi)) * (t_new - t)
            acc[0] += K * G * (t_new - t) * (1.0 + lip)
            event = REST
            s = 0.0
        w_new = (w + s * (u_new - u)) if event != REST else w
        acc[0] += 8 * EPS * (abs(u) + abs(u_new) + abs(w) * (t_new - t) * K + abs(w_new))
        if t_new > t:
            if nseg == segs.shape[0]:
                segs = _grow(segs)
            segs[nseg, 0], segs[nseg, 1], segs[nseg, 2], segs[nseg, 3], segs[nseg, 4] = t, t_new, u, w, s
            nseg += 1
            if s == 0.0:
                if math.isnan(flat_since):
                    flat_since = t
            elif not math.isnan(flat_since):
                max_flat = max(max_flat, t - flat_since)
                flat_since = np.nan
        t, u, w = t_new, u_new, w_new
        if npt == pts.shape[1]:
            pts = _grow_cols(pts)
        pts[0, npt], pts[1, npt], pts[2, npt] = t, u, w
        npt += 1
        kind = -1
        if event == TURN or event == REST:
            advance_states(state_s, u, x, y, off, n, ls, rs, states)
            active = False
            kind = event
        elif event == PIECE:
            kind = PIECE
            _pass_kinks(d, d * u, x, y, off, n, ls, rs, eng, kink, slope)
            if t >= t_win and t < t_end:  # the knot is crossed exactly at a breakpoint of r: it is one too
                if nev == evs.shape[0]:
                    evs = _grow(evs)
                evs[nev, 0], evs[nev, 1], evs[nev, 2], evs[nev, 3] = t, PIECE, u, w
                nev += 1
                kind = SIGNAL
                advance_states(state_s, u, x, y, off, n, ls, rs, states)
                active = False
        elif t < t_end:
            kind = SIGNAL
            advance_states(state_s, u, x, y, off, n, ls, rs, states)  # a jump of r may reverse the motion
            active = False
        if kind >= 0:
            if nev == evs.shape[0]:
                evs = _grow(evs)
            evs[nev, 0], evs[nev, 1], evs[nev, 2], evs[nev, 3] = t, kind, u, w
            nev += 1
        n_events += 1
        if n_events > max_events:
            status = TOO_MANY_EVENTS
            break
        if max_evals >= 0 and cnt[0] > max_evals:
            status = WORK_CAP
            break
    if active:
        advance_states(state_s, u, x, y, off, n, ls, rs, states)
    if not math.isnan(flat_since):
        max_flat = max(max_flat, t - flat_since)
    for i in range(npt):
        pts[3, i] = r_eval(codes, offs, sizes, data, pts[0, i]) - pts[2, i]
    return status, pts[:, :npt], segs[:nseg], evs[:nev], max_flat


@njit(cache=True)
def dense(sig, segs, K, times):
    """(u, w) at each time from the segments' closed forms (``Solution.at``), in one pass."""
    codes, offs, sizes, data = sig
    u_out = np.empty(times.size)
    w_out = np.empty(times.size)
    starts = segs[:, 0].copy()
    _dense(sig, segs, K, times, starts, u_out, w_out)
    return u_out, w_out


@njit(cache=True)
def _dense(sig, segs, K, times, starts, u_out, w_out):
    """``dense``'s loop on ``borrowed`` views (the caller holds the arrays)."""
    codes, offs, sizes, data = borrowed(sig[0]), borrowed(sig[1]), borrowed(sig[2]), borrowed(sig[3])
    segs, times, starts = borrowed(segs), borrowed(times), borrowed(starts)
    u_out, w_out = borrowed(u_out), borrowed(w_out)
    k = segs.shape[0]
    for i in range(times.size):
        tt = times[i]
        j = np.searchsorted(starts, tt, side="right") - 1
        j = min(max(j, 0), k - 1)
        t_a, t_b, u_a, w_a, s = segs[j, 0], segs[j, 1], segs[j, 2], segs[j, 3], segs[j, 4]
        te = min(tt, t_b)
        dt = te - t_a
        if dt <= 0.0:
            uu = u_a
        else:
            lam = K * s
            E = r_exp_integral(codes, offs, sizes, data, t_a, te, lam)
            uu = u_a + K * (E - w_a * _phi1(lam, dt))
        u_out[i] = uu
        w_out[i] = w_a + s * (uu - u_a)
