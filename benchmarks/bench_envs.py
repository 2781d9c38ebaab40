"""Benchmark of the learning environments: environment steps per second, observations and
rewards included, for 1, 8, 64 and 512 environments.

Rows, all in the same run on the thesis's four encounters (two tankers each; a scenario drawn at
random at every reset, random discrete actions, auto-reset of finished episodes):

* ``ShipEnv``: the single Gymnasium environment stepped in a plain loop (one env only);
* ``ShipVecEnv``: N scenario slots in ONE batched ``SimState``, one compiled call per stage;
* ``SyncVectorEnv``: gymnasium's ``SyncVectorEnv`` of N ``ShipEnv`` (the usual way to batch).

Issue 5's targets: the single environment at >= 10 000 env-steps/s, 512 environments at
>= 100 000 env-steps/s.

Usage::

    python benchmarks/bench_envs.py            # about 15 s
    python benchmarks/bench_envs.py --quick    # a few seconds
"""

from __future__ import annotations

import argparse
import time
from collections.abc import Callable

import gymnasium as gym
import numpy as np

import shiplab.envs
from shiplab.envs import ShipEnv, ShipVecEnv

SCENARIOS = "family:Encounters"
TARGET_SINGLE = 10_000.0
TARGET_512 = 100_000.0


def _rate(step: Callable[[int], None], n_envs: int, seconds: float) -> float:
    """Env-steps per second of ``step(k)`` (one call steps all ``n_envs``), best of 3 rounds."""
    step(0)  # warm (compiled kernels, first reset)
    best = 0.0
    for _ in range(3):
        k = 0
        t0 = time.perf_counter()
        while (elapsed := time.perf_counter() - t0) < seconds / 3:
            for _ in range(20):
                step(k)
                k += 1
        best = max(best, k * n_envs / elapsed)
    return best


def bench_single(seconds: float) -> float:
    env = ShipEnv(SCENARIOS)
    env.reset(seed=0)
    acts = np.random.default_rng(0).integers(0, env.action_space.n, 4096)

    def step(k: int) -> None:
        _, _, terminated, truncated, _ = env.step(int(acts[k % 4096]))
        if terminated or truncated:
            env.reset()

    return _rate(step, 1, seconds)


def bench_vec(n: int, seconds: float) -> float:
    venv = ShipVecEnv(SCENARIOS, n_envs=n)
    venv.seed(0)
    venv.reset()
    acts = np.random.default_rng(0).integers(0, venv.action_space.n, (64, n))

    def step(k: int) -> None:
        venv.step(acts[k % 64])

    return _rate(step, n, seconds)


def bench_sync(n: int, seconds: float) -> float:
    venv = gym.vector.SyncVectorEnv([lambda: ShipEnv(SCENARIOS) for _ in range(n)])
    venv.reset(seed=0)
    acts = np.random.default_rng(0).integers(0, venv.single_action_space.n, (64, n))

    def step(k: int) -> None:
        venv.step(acts[k % 64])

    return _rate(step, n, seconds)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="short run")
    args = ap.parse_args(argv)
    seconds = 0.6 if args.quick else 1.5
    assert shiplab.envs.ENV_IDS
    single = bench_single(seconds)
    print(f"ShipEnv (single env): {single:12,.0f} env-steps/s  (target >= {TARGET_SINGLE:,.0f})")
    print(f"{'envs':>6} {'ShipVecEnv':>14} {'SyncVectorEnv':>14} {'ratio':>7}  [env-steps/s]")
    rows = {}
    for n in (1, 8, 64, 512):
        vec = bench_vec(n, seconds)
        sync = bench_sync(n, seconds)
        rows[n] = vec
        print(f"{n:>6} {vec:>14,.0f} {sync:>14,.0f} {vec / sync:>6.1f}x")
    ok = single >= TARGET_SINGLE and rows[512] >= TARGET_512
    print(
        f"targets: single {'met' if single >= TARGET_SINGLE else 'MISSED'}, "
        f"512 envs {'met' if rows[512] >= TARGET_512 else 'MISSED'} (>= {TARGET_512:,.0f})"
    )
    return 0 if ok else 1


if __name__ == "__main__":
    raise SystemExit(main())
