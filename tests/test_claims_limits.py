"""The limit machinery of the constant-input and convergent-input claims, on cases whose answer is known by hand."""

from __future__ import annotations

import math

import numpy as np
import pytest

from kpverify import dynamics as D
from kpverify.certification import certify
from kpverify.claims import constant_input, convergent_input
from kpverify.claims.base import measure
from kpverify.claims.constant_input.measurement import predicted_limit
from kpverify.claims.constant_input.strategies import perturbed_state
from kpverify.curves import PiecewiseLinear, TanhCurve
from kpverify.operators import GeneralizedPlay, MSMAModel, Play, SaturatedPlay
from kpverify.scenario import Scenario
from kpverify.signals import Constant, PiecewiseLinearSignal, SaturatingBurst, Sine, Step, Sum

CLAIMS = {c.key: c for c in constant_input.CLAIMS + convergent_input.CLAIMS}


def plateau(a=0.0, b=1.0, c=1.0, shift=0.0):
    """gamma_l flat at c on [a, b] (slope 1/4 outside); gamma_r = gamma_l shifted right by ``shift``."""
    x = [a - 1.0, a, b, b + 1.0]
    y = [c - 0.25, c, c, c + 0.25]
    left = PiecewiseLinear(x, y, extrapolation="linear")
    right = left if shift == 0 else PiecewiseLinear([v + shift for v in x], y, extrapolation="linear")
    return GeneralizedPlay(left, right)


def case(op, r, u0, w0, K=10.0, t_end=2.0, second=None):
    return Scenario.make(op, r, K=K, u0=u0, w0=w0, t_end=t_end, second=second)


# --- u1, u2 and level sets ---------------------------------------------------------------------
def test_u1_u2_of_a_play():
    assert D.u1_u2(Play(1.0), 0.5) == (-0.5, 1.5)
    assert D.equilibrium_interval(Play(1.0), 0.5) == (-0.5, 1.5)


def test_u1_u2_of_the_msma_model_at_R_2():
    u1, u2 = D.u1_u2(MSMAModel(), 2.0)
    assert u1 == pytest.approx(14.0 / 3.0, abs=1e-12)
    assert u2 == pytest.approx(7.0, abs=1e-12)


def test_level_sets_on_a_plateau_are_intervals():
    op = plateau(0.0, 1.0, 1.0)
    assert D.u1_u2(op, 1.0) == (1.0, 0.0)  # u1 > u2: the proof's interval [u1, u2] is empty
    assert D.equilibrium_interval(op, 1.0) == (0.0, 1.0)


def test_equilibrium_interval_at_an_unattained_infimum_of_gamma_l():
    """R = inf gamma_l, never attained: every u has gamma_l(u) > R, so the rest set is {gamma_r(u) <= R}."""
    op = GeneralizedPlay(TanhCurve(0.0, 3.0, -1.0, 1.0), PiecewiseLinear([0.0, 1.0], [0.0, 1.0]))
    assert D.lowest_reaching(op.left, 0.0) == -math.inf
    assert D.highest_below(op.right, 0.0) == 0.0
    assert D.equilibrium_interval(op, 0.0) == (-math.inf, 0.0)
    assert D.lowest_reaching(op.left, 3.0) == math.inf  # sup never attained: no u reaches it
    assert D.equilibrium_interval(op, 3.0) is None
    assert D.highest_below(op.right, 0.5) == 0.5 and D.highest_below(op.right, 1.0) == math.inf  # flat at 1 from u = 1
    tp = GeneralizedPlay(TanhCurve(0, 3, -1, 1), TanhCurve(0, 3, 1, 1))
    assert D.equilibrium_interval(tp, 0.0) is None  # gamma_r > 0 everywhere: no u rests at R = 0


