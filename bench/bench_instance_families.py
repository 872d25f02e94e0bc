"""Benchmark: one drawn case carrying several theorem instances, against one instance per case (issue #14).

A case of the cheap claims costs 3-8 ms, mostly Hypothesis and the strategy's Python (bench_case_cost.py);
a family of instances would share that draw.  Here a family keeps the drawn case's operator, input, gain and horizon
and derives initial data from it: the state on gamma_r, on gamma_l and midway at u0, and u0 moved both
ways by 5, 25 and 100 % of (1 + |u0|) with the state carried by (rv) or put on either curve (for the
operator claims: the two initial states on the curves or midway), keeping only the instances the claim's
own ``violated_hypotheses`` accepts.  A wrapper claim measures every instance with the method it is given
and returns the worst, so the engine, the certification and shrinking run unchanged.

It prints, with the same work budget: (1) instances measured per CPU second and independent draws for
holding claims; (2) the work units and CPU seconds to the first certified refutation of refutable claims, seed by
seed (shrinking and proofs off).  The design was not adopted (docs/audit.md, "What a case costs").

Run:  python bench/bench_instance_families.py [--seeds 4] [--budget 8e6]
"""

from __future__ import annotations

import argparse
import dataclasses
import math
import time

import numpy as np

HOLDING = ("constant-input-limit.repaired", "existence-uniqueness.as-stated", "lipschitz-estimate.as-stated")
REFUTABLE = ("convergent-input-proof-interval.as-stated", "periodic-all-solutions.repaired",
             "constant-input-limit.numerical-section", "periodic-all-solutions.numerical-section")
SHIFTS = (0.05, 0.25, 1.0)


def on_curves(lo, hi) -> list:
    out = [lo, hi, 0.5 * (lo + hi)]
    if np.ndim(lo):
        out.append(np.where(np.arange(np.size(lo)) % 2 == 0, lo, hi))
    return [s for s in out if np.all(np.isfinite(s))]


def _key(w):
    return None if w is None else tuple(np.atleast_1d(np.asarray(w, float)).tolist())


def _state(w):
    return float(w) if np.ndim(w) == 0 else np.asarray(w, float)


def family(claim, case) -> list:
    """The case and the instances derived from it that satisfy ``claim``'s hypotheses (module docstring)."""
    from kpverify.cases import OperatorCase
    from kpverify.scenario import InitialState, Scenario

    out = [case]
    if isinstance(case, Scenario) and case.second is None and case.initial.w0 is not None:
        op, _ = case.build()
        u0, w0 = float(case.initial.u0), case.initial.w0
        pairs = [(u0, s) for s in on_curves(*op.state_bounds(u0))]
        for shift in SHIFTS:
            for u in (u0 - shift * (1 + abs(u0)), u0 + shift * (1 + abs(u0))):
                lo, hi = op.state_bounds(u)
                carried = float(min(max(float(w0), lo), hi)) if np.ndim(lo) == 0 else np.clip(w0, lo, hi)
                pairs += [(u, carried), (u, lo), (u, hi)]
        seen = {(u0, _key(w0))}
        for u, w in pairs:
            if (u, _key(w)) in seen or not math.isfinite(u):
                continue
            seen.add((u, _key(w)))
            inst = dataclasses.replace(case, initial=InitialState(float(u), _state(w)))
            if not claim.violated_hypotheses(inst):
                out.append(inst)
    elif isinstance(case, OperatorCase) and case.w01 is not None:
        op = case.build()
        firsts, seconds = on_curves(*op.state_bounds(case.u1[0])), on_curves(*op.state_bounds(case.u2[0]))
        same = case.w01 is case.w02
        seen = {(_key(case.w01), _key(case.w02))}
        for a, b in ([(a, a) for a in firsts] if same else [(a, b) for a in firsts for b in seconds]):
            if (_key(a), _key(b)) in seen:
                continue
            seen.add((_key(a), _key(b)))
            inst = dataclasses.replace(case, w01=_state(a), w02=_state(b))
            if not claim.violated_hypotheses(inst):
                out.append(inst)
    return out


