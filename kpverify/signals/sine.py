"""The sine A0 + A sin(omega t + phi): the paper's Case 3 (Fig. 5 of arXiv:2603.03891)."""

from __future__ import annotations

import math

import numpy as np

from ..errors import ParameterError
from ..validation import finite_float
from .base import Signal, family
from .doubledouble import EPS, PI, reduced_phase_scalar, sin_cos, sin_cos_scalar
from .intervals import sin_range_scalar
from .kernels import phi1, phi1_series


#: The Fig. 5 frequencies in Hz (the paper's text is ambiguous about rad/s vs Hz; see docs/signals.md).
PAPER_FIG5_HZ = (0.01, 0.1, 1.0, 10.0)


@family
class Sine(Signal):
    """offset + amplitude * sin(omega t + phase), omega > 0 (rad/s).

    The paper's Case 3 (Fig. 5) is A0 + A sin(omega t + phi) with A0 = 1.1, A = 1,
    phi = -pi/2 (:meth:`paper_fig5`); period 2 pi / omega.
    """

    kind = "sine"
    work_prices = (1.0, 3.5, 3.0)  # kpverify.work; bench/bench_work_units.py

    def __init__(self, offset, amplitude, omega, phase=0.0):
        self.offset = finite_float("offset", offset)
        self.amplitude = finite_float("amplitude", amplitude)
        self.omega = finite_float("omega", omega, positive=True)
        self.phase = finite_float("phase", phase)

    @classmethod
    def from_hz(cls, offset, amplitude, hz, phase=0.0) -> "Sine":
        """The sine of frequency ``hz`` (omega = 2 pi hz)."""
        hz = finite_float("hz", hz, positive=True)
        return cls(offset, amplitude, 2.0 * math.pi * hz, phase)

    @classmethod
    def paper_fig5(cls, hz: float = 1.0) -> "Sine":
        """The paper's Case 3: 1.1 + sin(2 pi hz t - pi/2) (hz in PAPER_FIG5_HZ)."""
        return cls.from_hz(1.1, 1.0, hz, -math.pi / 2)

    @property
    def _is_constant(self):
        return self.amplitude == 0.0

    def _eval(self, t):
        s, _ = sin_cos(self.omega, t, self.phase)
        return self.offset + self.amplitude * s

    def _deriv(self, t):
        _, c = sin_cos(self.omega, t, self.phase)
        return (self.amplitude * self.omega) * c

    def _eval_scalar(self, t):
        hi, lo = reduced_phase_scalar(self.omega, t, self.phase)
        return self.offset + self.amplitude * (math.sin(hi) + math.cos(hi) * lo)

    def _deriv_scalar(self, t):
        hi, lo = reduced_phase_scalar(self.omega, t, self.phase)
        return (self.amplitude * self.omega) * (math.cos(hi) - math.sin(hi) * lo)

    @property
    def lipschitz(self) -> float:
        return abs(self.amplitude) * self.omega

    def _lipschitz_on(self, t0, t1):
        L = abs(self.amplitude) * self.omega
        if L == 0.0 or math.isinf(t1):
            return L
        width = self.omega * (t1 - t0)
        if width >= PI:
            return L
        hi, lo = reduced_phase_scalar(self.omega, t0, self.phase)
        # max |cos| over [theta, theta + width] is at an end unless a multiple of pi lies inside
        th = hi + lo
        a = math.fmod(th, PI)
        if a < 0:
            a += PI
        b = a + width
        if a <= 8 * EPS or b >= PI - 8 * EPS * (1 + b):
            return L
        m = max(abs(math.cos(a)), abs(math.cos(b)))
        return min(L, L * (m + 16 * EPS * (1 + b)))

    def _derivative_bounds(self, t0, t1):
        L = abs(self.amplitude) * self.omega
        if L == 0.0:
            return (0.0, 0.0)
        if math.isinf(t1):
            return (-L, L)
        hi, lo = reduced_phase_scalar(self.omega, t0, self.phase)
        clo, chi = sin_range_scalar(hi + lo + 0.5 * PI, self.omega * (t1 - t0))
        k = self.amplitude * self.omega
        a, b = k * clo, k * chi
        lo_, hi_ = min(a, b), max(a, b)
        pad = 8 * EPS * L
        return (max(-L, lo_ - pad), min(L, hi_ + pad))

    def _monotonicity_breaks(self, t0, t1):
        if self.amplitude == 0.0:
            return np.empty(0)
        # extrema: omega t + phase = pi/2 + k pi
        k0 = math.ceil((self.omega * t0 + self.phase - 0.5 * PI) / PI) - 1
        k1 = math.floor((self.omega * t1 + self.phase - 0.5 * PI) / PI) + 1
        if k1 - k0 > 10_000_000:  # named as the user set it: omega, over the solve's window
            raise ParameterError("omega", "at most 1e7 extrema of the sine over the horizon (omega * t_end / pi <= 1e7)",
                                 f"omega = {self.omega:g} over [{t0:g}, {t1:g}]")
        k = np.arange(k0, k1 + 1, dtype=float)
        return ((0.5 + k) * PI - self.phase) / self.omega

    @property
    def bounds(self):
        A = abs(self.amplitude)
        return (self.offset - A, self.offset + A)

    @property
    def period(self):
        return 2.0 * math.pi / self.omega

    @property
    def limit(self):
        return self.offset if self.amplitude == 0.0 else None

    def _exp_integral(self, t0, t1, lam):
        D = t1 - t0
        part_o = self.offset * phi1(lam, D)
        if self.amplitude == 0.0:
            return part_o
        w = self.omega
        x, y = lam * D, w * D
        z = complex(x, y)
        if abs(z) <= 1.0:
            val = D * phi1_series(z)
        else:
            ha, la = reduced_phase_scalar(w, t0)
            hb, lb = reduced_phase_scalar(w, t1)
            yr = (hb - ha) + (lb - la)  # omega*D mod 2 pi, accurate
            ex = math.exp(-x)
            nr = -math.expm1(-x) + ex * 2.0 * math.sin(0.5 * yr) ** 2
            ni = ex * math.sin(yr)
            val = complex(nr, ni) / complex(lam, w)
        sb, cb = sin_cos_scalar(w, t1, self.phase)
        part_a = self.amplitude * math.fsum([sb * val.real, cb * val.imag])
        return math.fsum([part_o, part_a])

    def to_dict(self):
        return {"kind": self.kind, "offset": self.offset, "amplitude": self.amplitude, "omega": self.omega,
                "phase": self.phase}
