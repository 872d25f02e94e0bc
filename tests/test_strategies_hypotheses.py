"""Every case a claim's strategy draws satisfies the hypotheses the claim states (``violated_hypotheses``).

One test for the claims whose strategies draw nothing outside their hypotheses; the packages with a
known, counted strategy defect or a slow draw keep their own version of it (``test_strategies_periodic``,
``test_strategies_convergent_input``, ``test_strategies_boundedness``).
"""

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from kpverify.claims import CLAIMS

#: packages (claim ids by prefix) tested by their own module, with the reason in that module
OWN_TEST = ("periodic-", "monotonicity-step", "poincare-nonexpansive", "convergent-input-", "boundedness.")
KEYS = sorted(k for k in CLAIMS if not k.startswith(OWN_TEST))
SETTINGS = settings(max_examples=30, deadline=None, database=None, derandomize=True,
                    suppress_health_check=list(HealthCheck))


def test_every_claim_is_covered_here_or_by_its_package():
    own = [k for k in CLAIMS if k.startswith(OWN_TEST)]
    assert len(KEYS) + len(own) == len(CLAIMS) and len(KEYS) >= 20


@pytest.mark.parametrize("key", KEYS)
@SETTINGS
@given(data=st.data())
def test_drawn_cases_satisfy_the_stated_hypotheses(key, data):
    claim = CLAIMS[key]
    assert claim.violated_hypotheses(data.draw(claim.cases())) == []