def test_missing_points_are_none():
    sp = SaturatedPlay(0.5, 0.0, 1.0)  # curves saturate at 1
    assert D.u1_u2(sp, 2.0) == (None, None)
    tp = GeneralizedPlay(TanhCurve(0, 3, -1, 1), TanhCurve(0, 3, 1, 1))
    assert D.u1_u2(tp, 3.0) == (None, None)  # bound approached, never attained
    u1, u2 = D.u1_u2(tp, 1.5)
    assert u1 == pytest.approx(-1.0, abs=1e-12) and u2 == pytest.approx(1.0, abs=1e-12)


# --- the proven constant-input limit ------------------------------------------------------------
def test_rest_at_w0_equal_R_is_an_exact_equilibrium():
    lim = D.constant_input_limit(Play(1.0), 0.5, 0.0, 0.5)
    assert lim.kind == "rest" and lim.value == 0.0
    sol = case(Play(1.0), Constant(0.5), 0.0, 0.5).solve()
    assert np.all(sol.u == 0.0)


def test_limit_is_u1_from_above_and_u2_from_below():
    down = D.constant_input_limit(Play(1.0), 0.5, 0.0, 0.9)
    up = D.constant_input_limit(Play(1.0), 0.5, 0.0, -0.9)
    assert (down.kind, down.value, down.direction, down.slope) == ("point", -0.5, -1, 1.0)
    assert (up.kind, up.value, up.direction, up.slope) == ("point", 1.5, 1, 1.0)


def test_saturated_play_below_R_drifts():
    lim = D.constant_input_limit(SaturatedPlay(0.5, 0.0, 1.0), 2.0, 0.0, 0.0)
    assert lim.kind == "diverge" and lim.value == math.inf


def test_tanh_limit_is_the_zero_of_R_minus_gamma_r():
    tp = GeneralizedPlay(TanhCurve(0, 3, -1, 1), TanhCurve(0, 3, 1, 1))
    lim = D.constant_input_limit(tp, 1.5, 0.0, 0.2)
    assert lim.kind == "point" and lim.value == pytest.approx(1.0, abs=1e-12)
    assert D.constant_input_limit(tp, 3.0, 0.0, 0.2).kind == "diverge"  # sup 3 never attained


def test_msma_limits_depend_on_the_vector_state():
    m = MSMAModel()
    assert D.constant_input_limit(m, 2.0, 0.0, None).value == pytest.approx(7.0)  # all on gamma_r: U2
    top = [e.admissible_interval(12.0)[1] for e in m.elements]
    assert D.constant_input_limit(m, 2.0, 12.0, top).value == pytest.approx(14.0 / 3.0)  # all on gamma_l: U1
    # from u0 = 6.5 with every element on gamma_r (output 1.75 > R = 1.6) u stops at 4.2, not at U1 = 62/15
    lim = D.constant_input_limit(m, 1.6, 6.5, None)
    assert lim.value == pytest.approx(4.2, abs=1e-12)
    assert D.u1_u2(m, 1.6)[0] == pytest.approx(62.0 / 15.0, abs=1e-12)


def test_limit_from_a_state_within_error_of_rest_is_undecided():
    kind, *_ , why = D.limit_from_state(Play(1.0), 0.5, 0.0, 0.5 + 1e-12, 1e-9)
    assert kind == "undecided" and "direction" in why
    kind, lo, hi, _ = D.limit_from_state(Play(1.0), 0.5, 0.0, 0.9, 1e-9)
    assert kind == "point" and lo == pytest.approx(-0.5, abs=1e-15) and hi == pytest.approx(-0.5, abs=1e-15)


# --- the constant-input claims on hand-made cases ------------------------------------------------
def test_as_stated_violated_at_a_rest_point_and_certified():
    c = case(Play(1.0), Constant(0.5), 0.0, 0.5)
    ev = CLAIMS["constant-input-limit.as-stated"].evaluate(c)
    assert ev.decided and ev.violated and ev.lhs == 0.5
    cert = certify(CLAIMS["constant-input-limit.as-stated"], c)
    assert cert.certified


