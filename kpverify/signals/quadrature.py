"""Adaptive Gauss--Kronrod quadrature (G10/K21, QUADPACK qk21 constants).

``gk_adaptive`` integrates kernel(x) r(to_s(x)) on pieces it subdivides; ``kernel_quad``
integrates exp(-lam (t1 - s)) r(s) ds for SaturatingBurst and CallableSignal.  The
acceptance rules and the measured accuracy are in docs/signals.md.
"""

from __future__ import annotations

import math
import warnings

import numpy as np

from ..errors import ParameterError
from .doubledouble import EPS


_XK_POS = np.array([
    0.995657163025808080735527280689003, 0.973906528517171720077964012084452,
    0.930157491355708226001207180059508, 0.865063366688984510732096688423493,
    0.780817726586416897063717578345042, 0.679409568299024406234327365114874,
    0.562757134668604683339000099272694, 0.433395394129247190799265943165784,
    0.294392862701460198131126603103866, 0.148874338981631210884826001129720,
])
_WK_POS = np.array([
    0.011694638867371874278064396062192, 0.032558162307964727478818972459390,
    0.054755896574351996031381300244580, 0.075039674810919952767043140916190,
    0.093125454583697605535065465083366, 0.109387158802297641899210590325805,
    0.123491976262065851077958109831074, 0.134709217311473325928054001771707,
    0.142775938577060080797094273138717, 0.147739104901338491374841515972068,
])
_WK_0 = 0.149445554002916905664936468389821
_WG_POS = np.array([
    0.066671344308688137593568809893332, 0.149451349150580593145776339657697,
    0.219086362515982043995534934228163, 0.269266719309996355091226921569469,
    0.295524224714752870173892994651338,
])
_NODES = np.concatenate([-_XK_POS, [0.0], _XK_POS[::-1]])
_WK = np.concatenate([_WK_POS, [_WK_0], _WK_POS[::-1]])
_WG = np.zeros(21)
for _i, _j in enumerate(range(1, 10, 2)):
    _WG[_j] = _WG_POS[_i]
    _WG[20 - _j] = _WG_POS[_i]
del _i, _j


def _gk21(r, a, b, kernel, to_s):
    """K21, G10, int |f|, variation of r over the nodes, int |kernel| on each piece; f = kernel * r(to_s)."""
    c = 0.5 * (a + b)
    h = 0.5 * (b - a)
    x = c[:, None] + h[:, None] * _NODES[None, :]
    sx = x if to_s is None else to_s(x)
    rv = np.asarray(r(sx.ravel()), float).reshape(x.shape)
    if kernel is None:
        fx = rv
        kmass = 2.0 * h
    else:
        kv = kernel(x)
        fx = kv * rv
        kmass = h * (np.abs(kv) @ _WK)
    K = h * (fx @ _WK)
    G = h * (fx @ _WG)
    A = h * (np.abs(fx) @ _WK)
    tv = np.abs(np.diff(rv, axis=1)).sum(axis=1)
    return K, G, A, tv, kmass


