"""Determinism: the same seed and profile give the same audit.json (timings aside) and the same
counterexample files, serially, on the fork pool and on a dask.distributed LocalCluster.

The profiles budget solver *work units* (``kpverify.work``), not seconds, so load and worker count
cannot change how many cases a claim gets; Hypothesis's local-constant pool is kept empty during a
search (``engine._without_local_constants``) so what a process imported before does not matter either.
"""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from jsondiff import json_diff
from kpverify.audit import strip_timing
from kpverify.cli import main

KEYS = ["constant-input-limit.as-stated", "convergent-input-proof-interval.as-stated",
        "periodic-existence.repaired", "lipschitz-estimate.as-stated"]
#: real audit runs (subprocesses, fork pool, dask): the slow subset
pytestmark = pytest.mark.slow

USER_CLAIMS = '''
import numpy as np
from hypothesis import strategies as st
from kpverify import MSMAModel, strategies as S
from kpverify.claims.base import Claim, Evaluation
from kpverify.dynamics import solve_case, trajectory
from kpverify.scenario import Scenario


LIMIT = 0.5  # a module constant: shipped to dask workers with the class (pickled by value)


class SmallError(Claim):
    """Conjecture (false): for the MSMA-like model and a sine input, max|e| <= LIMIT * Lip(r) / K."""
    id, variant = "user-small-error", "as-stated"
    statement = "max_t |e(t)| <= 0.5 Lip(r)/K"
    quantity, bound = "max |e|", "0.5 Lip(r)/K"

    def cases(self):
        return st.builds(lambda K, r: Scenario.make(MSMAModel(), r, K=K, u0=0.0, t_end=2.0),
                         S.gains(1.0, 100.0), S.sines(0.1, 2.1, 0.1, 10.0))

    def evaluate(self, case, method="reference"):
        sol = solve_case(case, 0, method)
        _, r = case.build()
        t, u, w = trajectory(sol)
        e = np.abs(r(t) - w)
        return Evaluation(float(e.max()), LIMIT * r.lipschitz / case.K, error_estimate=sol.error_estimate)
'''


def _audit(out: Path, *extra) -> dict:
    rc = main(["audit", "--profile", "quick", "--seed", "11", "--out", str(out), *extra])
    assert rc == 0
    return json.loads((out / "audit.json").read_text())


def _same_files(a: Path, b: Path):
    names = sorted(p.name for p in (a / "counterexamples").iterdir())
    assert names == sorted(p.name for p in (b / "counterexamples").iterdir())
    assert any(n.endswith(".json") for n in names)
    rerun = shutil.which("rerun") or str(Path(sys.executable).parent / "rerun")
    for n in names:
        fa, fb = a / "counterexamples" / n, b / "counterexamples" / n
        if n.endswith(".rrd"):
            # rerun-sdk 0.41 stamps row ids with the clock: same data, not the same bytes (docs/recordings.md)
            res = subprocess.run([rerun, "rrd", "compare", "--unordered", str(fa), str(fb)], capture_output=True,
                                 text=True, timeout=120)
            assert res.returncode == 0, (n, res.stdout[-2000:], res.stderr[-2000:])
        else:
            assert fa.read_bytes() == fb.read_bytes(), n


@pytest.fixture(scope="module")
def serial(tmp_path_factory):
    out = tmp_path_factory.mktemp("serial")
    return out, _audit(out, "--claims", *KEYS)


def test_serial_runs_repeat_exactly(serial, tmp_path):
    out, doc = serial
    again = _audit(tmp_path, "--claims", *KEYS)
    assert strip_timing(again) == strip_timing(doc), json_diff(strip_timing(again), strip_timing(doc))[:5]
    _same_files(tmp_path, out)
    assert [c["verdict"] for c in doc["claims"]].count("refuted") >= 2  # the comparison covers counterexamples


def test_fork_pool_gives_the_serial_result(serial, tmp_path):
    out, doc = serial
    got = _audit(tmp_path, "--claims", *KEYS, "--workers", "2", "--executor", "processes")
    assert got["run"]["workers"] == 2
    assert strip_timing(got) == strip_timing(doc), json_diff(strip_timing(got), strip_timing(doc))[:5]
    _same_files(tmp_path, out)


def test_dask_local_cluster_gives_the_serial_result(serial, tmp_path):
    pytest.importorskip("distributed")
    out, doc = serial
    got = _audit(tmp_path, "--claims", *KEYS, "--workers", "2", "--executor", "dask")
    assert strip_timing(got) == strip_timing(doc), json_diff(strip_timing(got), strip_timing(doc))[:5]
    _same_files(tmp_path, out)


def test_user_claims_file_runs_identically_on_dask(tmp_path):
    pytest.importorskip("distributed")
    f = tmp_path / "my_claims.py"
    f.write_text(USER_CLAIMS)
    a = _audit(tmp_path / "a", "--claims-file", str(f), "--claims", "user-small-error")
    b = _audit(tmp_path / "b", "--claims-file", str(f), "--claims", "user-small-error", "--workers", "2",
               "--executor", "dask")
    assert [c["key"] for c in a["claims"]] == ["user-small-error.as-stated"]
    assert a["claims"][0]["verdict"] == "refuted" and a["claims_file"] == str(f)
    assert strip_timing(a) == strip_timing(b), json_diff(strip_timing(a), strip_timing(b))[:5]
    _same_files(tmp_path / "a", tmp_path / "b")


