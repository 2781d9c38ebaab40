"""shiplab.sweep: evaluation-like episodes of the four thesis encounters, serial vs local vs Ray.

Each episode loads one of the thesis encounters from ``scenarios/`` (head-on, crossing from the
left and from the right, overtaking; sent once to each worker as ``shared=``), perturbs the
target's heading and speed from the row's seed, simulates ``STEPS`` steps with ``shiplab.simulate``
and returns the ships' smallest distance. The same sweep runs on the ``serial``, ``local``
(loky) and ``ray`` (embedded) backends in one run, and the tables must be equal.

Printed, all from this one run:
- start-up: the first, tiny sweep (two episodes per core) on a fresh backend: worker processes
  started, shiplab imported and its compiled kernels loaded in them, for Ray also ``ray.init``;
- throughput [episodes/s] of the whole sweep on the warm backend, and its ratio to serial (the
  target is at least 1.7x on 2 cores);
- per-task overhead: a no-op sweep with one row per task, less the same rows in one chunk each.

Usage: ``python benchmarks/bench_sweep.py [N] [STEPS]`` (default 10000 episodes of 20 steps).
"""

from __future__ import annotations

import os
import sys
import time
from pathlib import Path
from typing import Any

import pandas as pd

import shiplab
from shiplab import sweep
from shiplab.sweep.backends import cpu_count

ENCOUNTERS = ("head_on", "crossing_left", "crossing_right", "overtaking")
SCENARIOS = Path(__file__).resolve().parents[1] / "scenarios"
BACKENDS = ("serial", "local", "ray")
N_NOOP = 400


def episode(row: dict[str, Any], scenarios: dict[str, Any], steps: int) -> dict[str, Any]:
    """One seeded encounter: the target's heading +-5 deg and speed +-1 kn off the file's."""
    import numpy as np

    rng = np.random.default_rng(row["seed"])
    sc = scenarios[row["encounter"]]
    own, target = sc.ships
    target = target.model_copy(
        update={
            "heading_deg": target.heading_deg + float(rng.uniform(-5, 5)),
            "speed_kn": target.speed_kn + float(rng.uniform(-1, 1)),
        }
    )
    traj = shiplab.simulate(sc.model_copy(update={"ships": (own, target)}), steps=steps)
    xy = traj.stack[:, 0:2, :]
    gap = np.hypot(*(xy[:, :, 1] - xy[:, :, 0]).T)
    return {"min_distance_m": float(gap.min()), "steps": int(len(gap) - 1)}


def noop(row: dict[str, Any]) -> dict[str, Any]:
    """Nothing: what a task costs beyond its work."""
    return {"i": row["k"]}


def main() -> None:
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 10_000
    steps = int(sys.argv[2]) if len(sys.argv) > 2 else 20
    scenarios = {name: shiplab.load_scenario(SCENARIOS / f"{name}.yaml") for name in ENCOUNTERS}
    params = sweep.grid(episode=range(n // len(ENCOUNTERS)), encounter=list(ENCOUNTERS))
    shared = {"scenarios": scenarios, "steps": steps}
    episode({"seed": 0, "encounter": "head_on"}, scenarios, steps)  # compile/load the kernels here
    load = ", ".join(f"{x:.1f}" for x in os.getloadavg())
    print(f"{len(params)} episodes of {steps} steps on {cpu_count()} cores (load average {load})")
    rows = []
    tables = {}
    for backend in BACKENDS:
        t0 = time.perf_counter()
        warm = params.iloc[: 2 * cpu_count()]
        sweep.run(episode, warm, backend=backend, shared=shared, chunksize=1, progress=False)
        startup = time.perf_counter() - t0
        t0 = time.perf_counter()
        tables[backend] = sweep.run(
            episode, params, backend=backend, shared=shared, seed=1, progress=False
        )
        wall = time.perf_counter() - t0
        noops = sweep.grid(k=range(N_NOOP))
        t0 = time.perf_counter()
        sweep.run(noop, noops, backend=backend, chunksize=1, progress=False)
        per_task = time.perf_counter() - t0
        t0 = time.perf_counter()
        sweep.run(noop, noops, backend=backend, chunksize=N_NOOP, progress=False)
        one_chunk = time.perf_counter() - t0
        rows.append(
            {
                "backend": backend,
                "startup_s": startup,
                "wall_s": wall,
                "episodes_per_s": len(params) / wall,
                "fn_ms": 1e3 * tables[backend]["elapsed_s"].mean(),
                "task_overhead_ms": 1e3 * (per_task - one_chunk) / N_NOOP,
            }
        )
    ref = tables["serial"].drop(columns="elapsed_s")
    for backend, table in tables.items():
        pd.testing.assert_frame_equal(table.drop(columns="elapsed_s"), ref, obj=backend)
    out = pd.DataFrame(rows).set_index("backend")
    out["vs_serial"] = out["episodes_per_s"] / out.loc["serial", "episodes_per_s"]
    with pd.option_context("display.float_format", "{:.3f}".format, "display.width", 120):
        print(out)
    print(f"load average after: {', '.join(f'{x:.1f}' for x in os.getloadavg())}")
    print("tables equal on every backend; smallest distance per encounter [m]:")
    print(ref.groupby("encounter")["min_distance_m"].describe()[["mean", "min", "max"]].round(1))


if __name__ == "__main__":
    main()
