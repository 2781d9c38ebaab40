"""Training throughput: stable-baselines3 PPO in one process vs RLlib PPO on an embedded Ray.

Both train PPO on the thesis's four encounters with the same batch (``BATCH`` environment steps per
update, minibatches of 256, 2 epochs, a 64x64 network), one torch thread for the learner.  Printed,
all from this one run:

- SB3: environment steps per second over ``ITERS`` updates (a batched ``ShipVecEnv`` of 16 envs);
- RLlib, for 1 and 2 env runner actors: the start-up (``ray.init(address="local")``, the env
  runner actors started with shiplab, torch and RLlib imported in them), the seconds per training
  iteration and the environment steps per second of the warm iterations, and the ratio to SB3.

On a 2-core machine the learner and the env runners share the cores; RLlib pays for its
generality (episodes as Python objects, connector pipelines), so its per-core throughput is
lower than SB3 over shiplab's batched env: it is for many machines, not for one.

The warm start (issue 18, :mod:`shiplab.training.pretrain`) is timed too: DAgger environment
steps per second with the ``colreg`` expert labelling every learner each step, on the
four-ship suite's training draw, against the plain batched environment with the same actions
(their ratio is the expert's cost per labelled step).

Usage: ``python benchmarks/bench_train.py [ITERS] [BATCH] [--no-rllib]`` (default 3 iterations
of 2048 steps).
"""

from __future__ import annotations

import os
import sys
import time

from shiplab.envs import as_scenarios
from shiplab.training import TRAIN_CONFIG, train
from shiplab.training import rllib as R

ARGS = [a for a in sys.argv[1:] if not a.startswith("--")]
ITERS = int(ARGS[0]) if len(ARGS) > 0 else 3
BATCH = int(ARGS[1]) if len(ARGS) > 1 else 2048
SCENARIOS = "family:Encounters"


def sb3_rate() -> float:
    """SB3 PPO environment steps per second (after one warm-up update)."""
    n_envs = 16
    params = {"n_steps": BATCH // n_envs, "batch_size": 256, "n_epochs": 2}
    train(SCENARIOS, steps=BATCH, n_envs=n_envs, hyperparams=params, progress=False)  # warm up
    t0 = time.perf_counter()
    train(SCENARIOS, steps=ITERS * BATCH, n_envs=n_envs, hyperparams=params, progress=False)
    # the result's own evaluation rollouts are included; they are a few hundred steps
    return ITERS * BATCH / (time.perf_counter() - t0)


def rllib_rates(env_runners: int) -> tuple[float, float, float]:
    """RLlib start-up [s], seconds per warm iteration, and warm steps per second."""
    import ray
    import torch

    torch.set_num_threads(1)
    scs = as_scenarios(SCENARIOS)
    cfg = TRAIN_CONFIG.with_(action="discrete")
    params = R._settings(
        "ppo",
        BATCH,
        {"train_batch_size_per_learner": BATCH, "minibatch_size": 256, "num_epochs": 2},
    )
    t0 = time.perf_counter()
    R._connect(None, max(os.cpu_count() or 1, env_runners + 1))
    R.register_env(R.ENV_NAME, R.make_env)
    conf = R._algo_config(
        "ppo", scs, cfg, params, env_runners=env_runners, n_envs=4 * env_runners, seed=0
    )
    algo = conf.build_algo()
    start = time.perf_counter() - t0
    try:
        algo.train()  # warm-up iteration
        t1 = time.perf_counter()
        for _ in range(ITERS):
            algo.train()
        per_iter = (time.perf_counter() - t1) / ITERS
    finally:
        algo.stop()
        ray.shutdown()
    return start, per_iter, BATCH / per_iter


def dagger_rates(steps: int = 1024, n_envs: int = 16) -> tuple[float, float]:
    """Environment steps per second: plain, and labelled by the colreg expert (DAgger)."""
    import numpy as np

    from shiplab.commands.train import training_scenarios
    from shiplab.envs.vector import ShipVecEnv
    from shiplab.training.pretrain import collect

    scs = training_scenarios(["four_ship"], ["oil_tanker", "kvlcc2"], 8)
    cfg = TRAIN_CONFIG.with_(action="discrete", range_lengths=50.0)
    env = ShipVecEnv(scs, n_envs=n_envs, config=cfg)
    env.seed(0)
    env.reset()
    still = np.full(n_envs, cfg.heading_changes_deg.index(0.0))
    t0 = time.perf_counter()
    for _ in range(steps // n_envs):
        env.step(still)
    plain = steps / (time.perf_counter() - t0)
    t0 = time.perf_counter()
    collect(None, scs, cfg, steps=steps, n_envs=n_envs)
    return plain, steps / (time.perf_counter() - t0)


def main() -> None:
    print(f"{os.cpu_count()} cores; load average {os.getloadavg()[0]:.1f}")
    plain, labelled = dagger_rates()
    print(
        f"four-ship env, 16 envs: plain {plain:8.0f} steps/s, colreg-labelled (DAgger) "
        f"{labelled:8.0f} steps/s ({plain / labelled:.1f}x the cost per step)"
    )
    if "--no-rllib" in sys.argv:
        return
    print(f"PPO, {BATCH} environment steps per update, {ITERS} timed updates")
    base = sb3_rate()
    print(f"sb3    in-process           {base:8.0f} steps/s   1.00x")
    for n in (1, 2):
        start, per_iter, rate = rllib_rates(n)
        print(
            f"rllib  {n} env runner(s)    {rate:8.0f} steps/s   {rate / base:.2f}x   "
            f"start-up {start:5.1f} s   {per_iter:5.2f} s/iteration"
        )
    print(f"load average at the end {os.getloadavg()[0]:.1f}")


if __name__ == "__main__":
    main()
