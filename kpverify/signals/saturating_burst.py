"""The saturating burst: the paper's Case 2 (Fig. 4 of arXiv:2603.03891).

r(t) = a1 t^n/(h^n + t^n) + a2/sqrt(2 pi sigma^2) exp(-(t - mu)^2/(2 sigma^2)) sin(omega t).
Its bounds and Lipschitz constants are rigorous enclosures (interval arithmetic and branch
and bound), its integrals adaptive quadrature; docs/signals.md gives the details.
"""

from __future__ import annotations

import math

import numpy as np

from ..validation import finite_float
from .arguments import check_interval
from .base import Signal, family
from .doubledouble import EPS, PI, reduced_phase, sin_cos
from .intervals import imul, sin_range
from .quadrature import gk_adaptive, kernel_quad
from .suprema import bb_sup


@family
class SaturatingBurst(Signal):
    """a1 t^n/(h^n + t^n) + a2/sqrt(2 pi sigma^2) exp(-(t - mu)^2/(2 sigma^2)) sin(omega t).

    The paper's Case 2 (Fig. 4): n = 4, h = 0.2, a1 = 2, a2 = 0.1, sigma = 0.1, mu = 0.3,
    omega = 100 (:meth:`paper_fig4`); r -> R_inf = a1.  n > 0 may be any real (t^n for
    t >= 0), h > 0, sigma > 0, omega >= 0.

    ``bounds`` and ``lipschitz`` are *rigorous enclosures* (branch and bound with interval
    arithmetic on each term; a floating-point safety margin of a few ulps is added): the
    returned inf is <= the true inf and the sup >= the true sup, tight to ~1e-12 of
    |a1| + |a2|/sqrt(2 pi sigma^2); ``lipschitz`` is an upper bound of sup |r'| tight to
    ~1e-7 relative (math.inf when n < 1 and a1 != 0: r' is unbounded at t = 0).
    ``lipschitz_on`` is a rigorous bound, tight to ``rtol`` (default 1e-3) relative.
    Integrals use adaptive Gauss--Kronrod quadrature (error ~1e-15 relative to the
    integral of |r| times the kernel).
    """

    kind = "saturating_burst"
    #: ~20 us an evaluation, quadrature per closed form (~0.15 ms), branch and bound per enclosure of r' (1.2 ms
    #: on short windows, ~4 ms on the solver's, which span whole pulses; bench/bench_work_units.py fits it in situ)
    work_prices = (20.0, 150.0, 3500.0)

    def __init__(self, a1, a2, n, h, sigma, mu, omega):
        self.a1 = finite_float("a1", a1)
        self.a2 = finite_float("a2", a2)
        self.n = finite_float("n", n, positive=True)
        self.h = finite_float("h", h, positive=True)
        self.sigma = finite_float("sigma", sigma, positive=True)
        self.mu = finite_float("mu", mu)
        self.omega = finite_float("omega", omega, nonnegative=True)
        self.c = self.a2 / (self.sigma * math.sqrt(2.0 * math.pi))
        n = self.n
        self._tstar = self.h * ((n - 1.0) / (n + 1.0)) ** (1.0 / n) if n > 1 else 0.0
        sw = self.sigma * self.omega
        self._xstar = self.sigma * math.sqrt(1.0 - sw * sw) if sw < 1.0 else 0.0
        self._cache: dict = {}

    @classmethod
    def paper_fig4(cls) -> "SaturatingBurst":
        return cls(a1=2.0, a2=0.1, n=4.0, h=0.2, sigma=0.1, mu=0.3, omega=100.0)

    @property
    def _is_constant(self):
        return self.a1 == 0.0 and (self.a2 == 0.0 or self.omega == 0.0)

    # --- the terms -----------------------------------------------------------------------
    def _g(self, t):
        t = np.asarray(t, float)
        s = t / self.h
        with np.errstate(over="ignore", divide="ignore", invalid="ignore", under="ignore"):
            low = s <= 1.0
            sn = np.where(low, s, 1.0) ** self.n
            q = np.where(low, 1.0, s) ** (-self.n)
            return np.where(low, sn / (1.0 + sn), 1.0 / (1.0 + q))

    def _gp(self, t):
        """g'(t) (inf at t = 0 when n < 1); t may be inf (-> 0)."""
        t = np.asarray(t, float)
        s = t / self.h
        n = self.n
        with np.errstate(over="ignore", divide="ignore", invalid="ignore", under="ignore"):
            low = s <= 1.0
            sl = np.where(low, s, 1.0)
            sh = np.where(low, 1.0, s)
            gl = sl ** (n - 1.0) / (1.0 + sl ** n) ** 2
            gh = sh ** (-n - 1.0) / (1.0 + sh ** (-n)) ** 2
            out = (n / self.h) * np.where(low, gl, gh)
        return np.where(np.isnan(out), 0.0, out)

    def _G(self, t):
        z = (np.asarray(t, float) - self.mu) / self.sigma
        with np.errstate(over="ignore", under="ignore", invalid="ignore"):
            out = np.exp(-0.5 * z * z)
        return np.where(np.isnan(out), 0.0, out)

    def _eval(self, t):
        s, _ = sin_cos(self.omega, t)
        return self.a1 * self._g(t) + self.c * self._G(t) * s

    def _deriv(self, t):
        s, co = sin_cos(self.omega, t)
        z2 = (t - self.mu) / (self.sigma * self.sigma)
        term1 = self.a1 * self._gp(t) if self.a1 != 0.0 else np.zeros(np.shape(t))
        return term1 + self.c * self._G(t) * (self.omega * co - z2 * s)

    # --- interval pieces -----------------------------------------------------------------
    def _gp_range(self, a, b):
        """(min, max) of g' on [a, b] (b may be inf)."""
        ga, gb = self._gp(a), self._gp(b)
        if self.n > 1.0:
            hi = self._gp(np.clip(self._tstar, a, b))
        else:
            hi = ga
        return np.minimum(ga, gb), hi

    def _G_range(self, a, b):
        Ga, Gb = self._G(a), self._G(b)
        return np.minimum(Ga, Gb), self._G(np.clip(self.mu, a, b))

    def _env_sup(self, a, b):
        """sup over [a, b] of G(t) sqrt(omega^2 + ((t - mu)/sigma^2)^2) (exact: unimodal in |t - mu|)."""
        mu = self.mu
        xlo = np.where(b < mu, mu - b, np.where(a > mu, a - mu, 0.0))
        xhi = np.maximum(np.abs(mu - a), np.abs(b - mu))
        xs = np.clip(self._xstar, xlo, xhi)
        s2 = self.sigma * self.sigma
        with np.errstate(over="ignore", under="ignore", invalid="ignore"):
            out = np.exp(-0.5 * (xs / self.sigma) ** 2) * np.sqrt(self.omega ** 2 + (xs / s2) ** 2)
        return np.where(np.isnan(out), 0.0, out)

    def _dphase(self, a, b):
        hi, lo = reduced_phase(self.omega, a)
        return hi + lo, self.omega * (b - a)

    def _dr_enclosure(self, a, b):
        """Rigorous [lo, hi] of r' on each piece [a, b] (b may be inf)."""
        a = np.asarray(a, float)
        b = np.asarray(b, float)
        glo, ghi = self._gp_range(a, b)
        env = (abs(self.a1) * ghi if self.a1 != 0.0 else 0.0) + abs(self.c) * self._env_sup(a, b)
        env = np.broadcast_to(np.asarray(env, float), a.shape)
        lo, hi = -env, env
        fin = np.isfinite(b)
        if np.any(fin):
            af, bf = a[fin], b[fin]
            th, wd = self._dphase(af, bf)
            slo, shi = sin_range(th, wd)
            clo, chi = sin_range(th + 0.5 * PI, wd)
            s2 = self.sigma * self.sigma
            zlo, zhi = (af - self.mu) / s2, (bf - self.mu) / s2
            plo, phi_ = imul(zlo, zhi, slo, shi)
            Plo, Phi = self.omega * clo - phi_, self.omega * chi - plo
            Glo, Ghi = self._G_range(af, bf)
            t2lo, t2hi = imul(Glo, Ghi, Plo, Phi)
            t2lo, t2hi = imul(np.full(af.shape, self.c), np.full(af.shape, self.c), t2lo, t2hi)
            t1lo, t1hi = imul(np.full(af.shape, self.a1), np.full(af.shape, self.a1), glo[fin], ghi[fin])
            with np.errstate(invalid="ignore"):
                nlo, nhi = t1lo + t2lo, t1hi + t2hi
            lo = lo.copy()
            hi = hi.copy()
            lo[fin] = np.fmax(lo[fin], nlo)
            hi[fin] = np.fmin(hi[fin], nhi)
        with np.errstate(invalid="ignore"):
            pad = 64 * EPS * (np.abs(lo) + np.abs(hi)) + 1e-300
            lo, hi = lo - pad, hi + pad
        return np.where(np.isnan(lo), -np.inf, lo), np.where(np.isnan(hi), np.inf, hi)

    def _dr_upper(self, a, b):
        """Rigorous upper bound of |r'| on each piece [a, b] (b may be inf)."""
        lo, hi = self._dr_enclosure(a, b)
        return np.maximum(np.abs(lo), np.abs(hi))

    def _derivative_bounds(self, t0, t1, rtol=1e-3):
        if t1 == t0:
            d = float(self._deriv(np.array([t0]))[0])
            if not math.isfinite(d):  # r'(0+) = sign(a1) inf when n < 1: as on any window starting at 0
                return (0.0, math.inf) if d > 0 else (-math.inf, 0.0)
            pad = 64 * EPS * abs(d) + 1e-300
            return (d - pad, d + pad)
        T = self._tail_start()
        fixed_lo, fixed_hi = math.inf, -math.inf
        hi_end = t1
        if t1 > T:
            lo_tail = max(t0, T)
            flo, fhi = self._dr_enclosure(np.array([lo_tail]), np.array([t1]))
            fixed_lo, fixed_hi = float(flo[0]), float(fhi[0])
            hi_end = lo_tail
        if hi_end <= t0:
            return (fixed_lo, fixed_hi)
        if self.n < 1.0 and self.a1 != 0.0 and t0 == 0.0:  # r'(0+) = sign(a1) * inf
            sup_inf = (0.0, math.inf) if self.a1 > 0 else (-math.inf, 0.0)
        else:
            sup_inf = None
        key = ("dbounds", t0, t1, rtol)
        if key in self._cache:
            return self._cache[key]
        e = self._partition(t0, hi_end, base=8)
        a, b = e[:-1], e[1:]
        with np.errstate(invalid="ignore"):
            w = self._deriv(np.concatenate([e, 0.5 * (a + b)]))
        wf = w[np.isfinite(w)]
        scale = float(np.max(np.abs(wf))) + 1e-300 if wf.size else 1.0
        tol = rtol * scale
        elo, ehi = self._dr_enclosure(a, b)
        hi, lo = float(np.max(ehi)), float(np.min(elo))
        kw = dict(tol=tol, rtol=rtol, max_levels=24, max_pieces=4_000)
        if hi > float(np.max(w)) + tol:
            hi = bb_sup(lambda x, y: self._dr_enclosure(x, y)[1], self._deriv, a, b, fixed_ub=fixed_hi, **kw)
        if lo < float(np.min(w)) - tol:
            lo = -bb_sup(lambda x, y: -self._dr_enclosure(x, y)[0], lambda t: -self._deriv(t), a, b,
                         fixed_ub=-fixed_lo, **kw)
        hi, lo = max(hi, fixed_hi), min(lo, fixed_lo)
        if sup_inf is not None:
            lo, hi = min(lo, sup_inf[0]), max(hi, sup_inf[1])
        self._remember(key, (lo, hi))
        return (lo, hi)

    def derivative_bounds(self, t0, t1, rtol: float = 1e-3) -> tuple[float, float]:
        """Rigorous enclosure (lo, hi) of r' on [t0, t1], tight to ``rtol`` of max |r'| (t1 may be inf)."""
        t0, t1 = check_interval(t0, t1, allow_inf=True)
        rtol = finite_float("rtol", rtol, positive=True)
        lo, hi = self._derivative_bounds(t0, t1, rtol)
        return (float(lo), float(hi))

    def _r_enclosure(self, a, b):
        """Rigorous [lo, hi] of r on finite pieces [a, b]."""
        a = np.asarray(a, float)
        b = np.asarray(b, float)
        ga, gb = self._g(a), self._g(b)
        t1lo, t1hi = np.minimum(self.a1 * ga, self.a1 * gb), np.maximum(self.a1 * ga, self.a1 * gb)
        th, wd = self._dphase(a, b)
        slo, shi = sin_range(th, wd)
        Glo, Ghi = self._G_range(a, b)
        plo, phi_ = imul(Glo, Ghi, slo, shi)
        t2lo, t2hi = imul(np.full(a.shape, self.c), np.full(a.shape, self.c), plo, phi_)
        nlo, nhi = t1lo + t2lo, t1hi + t2hi
        m = 0.5 * (a + b)
        rm = self._eval(m)
        L = self._dr_upper(a, b)
        half = 0.5 * (b - a)
        with np.errstate(invalid="ignore"):
            Lh = np.where(np.isnan(L * half), np.inf, L * half)
        mlo, mhi = rm - Lh, rm + Lh
        pad = 16 * EPS * (abs(self.a1) + abs(self.c))
        return np.maximum(nlo, mlo) - pad, np.minimum(nhi, mhi) + pad

    def _tail_start(self) -> float:
        return max(self.mu + 40.0 * self.sigma, 50.0 * self.h, 1.0)

    def _partition(self, t0: float, t1: float, base: int = 64) -> np.ndarray:
        """Initial pieces on [t0, t1] (finite): critical points, the Gaussian window, oscillations."""
        pts = [t0, t1, self._tstar, self.mu, self.mu - self._xstar, self.mu + self._xstar]
        pts += [self.mu + k * self.sigma for k in (-12, -8, -5, -3, -2, -1, 1, 2, 3, 5, 8, 12)]
        pts += [self.h * f for f in (0.25, 0.5, 1.0, 2.0, 4.0, 8.0)]
        pts = [p for p in pts if t0 <= p <= t1]
        grid = [np.linspace(t0, t1, base + 1)]
        if self.omega > 0 and self.c != 0:
            lo, hi = max(t0, self.mu - 12 * self.sigma), min(t1, self.mu + 12 * self.sigma)
            if hi > lo:
                n = int(min(20000, math.ceil((hi - lo) / (PI / self.omega))))
                grid.append(np.linspace(lo, hi, n + 1))
        e = np.unique(np.concatenate([np.asarray(pts, float)] + grid))
        return e

    # --- stated constants ----------------------------------------------------------------
    @property
    def lipschitz(self) -> float:
        if "lipschitz" not in self._cache:
            self._cache["lipschitz"] = self._lip(0.0, math.inf, rtol=1e-7, max_levels=60, max_pieces=100_000)
        return self._cache["lipschitz"]

    def lipschitz_on(self, t0, t1, rtol: float = 1e-3) -> float:
        """Rigorous upper bound of |r'| on [t0, t1], tight to ``rtol`` relative (t1 may be inf)."""
        t0, t1 = check_interval(t0, t1, allow_inf=True)
        rtol = finite_float("rtol", rtol, positive=True)
        return self._lipschitz_on(t0, t1, rtol)

    def _lipschitz_on(self, t0, t1, rtol=1e-3):
        out = self._lip(t0, t1, rtol=rtol, max_levels=24, max_pieces=4_000)
        return min(out, self._cache["lipschitz"]) if "lipschitz" in self._cache else out

    def _lip(self, t0, t1, *, rtol, max_levels, max_pieces) -> float:
        if self.n < 1.0 and self.a1 != 0.0 and t0 == 0.0:
            return math.inf
        if t1 == t0:
            return float(abs(self._deriv(np.array([t0]))[0]) * (1 + 64 * EPS))
        T = self._tail_start()
        fixed = 0.0
        hi = t1
        if t1 > T:
            lo_tail = max(t0, T)
            fixed = float(self._dr_upper(np.array([lo_tail]), np.array([t1]))[0])
            hi = lo_tail
        if hi <= t0:
            return fixed
        key = ("lip", t0, t1, rtol)
        if key in self._cache:
            return self._cache[key]
        e = self._partition(t0, hi, base=8)
        a, b = e[:-1], e[1:]
        ub = float(np.max(self._dr_upper(a, b)))
        best = float(np.max(np.abs(self._deriv(np.concatenate([e, 0.5 * (a + b)])))))
        if ub <= best * (1 + rtol) + 1e-300:
            out = max(ub, fixed)
        else:
            out = bb_sup(self._dr_upper, lambda t: np.abs(self._deriv(t)), a, b, fixed_ub=fixed,
                         tol=1e-300, rtol=rtol, max_levels=max_levels, max_pieces=max_pieces)
        self._remember(key, out)
        return out

    def _remember(self, key, value):
        if len(self._cache) > 512:
            for k in [k for k in self._cache if isinstance(k, tuple)][:256]:
                del self._cache[k]
        self._cache[key] = value

    @property
    def bounds(self):
        if "bounds" not in self._cache:
            T = self._tail_start()
            gT = float(self._g(np.array([T]))[0])
            GT = float(self._G_range(np.array([T]), np.array([math.inf]))[1][0])
            tail_lo = min(self.a1 * gT, self.a1) - abs(self.c) * GT
            tail_hi = max(self.a1 * gT, self.a1) + abs(self.c) * GT
            e = self._partition(0.0, T, base=256)
            tol = 1e-13 * (abs(self.a1) + abs(self.c)) + 1e-300
            sup = bb_sup(lambda a, b: self._r_enclosure(a, b)[1], self._eval, e[:-1], e[1:], fixed_ub=tail_hi,
                         tol=tol, max_levels=80, max_pieces=100_000)
            ninf = bb_sup(lambda a, b: -self._r_enclosure(a, b)[0], lambda t: -self._eval(t), e[:-1], e[1:],
                          fixed_ub=-tail_lo, tol=tol, max_levels=80, max_pieces=100_000)
            self._cache["bounds"] = (-ninf, sup)
        return self._cache["bounds"]

    @property
    def limit(self):
        return self.a1

    # --- integrals -----------------------------------------------------------------------
    def _exp_integral(self, t0, t1, lam):
        pts = [np.array([self.mu + k * self.sigma for k in (-12, -8, -5, -3, -2, -1, 0, 1, 2, 3, 5, 8, 12)]),
               np.array([self.h * k for k in (0.25, 0.5, 1, 2, 4, 8, 16, 64, 256)])]
        if self.omega > 0 and self.c != 0:
            lo, hi = max(t0, self.mu - 12 * self.sigma), min(t1, self.mu + 12 * self.sigma)
            if hi > lo:
                n = int(min(100_000, math.ceil((hi - lo) / (PI / self.omega))))
                pts.append(np.linspace(lo, hi, n + 1))
        if lam > 0:
            pts.append(t1 - np.array([0.25, 0.5, 1, 2, 4, 8, 16, 32, 64, 128, 256, 512, 1024]) / lam)
        e = np.unique(np.concatenate(pts))
        e = e[(e > t0) & (e < t1)]
        parts = []
        if t0 == 0.0 and self.a1 != 0.0 and not float(self.n).is_integer() and self.n < 60:
            # t^n is not smooth at 0: integrate [0, e1] after s = e1 v^m (v in [0, 1]).
            e1 = float(e[0]) if e.size else t1
            m = float(math.ceil(8.0 / self.n))

            def kern(v):
                sv = e1 * v ** m
                with np.errstate(over="ignore", under="ignore"):
                    k = np.exp(-lam * (t1 - sv)) if lam > 0 else 1.0
                return k * (e1 * m) * v ** (m - 1.0)

            parts.append(gk_adaptive(self._eval, np.linspace(0.0, 1.0, 5), kernel=kern, to_s=lambda v: e1 * v ** m))
            t0 = e1
        if t1 > t0:
            parts.append(kernel_quad(self._eval, t0, t1, lam, e))
        return math.fsum(parts)

    def to_dict(self):
        return {"kind": self.kind, "a1": self.a1, "a2": self.a2, "n": self.n, "h": self.h, "sigma": self.sigma,
                "mu": self.mu, "omega": self.omega}