class Family:
    """``claim`` over families: the search's (reference) evaluation measures every instance and returns the
    worst; the certification's methods measure only that worst instance, as an engine that certified one
    instance would."""

    def __init__(self, claim):
        self._claim = claim
        self.instances = 0
        self._worst: dict = {}  # case key -> its worst instance under the reference method

    def __getattr__(self, name):
        return getattr(self._claim, name)

    def evaluate(self, case, method="reference"):
        from kpverify.claims.base import Undecided, measure
        from kpverify.dynamics import REFERENCE, as_method
        from kpverify.engine import _case_key, significant

        key = _case_key(case)
        if as_method(method) != REFERENCE:
            if key not in self._worst:
                self.evaluate(case, REFERENCE)
            return self._claim.evaluate(self._worst[key], method=method)
        from kpverify.work import CASE, CASES, charge

        worst = None
        for i, inst in enumerate(family(self._claim, case)):
            if i:
                charge(CASE, CASES)  # the engine charges the first instance's measurement Python; the others too
            ev = measure(self._claim, inst, method)
            self.instances += 1
            rank = (ev.decided, significant(ev), ev.violated, ev.margin_ratio if ev.decided else -math.inf)
            if worst is None or rank > worst[0]:
                worst = (rank, ev, inst)
        self._worst[key] = worst[2]
        if not worst[1].decided:
            raise Undecided(worst[1].reason)
        return worst[1]


def main(argv=None) -> int:
    from kpverify.claims import CLAIMS
    from kpverify.engine import run_claim

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=4)
    ap.add_argument("--budget", type=float, default=8e6, help="work units per search")
    ap.add_argument("--holding-budget", type=float, default=1.5e6)
    args = ap.parse_args(argv)
    run_claim(CLAIMS[HOLDING[0]], max_examples=3, seed=0, prove=False)  # compile the kernels

    print(f"(1) holding claims, {args.holding_budget:g} units each: independent draws and instances per CPU second")
    for key in HOLDING:
        row = []
        for name, claim in (("one instance a case", CLAIMS[key]), ("families", Family(CLAIMS[key]))):
            t = time.process_time()
            res = run_claim(claim, max_examples=100_000, seed=5, work_budget=args.holding_budget, prove=False)
            cpu = time.process_time() - t
            inst = claim.instances if isinstance(claim, Family) else res.cases
            row.append((name, res.verdict, res.cases, inst, inst / cpu))
        (_, v1, c1, i1, r1), (_, v2, c2, i2, r2) = row
        print(f"  {key:45s} draws {c1:5d} -> {c2:5d} ({c2 / c1:.2f}x), instances/s {r1:6.0f} -> {r2:6.0f} "
              f"({r2 / r1:.2f}x); {v1} / {v2}")

    print(f"\n(2) refutable claims: work units to the first certified violation (no shrinking, no proof), "
          f"budget {args.budget:g}")
    tally = {"fewer": 0, "more": 0, "within 10%": 0, "not both refuted": 0}
    for key in REFUTABLE:
        for seed in range(args.seeds):
            units = []
            for claim in (CLAIMS[key], Family(CLAIMS[key])):
                t = time.process_time()
                res = run_claim(claim, max_examples=100_000, seed=1000 + seed, work_budget=args.budget,
                                shrink_budget=1.0, prove=False)
                units.append((res.verdict, res.work_units, time.process_time() - t))
            (v1, u1, c1), (v2, u2, c2) = units
            if v1 != "refuted" or v2 != "refuted":
                tally["not both refuted"] += 1
                how = f"{v1} / {v2}"
            else:
                ratio = c2 / c1
                tally["within 10%" if abs(ratio - 1) <= 0.1 else "fewer" if ratio < 1 else "more"] += 1
                how = (f"{u1 / 1e3:6.0f}k -> {u2 / 1e3:6.0f}k units ({u2 / u1:.2f}x), "
                       f"CPU {c1:6.3f} -> {c2:6.3f} s ({ratio:.2f}x)")
            print(f"  {key:45s} seed {1000 + seed}: {how}", flush=True)
    print("  families needed CPU (to the first refutation): " + ", ".join(f"{k}: {v}" for k, v in tally.items()))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
