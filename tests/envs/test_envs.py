"""The Gymnasium environment: conformance over every id, determinism, rewards, episodes, actions.

The observation vector's layout against hand geometry is in tests/observation/test_vector.py."""

from __future__ import annotations

import math
import subprocess
import sys
import warnings

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env
from stable_baselines3.common.env_checker import check_env as sb3_check_env

import shiplab
import shiplab.envs
from shiplab.core.layout import C, F
from shiplab.core.units import KNOT
from shiplab.envs import REWARD_TERMS, EnvConfig, RandomizeSpec, ShipEnv, observe

HEAD_ON = "scenarios/head_on.yaml"
EXACT = 0.0  # bit-identical: determinism and equalities of the same arithmetic
FLOAT32 = 1e-6  # observation entries are float32
GEOM = 1e-9  # [m] hand geometry in float64


def _kwargs(env_id: str) -> dict:
    return {"scenario": HEAD_ON} if env_id.endswith("Scenario-v0") else {}


def test_every_family_has_an_id_and_import_registers_them():
    ids = set(shiplab.envs.ENV_IDS)
    for name in ("HeadOn", "Crossing", "Overtaking", "CrossingLeft", "CrossingRight"):
        assert f"shiplab/{name}-v0" in ids
    assert ids <= set(gym.registry)


@pytest.mark.parametrize("action", ["discrete", "continuous"])
@pytest.mark.parametrize("env_id", shiplab.envs.ENV_IDS)
def test_gymnasium_and_sb3_checkers_pass(env_id, action):
    env = gym.make(env_id, action=action, **_kwargs(env_id))
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        check_env(env.unwrapped, skip_render_check=True)
        sb3_check_env(env.unwrapped, warn=True)
    assert [str(w.message) for w in caught] == []


@pytest.mark.parametrize("env_id", shiplab.envs.ENV_IDS)
def test_two_env_determinism_rollout(env_id):
    """Same seed, same actions: the same episodes exactly, resets included."""
    rand = {"randomize": {"position_m": 200.0, "heading_deg": 10.0, "speed_kn": 1.0}}
    envs = [gym.make(env_id, max_steps=40, **rand, **_kwargs(env_id)) for _ in range(2)]
    obs = [e.reset(seed=123)[0] for e in envs]
    np.testing.assert_array_equal(obs[0], obs[1])
    rng = np.random.default_rng(0)
    resets = 0
    for _ in range(150):
        a = int(rng.integers(envs[0].action_space.n))
        out = [e.step(a) for e in envs]
        np.testing.assert_array_equal(out[0][0], out[1][0])
        assert out[0][1:4] == out[1][1:4]
        assert dict(out[0][4]["reward_terms"]) == dict(out[1][4]["reward_terms"])
        if out[0][2] or out[0][3]:
            resets += 1
            o = [e.reset()[0] for e in envs]
            np.testing.assert_array_equal(o[0], o[1])
    assert resets >= 3
    other = gym.make(env_id, max_steps=40, **rand, **_kwargs(env_id)).reset(seed=124)[0]
    assert not np.array_equal(other, obs[0]), "another seed gives another start"


def _builder(name: str = "t") -> shiplab.ScenarioBuilder:
    return shiplab.ScenarioBuilder(name)


def test_reward_terms_are_named_and_sum_to_the_reward():
    env = ShipEnv(HEAD_ON)
    env.reset(seed=0)
    for a in (0, 2, 4, 2, 1):
        _, reward, _, _, info = env.step(a)
        terms = dict(info["reward_terms"])
        assert tuple(terms) == REWARD_TERMS
        assert math.isclose(sum(terms.values()), reward, rel_tol=1e-12, abs_tol=1e-15)


def test_progress_term_is_the_distance_gained_over_the_start_distance():
    sc = (
        _builder()
        .ship(
            "boat",
            preset="lifeboat",
            position=(0, 0),
            heading_deg=0,
            speed_kn=6,
            destination=(1000, 0),
        )
        .build()
    )
    env = ShipEnv(sc)
    env.reset(seed=0)
    x0 = env.state.x[0]
    _, _, _, _, info = env.step(2)  # hold the heading (north, straight at the goal)
    x1 = env.state.x[0]
    gained = (1000.0 - x0) - math.hypot(1000.0 - x1, env.state.y[0])
    expected = EnvConfig().weights.progress * gained / 1000.0
    assert math.isclose(info["reward_terms"]["progress"], expected, rel_tol=1e-12)
    assert x1 - x0 > 2.0  # it did sail about 3 m in the second


def test_near_miss_and_rudder_terms_match_hand_numbers():
    # two stopped lifeboats 500 m apart: near-miss = w * (1 - 500 / 1000) * dt / 60 s
    sc = (
        _builder()
        .ship("a", preset="lifeboat", position=(0, 0), destination=(5000, 0), rudder_deg=10)
        .ship("b", preset="lifeboat", position=(0, 500))
        .build()
    )
    env = ShipEnv(sc, action="continuous")
    env.reset(seed=0)
    rudder_max = env.state.params.table[C.RUDDER_MAX, 0]
    _, _, _, _, info = env.step(np.array([math.radians(10) / rudder_max, 0.0], dtype=np.float32))
    w = EnvConfig().weights
    d = math.hypot(env.state.x[1] - env.state.x[0], env.state.y[1] - env.state.y[0])
    assert abs(d - 500.0) < 1e-3  # stopped ships stay put
    assert math.isclose(info["reward_terms"]["near_miss"], w.near_miss * (1 - d / 1000) / 60)
    delta = env.state.delta[0]
    assert math.isclose(delta, math.radians(10), rel_tol=FLOAT32)  # the action is float32
    expected = w.rudder * (delta / rudder_max) / 60
    assert math.isclose(info["reward_terms"]["rudder"], expected, rel_tol=1e-12)


