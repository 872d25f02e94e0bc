"""A planted false claim whose violation exists only on a stiff case (issue #15; arXiv:2603.03891).

The claim restates the contraction step of the periodic theorem (|u1 - u2| nonincreasing) on one stiff
family: K = 44, curves of slope 20 (lam = K s = 880 on a curve), a sine input.  Its violation (~0.030)
is real, but forward Euler's step-halving estimate there is only ~60x below it, so the float agreement
(100x) cannot certify it.  With the proof checker (the claim registered with the contraction's proof
obligation) ``engine.run_claim`` must refute it; without the proof it stays inconclusive.
"""

from __future__ import annotations

import math

import pytest
from hypothesis import strategies as st

from kpverify.certification import certify
from kpverify.claims.periodic.two_solutions import Contraction
from kpverify.engine import run_claim
from kpverify.errors import ParameterError, ParameterTypeError
from kpverify.proofs import prove_counterexample, register_claim, unregister_claim
from kpverify.scenario import Scenario

K, SLOPE = 44.0, 20.0


def stiff_case(a: float = 0.015, amplitude: float = 0.4, w_b: float = 0.25) -> Scenario:
    """The play gamma_{l,r}(u) = 20 (u +- a), r = A sin(2 pi t), both from u0 = 0: on gamma_r and free at w_b."""
    line = lambda c: {"kind": "piecewise_linear", "x": [0.0, 1.0], "y": [SLOPE * c, SLOPE * (1 + c)],
                      "extrapolation": "linear"}
    return Scenario.from_dict({
        "schema": "kpverify.scenario", "schema_version": 1,
        "operator": {"kind": "generalized_play", "left": line(a), "right": line(-a)},
        "signal": {"kind": "sine", "offset": 0.0, "amplitude": amplitude, "omega": 2 * math.pi, "phase": 0.0},
        "K": K, "initial": {"u0": 0.0, "w0": None}, "t_end": 4.0, "second": {"u0": 0.0, "w0": w_b}})


class PlantedStiffContraction(Contraction):
    """Planted (false): on the stiff family below, |u1(t) - u2(t)| is nonincreasing (the contraction quantity)."""

    id, variant = "planted-stiff-contraction", "as-stated"
    paper_ref = "a planted false claim for the test suite (the contraction step of arXiv:2603.03891, Thm 3.6)"
    statement = "For gamma_{l,r} = 20 (u +- a), K = 44 and r = A sin(2 pi t), |u1 - u2| is nonincreasing."
    hypotheses = "a in [0.014, 0.016], A in [0.38, 0.42], w_b in [0.24, 0.26]; u0 = 0 for both solutions"
    checks = ()

    def cases(self):
        return st.builds(stiff_case, st.floats(0.014, 0.016), st.floats(0.38, 0.42), st.floats(0.24, 0.26))

    def evaluate(self, case, method="reference"):
        """The contraction's measurement, with the scale of u here (~0.05) so that 0.03 is significant."""
        ev = super().evaluate(case, method)
        ev.scale = 1.0
        return ev

    def violated_hypotheses(self, case):
        return [] if case.K == K else [f"K = {K:g}"]


@pytest.fixture
def planted():
    claim = PlantedStiffContraction()
    register_claim(claim, "periodic-contraction.as-stated")
    yield claim
    unregister_claim(claim.key)


def test_float_agreement_alone_cannot_certify_the_stiff_violation():
    cert = certify(PlantedStiffContraction(), stiff_case())
    assert cert.violation_reference > 0.02 and not cert.certified and cert.ratio < 100, cert.detail


def test_the_audit_refutes_it_with_the_proof(planted):
    res = run_claim(planted, max_examples=3, seed=1, phases=None)
    assert res.verdict == "refuted", res.reason
    cx = res.counterexample
    assert cx["certificate"]["basis"] == "proof", cx["certificate"]
    lo, hi = res.proof["violation_enclosure"]
    assert res.proof["status"] == "proved" and 0.02 < lo <= hi < 0.04
    again = prove_counterexample(cx)  # the file alone, as `kpverify prove` reads it
    assert again.proved and again.violation_enclosure[0] > 0.02


def test_without_the_proof_the_audit_is_inconclusive(planted):
    res = run_claim(planted, max_examples=2, seed=1, prove=False)
    assert res.verdict == "inconclusive", res.reason


def test_an_unregistered_claim_is_bad_input(planted):
    from kpverify.engine import counterexample_record

    claim = PlantedStiffContraction()
    cert = certify(claim, stiff_case())
    from kpverify.claims.base import measure

    rec = counterexample_record(claim, stiff_case(), measure(claim, stiff_case()), cert)
    unregister_claim(claim.key)
    with pytest.raises(ParameterError, match="registered"):
        prove_counterexample(rec)


def test_register_claim_bad_input():
    with pytest.raises(ParameterTypeError):
        register_claim("not a claim", "periodic-contraction.as-stated")
    with pytest.raises(ParameterError):
        register_claim(PlantedStiffContraction(), "no-such-claim.as-stated")
    with pytest.raises(ParameterError):
        register_claim(Contraction(), "periodic-contraction.as-stated")  # a built-in key
    with pytest.raises(ParameterTypeError):
        register_claim(PlantedStiffContraction(), 3)


def test_stiff_approach_to_an_equilibrium_is_proved(planted):
    """r constant: u tends to its equilibrium on gamma_r like e^{-880 t}; e is enclosed as e(t0) e^{-lam (t - t0)}
    (no cancellation), so the checker isolates the later play event and proves the violation (~0.0256), which
    the reference solver's value matches to its estimate."""
    from kpverify.cases import case_to_dict
    from kpverify.claims.base import measure
    from kpverify.engine import counterexample_record

    d = case_to_dict(stiff_case())
    d.pop("type", None)
    d["signal"] = {"kind": "constant", "value": 0.3}
    d["second"]["w0"], d["t_end"] = 0.29, 1.0
    case = Scenario.from_dict(d)
    ev = measure(planted, case, "reference+sensitivity")
    res = prove_counterexample(counterexample_record(planted, case, ev, certify(planted, case)))
    assert res.proved, res.reason
    lo, hi = res.violation_enclosure
    assert 0.025 < lo <= hi < 0.026 and lo - ev.error_estimate <= ev.violation <= hi + ev.error_estimate
