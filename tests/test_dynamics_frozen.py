"""Frozen-memory orbits, the invariant box and the curves' reach (kpverify.dynamics.frozen)."""

from __future__ import annotations

import math

import pytest

from kpverify import dynamics as D
from kpverify.curves import PiecewiseLinear
from kpverify.dynamics.frozen import (frozen_band, frozen_excursion, frozen_range, invariant_box, mean_of,
                                      reach_interval)
from kpverify.errors import ParameterError
from kpverify.operators import GeneralizedPlay, MSMAModel, Play, SaturatedPlay
from kpverify.signals import Constant, Sine

SIN = Sine(0.0, 0.3, 1.0, 0.0)  # r = 0.3 sin t, T = 2 pi, mean 0


def test_frozen_band_and_excursion_of_the_play():
    assert frozen_band(Play(1.0), 0.0) == pytest.approx((-1.0, 1.0))
    lo, hi = frozen_excursion(SIN, 1.0, 0.0)  # U(t) = 0.3 (1 - cos t)
    assert lo == pytest.approx(0.0, abs=1e-9) and hi == pytest.approx(0.6, abs=1e-6)
    assert mean_of(SIN) == pytest.approx(0.0, abs=1e-15)
    assert mean_of(Sine(0.7, 0.3, 2.0)) == pytest.approx(0.7)


def test_frozen_band_is_empty_beyond_the_curves():
    assert frozen_band(SaturatedPlay(0.5, 0.0, 1.0), 2.0) is None


def test_frozen_range_holds_frozen_periodic_states():
    # the band [-1, 1] at level 0, the excursion [0, 0.6]: u0 in [-1, 0.4] (less the quadrature pad)
    lo, hi, m = frozen_range(Play(1.0), SIN, 1.0)
    assert lo == pytest.approx(-1.0, abs=1e-5) and hi == pytest.approx(0.4, abs=1e-5) and m == pytest.approx(0.0)
    for u0 in (lo, hi, 0.5 * (lo + hi)):
        assert D.verify_periodic(Play(1.0), SIN, 1.0, (u0, m)).periodic
    # u_limits clip the range; an excursion wider than the band leaves none
    assert frozen_range(Play(1.0), SIN, 1.0, (-0.5, 0.0))[:2] == (-0.5, 0.0)
    assert frozen_range(Play(0.1), SIN, 1.0) is None


def test_invariant_box():
    assert invariant_box(Play(1.0), SIN, 0.0) == pytest.approx((-1.3, 1.3))
    assert invariant_box(Play(1.0), SIN, 5.0) == pytest.approx((-1.3, 5.0))
    assert invariant_box(SaturatedPlay(0.5, 0.0, 1.0), Sine(2.0, 0.5, 1.0), 0.0) is None
    box = invariant_box(MSMAModel(), Sine(1.0, 0.5, 1.0), 0.0)  # vector memory: the summed curves
    assert box is not None and box[0] <= 0.0 <= box[1]


def test_reach_interval():
    sat = SaturatedPlay(0.5, 0.0, 1.0)  # outputs in [0, 1], both attained
    assert reach_interval(sat, -4.0, 4.0) == pytest.approx((0.0, 1.0))
    assert reach_interval(sat, 0.5, 4.0) == pytest.approx((0.5, 1.0))
    assert reach_interval(sat, 2.0, 4.0) is None


@pytest.mark.xfail(strict=True, reason="known limitation kept for identical draws: an infinite unattained end "
                                       "gives nan (-inf + 1e-3 inf), so unbounded curves have no reach")
def test_reach_interval_of_unbounded_curves():
    lin = GeneralizedPlay(PiecewiseLinear.linear(1.0, 1.0), PiecewiseLinear.linear(1.0, -1.0))
    assert reach_interval(lin, -4.0, 4.0) == (-4.0, 4.0)


def test_frozen_orbits_need_a_periodic_input():
    with pytest.raises(ParameterError, match="r"):
        mean_of(Constant(1.0))
    assert math.isfinite(frozen_excursion(SIN, 2.0, 0.1)[1])
