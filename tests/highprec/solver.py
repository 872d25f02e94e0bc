"""The highprec integrator: ``HighPrecSolver`` and ``solve_highprec`` (the method: README.md here).

Taylor steps on the affine pieces of H, turning points and critical inputs located on the step
polynomial, outputs from the stored step polynomials.
"""

from __future__ import annotations

import bisect
from dataclasses import dataclass, field

import mpmath
import numpy as np

from .precision import DPS, GTOL, ORDER, TFLOOR, TOL, ZERO, horner, horner2, mpf, safe_newton, to_mp
from .operators import operator_model
from .signals import mp_signal

# ----------------------------------------------------------------------------------------------
# the solver
# ----------------------------------------------------------------------------------------------
@dataclass
class HPEvent:
    t: float
    kind: str  # "turn", "piece", "signal", "rest"
    u: float


@dataclass
class HPResult:
    """Values at the requested times (floats) plus their mpmath versions and the events."""

    t: np.ndarray
    u: np.ndarray
    w: np.ndarray  # the operator output H
    W: np.ndarray  # element states, shape (times, m)
    events: list = field(default_factory=list)
    steps: int = 0
    u_mp: list = field(default_factory=list)
    w_mp: list = field(default_factory=list)
    final_W: list = field(default_factory=list)

    def turn_times(self):
        return np.array([e.t for e in self.events if e.kind == "turn"])