def test_as_stated_holds_when_the_limit_is_u1():
    ev = CLAIMS["constant-input-limit.as-stated"].evaluate(case(Play(1.0), Constant(0.5), 0.0, 0.9))
    assert ev.decided and ev.lhs == 0.0 and not ev.violated


def test_as_stated_violated_by_drift():
    ev = CLAIMS["constant-input-limit.as-stated"].evaluate(case(SaturatedPlay(0.5, 0.0, 1.0), Constant(2.0), 0.0, 0.0))
    assert ev.decided and ev.lhs == math.inf and ev.violated


def test_repaired_predicts_rest_and_drift():
    rep = CLAIMS["constant-input-limit.repaired"]
    assert rep.evaluate(case(Play(1.0), Constant(0.5), 0.0, 0.5)).lhs == 0.0
    assert rep.evaluate(case(SaturatedPlay(0.5, 0.0, 1.0), Constant(2.0), 0.0, 0.0)).lhs == 0.0
    assert predicted_limit(SaturatedPlay(0.5, 0.0, 1.0), 2.0, 0.0, 0.0) == math.inf


def test_numerical_section_as_stated_violated_by_an_inner_state():
    c = case(MSMAModel(), Constant(1.6), 6.5, None)
    claim = CLAIMS["constant-input-limit.numerical-section"]
    ev = claim.evaluate(c)
    assert ev.violated and ev.lhs == pytest.approx(4.2 - 62.0 / 15.0, abs=1e-12)
    assert certify(claim, c).certified
    assert CLAIMS["constant-input-limit-numerical.repaired"].evaluate(c).lhs == 0.0


def test_paper_case_1_holds_for_the_theorem():
    # Fig. 3: R = 2 from u0 = 0 with H(u)(0) = 0 (every element on gamma_r): u -> u2 = 7
    ev = CLAIMS["constant-input-limit.numerical-section"].evaluate(case(MSMAModel(), Constant(2.0), 0.0, None))
    assert ev.decided and ev.lhs == pytest.approx(0.0, abs=1e-12)


def test_stability_jump_at_a_rest_point():
    claim = CLAIMS["constant-input-stability.as-stated"]
    c = case(Play(1.0), Constant(0.5), 0.0, 0.5, second=(0.0, 0.5 + 1e-6))
    ev = claim.evaluate(c)
    assert ev.violated and ev.lhs == 0.5  # w0 + delta sends u to u1 = -0.5
    assert certify(claim, c).certified
    c = case(Play(1.0), Constant(0.5), 0.0, 0.5, second=(0.0, 0.5 - 1e-6))
    assert claim.evaluate(c).lhs == 1.5  # w0 - delta sends u to u2 = 1.5


def test_stability_holds_away_from_rest_and_is_undecided_when_both_diverge():
    rep = CLAIMS["constant-input-stability.repaired"]
    ev = rep.evaluate(case(Play(1.0), Constant(0.5), 0.0, 0.9, second=(0.3, 0.7)))
    assert ev.decided and ev.lhs == 0.0
    sp = SaturatedPlay(0.5, 0.0, 1.0)
    ev = measure(CLAIMS["constant-input-stability.as-stated"], case(sp, Constant(2.0), 0.0, 0.0, second=(0.0, 1e-6)))
    assert not ev.decided and "diverge" in ev.reason


def test_perturbed_state_moves_u0_when_w0_is_on_gamma_l():
    # Play(1) at u0 = 0 with w0 = gamma_l(0) = 1: w0 + delta needs u0 + delta
    assert perturbed_state(Play(1.0), 0.0, 1.0, +1, 1e-6) == pytest.approx((1e-6, 1.0 + 1e-6))
    flat = SaturatedPlay(0.5, 0.0, 1.0)  # at u0 = 5 both curves are flat at 1: no state above
    assert perturbed_state(flat, 5.0, 1.0, +1, 1e-6) is None


