"""Ship presets, data files inside the package, loadable by name.

Each preset holds the ship fields of the scenario format (``ship``), the pilot-card figures it was
checked against (``pilot_card``, deep water, SI units: metres, seconds, knots only where the card's
telegraph table gives them) and notes on where every number comes from.

Examples:
    >>> from shiplab import presets
    >>> {"oil_tanker", "lifeboat"} <= set(presets.names())
    True
    >>> presets.load("oil_tanker").ship["length_m"]
    235.0
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cache
from importlib import resources
from typing import Any

import yaml

__all__ = ["Preset", "load", "names"]


@dataclass(frozen=True)
class Preset:
    """A named ship: its scenario fields, its pilot card and notes on the sources.

    Attributes:
        name: preset name.
        description: one line on the ship.
        ship: scenario ship fields (units in the key names).
        pilot_card: the card's figures (deep water), for tests and calibration.
        notes: sources and readings.
    """

    name: str
    description: str
    ship: dict[str, Any]
    pilot_card: dict[str, Any] = field(default_factory=dict)
    notes: str = ""


def _data_dir() -> Any:
    return resources.files("shiplab.presets") / "data"


def names() -> list[str]:
    """Names of the presets shipped with shiplab, sorted."""
    return sorted(
        p.name[: -len(".yaml")] for p in _data_dir().iterdir() if p.name.endswith(".yaml")
    )


@cache
def _load(name: str) -> Preset:
    path = _data_dir() / f"{name}.yaml"
    if not path.is_file():
        raise KeyError(f"unknown preset {name!r}; available: {names()}")
    raw = yaml.safe_load(path.read_text(encoding="utf-8"))
    ship = {
        k: (float(v) if isinstance(v, int) and not isinstance(v, bool) else v)
        for k, v in raw["ship"].items()
    }
    return Preset(
        name=raw.get("name", name),
        description=raw.get("description", ""),
        ship=ship,
        pilot_card=raw.get("pilot_card", {}),
        notes=raw.get("notes", ""),
    )


def load(name: str) -> Preset:
    """The preset called ``name`` (see :func:`names`)."""
    p = _load(name)
    return Preset(p.name, p.description, dict(p.ship), p.pilot_card, p.notes)
