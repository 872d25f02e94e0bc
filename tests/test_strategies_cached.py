"""Strategies built once (kpverify/strategies.py: floats_in, fixed_lists, sampled, slopes, generalized_plays).

A cached strategy object must draw exactly what a freshly built one draws from the same seed (the
drawn distribution of every claim is unchanged, arXiv:2603.03891's hypotheses included), and the
cache must never hand out a strategy for other options (1 vs 1.0 vs True, 0.0 vs -0.0).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, seed, settings
from hypothesis import strategies as st

from kpverify import strategies as S
from kpverify.errors import ParameterError


def draws(strategy, n: int = 60, at: int = 7) -> list:
    """The first ``n`` values the strategy draws under Hypothesis's generate phase with seed ``at``."""
    out = []

    @seed(at)
    @settings(max_examples=n, database=None, deadline=None, suppress_health_check=list(HealthCheck),
              phases=["generate"])
    @given(strategy)
    def collect(x):
        out.append(x)

    collect()
    return out


def same(a, b) -> bool:
    if isinstance(a, (list, tuple)):
        return len(a) == len(b) and all(same(x, y) for x, y in zip(a, b))
    if isinstance(a, float):
        return repr(a) == repr(b)  # bit-identical, -0.0 included
    return type(a) is type(b) and a == b


def test_floats_in_is_built_once_and_draws_as_st_floats():
    assert S.floats_in(0, 1) is S.floats_in(0.0, 1.0)
    fresh = st.floats(-2.0, 3.0, allow_nan=False, allow_infinity=False, allow_subnormal=False)
    assert same(draws(S.floats_in(-2.0, 3.0)), draws(fresh))


def test_floats_in_keeps_signed_zeros_apart():
    assert S.floats_in(-0.0, 1.0) is not S.floats_in(0.0, 1.0)
    assert S.floats_in(-1.0, -0.0) is not S.floats_in(-1.0, 0.0)
    assert same(draws(S.floats_in(-0.0, 1.0)), draws(st.floats(-0.0, 1.0, allow_nan=False, allow_infinity=False,
                                                                    allow_subnormal=False)))


def test_floats_in_still_checks_its_range_every_call():
    for lo, hi in ((math.nan, 1.0), (0.0, math.inf), (2.0, 1.0)):
        with pytest.raises(ParameterError):
            S.floats_in(lo, hi)


def test_fixed_lists_draw_as_st_lists_of_that_size():
    e = S.floats_in(-1.0, 1.0)
    assert S.fixed_lists(e, 4) is S.fixed_lists(e, 4)
    got = draws(S.fixed_lists(e, 4))
    assert all(len(v) == 4 for v in got)
    assert same(got, draws(st.lists(e, min_size=4, max_size=4)))


def test_sampled_keys_on_types_and_signs():
    assert S.sampled(("a", "b")) is S.sampled(("a", "b"))
    assert S.sampled((1, -1)) is not S.sampled((1.0, -1.0))
    assert S.sampled((True, False)) is not S.sampled((1, 0))
    assert S.sampled((0.0, 1.0)) is not S.sampled((-0.0, 1.0))
    got = draws(S.sampled((1, -1)), 20)  # Hypothesis stops once both are drawn
    assert sorted(got) == [-1, 1] and {type(v) for v in got} == {int}
    assert {repr(v) for v in draws(S.sampled((-0.0,)), 5)} == {"-0.0"}
    assert same(draws(S.sampled((1.0, 2.0, 4.0))), draws(st.sampled_from([1.0, 2.0, 4.0])))


def test_gains_cached_per_range_draw_as_freshly_built():
    assert S.gains(1e-2, 1e3) is S.gains(0.01, 1000)
    assert same(draws(S.gains(0.5, 80.0)), draws(S._gains.__wrapped__(0.5, 80.0)))
    with pytest.raises(ParameterError):
        S.gains(0.0, 1.0)


def test_slopes_cached_draw_as_freshly_built():
    assert S.slopes() is S.slopes()
    assert same(draws(S.slopes()), draws(S.slopes.__wrapped__()))


def test_generalized_plays_cached_per_options_draw_as_freshly_built():
    assert S.generalized_plays() is S.generalized_plays()
    assert S.generalized_plays(lower=0.0, upper=1.0) is not S.generalized_plays(lower=-0.0, upper=1.0)
    assert S.generalized_plays(touching=True) is not S.generalized_plays(touching=1)

    def arrays(ops):
        return [np.concatenate([op.left.x, op.left.y, op.right.x, op.right.y]).tolist() for op in ops]

    fresh = S.curve_pairs(lower=0.0, upper=2.0).map(lambda p: (p[0], p[1]))
    got = draws(S.generalized_plays(lower=0.0, upper=2.0), 40)
    ref = [S.GeneralizedPlay(left=a, right=b) for a, b in draws(fresh, 40)]
    assert same(arrays(got), arrays(ref))
