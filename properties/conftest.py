"""Property runs: each module drives the claims of one theorem through the audit engine.

The search size comes from an engine profile (``kpverify.engine.PROFILES``):
``quick`` by default and in CI (derandomised by a fixed seed), overridable with
``KPVERIFY_PROFILE=default|thorough`` or ``pytest --kpverify-profile``.
Hypothesis's own settings profiles are registered here too, for the few plain
``@given`` properties (strategies tested directly).
"""

from __future__ import annotations

import os
from pathlib import Path

import pytest
from hypothesis import HealthCheck, settings

from kpverify.cases import case_from_dict
from kpverify.certification import certify
from kpverify.claims import CLAIMS
from kpverify.engine import PROFILES, run_claim
from kpverify.io import load_json

settings.register_profile("kpverify-ci", max_examples=25, deadline=None, derandomize=True, database=None,
                          suppress_health_check=[HealthCheck.too_slow])
settings.register_profile("kpverify-dev", max_examples=100, deadline=None)
settings.load_profile("kpverify-ci" if os.environ.get("CI") else "kpverify-dev")

SEED = 20261213
COUNTEREXAMPLES = Path(__file__).resolve().parent.parent / "reports" / "counterexamples"


def pytest_addoption(parser):
    parser.addoption("--kpverify-profile", default=None, choices=sorted(PROFILES),
                     help="engine profile for the property runs (default: quick)")


@pytest.fixture(scope="session")
def profile(request):
    name = request.config.getoption("--kpverify-profile") or os.environ.get("KPVERIFY_PROFILE") or "quick"
    return PROFILES[name]


def stored_counterexample(key: str):
    """The case stored by the audit for this claim, or None."""
    path = COUNTEREXAMPLES / f"{key}.json"
    if not path.is_file():
        return None
    return case_from_dict(load_json(path)["case"])


def check_holds(key: str, profile) -> None:
    """Run the search; assert no certified or significant violation, resting on ``claim.min_decided`` decided cases."""
    claim = CLAIMS[key]
    res = run_claim(claim, seed=SEED, **profile)
    assert res.verdict == "holds", f"{key}: {res.verdict}: {res.reason}"
    assert res.decided >= claim.min_decided, (
        f"{key}: 'holds' rests on {res.decided} decided cases of {res.cases}, fewer than the claim's "
        f"min_decided = {claim.min_decided} (undecided: {res.undecided_reasons})")


def check_refuted(key: str, profile) -> None:
    """A refuted claim stays refuted: its stored counterexample (if any) re-certifies, and the search finds one."""
    claim = CLAIMS[key]
    stored = stored_counterexample(key)
    if stored is not None:
        cert = certify(claim, stored)
        assert cert.certified, f"{key}: stored counterexample no longer certifies: {cert.detail}"
    res = run_claim(claim, seed=SEED, explicit_cases=[stored] if stored is not None else (), **profile)
    assert res.verdict == "refuted", f"{key}: {res.verdict}: {res.reason}"
