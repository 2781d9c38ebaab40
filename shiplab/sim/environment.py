"""Deprecated: the batch's static world lives in :mod:`shiplab.sim.batch_world`.

``Environment`` is now :class:`~shiplab.sim.batch_world.BatchWorld`.

A pure alias (``tests/test_layers.py`` holds it to that): the names are looked up there on
first use, with a :class:`DeprecationWarning`.
"""

from __future__ import annotations

import importlib
import warnings
from typing import Any

__all__ = ["Environment", "world_of"]  # noqa: F822 (looked up in the new home)
_NEW_NAMES = {"Environment": "BatchWorld"}  # renamed in the move


def __getattr__(name: str) -> Any:
    if name in __all__:
        new = _NEW_NAMES.get(name, name)
        warnings.warn(
            f"shiplab.sim.environment.{name} moved to shiplab.sim.batch_world.{new}",
            DeprecationWarning,
            stacklevel=2,
        )
        return getattr(importlib.import_module("shiplab.sim.batch_world"), new)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