def test_work_units_are_recorded_and_bound_the_search(serial):
    _, doc = serial
    units = {c["key"]: c["work_units"] for c in doc["claims"]}
    assert all(u >= 0 for u in units.values()) and units["periodic-existence.repaired"] > 0
    from kpverify.claims import CLAIMS
    from kpverify.engine import run_claim

    claim = CLAIMS["periodic-existence.repaired"]
    free = run_claim(claim, max_examples=60, seed=3)
    budget = free.work_units / 4
    capped = run_claim(claim, max_examples=60, seed=3, work_budget=budget)
    assert "work budget" in capped.reason and "work budget" not in free.reason
    assert capped.cases < free.cases
    assert budget < capped.work_units < free.work_units  # stopped at the first case past the budget


def test_audit_on_a_scheduler_address_gives_the_serial_result(serial, tmp_path):
    """``--scheduler ADDRESS``: a LocalCluster started here on loopback stands for a remote cluster."""
    distributed = pytest.importorskip("distributed")
    out, doc = serial
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1",
                                  dashboard_address=None) as cluster:
        got = _audit(tmp_path, "--claims", *KEYS, "--scheduler", cluster.scheduler_address)
    assert got["run"]["scheduler"] == cluster.scheduler_address
    assert strip_timing(got) == strip_timing(doc), json_diff(strip_timing(got), strip_timing(doc))[:5]
    _same_files(tmp_path, out)


def test_work_cache_charges_a_hit_what_the_computation_cost():
    from kpverify.work import WorkCache, WorkMeter, charge

    cache, calls = WorkCache(max_size=2), []

    def compute():
        calls.append(1)
        charge(7.5)
        return None  # a cached None is a value, not a miss

    with WorkMeter() as first:
        assert cache.get("k", compute) is None
    with WorkMeter() as again:
        assert cache.get("k", compute) is None
    assert first.units == again.units == 7.5 and len(calls) == 1
    cache.get("a", compute), cache.get("b", compute)
    assert len(cache) == 2  # the oldest entry was dropped


def test_a_meter_tells_the_cost_kinds_apart_and_a_cache_hit_replays_each():
    from kpverify import work
    from kpverify.work import WorkCache, WorkMeter, charge

    def compute():
        charge(2.0, work.REFERENCE)
        charge(0.5, work.DENSE)
        return 1

    cache = WorkCache()
    with WorkMeter() as outer:
        charge(3.0, work.DRAWS)
        with WorkMeter() as inner:
            cache.get("k", compute)
            cache.get("k", compute)  # a hit: the same charges, kind by kind
        charge(1.0)
    assert inner.by_kind == {work.REFERENCE: 4.0, work.DENSE: 1.0}
    assert outer.by_kind == {work.DRAWS: 3.0, work.REFERENCE: 4.0, work.DENSE: 1.0, work.OTHER: 1.0}
    assert outer.units == sum(outer.by_kind.values()) == 9.0
    assert set(outer.by_kind) <= set(work.KINDS)


def test_a_claims_search_charges_draws_cases_and_solves_by_kind():
    """The engine's and the solvers' charges carry their kind (bench/bench_work_units.py fits a price to each)."""
    from kpverify import work
    from kpverify.claims import CLAIMS
    from kpverify.engine import run_claim

    with work.WorkMeter() as meter:
        res = run_claim(CLAIMS["fig4-error-converges-to-zero.numerical-section"], max_examples=5, seed=3, prove=False)
    kinds = meter.by_kind
    assert res.cases >= 1 and kinds[work.CASES] == work.CASE * res.cases
    assert kinds[work.DRAWS] >= work.DRAW * res.cases  # rejected draws are charged too
    assert kinds.get(work.REFERENCE, 0.0) > 0.0 and kinds.get(work.OTHER, 0.0) == 0.0
    assert abs(meter.units - sum(kinds.values())) <= 1e-9 * meter.units


def test_a_claims_work_does_not_depend_on_what_ran_before_it_in_the_process():
    """The Fig. 5 claims share memoised Poincare iterations; a warm cache must not shrink a claim's work."""
    from kpverify.claims import CLAIMS
    from kpverify.dynamics.memo import Memo
    from kpverify.engine import PROFILES, run_claim

    keys = ["fig5-below-amplitude.numerical-section", "fig5-monotone-in-gain.numerical-section"]
    settings = PROFILES["quick"]
    Memo.clear_all()
    cold = run_claim(CLAIMS[keys[0]], seed=5, **settings)
    run_claim(CLAIMS[keys[1]], seed=5, **settings)
    warm = run_claim(CLAIMS[keys[0]], seed=5, **settings)
    assert cold.work_units > 0
    assert (warm.work_units, warm.cases, warm.verdict) == (cold.work_units, cold.cases, cold.verdict)
