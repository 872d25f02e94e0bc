"""SineTrain, the slowly converging oscillation (hard cases of arXiv:2603.03891's convergent-input theorem).

Values, constants, breakpoints and the exact integrals against an mpmath evaluation of the definition in
docs/signals.md (written here, sharing no code with kpverify.signals.sine_train), serialisation and bad
input, and the reference solver's Python loop against the 40-digit solver of tests/highprec.
"""

from __future__ import annotations

import json
import math
import sys
from pathlib import Path

import mpmath
import numpy as np
import pytest
from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st

from kpverify import GeneralizedPlay, PiecewiseLinear
from kpverify.errors import ParameterError, ParameterTypeError
from kpverify.signals import Constant, SineTrain, signal_from_dict
from kpverify.signals.program import signal_program
from kpverify.solvers import solve

sys.path.insert(0, str(Path(__file__).resolve().parent))
import highprec  # noqa: E402
from highprec import signals as hp_signals  # noqa: E402
from highprec.precision import to_mp  # noqa: E402

mpmath.mp.dps = 40


class MPTrain:
    """The definition of docs/signals.md in mpmath: the binary64 table, then exact real arithmetic."""

    def __init__(self, d):
        self.R, self.a, self.w = d["offset"], d["amplitude"], d["omega"]
        self.p, self.q, self.m = d["decay"], d["chirp"], int(d["half_periods"])
        self.t = [0.0]

    def _grow(self, t):
        while self.t[-1] <= t:
            k = len(self.t) - 1
            self.t.append(self.t[-1] + self.m * math.pi / (self.w * (k + 1.0) ** (-self.q)))

    def piece(self, t):
        self._grow(float(t))
        k = max(i for i, tk in enumerate(self.t) if mpmath.mpf(tk) <= t)
        return k

    def coeffs(self, k):
        """(t_k, nu_k, signed a_k) in mpmath."""
        tk, tk1 = mpmath.mpf(self.t[k]), mpmath.mpf(self.t[k + 1])
        ak = mpmath.mpf(self.a * (k + 1.0) ** (-self.p)) * (-1 if (k * self.m) % 2 else 1)
        return tk, self.m * mpmath.pi / (tk1 - tk), ak

    def value(self, t):
        t = mpmath.mpf(t)
        tk, nu, ak = self.coeffs(self.piece(t))
        return mpmath.mpf(self.R) + ak * mpmath.sin(nu * (t - tk))

    def deriv(self, t):
        t = mpmath.mpf(t)
        tk, nu, ak = self.coeffs(self.piece(t))
        return ak * nu * mpmath.cos(nu * (t - tk))

    def exp_integral(self, t0, t1, lam):
        self._grow(t1)
        pts = [t0] + [b for b in self.t if t0 < b < t1] + [t1]
        lam, T1 = mpmath.mpf(lam), mpmath.mpf(t1)
        return mpmath.fsum(mpmath.quad(lambda s: mpmath.exp(-lam * (T1 - s)) * self.value(s),
                                       [mpmath.mpf(a), mpmath.mpf(b)]) for a, b in zip(pts[:-1], pts[1:]))


TRAINS = [
    SineTrain(1.0, 0.3, 0.3, 0.5, 0.5, 1),  # the sweeping train: a_k / omega_k constant
    SineTrain(0.7, -0.2, 3.0, 1.0, 0.0, 2),  # constant frequency, two half periods a piece
    SineTrain(2.0, 0.45, 1.7, 0.25, 0.125, 1),
    SineTrain(0.0, 1e-3, 12.0, 0.75, 0.75, 3),
]


@pytest.mark.parametrize("r", TRAINS, ids=str)
def test_values_and_derivatives_match_the_definition(r):
    mp = MPTrain(r.to_dict())
    ts = np.concatenate([np.linspace(0.0, r.piece_start(12), 97), [r.piece_start(k) for k in range(1, 12)]])
    for t in ts:
        assert float(r(float(t))) == pytest.approx(float(mp.value(t)), abs=1e-14 * (1 + abs(r.offset)))
        scale = abs(r.amplitude) * r.omega
        assert float(r.derivative(float(t))) == pytest.approx(float(mp.deriv(t)), abs=1e-12 * scale)
    vec = r(ts)  # the array path against the definition too
    assert vec.shape == ts.shape
    assert np.allclose(vec, [float(mp.value(t)) for t in ts], rtol=0, atol=1e-14 * (1 + abs(r.offset)))


@pytest.mark.parametrize("r", TRAINS, ids=str)
def test_continuous_with_a_zero_at_every_breakpoint_and_sign_kept(r):
    for k in range(1, 20):
        tk = r.piece_start(k)
        before, after = float(r(float(np.nextafter(tk, 0)))), float(r(tk))
        assert after == pytest.approx(r.offset, abs=1e-15 * max(1.0, abs(r.offset)))
        assert abs(before - after) <= 1e-12 * abs(r.amplitude) * r.omega * tk + 1e-15
        d0 = float(r.derivative(float(np.nextafter(tk, 0))))
        d1 = float(r.derivative(tk))
        assert d0 * d1 > 0  # r' keeps its sign across a breakpoint
    bps = r.breakpoints(0.0, r.piece_start(10) + 1e-9)
    assert np.array_equal(bps, [r.piece_start(k) for k in range(1, 11)])
    assert r.next_breakpoint(r.piece_start(3)) == r.piece_start(4)
    with pytest.raises(ParameterError) as e:
        r.breakpoints(0.0, math.inf)
    assert e.value.parameter == "t1"


