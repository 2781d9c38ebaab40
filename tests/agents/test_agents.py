"""The agent protocol, the registry and the agent loop of runs (issue 5a)."""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import shiplab
from shiplab import agents
from shiplab.agents import (
    Action,
    Agent,
    AgentObservation,
    ColregAgent,
    RandomAgent,
    VelocityObstacleAgent,
    make_agent,
)
from shiplab.agents.loop import AgentLoop
from shiplab.core.layout import C, F, K
from shiplab.training.evaluation import standard_scenarios
from tests.helpers import add_lifeboat

HEADING_TOL_DEG = 0.5  # a held heading after the controller has settled


def _boat(agent: str | None = None, **extra: Any) -> shiplab.Scenario:
    """One lifeboat heading 030 for a destination to the south-east, with ``agent``."""
    b = add_lifeboat(
        shiplab.ScenarioBuilder("solo"),
        "boat",
        position=(0, 0),
        heading_deg=30,
        speed_kn=8,
        destination=(400, -300),
        autopilot=True,
        agent=agent,
        **extra,
    )
    return b.simulation(max_steps=400).build()


def test_registry_names_and_make() -> None:
    assert set(agents.names()) >= {
        "keep_course",
        "random",
        "autopilot",
        "colreg",
        "velocity_obstacle",
    }
    a = agents.make("colreg", safe_distance_m=300.0)
    assert isinstance(a, ColregAgent) and a.safe_distance_m == 300.0
    with pytest.raises(KeyError, match="unknown agent"):
        agents.make("nope")
    with pytest.raises(ValueError, match="already registered"):
        agents.register("colreg", ColregAgent)


def test_every_builtin_is_an_agent_with_a_name_and_load(tmp_path: Path) -> None:
    for name in ("keep_course", "random", "autopilot", "colreg", "velocity_obstacle"):
        a = agents.make(name)
        assert isinstance(a, Agent)
        assert agents.agent_name(a) == name == str(a)
        assert callable(a.load)
        assert a.observes == "state"


class _SB3Shaped:
    """Shaped like a stable-baselines3 model: predict only, numeric actions, no name."""

    def predict(
        self,
        observation: Any,
        state: Any = None,
        episode_start: Any = None,
        deterministic: bool = False,
    ) -> tuple[Any, Any]:
        return np.array([0.5, 1.0]), state


def test_protocol_accepts_an_sb3_shaped_model() -> None:
    m = _SB3Shaped()
    assert isinstance(m, Agent)
    assert agents.agent_name(m) == "_SB3Shaped"
    assert not isinstance(object(), Agent)


def test_weights_load_through_the_agent(tmp_path: Path) -> None:
    w = tmp_path / "colreg.json"
    ColregAgent(safe_distance_m=777.0, margin=2.0).save(w)
    a = make_agent("colreg", w)
    assert a.safe_distance_m == 777.0 and a.margin == 2.0
    seed = tmp_path / "seed.txt"
    seed.write_text("42\n")
    assert make_agent("random", seed).seed == 42


def test_scenario_agent_field_drives_the_ship_and_yaml_imports_nothing(tmp_path: Path) -> None:
    path = tmp_path / "s.yaml"
    path.write_text(
        "scenarios:\n  s:\n    ships:\n"
        "      - {id: a, preset: lifeboat, position: [0, 0], agent: os.system}\n"
    )
    with pytest.raises(shiplab.ScenarioError, match=r"unknown agent 'os\.system'"):
        shiplab.load_scenario(path)
    # keep_course switches the autopilot off and holds the start heading
    traj = shiplab.simulate(_boat("keep_course"), steps=200)
    assert not traj.final.autopilot[0]
    assert math.degrees(traj.final.psi[0]) == pytest.approx(30.0, abs=HEADING_TOL_DEG)
    # without an agent the autopilot steers for the destination and arrives
    assert shiplab.simulate(_boat(None)).final.status[0] == shiplab.ShipStatus.ARRIVED


class Circler:
    """A user agent: rudder hard to starboard.  Its memory (a step counter) is in ``state``."""

    name = "circler"
    observes = "state"

    def predict(
        self,
        observation: Any,
        state: Any = None,
        episode_start: Any = None,
        deterministic: bool = False,
    ) -> tuple[Any, Any]:
        count = 0 if state is None else state + 1
        return {"rudder": math.radians(35.0)}, count


