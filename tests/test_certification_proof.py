"""A float certificate that the proof checker contradicts is revoked (kpverify.certification.with_proof)."""

from kpverify.certification import Certificate, contradicts, with_proof

FLOAT = Certificate(True, 1.1, 1.1, 1e-10, 1e-6, 1e5, ("reference", "euler"), "both agree")


def test_an_enclosure_that_excludes_the_float_violation_revokes_the_certificate():
    proof = {"status": "not-proved", "violation_enclosure": [-1e-76, 1e-76], "reason": "not above 0"}
    assert contradicts(proof, FLOAT)
    cert = with_proof(FLOAT, proof)
    assert not cert.certified and cert.detail.startswith("revoked")


def test_a_proof_that_merely_fails_leaves_the_float_agreement_standing():
    for proof in ({"status": "not-proved", "violation_enclosure": None},
                  {"status": "not-proved", "violation_enclosure": [0.0, 1.2]},  # tangency: too wide, no contradiction
                  {"status": "unsupported", "violation_enclosure": None}):
        assert with_proof(FLOAT, proof) == FLOAT


def test_a_float_violation_within_its_error_of_the_enclosure_is_not_contradicted():
    near = Certificate(True, 1.0 + 5e-6, 1.0 + 5e-6, 1e-6, 1e-6, 1e5, ("reference", "euler"))
    assert not contradicts({"violation_enclosure": [0.99, 1.0]}, near)  # only the 10 x error margin saves it
    assert contradicts({"violation_enclosure": [0.99, 1.0 - 6e-6]}, near)


def test_a_proof_certifies_what_the_floats_could_not():
    weak = Certificate(False, 0.03, 0.027, 1e-6, 5e-4, 50.0, ("reference", "euler"), "ratio 50")
    cert = with_proof(weak, {"status": "proved", "violation_enclosure": [0.0309, 0.0310]})
    assert cert.certified and cert.basis == "proof"
