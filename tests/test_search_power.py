"""Search power (issue #14): the quick profile refutes every refutable statement of the paper by search alone.

"Refutable" = refuted in the committed report (reports/audit.json, default profile) in the variant that states
the paper's theorem as written ("as-stated"); bench/bench_search_power.py also reports the numerical-section
variants (the theorems restricted to the paper's numerical models), which the quick profile need not all find.
The engine is given no stored or hand-placed case (no ``explicit_cases``).  Seeds 1 and 2 here; seeds 1-5 in
bench/bench_search_power.py.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from kpverify.claims import CLAIMS
from kpverify.engine import PROFILES, run_claim
from kpverify.audit.running import claim_seed

REPORT = Path(__file__).resolve().parent.parent / "reports" / "audit.json"
PAPER_VARIANTS = ("as-stated",)


def refutable() -> list[str]:
    """Keys of the paper's statements the committed report refutes."""
    doc = json.loads(REPORT.read_text())
    return [f"{c['id']}.{c['variant']}" for c in doc["claims"]
            if c["verdict"] == "refuted" and c["variant"] in PAPER_VARIANTS]


def test_the_committed_report_refutes_paper_statements():
    keys = refutable()
    assert len(keys) >= 8 and all(k in CLAIMS for k in keys), keys


@pytest.mark.slow
@pytest.mark.parametrize("seed", [1, 2])
def test_quick_profile_refutes_every_refutable_statement(seed):
    missed = {}
    for key in refutable():
        res = run_claim(CLAIMS[key], seed=claim_seed(seed, key), **PROFILES["quick"])
        if res.verdict != "refuted":
            missed[key] = f"{res.verdict} after {res.cases} cases: {res.reason}"
    assert not missed, missed
