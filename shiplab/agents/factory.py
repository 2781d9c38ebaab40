"""Agents by name: the registry (:data:`shiplab.core.registry.AGENTS`) and a ship's agent.

:mod:`shiplab.agents` registers the built-in agents; the agent loop and the safety filter make
their agents here, so no part of the package imports its own face.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any

from shiplab.agents.protocol import Agent
from shiplab.core.registry import AGENTS
from shiplab.scenario.limits import weights_problem

__all__ = [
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
        why = weights_problem(weights)
        if why is not None:
            raise ValueError(f"weights {str(weights)!r} of agent {name!r}: {why}")
        loaded = load(str(weights))
        agent = agent if loaded is None else loaded
    if not isinstance(agent, Agent):
        raise TypeError(f"agent {name!r} has no predict(observation, ...) method")
    return agent
