"""Every committed counterexample satisfies the hypotheses its claim states (``Claim.violated_hypotheses``).

A refutation outside the statement's hypotheses would refute nothing; this holds for every claim at once.
"""

import pytest
from conftest import stored_counterexample

from kpverify.claims import CLAIMS

STORED = [key for key in CLAIMS if stored_counterexample(key) is not None]


def test_some_counterexamples_are_stored():
    assert len(STORED) >= 10


@pytest.mark.parametrize("key", STORED)
def test_stored_counterexample_satisfies_the_stated_hypotheses(key):
    assert CLAIMS[key].violated_hypotheses(stored_counterexample(key)) == []


@pytest.mark.parametrize("key", sorted(CLAIMS))
def test_every_claim_checks_its_hypotheses(key):
    """No claim inherits a vacuous check: violated_hypotheses is defined below Claim itself."""
    from kpverify.claims.base import Claim

    assert type(CLAIMS[key]).violated_hypotheses is not Claim.violated_hypotheses