class HighPrecSolver:
    """See the module docstring.  ``op_dict``/``sig_dict``: the ``to_dict()`` of an operator and a signal."""

    def __init__(self, op_dict, sig_dict, K, *, order=ORDER, dps=DPS, tol=TOL):
        self.op_dict, self.sig_dict = op_dict, sig_dict
        self.K = to_mp(K)
        self.N = order
        self.dps = dps
        self.tol = mpf(tol)

    # --- operator pieces ------------------------------------------------------------------
    def H(self, u, W):
        return self.off + self.k * u + mpmath.fsum(c * w for c, w in zip(self.c, W))

    def clamp(self, W, u):
        out = []
        for (gl, gr), w in zip(self.els, W):
            lo, hi = gr(u), gl(u)
            out.append(lo if w < lo else (hi if w > hi else w))
        return out

    def _next_critical(self, u, W, d):
        eps = mpf(10) ** (-(self.dps - 8)) * max(1, abs(u))
        best = None
        for (gl, gr), w in zip(self.els, W):
            cands = gl.x + gr.x + gl.level_points(w) + gr.level_points(w)
            for x in cands:
                if d * (x - u) > eps and (best is None or d * (x - best) < 0):
                    best = x
        return best

    def _affine(self, u, crit, W, d):
        """(alpha, beta) with H = alpha + beta v for v between u and crit (exclusive)."""
        um = (u + crit) / 2 if crit is not None else u + d
        alpha, beta = self.off, self.k
        for (gl, gr), w, c in zip(self.els, W, self.c):
            lo, hi = gr(um), gl(um)
            if lo > w:
                s, x0, y0 = gr.segment(um)
            elif hi < w:
                s, x0, y0 = gl.segment(um)
            else:
                s, x0, y0 = ZERO, ZERO, w
            alpha += c * (y0 - s * x0)
            beta += c * s
        return alpha, beta

    def _direction(self, t, u, W):
        g0 = self.r.value(t) - self.H(u, W)
        scale = max(1, abs(g0))
        if abs(g0) > GTOL * scale:
            return 1 if g0 > 0 else -1
        rc = self.r.taylor(t, self.N)
        thr = GTOL * (1 + abs(rc[0]))
        for a in rc[1:]:
            if abs(a) > thr:
                return 1 if a > 0 else -1
        return 0

    def _stepsize(self, uc, u):
        """min(rho TOL^(1/N), ratio / 2) from the last 12 coefficients (see the module docstring).

        rho = min_k (|u_k| / max(1, |u|))^(-1/k) is a geometric envelope of the series (the
        distance to the nearest singularity for the burst's rational term).  ratio =
        (|u_i| / |u_j|)^(1/(j - i)), u_i the largest of u_{N-11..N-6} and u_j the largest of
        u_{N-5..N}, keeps the neglected terms decreasing: an entire series with tiny
        coefficients (a small sine, exp(-lam tau) near an equilibrium) would otherwise get
        a step far beyond its convergence scale.  Maxima over half-windows, not consecutive
        ratios, because series can be (nearly) sparse: t^n / (h^n + t^n) about t = 0 has
        only every n-th coefficient (n <= 6 leaves one in each half), a sine at an extremum
        every other one.
        """
        N = self.N
        scale = max(1, abs(u))
        ks = [k for k in range(max(1, N - 11), N + 1) if uc[k] != 0]
        if not ks:
            return mpmath.inf
        h = min((abs(uc[k]) / scale) ** (-mpf(1) / k) for k in ks) * self.tol ** (mpf(1) / N)
        i = max(range(max(1, N - 11), N - 5), key=lambda k: abs(uc[k]))
        j = max(range(N - 5, N + 1), key=lambda k: abs(uc[k]))
        if uc[i] != 0 and uc[j] != 0:
            h = min(h, (abs(uc[i]) / abs(uc[j])) ** (mpf(1) / (j - i)) / 2)
        return h

    def _first_turn(self, p, d, h):
        """First tau in [0, h] with d P(tau) < -GTOL (see the module docstring), or None."""
        N = len(p) - 1
        b2 = [abs(p[k]) * k * (k - 1) for k in range(2, N + 1)]  # P'' bound coefficients of b^(k-2)
        scale = max(1, abs(p[0]))
        gt = GTOL * scale
        if d * p[0] < -gt:
            return ZERO
        stack = [(ZERO, h, d * p[0], d * horner(p, h))]
        while stack:
            a, b, fa, fb = stack.pop()
            m, delta = (a + b) / 2, (b - a) / 2
            pm, p1 = horner2(p, m)
            fm, f1 = d * pm, d * p1
            B2 = horner(b2, b)
            if abs(f1) > B2 * delta:  # monotone on [a, b]
                if min(fa, fb) >= -gt:
                    continue
                if fa >= 0:  # the unique root of P in [a, b] is the first crossing
                    return safe_newton(lambda x: horner2(p, x), a, b, d * fa, d * fb,
                                        mpf(10) ** (-(self.dps - 2)))
                return a
            if fm - abs(f1) * delta - B2 * delta * delta / 2 >= -gt:
                continue
            if b - a < TFLOOR:
                if fb < -gt:
                    return b
                continue
            # left half first (stack: push right, then left)
            stack.append((m, b, fm, fb))
            stack.append((a, m, fa, fm))
        return None

    # --- main loop -----------------------------------------------------------------------
    def solve(self, u0, w0, t_end, times=None, max_steps=2_000_000):
        with mpmath.workdps(self.dps):
            return self._solve(u0, w0, t_end, times, max_steps)

    def _solve(self, u0, w0, t_end, times, max_steps):
        self.els, self.c, self.k, self.off = operator_model(self.op_dict)
        self.r = mp_signal(self.sig_dict)
        K, N = self.K, self.N
        T = to_mp(t_end)
        u = to_mp(u0)
        if w0 is None:
            W = [gr(u) for gl, gr in self.els]
        else:
            w0 = np.atleast_1d(np.asarray(w0, dtype=float))
            W = self.clamp([to_mp(v) for v in w0], u)
        bps = sorted(set(b for b in self.r.breakpoints(T) if 0 < b < T)) + [T]
        t = ZERO
        d = 0
        segs = []  # (t_a, t_b, u-coefficients or None, W at t_a)
        events = []
        steps = 0
        bi = 0
        while t < T:
            while bps[bi] <= t:
                bi += 1
            t_next = bps[bi]
            if d == 0:
                d = self._direction(t, u, W)
                if d == 0:
                    segs.append((t, t_next, None, u, list(W)))
                    events.append(HPEvent(float(t), "rest", float(u)))
                    t = t_next
                    continue
            crit = self._next_critical(u, W, d)
            alpha, beta = self._affine(u, crit, W, d)
            rc = self.r.taylor(t, N)
            uc = [u]
            for n in range(N):
                uc.append(K * (rc[n] - (alpha if n == 0 else 0) - beta * uc[n]) / (n + 1))
            p = [(n + 1) * uc[n + 1] / K for n in range(N)]
            h = min(self._stepsize(uc, u), t_next - t)
            if beta > 0:  # lam h <= 2 keeps the turn search's coefficient bounds tight (see docstring)
                h = min(h, 2 / (K * beta))
            tau_turn = self._first_turn(p, d, h)
            tau_star = h if tau_turn is None else tau_turn
            u_star = horner(uc, tau_star)
            steps += 1
            if steps > max_steps:
                raise RuntimeError("highprec: too many steps")
            if crit is not None and d * (u_star - crit) >= 0:
                f = lambda x: (horner2(uc, x)[0] - crit, horner2(uc, x)[1])  # noqa: E731
                tau = safe_newton(f, ZERO, tau_star, u - crit, u_star - crit, mpf(10) ** (-(self.dps - 2)))
                segs.append((t, t + tau, uc, u, list(W)))
                t, u = t + tau, crit
                W = self.clamp(W, u)
                events.append(HPEvent(float(t), "piece", float(u)))
            elif tau_turn is not None:
                segs.append((t, t + tau_turn, uc, u, list(W)))
                t, u = t + tau_turn, u_star
                W = self.clamp(W, u)
                d = 0
                events.append(HPEvent(float(t), "turn", float(u)))
            else:
                segs.append((t, t + h, uc, u, list(W)))
                t, u = t + h, u_star
                W = self.clamp(W, u)
                if t >= t_next:
                    t = t_next
                    d = 0
                    if t < T:
                        events.append(HPEvent(float(t), "signal", float(u)))
        self.segs = segs
        self.events = events
        if times is None:
            times = []
        us, ws, Ws = [], [], []
        starts = [s[0] for s in segs]
        for tq in times:
            tq = to_mp(tq)
            i = max(0, min(len(segs) - 1, bisect.bisect_right(starts, tq) - 1))
            ta, tb, uc, ua, Wa = segs[i]
            uq = ua if uc is None else horner(uc, min(tq, tb) - ta)
            Wq = Wa if uc is None else self.clamp(Wa, uq)
            us.append(uq), Ws.append(Wq), ws.append(self.H(uq, Wq))
        return HPResult(
            t=np.asarray([float(x) for x in times]), u=np.asarray([float(x) for x in us]),
            w=np.asarray([float(x) for x in ws]),
            W=np.asarray([[float(x) for x in row] for row in Ws]).reshape(len(Ws), len(self.els)),
            events=events, steps=steps, u_mp=us, w_mp=ws, final_W=[float(x) for x in W],
        )


def solve_highprec(op, r, *, K, u0, w0=None, t_end, times, **kw) -> HPResult:
    """Convenience: ``op`` and ``r`` kpverify objects (only their ``to_dict()`` is used) or dicts."""
    od = op if isinstance(op, dict) else op.to_dict()
    sd = r if isinstance(r, dict) else r.to_dict()
    return HighPrecSolver(od, sd, K, **kw).solve(u0, w0, t_end, times)
