"""Benchmark: where a case's CPU goes, claim by claim (issue #14; docs/audit.md, "What a case costs").

For each claim, runs its search (all phases, ``--cases`` cases, no work budget, no proof) and splits the CPU
per case into: drawing (the claim's strategy inside Hypothesis: its choices and the strategy's Python), the
measurement (``claim.evaluate`` with the reference method, solves included), and the rest, Hypothesis's own
engine (its mutations, the targeted phase's hill climbing, bookkeeping); with the choices a draw makes.

Run:  python bench/bench_case_cost.py [--cases 400] [--claims KEY ...]
"""

from __future__ import annotations

import argparse
import time

#: the claims that solve little: their cases are the cheapest, and their number is what a profile buys
CHEAP = ("lipschitz-estimate.as-stated", "lipschitz-estimate.numerical-section",
         "lipschitz-estimate-initial-data.as-stated", "operator-lipschitz.as-stated",
         "operator-lipschitz.numerical-section", "existence-uniqueness.as-stated",
         "existence-uniqueness.numerical-section", "constant-input-limit.repaired",
         "constant-input-limit-numerical.repaired", "periodic-existence.numerical-section",
         "periodic-ordered-contraction.numerical-section", "fig3-exponential-convergence.numerical-section",
         "fig4-error-converges-to-zero.numerical-section")


class Timed:
    """``claim`` whose draws and reference evaluations are timed (CPU), the rest delegated."""

    def __init__(self, claim):
        self._claim = claim
        self.draw = self.measure = 0.0
        self.draws = self.measured = self.choices = 0

    def __getattr__(self, name):
        return getattr(self._claim, name)

    def cases(self):
        from hypothesis import strategies as st
        from hypothesis.control import current_build_context

        base = self._claim.cases()

        @st.composite
        def timed(draw):
            data = current_build_context().data
            n0, t0 = len(data.nodes), time.process_time()
            value = draw(base)
            self.draw += time.process_time() - t0
            self.draws += 1
            self.choices += len(data.nodes) - n0
            return value

        return timed()

    def evaluate(self, case, method="reference"):
        from kpverify.dynamics import REFERENCE, as_method

        if as_method(method) != REFERENCE:
            return self._claim.evaluate(case, method=method)
        t0 = time.process_time()
        try:
            return self._claim.evaluate(case, method=method)
        finally:
            self.measure += time.process_time() - t0
            self.measured += 1


def main(argv=None) -> int:
    from kpverify.claims import CLAIMS
    from kpverify.engine import run_claim

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cases", type=int, default=400)
    ap.add_argument("--claims", nargs="*", default=list(CHEAP))
    ap.add_argument("--seed", type=int, default=5)
    args = ap.parse_args(argv)
    run_claim(CLAIMS[args.claims[0]], max_examples=10, seed=1, prove=False)  # compile the kernels
    print(f"{'claim':48s} {'cases':>5} {'ms/case':>7} {'draw':>6} {'choices':>7} {'measure':>7} {'Hypothesis':>10}")
    for key in args.claims:
        run_claim(CLAIMS[key], max_examples=10, seed=1, prove=False)  # this claim's first-use costs
        claim = Timed(CLAIMS[key])
        t0 = time.process_time()
        res = run_claim(claim, max_examples=args.cases, seed=args.seed, work_budget=1e12, prove=False)
        cpu = time.process_time() - t0
        n = max(res.cases, 1)
        rest = cpu - claim.draw - claim.measure
        print(f"{key:48s} {res.cases:5d} {1e3 * cpu / n:7.2f} {1e3 * claim.draw / max(claim.draws, 1):6.2f} "
              f"{claim.choices / max(claim.draws, 1):7.0f} {1e3 * claim.measure / max(claim.measured, 1):7.2f} "
              f"{1e3 * rest / n:10.2f}", flush=True)
    print("ms per case, per draw and per measurement (CPU); choices per draw; Hypothesis = the rest, per case")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
