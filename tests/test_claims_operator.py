"""Helpers and measurements of the operator-level claims and of the existence-uniqueness claim.

Inequality (qw) and the Lipschitz remark (kpverify/claims/lipschitz_estimate/):
the exact refinement (both outputs linear between refined points), the local
modulus of continuity against brute force, hand-made cases whose answer is known
(equality, a deliberately too-small bound that must be violated by the measured
amount, an interior maximum that the samples alone miss).  Existence-uniqueness
(kpverify/claims/existence_uniqueness/): the first-order check on synthetic
error sequences (holds / violated / undecided) and on a problem solved exactly.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from kpverify import strategies as S
from kpverify.cases import OperatorCase
from kpverify.claims import existence_uniqueness as EU
from kpverify.claims import lipschitz_estimate as LE
from kpverify.claims.base import Undecided
from kpverify.claims.existence_uniqueness import convergence as EC
from kpverify.claims.existence_uniqueness import steps as ES
from kpverify.claims.lipschitz_estimate import measurement as LM
from kpverify.claims.lipschitz_estimate import refinement as LR
from kpverify.claims.lipschitz_estimate import strategies as LS
from kpverify.curves import PiecewiseLinear, TanhCurve
from kpverify.operators import GeneralizedPlay, MSMAModel, Play, PrandtlIshlinskii
from kpverify.scenario import Scenario
from kpverify.signals import Constant, Sine, Step

SETTINGS = settings(deadline=None, max_examples=40, derandomize=True, database=None)


def line(slope, intercept=0.0):
    return PiecewiseLinear.linear(slope, intercept)


def single(curve):
    """H(u) = curve(u): gamma_l = gamma_r."""
    return GeneralizedPlay(curve, curve)


def case(op, t, u1, u2, w01=None, w02=None, window=(0, -1)):
    t, u1, u2 = (np.asarray(a, float) for a in (t, u1, u2))
    return OperatorCase(op.to_dict(), t, u1, u2, w01, w02, window, _built=op)


# ---------------------------------------------------------------------------
# the exact refinement
# ---------------------------------------------------------------------------


def test_refinement_inserts_knot_crossings_and_finds_an_interior_maximum():
    # H = gamma(u), gamma flat on [0, 1], slope 2 on [1, 2], saturated at 2 beyond.
    g = PiecewiseLinear([0.0, 1.0, 2.0], [0.0, 0.0, 2.0])
    op = single(g)
    c = case(op, [0.0, 1.0], [0.0, 2.0], [0.5, 2.5], window=(0, 1))
    m = LM.Measurement(c, "reference")
    # u1 = 2t crosses the knots 1 (t = 1/2); u2 = 0.5 + 2t crosses 1 (t = 1/4) and 2 (t = 3/4)
    assert np.allclose(m.t, [0.0, 0.25, 0.5, 0.75, 1.0])
    assert m.u1[2] == 1.0 and m.u2[1] == 1.0 and m.u2[3] == 2.0  # break values exact
    # |H1 - H2| is 0 at both samples but 1 on [1/2, 3/4]
    assert np.max(np.abs(op.apply(c.u1) - op.apply(c.u2))) == 0.0
    assert float(np.max(m.D)) == pytest.approx(1.0, abs=1e-14)
    ev = LE.CLAIMS[0].evaluate(c)
    assert ev.lhs == pytest.approx(1.0, abs=1e-14)
    # h = 0.5, M = 2.5: m_M(0.5) = 1 (the slope-2 segment)
    assert ev.rhs == pytest.approx(1.0, abs=1e-14)
    assert not ev.violated


def test_refinement_inserts_the_time_the_curve_reaches_the_held_value():
    op = Play(0.5)  # gamma_l = u + 0.5, gamma_r = u - 0.5
    c = case(op, [0.0, 1.0], [0.0, 2.0], [0.0, 2.0], w01=0.5, w02=-0.5)
    m = LM.Measurement(c, "reference")
    # input 1 holds w = 0.5 until gamma_r(2t) = 2t - 0.5 = 0.5, i.e. t = 1/2 (u = 1)
    assert 0.5 in m.t.tolist()
    assert m.u1[m.t.tolist().index(0.5)] == 1.0
    assert np.allclose(m.out1, np.maximum(0.5, 2 * m.t - 0.5))


def test_dense_refinement_keeps_samples():
    t = np.array([0.0, 1.0, 3.0])
    u = np.array([0.0, 2.0, -1.0])
    T, U1, U2, orig = LR.dense_refinement(t, u, u, per_interval=4)
    assert T.size == 9 and np.array_equal(T[orig], t) and np.array_equal(U1[orig], u)
    assert np.allclose(np.interp(T, t, u), U1)


@st.composite
def pl_operator_cases(draw):
    ops = st.one_of(S.generalized_plays(), LS.steep_plays(), S.numerical_section_operators())
    op = draw(ops)
    t, u1, u2 = draw(LS.input_pair(op, -3.0, 6.0, n_max=8))
    w01 = draw(S.admissible_states(op, u1[0]))
    w02 = draw(S.admissible_states(op, u2[0]))
    return case(op, t, u1, u2, w01, w02)


@SETTINGS
@given(pl_operator_cases())
def test_outputs_are_linear_between_refined_points(c):
    """The refinement claim itself: at the midpoint of every refined interval both outputs are the average."""
    m = LM.Measurement(c, "reference")
    op = c.build()
    for u, w0, out in ((m.u1, c.w01, m.out1), (m.u2, c.w02, m.out2)):
        mid_u = 0.5 * (u[:-1] + u[1:])
        fine = np.empty(2 * u.size - 1)
        fine[0::2], fine[1::2] = u, mid_u
        out_fine = np.asarray(op.apply(fine, w0))
        assert np.array_equal(out_fine[0::2], out)  # inserting points changes nothing (semigroup)
        scale = 1.0 + op.lipschitz * float(np.max(np.abs(u)))
        assert np.allclose(out_fine[1::2], 0.5 * (out[:-1] + out[1:]), rtol=0, atol=1e-9 * scale)
    # and the refined grid reproduces the original samples
    assert np.array_equal(m.t[m.orig], np.asarray(c.t))


@SETTINGS
@given(pl_operator_cases())
def test_exact_max_dominates_a_dense_sample(c):
    m = LM.Measurement(c, "reference")
    op = c.build()
    T, U1, U2, _ = LR.dense_refinement(c.t, c.u1, c.u2, per_interval=200)
    dense = np.max(np.abs(np.asarray(op.apply(U1, c.w01)) - np.asarray(op.apply(U2, c.w02))))
    assert float(np.max(m.D)) >= dense - 1e-9 * (1 + op.lipschitz * np.max(np.abs(U1)))


@SETTINGS
@given(pl_operator_cases())
def test_reference_and_stream_agree(c):
    a = LM.Measurement(c, "reference")
    b = LM.Measurement(c, "independent")
    assert np.array_equal(a.t, b.t)
    assert np.allclose(a.out1, b.out1, rtol=0, atol=1e-12 * (1 + np.max(np.abs(a.out1))))
    assert np.allclose(a.W2, b.W2, rtol=0, atol=1e-12 * (1 + np.max(np.abs(a.W2))))


def test_stream_and_reference_element_states_for_vector_memory():
    op = MSMAModel()
    u = np.array([0.0, 4.0, 1.0, 9.0, 5.0])
    out_r, W_r = LM.states_reference(op, u, None)
    out_s, W_s = LM.states_stream(op, u, None)
    assert W_r.shape == (5, 3)
    assert np.allclose(W_r, W_s) and np.allclose(out_r, out_s)
    assert np.allclose(out_r, op.offset + W_r @ op.weights)


# ---------------------------------------------------------------------------
# the modulus of continuity
# ---------------------------------------------------------------------------


@SETTINGS
@given(S.pl_curves(), S.floats_in(0.0, 6.0), S.floats_in(0.05, 8.0))
def test_pl_modulus_matches_brute_force(curve, h, M):
    exact = curve.modulus(h, M)
    brute = LM.brute_force_modulus(curve, h, M)
    assert exact >= brute - 1e-12 * (1 + abs(brute))
    # the grid spacing 2M/4000 bounds what the brute force can miss
    assert exact <= brute + curve.lipschitz * 2 * M / 4000 + 1e-12


def test_modulus_hand_computed():
    g = PiecewiseLinear([0.0, 1.0, 2.0], [0.0, 0.0, 2.0])  # slope 2 on [1, 2]
    assert g.modulus(0.5, 3.0) == pytest.approx(1.0)
    assert g.modulus(0.5, 1.2) == pytest.approx(0.4)  # [-M, M] only reaches 1.2
    assert g.modulus(5.0, 3.0) == pytest.approx(2.0)
    sq = LS.sqrt_proxy(1.0, 0.0, 0.0)
    # window [-h/2, h/2] around the cusp: 2 sqrt(h/2) at the knots h/2 = 1e-k
    assert sq.modulus(2e-4, 5.0) == pytest.approx(2 * math.sqrt(1e-4), rel=1e-12)
    assert sq.lipschitz == pytest.approx(1e4, rel=1e-9)


@SETTINGS
@given(S.floats_in(0.01, 4.0), S.floats_in(0.1, 6.0), S.floats_in(-2.0, 2.0), S.floats_in(0.2, 3.0))
def test_tanh_modulus_matches_brute_force(h, M, c, width):
    f = TanhCurve(0.0, 2.0, c, width)
    assert f.modulus(h, M) == pytest.approx(LM.brute_force_modulus(f, h, M), abs=f.lipschitz * 2 * M / 4000 + 1e-12)


def test_element_moduli_zero_step_and_zero_M():
    op = Play(0.2)
    assert LM.element_moduli([op], 0.0, 0.0).tolist() == [0.0]
    assert LM.element_moduli([op], 0.3, 1.0).tolist() == [pytest.approx(0.3)]


# ---------------------------------------------------------------------------
# the claims on hand-made cases
# ---------------------------------------------------------------------------

LINE2 = single(line(2.0))  # H(u) = 2u


def test_qw_equality_case_and_a_too_small_modulus_is_violated(monkeypatch):
    c = case(LINE2, [0.0, 1.0], [0.0, 1.0], [0.0, 1.5])
    claim = LE.CLAIMS[0]
    ev = claim.evaluate(c)
    # lhs = |2 - 3| = 1, h = 0.5, m_M(0.5) = 2 * 0.5 = 1: equality
    assert ev.lhs == pytest.approx(1.0) and ev.rhs == pytest.approx(1.0) and not ev.violated
    assert ev.details["h"] == pytest.approx(0.5) and ev.details["M"] == pytest.approx(1.5)
    orig = LM.element_moduli
    monkeypatch.setattr(LM, "element_moduli", lambda el, h, M: 0.9 * orig(el, h, M))
    ev = claim.evaluate(c)
    assert ev.violated
    assert ev.lhs == pytest.approx(1.0) and ev.rhs == pytest.approx(0.9)
    assert ev.margin_ratio == pytest.approx(1.0 / 0.9)
    assert ev.t_violation == pytest.approx(1.0)


def test_qw_start_term_dominates_for_equal_inputs():
    op = Play(1.0)
    u = [0.0, 0.5, -0.5, 0.2]
    c = case(op, [0, 1, 2, 3], u, u, w01=1.0, w02=-1.0)
    ev = LE.CLAIMS[0].evaluate(c)
    assert ev.rhs == pytest.approx(2.0)  # |eps1(0) - eps2(0)|, h = 0
    assert ev.lhs <= ev.rhs and not ev.violated


def test_qw_window_and_inserted_t1():
    # differences only after t = 2: the window [2, 3] starts from equal states
    op = single(line(1.0))
    c = case(op, [0, 1, 2, 3], [0, 1, 1, 2], [0, 1, 1, 2.5], window=(2, 3))
    ev = LE.CLAIMS[0].evaluate(c)
    assert ev.details["t1"] == 2.0 and ev.details["start_term"] == 0.0
    assert ev.lhs == pytest.approx(0.5) and ev.rhs == pytest.approx(0.5)
    t, u1, u2, i1 = LS.insert_point(np.array([0.0, 1.0]), np.array([0.0, 1.0]), np.array([0.0, 2.0]), 0, 0.25)
    assert i1 == 1 and t.tolist() == [0.0, 0.25, 1.0] and u2.tolist() == [0.0, 0.5, 2.0]


def test_vector_qw_bound_is_attained_by_a_pi_operator(monkeypatch):
    op = PrandtlIshlinskii([0.2, 0.5], [1.0, 0.5])
    # both inputs rise together, then u2 drifts 0.3 above: every play rides its gamma_r
    t = [0.0, 1.0, 2.0]
    u1, u2 = [0.0, 2.0, 4.0], [0.0, 2.0, 4.3]
    w0 = np.array([-0.2, -0.5])
    c = case(op, t, u1, u2, w0, w0, window=(1, 2))
    claim = LE.CLAIMS[1]
    assert claim.variant == "numerical-section"
    ev = claim.evaluate(c)
    assert ev.lhs == pytest.approx(1.5 * 0.3) and ev.rhs == pytest.approx(1.5 * 0.3) and not ev.violated
    orig = LM.element_moduli
    monkeypatch.setattr(LM, "element_moduli", lambda el, h, M: 0.5 * orig(el, h, M))
    ev = claim.evaluate(c)
    assert ev.violated and ev.rhs == pytest.approx(0.5 * 1.5 * 0.3)


def test_initial_data_reading_uses_the_raw_states():
    op = Play(0.5)
    c = case(op, [0.0, 1.0], [0.0, 0.0], [0.0, 0.0], w01=5.0, w02=-5.0)
    claim = next(c_ for c_ in LE.CLAIMS if c_.id == "lipschitz-estimate-initial-data")
    ev = claim.evaluate(c)
    assert ev.lhs == pytest.approx(1.0)  # projections 0.5 and -0.5
    assert ev.rhs == pytest.approx(10.0)  # |w01 - w02|
    # the as-stated claim uses eps(t1) (projected): equality there
    ev = LE.CLAIMS[0].evaluate(c)
    assert ev.lhs == pytest.approx(1.0) and ev.rhs == pytest.approx(1.0)


def test_operator_lipschitz_equality_and_a_too_small_constant(monkeypatch):
    claim = next(c_ for c_ in LE.CLAIMS if c_.key == "operator-lipschitz.as-stated")
    c = case(LINE2, [0.0, 1.0, 2.0], [0.0, 1.0, 1.0], [0.0, 1.5, 1.0], w01=0.0, w02=0.0)
    ev = claim.evaluate(c)
    assert ev.details["L"] == 2.0 == ev.details["op_lipschitz"]
    assert ev.lhs == pytest.approx(1.0) and ev.rhs == pytest.approx(1.0) and not ev.violated
    assert ev.details["T"] >= 1.0  # from T = 1 on, equality
    monkeypatch.setattr(type(claim), "constant", lambda self, op: 1.9)
    ev = claim.evaluate(c)
    assert ev.violated and ev.rhs == pytest.approx(0.95) and ev.lhs == pytest.approx(1.0)


def test_operator_lipschitz_projects_one_state_at_two_inputs():
    claim = next(c_ for c_ in LE.CLAIMS if c_.key == "operator-lipschitz.as-stated")
    op = Play(0.5)
    # w0 = 3 is projected to 0.5 at u1(0) = 0 and to 1.5 at u2(0) = 1: difference 1 = L |du(0)|
    c = case(op, [0.0, 1.0], [0.0, 0.0], [1.0, 1.0], w01=3.0, w02=3.0)
    ev = claim.evaluate(c)
    assert ev.lhs == pytest.approx(1.0) and ev.rhs == pytest.approx(1.0)


def test_operator_lipschitz_numerical_uses_reported_constant():
    claim = next(c_ for c_ in LE.CLAIMS if c_.key == "operator-lipschitz.numerical-section")
    op = MSMAModel()
    assert claim.constant(op) == pytest.approx(1.25)
    c = case(op, [0.0, 1.0, 2.0], [0.0, 6.0, 2.0], [0.0, 6.5, 2.0])
    ev = claim.evaluate(c)
    assert ev.lhs <= ev.rhs + 1e-12 and ev.details["L"] == pytest.approx(1.25)


def test_smooth_curves_report_the_sampling_gap():
    op = GeneralizedPlay(TanhCurve(0.0, 2.0, -0.5, 0.3), TanhCurve(0.0, 2.0, 0.5, 0.3))
    c = case(op, [0.0, 1.0], [-2.0, 2.0], [-2.0, 2.5])
    m = LM.Measurement(c, "reference")
    assert not m.exact and m.t.size == LR.DENSE + 1
    ev = LE.CLAIMS[0].evaluate(c)
    assert ev.error_estimate == m.rounding  # the sampled max is a lower bound: a violation would be real
    gap = ev.details["sampling_gap"]
    assert 0 <= gap < 0.5 and not ev.violated
    # a finer sample stays within the reported gap
    T, U1, U2, _ = LR.dense_refinement(c.t, c.u1, c.u2, per_interval=5000)
    fine = float(np.max(np.abs(op.apply(U1) - op.apply(U2))))
    assert ev.lhs - 1e-12 <= fine <= ev.lhs + gap + 1e-12


def test_envelope_bound():
    assert LR.envelope_bound(np.array([0.0]), np.array([1.0]), np.array([0.5]), np.array([0.5]))[0] == 0.5


@settings(deadline=None, max_examples=10, derandomize=True, database=None)
@given(st.data())
def test_strategies_draw_valid_cases(data):
    for claim in LE.CLAIMS:
        c = data.draw(claim.cases())
        assert isinstance(c, OperatorCase)
        back = OperatorCase.from_dict(c.to_dict())
        assert back.t.size == c.t.size and 0 <= c.window[0] <= c.window[1] < c.t.size


# ---------------------------------------------------------------------------
# existence-uniqueness
# ---------------------------------------------------------------------------


def test_first_order_check_holds_on_first_order_errors():
    ev = EC.first_order_check([1e-3, 5e-4, 2.5e-4], 1e-12)
    assert not ev.violated and ev.details["observed_order"] == pytest.approx(1.0)
    assert ev.margin_ratio == pytest.approx(0.25 / 4 ** -0.8, rel=1e-6)


def test_first_order_check_is_violated_when_errors_do_not_decrease():
    # what two solutions would look like: Euler converging to another trajectory
    ev = EC.first_order_check([1e-3, 1e-3, 1e-3], 1e-12)
    assert ev.violated
    assert ev.lhs - ev.rhs == pytest.approx(1e-3 * (1 - 4 ** -0.8) - 100e-12)
    # order 0.7 < 0.8 is violated too, order 0.9 is not
    assert EC.first_order_check([1.0, 0, 4 ** -0.7], 0.0).violated
    assert not EC.first_order_check([1.0, 0, 4 ** -0.9], 0.0).violated


def test_first_order_check_errors_at_rounding_level_do_not_count():
    ev = EC.first_order_check([1e-13, 1e-13, 2e-13], 1e-13)
    assert not ev.violated and ev.margin_ratio < 0.1


def test_first_order_check_undecided_without_an_error_estimate():
    with pytest.raises(Undecided, match="not finite"):
        EC.first_order_check([1e-3, 5e-4, 2.5e-4], math.inf)


def test_horizon_and_steps():
    assert ES.horizon(1.0, 1.0) == ES.T_MAX
    assert ES.horizon(100.0, 2.0) == pytest.approx(ES.DYN / 200.0)
    assert ES.horizon(1.0, 1.0, 1e-3) == pytest.approx(ES.N_MAX * 1e-3 / ES.RESOLVE)
    r = Step(1.0, 0.1, rise=1e-3, initial=0.0)
    assert ES.signal_time_scale(r) == pytest.approx(1e-3)
    assert ES.signal_time_scale(Constant(2.0)) == math.inf
    assert ES.signal_time_scale(Sine(0.0, 1.0, 10.0, 0.0)) == pytest.approx(0.2)
    sc = Scenario.make(Play(0.5), r, K=1.0, u0=0.0, t_end=ES.horizon(1.0, 1.0, 1e-3))
    n = ES.coarse_steps(sc)
    assert n == ES.N_MAX and sc.t_end / n <= 1e-3 / ES.RESOLVE * (1 + 1e-12)


def test_shortest_regime_and_resolving_steps():
    from kpverify.solvers.solution import Event

    assert ES.shortest_regime([0.5, 0.7, 1.5], 2.0) == pytest.approx(0.2)
    assert ES.shortest_regime([], 2.0) == math.inf
    sc = Scenario.make(Play(0.5), Constant(1.0), K=1.0, u0=0.0, t_end=2.0)
    assert ES.coarse_steps(sc) == ES.N_COARSE
    events = [Event(0.5, "turn", 0, 0), Event(0.51, "piece", 0, 0), Event(0.6, "signal", 0, 0)]
    # a 0.01 regime needs h <= 0.01 / PHASES; signal events do not count
    assert ES.coarse_steps(sc, events) == math.ceil(2.0 * ES.PHASES / 0.01 - 1e-9)


def test_settled_mask():
    t = np.linspace(0.0, 1.0, 11)
    keep = EC.settled_mask(t, [0.25, 0.9], 0.2)
    # (0.25, 0.45] and (0.9, 1.1] are left out
    assert t[~keep].tolist() == pytest.approx([0.3, 0.4, 1.0])


def test_a_switch_just_before_the_end_is_not_read_as_non_convergence():
    """The case Hypothesis found before the mask: u linear (Euler exact), then a knot 0.005 before t_end.

    At t_end the error is the same for every h > 0.005 (no Euler step has passed the knot yet); the points
    right after the switch are left out and the rest is exact to rounding: no violation.
    """
    from kpverify.operators import KPOperator

    sc = Scenario.make(KPOperator(0.0, 3.0, 3, 0.5), Constant(2.546875), K=0.46346359387949865, u0=0.953125,
                       w0=np.array([1.0, 1.0, -1.0]), t_end=2.0)
    ref = sc.solve(0)
    assert any(2.0 - ev.t < 0.008 for ev in ref.events)
    times, (u1, u2, u3), _, h = EC.euler_sequence(sc)
    u_ref, _ = ref.at(times)
    E = [float(np.max(np.abs(u - u_ref))) for u in (u1, u2, u3)]
    assert EC.first_order_check(E, 1e-11).violated  # all points, no mask: a false alarm
    for method in ("reference", "independent"):
        ev = EU.CLAIMS[1].evaluate(sc, method)
        assert ev.decided and not ev.violated


def test_existence_on_an_exactly_solvable_problem():
    # w0 on gamma_r, r constant above: u rises along gamma_r = u - 0.5 (slope 1): u' = K (R - u + 0.5)
    op = Play(0.5)
    sc = Scenario.make(op, Constant(1.0), K=2.0, u0=0.0, w0=-0.5, t_end=2.0)
    claim = EU.CLAIMS[0]
    ev = claim.evaluate(sc, "reference")
    assert ev.decided and not ev.violated
    assert ev.details["observed_order"] == pytest.approx(1.0, abs=0.02)
    # the Euler error itself: first order with the known constant max_t |u''| t / 2 ~ K^2 (1.5) t e^{-Kt} / 2
    assert 1e-4 < ev.details["E_h"] < 1e-2
    ind = claim.evaluate(sc, "independent")
    assert ind.decided and not ind.violated and ind.details["observed_order"] == pytest.approx(1.0, abs=0.02)


def test_existence_measurement_sees_a_wrong_reference(monkeypatch):
    """A reference trajectory off by up to 1e-2 (a second solution) must be reported as a violation."""
    sc = Scenario.make(Play(0.5), Constant(1.0), K=2.0, u0=0.0, w0=-0.5, t_end=2.0)

    class Shifted:
        """The reference solution with u shifted by up to 1e-2 (Solution is frozen: a proxy)."""

        def __init__(self, sol):
            self.sol = sol

        def __getattr__(self, name):
            return getattr(self.sol, name)

        def at(self, times):
            u, w = self.sol.at(times)
            return u + 1e-2 * np.minimum(np.asarray(times), 1.0), w

    real = EC.solve_case
    monkeypatch.setattr(EC, "solve_case", lambda *a, **kw: Shifted(real(*a, **kw)))
    ev = EU.CLAIMS[0].evaluate(sc, "reference")
    assert ev.violated
    assert ev.details["E_h/4"] == pytest.approx(1e-2, rel=0.3)


@settings(deadline=None, max_examples=10, derandomize=True, database=None)
@given(st.data())
def test_existence_strategies_respect_the_step_budget(data):
    for claim in EU.CLAIMS:
        sc = data.draw(claim.cases())
        op, r = sc.build()
        n = ES.coarse_steps(sc)
        assert 7 * n <= 2e5
        assert sc.t_end <= ES.T_MAX
        assert sc.K * op.lipschitz * sc.t_end / n <= ES.DYN / ES.N_COARSE * (1 + 1e-9)
        assert sc.t_end / n <= ES.signal_time_scale(r) / ES.RESOLVE * (1 + 1e-9)
