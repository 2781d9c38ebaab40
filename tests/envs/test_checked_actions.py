"""Every environment checks its actions against its action space before the compiled decoder
indexes with them (issue 29: action 100 of a Discrete(5) env once read past the array)."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from shiplab.envs import ShipEnv, ShipVecEnv, make_parallel_env

SCENARIO = "scenarios/head_on.yaml"
_ENVS: dict[str, Any] = {}


def _single(action: str) -> ShipEnv:
    key = f"single-{action}"
    if key not in _ENVS:
        _ENVS[key] = ShipEnv(SCENARIO, action=action)
    env = _ENVS[key]
    env.reset(seed=0)
    return env


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(a=st.integers(-(2**40), 2**40))
def test_a_discrete_env_takes_its_actions_and_refuses_the_rest(a: int) -> None:
    env = _single("discrete")
    assert env.action_space.n == 5
    if env.action_space.contains(a):
        env.step(a)
    else:
        with pytest.raises(ValueError, match=rf"action {a} \(learner 0\) .*Discrete\(5\)"):
            env.step(a)


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(a=st.floats(allow_nan=True, allow_infinity=True, width=64))
def test_a_discrete_env_takes_a_float_only_when_it_is_a_whole_action(a: float) -> None:
    env = _single("discrete")
    if np.isfinite(a) and a == np.floor(a) and 0 <= a < 5:
        env.step(a)
    else:
        with pytest.raises(ValueError, match=r"Discrete\(5\)"):
            env.step(a)


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(a=st.lists(st.floats(allow_nan=True, allow_infinity=True, width=32), min_size=2, max_size=2))
def test_a_continuous_env_refuses_what_is_not_a_number(a: list[float]) -> None:
    env = _single("continuous")
    if np.all(np.isfinite(a)):
        env.step(np.array(a, dtype=np.float32))  # beyond [-1, 1]: clipped, as the Box says
    else:
        with pytest.raises(ValueError, match=r"\(learner 0\) is not in the action space Box"):
            env.step(np.array(a, dtype=np.float32))


@pytest.mark.parametrize("bad", [7, 100, -1, 2.5, "2", None, [1, 2]])
def test_the_single_env_names_the_action_and_the_space(bad: Any) -> None:
    env = _single("discrete")
    with pytest.raises(ValueError, match=r"Discrete\(5\)"):
        env.step(bad)
    obs, *_ = env.step(2)  # the env still works
    assert env.observation_space.contains(obs)


def test_the_vector_env_checks_each_slot_and_the_count() -> None:
    venv = ShipVecEnv(SCENARIO, n_envs=3)
    venv.seed(0)
    venv.reset()
    venv.step(np.array([0, 2, 4]))
    with pytest.raises(ValueError, match=r"action 5 \(learner 1\) is not in the action space"):
        venv.step(np.array([0, 5, 4]))
    with pytest.raises(ValueError, match=r"expected 3 action\(s\)"):
        venv.step(np.array([0, 1]))
    venv.close()


def test_the_parallel_env_checks_every_agent() -> None:
    env = make_parallel_env(SCENARIO)
    env.reset(seed=0)
    agents = list(env.agents)
    with pytest.raises(ValueError, match=r"action 7 .*Discrete\(5\)"):
        env.step(dict.fromkeys(agents, 7))
    env.step(dict.fromkeys(agents, 2))


def test_is_success_is_set_at_the_end_of_every_episode() -> None:
    """Issue 29: SB3's success logging reads info['is_success'] at an episode's end."""
    import shiplab

    sc = (
        shiplab.ScenarioBuilder("ahead")
        .ship(
            "own",
            preset="lifeboat",
            position=(0, 0),
            heading_deg=0,
            speed_kn=6,
            destination=(300, 0),
            train=True,
        )
        .build()
    )
    env = ShipEnv(sc)
    env.reset(seed=0)
    for _ in range(2000):
        _, _, terminated, truncated, info = env.step(2)  # hold the heading, straight at it
        if terminated or truncated:
            break
        assert "is_success" not in info  # only at the end
    assert terminated and info["arrived"] and info["is_success"] is True
    venv = ShipVecEnv(sc, n_envs=2)
    venv.seed(0)
    venv.reset()
    for _ in range(2000):
        _, _, dones, infos = venv.step(np.full(2, 2))
        if dones.any():
            break
    assert all(infos[i]["is_success"] for i in np.flatnonzero(dones))
