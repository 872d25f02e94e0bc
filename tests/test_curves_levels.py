"""Level sets and crossings of non-decreasing curves (kpverify.curves.levels): flats, kinks, knots, extensions."""

from __future__ import annotations

import math

import numpy as np
import pytest

from kpverify.curves import (LogisticCurve, PiecewiseLinear, TanhCurve, approach_slope, crossing, curve_levels,
                             curve_levels_interior_first, first_reach, last_below, level_set)
from kpverify.errors import ParameterTypeError

#: 0 left of 0, flat at 1 on [1, 2], 2 right of 3 (saturating)
STAIR = PiecewiseLinear([0.0, 1.0, 2.0, 3.0], [0.0, 1.0, 1.0, 2.0])
#: 2x + 1, linearly extended
LINE = PiecewiseLinear([0.0, 1.0], [1.0, 3.0], extrapolation="linear")
TANH = TanhCurve(0.0, 3.0, 1.0, 1.0)


# --- crossing at a knot value (issue #10: the slope must be that of the piece the motion comes from) --------
@pytest.mark.parametrize("x, y, d, u, slope", [
    # rising into a flat top: the level set of 0.1 lands an ulp right of the knot 0.1
    ([0.0, 0.1], [0.0, 0.1], +1, -1.0, 1.0),
    # a flat bottom, then rising: the level set of 0.1 lands an ulp left of the knot 0.1
    ([0.1, 0.2], [0.1, 0.2], -1, 1.0, 1.0),
    # kink at 0.1, slope 1 below, 2 above; the level set lands right of the knot
    ([-1.0, 0.0, 0.1, 1.0], [-2.0, 0.0, 0.1, 1.9], +1, -0.5, 1.0),
    # kink at 0.1, slope 7 below, 4/9 above; the level set lands left of the knot
    ([-1.0, 0.0, 0.1, 1.0], [-1.0, 0.0, 0.7, 1.1], -1, 0.8, 0.4 / 0.9),
])
def test_crossing_at_a_knot_value_reports_the_slope_the_motion_comes_from(x, y, d, u, slope):
    phi = PiecewiseLinear(x, y)
    knot = [k for k, v in zip(x, y) if v in (0.1, 0.7)][0]
    R = phi(knot)
    v, s = crossing(phi, u, d, R)
    assert v != knot and abs(v - knot) <= 4 * np.spacing(knot)  # the premise: an ulp or so off the knot
    assert s == pytest.approx(slope, rel=1e-12)
    assert s == approach_slope(phi, v, d)


@pytest.mark.parametrize("d, u, slope", [(+1, -0.5, 1.0), (-1, 0.8, 2.0)])
def test_crossing_at_a_knot_value_from_both_sides(d, u, slope):
    """The same knot level reached from below (piece of slope 1) and from above (piece of slope 2)."""
    phi = PiecewiseLinear([-1.0, 0.0, 0.1, 1.0], [-2.0, 0.0, 0.1, 1.9])
    v, s = crossing(phi, u, d, 0.1)
    assert v == pytest.approx(0.1, abs=1e-15) and s == pytest.approx(slope, rel=1e-12)


def test_crossing_exactly_at_a_knot():
    phi = PiecewiseLinear([0.0, 1.0, 2.0], [0.0, 1.0, 3.0])  # slope 1 then 2, level set of 1 is exactly {1}
    assert crossing(phi, 0.0, +1, 1.0) == (1.0, 1.0)
    assert crossing(phi, 2.0, -1, 1.0) == (1.0, 2.0)


def test_crossing_onto_a_flat_stops_at_its_near_end():
    assert crossing(STAIR, 0.0, +1, 1.0) == (1.0, 1.0)  # from below: the start of the flat [1, 2]
    assert crossing(STAIR, 3.0, -1, 1.0) == (2.0, 1.0)  # from above: its end


def test_crossing_diverges_or_is_undecided():
    assert crossing(STAIR, 0.0, +1, 2.5) == ("diverge", None)  # above the sup
    assert crossing(STAIR, 3.0, -1, -0.5) == ("diverge", None)  # below the inf
    assert crossing(STAIR, -5.0, +1, 0.0) == (None, None)  # the flat left end: the level set reaches -inf
    assert crossing(STAIR, 3.0, -1, 0.0) == (0.0, 1.0)  # its right end, approached along the slope-1 piece
    assert crossing(TANH, 0.0, +1, 3.0) == ("diverge", None)  # sup approached, never attained


def test_crossing_of_a_smooth_curve():
    v, s = crossing(TANH, 0.0, +1, 1.5)
    assert v == pytest.approx(1.0, abs=1e-12) and s == pytest.approx(1.5, rel=1e-6)
    v, s = crossing(TANH, 3.0, -1, 1.5)
    assert v == pytest.approx(1.0, abs=1e-12) and s == pytest.approx(1.5, rel=1e-6)