# --- convergent inputs -----------------------------------------------------------------------------
def test_constant_after():
    assert D.constant_after(Constant(1.0)) == 0.0
    assert D.constant_after(Step(1.0, 0.5, rise=0.2)) == pytest.approx(0.7)
    assert D.constant_after(PiecewiseLinearSignal([0, 1, 2], [0, 3, 1])) == 2.0
    assert D.constant_after(Sum([Step(1.0, 0.5, rise=0.2), PiecewiseLinearSignal([0, 1, 2], [0, 3, 1])])) == 2.0
    assert D.constant_after(Sine(1.0, 0.5, 1.0)) is None
    assert D.constant_after(PiecewiseLinearSignal([0, 1, 2], [0, 1, 0], period=2.0)) is None


def test_burst_tail_is_monotone_below_the_limit():
    r = SaturatingBurst.paper_fig4()
    tb = D.burst_tail_start(r)
    assert tb is not None and 0.3 < tb < 2.0
    t = np.linspace(tb, 10.0, 20001)
    assert np.all(r.derivative(t) > 0) and np.all(r(t) < 2.0)
    assert D.burst_tail_start(SaturatingBurst(2.0, 0.0, 4.0, 0.2, 0.1, 0.3, 100.0)) == 0.0
    assert D.burst_tail_start(SaturatingBurst(-1.0, 0.1, 4.0, 0.2, 0.1, 0.3, 100.0)) is None


def test_paper_fig4_omega_limit_is_u2_only():
    c = case(MSMAModel(), SaturatingBurst.paper_fig4(), 0.0, None, t_end=1.0)
    om = D.omega_limit(c)
    assert om.kind == "point" and om.lo == pytest.approx(7.0, abs=1e-9) and om.hi == pytest.approx(7.0, abs=1e-9)
    ev = CLAIMS["convergent-input-limit.numerical-section"].evaluate(c)
    assert ev.violated and ev.lhs == pytest.approx(7.0 - 14.0 / 3.0, abs=1e-9)
    assert CLAIMS["convergent-input-limit-numerical.repaired"].evaluate(c).lhs == pytest.approx(0.0, abs=1e-9)


def test_eventually_constant_input_gives_a_single_point():
    c = case(Play(1.0), PiecewiseLinearSignal([0, 1], [2.0, 0.5]), 0.0, 0.0, t_end=1.0)
    om = D.omega_limit(c)
    assert om.kind == "point" and om.mid == pytest.approx(-0.5)
    ev = CLAIMS["convergent-input-limit.as-stated"].evaluate(c)
    assert ev.violated and ev.lhs == pytest.approx(2.0)  # Hausdorff distance of {-0.5} to {-0.5, 1.5}
    assert CLAIMS["convergent-input-limit.repaired"].evaluate(c).lhs == 0.0


def test_non_convergent_or_unprovable_inputs_are_undecided():
    ev = measure(CLAIMS["convergent-input-limit.as-stated"], case(Play(1.0), Sine(0.5, 0.2, 1.0), 0.0, 0.0))
    assert not ev.decided and "limit" in ev.reason
    slow = SaturatingBurst(1.0, 0.2, 4.0, 0.2, 3.0, 0.3, 5.0)  # sigma = 3: no proven tail before t = 10
    ev = measure(CLAIMS["convergent-input-limit.as-stated"], case(Play(1.0), slow, 0.0, 0.0, t_end=1.0))
    assert not ev.decided and "tail" in ev.reason


def test_proof_interval_fails_on_a_plateau():
    claim = CLAIMS["convergent-input-proof-interval.as-stated"]
    # single-valued H flat at R on [0, 1]: u1 = 1 > u2 = 0, any omega-limit point violates
    ev = claim.evaluate(case(plateau(0.0, 1.0, 1.0), Constant(1.0), 0.0, 1.0))
    assert ev.violated and ev.lhs == 1.0
    # a play-like loop flat at R: rest at u0 = 0.25 in [u_L, u1) = [0, 1)
    op = plateau(0.0, 1.0, 1.0, shift=2.0)
    ev = claim.evaluate(case(op, Constant(1.0), 0.25, 1.0))
    assert ev.violated and ev.lhs == pytest.approx(0.75)
    assert CLAIMS["convergent-input-limit.repaired"].evaluate(case(op, Constant(1.0), 0.25, 1.0)).lhs == 0.0
    # Play(1): [u1, u2] = [-0.5, 1.5] is the equilibrium interval, no violation
    assert claim.evaluate(case(Play(1.0), Constant(0.5), 0.0, 0.5)).lhs == 0.0


