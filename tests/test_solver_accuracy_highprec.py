"""highprec (tests/highprec/) checked by itself: against closed-form solutions (linear H under a
sine, a play under a constant input), against mpmath.quad inside a play with a sparse Taylor series,
and against itself at a lower order and a looser tolerance.
"""

from __future__ import annotations

import sys
from pathlib import Path

import mpmath
import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from highprec import HighPrecSolver, solve_highprec  # noqa: E402

from kpverify import GeneralizedPlay, MSMAModel, PiecewiseLinear, Play  # noqa: E402
from kpverify.signals import Constant, SaturatingBurst, Sine  # noqa: E402


# ---------------------------------------------------------------------------------------------
# highprec checks itself
# ---------------------------------------------------------------------------------------------
def test_highprec_linear_h_closed_form():
    """H = k u, r = A0 + A sin(w t + phi): u in closed form, to 1e-25."""
    k, K, A0, A, w, phi, u0 = 0.75, 20.0, 0.4, 1.3, 7.0, 0.3, -0.2
    op = GeneralizedPlay(PiecewiseLinear.linear(k), PiecewiseLinear.linear(k))
    times = np.linspace(0.0, 1.5, 7)
    res = solve_highprec(op, Sine(A0, A, w, phi), K=K, u0=u0, t_end=1.5, times=times)
    with mpmath.workdps(40):
        k, K, A0, A, w, phi, u0 = (mpmath.mpf(v) for v in (k, K, A0, A, w, phi, u0))
        lam = k * K
        for t, u in zip(times, res.u_mp):
            t = mpmath.mpf(t)
            ex = mpmath.exp(-lam * t)
            th = w * t + phi
            periodic = lam * mpmath.sin(th) - w * mpmath.cos(th)
            start = lam * mpmath.sin(phi) - w * mpmath.cos(phi)
            exact = u0 * ex + K * A0 * (1 - ex) / lam + K * A * (periodic - ex * start) / (lam ** 2 + w ** 2)
            assert abs(u - exact) < 1e-25


def test_highprec_play_step_closed_form():
    """Play(a) from u = w = 0 under r = R: u = K R t until u = a, then u = R + a - R exp(-K (t - t1))."""
    a, R, K = 0.5, 2.0, 3.0
    times = np.linspace(0.0, 1.0, 11)
    res = solve_highprec(Play(a), Constant(R), K=K, u0=0.0, w0=0.0, t_end=1.0, times=times)
    with mpmath.workdps(40):
        t1 = mpmath.mpf(a) / (K * R)
        for t, u, w in zip(times, res.u_mp, res.w_mp):
            t = mpmath.mpf(t)
            exact = K * R * t if t <= t1 else R + a - R * mpmath.exp(-K * (t - t1))
            assert abs(u - exact) < 1e-28
            assert abs(w - max(0, exact - a)) < 1e-28
    assert {e.kind for e in res.events} == {"piece"}  # gamma_r reached at u = a (and its knot u = 1 passed)
    assert any(abs(e.u - a) < 1e-15 and abs(e.t - a / (K * R)) < 1e-15 for e in res.events)


def test_highprec_pure_integral_sparse_series():
    """Inside a play (H = w constant) u = u0 + K int_0^t (r - w): checked by mpmath.quad.

    The burst with n = 6 has a sparse Taylor series at t = 0 (only every 6th coefficient); an
    earlier step-size rule that looked at the last two coefficients ran one step across the
    whole rise of t^6/(h^6 + t^6) and was off by 1e-3 here.
    """
    op = GeneralizedPlay(PiecewiseLinear([-0.048, 0.289], [0.202, 1.316], "linear"),
                         PiecewiseLinear([1.666, 2.003], [-0.229, 0.885], "linear"))
    r = SaturatingBurst(-1.351, 0.214, 6.0, 0.39, 0.061, 2.152, 242.798)
    K, u0, t_end = 0.1015, 1.757, 1.0
    times = np.linspace(0.0, t_end, 6)
    res = solve_highprec(op, r, K=K, u0=u0, t_end=t_end, times=times)
    with mpmath.workdps(40):
        a1, h, sig, mu, om = (mpmath.mpf(v) for v in (-1.351, 0.39, 0.061, 2.152, 242.798))
        c = mpmath.mpf(0.214) / (sig * mpmath.sqrt(2 * mpmath.pi))
        w = res.w_mp[0]

        def f(t):
            return a1 * t ** 6 / (h ** 6 + t ** 6) + c * mpmath.exp(-(t - mu) ** 2 / (2 * sig ** 2)) * mpmath.sin(om * t)
        for t, u, wt in zip(times, res.u_mp, res.w_mp):
            assert wt == w  # H stays inside the play
            exact = u0 + K * (mpmath.quad(f, mpmath.linspace(0, t, 9)) - w * t) if t > 0 else mpmath.mpf(u0)
            assert abs(u - exact) < 1e-25


def test_highprec_is_converged():
    """Lower order and looser tolerance give the same answer on the Fig. 4 input (a Taylor-truncation check)."""
    op, r = MSMAModel(), SaturatingBurst.paper_fig4()
    times = np.linspace(0.0, 0.6, 13)
    a = HighPrecSolver(op.to_dict(), r.to_dict(), 50.0).solve(0.0, None, 0.6, times)
    b = HighPrecSolver(op.to_dict(), r.to_dict(), 50.0, order=20, tol=1e-24).solve(0.0, None, 0.6, times)
    diff = max(abs(x - y) for x, y in zip(a.u_mp + a.w_mp, b.u_mp + b.w_mp))
    assert diff < 1e-20
    assert len(a.turn_times()) == len(b.turn_times()) >= 1
