"""Benchmark: search power of the audit profiles (issue #14).

For each seed, runs ``kpverify audit --profile PROFILE --seed N --workers W`` into a temporary folder and
prints wall and CPU time, the total number of cases, how many of its refutations the proof checker proved,
and which of the paper's refutable statements (refuted in the committed reports/audit.json: the
"as-stated" variants, the goal of issue #14, and the "numerical-section" ones) it refuted by search
alone.  The audit is given no stored or hand-placed case.

Run:  python bench/bench_search_power.py [--profile quick] [--seeds 1,2,3,4,5] [--workers 2]
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
PAPER_VARIANTS = ("as-stated", "numerical-section")


def refutable(variants=PAPER_VARIANTS) -> list[str]:
    doc = json.loads((ROOT / "reports" / "audit.json").read_text())
    return [f"{c['id']}.{c['variant']}" for c in doc["claims"]
            if c["verdict"] == "refuted" and c["variant"] in variants]


def run(profile: str, seed: int, workers: int) -> dict:
    with tempfile.TemporaryDirectory() as tmp:
        cmd = [sys.executable, "-m", "kpverify", "audit", "--profile", profile, "--seed", str(seed),
               "--workers", str(workers), "--out", tmp]
        t0 = time.perf_counter()
        proc = subprocess.run(cmd, capture_output=True, text=True, cwd=ROOT)
        wall = time.perf_counter() - t0
        if proc.returncode != 0:
            raise SystemExit(f"audit failed (exit {proc.returncode}): {proc.stderr.strip()[-500:]}")
        doc = json.loads((Path(tmp) / "audit.json").read_text())
    verdicts = {f"{c['id']}.{c['variant']}": c["verdict"] for c in doc["claims"]}
    cases = sum(c["cases"] for c in doc["claims"])
    cpu = sum((c.get("timing") or {}).get("cpu_seconds") or 0.0 for c in doc["claims"])
    refuted = [c for c in doc["claims"] if c["verdict"] == "refuted"]
    proved = sum(1 for c in refuted if (c.get("proof") or {}).get("status") == "proved")
    return {"seed": seed, "wall_s": wall, "claims_cpu_s": cpu, "cases": cases, "verdicts": verdicts,
            "proved": f"{proved}/{len(refuted)}"}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--profile", default="quick")
    ap.add_argument("--seeds", default="1,2,3,4,5")
    ap.add_argument("--workers", type=int, default=2)
    args = ap.parse_args(argv)
    literal, numerical = refutable(("as-stated",)), refutable(("numerical-section",))
    print(f"profile {args.profile}, {args.workers} workers; refutable statements of the paper: {len(literal)} as "
          f"stated, {len(numerical)} numerical-section")
    print(f"{'seed':>4} {'wall s':>7} {'claims CPU s':>12} {'cases':>6} {'proved':>6}  as-stated  missed | "
          "numerical-section  missed")
    all_ok = True
    for seed in [int(s) for s in args.seeds.split(",") if s.strip()]:
        row = run(args.profile, seed, args.workers)
        miss_l = [k for k in literal if row["verdicts"].get(k) != "refuted"]
        miss_n = [k for k in numerical if row["verdicts"].get(k) != "refuted"]
        all_ok &= not miss_l
        print(f"{seed:>4} {row['wall_s']:7.1f} {row['claims_cpu_s']:12.1f} {row['cases']:6d} {row['proved']:>6}  "
              f"{len(literal) - len(miss_l):>4}/{len(literal):<4} {', '.join(miss_l) or '-'} | "
              f"{len(numerical) - len(miss_n):>4}/{len(numerical):<4} {', '.join(miss_n) or '-'}")
    print("goal (issue #14): every as-stated refutable statement refuted for every seed:", "met" if all_ok else "NOT met")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
