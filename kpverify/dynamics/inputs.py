"""What the limit proofs need to know about an input: when it becomes constant, when a burst's tail is monotone.

Used by the convergent-input theorem and the numerical section's Fig. 4 (arXiv:2603.03891).
"""

from __future__ import annotations

import math

from ..signals import Constant, PiecewiseLinearSignal, SaturatingBurst, Sine, Step, Sum

#: latest time ``burst_tail_start`` looks at
TAIL_MAX = 10.0


def constant_after(r) -> float | None:
    """A time after which r is constant (0 for constants), or None if r never becomes constant."""
    if isinstance(r, Constant):
        return 0.0
    if isinstance(r, Step):
        return 0.0 if r._is_constant else float(r.t0 + r.rise)
    if isinstance(r, PiecewiseLinearSignal):
        if r.period is not None:
            return 0.0 if r._is_constant else None
        return 0.0 if r._is_constant else float(r.t[-1])
    if isinstance(r, Sine):
        return 0.0 if r.amplitude == 0.0 else None
    if isinstance(r, Sum):
        parts = [constant_after(s) for s in r.terms]
        if any(p is None for p in parts):
            return None
        return max(parts)
    return None


def burst_tail_start(r: SaturatingBurst, t_max: float = TAIL_MAX, margin: float = 1e-6) -> float | None:
    """A time t_b with r'(t) > 0 and r(t) < a1 for all t >= t_b (a1 > 0), or None.

    With s = t/h >= 1: g' >= (n/(4h)) s^(-n-1) and 1 - g >= s^(-n)/2, while the burst
    term and its derivative are bounded by |c| G(t) and |c| G(t) (omega + (t - mu)/sigma^2),
    G = exp(-(t - mu)^2/(2 sigma^2)), c = a2/(sigma sqrt(2 pi)).  For t > mu the log-ratios
    D1 = log(a1 g'_lower) - log(|c| G (omega + (t-mu)/sigma^2)) and
    D2 = log(a1 (1-g)_lower) - log(|c| G) are convex (D1'' = (n+1)/t^2 + 1/sigma^2 +
    1/((t-mu) + omega sigma^2)^2 > 0, D2'' = n/t^2 + 1/sigma^2 > 0), so D > 0 and D' > 0 at
    t_b give D > 0 on [t_b, inf).  ``margin`` absorbs rounding of the logarithms.
    """
    a1, c, n, h, sg, mu, om = r.a1, abs(r.c), r.n, r.h, r.sigma, r.mu, r.omega
    if not a1 > 0:
        return None
    if c == 0.0 or om == 0.0:
        return 0.0  # r = a1 g(t): increasing, below a1
    t = max(h, mu + sg, 1e-3)
    while t <= t_max:
        x = t - mu
        logG = -x * x / (2 * sg * sg)
        D1 = (math.log(a1 * n / (4 * h)) - (n + 1) * math.log(t / h)
              - (math.log(c) + logG + math.log(x / (sg * sg) + om)))
        dD1 = -(n + 1) / t + x / (sg * sg) - 1.0 / (x + om * sg * sg)
        D2 = math.log(a1 / 2) - n * math.log(t / h) - (math.log(c) + logG)
        dD2 = -n / t + x / (sg * sg)
        if D1 > margin and dD1 > 0 and D2 > margin and dD2 > 0:
            return float(t)
        t += 0.25 * sg
    return None
