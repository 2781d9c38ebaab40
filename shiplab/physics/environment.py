"""Deprecated: the sea (current, wind, waves) lives in :mod:`shiplab.physics.sea`.

A pure alias (``tests/test_layers.py`` holds it to that): the names are looked up there on
first use, with a :class:`DeprecationWarning`.
"""

from __future__ import annotations

import importlib
import warnings
from typing import Any

__all__ = [  # noqa: F822 (looked up in the new home)
    "AIR_DENSITY",
    "BLENDERMANN",
    "GRAVITY",
    "GUST_KAPPA",
    "N_GUST",
    "WAVE_BOW_FRACTION",
    "E",
    "Sea",
    "SeaRow",
    "bilinear",
    "current_at",
    "current_field",
    "grid_current",
    "gust_harmonics",
    "gust_speed",
    "leeway",
    "loads",
    "pack_grid",
    "sample_depth",
    "sea_leeway",
    "sea_loads",
    "sea_of",
    "sway_coefficients",
    "wave_load",
    "wave_reflection",
    "wind_at",
    "wind_load",
    "wind_load_coefficients",
]


def __getattr__(name: str) -> Any:
    if name in __all__:
        new = name
        warnings.warn(
            f"shiplab.physics.environment.{name} moved to shiplab.physics.sea.{new}",
            DeprecationWarning,
            stacklevel=2,
        )
        return getattr(importlib.import_module("shiplab.physics.sea"), new)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
