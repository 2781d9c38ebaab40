"""The learning environments in current, wind and waves (issue 14): the env's trajectory is the
one run loop's (``shiplab.simulate``) step for step, bit for bit; the opt-in sea observation;
the seeded per-episode current and wind."""

from __future__ import annotations

import math

import numpy as np
import pytest

import shiplab
from shiplab.core.layout import F
from shiplab.core.units import KNOT
from shiplab.envs import (
    EnvConfig,
    ShipEnv,
    ShipVecEnv,
    make_parallel_env,
    observation_names,
    observe,
)
from shiplab.physics.sea import E

STEPS = 40


def tide(**environment: object) -> shiplab.Scenario:
    """Two ships crossing, both with destinations (the second also on its autopilot)."""
    return (
        shiplab.ScenarioBuilder("tide")
        .ship("own", preset="lifeboat", position=(0, 0), speed_kn=6, destination=(3000, 0))
        .ship(
            "other",
            preset="lifeboat",
            position=(400, 600),
            heading_deg=270,
            speed_kn=5,
            destination=(400, -3000),
            autopilot=True,
        )
        .environment(**environment)
        .build()
    )


CURRENT = {"current": {"speed_kn": 2.0, "direction_deg": 90.0}}


def record_orders(env: object) -> list[np.ndarray]:
    """The packed orders of each step of ``env``'s batch (wraps its ``controls``)."""
    sim = env.sim  # type: ignore[attr-defined]
    seen: list[np.ndarray] = []
    inner = sim.controls

    def controls(*args: object, **kw: object) -> np.ndarray:
        seen.append(inner(*args, **kw))
        return seen[-1]

    sim.controls = controls
    return seen


def assert_equals_simulate(sc: shiplab.Scenario, states: list[np.ndarray], orders: list) -> None:
    """``states[k]`` (the env's data after ``k`` steps) equals ``simulate`` under ``orders``."""
    traj = shiplab.simulate(sc, steps=len(orders), policy=lambda s: orders[s.step_index])
    assert len(traj) == len(states)
    for k, data in enumerate(states):
        np.testing.assert_array_equal(data, traj[k].data, err_msg=f"step {k}")


def test_gymnasium_env_in_a_2_kn_current_equals_simulate():
    sc = tide(**CURRENT)
    env = ShipEnv(sc, action="continuous")
    orders = record_orders(env)
    env.reset(seed=0)
    states = [np.array(env.state.data)]
    rng = np.random.default_rng(1)
    for _ in range(STEPS):
        env.step(rng.uniform(-1, 1, 2).astype(np.float32))
        states.append(np.array(env.state.data))
    assert_equals_simulate(sc, states, orders)
    # the current carries the ships: the same orders in still water end elsewhere
    still = shiplab.simulate(tide(), steps=STEPS, policy=lambda s: orders[s.step_index])
    east = states[-1][F.Y] - still.final.data[F.Y]
    # 2 kn east for STEPS seconds, to 1 % (the ships steer alike through the water)
    np.testing.assert_allclose(east, 2.0 * KNOT * STEPS, rtol=0.01)


def test_vector_env_with_wind_waves_and_depth_equals_simulate():
    sc = tide(
        **CURRENT,
        wind={"speed_kn": 25.0, "direction_deg": 200.0},
        waves={"height_m": 2.0, "period_s": 6.0, "direction_deg": 250.0},
        depth_m=30.0,
    )
    calm = tide()
    venv = ShipVecEnv([sc], n_envs=2, action="discrete", max_steps=500)
    orders = record_orders(venv)
    venv.seed(3)
    venv.reset()
    states = [np.array(venv.sim.state.data)]
    rng = np.random.default_rng(2)
    for _ in range(STEPS):
        venv.step(rng.integers(0, venv.action_space.n, 2))
        states.append(np.array(venv.sim.state.data))
    for slot in range(2):  # each slot is the scenario on its own
        assert_slot_equals_simulate(sc, states, orders, slot)
    # calm candidates beside it still run calm water, each slot its own scenario
    mixed = ShipVecEnv([sc, calm], n_envs=4, action="discrete", max_steps=500)
    orders = record_orders(mixed)
    mixed.seed(0)
    mixed.reset()
    states = [np.array(mixed.sim.state.data)]
    for _ in range(10):
        mixed.step(rng.integers(0, mixed.action_space.n, 4))
        states.append(np.array(mixed.sim.state.data))
    drawn = mixed.sim.slots.candidate.tolist()
    assert set(drawn) == {0, 1}
    for slot, c in enumerate(drawn):
        assert_slot_equals_simulate([sc, calm][c], states, orders, slot)


def assert_slot_equals_simulate(
    sc: shiplab.Scenario, states: list[np.ndarray], orders: list, slot: int
) -> None:
    """Slot ``slot``'s columns of a batch's ``states`` equal ``simulate(sc)`` under its orders."""
    m = len(sc.ships)
    cols = slice(slot * m, (slot + 1) * m)
    assert_equals_simulate(sc, [d[:, cols] for d in states], [o[:, cols] for o in orders])


@pytest.mark.parametrize("action", ["discrete", "continuous"])
def test_pettingzoo_env_in_a_current_equals_simulate(action):
    sc = tide(**CURRENT)
    env = make_parallel_env(sc, action=action)
    orders = record_orders(env)
    env.reset(seed=4)
    states = [np.array(env.sim.state.data)]
    rng = np.random.default_rng(3)
    for _ in range(STEPS):
        if action == "discrete":
            acts = {a: int(rng.integers(5)) for a in env.agents}
        else:
            acts = {a: rng.uniform(-1, 1, 2) for a in env.agents}
        env.step(acts)
        states.append(np.array(env.sim.state.data))
    assert_equals_simulate(sc, states, orders)


