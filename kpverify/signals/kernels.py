"""Integrals against the exponential kernel exp(-lam (t1 - s)), in closed form.

The building blocks of ``Signal.exp_integral`` (the reference solver's E(t_a, t; lam)):
phi1 = int_0^D exp(-lam u) du and psi (the linear part), with series where the closed
forms cancel; sums over linear pieces; the head/periods/tail reduction of periodic
signals.  Every factor is exp(-x) with x >= 0: nothing overflows for any lam >= 0.
"""

from __future__ import annotations

import math

import numpy as np


def phi1D(lam: float, D):
    """int_0^D exp(-lam u) du = (1 - exp(-lam D)) / lam, accurate for every lam*D >= 0."""
    D = np.asarray(D, float)
    if lam == 0.0:
        return D.copy()
    with np.errstate(over="ignore", invalid="ignore"):
        x = lam * D
        return np.where(x < 1e-8, D * (1.0 - 0.5 * x + x * x / 6.0), -np.expm1(-x) / lam)


INV_FACT = tuple(1.0 / math.factorial(k) for k in range(23))
INV_FACT_PHI1 = INV_FACT[21:0:-1]  # 1/21!, ..., 1/1!: the Horner coefficients of phi1 (Sine)


def phi1_series(z: complex) -> complex:
    """phi1(z) = (1 - e^{-z})/z = sum_k (-z)^k/(k+1)! by Horner from k = 21 (for |z| <= 1: Sine, SineTrain)."""
    mz = -z
    acc = complex(INV_FACT[21])
    for c in INV_FACT_PHI1:
        acc = acc * mz + c
    return acc

# psi(x) = (1 - e^{-x}(1 + x)) / x^2 = sum_j (-1)^j (j+1)/(j+2)! x^j
_PSI_COEF = tuple((-1) ** j * (j + 1) / math.factorial(j + 2) for j in range(22))


def psiD(lam: float, D):
    """int_0^D exp(-lam u) (u / D) du (0 for D = 0), accurate for every lam*D >= 0."""
    D = np.asarray(D, float)
    if lam == 0.0:
        return 0.5 * D
    out = np.zeros_like(D)
    with np.errstate(over="ignore", invalid="ignore"):
        x = lam * D
        small = x < 1.0
        if np.any(small):
            xs = x[small]
            acc = np.full_like(xs, _PSI_COEF[-1])
            for c in reversed(_PSI_COEF[:-1]):
                acc = acc * xs + c
            out[small] = D[small] * acc
        big = ~small
        if np.any(big):
            xl = x[big]
            ex = np.exp(-xl)
            num = -np.expm1(-xl) - np.where(xl > 800.0, 0.0, xl * ex)
            out[big] = num / (lam * xl)
    return out


def phi1(lam: float, D: float) -> float:
    """``phi1D`` for one float D (the series below lam D = 1e-8: exact also for a subnormal lam)."""
    if lam == 0.0:
        return D
    x = lam * D
    if x < 1e-8:
        return D * (1.0 - 0.5 * x + x * x / 6.0)
    return -math.expm1(-x) / lam


_PSI_REV = tuple(reversed(_PSI_COEF[:-1]))


def psi(lam: float, D: float) -> float:
    """``psiD`` for one float D."""
    if lam == 0.0:
        return 0.5 * D
    x = lam * D
    if x < 1.0:
        acc = _PSI_COEF[-1]
        for c in _PSI_REV:
            acc = acc * x + c
        return D * acc
    num = -math.expm1(-x) - (0.0 if x > 800.0 else x * math.exp(-x))
    return num / (lam * x)


def linear_pieces_exp(ta, tb, va, vb, t_end: float, lam: float) -> float:
    """sum over pieces of int_{ta}^{tb} exp(-lam (t_end - s)) v(s) ds, v linear from va to vb.

    A few pieces (the solver's windows) in plain floats, many with numpy.
    """
    if len(ta) <= 16:
        parts = []
        for a, b, u, v in zip(ta, tb, va, vb):
            D = b - a
            local = v * phi1(lam, D) - (v - u) * psi(lam, D)
            if lam != 0.0:
                local = local * math.exp(-lam * (t_end - b))
            parts.append(local)
        return math.fsum(parts)
    ta = np.asarray(ta, float)
    tb = np.asarray(tb, float)
    va = np.asarray(va, float)
    vb = np.asarray(vb, float)
    if ta.size == 0:
        return 0.0
    D = tb - ta
    local = vb * phi1D(lam, D) - (vb - va) * psiD(lam, D)
    if lam != 0.0:
        with np.errstate(over="ignore"):
            local = local * np.exp(-lam * (t_end - tb))
    return math.fsum(local.tolist())


def geometric_periods(lam: float, T: float, k: int) -> float:
    """sum_{j=0}^{k-1} exp(-lam j T)."""
    if k <= 0:
        return 0.0
    if lam == 0.0:
        return float(k)
    den = math.expm1(-lam * T)
    if den == 0.0:  # pragma: no cover - lam*T below ~1e-308
        return float(k)
    return math.expm1(-lam * T * k) / den


def periodic_exp_integral(T: float, local, t0: float, t1: float, lam: float) -> float:
    """exp_integral of a T-periodic signal from its one-period version ``local(a, b, lam)``, 0<=a<=b<=T."""
    D = t1 - t0
    s0 = math.fmod(t0, T)
    head_len = T - s0
    if D <= head_len:
        return local(s0, s0 + D, lam)
    head = local(s0, T, lam)
    rest = D - head_len
    k = int(math.floor(rest / T))
    tail_len = rest - k * T
    if tail_len < 0.0:
        k -= 1
        tail_len = rest - k * T
    if tail_len > T:  # rounding
        k += 1
        tail_len = max(0.0, rest - k * T)
    one = local(0.0, T, lam) if k > 0 else 0.0
    tail = local(0.0, tail_len, lam) if tail_len > 0 else 0.0
    if lam == 0.0:
        return math.fsum([head, one * k, tail])
    w_head = math.exp(-lam * (tail_len + k * T))
    w_full = math.exp(-lam * tail_len)
    return math.fsum([w_head * head, w_full * one * geometric_periods(lam, T, k), tail])