def test_omega_limit_solves_with_the_method_it_is_given():
    c = case(Play(1.0), PiecewiseLinearSignal([0, 1], [2.0, 0.5]), 0.0, 0.0, t_end=1.0)
    ref, ind = D.omega_limit(c, D.REFERENCE), D.omega_limit(c, D.INDEPENDENT)
    assert ref.kind == ind.kind == "point" and ind.mid == pytest.approx(-0.5, abs=1e-3)
    assert ref.error == float(D.solve_case(c, 0, D.REFERENCE).error_estimate)
    assert ind.error == float(D.solve_case(c, 0, D.INDEPENDENT).error_estimate) != ref.error


# --- the shared measurement helpers ----------------------------------------------------------------
def test_measured_snaps_rounding_to_zero_and_encodes_non_finite_details():
    from kpverify.claims.limit_measures import measured

    ev = measured(1e-13, 0.0, details={"u_star": [math.nan, math.inf], "u1": None})
    assert ev.lhs == 0.0 and ev.details == {"u_star": ["nan", "inf"], "u1": None}
    assert measured(0.5, 1e-9).lhs == 0.5


def test_limit_claim_texts_must_name_claim_texts():
    from kpverify.claims.limit_measures import LimitClaim
    from kpverify.errors import ParameterError

    with pytest.raises(ParameterError, match="texts"):
        type("Bad", (LimitClaim,), {"texts": {"statment": "typo"}})
    good = type("Good", (LimitClaim,), {"texts": {"statement": "s", "reading": "r"}})
    assert (good.statement, good.reading, good.bound) == ("s", "r", "0")


# --- the rest level on a flat of gamma_l (docs/dynamics.md): an input that returns to R_inf -----------------------
_FLAT_L = GeneralizedPlay(PiecewiseLinear([-6, -5, 5, 6], [0, 1, 1, 2]), PiecewiseLinear([-6, 8, 9], [0, 1, 2]))


def _hat_case(peak, u0=-4.0, w0=1.0, K=4.0):
    r = PiecewiseLinearSignal([0.0, 1.0, 2.0], [1.0, peak, 1.0])  # int (r - 1) = (peak - 1) / 2; r = 1 after t = 2
    return Scenario.make(_FLAT_L, r, K=K, u0=u0, w0=w0, t_end=4.0)


def test_rest_level_on_a_flat_decides_omega_and_refutes_the_proof_step():
    """w0 = R_inf on the flat of gamma_l: w stays R_inf, u = u0 + K int (r - R_inf) = -4 + 4 * 0.25 * 2 = -2,
    inside [u_L, u_R] = [-5, 8] but 7 below u1 = 5 (the convergent-input proof's last step claims omega in [5, 8])."""
    from kpverify.engine import counterexample_record
    from kpverify.proofs import prove_counterexample

    case = _hat_case(1.5)
    om = D.omega_limit(case)
    assert om.kind == "point" and om.lo == om.hi == -2.0 and "rest level" in om.how
    claim = convergent_input.ConvergentInputProofInterval()
    ev = measure(claim, case)
    assert ev.decided and ev.lhs == 7.0 and ev.violated
    cert = certify(claim, case)
    assert cert.certified
    proof = prove_counterexample(counterexample_record(claim, case, ev, cert))
    assert proof.status == "proved" and proof.violation_enclosure == (7.0, 7.0)
    lim = convergent_input.ConvergentInputLimit()  # the theorem: omega(u) = {u1, u2}; here omega = {-2}
    assert measure(lim, case).lhs == 10.0


