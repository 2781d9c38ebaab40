"""The batched vector environment: one SimState for N scenarios, equal to N single envs step for
step (resets included), and a working stable-baselines3 VecEnv."""

from __future__ import annotations

import numpy as np
import pytest
from stable_baselines3.common.vec_env import VecEnv, VecMonitor

import shiplab
from shiplab.envs import ShipEnv, ShipVecEnv

SETTINGS = {
    "randomize": {"position_m": 200.0, "heading_deg": 10.0, "speed_kn": 1.0},
    "max_steps": 30,
    "dt_s": 10.0,
}


@pytest.mark.parametrize("action", ["discrete", "continuous"])
def test_batch_equals_n_single_envs_step_for_step(action):
    n = 5
    venv = ShipVecEnv("family:Encounters", n_envs=n, action=action, **SETTINGS)
    venv.seed(7)
    obs = venv.reset()
    singles = [ShipEnv("family:Encounters", action=action, **SETTINGS) for _ in range(n)]
    first = np.stack([e.reset(seed=7 + i)[0] for i, e in enumerate(singles)])
    np.testing.assert_array_equal(obs, first)
    rng = np.random.default_rng(0)
    ends = 0
    for _ in range(200):
        if action == "discrete":
            acts = rng.integers(0, venv.action_space.n, n)
        else:
            acts = rng.uniform(-1, 1, (n, 2)).astype(np.float32)
        obs, rewards, dones, infos = venv.step(acts)
        for i, env in enumerate(singles):
            o, r, te, tr, info = env.step(acts[i])
            assert bool(dones[i]) == (te or tr)
            assert rewards[i] == np.float32(r)
            assert dict(infos[i]["reward_terms"]) == dict(info["reward_terms"])
            if te or tr:
                ends += 1
                np.testing.assert_array_equal(infos[i]["terminal_observation"], o)
                assert infos[i]["TimeLimit.truncated"] == (tr and not te)
                o, _ = env.reset()
            np.testing.assert_array_equal(obs[i], o)
    assert ends >= 2 * n, "episodes ended and reset inside the batch"


def test_one_batched_state_with_isolated_slots_and_padding():
    one_ship = (
        shiplab.ScenarioBuilder("alone")
        .ship("own", preset="oil_tanker", position=(0, 0), speed_kn=12, destination=(7000, 0))
        .build()
    )
    two = shiplab.load_scenario("scenarios/head_on.yaml")
    venv = ShipVecEnv([one_ship, two], n_envs=16, max_steps=20)
    venv.seed(0)
    obs = venv.reset()
    st = venv.sim.state
    assert st.n_ships == 16 * 2  # one state: every slot has the larger scenario's two columns
    assert sorted(set(st.scenario.tolist())) == list(range(16))
    alone = [i for i, c in enumerate(venv.sim.slots.candidate) if c == 0]
    assert alone and len(alone) < 16
    for i in alone:  # the parked padding ship is never a target
        assert obs[i, 10] == 0.0
    # every slot's ships sit on the same spots: ships of different slots must not collide
    for _ in range(3):
        venv.step(np.full(16, 2))
    assert not np.any(venv.sim.state.status == shiplab.ShipStatus.COLLIDED)


def test_sb3_vecenv_api_and_a_short_ppo_run():
    from stable_baselines3 import PPO

    venv = ShipVecEnv("family:Crossing", n_envs=4, dt_s=10.0, max_steps=20)
    assert isinstance(venv, VecEnv)
    assert venv.num_envs == 4
    venv.seed(1)
    obs = venv.reset()
    assert obs.shape == (4, *venv.observation_space.shape)
    assert venv.get_attr("config")[0] is venv.config
    assert venv.env_is_wrapped(object) == [False] * 4
    model = PPO(
        "MlpPolicy", VecMonitor(venv), n_steps=16, batch_size=32, n_epochs=1, seed=0, device="cpu"
    )
    model.learn(total_timesteps=128)
    assert model.num_timesteps >= 128
    actions, _ = model.predict(obs, deterministic=True)
    assert actions.shape == (4,)
