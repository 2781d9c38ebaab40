"""Agents: the registry of agent classes a scenario's ``agent:`` field may name.

A scenario file names an agent only by its registered name; nothing is imported because a file
says so.  User classes join by :func:`register` in code, or through an explicit allow-list passed
to :func:`shiplab.load_scenario` (``allowed_agents=``).  The agent protocol and the built-in
agents grow in their own modules; this module keeps the names.

Examples:
    >>> from shiplab import agents
    >>> "keep_course" in agents.names()
    True
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

__all__ = ["is_registered", "make", "names", "register"]

_REGISTRY: dict[str, Callable[..., Any]] = {}


def register(name: str, factory: Callable[..., Any]) -> None:
    """Register an agent factory (a class or a function returning an agent) as ``name``."""
    if name in _REGISTRY:
        raise ValueError(f"an agent named {name!r} is already registered")
    _REGISTRY[name] = factory


def names() -> list[str]:
    """Registered agent names, sorted."""
    return sorted(_REGISTRY)


def is_registered(name: str) -> bool:
    """Whether ``name`` is a registered agent."""
    return name in _REGISTRY


def make(name: str, **params: Any) -> Any:
    """A new agent of the registered kind ``name``."""
    try:
        factory = _REGISTRY[name]
    except KeyError:
        raise KeyError(f"unknown agent {name!r}; registered: {names()}") from None
    return factory(**params)


class KeepCourse:
    """Keeps the ship's standing orders (course and engine): the agent that does nothing."""

    name = "keep_course"

    def predict(
        self,
        observation: Any,
        state: Any = None,
        episode_start: Any = None,
        deterministic: bool = False,
    ) -> tuple[Any, Any]:
        return None, state

    def __str__(self) -> str:
        return self.name


class Autopilot(KeepCourse):
    """Leaves the ship to its built-in autopilot (route following in the step kernel)."""

    name = "autopilot"


register("keep_course", KeepCourse)
register("autopilot", Autopilot)
