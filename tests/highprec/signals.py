"""Signals r(t) of highprec in mpmath: values, exact Taylor coefficients from the right, breakpoints.

Rebuilt from ``to_dict()`` descriptions by ``mp_signal``; see README.md here for the series of the
saturating burst.
"""

from __future__ import annotations

import bisect

import mpmath

from .precision import ZERO, mpf, to_mp

# ----------------------------------------------------------------------------------------------
# truncated power series (coefficients c_n of sum c_n tau^n, length N + 1)
# ----------------------------------------------------------------------------------------------
def _sin_series(omega, theta, N):
    """Coefficients of sin(theta + omega tau)."""
    s, c = mpmath.sin(theta), mpmath.cos(theta)
    base = (s, c, -s, -c)
    out, p = [], mpf(1)
    for n in range(N + 1):
        out.append(base[n % 4] * p)
        p = p * omega / (n + 1)
    return out


def _poly_series(coeffs, N):
    out = list(coeffs[: N + 1]) + [ZERO] * max(0, N + 1 - len(coeffs))
    return out


# ----------------------------------------------------------------------------------------------
# signals
# ----------------------------------------------------------------------------------------------
class MPSignal:
    """r(t) in mpmath: value, Taylor coefficients from the right, breakpoints."""

    def value(self, t):
        return self.taylor(t, 0)[0]

    def taylor(self, t, N):  # pragma: no cover - abstract
        raise NotImplementedError

    def breakpoints(self, t_end):
        return []


class _Constant(MPSignal):
    def __init__(self, d):
        self.v = to_mp(d["value"])

    def taylor(self, t, N):
        return _poly_series([self.v], N)


class _Step(MPSignal):
    def __init__(self, d):
        self.v, self.t0, self.rise, self.ini = (to_mp(d["value"]), to_mp(d["t0"]), to_mp(d["rise"]), to_mp(d["initial"]))
        self.t1 = to_mp(float(d["t0"]) + float(d["rise"]))  # the library's ramp end (a float sum)

    def taylor(self, t, N):
        if t < self.t0:
            return _poly_series([self.ini], N)
        if self.rise > 0 and t < self.t1:
            sl = (self.v - self.ini) / self.rise
            return _poly_series([self.ini + sl * (t - self.t0), sl], N)
        return _poly_series([self.v], N)

    def breakpoints(self, t_end):
        return [b for b in (self.t0, self.t1) if 0 < b]


class _Sine(MPSignal):
    def __init__(self, d):
        self.o, self.A, self.w, self.ph = (to_mp(d["offset"]), to_mp(d["amplitude"]), to_mp(d["omega"]), to_mp(d["phase"]))

    def taylor(self, t, N):
        s = _sin_series(self.w, self.w * t + self.ph, N)
        out = [self.A * c for c in s]
        out[0] += self.o
        return out


class _PL(MPSignal):
    def __init__(self, d):
        self.t = [to_mp(v) for v in d["t"]]
        self.v = [to_mp(v) for v in d["values"]]
        self.T = None if d.get("period") is None else to_mp(d["period"])

    def _local(self, t):
        if self.T is None:
            return t, ZERO
        k = mpmath.floor(t / self.T)
        s = t - k * self.T
        if s >= self.T:  # rounding
            s -= self.T
            k += 1
        return s, k * self.T

    def taylor(self, t, N):
        s, _ = self._local(t)
        tk, vk = self.t, self.v
        if len(tk) == 1 or s >= tk[-1]:
            return _poly_series([vk[-1]], N)
        i = bisect.bisect_right(tk, s) - 1
        sl = (vk[i + 1] - vk[i]) / (tk[i + 1] - tk[i])
        return _poly_series([vk[i] + sl * (s - tk[i]), sl], N)

    def breakpoints(self, t_end):
        if self.T is None:
            return list(self.t[1:])
        out = []
        k = 0
        while k * self.T <= t_end:
            out += [k * self.T + x for x in self.t]
            k += 1
        return [b for b in out if b > 0]


class _Sum(MPSignal):
    def __init__(self, d):
        self.terms = [mp_signal(s) for s in d["terms"]]

    def taylor(self, t, N):
        cs = [s.taylor(t, N) for s in self.terms]
        return [mpmath.fsum(c[n] for c in cs) for n in range(N + 1)]

    def breakpoints(self, t_end):
        return [b for s in self.terms for b in s.breakpoints(t_end)]


class _Burst(MPSignal):
    """a1 t^n/(h^n + t^n) + c exp(-(t - mu)^2/(2 sigma^2)) sin(omega t), c = a2/(sigma sqrt(2 pi)), n integer."""

    def __init__(self, d):
        n = float(d["n"])
        if n != int(n) or n < 1:
            raise NotImplementedError("highprec: saturating_burst needs an integer n >= 1 (analytic r)")
        self.n = int(n)
        self.a1, self.a2, self.h = to_mp(d["a1"]), to_mp(d["a2"]), to_mp(d["h"])
        self.sig, self.mu, self.w = to_mp(d["sigma"]), to_mp(d["mu"]), to_mp(d["omega"])
        self.c = self.a2 / (self.sig * mpmath.sqrt(2 * mpmath.pi))
        self.hn = self.h ** self.n

    def taylor(self, t, N):
        n = self.n
        # a1 (t + tau)^n / (h^n + (t + tau)^n): binomial numerator, sparse denominator (degree n)
        p = [mpmath.binomial(n, k) * t ** (n - k) for k in range(n + 1)]
        den = list(p)
        den[0] += self.hn
        g = []
        for m in range(N + 1):
            acc = p[m] if m <= n else ZERO
            for k in range(1, min(m, n) + 1):
                acc -= den[k] * g[m - k]
            g.append(acc / den[0])
        # c exp(-(t + tau - mu)^2 / (2 sigma^2)) sin(omega (t + tau)) = c Im exp(z(tau)),
        # z = z0 + z1 tau + z2 tau^2; E = exp(z) by E' = z' E: E_m = (z1 E_{m-1} + 2 z2 E_{m-2}) / m
        x0 = (t - self.mu) / self.sig
        z0 = mpmath.mpc(-x0 * x0 / 2, self.w * t)
        z1 = mpmath.mpc(-x0 / self.sig, self.w)
        z2 = -1 / (2 * self.sig ** 2)
        E = [mpmath.exp(z0)]
        for m in range(1, N + 1):
            acc = z1 * E[m - 1]
            if m >= 2:
                acc += 2 * z2 * E[m - 2]
            E.append(acc / m)
        return [self.a1 * g[m] + self.c * E[m].imag for m in range(N + 1)]


_SIGNALS = {"constant": _Constant, "step": _Step, "sine": _Sine, "piecewise_linear": _PL, "sum": _Sum,
            "saturating_burst": _Burst}


def mp_signal(d) -> MPSignal:
    try:
        cls = _SIGNALS[d["kind"]]
    except KeyError:
        raise NotImplementedError(f"highprec: signal kind {d.get('kind')!r}") from None
    return cls(d)
