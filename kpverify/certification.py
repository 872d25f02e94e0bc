"""Certification of a counterexample: two independent methods, violation >= 100x their errors.

For ODE claims the methods are the reference solver with its sensitivity error estimate
(``dynamics.CERTIFIED_REFERENCE``) and the paper's forward Euler with a step-halving estimate
(``dynamics.INDEPENDENT``); operator-level claims compare the clamp scan with the streaming
evaluator.  A case is certified when, with *both* methods, the violation exceeds ``RATIO`` times
the combined error estimate.  Everything certification uses is an argument: no hidden state.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, replace

from .claims.base import measure
from .dynamics import CERTIFIED_REFERENCE, INDEPENDENT

RATIO = 100.0
#: the two methods every certification evaluates with
METHODS = (CERTIFIED_REFERENCE, INDEPENDENT)


@dataclass(frozen=True)
class Certificate:
    certified: bool
    violation_reference: float
    violation_independent: float
    error_reference: float
    error_independent: float
    ratio: float
    methods: tuple[str, str]
    detail: str = ""
    #: what the certification rests on: "float agreement" (both methods' violations >= RATIO x their
    #: errors) or "proof" (the ball-arithmetic checker kpverify.proofs proved the violation)
    basis: str = "float agreement"

    def to_dict(self) -> dict:
        from .jsonvalues import encode

        d = asdict(self)
        d["methods"] = list(self.methods)
        return encode(d)


def certify(claim, case, *, methods=METHODS, ratio: float = RATIO) -> Certificate:
    """Re-evaluate ``case`` with both ``methods`` and decide whether the violation is certain."""
    first, second = methods
    ref = measure(claim, case, first)
    ind = measure(claim, case, second)
    combined = max(ref.error_estimate, 0.0) + max(ind.error_estimate, 0.0)
    v = min(ref.violation, ind.violation)
    r = v / combined if combined > 0 else (math.inf if v > 0 else 0.0)
    ok = bool(ref.decided and ind.decided and v > 0 and r >= ratio)
    detail = (
        f"reference: violation {ref.violation:.6g} (error <= {ref.error_estimate:.3g}); "
        f"independent: violation {ind.violation:.6g} (error <= {ind.error_estimate:.3g}); ratio {r:.3g}"
    )
    if not ref.decided:
        detail += f"; reference method undecided: {ref.reason}"
    if not ind.decided:
        detail += f"; independent method undecided: {ind.reason}"
    return Certificate(ok, ref.violation, ind.violation, ref.error_estimate, ind.error_estimate, r,
                       (str(first), str(second)), detail)


def attempt_proof(record: dict) -> dict:
    """``kpverify.proofs`` on a counterexample record: its ``ProofResult.to_dict()``, never an exception.

    A case the checker cannot read (a claim of a user's file, a kind it has no enclosure for) is
    "unsupported" with the reason; the checker's own failures are "not-proved" with the reason.
    """
    from .errors import KpverifyError
    from .jsonvalues import encode

    try:
        from .proofs import prove_counterexample

        return prove_counterexample(encode(record)).to_dict()
    except KpverifyError as exc:
        return {"status": "unsupported", "violation_enclosure": None, "precision_bits": None, "seconds": 0.0,
                "reason": f"the checker cannot read this case: {exc}"}
    except Exception as exc:  # noqa: BLE001 - a checker bug must not end the audit; it is reported
        return {"status": "not-proved", "violation_enclosure": None, "precision_bits": None, "seconds": 0.0,
                "reason": f"the checker failed: {type(exc).__name__}: {exc}"}


def contradicts(proof: dict, cert: Certificate) -> bool:
    """Does the checker's enclosure of the exact violation exclude the float methods' violation (beyond their
    error estimates)?  Then the float agreement certified an artefact of floating point (docs/proofs.md)."""
    enc = proof.get("violation_enclosure")
    if not enc:
        return False
    try:
        lo, hi = float(enc[0]), float(enc[1])
    except (TypeError, ValueError):
        return False
    if not (math.isfinite(lo) and math.isfinite(hi)):
        return False
    floats = [(cert.violation_reference, cert.error_reference), (cert.violation_independent, cert.error_independent)]
    return all(math.isfinite(v) and v - 10 * max(err, 0.0) > hi for v, err in floats)


def with_proof(cert: Certificate, proof: dict | None) -> Certificate:
    """The certificate, certified by ``proof`` when it proved the violation (the float agreement stays the
    fallback, and is named as such when the proof is missing)."""
    if not proof:
        return cert
    lo, hi = proof.get("violation_enclosure") or (None, None)
    if proof.get("status") != "proved":
        if cert.certified and contradicts(proof, cert):
            return replace(cert, certified=False, basis="float agreement",
                           detail=f"revoked: the ball-arithmetic enclosure of the exact violation, [{lo!r}, {hi!r}], "
                                  "excludes what both float methods computed (a float artefact); " + cert.detail)
        return cert
    detail = f"proved by ball arithmetic (violation in [{lo!r}, {hi!r}]); " + cert.detail
    return replace(cert, certified=True, basis="proof", detail=detail)
