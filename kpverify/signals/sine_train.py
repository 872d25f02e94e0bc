"""A slowly converging oscillation: a train of sine pieces around R_inf (hard cases of arXiv:2603.03891, Thm 3.5).

r = R_inf + a_k sin(...) on piece k, with a_k -> 0 and frequencies omega_k constant or -> 0; every piece
is a whole number of half periods, so r is continuous with a zero crossing at each breakpoint.  The
pieces are built on demand (a lazily extended table of breakpoints); every integral is in closed form.
docs/signals.md ("SineTrain") gives the exact definition.
"""

from __future__ import annotations

import math
from bisect import bisect_right
from numbers import Integral

import numpy as np

from ..errors import ParameterError, ParameterTypeError
from ..validation import finite_float
from .base import Signal, family
from .doubledouble import EPS, PI
from .intervals import sin_range_scalar
from .kernels import phi1, phi1_series

#: the most pieces a SineTrain builds (its breakpoint table); beyond, ParameterError naming ``omega``
MAX_PIECES = 2_000_000
#: the largest exponents of the amplitude decay and of the frequency decay, and the most half periods per piece
MAX_EXPONENT = 10.0
MAX_HALF_PERIODS = 1000


def _half_periods(value) -> int:
    if isinstance(value, bool) or not isinstance(value, (Integral, float, np.floating)):
        raise ParameterTypeError("half_periods", "an integer", value)
    if isinstance(value, (float, np.floating)) and not (math.isfinite(value) and float(value).is_integer()):
        raise ParameterError("half_periods", "an integer", value)
    m = int(value)
    if not 1 <= m <= MAX_HALF_PERIODS:
        raise ParameterError("half_periods", f"an integer in [1, {MAX_HALF_PERIODS}]", value)
    return m


def _sin_pi(y: float) -> float:
    """sin(pi y) for y >= 0, reduced to [0, 1/2] first (accurate near every multiple of pi)."""
    j = math.floor(y)
    f = y - j
    if f > 0.5:
        f = 1.0 - f
    s = math.sin(PI * f)
    return -s if int(j) & 1 else s


def _cos_pi(y: float) -> float:
    """cos(pi y) for y >= 0 (as sin(pi (y + 1/2)), reduced)."""
    return _sin_pi(y + 0.5)


