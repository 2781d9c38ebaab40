"""A long fuzz run: ``python tests/fuzz/run.py --n 10000`` (issue 32).

The same seeded inputs as CI's suite (``tests/fuzz/test_fuzz.py``, which runs
``SHIPLAB_FUZZ_N``, default 240), many more of them: mutated scenario YAML, GeoJSON, map images,
grid files, hostile weights, and records.  Every input must end in success or a located error;
the run prints the outcome counts, the rate and each crash, hang or NaN run, and exits 1 if any.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
sys.path.insert(0, str(Path(__file__).resolve().parents[2]))  # the repository: tests.*

from test_fuzz import run_fuzz


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--n", type=int, default=10_000, help="inputs to run")
    ap.add_argument("--seed", type=int, default=0, help="seed of the inputs")
    args = ap.parse_args()
    bad: list[str] = []
    t0 = time.perf_counter()
    counts = run_fuzz(args.n, seed=args.seed, report=bad.append)
    seconds = time.perf_counter() - t0
    for line in bad:
        print(line)
    print(
        f"{args.n} inputs (seed {args.seed}) in {seconds:.0f} s ({args.n / seconds:.1f}/s): {counts}"
    )
    return 1 if counts.get("crash") or counts.get("hang") or counts.get("nan") else 0


if __name__ == "__main__":
    sys.exit(main())