@pytest.mark.parametrize("peak, w0, why", [(7.0, 1.0, "U reaches u_R = 8: not strictly inside"),
                                           (1.5, 0.5, "w0 != R_inf"), (-2.0, 1.0, "U leaves below u_L = -5")])
def test_rest_level_needs_w0_at_R_and_U_inside_the_equilibrium_interval(peak, w0, why):
    case = _hat_case(peak, w0=w0)
    op, r = case.build()
    sol = D.solve_case(case, 0, D.REFERENCE)
    assert D.limits.rest_level_omega(op, r, 1.0, case, 2.0, sol) is None, why


def test_rest_level_range_sees_a_crossing_inside_a_piece_that_ends_in_a_jump():
    """U's extremes on a linear piece of r lie at its ends or where r - R changes sign inside; with a jump at the
    piece's end, the sign at the end is the left limit's (else the dip of U inside the piece would be missed)."""
    from kpverify.dynamics.limits import _integral_range

    r = Sum([PiecewiseLinearSignal([0.0, 2.0], [0.0, 2.0]), Step(-2.0, 2.0)])  # r = t on [0, 2), then 0
    lo, hi, end = _integral_range(r, 1.0, 1.0, 0.0, 2.0)  # U = t^2/2 - t: min -1/2 at t = 1, U(2) = 0
    assert lo == pytest.approx(-0.5, abs=1e-15) and hi == 0.0 and end == pytest.approx(0.0, abs=1e-15)


def test_a_drift_is_pointwise_or_a_mean_over_periods_and_holds_as_it_says():
    """drift_rate's bound |u'|/K >= |delta| holds at every t when it comes from the ranges of r and H; from the
    mean of a periodic r it holds only on average over each period (an independent re-derivation found the
    strongest boundedness counterexample labelled pointwise: u' reaches -32.96 there, against K delta = 37.67)."""
    import numpy as np

    from kpverify import solve
    from kpverify.curves import PiecewiseLinear
    from kpverify.dynamics import drift, drift_rate
    from kpverify.operators import GeneralizedPlay
    from kpverify.signals import Sine

    x = [0.0, 0.333333, 0.856645, 1.0, 2.402009, 4.467609]
    op = GeneralizedPlay(PiecewiseLinear(x, [2.002100578773883] * 4 + [2.348993267939679, 2.7532875766609086]),
                         PiecewiseLinear(x, [1.9521005787738832] * 6))
    K = 50.0
    sine = Sine(1.1986396493457854, 0.14428708384094746, 0.2131424930834019, 0.8149831532871832)
    ramp = PiecewiseLinearSignal([0.0, 5.0], [0.5, 0.9])  # not periodic: only the ranges bound the drift
    for r, on_average, t_end in ((sine, True, 2 * 2 * np.pi / sine.omega), (ramp, False, 10.0)):
        delta = drift_rate(op, r)
        assert delta < 0 and drift(op, r) == (delta, on_average)
        sol = solve(op, r, K=K, u0=0.0, w0=2.002100578773883, t_end=t_end)
        t = np.linspace(0.0, t_end, 4001)
        u, w = sol.at(t)
        slope = K * (np.asarray(r(t)) - w)  # u'
        assert (slope.max() <= K * delta * (1 - 1e-9)) is not on_average  # the pointwise bound: only if claimed
        if on_average:  # u' peaks at K (sup r - w0) = -32.9587 (w stays at w0 on gamma_l's flat): the README's -33.0
            assert slope.max() == pytest.approx(K * (r.offset + r.amplitude - 2.002100578773883), rel=1e-4)
            T = 2 * np.pi / r.omega  # the mean rate over every period
            for a in np.linspace(0.0, T, 7):
                ua, ub = sol.at(np.array([a, a + T]))[0]
                assert (ub - ua) / T <= K * delta * (1 - 1e-9)