def test_crossing_on_a_linear_extension():
    assert crossing(LINE, 0.0, +1, 7.0) == (3.0, 2.0)
    assert crossing(LINE, 0.0, -1, -3.0) == (-2.0, 2.0)


def test_approach_slope_of_the_extensions():
    assert approach_slope(STAIR, 5.0, +1) == 0.0 and approach_slope(STAIR, -5.0, -1) == 0.0
    assert approach_slope(LINE, 5.0, -1) == 2.0 and approach_slope(LINE, -5.0, +1) == 2.0


def test_the_constant_input_limit_reports_the_approach_slope_at_a_knot():
    from kpverify import dynamics as ci
    from kpverify.operators import GeneralizedPlay

    op = GeneralizedPlay(PiecewiseLinear([-0.1, 0.0], [0.0, 0.1]), PiecewiseLinear([0.0, 0.1], [0.0, 0.1]))
    lim = ci.constant_input_limit(op, 0.1, 0.0, 0.0)  # up along gamma_r (slope 1) to its flat top at 0.1
    assert lim.kind == "point" and lim.value == pytest.approx(0.1, abs=1e-15) and lim.slope == 1.0


# --- level_set -----------------------------------------------------------------------------------------
def test_level_set_on_flats_kinks_and_extensions():
    assert level_set(STAIR, 1.0) == (1.0, 2.0)
    assert level_set(STAIR, 0.0) == (-math.inf, 0.0) and level_set(STAIR, 2.0) == (3.0, math.inf)
    assert level_set(STAIR, 0.5) == (0.5, 0.5)
    assert level_set(STAIR, 2.5) is None and level_set(STAIR, -0.5) is None
    assert level_set(LINE, -3.0) == (-2.0, -2.0) and level_set(LINE, 7.0) == (3.0, 3.0)


def test_level_set_of_smooth_curves():
    lo, hi = level_set(TANH, 1.5)
    assert lo == pytest.approx(1.0, abs=1e-12) and lo <= hi <= np.nextafter(lo, math.inf)
    assert level_set(TANH, 3.0) is None and level_set(TANH, 0.0) is None  # bounds never attained
    assert level_set(TANH, 4.0) is None and level_set(TANH, -1.0) is None
    lo, hi = level_set(LogisticCurve(-1.0, 2.0, 0.5, 0.7), 0.5)
    assert lo == pytest.approx(0.5, abs=1e-12) and lo <= hi


# --- first_reach / last_below ----------------------------------------------------------------------------
def test_first_reach_and_last_below_on_a_flat():
    assert first_reach(STAIR, 1.0) == 1.0 and last_below(STAIR, 1.0) == 2.0
    assert first_reach(STAIR, 1.5) == 2.5 and last_below(STAIR, 1.5) == 2.5


def test_first_reach_and_last_below_at_the_flat_ends_and_beyond_the_range():
    assert first_reach(STAIR, 0.0) == -math.inf and last_below(STAIR, 2.0) == math.inf
    assert first_reach(STAIR, 2.5) is None and last_below(STAIR, -0.5) is None  # unattained levels
    assert first_reach(STAIR, -0.5) == -math.inf and last_below(STAIR, 2.5) == math.inf


def test_first_reach_and_last_below_at_a_kink():
    kink = PiecewiseLinear([0.0, 1.0, 2.0], [0.0, 1.0, 3.0])
    assert first_reach(kink, 1.0) == 1.0 and last_below(kink, 1.0) == 1.0


def test_first_reach_and_last_below_on_a_linear_extension():
    assert first_reach(LINE, -3.0) == -2.0 and last_below(LINE, 7.0) == 3.0


def test_first_reach_and_last_below_of_a_smooth_curve():
    assert first_reach(TANH, 1.5) == pytest.approx(1.0, abs=1e-12)
    assert last_below(TANH, 1.5) == pytest.approx(1.0, abs=1e-12)
    assert first_reach(TANH, 3.0) is None and last_below(TANH, 0.0) is None  # bounds never attained
    assert first_reach(TANH, -1.0) == -math.inf and last_below(TANH, 4.0) == math.inf


# --- curve_levels -----------------------------------------------------------------------------------------
def test_curve_levels_lists_flats_and_knot_values_in_two_orders():
    c = PiecewiseLinear([0.0, 1.0, 2.0, 3.0, 4.0], [0.0, 1.0, 1.0, 2.0, 2.0])  # flats: left end, [1, 2], [3, 4], right
    assert curve_levels(c) == ([0.0, 2.0, 1.0, 2.0], [0.0, 1.0, 1.0, 2.0, 2.0])
    assert curve_levels_interior_first(c) == ([1.0, 2.0, 0.0, 2.0], [0.0, 1.0, 1.0, 2.0, 2.0])
    assert curve_levels(LINE) == ([], [1.0, 3.0]) == curve_levels_interior_first(LINE)


def test_curve_levels_of_smooth_curves():
    assert curve_levels(TANH) == ([0.0, 3.0], [])
    with pytest.raises(ParameterTypeError, match="curve"):
        curve_levels_interior_first(TANH)