def test_colreg_term_penalises_a_port_turn_head_on_but_not_a_starboard_turn():
    cfg = {"dt_s": 10.0}
    got = {}
    for name, action in (("port", 0), ("starboard", 4)):
        env = ShipEnv(HEAD_ON, colreg_range_m=8000.0, **cfg)
        env.reset(seed=0)
        total = 0.0
        for _ in range(6):
            _, _, _, _, info = env.step(action)
            total += info["reward_terms"]["colreg"]
        got[name] = total
    assert got["port"] < 0.0
    assert got["starboard"] == 0.0


def test_episodes_end_on_collision_arrival_and_step_limit():
    env = ShipEnv(HEAD_ON, dt_s=10.0)
    env.reset(seed=0)
    for _ in range(200):
        _, _, terminated, truncated, info = env.step(2)
        if terminated or truncated:
            break
    assert terminated and info["collided"] and not info["arrived"]
    assert info["reward_terms"]["collision"] == EnvConfig().weights.collision

    sc = (
        _builder()
        .ship("boat", preset="lifeboat", position=(0, 0), speed_kn=6, destination=(100, 0))
        .build()
    )
    env = ShipEnv(sc)
    env.reset(seed=0)
    n = 0
    for _ in range(200):
        _, _, terminated, truncated, info = env.step(2)
        n += 1
        if terminated or truncated:
            break
    assert terminated and info["arrived"] and not truncated
    assert info["reward_terms"]["arrival"] == EnvConfig().weights.arrival
    # arrival radius one length (16 m): about (100 - 16) m at 6 kn
    assert abs(n - (100 - 16) / (6 * KNOT)) < 6

    env = ShipEnv(HEAD_ON, max_steps=5)
    env.reset(seed=0)
    flags = [env.step(2)[2:4] for _ in range(5)]
    assert flags == [(False, False)] * 4 + [(False, True)]


def test_discrete_actions_are_heading_and_speed_changes():
    env = ShipEnv(HEAD_ON, speed_changes_kn=(-2.0, 0.0, 2.0))
    assert env.action_space.n == 15
    env.reset(seed=0)
    psi0, u0 = env.state.psi[0], env.state.u[0]
    env.step(4 * 3 + 2)  # +30 deg, +2 kn
    order = env.state.data[F.HEADING_ORDER, 0]
    assert math.isclose(order, (psi0 + math.radians(30)) % (2 * math.pi), abs_tol=GEOM)
    assert math.isclose(env.state.data[F.SPEED_ORDER, 0], u0 + 2 * KNOT, abs_tol=GEOM)
    assert not env.state.autopilot[0]


def test_continuous_actions_are_rudder_and_engine():
    env = ShipEnv(HEAD_ON, action="continuous")
    env.reset(seed=0)
    env.step(np.array([0.5, -0.25], dtype=np.float32))
    tb = env.state.params.table
    assert math.isclose(env.state.data[F.RUDDER_ORDER, 0], 0.5 * tb[C.RUDDER_MAX, 0])
    assert math.isclose(env.state.data[F.N_ORDER, 0], 0.25 * tb[C.N_MIN, 0])


def test_observations_stay_in_bounds_and_match_observe():
    env = ShipEnv("family:Encounters", dt_s=10.0, randomize=RandomizeSpec(position_m=500.0))
    obs, _ = env.reset(seed=3)
    rng = np.random.default_rng(1)
    for _ in range(300):
        assert env.observation_space.contains(obs)
        i = int(env.sim.rows.col[0])
        np.testing.assert_array_equal(obs, observe(env.state, i, env.config))
        obs, _, te, tr, _ = env.step(int(rng.integers(env.action_space.n)))
        if te or tr:
            obs, _ = env.reset()


def test_the_learning_ship_is_chosen_by_id_or_train_flag():
    env = ShipEnv(HEAD_ON, ship="target")
    env.reset(seed=0)
    assert int(env.sim.rows.col[0]) == 1
    with pytest.raises(ValueError, match="no ships"):
        ShipEnv(HEAD_ON, ship="nobody")


def test_import_envs_stays_light():
    code = (
        "import sys, shiplab.envs; "
        "print(sorted(m for m in ('torch', 'stable_baselines3', 'pettingzoo') if m in sys.modules))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"
    assert "sb3" in shiplab.agents.names()


def test_land_of_the_scenario_comes_with_the_env():
    env = ShipEnv("scenarios/archipelago.yaml", dt_s=10.0)
    env.reset(seed=0)
    world = env.state.params.world
    assert world is not None and world.active  # land is checked in every shiplab.step
    assert len(world.sensors) == env.state.n_ships