def test_sea_observation_is_opt_in_and_matches_a_hand_calculation():
    # heading east at 6 kn through the water, a 2 kn current setting north, 20 kn of wind from N
    sc = (
        shiplab.ScenarioBuilder("beam")
        .ship(
            "own",
            preset="lifeboat",
            position=(0, 0),
            heading_deg=90,
            speed_kn=6,
            destination=(0, 3000),
        )
        .environment(
            current={"speed_kn": 2.0, "direction_deg": 0.0},
            wind={"speed_kn": 20.0, "direction_deg": 0.0},
        )
        .build()
    )
    plain, _ = ShipEnv(sc).reset(seed=0)
    env = ShipEnv(sc, observe_environment=True)
    obs, _ = env.reset(seed=0)
    assert plain.shape == (40,) and obs.shape == (45,)  # off by default: the layout of before
    assert observation_names(EnvConfig())[-1] == "target2_tcpa"
    assert observation_names(env.config)[-5:] == [
        "current_ahead", "current_starboard", "wind_speed", "wind_from_sin", "wind_from_cos",
    ]  # fmt: skip
    np.testing.assert_array_equal(obs[:-5], plain)
    c, u, w = 2.0 * KNOT, 6.0 * KNOT, 20.0 * KNOT
    # the current sets to port (north of an eastbound ship); none along the ship
    # apparent wind: the air (-w north) minus the ship over ground (c north, u east), in the
    # body frame: ahead = -u, to starboard = w + c; it comes from the port bow
    ahead, stb = -u, w + c
    speed = math.hypot(ahead, stb)
    want = [0.0, -c / 2.5, speed / 25.0, -stb / speed, -ahead / speed]
    np.testing.assert_allclose(obs[-5:], want, atol=1e-6)
    np.testing.assert_allclose(obs[-5:], [0.0, -0.41156, 0.46925, -0.96476, 0.26312], atol=1e-5)
    np.testing.assert_array_equal(observe(env.state, 0, env.config), obs)  # the same outside
    assert env.observation_space.contains(obs)
    calm, _ = ShipEnv(tide(), observe_environment=True).reset(seed=0)
    np.testing.assert_array_equal(calm[-5:], 0.0)  # calm water: all zero


RANDOM = {"current_kn": (0.0, 2.0), "current_dir_deg": (0.0, 360.0), "wind_kn": (0.0, 30.0)}


def drawn_sea(env: ShipVecEnv) -> np.ndarray:
    """``(n_envs, 4)`` each slot's current north, east and wind north, east [m/s]."""
    et = env.sim.params.env
    cols = np.arange(env.num_envs) * env.sim.templates.m
    return et[[E.CUR_N, E.CUR_E, E.WIND_N, E.WIND_E]][:, cols].T


def test_randomized_environment_is_seeded_in_range_and_is_that_scenarios_physics():
    sc = tide()  # a calm scenario: the draws bring the current and the wind
    env = ShipEnv(sc, action="continuous", randomize_environment=RANDOM)
    orders = record_orders(env)
    env.reset(seed=11)
    states = [np.array(env.state.data)]
    for _ in range(STEPS):
        env.step(np.array([0.3, 0.8], dtype=np.float32))
        states.append(np.array(env.state.data))
    # the draws, in order, from the env's generator (gymnasium's np_random == default_rng)
    rng = np.random.default_rng(11)
    cur, cur_dir, wind = (rng.uniform(*RANDOM[k]) for k in ("current_kn", "current_dir_deg",
                                                            "wind_kn"))  # fmt: skip
    wind_dir = rng.uniform(0.0, 360.0)
    same = tide(current={"speed_kn": cur, "direction_deg": cur_dir},
                wind={"speed_kn": wind, "direction_deg": wind_dir})  # fmt: skip
    assert_equals_simulate(same, states, orders)

    venv = ShipVecEnv(sc, n_envs=4, randomize_environment=RANDOM, max_steps=3)
    again = ShipVecEnv(sc, n_envs=4, randomize_environment=RANDOM, max_steps=3)
    venv.seed(5)
    again.seed(5)
    venv.reset()
    again.reset()
    first = drawn_sea(venv)
    np.testing.assert_array_equal(first, drawn_sea(again))  # a seed reproduces the episodes
    assert len({tuple(r) for r in first}) == 4  # each slot its own sea
    seas = [first]
    for _ in range(3 * 5):  # episodes of 3 steps: each reset draws anew
        venv.step(np.full(4, 2))
        seas.append(drawn_sea(venv))
    seas_a = np.concatenate(seas)
    current_kn = np.hypot(seas_a[:, 0], seas_a[:, 1]) / KNOT
    wind_kn = np.hypot(seas_a[:, 2], seas_a[:, 3]) / KNOT
    assert np.all((current_kn >= 0.0) & (current_kn <= 2.0 + 1e-9))
    assert np.all((wind_kn >= 0.0) & (wind_kn <= 30.0 + 1e-9))
    assert len(np.unique(current_kn.round(9))) == 4 * 6  # 6 episodes in each of 4 slots
    venv.seed(6)
    venv.reset()
    assert not np.any(drawn_sea(venv) == first)
    with pytest.raises(ValueError, match="current_kn"):
        EnvConfig(randomize_environment={"current_kn": (2.0, 1.0)})
    cfg = EnvConfig(randomize_environment=RANDOM)
    assert EnvConfig.from_dict(cfg.to_dict()) == cfg
    assert not EnvConfig().randomize_environment.active