def test_allowed_user_agent_and_shared_instance() -> None:
    sc = (
        shiplab.ScenarioBuilder("pair")
        .ship("a", preset="lifeboat", position=(0, 0), speed_kn=8, agent="circler")
        .ship("b", preset="lifeboat", position=(0, 500), speed_kn=8, agent="circler")
        .build(allowed_agents=["circler"])
    )
    created: list[Circler] = []

    def factory() -> Circler:
        created.append(Circler())
        return created[-1]

    loop = AgentLoop([sc], agents={"circler": factory})
    assert len(loop.agents) == 1 and loop.ships_of(0).tolist() == [0, 1]  # one shared agent
    traj = shiplab.simulate(sc, steps=60, agents=loop)
    assert len(created) == 1
    assert np.all(traj.final.r > 0.0)  # both turn to starboard
    assert loop._memory == {0: 59, 1: 59}  # one memory per ship, kept by the loop
    with pytest.raises(KeyError, match="unknown agent 'circler'"):
        AgentLoop([sc])  # allowed in the file, but no factory given: nothing is imported


def test_random_agent_is_seeded_and_reproducible() -> None:
    sc = _boat()
    runs = [
        shiplab.simulate(
            sc, steps=120, agents=AgentLoop([sc], overrides={"boat": RandomAgent(seed=s)})
        )
        for s in (1, 1, 2)
    ]
    assert np.array_equal(runs[0].stack, runs[1].stack, equal_nan=True)
    assert not np.array_equal(runs[0].stack, runs[2].stack, equal_nan=True)
    assert np.ptp(runs[0].stack[:, F.DELTA, 0]) > math.radians(5.0)  # it does move the rudder


def test_policy_overrides_agent_orders() -> None:
    sc = _boat("keep_course")
    traj = shiplab.simulate(
        sc, steps=120, policy=lambda s: shiplab.Controls(rudder=math.radians(20.0))
    )
    assert traj.final.r[0] > 0.0


def test_actions_pack_into_controls() -> None:
    s = shiplab.make_state(_boat())
    from shiplab.agents.loop import pack_action

    out = pack_action(Action(engine=-0.5, heading=1.0, autopilot=False), s, 0)
    tb = s.params.table
    assert out.shape == (K.COUNT,) and tb[C.N_MIN, 0] < 0.0
    assert out[K.N] == pytest.approx(0.5 * tb[C.N_MIN, 0])  # half astern revolutions
    assert out[K.HEADING] == 1.0 and out[K.AUTOPILOT] == 0.0
    assert np.isnan(out[K.RUDDER])
    with pytest.raises(TypeError, match="unknown action keys"):
        agents.as_action({"rudder_deg": 3})


def test_velocity_obstacle_agent_avoids_the_thesis_head_on() -> None:
    sc = standard_scenarios()[0]
    traj = shiplab.simulate(
        sc, steps=2000, agents=AgentLoop([sc], overrides={"own": VelocityObstacleAgent()})
    )
    d = np.hypot(*(traj.stack[:, 0:2, 0] - traj.stack[:, 0:2, 1]).T)
    sailing = traj.stack[:, F.STATUS, 0] == shiplab.ShipStatus.SAILING
    assert d[sailing].min() > 2 * 235.0  # two tanker lengths
    psi = np.degrees(np.unwrap(traj.stack[:, F.PSI, 0]))
    assert psi[np.argmax(np.abs(psi) > 5.0)] > 0.0  # starboard first


def test_non_state_agent_uses_the_env_observation_and_decoder() -> None:
    """An agent without ``observes = "state"`` (a trained model) gets the env's observation
    vector and its discrete action is decoded by the env's action space."""
    from shiplab.observation.config import EnvConfig
    from shiplab.observation.vector import obs_size

    assert EnvConfig().action == "discrete"
    seen: list[Any] = []

    class Model:
        def predict(
            self,
            observation: Any,
            state: Any = None,
            episode_start: Any = None,
            deterministic: bool = False,
        ) -> tuple[Any, Any]:
            seen.append(observation)
            return 0, state

    sc = _boat()
    traj = shiplab.simulate(sc, steps=20, agents=AgentLoop([sc], overrides={"boat": Model()}))
    assert len(seen) == 20 and np.asarray(seen[0]).shape == (obs_size(),)
    assert np.all(np.abs(np.asarray(seen[0])) <= 1.0)
    assert len(traj) == 21


def test_agent_state_memory_not_self() -> None:
    """Scripted agents are frozen: the same call gives the same answer (memory in ``state``)."""
    for a in (ColregAgent(), VelocityObstacleAgent(), RandomAgent(seed=3)):
        with pytest.raises(AttributeError):
            a.seed = 1  # type: ignore[misc]
    kc = agents.make("keep_course")
    s = shiplab.make_state(_boat())
    obs = AgentObservation(state=s, index=0)
    a1, m1 = kc.predict(obs)
    a2, m2 = kc.predict(obs, m1)
    assert a1 is not None and a1.heading == pytest.approx(math.radians(30.0))
    assert a1.speed == pytest.approx(8 * 1852 / 3600)
    assert a2 is None and m2 == m1
    assert json.dumps(list(m1))  # plain data