@family
class SineTrain(Signal):
    """offset + s_k a_k sin(m pi (t - t_k)/(t_{k+1} - t_k)) on piece k = [t_k, t_{k+1}), k = 0, 1, ...

    a_k = amplitude (k+1)^(-decay) (decay > 0, so r -> offset), omega_k = omega (k+1)^(-chirp)
    (chirp >= 0: constant frequency for 0, slower and slower for > 0), m = half_periods per piece,
    t_0 = 0, t_{k+1} = t_k + m pi/omega_k (in binary64), s_k = (-1)^(k m): r is continuous, zero
    at every t_k, and r' keeps its sign across t_k.  With decay = chirp the swing of
    int (r - offset) over a half period stays 2 amplitude/omega: an input of arXiv:2603.03891's
    convergent-input theorem whose solutions can sweep an interval forever.
    """

    kind = "sine_train"
    work_prices = (1.0, 4.2, 3.7)

    def __init__(self, offset, amplitude, omega, decay, chirp=0.0, half_periods=1):
        self.offset = finite_float("offset", offset)
        self.amplitude = finite_float("amplitude", amplitude)
        self.omega = finite_float("omega", omega, positive=True)
        self.decay = finite_float("decay", decay, positive=True)
        if self.decay > MAX_EXPONENT:
            raise ParameterError("decay", f"an exponent in (0, {MAX_EXPONENT:g}]", decay)
        self.chirp = finite_float("chirp", chirp, nonnegative=True)
        if self.chirp > MAX_EXPONENT:
            raise ParameterError("chirp", f"an exponent in [0, {MAX_EXPONENT:g}]", chirp)
        self.half_periods = _half_periods(half_periods)
        self._t = [0.0]  # breakpoints t_0 < t_1 < ... (built on demand)
        self._a: list[float] = []  # s_k a_k
        self._L: list[float] = []  # t_{k+1} - t_k (as computed: the exact difference of two floats)
        self._extend(1)

    # --- the table ---------------------------------------------------------------------------
    def amplitude_of(self, k: int) -> float:
        """a_k = amplitude (k+1)^(-decay) (unsigned by s_k)."""
        return self.amplitude * (k + 1.0) ** (-self.decay)

    def omega_of(self, k: int) -> float:
        """The nominal frequency omega_k = omega (k+1)^(-chirp) of piece k."""
        return self.omega * (k + 1.0) ** (-self.chirp)

    def _extend(self, n: int) -> None:
        """Build the pieces up to index n - 1."""
        m = self.half_periods
        while len(self._a) < n:
            k = len(self._a)
            if k >= MAX_PIECES:
                raise ParameterError("omega", f"at most {MAX_PIECES} pieces of the sine train over the horizon",
                                     f"omega = {self.omega:g}, chirp = {self.chirp:g} beyond t = {self._t[-1]:g}")
            t0 = self._t[-1]
            t1 = t0 + m * PI / self.omega_of(k)
            if not (t1 > t0 and math.isfinite(t1)):
                raise ParameterError("omega", "pieces longer than the float spacing of their start time",
                                     f"piece {k} at t = {t0!r}")
            self._t.append(t1)
            self._L.append(t1 - t0)
            self._a.append(self.amplitude_of(k) * (-1.0 if (k * m) & 1 else 1.0))

    def _piece(self, t: float) -> int:
        """The index k with t_k <= t < t_{k+1}."""
        while self._t[-1] <= t:
            self._extend(len(self._a) + max(16, len(self._a) // 2))
        return bisect_right(self._t, t) - 1

    def piece_start(self, k: int) -> float:
        """t_k (the table extended as needed)."""
        if isinstance(k, bool) or not isinstance(k, Integral) or k < 0:
            raise ParameterError("k", "a piece index >= 0", k)
        self._extend(int(k) + 1)
        return self._t[int(k)]

    def envelope(self, t) -> float:
        """sup over s >= t of |r(s) - offset| (<= |a_k| on piece k and after it: the a_k decrease)."""
        t = finite_float("t", t, nonnegative=True)
        return abs(self._a[self._piece(t)])

    # --- evaluation -------------------------------------------------------------------------
    def _eval_scalar(self, t):
        k = self._piece(t)
        return self.offset + self._a[k] * _sin_pi(self.half_periods * ((t - self._t[k]) / self._L[k]))

    def _deriv_scalar(self, t):
        k = self._piece(t)
        m = self.half_periods
        return self._a[k] * (m * PI / self._L[k]) * _cos_pi(m * ((t - self._t[k]) / self._L[k]))

    def _eval(self, t):
        flat = np.asarray(t, float).ravel()
        return np.array([self._eval_scalar(float(x)) for x in flat]).reshape(np.shape(t))

    def _deriv(self, t):
        flat = np.asarray(t, float).ravel()
        return np.array([self._deriv_scalar(float(x)) for x in flat]).reshape(np.shape(t))

    @property
    def _is_constant(self):
        return self.amplitude == 0.0

    # --- what it states ---------------------------------------------------------------------
    def _slope_bound(self, k: int) -> float:
        """A rigorous bound of |r'| on piece k (and, the bounds decreasing in k, on every later piece)."""
        return abs(self._a[k]) * (self.half_periods * PI / self._L[k]) * (1.0 + 16 * EPS)

    @property
    def lipschitz(self) -> float:
        return self._slope_bound(0)

    def _pieces_in(self, t0: float, t1: float) -> range:
        """Indices of the pieces meeting [t0, t1) (t0 == t1: the piece of t0)."""
        k0 = self._piece(t0)
        if t1 <= t0:
            return range(k0, k0 + 1)
        k1 = self._piece(t1)
        if self._t[k1] == t1:
            k1 -= 1
        return range(k0, max(k0, k1) + 1)

    def _derivative_bounds(self, t0, t1):
        if self.amplitude == 0.0:
            return (0.0, 0.0)
        k0 = self._piece(t0)
        if math.isinf(t1):
            L = self._slope_bound(k0)
            return (-L, L)
        ks = self._pieces_in(t0, t1)
        if len(ks) > 64:
            L = self._slope_bound(k0)
            return (-L, L)
        m = self.half_periods
        lo = hi = None
        for k in ks:
            a, b = max(t0, self._t[k]), min(t1, self._t[k + 1]) if t1 > t0 else t0
            xa = m * ((a - self._t[k]) / self._L[k])
            xb = max(xa, m * ((b - self._t[k]) / self._L[k]))
            # cos(pi x) = sin(pi (x + 1/2)); reduce the start modulo 2
            base = math.fmod(xa + 0.5, 2.0)
            clo, chi = sin_range_scalar(PI * base, PI * (xb - xa) + 4 * EPS * (1.0 + xb))
            c = self._a[k] * (m * PI / self._L[k])
            p, q = sorted((c * clo, c * chi))
            pad = 16 * EPS * abs(c)
            p, q = p - pad, q + pad
            lo = p if lo is None else min(lo, p)
            hi = q if hi is None else max(hi, q)
        L = self._slope_bound(k0)
        return (max(-L, lo), min(L, hi))

    def _lipschitz_on(self, t0, t1):
        lo, hi = self._derivative_bounds(t0, t1)
        return max(abs(lo), abs(hi))

    def _monotonicity_breaks(self, t0, t1):
        if self.amplitude == 0.0:
            return np.empty(0)
        m = self.half_periods
        out = []
        for k in self._pieces_in(t0, t1):
            tk, L = self._t[k], self._L[k]
            out.extend(tk + L * ((i + 0.5) / m) for i in range(m))
        return np.asarray(out, float)

    @property
    def bounds(self):
        if self.amplitude == 0.0:
            return (self.offset, self.offset)
        m = self.half_periods
        # lobe j (global) has the sign of amplitude times (-1)^j and lies on piece j // m
        j_up, j_down = (0, 1) if self.amplitude > 0 else (1, 0)
        up = abs(self.amplitude_of(j_up // m))
        down = abs(self.amplitude_of(j_down // m))
        return (self.offset - down, self.offset + up)

    @property
    def limit(self):
        return self.offset

    # --- breakpoints ------------------------------------------------------------------------
    def _breakpoints(self, t0, t1):
        if self.amplitude == 0.0:
            return np.empty(0)
        if math.isinf(t1):
            raise ParameterError("t1", "a finite time (a sine train has infinitely many breakpoints)", t1)
        self._piece(t1)
        i0 = bisect_right(self._t, t0)
        i1 = bisect_right(self._t, t1)
        return np.asarray(self._t[i0:i1], float)

    def _next_breakpoint(self, t):
        if self.amplitude == 0.0:
            return math.inf
        return self._t[self._piece(t) + 1]

    # --- integrals --------------------------------------------------------------------------
    def _piece_exp(self, k: int, a: float, b: float, lam: float) -> float:
        """int_a^b exp(-lam (b - s)) s_k a_k sin(m pi (s - t_k)/L_k) ds, t_k <= a <= b <= t_{k+1}."""
        D = b - a
        if D <= 0.0 or self._a[k] == 0.0:
            return 0.0
        m, tk, L = self.half_periods, self._t[k], self._L[k]
        nu = m * PI / L
        x, y = lam * D, nu * D
        z = complex(x, y)
        if abs(z) <= 1.0:
            val = D * phi1_series(z)
        else:
            ex = math.exp(-x)
            yh = m * (D / L)  # y / pi
            nr = -math.expm1(-x) + ex * 2.0 * _sin_pi(0.5 * yh) ** 2
            ni = ex * _sin_pi(yh)
            val = complex(nr, ni) / complex(lam, nu)
        xb = m * ((b - tk) / L)
        sb, cb = _sin_pi(xb), _cos_pi(xb)
        return self._a[k] * math.fsum([sb * val.real, cb * val.imag])

    def _exp_integral(self, t0, t1, lam):
        D = t1 - t0
        part_o = self.offset * phi1(lam, D)
        if self.amplitude == 0.0:
            return part_o
        parts = [part_o]
        for k in self._pieces_in(t0, t1):
            a, b = max(t0, self._t[k]), min(t1, self._t[k + 1])
            if b <= a:
                continue
            v = self._piece_exp(k, a, b, lam)
            if lam != 0.0 and b < t1:
                v *= math.exp(-lam * (t1 - b))
            parts.append(v)
        return math.fsum(parts)

    def to_dict(self):
        return {"kind": self.kind, "offset": self.offset, "amplitude": self.amplitude, "omega": self.omega,
                "decay": self.decay, "chirp": self.chirp, "half_periods": self.half_periods}
