"""Cold and warm start: how long a new user waits before shiplab answers.

Each figure is measured in a fresh Python process; "cold" runs get a new, empty
``NUMBA_CACHE_DIR`` (nothing compiled yet), "warm" runs reuse the folder a cold run filled.

Figures (issue 24's targets on a 2-core machine, fresh cache):

* ``import shiplab``                                       (informative)
* first step of a one-ship thesis scenario, after import   <= 10 s
* the first 100-ship step after it, in the same process     <= 5 s more
* ``import shiplab.envs`` (cold process)                    <= 2 s
* ``shiplab demo --quiet`` (cold cache)                     <= 20 s
* ``shiplab demo --quiet`` (warm cache)                     <= 5 s

Usage::

    python benchmarks/bench_coldstart.py            # every figure, once
    python benchmarks/bench_coldstart.py --repeat 3 # the median of three runs of each
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

TARGETS_S = {
    "first_step_1_ship": 10.0,
    "first_step_100_ships_more": 5.0,
    "import_envs": 2.0,
    "demo_cold": 20.0,
    "demo_warm": 5.0,
}

STEPS = r"""
import json, time
t0 = time.perf_counter()
import shiplab
t1 = time.perf_counter()
b = shiplab.ScenarioBuilder("one")
b.ship("a", preset="lifeboat", position=(0, 0), heading_deg=0, speed_kn=8)
s = shiplab.make_state(b.build())
s = shiplab.step(s, None)
t2 = time.perf_counter()
b = shiplab.ScenarioBuilder("fleet")
for k in range(100):
    b.ship(f"s{k}", preset="lifeboat", position=(200.0 * (k // 10), 200.0 * (k % 10)),
           heading_deg=0, speed_kn=8, destination=(200.0 * (k // 10) + 5000, 200.0 * (k % 10)),
           autopilot=True)
f = shiplab.make_state(b.build())
f = shiplab.step(f, None)
t3 = time.perf_counter()
print(json.dumps({"import_shiplab": t1 - t0, "first_step_1_ship": t2 - t1,
                  "first_step_100_ships_more": t3 - t2}))
"""

ENVS = r"""
import json, time
t0 = time.perf_counter()
import shiplab.envs
print(json.dumps({"import_envs": time.perf_counter() - t0}))
"""


def _env(cache: str) -> dict[str, str]:
    env = dict(os.environ)
    env["NUMBA_CACHE_DIR"] = cache
    env.setdefault("MPLBACKEND", "Agg")
    return env


def _python(code: str, cache: str) -> dict[str, float]:
    out = subprocess.run(
        [sys.executable, "-c", code], env=_env(cache), capture_output=True, text=True, check=True
    )
    return dict(json.loads(out.stdout.strip().splitlines()[-1]))


def _demo(cache: str, out: str) -> float:
    cli = [sys.executable, "-m", "shiplab", "demo", "--quiet", "--out", out]
    t0 = time.perf_counter()
    subprocess.run(cli, env=_env(cache), capture_output=True, text=True, check=True)
    return time.perf_counter() - t0


def measure_once() -> dict[str, float]:
    """Every figure once, each cold figure with a new cache folder."""
    figures: dict[str, float] = {}
    with tempfile.TemporaryDirectory(prefix="shiplab-cold-") as tmp:
        figures.update(_python(STEPS, os.path.join(tmp, "a")))
        envs_cache = os.path.join(tmp, "b")
        figures.update(_python(ENVS, envs_cache))
        demo_cache = os.path.join(tmp, "c")
        figures["demo_cold"] = _demo(demo_cache, os.path.join(tmp, "out1"))
        figures["demo_warm"] = _demo(demo_cache, os.path.join(tmp, "out2"))
        shutil.rmtree(tmp, ignore_errors=True)
    return figures


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--repeat", type=int, default=1, help="runs of each figure (median)")
    args = ap.parse_args()
    runs = [measure_once() for _ in range(args.repeat)]
    print(f"cold start, {args.repeat} run(s), median [s] (target)")
    for name in runs[0]:
        value = statistics.median(r[name] for r in runs)
        target = TARGETS_S.get(name)
        verdict = (
            "" if target is None else f"(<= {target:g} s: {'ok' if value <= target else 'MISSED'})"
        )
        print(f"  {name:28s} {value:7.2f} s  {verdict}")


if __name__ == "__main__":
    main()
