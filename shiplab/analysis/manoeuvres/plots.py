"""Deprecated: the trials' figures live in :mod:`shiplab.plots.manoeuvres`, the figures' home.

A pure alias (``tests/test_layers.py`` holds it to that): the names are looked up there on
first use, with a :class:`DeprecationWarning`.
"""

from __future__ import annotations

import importlib
import warnings
from typing import Any

__all__ = [  # noqa: F822 (looked up in the new home)
    "animate",
    "draw_crash_stop",
    "draw_imo",
    "draw_pull_out",
    "draw_spiral",
    "draw_sweep",
    "draw_turning_circle",
    "draw_zigzag",
    "in_lengths",
]


def __getattr__(name: str) -> Any:
    if name in __all__:
        warnings.warn(
            f"shiplab.analysis.manoeuvres.plots.{name} moved to shiplab.plots.manoeuvres",
            DeprecationWarning,
            stacklevel=2,
        )
        return getattr(importlib.import_module("shiplab.plots.manoeuvres"), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