@pytest.mark.parametrize("r", TRAINS, ids=str)
def test_extrema_bounds_lipschitz_and_envelope(r):
    T = r.piece_start(10)
    ext = r.monotonicity_breaks(0.0, T)
    assert len(ext) == 10 * r.half_periods
    for t in ext:  # the sign of r' changes at each listed extremum
        h = 1e-7 * T
        assert r.derivative(t - h) * r.derivative(t + h) < 0
    t = np.linspace(0.0, T, 20001)
    v, d = r(t), r.derivative(t)
    lo, hi = r.bounds
    assert lo <= v.min() and v.max() <= hi
    assert max(abs(v.min() - lo), abs(v.max() - hi)) < 1e-3 * abs(r.amplitude)  # attained at lobe tops
    assert np.abs(d).max() <= r.lipschitz
    assert np.abs(d).max() >= 0.99 * r.lipschitz
    for a, b in [(0.0, 0.1 * T), (0.3 * T, 0.31 * T), (0.5 * T, T), (0.2 * T, 0.2 * T)]:
        dl, dh = r.derivative_bounds(a, b)
        sub = r.derivative(np.linspace(a, b, 2001)[:-1] if b > a else np.array([a]))
        assert dl <= sub.min() and sub.max() <= dh
        assert r.lipschitz_on(a, b) >= np.abs(sub).max()
    for t0 in (0.0, 0.4 * T, 0.9 * T):
        later = r(np.linspace(t0, T, 5001))
        assert np.abs(later - r.offset).max() <= r.envelope(t0) + 4e-16 * max(1.0, abs(r.offset))  # float r
    assert r.limit == r.offset and r.period is None


@pytest.mark.parametrize("r", TRAINS, ids=str)
def test_exp_integral_matches_mpmath_quadrature_of_the_definition(r):
    mp = MPTrain(r.to_dict())
    T = r.piece_start(8)
    windows = [(0.0, T, 0.0), (0.0, T, 0.5), (0.1 * T, 0.9 * T, 3.0), (0.37 * T, 0.37 * T + 1e-6, 2.0),
               (r.piece_start(2), r.piece_start(3), 1e-9), (0.2 * T, 0.8 * T, 400.0), (0.5 * T, 0.6 * T, 0.0)]
    for t0, t1, lam in windows:
        ref = mp.exp_integral(t0, t1, lam)
        scale = float(mpmath.quad(lambda s: mpmath.exp(-lam * (t1 - s)), [t0, t1])) * (abs(r.offset) + abs(r.amplitude))
        got = r.exp_integral(t0, t1, lam)
        assert abs(got - float(ref)) <= 1e-13 * max(scale, 1e-300), (t0, t1, lam, got, ref)
    assert r.integral(0.0, T) == pytest.approx(float(mp.exp_integral(0.0, T, 0.0)), rel=1e-13)


@settings(max_examples=25, deadline=None, suppress_health_check=list(HealthCheck))
@given(st.floats(0.0, 1.0), st.floats(0.0, 1.0), st.floats(0.0, 50.0), st.sampled_from(TRAINS[:3]))
@example(0.0, 4.916645621334945e-257, 4.916645621334945e-257, TRAINS[0])  # lam (t1 - t0) underflows to 0
def test_exp_integral_on_random_windows(x, y, lam, r):
    mp = MPTrain(r.to_dict())
    T = r.piece_start(6)
    t0, t1 = sorted((x * T, y * T))
    ref = mp.exp_integral(t0, t1, lam)
    x = lam * (t1 - t0)  # int e^{-lam (t1 - s)} ds = -expm1(-x) / lam, = t1 - t0 where x underflows to 0
    scale = (t1 - t0 if x == 0 else -math.expm1(-x) / lam) * (abs(r.offset) + abs(r.amplitude))
    assert abs(r.exp_integral(t0, t1, lam) - float(ref)) <= 1e-13 * scale + 1e-300


@pytest.mark.parametrize("r", TRAINS, ids=str)
def test_round_trips_through_json(r):
    back = signal_from_dict(json.loads(json.dumps(r.to_dict())))
    assert back == r and isinstance(back, SineTrain)
    T = r.piece_start(5)
    assert back(0.3 * T) == r(0.3 * T) and back.exp_integral(0.0, T, 1.0) == r.exp_integral(0.0, T, 1.0)
    d = {k: v for k, v in r.to_dict().items() if k not in ("chirp", "half_periods")}
    assert signal_from_dict(d) == SineTrain(r.offset, r.amplitude, r.omega, r.decay)


