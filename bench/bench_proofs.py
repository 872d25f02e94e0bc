"""Time of ``kpverify prove`` on every committed counterexample: median and max (target <= 10 s each).

Run: python bench/bench_proofs.py  (arXiv:2603.03891 counterexamples in reports/counterexamples/).
"""

from __future__ import annotations

import json
import statistics
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def main() -> int:
    from kpverify.cli import main as cli

    times = []
    for path in sorted((ROOT / "reports" / "counterexamples").glob("*.json")):
        start = time.perf_counter()
        rc = cli(["prove", str(path)])
        dt = time.perf_counter() - start
        times.append(dt)
        print(json.dumps({"file": path.name, "exit": rc, "seconds": round(dt, 3)}), file=sys.stderr)
    print(f"kpverify prove on {len(times)} files: median {statistics.median(times):.2f} s, max {max(times):.2f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
