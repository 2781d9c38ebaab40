"""Where the environments' scenarios come from: scenario objects, files, or a named family.

The families are the thesis's encounters (chapter 5.7), shipped as scenario files inside the
package (``shiplab/envs/scenarios/``), one Gymnasium id each (see :mod:`.registration`).

Examples:
    >>> [s.name for s in family("Crossing")]
    ['crossing_left', 'crossing_right']
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from importlib import resources
from pathlib import Path

from shiplab.scenario.io import load_scenarios
from shiplab.scenario.schema import Scenario

__all__ = ["FAMILIES", "ScenarioSource", "as_scenarios", "family", "family_files"]

#: Scenario families: Gymnasium id stem -> the packaged scenario files it draws from.
FAMILIES: dict[str, tuple[str, ...]] = {
    "HeadOn": ("head_on.yaml",),
    "CrossingLeft": ("crossing_left.yaml",),
    "CrossingRight": ("crossing_right.yaml",),
    "Crossing": ("crossing_left.yaml", "crossing_right.yaml"),
    "Overtaking": ("overtaking.yaml",),
    "Encounters": ("head_on.yaml", "crossing_left.yaml", "crossing_right.yaml", "overtaking.yaml"),
}

ScenarioSource = Scenario | str | os.PathLike[str] | Sequence["Scenario | str | os.PathLike[str]"]


def family_files(name: str) -> list[Path]:
    """Paths of the packaged scenario files of family ``name``."""
    try:
        files = FAMILIES[name]
    except KeyError:
        raise KeyError(f"unknown scenario family {name!r}; known: {sorted(FAMILIES)}") from None
    root = resources.files("shiplab.envs") / "scenarios"
    return [Path(str(root / f)) for f in files]


def family(name: str) -> list[Scenario]:
    """The scenarios of family ``name`` (e.g. ``"Crossing"``: crossing from left and right)."""
    return [sc for path in family_files(name) for sc in load_scenarios(path).values()]


def as_scenarios(source: ScenarioSource, allowed_agents: Sequence[str] = ()) -> list[Scenario]:
    """Scenarios of ``source``.

    ``source`` is a scenario, a scenario file (all its scenarios), a family name
    (``"family:Crossing"``), or a sequence of these.
    """
    if isinstance(source, Scenario):
        return [source]
    if isinstance(source, str | os.PathLike):
        text = os.fspath(source)
        if text.startswith("family:"):
            return family(text.split(":", 1)[1])
        return list(load_scenarios(text, allowed_agents=allowed_agents).values())
    out = [sc for item in source for sc in as_scenarios(item, allowed_agents)]
    if not out:
        raise ValueError("no scenarios given")
    return out
