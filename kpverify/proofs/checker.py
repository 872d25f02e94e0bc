"""``prove_counterexample``: decide from a counterexample's JSON alone whether its violation is a fact.

arXiv:2603.03891; what is assumed and proved: docs/proofs.md.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

from flint import arb

from ..errors import KpverifyError, ParameterError, ParameterTypeError
from .balls import NotProved, Unsupported, precision, to_floats
from .obligations import OBLIGATIONS

STATUSES = ("proved", "not-proved", "unsupported")
MAX_PRECISION = 1024


@dataclass
class ProofResult:
    """status, violation enclosure (outward-rounded floats), precision, seconds, reason, steps."""

    status: str
    violation_enclosure: tuple | None = None
    precision_bits: int = 128
    seconds: float = 0.0
    reason: str = ""
    steps: list = field(default_factory=list)

    @property
    def proved(self) -> bool:
        return self.status == "proved"

    def to_dict(self) -> dict:
        return {"status": self.status,
                "violation_enclosure": None if self.violation_enclosure is None else list(self.violation_enclosure),
                "precision_bits": self.precision_bits, "seconds": self.seconds, "reason": self.reason}


#: claims registered with ``register_claim``: key "id.variant" -> (claim, obligation)
REGISTERED: dict = {}


def register_claim(claim, obligation) -> None:
    """Let the checker read and prove counterexamples of ``claim``, a claim outside the built-in set (a test's
    or a user's claims file; arXiv:2603.03891, docs/proofs.md).

    ``obligation`` is either the key "id.variant" of a built-in claim whose quantity ``claim.evaluate``
    measures *exactly* (its obligation is used, on the record read as that claim's: same evaluation
    details), or a callable ``obligation(record, case, steps) -> arb`` enclosing lhs - rhs.  The record is
    validated with ``claim``'s own hypotheses.  Registering a key again replaces it; a built-in key is refused."""
    from ..claims import CLAIMS
    from ..claims.base import Claim

    if not isinstance(claim, Claim):
        raise ParameterTypeError("claim", "a kpverify Claim instance", type(claim).__name__)
    if claim.key in CLAIMS:
        raise ParameterError("claim", "a claim outside the built-in set", claim.key)
    if isinstance(obligation, str):
        if obligation not in CLAIMS or obligation.split(".")[0] not in OBLIGATIONS:
            raise ParameterError("obligation", "the id.variant of a built-in claim with a proof obligation",
                                 obligation)
    elif not callable(obligation):
        raise ParameterTypeError("obligation", "a built-in claim key or a callable(record, case, steps)",
                                 type(obligation).__name__)
    REGISTERED[claim.key] = (claim, obligation)


def unregister_claim(key: str) -> None:
    """Forget a claim registered with ``register_claim`` (no error when it is not registered)."""
    REGISTERED.pop(key, None)


def read_counterexample(data):
    """(record, claim key, case) of a counterexample dict, validated as ``kpverify replay`` does."""
    from ..cases import case_from_dict, check_record
    from ..claims import CLAIMS
    from ..replay import COUNTEREXAMPLE_SCHEMA, COUNTEREXAMPLE_SCHEMA_VERSION

    if not isinstance(data, dict):
        raise ParameterTypeError("counterexample", "a JSON object", type(data).__name__)
    if data.get("schema") != COUNTEREXAMPLE_SCHEMA:
        raise ParameterError("counterexample.schema", repr(COUNTEREXAMPLE_SCHEMA), data.get("schema"))
    if data.get("schema_version") != COUNTEREXAMPLE_SCHEMA_VERSION:
        raise ParameterError("counterexample.schema_version", str(COUNTEREXAMPLE_SCHEMA_VERSION),
                             data.get("schema_version"))
    for key in ("claim", "variant", "case"):
        if key not in data:
            raise ParameterError(f"counterexample.{key}", "a value (missing field)")
    key = f"{data['claim']}.{data['variant']}"
    claim = CLAIMS.get(key) or REGISTERED.get(key, (None,))[0]
    if claim is None:
        raise ParameterError("counterexample.claim", f"a built-in claim ({len(CLAIMS)} known) or a registered one",
                             key)
    try:
        case = case_from_dict(data["case"])
    except KpverifyError:
        raise
    except (KeyError, TypeError, ValueError) as exc:
        raise ParameterError("counterexample.case", "a case as the audit writes it",
                             f"{type(exc).__name__}: {exc}") from None
    check_record(data, claim, case)
    return data, key, case


def prove_counterexample(data: dict, *, precision: int = 128) -> ProofResult:
    """Prove (or fail to prove) the violation of a counterexample dict; bad input raises ParameterError.

    The precision is doubled (up to 1024 bits) while a step fails for want of precision (arXiv:2603.03891)."""
    if isinstance(precision, bool) or not isinstance(precision, int) or not 32 <= precision <= MAX_PRECISION:
        raise ParameterError("precision", f"an integer number of bits in [32, {MAX_PRECISION}]", precision)
    record, key, case = read_counterexample(data)
    start = time.perf_counter()
    obligation = OBLIGATIONS.get(record["claim"])
    if key in REGISTERED:
        obligation = REGISTERED[key][1]
        if isinstance(obligation, str):  # the quantity of a built-in claim: its obligation, on its record
            record = dict(record, claim=obligation.split(".")[0], variant=obligation.split(".", 1)[1])
            obligation = OBLIGATIONS[record["claim"]]
    if obligation is None:
        return ProofResult("not-proved", None, precision, time.perf_counter() - start,
                           f"no proof obligation for claim {key}")
    bits, reason = precision, ""
    while True:
        steps = []
        try:
            with _precision(bits):
                v = obligation(record, case, steps)
                return _result(v, bits, start, steps)
        except Unsupported as exc:
            return ProofResult("unsupported", None, bits, time.perf_counter() - start, f"unsupported: {exc}", steps)
        except NotProved as exc:
            reason = str(exc)
        except (ZeroDivisionError, ValueError, OverflowError) as exc:  # an Arb operation that gave up
            reason = f"ball arithmetic failed ({type(exc).__name__}: {exc})"
        if bits * 2 > MAX_PRECISION:
            return ProofResult("not-proved", None, bits, time.perf_counter() - start, reason, steps)
        bits *= 2


def _precision(bits):
    return precision(bits)


def _result(v, bits, start, steps) -> ProofResult:
    seconds = time.perf_counter() - start
    if isinstance(v, str) and v == "inf":
        steps.append("violation = inf - 0 (the limit does not exist or is infinite)")
        return ProofResult("proved", (float("inf"), float("inf")), bits, seconds, "", steps)
    if not isinstance(v, arb) or not v.is_finite():
        return ProofResult("not-proved", None, bits, seconds, "the violation enclosure is not finite", steps)
    enc = to_floats(v)
    if v > 0:
        steps.append(f"violation enclosed in [{enc[0]!r}, {enc[1]!r}], strictly above 0")
        return ProofResult("proved", enc, bits, seconds, "", steps)
    what = "not above 0" if not v < 0 else "below 0 (the violation flips sign)"
    return ProofResult("not-proved", enc, bits, seconds,
                       f"the violation enclosure [{enc[0]:.6g}, {enc[1]:.6g}] is {what}", steps)
