"""Agents: one protocol (the stable-baselines3 ``predict`` shape) and a registry of agents by name.

A scenario file names an agent only by its registered name; nothing is imported because a file
says so.  User classes join by :func:`register` in code, or through an explicit allow-list passed
to :func:`shiplab.load_scenario` (``allowed_agents=``) together with the factories given to
:func:`shiplab.simulate` (``agents=``).  A ship's ``weights:`` file is read by the agent's
``load`` (:func:`make_agent`).  Many ships can share one agent and its weights: the agent loop
(:mod:`shiplab.agents.loop`) makes one agent per name and weights file.

Built-in agents: ``keep_course``, ``autopilot``, ``random`` (seeded), ``colreg`` (rule based,
:class:`ColregAgent`), ``velocity_obstacle`` (:class:`VelocityObstacleAgent`); the shipped
trained agents ``ppo_encounters`` and ``ppo_multiship`` (:data:`.sb3.SHIPPED_AGENTS`);
``safety_filter`` (:class:`SafetyFilter`: any agent's heading orders checked against the
predicted tracks) and ``ppo_multiship_safe`` (``ppo_multiship`` behind it).

Examples:
    >>> from shiplab import agents
    >>> {"autopilot", "colreg", "keep_course", "random", "velocity_obstacle"} <= set(agents.names())
    True
    >>> agent = agents.make("colreg", safe_distance_m=500.0)
    >>> isinstance(agent, agents.Agent), agents.agent_name(agent)
    (True, 'colreg')
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any

from shiplab.agents.ais_replay import AisReplay
from shiplab.agents.basic import Autopilot, KeepCourse, RandomAgent
from shiplab.agents.colreg import ColregAgent, ColregMemory
from shiplab.agents.protocol import Action, Agent, AgentObservation, agent_name, as_action
from shiplab.agents.rllib import RLlibAgent
from shiplab.agents.safety import SafetyFilter
from shiplab.agents.sb3 import SHIPPED_AGENTS, SB3Agent, shipped_agent, shipped_factory
from shiplab.agents.velocity_obstacle import VelocityObstacleAgent
from shiplab.core.registry import AGENTS

__all__ = [
    "Action",
    "Agent",
    "AgentObservation",
    "Autopilot",
    "ColregAgent",
    "ColregMemory",
    "KeepCourse",
    "RandomAgent",
    "SafetyFilter",
    "VelocityObstacleAgent",
    "agent_name",
    "as_action",
    "is_registered",
    "make",
    "make_agent",
    "names",
    "register",
    "unregister",
]


def register(name: str, factory: Callable[..., Any]) -> None:
    """Register an agent factory (a class or a function returning an agent) as ``name``.

    Raises:
        ValueError: if the name is taken.
    """
    AGENTS.register(name, factory)


def unregister(name: str) -> None:
    """Remove a registered agent (for tests and notebooks that register their own)."""
    AGENTS.unregister(name)


def names() -> list[str]:
    """Registered agent names, sorted."""
    return AGENTS.names()


def is_registered(name: str) -> bool:
    """Whether ``name`` is a registered agent."""
    return AGENTS.is_registered(name)


def make(name: str, **params: Any) -> Any:
    """A new agent of the registered kind ``name``, built with ``params``."""
    return AGENTS.get(name)(**params)


def make_agent(
    name: str,
    weights: str | Path | None = None,
    *,
    factories: dict[str, Any] | None = None,
    **params: Any,
) -> Any:
    """The agent a ship's ``agent:`` and ``weights:`` fields name.

    Args:
        name: registered name, or a key of ``factories``.
        weights: file of weights, read by the agent's ``load`` (which returns the agent to use).
        factories: the caller's allowed agents: name -> factory (class or function) or an agent
            object used as it is.
        params: parameters of the factory.

    Raises:
        KeyError: for a name neither registered nor in ``factories``.
        TypeError: when the result has no ``predict``, or weights are given to an agent without
            ``load``.
    """
    given = (factories or {}).get(name)
    if given is None:
        agent = make(name, **params)
    elif isinstance(given, Agent) and not isinstance(given, type):
        agent = given
    else:
        agent = given(**params)
    if weights is not None:
        load = getattr(agent, "load", None)
        if load is None:
            raise TypeError(f"agent {name!r} has no load(path) method for weights {weights}")
        loaded = load(str(weights))
        agent = agent if loaded is None else loaded
    if not isinstance(agent, Agent):
        raise TypeError(f"agent {name!r} has no predict(observation, ...) method")
    return agent


register("keep_course", KeepCourse)
register("autopilot", Autopilot)
register("random", RandomAgent)
register("colreg", ColregAgent)
register("velocity_obstacle", VelocityObstacleAgent)
register("sb3", SB3Agent)
register("ais_replay", AisReplay)
register("rllib", RLlibAgent)
for _shipped in SHIPPED_AGENTS:  # the shipped trained agents, by name (loaded when made)
    register(_shipped, shipped_factory(_shipped))
register("safety_filter", SafetyFilter)


def _ppo_multiship_safe(**params: Any) -> SafetyFilter:
    """The shipped ``ppo_multiship`` behind a :class:`SafetyFilter` (``params``: the filter's)."""
    agent = SafetyFilter(shipped_agent("ppo_multiship"), **params)
    agent.name = "ppo_multiship_safe"
    return agent


register("ppo_multiship_safe", _ppo_multiship_safe)