def gk_adaptive(r, edges, kernel=None, to_s=None, rtol: float = 1e-14, max_evals: int = 4_000_000,
                max_rounds: int = 300) -> float:
    """int kernel(x) r(to_s(x)) dx over [edges[0], edges[-1]], subdividing the pieces between ``edges``.

    A piece is accepted when |K21 - G10| <= rtol * max(int_piece |f|, int |f| * width / total width)
    or when |K21 - G10| is below the rounding floor 8 eps |s| |r'| int_piece |kernel| that the
    time axis itself imposes (r is only known at doubles; s is the time argument of r).
    |K21 - G10| overestimates the K21 error by orders of magnitude for smooth integrands, so the
    returned value is typically accurate to a few ulps of int |f|.  When ``max_evals`` integrand
    evaluations do not suffice (e.g. millions of oscillations in the window) a RuntimeWarning
    gives the estimated error.
    """
    edges = np.unique(np.asarray(edges, float))
    if edges.size < 2:
        return 0.0
    W = float(edges[-1] - edges[0])
    a, b = edges[:-1], edges[1:]
    parts: list[float] = []
    abs_done = 0.0
    evals = 0
    for _ in range(max_rounds):
        K, G, A, tv, kmass = _gk21(r, a, b, kernel, to_s)
        evals += 21 * a.size
        err = np.abs(K - G)
        if not (np.all(np.isfinite(K)) and np.all(np.isfinite(A))):
            raise ParameterError("signal", "finite values on the integration window", "a non-finite integrand")
        est = abs_done + float(A.sum())
        w = b - a
        thr = rtol * np.maximum(A, est * w / W)
        if to_s is None:
            smax = np.maximum(np.abs(a), np.abs(b))
        else:
            smax = np.maximum(np.abs(to_s(a)), np.abs(to_s(b)))
        floor = 8.0 * EPS * smax * (tv / w) * kmass
        tiny = w <= 64 * EPS * np.maximum(np.abs(a), np.abs(b))
        ok = (err <= thr) | (err <= floor) | tiny
        if evals + 42 * int(np.count_nonzero(~ok)) > max_evals:
            bad = float(err[~ok].sum())
            warnings.warn(f"exp_integral: adaptive quadrature stopped after {evals} evaluations with an estimated "
                          f"error {bad:.3g} (int |f| ~ {est:.3g}); split the window", RuntimeWarning, stacklevel=4)
            ok[:] = True
        parts.extend(K[ok].tolist())
        abs_done += float(A[ok].sum())
        if np.all(ok):
            break
        a, b = a[~ok], b[~ok]
        m = 0.5 * (a + b)
        a, b = np.concatenate([a, m]), np.concatenate([m, b])
    else:  # pragma: no cover - max_rounds exhausted
        K = _gk21(r, a, b, kernel, to_s)[0]
        parts.extend(K.tolist())
    return math.fsum(parts)


def kernel_quad(rfun, t0: float, t1: float, lam: float, splits) -> float:
    """int_{t0}^{t1} exp(-lam (t1 - s)) r(s) ds by adaptive Gauss--Kronrod.

    On [max(t0, t1/2), t1] the rule works in u = t1 - s, which keeps the kernel exp(-lam u)
    exact at every node however large lam is (the nodes are small numbers near u = 0,
    where the kernel lives); below t1/2 it works in s, which keeps the nodes of r exact far
    from t1 (there the kernel is <= exp(-lam t1/2), so its node sensitivity lam*s*kernel is
    harmless).  ``splits`` are times in (t0, t1) where to split; the kernel adds
    u = m/lam, m = 1/4 .. 1024.
    """
    splits = np.asarray(splits, float)
    if lam > 0:
        splits = np.concatenate([splits, t1 - np.array([0.25, 0.5, 1, 2, 4, 8, 16, 32, 64, 128, 256, 512, 1024])
                                 / lam])
    splits = splits[(splits > t0) & (splits < t1)]
    mid = max(t0, 0.5 * t1)
    parts = []
    if mid > t0:
        es = np.unique(np.concatenate([[t0, mid], splits[splits < mid]]))
        ks = None
        if lam > 0:
            def ks(x):
                with np.errstate(over="ignore", under="ignore"):
                    return np.exp(-lam * (t1 - x))
        parts.append(gk_adaptive(rfun, es, kernel=ks))
    D = t1 - mid
    eu = np.unique(np.concatenate([[0.0, D], t1 - splits[splits > mid]]))
    eu = eu[(eu >= 0.0) & (eu <= D)]
    ku = None
    if lam > 0:
        def ku(u):
            with np.errstate(over="ignore", under="ignore"):
                return np.exp(-lam * u)
    parts.append(gk_adaptive(rfun, eu, kernel=ku, to_s=lambda u: t1 - u))
    return math.fsum(parts)
