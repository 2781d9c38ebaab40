"""Registries by name: the one mechanism behind the dynamics models and the agents.

A scenario file selects a model or an agent by its registered name only (nothing named in a file
is imported).  Names are registered once; an unknown name fails with the registered ones listed.
The agents' registry lives here, below the scenario layer, so that the scenario loader can check
an ``agent:`` name without importing the agents (which register themselves on import of
:mod:`shiplab.agents`, itself imported by ``import shiplab``).

Examples:
    >>> r = Registry("colour")
    >>> r.register("red", "#f00")
    >>> r.get("red"), r.names(), r.is_registered("blue")
    ('#f00', ['red'], False)
"""

from __future__ import annotations

from typing import Any, Generic, TypeVar

__all__ = ["AGENTS", "FIGURES", "Registry", "figure_of"]

T = TypeVar("T")


class Registry(Generic[T]):
    """Named entries of one kind (``kind`` is used in messages)."""

    def __init__(self, kind: str):
        self.kind = kind
        self._entries: dict[str, T] = {}

    def register(self, name: str, entry: T) -> None:
        """Register ``entry`` under ``name``; a name can be registered once."""
        if name in self._entries:
            raise ValueError(
                f"{_article(self.kind)} {self.kind} named {name!r} is already registered"
            )
        self._entries[name] = entry

    def unregister(self, name: str) -> None:
        """Remove ``name`` (for tests and notebooks that register their own)."""
        self._entries.pop(name, None)

    def get(self, name: str) -> T:
        """The entry registered as ``name``."""
        try:
            return self._entries[name]
        except KeyError:
            raise KeyError(f"unknown {self.kind} {name!r}; registered: {self.names()}") from None

    def names(self) -> list[str]:
        """Registered names, sorted."""
        return sorted(self._entries)

    def is_registered(self, name: str) -> bool:
        """Whether ``name`` is registered."""
        return name in self._entries


def _article(word: str) -> str:
    return "an" if word[:1] in "aeiou" else "a"


AGENTS: Registry = Registry("agent")
"""Agent factories by name (see :mod:`shiplab.agents`)."""

FIGURES: Registry = Registry("figure")
"""The standard figure of each result type, by the type's name (``result.plot()`` draws it).

The drawings live in :mod:`shiplab.plots` (the one home of figures), above the layers whose
results they draw; :mod:`shiplab.plots.manoeuvres` registers the trials' figures when shiplab
is imported, so a result needs no import of the layer above it."""


def figure_of(result: object) -> Any:
    """The drawing function registered for ``result``'s type (or a base type's)."""
    for cls in type(result).__mro__:
        if FIGURES.is_registered(cls.__name__):
            return FIGURES.get(cls.__name__)
    raise LookupError(
        f"no figure is registered for {type(result).__name__}; shiplab.plots registers the "
        "built-in ones when shiplab is imported"
    )
