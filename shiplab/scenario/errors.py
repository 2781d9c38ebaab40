"""Errors and warnings of scenario loading, located by file, scenario, ship and field."""

from __future__ import annotations

__all__ = ["ScenarioError", "ScenarioWarning", "locate"]


class ScenarioError(ValueError):
    """A scenario that cannot be used; the message names the file, scenario, ship and field."""

    def __init__(
        self, message: str, *, source: str | None = None, problems: list[str] | None = None
    ):
        self.source = source
        self.problems = problems or [message]
        super().__init__(message)


class ScenarioWarning(UserWarning):
    """Something suspicious in a scenario (e.g. an obstacle outside the map) that still runs."""


def locate(
    source: str | None,
    scenario: str | None = None,
    ship: str | None = None,
    field: str | None = None,
) -> str:
    """``file: scenario 'a', ship 'b', field 'c'`` with the parts that are known."""
    parts = []
    if scenario is not None:
        parts.append(f"scenario {scenario!r}")
    if ship is not None:
        parts.append(f"ship {ship!r}")
    if field is not None:
        parts.append(f"field {field!r}")
    where = ", ".join(parts)
    head = source or "<scenario>"
    return f"{head}: {where}" if where else head
