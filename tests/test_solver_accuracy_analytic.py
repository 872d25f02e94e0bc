"""kpverify.solve against known behaviour: forward Euler converges at first order to the reference
method, and for a linear H = k u the steady-state error amplitude under a sine is the first-order
high-pass prediction A w / sqrt(w^2 + (kK)^2).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.optimize import minimize_scalar

from kpverify import GeneralizedPlay, MSMAModel, PiecewiseLinear
from kpverify.signals import Sine
from kpverify.solvers import solve


# ---------------------------------------------------------------------------------------------
# forward Euler: first order
# ---------------------------------------------------------------------------------------------
def test_euler_converges_at_first_order():
    op, r, K, t_end = MSMAModel(), Sine.paper_fig5(1.0), 10.0, 1.0
    ref = solve(op, r, K=K, u0=0.0, t_end=t_end)
    dts = [1e-3, 5e-4, 2.5e-4, 1.25e-4]
    common = np.linspace(0.0, t_end, 201)  # on every grid (multiples of 5e-3)
    u_ref, w_ref = ref.at(common)
    errs = []
    for dt in dts:
        e = solve(op, r, K=K, u0=0.0, t_end=t_end, method="euler", dt=dt)
        idx = np.searchsorted(e.t, common - 1e-12)
        assert np.allclose(e.t[idx], common, atol=1e-12, rtol=0)
        errs.append(max(np.max(np.abs(e.u[idx] - u_ref)), np.max(np.abs(e.w[idx] - w_ref))))
    slope = np.polyfit(np.log(dts), np.log(errs), 1)[0]
    assert 0.9 <= slope <= 1.1, (slope, errs)
    local = np.diff(np.log(errs)) / np.diff(np.log(dts))
    assert np.all((local > 0.9) & (local < 1.1)), local


# ---------------------------------------------------------------------------------------------
# linear H: first-order high-pass
# ---------------------------------------------------------------------------------------------
@pytest.mark.parametrize("k,K,hz", [(1.0, 10.0, 1.0), (0.5, 50.0, 10.0), (2.0, 10.0, 0.5)])
def test_linear_h_high_pass_amplitude(k, K, hz):
    """H(u) = k u: e = r - k u obeys e' = r' - kK e, so e is r high-passed, |e| -> A w / sqrt(w^2 + (kK)^2)."""
    op = GeneralizedPlay(PiecewiseLinear.linear(k), PiecewiseLinear.linear(k))
    r = Sine.from_hz(1.1, 1.0, hz, -math.pi / 2)
    lam, period = k * K, 2 * math.pi / r.omega
    t_ss = 30.0 / lam  # the transient e^{-lam t} is below 1e-13 after t_ss
    t_end = t_ss + period
    sol = solve(op, r, K=K, u0=0.0, t_end=t_end)
    tt = np.linspace(t_ss, t_end, 401)
    e = sol.error_at(r, tt)
    peaks = []
    for sign in (1.0, -1.0):
        i = int(np.argmax(sign * e))
        a, b = tt[max(i - 1, 0)], tt[min(i + 1, tt.size - 1)]
        res = minimize_scalar(lambda t: -sign * float(sol.error_at(r, t)[0]), bounds=(a, b), method="bounded",
                              options={"xatol": 1e-12})
        peaks.append(-res.fun)
    pred = r.amplitude * r.omega / math.sqrt(r.omega ** 2 + lam ** 2)
    for amp in peaks:  # both the max and the -min: the DC part of r is fully rejected
        assert abs(amp / pred - 1) <= 1e-6, (amp, pred)
