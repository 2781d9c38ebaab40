"""The PettingZoo ParallelEnv: the API conformance test, and ships leaving as they finish."""

from __future__ import annotations

import numpy as np
from pettingzoo.test import parallel_api_test

from shiplab.envs import REWARD_TERMS, make_parallel_env


def test_parallel_api_test_discrete_and_continuous():
    parallel_api_test(make_parallel_env("scenarios/head_on.yaml", max_steps=60), num_cycles=200)
    env = make_parallel_env("family:Crossing", action="continuous", dt_s=10.0, max_steps=40)
    parallel_api_test(env, num_cycles=100)


def test_two_learning_ships_collide_head_on_and_leave():
    env = make_parallel_env("scenarios/head_on.yaml", dt_s=10.0)
    obs, _ = env.reset(seed=0)
    assert env.agents == ["own", "target"]
    assert all(env.observation_space(a).contains(o) for a, o in obs.items())
    for _ in range(200):
        obs, _, terms, _, infos = env.step({a: 2 for a in env.agents})
        assert set(infos[next(iter(infos))]["reward_terms"]) == set(REWARD_TERMS)
        if not env.agents:
            break
    assert env.agents == []
    assert terms == {"own": True, "target": True}
    assert all(infos[a]["collided"] for a in ("own", "target"))


def test_two_ships_both_altering_to_starboard_pass_head_on():
    env = make_parallel_env("scenarios/head_on.yaml", dt_s=10.0)
    env.reset(seed=0)
    collided = set()
    for k in range(200):
        # Rule 14: both alter to starboard for 3 minutes, then steer for their goals
        acts = {}
        for a in env.agents:
            o = env.sim.observe()[env._index[a]]
            if k < 18:
                acts[a] = 4
            else:
                b = np.arctan2(o[8], o[9])
                acts[a] = int(np.clip(np.round(np.degrees(b) / 20.0), -2, 2)) + 2
        infos = env.step(acts)[4]
        collided |= {a for a in infos if infos[a]["collided"]}
        if not env.agents:
            break
    assert collided == set()