@pytest.mark.parametrize("kwargs, name, exc", [
    (dict(decay=0.0), "decay", ParameterError),
    (dict(decay=-1.0), "decay", ParameterError),
    (dict(decay=11.0), "decay", ParameterError),
    (dict(chirp=-0.5), "chirp", ParameterError),
    (dict(chirp=math.inf), "chirp", ParameterError),
    (dict(omega=0.0), "omega", ParameterError),
    (dict(offset=math.nan), "offset", ParameterError),
    (dict(amplitude="1"), "amplitude", ParameterTypeError),
    (dict(half_periods=0), "half_periods", ParameterError),
    (dict(half_periods=1.5), "half_periods", ParameterError),
    (dict(half_periods=True), "half_periods", ParameterTypeError),
    (dict(half_periods="2"), "half_periods", ParameterTypeError),
])
def test_bad_parameters_name_the_field(kwargs, name, exc):
    args = dict(offset=1.0, amplitude=0.2, omega=1.0, decay=0.5) | kwargs
    with pytest.raises(exc) as e:
        SineTrain(**args)
    assert e.value.parameter == name
    d = {"kind": "sine_train", **args}
    with pytest.raises(exc) as e:
        signal_from_dict(d)
    assert e.value.parameter == name


def test_dict_fields_checked():
    with pytest.raises(ParameterError) as e:
        signal_from_dict({"kind": "sine_train", "offset": 1.0, "amplitude": 0.2, "omega": 1.0})
    assert e.value.parameter == "decay"
    with pytest.raises(ParameterError) as e:
        signal_from_dict({"kind": "sine_train", "offset": 1.0, "amplitude": 0.2, "omega": 1.0, "decay": 1.0,
                          "phase": 0.0})
    assert e.value.parameter == "phase"
    assert SineTrain(1.0, 0.2, 1.0, 0.5, half_periods=2.0).half_periods == 2


def test_too_many_pieces_names_omega():
    r = SineTrain(1.0, 0.2, 1e6, 0.5)
    with pytest.raises(ParameterError) as e:
        r(1e4)
    assert e.value.parameter == "omega"


# --- the reference solver's Python loop against the 40-digit solver ---------------------------------------
class _HPTrain(hp_signals.MPSignal):
    """highprec's signal for this kind (Taylor coefficients of the piece's sine), from ``MPTrain``."""

    def __init__(self, d):
        self.mp = MPTrain(d)
        self.R = to_mp(d["offset"])

    def taylor(self, t, N):
        k = self.mp.piece(t)
        tk, nu, ak = self.mp.coeffs(k)
        out = [ak * c for c in hp_signals._sin_series(nu, nu * (t - tk), N)]
        out[0] += self.R
        return out

    def breakpoints(self, t_end):
        self.mp._grow(float(t_end))
        return [mpmath.mpf(b) for b in self.mp.t[1:] if b <= t_end]


@pytest.fixture
def highprec_train(monkeypatch):
    monkeypatch.setitem(hp_signals._SIGNALS, "sine_train", _HPTrain)


FLAT_PLAY = GeneralizedPlay(PiecewiseLinear([-2.0, 0.0, 3.0, 5.0], [0.0, 1.0, 1.0, 2.0]),
                            PiecewiseLinear([-1.0, 1.0, 4.0, 6.0], [0.0, 0.5, 0.5, 1.5]))


@pytest.mark.parametrize("r, K, u0, w0", [
    (SineTrain(1.0, 0.3, 0.3, 0.5, 0.5, 1), 2.0, 1.5, 1.0),  # on the flat of gamma_l at R_inf: a sweep
    (SineTrain(1.0, 0.3, 0.3, 0.5, 0.5, 1), 2.0, -1.0, None),  # reaches the flat first
    (SineTrain(0.8, -0.25, 2.0, 0.5, 0.0, 2), 5.0, 4.5, 0.7),  # shrinking sweep inside the band
])
def test_reference_python_loop_matches_highprec(highprec_train, r, K, u0, w0):
    assert signal_program(r) is None and signal_program(r + Constant(0.0)) is None  # no compiled form
    T = r.piece_start(6)
    sol = solve(FLAT_PLAY, r, K=K, u0=u0, w0=w0, t_end=T, method="reference")
    assert sol.success
    times = np.unique(np.concatenate([np.linspace(0.0, T, 61), sol.t]))
    hp = highprec.solve_highprec(FLAT_PLAY, r, K=K, u0=u0, w0=w0, t_end=T, times=times)
    u, w = sol.at(times)
    err = max(np.max(np.abs(u - hp.u)), np.max(np.abs(w - hp.w)))
    assert err <= max(sol.error_estimate, 1e-12), (err, sol.error_estimate)
    assert err <= 1e-9
    # the Sum falls back to the Python loop too, with the same solution
    sol2 = solve(FLAT_PLAY, r + Constant(0.0), K=K, u0=u0, w0=w0, t_end=T, method="reference")
    assert np.max(np.abs(sol2.at(times)[0] - u)) <= 1e-12
